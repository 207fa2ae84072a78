// SPDX-License-Identifier: MIT
#include "app/pipeline.h"

#include <fmt/format.h>

#include <chrono>
#include <map>

#include "core/common/options.h"
#include "core/common/timer.h"
#include "render/osmesa/report_views.h"
#include "render/osmesa/trial_animation.h"

namespace ecvgrasp {
namespace {

// Every frame of `p` side by side in one image.
ReportPictures RenderPictures(const RowPictures3D& p, InspectionRenderer& renderer) {
  ReportPictures out;
  out.key = p.key;
  out.id = p.id;
  out.title = p.title;
  out.caption = p.caption;
  out.frame_count = p.frame_count;
  out.frame_width = p.view.camera.width;
  out.frame_height = p.view.camera.height;
  out.frame_labels = p.frame_labels;
  out.frame_seconds = p.frame_seconds;
  out.strip = RenderStrip(renderer, p.view, p.frame_count, p.frame);
  return out;
}

}  // namespace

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

nlohmann::json OptionCatalogue(const PipelineOptions& options) {
  const std::vector<OptionInfo> used = DescribeOptions(options);
  const std::vector<OptionInfo> defaults = DescribeOptions(PipelineOptions{});
  // The branch a stage belongs to, so `ecvgrasp options texture` lists the whole branch.
  std::map<std::string, std::string> branch_of;
  for (const std::string& s : StageNames(options.edges)) branch_of[s] = "edges";
  for (const std::string& s : StageNames(options.texture)) branch_of[s] = "texture";
  nlohmann::json stages = nlohmann::json::array();
  for (size_t i = 0; i < used.size(); ++i) {
    const OptionInfo& o = used[i];
    if (stages.empty() || stages.back()["stage"] != o.stage) {
      const auto b = branch_of.find(o.stage);
      stages.push_back({{"stage", o.stage},
                        {"branch", b == branch_of.end() ? o.stage : b->second},
                        {"options", nlohmann::json::array()}});
    }
    // Shown as text on the page (a mustache bool would render as nothing).
    auto text = [](const nlohmann::json& v) {
      return v.is_number_float() ? fmt::format("{:.4g}", v.get<double>()) : v.dump();
    };
    stages.back()["options"].push_back({{"name", o.name},
                                        {"value_text", text(o.value)},
                                        {"default_text", text(defaults[i].value)},
                                        {"type", o.type},
                                        {"value", o.value},
                                        {"default", defaults[i].value},
                                        {"changed", o.value != defaults[i].value},
                                        {"unit", o.unit},
                                        {"range", o.range},
                                        {"meaning", o.meaning}});
  }
  return stages;
}

AnalysisResult AnalyzeFrame(const StereoFrame& frame, const PipelineOptions& options,
                            bool draw_layers, const Scene* scene,
                            const std::function<void(const PipelineState&)>& inspect) {
  AnalysisResult result;
  PipelineState state(frame, scene);
  std::vector<Layer3D> layers_3d;
  std::vector<RowPictures3D> pictures_3d;
  std::vector<std::pair<std::string, std::string>> timing_rows;
  // The report's own work besides the stages (drawing layers, building JSON records), ms.
  double layers_ms = 0, records_ms = 0;
  using Clock = std::chrono::steady_clock;
  auto ms_since = [](Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  };
  for (const PipelineStage& stage : PipelineStages()) {
    if (stage.run) {
      std::vector<std::pair<std::string, double>> timings_ms;
      stage.run(options, state, timings_ms);
      for (const auto& [step, ms] : timings_ms) {
        timing_rows.push_back(
            {fmt::format("{}: {} (ms)", stage.name, step), fmt::format("{:.0f}", ms)});
      }
    }
    auto t0 = Clock::now();
    if (stage.to_json) stage.to_json(state, result.hierarchy);
    if (stage.counts) {
      for (const StageCount& c : stage.counts(state)) {
        result.summary.push_back(
            {c.name, c.of >= 0 ? fmt::format("{} / {}", c.value, c.of) : std::to_string(c.value)});
        if (!c.headline.empty()) result.headline_counts.push_back({c.headline, c.value, "", c.of});
      }
    }
    records_ms += ms_since(t0);
    t0 = Clock::now();
    if (draw_layers && stage.layers) {
      for (ReportLayer& l : stage.layers(state)) result.layers.push_back(std::move(l));
    }
    layers_ms += ms_since(t0);
    t0 = Clock::now();
    if (stage.files) {
      for (auto& f : stage.files(state)) result.files.push_back(std::move(f));
    }
    if (stage.raw_files) {
      for (auto& f : stage.raw_files(state)) result.raw_files.push_back(std::move(f));
    }
    if (draw_layers && stage.tables) {
      for (ReportTable& t : stage.tables(state)) result.tables.push_back(std::move(t));
    }
    if (draw_layers && stage.page_data) {
      for (auto& d : stage.page_data(state)) result.page_data.push_back(std::move(d));
    }
    records_ms += ms_since(t0);
    if (draw_layers && stage.layers_3d) {
      for (Layer3D& l : stage.layers_3d(options, state)) layers_3d.push_back(std::move(l));
    }
    if (draw_layers && stage.pictures_3d) {
      for (RowPictures3D& p : stage.pictures_3d(options, state))
        pictures_3d.push_back(std::move(p));
    }
  }
  timing_rows.push_back({"report: JSON records (ms)", fmt::format("{:.0f}", records_ms)});
  if (draw_layers) {
    timing_rows.push_back({"report: 2D layers (ms)", fmt::format("{:.0f}", layers_ms)});
  }
  std::optional<InspectionRenderer> renderer;
  if (draw_layers && (!layers_3d.empty() || !pictures_3d.empty()))
    renderer.emplace(options.inspect);
  if (draw_layers && !layers_3d.empty()) {
    // 3D layers after every 2D one, each from the left camera and a ring around the objects.
    std::vector<std::pair<std::string, double>> ms;
    StageTimer timer(ms);
    const Eigen::AlignedBox3d focus =
        scene && !scene->objects.empty() ? SceneObjectBounds(*scene) : FeatureFocus(layers_3d);
    const std::vector<InspectionView> views = MakeInspectionViews(frame.rig, focus, options.views);
    DrawList backdrop;
    if (scene) AddSceneBackdrop(*scene, backdrop);
    for (ReportLayer& l : RenderReportLayers3D(layers_3d, backdrop, views, *renderer)) {
      result.layers.push_back(std::move(l));
    }
    result.content_3d = ExportTree(scene ? scene->name : "scene", layers_3d);
    result.gl_renderer = renderer->gl_description();
    timer.Done("3D views");
    timing_rows.push_back(
        {fmt::format("3D views: {} layers x {} views (ms)", layers_3d.size(), views.size()),
         fmt::format("{:.0f}", ms.back().second)});
  }
  if (!pictures_3d.empty()) {
    // The tables' rows: stills and animations from their own views.
    std::vector<std::pair<std::string, double>> ms;
    StageTimer timer(ms);
    long frames = 0;
    for (const RowPictures3D& p : pictures_3d) {
      result.pictures.push_back(RenderPictures(p, *renderer));
      frames += p.frame_count;
    }
    timer.Done("pictures");
    timing_rows.push_back(
        {fmt::format("3D pictures: {} ({} frames) (ms)", pictures_3d.size(), frames),
         fmt::format("{:.0f}", ms.back().second)});
  }
  for (auto& row : timing_rows) result.summary.push_back(std::move(row));
  if (inspect) inspect(state);
  return result;
}

}  // namespace ecvgrasp
