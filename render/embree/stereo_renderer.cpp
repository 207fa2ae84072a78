// SPDX-License-Identifier: MIT
#include "render/embree/stereo_renderer.h"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <xmmintrin.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/common/errors.h"
#include "core/geometry/colour.h"
#include "core/scene/scene_limits.h"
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

// A CV_32FC3 texture as raw rows: the inner loop must not call into OpenCV per lookup.
struct TextureView {
  const unsigned char* data = nullptr;  // row 0; null = no texture
  size_t step = 0;                      // bytes per row
  int width = 0, height = 0;
};

// A triangle mesh in the left camera frame with what shading and ground truth need.
struct CamMesh {
  std::vector<Eigen::Vector3f> vertices;  // m, left camera frame
  std::vector<Eigen::Vector3f> normals;   // unit, left camera frame; empty = flat shading
  std::vector<Eigen::Vector2f> uvs;       // empty = no texture coordinates
  std::vector<Eigen::Vector3f> colours;   // per-vertex linear RGB albedo; empty = material's
  std::vector<Eigen::Vector3i> triangles;
  std::vector<Eigen::Vector3f> face_normals;  // unit, from the winding (counter-clockwise)
  std::vector<char> smooth;  // per triangle: its vertex normals differ from the face normal
  const Material* material = nullptr;
  TextureView texture;  // the material's texture, if any
  std::uint16_t gt_id = kGroundTruthNothing;
  // Blinn-Phong highlights below 1e-4 of the diffuse term are skipped: cos(half) at which
  // cos^shininess falls below it.
  float highlight_cutoff = 0.0f;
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

// Every ray origin and direction handed to Embree stays within this many metres (or units of
// direction) per component. Embree asserts on rays beyond 1.8e18 (FLT_LARGE) and aborts the
// process; the scene loader's bounds (100 m) keep real scenes far inside, and these checks make
// a Scene built any other way fail with an error instead.
constexpr double kMaxRayComponent = 1e6;

bool Bounded(const Eigen::Vector3d& v) {
  return v.allFinite() && v.cwiseAbs().maxCoeff() <= kMaxRayComponent;
}

// What the ray set-up reads from the scene besides the meshes: camera, rig, lights, ambient.
void CheckDrawable(const Scene& scene) {
  if (!scene.rig.world_from_cam) {
    ThrowMeshError(scene, "camera", "rendering needs the camera pose (world_from_cam)");
  }
  const PinholeCamera& cam = scene.rig.camera;
  if (cam.width <= 0 || cam.height <= 0 || !(cam.fx > 0) || !(cam.fy > 0)) {
    ThrowMeshError(scene, "camera", "image size and focal lengths must be positive");
  }
  if (static_cast<long long>(cam.width) * cam.height > SceneLimits::kMaxImagePixels) {
    ThrowMeshError(scene, "camera",
                   fmt::format("{} x {} px is more than {} pixels", cam.width, cam.height,
                               SceneLimits::kMaxImagePixels));
  }
  // Directions through the image's corners (one pixel beyond, for sub-pixel jitter).
  for (const double u : {-1.0, static_cast<double>(cam.width)}) {
    for (const double v : {-1.0, static_cast<double>(cam.height)}) {
      if (!Bounded(cam.RayZ1(u, v))) {
        ThrowMeshError(scene, "camera",
                       "focal lengths and principal point give no finite viewing rays");
      }
    }
  }
  const Eigen::Isometry3d& world_from_cam = *scene.rig.world_from_cam;
  const Eigen::Matrix3d r = world_from_cam.linear();
  if (!world_from_cam.matrix().allFinite() || !Bounded(world_from_cam.translation()) ||
      !(r.transpose() * r - Eigen::Matrix3d::Identity()).isZero(1e-6)) {
    ThrowMeshError(scene, "camera",
                   "world_from_cam is not a finite rigid transform within 1e6 m of the origin");
  }
  if (!std::isfinite(scene.rig.baseline) || !(scene.rig.baseline > 0) ||
      scene.rig.baseline > kMaxRayComponent) {
    ThrowMeshError(scene, "camera/baseline", "must be a finite length > 0");
  }
  if (!std::isfinite(scene.ambient) || scene.ambient < 0 || !scene.background.allFinite()) {
    ThrowMeshError(scene, "ambient", "ambient and background must be finite and >= 0");
  }
  const Eigen::Isometry3d cam_from_world = world_from_cam.inverse();
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& light = scene.lights[i];
    const std::string field = "lights/" + std::to_string(i);
    if (!std::isfinite(light.intensity) || light.intensity < 0) {
      ThrowMeshError(scene, field + "/intensity", "must be finite and >= 0");
    }
    if (light.type == Light::Type::kPoint) {
      if (!Bounded(cam_from_world * light.position)) {
        ThrowMeshError(scene, field + "/position", "must be finite, within 1e6 m of the camera");
      }
      if (!std::isfinite(light.radius) || light.radius > kMaxRayComponent) {
        ThrowMeshError(scene, field + "/radius", "must be a finite length");
      }
    } else {
      const double largest = light.direction.cwiseAbs().maxCoeff();
      if (!light.direction.allFinite() || !(largest > 0)) {
        ThrowMeshError(scene, field + "/direction", "must be finite and non-zero");
      }
    }
  }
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
  if (!mesh.colours.empty() && mesh.colours.size() != mesh.vertices.size()) {
    ThrowMeshError(scene, field + "/colours", "needs one colour per vertex or none");
  }
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if ((t.array() < 0).any() || (t.array() >= n).any()) {
      ThrowMeshError(scene, field + "/triangles", "vertex index out of range");
    }
  }
  // Non-finite attributes would turn into NaN shading (and float-to-int casts of NaN).
  const auto all_finite = [](const auto& values) {
    return std::all_of(values.begin(), values.end(), [](const auto& x) { return x.allFinite(); });
  };
  if (!all_finite(mesh.normals)) ThrowMeshError(scene, field + "/normals", "not finite");
  if (!all_finite(mesh.uvs)) ThrowMeshError(scene, field + "/uvs", "not finite");
  if (!all_finite(mesh.colours)) ThrowMeshError(scene, field + "/colours", "not finite");
  if (!part.material.albedo.allFinite() || !std::isfinite(part.material.specular) ||
      !std::isfinite(part.material.shininess)) {
    ThrowMeshError(scene, field + "/material", "albedo, specular and shininess must be finite");
  }
  const std::shared_ptr<const cv::Mat>& texture = part.material.texture;
  if (texture && !texture->empty() && texture->type() != CV_32FC3) {
    ThrowMeshError(scene, field + "/material/texture", "texture must be CV_32FC3 linear RGB");
  }
  if (texture && !texture->empty() && mesh.uvs.empty()) {
    ThrowMeshError(scene, field + "/uvs", "a textured mesh needs texture coordinates");
  }
  if (texture && !texture->empty()) {
    out.texture = TextureView{texture->data, texture->step[0], texture->cols, texture->rows};
  }
  const Eigen::Matrix3d rotation = cam_from_part.linear();
  out.vertices.reserve(mesh.vertices.size());
  for (const Eigen::Vector3f& v : mesh.vertices) {
    const Eigen::Vector3d v_in_cam = cam_from_part * v.cast<double>();
    // Shadow rays start at surface points: vertices bound them.
    if (!Bounded(v_in_cam)) {
      ThrowMeshError(scene, field + "/vertices", "not finite or beyond 1e6 m of the camera");
    }
    out.vertices.push_back(v_in_cam.cast<float>());
  }
  out.normals.reserve(mesh.normals.size());
  for (const Eigen::Vector3f& nv : mesh.normals) {
    const Eigen::Vector3d nc = rotation * nv.cast<double>();
    const double len = nc.norm();
    out.normals.push_back(len > 0 ? Eigen::Vector3f((nc / len).cast<float>())
                                  : Eigen::Vector3f::Zero());
  }
  out.uvs = mesh.uvs;
  out.colours = mesh.colours;
  out.triangles = mesh.triangles;
  out.face_normals.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : out.triangles) {
    const Eigen::Vector3f& v0 = out.vertices[t[0]];
    const Eigen::Vector3f n = (out.vertices[t[1]] - v0).cross(out.vertices[t[2]] - v0);
    const float len = n.norm();
    // Degenerate triangles are never hit; any unit vector keeps the arithmetic finite.
    out.face_normals.push_back(len > 0.0f ? Eigen::Vector3f(n / len) : Eigen::Vector3f::UnitZ());
  }
  out.smooth.reserve(out.triangles.size());
  for (size_t t = 0; t < out.triangles.size(); ++t) {
    bool smooth = false;
    for (int k = 0; k < 3 && !out.normals.empty(); ++k) {
      // Flat faces (a box's, a table's) skip the interpolation; orientation does not matter.
      smooth |= std::abs(out.normals[out.triangles[t][k]].dot(out.face_normals[t])) < 1.0f - 1e-6f;
    }
    out.smooth.push_back(smooth);
  }
  const float shininess = std::max(1.0f, part.material.shininess);
  out.highlight_cutoff = std::pow(1e-4f, 1.0f / shininess);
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
Eigen::Vector3f SampleTexture(const TextureView& texture, Eigen::Vector2f uv) {
  float u = uv.x(), v = uv.y();
  if (u < 0.0f || u > 1.0f) u -= std::floor(u);
  if (v < 0.0f || v > 1.0f) v -= std::floor(v);
  const int w = texture.width, h = texture.height;
  const float x = u * static_cast<float>(w) - 0.5f;
  const float y = v * static_cast<float>(h) - 0.5f;
  const float xf = std::floor(x), yf = std::floor(y);
  const float ax = x - xf, ay = y - yf;
  const int x0 = std::clamp(static_cast<int>(xf), 0, w - 1);
  const int x1 = std::clamp(static_cast<int>(xf) + 1, 0, w - 1);
  const int y0 = std::clamp(static_cast<int>(yf), 0, h - 1);
  const int y1 = std::clamp(static_cast<int>(yf) + 1, 0, h - 1);
  const float* r0 = reinterpret_cast<const float*>(texture.data + y0 * texture.step);
  const float* r1 = reinterpret_cast<const float*>(texture.data + y1 * texture.step);
  Eigen::Vector3f out;
  for (int ch = 0; ch < 3; ++ch) {
    const float top = r0[3 * x0 + ch] + ax * (r0[3 * x1 + ch] - r0[3 * x0 + ch]);
    const float bottom = r1[3 * x0 + ch] + ax * (r1[3 * x1 + ch] - r1[3 * x0 + ch]);
    out[ch] = top + ay * (bottom - top);
  }
  return out;
}

