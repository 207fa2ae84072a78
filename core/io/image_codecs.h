// SPDX-License-Identifier: MIT
// How image_io.h decodes and encodes. OpenCV's imgcodecs library links about 110 more shared
// libraries (GDAL, DICOM, OpenEXR, ...): loading and relocating them costs every process that
// links it about 0.1 s of CPU before main(), a tenth of a whole `analyze`. So it is opened at
// run time, on the first image that needs it, and the PNGs of a pair (the format `render`
// writes and the common one of real pairs) are decoded with libpng directly, exactly as
// OpenCV's PNG decoder does (tests/io/image_codecs_test.cpp compares the two).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace ecvgrasp::internal {

// What DecodePngDirectly did.
enum class DirectDecode {
  kDecoded,    // `image` holds the picture
  kFailed,     // libpng refused the file; `complaint` says why
  kNotHandled  // a PNG this decoder leaves to OpenCV (or not a PNG): nothing was done
};

// Decodes PNG bytes as cv::imdecode(bytes, flags) would, for the PNGs whose decoding is plain:
// 8- or 16-bit grey, RGB or RGBA, not interlaced, without palette, transparency or Exif chunks,
// and flags IMREAD_COLOR or IMREAD_UNCHANGED. Any other input is kNotHandled.
DirectDecode DecodePngDirectly(const std::string& bytes, int imread_flags, cv::Mat& image,
                               std::string& complaint);

// cv::imdecode and cv::imencode from libopencv_imgcodecs, opened on first use (and kept open).
// Throw WorkError when the library or its functions cannot be found; otherwise they behave as
// OpenCV's (cv::Exception included).
cv::Mat OpenCvDecode(const cv::Mat& buffer, int imread_flags);
bool OpenCvEncode(const std::string& ext, const cv::Mat& image, std::vector<unsigned char>& bytes,
                  const std::vector<int>& params);

}  // namespace ecvgrasp::internal
