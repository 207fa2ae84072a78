// SPDX-License-Identifier: MIT
#include "core/io/image_io.h"

#include <fmt/format.h>
#include <tiffio.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <utility>
#include <vector>

#include "core/common/errors.h"
#include "core/io/image_codecs.h"
#include "core/io/read_file.h"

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

namespace {

uint32_t Be16(const std::string& b, size_t i) {
  return (static_cast<uint32_t>(static_cast<unsigned char>(b[i])) << 8) |
         static_cast<unsigned char>(b[i + 1]);
}
uint32_t Be32(const std::string& b, size_t i) { return (Be16(b, i) << 16) | Be16(b, i + 2); }
uint32_t Le16(const std::string& b, size_t i) {
  return (static_cast<uint32_t>(static_cast<unsigned char>(b[i + 1])) << 8) |
         static_cast<unsigned char>(b[i]);
}
uint32_t Le32(const std::string& b, size_t i) { return (Le16(b, i + 2) << 16) | Le16(b, i); }

bool StartsWith(const std::string& b, const char* magic, size_t n) {
  return b.size() >= n && b.compare(0, n, magic, n) == 0;
}

// Width and height as 64-bit values, or nullopt for a truncated or inconsistent header.
struct RawSize {
  const char* format;
  std::optional<std::pair<int64_t, int64_t>> size;
};

RawSize PngSize(const std::string& b) {
  if (b.size() < 24 || b.compare(12, 4, "IHDR") != 0) return {"PNG", std::nullopt};
  return {"PNG", std::pair<int64_t, int64_t>(Be32(b, 16), Be32(b, 20))};
}

RawSize JpegSize(const std::string& b) {
  size_t i = 2;
  while (i + 4 <= b.size()) {
    if (static_cast<unsigned char>(b[i]) != 0xFF) return {"JPEG", std::nullopt};
    const auto marker = static_cast<unsigned char>(b[i + 1]);
    if (marker == 0xFF) {  // fill byte
      ++i;
      continue;
    }
    if (marker == 0xD8 || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {
      i += 2;  // markers without a length
      continue;
    }
    if (marker == 0xD9 || marker == 0xDA) break;  // end of image or scan before any frame
    const uint32_t length = Be16(b, i + 2);
    const bool frame =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (frame) {
      if (i + 9 > b.size()) break;
      return {"JPEG", std::pair<int64_t, int64_t>(Be16(b, i + 7), Be16(b, i + 5))};
    }
    if (length < 2) break;
    i += 2 + length;
  }
  return {"JPEG", std::nullopt};
}

RawSize BmpSize(const std::string& b) {
  if (b.size() < 26) return {"BMP", std::nullopt};
  if (Le32(b, 14) == 12) {  // OS/2 BITMAPCOREHEADER: 16-bit sizes
    return {"BMP", std::pair<int64_t, int64_t>(Le16(b, 18), Le16(b, 20))};
  }
  // Signed 32-bit; a negative height means rows stored top-down.
  const auto w = static_cast<int64_t>(static_cast<int32_t>(Le32(b, 18)));
  const auto h = static_cast<int64_t>(static_cast<int32_t>(Le32(b, 22)));
  return {"BMP", std::pair<int64_t, int64_t>(w, h < 0 ? -h : h)};
}

RawSize TiffSize(const std::string& b) {
  const bool le = b[0] == 'I';
  const auto u16 = [&](size_t i) { return le ? Le16(b, i) : Be16(b, i); };
  const auto u32 = [&](size_t i) { return le ? Le32(b, i) : Be32(b, i); };
  if (b.size() < 8 || u16(2) != 42) return {"TIFF", std::nullopt};  // 43 is BigTIFF: not read
  const size_t ifd = u32(4);
  if (ifd + 2 > b.size()) return {"TIFF", std::nullopt};
  const uint32_t entries = u16(ifd);
  int64_t width = -1, height = -1;
  for (uint32_t e = 0; e < entries; ++e) {
    const size_t at = ifd + 2 + 12 * static_cast<size_t>(e);
    if (at + 12 > b.size()) return {"TIFF", std::nullopt};
    const uint32_t tag = u16(at), type = u16(at + 2);
    if (tag != 256 && tag != 257) continue;
    int64_t value = -1;
    if (type == 3)
      value = u16(at + 8);  // SHORT
    else if (type == 4)
      value = u32(at + 8);  // LONG
    int64_t& side = tag == 256 ? width : height;
    // A second ImageWidth or ImageLength: libtiff decodes by the first while a size check by
    // the last passes (the fuzzer's 211-byte file: 13648 x 32 here, 13648 x 65283 decoded).
    if (side != -1) return {"TIFF", std::nullopt};
    side = value < 0 ? -2 : value;
  }
  if (width < 0 || height < 0) return {"TIFF", std::nullopt};
  return {"TIFF", std::pair<int64_t, int64_t>(width, height)};
}

RawSize PnmSize(const std::string& b) {
  // "P6 <ws/comments> width <ws> height ..."
  size_t i = 2;
  int64_t values[2];
  for (int64_t& v : values) {
    while (i < b.size()) {
      if (b[i] == '#') {
        while (i < b.size() && b[i] != '\n' && b[i] != '\r') ++i;
      } else if (std::isspace(static_cast<unsigned char>(b[i]))) {
        ++i;
      } else {
        break;
      }
    }
    if (i >= b.size() || !std::isdigit(static_cast<unsigned char>(b[i])))
      return {"PNM", std::nullopt};
    v = 0;
    while (i < b.size() && std::isdigit(static_cast<unsigned char>(b[i]))) {
      v = v * 10 + (b[i] - '0');
      if (v > (int64_t{1} << 40)) return {"PNM", std::nullopt};
      ++i;
    }
  }
  return {"PNM", std::pair<int64_t, int64_t>(values[0], values[1])};
}

// libpng, libjpeg and OpenCV itself print their complaints about damaged files on stderr. While
// an image is decoded, fd 2 points at a temporary file, so a good file's warnings do not reach
// the user and a bad file's complaint can be quoted in the error message. fd 2 is process-wide:
// decodes that only need it quiet (kShared: both images of a pair at once) share one
// redirection, counted; one whose complaint is wanted (kExclusive: a failed decode, again) has
// fd 2 alone, so the first line written is its own.
class StderrCapture {
 public:
  enum class Mode { kShared, kExclusive };
  explicit StderrCapture(Mode mode) : mode_(mode) {
    Shared& s = State();
    std::unique_lock<std::mutex> lock(s.mutex);
    if (mode_ == Mode::kExclusive) {
      s.idle.wait(lock, [&] { return s.users == 0; });
      s.exclusive = true;
    } else {
      s.idle.wait(lock, [&] { return !s.exclusive; });
    }
    if (s.users++ == 0) Redirect(s);
  }
  ~StderrCapture() {
    Shared& s = State();
    std::lock_guard<std::mutex> lock(s.mutex);
    if (--s.users == 0) Restore(s);
    if (mode_ == Mode::kExclusive) s.exclusive = false;
    s.idle.notify_all();
  }
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;

  // The first line written since construction (at most 200 characters), trimmed; kExclusive.
  std::string FirstLine() {
    Shared& s = State();
    std::lock_guard<std::mutex> lock(s.mutex);
    if (s.file == nullptr) return "";
    std::fflush(stderr);
    std::cerr.flush();
    std::string text(200, '\0');
    const ssize_t n = ::pread(::fileno(s.file), text.data(), text.size(), 0);
    text.resize(n > 0 ? static_cast<size_t>(n) : 0);
    text = text.substr(0, text.find_first_of("\r\n"));
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
    return text;
  }

 private:
  struct Shared {
    std::mutex mutex;
    std::condition_variable idle;
    int users = 0;  // captures alive; fd 2 is redirected while > 0
    bool exclusive = false;
    std::FILE* file = nullptr;
    int saved = -1;  // the real fd 2, while redirected
  };
  static Shared& State() {
    static Shared s;
    return s;
  }
  static void Redirect(Shared& s) {
    std::fflush(stderr);
    std::cerr.flush();
    s.file = std::tmpfile();
    if (s.file == nullptr) return;
    s.saved = ::dup(2);
    if (s.saved < 0 || ::dup2(::fileno(s.file), 2) < 0) Restore(s);
  }
  static void Restore(Shared& s) {
    if (s.saved >= 0) {
      std::fflush(stderr);
      std::cerr.flush();
      ::dup2(s.saved, 2);
      ::close(s.saved);
      s.saved = -1;
    }
    if (s.file != nullptr) std::fclose(s.file);
    s.file = nullptr;
  }
  Mode mode_;
};

}  // namespace

ImageHeader ReadImageHeader(const std::string& bytes, const std::string& where,
                            const std::string& field, const std::string& name) {
  const std::string quoted = name.empty() ? "image" : "image '" + name + "'";
  if (bytes.empty()) throw InputError(where, field, quoted + " is empty (0 bytes)");
  RawSize raw{nullptr, std::nullopt};
  if (StartsWith(bytes, "\x89PNG\r\n\x1a\n", 8)) {
    raw = PngSize(bytes);
  } else if (StartsWith(bytes, "\xff\xd8", 2)) {
    raw = JpegSize(bytes);
  } else if (StartsWith(bytes, "BM", 2)) {
    raw = BmpSize(bytes);
  } else if (StartsWith(bytes, "II*\0", 4) || StartsWith(bytes, "MM\0*", 4)) {
    raw = TiffSize(bytes);
  } else if (bytes.size() >= 3 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '6' &&
             std::isspace(static_cast<unsigned char>(bytes[2]))) {
    raw = PnmSize(bytes);
  } else {
    throw InputError(where, field,
                     quoted + " is not an image in a supported format (PNG, JPEG, BMP, TIFF, PNM)");
  }
  if (!raw.size) {
    throw InputError(where, field, fmt::format("{} has a damaged {} header", quoted, raw.format));
  }
  const auto [w, h] = *raw.size;
  if (w <= 0 || h <= 0) {
    throw InputError(where, field, fmt::format("{} has zero size ({} x {})", quoted, w, h));
  }
  if (w > kMaxImageSide || h > kMaxImageSide || w * h > kMaxImagePixels) {
    throw InputError(where, field,
                     fmt::format("{} is {} x {} px, more than {} pixels or {} px per side", quoted,
                                 w, h, kMaxImagePixels, kMaxImageSide));
  }
  return {raw.format, static_cast<int>(w), static_cast<int>(h)};
}

cv::Mat DecodeImage(const std::string& bytes, int imread_flags, const std::string& where,
                    const std::string& field, const std::string& name) {
  const ImageHeader header = ReadImageHeader(bytes, where, field, name);
  const std::string quoted = name.empty() ? "image" : "image '" + name + "'";
  cv::Mat image;
  std::string complaint;
  const auto decode = [&] {
    try {
      const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8U,
                           const_cast<char*>(bytes.data()));
      image = internal::OpenCvDecode(buffer, imread_flags);
    } catch (const cv::Exception& e) {
      complaint = e.what();
      image.release();
    }
  };
  // A plain PNG (a pair's usual format) without OpenCV's imgcodecs (image_codecs.h); libpng's
  // complaint, if any, comes back as text, nothing is printed.
  const bool direct = internal::DecodePngDirectly(bytes, imread_flags, image, complaint) !=
                      internal::DirectDecode::kNotHandled;
  if (!direct) {
    StderrCapture quiet(StderrCapture::Mode::kShared);
    decode();
  }
  if (!direct && image.empty() && complaint.empty()) {
    // Once more with stderr to itself, for the decoder's own words.
    StderrCapture capture(StderrCapture::Mode::kExclusive);
    decode();
    if (image.empty() && complaint.empty()) complaint = capture.FirstLine();
  }
  if (image.empty()) {
    throw InputError(where, field,
                     fmt::format("{} cannot be decoded as {}{}", quoted, header.format,
                                 complaint.empty() ? "" : " (" + complaint + ")"));
  }
  if (image.cols != header.width || image.rows != header.height) {
    throw InputError(where, field,
                     fmt::format("{} decodes to {} x {} px, its header says {} x {}", quoted,
                                 image.cols, image.rows, header.width, header.height));
  }
  return image;
}

