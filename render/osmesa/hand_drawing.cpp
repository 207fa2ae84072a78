// SPDX-License-Identifier: MIT
#include "render/osmesa/hand_drawing.h"

#include "core/hand/kinematics.h"

namespace ecvgrasp {

void AddHandLinks(DrawList& draw, const HandModel& model,
                  const std::vector<Eigen::Isometry3d>& world_from_link, const Rgba& colour) {
  Rgba pad = colour;
  pad.head<3>() *= 0.35f;
  const size_t n = std::min(model.links.size(), world_from_link.size());
  for (size_t i = 0; i < n; ++i) {
    for (const CollisionShape& s : model.links[i].shapes) {
      const Eigen::Isometry3d world_from_shape = world_from_link[i] * s.link_from_shape;
      const Rgba& c = s.fingertip ? pad : colour;
      switch (s.kind) {
        case CollisionShape::Kind::kBox:
          draw.AddBox(world_from_shape, 2.0 * s.half_extents, c);
          break;
        case CollisionShape::Kind::kCylinder:
        case CollisionShape::Kind::kCapsule: {
          // Along the shape's z axis.
          const Eigen::Vector3d a = world_from_shape * Eigen::Vector3d(0, 0, -s.half_height);
          const Eigen::Vector3d b = world_from_shape * Eigen::Vector3d(0, 0, s.half_height);
          draw.AddCylinder(a, b, s.radius, c, 16);
          if (s.kind == CollisionShape::Kind::kCapsule) {
            draw.AddSphere(a, s.radius, c, 6, 16);
            draw.AddSphere(b, s.radius, c, 6, 16);
          }
          break;
        }
      }
    }
  }
}

void AddHand(DrawList& draw, const HandModel& model, const Eigen::Isometry3d& world_from_hand,
             const JointVector& q, const Rgba& colour) {
  const HandKinematics k = ForwardKinematics(model, q);
  std::vector<Eigen::Isometry3d> world_from_link;
  world_from_link.reserve(k.hand_from_link.size());
  for (const Eigen::Isometry3d& h : k.hand_from_link)
    world_from_link.push_back(world_from_hand * h);
  AddHandLinks(draw, model, world_from_link, colour);
}

}  // namespace ecvgrasp
