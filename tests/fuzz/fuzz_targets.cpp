// SPDX-License-Identifier: MIT
#include "tests/fuzz/fuzz_targets.h"

#include <unistd.h>

#include <cstring>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "core/common/errors.h"
#include "core/grasp/grasp_file.h"
#include "core/io/calib_io.h"
#include "core/io/image_io.h"
#include "core/scene/mesh_loader.h"
#include "core/scene/scene_loader.h"
#include "core/scene/textures.h"
#include "core/sim/frames.h"

namespace ecvgrasp::fuzz {
namespace {
namespace fs = std::filesystem;

const fs::path kSource = ECVGRASP_SOURCE_DIR;

void Write(const fs::path& p, const uint8_t* data, size_t size) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `f`; InputError and WorkError are the reader's clean refusals, anything else escapes.
template <class F>
void Contract(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  } catch (const WorkError&) {
  }
}

// Symlinks every regular file of `from` (not recursing) into `to`, except JSON files when
// `skip_json`.
void LinkFiles(const fs::path& from, const fs::path& to, bool skip_json) {
  for (const auto& e : fs::directory_iterator(from)) {
    if (!e.is_regular_file()) continue;
    if (skip_json && e.path().extension() == ".json") continue;
    std::error_code ec;
    fs::create_symlink(e.path(), to / e.path().filename(), ec);
  }
}

// The scratch layout (W = FuzzWorkDir()):
//   W/objects -> scenes/objects         ("../objects/can.json" from a scene in W/s)
//   W/s/objects -> malformed/objects    ("objects/good_box.json" from a malformed scene)
//   W/s/scene.json                      the scene input
//   W/m/model.json                      the model input, beside links to the models' meshes
//   W/m/meshes/*, W/m/*.png             and textures
//   W/mesh.<ext>, W/calib.yml, W/image.tiff, W/grasps.json, W/trial.frames
fs::path MakeWorkDir() {
  const fs::path w = fs::temp_directory_path() / ("ecvgrasp-fuzz-" + std::to_string(::getpid()));
  fs::remove_all(w);
  fs::create_directories(w / "s");
  fs::create_directories(w / "m" / "meshes");
  fs::create_symlink(kSource / "scenes" / "objects", w / "objects");
  const fs::path malformed = kSource / "tests" / "data" / "malformed" / "objects";
  fs::create_symlink(malformed, w / "s" / "objects");
  LinkFiles(kSource / "scenes" / "objects" / "meshes", w / "m" / "meshes", true);
  LinkFiles(malformed / "meshes", w / "m" / "meshes", true);
  LinkFiles(malformed, w / "m", true);
  return w;
}

SceneLoadOptions SceneOptions() {
  SceneLoadOptions o;
  o.root = FuzzWorkDir();
  // Coarser than the defaults so one execution stays cheap; the readers' checks are the same.
  o.texels_per_metre = 200;
  o.max_texture_side = 128;
  o.round_segments = 16;
  return o;
}

// ---- seeds ----

std::vector<std::string> FilesIn(const fs::path& dir, const std::vector<std::string>& exts,
                                 int every = 1) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    for (const auto& x : exts) {
      if (e.path().extension() == x && e.path().filename() != "cases.json") {
        files.push_back(e.path());
      }
    }
  }
  std::sort(files.begin(), files.end());
  std::vector<std::string> out;
  for (size_t i = 0; i < files.size(); i += every) out.push_back(Slurp(files[i]));
  return out;
}

