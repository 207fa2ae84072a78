// SPDX-License-Identifier: MIT
// The ECV texture branch: disparity -> texlets -> seams (along the edge branch's contours, so
// it runs after the edge stage) -> surflings -> surfaces -> table flags.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>

#include "app/stages/stages.h"
#include "core/texture/surface_truth.h"
#include "render/overlay/texture_layers.h"

namespace ecvgrasp {

namespace {

double Round(double v, double unit) { return std::round(v / unit) * unit; }

// What the scene page's link layer and surface inspector draw and list (report_templates/
// report.js): texlet pixels and memberships, surfling and surface summaries, the link decisions
// as recorded (links.json's rows), and on rendered scenes each surface's ground-truth object
// (the majority GT id at its texlets' pixels), its purity and the texlets of other objects.
nlohmann::json InspectorData(const PipelineState& state) {
  const TextureBranchResult& t = *state.texture;
  nlohmann::json px = nlohmann::json::array(), surfling = nlohmann::json::array();
  for (const Texlet& x : t.texlets) {
    px.push_back(Round(x.pixel.x(), 0.1));
    px.push_back(Round(x.pixel.y(), 0.1));
    surfling.push_back(x.surfling.value);
  }
  nlohmann::json surflings = nlohmann::json::array();
  for (const Surfling& s : t.surflings) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (TexletId id : s.texlets) c += t.texlets[id.value].pixel;
    c /= std::max<size_t>(1, s.texlets.size());
    surflings.push_back({s.surface.value, s.pool, static_cast<int>(s.texlets.size()),
                         s.boundary ? 1 : 0, s.corner ? 1 : 0, Round(c.x(), 0.1), Round(c.y(), 0.1),
                         Round(s.length * 1000, 0.1), Round(s.width * 1000, 0.1),
                         Round(s.normal.x(), 0.001), Round(s.normal.y(), 0.001),
                         Round(s.normal.z(), 0.001), Round(s.centre.z() * 1000, 0.1)});
  }
  const GroundTruth& gt = state.frame.gt;
  const bool has_gt = !gt.empty() && !gt.ids.empty();
  SurfacesTruth truth;
  if (has_gt) truth = ComputeSurfacesTruth(t.texlets, t.surflings, t.surfaces, gt.ids);
  nlohmann::json surfaces = nlohmann::json::array();
  for (const Surface& f : t.surfaces) {
    int corners = 0;
    for (SurflingId b : f.boundary_surflings) corners += t.surflings[b.value].corner ? 1 : 0;
    nlohmann::json j = {
        {"id", f.id.value},
        {"texlets", f.texlet_count},
        {"surflings", static_cast<int>(f.surflings.size())},
        {"boundary", static_cast<int>(f.boundary_surflings.size())},
        {"corners", corners},
        {"plane_rms_mm", Round(f.plane_rms * 1000, 0.01)},
        {"normal",
         {Round(f.normal.x(), 0.001), Round(f.normal.y(), 0.001), Round(f.normal.z(), 0.001)}},
        {"is_table", f.is_table},
        {"on_table", f.on_table}};
    if (has_gt) {
      j["gt_id"] = truth.surfaces[f.id.value].gt_id;
      j["purity"] = Round(truth.surfaces[f.id.value].purity, 1e-4);
    }
    surfaces.push_back(std::move(j));
  }
  nlohmann::json out = {{"width", state.frame.left.cols},
                        {"height", state.frame.left.rows},
                        {"cell_radius_px", Round(t.grid.radius, 0.01)},
                        {"texlet_px", std::move(px)},
                        {"texlet_surfling", std::move(surfling)},
                        {"surfling_columns",
                         {"surface", "pool", "texlets", "boundary", "corner", "u", "v", "length_mm",
                          "width_mm", "nx", "ny", "nz", "depth_mm"}},

                        {"surflings", std::move(surflings)},
                        {"surfaces", std::move(surfaces)}};
  if (t.links.recorded) {
    out["links"] = LinkDecisionsToJson(t.links);
    // What pooled and split the surflings (the surfling panel): colour_delta_e,
    // target_texlets, min_texlets, max_texlets.
    out["surfling_options"] = OptionsToJson(t.links.surfling_options);
  }
  if (has_gt) {
    nlohmann::json objects = nlohmann::json::array();
    for (const auto& [id, n] : truth.surfaces_per_object) {
      const std::string name = id == 0   ? "nothing"
                               : id == 1 ? "table"
                                         : "object " + std::to_string(id - 2);
      objects.push_back({{"gt_id", id}, {"name", name}, {"surfaces", n}});
    }
    // Each surfling's majority GT id (the rule of ComputeSurfacesTruth, per surfling): where a
    // surface spans two objects, the kept surfling links between their surflings are what joined
    // them.
    nlohmann::json surfling_gt = nlohmann::json::array();
    for (const Surfling& f : t.surflings) {
      std::map<int, int> votes;
      for (TexletId id : f.texlets) {
        const Eigen::Vector2d& p = t.texlets[id.value].pixel;
        const int u = std::clamp(static_cast<int>(std::lround(p.x())), 0, gt.ids.cols - 1);
        const int v = std::clamp(static_cast<int>(std::lround(p.y())), 0, gt.ids.rows - 1);
        ++votes[gt.ids.at<std::uint16_t>(v, u)];
      }
      int best = 0, most = 0;
      for (const auto& [id, n] : votes) {
        if (n > most) best = id, most = n;
      }
      surfling_gt.push_back(best);
    }
    out["gt"] = {{"foreign_texlets", truth.foreign_texlets},
                 {"objects", std::move(objects)},
                 {"surfling_gt", std::move(surfling_gt)}};
  }
  return out;
}

}  // namespace

PipelineStage TextureStage() {
  PipelineStage s;
  s.name = "texture";
  s.run = [](const PipelineOptions& options, PipelineState& state,
             std::vector<std::pair<std::string, double>>& timings_ms) {
    EdgeFeatures edges;
    if (state.edges) edges = {&state.edges->segments, &state.edges->contours};
    state.texture = RunTextureBranch(state.frame, options.texture, edges,
                                     state.texture_disparity ? &*state.texture_disparity : nullptr);
    state.texture_disparity.reset();
    timings_ms = state.texture->timings_ms;
  };
  // Dense disparity and the texlets on it need the pair alone: they run beside the edge branch.
  s.prepare = [](const PipelineOptions& options, PipelineState& state) {
    state.texture_disparity = ComputeTextureDisparity(state.frame, options.texture);
  };
  s.to_json = [](const PipelineState& state, nlohmann::json& hierarchy) {
    MoveKeysInto(TextureHierarchyToJson(*state.texture), hierarchy);
  };
  s.layers = [](const PipelineState& state) {
    return DrawTextureLayers(state.frame, *state.texture);
  };
  s.layers_3d = [](const PipelineOptions&, const PipelineState& state) {
    return TextureLayers3D(*state.texture, ViewWorldFromCam(state.frame.rig),
                           state.frame.rig.camera.fx);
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
  s.page_data = [](const PipelineState& state) {
    return std::vector<std::pair<std::string, nlohmann::json>>{
        {"texture_inspector", InspectorData(state)}};
  };
  return s;
}

}  // namespace ecvgrasp
