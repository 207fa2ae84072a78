// SPDX-License-Identifier: MIT
// Texlets on synthetic disparity maps of known planes: the adaptive normal support
// (TexletOptions::normal_support) widens a noisy texlet's normal fit, leaves a clean one to its
// cell, keeps every texlet's position its cell's own, and stops at a fold.
#include "core/texture/texlet.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "core/common/units.h"

namespace ecvgrasp {
namespace {

StereoRig Rig(int width, int height, double f) {
  StereoRig rig;
  rig.camera.width = width;
  rig.camera.height = height;
  rig.camera.fx = rig.camera.fy = f;
  rig.camera.cx = width / 2.0;
  rig.camera.cy = height / 2.0;
  rig.baseline = 0.12;
  return rig;
}

// A 3D plane n.x + e = 0 (left camera frame, n unit and towards the camera).
struct Plane {
  Eigen::Vector3d n;
  double e;
};

// The plane with unit normal `n` through the point on the optical axis at depth z.
Plane PlaneThrough(const Eigen::Vector3d& n, double z) {
  return {n.normalized(), -n.normalized().z() * z};
}

// Disparity of the plane that `plane_at(u)` picks for each pixel, plus Gaussian noise of
// sigma px (independent per pixel, fixed seed).
cv::Mat PlaneDisparity(const StereoRig& rig, const std::function<const Plane&(int u)>& plane_at,
                       double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  const PinholeCamera& cam = rig.camera;
  cv::Mat d(cam.height, cam.width, CV_32FC1);
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const Plane& p = plane_at(u);
      const Eigen::Vector3d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      const double z = -p.e / p.n.dot(ray);
      d.at<float>(v, u) = static_cast<float>(rig.DisparityFromDepth(z) + noise(rng));
    }
  }
  return d;
}

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * kRadToDeg;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 1e9;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Texlets of both option sets over the same disparity map, cell by cell.
struct Compared {
  std::vector<Texlet> alone;  // normal_support 1: the cell alone
  std::vector<Texlet> adaptive;
};
Compared Extract(const StereoRig& rig, const cv::Mat& disparity,
                 const TexletOptions& adaptive = TexletOptions{}) {
  const cv::Mat grey(rig.camera.height, rig.camera.width, CV_8UC3, cv::Scalar(128, 128, 128));
  TexletOptions alone;
  alone.normal_support = 1;
  Compared c{ExtractTexlets(grey, disparity, rig, alone),
             ExtractTexlets(grey, disparity, rig, adaptive)};
  return c;
}

// Depth error (m) of a texlet against the plane along its pixel's ray.
double DepthError(const StereoRig& rig, const Plane& plane, const Texlet& t) {
  const PinholeCamera& cam = rig.camera;
  const Eigen::Vector3d ray((t.pixel.x() - cam.cx) / cam.fx, (t.pixel.y() - cam.cy) / cam.fy, 1);
  return std::abs(t.position.z() + plane.e / plane.n.dot(ray));
}

const Eigen::Vector3d kTilted = Eigen::Vector3d(0.0, -std::sin(0.5), -std::cos(0.5));

// The tilted plane 3 m away at 640x480 with 0.3 px of disparity noise.
struct FarPlane {
  StereoRig rig;
  Plane plane;
  cv::Mat disparity;
};
FarPlane FarNoisyPlane() {
  FarPlane f{Rig(640, 480, 550), PlaneThrough(kTilted, 3.0), cv::Mat()};
  f.disparity = PlaneDisparity(
      f.rig, [&](int) -> const Plane& { return f.plane; }, 0.3, 7);
  return f;
}

