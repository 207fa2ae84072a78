// SPDX-License-Identifier: MIT
#include "core/io/image_io.h"

#include <fmt/format.h>
#include <tiffio.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "core/common/errors.h"

namespace ecvgrasp {
namespace {
struct TiffCloser {
  void operator()(TIFF* t) const { TIFFClose(t); }
};
using TiffPtr = std::unique_ptr<TIFF, TiffCloser>;

// libtiff reports through global handlers; silence them, our exceptions carry the context.
void QuietTiff() {
  static const bool once = [] {
    TIFFSetWarningHandler(nullptr);
    TIFFSetErrorHandler(nullptr);
    return true;
  }();
  (void)once;
}
}  // namespace

cv::Mat ReadColourImage(const std::filesystem::path& file, const std::string& field) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(field, file.string(), "image file not found");
  }
  cv::Mat image = cv::imread(file.string(), cv::IMREAD_COLOR);
  if (image.empty()) throw InputError(field, file.string(), "cannot decode image");
  if (image.cols < 16 || image.rows < 16) {
    throw InputError(field, file.string(),
                     fmt::format("image too small ({}x{})", image.cols, image.rows));
  }
  return image;
}

void WritePng(const std::filesystem::path& file, const cv::Mat& image) {
  // Encoded in memory and written here: libpng reports a failed write on stderr itself ("libpng
  // error: ..."), a second line beside ours; in memory it cannot fail that way, and the write's
  // own error (a full disk) gets our one line.
  std::vector<unsigned char> png;
  try {
    if (!cv::imencode(".png", image, png, {cv::IMWRITE_PNG_COMPRESSION, 6})) {
      throw WorkError(fmt::format("{}: cannot encode PNG", file.string()));
    }
  } catch (const cv::Exception& e) {
    throw WorkError(fmt::format("{}: cannot encode PNG: {}", file.string(), e.what()));
  }
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  out.close();
  if (!out) {
    throw WorkError(fmt::format("{}: cannot write PNG ({})", file.string(), std::strerror(errno)));
  }
}

void WriteFloatTiff(const std::filesystem::path& file, const cv::Mat& image) {
  QuietTiff();
  if (image.depth() != CV_32F || (image.channels() != 1 && image.channels() != 3)) {
    throw WorkError(fmt::format("{}: float TIFF needs CV_32FC1 or CV_32FC3", file.string()));
  }
  TiffPtr tif(TIFFOpen(file.string().c_str(), "w"));
  if (!tif) throw WorkError(fmt::format("{}: cannot open TIFF for writing", file.string()));
  const int channels = image.channels();
  TIFFSetField(tif.get(), TIFFTAG_IMAGEWIDTH, image.cols);
  TIFFSetField(tif.get(), TIFFTAG_IMAGELENGTH, image.rows);
  TIFFSetField(tif.get(), TIFFTAG_SAMPLESPERPIXEL, channels);
  TIFFSetField(tif.get(), TIFFTAG_BITSPERSAMPLE, 32);
  TIFFSetField(tif.get(), TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_IEEEFP);
  TIFFSetField(tif.get(), TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
  TIFFSetField(tif.get(), TIFFTAG_PHOTOMETRIC,
               channels == 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK);
  TIFFSetField(tif.get(), TIFFTAG_COMPRESSION, COMPRESSION_NONE);
  TIFFSetField(tif.get(), TIFFTAG_ROWSPERSTRIP, 16);
  for (int r = 0; r < image.rows; ++r) {
    if (TIFFWriteScanline(tif.get(), const_cast<uchar*>(image.ptr(r)), r, 0) < 0) {
      throw WorkError(fmt::format("{}: TIFF write failed at row {}", file.string(), r));
    }
  }
}

cv::Mat ReadFloatTiff(const std::filesystem::path& file) {
  QuietTiff();
  TiffPtr tif(TIFFOpen(file.string().c_str(), "r"));
  if (!tif) throw InputError(file.string(), "", "cannot open TIFF");
  uint32_t w = 0, h = 0;
  uint16_t spp = 1, bps = 0, fmt_ = SAMPLEFORMAT_UINT;
  TIFFGetField(tif.get(), TIFFTAG_IMAGEWIDTH, &w);
  TIFFGetField(tif.get(), TIFFTAG_IMAGELENGTH, &h);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SAMPLESPERPIXEL, &spp);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_BITSPERSAMPLE, &bps);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SAMPLEFORMAT, &fmt_);
  if (bps != 32 || fmt_ != SAMPLEFORMAT_IEEEFP || (spp != 1 && spp != 3) || w == 0 || h == 0) {
    throw InputError(file.string(), "", "expected a 32-bit float TIFF with 1 or 3 channels");
  }
  cv::Mat image(static_cast<int>(h), static_cast<int>(w), CV_32FC(spp));
  for (uint32_t r = 0; r < h; ++r) {
    if (TIFFReadScanline(tif.get(), image.ptr(static_cast<int>(r)), r, 0) < 0) {
      throw InputError(file.string(), "", fmt::format("TIFF read failed at row {}", r));
    }
  }
  return image;
}

}  // namespace ecvgrasp
