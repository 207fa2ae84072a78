// SPDX-License-Identifier: MIT
// The whole ECV edge branch on a rectified stereo pair: 2D primitives of both images,
// stereo matching into 3D line segments, contours and coplanar co-coloured contour pairs.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/common/options.h"
#include "core/edges/contours.h"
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
  void Check() const;  // every stage's Check()
};

// Wall-clock time of each stage, ms (for the report; the benchmark measures speed).
struct EdgeTimings {
  double primitives_ms = 0;  // both images, run concurrently
  double matching_ms = 0;
  double contours_ms = 0;
  double relations_ms = 0;
};

struct EdgeBranchResult {
  std::vector<EdgePrimitive2D> left, right;  // 2D primitives of each image
  std::vector<LineSegment3D> segments;       // left camera frame, m
  std::vector<Contour> contours;
  std::vector<ContourPair> contour_pairs;
  EdgeTimings timings;
};

// Throws InputError on an empty pair, differing image sizes, or an image that disagrees with
// the rig's image size; on bad options, InputError naming "stage.field".
EdgeBranchResult RunEdgeBranch(const StereoFrame& frame, const EdgeBranchOptions& options);

// {"primitives", "matching", "contours", "relations"}: the stage names of `--set`.
std::vector<std::string> EdgeStageNames();
// Applies the overrides of the edge stages (marking them used) and checks the result.
void ApplyEdgeOverrides(std::vector<OptionOverride>& overrides, EdgeBranchOptions& options);
// {stage: {field: value}}
nlohmann::json EdgeOptionsToJson(const EdgeBranchOptions& options);
// Keys primitives2d ({"left": [...], "right": [...]}), segments3d, contours, contour_pairs;
// 3D in the left camera frame, metres; angles in radians unless the key says _deg.
nlohmann::json EdgeHierarchyToJson(const EdgeBranchResult& result);

}  // namespace ecvgrasp
