// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>

#include "core/geometry/camera.h"

namespace ecvgrasp {

// Ground truth of a rendered frame, all in the left camera, at pixel centres.
struct GroundTruth {
  cv::Mat depth;    // CV_32FC1, z in the left camera frame (m), 0 where nothing
  cv::Mat ids;      // CV_16UC1, 0 nothing, 1 table, object i -> i + 2
  cv::Mat normals;  // CV_32FC3, unit normal (x, y, z in channels 0, 1, 2), left camera frame,
                    // facing the camera; 0 where nothing
  bool empty() const { return depth.empty(); }
};

// A rectified stereo pair with its calibration (and ground truth for rendered scenes).
struct StereoFrame {
  cv::Mat left;   // CV_8UC3, sRGB, BGR channel order (OpenCV)
  cv::Mat right;  // CV_8UC3, same size
  StereoRig rig;
  GroundTruth gt;
};

// Writes left.png, right.png, calib.yml and (when present) gt/depth.tiff, gt/ids.png,
// gt/normals.tiff into `dir`, which must exist.
void WriteStereoFrame(const std::filesystem::path& dir, const StereoFrame& frame);

// Reads a pair from disk and checks it against its calibration; `calib` must describe a
// rectified pair (see core/stereo/rectify.h for unrectified ones). Throws InputError.
StereoFrame ReadRectifiedPair(const std::filesystem::path& left, const std::filesystem::path& right,
                              const std::filesystem::path& calib);

// Reads what WriteStereoFrame wrote (ground truth included when present).
StereoFrame ReadStereoFrameDir(const std::filesystem::path& dir);

// Throws InputError when the two images differ in size, are empty, or disagree with the
// calibration's image size.
void CheckPairMatchesCalibration(const cv::Mat& left, const cv::Mat& right, const StereoRig& rig,
                                 const std::filesystem::path& left_file,
                                 const std::filesystem::path& right_file);

}  // namespace ecvgrasp
