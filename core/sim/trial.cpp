// SPDX-License-Identifier: MIT
#include "core/sim/trial.h"

#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>

#include "core/common/units.h"
#include "core/sim/trial_internal.h"

namespace ecvgrasp {

const char* ToString(TrialOutcome o) {
  switch (o) {
    case TrialOutcome::kNoSlip:
      return "no_slip";
    case TrialOutcome::kLowSlip:
      return "low_slip";
    case TrialOutcome::kHighSlip:
      return "high_slip";
    case TrialOutcome::kDrop:
      return "drop";
    case TrialOutcome::kMiss:
      return "miss";
    case TrialOutcome::kCollision:
      return "collision";
    case TrialOutcome::kUnreachable:
      return "unreachable";
    case TrialOutcome::kSimFailure:
      return "sim_failure";
  }
  return "?";
}

const char* VisGraBName(TrialOutcome o, const std::string& detail) {
  switch (o) {
    case TrialOutcome::kNoSlip:
    case TrialOutcome::kLowSlip:
      return "Success";
    case TrialOutcome::kHighSlip:
      return "ObjectSlipped";
    case TrialOutcome::kDrop:
      return "ObjectDropped";
    case TrialOutcome::kMiss:
      return "ObjectMissed";
    case TrialOutcome::kCollision:
      return "CollisionInitially";
    case TrialOutcome::kUnreachable:
      return "InvKinFailure";
    case TrialOutcome::kSimFailure:
      return detail.rfind("step budget", 0) == 0 ? "TimeOut" : "SimulationFailure";
  }
  return "?";
}

bool IsSuccess(TrialOutcome o) { return o == TrialOutcome::kNoSlip || o == TrialOutcome::kLowSlip; }

TrialOutcome OutcomeOfLift(double q) {
  if (q >= 0.9) return TrialOutcome::kNoSlip;
  if (q >= 0.5) return TrialOutcome::kLowSlip;
  if (q >= 0.2) return TrialOutcome::kHighSlip;
  return TrialOutcome::kDrop;
}

bool TrialResult::operator==(const TrialResult& o) const {
  return grasp_id == o.grasp_id && type == o.type && fingers == o.fingers && outcome == o.outcome &&
         q_lift == o.q_lift && sim_seconds == o.sim_seconds && object == o.object &&
         palm_displacement == o.palm_displacement && object_displacement == o.object_displacement &&
         fingers_in_contact == o.fingers_in_contact && grip_force == o.grip_force &&
         hold_drift == o.hold_drift && detail == o.detail;
}

std::ostream& operator<<(std::ostream& os, const TrialResult& r) {
  os << "Trial{grasp " << r.grasp_id << " " << r.type << " " << r.fingers
     << "f: " << ToString(r.outcome) << " q_lift=" << r.q_lift << " t=" << r.sim_seconds
     << "s object=" << r.object << " contacts=" << r.fingers_in_contact << " grip=" << r.grip_force
     << "N drift=" << r.hold_drift * 1000 << "mm";
  if (!r.detail.empty()) os << " (" << r.detail << ")";
  return os << "}";
}

namespace internal {

namespace {

int CountFingers(const std::array<bool, sdh2::kFingerCount>& f) {
  return static_cast<int>(std::count(f.begin(), f.end(), true));
}

// Closest distance between one hand collider and a body at the start pose (m), found by a
// pair test (Bullet does not pair the kinematic palm with the static table by itself).
struct ClosestPoint : btCollisionWorld::ContactResultCallback {
  double distance = SIMD_INFINITY;
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int,
                           const btCollisionObjectWrapper*, int, int) override {
    distance = std::min<double>(distance, cp.getDistance());
    return 0;
  }
};

bool Finite(const btVector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// Minimum-jerk profile s(u), u in [0, 1]: zero speed and acceleration at both ends.
double MinimumJerk(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10 - 15 * u + 6 * u * u);
}

}  // namespace

ObjectContacts HandObjectContacts(BulletWorld& world, const HandBody& hand,
                                  const SceneBodies& bodies) {
  ObjectContacts out;
  btDispatcher* d = world.world().getDispatcher();
  const double dt = world.options().time_step;
  for (int m = 0; m < d->getNumManifolds(); ++m) {
    const btPersistentManifold* pm = d->getManifoldByIndexInternal(m);
    const btCollisionObject* a = pm->getBody0();
    const btCollisionObject* b = pm->getBody1();
    int link = hand.LinkOf(a), object = bodies.ObjectIndex(b);
    bool hand_is_body0 = true;
    if (link < 0) {
      link = hand.LinkOf(b);
      object = bodies.ObjectIndex(a);
      hand_is_body0 = false;
    }
    if (link < 0 || object < 0) continue;
    const int finger = hand.FingerOf(link);
    const auto* compound =
        static_cast<const btCompoundShape*>(hand.colliders()[link]->getCollisionShape());
    for (int p = 0; p < pm->getNumContacts(); ++p) {
      const btManifoldPoint& pt = pm->getContactPoint(p);
      if (pt.getDistance() > kTouchDistance) continue;
      auto& touched = out.fingers[object];
      if (finger > 0) touched[finger - 1] = true;
      out.normal_force[object] += pt.getAppliedImpulse() / dt;
      // The hand's leaf shape: the compound child the point lies on.
      const int child = hand_is_body0 ? pt.m_index0 : pt.m_index1;
      const ShapeMaterial* m =
          child >= 0 && child < compound->getNumChildShapes()
              ? static_cast<const ShapeMaterial*>(compound->getChildShape(child)->getUserPointer())
              : nullptr;
      if (m && m->material == Material::kFingertip) {
        ++out.pad_points[object];
      } else {
        ++out.plastic_points[object];
      }
    }
  }
  return out;
}

Trial::Trial(const SimSceneModel& scene, const HandModel& hand, const SimOptions& options,
             const Eigen::Isometry3d& world_from_hand, const JointVector& q_start, FingerMode mode)
    : options_(options),
      mode_(mode),
      scene_(scene),
      world_(options),
      bodies_(internal::AddSceneBodies(world_, scene)),
      hand_(world_, hand, world_from_hand, q_start),
      start_pose_(world_from_hand),
      start_q_(q_start),
      reference_(q_start),
      rotation_target_(q_start[sdh2::kBaseRotation]) {
  frames_.frame_rate = options.frame_rate;
  frames_.joint_count = sdh2::kJointCount;
  for (const LinkSpec& l : hand.links) frames_.body_names.push_back(l.name);
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    frames_.body_names.push_back(fmt::format("object:{}:{}", i, scene.objects[i].name));
  }
  const double nominal = options.close_timeout + options.lift_time + options.hold_time;
  step_budget_ = static_cast<long>(options.step_budget_factor * nominal / options.time_step) + 1;
  Record(TrialPhase::kStart);
}

