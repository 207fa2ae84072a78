// SPDX-License-Identifier: MIT
// The registered pipeline stages, one function per file in app/stages/ (see app/pipeline.h).
#pragma once

#include <functional>
#include <string>

#include "app/pipeline.h"

namespace ecvgrasp {

PipelineStage InputStage();     // input.cpp: the left image and ground-truth layers
PipelineStage EdgeStage();      // edges.cpp: the ECV edge branch
PipelineStage TextureStage();   // texture.cpp: the ECV texture branch
PipelineStage GraspStage();     // grasps.cpp: the six EGAs with hand poses
PipelineStage BaselineStage();  // baselines.cpp: antipodal and top-down baselines (when enabled)
PipelineStage TrialStage();     // trials.cpp: the grasps' trials in Bullet (report)

// Moves `keys`' members into `hierarchy` (json::update would copy them: a branch's whole
// record, a tenth of a second for the texture branch's).
void MoveKeysInto(nlohmann::json&& keys, nlohmann::json& hierarchy);

// A progress line on stderr for long trial runs ("<what>: trials 12/40, 3.1/s, ETA 9 s"), at
// most every two seconds and at the end (trials.cpp; `trial` uses it too).
std::function<void(const TrialProgress&)> TrialProgressLog(const std::string& what);

}  // namespace ecvgrasp
