// SPDX-License-Identifier: MIT
#include "app/pipeline.h"

#include <fmt/format.h>

#include "core/common/options.h"

namespace ecvgrasp {

PipelineOptions MakePipelineOptions(const std::vector<std::string>& set) {
  std::vector<OptionOverride> overrides;
  for (const std::string& s : set) overrides.push_back(ParseOverride(s));
  PipelineOptions options;
  ApplyStageOverrides(overrides, options);
  CheckAllOverridesUsed(overrides, StageNames(options));
  options.Check();
  return options;
}

nlohmann::json PipelineOptionsToJson(const PipelineOptions& options) {
  return StageOptionsToJson(options);
}

AnalysisResult AnalyzeFrame(const StereoFrame& frame, const PipelineOptions& options,
                            bool draw_layers) {
  AnalysisResult result;
  PipelineState state(frame);
  std::vector<std::pair<std::string, std::string>> timing_rows;
  for (const PipelineStage& stage : PipelineStages()) {
    if (stage.run) {
      std::vector<std::pair<std::string, double>> timings_ms;
      stage.run(options, state, timings_ms);
      for (const auto& [step, ms] : timings_ms) {
        timing_rows.push_back(
            {fmt::format("{}: {} (ms)", stage.name, step), fmt::format("{:.0f}", ms)});
      }
    }
    if (stage.to_json) stage.to_json(state, result.hierarchy);
    if (stage.counts) {
      for (const StageCount& c : stage.counts(state)) {
        result.summary.push_back({c.name, std::to_string(c.value)});
        if (!c.headline.empty()) result.headline_counts.push_back({c.headline, c.value});
      }
    }
    if (draw_layers && stage.layers) {
      for (ReportLayer& l : stage.layers(state)) result.layers.push_back(std::move(l));
    }
    if (stage.files) {
      for (auto& f : stage.files(state)) result.files.push_back(std::move(f));
    }
    if (draw_layers && stage.tables) {
      for (ReportTable& t : stage.tables(state)) result.tables.push_back(std::move(t));
    }
  }
  for (auto& row : timing_rows) result.summary.push_back(std::move(row));
  return result;
}

}  // namespace ecvgrasp
