// SPDX-License-Identifier: MIT
// Rectified pinhole stereo pair, OpenCV convention (x right, y down, z forward).
//
// Pixel coordinates: the centre of pixel column c, row r is at (u, v) = (c, r), as in OpenCV;
// pixel (c, r) covers [c - 0.5, c + 0.5) x [r - 0.5, r + 0.5).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

namespace ecvgrasp {

struct PinholeCamera {
  int width = 1280;  // px
  int height = 960;  // px
  double fx = 1100;  // px
  double fy = 1100;  // px
  double cx = 640;   // px
  double cy = 480;   // px

  Eigen::Matrix3d K() const;
  // Pixel of a point in front of the camera (z > 0).
  Eigen::Vector2d Project(const Eigen::Vector3d& p_in_cam) const;
  // Unnormalised ray direction (z = 1) through pixel (u, v).
  Eigen::Vector3d RayZ1(double u, double v) const;
  bool Contains(double u, double v) const;

  bool operator==(const PinholeCamera& o) const;
};

// A rectified stereo rig: both cameras share focal lengths, rows and orientation; the right
// camera centre sits at +baseline along the left camera's x axis, and its principal point at
// cx + doffs (Middlebury's doffs; P2's cx - P1's cx from stereoRectify without
// CALIB_ZERO_DISPARITY; 0 for rendered pairs). Measured disparity
// d = u_left - u_right = fx * B / Z - doffs.
struct StereoRig {
  PinholeCamera camera;    // intrinsics of the left rectified image (and the right's but cx)
  double baseline = 0.12;  // m
  double doffs = 0;        // px: right principal point's x minus the left one's
  // Known for rendered scenes (and calibrated setups); absent for an arbitrary real pair.
  std::optional<Eigen::Isometry3d> world_from_cam;  // left camera
  // Supporting plane n.x + d = 0 in the left camera frame, |n| = 1, n pointing up (away from
  // the table, towards the camera side).
  std::optional<Eigen::Vector4d> table_plane_in_cam;

  // 3x4 projection matrices of the rectified pair, as OpenCV's stereoRectify gives them.
  Eigen::Matrix<double, 3, 4> P1() const;
  Eigen::Matrix<double, 3, 4> P2() const;
  // Measured disparities (u_left - u_right, doffs included).
  double DisparityFromDepth(double z) const { return camera.fx * baseline / z - doffs; }
  double DepthFromDisparity(double d) const { return camera.fx * baseline / (d + doffs); }
  // The right rectified camera: `camera` with its principal point at cx + doffs.
  PinholeCamera RightCamera() const;
  // Point in the left camera frame from a left pixel and its disparity.
  Eigen::Vector3d Triangulate(double u_left, double v, double disparity) const;
  // Pixel of a left-camera-frame point in the right image.
  Eigen::Vector2d ProjectRight(const Eigen::Vector3d& p_in_cam) const;
};

// The table top (the world plane z = 0, normal +z) in a camera frame: [n, d] with
// n.p + d = 0, |n| = 1, n pointing up.
Eigen::Vector4d TablePlaneInCam(const Eigen::Isometry3d& world_from_cam);

}  // namespace ecvgrasp