cv::Mat ReadImageFile(const std::filesystem::path& file, int imread_flags, const std::string& where,
                      const std::string& field) {
  const std::string bytes = ReadFileBytes(file, kMaxImageFileBytes, where, field);
  return DecodeImage(bytes, imread_flags, where, field, file.string());
}

cv::Mat ReadColourImage(const std::filesystem::path& file, const std::string& field) {
  const std::string bytes = ReadFileBytes(file, kMaxImageFileBytes, field, file.string());
  cv::Mat image = DecodeImage(bytes, cv::IMREAD_COLOR, field, file.string(), "");
  if (image.cols < 16 || image.rows < 16) {
    throw InputError(field, file.string(),
                     fmt::format("image too small ({}x{})", image.cols, image.rows));
  }
  return image;
}

namespace {

// Encoded in memory and written here: libpng reports a failed write on stderr itself ("libpng
// error: ..."), a second line beside ours; in memory it cannot fail that way, and the write's
// own error (a full disk) gets our one line.
void WriteEncoded(const std::filesystem::path& file, const char* ext, const char* format,
                  const cv::Mat& image, const std::vector<int>& params) {
  std::vector<unsigned char> bytes;
  try {
    if (!internal::OpenCvEncode(ext, image, bytes, params)) {
      throw WorkError(fmt::format("{}: cannot encode {}", file.string(), format));
    }
  } catch (const cv::Exception& e) {
    throw WorkError(fmt::format("{}: cannot encode {}: {}", file.string(), format, e.what()));
  }
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    throw WorkError(
        fmt::format("{}: cannot write {} ({})", file.string(), format, std::strerror(errno)));
  }
}

}  // namespace

