// SPDX-License-Identifier: MIT
// Internal to core/sim (and its tests): the phases of one trial as steps that a test can
// drive one by one, e.g. to raise a held object's mass until it slips.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <map>
#include <string>

#include "core/sim/bullet_world.h"
#include "core/sim/hand_body.h"
#include "core/sim/scene_bodies.h"
#include "core/sim/trial.h"

namespace ecvgrasp::internal {

// A trial that ends early says why; Trial::Run turns it into the result.
struct TrialStop {
  TrialOutcome outcome;
  std::string detail;
};

// Hand-object contact points (nearer than kTouchDistance) per object.
struct ObjectContacts {
  std::map<int, std::array<bool, sdh2::kFingerCount>> fingers;  // object -> fingers touching
  std::map<int, double> normal_force;  // object -> sum of normal forces from the hand (N)
  std::map<int, int> pad_points;       // object -> points on rubber pads
  std::map<int, int> plastic_points;   // object -> points on plastic hand parts
};
// Bullet keeps points up to its breaking threshold (mm apart) in its manifolds; nearer than
// this counts as touching (m).
inline constexpr double kTouchDistance = 5e-4;
ObjectContacts HandObjectContacts(BulletWorld& world, const HandBody& hand,
                                  const SceneBodies& bodies);

class Trial {
 public:
  Trial(const SimSceneModel& scene, const HandModel& hand, const SimOptions& options,
        const Eigen::Isometry3d& world_from_hand, const JointVector& q_start, FingerMode mode);

  // The whole protocol (trial.h); never throws TrialStop.
  TrialResult Run();
  TrialFrames TakeFrames() { return std::move(frames_); }

  // The phases; each throws TrialStop when the trial ends early.
  void CheckStartCollision();
  int Close(TrialResult& r);  // returns the grasped object
  void Lift(int object, TrialResult& r);
  void Hold(int object, double seconds, TrialResult& r);
  // One step with the palm at `palm_pose_after` at its end, moving at `palm_velocity`.
  void Step(TrialPhase phase, const Eigen::Isometry3d& palm_pose_after,
            const Eigen::Vector3d& palm_velocity);
  // The servos for the coming step (advance: closing references move on).
  void UpdateServos(bool advance);

  BulletWorld& world() { return world_; }
  HandBody& hand() { return hand_; }
  const SceneBodies& bodies() const { return bodies_; }
  const Eigen::Isometry3d& lifted_pose() const { return lifted_pose_; }

 private:
  void CheckState() const;
  void Record(TrialPhase phase, bool force = false);

  const SimOptions& options_;
  FingerMode mode_;
  const SimSceneModel& scene_;
  BulletWorld world_;
  SceneBodies bodies_;
  HandBody hand_;
  Eigen::Isometry3d start_pose_;
  JointVector start_q_;
  JointVector reference_;  // servo references of the closing joints
  Eigen::Isometry3d lifted_pose_ = Eigen::Isometry3d::Identity();
  double rotation_target_ = 0;
  long step_budget_ = 0;
  TrialFrames frames_;
};

}  // namespace ecvgrasp::internal
