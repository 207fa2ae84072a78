// SPDX-License-Identifier: MIT
#include "render/embree/stereo_renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "core/common/errors.h"
#include "core/geometry/colour.h"
#include "render/embree/embree_handles.h"
#include "render/embree/sampling.h"

namespace ecvgrasp {

void RenderOptions::Check() const {
  if (samples_per_pixel < 1 || samples_per_pixel > 256) {
    throw InputError(
        "--set", "render.spp",
        "samples per pixel must be in [1, 256], got " + std::to_string(samples_per_pixel));
  }
  if (threads < 0) {
    throw InputError("--set", "render.threads",
                     "threads must be >= 0 (0 = all cores), got " + std::to_string(threads));
  }
  if (!(exposure > 0.0) || !std::isfinite(exposure)) {
    throw InputError("--set", "render.exposure",
                     "exposure must be a positive finite gain, got " + std::to_string(exposure));
  }
}

namespace {

using internal::EmbreeDevice;
using internal::EmbreeScene;
using internal::RandomStream;

constexpr int kLeftEye = 0;
constexpr int kRightEye = 1;

// A triangle mesh in the left camera frame with what shading and ground truth need.
struct CamMesh {
  std::vector<Eigen::Vector3f> vertices;  // m, left camera frame
  std::vector<Eigen::Vector3f> normals;   // unit, left camera frame; empty = flat shading
  std::vector<Eigen::Vector2f> uvs;       // empty = no texture coordinates
  std::vector<Eigen::Vector3i> triangles;
  const Material* material = nullptr;
  std::uint16_t gt_id = kGroundTruthNothing;
};

struct CamLight {
  bool is_point = true;
  Eigen::Vector3f position = Eigen::Vector3f::Zero();   // m, left camera frame (point)
  Eigen::Vector3f to_light = Eigen::Vector3f::UnitZ();  // unit, towards the light (directional)
  float intensity = 1.0f;
  float radius = 0.0f;  // m
};

// Where a ray hit, in the left camera frame, with normals facing the ray's origin.
struct SurfacePoint {
  Eigen::Vector3f position;
  Eigen::Vector3f geometric_normal;  // unit, faces the viewer
  Eigen::Vector3f shading_normal;    // unit, faces the viewer's side of the surface
  Eigen::Vector3f albedo;            // linear RGB
  const CamMesh* mesh = nullptr;
};

void ThrowMeshError(const Scene& scene, const std::string& field, const std::string& what) {
  throw InputError(scene.file.empty() ? std::string("scene") : scene.file.string(), field, what);
}

// Transforms one MeshPart into the left camera frame, validating what would otherwise read
// out of bounds.
CamMesh ToCameraFrame(const Scene& scene, const MeshPart& part,
                      const Eigen::Isometry3d& cam_from_part, std::uint16_t gt_id,
                      const std::string& field) {
  const TriangleMesh& mesh = part.mesh;
  CamMesh out;
  out.material = &part.material;
  out.gt_id = gt_id;
  const int n = static_cast<int>(mesh.vertices.size());
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.vertices.size()) {
    ThrowMeshError(scene, field + "/normals", "needs one normal per vertex or none");
  }
  if (!mesh.uvs.empty() && mesh.uvs.size() != mesh.vertices.size()) {
    ThrowMeshError(scene, field + "/uvs", "needs one texture coordinate per vertex or none");
  }
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if ((t.array() < 0).any() || (t.array() >= n).any()) {
      ThrowMeshError(scene, field + "/triangles", "vertex index out of range");
    }
  }
  const std::shared_ptr<const cv::Mat>& texture = part.material.texture;
  if (texture && !texture->empty() && texture->type() != CV_32FC3) {
    ThrowMeshError(scene, field + "/material/texture", "texture must be CV_32FC3 linear RGB");
  }
  if (texture && !texture->empty() && mesh.uvs.empty()) {
    ThrowMeshError(scene, field + "/uvs", "a textured mesh needs texture coordinates");
  }
  const Eigen::Matrix3d rotation = cam_from_part.linear();
  out.vertices.reserve(mesh.vertices.size());
  for (const Eigen::Vector3f& v : mesh.vertices) {
    out.vertices.push_back((cam_from_part * v.cast<double>()).cast<float>());
  }
  out.normals.reserve(mesh.normals.size());
  for (const Eigen::Vector3f& nv : mesh.normals) {
    const Eigen::Vector3d nc = rotation * nv.cast<double>();
    const double len = nc.norm();
    out.normals.push_back(len > 0 ? Eigen::Vector3f((nc / len).cast<float>())
                                  : Eigen::Vector3f::Zero());
  }
  out.uvs = mesh.uvs;
  out.triangles = mesh.triangles;
  return out;
}

