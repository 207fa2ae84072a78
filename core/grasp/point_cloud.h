// SPDX-License-Identifier: MIT
// The dense point cloud the baselines work on, the way point-cloud grasp detectors see a
// scene: the SGBM disparity the texture branch already computed, reprojected into the left
// camera frame on a pixel grid, normals from each point's image neighbourhood (principal axes
// of the neighbours within a radius, oriented towards the camera), and the points on or below
// the table plane removed.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "core/common/options.h"
#include "core/geometry/camera.h"
#include "core/texture/table.h"

namespace ecvgrasp {

struct PointCloudOptions {
  int pixel_step = 3;            // px: one point every pixel_step columns and rows
  int normal_window = 3;         // samples: neighbours up to this many grid steps away
  double normal_radius = 0.015;  // m: neighbours farther than this are another surface
  double min_height = 0.01;      // m: points at most this far above the table are the table's

  template <class V>
  void Visit(V&& v) {
    v("pixel_step", pixel_step, "px: grid step of the points taken from the disparity; in [1, 16]");
    v("normal_window", normal_window,
      "samples: half size of the neighbourhood of a normal; in [1, 10]");
    v("normal_radius", normal_radius, "m: 3D radius of the neighbours of a normal; in (0, 0.1]");
    v("min_height", min_height, "m: height above the table still the table's; in [0, 0.1]");
  }
  void Check() const;  // throws InputError("--set", "point_cloud.<field>", ...)
};

struct CloudPoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, left camera frame
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();    // unit, outwards (towards the camera)
  double height = 0;  // m above the table plane (0 without a table)
};

struct ObjectCloud {
  std::vector<CloudPoint> points;  // above the table (all points without a table), row order
  bool has_table = false;
  // n.x + d = 0, |n| = 1, n up (towards the camera side); zero without a table.
  Eigen::Vector4d table_plane = Eigen::Vector4d::Zero();
  long valid_pixels = 0;  // grid samples with a disparity (before the table went)
};

// From a CV_32FC1 disparity (NaN invalid, core/stereo/disparity.h) of the rig's left image.
// `table` may be null or not found: then no point is removed. Points without enough
// neighbours for a normal are left out.
ObjectCloud MakeObjectCloud(const cv::Mat& disparity, const StereoRig& rig, const TablePlane* table,
                            const PointCloudOptions& options);

}  // namespace ecvgrasp
