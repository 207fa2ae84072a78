// SPDX-License-Identifier: MIT
// Meshes through assimp: files the test writes (OBJ, PLY with vertex colours, STL), the
// committed textured carton (OBJ + MTL + PNG) and Debian's glTF test models (external and
// binary-embedded textures).
#include "core/scene/mesh_loader.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/common/errors.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

namespace fs = std::filesystem;

void WriteText(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

struct Bounds {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = Eigen::Vector3f::Constant(-1e30f);
  size_t triangles = 0, vertices = 0;
};
Bounds Measure(const std::vector<MeshPart>& parts) {
  Bounds b;
  for (const MeshPart& p : parts) {
    b.triangles += p.mesh.triangles.size();
    b.vertices += p.mesh.vertices.size();
    for (const Eigen::Vector3f& v : p.mesh.vertices) {
      b.lo = b.lo.cwiseMin(v);
      b.hi = b.hi.cwiseMax(v);
    }
    EXPECT_EQ(p.mesh.normals.size(), p.mesh.vertices.size());
    for (const Eigen::Vector3f& n : p.mesh.normals) EXPECT_NEAR(n.norm(), 1.0f, 1e-4f);
    for (const Eigen::Vector3i& t : p.mesh.triangles) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_GE(t[k], 0);
        EXPECT_LT(t[k], static_cast<int>(p.mesh.vertices.size()));
      }
    }
  }
  return b;
}

// Texture present, linear RGB float, and not one constant colour.
void ExpectRealTexture(const std::vector<MeshPart>& parts) {
  bool any = false;
  for (const MeshPart& p : parts) {
    if (!p.material.texture) continue;
    any = true;
    const cv::Mat& t = *p.material.texture;
    ASSERT_EQ(t.type(), CV_32FC3);
    ASSERT_FALSE(t.empty());
    cv::Scalar mean, std;
    cv::meanStdDev(t.reshape(1), mean, std);
    EXPECT_GT(std[0], 0.05);
    EXPECT_FALSE(p.mesh.uvs.empty());
  }
  EXPECT_TRUE(any) << "no part carries a texture";
}

