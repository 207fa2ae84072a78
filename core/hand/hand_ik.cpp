// SPDX-License-Identifier: MIT
// Three-finger geometry used below: every finger moves in a vertical plane (containing hand
// z) through its base axis along its closing direction. Seen along the approach, the thumb's
// plane is the hand's x axis and the planes of fingers 1 and 3 are its mirror images at
// +-rotation, so all three meet on the x axis. For a hand yaw psi, requiring the thumb tip on
// y = 0 and tips 1 and 3 on their finger lines gives the base rotation and the palm offset
// in closed form; psi itself is free (a one-parameter family) and is chosen by how well the
// closing directions agree with the requested pushes. The stand-off along the approach is
// chosen so the distal links are as parallel to the approach as the reach allows.
#include "core/hand/hand_ik.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/hand/kinematics.h"

namespace ecvgrasp {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kInf = std::numeric_limits<double>::infinity();

Vector3d ProjectOnPlane(const Vector3d& v, const Vector3d& a) { return v - v.dot(a) * a; }

// Per finger (index = number - 1) world tip targets and push directions.
struct FingerTargets {
  std::array<Vector3d, 3> tip;
  std::array<Vector3d, 3> push;  // unit in the palm plane, or zero
};

// A palm orientation and in-plane placement; the stand-off along the approach is solved.
struct PalmCandidate {
  Matrix3d world_from_hand_rotation = Matrix3d::Identity();
  Vector3d origin_in_plane = Vector3d::Zero();  // world, the palm origin at stand-off 0
  double rotation = 0;                          // base rotation q[0]
  double alignment = 0;                         // sum of (1 - cos) closing vs push
};

struct FingerSolve {
  bool ok = false;
  double proximal = 0, distal = 0;
};

// Best posture (distal most parallel to the approach) of one finger reaching (u, v).
FingerSolve SolveFinger(const HandModel& model, double u, double v) {
  std::array<PlanarFingerSolution, 2> s;
  const int n = SolvePlanarFinger(model, u, v, s);
  FingerSolve best;
  double best_tilt = kInf;
  for (int i = 0; i < n; ++i) {
    const double tilt = std::abs(s[i].proximal + s[i].distal);
    if (tilt < best_tilt) {
      best_tilt = tilt;
      best = {true, s[i].proximal, s[i].distal};
    }
  }
  return best;
}

// Tip targets in knuckle coordinates for a candidate at stand-off 0: (u, w, z) with w the
// out-of-plane residual and z the height above the palm surface at stand-off 0.
std::array<Vector3d, 3> KnuckleTargets(const HandModel& model, const PalmCandidate& c,
                                       const FingerTargets& t) {
  std::array<Vector3d, 3> k;
  for (int f = 0; f < 3; ++f) {
    const Vector3d in_hand =
        c.world_from_hand_rotation.transpose() * (t.tip[f] - c.origin_in_plane);
    k[f] = HandFromKnuckle(model, f + 1, c.rotation).inverse() * in_hand;
  }
  return k;
}

// Solves the stand-off and the finger joints for a candidate. Returns cost (kInf if not
// reachable) and fills `out`.
double SolveStandoff(const HandModel& model, const PalmCandidate& c, const FingerTargets& t,
                     const HandIkOptions& options, HandIkSolution& out) {
  const std::array<Vector3d, 3> k = KnuckleTargets(model, c, t);
  const double l1 = model.proximal_length, l2 = model.distal_length;
  const double h = model.proximal_axis_height;
  for (const Vector3d& kf : k) {
    if (std::abs(kf.y()) > 1e-7) return kInf;  // not in the finger's plane (degenerate input)
  }
  auto evaluate = [&](double standoff, JointVector& q) {
    double cost = 0;
    for (int f = 0; f < 3; ++f) {
      const FingerSolve s = SolveFinger(model, k[f].x(), k[f].z() - standoff - h);
      if (!s.ok) return kInf;
      const FingerSpec& spec = model.fingers[f];
      q[spec.proximal_joint] = s.proximal;
      q[spec.distal_joint] = s.distal;
      cost += (s.proximal + s.distal) * (s.proximal + s.distal);
    }
    return cost;
  };
  // Nominal: each finger's stand-off with its distal link parallel to the approach, averaged.
  double sum = 0;
  int n = 0;
  for (const Vector3d& kf : k) {
    if (std::abs(kf.x()) <= l1) {
      sum += kf.z() - h - (std::sqrt(l1 * l1 - kf.x() * kf.x()) + l2);
      ++n;
    }
  }
  JointVector q = JointVector::Zero();
  q[sdh2::kBaseRotation] = c.rotation;
  double best_cost = kInf, best_standoff = 0;
  JointVector best_q = q;
  if (n > 0) {
    const double s = sum / n;
    const double cost = evaluate(s, q);
    if (cost < kInf) {
      best_cost = cost;
      best_standoff = s;
      best_q = q;
    }
  }
  if (best_cost == kInf) {
    double lo = -kInf, hi = kInf;
    for (const Vector3d& kf : k) {
      lo = std::max(lo, kf.z() - h - (l1 + l2));
      hi = std::min(hi, kf.z() - h + (l1 + l2));
    }
    const int steps = std::max(options.standoff_steps, 2);
    for (int i = 0; i < steps && lo <= hi; ++i) {
      const double s = lo + (hi - lo) * (i + 0.5) / steps;
      const double cost = evaluate(s, q);
      if (cost < best_cost) {
        best_cost = cost;
        best_standoff = s;
        best_q = q;
      }
    }
  }
  if (best_cost == kInf) return kInf;
  const Vector3d approach = c.world_from_hand_rotation.col(2);
  out.reachable = true;
  out.world_from_hand.linear() = c.world_from_hand_rotation;
  out.world_from_hand.translation() = c.origin_in_plane + best_standoff * approach;
  out.q = best_q;
  out.cost = best_cost + c.alignment;
  return out.cost;
}

Matrix3d RotationFromXZ(const Vector3d& x, const Vector3d& z) {
  Matrix3d r;
  r.col(0) = x;
  r.col(2) = z;
  r.col(1) = z.cross(x);
  return r;
}

double Alignment(const HandModel& model, const Matrix3d& world_from_hand_rotation, double rotation,
                 const FingerTargets& t) {
  double a = 0;
  for (int f = 0; f < 3; ++f) {
    if (t.push[f].isZero()) continue;
    a += 1 - (world_from_hand_rotation * ClosingDirection(model, f + 1, rotation)).dot(t.push[f]);
  }
  return a;
}

// Three-finger candidate for hand yaw psi (x axis = cos psi e1 + sin psi e2) and base
// rotation `rot`: the palm offset that puts the thumb tip on the x axis and tip 1 on finger
// 1's line. False unless tip 3 then lies on finger 3's line (to 1e-9 m).
bool CandidateAt(const HandModel& model, const FingerTargets& t, const Vector3d& a,
                 const Vector3d& e1, const Vector3d& e2, double psi, double rot, PalmCandidate& c) {
  if (rot < 0 || rot > kPi / 2) return false;
  const double sr = std::sin(rot), cr = std::cos(rot);
  if (sr < 1e-6) return false;  // parallel fingers: the two-finger mode's business
  const Vector3d x = std::cos(psi) * e1 + std::sin(psi) * e2;
  const Vector3d y = a.cross(x);
  std::array<Vector2d, 3> p;
  for (int f = 0; f < 3; ++f) p[f] = {t.tip[f].dot(x), t.tip[f].dot(y)};
  const Vector2d b1 = model.finger(1).base_xy;  // finger 3's base is its mirror image
  const double oy = p[1].y();
  const double p1y = p[0].y() - oy, p3y = p[2].y() - oy;
  // Finger 1's line: sin(rot) (p1x - ox - b1x) = cos(rot) (p1y - b1y); finger 3's mirrored.
  const double ox = p[0].x() - b1.x() - cr / sr * (p1y - b1.y());
  const double residual3 = sr * (p[2].x() - ox - b1.x()) + cr * (p3y + b1.y());
  if (std::abs(residual3) > 1e-9) return false;
  c.world_from_hand_rotation = RotationFromXZ(x, a);
  c.origin_in_plane = ox * x + oy * y;
  c.rotation = rot;
  c.alignment = Alignment(model, c.world_from_hand_rotation, rot, t);
  return true;
}

// Tips 1 and 3 on their lines need sin(rot) D.x = cos(rot) S.y in hand axes, with
// D = t1 - t3 and S = t1 + t3 - 2 t2 (2D, palm plane). Given the yaw this fixes the rotation;
// given the rotation it fixes the yaw up to a half turn. Sampling both covers the family
// even where it runs parallel to one of the two axes (symmetric targets: D.x = S.y = 0 for
// every rotation at one yaw).
void ThreeFingerCandidates(const HandModel& model, const FingerTargets& t, const Vector3d& a,
                           int steps, std::vector<PalmCandidate>& out) {
  const Vector3d e1 = a.unitOrthogonal(), e2 = a.cross(e1);
  std::array<Vector2d, 3> p;
  for (int f = 0; f < 3; ++f) p[f] = {t.tip[f].dot(e1), t.tip[f].dot(e2)};
  const Vector2d d = p[0] - p[2], s = p[0] + p[2] - 2 * p[1];
  PalmCandidate c;
  for (int i = 0; i < steps; ++i) {  // by yaw
    const double psi = 2 * kPi * i / steps;
    const Vector2d x(std::cos(psi), std::sin(psi)), y(-x.y(), x.x());
    const double A = d.dot(x), B = s.dot(y);
    if (std::hypot(A, B) < 1e-12) continue;
    double rot = std::atan2(B, A);
    if (rot < 0 || rot > kPi / 2) rot = std::atan2(-B, -A);
    if (CandidateAt(model, t, a, e1, e2, psi, std::clamp(rot, 0.0, kPi / 2), c)) out.push_back(c);
  }
  for (int i = 1; i <= steps / 4; ++i) {  // by rotation, same angular step
    const double rot = kPi / 2 * i / (steps / 4);
    // sin(rot) (d.x cos psi + d.y sin psi) = cos(rot) (-s.x sin psi + s.y cos psi)
    const double alpha = std::sin(rot) * d.x() - std::cos(rot) * s.y();
    const double beta = std::sin(rot) * d.y() + std::cos(rot) * s.x();
    if (std::hypot(alpha, beta) < 1e-12) continue;
    const double psi = std::atan2(-alpha, beta);
    for (double yaw : {psi, psi + kPi}) {
      if (CandidateAt(model, t, a, e1, e2, yaw, rot, c)) out.push_back(c);
    }
  }
}

HandIkSolution SolveThree(const HandModel& model, const std::vector<FingerTargets>& assignments,
                          const Vector3d& a, const HandIkOptions& options, int* chosen_assignment) {
  struct Ranked {
    double alignment;
    int assignment;
    PalmCandidate c;
  };
  std::vector<Ranked> ranked;
  const int steps = std::max(options.yaw_steps, 4);
  std::vector<PalmCandidate> candidates;
  for (size_t s = 0; s < assignments.size(); ++s) {
    candidates.clear();
    ThreeFingerCandidates(model, assignments[s], a, steps, candidates);
    for (const PalmCandidate& c : candidates) {
      ranked.push_back({c.alignment, static_cast<int>(s), c});
    }
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const Ranked& l, const Ranked& r) { return l.alignment < r.alignment; });
  HandIkSolution best;
  double best_cost = kInf;
  const int tries = std::min<int>(options.max_yaw_candidates, static_cast<int>(ranked.size()));
  for (int i = 0; i < tries; ++i) {
    HandIkSolution s;
    const double cost =
        SolveStandoff(model, ranked[i].c, assignments[ranked[i].assignment], options, s);
    if (cost < best_cost) {
      best_cost = cost;
      best = s;
      if (chosen_assignment) *chosen_assignment = ranked[i].assignment;
    }
    // Candidates are sorted by alignment and a candidate's cost is at least its alignment:
    // once the next alignment exceeds the best cost, nothing later can beat it.
    if (best.reachable && i + 1 < tries && ranked[i + 1].alignment >= best_cost) break;
  }
  if (!best.reachable && !ranked.empty()) {
    best.world_from_hand.linear() = ranked[0].c.world_from_hand_rotation;
    best.world_from_hand.translation() = ranked[0].c.origin_in_plane;
    best.q[sdh2::kBaseRotation] = ranked[0].c.rotation;
    if (chosen_assignment) *chosen_assignment = ranked[0].assignment;
  }
  return best;
}

