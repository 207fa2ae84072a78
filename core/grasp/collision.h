// SPDX-License-Identifier: MIT
// The pre-grasp collision check against the visual representation (DESIGN section 6): the
// hand at its pre-shape must not contain visual features (3D texlets, 3D line segments), must
// not reach into the space right behind an observed surface (each texlet's "occupied column",
// a few cm against its normal: an object is solid behind what the camera sees of it), and must
// not reach below the table plane.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "core/edges/matching.h"
#include "core/grasp/grasp.h"
#include "core/hand/sdh2.h"
#include "core/texture/table.h"
#include "core/texture/texlet.h"

namespace ecvgrasp {

struct CollisionOptions {
  double margin = 0.003;         // m: a feature must lie this deep inside the hand to count
  double occupied_depth = 0.05;  // m: occupied column behind each texlet, against its normal
  double occupied_step = 0.01;   // m: samples along the column
  double table_margin = 0.003;   // m: the hand may dip this far below the table plane

  template <class V>
  void Visit(V&& v) {
    v("collision_margin", margin,
      "m: depth inside the hand at which a feature collides; in [0, 0.05)");
    v("occupied_depth", occupied_depth,
      "m: space behind each texlet counted as occupied; in [0, 0.3]");
    v("occupied_step", occupied_step, "m: sample step along the occupied columns; in (0.001, 0.1]");
    v("table_margin", table_margin, "m: allowed dip below the table plane; in [0, 0.05)");
  }
  void Check(const char* stage) const;
};

// The visual scene, built once: feature points and occupied-column samples in a uniform grid.
class VisualScene {
 public:
  // All in the left camera frame. `table` may be null or not found (no table test).
  VisualScene(const std::vector<Texlet>& texlets, const std::vector<LineSegment3D>& segments,
              const TablePlane* table, const CollisionOptions& options);

  // The reason the hand at cam_from_hand with joints q collides, or nothing.
  std::optional<DiscardReason> Check(const HandModel& hand, const Eigen::Isometry3d& cam_from_hand,
                                     const JointVector& q) const;

  size_t point_count() const { return points_.size(); }

 private:
  CollisionOptions options_;
  std::optional<Eigen::Vector4d> table_plane_;
  std::vector<Eigen::Vector3d> points_;  // sorted by grid cell
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  double cell_ = 0.02;           // m
  std::vector<int> cell_start_;  // CSR offsets into points_, size = cells + 1
};

}  // namespace ecvgrasp
