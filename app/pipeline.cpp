// SPDX-License-Identifier: MIT
#include "app/pipeline.h"

#include <fmt/format.h>

#include <chrono>

#include "core/common/options.h"
#include "render/overlay/edge_layers.h"
#include "render/overlay/gt_layers.h"
#include "render/overlay/texture_layers.h"

namespace ecvgrasp {

PipelineOptions MakePipelineOptions(const std::vector<std::string>& set) {
  std::vector<OptionOverride> overrides;
  for (const std::string& s : set) overrides.push_back(ParseOverride(s));
  PipelineOptions options;
  ApplyOverrides("render", overrides, options.render);
  ApplyEdgeOverrides(overrides, options.edges);
  ApplyTextureOverrides(overrides, options.texture);
  std::vector<std::string> stages = {"render"};
  for (const auto& s : EdgeStageNames()) stages.push_back(s);
  for (const auto& s : TextureStageNames()) stages.push_back(s);
  CheckAllOverridesUsed(overrides, stages);
  options.render.Check();
  options.edges.Check();
  options.texture.Check();
  return options;
}

nlohmann::json PipelineOptionsToJson(const PipelineOptions& options) {
  nlohmann::json j = {{"render", OptionsToJson(options.render)}};
  j.update(EdgeOptionsToJson(options.edges));
  j.update(TextureOptionsToJson(options.texture));
  return j;
}

AnalysisResult AnalyzeFrame(const StereoFrame& frame, const PipelineOptions& options,
                            bool draw_layers) {
  AnalysisResult result;
  const EdgeBranchResult edges = RunEdgeBranch(frame, options.edges);
  const TextureBranchResult texture = RunTextureBranch(frame, options.texture);

  result.hierarchy = EdgeHierarchyToJson(edges);
  result.hierarchy.update(TextureHierarchyToJson(texture));

  long boundary = 0;
  for (const Surfling& s : texture.surflings) boundary += s.boundary ? 1 : 0;
  const std::vector<std::pair<std::string, long>> counts = {
      {"2D primitives (left)", static_cast<long>(edges.left.size())},
      {"2D primitives (right)", static_cast<long>(edges.right.size())},
      {"3D line segments", static_cast<long>(edges.segments.size())},
      {"contours", static_cast<long>(edges.contours.size())},
      {"coplanar co-coloured contour pairs", static_cast<long>(edges.contour_pairs.size())},
      {"texlets", static_cast<long>(texture.texlets.size())},
      {"surflings", static_cast<long>(texture.surflings.size())},
      {"surfaces", static_cast<long>(texture.surfaces.size())},
      {"boundary surflings", boundary},
  };
  for (const auto& [name, value] : counts) result.summary.push_back({name, std::to_string(value)});
  const std::pair<const char*, double> edge_times[] = {{"primitives", edges.timings.primitives_ms},
                                                       {"matching", edges.timings.matching_ms},
                                                       {"contours", edges.timings.contours_ms},
                                                       {"relations", edges.timings.relations_ms}};
  for (const auto& [stage, ms] : edge_times) {
    result.summary.push_back({fmt::format("edges: {} (ms)", stage), fmt::format("{:.0f}", ms)});
  }
  for (const auto& [stage, ms] : texture.timings_ms) {
    result.summary.push_back({"texture: " + stage + " (ms)", fmt::format("{:.0f}", ms)});
  }
  result.headline_counts = {{"segments", counts[2].second},      {"contours", counts[3].second},
                            {"contour pairs", counts[4].second}, {"texlets", counts[5].second},
                            {"surflings", counts[6].second},     {"surfaces", counts[7].second}};

  if (draw_layers) {
    // The left image is already on the page as left.png; the layer points at it.
    result.layers.push_back({"left",
                             "Left image",
                             "input",
                             "The rectified left camera image.",
                             frame.left,
                             {},
                             "left.png"});
    for (ReportLayer& l : DrawGroundTruthLayers(frame)) result.layers.push_back(std::move(l));
    for (ReportLayer& l : DrawEdgeLayers(frame, edges)) result.layers.push_back(std::move(l));
    for (ReportLayer& l : DrawTextureLayers(frame, texture)) result.layers.push_back(std::move(l));
  }
  return result;
}

}  // namespace ecvgrasp
