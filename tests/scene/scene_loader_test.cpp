// SPDX-License-Identifier: MIT
// The scene library and demo suite load, objects rest on the table, cameras see them whole.
#include "core/scene/scene_loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "core/common/errors.h"
#include "core/geometry/colour.h"
#include "core/geometry/plane.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

std::vector<fs::path> JsonFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".json") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The demo suite, loaded once for all tests of this suite.
class DemoScenes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenes_ = new std::map<std::string, Scene>;
    for (const fs::path& f : JsonFiles(testing::ScenesDir() / "demo")) {
      (*scenes_)[f.stem().string()] = LoadScene(f);
    }
  }
  static void TearDownTestSuite() {
    delete scenes_;
    scenes_ = nullptr;
  }
  static std::map<std::string, Scene>* scenes_;
};
std::map<std::string, Scene>* DemoScenes::scenes_ = nullptr;

TEST_F(DemoScenes, FourScenesLikeThePapersFigure5) {
  std::multiset<std::string> categories;
  for (const auto& [name, scene] : *scenes_) categories.insert(scene.category);
  EXPECT_EQ(categories, (std::multiset<std::string>{"single/standing", "single/lying",
                                                    "double/apart", "double/touching"}));
  for (const auto& [name, scene] : *scenes_) {
    EXPECT_EQ(scene.objects.size(), scene.category.rfind("single", 0) == 0 ? 1u : 2u) << name;
    EXPECT_EQ(scene.rig.camera.width, 1280);
    EXPECT_EQ(scene.rig.camera.height, 960);
    EXPECT_EQ(scene.rig.camera.fx, 1100);
    EXPECT_EQ(scene.rig.baseline, 0.12);
    EXPECT_EQ(scene.lights.size(), 1u);
    EXPECT_GT(scene.ambient, 0);
    EXPECT_EQ(scene.root, fs::weakly_canonical(testing::ScenesDir()));
  }
}

TEST_F(DemoScenes, ObjectsRestOnTheTable) {
  for (const auto& [name, scene] : *scenes_) {
    for (const SceneObject& o : scene.objects) EXPECT_NEAR(LowestPointZ(o), 0.0, 1e-6) << name;
  }
}

TEST_F(DemoScenes, CameraSeesEveryObjectWholeInBothImagesFromAbove) {
  for (const auto& [name, scene] : *scenes_) {
    const Eigen::Isometry3d cam_from_world = scene.rig.world_from_cam->inverse();
    const PinholeCamera& cam = scene.rig.camera;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const SceneObject& o : scene.objects) {
      centroid += o.world_from_object.translation() / static_cast<double>(scene.objects.size());
      for (const MeshPart& part : o.parts) {
        for (const Eigen::Vector3f& v : part.mesh.vertices) {
          const Eigen::Vector3d p = cam_from_world * (o.world_from_object * v.cast<double>());
          ASSERT_GT(p.z(), 0.3) << name;
          const Eigen::Vector2d l = cam.Project(p), r = scene.rig.ProjectRight(p);
          const double margin = 20;  // px
          EXPECT_TRUE(l.x() > margin && l.x() < cam.width - margin && l.y() > margin &&
                      l.y() < cam.height - margin)
              << name << " left " << l.transpose();
          EXPECT_TRUE(r.x() > margin && r.x() < cam.width - margin)
              << name << " right " << r.transpose();
        }
      }
    }
    // ~0.6-0.7 m from the objects, looking down 40-50 degrees.
    const Eigen::Vector3d eye = scene.rig.world_from_cam->translation();
    EXPECT_GT((centroid - eye).norm(), 0.55) << name;
    EXPECT_LT((centroid - eye).norm(), 0.75) << name;
    const Eigen::Vector3d axis = scene.rig.world_from_cam->linear().col(2);
    const double down_deg = std::asin(-axis.z()) * 180 / kPi;
    EXPECT_GT(down_deg, 40) << name;
    EXPECT_LT(down_deg, 50) << name;
  }
}

