// SPDX-License-Identifier: MIT
// The input frame's own layers: the left image and, for rendered scenes, the ground truth.
#include "app/stages/stages.h"
#include "render/overlay/gt_layers.h"

namespace ecvgrasp {

PipelineStage InputStage() {
  PipelineStage s;
  s.name = "input";
  s.layers = [](const PipelineState& state) {
    // The left image is already on the page as left.png; the layer points at it.
    std::vector<ReportLayer> layers = {{"left",
                                        "Left image",
                                        "input",
                                        "The rectified left camera image.",
                                        state.frame.left,
                                        {},
                                        "left.png"}};
    for (ReportLayer& l : DrawGroundTruthLayers(state.frame)) layers.push_back(std::move(l));
    return layers;
  };
  // A rendered scene's true geometry; a real pair has none.
  s.layers_3d = [](const PipelineOptions&, const PipelineState& state) {
    std::vector<Layer3D> layers;
    if (state.scene) layers.push_back(SceneLayer3D(*state.scene));
    return layers;
  };
  return s;
}

}  // namespace ecvgrasp