// Rays are traced in SIMD packets of 8: neighbouring samples of one row are coherent, and
// Embree traverses a packet (AVX2/AVX-512) much faster than 8 single rays.
constexpr int kLanes = 8;
// Where one packet's shadow rays towards an area light disagree (some blocked, some not) the
// packet straddles a penumbra: each of its samples then takes this many stratified shadow rays
// (a 4 x 4 grid over the light's disc) instead of one, so penumbrae come out smooth rather
// than grainy at a few samples per pixel. Penumbrae cover a few percent of an image.
constexpr int kPenumbraSide = 4;
constexpr int kPenumbraRays = kPenumbraSide * kPenumbraSide;

class Tracer {
 public:
  Tracer(const Scene& scene, const RenderOptions& options);

  // Renders one full row of both eyes and of the ground truth.
  void RenderRow(int row, StereoFrame& frame) const;

 private:
  // Traces samples [first, first + count) of one eye's row, count <= kLanes; sample s is
  // sample s % spp of column s / spp. Adds each sample's radiance to sums[column].
  void TraceSamples(int eye, int row, int first, int count, const std::uint64_t* keys,
                    Eigen::Vector3f* sums) const;
  // Ground truth of columns [first, first + count) of a row, count <= kLanes.
  void GroundTruthColumns(int row, int first, int count, StereoFrame& frame) const;
  SurfacePoint Evaluate(const RTCRayHit8& packet, int lane, bool need_albedo) const;
  // Radiance a light adds at `sp` if nothing blocks it (zero when it is behind the surface)
  // and the shadow ray that decides whether it does (origin + t * dir, t in (0, tfar)).
  Eigen::Vector3f LightContribution(const SurfacePoint& sp, const Eigen::Vector3f& eye,
                                    size_t light_index, std::uint64_t pixel_key, int sample,
                                    Eigen::Vector3f& shadow_origin, Eigen::Vector3f& shadow_dir,
                                    float& shadow_tfar) const;
  // Direction (unnormalised; t = 1 at the light) from `origin` to the point (u, v) in [0,1)^2
  // of a point light's disc, or towards a directional light.
  Eigen::Vector3f ShadowDirection(const CamLight& light, const Eigen::Vector3f& origin,
                                  const Eigen::Vector3f& to_light, float u, float v) const;
  // Visible fraction of an area light from each valid lane's shadow origin, estimated with
  // kPenumbraRays stratified rays per lane.
  void PenumbraVisibility(size_t light_index, const int* valid, const RTCRay8& first_rays,
                          const std::uint64_t* lane_keys, const int* lane_samples,
                          std::array<float, kLanes>& visible) const;
  // Sub-pixel offset in [-0.5, 0.5)^2 of sample k (stratified, jittered).
  Eigen::Vector2f SampleOffset(std::uint64_t pixel_key, int k) const;