TEST_F(DemoScenes, RigHoldsPoseAndTablePlane) {
  for (const auto& [name, scene] : *scenes_) {
    ASSERT_TRUE(scene.rig.world_from_cam && scene.rig.table_plane_in_cam) << name;
    const Eigen::Isometry3d cam_from_world = scene.rig.world_from_cam->inverse();
    const Eigen::Vector4d plane = *scene.rig.table_plane_in_cam;
    EXPECT_NEAR(plane.head<3>().norm(), 1.0, 1e-12);
    // Points of z = 0 lie on the plane, points above it on the positive side.
    for (const Eigen::Vector3d& w : {Eigen::Vector3d(0.1, 0.2, 0), Eigen::Vector3d(-0.3, 0.1, 0)}) {
      EXPECT_NEAR(SignedDistance(plane, cam_from_world * w), 0.0, 1e-12);
    }
    EXPECT_NEAR(SignedDistance(plane, cam_from_world * Eigen::Vector3d(0, 0, 0.05)), 0.05, 1e-12);
    // The camera is above the table (positive side): d > 0.
    EXPECT_GT(plane.w(), 0);
    // The table quad spans the table's size, wood-textured with u along +y (1.2 x 0.8 m table:
    // 2048 texel rows along x, the cap).
    const TriangleMesh& quad = scene.table.part.mesh;
    ASSERT_EQ(quad.triangles.size(), 2u);
    for (size_t i = 0; i < quad.vertices.size(); ++i) {
      EXPECT_EQ(quad.vertices[i].z(), 0.0f);
      EXPECT_NEAR(std::abs(quad.vertices[i].x()), scene.table.size.x() / 2, 1e-7);
      EXPECT_NEAR(quad.uvs[i].x(), quad.vertices[i].y() / scene.table.size.y() + 0.5, 1e-6);
      EXPECT_NEAR(quad.uvs[i].y(), 0.5 - quad.vertices[i].x() / scene.table.size.x(), 1e-6);
    }
    ASSERT_TRUE(scene.table.part.material.texture);
    EXPECT_EQ(scene.table.part.material.texture->rows, 2048);
    EXPECT_EQ(scene.table.part.material.texture->cols, 1365);
  }
}

TEST_F(DemoScenes, SameModelSharesItsBakedTextures) {
  const Scene& s = scenes_->at("double_touching");
  ASSERT_EQ(s.objects.size(), 2u);
  const Scene& t = scenes_->at("single_standing");
  // Loading is deterministic: the saltbox's front face is the same texels in both scenes.
  const cv::Mat& a = *s.objects[0].parts[0].material.texture;
  const cv::Mat& b = *t.objects[0].parts[0].material.texture;
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

TEST(ObjectLibrary, EveryModelLoadsWithTexturedParts) {
  std::set<Shape::Kind> kinds;
  int models = 0;
  for (const fs::path& f : JsonFiles(testing::ScenesDir() / "objects")) {
    SCOPED_TRACE(f.string());
    const SceneObject o = LoadObjectModel(f);
    ++models;
    kinds.insert(o.shape.kind);
    EXPECT_FALSE(o.name.empty());
    EXPECT_GT(o.mass, 0);
    ASSERT_FALSE(o.parts.empty());
    for (const MeshPart& p : o.parts) {
      EXPECT_FALSE(p.mesh.triangles.empty());
      if (p.material.texture) {
        EXPECT_EQ(p.material.texture->type(), CV_32FC3);
        EXPECT_EQ(p.mesh.uvs.size(), p.mesh.vertices.size());
      }
    }
  }
  EXPECT_GE(models, 10);
  EXPECT_EQ(kinds.size(), 4u);  // box, cylinder, revolution, mesh
}

TEST(ObjectLibrary, SizesOfRealProducts) {
  const SceneObject saltbox = LoadObjectModel(testing::ScenesDir() / "objects/saltbox.json");
  EXPECT_TRUE(saltbox.shape.box_size.isApprox(Eigen::Vector3d(0.09, 0.06, 0.14)));
  const SceneObject can = LoadObjectModel(testing::ScenesDir() / "objects/can.json");
  EXPECT_EQ(can.shape.kind, Shape::Kind::kCylinder);
  EXPECT_DOUBLE_EQ(can.shape.radius, 0.033);
  EXPECT_DOUBLE_EQ(can.shape.height, 0.12);
  const SceneObject plain = LoadObjectModel(testing::ScenesDir() / "objects/plain_box.json");
  for (const MeshPart& p : plain.parts) EXPECT_FALSE(p.material.texture);
}

// A scene in a scratch folder (no objects/ folder: the root is the scene's own folder).
fs::path WriteScene(const fs::path& dir, const std::string& objects) {
  const fs::path file = dir / "scene.json";
  std::ofstream(file)
      << R"({"format": "ecvgrasp-scene/1", "name": "t", "category": "test", "seed": 0,
 "camera": {"width": 64, "height": 48, "fx": 55, "fy": 55, "cx": 32, "cy": 24, "baseline": 0.1,
            "position": [0.1, -0.5, 0.4], "look_at": [0, 0, 0]},
 "lights": [{"type": "directional", "direction": [0, 0, -2], "intensity": 1}],
 "table": {"size": [0.5, 0.5], "texture": {"kind": "noise", "seed": 2, "colour": "#806040"}},
 "objects": )"
      << objects << "}\n";
  return file;
}

