// SPDX-License-Identifier: MIT
// Grasps in 3D: a grasp's side view looks across its contacts from the camera's side and holds
// both contacts; the hands layer draws one hand per type, the reachable one when there is one;
// the contacts layer exports one node (hand, contacts, cones) per grasp.
#include "render/osmesa/grasp_drawing.h"

#include <gtest/gtest.h>

#include "core/common/units.h"
#include "core/geometry/pose.h"
#include "core/io/image_io.h"
#include "render/osmesa/inspection_renderer.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

Grasp TwoFingerGrasp(int id, EgaType type, bool reachable, double x) {
  Grasp g;
  g.id = id;
  g.type = type;
  g.fingers = 2;
  g.reachable = reachable;
  GraspContact a, b;
  a.point = {x - 0.03, 0.01, 0.06};
  a.normal = {1, 0, 0};
  a.finger = 13;
  b.point = {x + 0.03, 0.01, 0.06};
  b.normal = {-1, 0, 0};
  b.finger = 2;
  g.contacts = {a, b};
  // Palm above the contacts, pointing down, fingers along x.
  g.frame_from_hand.translation() = Eigen::Vector3d(x, 0.01, 0.2);
  g.frame_from_hand.linear() = RotationFromRpy(3.14159265, 0, 0);
  g.preshape << 0, -0.4, 0.6, -0.4, 0.6, -0.4, 0.6;
  g.contact_q << 0, -0.2, 0.6, -0.2, 0.6, -0.2, 0.6;
  return g;
}

TEST(GraspDrawingTest, SideViewLooksAcrossTheContactsFromTheCameraSide) {
  const Grasp g = TwoFingerGrasp(3, EgaType::kS2Ega1, true, 0.1);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d camera(0.4, -0.6, 0.5);
  const InspectionView view = GraspView(g, up, camera, 320, 240);
  const Eigen::Vector3d centre = 0.5 * (g.contacts[0].point + g.contacts[1].point);
  const Eigen::Vector3d look = view.world_from_cam.linear().col(2);  // camera +z
  const Eigen::Vector3d across = (g.contacts[1].point - g.contacts[0].point).normalized();
  EXPECT_NEAR(look.dot(across), 0.0, 1e-9);
  EXPECT_GT((view.world_from_cam.translation() - centre).dot(camera - centre), 0.0);
  // The eye 0.42 m from the contacts, 30 deg above them.
  const Eigen::Vector3d eye = view.world_from_cam.translation() - centre;
  EXPECT_NEAR(eye.norm(), 0.42, 1e-9);
  EXPECT_NEAR(std::asin(eye.normalized().dot(up)), 30.0 * kDegToRad, 1e-9);
  const Eigen::Isometry3d cam_from_world = view.world_from_cam.inverse();
  for (const GraspContact& c : g.contacts) {
    const Eigen::Vector2d uv = view.camera.Project(cam_from_world * c.point);
    EXPECT_TRUE(view.camera.Contains(uv.x(), uv.y())) << uv.transpose();
    EXPECT_NEAR(uv.y(), 119.5, 60) << "contacts near the middle row";
  }
}

TEST(GraspDrawingTest, HandsLayerDrawsOneHandPerTypePreferringReachableGrasps) {
  const HandModel model = MakeSdh2();
  GraspSet set;
  set.frame = "world";
  set.grasps = {TwoFingerGrasp(0, EgaType::kS2Ega1, false, -0.15),
                TwoFingerGrasp(1, EgaType::kS2Ega1, true, 0.0),
                TwoFingerGrasp(2, EgaType::kS2Ega1, true, 0.3),
                TwoFingerGrasp(3, EgaType::kE2Ega1, false, 0.15)};
  const Layer3D hands = GraspHandsLayer3D(set, model, 0.5);
  ASSERT_EQ(hands.counts.size(), 1u);
  EXPECT_EQ(hands.counts[0].second, 2);
  DrawList expected;
  AddGrasp(expected, set.grasps[1], model, 0.5, HandPose::kPreshape);
  AddGrasp(expected, set.grasps[3], model, 0.5, HandPose::kPreshape);
  InspectionView view;
  view.camera.width = 320;
  view.camera.height = 240;
  view.camera.fx = view.camera.fy = 250;
  view.camera.cx = 159.5;
  view.camera.cy = 119.5;
  view.world_from_cam = LookAt({0.1, -0.7, 0.5}, {0.05, 0, 0.1});
  InspectionRenderer renderer;
  const cv::Mat drawn = renderer.Render(hands.draw, view);
  WritePng(testing::ScratchDir() / "grasp-hands.png", drawn);
  EXPECT_EQ(cv::norm(drawn, renderer.Render(expected, view), cv::NORM_INF), 0)
      << "not the hands of grasps 1 (first reachable s2EGA1) and 3 (only e2EGA1)";
  // A pre-shape hand, not the contact pose: the images differ.
  DrawList contact;
  AddGrasp(contact, set.grasps[1], model, 0.5, HandPose::kContact);
  AddGrasp(contact, set.grasps[3], model, 0.5, HandPose::kContact);
  EXPECT_GT(cv::norm(drawn, renderer.Render(contact, view), cv::NORM_INF), 0);

  const Layer3D contacts = GraspsLayer3D(set, model, 0.5);
  ASSERT_EQ(contacts.export_parts.size(), set.grasps.size());
  EXPECT_EQ(contacts.export_parts[2].name, "grasp 2 (s2EGA1)");
  for (const ExportNode& n : contacts.export_parts) EXPECT_GT(n.draw.triangle_count(), 100u);
  EXPECT_EQ(contacts.counts[1].second, 8) << "contacts";
}

}  // namespace
}  // namespace ecvgrasp
