// SPDX-License-Identifier: MIT
// Readers refuse what they cannot hold before allocating for it: image headers are read before
// decoding, files above a reader's size are refused, decoder complaints end up in the one-line
// InputError instead of on stderr, and error messages stay on one line whatever they quote.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "core/common/errors.h"
#include "core/io/image_io.h"
#include "core/io/json_file.h"
#include "core/io/read_file.h"
#include "tests/testing/peak_memory.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {
namespace fs = std::filesystem;

void Write(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string Be32(uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
          static_cast<char>(v)};
}

std::string PngChunk(const std::string& type, const std::string& data) {
  const std::string body = type + data;
  const uLong crc = crc32(0, reinterpret_cast<const Bytef*>(body.data()), body.size());
  return Be32(static_cast<uint32_t>(data.size())) + body + Be32(static_cast<uint32_t>(crc));
}

// A PNG whose header claims `w` x `h` RGB pixels, with a tiny (wrong) image data stream.
std::string PngClaiming(uint32_t w, uint32_t h) {
  std::string ihdr = Be32(w) + Be32(h) + std::string("\x08\x02\x00\x00\x00", 5);
  return std::string("\x89PNG\r\n\x1a\n", 8) + PngChunk("IHDR", ihdr) +
         PngChunk("IDAT", std::string("\x78\x9c\x63\x00\x00\x00\x01\x00\x01", 9)) +
         PngChunk("IEND", "");
}

std::string Encoded(const char* ext, const cv::Mat& image) {
  std::vector<uchar> bytes;
  EXPECT_TRUE(cv::imencode(ext, image, bytes));
  return std::string(bytes.begin(), bytes.end());
}

TEST(ImageHeader, ReadsTheSizeOfEverySupportedFormat) {
  const cv::Mat image(37, 53, CV_8UC3, cv::Scalar(10, 200, 30));
  for (const char* ext : {".png", ".jpg", ".bmp", ".tiff", ".ppm"}) {
    SCOPED_TRACE(ext);
    const ImageHeader h = ReadImageHeader(Encoded(ext, image), "w", "f", "x");
    EXPECT_EQ(h.width, 53);
    EXPECT_EQ(h.height, 37);
    const cv::Mat decoded = DecodeImage(Encoded(ext, image), cv::IMREAD_COLOR, "w", "f", "x");
    EXPECT_EQ(decoded.size(), image.size());
  }
}

TEST(ImageHeader, HugeClaimedSizeIsRefusedBeforeDecoding) {
  const std::string e =
      ErrorOf([] { ReadImageHeader(PngClaiming(100000, 100000), "scene.json", "file", "t.png"); });
  EXPECT_NE(e.find("scene.json: file: image 't.png' is 100000 x 100000 px"), std::string::npos)
      << e;
  // Below the per-side limit but above the pixel count.
  EXPECT_NE(ErrorOf([] {
              ReadImageHeader(PngClaiming(16000, 16000), "", "", "");
            }).find("more than 16777216 pixels"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ReadImageHeader(PngClaiming(0, 10), "", "", ""); }).find("zero size"),
            std::string::npos);
}

TEST(ImageFiles, HugeHeaderAndNonImageCostNothingToRefuse) {
  // Bound (issue 12 item 4): a PNG claiming 100,000 x 100,000 RGB pixels (30 GB decoded) and
  // a text file named .png are refused by the whole file reader under 16 MB and 1 s of CPU.
  const fs::path dir = testing::ScratchDir();
  Write(dir / "huge.png", PngClaiming(100000, 100000));
  Write(dir / "text.png", "This is a text file, not an image.\n");
  for (const char* name : {"huge.png", "text.png"}) {
    SCOPED_TRACE(name);
    std::string e;
    const testing::WorkCost cost = testing::MeasureWork([&] {
      e = ErrorOf([&] { ReadImageFile(dir / name, cv::IMREAD_COLOR, "scene.json", "file"); });
    });
    std::printf("%s: %.1f MB peak, %.3f s CPU\n", name, cost.peak_mb, cost.cpu_seconds);
    EXPECT_NE(e.find(std::string(name) == "huge.png" ? "is 100000 x 100000 px"
                                                     : "not an image in a supported format"),
              std::string::npos)
        << e;
    EXPECT_LT(cost.peak_mb, 16);
    EXPECT_LT(cost.cpu_seconds, 1);
  }
}

TEST(ImageHeader, TextAndUnsupportedFormatsAreRefused) {
  for (const std::string& bytes :
       {std::string("This is a text file, not an image.\n"), std::string("GIF89a\x10\x00", 8),
        std::string("\x89PNG\r\n\x1a\n", 8), std::string("")}) {
    const std::string e = ErrorOf([&] { ReadImageHeader(bytes, "w", "field", "n.png"); });
    EXPECT_NE(e.find("w: field: image 'n.png'"), std::string::npos) << e;
  }
}

TEST(ImageDecode, DecoderComplaintsBecomeTheErrorNotStderr) {
  const cv::Mat image(40, 40, CV_8UC3, cv::Scalar(1, 2, 3));
  std::string png = Encoded(".png", image);
  png.resize(png.size() / 2);  // truncated data
  ::testing::internal::CaptureStderr();
  const std::string e = ErrorOf([&] { DecodeImage(png, cv::IMREAD_COLOR, "w", "f", "half.png"); });
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(e.find("image 'half.png' cannot be decoded as PNG"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  EXPECT_EQ(err, "") << "decoder wrote to stderr";
}

TEST(ImageFiles, PairImagesAreBoundedToo) {
  const fs::path dir = testing::ScratchDir();
  Write(dir / "huge.png", PngClaiming(100000, 100000));
  Write(dir / "text.png", "hello\n");
  EXPECT_NE(ErrorOf([&] {
              ReadColourImage(dir / "huge.png", "--left");
            }).find("--left: " + (dir / "huge.png").string() + ": image is 100000 x 100000"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              ReadColourImage(dir / "text.png", "--right");
            }).find("not an image in a supported format"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ReadColourImage("/dev/zero", "--left"); }).find("not a regular file"),
            std::string::npos);
}

