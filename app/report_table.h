// SPDX-License-Identifier: MIT
// A table a stage puts on its scene page (e.g. the grasps), rendered HTML-escaped, and the
// pictures of its rows (a grasp from the side, its trial's animation) the page shows when a row
// is selected.
#pragma once

#include <opencv2/core.hpp>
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
  // Per row, or empty: the key ("grasp-12", [a-z0-9-]) that selects the row's pictures
  // (ReportPictures::key); rows of several tables may share a key.
  std::vector<std::string> row_keys = {};
  // Columns the page offers a filter for (a menu of their distinct values).
  std::vector<int> filter_columns = {};
};

// Pictures of a table row drawn offscreen: a still (one frame) or an animation, every frame the
// same size, side by side in `strip`.
struct ReportPictures {
  std::string key;      // the rows' key
  std::string id;       // file stem, [a-z0-9-], unique on the page
  std::string title;    // shown to the user
  std::string caption;  // what it shows (outcome and q_lift for a trial)
  cv::Mat strip;        // CV_8UC3 BGR, frame_count frames of frame_width px side by side
  int frame_count = 1;
  int frame_width = 0, frame_height = 0;  // px
  std::vector<std::string> frame_labels;  // per frame, e.g. "0.53 s · close" (animations)
  double frame_seconds = 0;               // s between frames when played
};

}  // namespace ecvgrasp
