// SPDX-License-Identifier: MIT
#include "core/io/stereo_frame.h"

#include <fmt/format.h>

#include <future>
#include <opencv2/imgcodecs.hpp>

#include "core/common/errors.h"
#include "core/io/calib_io.h"
#include "core/io/image_io.h"

namespace ecvgrasp {
namespace fs = std::filesystem;

void WriteStereoFrame(const fs::path& dir, const StereoFrame& frame) {
  WritePng(dir / "left.png", frame.left);
  WritePng(dir / "right.png", frame.right);
  WriteCalibration(dir / "calib.yml", frame.rig);
  if (!frame.gt.empty()) {
    fs::create_directories(dir / "gt");
    WriteFloatTiff(dir / "gt" / "depth.tiff", frame.gt.depth);
    WritePng(dir / "gt" / "ids.png", frame.gt.ids);
    WriteFloatTiff(dir / "gt" / "normals.tiff", frame.gt.normals);
  }
}

void CheckPairMatchesCalibration(const cv::Mat& left, const cv::Mat& right, const StereoRig& rig,
                                 const fs::path& left_file, const fs::path& right_file) {
  if (left.empty()) throw InputError("--left", left_file.string(), "empty image");
  if (right.empty()) throw InputError("--right", right_file.string(), "empty image");
  if (left.size() != right.size()) {
    throw InputError("--right", right_file.string(),
                     fmt::format("image size {}x{} differs from the left image's {}x{}", right.cols,
                                 right.rows, left.cols, left.rows));
  }
  if (left.cols != rig.camera.width || left.rows != rig.camera.height) {
    throw InputError("--left", left_file.string(),
                     fmt::format("image size {}x{} differs from the calibration's {}x{}", left.cols,
                                 left.rows, rig.camera.width, rig.camera.height));
  }
}

StereoFrame ReadRectifiedPair(const fs::path& left, const fs::path& right, const fs::path& calib) {
  const CalibrationFile c = ReadCalibration(calib);
  if (!c.rectified) {
    throw InputError(calib.string(), "M1", "pair is not rectified; rectify it first");
  }
  StereoFrame frame;
  frame.rig = c.rig;
  // The two images decode side by side; the left one's error, if any, is the one reported.
  std::future<cv::Mat> right_image =
      std::async(std::launch::async, [&] { return ReadColourImage(right, "--right"); });
  frame.left = ReadColourImage(left, "--left");
  frame.right = right_image.get();
  CheckPairMatchesCalibration(frame.left, frame.right, frame.rig, left, right);
  return frame;
}

StereoFrame ReadStereoFrameDir(const fs::path& dir) {
  StereoFrame frame = ReadRectifiedPair(dir / "left.png", dir / "right.png", dir / "calib.yml");
  if (fs::exists(dir / "gt" / "depth.tiff")) {
    frame.gt.depth = ReadFloatTiff(dir / "gt" / "depth.tiff");
    frame.gt.ids = ReadImageFile(dir / "gt" / "ids.png", cv::IMREAD_UNCHANGED,
                                 (dir / "gt" / "ids.png").string(), "");
    frame.gt.normals = ReadFloatTiff(dir / "gt" / "normals.tiff");
  }
  return frame;
}

}  // namespace ecvgrasp
