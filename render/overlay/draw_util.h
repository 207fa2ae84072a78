// SPDX-License-Identifier: MIT
// Small helpers shared by the layer drawers.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace ecvgrasp {

// A dimmed, desaturated copy of the left image (BGR) that layers draw on, so coloured marks
// stand out while the scene stays recognisable.
cv::Mat DimmedBackground(const cv::Mat& left_bgr, double keep = 0.35);

// Linear RGB in [0,1] to an OpenCV BGR 8-bit colour (sRGB encoded).
cv::Scalar LinearRgbToBgr(const Eigen::Vector3f& rgb);

// A distinct colour for index i (golden-angle hue walk), BGR 8-bit.
cv::Scalar DistinctColour(int i);

}  // namespace ecvgrasp
