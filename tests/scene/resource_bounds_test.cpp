// SPDX-License-Identifier: MIT
// Resource bounds of the scene and mesh loaders (scenes/README.md, "Bounds"): inputs that
// would take unbounded memory or time (a huge number array, a mesh header claiming 10^7
// triangles, node cycles, a FIFO named as a material library, more textures than the budget)
// end in a clear InputError, and values beyond the physical ranges are named by their path.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "core/common/errors.h"
#include "core/scene/mesh_loader.h"
#include "core/scene/scene_loader.h"
#include "core/scene/textures.h"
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

const char* kCube =
    "v 0 0 0\nv 0.1 0 0\nv 0.1 0.1 0\nv 0 0.1 0\nv 0 0 0.1\nv 0.1 0 0.1\nv 0.1 0.1 0.1\n"
    "v 0 0.1 0.1\nf 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

// A scene in `dir` with `camera_position` and `lights` as given (JSON text).
fs::path SceneWith(const fs::path& dir, const std::string& camera_position,
                   const std::string& lights = "[]", const std::string& objects = "") {
  const fs::path file = dir / "scene.json";
  std::ofstream(file)
      << R"({"format": "ecvgrasp-scene/1", "name": "t", "category": "test", "seed": 0,
 "camera": {"width": 64, "height": 48, "fx": 55, "fy": 55, "cx": 32, "cy": 24, "baseline": 0.1,
            "position": )"
      << camera_position << R"(, "look_at": [0, 0, 0]},
 "lights": )"
      << lights
      << R"(, "table": {"size": [0.5, 0.5], "texture": {"kind": "plain", "colour": "#806040"}},
 "objects": )"
      << (objects.empty() ? R"([{"model": {"name": "b", "shape": {"box": [0.1, 0.1, 0.1]},
            "mass": 1, "friction": 0.5, "texture": {"kind": "plain", "colour": "#ff0000"}},
            "position": [0, 0]}])"
                          : objects)
      << "}\n";
  return file;
}

TEST(Bounds, FarLightAndCameraAreNamedByTheirComponent) {
  const fs::path dir = testing::ScratchDir();
  const std::string e1 = ErrorOf([&] {
    LoadScene(SceneWith(
        dir, "[0.1, -0.5, 0.4]",
        R"([{"type": "point", "position": [0.3, -0.4, -9223372036854775808], "intensity": 1}])"));
  });
  EXPECT_NE(e1.find("lights[0].position[2]: must be in [-100, 100] m"), std::string::npos) << e1;
  const std::string e2 =
      ErrorOf([&] { LoadScene(SceneWith(dir, "[0.1, -0.5, -9223372036854775808]")); });
  EXPECT_NE(e2.find("camera.position[2]: must be in [-100, 100] m"), std::string::npos) << e2;
}

TEST(Bounds, HugeDirectionComponentsNormaliseWithoutOverflow) {
  const fs::path dir = testing::ScratchDir();
  const Scene s = LoadScene(SceneWith(
      dir, "[0.1, -0.5, 0.4]",
      R"([{"type": "directional", "direction": [1e308, -1e308, 1e300], "intensity": 1}])"));
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_TRUE(s.lights[0].direction.allFinite());
  EXPECT_NEAR(s.lights[0].direction.norm(), 1.0, 1e-12);
  EXPECT_NEAR(s.lights[0].direction.x(), std::sqrt(0.5), 1e-12);
}

TEST(Bounds, HugeNumberArrayIsNamedAndTooLargeFileRefused) {
  const fs::path dir = testing::ScratchDir();
  // Two million numbers (8 MB, under the 16 MB limit) where three are expected.
  std::string numbers = "[";
  numbers.reserve(8'000'010);
  for (int i = 0; i < 2'000'000; ++i) numbers += "0.5,";
  numbers += "0.5]";
  const fs::path file = SceneWith(dir, numbers);
  std::string e1;
  // Bound: the parsed array (2 million JSON values of 16 bytes, plus the file's text) under
  // 256 MB; measured 2026-12-18: see the printed figure.
  const testing::WorkCost cost =
      testing::MeasureWork([&] { e1 = ErrorOf([&] { LoadScene(file); }); });
  std::printf("2 million numbers: %.0f MB peak, %.2f s CPU\n", cost.peak_mb, cost.cpu_seconds);
  EXPECT_LT(cost.peak_mb, 256);
  EXPECT_LT(cost.cpu_seconds, 20);
  EXPECT_NE(e1.find("camera.position: expected 3 elements, got 2000001"), std::string::npos)
      << e1.substr(0, 300);
  // Above the limit the file is refused before parsing.
  std::string more = numbers.substr(0, numbers.size() - 1);
  while (more.size() < SceneLimits::kMaxJsonBytes) more += ",0.5";
  const std::string e2 = ErrorOf([&] { LoadScene(SceneWith(dir, more + "]")); });
  EXPECT_NE(e2.find("file is 16.0 MB, more than the 16.0 MB"), std::string::npos) << e2;
}

