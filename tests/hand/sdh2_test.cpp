// SPDX-License-Identifier: MIT
// The SDH-2 model: its numbers against DESIGN section 7, forward kinematics against the
// closed-form finger geometry, collision-shape distances on hand-built points.
#include "core/hand/sdh2.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "core/hand/kinematics.h"
#include "core/hand/shapes.h"

namespace ecvgrasp {
namespace {

using Eigen::Vector3d;

TEST(Sdh2, NumbersMatchTheDesignSheet) {
  const HandModel m = MakeSdh2();
  EXPECT_NEAR(m.TotalMass(), 1.95, 0.005);  // DESIGN: "total mass about 1.95 kg"
  ASSERT_EQ(m.links.size(), 10u);           // palm + 3 x (knuckle, proximal, distal)
  EXPECT_EQ(m.links[0].name, "palm");
  // Finger bases on an equilateral triangle of side 66 mm, radius 38.1 mm about the origin.
  for (int a = 1; a <= 3; ++a) {
    EXPECT_NEAR(m.finger(a).base_xy.norm(), 0.038105, 1e-6);
    for (int b = a + 1; b <= 3; ++b) {
      EXPECT_NEAR((m.finger(a).base_xy - m.finger(b).base_xy).norm(), 0.066, 1e-12);
    }
  }
  // The thumb (finger 2) at -x, finger 1 at +y, finger 3 at -y.
  EXPECT_LT(m.finger(2).base_xy.x(), 0);
  EXPECT_NEAR(m.finger(2).base_xy.y(), 0, 1e-15);
  EXPECT_GT(m.finger(1).base_xy.y(), 0);
  EXPECT_LT(m.finger(3).base_xy.y(), 0);
  // Joint order and limits: 0 rotation 0..90 deg, the others -90..90 deg.
  EXPECT_EQ(m.joints[0].name, "base_rotation");
  EXPECT_EQ(m.joints[3].name, "finger2_proximal");
  EXPECT_EQ(m.joints[6].name, "finger3_distal");
  EXPECT_DOUBLE_EQ(m.joints[0].lower, 0);
  EXPECT_NEAR(m.joints[0].upper, kPi / 2, 1e-15);
  for (int j = 1; j < 7; ++j) {
    EXPECT_NEAR(m.joints[j].lower, -kPi / 2, 1e-15) << j;
    EXPECT_NEAR(m.joints[j].upper, kPi / 2, 1e-15) << j;
    EXPECT_NEAR(m.joints[j].max_speed, 100 * kDegToRad, 1e-12) << j;
    EXPECT_DOUBLE_EQ(m.joints[j].max_torque, j % 2 == 1 ? 2.1 : 1.4) << j;  // proximal, distal
  }
  EXPECT_NEAR(m.joints[0].max_speed, 80 * kDegToRad, 1e-12);
  EXPECT_DOUBLE_EQ(m.joints[0].max_torque, 2.1);
  // Which joint drives which link: the thumb's knuckle is fixed, fingers 1 and 3 are coupled
  // with opposite senses.
  EXPECT_EQ(m.links[m.finger(2).knuckle_link].joint, -1);
  EXPECT_EQ(m.links[m.finger(1).knuckle_link].joint, 0);
  EXPECT_EQ(m.links[m.finger(3).knuckle_link].joint, 0);
  EXPECT_EQ(m.links[m.finger(1).knuckle_link].joint_scale,
            -m.links[m.finger(3).knuckle_link].joint_scale);
  EXPECT_EQ(m.links[m.finger(1).proximal_link].joint, 1);
  EXPECT_EQ(m.links[m.finger(1).distal_link].joint, 2);
  EXPECT_EQ(m.links[m.finger(2).proximal_link].joint, 3);
  EXPECT_EQ(m.links[m.finger(3).distal_link].joint, 6);
}

TEST(Sdh2, PalmHousingHasTheRealExtents) {
  const HandModel m = MakeSdh2();
  // Axis-aligned box of the palm's cylinders: DESIGN "about 113 x 122 mm across, 74 mm tall".
  Vector3d lo = Vector3d::Constant(1e9), hi = Vector3d::Constant(-1e9);
  for (const CollisionShape& s : m.links[0].shapes) {
    ASSERT_EQ(s.kind, CollisionShape::Kind::kCylinder);
    const Vector3d c = s.link_from_shape.translation();
    lo = lo.cwiseMin(c - Vector3d(s.radius, s.radius, s.half_height));
    hi = hi.cwiseMax(c + Vector3d(s.radius, s.radius, s.half_height));
  }
  EXPECT_NEAR(hi.x() - lo.x(), 0.113, 0.001);
  EXPECT_NEAR(hi.y() - lo.y(), 0.122, 0.001);
  EXPECT_NEAR(hi.z() - lo.z(), 0.074, 1e-12);
  EXPECT_NEAR(hi.z(), 0.0, 1e-12);  // the palm surface is the hand frame's z = 0
}

TEST(Sdh2, MassPropertiesArePhysical) {
  const HandModel m = MakeSdh2();
  for (const LinkSpec& l : m.links) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(l.inertia_at_com);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0) << l.name;
    // Triangle inequality of principal moments.
    const Vector3d e = es.eigenvalues();
    EXPECT_LE(e[2], e[0] + e[1] + 1e-15) << l.name;
  }
  // A proximal link is one centred box: its centre of mass halfway along it.
  const LinkSpec& proximal = m.links[m.finger(1).proximal_link];
  EXPECT_NEAR(proximal.com_in_link.z(), 0.0865 / 2, 1e-12);
  EXPECT_DOUBLE_EQ(proximal.mass, 0.167);
  // The palm's centre of mass lies on the symmetry plane y = 0, below the palm surface.
  EXPECT_NEAR(m.links[0].com_in_link.y(), 0, 1e-12);
  EXPECT_NEAR(m.links[0].com_in_link.z(), -0.037, 1e-12);
}

