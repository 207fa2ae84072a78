// SPDX-License-Identifier: MIT
// Ground truth for surfaces of a rendered scene (issue 14): each surface's majority object (the
// most frequent GT id at its texlets' pixels), its purity, the texlets that belong to another
// object than their surface's majority, and per object how many surfaces it is the majority of.
#pragma once

#include <map>
#include <opencv2/core.hpp>
#include <vector>

#include "core/texture/surface.h"
#include "core/texture/surfling.h"
#include "core/texture/texlet.h"

namespace ecvgrasp {

struct SurfaceTruth {
  int gt_id = 0;      // 0 nothing, 1 table, object i -> i + 2 (core/io/stereo_frame.h)
  int majority = 0;   // texlets at pixels of gt_id
  double purity = 0;  // majority / texlet_count
};

struct SurfacesTruth {
  std::vector<SurfaceTruth> surfaces;  // per surface id
  std::vector<int> foreign_texlets;    // ascending texlet ids
  // GT id -> number of surfaces of at least `min_texlets` whose majority it is.
  std::map<int, int> surfaces_per_object;
};

// `ids` is GroundTruth::ids (CV_16UC1); a texlet's id is the one at its rounded `pixel`. Ties
// go to the smaller GT id.
SurfacesTruth ComputeSurfacesTruth(const std::vector<Texlet>& texlets,
                                   const std::vector<Surfling>& surflings,
                                   const std::vector<Surface>& surfaces, const cv::Mat& ids,
                                   int min_texlets = 20);

}  // namespace ecvgrasp
