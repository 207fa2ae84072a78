// SPDX-License-Identifier: MIT
// A table a stage puts on its scene page (e.g. the grasps), rendered HTML-escaped.
#pragma once

#include <string>
#include <vector>

namespace ecvgrasp {

struct ReportTable {
  std::string id;       // HTML id, [a-z0-9_-]
  std::string title;    // section heading
  std::string caption;  // one or two sentences: what a row is
  std::vector<std::string> columns;
  std::vector<bool> numeric;  // per column: right-aligned numbers
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row_swatches;  // per row: "#rrggbb" shown before the first cell, or ""
};

}  // namespace ecvgrasp
