// SPDX-License-Identifier: MIT
#include "tests/render/render_test_scenes.h"

#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/geometry/pose.h"

namespace ecvgrasp::testing {

namespace {

// Appends a quad (corners counter-clockwise seen from outside) with a flat normal.
void AddQuad(TriangleMesh& mesh, const Eigen::Vector3f& p00, const Eigen::Vector3f& p10,
             const Eigen::Vector3f& p11, const Eigen::Vector3f& p01, float uv_repeat = 1.0f) {
  const int base = static_cast<int>(mesh.vertices.size());
  const Eigen::Vector3f normal = (p10 - p00).cross(p01 - p00).normalized();
  // p00 is the texture's bottom-left: uv (0, 1); p01 its top-left: uv (0, 0).
  mesh.vertices.insert(mesh.vertices.end(), {p00, p10, p11, p01});
  mesh.normals.insert(mesh.normals.end(), {normal, normal, normal, normal});
  mesh.uvs.insert(mesh.uvs.end(),
                  {Eigen::Vector2f(0, uv_repeat), Eigen::Vector2f(uv_repeat, uv_repeat),
                   Eigen::Vector2f(uv_repeat, 0), Eigen::Vector2f(0, 0)});
  mesh.triangles.emplace_back(base, base + 1, base + 2);
  mesh.triangles.emplace_back(base, base + 2, base + 3);
}

}  // namespace

TriangleMesh MakeRectangle(double sx, double sy, double uv_repeat) {
  const float hx = static_cast<float>(sx / 2), hy = static_cast<float>(sy / 2);
  TriangleMesh mesh;
  AddQuad(mesh, {-hx, -hy, 0}, {hx, -hy, 0}, {hx, hy, 0}, {-hx, hy, 0},
          static_cast<float>(uv_repeat));
  return mesh;
}

TriangleMesh MakeBox(const Eigen::Vector3d& size) {
  const Eigen::Vector3f h = (size / 2).cast<float>();
  const float x = h.x(), y = h.y(), z = h.z();
  TriangleMesh mesh;
  AddQuad(mesh, {-x, -y, -z}, {x, -y, -z}, {x, -y, z}, {-x, -y, z});  // -y
  AddQuad(mesh, {x, -y, -z}, {x, y, -z}, {x, y, z}, {x, -y, z});      // +x
  AddQuad(mesh, {x, y, -z}, {-x, y, -z}, {-x, y, z}, {x, y, z});      // +y
  AddQuad(mesh, {-x, y, -z}, {-x, -y, -z}, {-x, -y, z}, {-x, y, z});  // -x
  AddQuad(mesh, {-x, -y, z}, {x, -y, z}, {x, y, z}, {-x, y, z});      // +z
  AddQuad(mesh, {-x, y, -z}, {x, y, -z}, {x, -y, -z}, {-x, -y, -z});  // -z
  return mesh;
}

TriangleMesh MakeCylinder(double radius, double height, int segments) {
  TriangleMesh mesh;
  const float r = static_cast<float>(radius), hz = static_cast<float>(height / 2);
  for (int i = 0; i <= segments; ++i) {
    const double a = 2 * M_PI * i / segments;
    const Eigen::Vector3f n(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)), 0);
    const float u = static_cast<float>(i) / static_cast<float>(segments);
    mesh.vertices.emplace_back(r * n.x(), r * n.y(), -hz);
    mesh.vertices.emplace_back(r * n.x(), r * n.y(), hz);
    mesh.normals.insert(mesh.normals.end(), {n, n});
    mesh.uvs.emplace_back(u, 1.0f);
    mesh.uvs.emplace_back(u, 0.0f);
  }
  for (int i = 0; i < segments; ++i) {
    const int a = 2 * i, b = 2 * i + 2;
    mesh.triangles.emplace_back(a, b, b + 1);
    mesh.triangles.emplace_back(a, b + 1, a + 1);
  }
  // Caps: a centre vertex and a ring each, flat normals.
  for (const float sz : {-1.0f, 1.0f}) {
    const int centre = static_cast<int>(mesh.vertices.size());
    const Eigen::Vector3f n(0, 0, sz);
    mesh.vertices.emplace_back(0, 0, sz * hz);
    mesh.normals.push_back(n);
    mesh.uvs.emplace_back(0.5f, 0.5f);
    for (int i = 0; i < segments; ++i) {
      const double a = 2 * M_PI * i / segments;
      const float c = static_cast<float>(std::cos(a)), s = static_cast<float>(std::sin(a));
      mesh.vertices.emplace_back(r * c, r * s, sz * hz);
      mesh.normals.push_back(n);
      mesh.uvs.emplace_back(0.5f + 0.5f * c, 0.5f - 0.5f * s);
    }
    for (int i = 0; i < segments; ++i) {
      const int p = centre + 1 + i, q = centre + 1 + (i + 1) % segments;
      if (sz > 0) {
        mesh.triangles.emplace_back(centre, p, q);
      } else {
        mesh.triangles.emplace_back(centre, q, p);
      }
    }
  }
  return mesh;
}

