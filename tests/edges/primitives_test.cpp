// SPDX-License-Identifier: MIT
// 2D edge primitives on synthetic images with known answers.
#include "core/edges/primitives.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>

#include "tests/edges/synthetic_image.h"

namespace ecvgrasp {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kSize = 200;

template <class F>
cv::Mat Render(F&& grey_at) {
  return testing::RenderAntiAliased(kSize, grey_at);
}

PrimitiveOptions UnscaledOptions() {
  PrimitiveOptions o;
  o.reference_width = kSize;  // pixel options as given, no scaling for the small test image
  return o;
}

// Signed distance of (x, y) from the line through `c` with direction angle o, along the
// primitive normal convention n = (-sin o, cos o).
double SignedDistance(double x, double y, const Eigen::Vector2d& c, double o) {
  return -(x - c.x()) * std::sin(o) + (y - c.y()) * std::cos(o);
}

double OrientationError(double a, double b) {
  double d = std::fmod(std::abs(a - b), kPi);
  return std::min(d, kPi - d);
}

std::vector<EdgePrimitive2D> InnerI1D(const std::vector<EdgePrimitive2D>& all, double margin) {
  std::vector<EdgePrimitive2D> out;
  for (const auto& p : all) {
    if (p.kind != IntrinsicDimension::kI1D) continue;
    if (p.position.x() < margin || p.position.y() < margin || p.position.x() > kSize - margin ||
        p.position.y() > kSize - margin) {
      continue;
    }
    out.push_back(p);
  }
  return out;
}

class StepEdge : public ::testing::TestWithParam<double> {};

TEST_P(StepEdge, OrientationWithin2DegAndPositionWithinPoint2Px) {
  const double o = GetParam() * kPi / 180.0;
  // A fractional offset from the pixel grid so the sub-pixel fit is actually exercised.
  const Eigen::Vector2d centre(100.37, 99.71);
  const cv::Mat image =
      Render([&](double x, double y) { return SignedDistance(x, y, centre, o) > 0 ? 0.75 : 0.25; });
  const auto primitives = InnerI1D(ExtractPrimitives(image, UnscaledOptions()), 20);
  ASSERT_GE(primitives.size(), 15u);
  for (const auto& p : primitives) {
    EXPECT_LT(OrientationError(p.orientation, o) * 180 / kPi, 2.0) << p;
    // Spec: 0.2 px; the placement does better (~0.03 px RMS), so hold it to 0.1 px.
    EXPECT_LT(std::abs(SignedDistance(p.position.x(), p.position.y(), centre, o)), 0.1) << p;
    // Dark on the left (-n), bright on the right (+n): phase +pi/2, colours in that order.
    EXPECT_NEAR(std::abs(p.phase), kPi / 2, 0.25) << p;
    const bool dark_left = p.colour_left.x() < p.colour_right.x();
    EXPECT_EQ(dark_left, p.phase > 0) << p;
    EXPECT_GT(p.amplitude, 0.3) << p;
    EXPECT_GT(p.confidence, 0.5) << p;
  }
}

INSTANTIATE_TEST_SUITE_P(Angles, StepEdge,
                         ::testing::Values(0.0, 20.0, 45.0, 70.0, 90.0, 110.0, 160.0));

// Under sensor noise one pixel's amplitude peak wanders across the edge; the position on the
// line fitted through the edge points around it does not (issue 11: 0.1 px of disparity is 0.5%
// of the depth at 2 m for a 640 px camera). Noise sigma 0.04 per channel on a 0.3 step: the
// peak alone measured 0.186 px RMS here, the fitted line 0.074 px.
TEST(Primitives, PositionUnderNoiseIsWithinATenthOfAPixel) {
  const double o = 70 * kPi / 180.0;
  const Eigen::Vector2d centre(100.37, 99.71);
  cv::Mat image =
      Render([&](double x, double y) { return SignedDistance(x, y, centre, o) > 0 ? 0.6 : 0.3; });
  cv::Mat noise(image.size(), CV_32FC3);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 0.04 * 255);
  cv::Mat noisy;
  image.convertTo(noisy, CV_32FC3);
  noisy += noise;
  noisy.convertTo(image, CV_8UC3);
  const auto primitives = InnerI1D(ExtractPrimitives(image, UnscaledOptions()), 20);
  // Localisation only: the primitives on the edge (noise makes a few elsewhere).
  double sum2 = 0;
  int on_edge = 0;
  for (const auto& p : primitives) {
    const double d = SignedDistance(p.position.x(), p.position.y(), centre, o);
    if (std::abs(d) > 2) continue;
    sum2 += d * d;
    ++on_edge;
  }
  ASSERT_GE(on_edge, 15);
  const double rms = std::sqrt(sum2 / on_edge);
  std::printf("%d of %zu primitives on the edge, across-edge position error %.3f px RMS\n", on_edge,
              primitives.size(), rms);
  EXPECT_LT(rms, 0.1);
}

