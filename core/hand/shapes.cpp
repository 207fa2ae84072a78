// SPDX-License-Identifier: MIT
#include "core/hand/shapes.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/hand/kinematics.h"

namespace ecvgrasp {

double SignedDistanceInShape(const CollisionShape& shape, const Eigen::Vector3d& p) {
  switch (shape.kind) {
    case CollisionShape::Kind::kBox: {
      const Eigen::Vector3d q = p.cwiseAbs() - shape.half_extents;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case CollisionShape::Kind::kCapsule: {
      const double z = std::clamp(p.z(), -shape.half_height, shape.half_height);
      return (p - Eigen::Vector3d(0, 0, z)).norm() - shape.radius;
    }
    case CollisionShape::Kind::kCylinder: {
      const Eigen::Vector2d q(std::hypot(p.x(), p.y()) - shape.radius,
                              std::abs(p.z()) - shape.half_height);
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
  }
  return std::numeric_limits<double>::infinity();
}

double BoundingRadius(const CollisionShape& shape) {
  switch (shape.kind) {
    case CollisionShape::Kind::kBox:
      return shape.half_extents.norm();
    case CollisionShape::Kind::kCapsule:
      return shape.half_height + shape.radius;
    case CollisionShape::Kind::kCylinder:
      return std::hypot(shape.radius, shape.half_height);
  }
  return 0;
}

std::vector<PlacedShape> PlaceHandShapes(const HandModel& model,
                                         const Eigen::Isometry3d& world_from_hand,
                                         const JointVector& q) {
  const HandKinematics k = ForwardKinematics(model, q);
  std::vector<PlacedShape> placed;
  for (size_t i = 0; i < model.links.size(); ++i) {
    const Eigen::Isometry3d world_from_link = world_from_hand * k.hand_from_link[i];
    for (const CollisionShape& s : model.links[i].shapes) {
      PlacedShape p;
      p.shape = &s;
      p.link = static_cast<int>(i);
      p.world_from_shape = world_from_link * s.link_from_shape;
      p.shape_from_world = p.world_from_shape.inverse();
      p.bounding_radius = BoundingRadius(s);
      placed.push_back(p);
    }
  }
  return placed;
}

double LowestAbovePlane(const PlacedShape& placed, const Eigen::Vector4d& plane) {
  const Eigen::Vector3d n = plane.head<3>();
  const Eigen::Matrix3d r = placed.world_from_shape.linear();
  const double centre = n.dot(placed.world_from_shape.translation()) + plane[3];
  const CollisionShape& s = *placed.shape;
  const double along_axis = std::abs(n.dot(r.col(2)));
  switch (s.kind) {
    case CollisionShape::Kind::kBox:
      return centre -
             (s.half_extents.x() * std::abs(n.dot(r.col(0))) +
              s.half_extents.y() * std::abs(n.dot(r.col(1))) + s.half_extents.z() * along_axis);
    case CollisionShape::Kind::kCapsule:
      return centre - s.half_height * along_axis - s.radius;
    case CollisionShape::Kind::kCylinder:
      return centre - s.half_height * along_axis -
             s.radius * std::sqrt(std::max(0.0, 1 - along_axis * along_axis));
  }
  return centre;
}

double SignedDistanceToHand(const std::vector<PlacedShape>& shapes,
                            const Eigen::Vector3d& p_in_world) {
  double d = std::numeric_limits<double>::infinity();
  for (const PlacedShape& s : shapes) {
    // A point farther from the centre than the bounding radius plus the best so far cannot
    // improve on it.
    const double centre = (p_in_world - s.world_from_shape.translation()).norm();
    if (centre - s.bounding_radius >= d) continue;
    d = std::min(d, s.SignedDistance(p_in_world));
  }
  return d;
}

}  // namespace ecvgrasp
