// SPDX-License-Identifier: MIT
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <opencv2/core.hpp>
#include <random>

#include "core/common/errors.h"
#include "core/geometry/pose.h"
#include "core/io/calib_io.h"
#include "core/io/image_io.h"
#include "core/io/json_file.h"
#include "core/io/output_dir.h"
#include "core/io/stereo_frame.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {
namespace fs = std::filesystem;

void Write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Calibration, RoundTripKeepsEveryField) {
  const fs::path dir = testing::ScratchDir();
  StereoRig rig;
  rig.camera.width = 640;
  rig.camera.height = 480;
  rig.camera.fx = rig.camera.fy = 550;
  rig.camera.cx = 320;
  rig.camera.cy = 240;
  rig.baseline = 0.1;
  rig.world_from_cam = LookAt({0, -0.6, 0.5}, {0, 0, 0});
  rig.table_plane_in_cam = Eigen::Vector4d(0, -0.6, -0.8, 0.7);
  WriteCalibration(dir / "calib.yml", rig);
  const CalibrationFile c = ReadCalibration(dir / "calib.yml");
  ASSERT_TRUE(c.rectified);
  EXPECT_EQ(c.rig.camera, rig.camera);
  EXPECT_DOUBLE_EQ(c.rig.baseline, 0.1);
  ASSERT_TRUE(c.rig.world_from_cam);
  EXPECT_TRUE(c.rig.world_from_cam->matrix().isApprox(rig.world_from_cam->matrix(), 1e-12));
  ASSERT_TRUE(c.rig.table_plane_in_cam);
  EXPECT_TRUE(c.rig.table_plane_in_cam->isApprox(*rig.table_plane_in_cam, 1e-12));
}

// calib.yml carries the rectified projection matrices P1 = K [I | 0] and P2 = K [I | -B e_x]
// (OpenCV's stereoRectify convention, P2(0,3) = -fx B), and a file with only P1 and P2 (no K,
// no baseline) reads back as the same rig.
// Damaged calibration files the fuzz targets found (tests/data/malformed/calib/cases.json):
// OpenCV's FileStorage threw cv::Exception and std::length_error out of the reader, and
// allocated for a matrix size it could not read ("cols: +", 2 GB), and an image width of 4.8e17
// was cast to int (undefined behaviour); each is an InputError naming the file. A file above 1 MB
// is refused before OpenCV reads it.
TEST(Calibration, DamagedFilesAreInputErrors) {
  const fs::path dir = testing::SourceDir() / "tests" / "data" / "malformed" / "calib";
  const nlohmann::json cases = ReadJsonFile(dir / "cases.json");
  ASSERT_GE(cases.size(), 2u);
  for (const auto& c : cases) {
    const std::string file = c.at("file").get<std::string>();
    SCOPED_TRACE(file);
    try {
      ReadCalibration(dir / file);
      ADD_FAILURE() << "read without error";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(file + ": "), std::string::npos) << what;
      EXPECT_NE(what.find(c.at("what_substring").get<std::string>()), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
  const fs::path big = testing::ScratchDir() / "calib.yml";
  std::ofstream(big) << "%YAML:1.0\n---\n" << std::string(2 << 20, '#') << "\n";
  try {
    ReadCalibration(big);
    ADD_FAILURE() << "read without error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("calibration file is 2.0 MB, more than the 1.0 MB"),
              std::string::npos)
        << e.what();
  }
}

TEST(Calibration, P1AndP2AreWrittenAndReadBack) {
  const fs::path dir = testing::ScratchDir();
  StereoRig rig;
  rig.camera = PinholeCamera{640, 480, 550, 551, 321.5, 239.25};
  rig.baseline = 0.1;
  WriteCalibration(dir / "calib.yml", rig);
  cv::FileStorage in((dir / "calib.yml").string(), cv::FileStorage::READ);
  ASSERT_TRUE(in.isOpened());
  cv::Mat p1, p2;
  in["P1"] >> p1;
  in["P2"] >> p2;
  ASSERT_EQ(p1.size(), cv::Size(4, 3));
  ASSERT_EQ(p2.size(), cv::Size(4, 3));
  const double want1[3][4] = {{550, 0, 321.5, 0}, {0, 551, 239.25, 0}, {0, 0, 1, 0}};
  const double want2[3][4] = {{550, 0, 321.5, -55}, {0, 551, 239.25, 0}, {0, 0, 1, 0}};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_DOUBLE_EQ(p1.at<double>(r, c), want1[r][c]) << "P1(" << r << "," << c << ")";
      EXPECT_DOUBLE_EQ(p2.at<double>(r, c), want2[r][c]) << "P2(" << r << "," << c << ")";
    }
  }
  // Only P1 and P2 (as stereoRectify writes them): the same camera and baseline.
  cv::FileStorage out((dir / "p_only.yml").string(), cv::FileStorage::WRITE);
  out << "image_width" << 640 << "image_height" << 480 << "P1" << p1 << "P2" << p2;
  out.release();
  const CalibrationFile c = ReadCalibration(dir / "p_only.yml");
  ASSERT_TRUE(c.rectified);
  EXPECT_EQ(c.rig.camera, rig.camera);
  EXPECT_DOUBLE_EQ(c.rig.baseline, 0.1);
  EXPECT_TRUE(c.rig.P2().isApprox(rig.P2(), 1e-12));
}

