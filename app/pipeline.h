// SPDX-License-Identifier: MIT
// The per-scene pipeline shared by `analyze`, `report` and `demo`.
//
// A stage is registered once, in its own file under app/stages/: its `--set` option groups
// (through PipelineOptions::VisitStages), how it runs on the PipelineState, what it adds to
// hierarchy.json, its report layers and its counts. PipelineStages() lists the stages in run
// order. Adding a stage means: its Options member and one VisitStages line below, its result
// member in PipelineState, one file in app/stages/ and one line in app/stages/stages.cpp.
// A stage may also write files beside hierarchy.json (`files`, e.g. grasps.json) and put
// tables on its scene page (`tables`).
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/report_table.h"
#include "app/report_writer.h"
#include "core/edges/edge_branch.h"
#include "core/grasp/antipodal.h"
#include "core/grasp/baseline.h"
#include "core/grasp/ega.h"
#include "core/grasp/point_cloud.h"
#include "core/grasp/top_down.h"
#include "core/io/stereo_frame.h"
#include "core/scene/scene.h"
#include "core/sim/scene_trials.h"
#include "core/sim/sim_options.h"
#include "core/texture/texture_branch.h"
#include "render/embree/stereo_renderer.h"
#include "render/osmesa/gltf_export.h"
#include "render/osmesa/inspection_renderer.h"
#include "render/osmesa/layers_3d.h"
#include "render/osmesa/views.h"
#include "render/overlay/layer.h"