  const Scene& scene_;
  RenderOptions options_;
  PinholeCamera camera_;
  float baseline_;
  float doffs_;  // px: the right image's principal point is at cx + doffs
  EmbreeDevice device_;
  EmbreeScene rtc_scene_;
  std::vector<CamMesh> meshes_;  // indexed by Embree geometry id
  std::vector<CamLight> lights_;
  internal::Strata pixel_strata_;     // of the samples of one pixel (and of a light's disc)
  internal::Strata penumbra_strata_;  // of the extra shadow rays in a penumbra
  SrgbEncoder srgb_;
};

Tracer::Tracer(const Scene& scene, const RenderOptions& options)
    : scene_(scene),
      options_(options),
      camera_(scene.rig.camera),
      baseline_(static_cast<float>(scene.rig.baseline)),
      doffs_(static_cast<float>(scene.rig.doffs)),
      rtc_scene_(device_),
      pixel_strata_(options.samples_per_pixel),
      penumbra_strata_(kPenumbraRays) {
  CheckDrawable(scene);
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
      l.to_light = (-(d / d.cwiseAbs().maxCoeff()).normalized()).cast<float>();
    }
    lights_.push_back(l);
  }
}

SurfacePoint Tracer::Evaluate(const RTCRayHit8& packet, int lane, bool need_albedo) const {
  const CamMesh& mesh = meshes_[packet.hit.geomID[lane]];
  const unsigned prim = packet.hit.primID[lane];
  const Eigen::Vector3i& tri = mesh.triangles[prim];
  const float b1 = packet.hit.u[lane], b2 = packet.hit.v[lane], b0 = 1.0f - b1 - b2;
  const Eigen::Vector3f origin(packet.ray.org_x[lane], packet.ray.org_y[lane],
                               packet.ray.org_z[lane]);
  const Eigen::Vector3f dir(packet.ray.dir_x[lane], packet.ray.dir_y[lane], packet.ray.dir_z[lane]);
  SurfacePoint sp;
  sp.mesh = &mesh;
  sp.position = origin + packet.ray.tfar[lane] * dir;

  const Eigen::Vector3f& winding_normal = mesh.face_normals[prim];
  // Which side of the surface the viewer is on; shading normals follow the same flip.
  const float side = winding_normal.dot(dir) > 0.0f ? -1.0f : 1.0f;
  sp.geometric_normal = side * winding_normal;
  sp.shading_normal = sp.geometric_normal;
  if (mesh.smooth[prim]) {
    Eigen::Vector3f n =
        b0 * mesh.normals[tri[0]] + b1 * mesh.normals[tri[1]] + b2 * mesh.normals[tri[2]];
    // Normals from files may disagree with the winding; the winding decides the outside.
    if (n.dot(winding_normal) < 0.0f) n = -n;
    const float len = n.norm();
    if (len > 1e-6f) sp.shading_normal = side * (n / len);
  }
  if (!need_albedo) return sp;

  const Material& material = *mesh.material;
  if (mesh.texture.data != nullptr) {
    const Eigen::Vector2f uv =
        b0 * mesh.uvs[tri[0]] + b1 * mesh.uvs[tri[1]] + b2 * mesh.uvs[tri[2]];
    sp.albedo = SampleTexture(mesh.texture, uv);
  } else if (!mesh.colours.empty()) {
    sp.albedo = b0 * mesh.colours[tri[0]] + b1 * mesh.colours[tri[1]] + b2 * mesh.colours[tri[2]];
  } else {
    sp.albedo = material.albedo;
  }
  return sp;
}