void WritePng(const std::filesystem::path& file, const cv::Mat& image) {
  // Level 3: 2.5x faster than zlib's default 6 on the report's pictures, 2-4% larger.
  WriteEncoded(file, ".png", "PNG", image, {cv::IMWRITE_PNG_COMPRESSION, 3});
}

void WriteJpeg(const std::filesystem::path& file, const cv::Mat& image, int quality) {
  WriteEncoded(
      file, ".jpg", "JPEG", image,
      {cv::IMWRITE_JPEG_QUALITY, std::clamp(quality, 1, 100), cv::IMWRITE_JPEG_OPTIMIZE, 1});
}

void WriteWebp(const std::filesystem::path& file, const cv::Mat& image, int quality) {
  WriteEncoded(file, ".webp", "WebP", image,
               {cv::IMWRITE_WEBP_QUALITY, std::clamp(quality, 1, 101)});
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
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(file.string(), "", "file not found or not a regular file");
  }
  if (std::filesystem::file_size(file, ec) > kMaxImageFileBytes) {
    throw InputError(file.string(), "",
                     fmt::format("file is larger than {}", ByteSize(kMaxImageFileBytes)));
  }
  TiffPtr tif(TIFFOpen(file.string().c_str(), "r"));
  if (!tif) throw InputError(file.string(), "", "cannot open TIFF");
  uint32_t w = 0, h = 0;
  uint16_t spp = 1, bps = 0, fmt_ = SAMPLEFORMAT_UINT;
  TIFFGetField(tif.get(), TIFFTAG_IMAGEWIDTH, &w);
  TIFFGetField(tif.get(), TIFFTAG_IMAGELENGTH, &h);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SAMPLESPERPIXEL, &spp);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_BITSPERSAMPLE, &bps);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SAMPLEFORMAT, &fmt_);
  uint16_t planar = PLANARCONFIG_CONTIG;
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_PLANARCONFIG, &planar);
  if (bps != 32 || fmt_ != SAMPLEFORMAT_IEEEFP || (spp != 1 && spp != 3) || w == 0 || h == 0 ||
      planar != PLANARCONFIG_CONTIG || TIFFIsTiled(tif.get())) {
    throw InputError(file.string(), "",
                     "expected a 32-bit float TIFF with 1 or 3 interleaved channels in strips");
  }
  if (w > static_cast<uint32_t>(kMaxImageSide) || h > static_cast<uint32_t>(kMaxImageSide) ||
      static_cast<long long>(w) * h > kMaxImagePixels) {
    throw InputError(file.string(), "",
                     fmt::format("{} x {} px is more than {} pixels or {} px per side", w, h,
                                 kMaxImagePixels, kMaxImageSide));
  }
  // TIFFReadScanline writes one scanline into each row: it must be exactly a row.
  if (TIFFScanlineSize64(tif.get()) != static_cast<uint64_t>(w) * spp * 4) {
    throw InputError(file.string(), "", "TIFF scanline size does not match its width");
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
