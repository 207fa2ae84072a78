// SPDX-License-Identifier: MIT
// The hand's collision shapes placed in the world, and exact signed distances from points to
// them (negative inside), for collision checks against points (visual features, sampled true
// geometry).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/hand/sdh2.h"

namespace ecvgrasp {

// Signed distance (m) from a point given in the shape's own frame to the shape's surface:
// negative inside, zero on it. Exact for boxes, capsules and cylinders.
double SignedDistanceInShape(const CollisionShape& shape, const Eigen::Vector3d& p_in_shape);

struct PlacedShape {
  const CollisionShape* shape = nullptr;  // points into the HandModel
  int link = -1;                          // index into HandModel::links
  Eigen::Isometry3d world_from_shape = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d shape_from_world = Eigen::Isometry3d::Identity();
  double bounding_radius = 0;  // m, sphere about the shape centre enclosing it

  double SignedDistance(const Eigen::Vector3d& p_in_world) const {
    return SignedDistanceInShape(*shape, shape_from_world * p_in_world);
  }
};

// Radius of the sphere about the shape's centre that encloses it (m).
double BoundingRadius(const CollisionShape& shape);

// Every collision shape of the hand at world_from_hand and joint angles q. The result points
// into `model`, which must outlive it.
std::vector<PlacedShape> PlaceHandShapes(const HandModel& model,
                                         const Eigen::Isometry3d& world_from_hand,
                                         const JointVector& q);

// Signed distance (m) of the shape's lowest point above the plane n.x + d = 0 (|n| = 1, "above"
// = the side n points to): negative when the shape reaches below it. Exact (support function).
double LowestAbovePlane(const PlacedShape& shape, const Eigen::Vector4d& plane);

// Smallest signed distance from the point to any of the shapes (m; +inf for none).
double SignedDistanceToHand(const std::vector<PlacedShape>& shapes,
                            const Eigen::Vector3d& p_in_world);

}  // namespace ecvgrasp