Eigen::Vector3f Tracer::LightContribution(const SurfacePoint& sp, const Eigen::Vector3f& eye,
                                          size_t light_index, std::uint64_t pixel_key, int sample,
                                          Eigen::Vector3f& shadow_origin,
                                          Eigen::Vector3f& shadow_dir, float& shadow_tfar) const {
  const CamLight& light = lights_[light_index];
  Eigen::Vector3f to_light;
  float irradiance;
  if (light.is_point) {
    const Eigen::Vector3f delta = light.position - sp.position;
    const float dist = delta.norm();
    if (!(dist > 1e-6f)) return Eigen::Vector3f::Zero();  // the light sits on the surface
    const float inv_dist = 1.0f / dist;
    to_light = delta * inv_dist;
    irradiance = light.intensity * inv_dist * inv_dist;  // 1/r^2 relative to 1 m
  } else {
    to_light = light.to_light;
    irradiance = light.intensity;
  }
  const float cos_geometric = sp.geometric_normal.dot(to_light);
  const float cos_shading = sp.shading_normal.dot(to_light);
  if (cos_geometric <= 0.0f || cos_shading <= 0.0f) return Eigen::Vector3f::Zero();

  // Shadow rays start slightly off the surface so they do not hit it again: 50 um plus a
  // part relative to the depth covers float rounding at table-top distances.
  const float offset = 5e-5f + 2e-5f * sp.position.z();
  shadow_origin = sp.position + offset * sp.geometric_normal;
  shadow_tfar = light.is_point ? 1.0f - 1e-4f : std::numeric_limits<float>::infinity();
  float u = 0.5f, v = 0.5f;
  if (light.is_point && light.radius > 0.0f) {
    // One shadow ray per sample towards a point of the light's disc. The pixel's samples
    // take different strata of the disc (in an order unrelated to their sub-pixel strata).
    const int cell = pixel_strata_.Permute(pixel_key, 2 * light_index + 1, sample);
    pixel_strata_.Point(pixel_key, RandomStream::kLightDisc,
                        (static_cast<std::uint64_t>(light_index) << 16) + sample, cell,
                        2 * light_index + 2, u, v);
  }
  shadow_dir = ShadowDirection(light, shadow_origin, to_light, u, v);

  const float diffuse = irradiance * cos_shading;
  Eigen::Vector3f contribution = diffuse * sp.albedo;
  const Material& material = *sp.mesh->material;
  if (material.specular > 0.0f) {
    const Eigen::Vector3f half = (to_light + (eye - sp.position).normalized()).normalized();
    const float cos_half = sp.shading_normal.dot(half);
    // pow() only where the highlight is visible at all (it costs more than a shadow ray).
    if (cos_half > sp.mesh->highlight_cutoff) {
      contribution.array() += material.specular * std::pow(cos_half, material.shininess) * diffuse;
    }
  }
  return contribution;
}

