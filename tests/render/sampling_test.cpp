// SPDX-License-Identifier: MIT
// The renderer's counter-based sampling: strata are covered once each, the disc map stays on
// the disc and preserves area, the Gaussian has unit variance, streams are independent.
#include "render/embree/sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <utility>

namespace ecvgrasp::internal {
namespace {

TEST(RenderSampling, GridStrataAreEachHitOnce) {
  const Strata strata(16);
  for (std::uint64_t pixel = 0; pixel < 50; ++pixel) {
    const std::uint64_t key = PixelKey(3, 0, pixel);
    std::set<std::pair<int, int>> cells;
    std::set<int> permuted;
    for (int k = 0; k < 16; ++k) {
      float x, y;
      strata.Point(key, RandomStream::kPixelJitter, k, k, 0, x, y);
      ASSERT_GE(x, 0.0f);
      ASSERT_LT(x, 1.0f);
      ASSERT_GE(y, 0.0f);
      ASSERT_LT(y, 1.0f);
      cells.insert({static_cast<int>(x * 4), static_cast<int>(y * 4)});
      permuted.insert(strata.Permute(key, 1, k));
    }
    EXPECT_EQ(cells.size(), 16u);
    EXPECT_EQ(permuted.size(), 16u);
  }
}

TEST(RenderSampling, NRooksCoversEveryColumnAndRowOnce) {
  for (int n : {2, 3, 5, 6, 12}) {
    const Strata strata(n);
    for (std::uint64_t pixel = 0; pixel < 20; ++pixel) {
      const std::uint64_t key = PixelKey(1, 1, pixel);
      std::set<int> columns, rows;
      for (int k = 0; k < n; ++k) {
        float x, y;
        strata.Point(key, RandomStream::kPixelJitter, k, k, 0, x, y);
        columns.insert(static_cast<int>(x * n));
        rows.insert(static_cast<int>(y * n));
      }
      EXPECT_EQ(columns.size(), static_cast<size_t>(n)) << "n = " << n;
      EXPECT_EQ(rows.size(), static_cast<size_t>(n)) << "n = " << n;
    }
  }
}

TEST(RenderSampling, ConcentricDiscIsOnTheDiscAndPreservesArea) {
  // Area preservation: uniform points on the square give E[r^2] = 1/2 and a uniform angle.
  double sum_r2 = 0, sum_x = 0, sum_y = 0;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      float x, y;
      ConcentricDisc((i + 0.5f) / n, (j + 0.5f) / n, x, y);
      const double r2 = x * x + y * y;
      ASSERT_LE(r2, 1.0 + 1e-6);
      sum_r2 += r2;
      sum_x += x;
      sum_y += y;
    }
  }
  EXPECT_NEAR(sum_r2 / (n * n), 0.5, 1e-3);
  EXPECT_NEAR(sum_x / (n * n), 0.0, 1e-3);
  EXPECT_NEAR(sum_y / (n * n), 0.0, 1e-3);
  for (float t = -0.7854f; t <= 0.7854f; t += 0.01f) {
    float s, c;
    SinCosQuarterPi(t, s, c);
    EXPECT_NEAR(s, std::sin(t), 1e-6);
    EXPECT_NEAR(c, std::cos(t), 1e-6);
  }
}

TEST(RenderSampling, GaussianHasUnitVarianceAndStreamsAreIndependent) {
  double sum = 0, sum2 = 0, cross = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    float a, b, c, d;
    StandardNormalPair(PixelKey(9, 0, i), RandomStream::kSensorNoise, 0, a, b);
    StandardNormalPair(PixelKey(9, 1, i), RandomStream::kSensorNoise, 0, c, d);
    sum += a + b;
    sum2 += a * a + b * b;
    cross += a * c;
  }
  EXPECT_NEAR(sum / (2 * n), 0.0, 0.01);
  EXPECT_NEAR(sum2 / (2 * n), 1.0, 0.02);
  EXPECT_NEAR(cross / n, 0.0, 0.02) << "left and right eyes must not share noise";
  // Different seeds give different numbers at the same pixel.
  EXPECT_NE(Uniform01(PixelKey(1, 0, 5), RandomStream::kPixelJitter, 0),
            Uniform01(PixelKey(2, 0, 5), RandomStream::kPixelJitter, 0));
}

}  // namespace
}  // namespace ecvgrasp::internal