// Two-finger targets: thumb tip `thumb`, fingers 1 and 3 straddling `fingers`.
HandIkSolution SolveTwo(const HandModel& model, const Vector3d& thumb, const Vector3d& fingers,
                        const Vector3d& thumb_push, const Vector3d& a,
                        const HandIkOptions& options) {
  Vector3d x = ProjectOnPlane(fingers - thumb, a);
  if (x.norm() < 1e-3) x = ProjectOnPlane(thumb_push, a);
  if (x.norm() < 1e-9) x = a.unitOrthogonal();
  x.normalize();
  const Matrix3d rot = RotationFromXZ(x, a);
  const Vector3d y = rot.col(1);
  const double r = sdh2::kFingerBaseRadius;
  const double half_d = model.finger(1).base_xy.y();
  FingerTargets t;
  t.tip = {fingers + half_d * y, thumb, fingers - half_d * y};
  t.push = {-x, x, -x};
  const Vector3d mid = ProjectOnPlane((thumb + fingers) / 2, a);
  PalmCandidate c;
  c.world_from_hand_rotation = rot;
  c.rotation = 0;
  HandIkSolution best;
  const int steps = std::max(options.offset_steps, 1);
  for (int i = 0; i < steps; ++i) {
    // Offsets in the order 0, +1, -1, +2, -2, ... steps.
    const int k = (i + 1) / 2 * (i % 2 == 1 ? 1 : -1);
    const double offset = steps > 1 ? k * options.offset_range / (steps / 2) : 0;
    // Symmetric placement: the mid point of the two targets halfway between the thumb's base
    // (x = -r) and the other fingers' bases (x = r / 2), i.e. at hand x = -r / 4.
    c.origin_in_plane = mid + (r / 4 + offset) * x;
    HandIkSolution s;
    if (SolveStandoff(model, c, t, options, s) < kInf) return s;
  }
  best.world_from_hand.linear() = rot;
  best.world_from_hand.translation() = mid + r / 4 * x;
  return best;
}

