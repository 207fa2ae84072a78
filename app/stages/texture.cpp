// SPDX-License-Identifier: MIT
// The ECV texture branch: disparity -> texlets -> seams (along the edge branch's contours, so
// it runs after the edge stage) -> surflings -> surfaces -> table flags.
#include "app/stages/stages.h"
#include "render/overlay/texture_layers.h"

namespace ecvgrasp {

PipelineStage TextureStage() {
  PipelineStage s;
  s.name = "texture";
  s.run = [](const PipelineOptions& options, PipelineState& state,
             std::vector<std::pair<std::string, double>>& timings_ms) {
    EdgeFeatures edges;
    if (state.edges) edges = {&state.edges->segments, &state.edges->contours};
    state.texture = RunTextureBranch(state.frame, options.texture, edges);
    timings_ms = state.texture->timings_ms;
  };
  s.to_json = [](const PipelineState& state, nlohmann::json& hierarchy) {
    hierarchy.update(TextureHierarchyToJson(*state.texture));
  };
  s.layers = [](const PipelineState& state) {
    return DrawTextureLayers(state.frame, *state.texture);
  };
  s.counts = [](const PipelineState& state) {
    const TextureBranchResult& t = *state.texture;
    long boundary = 0;
    for (const Surfling& f : t.surflings) boundary += f.boundary ? 1 : 0;
    return std::vector<StageCount>{
        {"texlets", static_cast<long>(t.texlets.size()), "texlets"},
        {"surflings", static_cast<long>(t.surflings.size()), "surflings"},
        {"seams between touching objects", static_cast<long>(t.seams.size())},
        {"surfaces", static_cast<long>(t.surfaces.size()), "surfaces"},
        {"boundary surflings", boundary}};
  };
  s.files = [](const PipelineState& state) {
    std::vector<std::pair<std::string, nlohmann::json>> files;
    const TextureBranchResult& t = *state.texture;
    if (t.links.recorded) {
      files.emplace_back("links.json", LinkDecisionsToJson(t.links));
    }
    return files;
  };
  return s;
}

}  // namespace ecvgrasp
