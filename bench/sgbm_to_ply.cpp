// SPDX-License-Identifier: MIT
// The reference process of bench/analyze_vs_sgbm.sh: what a user would write to get a point
// cloud from a rectified pair with OpenCV alone. It reads the two images (cv::imread) and the
// calibration, runs StereoSGBM with exactly the matcher and disparity range of `analyze`'s
// disparity stage (MakeStereoSgbm, DisparityRangeFor, default DisparityOptions: the working
// volume 0.45-1.4 m, block 5, 3-way mode), reprojects every valid pixel (cv::reprojectImageTo3D)
// and writes the coloured points as a binary PLY.
//
//   build/bench/sgbm_to_ply LEFT RIGHT CALIB OUT.ply
//
// It does not pad the pair on the left (analyze's pad_left) nor apply analyze's texture mask:
// plain OpenCV use, so the reference is if anything faster than the disparity stage itself.
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "core/io/calib_io.h"
#include "core/stereo/disparity.h"

namespace {

int Run(const char* left_file, const char* right_file, const char* calib_file,
        const char* out_file) {
  using namespace ecvgrasp;
  const cv::Mat left = cv::imread(left_file, cv::IMREAD_COLOR);
  const cv::Mat right = cv::imread(right_file, cv::IMREAD_COLOR);
  if (left.empty() || right.empty() || left.size() != right.size()) {
    std::fprintf(stderr, "sgbm_to_ply: cannot read a pair of equal size\n");
    return 2;
  }
  const CalibrationFile calib = ReadCalibration(calib_file);
  if (!calib.rectified) {
    std::fprintf(stderr, "sgbm_to_ply: %s is not a rectified calibration\n", calib_file);
    return 2;
  }
  const StereoRig& rig = calib.rig;
  const DisparityOptions options;
  const DisparitySearchRange range = DisparityRangeFor(rig, options);
  cv::Mat left_grey, right_grey, fixed;
  cv::cvtColor(left, left_grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(right, right_grey, cv::COLOR_BGR2GRAY);
  MakeStereoSgbm(range, options, left.cols)->compute(left_grey, right_grey, fixed);
  cv::Mat disparity;
  fixed.convertTo(disparity, CV_32F, 1.0 / 16);
  // OpenCV's Q of a rectified pair (stereoRectify's convention): Z = fx B / (d + doffs).
  const double fx = rig.camera.fx, b = rig.baseline;
  const cv::Matx44d q(1, 0, 0, -rig.camera.cx, 0, 1, 0, -rig.camera.cy, 0, 0, 0, fx, 0, 0, 1 / b,
                      rig.doffs / b);
  cv::Mat xyz;
  cv::reprojectImageTo3D(disparity, xyz, q, /*handleMissingValues=*/true);
  struct Vertex {
    float x, y, z;
    unsigned char r, g, b;
  };
  std::vector<Vertex> points;
  points.reserve(static_cast<size_t>(left.total()) / 2);
  const float min_d = static_cast<float>(range.min_disparity);
  for (int v = 0; v < xyz.rows; ++v) {
    const cv::Vec3f* p = xyz.ptr<cv::Vec3f>(v);
    const float* d = disparity.ptr<float>(v);
    const cv::Vec3b* c = left.ptr<cv::Vec3b>(v);
    for (int u = 0; u < xyz.cols; ++u) {
      if (!(d[u] >= min_d)) continue;  // SGBM marks unmatched pixels below the range
      points.push_back({p[u][0], p[u][1], p[u][2], c[u][2], c[u][1], c[u][0]});
    }
  }
  std::ofstream out(out_file, std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\nelement vertex " << points.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
         "property uchar green\nproperty uchar blue\nend_header\n";
  std::vector<char> body(points.size() * 15);
  for (size_t i = 0; i < points.size(); ++i) {
    std::memcpy(&body[i * 15], &points[i].x, 12);
    std::memcpy(&body[i * 15 + 12], &points[i].r, 3);
  }
  out.write(body.data(), static_cast<std::streamsize>(body.size()));
  out.close();
  if (!out) {
    std::fprintf(stderr, "sgbm_to_ply: cannot write %s\n", out_file);
    return 1;
  }
  std::fprintf(stderr, "sgbm_to_ply: %zu points, disparities %d..%d px\n", points.size(),
               range.min_disparity, range.min_disparity + range.num_disparities);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: sgbm_to_ply LEFT RIGHT CALIB OUT.ply\n");
    return 2;
  }
  try {
    return Run(argv[1], argv[2], argv[3], argv[4]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sgbm_to_ply: %s\n", e.what());
    return 1;
  }
}
