// SPDX-License-Identifier: MIT
// Real-looking input: pairs read from disk with their calibration, rectified when needed, and
// the bad inputs a user can give (each an InputError naming what is wrong).
#include "core/stereo/rectify.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "core/edges/edge_branch.h"
#include "render/embree/stereo_renderer.h"
#include "tests/edges/edge_test_scene.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {
namespace fs = std::filesystem;

double NearestSurfaceDepthError(const cv::Mat& depth, const Eigen::Vector2d& uv, double z) {
  const int cu = static_cast<int>(std::lround(uv.x())), cv_ = static_cast<int>(std::lround(uv.y()));
  double best = 1e9;
  for (int dv = -2; dv <= 2; ++dv) {
    for (int du = -2; du <= 2; ++du) {
      const int x = cu + du, y = cv_ + dv;
      if (x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) continue;
      const float d = depth.at<float>(y, x);
      if (d > 0) best = std::min(best, std::abs(z - d));
    }
  }
  return best;
}

// Median depth error of the segments, looked up in `gt` through the original camera `cam`
// (the segments' frame must be the one `gt` was rendered in).
double MedianDepthError(const std::vector<LineSegment3D>& segments, const cv::Mat& gt,
                        const PinholeCamera& cam) {
  std::vector<double> e;
  for (const LineSegment3D& s : segments) {
    e.push_back(NearestSurfaceDepthError(gt, cam.Project(s.position), s.position.z()));
  }
  if (e.empty()) return 1e9;
  std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
  return e[e.size() / 2];
}

class RealPair : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // The sensor-noise model is on: the pair looks like a camera's, not like a clean render.
    frame_ = new StereoFrame(RenderStereo(testing::EdgeTestScene(), RenderOptions{}));
  }
  static void TearDownTestSuite() { delete frame_; }
  static StereoFrame* frame_;
};
StereoFrame* RealPair::frame_ = nullptr;

TEST_F(RealPair, RectifiedPairFromDiskGivesSegmentsAtTheRightDepth) {
  const fs::path dir = testing::ScratchDir();
  StereoFrame without_gt = *frame_;
  without_gt.gt = GroundTruth{};
  WriteStereoFrame(dir, without_gt);
  const StereoFrame loaded = LoadStereoPair(dir / "left.png", dir / "right.png", dir / "calib.yml");
  EXPECT_EQ(loaded.rig.camera, frame_->rig.camera);
  EXPECT_NEAR(loaded.rig.baseline, frame_->rig.baseline, 1e-12);
  const EdgeBranchResult r = RunEdgeBranch(loaded, EdgeBranchOptions{});
  ASSERT_GE(r.segments.size(), 150u);
  EXPECT_LE(MedianDepthError(r.segments, frame_->gt.depth, frame_->rig.camera), 0.002);
  EXPECT_FALSE(r.contours.empty());
}

