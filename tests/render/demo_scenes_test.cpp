// SPDX-License-Identifier: MIT
// The renderer on the repository's real scenes and object models (loaded with LoadScene /
// LoadObjectModel), at reduced resolution: every object is in view, ground truth is
// self-consistent (table depth = the calibrated table plane, unit normals facing the camera)
// and the images are exposed like camera images.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "core/geometry/pose.h"
#include "core/io/stereo_frame.h"
#include "core/scene/scene_loader.h"
#include "render/embree/stereo_renderer.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

namespace fs = std::filesystem;

// Test names from file stems: GoogleTest allows only letters, digits and underscores.
std::string ParamName(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

std::vector<std::string> JsonStems(const fs::path& dir) {
  std::vector<std::string> stems;
  if (fs::is_directory(dir)) {
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.path().extension() == ".json") stems.push_back(entry.path().stem().string());
    }
  }
  std::sort(stems.begin(), stems.end());
  return stems;
}

// The same camera at 1/factor of the resolution: pixel (c, r) covers the same rays as the
// block of factor x factor full-resolution pixels it replaces.
void ShrinkCamera(PinholeCamera& camera, int factor) {
  camera.width /= factor;
  camera.height /= factor;
  camera.fx /= factor;
  camera.fy /= factor;
  camera.cx = (camera.cx + 0.5) / factor - 0.5;
  camera.cy = (camera.cy + 0.5) / factor - 0.5;
}

SceneLoadOptions CoarseTextures() {
  SceneLoadOptions options;
  options.texels_per_metre = 500;  // matches the quarter-resolution pixel footprint
  return options;
}

// Unit normals facing the camera exactly where something was hit, and positive depth there.
void ExpectGroundTruthConsistent(const StereoFrame& frame) {
  int bad = 0;
  for (int r = 0; r < frame.gt.ids.rows; ++r) {
    for (int c = 0; c < frame.gt.ids.cols; ++c) {
      const bool hit = frame.gt.ids.at<std::uint16_t>(r, c) != kGroundTruthNothing;
      const cv::Vec3f n = frame.gt.normals.at<cv::Vec3f>(r, c);
      const float depth = frame.gt.depth.at<float>(r, c);
      const Eigen::Vector3d ray = frame.rig.camera.RayZ1(c, r);
      const bool ok = hit ? (std::abs(cv::norm(n) - 1.0) < 1e-5 && depth > 0 &&
                             n[0] * ray.x() + n[1] * ray.y() + n[2] * ray.z() < 0)
                          : (depth == 0 && cv::norm(n) == 0);
      if (!ok) ++bad;
    }
  }
  EXPECT_EQ(bad, 0);
}

class DemoScene : public ::testing::TestWithParam<std::string> {};

TEST_P(DemoScene, ObjectsInViewTableOnItsPlaneAndCameraLikeExposure) {
  Scene scene = LoadScene(testing::ScenesDir() / "demo" / (GetParam() + ".json"), CoarseTextures());
  ShrinkCamera(scene.rig.camera, 4);
  const StereoFrame frame = RenderStereo(scene, RenderOptions{});
  WriteStereoFrame(testing::ScratchDir(), frame);

  ASSERT_FALSE(scene.objects.empty());
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    EXPECT_GT(cv::countNonZero(frame.gt.ids == GroundTruthObjectId(static_cast<int>(i))), 50)
        << scene.objects[i].name;
  }
  ExpectGroundTruthConsistent(frame);

  // Table pixels lie on the calibrated table plane n.x + d = 0.
  ASSERT_TRUE(frame.rig.table_plane_in_cam.has_value());
  const Eigen::Vector4d plane = *frame.rig.table_plane_in_cam;
  int table_pixels = 0;
  double worst = 0;
  for (int r = 0; r < frame.gt.ids.rows; r += 3) {
    for (int c = 0; c < frame.gt.ids.cols; c += 3) {
      if (frame.gt.ids.at<std::uint16_t>(r, c) != kGroundTruthTable) continue;
      const Eigen::Vector3d ray = frame.rig.camera.RayZ1(c, r);
      const double z = -plane.w() / plane.head<3>().dot(ray);
      worst = std::max(worst, std::abs(frame.gt.depth.at<float>(r, c) - z));
      ++table_pixels;
    }
  }
  EXPECT_GT(table_pixels, 1000);
  EXPECT_LT(worst, 1e-4);

  for (const cv::Mat* image : {&frame.left, &frame.right}) {
    cv::Mat grey;
    cv::cvtColor(*image, grey, cv::COLOR_BGR2GRAY);
    std::vector<unsigned char> levels(grey.begin<unsigned char>(), grey.end<unsigned char>());
    std::nth_element(levels.begin(), levels.begin() + levels.size() / 2, levels.end());
    const int median = levels[levels.size() / 2];
    EXPECT_GT(median, 60);
    EXPECT_LT(median, 200);
    EXPECT_LT(cv::countNonZero(grey >= 254) / static_cast<double>(grey.total()), 0.01);
  }
}

INSTANTIATE_TEST_SUITE_P(Demo, DemoScene,
                         ::testing::ValuesIn(JsonStems(testing::ScenesDir() / "demo")), ParamName);

class ObjectModel : public ::testing::TestWithParam<std::string> {};

// Each library object alone on a table, seen from 0.45 m: it covers a good part of the image
// and its ground truth is consistent (closed or open shapes, flat or smooth normals).
TEST_P(ObjectModel, RendersWithConsistentGroundTruth) {
  Scene scene;
  scene.name = GetParam();
  scene.rig.camera = PinholeCamera{160, 120, 137.5, 137.5, 79.5, 59.5};
  const SceneObject model =
      LoadObjectModel(testing::ScenesDir() / "objects" / (GetParam() + ".json"), CoarseTextures());
  scene.objects.push_back(model);
  double z_min = 1e9, z_max = -1e9;
  for (const MeshPart& part : model.parts) {
    for (const Eigen::Vector3f& v : part.mesh.vertices) {
      z_min = std::min(z_min, static_cast<double>(v.z()));
      z_max = std::max(z_max, static_cast<double>(v.z()));
    }
  }
  ASSERT_LT(z_min, z_max);
  scene.objects.back().world_from_object = Eigen::Translation3d(0, 0, -z_min);
  scene.rig.world_from_cam = LookAt({0.0, -0.35, 0.3}, {0, 0, 0.4 * (z_max - z_min)});
  scene.table.part.mesh.vertices = {
      {-0.4f, -0.4f, 0}, {0.4f, -0.4f, 0}, {0.4f, 0.4f, 0}, {-0.4f, 0.4f, 0}};
  scene.table.part.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  scene.lights.push_back(Light{});
  const StereoFrame frame = RenderStereo(scene, RenderOptions{});

  EXPECT_GT(cv::countNonZero(frame.gt.ids == GroundTruthObjectId(0)), 300);
  ExpectGroundTruthConsistent(frame);
  WriteStereoFrame(testing::ScratchDir(), frame);
}

INSTANTIATE_TEST_SUITE_P(Library, ObjectModel,
                         ::testing::ValuesIn(JsonStems(testing::ScenesDir() / "objects")),
                         ParamName);

}  // namespace
}  // namespace ecvgrasp
