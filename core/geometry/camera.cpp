// SPDX-License-Identifier: MIT
#include "core/geometry/camera.h"

namespace ecvgrasp {

Eigen::Matrix3d PinholeCamera::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

Eigen::Vector2d PinholeCamera::Project(const Eigen::Vector3d& p_in_cam) const {
  return {fx * p_in_cam.x() / p_in_cam.z() + cx, fy * p_in_cam.y() / p_in_cam.z() + cy};
}

Eigen::Vector3d PinholeCamera::RayZ1(double u, double v) const {
  return {(u - cx) / fx, (v - cy) / fy, 1.0};
}

bool PinholeCamera::Contains(double u, double v) const {
  return u >= -0.5 && v >= -0.5 && u < width - 0.5 && v < height - 0.5;
}

bool PinholeCamera::operator==(const PinholeCamera& o) const {
  return width == o.width && height == o.height && fx == o.fx && fy == o.fy && cx == o.cx &&
         cy == o.cy;
}

Eigen::Matrix<double, 3, 4> StereoRig::P1() const {
  Eigen::Matrix<double, 3, 4> p = Eigen::Matrix<double, 3, 4>::Zero();
  p.leftCols<3>() = camera.K();
  return p;
}

Eigen::Matrix<double, 3, 4> StereoRig::P2() const {
  Eigen::Matrix<double, 3, 4> p = P1();
  p(0, 2) += doffs;
  p(0, 3) = -camera.fx * baseline;
  return p;
}

PinholeCamera StereoRig::RightCamera() const {
  PinholeCamera right = camera;
  right.cx += doffs;
  return right;
}

Eigen::Vector3d StereoRig::Triangulate(double u_left, double v, double disparity) const {
  const double z = DepthFromDisparity(disparity);
  return camera.RayZ1(u_left, v) * z;
}

Eigen::Vector4d TablePlaneInCam(const Eigen::Isometry3d& world_from_cam) {
  const Eigen::Isometry3d cam_from_world = world_from_cam.inverse();
  const Eigen::Vector3d n = cam_from_world.linear() * Eigen::Vector3d::UnitZ();
  return {n.x(), n.y(), n.z(), -n.dot(cam_from_world.translation())};
}

Eigen::Vector2d StereoRig::ProjectRight(const Eigen::Vector3d& p_in_cam) const {
  return RightCamera().Project(p_in_cam - Eigen::Vector3d(baseline, 0, 0));
}

}  // namespace ecvgrasp