TEST(Bounds, TexturesBeyondTheBudgetFailBeforeBaking) {
  const fs::path dir = testing::ScratchDir();
  // Each 10 m x 10 m face bakes 2048 x 2048 texels; the eighth such box exceeds 2^26.
  std::string objects = "[";
  for (int i = 0; i < 9; ++i) {
    objects += std::string(i ? "," : "") +
               R"({"model": {"name": "b", "shape": {"box": [10, 10, 0.01]}, "mass": 1,
        "friction": 0.5, "texture": {"kind": "label", "seed": 1, "base": "#ffffff",
        "colours": ["#ff0000"]}}, "position": [0, 0]})";
  }
  objects += "]";
  const std::string e =
      ErrorOf([&] { LoadScene(SceneWith(dir, "[0.1, -0.5, 0.4]", "[]", objects)); });
  EXPECT_NE(e.find("objects[7].model.texture: the scene's textures need more than 67108864"),
            std::string::npos)
      << e;
}

TEST(MeshBounds, HeadersClaimingTenMillionTrianglesAreRefused) {
  const fs::path dir = testing::ScratchDir();
  // Binary STL: 80-byte header, count 10^7, one triangle of 50 bytes.
  std::string stl(80, '\0');
  const uint32_t n = 10'000'000;
  for (int k = 0; k < 4; ++k) stl += static_cast<char>(n >> (8 * k));
  stl += std::string(50, '\0');
  Write(dir / "claims.stl", stl);
  EXPECT_THROW(LoadMeshFile(dir / "claims.stl"), InputError);
  Write(dir / "claims.ply",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 10000000\nproperty list uchar int vertex_indices\n"
        "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_NE(ErrorOf([&] {
              LoadMeshFile(dir / "claims.ply");
            }).find("PLY header claims 3 vertices and 10000000 faces, more than"),
            std::string::npos);
  Write(dir / "claims.off", "OFF\n3 10000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_NE(ErrorOf([&] { LoadMeshFile(dir / "claims.off"); }).find("OFF header claims"),
            std::string::npos);
  // A binary PLY whose counts are within the bounds but beyond what the file holds.
  Write(dir / "short.ply",
        "ply\nformat binary_little_endian 1.0\nelement vertex 1000000\nproperty float x\n"
        "property float y\nproperty float z\nend_header\n" +
            std::string(12, '\0'));
  EXPECT_NE(ErrorOf([&] { LoadMeshFile(dir / "short.ply"); }).find("more than the file's"),
            std::string::npos);
}

TEST(MeshBounds, ATenMillionTriangleStlIsRefusedBeforeItIsRead) {
  const fs::path dir = testing::ScratchDir();
  // A real binary STL of 10^7 triangles (476.8 MB, written sparse: the triangles are zeros).
  const uint32_t n = 10'000'000;
  std::string head(80, '\0');
  for (int k = 0; k < 4; ++k) head += static_cast<char>(n >> (8 * k));
  Write(dir / "ten_million.stl", head);
  ASSERT_EQ(::truncate((dir / "ten_million.stl").c_str(), 84 + 50LL * n), 0);
  std::string e;
  // Bound: refused from the file's size, reading nothing: under 16 MB and 1 s of CPU.
  const testing::WorkCost cost =
      testing::MeasureWork([&] { e = ErrorOf([&] { LoadMeshFile(dir / "ten_million.stl"); }); });
  std::printf("10^7-triangle STL: %.1f MB peak, %.3f s CPU\n", cost.peak_mb, cost.cpu_seconds);
  EXPECT_NE(e.find("file is 476.8 MB, more than the 64.0 MB"), std::string::npos) << e;
  EXPECT_LT(cost.peak_mb, 16);
  EXPECT_LT(cost.cpu_seconds, 1);
}