// 3 m away at 640x480 one cell (3 px radius) sees 0.3 px of noise as tens of degrees of tilt;
// the adaptive support cuts that error to a few degrees, and its wider plane (which agrees with
// the cell's within the cell's noise here) gives a better depth too.
TEST(Texlets, FarNoisyPlaneGetsNormalsAndDepthsFromAWiderSupport) {
  const FarPlane far = FarNoisyPlane();
  const StereoRig& rig = far.rig;
  const Plane& plane = far.plane;
  const cv::Mat& d = far.disparity;
  const Compared c = Extract(rig, d);
  ASSERT_GT(c.alone.size(), 2000u);
  ASSERT_EQ(c.alone.size(), c.adaptive.size());
  std::vector<double> err_alone, err_adaptive, sigma_alone, sigma_adaptive, depth_alone,
      depth_adaptive;
  for (size_t i = 0; i < c.alone.size(); ++i) {
    const Texlet& a = c.alone[i];
    const Texlet& b = c.adaptive[i];
    ASSERT_EQ(a.grid_row, b.grid_row);
    ASSERT_EQ(a.grid_col, b.grid_col);
    ASSERT_EQ(a.pixel, b.pixel);
    depth_alone.push_back(DepthError(rig, plane, a));
    depth_adaptive.push_back(DepthError(rig, plane, b));
    err_alone.push_back(AngleDeg(a.normal, plane.n));
    err_adaptive.push_back(AngleDeg(b.normal, plane.n));
    sigma_alone.push_back(a.normal_sigma * kRadToDeg);
    sigma_adaptive.push_back(b.normal_sigma * kRadToDeg);
  }
  const TexletOptions defaults;
  const double allowed = defaults.link_max_angle_deg / defaults.link_noise_sigmas;
  std::printf(
      "normal error median: cell alone %.1f deg (sigma %.1f), adaptive %.1f deg "
      "(sigma %.1f); the angle test allows %.1f deg of sigma\n",
      Median(err_alone), Median(sigma_alone), Median(err_adaptive), Median(sigma_adaptive),
      allowed);
  EXPECT_GT(Median(err_alone), 20.0);
  EXPECT_LT(Median(err_adaptive), 0.25 * Median(err_alone));
  EXPECT_LT(Median(err_adaptive), 8.0);
  // Its own estimate of that noise falls with it (it counts neighbouring pixels as correlated,
  // as the matcher's are, so with this independent noise it stays above the true error).
  EXPECT_LT(Median(sigma_adaptive), 0.25 * Median(sigma_alone));
  std::printf("depth error median: cell alone %.1f mm, adaptive %.1f mm\n",
              1000 * Median(depth_alone), 1000 * Median(depth_adaptive));
  EXPECT_LT(Median(depth_adaptive), 0.6 * Median(depth_alone));
}

// normal_support_position_sigmas = 0: a widened texlet keeps its cell's position, disparity and
// depth noise; only its normal comes from the wider support.
TEST(Texlets, WithoutTheWidePositionTexletsKeepTheirCellsPositions) {
  const FarPlane far = FarNoisyPlane();
  const StereoRig& rig = far.rig;
  const cv::Mat& d = far.disparity;
  TexletOptions cell_positions;
  cell_positions.normal_support_position_sigmas = 0;
  const Compared c = Extract(rig, d, cell_positions);
  ASSERT_EQ(c.alone.size(), c.adaptive.size());
  int widened = 0;
  for (size_t i = 0; i < c.alone.size(); ++i) {
    EXPECT_EQ(c.alone[i].position, c.adaptive[i].position);
    EXPECT_EQ(c.alone[i].disparity, c.adaptive[i].disparity);
    EXPECT_EQ(c.alone[i].depth_sigma, c.adaptive[i].depth_sigma);
    widened += c.alone[i].normal != c.adaptive[i].normal;
  }
  EXPECT_GT(widened, static_cast<int>(c.alone.size()) / 2);
}

// Near and clean, a cell's own normal is within the angle test's noise: nothing widens.
TEST(Texlets, NearCleanPlaneKeepsEachCellsOwnNormal) {
  const StereoRig rig = Rig(1280, 960, 1100);
  const Plane plane = PlaneThrough(kTilted, 0.6);
  const cv::Mat d = PlaneDisparity(
      rig, [&](int) -> const Plane& { return plane; }, 0.05, 11);
  const Compared c = Extract(rig, d);
  ASSERT_GT(c.alone.size(), 5000u);
  ASSERT_EQ(c.alone.size(), c.adaptive.size());
  for (size_t i = 0; i < c.alone.size(); ++i) {
    EXPECT_EQ(c.alone[i].normal, c.adaptive[i].normal) << c.alone[i];
    EXPECT_EQ(c.alone[i].normal_sigma, c.adaptive[i].normal_sigma) << c.alone[i];
  }
}