void Append(std::vector<std::string>& to, const std::vector<std::string>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

std::vector<std::string> SceneSeeds() {
  const fs::path malformed = kSource / "tests" / "data" / "malformed";
  std::vector<std::string> s = FilesIn(kSource / "scenes" / "demo", {".json"});
  Append(s, FilesIn(kSource / "scenes" / "bench", {".json"}, 32));
  Append(s, FilesIn(kSource / "scenes" / "objects", {".json"}));
  Append(s, FilesIn(malformed, {".json"}));
  Append(s, FilesIn(malformed / "objects", {".json"}));
  return s;
}

std::string Le32(uint32_t v) {
  std::string s(4, '\0');
  for (int k = 0; k < 4; ++k) s[k] = static_cast<char>(v >> (8 * k));
  return s;
}
std::string F32(float f) {
  uint32_t v;
  std::memcpy(&v, &f, 4);
  return Le32(v);
}

std::vector<std::string> MeshSeeds() {
  std::vector<std::string> s =
      FilesIn(kSource / "scenes" / "objects" / "meshes", {".obj", ".ply", ".stl", ".off"});
  Append(s, FilesIn(kSource / "tests" / "data" / "malformed" / "objects" / "meshes",
                    {".obj", ".ply", ".stl", ".off"}));
  const float v[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                         {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const int quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                           {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  const std::string header =
      "element vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 6\nproperty list uchar int vertex_indices\nend_header\n";
  // Binary PLY cube of quads (assimp triangulates them), little-endian.
  std::string ply = "ply\nformat binary_little_endian 1.0\n" + header;
  for (const auto& p : v) ply += F32(p[0]) + F32(p[1]) + F32(p[2]);
  for (const auto& q : quads) {
    ply += '\x04';
    for (int i : q) ply += Le32(static_cast<uint32_t>(i));
  }
  s.push_back(ply);
  // The same in ASCII, with a colour per vertex.
  std::string ascii =
      "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 6\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : v) {
    ascii += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) +
             " 200 100 50\n";
  }
  for (const auto& q : quads) {
    ascii += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) +
             " " + std::to_string(q[3]) + "\n";
  }
  s.push_back(ascii);
  // OFF cube.
  std::string off = "OFF\n8 6 0\n";
  for (const auto& p : v) {
    off += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
  }
  for (const auto& q : quads) {
    off += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) +
           " " + std::to_string(q[3]) + "\n";
  }
  s.push_back(off);
  // Binary STL, two triangles.
  std::string stl(80, '\0');
  stl += Le32(2);
  for (int t = 0; t < 2; ++t) {
    stl += F32(0) + F32(0) + F32(1);
    for (int k = 0; k < 3; ++k) {
      const auto& p = v[quads[0][t == 0 ? k : (k + 2) % 4]];
      stl += F32(p[0]) + F32(p[1]) + F32(p[2]);
    }
    stl += std::string(2, '\0');
  }
  s.push_back(stl);
  s.push_back(
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid t\n");
  // OBJ with normals, UVs and a polygon.
  s.push_back(
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
      "vt 0.5 1\nvn 0 0 1\nf 1/1/1 2/2/1 3/3/1 5/5/1 4/4/1\ng second\nf -1 -2 -3\n");
  // glTF with an embedded buffer (one triangle), and the same as GLB.
  const std::string gltf_json =
      R"({"asset": {"version": "2.0"}, "buffers": [{"byteLength": 36, )"
      R"("uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],)"
      R"( "bufferViews": [{"buffer": 0, "byteLength": 36}], "accessors": [{"bufferView": 0, )"
      R"("componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}],)"
      R"( "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}], "nodes": [{"mesh": 0,)"
      R"( "scale": [1, 1, 1]}], "scenes": [{"nodes": [0]}], "scene": 0})";
  s.push_back(gltf_json);
  std::string glb_json =
      R"({"asset": {"version": "2.0"}, "buffers": [{"byteLength": 36}], "bufferViews": [{)"
      R"("buffer": 0, "byteLength": 36}], "accessors": [{"bufferView": 0, "componentType": 5126,)"
      R"( "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}], "meshes": [{)"
      R"("primitives": [{"attributes": {"POSITION": 0}}]}], "nodes": [{"mesh": 0}], "scenes": [{)"
      R"("nodes": [0]}], "scene": 0})";
  while (glb_json.size() % 4) glb_json += ' ';
  std::string bin = F32(0) + F32(0) + F32(0) + F32(1) + F32(0) + F32(0) + F32(0) + F32(1) + F32(0);
  const uint32_t total = 12 + 8 + glb_json.size() + 8 + bin.size();
  s.push_back("glTF" + Le32(2) + Le32(total) + Le32(glb_json.size()) + "JSON" + glb_json +
              Le32(bin.size()) + std::string("BIN\0", 4) + bin);
  return s;
}

