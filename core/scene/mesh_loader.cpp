// SPDX-License-Identifier: MIT
#include "core/scene/mesh_loader.h"

#include <assimp/DefaultIOSystem.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/texture.h>
#include <fmt/format.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <string_view>
#include <utility>
#include <vector>

#include "core/common/errors.h"
#include "core/geometry/colour.h"
#include "core/io/read_file.h"
#include "core/scene/textures.h"

namespace ecvgrasp {
namespace {

namespace fs = std::filesystem;

// Every file assimp opens (the mesh file, OBJ material libraries, glTF buffers) goes through
// here: only regular files (no FIFO that blocks, no /dev/zero that never ends), in the mesh
// file's own folder (its buffers and material libraries) or allowed by the scene paths, at most
// max_bytes each. Others look absent to assimp, which then reports them.
class BoundedIOSystem : public Assimp::DefaultIOSystem {
 public:
  BoundedIOSystem(ScenePaths paths, const fs::path& mesh_file, size_t max_bytes)
      : paths_(std::move(paths)), max_bytes_(max_bytes) {
    paths_.read_only.push_back(AbsoluteNormal(mesh_file).parent_path());
  }

  bool Exists(const char* file) const override { return Allowed(file); }
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (std::string_view(mode).find_first_of("wa+") != std::string_view::npos) return nullptr;
    return Allowed(file) ? Assimp::DefaultIOSystem::Open(file, mode) : nullptr;
  }

 private:
  bool Allowed(const char* file) const {
    std::error_code ec;
    const fs::path p(file);
    if (!fs::is_regular_file(p, ec) || fs::file_size(p, ec) > max_bytes_ || ec) return false;
    return paths_.Allows(AbsoluteNormal(p));
  }
  ScenePaths paths_;
  size_t max_bytes_;
};

uint32_t Le32(const std::string& b, size_t i) {
  uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(b[i + k]);
  return v;
}

// Bytes of one element of a glTF accessor (componentType x type); 64 for unknown ones.
size_t GltfElementBytes(const nlohmann::json& accessor) {
  const int component = accessor.value("componentType", 0);
  const size_t component_bytes = component == 5120 || component == 5121   ? 1
                                 : component == 5122 || component == 5123 ? 2
                                 : component == 5125 || component == 5126 ? 4
                                                                          : 4;
  const std::string type = accessor.value("type", std::string());
  const size_t n = type == "SCALAR"                   ? 1
                   : type == "VEC2"                   ? 2
                   : type == "VEC3"                   ? 3
                   : type == "VEC4" || type == "MAT2" ? 4
                   : type == "MAT3"                   ? 9
                                                      : 16;
  return component_bytes * n;
}

// PLY and OFF headers state element counts that assimp allocates for before it reads the body:
// counts the rest of the file cannot hold, or beyond the bounds, are refused up front.
std::vector<std::string> Tokens(std::string_view line) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) out.emplace_back(line.substr(start, i - start));
  }
  return out;
}