TEST(Calibration, ReadsOpenCvStereoYamlAndNamesMissingFields) {
  const fs::path dir = testing::ScratchDir();
  const std::string head =
      "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
      "M1: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 500., 0., 320., 0., 500., "
      "240., 0., 0., 1. ]\n"
      "M2: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 500., 0., 320., 0., 500., "
      "240., 0., 0., 1. ]\n"
      "R: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 1., 0., 0., 0., 1., 0., "
      "0., 0., 1. ]\n"
      "T: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ -0.12, 0., 0. ]\n";
  const std::string dist = "   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0.01, 0., 0., 0., 0. ]\n";
  Write(dir / "full.yml", head + "D1: !!opencv-matrix\n" + dist + "D2: !!opencv-matrix\n" + dist);
  const CalibrationFile c = ReadCalibration(dir / "full.yml");
  EXPECT_FALSE(c.rectified);
  EXPECT_EQ(c.image_size, cv::Size(640, 480));
  EXPECT_DOUBLE_EQ(c.T.at<double>(0), -0.12);

  // Hand-written files often use plain YAML lists instead of !!opencv-matrix.
  Write(dir / "plain.yml",
        "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
        "M1: [[500, 0, 320], [0, 500, 240], [0, 0, 1]]\nM2: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n"
        "D1: [0.01, 0, 0, 0, 0]\nD2: [0, 0, 0, 0, 0]\nR: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"
        "T: [-0.12, 0, 0]\n");
  const CalibrationFile p = ReadCalibration(dir / "plain.yml");
  EXPECT_DOUBLE_EQ(p.M1.at<double>(1, 2), 240.0);
  EXPECT_DOUBLE_EQ(p.M2.at<double>(0, 2), 320.0);
  EXPECT_EQ(p.D1.total(), 5u);
  EXPECT_DOUBLE_EQ(p.T.at<double>(0), -0.12);
  Write(dir / "badlist.yml",
        "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
        "K: [1, 2, 3, 4]\nbaseline: 0.1\n");
  EXPECT_NE(ErrorOf([&] { ReadCalibration(dir / "badlist.yml"); }).find("K"), std::string::npos);

  Write(dir / "nodist.yml", head);
  const std::string e = ErrorOf([&] { ReadCalibration(dir / "nodist.yml"); });
  EXPECT_NE(e.find("nodist.yml"), std::string::npos) << e;
  EXPECT_NE(e.find("D1"), std::string::npos) << e;

  Write(dir / "nok.yml", "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\nbaseline: 0.1\n");
  EXPECT_NE(ErrorOf([&] { ReadCalibration(dir / "nok.yml"); }).find("K"), std::string::npos);
  Write(dir / "nosize.yml", "%YAML:1.0\n---\nbaseline: 0.1\n");
  EXPECT_NE(ErrorOf([&] { ReadCalibration(dir / "nosize.yml"); }).find("image_width"),
            std::string::npos);
  Write(dir / "garbage.yml", "{{{ not yaml");
  EXPECT_NE(ErrorOf([&] { ReadCalibration(dir / "garbage.yml"); }).find("garbage.yml"),
            std::string::npos);
}

