// SPDX-License-Identifier: MIT
// Contours: 3D line segments linked by proximity, collinearity / co-circularity and colour,
// chained into ordered contours with a fitted 3D polyline (DESIGN section 5, "Contours").
#pragma once

#include <Eigen/Core>
#include <array>
#include <ostream>
#include <vector>

#include "core/edges/matching.h"

namespace ecvgrasp {

struct ContourId {
  int value = -1;
  bool operator==(const ContourId& o) const { return value == o.value; }
  bool operator!=(const ContourId& o) const { return value != o.value; }
  bool operator<(const ContourId& o) const { return value < o.value; }
};
std::ostream& operator<<(std::ostream& os, const ContourId& id);

// An ordered chain of 3D line segments (left camera frame, metres). Sides follow the chain
// direction as seen in the left image: "left" is at -n for the image tangent t of
// first -> last and n = (-t.y, t.x), the convention of EdgePrimitive2D.
struct Contour {
  ContourId id;
  std::vector<int> segments;              // indices into the segments, in chain order
  std::vector<Eigen::Vector3d> points;    // m, the segments' positions in chain order
  std::vector<Eigen::Vector3d> polyline;  // m, Douglas-Peucker simplification of `points`
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();       // m, mean of the points
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();   // unit principal axis, first -> last
  double length = 0;                                      // m, along the polyline
  double confidence = 0;                                  // [0, 1], mean segment confidence
  Eigen::Vector3f colour_left = Eigen::Vector3f::Zero();  // linear RGB, median per side
  Eigen::Vector3f colour_middle = Eigen::Vector3f::Zero();
  Eigen::Vector3f colour_right = Eigen::Vector3f::Zero();

  bool operator==(const Contour& o) const;
};
std::ostream& operator<<(std::ostream& os, const Contour& c);

struct ContourOptions {
  // Distances are in units of the segments' own length (the fixed 2D primitive length
  // back-projected at their depth), so they scale with depth and image size. Angles are
  // measured in the left image, where orientations are accurate.
  double max_link_distance = 4.5;      // segment lengths: farthest neighbour to link (3D distance)
  double max_link_angle = 20.0;        // deg: between each 2D tangent and the connecting vector
  double max_direction_change = 30.0;  // deg: between the two 2D tangents
  double max_colour_distance = 25.0;   // Delta E: on the better-matching side
  double max_gap_distance = 8.0;       // segment lengths: farther links (up to this) bridge gaps
  double max_gap_angle = 6.0;          // deg: ... only when this straight (angles and turn)
  int min_segments = 4;                // shorter chains are not contours
  double polyline_tolerance = 0.3;     // segment lengths: Douglas-Peucker tolerance
  int refine_half_window = 3;          // segments: contour neighbours on each side whose
                                       // positions re-estimate a segment's direction (0 = off)
  // Bridges across print (core/edges/contour_bridges.h): two segments on one straight line in
  // the left image, up to bridge_max_distance apart, get bridge segments at every primitive
  // length of the gap that both images confirm, on the line fitted to the segments on it (and
  // to the corners where it meets better conditioned lines; min_segments is the fewest
  // segments of such a line). At 16 the demo's saltbox's top edges are 81 / 94 / 75 / 78%
  // (standing) and 82 / 84 / 80 / 96% (lying) covered (81 / 70 / 25 / 72% and 86 / 38 / 62 /
  // 21% without). Goes with relations.table_fraction 0.8, relations.between_* (print lines on
  // two faces of a box are no grasp seed) and seams tested on runs of measured segments.
  double bridge_max_distance = 16.0;  // segment lengths (3D distance); 0 = no bridges
  double bridge_max_angle = 8.0;      // deg: each 2D tangent vs the connecting vector
  double bridge_min_step = 10.0;      // Delta E: colour step across the line, in each image
  double bridge_min_evidence = 0.75;  // of the gap's positions confirmed, or no bridge
  // The link and gap radii widen, in quadrature, by this many of the two segments' depth noise
  // (LineSegment3D::depth_sigma, sqrt(sa^2 + sb^2)): far away the depth noise outgrows the
  // segment length (at 3 m and 640 px, 14 mm against a 19 mm segment), and collinear samples
  // of one edge would otherwise part. Near by it changes nothing (0.3 mm against 4 mm).
  double noise_sigmas = 3.0;

