// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>
#include <vector>

namespace ecvgrasp {

// Least-squares plane through points: centroid, unit normal (smallest eigenvector) and the
// in-plane principal axis (largest eigenvector). `eigenvalues` ascending (variances, m^2).
struct PlaneFit {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d major_axis = Eigen::Vector3d::UnitX();
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();
  bool valid = false;  // false for fewer than 3 points or a degenerate (collinear) set
};

PlaneFit FitPlane(const std::vector<Eigen::Vector3d>& points);

// Plane [a, b, c, d] with unit normal from a point and a normal.
Eigen::Vector4d PlaneFromPointNormal(const Eigen::Vector3d& point, const Eigen::Vector3d& normal);
double SignedDistance(const Eigen::Vector4d& plane, const Eigen::Vector3d& p);
// Angle between two undirected or directed unit vectors, radians.
double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace ecvgrasp
