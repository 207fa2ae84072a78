// SPDX-License-Identifier: MIT
// Internal to core/sim: the SDH-2 of core/hand as a Bullet multibody.
//
//  - The palm is the multibody's base, kinematic: the trial drives its pose and velocity
//    (no arm; the hand moves freely), it pushes objects but nothing pushes it.
//  - Every core/hand link with a joint becomes a revolute link whose coordinate is the SDH-2
//    joint value itself (the joint scale is folded into the axis), so joint angles read back
//    in core/hand's order and sense. The thumb's knuckle is a fixed link.
//  - The coupled base rotation: finger 1's knuckle carries the rotation motor, finger 3's
//    knuckle follows through a gear constraint (equal coordinates, opposite physical senses
//    through the folded joint scales).
//  - Each joint is driven by a torque-limited servo: torque = clamp(K (reference - q) - D qdot,
//    +-limit), applied as a joint torque for one step (impulse = torque x step <= limit x
//    step). A compliant servo rather than Bullet's rigid velocity motor: force-controlled
//    fingers alone would leave a held object without any restoring stiffness, and two
//    saturated jaws pushing against each other drift. Joint limits are limit constraints.
//  - Each link collider is a compound of core/hand's shapes; the pads carry the rubber
//    material and the rest plastic (ShapeMaterial, scale = friction / fingertip friction).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "core/hand/sdh2.h"
#include "core/sim/bullet_world.h"

namespace ecvgrasp::internal {

class HandBody {
 public:
  // Builds the hand at world_from_hand with joints q (clamped into the limits), at rest.
  HandBody(BulletWorld& world, const HandModel& model, const Eigen::Isometry3d& world_from_hand,
           const JointVector& q);

  const HandModel& model() const { return *model_; }
  btMultiBody* body() const { return body_; }

  // The kinematic palm: pose and velocity for the next step (the pose it must have at the end
  // of the step; the velocity the solver uses during it).
  void DrivePalm(const Eigen::Isometry3d& world_from_hand, const Eigen::Vector3d& velocity);
  Eigen::Isometry3d WorldFromHand() const;

  JointVector JointAngles() const;
  JointVector JointSpeeds() const;

  // The servo of one joint for the next steps: reference angle (rad), stiffness (N m/rad),
  // damping (N m s/rad), torque limit (N m, at most the joint's maximum torque).
  struct Servo {
    double reference = 0;
    double stiffness = 0;
    double damping = 0;
    double torque_limit = 0;
  };
  void SetServo(int joint, const Servo& servo);
  const Servo& servo(int joint) const { return servos_[joint]; }
  // Computes and applies every servo's torque for the coming step; call before each step.
  void ApplyServoTorques();
  // Servo torque (N m) applied in the last step.
  double ServoTorque(int joint) const { return torques_[joint]; }

  // Link frames (core/hand's, on the joint axis) in the world, per model link.
  Eigen::Isometry3d WorldFromLink(int model_link) const;
  // The model link of a collision object of this hand, or -1.
  int LinkOf(const btCollisionObject* o) const;
  // Finger number (1-3) of a model link, 0 for the palm.
  int FingerOf(int model_link) const { return model_->links[model_link].finger; }

  // The colliders, per model link (palm first).
  const std::vector<btMultiBodyLinkCollider*>& colliders() const { return colliders_; }

 private:
  const HandModel* model_;
  btMultiBody* body_ = nullptr;
  std::vector<int> mb_link_;  // model link -> multibody link (-1 for the palm)
  std::vector<btMultiBodyLinkCollider*> colliders_;
  std::array<Servo, sdh2::kJointCount> servos_{};
  std::array<double, sdh2::kJointCount> torques_{};
  std::array<int, sdh2::kJointCount> motor_link_{};  // multibody link each joint drives
  Eigen::Isometry3d hand_from_base_ = Eigen::Isometry3d::Identity();  // palm COM frame
  std::vector<Eigen::Vector3d> com_in_link_;                          // per model link
};

}  // namespace ecvgrasp::internal
