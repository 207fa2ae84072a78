// SPDX-License-Identifier: MIT
#include "tests/texture/texture_scenes.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>

#include "core/geometry/pose.h"
#include "render/embree/stereo_renderer.h"
#include "tests/render/render_test_scenes.h"

namespace ecvgrasp::testing {

namespace {

constexpr double kTexelsPerMetre = 1500;

// Smooth random brightness field in [1 - a, 1 + a]: two octaves of bilinear value noise.
cv::Mat ValueNoise(cv::Size size, double cell_texels, double amplitude, std::mt19937& rng) {
  cv::Mat acc(size, CV_32F, cv::Scalar(0));
  double weight = 1.0, total = 0;
  for (int octave = 0; octave < 2; ++octave) {
    const double cell = std::max(1.0, cell_texels / (1 << octave));
    cv::Mat lattice(std::max(2, static_cast<int>(size.height / cell) + 2),
                    std::max(2, static_cast<int>(size.width / cell) + 2), CV_32F);
    std::uniform_real_distribution<float> u(-1.f, 1.f);
    for (int r = 0; r < lattice.rows; ++r) {
      for (int c = 0; c < lattice.cols; ++c) lattice.at<float>(r, c) = u(rng);
    }
    cv::Mat up;
    cv::resize(
        lattice, up,
        cv::Size(static_cast<int>(lattice.cols * cell), static_cast<int>(lattice.rows * cell)), 0,
        0, cv::INTER_LINEAR);
    acc += weight * up(cv::Rect(0, 0, size.width, size.height));
    total += weight;
    weight *= 0.6;
  }
  cv::Mat out;
  acc.convertTo(out, CV_32F, amplitude / total, 1.0);
  return out;
}

cv::Mat Modulate(const cv::Mat& rgb, const cv::Mat& gain) {
  cv::Mat g3;
  cv::merge(std::vector<cv::Mat>{gain, gain, gain}, g3);
  cv::Mat out = rgb.mul(g3);
  cv::min(out, 1.0, out);
  return out;
}

cv::Scalar Rgb(const Eigen::Vector3f& c) { return cv::Scalar(c.x(), c.y(), c.z()); }

// A printed-label-like face: paper colour, blocks and stripes of accent colours, rows of
// text-like marks, and fine print noise everywhere (as real print and board have).
std::shared_ptr<const cv::Mat> LabelTexture(const Eigen::Vector2d& size_m, int seed) {
  std::mt19937 rng(static_cast<unsigned>(seed) * 7919u + 17u);
  const std::vector<Eigen::Vector3f> palette = {{0.60f, 0.05f, 0.04f}, {0.03f, 0.10f, 0.50f},
                                                {0.05f, 0.35f, 0.08f}, {0.70f, 0.50f, 0.04f},
                                                {0.45f, 0.10f, 0.35f}, {0.02f, 0.25f, 0.40f}};
  const cv::Size size(std::max(8, static_cast<int>(size_m.x() * kTexelsPerMetre)),
                      std::max(8, static_cast<int>(size_m.y() * kTexelsPerMetre)));
  std::uniform_real_distribution<double> u01(0, 1);
  const Eigen::Vector3f paper(0.75f, 0.72f, 0.62f);
  cv::Mat tex(size, CV_32FC3, Rgb(paper));
  const int blocks = 2 + static_cast<int>(u01(rng) * 2);
  for (int b = 0; b < blocks; ++b) {
    const int w = static_cast<int>(size.width * (0.3 + 0.4 * u01(rng)));
    const int h = static_cast<int>(size.height * (0.2 + 0.3 * u01(rng)));
    const int x = static_cast<int>((size.width - w) * u01(rng));
    const int y = static_cast<int>((size.height - h) * u01(rng));
    cv::rectangle(tex, cv::Rect(x, y, w, h), Rgb(palette[rng() % palette.size()]), cv::FILLED);
  }
  const int stripe_y = static_cast<int>(size.height * u01(rng));
  cv::rectangle(tex, cv::Rect(0, stripe_y, size.width, std::max(3, size.height / 14)),
                Rgb(palette[rng() % palette.size()]), cv::FILLED);
  // Text-like marks: rows of small dark bars (~1.5 x 3 mm).
  const int mark_w = static_cast<int>(0.0025 * kTexelsPerMetre);
  const int mark_h = static_cast<int>(0.0035 * kTexelsPerMetre);
  const int row0 = static_cast<int>(size.height * u01(rng) * 0.6);
  for (int row = 0; row < 3; ++row) {
    const int y = row0 + row * 2 * mark_h;
    for (int x = mark_w; x + mark_w < size.width * 0.7; x += 2 * mark_w) {
      if (u01(rng) < 0.3) continue;
      cv::rectangle(tex, cv::Rect(x, y, mark_w, mark_h), cv::Scalar(0.03, 0.03, 0.035), cv::FILLED);
    }
  }
  return std::make_shared<const cv::Mat>(
      Modulate(tex, ValueNoise(size, 0.002 * kTexelsPerMetre, 0.25, rng)));
}

std::shared_ptr<const cv::Mat> WoodTexture(const Eigen::Vector2d& size_m, int seed) {
  std::mt19937 rng(static_cast<unsigned>(seed) * 104729u + 3u);
  const cv::Size size(static_cast<int>(size_m.x() * kTexelsPerMetre),
                      static_cast<int>(size_m.y() * kTexelsPerMetre));
  const cv::Mat warp = ValueNoise(size, 0.03 * kTexelsPerMetre, 1.0, rng);
  const cv::Mat grain = ValueNoise(size, 0.0025 * kTexelsPerMetre, 0.3, rng);
  cv::Mat tex(size, CV_32FC3);
  const Eigen::Vector3f light(0.55f, 0.33f, 0.16f), dark(0.25f, 0.12f, 0.05f);
  const double ring = 0.008 * kTexelsPerMetre;
  for (int r = 0; r < size.height; ++r) {
    for (int c = 0; c < size.width; ++c) {
      const double s = 0.5 + 0.5 * std::sin(2 * M_PI * (r + 6.0 * warp.at<float>(r, c)) / ring);
      const Eigen::Vector3f col =
          (light + static_cast<float>(s) * (dark - light)) * grain.at<float>(r, c);
      tex.at<cv::Vec3f>(r, c) = cv::Vec3f(col.x(), col.y(), col.z());
    }
  }
  return std::make_shared<const cv::Mat>(tex);
}

// Quad centred at c spanned by half-axes a, b (outward normal a x b), texture [0,1]^2 with
// u along a and v along -b.
void AddQuad(TriangleMesh& m, const Eigen::Vector3f& c, const Eigen::Vector3f& a,
             const Eigen::Vector3f& b) {
  const int base = static_cast<int>(m.vertices.size());
  const Eigen::Vector3f n = a.cross(b).normalized();
  m.vertices.insert(m.vertices.end(), {c - a - b, c + a - b, c + a + b, c - a + b});
  m.normals.insert(m.normals.end(), {n, n, n, n});
  m.uvs.insert(m.uvs.end(), {{0, 1}, {1, 1}, {1, 0}, {0, 0}});
  m.triangles.emplace_back(base, base + 1, base + 2);
  m.triangles.emplace_back(base, base + 2, base + 3);
}

Material LabelMaterial(const Eigen::Vector2d& size_m, int seed) {
  Material mat;
  mat.texture = LabelTexture(size_m, seed);
  mat.specular = 0.03f;
  return mat;
}

Eigen::Isometry3d Place(double x, double y, double z, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = RotationFromRpy(0, 0, yaw);
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

}  // namespace

StereoRig TextureTestRig(int width, int height, const Eigen::Vector3d& eye,
                         const Eigen::Vector3d& target) {
  StereoRig rig = MakeRig(width, height, eye, target);
  rig.table_plane_in_cam = TablePlaneInCam(*rig.world_from_cam);
  return rig;
}

Scene TextureTestTable(int width, int height, int seed) {
  Scene scene;
  scene.name = "texture-test";
  scene.seed = seed;
  scene.rig = TextureTestRig(width, height, {0.0, -0.45, 0.42}, {0.0, 0.0, 0.04});
  scene.noise.sigma = 1.5;
  Light light;
  light.position = {0.3, -0.4, 1.2};
  light.intensity = 1.6;
  scene.lights.push_back(light);
  scene.table.size = {1.2, 0.8};
  TriangleMesh top;
  AddQuad(top, Eigen::Vector3f::Zero(), {0.6f, 0, 0}, {0, 0.4f, 0});
  scene.table.part.mesh = top;
  scene.table.part.material.texture = WoodTexture({1.2, 0.8}, seed);
  scene.table.part.material.specular = 0.02f;
  return scene;
}

int AddLabelBox(Scene& scene, const Eigen::Vector3d& size, double x, double y, double yaw,
                int seed) {
  SceneObject obj;
  obj.name = "box" + std::to_string(scene.objects.size());
  obj.shape.kind = Shape::Kind::kBox;
  obj.shape.box_size = size;
  const Eigen::Vector3f h = (0.5 * size).cast<float>();
  const Eigen::Vector3f X = Eigen::Vector3f::UnitX(), Y = Eigen::Vector3f::UnitY(),
                        Z = Eigen::Vector3f::UnitZ();
  struct Face {
    Eigen::Vector3f c, a, b;
  };
  const Face faces[6] = {{h.x() * X, h.y() * Y, h.z() * Z},  {-h.x() * X, -h.y() * Y, h.z() * Z},
                         {h.y() * Y, -h.x() * X, h.z() * Z}, {-h.y() * Y, h.x() * X, h.z() * Z},
                         {h.z() * Z, h.x() * X, h.y() * Y},  {-h.z() * Z, h.x() * X, -h.y() * Y}};
  for (int f = 0; f < 6; ++f) {
    MeshPart part;
    AddQuad(part.mesh, faces[f].c, faces[f].a, faces[f].b);
    part.material = LabelMaterial({2 * faces[f].a.norm(), 2 * faces[f].b.norm()}, seed * 10 + f);
    obj.parts.push_back(std::move(part));
  }
  obj.world_from_object = Place(x, y, 0.5 * size.z(), yaw);
  scene.objects.push_back(std::move(obj));
  return static_cast<int>(scene.objects.size()) - 1;
}

int AddLabelCan(Scene& scene, double radius, double height, double x, double y, int seed) {
  SceneObject obj;
  obj.name = "can" + std::to_string(scene.objects.size());
  obj.shape.kind = Shape::Kind::kCylinder;
  obj.shape.radius = radius;
  obj.shape.height = height;
  const int segments = 96;
  const float r = static_cast<float>(radius), hz = static_cast<float>(0.5 * height);
  MeshPart side;
  for (int i = 0; i <= segments; ++i) {
    const float a = static_cast<float>(2 * M_PI * i / segments);
    const Eigen::Vector3f n(std::cos(a), std::sin(a), 0);
    side.mesh.vertices.push_back(r * n - hz * Eigen::Vector3f::UnitZ());
    side.mesh.vertices.push_back(r * n + hz * Eigen::Vector3f::UnitZ());
    side.mesh.normals.insert(side.mesh.normals.end(), {n, n});
    const float u = static_cast<float>(i) / segments;
    side.mesh.uvs.insert(side.mesh.uvs.end(), {{u, 1}, {u, 0}});
    if (i < segments) {
      const int p = 2 * i;
      side.mesh.triangles.emplace_back(p, p + 2, p + 3);
      side.mesh.triangles.emplace_back(p, p + 3, p + 1);
    }
  }
  side.material = LabelMaterial({2 * M_PI * radius, height}, seed * 10);
  obj.parts.push_back(std::move(side));
  for (int cap = 0; cap < 2; ++cap) {
    MeshPart part;
    const float z = cap == 0 ? hz : -hz;
    const Eigen::Vector3f n = (cap == 0 ? 1.f : -1.f) * Eigen::Vector3f::UnitZ();
    part.mesh.vertices.push_back({0, 0, z});
    part.mesh.normals.push_back(n);
    part.mesh.uvs.push_back({0.5f, 0.5f});
    for (int i = 0; i <= segments; ++i) {
      const float a = static_cast<float>(2 * M_PI * i / segments);
      part.mesh.vertices.push_back({r * std::cos(a), r * std::sin(a), z});
      part.mesh.normals.push_back(n);
      part.mesh.uvs.push_back({0.5f + 0.5f * std::cos(a), 0.5f - 0.5f * std::sin(a)});
      if (i < segments) {
        if (cap == 0) {
          part.mesh.triangles.emplace_back(0, i + 1, i + 2);
        } else {
          part.mesh.triangles.emplace_back(0, i + 2, i + 1);
        }
      }
    }
    part.material = LabelMaterial({2 * radius, 2 * radius}, seed * 10 + 1 + cap);
    obj.parts.push_back(std::move(part));
  }
  obj.world_from_object = Place(x, y, 0.5 * height, 0);
  scene.objects.push_back(std::move(obj));
  return static_cast<int>(scene.objects.size()) - 1;
}

int AddLabelFold(Scene& scene, double angle_deg, double width, double height, double x, double y,
                 int seed) {
  SceneObject obj;
  obj.name = "fold" + std::to_string(scene.objects.size());
  obj.shape.kind = Shape::Kind::kMesh;
  const float half = static_cast<float>(0.5 * angle_deg * M_PI / 180);
  const float w = static_cast<float>(0.5 * width), h = static_cast<float>(0.5 * height);
  const Eigen::Vector3f up = h * Eigen::Vector3f::UnitZ();
  // In-plane horizontal directions away from the ridge: face 1 to the left, face 2 to the right.
  const Eigen::Vector3f d1(-std::cos(half), std::sin(half), 0),
      d2(std::cos(half), std::sin(half), 0);
  MeshPart left, right;
  AddQuad(left.mesh, w * d1 + up, -w * d1, up);  // outward normal (-sin, -cos, 0)
  AddQuad(right.mesh, w * d2 + up, w * d2, up);  // outward normal (sin, -cos, 0)
  left.material = LabelMaterial({width, height}, seed * 10);
  right.material = LabelMaterial({width, height}, seed * 10 + 1);
  obj.parts.push_back(std::move(left));
  obj.parts.push_back(std::move(right));
  obj.world_from_object = Place(x, y, 0, 0);
  scene.objects.push_back(std::move(obj));
  return static_cast<int>(scene.objects.size()) - 1;
}

Scene MakeTextureScene(const std::string& name, int width, int height) {
  Scene scene = TextureTestTable(width, height, 3);
  scene.name = name;
  if (name == "standing_box") {
    AddLabelBox(scene, {0.09, 0.065, 0.13}, 0.0, 0.02, 0.5, 1);
  } else if (name == "can") {
    AddLabelCan(scene, 0.034, 0.115, 0.0, 0.02, 2);
  } else if (name == "lying_box") {
    AddLabelBox(scene, {0.17, 0.09, 0.05}, 0.0, 0.02, -0.3, 3);
  } else if (name == "touching") {
    scene.rig = TextureTestRig(width, height, {0.10, -0.45, 0.42}, {0.0, 0.0, 0.04});
    AddLabelBox(scene, {0.07, 0.07, 0.15}, -0.035, 0.03, 0.0, 4);
    AddLabelBox(scene, {0.07, 0.07, 0.075}, 0.035, 0.0, 0.0, 5);
  } else if (name == "demo") {
    scene.rig = TextureTestRig(width, height, {0.0, -0.5, 0.45}, {0.0, 0.02, 0.04});
    AddLabelBox(scene, {0.09, 0.065, 0.13}, -0.12, 0.05, 0.5, 1);
    AddLabelCan(scene, 0.034, 0.115, 0.02, 0.08, 2);
    AddLabelBox(scene, {0.17, 0.09, 0.05}, 0.08, -0.06, -0.3, 3);
  } else {
    throw std::invalid_argument("unknown texture test scene " + name);
  }
  return scene;
}

StereoFrame RenderTextureScene(const Scene& scene) { return RenderStereo(scene, RenderOptions{}); }

bool GroundTruthPoint(const GroundTruth& gt, const StereoRig& rig, double u, double v,
                      Eigen::Vector3d& p_in_cam) {
  const int c0 = static_cast<int>(std::floor(u)), r0 = static_cast<int>(std::floor(v));
  if (c0 < 0 || r0 < 0 || c0 + 1 >= gt.depth.cols || r0 + 1 >= gt.depth.rows) return false;
  const int id = gt.ids.at<std::uint16_t>(r0, c0);
  bool same = id != 0;
  for (int dr = 0; dr < 2; ++dr) {
    for (int dc = 0; dc < 2; ++dc) same = same && gt.ids.at<std::uint16_t>(r0 + dr, c0 + dc) == id;
  }
  double z = 0;
  if (same) {
    const double fu = u - c0, fv = v - r0;
    z = (1 - fv) * ((1 - fu) * gt.depth.at<float>(r0, c0) + fu * gt.depth.at<float>(r0, c0 + 1)) +
        fv * ((1 - fu) * gt.depth.at<float>(r0 + 1, c0) + fu * gt.depth.at<float>(r0 + 1, c0 + 1));
  } else {
    z = gt.depth.at<float>(static_cast<int>(std::lround(v)), static_cast<int>(std::lround(u)));
  }
  if (!(z > 0)) return false;
  p_in_cam = rig.camera.RayZ1(u, v) * z;
  return true;
}

FaceLabels LabelPlanarFaces(const GroundTruth& gt, double max_angle_deg) {
  FaceLabels out;
  out.labels = cv::Mat(gt.ids.size(), CV_32S, cv::Scalar(0));
  out.face_id.push_back(0);
  out.face_normal.push_back(Eigen::Vector3d::Zero());
  out.face_pixels.push_back(0);
  const double cos_max = std::cos(max_angle_deg * M_PI / 180.0);
  auto normal_at = [&](int r, int c) {
    const cv::Vec3f n = gt.normals.at<cv::Vec3f>(r, c);
    return Eigen::Vector3d(n[0], n[1], n[2]);
  };
  std::vector<cv::Point> stack;
  for (int r = 0; r < gt.ids.rows; ++r) {
    for (int c = 0; c < gt.ids.cols; ++c) {
      const int id = gt.ids.at<std::uint16_t>(r, c);
      if (id == 0 || out.labels.at<int>(r, c) != 0) continue;
      const int label = static_cast<int>(out.face_id.size());
      const Eigen::Vector3d seed = normal_at(r, c);
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      int count = 0;
      stack.assign(1, cv::Point(c, r));
      out.labels.at<int>(r, c) = label;
      while (!stack.empty()) {
        const cv::Point p = stack.back();
        stack.pop_back();
        sum += normal_at(p.y, p.x);
        ++count;
        const cv::Point nb[4] = {{p.x + 1, p.y}, {p.x - 1, p.y}, {p.x, p.y + 1}, {p.x, p.y - 1}};
        for (const cv::Point& q : nb) {
          if (q.x < 0 || q.y < 0 || q.x >= gt.ids.cols || q.y >= gt.ids.rows) continue;
          if (out.labels.at<int>(q.y, q.x) != 0 || gt.ids.at<std::uint16_t>(q.y, q.x) != id)
            continue;
          if (normal_at(q.y, q.x).dot(seed) < cos_max) continue;
          out.labels.at<int>(q.y, q.x) = label;
          stack.push_back(q);
        }
      }
      out.face_id.push_back(id);
      out.face_normal.push_back(sum.normalized());
      out.face_pixels.push_back(count);
    }
  }
  return out;
}

}  // namespace ecvgrasp::testing
