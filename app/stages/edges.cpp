// SPDX-License-Identifier: MIT
// The ECV edge branch: 2D primitives -> 3D line segments -> contours -> contour pairs.
#include "app/stages/stages.h"
#include "render/overlay/edge_layers.h"

namespace ecvgrasp {

PipelineStage EdgeStage() {
  PipelineStage s;
  s.name = "edges";
  s.run = [](const PipelineOptions& options, PipelineState& state,
             std::vector<std::pair<std::string, double>>& timings_ms) {
    state.edges = RunEdgeBranch(state.frame, options.edges);
    timings_ms = state.edges->timings_ms;
  };
  s.to_json = [](const PipelineState& state, nlohmann::json& hierarchy) {
    hierarchy.update(EdgeHierarchyToJson(*state.edges));
  };
  s.layers = [](const PipelineState& state) { return DrawEdgeLayers(state.frame, *state.edges); };
  s.layers_3d = [](const PipelineOptions&, const PipelineState& state) {
    return EdgeLayers3D(*state.edges, ViewWorldFromCam(state.frame.rig));
  };
  s.counts = [](const PipelineState& state) {
    const EdgeBranchResult& e = *state.edges;
    return std::vector<StageCount>{
        {"2D primitives (left)", static_cast<long>(e.left.size())},
        {"2D primitives (right)", static_cast<long>(e.right.size())},
        {"3D line segments", static_cast<long>(e.segments.size()), "segments"},
        {"contours", static_cast<long>(e.contours.size()), "contours"},
        {"coplanar co-coloured contour pairs", static_cast<long>(e.contour_pairs.size()),
         "contour pairs"}};
  };
  return s;
}

}  // namespace ecvgrasp