FingerTargets Normalised(const std::array<Vector3d, 3>& tips, const std::array<Vector3d, 3>& push,
                         const Vector3d& a) {
  FingerTargets t;
  t.tip = tips;
  for (int f = 0; f < 3; ++f) {
    const Vector3d p = ProjectOnPlane(push[f], a);
    t.push[f] = p.norm() > 1e-9 ? Vector3d(p.normalized()) : Vector3d::Zero();
  }
  return t;
}

void CheckFinite(const Vector3d& v, const char* what) {
  if (!v.allFinite()) throw InputError("", what, "not finite");
}

}  // namespace

void HandIkOptions::Check(const char* stage) const {
  const std::string s = stage;
  if (!(yaw_steps >= 4 && yaw_steps <= 3600)) {
    throw InputError("--set", s + ".ik_yaw_steps", "must be in [4, 3600]");
  }
  if (!(max_yaw_candidates >= 1 && max_yaw_candidates <= yaw_steps)) {
    throw InputError("--set", s + ".ik_max_yaw_candidates", "must be in [1, ik_yaw_steps]");
  }
  if (!(offset_steps >= 1 && offset_steps <= 1000)) {
    throw InputError("--set", s + ".ik_offset_steps", "must be in [1, 1000]");
  }
  if (!(offset_range >= 0 && offset_range < 0.2)) {
    throw InputError("--set", s + ".ik_offset_range", "must be in [0, 0.2) m");
  }
  if (!(standoff_steps >= 2 && standoff_steps <= 1000)) {
    throw InputError("--set", s + ".ik_standoff_steps", "must be in [2, 1000]");
  }
}

