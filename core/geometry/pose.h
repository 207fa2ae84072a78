// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Geometry>

namespace ecvgrasp {

// Rotation from roll, pitch, yaw (radians) about fixed x, y, z: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d RotationFromRpy(double roll, double pitch, double yaw);

// Camera pose looking from `eye` at `target`, with world +z as "up" in the image (image y
// points down). Returns world_from_cam in the OpenCV camera convention.
Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                         const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

}  // namespace ecvgrasp
