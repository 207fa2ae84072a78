// SPDX-License-Identifier: MIT
// Stereo matching on synthetic rectified pairs with a known, sub-pixel disparity.
#include "core/edges/matching.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "core/edges/primitives.h"
#include "tests/edges/synthetic_image.h"

namespace ecvgrasp {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kSize = 256;

// Anti-aliased step: bright where the signed distance from the line through `c` with direction
// angle `o` is positive; a slightly coloured grey.
cv::Mat StepImage(const Eigen::Vector2d& c, double o) {
  return testing::RenderAntiAliased(
      kSize,
      [&](double x, double y) {
        return -(x - c.x()) * std::sin(o) + (y - c.y()) * std::cos(o) > 0 ? 0.8 : 0.2;
      },
      {0.8, 1.0, 0.6});
}

StereoRig SmallRig() {
  StereoRig rig;
  rig.camera = PinholeCamera{kSize, kSize, 300, 300, 128, 128};
  rig.baseline = 0.12;  // disparities 24 .. 120 px over the default 0.3 .. 1.5 m
  return rig;
}

class SlantedEdge : public ::testing::TestWithParam<double> {};

// A fronto-parallel straight edge seen with disparity 50.3 px: whatever the edge's slant, the
// sparse samplings of the two images fall at different rows, and only re-estimating the right
// primitive on the left primitive's row gives the disparity to a tenth of a pixel across the
// edge, i.e. 0.1 / sin(angle to the rows) along them (an error of dy / tan(angle) otherwise). The
// vertical case also checks the pixel-locking correction of the peak fit (about 0.1 px per image
// without it).
TEST_P(SlantedEdge, DisparityWithinATenthOfAPixel) {
  const double o = GetParam() * kPi / 180;
  const double d = 50.3;
  const Eigen::Vector2d c(150.2, 127.7);
  const cv::Mat left = StepImage(c, o);
  const cv::Mat right = StepImage(c - Eigen::Vector2d(d, 0), o);
  PrimitiveOptions po;
  po.reference_width = kSize;
  const StereoRig rig = SmallRig();
  const auto segments = MatchPrimitives(ExtractPrimitives(left, po), ExtractPrimitives(right, po),
                                        rig, MatchingOptions{});
  int inner = 0;
  for (const LineSegment3D& s : segments) {
    // Away from the image border, where the edge ends.
    if ((s.position_left - Eigen::Vector2d(kSize / 2.0, kSize / 2.0)).norm() > 70) continue;
    ++inner;
    // A position error e across the edge is a disparity error e / sin(angle to the rows).
    const double tolerance = 0.1 / std::abs(std::sin(o));
    EXPECT_NEAR(s.disparity, d, tolerance) << s;
    const double z = rig.DepthFromDisparity(d);
    EXPECT_NEAR(s.position.z(), z, tolerance * z / d) << s;
    // The edge is fronto-parallel: its 3D direction is in the image plane, along the 2D edge.
    EXPECT_LT(std::abs(s.direction.z()), 0.1) << s;
    EXPECT_GT(
        std::abs(s.direction.head<2>().normalized().dot(Eigen::Vector2d(std::cos(o), std::sin(o)))),
        std::cos(3 * kPi / 180))
        << s;
  }
  EXPECT_GE(inner, 10);
}

INSTANTIATE_TEST_SUITE_P(Angles, SlantedEdge, ::testing::Values(30.0, 60.0, 90.0, 125.0, 150.0));

TEST(Matching, NearEpipolarEdgesAreNotMatched) {
  const double o = 6 * kPi / 180;  // below min_epipolar_angle (12 deg)
  const Eigen::Vector2d c(150.2, 127.7);
  PrimitiveOptions po;
  po.reference_width = kSize;
  const auto left = ExtractPrimitives(StepImage(c, o), po);
  const auto right = ExtractPrimitives(StepImage(c - Eigen::Vector2d(50.3, 0), o), po);
  ASSERT_GE(left.size(), 20u);
  EXPECT_TRUE(MatchPrimitives(left, right, SmallRig(), MatchingOptions{}).empty());
}

TEST(Matching, DisparityOutsideTheWorkingVolumeIsNotMatched) {
  const double o = 70 * kPi / 180;
  const Eigen::Vector2d c(150.2, 127.7);
  PrimitiveOptions po;
  po.reference_width = kSize;
  // 15 px: 2.4 m away, beyond z_max = 1.5 m.
  const auto left = ExtractPrimitives(StepImage(c, o), po);
  const auto right = ExtractPrimitives(StepImage(c - Eigen::Vector2d(15, 0), o), po);
  EXPECT_TRUE(MatchPrimitives(left, right, SmallRig(), MatchingOptions{}).empty());
  MatchingOptions far;
  far.z_max = 3.0;
  EXPECT_FALSE(MatchPrimitives(left, right, SmallRig(), far).empty());
}

}  // namespace
}  // namespace ecvgrasp
