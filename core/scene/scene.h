// SPDX-License-Identifier: MIT
// The in-memory scene: what the renderer draws and (later) what the simulator loads.
// Parsing and validation live in scene_loader.h; nothing here knows about JSON.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/geometry/camera.h"

namespace ecvgrasp {

// Indexed triangle mesh in an object's frame (metres). normals and uvs are per vertex and
// either empty or the same size as vertices; triangles are counter-clockwise seen from outside.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3f> normals;
  std::vector<Eigen::Vector2f> uvs;  // texture coordinates, (0,0) = top-left of the texture
  std::vector<Eigen::Vector3i> triangles;
  // Per-vertex albedo (linear RGB), empty or the same size as vertices: meshes with vertex
  // colours and no texture. Material::albedo then holds their mean.
  std::vector<Eigen::Vector3f> colours;
};

// Surface appearance. `texture` (CV_32FC3, linear RGB in [0,1], RGB channel order) multiplies
// nothing: when present it is the albedo; when empty, `albedo` is used everywhere.
struct Material {
  Eigen::Vector3f albedo{0.7f, 0.7f, 0.7f};  // linear RGB
  std::shared_ptr<const cv::Mat> texture;    // CV_32FC3 linear RGB, may be null
  float specular = 0.05f;                    // weight of a Blinn-Phong highlight, [0,1]
  float shininess = 40.0f;                   // Blinn-Phong exponent
};

struct MeshPart {
  TriangleMesh mesh;
  Material material;
};

// The exact shape as the scene describes it (kept for the simulator and for ground truth
// tests); `parts` of the SceneObject is its tessellation for rendering.
struct Shape {
  enum class Kind { kBox, kCylinder, kRevolution, kMesh };
  Kind kind = Kind::kBox;
  Eigen::Vector3d box_size{0.1, 0.1, 0.1};  // m, full extents along x, y, z (kBox)
  double radius = 0.03;                     // m (kCylinder)
  double height = 0.1;                      // m (kCylinder), along +z
  // (radius, z) pairs from bottom to top, m (kRevolution); the solid is closed by caps.
  std::vector<Eigen::Vector2d> profile;
  bool open_top = false;  // kRevolution: no top cap (cups)
  double wall = 0.0;      // m, kRevolution with open_top: wall thickness of the inside surface
  std::filesystem::path mesh_file;  // resolved path (kMesh)
  double scale = 1.0;               // applied to the mesh file's units (kMesh)
};

// Object frames: a box is centred at its centre (x, y, z in +-size/2); a cylinder has its axis
// along z, centred (z in +-height/2); a revolution solid has its axis along z with the
// profile's z as given; a mesh keeps the file's frame, times `scale`. Placement (the scene's
// position without z) puts the object's lowest point on the table, z = 0.
struct SceneObject {
  std::string name;
  std::filesystem::path model_file;  // the object model JSON it came from (may be empty)
  Shape shape;
  std::vector<MeshPart> parts;  // tessellation in the object frame
  Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
  double mass = 0.2;      // kg
  double friction = 0.5;  // Coulomb coefficient against rubber-like fingertips
};

struct Light {
  enum class Type { kPoint, kDirectional };
  Type type = Type::kPoint;
  Eigen::Vector3d position{0.3, -0.4, 1.2};  // m, world (kPoint)
  Eigen::Vector3d direction{0, 0, -1};       // unit, world, light travels along it (kDirectional)
  double intensity = 1.0;                    // irradiance scale; point lights fall off as
                                             // 1/r^2 relative to 1 m
  double radius = 0.02;                      // m, area-light radius for soft shadows (kPoint)
};

struct NoiseModel {
  double sigma = 1.5;      // 8-bit grey levels, additive Gaussian read noise
  double shot_gain = 0.0;  // extra variance per grey level (photon noise), levels
};

struct Table {
  Eigen::Vector2d size{1.2, 0.8};  // m, along world x and y, top face at z = 0, centred
  double thickness = 0.03;         // m
  double friction = 0.5;
  MeshPart part;  // top face tessellation in the world frame
};

struct Scene {
  std::string format = "ecvgrasp-scene/1";
  std::string name;
  std::string category;  // e.g. "single/standing", "double/touching"
  int seed = 0;
  std::filesystem::path file;  // the scene file
  std::filesystem::path root;  // folder that relative paths may not leave
  StereoRig rig;               // intrinsics, baseline, world_from_cam, table plane in cam
  NoiseModel noise;
  double ambient = 0.25;  // uniform ambient irradiance relative to a light of intensity 1
  Eigen::Vector3f background{0.35f, 0.35f, 0.37f};  // linear RGB where rays leave the scene
  std::vector<Light> lights;
  Table table;
  std::vector<SceneObject> objects;
};

// Ground-truth id of the scene's i-th object (counting from 0); 0 = nothing, 1 = table.
constexpr int kGroundTruthNothing = 0;
constexpr int kGroundTruthTable = 1;
inline int GroundTruthObjectId(int object_index) { return object_index + 2; }

}  // namespace ecvgrasp
