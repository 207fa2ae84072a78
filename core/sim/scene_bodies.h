// SPDX-License-Identifier: MIT
// Internal to core/sim: the scene model turned into Bullet bodies in one world.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "core/sim/bullet_world.h"
#include "core/sim/scene_physics.h"

namespace ecvgrasp::internal {

struct SceneBodies {
  btRigidBody* table = nullptr;
  std::vector<btRigidBody*> objects;
  // Per object: the object frame seen from its rigid body's frame (principal axes at the
  // centre of mass), so world_from_object = world_from_body * body_from_object.
  std::vector<Eigen::Isometry3d> body_from_object;

  Eigen::Isometry3d WorldFromObject(size_t i) const;
  // The object index of a collision object, or -1 when it is not one of the objects.
  int ObjectIndex(const btCollisionObject* o) const;
};

SceneBodies AddSceneBodies(BulletWorld& world, const SimSceneModel& model);

}  // namespace ecvgrasp::internal
