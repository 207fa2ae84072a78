// SPDX-License-Identifier: MIT
#include "core/hand/kinematics.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace ecvgrasp {

Eigen::Isometry3d ParentFromLink(const LinkSpec& link, const JointVector& q) {
  if (link.joint < 0) return link.parent_from_link_at_zero;
  return link.parent_from_link_at_zero *
         Eigen::AngleAxisd(link.joint_scale * q[link.joint], link.axis);
}

HandKinematics ForwardKinematics(const HandModel& model, const JointVector& q) {
  HandKinematics k;
  k.hand_from_link.resize(model.links.size());
  for (size_t i = 0; i < model.links.size(); ++i) {
    const LinkSpec& link = model.links[i];
    if (link.parent < 0) {
      k.hand_from_link[i] = Eigen::Isometry3d::Identity();
    } else {
      assert(link.parent < static_cast<int>(i));  // parents first
      k.hand_from_link[i] = k.hand_from_link[link.parent] * ParentFromLink(link, q);
    }
  }
  for (const FingerSpec& f : model.fingers) {
    k.fingertip_in_hand[f.number - 1] =
        k.hand_from_link[f.distal_link] * Eigen::Vector3d(0, 0, model.distal_length);
  }
  return k;
}

Eigen::Isometry3d HandFromKnuckle(const HandModel& model, int number, double rotation) {
  const FingerSpec& f = model.finger(number);
  return Eigen::Translation3d(f.base_xy.x(), f.base_xy.y(), 0) *
         Eigen::AngleAxisd(f.yaw_at_zero + f.rotation_sign * rotation, Eigen::Vector3d::UnitZ());
}

Eigen::Vector3d ClosingDirection(const HandModel& model, int number, double rotation) {
  const FingerSpec& f = model.finger(number);
  const double yaw = f.yaw_at_zero + f.rotation_sign * rotation;
  return Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0);
}

Eigen::Vector2d PlanarFingertip(const HandModel& model, double proximal, double distal) {
  const double l1 = model.proximal_length, l2 = model.distal_length;
  return {l1 * std::sin(proximal) + l2 * std::sin(proximal + distal),
          l1 * std::cos(proximal) + l2 * std::cos(proximal + distal)};
}

namespace {

// Wraps an angle into (-pi, pi].
double Wrap(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a <= 0) a += 2 * kPi;
  return a - kPi;
}

}  // namespace

int SolvePlanarFinger(const HandModel& model, double u, double v,
                      std::array<PlanarFingerSolution, 2>& solutions) {
  const double l1 = model.proximal_length, l2 = model.distal_length;
  const double r2 = u * u + v * v;
  double c = (r2 - l1 * l1 - l2 * l2) / (2 * l1 * l2);
  // Rounding at full extension (targets produced by FK can land a hair outside).
  if (c > 1 && c < 1 + 1e-12) c = 1;
  if (c < -1 && c > -1 - 1e-12) c = -1;
  if (!(c >= -1 && c <= 1)) return 0;
  const double lo = model.joints[sdh2::kFinger1Proximal].lower;
  const double hi = model.joints[sdh2::kFinger1Proximal].upper;
  const double dlo = model.joints[sdh2::kFinger1Distal].lower;
  const double dhi = model.joints[sdh2::kFinger1Distal].upper;
  const double base = std::atan2(u, v);  // angle from hand z towards the closing direction
  int n = 0;
  const double d0 = std::acos(c);
  for (int k = 0; k < (d0 == 0 ? 1 : 2); ++k) {  // full extension (d0 = 0) has one root
    const double distal = k == 0 ? d0 : -d0;
    const double proximal =
        Wrap(base - std::atan2(l2 * std::sin(distal), l1 + l2 * std::cos(distal)));
    if (proximal < lo - 1e-12 || proximal > hi + 1e-12) continue;
    if (distal < dlo - 1e-12 || distal > dhi + 1e-12) continue;
    solutions[n++] = {std::clamp(proximal, lo, hi), std::clamp(distal, dlo, dhi)};
  }
  return n;
}

Eigen::Vector3d PadPointInHand(const HandModel& model, const HandKinematics& kinematics, int number,
                               double depth_from_tip) {
  const FingerSpec& f = model.finger(number);
  return kinematics.hand_from_link[f.distal_link] *
         Eigen::Vector3d(model.pad_offset, 0, model.distal_length - depth_from_tip);
}

}  // namespace ecvgrasp
