// SPDX-License-Identifier: MIT
// The pre-grasp collision check on hand-placed features: inside a finger, within the margin,
// behind an observed surface (its occupied column), below the table.
#include "core/grasp/collision.h"

#include <gtest/gtest.h>

#include "core/hand/kinematics.h"

namespace ecvgrasp {
namespace {

using Eigen::Vector3d;

Texlet At(const Vector3d& p, const Vector3d& n) {
  Texlet t;
  t.position = p;
  t.normal = n;
  return t;
}

// The hand straight (all joints 0) at the camera origin, approach +z: the thumb's tip at
// (-38.1, 0, 172) mm, its closing direction +x; the tip box is 14 mm thick, 28 mm wide.
struct Fixture {
  HandModel hand = MakeSdh2();
  Eigen::Isometry3d cam_from_hand = Eigen::Isometry3d::Identity();
  JointVector q = JointVector::Zero();
  Vector3d thumb_tip = ForwardKinematics(hand, JointVector::Zero()).fingertip_in_hand[1];
  std::optional<DiscardReason> Check(const std::vector<Texlet>& texlets,
                                     const TablePlane* table = nullptr) const {
    const VisualScene scene(texlets, {}, table, CollisionOptions{});
    return scene.Check(hand, cam_from_hand, q);
  }
};

TEST(PreGraspCollision, FeaturesInsideTheHandCollideBeyondTheMargin) {
  const Fixture f;
  const Vector3d in_pad = f.thumb_tip - Vector3d(0, 0, 0.01);  // 7 mm inside the tip box
  EXPECT_EQ(f.Check({}), std::nullopt);
  EXPECT_EQ(f.Check({At(in_pad, Vector3d(0, 0, -1))}), DiscardReason::kVisualCollision);
  // 2 mm inside the pad surface (x = +7 mm from the axis): within the 3 mm margin.
  EXPECT_EQ(f.Check({At(in_pad + Vector3d(0.005, 0, 0), Vector3d(-1, 0, 0))}), std::nullopt);
  // 5 mm outside the pad, on a surface facing the pad: free.
  EXPECT_EQ(f.Check({At(in_pad + Vector3d(0.012, 0, 0), Vector3d(-1, 0, 0))}), std::nullopt);
}

TEST(PreGraspCollision, TheSpaceBehindAnObservedSurfaceIsOccupied) {
  const Fixture f;
  // A texlet 2.5 cm in front of the thumb pad along its closing direction. Facing the thumb
  // (normal -x), the object lies beyond it: free. Facing away (normal +x), the object is on the
  // thumb's side, and the 5 cm column behind the texlet runs through the finger: collision.
  const Vector3d p = f.thumb_tip + Vector3d(0.007 + 0.025, 0, -0.01);
  EXPECT_EQ(f.Check({At(p, Vector3d(-1, 0, 0))}), std::nullopt);
  EXPECT_EQ(f.Check({At(p, Vector3d(1, 0, 0))}), DiscardReason::kVisualCollision);
  // On the table, texlets get no column (the table test covers what lies below it).
  Texlet table_texlet = At(p, Vector3d(1, 0, 0));
  table_texlet.on_table = true;
  EXPECT_EQ(f.Check({table_texlet}), std::nullopt);
}

TEST(PreGraspCollision, TheHandMayNotReachBelowTheTable) {
  const Fixture f;
  TablePlane table;
  table.source = TablePlane::Source::kCalibration;
  // Plane z = 0.18 with its normal towards the palm (-z): the fingertips (z = 0.172) are 8 mm
  // above it: free. At z = 0.17 they dip 2 mm below, within the 3 mm margin: free. At
  // z = 0.165 they are 7 mm below: collision.
  table.plane_in_cam = Eigen::Vector4d(0, 0, -1, 0.18);
  EXPECT_EQ(f.Check({}, &table), std::nullopt);
  table.plane_in_cam = Eigen::Vector4d(0, 0, -1, 0.170);
  EXPECT_EQ(f.Check({}, &table), std::nullopt);
  table.plane_in_cam = Eigen::Vector4d(0, 0, -1, 0.165);
  EXPECT_EQ(f.Check({}, &table), DiscardReason::kTableCollision);
  table.source = TablePlane::Source::kNone;  // no table found: no test
  EXPECT_EQ(f.Check({}, &table), std::nullopt);
}

}  // namespace
}  // namespace ecvgrasp
