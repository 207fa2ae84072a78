// SPDX-License-Identifier: MIT
// Trial animations: the frames picked spread evenly over the trial with its first and last; an
// object drawn at a recorded pose covers exactly the pixels its box projects to (lifted 5 cm,
// it moves up by the projected amount); objects without a recorded pose stay at the scene's.
#include "render/osmesa/trial_animation.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/geometry/pose.h"
#include "core/hand/kinematics.h"
#include "core/io/image_io.h"
#include "render/osmesa/inspection_renderer.h"
#include "tests/render/render_test_scenes.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

TEST(TrialAnimationTest, PicksEvenlySpreadFramesWithTheFirstAndLast) {
  std::vector<double> times;
  for (int k = 0; k < 91; ++k) times.push_back(k / 30.0);  // 3 s at 30 Hz
  const std::vector<size_t> picked = PickAnimationFrames(times, 16);
  ASSERT_EQ(picked.size(), 16u);
  EXPECT_EQ(picked.front(), 0u);
  EXPECT_EQ(picked.back(), 90u);
  for (size_t i = 1; i < picked.size(); ++i) {
    EXPECT_GT(picked[i], picked[i - 1]);
    // 3 s / 15 gaps = 0.2 s = 6 frames, within a frame of rounding.
    EXPECT_NEAR(static_cast<double>(picked[i] - picked[i - 1]), 6.0, 1.0) << i;
  }
  EXPECT_EQ(PickAnimationFrames({0.0, 0.1, 0.2}, 16), (std::vector<size_t>{0, 1, 2}));
  EXPECT_EQ(PickAnimationFrames({0.5}, 16), (std::vector<size_t>{0}));
  EXPECT_TRUE(PickAnimationFrames({}, 16).empty());
}

// Rows and columns of the red box's pixels: [min, max] each.
cv::Rect RedBounds(const cv::Mat& bgr) {
  cv::Mat red(bgr.size(), CV_8U, cv::Scalar(0));
  for (int r = 0; r < bgr.rows; ++r) {
    for (int c = 0; c < bgr.cols; ++c) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(r, c);
      red.at<uint8_t>(r, c) = (p[2] > 60 && p[2] > 3 * p[1] && p[2] > 3 * p[0]) ? 255 : 0;
    }
  }
  return cv::boundingRect(red);
}

cv::Rect ProjectedBounds(const InspectionView& view, const Eigen::Isometry3d& world_from_box,
                         const Eigen::Vector3d& size) {
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner(((k & 1) ? 0.5 : -0.5) * size.x(),
                                 ((k & 2) ? 0.5 : -0.5) * size.y(),
                                 ((k & 4) ? 0.5 : -0.5) * size.z());
    const Eigen::Vector2d uv =
        view.camera.Project(view.world_from_cam.inverse() * (world_from_box * corner));
    u0 = std::min(u0, uv.x());
    u1 = std::max(u1, uv.x());
    v0 = std::min(v0, uv.y());
    v1 = std::max(v1, uv.y());
  }
  // Pixels whose centres fall inside [u0, u1] x [v0, v1].
  const int c0 = static_cast<int>(std::ceil(u0)), c1 = static_cast<int>(std::floor(u1));
  const int r0 = static_cast<int>(std::ceil(v0)), r1 = static_cast<int>(std::floor(v1));
  return {c0, r0, c1 - c0 + 1, r1 - r0 + 1};
}

TEST(TrialAnimationTest, ObjectsAreDrawnAtTheirRecordedPoses) {
  const StereoRig rig = testing::MakeRig(320, 240, {0.5, -0.4, 0.4}, {0, 0, 0.05});
  Material grey;
  grey.albedo = {0.3f, 0.3f, 0.3f};
  Scene scene = testing::MakeTableScene(rig, grey);
  Material red;
  red.albedo = {0.8f, 0.02f, 0.02f};
  red.specular = 0;
  const Eigen::Vector3d size(0.06, 0.08, 0.1);
  const Eigen::Isometry3d resting(Eigen::Translation3d(0, 0, 0.05));
  testing::AddObject(scene, "red box", testing::MakeBox(size), red, resting);
  Material blue;
  blue.albedo = {0.02f, 0.02f, 0.8f};
  testing::AddObject(scene, "blue box", testing::MakeBox({0.04, 0.04, 0.04}), blue,
                     Eigen::Isometry3d(Eigen::Translation3d(0.15, 0.1, 0.02)));
  const HandModel model = MakeSdh2();
  AnimationScene animation(scene, model);

  InspectionView view;
  view.camera.width = 320;
  view.camera.height = 240;
  view.camera.fx = view.camera.fy = 380;
  view.camera.cx = 159.5;
  view.camera.cy = 119.5;
  view.world_from_cam = LookAt({0.45, -0.1, 0.12}, {0, 0, 0.08});
  InspectionRenderOptions exact;
  exact.samples = 1;
  InspectionRenderer renderer(exact);

  // The hand above the box, palm down, fingers open (in view, but not over the box's sides).
  Eigen::Isometry3d world_from_hand = Eigen::Isometry3d::Identity();
  world_from_hand.translation() = Eigen::Vector3d(0, 0, 0.32);
  world_from_hand.linear() = RotationFromRpy(3.14159, 0, 0);
  const HandKinematics fk = ForwardKinematics(model, JointVector::Zero());
  const auto dir = testing::ScratchDir();
  for (const double lift : {0.0, 0.05}) {
    AnimationPose pose;
    pose.time = lift;
    pose.phase = lift > 0 ? "lift" : "start";
    Eigen::Isometry3d lifted = resting;
    lifted.translation().z() += lift;
    for (const Eigen::Isometry3d& h : fk.hand_from_link) {
      pose.world_from_link.push_back(Eigen::Isometry3d(Eigen::Translation3d(0, 0, lift)) *
                                     world_from_hand * h);
    }
    pose.world_from_object = {lifted};  // the blue box has no recorded pose
    const cv::Mat image = renderer.Render(animation.Frame(pose), view);
    WritePng(dir / ("animation-lift-" + std::to_string(static_cast<int>(lift * 100)) + ".png"),
             image);
    const cv::Rect drawn = RedBounds(image);
    const cv::Rect expected = ProjectedBounds(view, lifted, size);
    EXPECT_NEAR(drawn.x, expected.x, 1) << "lift " << lift;
    EXPECT_NEAR(drawn.y, expected.y, 1) << "lift " << lift;
    EXPECT_NEAR(drawn.br().x, expected.br().x, 1) << "lift " << lift;
    EXPECT_NEAR(drawn.br().y, expected.br().y, 1) << "lift " << lift;
    // The blue box stays where the scene puts it: its centre pixel is blue.
    const Eigen::Vector2d blue_uv =
        view.camera.Project(view.world_from_cam.inverse() * Eigen::Vector3d(0.15, 0.1, 0.02));
    const cv::Vec3b p = image.at<cv::Vec3b>(static_cast<int>(std::lround(blue_uv.y())),
                                            static_cast<int>(std::lround(blue_uv.x())));
    EXPECT_GT(p[0], 3 * p[2]) << "blue box not at its scene pose, lift " << lift;
  }
}

}  // namespace
}  // namespace ecvgrasp