TEST(Kinematics, ZeroPoseFingersStandStraightUp) {
  const HandModel m = MakeSdh2();
  const HandKinematics k = ForwardKinematics(m, JointVector::Zero());
  for (int f = 1; f <= 3; ++f) {
    const Vector3d tip = k.fingertip_in_hand[f - 1];
    EXPECT_NEAR(tip.x(), m.finger(f).base_xy.x(), 1e-12);
    EXPECT_NEAR(tip.y(), m.finger(f).base_xy.y(), 1e-12);
    EXPECT_NEAR(tip.z(), 0.017 + 0.0865 + 0.0685, 1e-12);  // 172 mm above the palm surface
  }
}

TEST(Kinematics, PositiveAnglesCloseTowardsTheOtherFingers) {
  const HandModel m = MakeSdh2();
  JointVector q = JointVector::Zero();
  q[sdh2::kFinger1Proximal] = q[sdh2::kThumbProximal] = q[sdh2::kFinger3Proximal] = 0.3;
  const HandKinematics k = ForwardKinematics(m, q);
  // Rotation 0: a parallel gripper. The thumb closes along +x, fingers 1 and 3 along -x.
  EXPECT_NEAR(k.fingertip_in_hand[1].x() - m.finger(2).base_xy.x(), 0.155 * std::sin(0.3), 1e-12);
  EXPECT_NEAR(k.fingertip_in_hand[0].x() - m.finger(1).base_xy.x(), -0.155 * std::sin(0.3), 1e-12);
  EXPECT_NEAR(k.fingertip_in_hand[2].y(), m.finger(3).base_xy.y(), 1e-12);
  EXPECT_NEAR(ClosingDirection(m, 2, 0.7).x(), 1, 1e-15);  // the thumb has no rotation
}