// A raw (unrectified, distorted) pair made from the rendered rectified one: the left camera is
// rotated by Q and the right one by Q^T away from the rectified orientation, and both have a
// different K and radial distortion. OpenCV's stereoRectify splits the relative rotation half
// and half, so its rectified frame is the rendered one again (up to the new K).
TEST_F(RealPair, OpenCvStereoYamlIsRectifiedAndGivesSegmentsAtTheRightDepth) {
  const fs::path dir = testing::ScratchDir();
  const PinholeCamera& k0 = frame_->rig.camera;
  cv::Mat rvec = (cv::Mat_<double>(3, 1) << 0.012, -0.018, 0.009);
  cv::Mat q;
  cv::Rodrigues(rvec, q);
  const cv::Mat k_rect = (cv::Mat_<double>(3, 3) << k0.fx, 0, k0.cx, 0, k0.fy, k0.cy, 0, 0, 1);
  const cv::Mat m1 = (cv::Mat_<double>(3, 3) << 1080, 0, 645, 0, 1080, 476, 0, 0, 1);
  const cv::Mat m2 = (cv::Mat_<double>(3, 3) << 1090, 0, 636, 0, 1090, 484, 0, 0, 1);
  const cv::Mat d1 = (cv::Mat_<double>(1, 5) << -0.06, 0.02, 0.0005, -0.0003, 0);
  const cv::Mat d2 = (cv::Mat_<double>(1, 5) << -0.05, 0.015, -0.0004, 0.0002, 0);
  const cv::Size size(k0.width, k0.height);

  // For every raw pixel, where it comes from in the rectified render: undistort, rotate into
  // the rectified frame (x_rect = R_i x_raw), project with the rectified K.
  auto raw_from_rect = [&](const cv::Mat& rect, const cv::Mat& m, const cv::Mat& d,
                           const cv::Mat& rect_from_raw) {
    std::vector<cv::Point2f> raw_px;
    raw_px.reserve(static_cast<size_t>(size.area()));
    for (int y = 0; y < size.height; ++y) {
      for (int x = 0; x < size.width; ++x)
        raw_px.emplace_back(static_cast<float>(x), static_cast<float>(y));
    }
    std::vector<cv::Point2f> rect_px;
    cv::undistortPoints(raw_px, rect_px, m, d, rect_from_raw, k_rect);
    cv::Mat map(size, CV_32FC2);
    for (int y = 0; y < size.height; ++y) {
      for (int x = 0; x < size.width; ++x) {
        const cv::Point2f p = rect_px[static_cast<size_t>(y) * size.width + x];
        map.at<cv::Vec2f>(y, x) = cv::Vec2f(p.x, p.y);
      }
    }
    cv::Mat raw;
    cv::remap(rect, raw, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    return raw;
  };
  // x_rawL = Q x_L0, x_rawR = Q^T x_R0, x_R0 = x_L0 - (B, 0, 0).
  const cv::Mat left_raw = raw_from_rect(frame_->left, m1, d1, q.t());
  const cv::Mat right_raw = raw_from_rect(frame_->right, m2, d2, q);
  const cv::Mat r = q.t() * q.t();
  const cv::Mat b = (cv::Mat_<double>(3, 1) << frame_->rig.baseline, 0, 0);
  const cv::Mat t = -q.t() * b;
  cv::imwrite((dir / "left.png").string(), left_raw);
  cv::imwrite((dir / "right.png").string(), right_raw);
  {
    cv::FileStorage fs((dir / "stereo.yml").string(), cv::FileStorage::WRITE);
    fs << "image_width" << size.width << "image_height" << size.height;
    fs << "M1" << m1 << "D1" << d1 << "M2" << m2 << "D2" << d2 << "R" << r << "T" << t;
  }
  const StereoFrame loaded =
      LoadStereoPair(dir / "left.png", dir / "right.png", dir / "stereo.yml");
  EXPECT_EQ(loaded.left.size(), size);
  EXPECT_NEAR(loaded.rig.baseline, frame_->rig.baseline, 1e-6);
  cv::imwrite((dir / "rectified_left.png").string(), loaded.left);

  const EdgeBranchResult res = RunEdgeBranch(loaded, EdgeBranchOptions{});
  ASSERT_GE(res.segments.size(), 100u);
  // The rectified frame is the rendered one: look the depths up in the ground truth.
  const double median = MedianDepthError(res.segments, frame_->gt.depth, frame_->rig.camera);
  EXPECT_LE(median, 0.003) << "median depth error " << median * 1000 << " mm";
}

// Expects InputError from `f` whose message contains every one of `words`.
template <class F>
void ExpectInputError(F&& f, std::initializer_list<const char*> words) {
  try {
    f();
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string what = std::string(e.what()) + " " + e.where() + " " + e.field();
    for (const char* w : words)
      EXPECT_NE(what.find(w), std::string::npos) << what << " lacks " << w;
  }
}

// One matrix of an OpenCV FileStorage YAML file.
std::string YamlMatrix(const std::string& name, int rows, int cols, const std::string& data) {
  return name + ": !!opencv-matrix\n  rows: " + std::to_string(rows) +
         "\n  cols: " + std::to_string(cols) + "\n  dt: d\n  data: [" + data + "]\n";
}

// OpenCV's usual two-camera YAML for 64 x 48 px cameras, with fields left out on request.
struct StereoYaml {
  int width = 64, height = 48;
  std::string t = "-0.1, 0, 0";
  bool distortion = true;
  bool m2 = true;

  std::string Text() const {
    const std::string k = "60, 0, 32, 0, 60, 24, 0, 0, 1";
    std::string y = "image_width: " + std::to_string(width) +
                    "\nimage_height: " + std::to_string(height) + "\n" + YamlMatrix("M1", 3, 3, k);
    if (distortion) y += YamlMatrix("D1", 1, 5, "0, 0, 0, 0, 0");
    if (m2) y += YamlMatrix("M2", 3, 3, k);
    if (distortion) y += YamlMatrix("D2", 1, 5, "0, 0, 0, 0, 0");
    y += YamlMatrix("R", 3, 3, "1, 0, 0, 0, 1, 0, 0, 0, 1");
    return y + YamlMatrix("T", 3, 1, t);
  }
};

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::ScratchDir();
    cv::Mat img(48, 64, CV_8UC3, cv::Scalar(80, 120, 160));
    cv::imwrite((dir_ / "left.png").string(), img);
    cv::imwrite((dir_ / "right.png").string(), img);
    StereoRig rig;
    rig.camera = PinholeCamera{64, 48, 60, 60, 32, 24};
    WriteCalibration(dir_ / "calib.yml", rig);
  }
  void WriteYaml(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << "%YAML:1.0\n---\n" << text;
  }
  void Load(const std::string& calib, const std::string& left = "left.png",
            const std::string& right = "right.png") {
    LoadStereoPair(dir_ / left, dir_ / right, dir_ / calib);
  }
  fs::path dir_;
};

