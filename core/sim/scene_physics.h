// SPDX-License-Identifier: MIT
// The read-only physical model of a scene (MuJoCo's model/data split): the table and every
// object's collision geometry, mass properties, mass and friction, built once from the Scene
// and shared by all of its trials.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/sim/collision_geometry.h"
#include "core/sim/sim_options.h"

namespace ecvgrasp {

struct SimObjectModel {
  std::string name;
  CollisionGeometry geometry;
  double mass = 0.2;      // kg
  double friction = 0.5;  // Coulomb coefficient against the rubber fingertips
  Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();  // at rest, start pose
};

struct SimSceneModel {
  std::string name;
  Eigen::Vector2d table_size{1.2, 0.8};  // m, top face at z = 0, centred on the origin
  double table_thickness = 0.03;         // m
  double table_friction = 0.5;
  std::vector<SimObjectModel> objects;  // in the scene's order
};

// Throws InputError for objects the simulator cannot represent (see MakeCollisionGeometry).
SimSceneModel MakeSimSceneModel(const Scene& scene, const SimOptions& options);

}  // namespace ecvgrasp