TEST(Primitives, MinimumSpacingHolds) {
  const cv::Mat image = Render([](double x, double y) {
    // A disc: edges at every orientation.
    return std::hypot(x - 100.2, y - 99.6) < 60 ? 0.8 : 0.2;
  });
  const PrimitiveOptions options = UnscaledOptions();
  const auto primitives = ExtractPrimitives(image, options);
  ASSERT_GE(primitives.size(), 40u);
  for (size_t i = 0; i < primitives.size(); ++i) {
    for (size_t j = i + 1; j < primitives.size(); ++j) {
      EXPECT_GE((primitives[i].position - primitives[j].position).norm(), options.spacing - 1e-6);
    }
  }
  // Every primitive sits on the circle, and the circumference is sampled densely: about one
  // primitive per spacing.
  int on_circle = 0;
  for (const auto& p : primitives) {
    if (std::abs((p.position - Eigen::Vector2d(100.2, 99.6)).norm() - 60) < 0.3) ++on_circle;
  }
  EXPECT_GE(on_circle, static_cast<int>(0.8 * 2 * kPi * 60 / (options.spacing * 1.5)));
  EXPECT_GE(on_circle, static_cast<int>(primitives.size()) * 9 / 10);
}

// Phase at the centre of a vertical line (bright, dark) and at a step edge.
double PhaseAtCentre(const cv::Mat& image, double x_centre) {
  const auto primitives = InnerI1D(ExtractPrimitives(image, UnscaledOptions()), 20);
  double best = 1e9, phase = 0;
  for (const auto& p : primitives) {
    const double d = std::abs(p.position.x() - x_centre);
    if (d < best) {
      best = d;
      phase = p.phase;
    }
  }
  EXPECT_LT(best, 0.5);
  return phase;
}

TEST(Primitives, PhaseDistinguishesBrightLineDarkLineAndStep) {
  const double xc = 100.3;
  const cv::Mat bright =
      Render([&](double x, double) { return std::abs(x - xc) < 1.5 ? 0.8 : 0.3; });
  const cv::Mat dark = Render([&](double x, double) { return std::abs(x - xc) < 1.5 ? 0.2 : 0.7; });
  const cv::Mat step = Render([&](double x, double) { return x < xc ? 0.3 : 0.7; });
  const double pb = PhaseAtCentre(bright, xc);
  const double pd = PhaseAtCentre(dark, xc);
  const double ps = PhaseAtCentre(step, xc);
  EXPECT_LT(std::abs(pb), 0.35) << "bright line phase " << pb;
  EXPECT_GT(std::abs(pd), kPi - 0.35) << "dark line phase " << pd;
  EXPECT_NEAR(std::abs(ps), kPi / 2, 0.3) << "step phase " << ps;
}

