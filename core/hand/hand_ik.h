// SPDX-License-Identifier: MIT
// Inverse kinematics of the whole hand: palm pose, base rotation and finger joints that put
// the fingertips on given points, for the two-finger (parallel) and three-finger modes; and,
// on top of it, the hand pose of a grasp from its contacts and approach direction (fingertips
// `tip_depth` past the contacts, a pre-shape opened beyond them).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ostream>
#include <vector>

#include "core/common/options.h"
#include "core/hand/sdh2.h"

namespace ecvgrasp {

enum class FingerMode { kTwoFinger = 2, kThreeFinger = 3 };

struct HandIkOptions {
  // Three-finger mode: hand yaw about the approach sampled in this many steps over 360 deg
  // (the palm pose that puts the three tips in the three finger planes is a one-parameter
  // family; the yaw picks the member).
  int yaw_steps = 360;
  // Yaws tried, best closing-direction agreement first, before giving up.
  int max_yaw_candidates = 48;
  // Two-finger mode: palm offsets along the closing direction tried around the symmetric
  // placement, in this many steps over +-offset_range.
  int offset_steps = 25;
  double offset_range = 0.06;  // m
  // Palm stand-offs along the approach tried when the nominal one (distal links parallel
  // to the approach) fails, over the range where every tip is within reach.
  int standoff_steps = 80;

  template <class V>
  void Visit(V&& v) {
    v("ik_yaw_steps", yaw_steps, "steps over 360 deg of hand yaw (three-finger IK); in [4, 3600]");
    v("ik_max_yaw_candidates", max_yaw_candidates,
      "yaws tried before a grasp is unreachable; in [1, ik_yaw_steps]");
    v("ik_offset_steps", offset_steps, "palm offsets tried (two-finger IK); in [1, 1000]");
    v("ik_offset_range", offset_range, "m: +- range of palm offsets (two-finger IK); in [0, 0.2)");
    v("ik_standoff_steps", standoff_steps,
      "palm stand-offs tried along the approach; in [2, 1000]");
  }
  void Check(const char* stage) const;  // throws InputError("--set", "<stage>.<field>", ...)
};

// Fingertip targets (the end of each distal link on its axis), world frame.
//  kTwoFinger: tips[0] the thumb's; tips[1] the point between fingers 1 and 3, which run at
//    base rotation 0 with equal joints, straddling it +-33 mm along hand y.
//  kThreeFinger: tips[0], tips[1], tips[2] for fingers 1, 2 (thumb), 3.
// push[i] (same order, any length): the direction finger i should close in; among the
// solutions the one whose closing directions agree best is taken. Zero vectors: no preference.
struct FingertipTargets {
  FingerMode mode = FingerMode::kThreeFinger;
  std::vector<Eigen::Vector3d> tips;
  std::vector<Eigen::Vector3d> push;
  Eigen::Vector3d approach = Eigen::Vector3d::UnitZ();  // hand +z in the world (unit)
};

struct HandIkSolution {
  bool reachable = false;
  Eigen::Isometry3d world_from_hand = Eigen::Isometry3d::Identity();
  JointVector q = JointVector::Zero();  // within the joint limits
  // Selection cost: sum over fingers of (1 - cos) of closing direction vs push, plus the
  // squared tilt of each distal link from the approach (rad^2).
  double cost = 0;
};

// Solves for the palm pose and the joints; fingertips then match the targets to rounding
// (tested to 0.1 mm). reachable = false when no pose within the joint limits reaches them.
HandIkSolution SolveFingertips(const HandModel& model, const FingertipTargets& targets,
                               const HandIkOptions& options);

// ---- Grasps: contacts to hand pose ----

struct GraspIkOptions {
  double tip_depth = 0.02;         // m: fingertips this far past the contacts (the paper: 2 cm)
  double preshape_opening = 0.02;  // m: each fingertip opened this much beyond its contact
  HandIkOptions ik;

  template <class V>
  void Visit(V&& v) {
    v("tip_depth", tip_depth, "m: fingertips past the contacts along the approach; in [0, 0.1)");
    v("preshape_opening", preshape_opening,
      "m: pre-shape opening beyond each contact; in [0, 0.1)");
    ik.Visit(v);
  }
  void Check(const char* stage) const;
};

struct GraspContactPoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // m, world
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, the direction the finger pushes
};

struct GraspHandPose {
  bool reachable = false;
  Eigen::Isometry3d world_from_hand = Eigen::Isometry3d::Identity();
  JointVector contact_q = JointVector::Zero();  // fingertips at the contacts
  JointVector preshape = JointVector::Zero();   // opened beyond them (what trials start from)
  double opening = 0;  // m actually used for the pre-shape (halved while out of reach)
  // finger_of_contact[i]: the finger touching contact i: 1-3, or 13 for fingers 1 and 3
  // together (two-finger mode).
  std::vector<int> finger_of_contact;
};
std::ostream& operator<<(std::ostream& os, const GraspHandPose& p);

// Two-finger mode takes 2 contacts (thumb on one, fingers 1 and 3 on the other, both ways
// tried), three-finger mode 3 (every assignment of fingers tried). The approach is the
// hand's +z. Unreachable grasps still get a pose (the nominal palm placement, joints clamped)
// so they can be shown and counted.
GraspHandPose SolveGraspPose(const HandModel& model, FingerMode mode,
                             const std::vector<GraspContactPoint>& contacts,
                             const Eigen::Vector3d& approach, const GraspIkOptions& options);

}  // namespace ecvgrasp
