// SPDX-License-Identifier: MIT
// The direct PNG decoder (core/io/image_codecs.h) against OpenCV's: the same pixels, type and
// size for every PNG it takes, and the others left to OpenCV.
#include "core/io/image_codecs.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>
#include <vector>

#include "core/io/image_io.h"

namespace ecvgrasp {
namespace {

std::string Png(const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  EXPECT_TRUE(cv::imencode(".png", image, bytes, {cv::IMWRITE_PNG_COMPRESSION, 3}));
  return std::string(bytes.begin(), bytes.end());
}

cv::Mat Noise(int rows, int cols, int type, std::mt19937& rng) {
  cv::Mat m(rows, cols, type);
  const bool wide = CV_MAT_DEPTH(type) == CV_16U;
  std::uniform_int_distribution<int> value(0, wide ? 65535 : 255);
  for (int r = 0; r < rows; ++r) {
    for (size_t i = 0; i < static_cast<size_t>(cols) * m.channels(); ++i) {
      if (wide) {
        m.ptr<uint16_t>(r)[i] = static_cast<uint16_t>(value(rng));
      } else {
        m.ptr<uint8_t>(r)[i] = static_cast<uint8_t>(value(rng));
      }
    }
  }
  return m;
}

bool SameMat(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int r = 0; r < a.rows; ++r) {
    if (std::memcmp(a.ptr(r), b.ptr(r), a.cols * a.elemSize()) != 0) return false;
  }
  return true;
}

TEST(ImageCodecs, DirectPngDecodeEqualsOpenCvForEveryDepthChannelCountAndFlag) {
  std::mt19937 rng(11);
  int decoded = 0;
  for (const int depth : {CV_8U, CV_16U}) {
    for (const int channels : {1, 3, 4}) {
      for (const cv::Size size : {cv::Size(1, 1), cv::Size(37, 23), cv::Size(640, 200)}) {
        const cv::Mat source = Noise(size.height, size.width, CV_MAKETYPE(depth, channels), rng);
        const std::string bytes = Png(source);
        for (const int flags : {cv::IMREAD_COLOR, cv::IMREAD_UNCHANGED}) {
          cv::Mat direct;
          std::string complaint;
          ASSERT_EQ(internal::DecodePngDirectly(bytes, flags, direct, complaint),
                    internal::DirectDecode::kDecoded)
              << "depth " << depth << " channels " << channels << " flags " << flags;
          const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8U,
                               const_cast<char*>(bytes.data()));
          const cv::Mat reference = cv::imdecode(buffer, flags);
          EXPECT_TRUE(SameMat(direct, reference))
              << "depth " << depth << " channels " << channels << " flags " << flags << " " << size
              << ": type " << direct.type() << " vs " << reference.type();
          ++decoded;
        }
      }
    }
  }
  EXPECT_EQ(decoded, 36);
}

TEST(ImageCodecs, OtherFlagsInterlacedAndPalettePngsAreLeftToOpenCv) {
  std::mt19937 rng(12);
  const std::string bytes = Png(Noise(20, 30, CV_8UC3, rng));
  cv::Mat image;
  std::string complaint;
  EXPECT_EQ(internal::DecodePngDirectly(bytes, cv::IMREAD_GRAYSCALE, image, complaint),
            internal::DirectDecode::kNotHandled);
  // IHDR's bytes (after the signature, length and type): colour type at 25, interlace at 28.
  std::string interlaced = bytes;
  interlaced[28] = 1;
  EXPECT_EQ(internal::DecodePngDirectly(interlaced, cv::IMREAD_COLOR, image, complaint),
            internal::DirectDecode::kNotHandled);
  std::string palette = bytes;
  palette[25] = 3;
  EXPECT_EQ(internal::DecodePngDirectly(palette, cv::IMREAD_COLOR, image, complaint),
            internal::DirectDecode::kNotHandled);
  EXPECT_EQ(internal::DecodePngDirectly("BM not a png", cv::IMREAD_COLOR, image, complaint),
            internal::DirectDecode::kNotHandled);
  EXPECT_TRUE(image.empty());
}

TEST(ImageCodecs, PngCutInALaterDataChunkFailsWithLibpngsWordsAsOpenCvFails) {
  std::mt19937 rng(13);
  // Noise does not compress: many IDAT chunks, so a cut at 90% is past the first one.
  const std::string bytes = Png(Noise(300, 300, CV_8UC3, rng));
  const std::string cut = bytes.substr(0, bytes.size() * 9 / 10);
  cv::Mat image;
  std::string complaint;
  ASSERT_EQ(internal::DecodePngDirectly(cut, cv::IMREAD_COLOR, image, complaint),
            internal::DirectDecode::kFailed);
  EXPECT_TRUE(image.empty());
  EXPECT_NE(complaint.find("libpng error"), std::string::npos) << complaint;
  const cv::Mat buffer(1, static_cast<int>(cut.size()), CV_8U, const_cast<char*>(cut.data()));
  EXPECT_TRUE(cv::imdecode(buffer, cv::IMREAD_COLOR).empty());
  ::testing::internal::CaptureStderr();
  try {
    DecodeImage(cut, cv::IMREAD_COLOR, "w", "f", "cut.png");
    ADD_FAILURE() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("cannot be decoded as PNG (libpng error"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(ImageCodecs, OpenCvsCodecsOpenedAtRunTimeRoundTripAJpeg) {
  std::mt19937 rng(14);
  const cv::Mat source = Noise(16, 24, CV_8UC3, rng);
  std::vector<unsigned char> ours, theirs;
  ASSERT_TRUE(internal::OpenCvEncode(".jpg", source, ours, {cv::IMWRITE_JPEG_QUALITY, 90}));
  ASSERT_TRUE(cv::imencode(".jpg", source, theirs, {cv::IMWRITE_JPEG_QUALITY, 90}));
  EXPECT_EQ(ours, theirs);
  const cv::Mat buffer(1, static_cast<int>(ours.size()), CV_8U, ours.data());
  EXPECT_TRUE(SameMat(internal::OpenCvDecode(buffer, cv::IMREAD_COLOR),
                      cv::imdecode(buffer, cv::IMREAD_COLOR)));
}

}  // namespace
}  // namespace ecvgrasp
