// SPDX-License-Identifier: MIT
// Contour relations: coplanarity and co-colority (DESIGN section 5, "Contour relations").
#pragma once

#include <Eigen/Core>
#include <ostream>
#include <vector>

#include "core/edges/contours.h"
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
  double table_fraction = 1.0;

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
};

// `rig` gives the left image in which the contours' side colours were sampled.
ContourRelation EvaluatePair(const Contour& a, const Contour& b, const StereoRig& rig,
                             const RelationOptions& options);

// Every coplanar, co-coloured pair, a < b, in id order; on_table set from
// rig.table_plane_in_cam when the rig has one.
std::vector<ContourPair> FindContourPairs(const std::vector<Contour>& contours,
                                          const StereoRig& rig, const RelationOptions& options);

}  // namespace ecvgrasp
