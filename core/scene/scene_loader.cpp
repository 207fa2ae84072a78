// SPDX-License-Identifier: MIT
// The schema lives here, field by field, in the order scenes/README.md documents it.
#include "core/scene/scene_loader.h"

#include <fmt/format.h>

#include <climits>
#include <cmath>
#include <map>
#include <set>

#include "core/common/errors.h"
#include "core/common/units.h"
#include "core/geometry/plane.h"
#include "core/geometry/pose.h"
#include "core/scene/json_check.h"
#include "core/scene/mesh_loader.h"
#include "core/scene/scene_paths.h"
#include "core/scene/shapes.h"
#include "core/scene/textures.h"

namespace ecvgrasp {
namespace {

namespace fs = std::filesystem;
using internal::JsonNode;
using L = SceneLimits;

constexpr const char* kFormat = "ecvgrasp-scene/1";

// What one load (a scene with its models, or one model) may allocate, counted while it is
// parsed (SceneLimits). Procedural textures are ordered during parsing and baked by BakeAll()
// once everything is parsed, so a scene over budget fails before any texel is computed.
class Budget {
 public:
  explicit Budget(const SceneLoadOptions& options) : options_(options) {}

  // Counts `n` more texels against the limit; `node` names the texture that needs them.
  void AddTexels(long long n, const JsonNode& node) {
    texels_ += n;
    if (texels_ > L::kMaxSceneTexels) {
      node.Fail(
          fmt::format("the scene's textures need more than {} texels ({} MB); use fewer or "
                      "smaller textured objects",
                      L::kMaxSceneTexels, (L::kMaxSceneTexels * 12) >> 20));
    }
  }
  long long texels_left() const { return L::kMaxSceneTexels - texels_; }

  void AddTriangles(long long n, const JsonNode& node) {
    triangles_ += n;
    if (triangles_ > L::kMaxSceneTriangles) {
      node.Fail(fmt::format("the scene has more than {} triangles", L::kMaxSceneTriangles));
    }
  }

  // An image texture file, decoded once per load however many parts use it.
  std::shared_ptr<const cv::Mat> Image(const fs::path& file, const JsonNode& node) {
    auto it = images_.find(file);
    if (it != images_.end()) return it->second;
    long long left = texels_left();
    auto image =
        std::make_shared<const cv::Mat>(ReadTextureImage(file, node.file(), node.path(), &left));
    AddTexels(static_cast<long long>(image->total()), node);
    return images_.emplace(file, std::move(image)).first->second;
  }

  // The texture of a procedural spec on a surface of `size_m`, filled in by BakeAll().
  std::shared_ptr<const cv::Mat> Order(const TextureSpec& spec, const Eigen::Vector2d& size_m,
                                       const JsonNode& node) {
    const cv::Size size =
        TextureSizeFor(size_m, options_.texels_per_metre, options_.max_texture_side);
    AddTexels(static_cast<long long>(size.area()), node);
    orders_.push_back({spec, size_m, std::make_shared<cv::Mat>()});
    return orders_.back().texture;
  }

  void BakeAll() {
    for (Bakery& o : orders_) {
      *o.texture =
          BakeTexture(o.spec, o.size_m, options_.texels_per_metre, options_.max_texture_side);
    }
    orders_.clear();
  }

  // A textured material's albedo is its texture's mean (for consumers that use one colour).
  void SetAlbedo(Material& m) {
    if (!m.texture || m.texture->empty()) return;
    auto it = means_.find(m.texture.get());
    if (it == means_.end()) {
      const cv::Scalar mean = cv::mean(*m.texture);
      it = means_
               .emplace(m.texture.get(),
                        Eigen::Vector3f(static_cast<float>(mean[0]), static_cast<float>(mean[1]),
                                        static_cast<float>(mean[2])))
               .first;
    }
    m.albedo = it->second;
  }

