// SPDX-License-Identifier: MIT
// Whole-hand inverse kinematics: FK -> IK -> FK round trips on random reachable
// configurations, and grasp poses from hand-built contacts with their expected geometry.
#include "core/hand/hand_ik.h"

#include <gtest/gtest.h>

#include <random>

#include "core/hand/kinematics.h"
#include "core/hand/sdh2.h"

namespace ecvgrasp {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

Isometry3d RandomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Isometry3d t = Isometry3d::Identity();
  t.translate(Vector3d(u(rng), u(rng), u(rng)));
  t.rotate(Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized()));
  return t;
}

// A grasp-like random finger posture: proximal anywhere in +-60 deg, the distal link within
// +-25 deg of parallel to the approach (the postures grasps use; the whole joint range is
// covered by the next test).
void RandomFinger(std::mt19937& rng, double& proximal, double& distal) {
  std::uniform_real_distribution<double> p(-60 * kDegToRad, 60 * kDegToRad),
      t(-25 * kDegToRad, 25 * kDegToRad);
  proximal = p(rng);
  distal = -proximal + t(rng);
}

std::vector<Vector3d> WorldTips(const HandModel& m, const Isometry3d& world_from_hand,
                                const JointVector& q) {
  const HandKinematics k = ForwardKinematics(m, q);
  return {world_from_hand * k.fingertip_in_hand[0], world_from_hand * k.fingertip_in_hand[1],
          world_from_hand * k.fingertip_in_hand[2]};
}

double MaxTipError(const HandModel& m, const HandIkSolution& s, const std::vector<Vector3d>& t) {
  const std::vector<Vector3d> got = WorldTips(m, s.world_from_hand, s.q);
  double e = 0;
  for (int f = 0; f < 3; ++f) e = std::max(e, (got[f] - t[f]).norm());
  return e;
}

TEST(HandIk, ThreeFingerRoundTripOnAThousandRandomConfigurations) {
  const HandModel m = MakeSdh2();
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> rot(10 * kDegToRad, 88 * kDegToRad);
  double worst = 0;
  for (int i = 0; i < 1000; ++i) {
    JointVector q;
    q[0] = rot(rng);
    for (int f = 0; f < 3; ++f) RandomFinger(rng, q[1 + 2 * f], q[2 + 2 * f]);
    const Isometry3d world_from_hand = RandomPose(rng);
    FingertipTargets t;
    t.mode = FingerMode::kThreeFinger;
    t.tips = WorldTips(m, world_from_hand, q);
    t.approach = world_from_hand.linear().col(2);
    for (int f = 1; f <= 3; ++f) {  // push where the true fingers close (the contact normals)
      t.push.push_back(world_from_hand.linear() * ClosingDirection(m, f, q[0]));
    }
    const HandIkSolution s = SolveFingertips(m, t, HandIkOptions());
    ASSERT_TRUE(s.reachable) << "config " << i << ": " << q.transpose();
    EXPECT_TRUE(m.WithinLimits(s.q)) << s.q.transpose();
    EXPECT_LT((s.world_from_hand.linear().col(2) - t.approach).norm(), 1e-9);
    const double e = MaxTipError(m, s, t.tips);
    worst = std::max(worst, e);
    EXPECT_LT(e, 1e-4) << "config " << i;
  }
  RecordProperty("worst_tip_error_m", std::to_string(worst));
}

TEST(HandIk, TwoFingerRoundTripOnAThousandRandomConfigurations) {
  const HandModel m = MakeSdh2();
  std::mt19937 rng(43);
  for (int i = 0; i < 1000; ++i) {
    JointVector q = JointVector::Zero();  // base rotation 0: the parallel gripper
    RandomFinger(rng, q[1], q[2]);
    q[5] = q[1];  // fingers 1 and 3 move together
    q[6] = q[2];
    RandomFinger(rng, q[3], q[4]);
    const Isometry3d world_from_hand = RandomPose(rng);
    const std::vector<Vector3d> tips = WorldTips(m, world_from_hand, q);
    FingertipTargets t;
    t.mode = FingerMode::kTwoFinger;
    t.tips = {tips[1], (tips[0] + tips[2]) / 2};
    t.approach = world_from_hand.linear().col(2);
    // The contact normals of a grasp: the thumb pushes along hand +x, the others along -x
    // (used when the two targets are too close to give the closing direction).
    t.push = {world_from_hand.linear().col(0), -world_from_hand.linear().col(0)};
    const HandIkSolution s = SolveFingertips(m, t, HandIkOptions());
    ASSERT_TRUE(s.reachable) << "config " << i << ": " << q.transpose();
    EXPECT_TRUE(m.WithinLimits(s.q));
    EXPECT_EQ(s.q[0], 0);
    // Fingers 1 and 3 with equal joints are interchangeable: when the random posture crosses
    // the thumb over the others the solver turns the hand round and swaps them.
    const std::vector<Vector3d> got = WorldTips(m, s.world_from_hand, s.q);
    const double straight = std::max((got[0] - tips[0]).norm(), (got[2] - tips[2]).norm());
    const double swapped = std::max((got[0] - tips[2]).norm(), (got[2] - tips[0]).norm());
    EXPECT_LT((got[1] - tips[1]).norm(), 1e-4) << "config " << i;
    EXPECT_LT(std::min(straight, swapped), 1e-4) << "config " << i;
  }
}