std::vector<std::string> CalibrationSeeds() {
  StereoRig rig;
  rig.camera.width = 640;
  rig.camera.height = 480;
  rig.camera.fx = rig.camera.fy = 550;
  rig.camera.cx = 320;
  rig.camera.cy = 240;
  rig.baseline = 0.12;
  rig.doffs = 3;
  Eigen::Isometry3d w = Eigen::Isometry3d::Identity();
  w.translation() << 0.1, -0.5, 0.4;
  rig.world_from_cam = w;
  rig.table_plane_in_cam = Eigen::Vector4d(0, -0.6, -0.8, 0.5);
  const fs::path file = FuzzWorkDir() / "seed_calib.yml";
  WriteCalibration(file, rig);
  std::vector<std::string> s = {Slurp(file)};
  rig.world_from_cam.reset();
  rig.table_plane_in_cam.reset();
  WriteCalibration(file, rig);
  s.push_back(Slurp(file));
  s.push_back(
      "cam0=[3997.684 0 1176.728; 0 3997.684 1011.728; 0 0 1]\n"
      "cam1=[3997.684 0 1307.839; 0 3997.684 1011.728; 0 0 1]\n"
      "doffs=131.111\nbaseline=193.001\nwidth=2964\nheight=1988\nndisp=280\nisint=0\n"
      "vmin=31\nvmax=257\ndyavg=0.918\ndymax=1.516\n");
  // An unrectified pair, OpenCV stereoCalibrate's names.
  const char* m = "!!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n";
  const char* d = "!!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n";
  s.push_back(std::string("%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\nM1: ") + m +
              "   data: [ 550., 0., 320., 0., 550., 240., 0., 0., 1. ]\nD1: " + d +
              "   data: [ 0.01, 0., 0., 0., 0. ]\nM2: " + m +
              "   data: [ 550., 0., 320., 0., 550., 240., 0., 0., 1. ]\nD2: " + d +
              "   data: [ 0., 0., 0., 0., 0. ]\nR: " + m +
              "   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]\nT: !!opencv-matrix\n"
              "   rows: 3\n   cols: 1\n   dt: d\n   data: [ -0.12, 0., 0. ]\n");
  return s;
}

std::string Encoded(const char* ext, const cv::Mat& image) {
  std::vector<uchar> bytes;
  cv::imencode(ext, image, bytes);
  return std::string(bytes.begin(), bytes.end());
}

std::vector<std::string> ImageSeeds() {
  std::vector<std::string> s =
      FilesIn(kSource / "tests" / "data" / "malformed" / "objects", {".png"});
  cv::Mat colour(6, 8, CV_8UC3);
  cv::randu(colour, 0, 255);
  cv::Mat grey(5, 7, CV_8UC1, cv::Scalar(90));
  cv::Mat deep(4, 4, CV_16UC1, cv::Scalar(40000));
  for (const char* ext : {".png", ".jpg", ".bmp", ".ppm", ".tiff"})
    s.push_back(Encoded(ext, colour));
  s.push_back(Encoded(".png", grey));
  s.push_back(Encoded(".pgm", grey));
  s.push_back(Encoded(".png", deep));
  cv::Mat f(4, 5, CV_32FC3, cv::Scalar(0.5f, 1.5f, -2.f));
  const fs::path file = FuzzWorkDir() / "seed.tiff";
  WriteFloatTiff(file, f);
  s.push_back(Slurp(file));
  WriteFloatTiff(file, cv::Mat(3, 3, CV_32FC1, cv::Scalar(7.f)));
  s.push_back(Slurp(file));
  return s;
}

std::vector<std::string> GraspSeeds() {
  std::vector<std::string> s = FilesIn(kSource / "tests" / "data" / "sim", {".json"});
  s.erase(std::remove_if(s.begin(), s.end(),
                         [](const std::string& t) {
                           return t.find("ecvgrasp-grasps/1") == std::string::npos;
                         }),
          s.end());
  GraspFile g;
  g.frame = "camera";
  GraspRecord r;
  r.id = 7;
  r.type = "s3EGA1";
  r.fingers = 3;
  r.frame_from_hand.translation() << 0.01, 0.02, 0.5;
  r.preshape = JointVector::Zero();
  GraspRecordContact c;
  c.point << 0, 0, 0.5;
  c.normal << 0, 0, 1;
  c.region_axis = Eigen::Vector3d::UnitX();
  c.region_half_length = 0.01;
  r.contacts = {c, c};
  r.quality = {{"reachable", false}, {"score", 0.5}};
  r.source = {{"planner", "fuzz"}};
  g.grasps = {r};
  s.push_back(GraspFileToJson(g).dump(1));
  return s;
}