TEST(Placement, LowestPointOnTableUnlessZGiven) {
  const fs::path dir = testing::ScratchDir();
  const std::string box =
      R"({"name": "b", "shape": {"box": [0.1, 0.2, 0.3]}, "mass": 1, "friction": 0.5,
      "texture": {"kind": "plain", "colour": "#ff0000"}})";
  const std::string cup =
      R"({"name": "c", "shape": {"revolution": {"profile": [[0, 0.02], [0.03, 0.02], [0.04, 0.1]],
      "open_top": true, "wall": 0.002}}, "mass": 1, "friction": 0.5,
      "texture": {"kind": "label", "seed": 1, "base": "#ffffff", "colours": ["#0000ff"]}})";
  const Scene s = LoadScene(WriteScene(
      dir, std::string("[") + R"({"model": )" + box +
               R"(, "position": [0.1, 0.05], "rpy_deg": [30, 20, 10]},)" + R"({"model": )" + box +
               R"(, "position": [0, 0], "z": 0.3},)" + R"({"model": )" + box +
               R"(, "position": [0, 0, 0.05], "rpy_deg": [90, 0, 0], "name": "lifted"},)" +
               R"({"model": )" + cup + R"(, "position": [-0.1, 0], "rpy_deg": [0, 90, 0]}])"));
  ASSERT_EQ(s.objects.size(), 4u);
  EXPECT_NEAR(LowestPointZ(s.objects[0]), 0.0, 1e-6);
  EXPECT_TRUE(
      s.objects[0].world_from_object.translation().head<2>().isApprox(Eigen::Vector2d(0.1, 0.05)));
  // The exact box's lowest corner: half the z-extent of the rotated box.
  const Eigen::Matrix3d R = s.objects[0].world_from_object.linear();
  const double half_z =
      0.5 * (std::abs(R(2, 0)) * 0.1 + std::abs(R(2, 1)) * 0.2 + std::abs(R(2, 2)) * 0.3);
  EXPECT_NEAR(s.objects[0].world_from_object.translation().z(), half_z, 1e-6);
  EXPECT_DOUBLE_EQ(s.objects[1].world_from_object.translation().z(), 0.3);  // z given
  EXPECT_NEAR(LowestPointZ(s.objects[2]), 0.05, 1e-6);                      // lifted by 5 cm
  EXPECT_NEAR(s.objects[2].world_from_object.translation().z(), 0.05 + 0.1, 1e-6);
  EXPECT_EQ(s.objects[2].name, "lifted");
  EXPECT_EQ(s.objects[1].name, "b");
  EXPECT_NEAR(LowestPointZ(s.objects[3]), 0.0, 1e-6);  // a cup on its side
  EXPECT_NEAR(s.objects[3].world_from_object.translation().z(), 0.04, 1e-6);
  EXPECT_EQ(s.root, fs::weakly_canonical(dir));
}

TEST(Placement, CameraLooksAtItsTarget) {
  const fs::path dir = testing::ScratchDir();
  const Scene s =
      LoadScene(WriteScene(dir, R"([{"model": {"name": "b", "shape": {"box": [0.1, 0.1, 0.1]},
      "mass": 1, "friction": 0.5, "texture": {"kind": "wood", "seed": 3}}, "position": [0, 0]}])"));
  const Eigen::Isometry3d& world_from_cam = *s.rig.world_from_cam;
  EXPECT_TRUE(world_from_cam.translation().isApprox(Eigen::Vector3d(0.1, -0.5, 0.4)));
  const Eigen::Vector2d target =
      s.rig.camera.Project(world_from_cam.inverse() * Eigen::Vector3d::Zero());
  EXPECT_NEAR(target.x(), 32, 1e-9);
  EXPECT_NEAR(target.y(), 24, 1e-9);
  // World up appears up in the image (smaller v).
  const Eigen::Vector2d above =
      s.rig.camera.Project(world_from_cam.inverse() * Eigen::Vector3d(0, 0, 0.05));
  EXPECT_LT(above.y(), target.y());
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_TRUE(s.lights[0].direction.isApprox(Eigen::Vector3d(0, 0, -1)));
}