Eigen::Vector3f Tracer::ShadowDirection(const CamLight& light, const Eigen::Vector3f& origin,
                                        const Eigen::Vector3f& to_light, float u, float v) const {
  if (!light.is_point) return to_light;
  Eigen::Vector3f target = light.position;
  if (light.radius > 0.0f) {
    // The disc faces the shaded point; (u, v) in [0,1)^2 maps onto it preserving area.
    float x, y;
    internal::ConcentricDisc(u, v, x, y);
    // Orthonormal basis of the disc without square roots (Duff et al. 2017, "Building an
    // orthonormal basis, revisited").
    const Eigen::Vector3f& n = to_light;
    const float sign = std::copysign(1.0f, n.z());
    const float a = -1.0f / (sign + n.z());
    const float b = n.x() * n.y() * a;
    const Eigen::Vector3f t1(1.0f + sign * n.x() * n.x() * a, sign * b, -sign * n.x());
    const Eigen::Vector3f t2(b, sign + n.y() * n.y() * a, -n.y());
    target += light.radius * (x * t1 + y * t2);
  }
  return target - origin;
}

Eigen::Vector2f Tracer::SampleOffset(std::uint64_t pixel_key, int k) const {
  float x, y;
  pixel_strata_.Point(pixel_key, RandomStream::kPixelJitter, k, k, 0, x, y);
  return {x - 0.5f, y - 0.5f};
}