void GraspIkOptions::Check(const char* stage) const {
  const std::string s = stage;
  if (!(tip_depth >= 0 && tip_depth < 0.1)) {
    throw InputError("--set", s + ".tip_depth", "must be in [0, 0.1) m");
  }
  if (!(preshape_opening >= 0 && preshape_opening < 0.1)) {
    throw InputError("--set", s + ".preshape_opening", "must be in [0, 0.1) m");
  }
  ik.Check(stage);
}

HandIkSolution SolveFingertips(const HandModel& model, const FingertipTargets& targets,
                               const HandIkOptions& options) {
  const size_t n = targets.mode == FingerMode::kTwoFinger ? 2 : 3;
  if (targets.tips.size() != n) throw InputError("", "tips", "wrong number of fingertip targets");
  std::vector<Vector3d> push = targets.push;
  push.resize(n, Vector3d::Zero());
  for (const Vector3d& t : targets.tips) CheckFinite(t, "tips");
  CheckFinite(targets.approach, "approach");
  if (targets.approach.norm() < 1e-9) throw InputError("", "approach", "zero vector");
  const Vector3d a = targets.approach.normalized();
  if (targets.mode == FingerMode::kTwoFinger) {
    return SolveTwo(model, targets.tips[0], targets.tips[1], push[0], a, options);
  }
  const FingerTargets t = Normalised({targets.tips[0], targets.tips[1], targets.tips[2]},
                                     {push[0], push[1], push[2]}, a);
  return SolveThree(model, {t}, a, options, nullptr);
}

