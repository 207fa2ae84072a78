// SPDX-License-Identifier: MIT
// Scene files (ecvgrasp-scene/1) and object model files: parsing, validation, tessellation.
// The schema is documented in scenes/README.md; errors name the file and the JSON field.
#pragma once

#include <filesystem>

#include "core/scene/scene.h"

namespace ecvgrasp {

struct SceneLoadOptions {
  // Folder that relative paths may not leave. Empty: the nearest folder, from the scene
  // file's own upwards, that holds an `objects/` folder; else the scene file's folder.
  std::filesystem::path root;
  // Texture resolution for procedural textures, texels per metre.
  double texels_per_metre = 2000;
};

// Throws InputError("<file>", "<field>", "what") on any problem.
Scene LoadScene(const std::filesystem::path& scene_file, const SceneLoadOptions& options = {});

}  // namespace ecvgrasp
