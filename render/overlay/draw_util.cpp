// SPDX-License-Identifier: MIT
#include "render/overlay/draw_util.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/geometry/colour.h"

namespace ecvgrasp {

cv::Mat DimmedBackground(const cv::Mat& left_bgr, double keep) {
  cv::Mat grey, out;
  cv::cvtColor(left_bgr, grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(grey, out, cv::COLOR_GRAY2BGR);
  out.convertTo(out, -1, keep, 0);
  return out;
}

cv::Scalar LinearRgbToBgr(const Eigen::Vector3f& rgb) {
  return cv::Scalar(255.0 * LinearToSrgb(rgb.z()), 255.0 * LinearToSrgb(rgb.y()),
                    255.0 * LinearToSrgb(rgb.x()));
}

cv::Scalar DistinctColour(int i) {
  const double hue = std::fmod(i * 137.50776405, 360.0);
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue / 2.0, 200, 255));
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return cv::Scalar(c[0], c[1], c[2]);
}

}  // namespace ecvgrasp
