// SPDX-License-Identifier: MIT
// Report layers of the ECV edge branch, drawn over a dimmed copy of the left (or right) image.
#pragma once

#include <vector>

#include "core/edges/edge_branch.h"
#include "core/io/stereo_frame.h"
#include "render/overlay/layer.h"

namespace ecvgrasp {

// Layers, in this order (ids): edges-primitives-left, edges-primitives-right, edges-segments,
// edges-contours, edges-contour-pairs. Each has its counts filled in.
std::vector<ReportLayer> DrawEdgeLayers(const StereoFrame& frame, const EdgeBranchResult& r);

}  // namespace ecvgrasp
