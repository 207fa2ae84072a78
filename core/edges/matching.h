// SPDX-License-Identifier: MIT
// Stereo matching of 2D edge primitives along rectified rows and 3D line segments
// (DESIGN section 5, "Stereo matching and 3D line segments").
#pragma once

#include <Eigen/Core>
#include <ostream>
#include <vector>

#include "core/edges/primitives.h"
#include "core/geometry/camera.h"

namespace ecvgrasp {

// A matched pair of primitives, reconstructed in the left camera frame (metres).
struct LineSegment3D {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();    // m, left camera frame
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit; projects onto the left
                                                         // primitive's tangent (same sense)
  // The direction from the two back-projected planes alone. `direction` starts equal to it and
  // is re-estimated along the segment's contour when it joins one (RefineAlongContours): with
  // a 12 cm baseline at 0.6 m the two planes meet at only a few degrees, so a 0.5 deg 2D
  // orientation error can tilt the stereo direction by 5-10 deg.
  Eigen::Vector3d direction_stereo = Eigen::Vector3d::UnitX();
  Eigen::Vector2d position_left = Eigen::Vector2d::Zero();  // px, the left primitive's position
  double orientation_left = 0;  // rad in [0, pi), the left primitive's orientation
  double length = 0;            // m, the 2D segment length back-projected at the segment's depth
  double disparity = 0;         // px, u_left - u_right at the left primitive's row
  double confidence = 0;        // [0, 1]
  // Indices into the left and right primitives; both -1 for a bridge segment, a position on
  // an outline between two matched segments that both images confirm (contour_bridges.h).
  int left_index = -1;
  int right_index = -1;
  Eigen::Vector3f colour_left = Eigen::Vector3f::Zero();    // linear RGB, left primitive's sides
  Eigen::Vector3f colour_middle = Eigen::Vector3f::Zero();  // (mean of both images' samples)
  Eigen::Vector3f colour_right = Eigen::Vector3f::Zero();
  double phase = 0;  // rad, the left primitive's phase
  // m: the depth's noise, Z^2 sigma_d / (f B) with sigma_d = matching.disparity_sigma: 0.3 mm
  // at 0.65 m (1280 px), 14 mm at 3 m (640 px). Contour links allow for it (issue 11).
  double depth_sigma = 0;

  bool operator==(const LineSegment3D& o) const;
};
std::ostream& operator<<(std::ostream& os, const LineSegment3D& s);

struct MatchingOptions {
  double z_min = 0.3;          // m: nearest depth of the working volume (largest disparity)
  double z_max = 1.5;          // m: farthest depth (smallest disparity)
  double row_tolerance = 1.0;  // px: a right primitive's segment must cross the left row +- this
  // Primitives closer to the rows than this are not matched; above it their confidence still
  // falls towards it (DESIGN 5: "drop them or give them low confidence"). 12 deg dropped the
  // top edges of boxes turned 15 deg (9-11 deg in the image) in demo/double_touching, leaving
  // the tea box without a seed pair; at 6 deg the median segment depth error stays 0.18 mm.
  double min_epipolar_angle = 6.0;           // deg
  double max_orientation_difference = 25.0;  // deg: hard gate between left and right
  double max_phase_difference = 1.2;         // rad: hard gate
  double max_colour_distance = 30.0;         // CIELAB Delta E: gate on the better-matching side
  // Orientation weighs little: on a slanted surface (the table seen at 45 deg) the same line's
  // orientation differs by up to ~10 deg between the views, so a strong orientation term
  // prefers a wrong, similarly oriented neighbour on repetitive texture.
  double orientation_weight = 0.2;  // cost per 10 deg of orientation difference
  double phase_weight = 1.0;        // cost per 0.5 rad of phase difference
  double colour_weight = 1.0;       // cost per 10 Delta E
  double ratio = 0.7;               // uniqueness: best cost < ratio * second best
  double distinct_disparity = 3.0;  // px: candidates closer than this in disparity are the same
                                    // edge (two samples of one line), not competitors
  double lr_tolerance = 1.0;        // px: left-right consistency of the disparity
  double min_confidence = 0.05;     // [0,1]: segments below it are dropped
  int min_support = 3;              // segments: neighbours with an agreeing disparity needed
  double support_radius = 4.0;      // primitive lengths: neighbourhood of the support test
  // The steepest surface the support allows, as the tangent of its slant: a plane's disparity
  // changes by slope * baseline / depth px per px, so the tolerance scales with depth (issue 11):
  // 1.35 is 0.25 px/px at 0.65 m with the demo's 12 cm baseline, 0.054 px/px at 3 m.
  double support_slope = 1.35;
  double disparity_sigma = 0.1;  // px: a matched segment's disparity noise (depth_sigma)

  template <class V>
  void Visit(V&& v) {
    v("z_min", z_min, "m: nearest depth of the working volume; in (0, z_max)");
    v("z_max", z_max, "m: farthest depth of the working volume; in (z_min, inf)");
    v("row_tolerance", row_tolerance, "px: row tolerance of the rectified pair; in [0, 10]");
    v("min_epipolar_angle", min_epipolar_angle,
      "deg: min angle between edge and epipolar line; in [0, 80)");
    v("max_orientation_difference", max_orientation_difference,
      "deg: left-right orientation gate; in (0, 90]");
    v("max_phase_difference", max_phase_difference,
      "rad: left-right phase gate; in (0, 3.14159265358979]");
    v("max_colour_distance", max_colour_distance,
      "Delta E: colour gate (better side); in (0, inf)");
    v("orientation_weight", orientation_weight,
      "cost per 10 deg orientation difference; in [0, inf)");
    v("phase_weight", phase_weight, "cost per 0.5 rad phase difference; in [0, inf)");
    v("colour_weight", colour_weight, "cost per 10 Delta E colour difference; in [0, inf)");
    v("ratio", ratio, "ratio: uniqueness test, best cost < ratio * second best; in (0, 1]");
    v("distinct_disparity", distinct_disparity,
      "px: competing candidates differ at least this; in [0, inf)");
    v("lr_tolerance", lr_tolerance, "px: left-right consistency tolerance; in [0, inf)");
    v("min_confidence", min_confidence, "confidence: minimum segment confidence; in [0, 1]");
    v("min_support", min_support,
      "segments: neighbours with agreeing disparity (0 = off); in [0, 50]");
    v("support_radius", support_radius,
      "primitive lengths: support neighbourhood radius; in (0, 50]");
    v("support_slope", support_slope,
      "tan of slant: steepest surface in the support, slope * baseline / depth px/px; in [0, 10]");
    v("disparity_sigma", disparity_sigma,
      "px: disparity noise of a matched segment, its depth_sigma; in [0, 5]");
  }
  void Check() const;  // throws InputError("--set", "matching.<field>", ...)
};

// Matches left to right primitives (only i1D ones) and reconstructs 3D line segments.
// The right primitive's position is re-estimated on the left primitive's row (its line
// intersected with that row), so a slanted edge's disparity does not depend on where along the
// edge the two sparse samplings happened to fall.
std::vector<LineSegment3D> MatchPrimitives(const std::vector<EdgePrimitive2D>& left,
                                           const std::vector<EdgePrimitive2D>& right,
                                           const StereoRig& rig, const MatchingOptions& options);

// Difference of two primitive orientations in [0, pi/2], rad.
double OrientationDifference(double a, double b);

}  // namespace ecvgrasp