TEST_F(BadInput, MismatchedImageSizes) {
  cv::imwrite((dir_ / "right.png").string(), cv::Mat(48, 60, CV_8UC3, cv::Scalar(1, 2, 3)));
  ExpectInputError([&] { Load("calib.yml"); }, {"right.png", "60x48", "64x48"});
  WriteYaml("stereo.yml", StereoYaml{}.Text());
  ExpectInputError([&] { Load("stereo.yml"); }, {"right.png", "60x48", "64x48"});
  StereoFrame f;
  f.left = cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(0));
  f.right = cv::Mat(48, 60, CV_8UC3, cv::Scalar::all(0));
  f.rig.camera = PinholeCamera{64, 48, 60, 60, 32, 24};
  ExpectInputError([&] { RunEdgeBranch(f, EdgeBranchOptions{}); }, {"--right", "differs"});
}

TEST_F(BadInput, ImageSizeDisagreesWithCalibration) {
  StereoYaml y;
  y.width = 640;
  y.height = 480;
  WriteYaml("stereo.yml", y.Text());
  ExpectInputError([&] { Load("stereo.yml"); }, {"64x48", "640x480"});
}

TEST_F(BadInput, MissingCalibrationFields) {
  StereoYaml y;
  y.m2 = false;
  WriteYaml("stereo.yml", y.Text());
  ExpectInputError([&] { Load("stereo.yml"); }, {"stereo.yml", "M2"});
  WriteYaml("nosize.yml",
            YamlMatrix("K", 3, 3, "60, 0, 32, 0, 60, 24, 0, 0, 1") + "baseline: 0.1\n");
  ExpectInputError([&] { Load("nosize.yml"); }, {"nosize.yml", "image_width"});
  ExpectInputError([&] { Load("missing.yml"); }, {"missing.yml", "not found"});
}

TEST_F(BadInput, NonRectifiedPairWithoutDistortion) {
  StereoYaml y;
  y.distortion = false;
  WriteYaml("stereo.yml", y.Text());
  ExpectInputError([&] { Load("stereo.yml"); }, {"stereo.yml", "D1", "distortion"});
}

TEST_F(BadInput, VerticalOrSwappedRig) {
  StereoYaml y;
  y.t = "0, -0.1, 0";
  WriteYaml("vertical.yml", y.Text());
  ExpectInputError([&] { Load("vertical.yml"); }, {"vertical.yml", "T", "horizontal"});
  y.t = "0.1, 0, 0";
  WriteYaml("swapped.yml", y.Text());
  ExpectInputError([&] { Load("swapped.yml"); }, {"swapped.yml", "T", "swap"});
}

TEST_F(BadInput, EmptyImages) {
  std::ofstream(dir_ / "empty.png").close();  // a zero-byte file
  ExpectInputError([&] { Load("calib.yml", "empty.png"); }, {"--left", "empty.png"});
  ExpectInputError([&] { Load("calib.yml", "left.png", "nothing.png"); },
                   {"--right", "nothing.png"});
  // Unrectified pairs too.
  WriteYaml("stereo.yml", StereoYaml{}.Text());
  ExpectInputError([&] { Load("stereo.yml", "empty.png"); }, {"--left", "empty.png"});
  ExpectInputError([&] { RunEdgeBranch(StereoFrame{}, EdgeBranchOptions{}); }, {"--left", "empty"});
}

TEST(EdgeOptions, OverridesAndJson) {
  EdgeBranchOptions o;
  std::vector<OptionOverride> overrides = {ParseOverride("primitives.spacing=8"),
                                           ParseOverride("matching.z_max=2.5"),
                                           ParseOverride("relations.max_colour_distance=12")};
  ApplyStageOverrides(overrides, o);
  o.Check();
  EXPECT_DOUBLE_EQ(o.primitives.spacing, 8);
  EXPECT_DOUBLE_EQ(o.matching.z_max, 2.5);
  EXPECT_DOUBLE_EQ(o.relations.max_colour_distance, 12);
  for (const auto& ov : overrides) EXPECT_TRUE(ov.used);
  const nlohmann::json j = StageOptionsToJson(o);
  EXPECT_DOUBLE_EQ(j["primitives"]["spacing"].get<double>(), 8);
  EXPECT_EQ(j.size(), StageNames(o).size());
  for (const std::string& stage : StageNames(o)) EXPECT_TRUE(j.contains(stage)) << stage;

  std::vector<OptionOverride> unknown = {ParseOverride("contours.no_such=1")};
  ExpectInputError([&] { ApplyStageOverrides(unknown, o); }, {"contours.no_such"});
  std::vector<OptionOverride> bad = {ParseOverride("matching.z_min=3")};  // beyond z_max
  ExpectInputError(
      [&] {
        ApplyStageOverrides(bad, o);
        o.Check();
      },
      {"matching.z_max"});
}

}  // namespace
}  // namespace ecvgrasp
