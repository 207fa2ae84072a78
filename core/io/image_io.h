// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

namespace ecvgrasp {

// Reads an 8-bit colour image (BGR). Throws InputError naming `field` (e.g. "--left") and the
// file when it is missing, unreadable or empty.
cv::Mat ReadColourImage(const std::filesystem::path& file, const std::string& field);

// PNG writer (8- or 16-bit, 1 or 3 channels); throws WorkError on failure.
void WritePng(const std::filesystem::path& file, const cv::Mat& image);

// 32-bit float TIFF with 1 or 3 channels, written with libtiff so the channel order in the file
// is the Mat's channel order (channel 0 first), uncompressed, byte-reproducible.
void WriteFloatTiff(const std::filesystem::path& file, const cv::Mat& image);
// Reads such a TIFF back (CV_32FC1 or CV_32FC3, channel order as in the file).
cv::Mat ReadFloatTiff(const std::filesystem::path& file);

}  // namespace ecvgrasp
