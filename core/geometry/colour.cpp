// SPDX-License-Identifier: MIT
#include "core/geometry/colour.h"

#include <array>
#include <cmath>

namespace ecvgrasp {

float SrgbToLinear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

float LinearToSrgb(float c) {
  if (c <= 0.0f) return 0.0f;
  if (c >= 1.0f) return 1.0f;
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

const float* SrgbByteToLinearTable() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[i] = SrgbToLinear(i / 255.0f);
    return t;
  }();
  return table.data();
}

Eigen::Vector3f LinearRgbToLab(const Eigen::Vector3f& rgb) {
  // sRGB primaries, D65 white.
  const float x = (0.4124564f * rgb.x() + 0.3575761f * rgb.y() + 0.1804375f * rgb.z()) / 0.95047f;
  const float y = 0.2126729f * rgb.x() + 0.7151522f * rgb.y() + 0.0721750f * rgb.z();
  const float z = (0.0193339f * rgb.x() + 0.1191920f * rgb.y() + 0.9503041f * rgb.z()) / 1.08883f;
  auto f = [](float t) {
    constexpr float kDelta = 6.0f / 29.0f;
    return t > kDelta * kDelta * kDelta ? std::cbrt(t) : t / (3 * kDelta * kDelta) + 4.0f / 29.0f;
  };
  const float fx = f(x), fy = f(y), fz = f(z);
  return {116.0f * fy - 16.0f, 500.0f * (fx - fy), 200.0f * (fy - fz)};
}

float DeltaE(const Eigen::Vector3f& rgb_a, const Eigen::Vector3f& rgb_b) {
  return (LinearRgbToLab(rgb_a) - LinearRgbToLab(rgb_b)).norm();
}

}  // namespace ecvgrasp