// A non-negative decimal count, or -1.
double Count(const std::string& token) {
  if (token.empty() || token.size() > 19 ||
      !std::all_of(token.begin(), token.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return -1;
  }
  return std::stod(token);
}

void CheckElementCounts(const std::string& where, const char* format, double vertices, double faces,
                        double needed_bytes, size_t body_bytes, const MeshLoadOptions& options) {
  if (vertices > static_cast<double>(options.max_vertices) ||
      faces > static_cast<double>(options.max_triangles)) {
    throw InputError(
        where, "",
        fmt::format("{} header claims {} vertices and {} faces, more than {} or {}", format,
                    vertices, faces, options.max_vertices, options.max_triangles));
  }
  if (needed_bytes > static_cast<double>(body_bytes)) {
    throw InputError(where, "",
                     fmt::format("{} header claims {} vertices and {} faces, more than the "
                                 "file's {} can hold",
                                 format, vertices, faces, ByteSize(body_bytes)));
  }
}

void CheckPlyHeader(const std::string& bytes, const std::string& where,
                    const MeshLoadOptions& options) {
  if (bytes.compare(0, 3, "ply") != 0) return;  // assimp reports
  // assimp 5.2's PLY reader runs past the end of a header without end_header (a crash), and
  // only sees end_header as a line of its own: "element face 10end_header" is not one.
  size_t end = std::string::npos;
  for (size_t line = 0; line < bytes.size();) {
    const size_t start = bytes.find_first_not_of(" \t\r", line);
    if (start != std::string::npos && bytes.compare(start, 10, "end_header") == 0 &&
        (start + 10 == bytes.size() ||
         std::isspace(static_cast<unsigned char>(bytes[start + 10])))) {
      end = start;
      break;
    }
    const size_t eol = bytes.find('\n', line);
    if (eol == std::string::npos) break;
    line = eol + 1;
  }
  if (end == std::string::npos) throw InputError(where, "", "PLY header without end_header");
  const size_t body_start = bytes.find('\n', end);
  const size_t body = body_start == std::string::npos ? 0 : bytes.size() - body_start - 1;
  bool ascii = true;
  double vertices = 0, faces = 0, needed = 0, tokens = 0;
  double count = 0;       // of the current element
  double item_bytes = 0;  // least bytes of one item of the current element (binary)
  double item_tokens = 0;
  const auto close_element = [&] {
    needed += count * item_bytes;
    tokens += count * item_tokens;
  };
  size_t pos = 0;
  while (pos < end) {
    const size_t eol = std::min(bytes.find('\n', pos), end);
    const std::vector<std::string> t = Tokens(std::string_view(bytes).substr(pos, eol - pos));
    pos = eol + 1;
    if (t.empty()) continue;
    if (t[0] == "format" && t.size() >= 2) {
      ascii = t[1] == "ascii";
    } else if (t[0] == "element" && t.size() >= 3) {
      close_element();
      count = Count(t[2]);
      // assimp reads the leading digits of "100000000m" and allocates for them.
      if (count < 0) {
        throw InputError(where, "",
                         fmt::format("PLY header: element {} count '{}' is not a count",
                                     OneLine(t[1]), OneLine(t[2])));
      }
      item_bytes = item_tokens = 0;
      if (t[1] == "vertex") vertices += count;
      if (t[1] == "face") faces += count;
    } else if (t[0] == "property" && t.size() >= 3) {
      const std::string& type = t[1] == "list" ? t[2] : t[1];
      const int size = type == "char" || type == "uchar" || type == "int8" || type == "uint8" ? 1
                       : type == "short" || type == "ushort" || type == "int16" || type == "uint16"
                           ? 2
                       : type == "double" || type == "float64" ? 8
                                                               : 4;
      item_bytes += size;  // a list holds at least its length
      item_tokens += 1;
    }
  }
  close_element();
  // ASCII: every value at least one character and one separator (but the very last).
  if (ascii) needed = std::max(0.0, 2 * tokens - 1);
  CheckElementCounts(where, "PLY", vertices, faces, needed, body, options);
}

void CheckOffHeader(const std::string& bytes, const std::string& where,
                    const MeshLoadOptions& options) {
  // "[C|N|ST|4]OFF" then vertex, face and edge counts, with '#' comments anywhere.
  std::vector<std::string> t;
  size_t pos = 0;
  while (pos < bytes.size() && t.size() < 4) {
    size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) eol = bytes.size();
    std::string_view line = std::string_view(bytes).substr(pos, eol - pos);
    line = line.substr(0, line.find('#'));
    for (std::string& token : Tokens(line)) t.push_back(std::move(token));
    pos = eol + 1;
  }
  if (t.empty() || t[0].size() < 3 || t[0].compare(t[0].size() - 3, 3, "OFF") != 0) return;
  // nOFF states a dimension before the counts.
  if (t.size() < 3 || (t[0].size() >= 4 && t[0][t[0].size() - 4] == 'n')) return;
  const double vertices = Count(t[1]), faces = Count(t[2]);
  if (vertices < 0 || faces < 0) {
    // assimp would read the leading digits of "100000000m" and allocate for them.
    throw InputError(where, "",
                     fmt::format("OFF header: counts '{}' and '{}' are not counts", OneLine(t[1]),
                                 OneLine(t[2])));
  }
  const size_t body = pos < bytes.size() ? bytes.size() - pos : 0;
  // "x y z" per vertex, at least a count per face, each value a character and a separator.
  CheckElementCounts(where, "OFF", vertices, faces, 6 * vertices + 2 * faces - 1, body, options);
}

