// SPDX-License-Identifier: MIT
// glTF export: the written .glb re-imports with assimp with the expected node and mesh counts,
// the node names, lines as lines, vertex colours, and world positions (after the y-up root).
#include "render/osmesa/gltf_export.h"

#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <assimp/Importer.hpp>
#include <fstream>
#include <functional>

#include "core/common/errors.h"
#include "render/osmesa/layers_3d.h"
#include "tests/render/render_test_scenes.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

ExportNode DemoContent() {
  const Scene scene = testing::MakeDemoLikeScene(320, 240);
  ExportNode root;
  root.name = scene.name;
  ExportNode objects;
  objects.name = "scene objects";
  for (const SceneObject& o : scene.objects) {
    ExportNode n;
    n.name = o.name;
    n.parent_from_node = o.world_from_object;
    for (const MeshPart& p : o.parts) {
      n.draw.AddMesh(p.mesh, Eigen::Isometry3d::Identity(), Opaque(p.material.albedo));
    }
    objects.children.push_back(std::move(n));
  }
  root.children.push_back(std::move(objects));
  ExportNode features;
  features.name = "hierarchy";
  ExportNode lines;
  lines.name = "contours";
  lines.draw.AddPolyline({{0, 0, 0.1}, {0.1, 0, 0.1}, {0.1, 0.1, 0.1}}, Rgba(1, 0, 0, 1), 3);
  ExportNode cones;
  cones.name = "contacts";
  AddContact(cones.draw, {0.05, 0.05, 0.1}, {0, 0, -1}, 0.6, Rgba(0, 1, 0, 1));
  features.children.push_back(std::move(lines));
  features.children.push_back(std::move(cones));
  root.children.push_back(std::move(features));
  return root;
}

const aiNode* Find(const aiNode* node, const std::string& name) {
  if (name == node->mName.C_Str()) return node;
  for (unsigned i = 0; i < node->mNumChildren; ++i) {
    if (const aiNode* n = Find(node->mChildren[i], name)) return n;
  }
  return nullptr;
}

int CountNodes(const aiNode* node) {
  int n = 1;
  for (unsigned i = 0; i < node->mNumChildren; ++i) n += CountNodes(node->mChildren[i]);
  return n;
}

TEST(GltfExportTest, ReimportsWithTheExpectedNodesAndMeshes) {
  const ExportNode root = DemoContent();
  const GltfCounts expected = CountGltf(root);
  // y-up root + content root + "scene objects" + 3 objects + "hierarchy" + 2 layers.
  EXPECT_EQ(expected.nodes, 9);
  // 3 object meshes; the polyline's line batch; the contact's opaque triangles, its arrow's
  // line and its translucent cone.
  EXPECT_EQ(expected.meshes, 7);
  const auto file = testing::ScratchDir() / "scene.glb";
  WriteGltf(file, root);
  ASSERT_TRUE(std::filesystem::exists(file));
  {
    std::ifstream in(file, std::ios::binary);
    char magic[4] = {};
    in.read(magic, 4);
    EXPECT_EQ(std::string(magic, 4), "glTF");
  }
  Assimp::Importer importer;
  const aiScene* s = importer.ReadFile(file.string(), 0);
  ASSERT_NE(s, nullptr) << importer.GetErrorString();
  EXPECT_EQ(static_cast<int>(s->mNumMeshes), expected.meshes);
  EXPECT_EQ(CountNodes(s->mRootNode), expected.nodes);
  for (const char* name : {"ecvgrasp (z-up world)", "demo-like", "scene objects", "hierarchy",
                           "contours", "contacts"}) {
    EXPECT_NE(Find(s->mRootNode, name), nullptr) << name;
  }
  int lines = 0, coloured = 0;
  for (unsigned i = 0; i < s->mNumMeshes; ++i) {
    lines += (s->mMeshes[i]->mPrimitiveTypes & aiPrimitiveType_LINE) ? 1 : 0;
    coloured += s->mMeshes[i]->HasVertexColors(0) ? 1 : 0;
  }
  EXPECT_EQ(lines, 2);
  EXPECT_EQ(coloured, expected.meshes);
  // The contour's red polyline comes back at its world positions once the y-up root is undone.
  const aiNode* contours = Find(s->mRootNode, "contours");
  ASSERT_NE(contours, nullptr);
  ASSERT_EQ(contours->mNumMeshes, 1u);
  aiMatrix4x4 world;  // identity; accumulate below the y-up root
  const aiNode* up = Find(s->mRootNode, "ecvgrasp (z-up world)");
  for (const aiNode* n = contours; n != nullptr && n != up; n = n->mParent) {
    world = n->mTransformation * world;
  }
  const aiMesh* m = s->mMeshes[contours->mMeshes[0]];
  ASSERT_EQ(m->mNumFaces, 2u);  // two segments (shared vertices may be joined)
  bool found_end = false;
  for (unsigned i = 0; i < m->mNumVertices; ++i) {
    const aiVector3D p = world * m->mVertices[i];
    found_end |=
        std::abs(p.x - 0.1) < 1e-6 && std::abs(p.y - 0.1) < 1e-6 && std::abs(p.z - 0.1) < 1e-6;
    EXPECT_NEAR(m->mColors[0][i].r, 1.0, 1e-6);
    EXPECT_NEAR(m->mColors[0][i].g, 0.0, 1e-6);
  }
  EXPECT_TRUE(found_end) << "the polyline's last point (0.1, 0.1, 0.1) in the world frame";
  // And the y-up root maps world z to glTF y.
  const aiVector3D z = up->mTransformation * aiVector3D(0, 0, 1);
  EXPECT_NEAR(z.y, 1.0, 1e-6);
}

TEST(GltfExportTest, AnUnwritableFileIsAWorkErrorNamingIt) {
  ExportNode root;
  root.name = "x";
  root.draw.AddLine({0, 0, 0}, {1, 0, 0}, Rgba(1, 1, 1, 1));
  try {
    WriteGltf("/nonexistent-dir/scene.glb", root);
    FAIL();
  } catch (const WorkError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/scene.glb"), std::string::npos);
  }
}

TEST(GltfExportTest, SameContentGivesIdenticalBytes) {
  const auto dir = testing::ScratchDir();
  WriteGltf(dir / "a.glb", DemoContent());
  WriteGltf(dir / "b.glb", DemoContent());
  auto read = [](const std::filesystem::path& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(read(dir / "a.glb"), read(dir / "b.glb"));
}

}  // namespace
}  // namespace ecvgrasp
