// SPDX-License-Identifier: MIT
#include "core/stereo/disparity.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "core/common/errors.h"

namespace ecvgrasp {

void DisparityOptions::Check() const {
  auto fail = [](const char* field, const std::string& what) {
    throw InputError("--set", std::string("disparity.") + field, what);
  };
  if (!(z_min > 0) || !std::isfinite(z_min))
    fail("z_min", fmt::format("must be > 0 m, got {}", z_min));
  if (!(z_max > z_min) || !std::isfinite(z_max)) {
    fail("z_min", fmt::format("z_min ({} m) must be below z_max ({} m)", z_min, z_max));
  }
  if (block_size < 1 || block_size % 2 == 0 || block_size > 31) {
    fail("block_size", fmt::format("must be odd in [1, 31], got {}", block_size));
  }
  if (uniqueness < 0 || uniqueness > 100) fail("uniqueness", "must be in [0, 100] %");
  if (lr_max_diff < -1) fail("lr_max_diff", "must be >= 0 px (or -1 to disable)");
  if (speckle_window < 0) fail("speckle_window", "must be >= 0");
  if (speckle_range < 0) fail("speckle_range", "must be >= 0 px");
  if (p1_factor < 0) fail("p1_factor", "must be >= 0");
  if (p2_factor <= p1_factor) fail("p2_factor", "must be greater than p1_factor");
  if (!(min_texture >= 0)) fail("min_texture", "must be >= 0 grey levels per px");
}

DisparitySearchRange DisparityRangeFor(const StereoRig& rig, const DisparityOptions& options) {
  options.Check();
  const double fb = rig.camera.fx * rig.baseline;
  if (!(fb > 0)) {
    throw InputError("calib", "baseline", fmt::format("fx * baseline must be > 0, got {}", fb));
  }
  const double d_lo = rig.DisparityFromDepth(options.z_max);  // measured: doffs included
  const double d_hi = rig.DisparityFromDepth(options.z_min);
  DisparitySearchRange range;
  range.min_disparity = static_cast<int>(std::floor(d_lo));
  range.num_disparities =
      16 * static_cast<int>(std::ceil((std::ceil(d_hi) - range.min_disparity + 1) / 16.0));
  const int width = rig.camera.width;
  if (range.min_disparity + range.num_disparities >= width) {
    throw InputError(
        "--set", "disparity.z_min",
        fmt::format("depths {}..{} m need disparities {:.0f}..{:.0f} px, impossible for a {} px "
                    "wide image with fx*B = {:.4g} px m; raise z_min",
                    options.z_min, options.z_max, d_lo, d_hi, width, fb));
  }
  return range;
}

cv::Ptr<cv::StereoSGBM> MakeStereoSgbm(const DisparitySearchRange& range,
                                       const DisparityOptions& options, int image_width) {
  const int area = options.block_size * options.block_size;
  const double scale = image_width / 1280.0;
  const int speckle = static_cast<int>(std::lround(options.speckle_window * scale * scale));
  return cv::StereoSGBM::create(
      range.min_disparity, range.num_disparities, options.block_size, options.p1_factor * area,
      options.p2_factor * area, options.lr_max_diff, /*preFilterCap=*/63, options.uniqueness,
      speckle, options.speckle_range,
      options.three_way ? cv::StereoSGBM::MODE_SGBM_3WAY : cv::StereoSGBM::MODE_SGBM);
}

cv::Mat DisparityToFloat(const cv::Mat& sgbm_fixed, const DisparitySearchRange& range) {
  CV_Assert(sgbm_fixed.type() == CV_16SC1);
  cv::Mat out(sgbm_fixed.size(), CV_32FC1);
  const int min_valid = range.min_disparity * 16;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int r = 0; r < out.rows; ++r) {
    const short* in = sgbm_fixed.ptr<short>(r);
    float* o = out.ptr<float>(r);
    for (int c = 0; c < out.cols; ++c) o[c] = in[c] >= min_valid ? in[c] / 16.0f : nan;
  }
  return out;
}

namespace {
cv::Mat Grey(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  return grey;
}
}  // namespace

cv::Mat ComputeDisparity(const cv::Mat& left, const cv::Mat& right, const StereoRig& rig,
                         const DisparityOptions& options) {
  const DisparitySearchRange range = DisparityRangeFor(rig, options);
  if (left.empty() || left.size() != right.size() || left.type() != right.type()) {
    throw InputError("--left", "", "left and right images must be non-empty and of equal size");
  }
  if (left.cols != rig.camera.width || left.rows != rig.camera.height) {
    throw InputError("--left", "",
                     fmt::format("image is {}x{} but the calibration says {}x{}", left.cols,
                                 left.rows, rig.camera.width, rig.camera.height));
  }
  cv::Ptr<cv::StereoSGBM> sgbm = MakeStereoSgbm(range, options, left.cols);
  const cv::Mat left_grey = Grey(left), right_grey = Grey(right);
  cv::Mat fixed;
  if (options.pad_left) {
    const int pad = range.num_disparities;
    cv::Mat left_padded, right_padded;
    cv::copyMakeBorder(left_grey, left_padded, 0, 0, pad, 0, cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::copyMakeBorder(right_grey, right_padded, 0, 0, pad, 0, cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::Mat padded;
    sgbm->compute(left_padded, right_padded, padded);
    fixed = padded(cv::Rect(pad, 0, left.cols, left.rows));
  } else {
    sgbm->compute(left_grey, right_grey, fixed);
  }
  cv::Mat disparity = DisparityToFloat(fixed, range);
  if (options.min_texture > 0) {
    cv::Mat gradient, texture;
    cv::Sobel(left_grey, gradient, CV_32F, 1, 0, 3, 0.25);  // grey levels per px
    cv::boxFilter(cv::abs(gradient), texture, CV_32F,
                  cv::Size(options.block_size, options.block_size));
    disparity.setTo(std::numeric_limits<float>::quiet_NaN(),
                    texture < static_cast<float>(options.min_texture));
  }
  return disparity;
}

}  // namespace ecvgrasp
