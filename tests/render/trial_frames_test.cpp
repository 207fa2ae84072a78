// SPDX-License-Identifier: MIT
// A real trial's recorded frames (core/sim: the SDH-2 lifting a 6 cm box 12 cm) drawn as an
// animation: in the first and last picked frames the box covers the pixels its recorded pose
// projects to (within 1 px), it rises on screen by the projected lift, and the hand is drawn.
// The report's strip of the same trial (MakeTrialAnimation, TrialView, RenderStrip, as the
// trial stage makes it) has the asked number of frames, the whole hand and the box in every
// frame, and both move up between the first frame and the last.
#include "render/osmesa/trial_frames.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/common/units.h"
#include "core/geometry/pose.h"
#include "core/io/image_io.h"
#include "core/scene/scene_loader.h"
#include "core/sim/trial.h"
#include "render/osmesa/inspection_renderer.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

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

// Pixels whose centres lie inside the projected bounding box of the object's parts at
// `world_from_object`.
cv::Rect Projected(const InspectionView& view, const SceneObject& object,
                   const Eigen::Isometry3d& world_from_object) {
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  std::vector<Eigen::Vector3f> vertices;
  for (const MeshPart& part : object.parts) {
    vertices.insert(vertices.end(), part.mesh.vertices.begin(), part.mesh.vertices.end());
  }
  for (const Eigen::Vector3f& p : vertices) {
    const Eigen::Vector2d uv =
        view.camera.Project(view.world_from_cam.inverse() * (world_from_object * p.cast<double>()));
    u0 = std::min(u0, uv.x());
    u1 = std::max(u1, uv.x());
    v0 = std::min(v0, uv.y());
    v1 = std::max(v1, uv.y());
  }
  const int c0 = int(std::ceil(u0)), c1 = int(std::floor(u1));
  const int r0 = int(std::ceil(v0)), r1 = int(std::floor(v1));
  return {c0, r0, c1 - c0 + 1, r1 - r0 + 1};
}

Scene LoadBox6() {
  SceneLoadOptions load;
  load.texels_per_metre = 50;
  return LoadScene(testing::SourceDir() / "tests/data/sim/box6.json", load);
}

// Two-finger grasp across the box's +-x faces at its top edge, hand from above.
TrialRun LiftBox6(const Scene& scene, const HandModel& hand) {
  TrialGrasp g;
  g.id = 1;
  g.type = "test2";
  g.fingers = 2;
  g.world_from_hand.linear() = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  g.contacts = {{{-0.03, 0, 0.12}, {1, 0, 0}}, {{0.03, 0, 0.12}, {-1, 0, 0}}};
  return RunTrial(MakeSimSceneModel(scene, {}), hand, g, {});
}

void PaintRed(Scene& scene) {
  for (MeshPart& part : scene.objects[0].parts) {
    part.material.albedo = {0.8f, 0.02f, 0.02f};
    part.material.texture.reset();
    part.mesh.colours.clear();
    part.material.specular = 0;
  }
}

// Pixels of the hand (grey, AnimationScene's colour; the table is darker, the background
// lighter).
cv::Mat HandMask(const cv::Mat& bgr) {
  cv::Mat grey;
  cv::inRange(bgr, cv::Scalar(120, 120, 120), cv::Scalar(200, 200, 200), grey);
  return grey;
}

TEST(TrialFramesTest, RecordedLiftIsDrawnWhereTheBoxWas) {
  Scene scene = LoadBox6();
  const HandModel hand = MakeSdh2();
  const TrialRun run = LiftBox6(scene, hand);
  ASSERT_EQ(run.result.outcome, TrialOutcome::kNoSlip) << run.result;
  ASSERT_GE(run.frames.frames.size(), 30u);

  const std::vector<size_t> picked = PickAnimationFrames(FrameTimes(run.frames), 16);
  ASSERT_EQ(picked.size(), 16u);
  const std::vector<AnimationPose> poses = AnimationPoses(run.frames, hand, 1, picked);
  ASSERT_EQ(poses.size(), 16u);
  for (const AnimationPose& p : poses) {
    ASSERT_EQ(p.world_from_link.size(), hand.links.size());
    ASSERT_EQ(p.world_from_object.size(), 1u);
  }
  EXPECT_EQ(poses.front().phase, "start");
  EXPECT_NEAR(poses.back().time, run.frames.frames.back().time, 1e-6);
  // The recorded box rose 12 cm (5 mm slack) from the first picked frame to the last.
  EXPECT_NEAR(poses.back().world_from_object[0].translation().z() -
                  poses.front().world_from_object[0].translation().z(),
              0.12, 0.005);

  PaintRed(scene);
  AnimationScene animation(scene, hand);
  InspectionView view;
  view.camera.width = 320;
  view.camera.height = 320;
  view.camera.fx = view.camera.fy = 300;
  view.camera.cx = view.camera.cy = 159.5;
  // From the side (+y), level with the lift's middle, so the fingers (at +-x) hide no box edge
  // that bounds it and the hand above it is in view.
  view.world_from_cam = LookAt({0.05, -0.75, 0.2}, {0, 0, 0.16});
  InspectionRenderOptions exact;
  exact.samples = 1;
  InspectionRenderer renderer(exact);
  const auto dir = testing::ScratchDir();
  cv::Rect first, last;
  for (size_t k : {size_t{0}, poses.size() - 1}) {
    const cv::Mat image = renderer.Render(animation.Frame(poses[k]), view);
    WritePng(dir / ("trial-frame-" + std::to_string(k) + ".png"), image);
    const cv::Rect drawn = RedBounds(image);
    const cv::Rect expected = Projected(view, scene.objects[0], poses[k].world_from_object[0]);
    // The fingertips may hide the top corners: compare the bottom edge and the width at the
    // box's foot, which nothing covers.
    EXPECT_NEAR(drawn.br().y, expected.br().y, 1) << "frame " << k;
    EXPECT_NEAR(drawn.x, expected.x, 1) << "frame " << k;
    EXPECT_NEAR(drawn.br().x, expected.br().x, 1) << "frame " << k;
    (k == 0 ? first : last) = drawn;
    // The hand: grey pixels above the box.
    const cv::Mat grey = HandMask(image);
    EXPECT_GT(cv::countNonZero(grey(cv::Rect(0, 0, 320, std::max(1, drawn.y)))), 200)
        << "no hand above the box in frame " << k;
  }
  // 12 cm at 0.75 m with f = 300 px is about 48 px.
  EXPECT_NEAR(first.br().y - last.br().y, 300 * 0.12 / 0.75, 6);
}