TrialResult Trial::Run() {
  TrialResult r;
  try {
    CheckStartCollision();
    const int object = Close(r);
    Lift(object, r);
    Hold(object, options_.hold_time, r);
    r.outcome = OutcomeOfLift(r.q_lift);
    Record(TrialPhase::kEnd, /*force=*/true);
  } catch (const TrialStop& stop) {
    r.outcome = stop.outcome;
    r.detail = stop.detail;
    if (stop.outcome != TrialOutcome::kNoSlip) r.q_lift = 0;
    Record(TrialPhase::kEnd, /*force=*/true);
  }
  r.sim_seconds = world_.time();
  return r;
}

void Trial::CheckStartCollision() {
  btMultiBodyDynamicsWorld& w = world_.world();
  std::vector<std::pair<btCollisionObject*, std::string>> others = {{bodies_.table, "table"}};
  for (size_t i = 0; i < bodies_.objects.size(); ++i) {
    others.emplace_back(bodies_.objects[i],
                        "object " + std::to_string(i) + " (" + scene_.objects[i].name + ")");
  }
  for (size_t link = 0; link < hand_.colliders().size(); ++link) {
    for (const auto& [body, name] : others) {
      ClosestPoint closest;
      w.contactPairTest(hand_.colliders()[link], body, closest);
      if (closest.distance < options_.start_clearance ||
          (options_.start_clearance == 0 && closest.distance <= 0)) {
        throw TrialStop{TrialOutcome::kCollision,
                        fmt::format("{} vs {} at the start ({:.1f} mm)",
                                    hand_.model().links[link].name, name, closest.distance * 1000)};
      }
    }
  }
}