// Linear [0, 1] -> 8-bit sRGB level as a float in [0, 255], through a table (a pow per channel
// per pixel would cost more than the ray tracing of a simple scene).
class SrgbEncoder {
 public:
  SrgbEncoder() {
    for (int i = 0; i <= kSize; ++i)
      table_[i] = 255.0f * LinearToSrgb(static_cast<float>(i) / kSize);
  }
  float operator()(float linear) const {
    if (!(linear > 0.0f)) return 0.0f;
    if (linear >= 1.0f) return 255.0f;
    const float x = linear * kSize;
    const int i = static_cast<int>(x);
    const float f = x - static_cast<float>(i);
    return table_[i] + f * (table_[i + 1] - table_[i]);
  }

 private:
  static constexpr int kSize = 8192;
  std::array<float, kSize + 1> table_{};
};

// Soft highlight roll-off like a camera's: linear up to `knee`, then an exponential shoulder
// that approaches 1, so bright specular spots do not clip into flat white areas.
float ToneShoulder(float x) {
  constexpr float kKnee = 0.8f;
  if (x <= kKnee) return x;
  constexpr float kRange = 1.0f - kKnee;
  return kKnee + kRange * (1.0f - std::exp(-(x - kKnee) / kRange));
}

// Bilinear lookup of a CV_32FC3 linear-RGB texture; (0,0) is the top-left corner of the
// top-left texel; coordinates outside [0,1] repeat the texture, sampling clamps at its border.
Eigen::Vector3f SampleTexture(const cv::Mat& texture, Eigen::Vector2f uv) {
  float u = uv.x(), v = uv.y();
  if (u < 0.0f || u > 1.0f) u -= std::floor(u);
  if (v < 0.0f || v > 1.0f) v -= std::floor(v);
  const int w = texture.cols, h = texture.rows;
  const float x = u * static_cast<float>(w) - 0.5f;
  const float y = v * static_cast<float>(h) - 0.5f;
  const float xf = std::floor(x), yf = std::floor(y);
  const float ax = x - xf, ay = y - yf;
  const int x0 = std::clamp(static_cast<int>(xf), 0, w - 1);
  const int x1 = std::clamp(static_cast<int>(xf) + 1, 0, w - 1);
  const int y0 = std::clamp(static_cast<int>(yf), 0, h - 1);
  const int y1 = std::clamp(static_cast<int>(yf) + 1, 0, h - 1);
  const float* r0 = texture.ptr<float>(y0);
  const float* r1 = texture.ptr<float>(y1);
  Eigen::Vector3f out;
  for (int ch = 0; ch < 3; ++ch) {
    const float top = r0[3 * x0 + ch] + ax * (r0[3 * x1 + ch] - r0[3 * x0 + ch]);
    const float bottom = r1[3 * x0 + ch] + ax * (r1[3 * x1 + ch] - r1[3 * x0 + ch]);
    out[ch] = top + ay * (bottom - top);
  }
  return out;
}

class Tracer {
 public:
  Tracer(const Scene& scene, const RenderOptions& options);

  // Renders one full row of both eyes and of the ground truth.
  void RenderRow(int row, StereoFrame& frame) const;

 private:
  bool Intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, RTCRayHit& hit) const;
  bool Occluded(const Eigen::Vector3f& origin, const Eigen::Vector3f& to_target, float tfar) const;
  SurfacePoint Evaluate(const RTCRayHit& hit, const Eigen::Vector3f& origin,
                        const Eigen::Vector3f& dir) const;
  Eigen::Vector3f Shade(const SurfacePoint& sp, const Eigen::Vector3f& eye, std::uint64_t pixel_key,
                        int sample) const;
  Eigen::Vector3f RenderPixel(int eye, int col, int row) const;
  void GroundTruthPixel(int col, int row, StereoFrame& frame) const;
  // Sub-pixel offset in [-0.5, 0.5)^2 of sample k of n (stratified, jittered).
  Eigen::Vector2f SampleOffset(std::uint64_t pixel_key, int k) const;

  const Scene& scene_;
  RenderOptions options_;
  PinholeCamera camera_;
  float baseline_;
  EmbreeDevice device_;
  EmbreeScene rtc_scene_;
  std::vector<CamMesh> meshes_;  // indexed by Embree geometry id
  std::vector<CamLight> lights_;
  int strata_side_ = 0;  // > 0 when spp is a perfect square: a side x side jittered grid
  SrgbEncoder srgb_;
};

