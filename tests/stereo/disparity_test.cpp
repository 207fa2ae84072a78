// SPDX-License-Identifier: MIT
// Dense disparity on synthetic pairs with a known, exact shift.
#include "core/stereo/disparity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "core/common/errors.h"

namespace ecvgrasp {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 240;

StereoRig Rig() {
  StereoRig rig;
  rig.camera.width = kWidth;
  rig.camera.height = kHeight;
  rig.camera.fx = rig.camera.fy = 550;
  rig.camera.cx = kWidth / 2.0;
  rig.camera.cy = kHeight / 2.0;
  rig.baseline = 0.12;
  return rig;
}

// Smooth random texture, wide enough to be shifted.
cv::Mat Texture(int width, int height, unsigned seed) {
  std::mt19937 rng(seed);
  cv::Mat small(height / 3 + 2, width / 3 + 2, CV_32F);
  std::uniform_real_distribution<float> u(40, 215);
  for (int r = 0; r < small.rows; ++r) {
    for (int c = 0; c < small.cols; ++c) small.at<float>(r, c) = u(rng);
  }
  cv::Mat big;
  cv::resize(small, big, cv::Size(small.cols * 3, small.rows * 3), 0, 0, cv::INTER_CUBIC);
  return big(cv::Rect(0, 0, width, height)).clone();
}

// Left/right pair of a fronto-parallel plane at constant disparity d (sub-pixel allowed):
// left(u) = tex(u + 100), right(u) = left(u + d), so a point at left u is at right u - d.
void ShiftedPair(double d, cv::Mat& left, cv::Mat& right) {
  const cv::Mat tex = Texture(kWidth + 300, kHeight, 5);
  const cv::Mat to_left = (cv::Mat_<double>(2, 3) << 1, 0, 100, 0, 1, 0);
  const cv::Mat to_right = (cv::Mat_<double>(2, 3) << 1, 0, 100 + d, 0, 1, 0);
  cv::Mat l32, r32;
  cv::warpAffine(tex, l32, to_left, cv::Size(kWidth, kHeight),
                 cv::INTER_CUBIC | cv::WARP_INVERSE_MAP);
  cv::warpAffine(tex, r32, to_right, cv::Size(kWidth, kHeight),
                 cv::INTER_CUBIC | cv::WARP_INVERSE_MAP);
  l32.convertTo(left, CV_8U);
  r32.convertTo(right, CV_8U);
}

TEST(Disparity, RangeFollowsTheWorkingVolume) {
  DisparityOptions o;
  o.z_min = 0.5;
  o.z_max = 1.0;
  const DisparitySearchRange r = DisparityRangeFor(Rig(), o);
  // fx B = 66 px m: 66..132 px.
  EXPECT_EQ(r.min_disparity, 66);
  EXPECT_EQ(r.num_disparities % 16, 0);
  EXPECT_GE(r.min_disparity + r.num_disparities - 1, 132);
  EXPECT_LT(r.num_disparities, 132 - 66 + 1 + 16);
}

TEST(Disparity, ImpossibleRangesAreInputErrors) {
  DisparityOptions o;
  o.z_min = 0.08;  // 825 px of disparity in a 640 px image
  try {
    DisparityRangeFor(Rig(), o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "disparity.z_min");
  }
  o.z_min = 1.0;
  o.z_max = 1.0;
  EXPECT_THROW(DisparityRangeFor(Rig(), o), InputError);
  o.z_max = 2.0;
  o.block_size = 4;
  EXPECT_THROW(DisparityRangeFor(Rig(), o), InputError);
}

class ShiftedPlane : public ::testing::TestWithParam<double> {};

TEST_P(ShiftedPlane, RecoversTheShiftWithinAQuarterPixel) {
  const double d = GetParam();
  cv::Mat left, right;
  ShiftedPair(d, left, right);
  DisparityOptions o;
  o.z_min = 0.5;  // 132 px
  o.z_max = 1.0;  // 66 px
  const cv::Mat disp = ComputeDisparity(left, right, Rig(), o);
  ASSERT_EQ(disp.type(), CV_32FC1);
  std::vector<float> err;
  int valid = 0;
  for (int v = 10; v < kHeight - 10; ++v) {
    for (int u = static_cast<int>(d) + 10; u < kWidth - 10; ++u) {
      const float x = disp.at<float>(v, u);
      if (!std::isfinite(x)) continue;
      ++valid;
      err.push_back(std::abs(x - static_cast<float>(d)));
    }
  }
  const int area = (kHeight - 20) * (kWidth - 20 - static_cast<int>(d));
  EXPECT_GT(valid, 0.8 * area) << "padding lets the left band be matched too";
  std::nth_element(err.begin(), err.begin() + err.size() / 2, err.end());
  EXPECT_LE(err[err.size() / 2], 0.25);
  // Pixels whose every candidate match lies left of the right image get no disparity.
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u + 2 < 66; ++u) EXPECT_FALSE(std::isfinite(disp.at<float>(v, u)));
  }
}

INSTANTIATE_TEST_SUITE_P(Shifts, ShiftedPlane, ::testing::Values(80.0, 96.5, 120.25));

TEST(Disparity, UntexturedPairHasNoDisparity) {
  const cv::Mat grey(kHeight, kWidth, CV_8UC3, cv::Scalar(120, 120, 120));
  const cv::Mat disp = ComputeDisparity(grey, grey, Rig(), DisparityOptions{[] {
                                          DisparityOptions o;
                                          o.z_min = 0.5;
                                          o.z_max = 1.0;
                                          return o;
                                        }()});
  // NaN != NaN: no pixel compares equal to itself. An empty matrix would pass that too.
  ASSERT_EQ(disp.size(), grey.size());
  ASSERT_EQ(disp.type(), CV_32FC1);
  EXPECT_EQ(cv::countNonZero(disp == disp), 0);
}

TEST(Disparity, FixedPointConversionMarksInvalidAsNaN) {
  DisparitySearchRange range;
  range.min_disparity = 10;
  range.num_disparities = 32;
  cv::Mat fixed = (cv::Mat_<short>(1, 3) << 9 * 16, 10 * 16 + 8, 41 * 16);
  const cv::Mat f = DisparityToFloat(fixed, range);
  EXPECT_FALSE(std::isfinite(f.at<float>(0, 0)));
  EXPECT_FLOAT_EQ(f.at<float>(0, 1), 10.5f);
  EXPECT_FLOAT_EQ(f.at<float>(0, 2), 41.0f);
}

}  // namespace
}  // namespace ecvgrasp
