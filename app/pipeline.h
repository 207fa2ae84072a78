// SPDX-License-Identifier: MIT
// The per-scene pipeline shared by `analyze`, `report` and `demo`: options from --set, the
// stages run in order on a stereo frame, the hierarchy JSON and the report layers.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "core/edges/edge_branch.h"
#include "core/io/stereo_frame.h"
#include "core/texture/texture_branch.h"
#include "render/embree/stereo_renderer.h"
#include "render/overlay/layer.h"

namespace ecvgrasp {

struct PipelineOptions {
  RenderOptions render;
  EdgeBranchOptions edges;
  TextureBranchOptions texture;
};

// Applies `--set` overrides (throws InputError on unknown stages/options or bad values) and
// checks every stage's options.
PipelineOptions MakePipelineOptions(const std::vector<std::string>& set);
// {stage: {option: value}} for every stage, as used.
nlohmann::json PipelineOptionsToJson(const PipelineOptions& options);

struct AnalysisResult {
  nlohmann::json hierarchy = nlohmann::json::object();        // hierarchy.json
  std::vector<ReportLayer> layers;                            // report layers, in display order
  std::vector<std::pair<std::string, std::string>> summary;   // counts and timings
  std::vector<std::pair<std::string, long>> headline_counts;  // for the index table
};

// Runs both ECV branches on the frame. Layers are drawn only when `draw_layers`.
AnalysisResult AnalyzeFrame(const StereoFrame& frame, const PipelineOptions& options,
                            bool draw_layers);

}  // namespace ecvgrasp