Tracer::Tracer(const Scene& scene, const RenderOptions& options)
    : scene_(scene),
      options_(options),
      camera_(scene.rig.camera),
      baseline_(static_cast<float>(scene.rig.baseline)),
      rtc_scene_(device_) {
  if (!scene.rig.world_from_cam) {
    ThrowMeshError(scene, "camera", "rendering needs the camera pose (world_from_cam)");
  }
  if (camera_.width <= 0 || camera_.height <= 0 || !(camera_.fx > 0) || !(camera_.fy > 0)) {
    ThrowMeshError(scene, "camera", "image size and focal lengths must be positive");
  }
  const Eigen::Isometry3d cam_from_world = scene.rig.world_from_cam->inverse();

  std::vector<CamMesh> meshes;
  meshes.push_back(
      ToCameraFrame(scene, scene.table.part, cam_from_world, kGroundTruthTable, "table/part"));
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& object = scene.objects[i];
    const Eigen::Isometry3d cam_from_object = cam_from_world * object.world_from_object;
    for (size_t j = 0; j < object.parts.size(); ++j) {
      const std::string field = "objects/" + std::to_string(i) + "/parts/" + std::to_string(j);
      meshes.push_back(ToCameraFrame(
          scene, object.parts[j], cam_from_object,
          static_cast<std::uint16_t>(GroundTruthObjectId(static_cast<int>(i))), field));
    }
  }
  for (CamMesh& mesh : meshes) {
    if (mesh.triangles.empty()) continue;
    static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "packed vertices");
    static_assert(sizeof(Eigen::Vector3i) == 3 * sizeof(unsigned), "packed indices");
    const unsigned id = rtc_scene_.AddTriangles(
        mesh.vertices.front().data(), mesh.vertices.size(),
        reinterpret_cast<const unsigned*>(mesh.triangles.front().data()), mesh.triangles.size());
    if (id >= meshes_.size()) meshes_.resize(id + 1);
    meshes_[id] = std::move(mesh);
  }
  rtc_scene_.Commit();

  for (const Light& light : scene.lights) {
    CamLight l;
    l.is_point = light.type == Light::Type::kPoint;
    l.intensity = static_cast<float>(light.intensity);
    l.radius = static_cast<float>(std::max(0.0, light.radius));
    if (l.is_point) {
      l.position = (cam_from_world * light.position).cast<float>();
    } else {
      const Eigen::Vector3d d = cam_from_world.linear() * light.direction;
      l.to_light = (-d.normalized()).cast<float>();
    }
    lights_.push_back(l);
  }
  const int side = static_cast<int>(std::lround(std::sqrt(options.samples_per_pixel)));
  if (side * side == options.samples_per_pixel) strata_side_ = side;
}

bool Tracer::Intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
                       RTCRayHit& hit) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  hit.ray.org_x = origin.x();
  hit.ray.org_y = origin.y();
  hit.ray.org_z = origin.z();
  hit.ray.dir_x = dir.x();
  hit.ray.dir_y = dir.y();
  hit.ray.dir_z = dir.z();
  hit.ray.tnear = 0.0f;
  hit.ray.tfar = std::numeric_limits<float>::infinity();
  hit.ray.time = 0.0f;
  hit.ray.mask = 0xFFFFFFFFu;
  hit.ray.id = 0;
  hit.ray.flags = 0;
  hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  hit.hit.primID = RTC_INVALID_GEOMETRY_ID;
  hit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(rtc_scene_.get(), &context, &hit);
  return hit.hit.geomID != RTC_INVALID_GEOMETRY_ID;
}

