// SPDX-License-Identifier: MIT
// Report layers of the ECV texture branch: disparity, texlets, surflings, surfaces, boundary
// surflings. Captions name the `--set` options that shape each layer, so rerunning `report`
// with a changed threshold is the way to debug a segmentation.
#pragma once

#include <vector>

#include "core/io/stereo_frame.h"
#include "core/texture/texture_branch.h"
#include "render/overlay/layer.h"

namespace ecvgrasp {

// Layers in order: texture-disparity, texture-texlets, texture-surflings, texture-surfaces,
// texture-boundaries. All CV_8UC3 at the left image's size.
std::vector<ReportLayer> DrawTextureLayers(const StereoFrame& frame, const TextureBranchResult& r);
// texture-surfaces alone. It reads frame.left and of `r` only the grid, texlets (grid cell,
// surfling), surflings (surface), surfaces (id, is_table) and seams: what hierarchy.json keeps,
// so another run's layer can be drawn again from its files (report --compare).
ReportLayer DrawSurfacesLayer(const StereoFrame& frame, const TextureBranchResult& r);

}  // namespace ecvgrasp
