// SPDX-License-Identifier: MIT
#include "core/scene/mesh_loader.h"

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/texture.h>
#include <fmt/format.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "core/common/errors.h"
#include "core/geometry/colour.h"
#include "core/scene/textures.h"

namespace ecvgrasp {
namespace {

namespace fs = std::filesystem;

// The material's image texture (diffuse, or glTF base colour) as linear RGB, or empty.
cv::Mat MaterialTexture(const aiScene& scene, const aiMaterial& material, const fs::path& mesh_file,
                        const MeshLoadOptions& options) {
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
    cv::Mat bgr;
    if (embedded->mHeight == 0) {  // compressed (PNG/JPG) bytes, mWidth long
      const cv::Mat bytes(1, static_cast<int>(embedded->mWidth), CV_8U,
                          const_cast<aiTexel*>(embedded->pcData));
      bgr = cv::imdecode(bytes, cv::IMREAD_COLOR);
    } else {  // raw BGRA texels
      const cv::Mat bgra(static_cast<int>(embedded->mHeight), static_cast<int>(embedded->mWidth),
                         CV_8UC4, const_cast<aiTexel*>(embedded->pcData));
      bgr = bgra.clone();
    }
    if (bgr.empty()) {
      throw InputError(where, "",
                       fmt::format("embedded texture '{}' cannot be decoded", name.C_Str()));
    }
    return LinearRgbFromBgr8(bgr);
  }
  const fs::path texture_file = AbsoluteNormal(mesh_file.parent_path() / fs::path(name.C_Str()));
  if (!options.paths.Allows(texture_file)) {
    throw InputError(where, "", options.paths.Refusal(fmt::format("texture '{}'", name.C_Str())));
  }
  return ReadTextureImage(texture_file, where, "");
}

}  // namespace

std::vector<MeshPart> LoadMeshFile(const fs::path& mesh_file, const MeshLoadOptions& options) {
  const std::string where = mesh_file.string();
  std::error_code ec;
  if (!fs::is_regular_file(mesh_file, ec)) throw InputError(where, "", "mesh file not found");
  if (fs::file_size(mesh_file, ec) == 0) throw InputError(where, "", "mesh file is empty");

  Assimp::Importer importer;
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
  const aiScene* scene = importer.ReadFile(mesh_file.string(), flags);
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
    scene = importer.ReadFile(mesh_file.string(), flags | aiProcess_RemoveComponent);
    if (scene == nullptr || !scene->HasMeshes()) {
      throw InputError(where, "", fmt::format("cannot read mesh: {}", importer.GetErrorString()));
    }
  }

  std::string extension = mesh_file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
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
        m.uvs.emplace_back(in.mTextureCoords[0][v].x, in.mTextureCoords[0][v].y);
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
        material.albedo = Eigen::Vector3f(diffuse.r, diffuse.g, diffuse.b).cwiseMax(0).cwiseMin(1);
      }
      if (!material_done[mat_index]) {
        material_textures[mat_index] = MaterialTexture(*scene, mat, mesh_file, options);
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
        Eigen::Vector3f rgb = Eigen::Vector3f(c.r, c.g, c.b).cwiseMax(0).cwiseMin(1);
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