bool Tracer::Occluded(const Eigen::Vector3f& origin, const Eigen::Vector3f& to_target,
                      float tfar) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray;
  ray.org_x = origin.x();
  ray.org_y = origin.y();
  ray.org_z = origin.z();
  ray.dir_x = to_target.x();
  ray.dir_y = to_target.y();
  ray.dir_z = to_target.z();
  ray.tnear = 0.0f;
  ray.tfar = tfar;
  ray.time = 0.0f;
  ray.mask = 0xFFFFFFFFu;
  ray.id = 0;
  ray.flags = 0;
  rtcOccluded1(rtc_scene_.get(), &context, &ray);
  // Embree sets tfar to -inf when something blocks the ray.
  return ray.tfar < 0.0f;
}

SurfacePoint Tracer::Evaluate(const RTCRayHit& hit, const Eigen::Vector3f& origin,
                              const Eigen::Vector3f& dir) const {
  const CamMesh& mesh = meshes_[hit.hit.geomID];
  const Eigen::Vector3i& tri = mesh.triangles[hit.hit.primID];
  const float b1 = hit.hit.u, b2 = hit.hit.v, b0 = 1.0f - b1 - b2;
  SurfacePoint sp;
  sp.mesh = &mesh;
  sp.position = origin + hit.ray.tfar * dir;

  const Eigen::Vector3f& v0 = mesh.vertices[tri[0]];
  const Eigen::Vector3f winding_normal =
      (mesh.vertices[tri[1]] - v0).cross(mesh.vertices[tri[2]] - v0).normalized();
  // Which side of the surface the viewer is on; shading normals follow the same flip.
  const float side = winding_normal.dot(dir) > 0.0f ? -1.0f : 1.0f;
  sp.geometric_normal = side * winding_normal;
  sp.shading_normal = sp.geometric_normal;
  if (!mesh.normals.empty()) {
    Eigen::Vector3f n =
        b0 * mesh.normals[tri[0]] + b1 * mesh.normals[tri[1]] + b2 * mesh.normals[tri[2]];
    // Normals from files may disagree with the winding; the winding decides the outside.
    if (n.dot(winding_normal) < 0.0f) n = -n;
    const float len = n.norm();
    if (len > 1e-6f) sp.shading_normal = side * (n / len);
  }

  const Material& material = *mesh.material;
  if (material.texture && !material.texture->empty()) {
    const Eigen::Vector2f uv =
        b0 * mesh.uvs[tri[0]] + b1 * mesh.uvs[tri[1]] + b2 * mesh.uvs[tri[2]];
    sp.albedo = SampleTexture(*material.texture, uv);
  } else {
    sp.albedo = material.albedo;
  }
  return sp;
}

Eigen::Vector3f Tracer::Shade(const SurfacePoint& sp, const Eigen::Vector3f& eye,
                              std::uint64_t pixel_key, int sample) const {
  Eigen::Vector3f radiance = sp.albedo * static_cast<float>(scene_.ambient);
  const Eigen::Vector3f to_eye = (eye - sp.position).normalized();
  const Material& material = *sp.mesh->material;
  // Shadow rays start slightly off the surface so they do not hit it again; 50 um plus a
  // relative part covers float rounding at table-top distances.
  const float offset = 5e-5f + 2e-5f * sp.position.norm();
  const Eigen::Vector3f shadow_origin = sp.position + offset * sp.geometric_normal;

  for (size_t li = 0; li < lights_.size(); ++li) {
    const CamLight& light = lights_[li];
    Eigen::Vector3f to_light;
    float irradiance;
    Eigen::Vector3f shadow_dir;
    float shadow_tfar;
    if (light.is_point) {
      const Eigen::Vector3f delta = light.position - sp.position;
      const float dist2 = delta.squaredNorm();
      to_light = delta / std::sqrt(dist2);
      irradiance = light.intensity / dist2;  // 1/r^2 relative to 1 m
      Eigen::Vector3f target = light.position;
      if (light.radius > 0.0f && options_.shadows) {
        // A point on the light's disc facing the surface: soft shadow edges.
        const Eigen::Vector3f a = to_light.unitOrthogonal();
        const Eigen::Vector3f b = to_light.cross(a);
        const std::uint64_t index = static_cast<std::uint64_t>(sample) * 64 + 2 * li;
        const float r =
            light.radius * std::sqrt(Uniform01(pixel_key, RandomStream::kLightDisc, index));
        const float phi =
            6.28318530717958647692f * Uniform01(pixel_key, RandomStream::kLightDisc, index + 1);
        target += r * (std::cos(phi) * a + std::sin(phi) * b);
      }
      shadow_dir = target - shadow_origin;
      shadow_tfar = 1.0f - 1e-4f;
    } else {
      to_light = light.to_light;
      irradiance = light.intensity;
      shadow_dir = to_light;
      shadow_tfar = std::numeric_limits<float>::infinity();
    }
    const float cos_geometric = sp.geometric_normal.dot(to_light);
    const float cos_shading = sp.shading_normal.dot(to_light);
    if (cos_geometric <= 0.0f || cos_shading <= 0.0f) continue;  // light behind the surface
    if (options_.shadows && Occluded(shadow_origin, shadow_dir, shadow_tfar)) continue;
    const float diffuse = irradiance * cos_shading;
    radiance += diffuse * sp.albedo;
    if (material.specular > 0.0f) {
      const Eigen::Vector3f half = (to_light + to_eye).normalized();
      const float cos_half = std::max(0.0f, sp.shading_normal.dot(half));
      const float highlight = material.specular * std::pow(cos_half, material.shininess) * diffuse;
      radiance += Eigen::Vector3f::Constant(highlight);
    }
  }
  return radiance;
}

