// SPDX-License-Identifier: MIT
// 2D edge primitives (DESIGN section 5): one-scale local phase analysis with the monogenic
// signal, intrinsic dimensionality, sparse sub-pixel placement and three colours.
//
// Image conventions: pixel centres at integer (u, v) = (column, row), x right, y down.
// An edge primitive's orientation o in [0, pi) is the direction of the edge line,
// tangent t = (cos o, sin o); its normal is n = (-sin o, cos o). "Left" colours are sampled at
// position - offset * n, "right" colours at position + offset * n. The phase is measured along
// n: 0 for a bright line, pi for a dark line, +pi/2 for a step from dark (left) to bright
// (right), -pi/2 for a step from bright to dark.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <ostream>
#include <vector>

#include "core/common/errors.h"

namespace ecvgrasp {

// Homogeneous (i0D), edge-like (i1D) or corner/texture-like (i2D) image structure.
enum class IntrinsicDimension : std::uint8_t { kI0D = 0, kI1D = 1, kI2D = 2 };
const char* ToString(IntrinsicDimension d);

struct EdgePrimitive2D {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // px, sub-pixel, pixel centres at integers
  double orientation = 0;                              // rad in [0, pi), direction of the edge line
  double phase = 0;       // rad in (-pi, pi], along the normal (see the file comment)
  double amplitude = 0;   // local amplitude, in units of the contrast of a grey step in [0, 1]
  double coherence = 0;   // [0, 1], structure-tensor coherence of the Riesz components
  double confidence = 0;  // [0, 1], from amplitude and coherence
  double length = 0;      // px, the fixed length of the primitive's segment
  IntrinsicDimension kind = IntrinsicDimension::kI1D;       // kI1D or kI2D (never kI0D)
  Eigen::Vector3f colour_left = Eigen::Vector3f::Zero();    // linear RGB at position - offset*n
  Eigen::Vector3f colour_middle = Eigen::Vector3f::Zero();  // linear RGB on the edge
  Eigen::Vector3f colour_right = Eigen::Vector3f::Zero();   // linear RGB at position + offset*n

  Eigen::Vector2d Tangent() const;  // (cos o, sin o)
  Eigen::Vector2d Normal() const;   // (-sin o, cos o)
  bool operator==(const EdgePrimitive2D& o) const;
};
std::ostream& operator<<(std::ostream& os, const EdgePrimitive2D& p);

// Pixel options are given for a 1280 px wide image and scale with the image width
// (scale = width / reference_width), so the same defaults suit a 640 px test render.
struct PrimitiveOptions {
  double reference_width = 1280;  // px: the image width the pixel options below are given for
  double wavelength = 6.0;        // px at reference width: centre wavelength of the log-Gabor
  double bandwidth = 0.55;        // sigma/f0 of the log-Gabor radial profile (0.55 ~ 2 octaves)
  double tensor_sigma = 1.5;      // px at reference width: window of the structure tensor
  double i0d_amplitude = 0.03;    // step contrast: below it a pixel is homogeneous (i0D)
  double i1d_coherence = 0.75;    // [0,1]: coherence above it is edge-like (i1D), else i2D
  double spacing = 6.0;           // px at reference width: minimum distance between primitives
                                  // along an edge
  double parallel_offset = 4.0;   // px at reference width: parallel edges farther apart across
                                  // than this are sampled separately (spacing does not apply)
  double length = 7.0;            // px at reference width: length of a primitive's segment
  double colour_offset = 3.0;     // px at reference width: colour samples beside the edge
  double border = 6.0;            // px at reference width: no primitives closer to the border
  double line_fit_radius = 8.0;   // px at reference width: orientation from a line fit to the
                                  // sub-pixel edge points within this radius
  double full_confidence_amplitude = 0.15;  // step contrast at which amplitude confidence is 1
  bool keep_i2d = true;  // also place primitives at i2D points (shown, not matched)