// A glTF collection (accessors, meshes, nodes...) by id: glTF 2.0 stores arrays referenced by
// index, glTF 1.0 objects referenced by name; both become id -> element here.
using GltfIndex = std::map<std::string, const nlohmann::json*>;

GltfIndex GltfCollection(const nlohmann::json& gltf, const char* key) {
  GltfIndex out;
  const auto it = gltf.find(key);
  if (it == gltf.end()) return out;
  if (it->is_array()) {
    for (size_t i = 0; i < it->size(); ++i) out.emplace(std::to_string(i), &(*it)[i]);
  } else if (it->is_object()) {
    for (const auto& item : it->items()) out.emplace(item.key(), &item.value());
  }
  return out;
}

// The id a reference names (an index in 2.0, a name in 1.0), or "" when it is neither.
std::string GltfRef(const nlohmann::json& ref) {
  if (ref.is_number_unsigned()) return std::to_string(ref.get<unsigned long long>());
  if (ref.is_string()) return ref.get<std::string>();
  return "";
}

// Elements of a list of references, or of the one reference `j` itself.
std::vector<std::string> GltfRefs(const nlohmann::json& j) {
  std::vector<std::string> out;
  if (j.is_array()) {
    for (const nlohmann::json& r : j) out.push_back(GltfRef(r));
  } else {
    out.push_back(GltfRef(j));
  }
  return out;
}

