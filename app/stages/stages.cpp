// SPDX-License-Identifier: MIT
#include "app/stages/stages.h"

namespace ecvgrasp {

const std::vector<PipelineStage>& PipelineStages() {
  static const std::vector<PipelineStage> stages = {InputStage(), EdgeStage(),     TextureStage(),
                                                    GraspStage(), BaselineStage(), TrialStage()};
  return stages;
}

void MoveKeysInto(nlohmann::json&& keys, nlohmann::json& hierarchy) {
  for (auto& [key, value] : keys.items()) hierarchy[key] = std::move(value);
}

}  // namespace ecvgrasp
