// SPDX-License-Identifier: MIT
// A report layer: one image the scene page shows (an overlay over the left image, or a full
// image such as the disparity), or a 3D layer seen from several viewpoints the user steps
// through, with its title and feature counts.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

namespace ecvgrasp {

// One viewpoint of a 3D layer (render/osmesa/views.h).
struct ReportView {
  std::string id;     // file stem, [a-z0-9-]
  std::string title;  // shown to the user
  cv::Mat image;      // CV_8UC3 BGR
};

struct ReportLayer {
  std::string id;       // file stem and HTML id, [a-z0-9_-]
  std::string title;    // shown to the user
  std::string branch;   // "input", "ground truth", "edges", "texture"
  std::string caption;  // one sentence: what the colours mean
  cv::Mat image;        // CV_8UC3 BGR (drawn over a dimmed copy of the left image) or CV_8UC4
                        // (always PNG: JPEG has no alpha)
  std::vector<std::pair<std::string, long>> counts;  // e.g. {"primitives (left)", 1234}
  // When set, the page shows this file (relative to the scene page, e.g. "left.png") and
  // `image` is not written again.
  std::string existing_file = {};
  // A 3D layer: its views in stepping order (the left camera first); `image` is then unused.
  std::vector<ReportView> views = {};
  // Written as PNG: flat false colours (PNG is smaller and exact) or pixels read back exactly
  // (the surfaces layer is compared pixel for pixel with --compare's redraw). Otherwise the page
  // shows a JPEG (app/report_writer.h, page.jpeg_quality), as it does any 3D view.
  bool lossless = false;
};

}  // namespace ecvgrasp