Eigen::Vector2f Tracer::SampleOffset(std::uint64_t pixel_key, int k) const {
  const float jx = Uniform01(pixel_key, RandomStream::kPixelJitter, 2 * k);
  const float jy = Uniform01(pixel_key, RandomStream::kPixelJitter, 2 * k + 1);
  const int n = options_.samples_per_pixel;
  if (n == 1) return {jx - 0.5f, jy - 0.5f};
  if (strata_side_ > 0) {
    const float inv = 1.0f / static_cast<float>(strata_side_);
    return {(static_cast<float>(k % strata_side_) + jx) * inv - 0.5f,
            (static_cast<float>(k / strata_side_) + jy) * inv - 0.5f};
  }
  // N-rooks: one sample per column stratum and per row stratum; rows are the columns in an
  // order that depends on the pixel (a multiplicative permutation, n coprime steps).
  int step = 1 + static_cast<int>(Uniform01(pixel_key, RandomStream::kStrata, 0) * (n - 1));
  while (std::gcd(step, n) != 1) step = step % (n - 1) + 1;
  const int shift = static_cast<int>(Uniform01(pixel_key, RandomStream::kStrata, 1) * n);
  const int row_stratum = (k * step + shift) % n;
  const float inv = 1.0f / static_cast<float>(n);
  return {(static_cast<float>(k) + jx) * inv - 0.5f,
          (static_cast<float>(row_stratum) + jy) * inv - 0.5f};
}

Eigen::Vector3f Tracer::RenderPixel(int eye, int col, int row) const {
  const std::uint64_t pixel_index = static_cast<std::uint64_t>(row) * camera_.width + col;
  const std::uint64_t key = internal::PixelKey(scene_.seed, eye, pixel_index);
  const Eigen::Vector3f origin(eye == kRightEye ? baseline_ : 0.0f, 0.0f, 0.0f);
  const float inv_fx = static_cast<float>(1.0 / camera_.fx);
  const float inv_fy = static_cast<float>(1.0 / camera_.fy);
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  const int n = options_.samples_per_pixel;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2f offset = SampleOffset(key, k);
    // The right camera's image coordinates are those of its own pinhole at +baseline.
    const float u = static_cast<float>(col) + offset.x();
    const float v = static_cast<float>(row) + offset.y();
    const Eigen::Vector3f dir((u - static_cast<float>(camera_.cx)) * inv_fx,
                              (v - static_cast<float>(camera_.cy)) * inv_fy, 1.0f);
    RTCRayHit hit;
    if (!Intersect(origin, dir, hit)) {
      sum += scene_.background;
      continue;
    }
    sum += Shade(Evaluate(hit, origin, dir), origin, key, k);
  }
  return sum / static_cast<float>(n);
}

