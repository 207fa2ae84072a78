// SPDX-License-Identifier: MIT
// One grasp trial in Bullet with the SDH-2, after the paper (DESIGN section 8; no arm, the
// hand moves freely):
//
//  1. The scene's table and objects with their true geometry, mass and friction; the hand at
//     the grasp's pose with its pre-shape (proximal joints opened `open_extra_deg` further).
//     No pre-shape but contacts: the pose and pre-shape come from core/hand's grasp IK; if it
//     fails, the pre-shape is outside the joint limits or the planner marked the grasp
//     unreachable: `unreachable`. Neither: the open hand of the grasp's mode (fingers
//     straight, base rotation 0 for two fingers, 60 deg for three).
//  2. Any hand part touching the table or an object at the start pose: `collision`.
//  3. Close: every finger joint at `close_speed_fraction` of its maximum speed, torque-limited
//     (motor impulse = torque x step), the base rotation held. Stable when every finger joint
//     has stalled for `stall_time` with at least two fingers touching one object; stalled
//     without that, or no stable grasp within `close_timeout`: `miss` (q_lift = 0).
//  4. Lift the palm `lift_height` along world +z in `lift_time` (minimum-jerk profile), the
//     fingers still squeezing. h and o: displacements of the palm frame and of the grasped
//     object's own frame over the lift; q_lift = clamp(1 - |h - o| / |h|, 0, 1).
//     no_slip >= 0.9, low_slip [0.5, 0.9), high_slip [0.2, 0.5), drop < 0.2.
//     Success = no_slip or low_slip.
//  5. Hold `hold_time` at the top (recorded; the object's drift relative to the palm is
//     reported, it does not change q_lift).
//  6. NaN, runaway speeds or a step budget exceeded: `sim_failure`, never a crash.
//
// Outcomes and VisGraB's names (the benchmark the paper published, RobWorkSim's GraspTask
// status codes), for comparing with its result files:
//
//   ecvgrasp      VisGraB              note
//   no_slip       Success              q_lift >= 0.9
//   low_slip      Success              0.5 <= q_lift < 0.9 (VisGraB keeps q_lift beside it)
//   high_slip     ObjectSlipped        0.2 <= q_lift < 0.5
//   drop          ObjectDropped        q_lift < 0.2
//   miss          ObjectMissed         no stable grasp before the lift
//   collision     CollisionInitially   hand in contact at the start pose
//   unreachable   InvKinFailure        IK failed / pre-shape outside the joint limits
//   sim_failure   SimulationFailure    NaN or runaway (detail "nan ...", "runaway ...")
//                 TimeOut              step budget exceeded (detail "step budget ...")
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "core/hand/hand_ik.h"
#include "core/hand/sdh2.h"
#include "core/sim/frames.h"
#include "core/sim/scene_physics.h"
#include "core/sim/sim_options.h"

namespace ecvgrasp {

enum class TrialOutcome {
  kNoSlip,
  kLowSlip,
  kHighSlip,
  kDrop,
  kMiss,
  kCollision,
  kUnreachable,
  kSimFailure,
};
inline constexpr int kTrialOutcomeCount = 8;
const char* ToString(TrialOutcome o);  // "no_slip", ... as in trials.csv
const char* VisGraBName(TrialOutcome o, const std::string& detail);  // table above
bool IsSuccess(TrialOutcome o);                                      // no_slip or low_slip
// The class of a lift result (q_lift in [0, 1]).
TrialOutcome OutcomeOfLift(double q_lift);

// What a trial needs of a grasp (DESIGN section 7's grasp file, ours or another planner's).
struct TrialGrasp {
  int id = 0;
  std::string type;  // e.g. "s3EGA1"; any label
  int fingers = 2;   // 2 or 3
  Eigen::Isometry3d world_from_hand = Eigen::Isometry3d::Identity();
  std::optional<JointVector> preshape;      // rad, sdh2::Joint order
  std::vector<GraspContactPoint> contacts;  // world; used for IK when there is no pre-shape
  bool reachable = true;  // false: the planner marked it unreachable (no trial is run)
};

struct TrialResult {
  int grasp_id = 0;
  std::string type;
  int fingers = 2;
  TrialOutcome outcome = TrialOutcome::kMiss;
  double q_lift = 0;       // [0, 1]; 0 unless lifted
  double sim_seconds = 0;  // simulated time of the trial
  int object = -1;         // index of the grasped object in the scene, -1 none
  Eigen::Vector3d palm_displacement = Eigen::Vector3d::Zero();    // h, m, world
  Eigen::Vector3d object_displacement = Eigen::Vector3d::Zero();  // o, m, world
  int fingers_in_contact = 0;  // with the grasped object when the closing ended
  double grip_force = 0;       // N: sum of contact normal forces on it at that moment
  double hold_drift = 0;       // m: object origin's motion in the palm frame during the hold
  std::string detail;          // why (collision pair, failure cause), empty when plain

  bool success() const { return IsSuccess(outcome); }
  bool operator==(const TrialResult& o) const;
};
std::ostream& operator<<(std::ostream& os, const TrialResult& r);

struct TrialRun {
  TrialResult result;
  TrialFrames frames;
};

// Runs one trial; never throws for physics trouble (that is `sim_failure`). The scene model
// and hand model are read-only and may be shared by trials running in parallel.
TrialRun RunTrial(const SimSceneModel& scene, const HandModel& hand, const TrialGrasp& grasp,
                  const SimOptions& options);

}  // namespace ecvgrasp