// The glTF JSON (a .gltf file, or a .glb's JSON chunk) is checked before assimp builds its
// scene: accessors and buffers no larger than a file may be, node trees that are trees (no
// cycles, at most 64 deep) and meshes that, instanced by every node that names them, stay
// within the vertex and triangle bounds. Anything else malformed is left to assimp to report.
void CheckGltf(const std::string& bytes, bool binary, const std::string& where,
               const MeshLoadOptions& options) {
  constexpr size_t kMaxJsonBytes = size_t{16} << 20;
  std::string_view text(bytes);
  if (binary) {
    if (bytes.size() < 20 || bytes.compare(0, 4, "glTF") != 0) return;
    // assimp allocates what the header and chunk headers claim before reading the chunks (a
    // 229-byte file claiming a 1.8 GB chunk ran out of memory; found by tests/fuzz).
    if (Le32(bytes, 8) > bytes.size()) {
      throw InputError(where, "",
                       fmt::format("GLB header claims {} bytes, more than the file's {}",
                                   Le32(bytes, 8), bytes.size()));
    }
    for (size_t at = 12; at + 8 <= bytes.size();) {
      const size_t chunk = Le32(bytes, at);
      if (chunk > bytes.size() - at - 8) {
        throw InputError(where, "",
                         fmt::format("GLB chunk at byte {} claims {} bytes, more than the file's "
                                     "{} hold",
                                     at, chunk, bytes.size()));
      }
      at += 8 + chunk;
    }
    const size_t length = Le32(bytes, 12);
    text = text.substr(20, length);
  }
  if (text.size() > kMaxJsonBytes) {
    throw InputError(where, "",
                     fmt::format("glTF JSON is {}, more than {}", ByteSize(text.size()),
                                 ByteSize(kMaxJsonBytes)));
  }
  const nlohmann::json gltf = nlohmann::json::parse(text, nullptr, false);
  if (gltf.is_discarded() || !gltf.is_object()) return;
  const auto member = [](const nlohmann::json* j, const char* key) -> const nlohmann::json* {
    if (j == nullptr || !j->is_object()) return nullptr;
    const auto it = j->find(key);
    return it == j->end() ? nullptr : &*it;
  };

  std::map<std::string, long long> counts;
  for (const auto& [id, a] : GltfCollection(gltf, "accessors")) {
    const nlohmann::json* count = member(a, "count");
    const long long n = count && count->is_number_unsigned() ? count->get<long long>() : 0;
    const double bytes_needed = static_cast<double>(n) * static_cast<double>(GltfElementBytes(*a));
    if (bytes_needed > static_cast<double>(options.max_file_bytes)) {
      throw InputError(where, "",
                       fmt::format("glTF accessor {} holds {} elements, more than a {} file can",
                                   id, n, ByteSize(options.max_file_bytes)));
    }
    counts[id] = n;
  }
  for (const auto& [id, b] : GltfCollection(gltf, "buffers")) {
    const nlohmann::json* length = member(b, "byteLength");
    if (length && length->is_number() &&
        length->get<double>() > static_cast<double>(options.max_file_bytes)) {
      throw InputError(
          where, "",
          fmt::format("glTF buffer {} is larger than {}", id, ByteSize(options.max_file_bytes)));
    }
  }
  const auto count_of = [&](const nlohmann::json* ref) -> long long {
    if (ref == nullptr) return 0;
    const auto it = counts.find(GltfRef(*ref));
    return it == counts.end() ? 0 : it->second;
  };
  // Vertices and indices of each mesh (morph targets are copies of the vertices).
  std::map<std::string, std::pair<long long, long long>> mesh_size;
  for (const auto& [id, m] : GltfCollection(gltf, "meshes")) {
    long long vertices = 0, indices = 0;
    const nlohmann::json* primitives = member(m, "primitives");
    if (primitives && primitives->is_array()) {
      for (const nlohmann::json& p : *primitives) {
        vertices += count_of(member(member(&p, "attributes"), "POSITION"));
        indices += count_of(member(&p, "indices"));
        const nlohmann::json* targets = member(&p, "targets");
        if (targets && targets->is_array()) {
          for (const nlohmann::json& t : *targets) vertices += count_of(member(&t, "POSITION"));
        }
      }
    }
    mesh_size[id] = {vertices, indices};
  }
  // Walk every node tree from its roots (nodes nobody names as a child, and the scenes' nodes).
  const GltfIndex nodes = GltfCollection(gltf, "nodes");
  const auto children_of = [&](const nlohmann::json* node) {
    std::vector<std::string> out;
    if (const nlohmann::json* c = member(node, "children"); c && c->is_array()) {
      for (const std::string& id : GltfRefs(*c)) {
        if (nodes.count(id)) out.push_back(id);
      }
    }
    return out;
  };
  std::set<std::string> children;
  for (const auto& [id, node] : nodes) {
    for (const std::string& c : children_of(node)) children.insert(c);
  }
  std::vector<std::pair<std::string, int>> stack;  // node, depth
  for (const auto& [id, node] : nodes) {
    if (!children.count(id)) stack.emplace_back(id, 0);
  }
  for (const auto& [id, sc] : GltfCollection(gltf, "scenes")) {
    if (const nlohmann::json* list = member(sc, "nodes"); list && list->is_array()) {
      for (const std::string& n : GltfRefs(*list)) {
        if (nodes.count(n)) stack.emplace_back(n, 0);
      }
    }
  }
  constexpr int kMaxDepth = 64;
  constexpr long long kMaxNodeVisits = 1 << 16;
  long long visits = 0, vertices = 0, indices = 0;
  while (!stack.empty()) {
    const auto [id, depth] = stack.back();
    stack.pop_back();
    if (depth > kMaxDepth) {
      throw InputError(
          where, "", fmt::format("glTF node tree deeper than {} (or a cycle of nodes)", kMaxDepth));
    }
    if (++visits > kMaxNodeVisits) {
      throw InputError(where, "",
                       fmt::format("glTF scene has more than {} node instances", kMaxNodeVisits));
    }
    const nlohmann::json* node = nodes.at(id);
    for (const char* key : {"mesh", "meshes"}) {  // 2.0 and 1.0
      const nlohmann::json* meshes = member(node, key);
      if (meshes == nullptr) continue;
      for (const std::string& m : GltfRefs(*meshes)) {
        const auto it = mesh_size.find(m);
        if (it == mesh_size.end()) continue;
        vertices += it->second.first;
        indices += it->second.second;
      }
    }
    if (vertices > options.max_vertices || indices > 3 * options.max_triangles) {
      throw InputError(where, "",
                       fmt::format("glTF meshes, with their instances, hold more than {} vertices "
                                   "or {} triangles",
                                   options.max_vertices, options.max_triangles));
    }
    for (const std::string& c : children_of(node)) stack.emplace_back(c, depth + 1);
  }
}