std::shared_ptr<const cv::Mat> CheckerTexture(int size_px, int squares, const Eigen::Vector3f& a,
                                              const Eigen::Vector3f& b) {
  auto texture = std::make_shared<cv::Mat>(size_px, size_px, CV_32FC3);
  for (int r = 0; r < size_px; ++r) {
    for (int c = 0; c < size_px; ++c) {
      const bool odd = ((r * squares / size_px) + (c * squares / size_px)) % 2 == 1;
      const Eigen::Vector3f& colour = odd ? b : a;
      texture->at<cv::Vec3f>(r, c) = cv::Vec3f(colour.x(), colour.y(), colour.z());
    }
  }
  return texture;
}

std::shared_ptr<const cv::Mat> NoiseTexture(int size_px, int cell_px, const Eigen::Vector3f& mean,
                                            float amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
  cv::Mat value(size_px, size_px, CV_32FC3, cv::Scalar::all(0));
  float weight = 1.0f, total = 0.0f;
  for (int cell = cell_px; cell >= 2; cell /= 2) {
    const int n = size_px / cell + 2;
    std::vector<Eigen::Vector3f> lattice(n * n);
    for (Eigen::Vector3f& l : lattice) {
      // Mostly a brightness change with a little colour, like printed or natural surfaces.
      const float grey = uniform(rng);
      l = Eigen::Vector3f(grey + 0.3f * uniform(rng), grey + 0.3f * uniform(rng),
                          grey + 0.3f * uniform(rng));
    }
    for (int r = 0; r < size_px; ++r) {
      const float fy = static_cast<float>(r) / cell;
      const int y0 = static_cast<int>(fy);
      const float ay = fy - y0;
      for (int c = 0; c < size_px; ++c) {
        const float fx = static_cast<float>(c) / cell;
        const int x0 = static_cast<int>(fx);
        const float ax = fx - x0;
        const Eigen::Vector3f v =
            (1 - ay) * ((1 - ax) * lattice[y0 * n + x0] + ax * lattice[y0 * n + x0 + 1]) +
            ay * ((1 - ax) * lattice[(y0 + 1) * n + x0] + ax * lattice[(y0 + 1) * n + x0 + 1]);
        value.at<cv::Vec3f>(r, c) += cv::Vec3f(weight * v.x(), weight * v.y(), weight * v.z());
      }
    }
    total += weight;
    weight *= 0.5f;
  }
  auto texture = std::make_shared<cv::Mat>(size_px, size_px, CV_32FC3);
  for (int r = 0; r < size_px; ++r) {
    for (int c = 0; c < size_px; ++c) {
      const cv::Vec3f v = value.at<cv::Vec3f>(r, c) / total;
      cv::Vec3f out;
      for (int ch = 0; ch < 3; ++ch) {
        out[ch] = std::max(0.0f, mean[ch] * (1.0f + amplitude * v[ch]));
      }
      texture->at<cv::Vec3f>(r, c) = out;
    }
  }
  return texture;
}

