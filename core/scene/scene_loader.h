// SPDX-License-Identifier: MIT
// Scene files (ecvgrasp-scene/1) and object model files: parsing, validation, tessellation.
// The schema is documented in scenes/README.md; errors name the file and the JSON field.
#pragma once

#include <filesystem>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/scene_limits.h"

namespace ecvgrasp {

struct SceneLoadOptions {
  // Folder that relative paths may not leave. Empty: the nearest folder, from the scene
  // file's own upwards, that holds an `objects/` folder; else the scene file's folder.
  std::filesystem::path root;
  // Further folders a scene may read meshes, models and textures from, by absolute or
  // relative path (`--scene-root DIR`); see scene_paths.h.
  std::vector<std::filesystem::path> read_only_roots;
  // Texture resolution for procedural textures, texels per metre.
  double texels_per_metre = 2000;
  int max_texture_side = 2048;  // texels, cap on either side of a baked texture
  // Segments around round shapes (cylinders, revolution solids): 96 keeps the silhouette of a
  // 3.3 cm can within 0.02 mm of the true circle, far below a pixel at 0.6 m.
  int round_segments = 96;

  template <class V>
  void Visit(V&& v) {
    v("texels_per_metre", texels_per_metre, "1/m: procedural texture density");
    v("max_texture_side", max_texture_side, "texels: cap on a baked texture's side");
    v("round_segments", round_segments, "segments around cylinders and revolution solids");
  }
  void Check() const;  // throws InputError("--set", "scene.<field>", ...)
};

// Throws InputError("<file>", "<field>", "what") on any problem.
Scene LoadScene(const std::filesystem::path& scene_file, const SceneLoadOptions& options = {});

// One object model file on its own (shape, tessellation, textures, mass, friction), in its
// object frame: world_from_object is the identity. Root as for LoadScene, from the model file.
SceneObject LoadObjectModel(const std::filesystem::path& model_file,
                            const SceneLoadOptions& options = {});

// Lowest z (m) of the object's tessellation in the world frame: 0 for a placed object that
// rests on the table.
double LowestPointZ(const SceneObject& object);

}  // namespace ecvgrasp
