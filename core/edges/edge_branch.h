// SPDX-License-Identifier: MIT
// The whole ECV edge branch on a rectified stereo pair: 2D primitives of both images,
// stereo matching into 3D line segments, contours and coplanar co-coloured contour pairs.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "core/common/options.h"
#include "core/edges/contours.h"
#include "core/edges/edge_link_decisions.h"
#include "core/edges/matching.h"
#include "core/edges/primitives.h"
#include "core/edges/relations.h"
#include "core/io/stereo_frame.h"

namespace ecvgrasp {

struct EdgeBranchOptions {
  PrimitiveOptions primitives;
  MatchingOptions matching;
  ContourOptions contours;
  RelationOptions relations;
  EdgeLinkRecordOptions edge_links;
  // The `--set` stage names, once (core/common/options.h: StageNames, ApplyStageOverrides...).
  template <class V>
  void VisitStages(V&& v) {
    v("primitives", primitives);
    v("matching", matching);
    v("contours", contours);
    v("relations", relations);
    v("edge_links", edge_links);
  }
  void Check() const { CheckStages(*this); }
};

struct EdgeBranchResult {
  std::vector<EdgePrimitive2D> left, right;  // 2D primitives of each image
  std::vector<LineSegment3D> segments;       // left camera frame, m
  std::vector<Contour> contours;
  std::vector<ContourPair> contour_pairs;
  EdgeLinkDecisions links;  // when options.edge_links.record (core/edges/edge_link_decisions.h)
  // Wall-clock ms per step (primitives of both images run concurrently), for the report; the
  // benchmark measures speed.
  std::vector<std::pair<std::string, double>> timings_ms;
};

// Throws InputError on an empty pair, differing image sizes, or an image that disagrees with
// the rig's image size; on bad options, InputError naming "stage.field".
EdgeBranchResult RunEdgeBranch(const StereoFrame& frame, const EdgeBranchOptions& options);

// Keys primitives2d, segments3d, contours, contour_pairs; 3D in the left camera frame, metres;
// angles in radians unless the key says _deg. primitives2d is {"columns": [u, v, orientation,
// phase, amplitude, coherence, confidence, length, kind, left_r, left_g, left_b, middle_r, ...,
// right_b], "kinds": ["i0D", "i1D", "i2D"], "left": [row, ...], "right": [row, ...]}: one row of
// numbers per primitive in the columns' order (kind indexes "kinds"), at single precision.
nlohmann::json EdgeHierarchyToJson(const EdgeBranchResult& result);

}  // namespace ecvgrasp
