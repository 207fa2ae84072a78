// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>

namespace ecvgrasp {

// Plausible ranges every scene and object model is checked against (scenes/README.md, "Bounds").
// They lie far beyond any table-top scene yet close enough that nothing downstream (texture
// baking, ray tracing in float, rigid-body simulation) overflows or runs out of memory.
struct SceneLimits {
  static constexpr double kMaxCoordinate = 100;  // m, |x|, |y|, |z| of a position (table centre)
  static constexpr double kMinSize = 1e-4;       // m, smallest object dimension (0.1 mm)
  static constexpr double kMaxSize = 10;         // m, largest object dimension or mesh extent
  static constexpr double kMinTableSide = 0.01, kMaxTableSide = 200;           // m
  static constexpr double kMinTableThickness = 1e-3, kMaxTableThickness = 10;  // m
  static constexpr double kMinFocal = 1, kMaxFocal = 1e6;                      // px
  static constexpr double kMinBaseline = 1e-3, kMaxBaseline = 10;              // m
  static constexpr int kMinImageSide = 16, kMaxImageSide = 16384;              // px
  static constexpr long long kMaxImagePixels = 1LL << 24;  // width x height (4096 x 4096)
  static constexpr double kMaxNoise = 255;                 // grey levels (sigma, shot gain)
  static constexpr double kMaxIntensity = 1e6;             // light intensity and ambient
  static constexpr double kMaxLightRadius = 10;            // m
  static constexpr int kMaxLights = 16;
  static constexpr int kMaxObjects = 64;
  static constexpr double kMaxAngleDeg = 360;               // |roll|, |pitch|, |yaw|
  static constexpr double kMinMass = 1e-3, kMaxMass = 1e3;  // kg
  static constexpr double kMaxFriction = 10;
  static constexpr double kMinShininess = 1, kMaxShininess = 1e4;
  static constexpr double kMinMeshScale = 1e-6, kMaxMeshScale = 1e6;
  static constexpr double kMinPattern = 1e-4, kMaxPattern = 10;  // m, texture feature sizes
  static constexpr int kMaxProfilePoints = 4096;
  // Sum over the scene of baked procedural texels and image-texture pixels: 2^26 texels are
  // 768 MB as linear-RGB floats (a 1.2 x 0.8 m table takes 2.8 M, a 9 cm box 0.1 M).
  static constexpr long long kMaxSceneTexels = 1LL << 26;
  static constexpr long long kMaxSceneTriangles = 1LL << 22;  // over all objects
  static constexpr size_t kMaxJsonBytes = size_t{16} << 20;   // scene and model files
};

}  // namespace ecvgrasp