// Fills lane i of a packet with a ray from `origin` along `dir` (unnormalised), t in [0, inf).
void SetRay(RTCRay8& ray, int i, const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
            float tfar) {
  ray.org_x[i] = origin.x();
  ray.org_y[i] = origin.y();
  ray.org_z[i] = origin.z();
  ray.dir_x[i] = dir.x();
  ray.dir_y[i] = dir.y();
  ray.dir_z[i] = dir.z();
  ray.tnear[i] = 0.0f;
  ray.tfar[i] = tfar;
  ray.time[i] = 0.0f;
  ray.mask[i] = 0xFFFFFFFFu;
  ray.id[i] = static_cast<unsigned>(i);
  ray.flags[i] = 0;
}

void Tracer::TraceSamples(int eye, int row, int first, int count, const std::uint64_t* keys,
                          Eigen::Vector3f* sums) const {
  const int spp = options_.samples_per_pixel;
  const Eigen::Vector3f origin(eye == kRightEye ? baseline_ : 0.0f, 0.0f, 0.0f);
  const float inv_fx = static_cast<float>(1.0 / camera_.fx);
  const float inv_fy = static_cast<float>(1.0 / camera_.fy);
  const float cx = static_cast<float>(camera_.cx) + (eye == kRightEye ? doffs_ : 0.0f);
  const float cy = static_cast<float>(camera_.cy);

  alignas(32) int valid[kLanes];
  RTCRayHit8 packet;
  int cols[kLanes], samples[kLanes];
  for (int i = 0; i < kLanes; ++i) {
    valid[i] = i < count ? -1 : 0;
    const int s = first + std::min(i, count - 1);
    cols[i] = s / spp;
    samples[i] = s % spp;
    const Eigen::Vector2f offset = SampleOffset(keys[cols[i]], samples[i]);
    // The right camera's image coordinates are those of its own pinhole at +baseline.
    const float u = static_cast<float>(cols[i]) + offset.x();
    const float v = static_cast<float>(row) + offset.y();
    SetRay(packet.ray, i, origin, Eigen::Vector3f((u - cx) * inv_fx, (v - cy) * inv_fy, 1.0f),
           std::numeric_limits<float>::infinity());
  }
  rtc_scene_.Intersect8(valid, packet);

  std::array<SurfacePoint, kLanes> points;
  std::array<Eigen::Vector3f, kLanes> radiance;
  std::array<bool, kLanes> hit{};
  for (int i = 0; i < count; ++i) {
    hit[i] = packet.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
    if (!hit[i]) {
      radiance[i] = scene_.background;
      continue;
    }
    points[i] = Evaluate(packet, i, true);
    radiance[i] = points[i].albedo * static_cast<float>(scene_.ambient);
  }

  for (size_t li = 0; li < lights_.size(); ++li) {
    alignas(32) int shadow_valid[kLanes];
    RTCRay8 shadow;
    std::array<Eigen::Vector3f, kLanes> contribution;
    bool any = false;
    for (int i = 0; i < kLanes; ++i) {
      shadow_valid[i] = 0;
      Eigen::Vector3f shadow_origin = origin, shadow_dir = Eigen::Vector3f::UnitZ();
      float tfar = 0.0f;
      if (i < count && hit[i]) {
        contribution[i] = LightContribution(points[i], origin, li, keys[cols[i]], samples[i],
                                            shadow_origin, shadow_dir, tfar);
        if (tfar > 0.0f) {
          if (options_.shadows) {
            shadow_valid[i] = -1;
            any = true;
          } else {
            radiance[i] += contribution[i];
          }
        }
      }
      SetRay(shadow, i, shadow_origin, shadow_dir, tfar);
    }
    if (!any) continue;
    const RTCRay8 first_rays = shadow;  // Embree overwrites tfar of the blocked lanes
    rtc_scene_.Occluded8(shadow_valid, shadow);
    int blocked = 0, open = 0;
    for (int i = 0; i < count; ++i) {
      // Embree sets tfar to -inf where something blocks the ray.
      if (shadow_valid[i]) ++(shadow.tfar[i] < 0.0f ? blocked : open);
    }
    const CamLight& light = lights_[li];
    if (blocked > 0 && open > 0 && light.is_point && light.radius > 0.0f) {
      std::array<std::uint64_t, kLanes> lane_keys;
      for (int i = 0; i < kLanes; ++i) lane_keys[i] = keys[cols[i]];
      std::array<float, kLanes> visible;
      PenumbraVisibility(li, shadow_valid, first_rays, lane_keys.data(), samples, visible);
      for (int i = 0; i < count; ++i) {
        if (shadow_valid[i]) radiance[i] += visible[i] * contribution[i];
      }
      continue;
    }
    for (int i = 0; i < count; ++i) {
      if (shadow_valid[i] && shadow.tfar[i] >= 0.0f) radiance[i] += contribution[i];
    }
  }
  for (int i = 0; i < count; ++i) sums[cols[i]] += radiance[i];
}