// The material's image texture (diffuse, or glTF base colour) as linear RGB, or empty.
cv::Mat MaterialTexture(const aiScene& scene, const aiMaterial& material, const fs::path& mesh_file,
                        const MeshLoadOptions& options, long long& texels_left) {
  aiString name;
  bool found = false;
  for (aiTextureType type : {aiTextureType_DIFFUSE, aiTextureType_BASE_COLOR}) {
    if (material.GetTextureCount(type) > 0 && material.GetTexture(type, 0, &name) == AI_SUCCESS) {
      found = true;
      break;
    }
  }
  if (!found || name.length == 0) return {};
  const std::string where = mesh_file.string();
  if (const aiTexture* embedded = scene.GetEmbeddedTexture(name.C_Str())) {
    const std::string label = fmt::format("embedded texture '{}'", name.C_Str());
    if (embedded->mHeight == 0) {  // compressed (PNG/JPG) bytes, mWidth long
      const std::string bytes(reinterpret_cast<const char*>(embedded->pcData), embedded->mWidth);
      return DecodeTextureImage(bytes, where, "", label, &texels_left);
    }
    // Raw BGRA texels.
    const long long texels = static_cast<long long>(embedded->mWidth) * embedded->mHeight;
    if (embedded->mWidth > 16384 || embedded->mHeight > 16384 || texels > texels_left) {
      throw InputError(where, "",
                       fmt::format("{} is {} x {} texels, more than the texture budget", label,
                                   embedded->mWidth, embedded->mHeight));
    }
    texels_left -= texels;
    const cv::Mat bgra(static_cast<int>(embedded->mHeight), static_cast<int>(embedded->mWidth),
                       CV_8UC4, const_cast<aiTexel*>(embedded->pcData));
    return LinearRgbFromBgr8(bgra);
  }
  const fs::path texture_file = AbsoluteNormal(mesh_file.parent_path() / fs::path(name.C_Str()));
  if (!options.paths.Allows(texture_file)) {
    throw InputError(where, "", options.paths.Refusal(fmt::format("texture '{}'", name.C_Str())));
  }
  return ReadTextureImage(texture_file, where, "", &texels_left);
}

// Reads the file without post-processing, checks every face (1 or more vertex indices, all in
// range) and sets each mesh's primitive types from its faces, then post-processes with
// `flags`. assimp's post-processing trusts what the readers produced, and a damaged file does
// not hold what it declares: a binary PLY whose header lost a property gives faces without
// indices under a mesh typed as polygons, and TriangulateProcess aborts on an assertion
// (found by tests/fuzz; regression case tests/data/malformed/ply_empty_faces.json).
const aiScene* ImportChecked(Assimp::Importer& importer, const fs::path& file, unsigned flags) {
  const aiScene* raw = importer.ReadFile(file.string(), 0);
  if (raw == nullptr) return nullptr;
  // The importer owns the scene it allocated; only its interface hands it out as const.
  aiScene* scene = const_cast<aiScene*>(raw);
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    aiMesh* mesh = scene->mMeshes ? scene->mMeshes[i] : nullptr;
    if (mesh == nullptr || mesh->mFaces == nullptr) continue;  // ValidateDataStructure reports
    unsigned types = 0;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      const unsigned n = face.mNumIndices;
      if (n == 0 || face.mIndices == nullptr) {
        throw InputError(file.string(), "",
                         fmt::format("cannot read mesh: face {} of mesh {} has no vertices", f, i));
      }
      for (unsigned k = 0; k < n; ++k) {
        if (face.mIndices[k] >= mesh->mNumVertices) {
          throw InputError(file.string(), "",
                           fmt::format("cannot read mesh: face {} of mesh {} names vertex {} of "
                                       "{}",
                                       f, i, face.mIndices[k], mesh->mNumVertices));
        }
      }
      if (n == 1) types |= aiPrimitiveType_POINT;
      if (n == 2) types |= aiPrimitiveType_LINE;
      if (n == 3) types |= aiPrimitiveType_TRIANGLE;
      if (n > 3) types |= aiPrimitiveType_POLYGON;
    }
    mesh->mPrimitiveTypes = types;
  }
  return importer.ApplyPostProcessing(flags);
}

}  // namespace

