// SPDX-License-Identifier: MIT
#include "core/io/image_codecs.h"

#include <dlfcn.h>
#include <fmt/format.h>
#include <png.h>

#include <cstdio>
#include <cstring>
#include <mutex>
#include <opencv2/imgcodecs.hpp>

#include "core/common/errors.h"

namespace ecvgrasp::internal {
namespace {

uint32_t Be32(const std::string& b, size_t i) {
  uint32_t v = 0;
  for (size_t k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(b[i + k]);
  return v;
}

// The PNG's header, when the file is one DecodePngDirectly decodes: its chunks up to the first
// IDAT are all known to leave OpenCV's decoder on its plain path.
struct PlainPng {
  bool plain = false;
  int bit_depth = 0, colour_type = 0;
};

PlainPng ScanPng(const std::string& b) {
  PlainPng png;
  size_t at = 8;  // after the signature
  bool first = true;
  while (at + 12 <= b.size()) {
    const uint32_t length = Be32(b, at);
    const std::string type = b.substr(at + 4, 4);
    if (length > b.size() - at - 12) return png;
    if (first) {
      // IHDR: width, height, bit depth, colour type, compression, filter, interlace.
      if (type != "IHDR" || length != 13) return png;
      png.bit_depth = static_cast<unsigned char>(b[at + 16]);
      png.colour_type = static_cast<unsigned char>(b[at + 17]);
      const int interlace = static_cast<unsigned char>(b[at + 20]);
      if ((png.bit_depth != 8 && png.bit_depth != 16) || interlace != 0 ||
          (png.colour_type != PNG_COLOR_TYPE_GRAY && png.colour_type != PNG_COLOR_TYPE_RGB &&
           png.colour_type != PNG_COLOR_TYPE_RGB_ALPHA)) {
        return png;
      }
      first = false;
    } else if (type == "IDAT") {
      png.plain = true;
      return png;
    } else {
      // Ancillary chunks libpng reads without changing any pixel (OpenCV asks for no gamma,
      // colour-space or shift transform). Anything else (PLTE, tRNS, eXIf, animation) is
      // OpenCV's to decode.
      static const char* const kInert[] = {"gAMA", "cHRM", "sRGB", "iCCP", "sBIT",
                                           "pHYs", "tEXt", "zTXt", "iTXt", "tIME"};
      bool inert = false;
      for (const char* k : kInert) inert = inert || type == k;
      if (!inert) return png;
    }
    at += 12 + length;
  }
  return png;
}

struct PngSource {
  const unsigned char* data = nullptr;
  size_t size = 0, pos = 0;
  char message[200] = {};
};

void ReadFromBytes(png_structp png, png_bytep out, png_size_t n) {
  auto* s = static_cast<PngSource*>(png_get_io_ptr(png));
  if (n > s->size - s->pos) png_error(png, "PNG input buffer is incomplete");  // OpenCV's words
  std::memcpy(out, s->data + s->pos, n);
  s->pos += n;
}

[[noreturn]] void OnPngError(png_structp png, png_const_charp message) {
  auto* s = static_cast<PngSource*>(png_get_error_ptr(png));
  std::snprintf(s->message, sizeof(s->message), "libpng error: %s", message);
  png_longjmp(png, 1);
}

void OnPngWarning(png_structp, png_const_charp) {}  // OpenCV's shown none either (stderr quiet)

// libpng's reading into `image` (allocated: rows, cols and type as cv::imdecode makes them),
// with the transforms OpenCV's PngDecoder::readData sets for this image and output type. Only
// plain data lives in this frame: libpng's errors longjmp out of it.
bool ReadPng(PngSource& source, const PlainPng& header, cv::Mat& image, png_bytep* rows) {
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &source, OnPngError, OnPngWarning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_read_fn(png, &source, ReadFromBytes);
  png_read_info(png, info);
  if (static_cast<int>(png_get_image_width(png, info)) != image.cols ||
      static_cast<int>(png_get_image_height(png, info)) != image.rows) {
    png_error(png, "IHDR size differs from the header read first");
  }
  const bool colour = image.channels() > 1;
  if (image.depth() == CV_8U && header.bit_depth == 16) {
    png_set_strip_16(png);
  } else {
    png_set_swap(png);  // little-endian host: 16-bit samples in the host's order
  }
  if (image.channels() < 4) png_set_strip_alpha(png);
  if ((header.colour_type & PNG_COLOR_MASK_COLOR) && colour) {
    png_set_bgr(png);
  } else if (colour) {
    png_set_gray_to_rgb(png);
  } else {
    png_set_rgb_to_gray(png, 1, 0.299, 0.587);
  }
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

}  // namespace

DirectDecode DecodePngDirectly(const std::string& bytes, int imread_flags, cv::Mat& image,
                               std::string& complaint) {
  if (imread_flags != cv::IMREAD_COLOR && imread_flags != cv::IMREAD_UNCHANGED) {
    return DirectDecode::kNotHandled;
  }
  if (bytes.size() < 8 || bytes.compare(0, 8, "\x89PNG\r\n\x1a\n", 8) != 0) {
    return DirectDecode::kNotHandled;
  }
  const PlainPng header = ScanPng(bytes);
  if (!header.plain) return DirectDecode::kNotHandled;
  // The type cv::imdecode gives (PngDecoder::readHeader, then the flags).
  const int width = static_cast<int>(Be32(bytes, 16)), height = static_cast<int>(Be32(bytes, 20));
  int type = CV_8UC3;
  if (imread_flags == cv::IMREAD_UNCHANGED) {
    const int channels = header.colour_type == PNG_COLOR_TYPE_RGB         ? 3
                         : header.colour_type == PNG_COLOR_TYPE_RGB_ALPHA ? 4
                                                                          : 1;
    type = CV_MAKETYPE(header.bit_depth == 16 ? CV_16U : CV_8U, channels);
  }
  if (width <= 0 || height <= 0) return DirectDecode::kNotHandled;
  image.create(height, width, type);
  std::vector<png_bytep> rows(static_cast<size_t>(height));
  for (int y = 0; y < height; ++y) rows[static_cast<size_t>(y)] = image.ptr(y);
  PngSource source;
  source.data = reinterpret_cast<const unsigned char*>(bytes.data());
  source.size = bytes.size();
  if (ReadPng(source, header, image, rows.data())) return DirectDecode::kDecoded;
  image.release();
  complaint = source.message;
  return DirectDecode::kFailed;
}

namespace {

// OpenCV's imgcodecs has no C interface: its two functions are looked up by their C++ names
// (Itanium ABI; the soname, e.g. libopencv_imgcodecs.so.406, pins the signatures).
using DecodeFn = cv::Mat (*)(cv::InputArray, int);
using EncodeFn = bool (*)(const cv::String&, cv::InputArray, std::vector<uchar>&,
                          const std::vector<int>&);
constexpr const char* kDecodeSymbol = "_ZN2cv8imdecodeERKNS_11_InputArrayEi";
constexpr const char* kEncodeSymbol =
    "_ZN2cv8imencodeERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEERKNS_11_"
    "InputArrayERSt6vectorIhSaIhEERKSB_IiSaIiEE";

struct OpenCvCodecs {
  DecodeFn decode = nullptr;
  EncodeFn encode = nullptr;
  std::string failure;
};

const OpenCvCodecs& Codecs() {
  static const OpenCvCodecs codecs = [] {
    OpenCvCodecs c;
    // Kept open for the life of the process.
    void* library = dlopen(ECVGRASP_IMGCODECS_SONAME, RTLD_NOW | RTLD_LOCAL);
    if (library == nullptr) {
      const char* why = dlerror();
      c.failure =
          fmt::format("cannot open {} ({})", ECVGRASP_IMGCODECS_SONAME, why ? why : "not found");
      return c;
    }
    c.decode = reinterpret_cast<DecodeFn>(dlsym(library, kDecodeSymbol));
    c.encode = reinterpret_cast<EncodeFn>(dlsym(library, kEncodeSymbol));
    if (c.decode == nullptr || c.encode == nullptr) {
      c.failure = fmt::format("{} has no cv::imdecode or cv::imencode of OpenCV 4's signature",
                              ECVGRASP_IMGCODECS_SONAME);
    }
    return c;
  }();
  if (!codecs.failure.empty()) throw WorkError("image codecs: " + codecs.failure);
  return codecs;
}

}  // namespace

cv::Mat OpenCvDecode(const cv::Mat& buffer, int imread_flags) {
  return Codecs().decode(buffer, imread_flags);
}

bool OpenCvEncode(const std::string& ext, const cv::Mat& image, std::vector<unsigned char>& bytes,
                  const std::vector<int>& params) {
  return Codecs().encode(ext, image, bytes, params);
}

}  // namespace ecvgrasp::internal
