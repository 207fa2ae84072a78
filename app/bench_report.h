// SPDX-License-Identifier: MIT
// The benchmark's suite page (issue 10): success versus N per type and combined for every
// category (like the paper's Figs. 6 and 7), combined success per object at N = 1 (Fig. 8),
// grasp counts and exclusions, ranking, and the paper's findings each marked reproduced or
// not with our numbers. One self-contained HTML file with inline SVG (works from file://).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ecvgrasp {

// From summary.json's content; deterministic (same summary, same bytes).
std::string BenchReportHtml(const nlohmann::json& summary);

// One finding of the paper checked against a summary.
struct Finding {
  std::string claim;        // the paper's words, shortened
  bool testable = false;    // the summary holds the categories the claim is about
  bool reproduced = false;  // testable and our numbers agree
  std::string evidence;     // our numbers
  std::string not_tested = "the suite has no scenes of this category";  // why, if not testable
};
std::vector<Finding> CheckFindings(const nlohmann::json& summary);

}  // namespace ecvgrasp
