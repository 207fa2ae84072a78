// SPDX-License-Identifier: MIT
#include "core/sim/hand_body.h"

#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletDynamics/Featherstone/btMultiBodyGearConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>

namespace ecvgrasp::internal {

namespace {

// Bullet wants a diagonal inertia in the link frame. core/hand's links are symmetric about
// their axes (boxes and cylinders centred on them, the palm's lobes three-fold symmetric), so
// the off-diagonal terms vanish; an asymmetric model would need principal link frames.
btVector3 DiagonalInertia(const LinkSpec& link) {
  const Eigen::Matrix3d& i = link.inertia_at_com;
  const double off = std::abs(i(0, 1)) + std::abs(i(0, 2)) + std::abs(i(1, 2));
  if (off > 1e-6 * i.trace()) {
    throw std::logic_error("core/sim: link '" + link.name + "' has a non-diagonal inertia");
  }
  return btVector3(i(0, 0), i(1, 1), i(2, 2));
}

std::unique_ptr<btCollisionShape> LeafShape(const CollisionShape& s, double margin) {
  std::unique_ptr<btCollisionShape> shape;
  switch (s.kind) {
    case CollisionShape::Kind::kBox:
      shape = std::make_unique<btBoxShape>(ToBt(s.half_extents));
      shape->setMargin(margin);
      break;
    case CollisionShape::Kind::kCylinder:
      shape = std::make_unique<btCylinderShapeZ>(btVector3(s.radius, s.radius, s.half_height));
      shape->setMargin(margin);
      break;
    case CollisionShape::Kind::kCapsule:
      // A capsule's margin is its radius; nothing to set.
      shape = std::make_unique<btCapsuleShapeZ>(s.radius, 2 * s.half_height);
      break;
  }
  return shape;
}

}  // namespace

HandBody::HandBody(BulletWorld& world, const HandModel& model,
                   const Eigen::Isometry3d& world_from_hand, const JointVector& q_in)
    : model_(&model) {
  const std::vector<LinkSpec>& links = model.links;
  assert(!links.empty() && links[0].parent == -1);
  const int n = static_cast<int>(links.size()) - 1;
  const JointVector q = model.Clamp(q_in);
  const double dt = world.options().time_step;
  const double margin = world.options().margin;

  const LinkSpec& palm = links[0];
  hand_from_base_ = Eigen::Translation3d(palm.com_in_link) * Eigen::Isometry3d::Identity();
  auto body = std::make_unique<btMultiBody>(n, palm.mass, DiagonalInertia(palm),
                                            /*fixedBase=*/false, /*canSleep=*/false);
  mb_link_.assign(links.size(), -1);
  for (int i = 1; i <= n; ++i) {
    const LinkSpec& link = links[i];
    assert(link.parent >= 0 && link.parent < i);  // parents first
    mb_link_[i] = i - 1;
    const LinkSpec& parent = links[link.parent];
    const Eigen::Matrix3d parent_from_link = link.parent_from_link_at_zero.linear();
    const btQuaternion rot_parent_to_this =
        ToBt(Eigen::Quaterniond(parent_from_link.transpose()).normalized());
    const btVector3 parent_com_to_pivot =
        ToBt(link.parent_from_link_at_zero.translation() - parent.com_in_link);
    const btVector3 pivot_to_com = ToBt(link.com_in_link);
    if (link.joint < 0) {
      body->setupFixed(i - 1, link.mass, DiagonalInertia(link), mb_link_[link.parent],
                       rot_parent_to_this, parent_com_to_pivot, pivot_to_com);
    } else {
      // The coordinate is q[joint]; the physical angle is joint_scale * q[joint].
      body->setupRevolute(i - 1, link.mass, DiagonalInertia(link), mb_link_[link.parent],
                          rot_parent_to_this, ToBt(link.joint_scale * link.axis),
                          parent_com_to_pivot, pivot_to_com, /*disableParentCollision=*/true);
    }
  }
  body->finalizeMultiDof();
  body->setLinearDamping(0);
  body->setAngularDamping(0);
  body->setHasSelfCollision(false);
  body->setUseGyroTerm(true);
  body->setBaseWorldTransform(ToBt(world_from_hand * hand_from_base_));
  body->setBaseVel(btVector3(0, 0, 0));
  body->setBaseOmega(btVector3(0, 0, 0));
  for (int i = 1; i <= n; ++i) {
    if (links[i].joint >= 0) {
      body->setJointPos(mb_link_[i], q[links[i].joint]);
      body->setJointVel(mb_link_[i], 0);
    }
  }

  // Colliders: a compound of the link's shapes in its centre-of-mass frame.
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> owned;
  for (size_t i = 0; i < links.size(); ++i) {
    const LinkSpec& link = links[i];
    com_in_link_.push_back(link.com_in_link);
    auto compound = std::make_unique<btCompoundShape>(true, static_cast<int>(link.shapes.size()));
    const Eigen::Isometry3d com_from_link =
        Eigen::Translation3d(-link.com_in_link) * Eigen::Isometry3d::Identity();
    for (const CollisionShape& s : link.shapes) {
      btCollisionShape* leaf = world.Own(LeafShape(s, margin));
      world.SetShapeMaterial(leaf, {s.fingertip ? Material::kFingertip : Material::kHandPlastic,
                                    s.friction / sdh2::kFingertipFriction});
      compound->addChildShape(ToBt(com_from_link * s.link_from_shape), leaf);
    }
    auto collider = std::make_unique<btMultiBodyLinkCollider>(body.get(), mb_link_[i]);
    collider->setCollisionShape(world.Own(std::move(compound)));
    world.PrepareObject(collider.get(), Material::kHandPlastic, static_cast<int>(i));
    if (i == 0) {
      body->setBaseCollider(collider.get());
    } else {
      body->getLink(mb_link_[i]).m_collider = collider.get();
    }
    colliders_.push_back(collider.get());
    owned.push_back(std::move(collider));
  }
  body->setBaseDynamicType(btCollisionObject::CF_KINEMATIC_OBJECT);
  {
    btAlignedObjectArray<btQuaternion> scratch_q;
    btAlignedObjectArray<btVector3> scratch_m;
    body->forwardKinematics(scratch_q, scratch_m);
    body->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
  }
  body_ = world.AddMultiBody(std::move(body), std::move(owned), kGroupHand, kMaskHand);

  // The driven link of every SDH-2 joint, the base rotation's gear, the joint limits.
  int rotation_follower = -1;
  motor_link_.fill(-1);
  for (int i = 1; i <= n; ++i) {
    const int j = links[i].joint;
    if (j < 0) continue;
    if (motor_link_[j] < 0) {
      motor_link_[j] = mb_link_[i];
      servos_[j].reference = q[j];
    } else {
      rotation_follower = mb_link_[i];  // a second link on the same joint: the coupling
      assert(j == sdh2::kBaseRotation);
    }
    world.AddConstraint(std::make_unique<btMultiBodyJointLimitConstraint>(
        body_, mb_link_[i], model.joints[j].lower, model.joints[j].upper));
  }
  if (rotation_follower >= 0) {
    // q_follower = q_leader: jacobian rows 1 * qdot_A + ratio * qdot_B = 0 with ratio -1.
    auto gear = std::make_unique<btMultiBodyGearConstraint>(
        body_, motor_link_[sdh2::kBaseRotation], body_, rotation_follower, btVector3(0, 0, 0),
        btVector3(0, 0, 0), btMatrix3x3::getIdentity(), btMatrix3x3::getIdentity());
    gear->setGearRatio(-1);
    gear->setErp(0.2);
    // A mechanical coupling: far stronger than the motor that drives it.
    gear->setMaxAppliedImpulse(20 * model.joints[sdh2::kBaseRotation].max_torque * dt);
    world.AddConstraint(std::move(gear));
  }
  for (int j = 0; j < sdh2::kJointCount; ++j) {
    if (motor_link_[j] < 0) throw std::logic_error("core/sim: SDH-2 joint without a link");
  }
}

void HandBody::DrivePalm(const Eigen::Isometry3d& world_from_hand,
                         const Eigen::Vector3d& velocity) {
  body_->setBaseWorldTransform(ToBt(world_from_hand * hand_from_base_));
  body_->setBaseVel(ToBt(velocity));
  body_->setBaseOmega(btVector3(0, 0, 0));
}

Eigen::Isometry3d HandBody::WorldFromHand() const {
  return ToEigen(body_->getBaseWorldTransform()) * hand_from_base_.inverse();
}

JointVector HandBody::JointAngles() const {
  JointVector q;
  for (int j = 0; j < sdh2::kJointCount; ++j) q[j] = body_->getJointPos(motor_link_[j]);
  return q;
}

JointVector HandBody::JointSpeeds() const {
  JointVector v;
  for (int j = 0; j < sdh2::kJointCount; ++j) v[j] = body_->getJointVel(motor_link_[j]);
  return v;
}

void HandBody::SetServo(int joint, const Servo& servo) {
  servos_[joint] = servo;
  servos_[joint].torque_limit =
      std::clamp(servo.torque_limit, 0.0, model_->joints[joint].max_torque);
}

void HandBody::ApplyServoTorques() {
  for (int j = 0; j < sdh2::kJointCount; ++j) {
    const Servo& s = servos_[j];
    const int link = motor_link_[j];
    const double tau = s.stiffness * (s.reference - body_->getJointPos(link)) -
                       s.damping * body_->getJointVel(link);
    torques_[j] = std::clamp(tau, -s.torque_limit, s.torque_limit);
    body_->addJointTorque(link, torques_[j]);
  }
}

Eigen::Isometry3d HandBody::WorldFromLink(int model_link) const {
  return ToEigen(colliders_[model_link]->getWorldTransform()) *
         Eigen::Translation3d(-com_in_link_[model_link]);
}

int HandBody::LinkOf(const btCollisionObject* o) const {
  for (size_t i = 0; i < colliders_.size(); ++i) {
    if (colliders_[i] == o) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace ecvgrasp::internal