TEST(HandIk, AnySolutionItReportsIsExactOverTheWholeJointRange) {
  // Uniform over the joint limits (fingers crossing, curled back...): whenever the solver
  // says reachable its tips are on the targets within 0.1 mm and its joints within limits.
  // With pushes from the true configuration it finds most of them; the rest are postures no
  // grasp asks for (tips behind the palm, distal links folded back).
  const HandModel m = MakeSdh2();
  std::mt19937 rng(44);
  std::uniform_real_distribution<double> rot(5 * kDegToRad, 90 * kDegToRad), u(-kPi / 2, kPi / 2);
  int found = 0;
  for (int i = 0; i < 300; ++i) {
    JointVector q;
    q[0] = rot(rng);
    for (int j = 1; j < 7; ++j) q[j] = u(rng);
    const Isometry3d world_from_hand = RandomPose(rng);
    FingertipTargets t;
    t.tips = WorldTips(m, world_from_hand, q);
    t.approach = world_from_hand.linear().col(2);
    for (int f = 1; f <= 3; ++f) {
      t.push.push_back(world_from_hand.linear() * ClosingDirection(m, f, q[0]));
    }
    const HandIkSolution s = SolveFingertips(m, t, HandIkOptions());
    if (!s.reachable) continue;
    ++found;
    EXPECT_TRUE(m.WithinLimits(s.q));
    EXPECT_LT(MaxTipError(m, s, t.tips), 1e-4) << "config " << i;
  }
  EXPECT_GT(found, 200);  // two thirds at least
}

// Contacts on the top of a 6 cm wide box standing under the hand: two faces at x = +-3 cm,
// contacts 1 cm below the top edge, pushing inwards; approach straight down.
std::vector<GraspContactPoint> BoxPair(double half_width) {
  return {{Vector3d(-half_width, 0.01, 0.09), Vector3d(1, 0, 0)},
          {Vector3d(half_width, 0.01, 0.09), Vector3d(-1, 0, 0)}};
}

TEST(GraspPose, TwoFingerPadsTouchTheContactsWithTipsTwoCentimetresPast) {
  const HandModel m = MakeSdh2();
  const Vector3d approach(0, 0, -1);
  const GraspIkOptions options;
  const GraspHandPose p =
      SolveGraspPose(m, FingerMode::kTwoFinger, BoxPair(0.03), approach, options);
  ASSERT_TRUE(p.reachable) << p;
  EXPECT_EQ(p.contact_q[0], 0);
  EXPECT_TRUE(m.WithinLimits(p.preshape));
  EXPECT_LT((p.world_from_hand.linear().col(2) - approach).norm(), 1e-12);
  const HandKinematics k = ForwardKinematics(m, p.contact_q);
  const std::vector<GraspContactPoint> c = BoxPair(0.03);
  // The symmetric placement puts both distal links parallel to the approach, so the pad
  // point 2 cm above each tip lies exactly on the contact (for fingers 1 and 3: beside it,
  // +-33 mm along the hand's y axis).
  const int thumb_contact = p.finger_of_contact[0] == 2 ? 0 : 1;
  const Vector3d thumb_pad = p.world_from_hand * PadPointInHand(m, k, 2, 0.02);
  EXPECT_LT((thumb_pad - c[thumb_contact].point).norm(), 1e-9);
  const Vector3d pad1 = p.world_from_hand * PadPointInHand(m, k, 1, 0.02);
  const Vector3d pad3 = p.world_from_hand * PadPointInHand(m, k, 3, 0.02);
  EXPECT_LT(((pad1 + pad3) / 2 - c[1 - thumb_contact].point).norm(), 1e-9);
  EXPECT_NEAR((pad1 - pad3).norm(), 0.066, 1e-9);
  // Tips 2 cm past the contacts along the approach.
  for (int f = 0; f < 3; ++f) {
    const Vector3d tip = p.world_from_hand * k.fingertip_in_hand[f];
    EXPECT_NEAR((tip - c[0].point).dot(approach), 0.02, 1e-9);
  }
  // The pre-shape opens every tip 2 cm further back along its closing direction, turning the
  // proximal joint only, so the tip also moves back along the approach, here by 2.4 mm (its
  // offset along the closing direction goes from -8.4 to -28.4 mm at a 154.8 mm reach).
  const HandKinematics open = ForwardKinematics(m, p.preshape);
  EXPECT_NEAR(p.opening, 0.02, 1e-12);
  for (int f = 1; f <= 3; ++f) {
    const Vector3d moved = open.fingertip_in_hand[f - 1] - k.fingertip_in_hand[f - 1];
    EXPECT_NEAR(moved.dot(-ClosingDirection(m, f, 0)), 0.02, 1e-9) << f;
    EXPECT_LT(std::abs(moved.z()), 0.0025) << f;
    const FingerSpec& spec = m.finger(f);
    EXPECT_EQ(p.preshape[spec.distal_joint], p.contact_q[spec.distal_joint]);
    EXPECT_LT(p.preshape[spec.proximal_joint], p.contact_q[spec.proximal_joint]);
  }
}

