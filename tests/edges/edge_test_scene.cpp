// SPDX-License-Identifier: MIT
#include "tests/edges/edge_test_scene.h"

#include <cmath>
#include <memory>

#include "core/geometry/plane.h"
#include "core/geometry/pose.h"
#include "core/scene/shapes.h"
#include "core/scene/textures.h"

namespace ecvgrasp::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;

SceneObject Box(const std::string& name, const Eigen::Vector3d& size, const Eigen::Vector2d& xy,
                double yaw_deg, const Eigen::Vector3f& top, const Eigen::Vector3f& side_a,
                const Eigen::Vector3f& side_b) {
  SceneObject o;
  o.name = name;
  o.shape.kind = Shape::Kind::kBox;
  o.shape.box_size = size;
  for (const ShapePart& sp : TessellateBox(size)) {
    MeshPart part;
    part.mesh = sp.mesh;
    if (sp.name == "+z" || sp.name == "-z") {
      part.material.albedo = top;
    } else if (sp.name == "+x" || sp.name == "-x") {
      part.material.albedo = side_a;
    } else {
      part.material.albedo = side_b;
    }
    o.parts.push_back(std::move(part));
  }
  o.world_from_object = Eigen::Translation3d(xy.x(), xy.y(), size.z() / 2) *
                        Eigen::AngleAxisd(yaw_deg * kPi / 180, Eigen::Vector3d::UnitZ());
  return o;
}

}  // namespace

Scene EdgeTestScene(int width, int height) {
  Scene s;
  s.name = "edge-test";
  s.category = "double/apart";
  s.seed = 7;
  const double f = 1100.0 * width / 1280.0;
  s.rig.camera = PinholeCamera{width, height, f, f, width / 2.0, height / 2.0};
  s.rig.baseline = 0.12;
  const Eigen::Isometry3d world_from_cam =
      LookAt(Eigen::Vector3d(0.02, -0.42, 0.47), Eigen::Vector3d(0.0, 0.02, 0.05));
  s.rig.world_from_cam = world_from_cam;
  const Eigen::Isometry3d cam_from_world = world_from_cam.inverse();
  s.rig.table_plane_in_cam = PlaneFromPointNormal(
      cam_from_world * Eigen::Vector3d::Zero(), cam_from_world.linear() * Eigen::Vector3d::UnitZ());
  s.noise.sigma = 1.5;
  // Key light above and behind the objects: their shadows fall towards the camera, onto the
  // table in front, so the far top edges are seen against plain table in both views.
  Light key;
  key.position = Eigen::Vector3d(0.15, 0.45, 1.1);
  s.lights.push_back(key);
  Light fill;
  fill.position = Eigen::Vector3d(-0.5, -0.6, 0.9);
  fill.intensity = 0.5;
  s.lights.push_back(fill);

  // Table: a quad at z = 0 with a faint noise texture, like a matte table top.
  s.table.size = {1.2, 0.8};
  TriangleMesh& m = s.table.part.mesh;
  const float hx = 0.6f, hy = 0.4f;
  m.vertices = {{-hx, -hy, 0}, {hx, -hy, 0}, {hx, hy, 0}, {-hx, hy, 0}};
  m.normals.assign(4, Eigen::Vector3f::UnitZ());
  m.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  TextureSpec table_tex;
  table_tex.kind = TextureSpec::Kind::kNoise;
  table_tex.seed = 3;
  table_tex.colour = Eigen::Vector3f(0.32f, 0.30f, 0.27f);
  table_tex.amplitude = 0.12;
  table_tex.feature_size = 0.01;
  s.table.part.material.texture =
      std::make_shared<const cv::Mat>(BakeTexture(table_tex, s.table.size, 800, 1024));
  s.table.part.material.albedo = table_tex.colour;

  s.objects.push_back(Box("box-a", {0.10, 0.07, 0.12}, {-0.075, 0.04}, 40, {0.75, 0.55, 0.08},
                          {0.55, 0.08, 0.06}, {0.12, 0.35, 0.10}));
  s.objects.push_back(Box("box-b", {0.08, 0.08, 0.09}, {0.09, 0.0}, -35, {0.08, 0.18, 0.60},
                          {0.60, 0.60, 0.58}, {0.45, 0.20, 0.45}));
  return s;
}

}  // namespace ecvgrasp::testing