// calib.yml keeps a right principal point that differs from the left one: P2's cx, read
// back as doffs; K with a P2 that disagrees with it is rejected.
TEST(Calibration, RightPrincipalPointSurvivesTheRoundTripAsDoffs) {
  const fs::path dir = testing::ScratchDir();
  StereoRig rig;
  rig.camera = PinholeCamera{640, 480, 550, 551, 321.5, 239.25};
  rig.baseline = 0.1;
  rig.doffs = 17.75;
  WriteCalibration(dir / "calib.yml", rig);
  const CalibrationFile c = ReadCalibration(dir / "calib.yml");
  EXPECT_EQ(c.rig.camera, rig.camera);
  EXPECT_DOUBLE_EQ(c.rig.baseline, 0.1);
  EXPECT_DOUBLE_EQ(c.rig.doffs, 17.75);
  EXPECT_TRUE(c.rig.P2().isApprox(rig.P2(), 1e-12));
}

// stereoRectify's P1 and P2: P2's cx may differ from P1's (doffs); focal lengths and rows may
// not (P2(0,0), P2(1,1), P2(1,2) against P1's), nor a vertical baseline.
TEST(Calibration, P1AndP2WithTheirOwnPrincipalPointsAndDisagreeingOnesRejected) {
  const fs::path dir = testing::ScratchDir();
  auto write = [&](const char* name, const double(&p2)[12]) {
    cv::FileStorage out((dir / name).string(), cv::FileStorage::WRITE);
    const double p1[12] = {550, 0, 320, 0, 0, 550, 240, 0, 0, 0, 1, 0};
    out << "image_width" << 640 << "image_height" << 480 << "P1" << cv::Mat(3, 4, CV_64F, (void*)p1)
        << "P2" << cv::Mat(3, 4, CV_64F, (void*)p2);
  };
  write("doffs.yml", {550, 0, 334.5, -66, 0, 550, 240, 0, 0, 0, 1, 0});
  const CalibrationFile c = ReadCalibration(dir / "doffs.yml");
  EXPECT_DOUBLE_EQ(c.rig.camera.cx, 320);
  EXPECT_DOUBLE_EQ(c.rig.doffs, 14.5);
  EXPECT_DOUBLE_EQ(c.rig.baseline, 0.12);
  const struct {
    const char* file;
    double p2[12];
    const char* expected;
  } bad[] = {
      {"fx.yml", {560, 0, 320, -66, 0, 550, 240, 0, 0, 0, 1, 0}, ""},
      {"fy.yml", {550, 0, 320, -66, 0, 549, 240, 0, 0, 0, 1, 0}, ""},
      {"cy.yml", {550, 0, 320, -66, 0, 550, 243, 0, 0, 0, 1, 0}, ""},
  };
  for (const auto& b : bad) {
    write(b.file, b.p2);
    const std::string e = ErrorOf([&] { ReadCalibration(dir / b.file); });
    EXPECT_NE(e.find(b.file + std::string(": P2")), std::string::npos) << b.file << ": " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  EXPECT_NE(ErrorOf([&] { ReadCalibration(dir / "fx.yml"); }).find("focal length"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ReadCalibration(dir / "cy.yml"); }).find("rows"), std::string::npos);
  // K and baseline with a P2 whose focal length is not K's.
  Write(dir / "k_p2.yml",
        "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
        "K: [[550, 0, 320], [0, 550, 240], [0, 0, 1]]\nbaseline: 0.12\n"
        "P2: [[555, 0, 320, -66], [0, 550, 240, 0], [0, 0, 1, 0]]\n");
  EXPECT_NE(ErrorOf([&] { ReadCalibration(dir / "k_p2.yml"); }).find("k_p2.yml: P2"),
            std::string::npos);
}

