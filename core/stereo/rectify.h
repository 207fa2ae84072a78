// SPDX-License-Identifier: MIT
// Real stereo pairs: reading them with their calibration and rectifying them when the
// calibration is OpenCV's usual two-camera form (M1 D1 M2 D2 R T from stereoCalibrate).
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>

#include "core/io/calib_io.h"
#include "core/io/stereo_frame.h"

namespace ecvgrasp {

// Rectifies a raw pair with its two-camera calibration (calib.rectified == false): OpenCV's
// stereoRectify (zero disparity at infinity, alpha 0 so no invalid border), undistortion and
// bilinear remapping. The result is a StereoFrame with the rectified rig (shared K, baseline
// along +x). Throws InputError naming `calib_file` when the calibration cannot describe a
// horizontal pair with the right camera at +x, or the images disagree with its image size.
StereoFrame RectifyPair(const cv::Mat& left, const cv::Mat& right, const CalibrationFile& calib,
                        const std::filesystem::path& calib_file);

// Reads a pair and its calibration (calib.yml as `render` writes it, or OpenCV's stereo YAML)
// and rectifies it when needed. Throws InputError with the file and field at fault: missing or
// empty images, mismatched sizes, missing calibration fields, a non-rectified calibration
// without distortion coefficients.
StereoFrame LoadStereoPair(const std::filesystem::path& left, const std::filesystem::path& right,
                           const std::filesystem::path& calib);

}  // namespace ecvgrasp
