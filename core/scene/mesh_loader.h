// SPDX-License-Identifier: MIT
// Meshes from any file format assimp reads (OBJ, PLY, STL, glTF/GLB, ...), with their image
// textures (external files and glTF embedded/binary ones) as linear-RGB textures, else vertex
// colours or the material's diffuse colour.
#pragma once

#include <cstddef>
#include <filesystem>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/scene_paths.h"

namespace ecvgrasp {

struct MeshLoadOptions {
  double scale = 1.0;  // multiplies the file's coordinates (e.g. 0.001 for millimetres)
  // Which external files (textures, OBJ material libraries, glTF buffers) may be read
  // (default: any).
  ScenePaths paths;
  // Resource bounds (scenes/README.md, "Bounds"): each file read (the mesh file and every file
  // it names) at most max_file_bytes; at most max_triangles triangles and max_vertices vertices
  // over all meshes of the file, after node instances are expanded; image textures at most
  // max_texture_texels pixels together.
  size_t max_file_bytes = size_t{64} << 20;
  long long max_triangles = 1LL << 20;
  long long max_vertices = 1LL << 21;
  long long max_texture_texels = 1LL << 26;
};

// File name extensions LoadMeshFile reads: formats whose size in memory the file size bounds.
// Compressed containers (FBX, 3MF, ZAE, ...) can inflate a small file to gigabytes inside
// assimp before anything can be checked, so they are refused.
inline constexpr const char* kMeshExtensions[] = {".obj", ".ply", ".stl", ".off", ".gltf", ".glb"};

// Loads all meshes of the file (node transforms applied) as one MeshPart per assimp mesh,
// triangulated, with identical vertices joined and normals generated where missing; UVs use
// the scene.h convention ((0,0) = top-left of the texture). Throws InputError(mesh_file, "",
// what) for a missing, unreadable, corrupt or unsupported file, one beyond the bounds in
// `options`, a file without triangles, or a missing texture file.
std::vector<MeshPart> LoadMeshFile(const std::filesystem::path& mesh_file,
                                   const MeshLoadOptions& options = {});

}  // namespace ecvgrasp