TEST(ImageFiles, FloatTiffWithHugeOrTiledLayoutIsRefused) {
  const fs::path dir = testing::ScratchDir();
  const cv::Mat small(4, 4, CV_32FC1, cv::Scalar(1.5f));
  WriteFloatTiff(dir / "ok.tiff", small);
  EXPECT_EQ(ReadFloatTiff(dir / "ok.tiff").at<float>(3, 3), 1.5f);
  // Patch the width tag (first IFD entry written by libtiff is ImageWidth, a LONG or SHORT).
  std::ifstream in(dir / "ok.tiff", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const uint32_t ifd = static_cast<unsigned char>(bytes[4]) |
                       static_cast<unsigned char>(bytes[5]) << 8 |
                       static_cast<unsigned char>(bytes[6]) << 16 |
                       static_cast<uint32_t>(static_cast<unsigned char>(bytes[7])) << 24;
  ASSERT_EQ(static_cast<unsigned char>(bytes[ifd + 2]), 0x00);  // tag 256, little endian
  ASSERT_EQ(static_cast<unsigned char>(bytes[ifd + 3]), 0x01);
  bytes[ifd + 4] = 4;  // type LONG
  bytes[ifd + 5] = 0;
  const uint32_t huge = 100000;
  for (int k = 0; k < 4; ++k) bytes[ifd + 10 + k] = static_cast<char>(huge >> (8 * k));
  Write(dir / "wide.tiff", bytes);
  EXPECT_NE(ErrorOf([&] { ReadFloatTiff(dir / "wide.tiff"); }).find("100000 x 4 px is more"),
            std::string::npos);
}

// Regression (libFuzzer, image target): a 211-byte TIFF with two ImageLength tags. The size
// check read the last (13648 x 32 px) while the decoder took the first (13648 x 65283), asking
// for over 2 GB (20 s and 436 MB in the sanitizer build's fuzz_image). Now a damaged header,
// refused before decoding, by every reader of an image file.
TEST(ImageFiles, TiffWithTwoSizeTagsIsADamagedHeaderRefusedCheaply) {
  const fs::path file =
      testing::SourceDir() / "tests/data/malformed/images/tiff_duplicate_size_tags.tif";
  ASSERT_TRUE(fs::exists(file));
  std::string e;
  for (const int flags : {cv::IMREAD_UNCHANGED, cv::IMREAD_COLOR, cv::IMREAD_GRAYSCALE}) {
    const testing::WorkCost cost = testing::MeasureWork(
        [&] { e = ErrorOf([&] { ReadImageFile(file, flags, "scene.json", "file"); }); });
    std::printf("two size tags, imread flags %d: %.1f MB peak, %.3f s CPU\n", flags, cost.peak_mb,
                cost.cpu_seconds);
    EXPECT_NE(e.find("scene.json: file: image '" + file.string() + "' has a damaged TIFF header"),
              std::string::npos)
        << e;
    EXPECT_LT(cost.peak_mb, 16);
    EXPECT_LT(cost.cpu_seconds, 1);
  }
  const testing::WorkCost float_cost =
      testing::MeasureWork([&] { e = ErrorOf([&] { ReadFloatTiff(file); }); });
  std::printf("as float TIFF: %.1f MB peak, %.3f s CPU: %s\n", float_cost.peak_mb,
              float_cost.cpu_seconds, e.c_str());
  EXPECT_FALSE(e.empty());
  EXPECT_LT(float_cost.peak_mb, 16);
  EXPECT_LT(float_cost.cpu_seconds, 1);
}

TEST(ReadFile, SizeLimitAndSpecialFiles) {
  const fs::path dir = testing::ScratchDir();
  Write(dir / "a.txt", std::string(1000, 'x'));
  EXPECT_EQ(ReadFileBytes(dir / "a.txt", 1000).size(), 1000u);
  EXPECT_NE(ErrorOf([&] { ReadFileBytes(dir / "a.txt", 999); }).find("more than the 999 bytes"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ReadFileBytes("/dev/zero", 10); }).find("not a regular file"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ReadFileBytes(dir, 10); }).find("not a regular file"), std::string::npos);
}

TEST(ReadFile, JsonAboveItsLimitIsRefusedBeforeParsing) {
  const fs::path dir = testing::ScratchDir();
  std::string big = "[";
  for (int i = 0; i < 200000; ++i) big += "0.5,";
  big += "1]";
  Write(dir / "big.json", big);
  EXPECT_NE(ErrorOf([&] { ReadJsonFile(dir / "big.json", 100000); }).find("big.json: file is"),
            std::string::npos);
  EXPECT_EQ(ReadJsonFile(dir / "big.json").size(), 200001u);
}

TEST(Errors, MessagesStayOnOneLine) {
  const InputError e("a\nb.json", "key\twith\x01", "value 'x\ry'");
  EXPECT_EQ(std::string(e.what()), "a\\nb.json: key\\twith\\x01: value 'x\\ry'");
  EXPECT_EQ(OneLine("plain text"), "plain text");
}

}  // namespace
}  // namespace ecvgrasp