TEST(Primitives, FlatRegionsAreI0DAndHaveNoPrimitives) {
  // Flat grey with mild noise-free shading: nowhere near an edge.
  const cv::Mat image = Render([](double x, double y) { return 0.4 + 0.0005 * (x + y); });
  const PrimitiveOptions options = UnscaledOptions();
  const MonogenicSignal m = ComputeMonogenic(GreyFromBgr(image), options.wavelength,
                                             options.bandwidth, options.tensor_sigma);
  const cv::Mat id = ClassifyIntrinsicDimension(m, options.i0d_amplitude, options.i1d_coherence);
  EXPECT_EQ(cv::countNonZero(id != static_cast<int>(IntrinsicDimension::kI0D)), 0);
  EXPECT_TRUE(ExtractPrimitives(image, options).empty());

  // A flat half next to an edge: i0D away from the edge, i1D at it.
  const cv::Mat half = Render([](double x, double) { return x < 100.5 ? 0.3 : 0.7; });
  const MonogenicSignal mh = ComputeMonogenic(GreyFromBgr(half), options.wavelength,
                                              options.bandwidth, options.tensor_sigma);
  const cv::Mat idh = ClassifyIntrinsicDimension(mh, options.i0d_amplitude, options.i1d_coherence);
  EXPECT_EQ(idh.at<uint8_t>(100, 40), static_cast<uint8_t>(IntrinsicDimension::kI0D));
  EXPECT_EQ(idh.at<uint8_t>(100, 160), static_cast<uint8_t>(IntrinsicDimension::kI0D));
  EXPECT_EQ(idh.at<uint8_t>(100, 100), static_cast<uint8_t>(IntrinsicDimension::kI1D));
  EXPECT_EQ(idh.at<uint8_t>(100, 101), static_cast<uint8_t>(IntrinsicDimension::kI1D));
}

TEST(Primitives, CornerIsI2D) {
  // A bright quadrant: the corner at (100.5, 100.5) has two orientations.
  const cv::Mat image =
      Render([](double x, double y) { return x > 100.5 && y > 100.5 ? 0.8 : 0.2; });
  const PrimitiveOptions options = UnscaledOptions();
  const MonogenicSignal m = ComputeMonogenic(GreyFromBgr(image), options.wavelength,
                                             options.bandwidth, options.tensor_sigma);
  const cv::Mat id = ClassifyIntrinsicDimension(m, options.i0d_amplitude, options.i1d_coherence);
  EXPECT_EQ(id.at<uint8_t>(100, 100), static_cast<uint8_t>(IntrinsicDimension::kI2D));
  EXPECT_EQ(id.at<uint8_t>(150, 100), static_cast<uint8_t>(IntrinsicDimension::kI1D));
}

TEST(Primitives, ColoursAreSampledOnBothSides) {
  const double o = 30 * kPi / 180;
  const Eigen::Vector2d centre(100, 100);
  cv::Mat image(kSize, kSize, CV_8UC3);
  for (int r = 0; r < kSize; ++r) {
    for (int c = 0; c < kSize; ++c) {
      // BGR: red on the left (-n) side, blue on the right (+n) side.
      image.at<cv::Vec3b>(r, c) =
          SignedDistance(c, r, centre, o) < 0 ? cv::Vec3b(20, 20, 200) : cv::Vec3b(200, 40, 20);
    }
  }
  const auto primitives = InnerI1D(ExtractPrimitives(image, UnscaledOptions()), 20);
  ASSERT_FALSE(primitives.empty());
  for (const auto& p : primitives) {
    // Whatever the phase sign, the red side and the blue side are on opposite sides.
    const bool red_left = p.colour_left.x() > p.colour_left.z();
    EXPECT_TRUE(red_left) << p;
    EXPECT_GT(p.colour_right.z(), p.colour_right.x()) << p;
    EXPECT_NEAR(p.colour_left.x(), 0.578f, 0.05f) << p;  // sRGB 200 -> linear 0.578
  }
}

TEST(Primitives, RejectsEmptyImageAndBadOptions) {
  EXPECT_THROW(ExtractPrimitives(cv::Mat(), PrimitiveOptions{}), InputError);
  PrimitiveOptions bad;
  bad.spacing = -1;
  EXPECT_THROW(bad.Check(), InputError);
  try {
    bad.Check();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "primitives.spacing");
  }
}

}  // namespace
}  // namespace ecvgrasp
