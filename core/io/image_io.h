// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

namespace ecvgrasp {

// Limits of every image reader (scenes/README.md, "Bounds"): the header is read first and an
// image that would not fit is refused before anything is decoded, so a small file claiming
// 100,000 x 100,000 pixels costs nothing.
inline constexpr size_t kMaxImageFileBytes = size_t{256} << 20;
inline constexpr long long kMaxImagePixels = 1LL << 24;  // 16.7 M, e.g. 4096 x 4096
inline constexpr int kMaxImageSide = 16384;              // px

// Format ("PNG", "JPEG", "BMP", "TIFF", "PNM") and size from an image file's first bytes.
struct ImageHeader {
  std::string format;
  int width = 0, height = 0;  // px
};

// Reads the header of image file bytes. Throws InputError(where, field, ...) mentioning `name`
// (the file) for another format (only these five are decoded), a damaged header, a zero size,
// or more than kMaxImagePixels pixels or kMaxImageSide per side.
ImageHeader ReadImageHeader(const std::string& bytes, const std::string& where,
                            const std::string& field, const std::string& name);

// Decodes image file bytes (checked with ReadImageHeader first) with OpenCV's imdecode flags.
// Decoder libraries print their complaints on stderr; these are captured and become part of
// the InputError when decoding fails (nothing else reaches stderr).
cv::Mat DecodeImage(const std::string& bytes, int imread_flags, const std::string& where,
                    const std::string& field, const std::string& name);

// ReadFileBytes (at most kMaxImageFileBytes) + ReadImageHeader + DecodeImage.
cv::Mat ReadImageFile(const std::filesystem::path& file, int imread_flags, const std::string& where,
                      const std::string& field);

// Reads an 8-bit colour image (BGR). Throws InputError naming `field` (e.g. "--left") and the
// file when it is missing, unreadable, empty or beyond the limits above.
cv::Mat ReadColourImage(const std::filesystem::path& file, const std::string& field);

// PNG writer (8- or 16-bit, 1 or 3 channels); throws WorkError on failure.
void WritePng(const std::filesystem::path& file, const cv::Mat& image);
// Lossy 8-bit writers for the report's thumbnails and animation frames (quality 1-100; WebP
// 101 = lossless); byte-reproducible for the same image. Throw WorkError on failure.
void WriteJpeg(const std::filesystem::path& file, const cv::Mat& image, int quality = 85);
void WriteWebp(const std::filesystem::path& file, const cv::Mat& image, int quality = 80);

// 32-bit float TIFF with 1 or 3 channels, written with libtiff so the channel order in the file
// is the Mat's channel order (channel 0 first), uncompressed, byte-reproducible.
void WriteFloatTiff(const std::filesystem::path& file, const cv::Mat& image);
// Reads such a TIFF back (CV_32FC1 or CV_32FC3, channel order as in the file); InputError for
// anything else, or beyond the limits above.
cv::Mat ReadFloatTiff(const std::filesystem::path& file);

}  // namespace ecvgrasp