TEST(MeshLoader, ObjCubeWithQuads) {
  const fs::path dir = testing::ScratchDir();
  WriteText(dir / "cube.obj",
            "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nv 0 0 3\nv 2 0 3\nv 2 1 3\nv 0 1 3\n"
            "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  const Bounds b = Measure(LoadMeshFile(dir / "cube.obj", {0.01, {}}));
  EXPECT_EQ(b.triangles, 12u);  // six quads, triangulated
  EXPECT_TRUE(b.lo.isApprox(Eigen::Vector3f::Zero()));
  EXPECT_TRUE(b.hi.isApprox(Eigen::Vector3f(0.02f, 0.01f, 0.03f)));  // scale applied
}

TEST(MeshLoader, PlyWithVertexColours) {
  const fs::path dir = testing::ScratchDir();
  WriteText(dir / "tetra.ply",
            "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
            "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
            "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
            "0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0 0 0 255\n0 0 1 128 128 128\n"
            "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  const std::vector<MeshPart> parts = LoadMeshFile(dir / "tetra.ply");
  const Bounds b = Measure(parts);
  EXPECT_EQ(b.triangles, 4u);
  EXPECT_TRUE(b.hi.isApprox(Eigen::Vector3f::Ones()));
  ASSERT_EQ(parts.size(), 1u);
  ASSERT_EQ(parts[0].mesh.colours.size(), parts[0].mesh.vertices.size());
  // The red corner at the origin keeps its colour; PLY bytes are sRGB: 128 is 0.216 linear.
  int checked = 0;
  for (size_t i = 0; i < parts[0].mesh.vertices.size(); ++i) {
    const Eigen::Vector3f& v = parts[0].mesh.vertices[i];
    const Eigen::Vector3f& c = parts[0].mesh.colours[i];
    if (v.isZero()) {
      EXPECT_TRUE(c.isApprox(Eigen::Vector3f(1, 0, 0)));
      ++checked;
    }
    if (v.isApprox(Eigen::Vector3f(0, 0, 1))) {
      EXPECT_NEAR(c.x(), 0.2158f, 1e-3f);
      ++checked;
    }
  }
  EXPECT_GE(checked, 2);
  EXPECT_FALSE(parts[0].material.texture);
}

TEST(MeshLoader, AsciiStl) {
  const fs::path dir = testing::ScratchDir();
  std::string stl = "solid t\n";
  const char* facets[4][3] = {{"0 0 0", "0 1 0", "1 0 0"},
                              {"0 0 0", "1 0 0", "0 0 1"},
                              {"1 0 0", "0 1 0", "0 0 1"},
                              {"0 0 0", "0 0 1", "0 1 0"}};
  for (const auto& f : facets) {
    stl += "facet normal 0 0 0\n outer loop\n";
    for (const char* v : f) stl += std::string("  vertex ") + v + "\n";
    stl += " endloop\nendfacet\n";
  }
  stl += "endsolid t\n";
  WriteText(dir / "tetra.stl", stl);
  const Bounds b = Measure(LoadMeshFile(dir / "tetra.stl", {0.5, {}}));
  EXPECT_EQ(b.triangles, 4u);
  EXPECT_TRUE(b.hi.isApprox(Eigen::Vector3f::Constant(0.5f)));
}

TEST(MeshLoader, CorruptAndEmptyFilesAreInputErrors) {
  const fs::path dir = testing::ScratchDir();
  WriteText(dir / "bad.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n");
  WriteText(dir / "empty.stl", "");
  EXPECT_THROW(LoadMeshFile(dir / "bad.ply"), InputError);
  EXPECT_THROW(LoadMeshFile(dir / "empty.stl"), InputError);
  EXPECT_THROW(LoadMeshFile(dir / "missing.obj"), InputError);
}

TEST(MeshLoader, CommittedTexturedCarton) {
  const std::vector<MeshPart> parts = LoadMeshFile(
      testing::ScenesDir() / "objects/meshes/carton.obj", {0.001, {testing::ScenesDir(), {}}});
  const Bounds b = Measure(parts);
  EXPECT_EQ(b.triangles, 16u);  // 4 walls, 2 roof slopes, bottom as quads; 2 gables
  EXPECT_TRUE(b.lo.isApprox(Eigen::Vector3f(-0.035f, -0.035f, 0.0f), 1e-5f)) << b.lo.transpose();
  EXPECT_TRUE(b.hi.isApprox(Eigen::Vector3f(0.035f, 0.035f, 0.2f), 1e-5f)) << b.hi.transpose();
  ExpectRealTexture(parts);
}

// glTF 1.0 and 2.0 with an external PNG, and a binary .glb (glTF 2.0) with the PNG inside.
TEST(MeshLoader, GltfAndGlbWithTextures) {
  for (const char* file :
       {"glTF/BoxTextured-glTF/BoxTextured.gltf", "glTF2/BoxTextured-glTF/BoxTextured.gltf",
        "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"}) {
    SCOPED_TRACE(file);
    const fs::path path = fs::path("/usr/share/assimp/models") / file;
    ASSERT_TRUE(fs::exists(path)) << "install Debian's assimp-testmodels";
    const std::vector<MeshPart> parts = LoadMeshFile(path);
    const Bounds b = Measure(parts);
    EXPECT_EQ(b.triangles, 12u);
    EXPECT_NEAR((b.hi - b.lo).maxCoeff(), 1.0f, 1e-4f);
    ExpectRealTexture(parts);
  }
}

TEST(MeshLoader, ExternalTextureOutsideRootIsRejected) {
  const fs::path file = "/usr/share/assimp/models/glTF/BoxTextured-glTF/BoxTextured.gltf";
  ASSERT_TRUE(fs::exists(file)) << "install Debian's assimp-testmodels";
  try {
    LoadMeshFile(file, {1.0, {testing::ScratchDir(), {}}});
    FAIL() << "read a texture outside the scene root";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--scene-root"), std::string::npos) << e.what();
  }
  // Allowed by a read-only folder (--scene-root).
  EXPECT_NO_THROW(LoadMeshFile(file, {1.0, {testing::ScratchDir(), {"/usr/share/assimp"}}}));
}

}  // namespace
}  // namespace ecvgrasp
