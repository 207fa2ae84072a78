// SPDX-License-Identifier: MIT
// The SDH-2 drawn from core/hand's collision shapes: every shape's centre lands on a hand pixel,
// and every hand pixel lies within some shape's projected bounding sphere, for an open and a
// closed hand from two views; the link-pose entry point (recorded frames) draws the same image.
#include "render/osmesa/hand_drawing.h"

#include <gtest/gtest.h>

#include "core/geometry/pose.h"
#include "core/hand/kinematics.h"
#include "core/hand/shapes.h"
#include "core/io/image_io.h"
#include "render/osmesa/inspection_renderer.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

InspectionView View(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  InspectionView v;
  v.camera.width = 320;
  v.camera.height = 240;
  v.camera.fx = v.camera.fy = 300;
  v.camera.cx = 159.5;
  v.camera.cy = 119.5;
  v.world_from_cam = LookAt(eye, target);
  return v;
}

TEST(HandDrawingTest, ShapesLandWhereTheyProjectAndNowhereElse) {
  const HandModel model = MakeSdh2();
  InspectionRenderOptions exact;
  exact.samples = 1;
  exact.feature_offset_mm = 0;
  exact.background = Eigen::Vector3f::Zero();
  InspectionRenderer renderer(exact);
  Eigen::Isometry3d world_from_hand = Eigen::Isometry3d::Identity();
  world_from_hand.translation() = Eigen::Vector3d(0, 0, 0.25);
  world_from_hand.linear() = RotationFromRpy(3.14159, 0, 0.3);  // palm down
  JointVector open = JointVector::Zero();
  JointVector closed = JointVector::Zero();
  closed << 0.5, 0.6, 0.5, 0.6, 0.5, 0.6, 0.5;
  closed = model.Clamp(closed);
  const auto dir = testing::ScratchDir();
  int k = 0;
  for (const JointVector& q : {open, closed}) {
    // Looking at the middle of the shapes from 0.45 m, so the whole hand is in view.
    Eigen::Vector3d middle = Eigen::Vector3d::Zero();
    const std::vector<PlacedShape> placed = PlaceHandShapes(model, world_from_hand, q);
    for (const PlacedShape& s : placed) middle += s.world_from_shape.translation() / placed.size();
    for (const Eigen::Vector3d& side :
         {Eigen::Vector3d(0.6, -0.5, 0.6), Eigen::Vector3d(-0.8, 0.3, -0.2)}) {
      const InspectionView view = View(middle + 0.45 * side.normalized(), middle);
      DrawList draw;
      AddHand(draw, model, world_from_hand, q, Rgba(1, 1, 1, 1));
      // Unlit, white: every hand pixel is bright.
      DrawList flat;
      for (const TriangleBatch& b : draw.triangles()) {
        for (size_t i = 0; i + 2 < b.positions.size(); i += 3) {
          flat.AddTriangle(b.positions[i].cast<double>(), b.positions[i + 1].cast<double>(),
                           b.positions[i + 2].cast<double>(), Rgba(1, 1, 1, 1), {false, false});
        }
      }
      const cv::Mat image = renderer.Render(flat, view);
      WritePng(dir / ("hand-" + std::to_string(k++) + ".png"), renderer.Render(draw, view));
      cv::Mat grey;
      cv::extractChannel(image, grey, 1);
      const cv::Mat hand = grey > 127;
      ASSERT_GT(cv::countNonZero(hand), 500);
      const Eigen::Isometry3d cam_from_world = view.world_from_cam.inverse();
      const std::vector<PlacedShape> shapes = PlaceHandShapes(model, world_from_hand, q);
      std::vector<std::pair<Eigen::Vector2d, double>> circles;
      for (const PlacedShape& s : shapes) {
        const Eigen::Vector3d c = cam_from_world * s.world_from_shape.translation();
        const Eigen::Vector2d uv = view.camera.Project(c);
        ASSERT_TRUE(view.camera.Contains(uv.x(), uv.y())) << model.links[s.link].name;
        EXPECT_GT(hand.at<uint8_t>(static_cast<int>(std::lround(uv.y())),
                                   static_cast<int>(std::lround(uv.x()))),
                  0)
            << "shape of link " << model.links[s.link].name << " not drawn at its centre";
        // Projected bounding sphere radius (px), generous for perspective, plus a pixel.
        circles.push_back(
            {uv, view.camera.fx * s.bounding_radius / (c.z() - s.bounding_radius) + 1.5});
      }
      long outside = 0;
      for (int r = 0; r < hand.rows; ++r) {
        for (int c = 0; c < hand.cols; ++c) {
          if (!hand.at<uint8_t>(r, c)) continue;
          bool inside = false;
          for (const auto& [uv, radius] : circles)
            inside |= (uv - Eigen::Vector2d(c, r)).norm() <= radius;
          outside += inside ? 0 : 1;
        }
      }
      EXPECT_EQ(outside, 0) << "hand pixels outside every shape's projected bounding sphere";
    }
  }
}

TEST(HandDrawingTest, LinkPosesDrawTheSameAsJointAngles) {
  const HandModel model = MakeSdh2();
  Eigen::Isometry3d world_from_hand = Eigen::Isometry3d::Identity();
  world_from_hand.translation() = Eigen::Vector3d(0.02, 0.01, 0.2);
  JointVector q = JointVector::Constant(0.3);
  q = model.Clamp(q);
  DrawList a, b;
  AddHand(a, model, world_from_hand, q, Rgba(0.6f, 0.6f, 0.65f, 1));
  std::vector<Eigen::Isometry3d> world_from_link;
  for (const Eigen::Isometry3d& h : ForwardKinematics(model, q).hand_from_link) {
    world_from_link.push_back(world_from_hand * h);
  }
  AddHandLinks(b, model, world_from_link, Rgba(0.6f, 0.6f, 0.65f, 1));
  InspectionRenderer renderer;
  const InspectionView view = View({0.3, -0.3, 0.4}, world_from_hand.translation());
  EXPECT_EQ(cv::norm(renderer.Render(a, view), renderer.Render(b, view), cv::NORM_INF), 0);
  EXPECT_GT(a.triangle_count(), 100u);
}

}  // namespace
}  // namespace ecvgrasp