TEST(GraspPose, ContactsBeyondTheSpanAreMarkedUnreachableButKept) {
  const HandModel m = MakeSdh2();
  const GraspHandPose p =
      SolveGraspPose(m, FingerMode::kTwoFinger, BoxPair(0.2), Vector3d(0, 0, -1), GraspIkOptions());
  EXPECT_FALSE(p.reachable);
  EXPECT_TRUE(p.world_from_hand.matrix().allFinite());
  EXPECT_TRUE(m.WithinLimits(p.preshape));
  EXPECT_EQ(p.finger_of_contact.size(), 2u);
}

TEST(GraspPose, ThreeFingerOnAnEquilateralTriangleUsesTheCentricRotation) {
  const HandModel m = MakeSdh2();
  std::vector<GraspContactPoint> c;
  for (int i = 0; i < 3; ++i) {
    const double a = (90 + 120 * i) * kDegToRad;
    const Vector3d dir(std::cos(a), std::sin(a), 0);
    c.push_back({Vector3d(0.1, 0.2, 0.05) + 0.04 * dir, -dir});
  }
  const GraspHandPose p =
      SolveGraspPose(m, FingerMode::kThreeFinger, c, Vector3d(0, 0, -1), GraspIkOptions());
  ASSERT_TRUE(p.reachable) << p;
  // All three closing directions point at the triangle's centre: base rotation 60 deg (to the
  // 1 deg yaw sampling).
  EXPECT_NEAR(p.contact_q[0] * kRadToDeg, 60, 1.0);
  const HandKinematics k = ForwardKinematics(m, p.contact_q);
  std::vector<int> seen;
  for (int i = 0; i < 3; ++i) {
    const int f = p.finger_of_contact[i];
    seen.push_back(f);
    const Vector3d pad = p.world_from_hand * PadPointInHand(m, k, f, 0.02);
    EXPECT_LT((pad - c[i].point).norm(), 0.003) << "contact " << i << " finger " << f;
  }
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(seen, (std::vector<int>{1, 2, 3}));
}

TEST(GraspPose, BadInputThrows) {
  const HandModel m = MakeSdh2();
  EXPECT_THROW(SolveGraspPose(m, FingerMode::kThreeFinger, BoxPair(0.03), Vector3d(0, 0, -1),
                              GraspIkOptions()),
               InputError);  // two contacts for three fingers
  EXPECT_THROW(
      SolveGraspPose(m, FingerMode::kTwoFinger, BoxPair(0.03), Vector3d(0, 0, 0), GraspIkOptions()),
      InputError);
  std::vector<GraspContactPoint> nan = BoxPair(0.03);
  nan[1].point.x() = std::nan("");
  EXPECT_THROW(SolveGraspPose(m, FingerMode::kTwoFinger, nan, Vector3d(0, 0, -1), GraspIkOptions()),
               InputError);
}

}  // namespace
}  // namespace ecvgrasp