void Tracer::PenumbraVisibility(size_t light_index, const int* valid, const RTCRay8& first_rays,
                                const std::uint64_t* lane_keys, const int* lane_samples,
                                std::array<float, kLanes>& visible) const {
  const CamLight& light = lights_[light_index];
  std::array<int, kLanes> open{};
  for (int r = 0; r < kPenumbraRays; ++r) {
    RTCRay8 rays = first_rays;
    for (int i = 0; i < kLanes; ++i) {
      if (!valid[i]) continue;
      const Eigen::Vector3f origin(first_rays.org_x[i], first_rays.org_y[i], first_rays.org_z[i]);
      const Eigen::Vector3f to_light = (light.position - origin).normalized();
      const std::uint64_t key = lane_keys[i];
      const std::uint64_t index =
          (((static_cast<std::uint64_t>(light_index) << 16) + lane_samples[i]) << 8) + r;
      float u, v;
      penumbra_strata_.Point(key, RandomStream::kPenumbra, index, r, 0, u, v);
      const Eigen::Vector3f dir = ShadowDirection(light, origin, to_light, u, v);
      rays.dir_x[i] = dir.x();
      rays.dir_y[i] = dir.y();
      rays.dir_z[i] = dir.z();
    }
    rtc_scene_.Occluded8(valid, rays);
    for (int i = 0; i < kLanes; ++i) {
      if (valid[i] && rays.tfar[i] >= 0.0f) ++open[i];
    }
  }
  for (int i = 0; i < kLanes; ++i) {
    visible[i] = static_cast<float>(open[i]) / static_cast<float>(kPenumbraRays);
  }
}

void Tracer::GroundTruthColumns(int row, int first, int count, StereoFrame& frame) const {
  alignas(32) int valid[kLanes];
  RTCRayHit8 packet;
  for (int i = 0; i < kLanes; ++i) {
    valid[i] = i < count ? -1 : 0;
    const int col = first + std::min(i, count - 1);
    // Double precision ray set-up: ground truth must hold to 0.1 mm.
    SetRay(packet.ray, i, Eigen::Vector3f::Zero(), camera_.RayZ1(col, row).cast<float>(),
           std::numeric_limits<float>::infinity());
  }
  rtc_scene_.Intersect8(valid, packet);

  float* depth = frame.gt.depth.ptr<float>(row);
  std::uint16_t* ids = frame.gt.ids.ptr<std::uint16_t>(row);
  cv::Vec3f* normals = frame.gt.normals.ptr<cv::Vec3f>(row);
  for (int i = 0; i < count; ++i) {
    const int col = first + i;
    if (packet.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
      depth[col] = 0.0f;
      ids[col] = kGroundTruthNothing;
      normals[col] = cv::Vec3f(0, 0, 0);
      continue;
    }
    const SurfacePoint sp = Evaluate(packet, i, false);
    depth[col] = packet.ray.tfar[i];  // the ray's direction has z = 1: t is the z-depth
    ids[col] = sp.mesh->gt_id;
    // The smooth normal where the mesh gives one and it faces the camera, else the face's.
    const Eigen::Vector3f dir(packet.ray.dir_x[i], packet.ray.dir_y[i], packet.ray.dir_z[i]);
    Eigen::Vector3f n = sp.shading_normal;
    if (n.dot(dir) >= 0.0f) n = sp.geometric_normal;
    normals[col] = cv::Vec3f(n.x(), n.y(), n.z());
  }
}

