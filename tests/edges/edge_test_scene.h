// SPDX-License-Identifier: MIT
// A table-top scene built in code for the edge-branch tests and benchmark: two boxes with
// plain-coloured faces on a lightly textured table, seen from ~0.6 m like the demo scenes.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "core/scene/scene.h"

namespace ecvgrasp::testing {

// The scene: object 0 is box A (yellow top, 10 x 7 x 12 cm), object 1 box B (blue top,
// 8 x 8 x 9 cm). `width` x `height` image with the focal length scaled to keep the view.
Scene EdgeTestScene(int width = 1280, int height = 960);

}  // namespace ecvgrasp::testing