// The servos for the coming step. Finger joints: a reference that advances at the closing
// speed but never leads the joint by more than `grip_lead` (so a blocked finger pushes with
// K x lead = its grip torque, share x maximum torque), frozen once the grasp is stable (the
// spring then gives the held object its restoring stiffness). Unless curling, each distal
// joint instead keeps its link parallel to the approach (reference -q_proximal: SDHLibrary's
// parallel grip, the pads meet the surface squarely).
// The base rotation holds its pre-shape angle.
void Trial::UpdateServos(bool advance) {
  const HandModel& model = hand_.model();
  const JointVector q = hand_.JointAngles();
  const double lead = kDegToRad * options_.grip_lead_deg;
  const double dt = options_.time_step;
  auto servo = [&](int j, double reference, double torque) {
    const double k = torque / lead;
    hand_.SetServo(j, {reference, k, k * options_.servo_damping_time, torque});
  };
  servo(sdh2::kBaseRotation, rotation_target_, model.joints[sdh2::kBaseRotation].max_torque);
  for (const FingerSpec& f : model.fingers) {
    const double share =
        mode_ == FingerMode::kTwoFinger && f.number != 2 ? options_.two_finger_torque_share : 1.0;
    std::vector<int> closing = {f.proximal_joint};
    if (options_.curl_distal) closing.push_back(f.distal_joint);
    for (int j : closing) {
      double& ref = reference_[j];
      if (advance) {
        ref = std::min({ref + options_.close_speed_fraction * model.joints[j].max_speed * dt,
                        q[j] + lead, model.joints[j].upper});
      }
      servo(j, ref, share * model.joints[j].max_torque);
    }
    if (!options_.curl_distal) {
      servo(f.distal_joint, -q[f.proximal_joint], share * model.joints[f.distal_joint].max_torque);
    }
  }
  hand_.ApplyServoTorques();
}

// Closes until stable; returns the grasped object.
int Trial::Close(TrialResult& r) {
  const double stall_speed = kDegToRad * options_.stall_speed_deg;
  double stalled_for = 0;
  while (true) {
    UpdateServos(/*advance=*/true);
    Step(TrialPhase::kClose, start_pose_, Eigen::Vector3d::Zero());
    const JointVector v = hand_.JointSpeeds();
    bool all_stalled = true;
    for (const FingerSpec& f : hand_.model().fingers) {
      if (std::abs(v[f.proximal_joint]) >= stall_speed) all_stalled = false;
      if (options_.curl_distal && std::abs(v[f.distal_joint]) >= stall_speed) all_stalled = false;
    }
    stalled_for = all_stalled ? stalled_for + options_.time_step : 0;
    const bool timeout = world_.time() >= options_.close_timeout;
    if (stalled_for < options_.stall_time && !timeout) continue;
    // Stalled (or out of time): stable if two fingers hold one object.
    const ObjectContacts contacts = HandObjectContacts(world_, hand_, bodies_);
    int best = -1, best_fingers = 0;
    double best_force = 0;
    for (const auto& [object, fingers] : contacts.fingers) {
      const int n = CountFingers(fingers);
      const double force = contacts.normal_force.at(object);
      if (n > best_fingers || (n == best_fingers && force > best_force)) {
        best = object;
        best_fingers = n;
        best_force = force;
      }
    }
    r.object = best;
    r.fingers_in_contact = best_fingers;
    r.grip_force = best_force;
    if (best_fingers >= 2) return best;
    throw TrialStop{
        TrialOutcome::kMiss,
        timeout ? "no stable grasp within the closing time"
                : fmt::format("fingers stalled with {} finger(s) on an object", best_fingers)};
  }
}

