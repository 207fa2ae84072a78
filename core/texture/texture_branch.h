// SPDX-License-Identifier: MIT
// The ECV texture branch end to end: dense disparity -> texlets (hex grid) -> 3D texlets with
// links, cut along seams (found on the edge branch's contours) -> surflings -> surfaces with
// boundary surflings -> table plane flags.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "core/common/options.h"
#include "core/edges/contours.h"
#include "core/edges/matching.h"
#include "core/io/stereo_frame.h"
#include "core/stereo/disparity.h"
#include "core/texture/link_decisions.h"
#include "core/texture/seams.h"
#include "core/texture/surface.h"
#include "core/texture/surfling.h"
#include "core/texture/table.h"
#include "core/texture/texlet.h"

namespace ecvgrasp {

struct TextureBranchOptions {
  DisparityOptions disparity;
  TexletOptions texlets;
  SeamOptions seams;
  SurflingOptions surflings;
  SurfaceOptions surfaces;
  TableOptions table;
  LinkRecordOptions links;
  // The `--set` stage names, once (core/common/options.h: StageNames, ApplyStageOverrides...).
  template <class V>
  void VisitStages(V&& v) {
    v("disparity", disparity);
    v("texlets", texlets);
    v("seams", seams);
    v("surflings", surflings);
    v("surfaces", surfaces);
    v("table", table);
    v("links", links);
  }
  void Check() const { CheckStages(*this); }
};

struct TextureBranchResult {
  // CV_32FC1 disparity of the left image in px; NaN where invalid (core/stereo/disparity.h).
  cv::Mat disparity;
  DisparitySearchRange disparity_range;  // the range SGBM searched
  HexGrid grid;                          // the texlets' hexagonal grid (for drawing)
  std::vector<Texlet> texlets;           // 3D texlets; ids index this vector
  std::vector<Seam> seams;               // along which texlet links were cut
  int cut_links = 0;                     // texlet 3D links removed along the seams
  std::vector<Surfling> surflings;
  std::vector<Surface> surfaces;
  TablePlane table;
  LinkDecisions links;  // when options.links.record (core/texture/link_decisions.h)
  std::vector<std::pair<std::string, double>> timings_ms;  // wall-clock ms per step
};

// What the texture branch takes from the edge branch: its 3D line segments and the contours
// over them (left camera frame), along which seams between touching objects are found
// (core/texture/seams.h). Without them there are no seams.
struct EdgeFeatures {
  const std::vector<LineSegment3D>* segments = nullptr;
  const std::vector<Contour>* contours = nullptr;
};

// The branch's first steps, dense disparity and the texlets on it, which need the pair alone:
// a caller can run them beside the edge branch and hand them to RunTextureBranch (the result is
// the same).
struct TextureDisparity {
  cv::Mat disparity;                     // as TextureBranchResult::disparity
  DisparitySearchRange disparity_range;  // as TextureBranchResult::disparity_range
  double ms = 0;                         // wall-clock ms it took
  std::vector<Texlet> texlets;           // as TextureBranchResult::texlets
  double texlets_ms = 0;                 // wall-clock ms they took
};
TextureDisparity ComputeTextureDisparity(const StereoFrame& frame,
                                         const TextureBranchOptions& options);

// Runs the branch on a rectified pair. Throws InputError for options or a working volume
// impossible for the calibration. A pair without texture gives an empty hierarchy.
// `disparity`, when given, is ComputeTextureDisparity(frame, options), moved in.
TextureBranchResult RunTextureBranch(const StereoFrame& frame, const TextureBranchOptions& options,
                                     const EdgeFeatures& edges = {},
                                     TextureDisparity* disparity = nullptr);

// hierarchy.json's texture keys: "texlets", "seams", "surflings", "surfaces", "table" (left
// camera frame, metres; colours linear RGB; ids index the lists; seam ends in left-image px).
nlohmann::json TextureHierarchyToJson(const TextureBranchResult& result);

}  // namespace ecvgrasp
