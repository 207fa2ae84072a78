// SPDX-License-Identifier: MIT
// Procedural textures: seeded determinism, and the texture contrast stereo matching needs.
#include "core/scene/textures.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/geometry/colour.h"

namespace ecvgrasp {
namespace {

TextureSpec Label(int seed) {
  TextureSpec s;
  s.kind = TextureSpec::Kind::kLabel;
  s.seed = seed;
  s.colour = {0.9f, 0.88f, 0.8f};
  s.accents = {{0.02f, 0.08f, 0.4f}, {0.6f, 0.05f, 0.03f}, {0.9f, 0.55f, 0.02f}};
  return s;
}

cv::Mat Luminance(const cv::Mat& rgb) {
  cv::Mat lum(rgb.size(), CV_32F);
  for (int r = 0; r < rgb.rows; ++r) {
    for (int c = 0; c < rgb.cols; ++c) {
      const cv::Vec3f p = rgb.at<cv::Vec3f>(r, c);
      // Perceptual (sRGB-encoded) lightness is what a camera image's contrast follows.
      lum.at<float>(r, c) = LinearToSrgb(0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2]);
    }
  }
  return lum;
}

// Mean gradient magnitude of the sRGB luminance, per texel.
double MeanGradient(const cv::Mat& rgb) {
  const cv::Mat lum = Luminance(rgb);
  cv::Mat gx, gy, mag;
  cv::Sobel(lum, gx, CV_32F, 1, 0, 3, 1.0 / 8);
  cv::Sobel(lum, gy, CV_32F, 0, 1, 3, 1.0 / 8);
  cv::magnitude(gx, gy, mag);
  return cv::mean(mag)[0];
}

// Fraction of square windows of `side` texels whose luminance standard deviation exceeds
// `min_std`: how much of the surface a stereo matcher with that window can lock onto.
double TexturedFraction(const cv::Mat& rgb, int side, double min_std) {
  const cv::Mat lum = Luminance(rgb);
  int textured = 0, total = 0;
  for (int r = 0; r + side <= lum.rows; r += side) {
    for (int c = 0; c + side <= lum.cols; c += side) {
      cv::Scalar mean, std;
      cv::meanStdDev(lum(cv::Rect(c, r, side, side)), mean, std);
      textured += std[0] > min_std;
      ++total;
    }
  }
  return static_cast<double>(textured) / total;
}

double MeanAbsDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  const cv::Scalar m = cv::mean(d);
  return (m[0] + m[1] + m[2]) / 3;
}

TEST(Textures, LabelIsDeterministicPerSeed) {
  const Eigen::Vector2d size(0.09, 0.14);
  const cv::Mat a = BakeTexture(Label(7), size, 2000);
  const cv::Mat b = BakeTexture(Label(7), size, 2000);
  const cv::Mat c = BakeTexture(Label(8), size, 2000);
  ASSERT_EQ(a.type(), CV_32FC3);
  EXPECT_EQ(a.size(), cv::Size(180, 280));
  EXPECT_EQ(MeanAbsDiff(a, b), 0.0);
  EXPECT_GT(MeanAbsDiff(a, c), 0.05);
}

TEST(Textures, LabelHasStereoContrastAtHalfMillimetreTexels) {
  // A saltbox side at 2000 texels/m: 0.5 mm texels, i.e. about one image pixel at 0.6 m.
  const cv::Mat label = BakeTexture(Label(3), {0.09, 0.14}, 2000);
  double min, max;
  cv::minMaxLoc(label.reshape(1), &min, &max);
  EXPECT_GE(min, 0.0);
  EXPECT_LE(max, 1.0);
  EXPECT_GT(MeanGradient(label), 0.04);
  // 5 mm windows (~9 px at 0.6 m, an SGBM block): nearly all carry texture.
  EXPECT_GT(TexturedFraction(label, 10, 0.02), 0.85);
}

TEST(Textures, PlainHasNoContrast) {
  TextureSpec plain;
  plain.colour = {0.3f, 0.5f, 0.2f};
  const cv::Mat img = BakeTexture(plain, {0.1, 0.1}, 2000);
  EXPECT_EQ(MeanGradient(img), 0.0);
  const cv::Scalar mean = cv::mean(img);
  EXPECT_NEAR(mean[0], 0.3, 1e-6);
  EXPECT_NEAR(mean[1], 0.5, 1e-6);
  EXPECT_NEAR(mean[2], 0.2, 1e-6);
}

TEST(Textures, WoodAndNoiseAreSeededAndTextured) {
  for (TextureSpec::Kind kind : {TextureSpec::Kind::kWood, TextureSpec::Kind::kNoise}) {
    TextureSpec s;
    s.kind = kind;
    s.seed = 4;
    s.colour = {0.5f, 0.3f, 0.15f};
    s.plank_width = 0.1;
    const cv::Mat a = BakeTexture(s, {0.3, 0.2}, 2000);
    const cv::Mat b = BakeTexture(s, {0.3, 0.2}, 2000);
    s.seed = 5;
    const cv::Mat c = BakeTexture(s, {0.3, 0.2}, 2000);
    EXPECT_EQ(MeanAbsDiff(a, b), 0.0) << TextureKindName(kind);
    EXPECT_GT(MeanAbsDiff(a, c), 0.005) << TextureKindName(kind);
    EXPECT_GT(MeanGradient(a), 0.004) << TextureKindName(kind);
    EXPECT_GT(TexturedFraction(a, 10, 0.005), 0.8) << TextureKindName(kind);
  }
}

TEST(Textures, SpecsCompareAndPrint) {
  EXPECT_EQ(Label(3), Label(3));
  EXPECT_NE(Label(3), Label(4));
  std::ostringstream os;
  os << Label(3);
  EXPECT_EQ(os.str(), "label(seed=3, colour=(0.9,0.88,0.8), accents=3)");
}

TEST(Textures, SizeFollowsDensityAndIsCapped) {
  EXPECT_EQ(TextureSizeFor({0.09, 0.14}, 2000, 2048), cv::Size(180, 280));
  EXPECT_EQ(TextureSizeFor({1.2, 0.8}, 2000, 2048), cv::Size(2048, 1365));  // aspect kept
  EXPECT_EQ(TextureSizeFor({1e-5, 1e-5}, 2000, 2048), cv::Size(2, 2));
}

}  // namespace
}  // namespace ecvgrasp
