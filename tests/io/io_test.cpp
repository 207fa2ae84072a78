// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/core.hpp>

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