void Tracer::RenderRow(int row, StereoFrame& frame) const {
  const int width = camera_.width;
  const int spp = options_.samples_per_pixel;
  const float exposure = static_cast<float>(options_.exposure);
  const float sigma2 = static_cast<float>(scene_.noise.sigma * scene_.noise.sigma);
  const float shot_gain = static_cast<float>(std::max(0.0, scene_.noise.shot_gain));
  const bool noise = options_.noise && (sigma2 > 0.0f || shot_gain > 0.0f);
  std::vector<std::uint64_t> keys(width);
  std::vector<Eigen::Vector3f> sums(width);
  for (int eye = kLeftEye; eye <= kRightEye; ++eye) {
    for (int col = 0; col < width; ++col) {
      keys[col] =
          internal::PixelKey(scene_.seed, eye, static_cast<std::uint64_t>(row) * width + col);
      sums[col].setZero();
    }
    const int total = width * spp;
    for (int first = 0; first < total; first += kLanes) {
      TraceSamples(eye, row, first, std::min(kLanes, total - first), keys.data(), sums.data());
    }
    cv::Vec3b* out = (eye == kLeftEye ? frame.left : frame.right).ptr<cv::Vec3b>(row);
    for (int col = 0; col < width; ++col) {
      const Eigen::Vector3f linear = sums[col] / static_cast<float>(spp);
      std::array<float, 3> level;
      for (int ch = 0; ch < 3; ++ch) level[ch] = srgb_(ToneShoulder(exposure * linear[ch]));
      if (noise) {
        std::array<float, 4> g;
        internal::StandardNormalPair(keys[col], RandomStream::kSensorNoise, 0, g[0], g[1]);
        internal::StandardNormalPair(keys[col], RandomStream::kSensorNoise, 1, g[2], g[3]);
        for (int ch = 0; ch < 3; ++ch) {
          level[ch] += std::sqrt(sigma2 + shot_gain * level[ch]) * g[ch];
        }
      }
      // RGB -> OpenCV's BGR order.
      for (int ch = 0; ch < 3; ++ch) {
        // Round half up; clamped first (NaN to 0), so truncation of a non-negative value is exact.
        const float clamped = level[ch] > 0.0f ? std::min(level[ch], 255.0f) : 0.0f;
        out[col][2 - ch] = static_cast<unsigned char>(clamped + 0.5f);
      }
    }
  }
  for (int first = 0; first < width; first += kLanes) {
    GroundTruthColumns(row, first, std::min(kLanes, width - first), frame);
  }
}

}  // namespace

StereoFrame RenderStereo(const Scene& scene, const RenderOptions& options) {
  options.Check();
  const int concurrency = options.threads > 0 ? options.threads : tbb::task_arena::automatic;
  tbb::task_arena arena(concurrency);
  StereoFrame frame;
  arena.execute([&] {
    // Built inside the arena so that Embree's BVH build also keeps to `threads`.
    const Tracer tracer(scene, options);
    const PinholeCamera& camera = scene.rig.camera;
    frame.left.create(camera.height, camera.width, CV_8UC3);
    frame.right.create(camera.height, camera.width, CV_8UC3);
    frame.gt.depth.create(camera.height, camera.width, CV_32FC1);
    frame.gt.ids.create(camera.height, camera.width, CV_16UC1);
    frame.gt.normals.create(camera.height, camera.width, CV_32FC3);
    tbb::parallel_for(tbb::blocked_range<int>(0, camera.height, 2),
                      [&](const tbb::blocked_range<int>& rows) {
                        // Embree asks for flush-to-zero and denormals-are-zero (denormal
                        // arithmetic is very slow); restored for whatever else runs here.
                        const unsigned csr = _mm_getcsr();
                        _mm_setcsr(csr | 0x8040u);
                        for (int r = rows.begin(); r != rows.end(); ++r) tracer.RenderRow(r, frame);
                        _mm_setcsr(csr);
                      });
  });

  frame.rig = scene.rig;
  frame.rig.table_plane_in_cam = TablePlaneInCam(*scene.rig.world_from_cam);
  return frame;
}

}  // namespace ecvgrasp