TEST(Kinematics, BaseRotationIsCoupledAndMirrored) {
  const HandModel m = MakeSdh2();
  // 60 deg: fingers 1 and 3 point at the palm centre; 90 deg: they face each other.
  for (int f : {1, 3}) {
    const Vector3d to_centre = -Vector3d(m.finger(f).base_xy.x(), m.finger(f).base_xy.y(), 0);
    EXPECT_NEAR(ClosingDirection(m, f, 60 * kDegToRad).dot(to_centre.normalized()), 1, 1e-12);
  }
  EXPECT_LT((ClosingDirection(m, 1, kPi / 2) - Vector3d(0, -1, 0)).norm(), 1e-12);
  EXPECT_LT((ClosingDirection(m, 3, kPi / 2) - Vector3d(0, 1, 0)).norm(), 1e-12);
  // Same finger joints on 1 and 3: tips mirrored about the plane y = 0 at any rotation.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5), rot(0, kPi / 2);
  for (int i = 0; i < 100; ++i) {
    JointVector q = JointVector::Zero();
    q[0] = rot(rng);
    q[1] = q[5] = u(rng);
    q[2] = q[6] = u(rng);
    const HandKinematics k = ForwardKinematics(m, q);
    const Vector3d mirrored(k.fingertip_in_hand[2].x(), -k.fingertip_in_hand[2].y(),
                            k.fingertip_in_hand[2].z());
    EXPECT_LT((k.fingertip_in_hand[0] - mirrored).norm(), 1e-12);
  }
}

TEST(Kinematics, LinkChainAgreesWithTheClosedFormFingerGeometry) {
  const HandModel m = MakeSdh2();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-kPi / 2, kPi / 2), rot(0, kPi / 2);
  for (int i = 0; i < 200; ++i) {
    JointVector q;
    q[0] = rot(rng);
    for (int j = 1; j < 7; ++j) q[j] = u(rng);
    const HandKinematics k = ForwardKinematics(m, q);
    for (const FingerSpec& f : m.fingers) {
      const Eigen::Vector2d uv = PlanarFingertip(m, q[f.proximal_joint], q[f.distal_joint]);
      const Vector3d expected =
          HandFromKnuckle(m, f.number, q[0]) * Vector3d(uv.x(), 0, 0.017 + uv.y());
      EXPECT_LT((k.fingertip_in_hand[f.number - 1] - expected).norm(), 1e-12);
      // Link lengths: proximal axis to distal axis 86.5 mm, distal axis to tip 68.5 mm.
      const Vector3d proximal_axis = k.hand_from_link[f.proximal_link].translation();
      const Vector3d distal_axis = k.hand_from_link[f.distal_link].translation();
      EXPECT_NEAR((distal_axis - proximal_axis).norm(), 0.0865, 1e-12);
      EXPECT_NEAR((k.fingertip_in_hand[f.number - 1] - distal_axis).norm(), 0.0685, 1e-12);
      EXPECT_NEAR(proximal_axis.z(), 0.017, 1e-12);
    }
  }
}

TEST(Kinematics, PadPointLiesOnTheClosingSideOfTheTip) {
  const HandModel m = MakeSdh2();
  const HandKinematics k = ForwardKinematics(m, JointVector::Zero());
  // Straight thumb: its pad 20 mm below the tip, 7 mm (half the 14 mm tip) towards +x.
  const Vector3d pad = PadPointInHand(m, k, 2, 0.02);
  EXPECT_LT((pad - (k.fingertip_in_hand[1] + Vector3d(0.007, 0, -0.02))).norm(), 1e-12);
}

TEST(Kinematics, PlanarFingerInverseReproducesTheTipAndFindsTheOriginalPosture) {
  const HandModel m = MakeSdh2();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-kPi / 2, kPi / 2);
  for (int i = 0; i < 1000; ++i) {
    const double p = u(rng), d = u(rng);
    const Eigen::Vector2d tip = PlanarFingertip(m, p, d);
    std::array<PlanarFingerSolution, 2> s;
    const int n = SolvePlanarFinger(m, tip.x(), tip.y(), s);
    ASSERT_GE(n, 1);
    bool original = false;
    for (int j = 0; j < n; ++j) {
      EXPECT_LT((PlanarFingertip(m, s[j].proximal, s[j].distal) - tip).norm(), 1e-9);
      EXPECT_LE(std::abs(s[j].proximal), kPi / 2 + 1e-12);
      EXPECT_LE(std::abs(s[j].distal), kPi / 2 + 1e-12);
      if (std::abs(s[j].proximal - p) < 1e-9 && std::abs(s[j].distal - d) < 1e-9) original = true;
    }
    EXPECT_TRUE(original) << p << " " << d;
  }
  // Out of reach (beyond 155 mm, or inside the 18 mm annulus hole): no solution.
  std::array<PlanarFingerSolution, 2> s;
  EXPECT_EQ(SolvePlanarFinger(m, 0.0, 0.156, s), 0);
  EXPECT_EQ(SolvePlanarFinger(m, 0.0, 0.017, s), 0);
  // Reachable only by bending the distal joint beyond 90 deg: rejected by the limits.
  EXPECT_EQ(SolvePlanarFinger(m, 0.0, 0.03, s), 0);
}

