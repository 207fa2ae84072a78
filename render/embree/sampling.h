// SPDX-License-Identifier: MIT
// Counter-based random numbers for the renderer: every random number is a hash of (scene seed,
// eye, pixel, sample, purpose), so images do not depend on thread count or scheduling.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

namespace ecvgrasp::internal {

// SplitMix64's finaliser: a bijective 64-bit mix with good avalanche.
inline std::uint64_t Mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// What a random number is used for; keeps the streams of one pixel independent.
enum class RandomStream : std::uint64_t {
  kPixelJitter = 1,  // sub-pixel sample position
  kLightDisc = 2,    // point on an area light's disc
  kSensorNoise = 3,  // Gaussian sensor noise
  kStrata = 4,       // permutations of strata
  kPenumbra = 5,     // extra shadow rays where a packet straddles a penumbra
};

// A key naming one pixel of one eye of one scene.
inline std::uint64_t PixelKey(int seed, int eye, std::uint64_t pixel_index) {
  return Mix64(Mix64(static_cast<std::uint64_t>(static_cast<std::uint32_t>(seed)) ^
                     (static_cast<std::uint64_t>(eye) << 32)) ^
               pixel_index);
}

// Uniform in [0, 1) for (pixel, stream, index): 24 bits, exact in float. The pixel key is
// already well mixed, so one more mix of key + an odd multiple of (stream, index) suffices.
inline float Uniform01(std::uint64_t pixel_key, RandomStream stream, std::uint64_t index) {
  const std::uint64_t counter = (static_cast<std::uint64_t>(stream) << 56) ^ index;
  const std::uint64_t h = Mix64(pixel_key + counter * 0xD1B54A32D192ED03ull);
  return static_cast<float>(h >> 40) * (1.0f / 16777216.0f);
}

// Two independent uniforms in [0, 1) (24 bits each) from one hash.
inline void Uniform01Pair(std::uint64_t pixel_key, RandomStream stream, std::uint64_t index,
                          float& a, float& b) {
  const std::uint64_t counter = (static_cast<std::uint64_t>(stream) << 56) ^ index;
  const std::uint64_t h = Mix64(pixel_key + counter * 0xD1B54A32D192ED03ull);
  a = static_cast<float>(h >> 40) * (1.0f / 16777216.0f);
  b = static_cast<float>((h >> 16) & 0xFFFFFFu) * (1.0f / 16777216.0f);
}

// The strata of n samples: a side x side jittered grid when n = side^2, else N-rooks (one
// sample in each of n columns and in each of n rows).
class Strata {
 public:
  explicit Strata(int n) : n_(std::max(1, n)) {
    side_ = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n_))));
    if (side_ * side_ != n_) side_ = 0;
    for (int step = 1; step <= std::max(1, n_ - 1); ++step) {
      if (std::gcd(step, n_) == 1) coprime_steps_.push_back(step);
    }
  }
  int count() const { return n_; }

  // A permutation of {0, ..., n-1} chosen by (pixel, salt): k -> (k * step + shift) mod n,
  // step coprime to n. Pairs the strata of two sampled dimensions without correlating them.
  int Permute(std::uint64_t pixel_key, std::uint64_t salt, int k) const {
    if (n_ == 1) return 0;
    float a, b;
    Uniform01Pair(pixel_key, RandomStream::kStrata, salt, a, b);
    const int steps = static_cast<int>(coprime_steps_.size());
    const int step = coprime_steps_[std::min(steps - 1, static_cast<int>(a * steps))];
    const int shift = std::min(n_ - 1, static_cast<int>(b * n_));
    return (k * step + shift) % n_;
  }

  // Point in [0, 1)^2 in stratum `cell`: grid cell (cell % side, cell / side), or for
  // N-rooks column `cell` and the row a pixel-dependent permutation (`row_salt`) gives it.
  // Jitter from (stream, index).
  void Point(std::uint64_t pixel_key, RandomStream stream, std::uint64_t index, int cell,
             std::uint64_t row_salt, float& x, float& y) const {
    float jx, jy;
    Uniform01Pair(pixel_key, stream, index, jx, jy);
    if (side_ > 0) {
      const float inv = 1.0f / static_cast<float>(side_);
      x = (static_cast<float>(cell % side_) + jx) * inv;
      y = (static_cast<float>(cell / side_) + jy) * inv;
      return;
    }
    const float inv = 1.0f / static_cast<float>(n_);
    x = (static_cast<float>(cell) + jx) * inv;
    y = (static_cast<float>(Permute(pixel_key, row_salt, cell)) + jy) * inv;
  }

 private:
  int n_ = 1;
  int side_ = 1;                    // 0 when n is not a perfect square
  std::vector<int> coprime_steps_;  // 1 <= step < n with gcd(step, n) = 1
};

// sin and cos for |t| <= pi/4 by their Taylor series (error < 4e-7): the only angles the
// concentric disc map needs, at a fraction of the cost of libm's sincos.
inline void SinCosQuarterPi(float t, float& s, float& c) {
  const float t2 = t * t;
  s = t * (1.0f - t2 / 6.0f * (1.0f - t2 / 20.0f * (1.0f - t2 / 42.0f)));
  c = 1.0f - t2 / 2.0f * (1.0f - t2 / 12.0f * (1.0f - t2 / 30.0f * (1.0f - t2 / 56.0f)));
}

// Shirley and Chiu's concentric map of [0, 1)^2 onto the unit disc: area-preserving, so
// strata of the square stay equal-area strata of the disc.
inline void ConcentricDisc(float u, float v, float& x, float& y) {
  const float a = 2.0f * u - 1.0f, b = 2.0f * v - 1.0f;
  if (a == 0.0f && b == 0.0f) {
    x = y = 0.0f;
    return;
  }
  constexpr float kQuarterPi = 0.78539816339744830962f;
  float s, c;
  if (std::abs(a) > std::abs(b)) {
    SinCosQuarterPi(kQuarterPi * (b / a), s, c);
    x = a * c;
    y = a * s;
  } else {
    // phi = pi/2 - t: cos(phi) = sin(t), sin(phi) = cos(t).
    SinCosQuarterPi(kQuarterPi * (a / b), s, c);
    x = b * s;
    y = b * c;
  }
}

// Two independent standard normal numbers for (pixel, stream, index): Marsaglia's polar
// method (no trigonometry); the rejected pairs use further counters of the same index.
inline void StandardNormalPair(std::uint64_t pixel_key, RandomStream stream, std::uint64_t index,
                               float& g0, float& g1) {
  const std::uint64_t base = index << 8;
  for (std::uint64_t attempt = 0; attempt < 128; ++attempt) {
    float x, y;
    Uniform01Pair(pixel_key, stream, base + attempt, x, y);
    x = 2.0f * x - 1.0f;
    y = 2.0f * y - 1.0f;
    const float s = x * x + y * y;
    if (s >= 1.0f || s == 0.0f) continue;
    const float f = std::sqrt(-2.0f * std::log(s) / s);
    g0 = x * f;
    g1 = y * f;
    return;
  }
  g0 = g1 = 0.0f;  // 128 rejections in a row: probability 0.215^128, i.e. never
}

}  // namespace ecvgrasp::internal