// Middlebury's calib.txt (2014 and later stereo datasets), read directly: cam0, cam1 as
// [f 0 cx; 0 f cy; 0 0 1], doffs = cx1 - cx0 (px), baseline in mm, width, height, and the
// dataset's ndisp, isint, vmin, vmax, dyavg, dymax (accepted, not used).
TEST(Calibration, MiddleburyCalibTxtLoadsAndBadOnesNameTheirField) {
  const fs::path dir = testing::ScratchDir();
  const std::string cam0 = "cam0=[3997.684 0 1176.728; 0 3997.684 1011.728; 0 0 1]\n";
  const std::string cam1 = "cam1=[3997.684 0 1307.839; 0 3997.684 1011.728; 0 0 1]\n";
  const std::string rest =
      "doffs=131.111\nbaseline=193.001\nwidth=2964\nheight=1988\nndisp=280\nisint=0\n"
      "vmin=31\nvmax=257\ndyavg=0.918\ndymax=1.516\n";
  Write(dir / "calib.txt", cam0 + cam1 + rest);
  const CalibrationFile c = ReadCalibration(dir / "calib.txt");
  ASSERT_TRUE(c.rectified);
  EXPECT_EQ(c.rig.camera.width, 2964);
  EXPECT_EQ(c.rig.camera.height, 1988);
  EXPECT_DOUBLE_EQ(c.rig.camera.fx, 3997.684);
  EXPECT_DOUBLE_EQ(c.rig.camera.fy, 3997.684);
  EXPECT_DOUBLE_EQ(c.rig.camera.cx, 1176.728);
  EXPECT_DOUBLE_EQ(c.rig.camera.cy, 1011.728);
  EXPECT_NEAR(c.rig.doffs, 131.111, 1e-9);
  EXPECT_NEAR(c.rig.baseline, 0.193001, 1e-12);
  // Middlebury's depth formula: Z = baseline * f / (d + doffs), d the disparity of its maps.
  EXPECT_NEAR(c.rig.DepthFromDisparity(200), 193.001 * 3997.684 / (200 + 131.111) / 1000, 1e-12);
  // Windows line ends and blank lines are fine.
  std::string crlf;
  for (char ch : cam0 + "\n" + cam1 + rest)
    crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
  Write(dir / "crlf.txt", crlf);
  EXPECT_NEAR(ReadCalibration(dir / "crlf.txt").rig.doffs, 131.111, 1e-9);

  const struct {
    const char* file;
    std::string text;
    const char* field;
  } bad[] = {
      {"f.txt", cam0 + "cam1=[3990 0 1307.839; 0 3990 1011.728; 0 0 1]\n" + rest, "cam1"},
      {"rows.txt", cam0 + "cam1=[3997.684 0 1307.839; 0 3997.684 1015; 0 0 1]\n" + rest, "cam1"},
      {"doffs.txt", cam0 + cam1 + "doffs=120\nbaseline=193.001\nwidth=2964\nheight=1988\n",
       "doffs"},
      {"nobase.txt", cam0 + cam1 + "doffs=131.111\nwidth=2964\nheight=1988\n", "baseline"},
      {"zerobase.txt", cam0 + cam1 + "doffs=131.111\nbaseline=0\nwidth=2964\nheight=1988\n",
       "baseline"},
      {"unknown.txt", cam0 + cam1 + rest + "focus=3\n", "focus"},
      {"matrix.txt", "cam0=[3997.684 0 1176.728; 0 3997.684]\n" + cam1 + rest, "cam0"},
      {"number.txt", cam0 + cam1 + "doffs=abc\nbaseline=193.001\nwidth=2964\nheight=1988\n",
       "doffs"},
      {"noequals.txt", cam0 + cam1 + rest + "just words\n", "line 13"},
      {"width.txt", cam0 + cam1 + "doffs=131.111\nbaseline=193.001\nwidth=29.5\nheight=1988\n",
       "width"},
      {"twice.txt", cam0 + cam0 + cam1 + rest, "cam0"},
  };
  for (const auto& b : bad) {
    Write(dir / b.file, b.text);
    const std::string e = ErrorOf([&] { ReadCalibration(dir / b.file); });
    EXPECT_NE(e.find(b.file + std::string(": ") + b.field), std::string::npos)
        << b.file << ": " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
}

TEST(Images, FloatTiffKeepsChannelOrderAndValues) {
  const fs::path dir = testing::ScratchDir();
  cv::Mat m(7, 5, CV_32FC3);
  for (int r = 0; r < m.rows; ++r) {
    for (int c = 0; c < m.cols; ++c) m.at<cv::Vec3f>(r, c) = cv::Vec3f(r, c, 0.125f * (r + c));
  }
  WriteFloatTiff(dir / "n.tiff", m);
  const cv::Mat back = ReadFloatTiff(dir / "n.tiff");
  ASSERT_EQ(back.type(), CV_32FC3);
  EXPECT_EQ(cv::norm(back, m, cv::NORM_INF), 0.0);
  EXPECT_EQ(back.at<cv::Vec3f>(3, 2)[0], 3.0f);  // channel 0 first in the file
}

TEST(Images, PairSizeMismatchAndEmptyImagesAreInputErrors) {
  StereoRig rig;
  rig.camera.width = 64;
  rig.camera.height = 48;
  const cv::Mat a(48, 64, CV_8UC3), b(48, 60, CV_8UC3);
  EXPECT_NE(
      ErrorOf([&] { CheckPairMatchesCalibration(a, b, rig, "l.png", "r.png"); }).find("r.png"),
      std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              CheckPairMatchesCalibration(cv::Mat(), a, rig, "l.png", "r.png");
            }).find("empty"),
            std::string::npos);
  const fs::path dir = testing::ScratchDir();
  Write(dir / "bad.png", "not a png");
  EXPECT_NE(ErrorOf([&] { ReadColourImage(dir / "bad.png", "--left"); }).find("bad.png"),
            std::string::npos);
}

