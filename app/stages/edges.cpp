// SPDX-License-Identifier: MIT
// The ECV edge branch: 2D primitives -> 3D line segments -> contours -> contour pairs.
#include <cmath>

#include "app/stages/stages.h"
#include "render/overlay/edge_layers.h"

namespace ecvgrasp {

namespace {

double Round(double v, double unit) { return std::round(v / unit) * unit; }

// What the scene page's contour link layer draws (report_templates/inspector.js): each segment's
// left-image position and contour, each contour's centre in the left image, and the decisions
// as edge_links.json has them.
nlohmann::json EdgeInspectorData(const PipelineState& state) {
  const EdgeBranchResult& e = *state.edges;
  nlohmann::json px = nlohmann::json::array(), contour_of = nlohmann::json::array();
  std::vector<int> of(e.segments.size(), -1);
  for (const Contour& c : e.contours) {
    for (int i : c.segments) of[i] = c.id.value;
  }
  for (size_t i = 0; i < e.segments.size(); ++i) {
    px.push_back(Round(e.segments[i].position_left.x(), 0.1));
    px.push_back(Round(e.segments[i].position_left.y(), 0.1));
    contour_of.push_back(of[i]);
  }
  nlohmann::json centres = nlohmann::json::array();
  for (const Contour& c : e.contours) {
    const Eigen::Vector2d p = state.frame.rig.camera.Project(c.centre);
    centres.push_back(Round(p.x(), 0.1));
    centres.push_back(Round(p.y(), 0.1));
  }
  return {{"width", state.frame.left.cols},   {"height", state.frame.left.rows},
          {"segment_px", std::move(px)},      {"segment_contour", std::move(contour_of)},
          {"contour_px", std::move(centres)}, {"links", EdgeLinkDecisionsToJson(e.links)}};
}

}  // namespace

PipelineStage EdgeStage() {
  PipelineStage s;
  s.name = "edges";
  s.run = [](const PipelineOptions& options, PipelineState& state,
             std::vector<std::pair<std::string, double>>& timings_ms) {
    state.edges = RunEdgeBranch(state.frame, options.edges);
    timings_ms = state.edges->timings_ms;
  };
  s.to_json = [](const PipelineState& state, nlohmann::json& hierarchy) {
    MoveKeysInto(EdgeHierarchyToJson(*state.edges), hierarchy);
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
  s.files = [](const PipelineState& state) {
    std::vector<std::pair<std::string, nlohmann::json>> files;
    if (state.edges->links.recorded) {
      files.emplace_back("edge_links.json", EdgeLinkDecisionsToJson(state.edges->links));
    }
    return files;
  };
  s.page_data = [](const PipelineState& state) {
    std::vector<std::pair<std::string, nlohmann::json>> data;
    if (state.edges->links.recorded) data.emplace_back("edge_inspector", EdgeInspectorData(state));
    return data;
  };
  return s;
}

}  // namespace ecvgrasp