std::ostream& operator<<(std::ostream& os, const GraspHandPose& p) {
  os << "GraspHandPose{" << (p.reachable ? "reachable" : "unreachable")
     << " position=" << p.world_from_hand.translation().transpose()
     << " preshape=" << p.preshape.transpose() << " opening=" << p.opening << " fingers=";
  for (int f : p.finger_of_contact) os << f << " ";
  return os << "}";
}

GraspHandPose SolveGraspPose(const HandModel& model, FingerMode mode,
                             const std::vector<GraspContactPoint>& contacts,
                             const Eigen::Vector3d& approach, const GraspIkOptions& options) {
  const size_t n = mode == FingerMode::kTwoFinger ? 2 : 3;
  if (contacts.size() != n) throw InputError("", "contacts", "wrong number of contacts");
  CheckFinite(approach, "approach");
  if (approach.norm() < 1e-9) throw InputError("", "approach", "zero vector");
  const Vector3d a = approach.normalized();
  // Tip target of a contact: past it along the approach, and back from it by the pad's
  // offset from the link axis, against the push.
  std::vector<Vector3d> tip(n), push(n);
  for (size_t i = 0; i < n; ++i) {
    CheckFinite(contacts[i].point, "contacts.point");
    CheckFinite(contacts[i].normal, "contacts.normal");
    const Vector3d p = ProjectOnPlane(contacts[i].normal, a);
    push[i] = p.norm() > 1e-9 ? Vector3d(p.normalized()) : Vector3d::Zero();
    tip[i] = contacts[i].point + options.tip_depth * a - model.pad_offset * push[i];
  }
  GraspHandPose pose;
  HandIkSolution sol;
  if (mode == FingerMode::kTwoFinger) {
    HandIkSolution s[2];
    for (int thumb = 0; thumb < 2; ++thumb) {
      s[thumb] = SolveTwo(model, tip[thumb], tip[1 - thumb], push[thumb], a, options.ik);
    }
    const int thumb = (s[1].reachable && (!s[0].reachable || s[1].cost < s[0].cost)) ? 1 : 0;
    sol = s[thumb];
    pose.finger_of_contact = thumb == 0 ? std::vector<int>{2, 13} : std::vector<int>{13, 2};
  } else {
    // Every assignment of contacts to fingers 1, 2 (thumb), 3.
    std::array<int, 3> perm = {0, 1, 2};
    std::vector<FingerTargets> assignments;
    std::vector<std::array<int, 3>> perms;
    do {
      assignments.push_back(Normalised({tip[perm[0]], tip[perm[1]], tip[perm[2]]},
                                       {push[perm[0]], push[perm[1]], push[perm[2]]}, a));
      perms.push_back(perm);
    } while (std::next_permutation(perm.begin(), perm.end()));
    int chosen = 0;
    sol = SolveThree(model, assignments, a, options.ik, &chosen);
    pose.finger_of_contact.assign(3, 0);
    for (int f = 0; f < 3; ++f) pose.finger_of_contact[perms[chosen][f]] = f + 1;
  }
  pose.reachable = sol.reachable;
  pose.world_from_hand = sol.world_from_hand;
  pose.contact_q = model.Clamp(sol.q);
  if (!sol.reachable) {
    // Shown but never simulated as reachable: nominal palm, fingers at the default opening.
    pose.preshape = pose.contact_q;
    return pose;
  }
  // Pre-shape: each finger opened about its proximal joint until its tip is `opening`
  // further back along the closing direction (the tip stays within a few mm of its height);
  // the opening is halved while a proximal joint would pass its limit.
  double opening = options.preshape_opening;
  for (int attempt = 0; attempt < 6; ++attempt, opening /= 2) {
    if (attempt == 5) opening = 0;
    JointVector q = pose.contact_q;
    bool ok = true;
    for (const FingerSpec& f : model.fingers) {
      const double p0 = pose.contact_q[f.proximal_joint], d0 = pose.contact_q[f.distal_joint];
      const Vector2d uv = PlanarFingertip(model, p0, d0);
      const double rho = uv.norm(), phi = std::atan2(uv.x(), uv.y());
      const double target = uv.x() - opening;
      if (std::abs(target) > rho) {
        ok = false;
        break;
      }
      const double proximal = p0 - (phi - std::asin(target / rho));
      if (proximal < model.joints[f.proximal_joint].lower) {
        ok = false;
        break;
      }
      q[f.proximal_joint] = proximal;
    }
    if (ok) {
      pose.preshape = q;
      pose.opening = opening;
      return pose;
    }
  }
  pose.preshape = pose.contact_q;
  pose.opening = 0;
  return pose;
}

}  // namespace ecvgrasp
