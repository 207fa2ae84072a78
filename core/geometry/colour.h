// SPDX-License-Identifier: MIT
// Colours: features store linear RGB in [0,1]; similarity is measured in CIELAB (D65).
// Images on disk are 8-bit sRGB in OpenCV's BGR channel order.
#pragma once

#include <Eigen/Core>

namespace ecvgrasp {

float SrgbToLinear(float c);  // c in [0,1]
float LinearToSrgb(float c);  // c in [0,1]
// Lookup table from an 8-bit sRGB value to linear [0,1].
const float* SrgbByteToLinearTable();

// Linear RGB (r, g, b) in [0,1] to CIELAB (L in [0,100]).
Eigen::Vector3f LinearRgbToLab(const Eigen::Vector3f& rgb);
// Euclidean distance in CIELAB (CIE76 Delta E) between two linear RGB colours.
float DeltaE(const Eigen::Vector3f& rgb_a, const Eigen::Vector3f& rgb_b);

}  // namespace ecvgrasp
