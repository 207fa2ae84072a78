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
  const MatchingOptions options;
  const double o = 0.5 * options.min_epipolar_angle * kPi / 180;  // half the gate
  const Eigen::Vector2d c(150.2, 127.7);
  PrimitiveOptions po;
  po.reference_width = kSize;
  const auto left = ExtractPrimitives(StepImage(c, o), po);
  const auto right = ExtractPrimitives(StepImage(c - Eigen::Vector2d(50.3, 0), o), po);
  ASSERT_GE(left.size(), 20u);
  EXPECT_TRUE(MatchPrimitives(left, right, SmallRig(), options).empty());
  // The same edge above the gate is matched: the gate, not the edge, decides.
  MatchingOptions lower = options;
  lower.min_epipolar_angle = 0.25 * options.min_epipolar_angle;
  EXPECT_FALSE(MatchPrimitives(left, right, SmallRig(), lower).empty());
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

namespace ecvgrasp {
namespace {

// A vertical i1D primitive as extraction would give it (confident, grey-yellow step).
EdgePrimitive2D Vertical(double x, double y, double phase = 0.0) {
  EdgePrimitive2D p;
  p.position = {x, y};
  p.orientation = kPi / 2;
  p.phase = phase;
  p.amplitude = 0.5;
  p.coherence = 1;
  p.confidence = 1;
  p.length = 6;
  p.kind = IntrinsicDimension::kI1D;
  p.colour_left = {0.2f, 0.2f, 0.2f};
  p.colour_middle = {0.5f, 0.45f, 0.15f};
  p.colour_right = {0.8f, 0.7f, 0.1f};
  return p;
}

MatchingOptions Isolated() {
  MatchingOptions o;
  o.min_support = 0;  // single primitives: no neighbourhood to support them
  return o;
}

// A repeated pattern: identical stripes every 30 px in both images (left 100-220 px, right
// 20-200 px). Every left stripe has two or more right stripes in the disparity range (24-120
// px) that match equally well, so the ratio test must leave them all unmatched rather than
// guess. A stripe with one candidate is matched.
TEST(Matching, RepeatedPatternIsLeftUnmatchedByTheRatioTest) {
  std::vector<EdgePrimitive2D> left, right;
  for (int i = 0; i < 5; ++i) left.push_back(Vertical(100 + 30 * i, 128));
  for (int i = 0; i < 7; ++i) right.push_back(Vertical(20 + 30 * i, 128));
  EXPECT_TRUE(MatchPrimitives(left, right, SmallRig(), Isolated()).empty());
  const auto one = MatchPrimitives({left[0]}, {right[1]}, SmallRig(), Isolated());
  ASSERT_EQ(one.size(), 1u);
  EXPECT_NEAR(one[0].disparity, 50, 1e-9);
}

// One left primitive, two right candidates 30 px apart in disparity whose phases differ from the
// left one's by 0.2 and 0.25 rad: costs 0.4 and 0.5 (phase_weight 1 per 0.5 rad), a ratio of
// 0.8. The default ratio (0.7) rejects the match; 0.85 accepts the better candidate; a worse
// second candidate (0.6 rad: cost 1.2, ratio 0.33) is accepted by the default.
TEST(Matching, RatioTestAcceptsOnlyAClearlyBestCandidate) {
  const std::vector<EdgePrimitive2D> left = {Vertical(180, 128, 0.0)};
  const std::vector<EdgePrimitive2D> close = {Vertical(130, 128, 0.2), Vertical(100, 128, 0.25)};
  EXPECT_TRUE(MatchPrimitives(left, close, SmallRig(), Isolated()).empty());
  MatchingOptions lenient = Isolated();
  lenient.ratio = 0.85;
  auto segments = MatchPrimitives(left, close, SmallRig(), lenient);
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_NEAR(segments[0].disparity, 50, 1e-9);
  EXPECT_EQ(segments[0].right_index, 0);
  const std::vector<EdgePrimitive2D> clear = {Vertical(130, 128, 0.2), Vertical(100, 128, 0.6)};
  segments = MatchPrimitives(left, clear, SmallRig(), Isolated());
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_NEAR(segments[0].disparity, 50, 1e-9);
}

// Left primitives A (x 150, phase 0.3) and B (x 190, phase 0) and one right primitive R (x 110,
// phase 0): A's only candidate is R (disparity 40), but R's best left match is B (disparity 80,
// an exact match). The left-right check keeps B's match and drops A's.
TEST(Matching, LeftRightCheckDropsAMatchTheRightPrimitiveDoesNotReturn) {
  const std::vector<EdgePrimitive2D> left = {Vertical(150, 128, 0.3), Vertical(190, 128, 0.0)};
  const std::vector<EdgePrimitive2D> right = {Vertical(110, 128, 0.0)};
  const auto segments = MatchPrimitives(left, right, SmallRig(), Isolated());
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_EQ(segments[0].left_index, 1);
  EXPECT_EQ(segments[0].right_index, 0);
  EXPECT_NEAR(segments[0].disparity, 80, 1e-9);
  // Alone, A is matched to R: the check is what dropped it.
  const auto alone = MatchPrimitives({left[0]}, right, SmallRig(), Isolated());
  ASSERT_EQ(alone.size(), 1u);
  EXPECT_NEAR(alone[0].disparity, 40, 1e-9);
}

// A column of four vertical primitives 6 px apart whose disparity grows by 0.4 px per px down the
// column: a surface steep in disparity. Near (about 0.35 m) a plane that steep is an ordinary
// slanted face and the support test keeps all four; far (about 1.25 m) the same disparity
// gradient would take a plane close to edge-on (a plane's disparity gradient is its slant's
// tangent times baseline / depth), and the support test drops them.
TEST(Matching, SupportAllowsAGradientThatFallsWithDepth) {
  auto column = [](double d0, const MatchingOptions& o) {
    std::vector<EdgePrimitive2D> left, right;
    for (int i = 0; i < 4; ++i) {
      const double y = 100 + 6 * i;
      left.push_back(Vertical(180, y));
      right.push_back(Vertical(180 - (d0 + 0.4 * (y - 100)), y));
    }
    return MatchPrimitives(left, right, SmallRig(), o);
  };
  const auto near = column(100, MatchingOptions{});  // 0.36 - 0.34 m: 0.45 px/px allowed
  EXPECT_EQ(near.size(), 4u);
  for (const auto& s : near) EXPECT_LT(s.position.z(), 0.37);
  EXPECT_TRUE(column(26, MatchingOptions{}).empty());  // 1.38 - 1.15 m: 0.12 - 0.14 px/px
  MatchingOptions steep;
  steep.support_slope = 5;  // tan 79 deg: 0.43 - 0.52 px/px there
  EXPECT_EQ(column(26, steep).size(), 4u);
}

}  // namespace
}  // namespace ecvgrasp
