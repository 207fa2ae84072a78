// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <random>

#include "core/geometry/camera.h"
#include "core/geometry/colour.h"
#include "core/geometry/plane.h"
#include "core/geometry/pose.h"

namespace ecvgrasp {
namespace {

TEST(Camera, ProjectAndRayAreInverse) {
  PinholeCamera cam;
  const Eigen::Vector3d p(0.1, -0.05, 0.6);
  const Eigen::Vector2d uv = cam.Project(p);
  EXPECT_NEAR(uv.x(), 1100 * 0.1 / 0.6 + 640, 1e-9);
  EXPECT_NEAR(uv.y(), 1100 * -0.05 / 0.6 + 480, 1e-9);
  const Eigen::Vector3d back = cam.RayZ1(uv.x(), uv.y()) * p.z();
  EXPECT_LT((back - p).norm(), 1e-12);
}

TEST(Camera, StereoDisparityIsFocalTimesBaselineOverDepth) {
  StereoRig rig;
  const Eigen::Vector3d p(0.03, 0.02, 0.65);
  const double d = rig.camera.Project(p).x() - rig.ProjectRight(p).x();
  EXPECT_NEAR(d, rig.DisparityFromDepth(0.65), 1e-9);
  EXPECT_NEAR(rig.camera.Project(p).y(), rig.ProjectRight(p).y(), 1e-12);
  const Eigen::Vector2d uv = rig.camera.Project(p);
  EXPECT_LT((rig.Triangulate(uv.x(), uv.y(), d) - p).norm(), 1e-9);
  // P2 maps the same point to the right pixel (OpenCV stereoRectify convention).
  const Eigen::Vector3d h = rig.P2() * p.homogeneous();
  EXPECT_NEAR(h.x() / h.z(), rig.ProjectRight(p).x(), 1e-9);
}

// A right principal point 13.25 px to the right of the left one (doffs = cx_right - cx_left,
// Middlebury's convention): measured disparity u_left - u_right = fx B / Z - doffs.
TEST(Camera, RightPrincipalPointOffsetShiftsMeasuredDisparityByDoffs) {
  StereoRig rig;
  rig.doffs = 13.25;
  const Eigen::Vector3d p(0.03, 0.02, 0.65);
  const double fb_over_z = rig.camera.fx * rig.baseline / 0.65;
  EXPECT_NEAR(rig.ProjectRight(p).x(), rig.camera.Project(p).x() - fb_over_z + 13.25, 1e-9);
  const double d = rig.camera.Project(p).x() - rig.ProjectRight(p).x();
  EXPECT_NEAR(d, fb_over_z - 13.25, 1e-9);
  EXPECT_NEAR(rig.DisparityFromDepth(0.65), d, 1e-9);
  EXPECT_NEAR(rig.DepthFromDisparity(d), 0.65, 1e-12);
  const Eigen::Vector2d uv = rig.camera.Project(p);
  EXPECT_LT((rig.Triangulate(uv.x(), uv.y(), d) - p).norm(), 1e-9);
  // P2 carries the right principal point (stereoRectify without CALIB_ZERO_DISPARITY).
  EXPECT_DOUBLE_EQ(rig.P2()(0, 2), rig.camera.cx + 13.25);
  const Eigen::Vector3d h = rig.P2() * p.homogeneous();
  EXPECT_NEAR(h.x() / h.z(), rig.ProjectRight(p).x(), 1e-9);
  // The right camera: the left one with cx moved; its ray through the right pixel meets p.
  const PinholeCamera right = rig.RightCamera();
  EXPECT_DOUBLE_EQ(right.cx, rig.camera.cx + 13.25);
  const Eigen::Vector2d ur = rig.ProjectRight(p);
  const Eigen::Vector3d ray = right.RayZ1(ur.x(), ur.y()) * p.z();
  EXPECT_LT((ray + Eigen::Vector3d(rig.baseline, 0, 0) - p).norm(), 1e-9);
}

TEST(Colour, SrgbRoundTripAndLabReferencePoints) {
  for (float c = 0; c <= 1.0f; c += 0.05f) EXPECT_NEAR(LinearToSrgb(SrgbToLinear(c)), c, 1e-5);
  EXPECT_NEAR(SrgbByteToLinearTable()[255], 1.0f, 1e-6);
  const Eigen::Vector3f white = LinearRgbToLab({1, 1, 1});
  EXPECT_NEAR(white.x(), 100.0f, 0.01f);
  EXPECT_NEAR(white.y(), 0.0f, 0.01f);
  EXPECT_NEAR(white.z(), 0.0f, 0.01f);
  EXPECT_NEAR(LinearRgbToLab({0, 0, 0}).x(), 0.0f, 1e-4);
  // Pure sRGB red: L* 53.24, a* 80.09, b* 67.20.
  const Eigen::Vector3f red = LinearRgbToLab({1, 0, 0});
  EXPECT_NEAR(red.x(), 53.24f, 0.05f);
  EXPECT_NEAR(red.y(), 80.09f, 0.1f);
  EXPECT_NEAR(red.z(), 67.20f, 0.1f);
  EXPECT_GT(DeltaE({1, 0, 0}, {0, 0, 1}), 100.0f);
  EXPECT_NEAR(DeltaE({0.2f, 0.3f, 0.4f}, {0.2f, 0.3f, 0.4f}), 0.0f, 1e-6);
}

TEST(Plane, FitRecoversANoisyPlane) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.0005);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, -0.3, 1).normalized();
  const Eigen::Vector3d c(0.05, 0.02, 0.6);
  const Eigen::Vector3d a = n.unitOrthogonal(), b = n.cross(a);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 400; ++i) pts.push_back(c + 2 * u(rng) * a + u(rng) * b + noise(rng) * n);
  const PlaneFit fit = FitPlane(pts);
  ASSERT_TRUE(fit.valid);
  EXPECT_LT(AngleBetween(fit.normal.dot(n) < 0 ? -fit.normal : fit.normal, n), 0.01);
  EXPECT_LT((fit.centroid - c).norm(), 0.01);
  EXPECT_GT(std::abs(fit.major_axis.dot(a)), 0.99);  // twice the extent along a
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  EXPECT_FALSE(FitPlane(line).valid);
}

TEST(Pose, LookAtPointsTheOpticalAxisAtTheTarget) {
  const Eigen::Vector3d eye(0, -0.65, 0.55), target(0, 0, 0.05);
  const Eigen::Isometry3d world_from_cam = LookAt(eye, target);
  const Eigen::Vector3d t_in_cam = world_from_cam.inverse() * target;
  EXPECT_NEAR(t_in_cam.x(), 0, 1e-12);
  EXPECT_NEAR(t_in_cam.y(), 0, 1e-12);
  EXPECT_GT(t_in_cam.z(), 0);
  // Image "down" (+y) points downward in the world.
  EXPECT_LT((world_from_cam.linear() * Eigen::Vector3d::UnitY()).z(), 0);
  EXPECT_NEAR(world_from_cam.linear().determinant(), 1.0, 1e-12);
  const Eigen::Matrix3d r = RotationFromRpy(0, 0, M_PI / 2);
  EXPECT_LT((r * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
}

}  // namespace
}  // namespace ecvgrasp