void Tracer::GroundTruthPixel(int col, int row, StereoFrame& frame) const {
  const Eigen::Vector3f origin = Eigen::Vector3f::Zero();
  // Double precision ray set-up: ground truth must hold to 0.1 mm.
  const Eigen::Vector3d dir_d = camera_.RayZ1(col, row);
  const Eigen::Vector3f dir = dir_d.cast<float>();
  RTCRayHit hit;
  float depth = 0.0f;
  std::uint16_t id = kGroundTruthNothing;
  cv::Vec3f normal(0, 0, 0);
  if (Intersect(origin, dir, hit)) {
    const SurfacePoint sp = Evaluate(hit, origin, dir);
    depth = hit.ray.tfar;  // the ray's direction has z = 1: t is the z-depth
    id = sp.mesh->gt_id;
    // The smooth normal where the mesh gives one and it faces the camera, else the face's.
    Eigen::Vector3f n = sp.shading_normal;
    if (n.dot(dir) >= 0.0f) n = sp.geometric_normal;
    normal = cv::Vec3f(n.x(), n.y(), n.z());
  }
  frame.gt.depth.at<float>(row, col) = depth;
  frame.gt.ids.at<std::uint16_t>(row, col) = id;
  frame.gt.normals.at<cv::Vec3f>(row, col) = normal;
}

void Tracer::RenderRow(int row, StereoFrame& frame) const {
  const float exposure = static_cast<float>(options_.exposure);
  const float sigma2 = static_cast<float>(scene_.noise.sigma * scene_.noise.sigma);
  const float shot_gain = static_cast<float>(std::max(0.0, scene_.noise.shot_gain));
  const bool noise = options_.noise && (sigma2 > 0.0f || shot_gain > 0.0f);
  for (int eye = kLeftEye; eye <= kRightEye; ++eye) {
    cv::Vec3b* out = (eye == kLeftEye ? frame.left : frame.right).ptr<cv::Vec3b>(row);
    for (int col = 0; col < camera_.width; ++col) {
      const Eigen::Vector3f linear = RenderPixel(eye, col, row);
      std::array<float, 3> level;
      for (int ch = 0; ch < 3; ++ch) level[ch] = srgb_(ToneShoulder(exposure * linear[ch]));
      if (noise) {
        const std::uint64_t pixel_index = static_cast<std::uint64_t>(row) * camera_.width + col;
        const std::uint64_t key = internal::PixelKey(scene_.seed, eye, pixel_index);
        std::array<float, 4> g;
        internal::StandardNormalPair(key, RandomStream::kSensorNoise, 0, g[0], g[1]);
        internal::StandardNormalPair(key, RandomStream::kSensorNoise, 1, g[2], g[3]);
        for (int ch = 0; ch < 3; ++ch) {
          level[ch] += std::sqrt(sigma2 + shot_gain * level[ch]) * g[ch];
        }
      }
      // RGB -> OpenCV's BGR order.
      for (int ch = 0; ch < 3; ++ch) {
        out[col][2 - ch] = static_cast<unsigned char>(std::clamp(std::lround(level[ch]), 0L, 255L));
      }
    }
  }
  for (int col = 0; col < camera_.width; ++col) GroundTruthPixel(col, row, frame);
}

}  // namespace

StereoFrame RenderStereo(const Scene& scene, const RenderOptions& options) {
  options.Check();
  Tracer tracer(scene, options);
  const PinholeCamera& camera = scene.rig.camera;
  StereoFrame frame;
  frame.left.create(camera.height, camera.width, CV_8UC3);
  frame.right.create(camera.height, camera.width, CV_8UC3);
  frame.gt.depth.create(camera.height, camera.width, CV_32FC1);
  frame.gt.ids.create(camera.height, camera.width, CV_16UC1);
  frame.gt.normals.create(camera.height, camera.width, CV_32FC3);

  frame.rig = scene.rig;
  // The table top is the world plane z = 0 with normal +z; in the left camera frame
  // n_cam = R_cam_from_world * e_z, and the plane passes through the world origin.
  const Eigen::Isometry3d cam_from_world = scene.rig.world_from_cam->inverse();
  const Eigen::Vector3d n_cam = cam_from_world.linear() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d origin_in_cam = cam_from_world.translation();
  frame.rig.table_plane_in_cam =
      Eigen::Vector4d(n_cam.x(), n_cam.y(), n_cam.z(), -n_cam.dot(origin_in_cam));

  const int concurrency = options.threads > 0 ? options.threads : tbb::task_arena::automatic;
  tbb::task_arena arena(concurrency);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, camera.height, 2),
                      [&](const tbb::blocked_range<int>& rows) {
                        for (int r = rows.begin(); r != rows.end(); ++r) tracer.RenderRow(r, frame);
                      });
  });
  return frame;
}

}  // namespace ecvgrasp
