// SPDX-License-Identifier: MIT
// Contour relations: coplanarity and co-colority (DESIGN section 5, "Contour relations").
#pragma once

#include <Eigen/Core>
#include <ostream>
#include <vector>

#include "core/edges/contours.h"
#include "core/edges/matching.h"
#include "core/geometry/camera.h"

namespace ecvgrasp {

// A coplanar, co-coloured pair of contours: a seed of the edge grasps.
struct ContourPair {
  ContourId a, b;
  double coplanarity_angle = 0;  // rad, between the two planes spanned with the joining vector
  double colour_distance = 0;    // Delta E between the sides that face each other
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit common plane normal, towards camera
  // A contour of the pair lies on the table plane (table_fraction of its points within
  // table_distance): kept for display, never a grasp seed (DESIGN section 5, "Table"). Most
  // pairs of a textured table are of this kind, and so are the chance alignments of a table
  // line with an object edge.
  bool on_table = false;

  bool operator==(const ContourPair& o) const;
};
std::ostream& operator<<(std::ostream& os, const ContourPair& p);

struct RelationOptions {
  double max_coplanarity_angle = 10.0;  // deg
  double min_joining_angle = 15.0;      // deg: each direction vs the joining vector; below it
                                        // the pair is (nearly) collinear and the plane undefined
  double max_colour_distance = 20.0;    // Delta E between the facing sides
  double min_distance = 0.01;           // m: between contour centres
  double max_distance = 0.30;           // m: between contour centres (beyond any hand span)
  double table_distance = 0.01;         // m: a contour this close to the table plane is on it
  // of a contour's points within table_distance for it to be on the table (1: every point).
  // Below 1 a table contour with one mismatched segment above the plane (a depth outlier) is
  // still the table's; 0.8 goes with contour bridges (ContourOptions::bridge_max_distance).
  double table_fraction = 0.8;
  // What the left camera sees between two contours that are not on the table: a surface
  // spanning them would hide everything behind it and carry what lies on it. When
  // between_min_points or more points of other contours inside the image quadrilateral of the
  // two contours' ends lie farther than between_max_off_plane off the pair's common plane
  // (widened in quadrature by between_noise_sigmas of each point's depth noise along the
  // plane's normal), there is no surface there and the pair is dropped. Two parallel print
  // lines on different faces of a box are coplanar by the angle test, but their common plane
  // cuts through the box and an e2EGA1 between them puts a finger into it.
  double between_max_off_plane = 0.01;  // m
  double between_noise_sigmas = 3.0;    // depth sigmas (LineSegment3D::depth_sigma)
  int between_min_points = 3;           // points; 0 = no test

  template <class V>
  void Visit(V&& v) {
    v("max_coplanarity_angle", max_coplanarity_angle, "deg: coplanarity threshold; in (0, 90]");
    v("min_joining_angle", min_joining_angle, "deg: reject near-collinear pairs; in [0, 90)");
    v("max_colour_distance", max_colour_distance, "Delta E: co-colority threshold; in (0, inf)");
    v("min_distance", min_distance,
      "m: minimum distance between contour centres; in [0, max_distance)");
    v("max_distance", max_distance,
      "m: maximum distance between contour centres; in (min_distance, inf)");
    v("table_distance", table_distance,
      "m: contours within it of the table plane are on it; in [0, inf)");
    v("table_fraction", table_fraction,
      "fraction: of a contour's points within table_distance for it to be on it; in (0, 1]");
    v("between_max_off_plane", between_max_off_plane,
      "m: points of other contours seen between a pair farther than this off its plane show "
      "there is no surface between; in (0, inf)");
    v("between_noise_sigmas", between_noise_sigmas,
      "depth sigmas: between_max_off_plane widened by each point's depth noise; in [0, 10]");
    v("between_min_points", between_min_points,
      "points: this many off-plane points seen between a pair drop it (0 = no test); in [0, "
      "inf)");
  }
  void Check() const;  // throws InputError("--set", "relations.<field>", ...)
};

// The relation of two contours, whether or not it qualifies.
struct ContourRelation {
  bool degenerate = true;  // too close, too far, or (nearly) collinear: no plane
  bool coplanar = false;
  bool cocoloured = false;
  double coplanarity_angle = 0;  // rad
  double colour_distance = 0;    // Delta E between the facing sides
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double distance = 0;       // m between the centres (always set)
  double joining_angle = 0;  // rad, the smaller direction-to-joining-vector angle (in range)
  // Set by ContourViews::TestBetween (FindContourPairs tests coplanar, co-coloured pairs that
  // are not on the table): points of other contours inside the image quadrilateral of the two
  // contours' ends, and those of them off the common plane (RelationOptions::between_*).
  bool between_tested = false;
  int points_between = 0;
  int off_plane_between = 0;
  bool seen_through = false;  // off_plane_between >= between_min_points (> 0): no surface between
};

// `rig` gives the left image in which the contours' side colours were sampled.
ContourRelation EvaluatePair(const Contour& a, const Contour& b, const StereoRig& rig,
                             const RelationOptions& options);

// Whether each contour lies on the table plane (rig.table_plane_in_cam; table_distance and
// table_fraction); all false when the rig has none.
std::vector<bool> ContoursOnTable(const std::vector<Contour>& contours, const StereoRig& rig,
                                  const RelationOptions& options);

// The contours as the left camera sees them, for the test of what lies between two of them.
// `segments` are the contours' segments (Contour::segments index them) and give each point's
// depth noise (LineSegment3D::depth_sigma); empty: no depth noise. Holds a reference to
// `contours`, which must outlive it.
class ContourViews {
 public:
  ContourViews(const std::vector<Contour>& contours, const std::vector<LineSegment3D>& segments);
  // Counts the points of contours other than i and j (positions in `contours`) inside the
  // left-image quadrilateral of the two contours' ends, and those of them off the plane through
  // the two centres with normal r.normal by more than hypot(between_max_off_plane,
  // between_noise_sigmas * the point's depth noise along the normal); sets r's between_*
  // fields and seen_through.
  void TestBetween(size_t i, size_t j, const RelationOptions& options, ContourRelation& r) const;

 private:
  const std::vector<Contour>& contours_;
  std::vector<std::vector<Eigen::Vector2d>> image_;  // normalised (x/z, y/z) per point
  std::vector<std::vector<double>> sigma_;           // m, depth noise per point
  std::vector<Eigen::Vector4d> box_;                 // min x, min y, max x, max y of image_
};

// Every coplanar, co-coloured pair, a < b, in id order, but those that are not on the table and
// are seen through (ContourViews::TestBetween); on_table set from rig.table_plane_in_cam when
// the rig has one. Without `segments` the points have no depth noise.
std::vector<ContourPair> FindContourPairs(const std::vector<Contour>& contours,
                                          const std::vector<LineSegment3D>& segments,
                                          const StereoRig& rig, const RelationOptions& options);
std::vector<ContourPair> FindContourPairs(const std::vector<Contour>& contours,
                                          const StereoRig& rig, const RelationOptions& options);

}  // namespace ecvgrasp
