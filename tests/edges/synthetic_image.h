// SPDX-License-Identifier: MIT
// Synthetic test images with exactly known edges.
#pragma once

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

namespace ecvgrasp::testing {

// Anti-aliased size x size image, 16 x 16 samples per pixel: `grey_at(x, y)` is the grey level
// in [0, 1] at a point, pixel (c, r) covers [c - 0.5, c + 0.5) x [r - 0.5, r + 0.5). The grey
// level times `bgr_gain` per channel gives the 8-bit BGR pixel.
template <class F>
cv::Mat RenderAntiAliased(int size, F&& grey_at, const cv::Vec3d& bgr_gain = {1, 1, 1}) {
  cv::Mat bgr(size, size, CV_8UC3);
  constexpr int kSub = 16;
  for (int r = 0; r < size; ++r) {
    for (int c = 0; c < size; ++c) {
      double sum = 0;
      for (int j = 0; j < kSub; ++j) {
        for (int i = 0; i < kSub; ++i) {
          sum += grey_at(c - 0.5 + (i + 0.5) / kSub, r - 0.5 + (j + 0.5) / kSub);
        }
      }
      const double g = sum / (kSub * kSub);
      cv::Vec3b& px = bgr.at<cv::Vec3b>(r, c);
      for (int k = 0; k < 3; ++k) {
        px[k] =
            static_cast<unsigned char>(std::lround(255.0 * std::clamp(g * bgr_gain[k], 0.0, 1.0)));
      }
    }
  }
  return bgr;
}

}  // namespace ecvgrasp::testing
