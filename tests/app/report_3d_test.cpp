// SPDX-License-Identifier: MIT
// The report's 3D content end to end: every 3D layer's views written at the configured size,
// every recorded trial's animation strip with its frames, the scene's glTF export (re-imported
// with assimp: the layer nodes, one node per scene object and the table, meshes under every
// layer), byte-identical 3D outputs and pictures across runs, and a real pair's 3D layers
// without the scene's true geometry.
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {
namespace fs = std::filesystem;
using testing::Quote;
using testing::RunEcvgrasp;
using testing::Slurp;

const char* const kSmallViews =
    " --set render.spp=1 --set views.width=320 --set views.ring_views=3";
const std::vector<std::string> kFeatureLayers = {"3d-segments", "3d-contours",  "3d-contour-pairs",
                                                 "3d-texlets",  "3d-surflings", "3d-surfaces"};
const std::vector<std::string> kViews = {"camera", "ring-0", "ring-1", "ring-2"};

const aiNode* Find(const aiNode* node, const std::string& name) {
  if (name == node->mName.C_Str()) return node;
  for (unsigned i = 0; i < node->mNumChildren; ++i) {
    if (const aiNode* n = Find(node->mChildren[i], name)) return n;
  }
  return nullptr;
}

int MeshesUnder(const aiNode* node) {
  int n = static_cast<int>(node->mNumMeshes);
  for (unsigned i = 0; i < node->mNumChildren; ++i) n += MeshesUnder(node->mChildren[i]);
  return n;
}

TEST(Report3D, SceneReportHasEveryLayerFromEveryViewAndAGltfExport) {
  const fs::path dir = testing::ScratchDir();
  const fs::path scene = testing::ScenesDir() / "demo" / "double_apart.json";
  const auto r = RunEcvgrasp("report " + Quote(scene) + " --out " + Quote(dir / "a") + kSmallViews);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path page = dir / "a" / "scenes" / "can-teabox-apart";
  ASSERT_TRUE(fs::exists(page / "index.html")) << r.out;
  std::vector<std::string> layers = kFeatureLayers;
  layers.push_back("3d-scene");
  layers.push_back("3d-grasps");
  layers.push_back("3d-grasp-hands");
  for (const std::string& layer : layers) {
    for (const std::string& view : kViews) {
      const fs::path f = page / "layers" / layer / (view + ".jpg");
      const cv::Mat image = cv::imread(f.string());
      ASSERT_FALSE(image.empty()) << f;
      EXPECT_EQ(image.cols, 320) << f;
      EXPECT_EQ(image.rows, 240) << f;
    }
    EXPECT_FALSE(fs::exists(page / "layers" / layer / "ring-3.jpg")) << layer;
    EXPECT_FALSE(fs::exists(page / "layers" / layer / "camera.png")) << layer;
  }
  const std::string html = Slurp(page / "index.html");
  EXPECT_NE(html.find("src=\"layers/3d-texlets/ring-2.jpg\""), std::string::npos);
  // The page shows the pair from JPEG copies; the lossless originals stay beside them.
  for (const char* name : {"left", "right"}) {
    const cv::Mat copy = cv::imread((page / (std::string(name) + ".jpg")).string());
    const cv::Mat original = cv::imread((page / (std::string(name) + ".png")).string());
    ASSERT_FALSE(copy.empty()) << name;
    ASSERT_EQ(copy.size(), original.size()) << name;
    EXPECT_LT(cv::norm(copy, original, cv::NORM_L1) / copy.total() / 3, 3.0)
        << name << ": mean abs difference per channel";
    EXPECT_NE(html.find("id=\"img-" + std::string(name) + "\" src=\"" + name + ".jpg\""),
              std::string::npos)
        << name;
  }
  EXPECT_NE(html.find("href=\"scene.glb\""), std::string::npos);
  EXPECT_NE(html.find("OpenGL"), std::string::npos) << "the GL implementation is named";

  Assimp::Importer importer;
  const aiScene* s = importer.ReadFile((page / "scene.glb").string(), 0);
  ASSERT_NE(s, nullptr) << importer.GetErrorString();
  const aiNode* truth = Find(s->mRootNode, "True scene geometry");
  ASSERT_NE(truth, nullptr);
  EXPECT_EQ(truth->mNumChildren, 3u) << "the table and the two objects";
  for (const char* name : {"table", "3D line segments", "Contours", "3D texlets", "Surflings",
                           "Surfaces and boundaries", "Coplanar co-coloured contour pairs"}) {
    const aiNode* n = Find(s->mRootNode, name);
    ASSERT_NE(n, nullptr) << name;
    EXPECT_GE(MeshesUnder(n), 1) << name;
  }
  EXPECT_GE(s->mNumMeshes, 9u);

  // The grasps: one glTF node per kept grasp (hand, contacts, cones) named by id and type, and
  // each grasp's side view on the page, selected by its rows.
  std::ifstream grasps_in(page / "grasps.json");
  const nlohmann::json grasps = nlohmann::json::parse(grasps_in)["grasps"];
  ASSERT_GE(grasps.size(), 1u) << "the demo scene has a grasp";
  const aiNode* contacts = Find(s->mRootNode, "Grasps (contacts)");
  ASSERT_NE(contacts, nullptr);
  EXPECT_EQ(contacts->mNumChildren, grasps.size());
  for (const nlohmann::json& g : grasps) {
    const int id = g["id"];
    const std::string name =
        "grasp " + std::to_string(id) + " (" + g["type"].get<std::string>() + ")";
    const aiNode* n = Find(contacts, name);
    ASSERT_NE(n, nullptr) << name;
    EXPECT_GE(MeshesUnder(n), 1) << name;
    const fs::path side = page / "pictures" / ("grasp-" + std::to_string(id) + "-side.jpg");
    const cv::Mat image = cv::imread(side.string());
    ASSERT_FALSE(image.empty()) << side;
    EXPECT_EQ(image.cols, 320) << side;
    EXPECT_EQ(image.rows, 240) << side;
    const std::string key = "data-row-key=\"grasp-" + std::to_string(id) + "\"";
    EXPECT_NE(html.find(key), std::string::npos) << key;
    EXPECT_NE(html.find("data-key=\"grasp-" + std::to_string(id) + "\""), std::string::npos);
  }
  EXPECT_NE(Find(s->mRootNode, "Grasps (a hand per type)"), nullptr);

  // Every recorded trial as an animation strip: min(views.animation_frames = 16, recorded)
  // frames of 320 x 240 side by side, the count on the page; its grasp's contacts in the page
  // data for the 2D drawing.
  int strips = 0;
  for (const auto& entry : fs::directory_iterator(page / "frames")) {
    const std::string bytes = Slurp(entry.path());
    ASSERT_GE(bytes.size(), 28u) << entry.path();
    uint32_t recorded = 0;  // ecvgrasp-frames/1: frame_count after the magic and two counts
    std::memcpy(&recorded, bytes.data() + 24, 4);
    const std::string id = entry.path().stem().string();
    const int expected = static_cast<int>(std::min<uint32_t>(16, recorded));
    const fs::path strip = page / "pictures" / ("grasp-" + id + "-trial.jpg");
    const cv::Mat image = cv::imread(strip.string());
    ASSERT_FALSE(image.empty()) << strip;
    EXPECT_EQ(image.cols, 320 * expected) << strip;
    EXPECT_EQ(image.rows, 240) << strip;
    EXPECT_NE(html.find("id=\"picture-grasp-" + id + "-trial\" data-frames=\"" +
                        std::to_string(expected) + "\""),
              std::string::npos)
        << id;
    ++strips;
  }
  EXPECT_GE(strips, 1);
  const std::string contact_data = Slurp(page / "grasp_contacts.js");
  for (const nlohmann::json& g : grasps) {
    EXPECT_NE(contact_data.find("\"grasp-" + std::to_string(g["id"].get<int>()) + "\""),
              std::string::npos);
  }

  // Same inputs, same bytes: the glTF file and every picture (written in parallel, in whatever
  // order the threads take them).
  const auto r2 =
      RunEcvgrasp("report " + Quote(scene) + " --out " + Quote(dir / "b") + kSmallViews);
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  const fs::path page2 = dir / "b" / "scenes" / "can-teabox-apart";
  EXPECT_EQ(Slurp(page / "scene.glb"), Slurp(page2 / "scene.glb"));
  int pictures = 0;
  for (const char* folder : {"layers", "pictures"}) {
    for (const auto& entry : fs::recursive_directory_iterator(page / folder)) {
      if (!entry.is_regular_file()) continue;
      const fs::path f = fs::relative(entry.path(), page);
      EXPECT_EQ(Slurp(page / f), Slurp(page2 / f)) << f;
      ++pictures;
    }
  }
  EXPECT_GE(pictures, static_cast<int>(layers.size() * kViews.size()) + 2 * strips);
  for (const char* f : {"left.jpg", "right.jpg", "left.png", "right.png"}) {
    EXPECT_EQ(Slurp(page / f), Slurp(page2 / f)) << f;
  }
}

TEST(Report3D, RealPairHas3DFeatureLayersButNoTrueGeometry) {
  const fs::path dir = testing::ScratchDir();
  const auto r =
      RunEcvgrasp("render " + Quote(testing::ScenesDir() / "demo" / "single_lying.json") +
                  " --out " + Quote(dir / "capture") + " --set render.spp=1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path pair = dir / "capture";
  // page.lossless: every picture of the page as PNG, as before JPEG was the default.
  const auto rep =
      RunEcvgrasp("report --left " + Quote(pair / "left.png") + " --right " +
                  Quote(pair / "right.png") + " --calib " + Quote(pair / "calib.yml") + " --out " +
                  Quote(dir / "report") + kSmallViews + " --set page.lossless=true");
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  const fs::path page = dir / "report" / "scenes" / "capture-left";
  for (const std::string& layer : kFeatureLayers) {
    EXPECT_TRUE(fs::exists(page / "layers" / layer / "ring-2.png")) << layer;
  }
  for (const auto& entry : fs::recursive_directory_iterator(page / "layers")) {
    EXPECT_NE(entry.path().extension(), ".jpg") << entry.path();
  }
  EXPECT_FALSE(fs::exists(page / "left.jpg"));
  const std::string html = Slurp(page / "index.html");
  EXPECT_NE(html.find("id=\"img-left\" src=\"left.png\""), std::string::npos);
  EXPECT_NE(html.find("src=\"layers/edges-segments.png\""), std::string::npos);
  EXPECT_FALSE(fs::exists(page / "layers" / "3d-scene"));
  Assimp::Importer importer;
  const aiScene* s = importer.ReadFile((page / "scene.glb").string(), 0);
  ASSERT_NE(s, nullptr) << importer.GetErrorString();
  EXPECT_EQ(Find(s->mRootNode, "True scene geometry"), nullptr);
  EXPECT_NE(Find(s->mRootNode, "3D texlets"), nullptr);
}

}  // namespace
}  // namespace ecvgrasp
