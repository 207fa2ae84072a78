// SPDX-License-Identifier: MIT
// `ecvgrasp report SCENE --compare DIR` (issue 14 item 5): another run of the same scene put
// beside this one on its page — the options that differ and both runs' surfaces layers with
// their counts. DIR is a report (its scenes/<scene>/ is used), one scene folder of a report, or
// a folder `analyze` wrote: anything with hierarchy.json, options.json and left.png. The other
// run's surfaces layer is drawn again from its hierarchy.json with this version's drawing code,
// so both sides are drawn alike.
#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/io/stereo_frame.h"

namespace ecvgrasp {

// The counts the compare section sets side by side.
struct SurfaceCounts {
  long surfaces = 0;
  long table_surfaces = 0;
  long texlets = 0;
  long texlets_in_surfaces = 0;
  bool has_gt = false;
  // GT id -> surfaces of 20+ texlets whose majority it is (core/texture/surface_truth.h).
  std::map<int, int> surfaces_per_object;
};

struct CompareRun {
  std::filesystem::path dir;  // the scene folder read
  bool is_page = false;       // a report's scene page (index.html beside it)
  nlohmann::json options;     // its options.json
  SurfaceCounts counts;
  cv::Mat surfaces_image;  // its texture-surfaces layer, drawn again (CV_8UC3)
};

// Reads and checks DIR for the scene `name` (folder `slug` in a report) whose left image is
// width x height. Throws InputError (one line, naming DIR) when DIR is missing, holds no run of
// a scene (no hierarchy.json with the texture branch, options.json, left.png), or is a run of
// another scene (another name, or another image size).
CompareRun LoadCompareRun(const std::filesystem::path& dir, const std::string& name,
                          const std::string& slug, int width, int height);

// The counts of a hierarchy.json's texture branch (ground truth: `ids`, CV_16UC1, may be empty).
// Throws InputError naming `where` when the hierarchy lacks the texture keys or is inconsistent.
SurfaceCounts CountSurfaces(const nlohmann::json& hierarchy, const cv::Mat& ids,
                            const std::string& where);

// The page's compare section (scene.mustache: compare): the options that differ between the
// two runs' options.json ([{name, this, other}], sorted by stage order then name), and per count
// both values. `object_names[i]` names GT id i + 2. `other_link`: the other page's index.html
// relative to this page, or empty.
nlohmann::json CompareSection(const CompareRun& other, const nlohmann::json& this_options,
                              const SurfaceCounts& this_counts,
                              const std::vector<std::string>& object_names,
                              const std::string& other_link);

// The options that differ: [{"name": "stage.option", "this": text, "other": text}] ("-" where a
// run lacks the option), in this run's stage order then the other's leftovers.
nlohmann::json DifferingOptions(const nlohmann::json& this_options,
                                const nlohmann::json& other_options);

}  // namespace ecvgrasp
