// SPDX-License-Identifier: MIT
// Dense disparity of a rectified pair by OpenCV's semi-global matching (StereoSGBM), searched
// only in the disparity range that the working volume [z_min, z_max] implies.
//
// Output convention: CV_32FC1, disparity in pixels (left u minus right u) with SGBM's 1/16 px
// sub-pixel steps; every pixel SGBM could not match (left-right check, uniqueness, speckle
// filter, image border without a full search range) is NaN. No value is ever invented.
#pragma once

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "core/common/options.h"
#include "core/geometry/camera.h"

namespace ecvgrasp {

struct DisparityOptions {
  double z_min = 0.45;  // m, nearest depth searched (largest disparity)
  double z_max = 1.4;   // m, farthest depth searched (smallest disparity)
  int block_size = 5;   // px, odd, SGBM matching window
  int uniqueness = 10;  // %, best cost must beat the second best by this margin
  int lr_max_diff = 1;  // px, left-right consistency tolerance (SGBM disp12MaxDiff)
  // px^2 at 1280 px image width (scaled with image area): speckle regions smaller than this
  // are invalidated; 0 disables the speckle filter.
  int speckle_window = 100;
  int speckle_range = 2;  // px, disparity variation allowed inside one speckle region
  int p1_factor = 8;      // SGBM P1 = p1_factor * block_size^2 (small disparity changes)
  int p2_factor = 32;     // SGBM P2 = p2_factor * block_size^2 (large disparity changes)
  bool three_way = true;  // SGBM's 3-way mode (faster, parallel) instead of 5 directions
  // SGBM leaves the leftmost min + num disparities columns unmatched. Padding both images on
  // the left by the search width lets every pixel whose match is inside the right image get a
  // disparity, for ~num_disparities / width more matching time.
  bool pad_left = true;
  // grey levels per px: pixels whose mean |horizontal gradient| over the block window is below
  // this have nothing to match; SGBM would still fill them from its smoothness term.
  double min_texture = 1.0;

  template <class V>
  void Visit(V&& v) {
    v("z_min", z_min, "m: nearest depth searched; in (0, z_max)");
    v("z_max", z_max, "m: farthest depth searched; in (z_min, inf)");
    v("block_size", block_size, "px: SGBM window size, odd; in [1, 31]");
    v("uniqueness", uniqueness, "%: margin of the best match over the second best; in [0, 100]");
    v("lr_max_diff", lr_max_diff, "px: left-right consistency tolerance (-1 = off); in [-1, inf)");
    v("speckle_window", speckle_window,
      "px^2 at 1280 width: speckle filter size (0 = off); in [0, inf)");
    v("speckle_range", speckle_range, "px: disparity variation inside a speckle; in [0, inf)");
    v("p1_factor", p1_factor, "SGBM P1 / block_size^2; in [0, p2_factor)");
    v("p2_factor", p2_factor, "SGBM P2 / block_size^2; in (p1_factor, inf)");
    v("three_way", three_way, "use SGBM's 3-way mode");
    v("pad_left", pad_left, "pad the pair on the left so the left band gets disparities");
    v("min_texture", min_texture,
      "grey levels/px: mean |gradient| needed to keep a match; in [0, inf)");
  }
  void Check() const;  // throws InputError("--set", "disparity.<field>", ...)
};

// The integer search range handed to SGBM.
struct DisparitySearchRange {
  int min_disparity = 0;     // px
  int num_disparities = 16;  // px, multiple of 16
  bool operator==(const DisparitySearchRange& o) const {
    return min_disparity == o.min_disparity && num_disparities == o.num_disparities;
  }
};

// The range [fx B / z_max, fx B / z_min] rounded outwards. Throws InputError("--set",
// "disparity.z_min", ...) when the working volume is impossible for this calibration (empty,
// or needing a search range as wide as the image).
DisparitySearchRange DisparityRangeFor(const StereoRig& rig, const DisparityOptions& options);

// The configured matcher for an image of `image_width` px; shared with the benchmark so that
// "SGBM alone" uses exactly the branch's parameters.
cv::Ptr<cv::StereoSGBM> MakeStereoSgbm(const DisparitySearchRange& range,
                                       const DisparityOptions& options, int image_width);

// Left-image disparity (see the output convention above). `left` and `right` are CV_8UC3 BGR
// or CV_8UC1 of the rig's size; colour pairs are matched on their grey values.
cv::Mat ComputeDisparity(const cv::Mat& left, const cv::Mat& right, const StereoRig& rig,
                         const DisparityOptions& options);

// Converts SGBM's fixed-point CV_16S output to the float convention above.
cv::Mat DisparityToFloat(const cv::Mat& sgbm_fixed, const DisparitySearchRange& range);

}  // namespace ecvgrasp
