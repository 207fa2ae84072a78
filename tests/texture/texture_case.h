// SPDX-License-Identifier: MIT
// One rendered test scene with its texture-branch result, computed once per test binary.
#pragma once

#include <string>

#include "core/edges/edge_branch.h"
#include "core/texture/texture_branch.h"
#include "tests/texture/texture_scenes.h"

namespace ecvgrasp::testing {

// Test resolution: full 1280x960, the resolution the defaults are tuned for.
constexpr int kTestWidth = 1280;
constexpr int kTestHeight = 960;

struct TextureCase {
  Scene scene;
  StereoFrame frame;
  EdgeBranchResult edges;  // the edge branch, whose contours the texture branch takes (seams)
  TextureBranchResult result;
  FaceLabels faces;
  // Per texlet: GT face label (0 = none) and GT id at its pixel.
  std::vector<int> texlet_face;
  std::vector<int> texlet_gt_id;
};

// Rendered and analysed on first use with default options, as the pipeline runs it (the edge
// branch first, its contours passed to the texture branch); cached. Names are those of
// MakeTextureScene, or "demo/<scene>" for a scene of scenes/demo loaded with LoadScene.
const TextureCase& GetTextureCase(const std::string& name);

}  // namespace ecvgrasp::testing
