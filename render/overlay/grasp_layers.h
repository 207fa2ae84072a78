// SPDX-License-Identifier: MIT
// Report layers of the grasps over the left image: contacts, contact normals and approach
// directions, coloured by EGA type; discarded grasps on a layer of their own.
#pragma once

#include <vector>

#include "core/grasp/grasp.h"
#include "core/io/stereo_frame.h"
#include "render/overlay/layer.h"

namespace ecvgrasp {

// BGR colour of an EGA type on every grasp drawing (layers, legends).
cv::Scalar EgaColour(EgaType t);
// "#rrggbb" of the same colour, for HTML.
std::string EgaColourHex(EgaType t);

// "grasps" (kept; unreachable ones drawn hollow) and "grasps_discarded" (drawn by reason).
// The set may be in the world frame (when frame.rig.world_from_cam is known) or the camera's.
std::vector<ReportLayer> DrawGraspLayers(const StereoFrame& frame, const GraspSet& set);

}  // namespace ecvgrasp