 private:
  struct Bakery {
    TextureSpec spec;
    Eigen::Vector2d size_m;
    std::shared_ptr<cv::Mat> texture;
  };
  const SceneLoadOptions& options_;
  long long texels_ = 0;
  long long triangles_ = 0;
  std::vector<Bakery> orders_;
  std::map<fs::path, std::shared_ptr<const cv::Mat>> images_;
  std::map<const cv::Mat*, Eigen::Vector3f> means_;
};

double Length(const JsonNode& node) { return node.InRange(L::kMinSize, L::kMaxSize, "m"); }

// Where relative paths resolve and which folder they may not leave.
struct PathContext {
  fs::path naming_file;  // the file whose JSON holds the path
  ScenePaths paths;
};

fs::path DefaultRoot(const fs::path& file) {
  const fs::path dir = fs::absolute(file).parent_path();
  std::error_code ec;
  for (fs::path p = dir;; p = p.parent_path()) {
    if (fs::is_directory(p / "objects", ec)) return p;
    if (p == p.root_path() || p.empty()) break;
  }
  return dir;
}

// A path field: resolved against the naming file's folder (absolute and lexically normal, so
// a symlink inside the root stays inside it), allowed by ctx.paths (scene_paths.h).
fs::path ResolvePath(const JsonNode& node, const PathContext& ctx) {
  const std::string text = node.String();
  if (text.empty()) node.Fail("empty path");
  const fs::path p(text);
  const fs::path full = AbsoluteNormal(p.is_absolute() ? p : ctx.naming_file.parent_path() / p);
  if (!ctx.paths.Allows(full)) node.Fail(ctx.paths.Refusal(fmt::format("path '{}'", text)));
  return full;
}

int Seed(const JsonNode& node) { return node.Integer(0, INT_MAX); }

TextureSpec ParseTexture(const JsonNode& node, const PathContext& ctx, Budget& budget) {
  node.RequireObject();
  const JsonNode kind_node = node.At("kind");
  const std::string kind = kind_node.String();
  TextureSpec spec;
  if (kind == "plain") {
    node.AllowOnly({"kind", "colour"});
    spec.kind = TextureSpec::Kind::kPlain;
    spec.colour = node.At("colour").Colour();
  } else if (kind == "label") {
    node.AllowOnly({"kind", "seed", "base", "colours", "ink"});
    spec.kind = TextureSpec::Kind::kLabel;
    spec.seed = Seed(node.At("seed"));
    spec.colour = node.At("base").Colour();
    for (const JsonNode& c : node.At("colours").Items(1, 16)) spec.accents.push_back(c.Colour());
    if (auto ink = node.Find("ink")) spec.ink = ink->Colour();
  } else if (kind == "wood") {
    node.AllowOnly({"kind", "seed", "colour", "dark", "ring_spacing", "plank_width"});
    spec.kind = TextureSpec::Kind::kWood;
    spec.seed = Seed(node.At("seed"));
    spec.colour = Eigen::Vector3f(0.50f, 0.30f, 0.15f);
    if (auto c = node.Find("colour")) spec.colour = c->Colour();
    if (auto c = node.Find("dark")) spec.dark = c->Colour();
    if (auto r = node.Find("ring_spacing")) {
      spec.ring_spacing = r->InRange(L::kMinPattern, L::kMaxPattern, "m");
    }
    if (auto w = node.Find("plank_width")) {
      spec.plank_width = w->InRange(0, L::kMaxTableSide, "m");
      if (spec.plank_width > 0 && spec.plank_width < 1e-3)
        w->Fail("must be 0 (one board) or >= 0.001 m");
    }
  } else if (kind == "noise") {
    node.AllowOnly({"kind", "seed", "colour", "amplitude", "feature_size", "octaves"});
    spec.kind = TextureSpec::Kind::kNoise;
    spec.seed = Seed(node.At("seed"));
    spec.colour = node.At("colour").Colour();
    if (auto a = node.Find("amplitude")) spec.amplitude = a->InRange(0, 1);
    if (auto f = node.Find("feature_size")) {
      spec.feature_size = f->InRange(L::kMinPattern, L::kMaxPattern, "m");
    }
    if (auto o = node.Find("octaves")) spec.octaves = o->Integer(1, 8);
  } else if (kind == "image") {
    node.AllowOnly({"kind", "file"});
    spec.kind = TextureSpec::Kind::kImage;
    const JsonNode file_node = node.At("file");
    const fs::path file = ResolvePath(file_node, ctx);
    spec.image = budget.Image(file, file_node);
  } else {
    kind_node.Fail(fmt::format(
        "unknown texture kind '{}' (expected plain, label, wood, noise or image)", kind));
  }
  return spec;
}

// `node` names the texture in messages about the scene's texel budget. A procedural texture
// is baked later (Budget::BakeAll), and albedos set from the textures then (Budget::SetAlbedo).
Material MakeMaterial(const TextureSpec& spec, const Eigen::Vector2d& size_m, const JsonNode& node,
                      Budget& budget) {
  Material m;
  if (spec.kind == TextureSpec::Kind::kPlain) {
    m.albedo = spec.colour;  // no texture: a plain surface needs no texels
  } else if (spec.kind == TextureSpec::Kind::kImage) {
    m.texture = spec.image;
  } else {
    m.texture = budget.Order(spec, size_m, node);
  }
  return m;
}

std::vector<Eigen::Vector2d> ParseProfile(const JsonNode& node) {
  std::vector<Eigen::Vector2d> profile;
  for (const JsonNode& p : node.Items(2, L::kMaxProfilePoints)) {
    const std::vector<JsonNode> rz = p.Items(2, 2);
    const double r = rz[0].Number();
    if (r < 0) rz[0].Fail(fmt::format("radius must be >= 0, got {}", r));
    if (r > L::kMaxSize) rz[0].Fail(fmt::format("radius must be <= {} m, got {}", L::kMaxSize, r));
    const double z = rz[1].InRange(-L::kMaxSize, L::kMaxSize, "m");
    if (!profile.empty()) {
      if (z < profile.back().y()) {
        rz[1].Fail(fmt::format("profile must be monotone in z (bottom to top): z = {} after {}", z,
                               profile.back().y()));
      }
      if (z == profile.back().y() && r == profile.back().x()) p.Fail("repeats the previous point");
    }
    profile.emplace_back(r, z);
  }
  const double height = profile.back().y() - profile.front().y();
  if (!(height >= L::kMinSize)) {
    node.Fail(
        fmt::format("profile must span a height of at least {} m, got {}", L::kMinSize, height));
  }
  if (height > L::kMaxSize) {
    node.Fail(fmt::format("profile spans {} m, more than {} m", height, L::kMaxSize));
  }
  double max_radius = 0;
  for (const Eigen::Vector2d& p : profile) max_radius = std::max(max_radius, p.x());
  if (!(max_radius >= L::kMinSize)) {
    node.Fail(fmt::format("profile has no radius of at least {} m", L::kMinSize));
  }
  return profile;
}

// Parses the shape (and its mesh file, if any) into `object`, tessellated into parts.
std::vector<ShapePart> ParseShape(const JsonNode& node, const PathContext& ctx,
                                  const SceneLoadOptions& options, Budget& budget,
                                  SceneObject& object, std::vector<MeshPart>& mesh_parts) {
  node.RequireObject();
  Shape& shape = object.shape;
  if (node.Has("box")) {
    node.AllowOnly({"box"});
    const std::vector<JsonNode> size = node.At("box").Items(3, 3);
    shape.kind = Shape::Kind::kBox;
    shape.box_size = {Length(size[0]), Length(size[1]), Length(size[2])};
    return TessellateBox(shape.box_size);
  }
  if (node.Has("cylinder")) {
    node.AllowOnly({"cylinder"});
    const JsonNode cyl = node.At("cylinder");
    cyl.AllowOnly({"radius", "height"});
    shape.kind = Shape::Kind::kCylinder;
    shape.radius = Length(cyl.At("radius"));
    shape.height = Length(cyl.At("height"));
    return TessellateCylinder(shape.radius, shape.height, options.round_segments);
  }
  if (node.Has("revolution")) {
    node.AllowOnly({"revolution"});
    const JsonNode rev = node.At("revolution");
    rev.AllowOnly({"profile", "open_top", "wall"});
    shape.kind = Shape::Kind::kRevolution;
    shape.profile = ParseProfile(rev.At("profile"));
    if (auto o = rev.Find("open_top")) shape.open_top = o->Bool();
    if (auto w = rev.Find("wall")) {
      shape.wall = w->InRange(0, L::kMaxSize, "m");
      if (shape.wall > 0 && !shape.open_top) w->Fail("a wall needs \"open_top\": true");
      const double floor_z = shape.profile.front().y() + shape.wall;
      if (floor_z >= shape.profile.back().y()) w->Fail("wall is thicker than the vessel is high");
      for (const Eigen::Vector2d& p : shape.profile) {
        if (p.y() >= floor_z && p.x() <= shape.wall) {
          w->Fail(fmt::format("wall {} m is not thinner than the radius {} m at z = {}", shape.wall,
                              p.x(), p.y()));
        }
      }
    }
    return TessellateRevolution(shape.profile, options.round_segments, shape.open_top, shape.wall);
  }
  if (node.Has("mesh")) {
    node.AllowOnly({"mesh", "scale"});
    const JsonNode mesh = node.At("mesh");
    shape.kind = Shape::Kind::kMesh;
    shape.mesh_file = ResolvePath(mesh, ctx);
    if (auto s = node.Find("scale")) shape.scale = s->InRange(L::kMinMeshScale, L::kMaxMeshScale);
    try {
      MeshLoadOptions mesh_options;
      mesh_options.scale = shape.scale;
      mesh_options.paths = ctx.paths;
      mesh_options.max_texture_texels = budget.texels_left();
      mesh_parts = LoadMeshFile(shape.mesh_file, mesh_options);
    } catch (const InputError& e) {
      mesh.Fail(e.what());  // e.what() starts with the mesh file's path
    }
    // The same bounds as for the exact shapes, on the mesh after scaling.
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
    Eigen::Vector3f hi = -lo;
    for (const MeshPart& part : mesh_parts) {
      for (const Eigen::Vector3f& v : part.mesh.vertices) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
    }
    const double extent = (hi - lo).cast<double>().maxCoeff();
    const double reach = std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff());
    if (extent > L::kMaxSize || reach > L::kMaxCoordinate) {
      mesh.Fail(fmt::format(
          "mesh '{}' is {:.3g} m across and reaches {:.3g} m from its origin after scale {} "
          "(at most {} m and {} m)",
          shape.mesh_file.filename().string(), extent, reach, shape.scale, L::kMaxSize,
          L::kMaxCoordinate));
    }
    if (!(extent >= L::kMinSize)) {
      mesh.Fail(fmt::format("mesh '{}' is {:.3g} m across after scale {} (at least {} m)",
                            shape.mesh_file.filename().string(), extent, shape.scale, L::kMinSize));
    }
    return {};
  }
  if (node.json().empty()) node.Fail("expected one of box, cylinder, revolution, mesh");
  const std::string key = node.json().items().begin().key();
  JsonNode(node.json()[key], node.file(), node.path() + "." + key)
      .Fail(fmt::format("unknown shape '{}' (expected box, cylinder, revolution or mesh)", key));
}

// An object model (from its own file or inline in a scene) in its object frame.
SceneObject ParseObjectModel(const JsonNode& node, const PathContext& ctx,
                             const SceneLoadOptions& options, Budget& budget) {
  node.AllowOnly(
      {"name", "shape", "texture", "part_textures", "mass", "friction", "specular", "shininess"});
  SceneObject object;
  const JsonNode name = node.At("name");
  object.name = name.String();
  if (object.name.empty()) name.Fail("empty name");
  std::vector<MeshPart> mesh_parts;
  const JsonNode shape_node = node.At("shape");
  const std::vector<ShapePart> shape_parts =
      ParseShape(shape_node, ctx, options, budget, object, mesh_parts);
  long long triangles = 0;
  for (const ShapePart& p : shape_parts)
    triangles += static_cast<long long>(p.mesh.triangles.size());
  for (const MeshPart& p : mesh_parts) triangles += static_cast<long long>(p.mesh.triangles.size());
  budget.AddTriangles(triangles, shape_node);
  std::set<const cv::Mat*> mesh_textures;  // parts of one material share its texture
  for (const MeshPart& p : mesh_parts) {
    if (p.material.texture && mesh_textures.insert(p.material.texture.get()).second) {
      budget.AddTexels(static_cast<long long>(p.material.texture->total()), shape_node);
    }
  }
  object.mass = node.At("mass").InRange(L::kMinMass, L::kMaxMass, "kg");
  object.friction = node.At("friction").InRange(0, L::kMaxFriction);
  Material finish;
  if (auto s = node.Find("specular")) finish.specular = static_cast<float>(s->InRange(0, 1));
  if (auto s = node.Find("shininess")) {
    finish.shininess = static_cast<float>(s->InRange(L::kMinShininess, L::kMaxShininess));
  }

  const std::optional<JsonNode> texture_node = node.Find("texture");
  std::optional<TextureSpec> texture;
  if (texture_node) texture = ParseTexture(*texture_node, ctx, budget);
  std::map<std::string, TextureSpec> part_textures;
  if (auto pt = node.Find("part_textures")) {
    pt->RequireObject();
    for (const auto& item : pt->json().items()) {
      const JsonNode part(item.value(), pt->file(), pt->path() + "." + item.key());
      const bool known = std::any_of(shape_parts.begin(), shape_parts.end(),
                                     [&](const ShapePart& s) { return s.name == item.key(); });
      if (!known) {
        std::string names;
        for (const ShapePart& s : shape_parts) names += (names.empty() ? "" : ", ") + s.name;
        part.Fail(fmt::format("this shape has no part '{}' (parts: {})", item.key(),
                              names.empty() ? "none" : names));
      }
      part_textures.emplace(item.key(), ParseTexture(part, ctx, budget));
    }
  }

  if (object.shape.kind == Shape::Kind::kMesh) {
    if (texture) {
      for (MeshPart& part : mesh_parts) {
        if (texture->kind == TextureSpec::Kind::kPlain) {
          // One colour needs no texture coordinates.
          part.material.albedo = texture->colour;
          part.material.texture.reset();
          part.mesh.colours.clear();
          continue;
        }
        if (part.mesh.uvs.empty()) {
          texture_node->Fail(
              fmt::format("mesh '{}' has no texture coordinates (only a \"plain\" texture fits it)",
                          object.shape.mesh_file.string()));
        }
        // Without a physical UV scale, bake for a square of the part's bounding size.
        Eigen::Vector3f lo = part.mesh.vertices[0], hi = lo;
        for (const Eigen::Vector3f& v : part.mesh.vertices) {
          lo = lo.cwiseMin(v);
          hi = hi.cwiseMax(v);
        }
        const double side = std::max(1e-3, static_cast<double>((hi - lo).maxCoeff()));
        part.material = MakeMaterial(*texture, {side, side}, *texture_node, budget);
      }
    }
    for (MeshPart& part : mesh_parts) {
      part.material.specular = finish.specular;
      part.material.shininess = finish.shininess;
    }
    object.parts = std::move(mesh_parts);
    return object;
  }

  if (!texture && part_textures.size() < shape_parts.size()) {
    node.At("texture");  // throws: missing required field
  }
  for (size_t i = 0; i < shape_parts.size(); ++i) {
    const ShapePart& sp = shape_parts[i];
    TextureSpec spec;
    const auto it = part_textures.find(sp.name);
    const JsonNode spec_node =
        it != part_textures.end() ? node.At("part_textures").At(sp.name.c_str()) : *texture_node;
    if (it != part_textures.end()) {
      spec = it->second;
    } else {
      spec = *texture;
      // Each part gets its own layout in the same style, like the faces of real packaging.
      spec.seed = static_cast<int>(
          (static_cast<long long>(spec.seed) + 7919LL * static_cast<long long>(i)) % INT_MAX);
    }
    MeshPart part;
    part.mesh = sp.mesh;
    part.material = MakeMaterial(spec, sp.texture_size, spec_node, budget);
    part.material.specular = finish.specular;
    part.material.shininess = finish.shininess;
    object.parts.push_back(std::move(part));
  }
  return object;
}

SceneObject LoadModelFile(const fs::path& file, const ScenePaths& paths,
                          const SceneLoadOptions& options, Budget& budget) {
  const nlohmann::json json = internal::ReadCheckedJsonFile(file, L::kMaxJsonBytes);
  return ParseObjectModel(JsonNode(json, file.string(), ""), {file, paths}, options, budget);
}

ScenePaths PathsFor(const fs::path& file, const SceneLoadOptions& options) {
  ScenePaths paths;
  paths.root = options.root.empty() ? DefaultRoot(file) : AbsoluteNormal(options.root);
  for (const fs::path& dir : options.read_only_roots)
    paths.read_only.push_back(AbsoluteNormal(dir));
  return paths;
}

void ParseCamera(const JsonNode& node, Scene& scene) {
  node.AllowOnly(
      {"width", "height", "fx", "fy", "cx", "cy", "baseline", "position", "look_at", "noise"});
  PinholeCamera& cam = scene.rig.camera;
  cam.width = node.At("width").Integer(L::kMinImageSide, L::kMaxImageSide);
  const JsonNode height = node.At("height");
  cam.height = height.Integer(L::kMinImageSide, L::kMaxImageSide);
  if (static_cast<long long>(cam.width) * cam.height > L::kMaxImagePixels) {
    height.Fail(fmt::format("{} x {} px is more than {} pixels", cam.width, cam.height,
                            L::kMaxImagePixels));
  }
  cam.fx = node.At("fx").InRange(L::kMinFocal, L::kMaxFocal, "px");
  cam.fy = node.At("fy").InRange(L::kMinFocal, L::kMaxFocal, "px");
  cam.cx = node.At("cx").InRange(-cam.width, 2.0 * cam.width, "px");
  cam.cy = node.At("cy").InRange(-cam.height, 2.0 * cam.height, "px");
  scene.rig.baseline = node.At("baseline").InRange(L::kMinBaseline, L::kMaxBaseline, "m");
  const Eigen::Vector3d position =
      node.At("position").Vector3InRange(-L::kMaxCoordinate, L::kMaxCoordinate, "m");
  const JsonNode look_at_node = node.At("look_at");
  const Eigen::Vector3d look_at =
      look_at_node.Vector3InRange(-L::kMaxCoordinate, L::kMaxCoordinate, "m");
  if ((look_at - position).norm() < 1e-6) {
    look_at_node.Fail("equals camera.position: no viewing direction");
  }
  const Eigen::Isometry3d world_from_cam = LookAt(position, look_at);
  if (!world_from_cam.matrix().allFinite()) look_at_node.Fail("no finite viewing direction");
  scene.rig.world_from_cam = world_from_cam;
  scene.rig.table_plane_in_cam = TablePlaneInCam(world_from_cam);
  if (auto noise = node.Find("noise")) {
    noise->AllowOnly({"sigma", "shot_gain"});
    scene.noise.sigma = noise->At("sigma").InRange(0, L::kMaxNoise, "grey levels");
    if (auto g = noise->Find("shot_gain")) {
      scene.noise.shot_gain = g->InRange(0, L::kMaxNoise, "grey levels");
    }
  }
}

void ParseLights(const JsonNode& node, Scene& scene) {
  for (const JsonNode& l : node.Items(0, L::kMaxLights)) {
    l.RequireObject();
    const JsonNode type = l.At("type");
    const std::string t = type.String();
    Light light;
    if (t == "point") {
      l.AllowOnly({"type", "position", "intensity", "radius"});
      light.type = Light::Type::kPoint;
      light.position = l.At("position").Vector3InRange(-L::kMaxCoordinate, L::kMaxCoordinate, "m");
      if (auto r = l.Find("radius")) light.radius = r->InRange(0, L::kMaxLightRadius, "m");
    } else if (t == "directional") {
      l.AllowOnly({"type", "direction", "intensity"});
      light.type = Light::Type::kDirectional;
      const JsonNode dir = l.At("direction");
      const Eigen::Vector3d d = dir.Vector3();
      // Scaled by the largest component first, so huge components do not overflow the norm.
      const double largest = d.cwiseAbs().maxCoeff();
      if (!(largest >= 1e-9)) dir.Fail("zero direction");
      light.direction = (d / largest).normalized();
    } else {
      type.Fail(fmt::format("unknown light type '{}' (expected point or directional)", t));
    }
    light.intensity = l.At("intensity").InRange(0, L::kMaxIntensity);
    scene.lights.push_back(light);
  }
}

void ParseTable(const JsonNode& node, const PathContext& ctx, Budget& budget, Scene& scene) {
  node.AllowOnly({"size", "texture", "friction", "thickness"});
  Table& table = scene.table;
  const std::vector<JsonNode> size = node.At("size").Items(2, 2);
  table.size = {size[0].InRange(L::kMinTableSide, L::kMaxTableSide, "m"),
                size[1].InRange(L::kMinTableSide, L::kMaxTableSide, "m")};
  if (auto f = node.Find("friction")) table.friction = f->InRange(0, L::kMaxFriction);
  if (auto t = node.Find("thickness")) {
    table.thickness = t->InRange(L::kMinTableThickness, L::kMaxTableThickness, "m");
  }
  TextureSpec spec;
  spec.kind = TextureSpec::Kind::kWood;
  spec.seed = 1;
  spec.colour = Eigen::Vector3f(0.50f, 0.30f, 0.15f);
  spec.plank_width = 0.2;
  const std::optional<JsonNode> texture_node = node.Find("texture");
  if (texture_node) spec = ParseTexture(*texture_node, ctx, budget);

  // One quad at z = 0. Texture u runs along +y and the texture's top row lies at +x, so the
  // wood grain runs away from a camera on the -y side: across the image rows rather than along
  // them, where grain parallel to the epipolar lines would give stereo nothing to match.
  TriangleMesh& m = table.part.mesh;
  const float hx = static_cast<float>(table.size.x() / 2);
  const float hy = static_cast<float>(table.size.y() / 2);
  m.vertices = {{-hx, -hy, 0}, {hx, -hy, 0}, {hx, hy, 0}, {-hx, hy, 0}};
  m.normals.assign(4, Eigen::Vector3f::UnitZ());
  m.uvs = {{0, 1}, {0, 0}, {1, 0}, {1, 1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  table.part.material =
      MakeMaterial(spec, {table.size.y(), table.size.x()}, texture_node.value_or(node), budget);
}

}  // namespace

void SceneLoadOptions::Check() const {
  if (!(texels_per_metre > 0) || !std::isfinite(texels_per_metre)) {
    throw InputError("--set", "scene.texels_per_metre", "must be a finite number > 0");
  }
  if (max_texture_side < 2 || max_texture_side > 16384) {
    throw InputError("--set", "scene.max_texture_side", "must be in [2, 16384]");
  }
  if (round_segments < 8 || round_segments > 4096) {
    throw InputError("--set", "scene.round_segments", "must be in [8, 4096]");
  }
}

double LowestPointZ(const SceneObject& object) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const MeshPart& part : object.parts) {
    for (const Eigen::Vector3f& v : part.mesh.vertices) {
      lowest = std::min(lowest, (object.world_from_object * v.cast<double>()).z());
    }
  }
  return lowest;
}