TEST(Shapes, SignedDistancesOnHandBuiltPoints) {
  CollisionShape box;
  box.kind = CollisionShape::Kind::kBox;
  box.half_extents = {0.01, 0.02, 0.03};
  EXPECT_NEAR(SignedDistanceInShape(box, {0, 0, 0}), -0.01, 1e-15);    // nearest face x
  EXPECT_NEAR(SignedDistanceInShape(box, {0.02, 0, 0}), 0.01, 1e-15);  // 1 cm outside +x
  EXPECT_NEAR(SignedDistanceInShape(box, {0.02, 0.03, 0}), std::sqrt(2) * 0.01, 1e-15);  // edge
  CollisionShape capsule;
  capsule.kind = CollisionShape::Kind::kCapsule;
  capsule.radius = 0.01;
  capsule.half_height = 0.02;
  EXPECT_NEAR(SignedDistanceInShape(capsule, {0, 0, 0.04}), 0.01, 1e-15);  // beyond the cap
  EXPECT_NEAR(SignedDistanceInShape(capsule, {0.005, 0, 0.01}), -0.005, 1e-15);
  CollisionShape cyl;
  cyl.kind = CollisionShape::Kind::kCylinder;
  cyl.radius = 0.01;
  cyl.half_height = 0.02;
  EXPECT_NEAR(SignedDistanceInShape(cyl, {0, 0, 0.03}), 0.01, 1e-15);        // above the flat top
  EXPECT_NEAR(SignedDistanceInShape(cyl, {0.013, 0, 0.024}), 0.005, 1e-15);  // rim: 3-4-5
  EXPECT_NEAR(SignedDistanceInShape(cyl, {0, 0.008, 0}), -0.002, 1e-15);
}

TEST(Shapes, PlacedHandContainsItsOwnLinksAndNotTheSpaceBetweenFingers) {
  const HandModel m = MakeSdh2();
  Eigen::Isometry3d world_from_hand = Eigen::Isometry3d::Identity();
  world_from_hand.translate(Vector3d(0.1, -0.2, 0.3));
  world_from_hand.rotate(Eigen::AngleAxisd(0.4, Vector3d(1, 2, 3).normalized()));
  const JointVector q = JointVector::Zero();
  const std::vector<PlacedShape> shapes = PlaceHandShapes(m, world_from_hand, q);
  EXPECT_EQ(shapes.size(), 4u + 3u * 4u);  // palm 4 cylinders; per finger 1 + 1 + 2
  const HandKinematics k = ForwardKinematics(m, q);
  for (int f = 0; f < 3; ++f) {
    // 1 cm below each fingertip, on the link axis: inside the tip box (7 mm half thickness).
    const Vector3d inside = world_from_hand * (k.fingertip_in_hand[f] - Vector3d(0, 0, 0.01));
    EXPECT_NEAR(SignedDistanceToHand(shapes, inside), -0.007, 1e-12);
  }
  // Between the straight fingers, 12 cm above the palm (on the 27 x 28 mm distal boxes): the
  // nearest surface is the inner edge of finger 1's (and 3's) box, at (r/2 - 13.5 mm) along x
  // and (33 - 14) mm along y from the centre line.
  const Vector3d centre = world_from_hand * Vector3d(0, 0, 0.12);
  EXPECT_NEAR(SignedDistanceToHand(shapes, centre),
              std::hypot(sdh2::kFingerBaseRadius / 2 - 0.0135, 0.033 - 0.014), 1e-12);
  // Just below the palm surface in its centre: inside the housing.
  EXPECT_LT(SignedDistanceToHand(shapes, world_from_hand * Vector3d(0, 0, -0.01)), 0);
}

}  // namespace
}  // namespace ecvgrasp
