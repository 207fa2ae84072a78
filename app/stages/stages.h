// SPDX-License-Identifier: MIT
// The registered pipeline stages, one function per file in app/stages/ (see app/pipeline.h).
#pragma once

#include "app/pipeline.h"

namespace ecvgrasp {

PipelineStage InputStage();    // input.cpp: the left image and ground-truth layers
PipelineStage EdgeStage();     // edges.cpp: the ECV edge branch
PipelineStage TextureStage();  // texture.cpp: the ECV texture branch
PipelineStage GraspStage();    // grasps.cpp: the six EGAs with hand poses

}  // namespace ecvgrasp
