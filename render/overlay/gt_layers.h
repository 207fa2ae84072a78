// SPDX-License-Identifier: MIT
#pragma once

#include <vector>

#include "core/io/stereo_frame.h"
#include "render/overlay/layer.h"

namespace ecvgrasp {

// Ground-truth layers of a rendered frame: depth (colour-mapped), object ids, normals.
// Empty when the frame has no ground truth (a real pair).
std::vector<ReportLayer> DrawGroundTruthLayers(const StereoFrame& frame);

}  // namespace ecvgrasp