TEST(MeshBounds, GltfAccessorsAndNodeTreesAreChecked) {
  const fs::path dir = testing::ScratchDir();
  const std::string head = R"({"asset": {"version": "2.0"}, "buffers": [{"byteLength": 36,
    "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}], )";
  // A sparse accessor without a buffer view: 3 * 10^7 zero indices from a few bytes.
  Write(dir / "sparse.gltf",
        head + R"("accessors": [{"bufferView": 0, "componentType": 5126, "count": 30000000,
        "type": "VEC3"}], "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]})");
  EXPECT_NE(ErrorOf([&] {
              LoadMeshFile(dir / "sparse.gltf");
            }).find("accessor 0 holds 30000000 elements"),
            std::string::npos);
  const std::string accessor =
      R"("accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}], )";
  Write(dir / "cycle.gltf", head + accessor +
                                R"("nodes": [{"children": [1]}, {"children": [0], "mesh": 0}],
        "scenes": [{"nodes": [0]}]})");
  EXPECT_NE(ErrorOf([&] { LoadMeshFile(dir / "cycle.gltf"); }).find("cycle"), std::string::npos);
  // 2^25 instances of one triangle through a chain of nodes that each name the next twice.
  std::string nodes = R"("nodes": [)";
  for (int i = 0; i < 25; ++i)
    nodes += "{\"children\": [" + std::to_string(i + 1) + ", " + std::to_string(i + 1) + "]}, ";
  nodes += R"({"mesh": 0}], "scenes": [{"nodes": [0]}]})";
  Write(dir / "instances.gltf", head + accessor + nodes);
  EXPECT_NE(ErrorOf([&] { LoadMeshFile(dir / "instances.gltf"); }).find("node instances"),
            std::string::npos);
}

TEST(MeshBounds, FileSizeTriangleCountAndFormatLimits) {
  const fs::path dir = testing::ScratchDir();
  Write(dir / "cube.obj", kCube);
  EXPECT_EQ(LoadMeshFile(dir / "cube.obj").at(0).mesh.triangles.size(), 12u);
  MeshLoadOptions small;
  small.max_file_bytes = 100;
  EXPECT_NE(ErrorOf([&] { LoadMeshFile(dir / "cube.obj", small); }).find("more than the 100"),
            std::string::npos);
  MeshLoadOptions few;
  few.max_triangles = 11;
  EXPECT_NE(
      ErrorOf([&] { LoadMeshFile(dir / "cube.obj", few); }).find(" and 12 triangles, more than"),
      std::string::npos);
  Write(dir / "cube.fbx", "Kaydara FBX Binary  \0");
  EXPECT_NE(ErrorOf([&] { LoadMeshFile(dir / "cube.fbx"); }).find("mesh format '.fbx' is not"),
            std::string::npos);
}

TEST(MeshBounds, MaterialLibraryThatIsAFifoOrDeviceDoesNotHang) {
  const fs::path dir = testing::ScratchDir();
  ASSERT_EQ(::mkfifo((dir / "pipe.mtl").c_str(), 0600), 0);
  for (const std::string lib : {"pipe.mtl", "/dev/zero"}) {
    SCOPED_TRACE(lib);
    Write(dir / "m.obj", "mtllib " + lib + "\nusemtl x\n" + kCube);
    // Loads (the library looks absent) instead of blocking on the FIFO or reading forever.
    EXPECT_EQ(LoadMeshFile(dir / "m.obj").at(0).mesh.triangles.size(), 12u);
  }
}

// Regression (libFuzzer, image target): a 211-byte TIFF whose two ImageLength tags disagree
// passed the size check (by the last, 13648 x 32 px) and went to the decoder, which reads the
// first (13648 x 65283): 20 s and 436 MB in the sanitizer build (fuzz_image on the input).
// Now a damaged header, refused before anything is decoded.
TEST(Bounds, TextureTiffWithTwoSizeTagsIsRefusedBeforeDecoding) {
  const fs::path file =
      testing::SourceDir() / "tests/data/malformed/images/tiff_duplicate_size_tags.tif";
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(bytes.size(), 211u);
  std::string e;
  const testing::WorkCost cost = testing::MeasureWork([&] {
    e = ErrorOf([&] { DecodeTextureImage(bytes, "model.json", "texture.file", "t.tif"); });
  });
  std::printf("texture TIFF with two size tags: %.1f MB peak, %.3f s CPU\n", cost.peak_mb,
              cost.cpu_seconds);
  EXPECT_NE(e.find("model.json: texture.file: image 't.tif' has a damaged TIFF header"),
            std::string::npos)
      << e;
  EXPECT_LT(cost.peak_mb, 16);
  EXPECT_LT(cost.cpu_seconds, 1);
}

}  // namespace
}  // namespace ecvgrasp
