// SPDX-License-Identifier: MIT
#include "core/stereo/rectify.h"

#include <fmt/format.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/errors.h"
#include "core/io/image_io.h"

namespace ecvgrasp {
namespace fs = std::filesystem;

StereoFrame RectifyPair(const cv::Mat& left, const cv::Mat& right, const CalibrationFile& calib,
                        const fs::path& calib_file) {
  const std::string where = calib_file.string();
  if (calib.rectified) throw InputError(where, "", "calibration is already rectified");
  if (left.empty()) throw InputError("--left", "", "empty image");
  if (right.empty()) throw InputError("--right", "", "empty image");
  if (left.size() != right.size()) {
    throw InputError("--right", "",
                     fmt::format("image size {}x{} differs from the left image's {}x{}", right.cols,
                                 right.rows, left.cols, left.rows));
  }
  if (left.size() != calib.image_size) {
    throw InputError("--left", "",
                     fmt::format("image size {}x{} differs from the calibration's {}x{}", left.cols,
                                 left.rows, calib.image_size.width, calib.image_size.height));
  }
  const cv::Mat& t = calib.T;
  const double tx = t.at<double>(0), ty = t.at<double>(1), tz = t.at<double>(2);
  // x_right = R x_left + T: a right camera at +B along the left x axis has T ~ (-B, 0, 0).
  if (!(std::abs(tx) > 2 * std::hypot(ty, tz))) {
    throw InputError(where, "T", "only horizontal stereo rigs are supported (|Tx| must dominate)");
  }
  if (tx > 0) {
    throw InputError(where, "T",
                     "Tx > 0: the right camera is left of the left one (swap --left/--right?)");
  }
  const double det = cv::determinant(calib.R);
  if (std::abs(det - 1) > 1e-3) {
    throw InputError(where, "R", fmt::format("not a rotation (determinant {:.4f})", det));
  }
  for (const char* name : {"M1", "M2"}) {
    const cv::Mat& m = std::string(name) == "M1" ? calib.M1 : calib.M2;
    if (!(m.at<double>(0, 0) > 0) || !(m.at<double>(1, 1) > 0)) {
      throw InputError(where, name, "focal length must be > 0");
    }
  }
  for (const char* name : {"D1", "D2"}) {
    const cv::Mat& d = std::string(name) == "D1" ? calib.D1 : calib.D2;
    const size_t n = d.total();
    if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14) {
      throw InputError(
          where, name,
          fmt::format("expected 4, 5, 8, 12 or 14 distortion coefficients, got {}", n));
    }
  }

  cv::Mat r1, r2, p1, p2, q;
  cv::stereoRectify(calib.M1, calib.D1, calib.M2, calib.D2, calib.image_size, calib.R, calib.T, r1,
                    r2, p1, p2, q, cv::CALIB_ZERO_DISPARITY, 0.0, calib.image_size);
  cv::Mat map1x, map1y, map2x, map2y;
  cv::initUndistortRectifyMap(calib.M1, calib.D1, r1, p1, calib.image_size, CV_32FC1, map1x, map1y);
  cv::initUndistortRectifyMap(calib.M2, calib.D2, r2, p2, calib.image_size, CV_32FC1, map2x, map2y);
  StereoFrame frame;
  cv::remap(left, frame.left, map1x, map1y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::remap(right, frame.right, map2x, map2y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);

  PinholeCamera cam;
  cam.width = calib.image_size.width;
  cam.height = calib.image_size.height;
  cam.fx = p1.at<double>(0, 0);
  cam.fy = p1.at<double>(1, 1);
  cam.cx = p1.at<double>(0, 2);
  cam.cy = p1.at<double>(1, 2);
  frame.rig.camera = cam;
  frame.rig.baseline = -p2.at<double>(0, 3) / p2.at<double>(0, 0);
  frame.rig.doffs = p2.at<double>(0, 2) - cam.cx;  // 0 with CALIB_ZERO_DISPARITY
  if (!(frame.rig.baseline > 0) || !(cam.fx > 0)) {
    throw InputError(where, "T", "rectification gave no usable horizontal baseline");
  }
  return frame;
}

StereoFrame LoadStereoPair(const fs::path& left, const fs::path& right, const fs::path& calib) {
  const CalibrationFile c = ReadCalibration(calib);
  if (c.rectified) return ReadRectifiedPair(left, right, calib);
  const cv::Mat l = ReadColourImage(left, "--left");
  const cv::Mat r = ReadColourImage(right, "--right");
  if (l.size() != r.size()) {
    throw InputError("--right", right.string(),
                     fmt::format("image size {}x{} differs from the left image's {}x{}", r.cols,
                                 r.rows, l.cols, l.rows));
  }
  if (l.size() != c.image_size) {
    throw InputError(
        "--left", left.string(),
        fmt::format("image size {}x{} differs from the calibration's {}x{} ({})", l.cols, l.rows,
                    c.image_size.width, c.image_size.height, calib.string()));
  }
  return RectifyPair(l, r, c, calib);
}

}  // namespace ecvgrasp
