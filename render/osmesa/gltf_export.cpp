// SPDX-License-Identifier: MIT
#include "render/osmesa/gltf_export.h"

#include <assimp/GltfMaterial.h>
#include <assimp/material.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <assimp/Exporter.hpp>
#include <memory>

#include "core/common/errors.h"
#include "core/common/units.h"

namespace ecvgrasp {
namespace {

enum Material { kOpaque = 0, kTranslucent = 1, kLines = 2, kMaterialCount = 3 };

aiMaterial* MakeMaterial(const char* name, bool blend) {
  auto* m = new aiMaterial();
  const aiString n(name);
  m->AddProperty(&n, AI_MATKEY_NAME);
  const aiColor4D white(1, 1, 1, 1);
  m->AddProperty(&white, 1, AI_MATKEY_BASE_COLOR);
  m->AddProperty(&white, 1, AI_MATKEY_COLOR_DIFFUSE);
  const float metallic = 0.0f, roughness = 0.8f;
  m->AddProperty(&metallic, 1, AI_MATKEY_METALLIC_FACTOR);
  m->AddProperty(&roughness, 1, AI_MATKEY_ROUGHNESS_FACTOR);
  if (blend) {
    const aiString mode("BLEND");
    m->AddProperty(&mode, AI_MATKEY_GLTF_ALPHAMODE);
  }
  const int two_sided = 1;
  m->AddProperty(&two_sided, 1, AI_MATKEY_TWOSIDED);
  return m;
}

aiMesh* MeshFromTriangles(const TriangleBatch& b, const std::string& name) {
  auto* m = new aiMesh();
  m->mName = aiString(name);
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mMaterialIndex = b.translucent ? kTranslucent : kOpaque;
  const unsigned n = static_cast<unsigned>(b.positions.size());
  m->mNumVertices = n;
  m->mVertices = new aiVector3D[n];
  m->mNormals = new aiVector3D[n];
  m->mColors[0] = new aiColor4D[n];
  for (unsigned i = 0; i < n; ++i) {
    m->mVertices[i] = aiVector3D(b.positions[i].x(), b.positions[i].y(), b.positions[i].z());
    m->mNormals[i] = aiVector3D(b.normals[i].x(), b.normals[i].y(), b.normals[i].z());
    m->mColors[0][i] =
        aiColor4D(b.colours[i].x(), b.colours[i].y(), b.colours[i].z(), b.colours[i].w());
  }
  m->mNumFaces = n / 3;
  m->mFaces = new aiFace[m->mNumFaces];
  for (unsigned f = 0; f < m->mNumFaces; ++f) {
    m->mFaces[f].mNumIndices = 3;
    m->mFaces[f].mIndices = new unsigned[3]{3 * f, 3 * f + 1, 3 * f + 2};
  }
  return m;
}

aiMesh* MeshFromLines(const LineBatch& b, const std::string& name) {
  auto* m = new aiMesh();
  m->mName = aiString(name);
  m->mPrimitiveTypes = aiPrimitiveType_LINE;
  m->mMaterialIndex = kLines;
  const unsigned n = static_cast<unsigned>(b.positions.size());
  m->mNumVertices = n;
  m->mVertices = new aiVector3D[n];
  m->mColors[0] = new aiColor4D[n];
  for (unsigned i = 0; i < n; ++i) {
    m->mVertices[i] = aiVector3D(b.positions[i].x(), b.positions[i].y(), b.positions[i].z());
    m->mColors[0][i] =
        aiColor4D(b.colours[i].x(), b.colours[i].y(), b.colours[i].z(), b.colours[i].w());
  }
  m->mNumFaces = n / 2;
  m->mFaces = new aiFace[m->mNumFaces];
  for (unsigned f = 0; f < m->mNumFaces; ++f) {
    m->mFaces[f].mNumIndices = 2;
    m->mFaces[f].mIndices = new unsigned[2]{2 * f, 2 * f + 1};
  }
  return m;
}

aiMatrix4x4 ToAssimp(const Eigen::Isometry3d& t) {
  const Eigen::Matrix4d m = t.matrix();
  return aiMatrix4x4(static_cast<float>(m(0, 0)), static_cast<float>(m(0, 1)),
                     static_cast<float>(m(0, 2)), static_cast<float>(m(0, 3)),
                     static_cast<float>(m(1, 0)), static_cast<float>(m(1, 1)),
                     static_cast<float>(m(1, 2)), static_cast<float>(m(1, 3)),
                     static_cast<float>(m(2, 0)), static_cast<float>(m(2, 1)),
                     static_cast<float>(m(2, 2)), static_cast<float>(m(2, 3)), 0, 0, 0, 1);
}

// Builds the aiNode for `node`, appending its meshes to `meshes`.
aiNode* BuildNode(const ExportNode& node, std::vector<aiMesh*>& meshes) {
  auto* out = new aiNode(node.name);
  out->mTransformation = ToAssimp(node.parent_from_node);
  std::vector<unsigned> mine;
  int k = 0;
  for (const TriangleBatch& b : node.draw.triangles()) {
    if (b.positions.empty()) continue;
    mine.push_back(static_cast<unsigned>(meshes.size()));
    meshes.push_back(MeshFromTriangles(b, fmt::format("{} triangles {}", node.name, k++)));
  }
  k = 0;
  for (const LineBatch& b : node.draw.lines()) {
    if (b.positions.empty()) continue;
    mine.push_back(static_cast<unsigned>(meshes.size()));
    meshes.push_back(MeshFromLines(b, fmt::format("{} lines {}", node.name, k++)));
  }
  if (!mine.empty()) {
    out->mNumMeshes = static_cast<unsigned>(mine.size());
    out->mMeshes = new unsigned[mine.size()];
    std::copy(mine.begin(), mine.end(), out->mMeshes);
  }
  if (!node.children.empty()) {
    std::vector<aiNode*> children;
    for (const ExportNode& c : node.children) children.push_back(BuildNode(c, meshes));
    out->addChildren(static_cast<unsigned>(children.size()), children.data());
  }
  return out;
}

void Count(const ExportNode& node, GltfCounts& counts) {
  ++counts.nodes;
  for (const TriangleBatch& b : node.draw.triangles()) counts.meshes += b.positions.empty() ? 0 : 1;
  for (const LineBatch& b : node.draw.lines()) counts.meshes += b.positions.empty() ? 0 : 1;
  for (const ExportNode& c : node.children) Count(c, counts);
}

}  // namespace

GltfCounts CountGltf(const ExportNode& root) {
  GltfCounts counts;
  counts.nodes = 1;  // the y-up root
  Count(root, counts);
  return counts;
}

void WriteGltf(const std::filesystem::path& file, const ExportNode& root) {
  auto scene = std::make_unique<aiScene>();
  std::vector<aiMesh*> meshes;
  auto* top = new aiNode("ecvgrasp (z-up world)");
  scene->mRootNode = top;
  // glTF is y-up: world z -> glTF y, world y -> glTF -z.
  Eigen::Isometry3d gltf_from_world = Eigen::Isometry3d::Identity();
  gltf_from_world.linear() = Eigen::AngleAxisd(-0.5 * kPi, Eigen::Vector3d::UnitX()).matrix();
  top->mTransformation = ToAssimp(gltf_from_world);
  aiNode* content = BuildNode(root, meshes);
  top->addChildren(1, &content);
  scene->mNumMaterials = kMaterialCount;
  scene->mMaterials = new aiMaterial*[kMaterialCount];
  scene->mMaterials[kOpaque] = MakeMaterial("opaque (vertex colours)", false);
  scene->mMaterials[kTranslucent] = MakeMaterial("translucent (vertex colours)", true);
  scene->mMaterials[kLines] = MakeMaterial("lines (vertex colours)", false);
  scene->mNumMeshes = static_cast<unsigned>(meshes.size());
  scene->mMeshes = new aiMesh*[std::max<size_t>(meshes.size(), 1)];
  std::copy(meshes.begin(), meshes.end(), scene->mMeshes);

  Assimp::Exporter exporter;
  if (exporter.Export(scene.get(), "glb2", file.string()) != aiReturn_SUCCESS) {
    throw WorkError(
        fmt::format("glTF export to '{}' failed: {}", file.string(), exporter.GetErrorString()));
  }
}

}  // namespace ecvgrasp