SceneObject LoadObjectModel(const fs::path& model_file, const SceneLoadOptions& options) {
  options.Check();
  const fs::path file = AbsoluteNormal(model_file);
  Budget budget(options);
  SceneObject object = LoadModelFile(file, PathsFor(file, options), options, budget);
  budget.BakeAll();
  for (MeshPart& part : object.parts) budget.SetAlbedo(part.material);
  return object;
}

Scene LoadScene(const fs::path& scene_file, const SceneLoadOptions& options) {
  options.Check();
  const fs::path file = AbsoluteNormal(scene_file);
  Scene scene;
  scene.file = file;
  const PathContext ctx{file, PathsFor(file, options)};
  scene.root = ctx.paths.root;

  const nlohmann::json json = internal::ReadCheckedJsonFile(file, L::kMaxJsonBytes);
  const JsonNode root(json, file.string(), "");
  Budget budget(options);
  root.AllowOnly({"format", "name", "category", "seed", "camera", "lights", "ambient", "background",
                  "table", "objects"});
  const JsonNode format = root.At("format");
  scene.format = format.String();
  if (scene.format != kFormat) {
    format.Fail(
        fmt::format("unknown format version '{}' (this build reads {})", scene.format, kFormat));
  }
  scene.name = root.At("name").String();
  if (scene.name.empty()) root.At("name").Fail("empty name");
  scene.category = root.At("category").String();
  scene.seed = Seed(root.At("seed"));
  ParseCamera(root.At("camera"), scene);
  ParseLights(root.At("lights"), scene);
  if (auto a = root.Find("ambient")) scene.ambient = a->InRange(0, L::kMaxIntensity);
  if (auto b = root.Find("background")) scene.background = b->Colour();
  ParseTable(root.At("table"), ctx, budget, scene);

  const JsonNode objects = root.At("objects");
  if (objects.Items(0).empty()) objects.Fail("a scene needs at least one object");
  std::map<fs::path, SceneObject> model_cache;  // one bake per model file, shared textures
  for (const JsonNode& o : objects.Items(1, L::kMaxObjects)) {
    o.AllowOnly({"model", "position", "z", "rpy_deg", "name"});
    const JsonNode model = o.At("model");
    SceneObject object;
    if (model.json().is_string()) {
      const fs::path model_file = ResolvePath(model, ctx);
      std::error_code ec;
      if (!fs::is_regular_file(model_file, ec)) {
        model.Fail(fmt::format("model file '{}' not found", model_file.string()));
      }
      auto it = model_cache.find(model_file);
      if (it == model_cache.end()) {
        it = model_cache.emplace(model_file, LoadModelFile(model_file, ctx.paths, options, budget))
                 .first;
      }
      object = it->second;
      object.model_file = model_file;
    } else if (model.json().is_object()) {
      object = ParseObjectModel(model, ctx, options, budget);
    } else {
      model.Fail("expected a model file path (string) or an inline model (object)");
    }
    if (auto n = o.Find("name")) {
      object.name = n->String();
      if (object.name.empty()) n->Fail("empty name");
    }

    const JsonNode position = o.At("position");
    const std::vector<JsonNode> xyz = position.Items(2, 3);
    const double x = xyz[0].Number(), y = xyz[1].Number();
    const double lift = xyz.size() == 3 ? xyz[2].InRange(0, L::kMaxCoordinate, "m") : 0.0;
    if (std::abs(x) > scene.table.size.x() / 2 || std::abs(y) > scene.table.size.y() / 2) {
      position.Fail(fmt::format("({}, {}) is off the table (size {} x {} m)", x, y,
                                scene.table.size.x(), scene.table.size.y()));
    }
    Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
    if (auto r = o.Find("rpy_deg"))
      rpy = r->Vector3InRange(-L::kMaxAngleDeg, L::kMaxAngleDeg, "deg");
    object.world_from_object = Eigen::Isometry3d::Identity();
    object.world_from_object.linear() =
        RotationFromRpy(rpy.x() * kDegToRad, rpy.y() * kDegToRad, rpy.z() * kDegToRad);
    double z = 0;
    if (auto zn = o.Find("z")) {
      if (xyz.size() == 3) {
        zn->Fail("give either position[2] (lift of the lowest point) or z (frame origin)");
      }
      z = zn->InRange(-L::kMaxCoordinate, L::kMaxCoordinate, "m");
    } else {
      z = lift - LowestPointZ(object);  // lowest point on the table (plus the lift)
    }
    object.world_from_object.translation() = Eigen::Vector3d(x, y, z);
    scene.objects.push_back(std::move(object));
  }
  budget.BakeAll();
  budget.SetAlbedo(scene.table.part.material);
  for (SceneObject& object : scene.objects) {
    for (MeshPart& part : object.parts) budget.SetAlbedo(part.material);
  }
  return scene;
}

}  // namespace ecvgrasp