std::shared_ptr<const cv::Mat> WoodTexture(int width_px, int height_px, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> phase(0.0f, 6.2831853f);
  const float p1 = phase(rng), p2 = phase(rng), p3 = phase(rng);
  auto texture = std::make_shared<cv::Mat>(height_px, width_px, CV_32FC3);
  const Eigen::Vector3f light(0.42f, 0.24f, 0.11f), dark(0.17f, 0.08f, 0.03f);
  for (int r = 0; r < height_px; ++r) {
    for (int c = 0; c < width_px; ++c) {
      const float x = static_cast<float>(c) / width_px, y = static_cast<float>(r) / height_px;
      // Rings across y, wobbling slowly along the grain (x), plus fine grain streaks.
      const float ring =
          y * 60.0f + 1.5f * std::sin(6.0f * x + p1) + 0.6f * std::sin(17.0f * x + p2);
      const float t = 0.5f + 0.5f * std::sin(6.2831853f * ring);
      const float grain = 0.5f + 0.5f * std::sin(900.0f * y + 3.0f * std::sin(40.0f * x + p3));
      const float mix = std::clamp(0.65f * t * t + 0.2f * grain, 0.0f, 1.0f);
      const Eigen::Vector3f colour = light + mix * (dark - light);
      texture->at<cv::Vec3f>(r, c) = cv::Vec3f(colour.x(), colour.y(), colour.z());
    }
  }
  return texture;
}

StereoRig MakeRig(int width, int height, const Eigen::Vector3d& eye,
                  const Eigen::Vector3d& target) {
  StereoRig rig;
  const double scale = width / 1280.0;
  rig.camera.width = width;
  rig.camera.height = height;
  rig.camera.fx = rig.camera.fy = 1100.0 * scale;
  rig.camera.cx = (width - 1) / 2.0;
  rig.camera.cy = (height - 1) / 2.0;
  rig.baseline = 0.12;
  rig.world_from_cam = LookAt(eye, target);
  return rig;
}

Scene MakeTableScene(const StereoRig& rig, const Material& table_material,
                     const Eigen::Vector2d& table_size) {
  Scene scene;
  scene.name = "test-table";
  scene.seed = 7;
  scene.rig = rig;
  scene.table.size = table_size;
  scene.table.part.mesh = MakeRectangle(table_size.x(), table_size.y());
  scene.table.part.material = table_material;
  Light light;
  light.position = {0.35, -0.3, 1.1};
  light.intensity = 1.0;
  light.radius = 0.02;
  scene.lights.push_back(light);
  return scene;
}

int AddObject(Scene& scene, const std::string& name, TriangleMesh mesh, const Material& material,
              const Eigen::Isometry3d& world_from_object) {
  SceneObject object;
  object.name = name;
  object.parts.push_back(MeshPart{std::move(mesh), material});
  object.world_from_object = world_from_object;
  scene.objects.push_back(std::move(object));
  return static_cast<int>(scene.objects.size()) - 1;
}

Scene MakeDemoLikeScene(int width, int height) {
  const StereoRig rig = MakeRig(width, height, {0.05, -0.55, 0.5}, {0.0, 0.02, 0.04});
  Material wood;
  wood.texture = WoodTexture(2400, 1600, 3);
  wood.specular = 0.08f;
  Scene scene = MakeTableScene(rig, wood);
  scene.name = "demo-like";
  scene.seed = 11;
  scene.noise.sigma = 1.5;
  scene.noise.shot_gain = 0.02;

  Material label_a;
  label_a.texture = NoiseTexture(512, 64, {0.55f, 0.25f, 0.12f}, 0.8f, 5);
  label_a.specular = 0.1f;
  Material label_b;
  label_b.texture = CheckerTexture(512, 8, {0.75f, 0.72f, 0.6f}, {0.05f, 0.12f, 0.35f});
  Material can;
  can.texture = NoiseTexture(512, 32, {0.6f, 0.6f, 0.62f}, 0.6f, 9);
  can.specular = 0.3f;
  can.shininess = 60.0f;

  const Eigen::Vector3d box_a(0.16, 0.10, 0.22), box_b(0.12, 0.12, 0.08);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translate(Eigen::Vector3d(-0.12, 0.05, box_a.z() / 2));
  pose.rotate(Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitZ()));
  AddObject(scene, "box_a", MakeBox(box_a), label_a, pose);
  pose.setIdentity();
  pose.translate(Eigen::Vector3d(0.1, 0.08, box_b.z() / 2));
  pose.rotate(Eigen::AngleAxisd(-0.5, Eigen::Vector3d::UnitZ()));
  AddObject(scene, "box_b", MakeBox(box_b), label_b, pose);
  pose.setIdentity();
  pose.translate(Eigen::Vector3d(0.04, -0.1, 0.06));
  AddObject(scene, "can", MakeCylinder(0.033, 0.12, 64), can, pose);
  return scene;
}

}  // namespace ecvgrasp::testing
