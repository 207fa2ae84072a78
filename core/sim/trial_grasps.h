// SPDX-License-Identifier: MIT
// Grasp files (DESIGN section 7, core/grasp/grasp_file.h) as trial inputs: poses and contacts
// in the world (a "camera" file is taken to the world with the scene's world_from_cam), the
// pre-shape, and the planner's reachability mark.
#pragma once

#include <vector>

#include "core/grasp/grasp_file.h"
#include "core/scene/scene.h"
#include "core/sim/trial.h"

namespace ecvgrasp {

// Throws InputError(where, "frame", ...) for a camera-frame file when the scene has no
// world_from_cam.
std::vector<TrialGrasp> TrialGraspsFromFile(const GraspFile& file, const Scene& scene,
                                            const std::string& where);

// The grasps a run limited to `max_trials` simulates, as ascending indices into `grasps`: all
// of them when they fit; else round-robin over the types (in order of each type's first
// grasp), each type's grasps in file order, so every type gets its share. Deterministic.
std::vector<int> SelectTrialGrasps(const std::vector<TrialGrasp>& grasps, int max_trials);

}  // namespace ecvgrasp
