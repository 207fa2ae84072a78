// SPDX-License-Identifier: MIT
#include "app/pipeline.h"

#include "core/common/options.h"
#include "render/overlay/gt_layers.h"

namespace ecvgrasp {

PipelineOptions MakePipelineOptions(const std::vector<std::string>& set) {
  std::vector<OptionOverride> overrides;
  for (const std::string& s : set) overrides.push_back(ParseOverride(s));
  PipelineOptions options;
  ApplyOverrides("render", overrides, options.render);
  CheckAllOverridesUsed(overrides, {"render"});
  options.render.Check();
  return options;
}

nlohmann::json PipelineOptionsToJson(const PipelineOptions& options) {
  return {{"render", OptionsToJson(options.render)}};
}

AnalysisResult AnalyzeFrame(const StereoFrame& frame, const PipelineOptions& /*options*/,
                            bool draw_layers) {
  AnalysisResult result;
  if (draw_layers) {
    for (ReportLayer& l : DrawGroundTruthLayers(frame)) result.layers.push_back(std::move(l));
  }
  return result;
}

}  // namespace ecvgrasp