  template <class V>
  void Visit(V&& v) {
    v("reference_width", reference_width,
      "px: image width the pixel options are given for; in [16, inf)");
    v("wavelength", wavelength, "px at reference width: log-Gabor centre wavelength; in [3, 64]");
    v("bandwidth", bandwidth, "sigma/f0: width of the log-Gabor radial profile; in (0.2, 0.95)");
    v("tensor_sigma", tensor_sigma,
      "px at reference width: structure tensor window sigma; in (0, 20]");
    v("i0d_amplitude", i0d_amplitude, "step contrast: i0D below it; in (0, 1)");
    v("i1d_coherence", i1d_coherence, "coherence: i1D above it, else i2D; in [0, 1]");
    v("spacing", spacing,
      "px at reference width: minimum distance between primitives; in [1, 100]");
    v("parallel_offset", parallel_offset,
      "px at reference width: parallel edges this far apart across are sampled separately; in (0, "
      "spacing]");
    v("length", length, "px at reference width: segment length of a primitive; in (0, 100]");
    v("colour_offset", colour_offset,
      "px at reference width: colour sample offset from edge; in (0, 30]");
    v("border", border, "px at reference width: margin without primitives; in [0, 200]");
    v("line_fit_radius", line_fit_radius,
      "px at reference width: orientation line-fit radius; in (0, 50]");
    v("full_confidence_amplitude", full_confidence_amplitude,
      "step contrast: amplitude at which confidence reaches 1; in (0, inf)");
    v("keep_i2d", keep_i2d, "also place primitives at i2D points");
  }
  void Check() const;  // throws InputError("--set", "primitives.<field>", ...)
  double Scale(int image_width) const { return image_width / reference_width; }
};

// Per-pixel local phase analysis of a grey image. All CV_32FC1, the input's size.
struct MonogenicSignal {
  cv::Mat even;   // band-passed image
  cv::Mat odd_x;  // Riesz components of the band-passed image
  cv::Mat odd_y;
  cv::Mat amplitude;  // sqrt(even^2 + odd_x^2 + odd_y^2), step-contrast units
  cv::Mat normal_x;   // unit normal (across the edge) from the smoothed structure tensor
  cv::Mat normal_y;   // of the Riesz components; its sign is arbitrary
  cv::Mat coherence;  // [0, 1]
};

// Edge-line orientation in [0, pi) at pixel (x, y), perpendicular to the tensor normal.
double OrientationAt(const MonogenicSignal& m, int x, int y);

// grey: CV_32FC1 in [0, 1]. wavelength and tensor_sigma in px of this image.
MonogenicSignal ComputeMonogenic(const cv::Mat& grey, double wavelength, double bandwidth,
                                 double tensor_sigma);

// Linear RGB of an 8-bit sRGB BGR image (converted through `lut`, SrgbByteToLinearTable): the
// mean of three bilinear samples at `centre` and centre +- tangent, clamped at the border. How
// a primitive's three colours are sampled (and the contour bridges' colour profiles).
Eigen::Vector3f SampleColour(const cv::Mat& bgr, const float* lut, const Eigen::Vector2d& centre,
                             const Eigen::Vector2d& tangent);

// Local phase in (-pi, pi] at a sub-pixel position, measured along the normal of `orientation`.
double PhaseAt(const MonogenicSignal& m, const Eigen::Vector2d& position, double orientation);

// Per-pixel classification (CV_8UC1 holding IntrinsicDimension values).
cv::Mat ClassifyIntrinsicDimension(const MonogenicSignal& m, double i0d_amplitude,
                                   double i1d_coherence);

// Grey level in [0,1] (sRGB-encoded luma) of an 8-bit BGR image, and its linear RGB float copy
// (CV_32FC3, RGB channel order) used for colour samples.
cv::Mat GreyFromBgr(const cv::Mat& bgr);
cv::Mat LinearRgbFromBgr(const cv::Mat& bgr);

// The 2D primitives of one image (CV_8UC3 BGR, sRGB). Throws InputError on an empty image or
// a wrong type.
std::vector<EdgePrimitive2D> ExtractPrimitives(const cv::Mat& bgr, const PrimitiveOptions& options);

}  // namespace ecvgrasp