  template <class V>
  void Visit(V&& v) {
    v("max_link_distance", max_link_distance,
      "segment lengths: farthest linked neighbour; in (0, 20]");
    v("max_link_angle", max_link_angle, "deg: direction vs connecting vector; in (0, 90]");
    v("max_direction_change", max_direction_change, "deg: between linked directions; in (0, 90]");
    v("max_colour_distance", max_colour_distance, "Delta E: side colour similarity; in (0, inf)");
    v("max_gap_distance", max_gap_distance,
      "segment lengths: straight links across gaps; in [0, 20]");
    v("max_gap_angle", max_gap_angle, "deg: angle limit of the gap links; in (0, 90]");
    v("min_segments", min_segments, "segments: minimum contour size; in [2, inf)");
    v("polyline_tolerance", polyline_tolerance, "segment lengths: polyline tolerance; in (0, inf)");
    v("refine_half_window", refine_half_window,
      "segments: direction refinement half window (0 = off); in [0, 50]");
    v("bridge_max_distance", bridge_max_distance,
      "segment lengths: farthest pair bridged across a gap (0 = no bridges); in [0, 40]");
    v("bridge_max_angle", bridge_max_angle,
      "deg: bridged pair's 2D tangents vs the connecting vector; in (0, 30]");
    v("bridge_min_step", bridge_min_step,
      "Delta E: colour step across a bridge position, in each image; in (0, inf)");
    v("bridge_min_evidence", bridge_min_evidence,
      "fraction: of a gap's positions confirmed for its bridge; in [0, 1]");
    v("noise_sigmas", noise_sigmas,
      "depth sigmas: link radii widened by the segments' depth noise (0 = off); in [0, 10]");
  }
  void Check() const;  // throws InputError("--set", "contours.<field>", ...)
};

// What a candidate link between two segments is decided on (BuildContours).
struct ContourLinkMeasure {
  // segment lengths: the 3D distance beyond the depth-noise allowance, sqrt(distance_m^2 -
  // noise_m^2) / the longer segment's length, so it compares with max_link_distance directly
  double distance = 0;
  double distance_m = 0;     // m: 3D distance
  double radius_m = 0;       // m: max_link_distance times the longer segment's length,
                             // widened by noise_m in quadrature
  double noise_m = 0;        // m: noise_sigmas times sqrt(sa^2 + sb^2) of the depth sigmas
  bool gap = false;          // beyond max_link_distance: only a straight gap link may join them
  double angle_a = 0;        // rad: a's 2D tangent vs the connecting vector (left image)
  double angle_b = 0;        // rad: b's 2D tangent vs the connecting vector
  double turn = 0;           // rad: between the two 2D tangents
  double colour = 0;         // Delta E on the better-matching side
  int end_a = 0, end_b = 0;  // which end of each the link leaves from (1: ahead along it)
};
// The tests in the order they are applied; a link is cut by the first that fails. kFar: beyond
// max(max_link_distance, max_gap_distance) segment lengths (never a candidate); kCoincident:
// the same position in 3D or in the left image; kAngle, kTurn: an angle or the turn above its
// limit (the gap limits, max_gap_angle, beyond max_link_distance); kColour.
enum class ContourLinkTest { kPass, kFar, kCoincident, kAngle, kTurn, kColour };
// m: the farthest apart two of `segments` can be and still be tested (beyond it: kFar), the
// largest link or gap radius of any pair.
double ContourLinkReach(const std::vector<LineSegment3D>& segments, const ContourOptions& options);
// `lab_*`: the segments' side colours in CIELAB. The one decision BuildContours uses.
ContourLinkTest TestContourLink(const LineSegment3D& a, const LineSegment3D& b,
                                const Eigen::Vector3f& lab_left_a,
                                const Eigen::Vector3f& lab_right_a,
                                const Eigen::Vector3f& lab_left_b,
                                const Eigen::Vector3f& lab_right_b, const ContourOptions& options,
                                ContourLinkMeasure* measure);

// Groups segments into contours; ids are 0, 1, ... in output order (longest first).
// `chain_links`, when given, receives per segment its linked neighbour at end 0 and end 1
// (-1: none), the links chosen before chains shorter than min_segments were dropped.
std::vector<Contour> BuildContours(const std::vector<LineSegment3D>& segments,
                                   const ContourOptions& options,
                                   std::vector<std::array<int, 2>>* chain_links = nullptr);

// Re-estimates the direction of every segment in a contour from the 3D positions of its
// neighbours along the contour (principal axis of up to 2 * refine_half_window + 1 points):
// positions are far better conditioned than the stereo direction. `direction_stereo` is kept.
void RefineAlongContours(const std::vector<Contour>& contours, const ContourOptions& options,
                         std::vector<LineSegment3D>& segments);

// Douglas-Peucker simplification of an ordered 3D point chain (keeps both ends).
std::vector<Eigen::Vector3d> SimplifyPolyline(const std::vector<Eigen::Vector3d>& points,
                                              double tolerance);

}  // namespace ecvgrasp
