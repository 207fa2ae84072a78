// SPDX-License-Identifier: MIT
// glTF 2.0 export of a scene's 3D content (true meshes, hierarchy primitives, the hand at each
// grasp) through assimp's exporter, for Blender, MeshLab or any glTF viewer. The content is a
// tree of named nodes, each holding a DrawList in its own frame.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "render/osmesa/draw_list.h"

namespace ecvgrasp {

struct ExportNode {
  std::string name;
  DrawList draw;  // in this node's frame, metres
  Eigen::Isometry3d parent_from_node = Eigen::Isometry3d::Identity();
  std::vector<ExportNode> children;
};

struct GltfCounts {
  int nodes = 0;   // every ExportNode plus the y-up root
  int meshes = 0;  // one per non-empty triangle or line batch
};

// What WriteGltf writes for `root` (and an importer reads back).
GltfCounts CountGltf(const ExportNode& root);

// Writes `root` as binary glTF 2.0 (.glb, one self-contained file). The world is z-up and glTF
// is y-up, so a top node named "ecvgrasp (z-up world)" rotates the content -90 deg about x;
// viewers then show the table horizontal. Each triangle batch becomes a mesh with normals and
// linear-RGB vertex colours (COLOR_0), each line batch a mesh of GL lines (glTF has no line
// width); translucent batches use a material with alphaMode BLEND. Throws WorkError naming the
// file when assimp fails.
void WriteGltf(const std::filesystem::path& file, const ExportNode& root);

}  // namespace ecvgrasp
