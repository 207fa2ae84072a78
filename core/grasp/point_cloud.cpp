// SPDX-License-Identifier: MIT
#include "core/grasp/point_cloud.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "core/common/errors.h"

namespace ecvgrasp {

using Eigen::Vector3d;

void PointCloudOptions::Check() const {
  if (!(pixel_step >= 1 && pixel_step <= 16))
    throw InputError("--set", "point_cloud.pixel_step", "must be in [1, 16] px");
  if (!(normal_window >= 1 && normal_window <= 10))
    throw InputError("--set", "point_cloud.normal_window", "must be in [1, 10] samples");
  if (!(normal_radius > 0 && normal_radius <= 0.1))
    throw InputError("--set", "point_cloud.normal_radius", "must be in (0, 0.1] m");
  if (!(min_height >= 0 && min_height <= 0.1))
    throw InputError("--set", "point_cloud.min_height", "must be in [0, 0.1] m");
}

ObjectCloud MakeObjectCloud(const cv::Mat& disparity, const StereoRig& rig, const TablePlane* table,
                            const PointCloudOptions& o) {
  o.Check();
  ObjectCloud cloud;
  if (disparity.empty()) return cloud;
  if (disparity.type() != CV_32FC1)
    throw InputError("point cloud", "disparity", "must be CV_32FC1 (px, NaN invalid)");
  if (table && table->found()) {
    cloud.has_table = true;
    cloud.table_plane = table->plane_in_cam;
  }
  const Eigen::Vector3d n_table = cloud.table_plane.head<3>();
  const double d_table = cloud.table_plane[3];
  // The sample grid: every pixel_step-th pixel; NaN positions where there is no disparity.
  const int step = o.pixel_step;
  const int cols = (disparity.cols + step - 1) / step, rows = (disparity.rows + step - 1) / step;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Vector3d> grid(static_cast<size_t>(cols) * rows, Vector3d(nan, nan, nan));
  for (int r = 0; r < rows; ++r) {
    const float* row = disparity.ptr<float>(r * step);
    for (int c = 0; c < cols; ++c) {
      const float d = row[c * step];
      if (!std::isfinite(d) || d + rig.doffs <= 0) continue;
      grid[static_cast<size_t>(r) * cols + c] = rig.Triangulate(c * step, r * step, d);
      ++cloud.valid_pixels;
    }
  }
  const int w = o.normal_window;
  const double r2 = o.normal_radius * o.normal_radius;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const Vector3d& p = grid[static_cast<size_t>(r) * cols + c];
      if (!std::isfinite(p.x())) continue;
      const double height = cloud.has_table ? n_table.dot(p) + d_table : 0.0;
      if (cloud.has_table && height <= o.min_height) continue;
      // Principal axes of the neighbours within the radius: the normal is the least one.
      Vector3d sum = Vector3d::Zero();
      Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
      int count = 0;
      for (int dr = -w; dr <= w; ++dr) {
        const int rr = r + dr;
        if (rr < 0 || rr >= rows) continue;
        for (int dc = -w; dc <= w; ++dc) {
          const int cc = c + dc;
          if (cc < 0 || cc >= cols) continue;
          const Vector3d& q = grid[static_cast<size_t>(rr) * cols + cc];
          if (!std::isfinite(q.x()) || (q - p).squaredNorm() > r2) continue;
          const Vector3d x = q - p;
          sum += x;
          outer += x * x.transpose();
          ++count;
        }
      }
      if (count < 6) continue;  // too few for a plane
      const Vector3d mean = sum / count;
      const Eigen::Matrix3d cov = outer / count - mean * mean.transpose();
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
      // A line of neighbours (a thin strip) has no plane.
      if (eig.eigenvalues()[1] < 1e-12) continue;
      Vector3d n = eig.eigenvectors().col(0).normalized();
      if (n.dot(p) > 0) n = -n;  // towards the camera at the origin
      cloud.points.push_back({p, n, height});
    }
  }
  return cloud;
}

}  // namespace ecvgrasp