TEST(Json, MalformedFileGivesItsLine) {
  const fs::path dir = testing::ScratchDir();
  Write(dir / "x.json", "{\n \"a\": 1,\n \"b\": ,\n}\n");
  const std::string e = ErrorOf([&] { ReadJsonFile(dir / "x.json"); });
  EXPECT_NE(e.find("x.json"), std::string::npos) << e;
  EXPECT_NE(e.find("line 3"), std::string::npos) << e;
  EXPECT_NE(ErrorOf([&] { ReadJsonFile(dir / "missing.json"); }).find("missing.json"),
            std::string::npos);
}

// A float is written as its shortest decimal and read back as the same float, for every float
// of a fixed-seed sample spanning the exponents; the compact layout has no whitespace.
TEST(Json, FloatsAreShortAndReadBackExactlyCompactHasNoWhitespace) {
  EXPECT_EQ(nlohmann::json(JsonFloat(0.1f)).dump(), "0.1");
  EXPECT_EQ(nlohmann::json(JsonFloat(0.5233926773071289f)).dump(), "0.5233927");
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::uint32_t> bits;
  int finite = 0;
  for (int i = 0; i < 200000; ++i) {
    const std::uint32_t b = bits(rng);
    float f;
    std::memcpy(&f, &b, sizeof f);
    if (!std::isfinite(f)) continue;
    ++finite;
    const double written = JsonFloat(f);
    const double read = nlohmann::json::parse(nlohmann::json(written).dump()).get<double>();
    ASSERT_EQ(static_cast<float>(read), f) << b;
  }
  EXPECT_GT(finite, 190000);
  const fs::path dir = testing::ScratchDir();
  const nlohmann::json j = {{"a", {1, 2.5, "x y"}}, {"b", {{"c", nullptr}}}};
  WriteJsonFile(dir / "c.json", j, JsonLayout::kCompact);
  EXPECT_EQ(testing::Slurp(dir / "c.json"), "{\"a\":[1,2.5,\"x y\"],\"b\":{\"c\":null}}\n");
  WriteJsonFile(dir / "i.json", j);
  EXPECT_EQ(ReadJsonFile(dir / "i.json"), j);
  EXPECT_NE(testing::Slurp(dir / "i.json").find("\n \"a\": [\n"), std::string::npos);
}

