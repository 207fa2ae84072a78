// SPDX-License-Identifier: MIT
// Meshes from any file format assimp reads (OBJ, PLY, STL, glTF/GLB, ...), with their image
// textures (external files and glTF embedded/binary ones) as linear-RGB textures, else vertex
// colours or the material's diffuse colour.
#pragma once

#include <filesystem>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/scene_paths.h"

namespace ecvgrasp {

struct MeshLoadOptions {
  double scale = 1.0;  // multiplies the file's coordinates (e.g. 0.001 for millimetres)
  // Which external texture files may be read (default: any).
  ScenePaths paths;
};

// Loads all meshes of the file (node transforms applied) as one MeshPart per assimp mesh,
// triangulated, with identical vertices joined and normals generated where missing; UVs use
// the scene.h convention ((0,0) = top-left of the texture). Throws InputError(mesh_file, "",
// what) for a missing, unreadable or corrupt file, a file without triangles, or a missing
// texture file.
std::vector<MeshPart> LoadMeshFile(const std::filesystem::path& mesh_file,
                                   const MeshLoadOptions& options = {});

}  // namespace ecvgrasp
