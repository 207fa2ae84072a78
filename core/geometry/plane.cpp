// SPDX-License-Identifier: MIT
#include "core/geometry/plane.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace ecvgrasp {

PlaneFit FitPlane(const std::vector<Eigen::Vector3d>& points) {
  PlaneFit fit;
  if (points.size() < 3) return fit;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : points) c += p;
  c /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - c) * (p - c).transpose();
  cov /= static_cast<double>(points.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  fit.centroid = c;
  fit.eigenvalues = es.eigenvalues();
  fit.normal = es.eigenvectors().col(0).normalized();
  fit.major_axis = es.eigenvectors().col(2).normalized();
  // Degenerate when the second variance is negligible next to the first (points on a line).
  fit.valid = fit.eigenvalues(1) > 1e-12 && fit.eigenvalues(1) > 1e-6 * fit.eigenvalues(2);
  return fit;
}

Eigen::Vector4d PlaneFromPointNormal(const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
  const Eigen::Vector3d n = normal.normalized();
  return {n.x(), n.y(), n.z(), -n.dot(point)};
}

double SignedDistance(const Eigen::Vector4d& plane, const Eigen::Vector3d& p) {
  return plane.head<3>().dot(p) + plane.w();
}

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = a.normalized().dot(b.normalized());
  return std::acos(std::clamp(c, -1.0, 1.0));
}

}  // namespace ecvgrasp
