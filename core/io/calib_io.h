// SPDX-License-Identifier: MIT
// calib.yml (OpenCV FileStorage), DESIGN section 11:
//   image_width, image_height, K (3x3), baseline (m), P1, P2 (3x4, rectified; P2's cx may
//   differ from P1's: the rig's doffs), and for rendered scenes world_from_cam (4x4) and
//   table_plane [a,b,c,d] (left camera frame). P1/P2 (or K/P2) whose focal lengths or rows
//   (cy) disagree are rejected: not a rectified pair.
// Also reads Middlebury's calib.txt directly (cam0, cam1, doffs, baseline in mm, width,
// height; recognised by its first line, cam0=...).
// Also reads OpenCV's usual stereo calibration (M1, D1, M2, D2, R, T from stereoCalibrate) for
// pairs that still need rectification (see core/stereo/rectify.h).
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>

#include "core/geometry/camera.h"

namespace ecvgrasp {

struct CalibrationFile {
  bool rectified = true;
  StereoRig rig;  // valid when rectified (K, baseline, optional world_from_cam, table plane)
  // Raw two-camera calibration when !rectified (OpenCV stereoCalibrate convention:
  // x_right = R x_left + T).
  cv::Mat M1, D1, M2, D2, R, T;
  cv::Size image_size;
};

// Throws InputError naming the file and the missing or malformed field.
CalibrationFile ReadCalibration(const std::filesystem::path& file);
void WriteCalibration(const std::filesystem::path& file, const StereoRig& rig);

}  // namespace ecvgrasp