namespace ecvgrasp {

struct PipelineOptions {
  RenderOptions render;
  EdgeBranchOptions edges;
  TextureBranchOptions texture;
  GraspOptions grasps;
  // The baselines (DESIGN section 9; off unless enabled, `bench` enables them): the point
  // cloud they share, the antipodal sampler and the random top-down grasps.
  PointCloudOptions point_cloud;
  AntipodalOptions antipodal;
  TopDownOptions top_down;
  SimOptions sim;                   // grasp trials (trial, report)
  SceneTrialOptions trials;         // which of a scene's grasps report simulates
  InspectionViewOptions views;      // the 3D views of the report
  InspectionRenderOptions inspect;  // the OSMesa renderer of those views
  PageOptions page;                 // how the scene page's pictures are written
  // Every `--set` stage, in the order the report's Configuration section lists them.
  template <class V>
  void VisitStages(V&& v) {
    v("render", render);
    edges.VisitStages(v);
    texture.VisitStages(v);
    v("grasps", grasps);
    v("point_cloud", point_cloud);
    v("antipodal", antipodal);
    v("top_down", top_down);
    v("sim", sim);
    v("trials", trials);
    v("views", views);
    v("inspect", inspect);
    v("page", page);
  }
  void Check() const { CheckStages(*this); }
};

// Applies `--set` overrides (throws InputError on unknown stages/options or bad values) and
// checks every stage's options.
PipelineOptions MakePipelineOptions(const std::vector<std::string>& set);
// {stage: {option: value}} for every stage, as used.
nlohmann::json PipelineOptionsToJson(const PipelineOptions& options);
// Every stage and option documented, for `ecvgrasp options` and the page's Configuration:
// [{"stage", "branch", "options": [{"name", "type", "value", "default", "value_text",
// "default_text", "changed", "unit", "range", "meaning"}]}], in declaration order.
nlohmann::json OptionCatalogue(const PipelineOptions& options);

// What the stages have produced so far on one frame; each stage reads earlier members and
// fills its own.
struct PipelineState {
  explicit PipelineState(const StereoFrame& f, const Scene* s = nullptr) : frame(f), scene(s) {}
  const StereoFrame& frame;
  const Scene* scene = nullptr;  // the scene the frame was rendered from; null for a real pair
  std::optional<EdgeBranchResult> edges;
  std::optional<TextureBranchResult> texture;
  std::optional<TextureDisparity> texture_disparity;  // the texture stage's prepare, for its run
  std::optional<GraspSet> grasps;
  std::vector<BaselineGrasps> baselines;  // the enabled baselines' grasps, in the set's frame
  std::optional<SceneTrials> trials;
};

// One row of a scene's counts; `headline` (short) also makes it a column of the index page.
// With `of` >= 0 the count is `value` of `of` (e.g. successes of attempts), shown "value / of".
struct StageCount {
  std::string name;
  long value = 0;
  std::string headline = {};
  long of = -1;
};

// Pictures of a table row (ReportTable::row_keys) drawn by the OSMesa renderer from one view:
// a still when frame_count is 1, else an animation. `frame(k)` gives frame k's draw list (made
// on demand: a trial's frames share the scene's meshes).
struct RowPictures3D {
  std::string key;      // the rows' key, e.g. "grasp-12"
  std::string id;       // file stem, [a-z0-9-], e.g. "grasp-12-side"
  std::string title;    // shown to the user
  std::string caption;  // what it shows
  InspectionView view;
  int frame_count = 1;
  std::function<DrawList(int)> frame;
  std::vector<std::string> frame_labels = {};  // per frame (animations)
  double frame_seconds = 0;                    // s between frames when played
};

struct PipelineStage {
  std::string name;  // progress messages and timing rows ("edges: matching (ms)")
  // Runs the stage on `state`, filling its result; appends its steps' wall-clock ms.
  void (*run)(const PipelineOptions&, PipelineState&,
              std::vector<std::pair<std::string, double>>& timings_ms) = nullptr;
  // Work of `run` that needs only the frame and the options, not the earlier stages' results:
  // started on a thread of its own when the pipeline starts, beside the earlier stages, and
  // finished before `run` is called. It writes only its own member of the state.
  void (*prepare)(const PipelineOptions&, PipelineState&) = nullptr;
  // Adds the stage's keys to hierarchy.json.
  void (*to_json)(const PipelineState&, nlohmann::json& hierarchy) = nullptr;
  // The stage's report layers, in display order.
  std::vector<ReportLayer> (*layers)(const PipelineState&) = nullptr;
  // The stage's 3D layers (world frame of ViewWorldFromCam): rendered from every view of the
  // report and exported to the scene's glTF file.
  std::vector<Layer3D> (*layers_3d)(const PipelineOptions&, const PipelineState&) = nullptr;
  std::vector<StageCount> (*counts)(const PipelineState&) = nullptr;
  // Files written beside hierarchy.json: (file name, content).
  std::vector<std::pair<std::string, nlohmann::json>> (*files)(const PipelineState&) = nullptr;
  // Tables for the scene page, in display order.
  std::vector<ReportTable> (*tables)(const PipelineState&) = nullptr;
  // Other files beside hierarchy.json (CSV, binary): (relative path, bytes). Paths with a
  // folder ("frames/3.frames") are written but not linked from the page.
  std::vector<std::pair<std::string, std::string>> (*raw_files)(const PipelineState&) = nullptr;
  // Data for the scene page's scripts (report only): (name, JSON), written as <name>.js beside
  // the page, which sets window.ECVGRASP_DATA[name] (a file:// page cannot fetch JSON).
  std::vector<std::pair<std::string, nlohmann::json>> (*page_data)(const PipelineState&) = nullptr;
  // Pictures of its tables' rows (views options size them): rendered after the 3D layers.
  std::vector<RowPictures3D> (*pictures_3d)(const PipelineOptions&, const PipelineState&) = nullptr;
};

// Every stage, in run order (app/stages/stages.cpp).
const std::vector<PipelineStage>& PipelineStages();

struct AnalysisResult {
  nlohmann::json hierarchy = nlohmann::json::object();       // hierarchy.json
  std::vector<ReportLayer> layers;                           // report layers, in display order
  std::vector<std::pair<std::string, std::string>> summary;  // counts and timings
  std::vector<StageCount> headline_counts;  // for the index table: name = the headline
  std::vector<std::pair<std::string, nlohmann::json>> files;   // beside hierarchy.json
  std::vector<std::pair<std::string, std::string>> raw_files;  // beside it too (CSV, binary)
  std::vector<ReportTable> tables;                             // scene page tables
  // Data of the scene page's scripts (PipelineStage::page_data).
  std::vector<std::pair<std::string, nlohmann::json>> page_data;
  std::vector<ReportPictures> pictures;  // of the tables' rows
  ExportNode content_3d;    // every stage's 3D layers, for the glTF export (when drawn)
  std::string gl_renderer;  // the OpenGL implementation that drew the 3D views
};

// Runs every stage on the frame (rendered from `scene`, or a real pair when null; stages may
// use its true geometry, e.g. the grasp trials). Layers, 3D views and the glTF content are made
// only when `draw_layers`. `inspect`, when set, sees the final state before it goes (the
// benchmark's grasp counts).
AnalysisResult AnalyzeFrame(const StereoFrame& frame, const PipelineOptions& options,
                            bool draw_layers, const Scene* scene = nullptr,
                            const std::function<void(const PipelineState&)>& inspect = {});

}  // namespace ecvgrasp