void Trial::Lift(int object, TrialResult& r) {
  const Eigen::Vector3d palm0 = hand_.WorldFromHand().translation();
  const Eigen::Vector3d object0 = bodies_.WorldFromObject(object).translation();
  const long steps = std::max(1L, std::lround(options_.lift_time / options_.time_step));
  const double dt = options_.time_step;
  for (long s = 1; s <= steps; ++s) {
    Eigen::Isometry3d pose = start_pose_;
    const double z = options_.lift_height * MinimumJerk(double(s) / steps);
    const double z_before = options_.lift_height * MinimumJerk(double(s - 1) / steps);
    pose.translation().z() += z;
    UpdateServos(/*advance=*/false);
    Step(TrialPhase::kLift, pose, Eigen::Vector3d(0, 0, (z - z_before) / dt));
  }
  lifted_pose_ = start_pose_;
  lifted_pose_.translation().z() += options_.lift_height;
  r.palm_displacement = hand_.WorldFromHand().translation() - palm0;
  r.object_displacement = bodies_.WorldFromObject(object).translation() - object0;
  const double h = r.palm_displacement.norm();
  r.q_lift = std::clamp(1.0 - (r.palm_displacement - r.object_displacement).norm() / h, 0.0, 1.0);
}

void Trial::Hold(int object, double seconds, TrialResult& r) {
  const Eigen::Vector3d before =
      hand_.WorldFromHand().inverse() * bodies_.WorldFromObject(object).translation();
  const long steps = std::lround(seconds / options_.time_step);
  for (long s = 0; s < steps; ++s) {
    UpdateServos(/*advance=*/false);
    Step(TrialPhase::kHold, lifted_pose_, Eigen::Vector3d::Zero());
  }
  const Eigen::Vector3d after =
      hand_.WorldFromHand().inverse() * bodies_.WorldFromObject(object).translation();
  r.hold_drift = (after - before).norm();
}

void Trial::Step(TrialPhase phase, const Eigen::Isometry3d& palm_pose_after,
                 const Eigen::Vector3d& palm_velocity) {
  if (world_.steps() >= step_budget_) {
    throw TrialStop{TrialOutcome::kSimFailure,
                    fmt::format("step budget of {} steps exceeded", step_budget_)};
  }
  hand_.DrivePalm(palm_pose_after, palm_velocity);
  world_.Step();
  CheckState();
  Record(phase);
}

void Trial::CheckState() const {
  for (size_t i = 0; i < bodies_.objects.size(); ++i) {
    const btRigidBody* b = bodies_.objects[i];
    const btVector3 v = b->getLinearVelocity(), w = b->getAngularVelocity();
    if (!Finite(b->getWorldTransform().getOrigin()) || !Finite(v) || !Finite(w)) {
      throw TrialStop{TrialOutcome::kSimFailure, fmt::format("nan in object {}", i)};
    }
    if (v.length() > options_.max_linear_speed || w.length() > options_.max_angular_speed) {
      throw TrialStop{
          TrialOutcome::kSimFailure,
          fmt::format("runaway object {} ({:.3g} m/s, {:.3g} rad/s)", i, v.length(), w.length())};
    }
  }
  const JointVector q = hand_.JointAngles(), qd = hand_.JointSpeeds();
  for (int j = 0; j < sdh2::kJointCount; ++j) {
    if (!std::isfinite(q[j]) || !std::isfinite(qd[j])) {
      throw TrialStop{TrialOutcome::kSimFailure, fmt::format("nan in joint {}", j)};
    }
    if (std::abs(qd[j]) > options_.max_angular_speed) {
      throw TrialStop{TrialOutcome::kSimFailure,
                      fmt::format("runaway joint {} ({:.3g} rad/s)", j, qd[j])};
    }
  }
}

