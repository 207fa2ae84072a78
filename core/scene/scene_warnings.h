// SPDX-License-Identifier: MIT
// Scenes that are valid but probably not what their author meant: each warning is one line
// naming the object, printed once on stderr and shown on the scene's page.
#pragma once

#include <string>
#include <vector>

#include "core/scene/scene.h"

namespace ecvgrasp {

// In scene order: an object seen by neither camera; an object larger than the table or
// hanging over its edge; a mesh whose size after scaling is outside 1 cm .. 1 m; a mesh
// without an image texture or vertex colours (low texture for stereo matching).
std::vector<std::string> SceneWarnings(const Scene& scene);

}  // namespace ecvgrasp