std::vector<MeshPart> LoadMeshFile(const fs::path& mesh_file, const MeshLoadOptions& options) {
  const std::string where = mesh_file.string();
  std::error_code ec;
  if (!fs::is_regular_file(mesh_file, ec)) throw InputError(where, "", "mesh file not found");
  std::string extension = mesh_file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (std::find(std::begin(kMeshExtensions), std::end(kMeshExtensions), extension) ==
      std::end(kMeshExtensions)) {
    throw InputError(where, "",
                     fmt::format("mesh format '{}' is not read (use OBJ, PLY, STL, OFF, glTF or "
                                 "GLB)",
                                 extension));
  }
  const std::string bytes = ReadFileBytes(mesh_file, options.max_file_bytes);
  if (bytes.empty()) throw InputError(where, "", "mesh file is empty");
  if (extension == ".gltf" || extension == ".glb") {
    CheckGltf(bytes, extension == ".glb", where, options);
  } else if (extension == ".ply") {
    CheckPlyHeader(bytes, where, options);
  } else if (extension == ".off") {
    CheckOffHeader(bytes, where, options);
  }

  Assimp::Importer importer;
  importer.SetIOHandler(new BoundedIOSystem(options.paths, mesh_file, options.max_file_bytes));
  // Points and lines are not surfaces: drop them rather than failing on mixed files.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // Generated normals stay sharp across edges of more than 60 degrees (box-like meshes).
  importer.SetPropertyFloat(AI_CONFIG_PP_GSN_MAX_SMOOTHING_ANGLE, 60.0f);
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS);
  const unsigned flags = aiProcess_Triangulate | aiProcess_GenSmoothNormals |
                         aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                         aiProcess_SortByPType | aiProcess_FlipUVs |
                         aiProcess_ValidateDataStructure;
  const aiScene* scene = ImportChecked(importer, mesh_file, flags);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 || !scene->HasMeshes()) {
    const std::string error = importer.GetErrorString();
    throw InputError(where, "",
                     fmt::format("cannot read mesh: {}", error.empty() ? "no meshes" : error));
  }
  // Files may carry zero normals (STL writers often leave "facet normal 0 0 0"): then read the
  // file again without its normals and let assimp generate them.
  const auto has_bad_normals = [](const aiScene& s) {
    for (unsigned i = 0; i < s.mNumMeshes; ++i) {
      const aiMesh& m = *s.mMeshes[i];
      if (!m.HasNormals()) continue;
      for (unsigned v = 0; v < m.mNumVertices; ++v) {
        const aiVector3D& n = m.mNormals[v];
        if (!(n.SquareLength() > 1e-12f) || !std::isfinite(n.SquareLength())) return true;
      }
    }
    return false;
  };
  if (has_bad_normals(*scene)) {
    scene = ImportChecked(importer, mesh_file, flags | aiProcess_RemoveComponent);
    if (scene == nullptr || !scene->HasMeshes()) {
      throw InputError(where, "", fmt::format("cannot read mesh: {}", importer.GetErrorString()));
    }
  }

  long long vertices = 0, triangles = 0;
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    vertices += scene->mMeshes[mi]->mNumVertices;
    triangles += scene->mMeshes[mi]->mNumFaces;
  }
  if (vertices > options.max_vertices || triangles > options.max_triangles) {
    throw InputError(where, "",
                     fmt::format("mesh has {} vertices and {} triangles, more than {} or {}",
                                 vertices, triangles, options.max_vertices, options.max_triangles));
  }
  long long texels_left = options.max_texture_texels;

  const bool linear_vertex_colours = extension == ".gltf" || extension == ".glb";

  std::vector<MeshPart> parts;
  std::vector<cv::Mat> material_textures(scene->mNumMaterials);
  std::vector<bool> material_done(scene->mNumMaterials, false);
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh& in = *scene->mMeshes[mi];
    if ((in.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0 || in.mNumFaces == 0) continue;
    MeshPart part;
    TriangleMesh& m = part.mesh;
    m.vertices.reserve(in.mNumVertices);
    for (unsigned v = 0; v < in.mNumVertices; ++v) {
      const aiVector3D& p = in.mVertices[v];
      const Eigen::Vector3d scaled = Eigen::Vector3d(p.x, p.y, p.z) * options.scale;
      if (!scaled.allFinite())
        throw InputError(where, "", "mesh has non-finite vertex coordinates");
      m.vertices.push_back(scaled.cast<float>());
      if (in.HasNormals()) {
        Eigen::Vector3f n(in.mNormals[v].x, in.mNormals[v].y, in.mNormals[v].z);
        // A negative scale mirrors the mesh; normals stay unit either way.
        n = (n * static_cast<float>(options.scale > 0 ? 1 : -1)).normalized();
        m.normals.push_back(n.allFinite() ? n : Eigen::Vector3f::UnitZ());
      }
      if (in.HasTextureCoords(0)) {
        const Eigen::Vector2f uv(in.mTextureCoords[0][v].x, in.mTextureCoords[0][v].y);
        if (!uv.allFinite()) throw InputError(where, "", "mesh has non-finite texture coordinates");
        m.uvs.push_back(uv);
      }
    }
    for (unsigned f = 0; f < in.mNumFaces; ++f) {
      const aiFace& face = in.mFaces[f];
      if (face.mNumIndices != 3) continue;
      m.triangles.emplace_back(static_cast<int>(face.mIndices[0]),
                               static_cast<int>(face.mIndices[1]),
                               static_cast<int>(face.mIndices[2]));
    }
    if (m.triangles.empty()) continue;

    Material& material = part.material;
    const unsigned mat_index = in.mMaterialIndex;
    if (mat_index < scene->mNumMaterials) {
      const aiMaterial& mat = *scene->mMaterials[mat_index];
      aiColor4D diffuse;
      if (mat.Get(AI_MATKEY_BASE_COLOR, diffuse) == AI_SUCCESS ||
          mat.Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS) {
        const Eigen::Vector3f rgb(diffuse.r, diffuse.g, diffuse.b);
        if (rgb.allFinite()) material.albedo = rgb.cwiseMax(0).cwiseMin(1);
      }
      if (!material_done[mat_index]) {
        material_textures[mat_index] =
            MaterialTexture(*scene, mat, mesh_file, options, texels_left);
        material_done[mat_index] = true;
      }
      if (!material_textures[mat_index].empty() && !m.uvs.empty()) {
        material.texture = std::make_shared<const cv::Mat>(material_textures[mat_index]);
        const cv::Scalar mean = cv::mean(material_textures[mat_index]);
        material.albedo = Eigen::Vector3f(static_cast<float>(mean[0]), static_cast<float>(mean[1]),
                                          static_cast<float>(mean[2]));
      }
    }
    if (!material.texture && in.HasVertexColors(0)) {
      // Vertex colours become the albedo per vertex; the material albedo is their mean for
      // consumers that use one colour. glTF stores them linear (its specification); PLY, OBJ
      // and most other formats store display (sRGB) colours, usually as bytes.
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      m.colours.reserve(in.mNumVertices);
      for (unsigned v = 0; v < in.mNumVertices; ++v) {
        const aiColor4D& c = in.mColors[0][v];
        Eigen::Vector3f rgb(c.r, c.g, c.b);
        if (!rgb.allFinite()) throw InputError(where, "", "mesh has non-finite vertex colours");
        rgb = rgb.cwiseMax(0).cwiseMin(1);
        if (!linear_vertex_colours) {
          for (int k = 0; k < 3; ++k) rgb[k] = SrgbToLinear(rgb[k]);
        }
        m.colours.push_back(rgb);
        sum += rgb;
      }
      material.albedo = sum / static_cast<float>(in.mNumVertices);
    }
    parts.push_back(std::move(part));
  }
  if (parts.empty()) throw InputError(where, "", "mesh file holds no triangles");
  return parts;
}

}  // namespace ecvgrasp