void Trial::Record(TrialPhase phase, bool force) {
  const double t = world_.time();
  const double next = frames_.frames.size() / options_.frame_rate;
  if (!force && t + 0.5 * options_.time_step < next) return;
  if (force && !frames_.frames.empty() && frames_.frames.back().time == float(t)) return;
  Frame f;
  f.time = static_cast<float>(t);
  f.phase = phase;
  const JointVector q = hand_.JointAngles();
  for (int j = 0; j < sdh2::kJointCount; ++j) f.joints.push_back(static_cast<float>(q[j]));
  auto add = [&](const Eigen::Isometry3d& p) {
    BodyPose b;
    b.position = p.translation().cast<float>();
    b.orientation = Eigen::Quaterniond(p.rotation()).cast<float>();
    f.poses.push_back(b);
  };
  for (size_t l = 0; l < hand_.model().links.size(); ++l) add(hand_.WorldFromLink(l));
  for (size_t i = 0; i < bodies_.objects.size(); ++i) add(bodies_.WorldFromObject(i));
  frames_.frames.push_back(std::move(f));
}

}  // namespace internal

TrialRun RunTrial(const SimSceneModel& scene, const HandModel& hand, const TrialGrasp& grasp,
                  const SimOptions& options) {
  TrialRun run;
  TrialResult& r = run.result;
  r.grasp_id = grasp.id;
  r.type = grasp.type;
  r.fingers = grasp.fingers;
  const FingerMode mode = grasp.fingers == 3 ? FingerMode::kThreeFinger : FingerMode::kTwoFinger;

  // Pose and pre-shape: given, from IK on the contacts, or the mode's open hand.
  Eigen::Isometry3d world_from_hand = grasp.world_from_hand;
  JointVector preshape = JointVector::Zero();
  if (!grasp.reachable) {
    r.outcome = TrialOutcome::kUnreachable;
    r.detail = "marked unreachable by the planner";
    return run;
  }
  if (grasp.preshape) {
    preshape = *grasp.preshape;
    if (!hand.WithinLimits(preshape, 1e-6)) {
      r.outcome = TrialOutcome::kUnreachable;
      r.detail = "pre-shape outside the joint limits";
      return run;
    }
  } else if (!grasp.contacts.empty()) {
    const GraspHandPose pose = SolveGraspPose(
        hand, mode, grasp.contacts, grasp.world_from_hand.linear().col(2), GraspIkOptions{});
    if (!pose.reachable) {
      r.outcome = TrialOutcome::kUnreachable;
      r.detail = "no hand pose reaches the contacts";
      return run;
    }
    world_from_hand = pose.world_from_hand;
    preshape = pose.preshape;
  } else {
    preshape[sdh2::kBaseRotation] = mode == FingerMode::kThreeFinger ? kDegToRad * 60.0 : 0.0;
  }
  JointVector q_start = preshape;
  for (const FingerSpec& f : hand.fingers) {
    q_start[f.proximal_joint] -= kDegToRad * options.open_extra_deg;
  }
  q_start = hand.Clamp(q_start);

  try {
    internal::Trial trial(scene, hand, options, world_from_hand, q_start, mode);
    run.result = trial.Run();
    run.result.grasp_id = grasp.id;
    run.result.type = grasp.type;
    run.result.fingers = grasp.fingers;
    run.frames = trial.TakeFrames();
  } catch (const std::exception& e) {
    r.outcome = TrialOutcome::kSimFailure;
    r.detail = std::string("error: ") + e.what();
  }
  return run;
}

}  // namespace ecvgrasp