std::vector<std::string> FramesSeeds() {
  TrialFrames t;
  t.frame_rate = 30;
  t.joint_count = 7;
  t.body_names = {"palm", "finger1", "object:0:box"};
  for (int k = 0; k < 3; ++k) {
    Frame f;
    f.time = k / 30.0f;
    f.phase = static_cast<TrialPhase>(k);
    f.joints.assign(7, 0.1f * k);
    f.poses.resize(3);
    f.poses[2].position.z() = 0.01f * k;
    t.frames.push_back(f);
  }
  std::vector<std::string> s = {EncodeTrialFrames(t)};
  t.frames.clear();
  s.push_back(EncodeTrialFrames(t));
  return s;
}

// ---- the mesh extension from the content ----

const char* MeshExtension(const uint8_t* data, size_t size) {
  const std::string head(reinterpret_cast<const char*>(data), std::min<size_t>(size, 84));
  if (head.rfind("ply", 0) == 0) return ".ply";
  if (head.rfind("OFF", 0) == 0 || head.rfind("COFF", 0) == 0 || head.rfind("NOFF", 0) == 0) {
    return ".off";
  }
  if (head.rfind("glTF", 0) == 0) return ".glb";
  const size_t first = head.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && head[first] == '{') return ".gltf";
  if (head.rfind("solid", 0) == 0) return ".stl";
  if (head.find('\0') != std::string::npos) return ".stl";
  return ".obj";
}

}  // namespace

fs::path FuzzWorkDir() {
  // Never destroyed (reachable to the end), so the exit handler that removes the folder can
  // still read it.
  static const fs::path* dir = [] {
    const fs::path* w = new fs::path(MakeWorkDir());
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(FuzzWorkDir(), ec);
    });
    return w;
  }();
  return *dir;
}

void FuzzScene(const uint8_t* data, size_t size) {
  static const SceneLoadOptions options = SceneOptions();
  const fs::path scene = FuzzWorkDir() / "s" / "scene.json";
  Write(scene, data, size);
  Contract([&] { LoadScene(scene, options); });
  const fs::path model = FuzzWorkDir() / "m" / "model.json";
  Write(model, data, size);
  Contract([&] { LoadObjectModel(model, options); });
}

void FuzzMesh(const uint8_t* data, size_t size) {
  const fs::path mesh = FuzzWorkDir() / (std::string("mesh") + MeshExtension(data, size));
  Write(mesh, data, size);
  MeshLoadOptions options;
  options.paths.root = FuzzWorkDir();
  Contract([&] { LoadMeshFile(mesh, options); });
}

void FuzzCalibration(const uint8_t* data, size_t size) {
  const fs::path calib = FuzzWorkDir() / "calib.yml";
  Write(calib, data, size);
  Contract([&] { ReadCalibration(calib); });
}

void FuzzImage(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  Contract([&] { DecodeImage(bytes, cv::IMREAD_COLOR, "fuzz", "image", "image"); });
  Contract([&] { DecodeImage(bytes, cv::IMREAD_UNCHANGED, "fuzz", "image", "image"); });
  Contract([&] { DecodeTextureImage(bytes, "fuzz", "texture.file", "image"); });
  if (size >= 4 && (bytes.rfind("II", 0) == 0 || bytes.rfind("MM", 0) == 0)) {
    const fs::path tiff = FuzzWorkDir() / "image.tiff";
    Write(tiff, data, size);
    Contract([&] { ReadFloatTiff(tiff); });
  }
}

void FuzzGraspFile(const uint8_t* data, size_t size) {
  const fs::path file = FuzzWorkDir() / "grasps.json";
  Write(file, data, size);
  Contract([&] { ReadGraspFile(file); });
}

void FuzzTrialFrames(const uint8_t* data, size_t size) {
  const fs::path file = FuzzWorkDir() / "trial.frames";
  Write(file, data, size);
  Contract([&] { ReadTrialFrames(file); });
}

const std::vector<FuzzTarget>& Targets() {
  static const std::vector<FuzzTarget> targets = {
      {"scene", FuzzScene, SceneSeeds, "scene.dict"},
      {"mesh", FuzzMesh, MeshSeeds, "mesh.dict"},
      {"calibration", FuzzCalibration, CalibrationSeeds, "calibration.dict"},
      {"image", FuzzImage, ImageSeeds, "image.dict"},
      {"grasp_file", FuzzGraspFile, GraspSeeds, "grasp_file.dict"},
      {"trial_frames", FuzzTrialFrames, FramesSeeds, "trial_frames.dict"},
  };
  return targets;
}

const FuzzTarget* FindTarget(const std::string& name) {
  for (const auto& t : Targets()) {
    if (name == t.name) return &t;
  }
  return nullptr;
}

}  // namespace ecvgrasp::fuzz
