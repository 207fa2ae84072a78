// SPDX-License-Identifier: MIT
// The baselines (DESIGN section 9, issue 10): the dense-stereo antipodal sampler and the random
// top-down grasps (core/grasp/antipodal.h, core/grasp/top_down.h) on the point cloud of the
// texture branch's SGBM disparity, with the EGAs' hand, inverse kinematics and pre-grasp check
// against the visual scene (texlets with their occupied columns, 3D line segments, the table).
// Off unless enabled (`--set antipodal.enabled=true`; `bench` enables both): then
// baseline_grasps.json is written beside grasps.json, in the same frame, for `trial --grasps`,
// and hierarchy.json gets "baselines": [{label, counts, notes}].
#include <fmt/format.h>

#include "app/stages/stages.h"
#include "core/common/timer.h"

namespace ecvgrasp {
namespace {

ReportTable CountsTable(const std::vector<BaselineGrasps>& sets) {
  ReportTable t;
  t.id = "baseline-counts";
  t.title = "Baseline grasps";
  t.caption =
      "Per baseline: random draws, draws that gave no candidate, candidates turned into hand "
      "poses, and what the EGAs' reachability and pre-grasp collision check made of them "
      "(baseline_grasps.json holds the kept ones).";
  for (const BaselineGrasps& s : sets)
    for (const std::string& note : s.notes) t.caption += " " + s.label + ": " + note + ".";
  t.columns = {"baseline",          "draws",       "rejected",
               "generated",         "unreachable", "collision (visual)",
               "collision (table)", "kept"};
  t.numeric.assign(t.columns.size(), true);
  t.numeric[0] = false;
  for (const BaselineGrasps& s : sets) {
    const BaselineCounts& c = s.counts;
    t.rows.push_back({s.label, std::to_string(c.draws), std::to_string(c.rejected),
                      std::to_string(c.generated), std::to_string(c.unreachable),
                      std::to_string(c.collision_visual), std::to_string(c.collision_table),
                      std::to_string(c.kept)});
  }
  return t;
}

}  // namespace

PipelineStage BaselineStage() {
  PipelineStage s;
  s.name = "baselines";
  s.run = [](const PipelineOptions& options, PipelineState& state,
             std::vector<std::pair<std::string, double>>& timings_ms) {
    if (!options.antipodal.enabled && !options.top_down.enabled) return;
    if (!state.texture) return;  // no disparity, no cloud
    StageTimer timer(timings_ms);
    const TextureBranchResult& tex = *state.texture;
    static const HandModel hand = MakeSdh2();
    static const std::vector<LineSegment3D> kNoSegments;
    const VisualScene scene(tex.texlets, state.edges ? state.edges->segments : kNoSegments,
                            &tex.table, options.grasps.collision);
    const ObjectCloud cloud =
        MakeObjectCloud(tex.disparity, state.frame.rig, &tex.table, options.point_cloud);
    timer.Done("point cloud");
    const BaselineHand context{&hand, &options.grasps, &scene};
    if (options.antipodal.enabled) {
      state.baselines.push_back(SampleAntipodalGrasps(cloud, context, options.antipodal));
      timer.Done("antipodal");
    }
    if (options.top_down.enabled) {
      state.baselines.push_back(SampleTopDownGrasps(cloud, context, options.top_down));
      timer.Done("top-down");
    }
    if (state.frame.rig.world_from_cam)
      for (BaselineGrasps& b : state.baselines)
        TransformToWorld(b, *state.frame.rig.world_from_cam);
  };
  s.to_json = [](const PipelineState& state, nlohmann::json& hierarchy) {
    if (state.baselines.empty()) return;
    nlohmann::json list = nlohmann::json::array();
    for (const BaselineGrasps& b : state.baselines) {
      const BaselineCounts& c = b.counts;
      list.push_back({{"label", b.label},
                      {"counts",
                       {{"draws", c.draws},
                        {"rejected", c.rejected},
                        {"generated", c.generated},
                        {"unreachable", c.unreachable},
                        {"collision_visual", c.collision_visual},
                        {"collision_table", c.collision_table},
                        {"kept", c.kept}}},
                      {"notes", b.notes}});
    }
    hierarchy["baselines"] = list;
  };
  s.files = [](const PipelineState& state) {
    std::vector<std::pair<std::string, nlohmann::json>> files;
    if (!state.baselines.empty())
      files.push_back(
          {"baseline_grasps.json", GraspFileToJson(BaselinesToGraspFile(state.baselines))});
    return files;
  };
  s.tables = [](const PipelineState& state) {
    std::vector<ReportTable> tables;
    if (!state.baselines.empty()) tables.push_back(CountsTable(state.baselines));
    return tables;
  };
  s.counts = [](const PipelineState& state) {
    std::vector<StageCount> c;
    for (const BaselineGrasps& b : state.baselines)
      c.push_back({fmt::format("{} baseline grasps kept", b.label), b.counts.kept});
    return c;
  };
  return s;
}

}  // namespace ecvgrasp