TEST(Placement, ImageTextureIsTheFileInLinearRgb) {
  const fs::path dir = testing::ScratchDir();
  cv::Mat bgr(40, 60, CV_8UC3, cv::Scalar(0, 0, 0));
  bgr(cv::Rect(0, 0, 30, 40)).setTo(cv::Scalar(255, 128, 0));  // left half: orange-ish in BGR
  ASSERT_TRUE(cv::imwrite((dir / "label.png").string(), bgr));
  const Scene s =
      LoadScene(WriteScene(dir, R"([{"model": {"name": "b", "shape": {"box": [0.1, 0.1, 0.1]},
      "mass": 1, "friction": 0.5, "texture": {"kind": "image", "file": "label.png"}}, "position": [0, 0]}])"));
  const cv::Mat& tex = *s.objects[0].parts[0].material.texture;
  ASSERT_EQ(tex.size(), cv::Size(60, 40));
  const cv::Vec3f left = tex.at<cv::Vec3f>(10, 5), right = tex.at<cv::Vec3f>(10, 50);
  EXPECT_FLOAT_EQ(left[0], 0.0f);                          // red (BGR channel 2 = 0)
  EXPECT_NEAR(left[1], SrgbToLinear(128 / 255.0f), 1e-6);  // green
  EXPECT_FLOAT_EQ(left[2], 1.0f);                          // blue
  EXPECT_EQ(right, cv::Vec3f(0, 0, 0));
}

// A scene whose only object is a mesh at `mesh` (as written in the JSON).
fs::path WriteMeshScene(const fs::path& dir, const std::string& mesh) {
  return WriteScene(dir, R"([{"model": {"name": "m", "shape": {"mesh": ")" + mesh +
                             R"(", "scale": 0.05}, "mass": 0.1, "friction": 0.5,
      "texture": {"kind": "plain", "colour": "#808080"}}, "position": [0, 0]}])");
}

constexpr const char* kPackagedPly = "/usr/share/assimp/models/PLY/cube.ply";

TEST(ScenePaths, AbsoluteMeshNeedsAnAllowedFolderAndTheErrorSaysHow) {
  ASSERT_TRUE(fs::exists(kPackagedPly)) << "install Debian's assimp-testmodels";
  const fs::path dir = testing::ScratchDir();
  const fs::path scene = WriteMeshScene(dir, kPackagedPly);
  try {
    LoadScene(scene);
    FAIL() << "read a mesh outside the scene root";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "objects[0].model.shape.mesh");
    EXPECT_NE(std::string(e.what()).find("--scene-root"), std::string::npos) << e.what();
  }
  SceneLoadOptions allow;
  allow.read_only_roots = {"/usr/share/assimp/models"};
  const Scene s = LoadScene(scene, allow);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_FALSE(s.objects[0].parts.empty());
}

TEST(ScenePaths, SymlinkInsideTheRootIsFollowedButDotDotStillCannotEscape) {
  ASSERT_TRUE(fs::exists(kPackagedPly)) << "install Debian's assimp-testmodels";
  const fs::path dir = testing::ScratchDir();
  fs::create_directories(dir / "inner");
  fs::create_symlink("/usr/share/assimp/models/PLY", dir / "meshes");
  EXPECT_NO_THROW(LoadScene(WriteMeshScene(dir, "meshes/cube.ply")));
  // The same file by a relative path that climbs out of the root is refused.
  std::string climb;
  for (auto it = dir.begin(); it != dir.end(); ++it) climb += "../";
  climb += fs::relative(kPackagedPly, "/").string();
  EXPECT_THROW(LoadScene(WriteMeshScene(dir, climb)), InputError);
}

TEST(Placement, OptionsAreChecked) {
  SceneLoadOptions options;
  options.texels_per_metre = 0;
  EXPECT_THROW(options.Check(), InputError);
  options = {};
  options.round_segments = 3;
  EXPECT_THROW(options.Check(), InputError);
}

}  // namespace
}  // namespace ecvgrasp