// HundredthsText writes exactly what fmt's "{:.2f}" of the value rounded to hundredths gives,
// trimmed of trailing zeros (the link records' former formatting), for a fixed-seed sample of
// magnitudes from 1e-4 to 1e17, both signs, and the edge cases.
TEST(Json, HundredthsTextIsTheTrimmedFixedFormOfTheRoundedValue) {
  auto reference = [](double v) {
    if (!std::isfinite(v)) return std::string("nan");
    std::string s = fmt::format("{:.2f}", std::round(v * 100) / 100);
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
    if (s == "-0") s = "0";
    return s;
  };
  EXPECT_EQ(HundredthsText(0.5), "0.5");
  EXPECT_EQ(HundredthsText(12.344), "12.34");
  EXPECT_EQ(HundredthsText(-0.001), "0");
  EXPECT_EQ(HundredthsText(-3.05), "-3.05");
  EXPECT_EQ(HundredthsText(7.0), "7");
  EXPECT_EQ(HundredthsText(std::nan("")), "nan");
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> exponent(-4, 17), unit(0, 1);
  for (int i = 0; i < 200000; ++i) {
    const double magnitude = std::pow(10.0, exponent(rng));
    // Values near a half-hundredth too, where the rounding decides.
    const double v = (i % 3 == 0 ? (std::floor(magnitude * 100) + 0.5) / 100 : magnitude) *
                     (unit(rng) < 0.5 ? -1 : 1);
    ASSERT_EQ(HundredthsText(v), reference(v)) << fmt::format("{:.17g}", v);
  }
  for (double v : {0.0, -0.0, 0.004999, 0.005, -0.005, 99.995, 1e13, 1e15, -1e15, 1e300}) {
    EXPECT_EQ(HundredthsText(v), reference(v)) << v;
  }
}

TEST(StagedOutput, NothingIsLeftWithoutCommitAndForeignFoldersAreKept) {
  const fs::path dir = testing::ScratchDir();
  {
    StagedOutputDir staged(dir / "out");
    Write(staged.path() / "half.txt", "x");
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 0);
  {
    StagedOutputDir staged(dir / "out");
    Write(staged.path() / "a.txt", "1");
    staged.Commit();
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "a.txt"));
  {
    StagedOutputDir staged(dir / "out");  // an earlier ecvgrasp output is replaced
    Write(staged.path() / "b.txt", "2");
    staged.Commit();
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "a.txt"));
  EXPECT_TRUE(fs::exists(dir / "out" / "b.txt"));
  fs::create_directories(dir / "mine");
  Write(dir / "mine" / "thesis.tex", "precious");
  EXPECT_THROW(StagedOutputDir(dir / "mine"), InputError);
  EXPECT_TRUE(fs::exists(dir / "mine" / "thesis.tex"));
}

}  // namespace
}  // namespace ecvgrasp
