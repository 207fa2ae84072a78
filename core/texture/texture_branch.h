// SPDX-License-Identifier: MIT
// The ECV texture branch end to end: dense disparity -> texlets (hex grid) -> 3D texlets with
// links -> surflings -> surfaces with boundary surflings -> table plane flags.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "core/common/options.h"
#include "core/io/stereo_frame.h"
#include "core/stereo/disparity.h"
#include "core/texture/surface.h"
#include "core/texture/surfling.h"
#include "core/texture/table.h"
#include "core/texture/texlet.h"

namespace ecvgrasp {

struct TextureBranchOptions {
  DisparityOptions disparity;
  TexletOptions texlets;
  SurflingOptions surflings;
  SurfaceOptions surfaces;
  TableOptions table;
  // The `--set` stage names, once (core/common/options.h: StageNames, ApplyStageOverrides...).
  template <class V>
  void VisitStages(V&& v) {
    v("disparity", disparity);
    v("texlets", texlets);
    v("surflings", surflings);
    v("surfaces", surfaces);
    v("table", table);
  }
  void Check() const { CheckStages(*this); }
};

struct TextureBranchResult {
  // CV_32FC1 disparity of the left image in px; NaN where invalid (core/stereo/disparity.h).
  cv::Mat disparity;
  DisparitySearchRange disparity_range;  // the range SGBM searched
  HexGrid grid;                          // the texlets' hexagonal grid (for drawing)
  std::vector<Texlet> texlets;           // 3D texlets; ids index this vector
  std::vector<Surfling> surflings;
  std::vector<Surface> surfaces;
  TablePlane table;
  std::vector<std::pair<std::string, double>> timings_ms;  // wall-clock ms per step
};

// Runs the branch on a rectified pair. Throws InputError for options or a working volume
// impossible for the calibration. A pair without texture gives an empty hierarchy.
TextureBranchResult RunTextureBranch(const StereoFrame& frame, const TextureBranchOptions& options);

// hierarchy.json's texture keys: "texlets", "surflings", "surfaces", "table" (left camera
// frame, metres; colours linear RGB; ids index the lists).
nlohmann::json TextureHierarchyToJson(const TextureBranchResult& result);

}  // namespace ecvgrasp
