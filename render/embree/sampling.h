// SPDX-License-Identifier: MIT
// Counter-based random numbers for the renderer: every random number is a hash of (scene seed,
// eye, pixel, sample, purpose), so images do not depend on thread count or scheduling.
#pragma once

#include <cmath>
#include <cstdint>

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
  kStrata = 4,       // shuffling of strata for non-square sample counts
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

// Two independent standard normal numbers for (pixel, stream, index): Marsaglia's polar
// method (no trigonometry); the rejected pairs use further counters of the same index.
inline void StandardNormalPair(std::uint64_t pixel_key, RandomStream stream, std::uint64_t index,
                               float& g0, float& g1) {
  const std::uint64_t base = index << 8;
  for (std::uint64_t attempt = 0; attempt < 128; ++attempt) {
    const float x = 2.0f * Uniform01(pixel_key, stream, base + 2 * attempt) - 1.0f;
    const float y = 2.0f * Uniform01(pixel_key, stream, base + 2 * attempt + 1) - 1.0f;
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
