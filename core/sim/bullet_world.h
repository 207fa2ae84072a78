// SPDX-License-Identifier: MIT
// RAII ownership of one Bullet multibody world and everything in it (shapes, rigid bodies,
// multibodies, their link colliders and constraints). One world per trial: nothing mutable is
// shared between trials, so trials run in parallel and each is deterministic on its own.
// Internal to core/sim: Bullet types appear only here and in core/sim's .cpp files.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "core/sim/sim_options.h"

namespace ecvgrasp::internal {

static_assert(sizeof(btScalar) == sizeof(double), "core/sim is built against Bullet's float64");

// What a collision object is, stored in its user index (user index 2: the object's index in
// the scene, or the hand link's index in core/hand's model).
enum class Material : int {
  kUnknown = 0,
  kTable = 1,
  kObject = 2,
  kFingertip = 3,    // rubber-like pad of a distal link
  kHandPlastic = 4,  // palm, knuckles, links
};

// The material of one leaf collision shape (a compound's child or a plain shape), found
// through the shape's user pointer when Bullet adds a contact point, so one link can carry a
// plastic body and a rubber pad. Friction of a pair:
//  - a hand part against anything else: the other's `friction` times the hand part's
//    `friction` (for hand parts a scale: 1 for the pads, plastic/rubber for the rest, because
//    the scene gives objects' coefficients against the rubber fingertips);
//  - any other pair: the geometric mean of the two coefficients.
struct ShapeMaterial {
  Material material = Material::kUnknown;
  double friction = 0.5;
};
bool IsHand(Material m);
double CombinedFriction(const ShapeMaterial& a, const ShapeMaterial& b);

// Collision filter groups: hand parts never collide with each other (the SDH-2's fingers
// cannot reach each other's links in use, and self-collision at joint limits only slows the
// solver down).
inline constexpr int kGroupStatic = 1 << 0;
inline constexpr int kGroupObject = 1 << 1;
inline constexpr int kGroupHand = 1 << 2;
inline constexpr int kMaskStatic = kGroupObject | kGroupHand;
inline constexpr int kMaskObject = kGroupStatic | kGroupObject | kGroupHand;
inline constexpr int kMaskHand = kGroupStatic | kGroupObject;

btVector3 ToBt(const Eigen::Vector3d& v);
btQuaternion ToBt(const Eigen::Quaterniond& q);
btTransform ToBt(const Eigen::Isometry3d& t);
Eigen::Vector3d ToEigen(const btVector3& v);
Eigen::Isometry3d ToEigen(const btTransform& t);

class BulletWorld {
 public:
  explicit BulletWorld(const SimOptions& options);
  ~BulletWorld();
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  btMultiBodyDynamicsWorld& world() { return *world_; }
  const SimOptions& options() const { return options_; }

  // The world keeps the shape alive as long as itself; returns the raw pointer for bodies.
  btCollisionShape* Own(std::unique_ptr<btCollisionShape> shape);

  // Gives a leaf shape its material (the world keeps the ShapeMaterial alive).
  void SetShapeMaterial(btCollisionShape* leaf, const ShapeMaterial& material);

  // A rigid body (static when mass == 0). Its leaf shapes must have materials; `kind` and
  // `index` go into the body's user indices.
  btRigidBody* AddRigidBody(btCollisionShape* shape, double mass, const btVector3& local_inertia,
                            const btTransform& world_from_body, Material kind, int index, int group,
                            int mask);

  // Adds a finalised multibody and its colliders (already attached to it) to the world.
  btMultiBody* AddMultiBody(std::unique_ptr<btMultiBody> body,
                            std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders,
                            int group, int mask);
  btMultiBodyConstraint* AddConstraint(std::unique_ptr<btMultiBodyConstraint> c);

  // Common settings of every collision object: user indices, custom material callback,
  // rolling and spinning friction, no restitution, no deactivation.
  void PrepareObject(btCollisionObject* object, Material kind, int index) const;

  // One fixed step of options().time_step.
  void Step();
  // Collision detection only (contacts for the current poses, no dynamics).
  void DetectContacts();
  long steps() const { return steps_; }
  double time() const { return steps_ * options_.time_step; }

 private:
  SimOptions options_;
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  std::unique_ptr<btMultiBodyDynamicsWorld> world_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
  std::vector<std::unique_ptr<btMultiBody>> multibodies_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints_;
  std::vector<std::unique_ptr<ShapeMaterial>> materials_;
  long steps_ = 0;
};

}  // namespace ecvgrasp::internal