// SGBM bends a slanted face's disparities over about a cell, which the cell's residuals do not
// show: with slant_gradient_noise (0.5 here; off by default) a cell's normal noise carries
// 0.5 |g|^2 on each gradient component. A
// face seen at 66 deg (the box side turned 30 deg off the view, |g| about 0.45 px/px at 0.6 m)
// gets a cell normal_sigma several times the clean fit's; a fronto-parallel one (g = 0 but for
// the noise) keeps it.
TEST(Texlets, ASlantedCellsNormalNoiseGrowsWithItsDisparityGradient) {
  const StereoRig rig = Rig(1280, 960, 1100);
  const Eigen::Vector3d steep =
      Eigen::AngleAxisd(66 * kDegToRad, Eigen::Vector3d::UnitY()) * Eigen::Vector3d(0, 0, -1);
  const cv::Mat grey(rig.camera.height, rig.camera.width, CV_8UC3, cv::Scalar(128, 128, 128));
  TexletOptions with, without;
  with.normal_support = without.normal_support = 1;  // the cell alone
  with.slant_gradient_noise = 0.5;
  without.slant_gradient_noise = 0;
  for (const Eigen::Vector3d& n : {steep, Eigen::Vector3d(0, 0, -1)}) {
    const Plane plane = PlaneThrough(n, 0.6);
    const cv::Mat d = PlaneDisparity(
        rig, [&](int) -> const Plane& { return plane; }, 0.05, 17);
    const std::vector<Texlet> a = ExtractTexlets(grey, d, rig, with);
    const std::vector<Texlet> b = ExtractTexlets(grey, d, rig, without);
    ASSERT_GT(a.size(), 1000u);
    ASSERT_EQ(a.size(), b.size());
    std::vector<double> ratio;
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].normal, b[i].normal);
      ratio.push_back(a[i].normal_sigma / b[i].normal_sigma);
    }
    const bool fronto = n.z() < -0.999;
    std::printf("%s plane: cell normal_sigma with / without the slant noise, median %.2f\n",
                fronto ? "fronto-parallel" : "66 deg", Median(ratio));
    if (fronto) {
      EXPECT_LT(Median(ratio), 1.01);
    } else {
      EXPECT_GT(Median(ratio), 3.0);
    }
  }
}

// Two noisy faces 60 deg apart meet in a vertical fold: a texlet next to it (its cell on one
// face, up to three cells away) widens its support on its own face only: the pixels it takes in
// lie on its latest plane. (The stop on the wider plane's residuals, normal_support_rms_ratio,
// matters where the faces are nearly coplanar near the fold and the noise is low; GraspDemo's
// box top edges show it, this pair does not.)
TEST(Texlets, AdaptiveSupportStaysOnItsOwnFaceAtAFold) {
  const StereoRig rig = Rig(640, 480, 550);
  const Eigen::Vector3d left_n =
      Eigen::AngleAxisd(0.5236, Eigen::Vector3d::UnitY()) * Eigen::Vector3d(0, 0, -1);
  const Eigen::Vector3d right_n =
      Eigen::AngleAxisd(-0.5236, Eigen::Vector3d::UnitY()) * Eigen::Vector3d(0, 0, -1);
  // Both through the optical axis at 3 m: the fold is the image's middle column (a ridge).
  const Plane left = PlaneThrough(left_n, 3.0), right = PlaneThrough(right_n, 3.0);
  const double fold_u = rig.camera.cx;
  const cv::Mat d = PlaneDisparity(
      rig, [&](int u) -> const Plane& { return u < fold_u ? left : right; }, 0.3, 13);
  const Compared c = Extract(rig, d);
  const HexGrid grid = HexGrid::For(rig.camera.width, rig.camera.height, TexletOptions{});
  std::vector<double> err, toward_other;
  for (const Texlet& t : c.adaptive) {
    const double from_fold = t.cell_centre.x() - fold_u;
    if (std::abs(from_fold) < grid.radius || std::abs(from_fold) > 3 * grid.col_pitch) continue;
    const Eigen::Vector3d& own = from_fold < 0 ? left.n : right.n;
    const Eigen::Vector3d& other = from_fold < 0 ? right.n : left.n;
    err.push_back(AngleDeg(t.normal, own));
    toward_other.push_back(AngleDeg(t.normal, other) < AngleDeg(t.normal, own) ? 1.0 : 0.0);
  }
  ASSERT_GT(err.size(), 400u);
  double share_other = 0;
  for (double x : toward_other) share_other += x;
  share_other /= static_cast<double>(toward_other.size());
  std::printf("fold: median normal error %.1f deg, %.1f%% closer to the other face\n", Median(err),
              100 * share_other);
  EXPECT_LT(Median(err), 8.0);
  EXPECT_LT(share_other, 0.02);
}

}  // namespace
}  // namespace ecvgrasp