TEST(TrialFramesTest, ReportStripShowsTheHandLiftingTheBox) {
  Scene scene = LoadBox6();
  const HandModel hand = MakeSdh2();
  const TrialRun run = LiftBox6(scene, hand);
  ASSERT_EQ(run.result.outcome, TrialOutcome::kNoSlip) << run.result;
  PaintRed(scene);

  const int kFrames = 12, kWidth = 320, kHeight = 240;
  const TrialAnimation animation = MakeTrialAnimation(run.frames, hand, 1, kFrames);
  ASSERT_EQ(animation.poses.size(), size_t{kFrames});
  ASSERT_EQ(animation.labels.size(), size_t{kFrames});
  EXPECT_EQ(animation.labels.front().substr(0, 6), "0.00 s");
  const AnimationScene drawn(scene, hand);
  // From the -y side, 25 degrees up, as the trial stage looks across a grasp's contacts.
  const InspectionView view =
      TrialView(drawn, animation.poses, Eigen::Vector3d::UnitZ(), {0.2, -1, 0}, kWidth, kHeight);
  EXPECT_EQ(view.camera.width, kWidth);
  EXPECT_EQ(view.camera.height, kHeight);
  InspectionRenderer renderer;
  const cv::Mat strip =
      RenderStrip(renderer, view, kFrames, [&](int k) { return drawn.Frame(animation.poses[k]); });
  WritePng(testing::ScratchDir() / "trial-strip.png", strip);
  ASSERT_EQ(strip.cols, kFrames * kWidth);
  ASSERT_EQ(strip.rows, kHeight);
  ASSERT_EQ(strip.type(), CV_8UC3);
  auto frame = [&](int k) { return strip(cv::Rect(k * kWidth, 0, kWidth, kHeight)); };

  // Every frame shows the box and the whole hand (the view holds the whole trial).
  std::vector<cv::Rect> box(kFrames), hand_box(kFrames);
  for (int k = 0; k < kFrames; ++k) {
    box[k] = RedBounds(frame(k));
    const cv::Mat grey = HandMask(frame(k));
    hand_box[k] = cv::boundingRect(grey);
    EXPECT_GT(box[k].area(), 200) << "frame " << k;
    EXPECT_GT(cv::countNonZero(grey), 500) << "frame " << k;
    EXPECT_GT(hand_box[k].y, 0) << "hand cut off at the top in frame " << k;
    EXPECT_GT(hand_box[k].x, 0) << "hand cut off on the left in frame " << k;
    EXPECT_LT(hand_box[k].br().x, kWidth) << "hand cut off on the right in frame " << k;
  }
  // The hand moves: many pixels change from the first frame to the last, and the hand's
  // pixels rise.
  cv::Mat diff, changed;
  cv::absdiff(frame(0), frame(kFrames - 1), diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  cv::threshold(diff, changed, 30, 255, cv::THRESH_BINARY);
  EXPECT_GT(cv::countNonZero(changed), 2000);
  EXPECT_LT(hand_box[kFrames - 1].y, hand_box[0].y - 10);
  // The box rises on screen by its recorded lift projected into the view (3 px slack: the
  // box's lowest pixel is a corner, not its origin).
  auto projected_v = [&](const AnimationPose& p) {
    return view.camera.Project(view.world_from_cam.inverse() * p.world_from_object[0].translation())
        .y();
  };
  const double rise = projected_v(animation.poses.front()) - projected_v(animation.poses.back());
  EXPECT_GT(rise, 20) << "a 12 cm lift";
  EXPECT_NEAR(box[0].br().y - box[kFrames - 1].br().y, rise, 3);
}

}  // namespace
}  // namespace ecvgrasp
