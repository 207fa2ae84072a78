// SPDX-License-Identifier: MIT
#include "app/pipeline.h"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <chrono>
#include <exception>
#include <functional>
#include <future>
#include <map>
#include <thread>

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

namespace {

// What one stage adds to the result besides running: its hierarchy keys, layers, files,
// tables and page data. Stages only read the state here, so these run in parallel.
struct StageOutputs {
  nlohmann::json hierarchy = nlohmann::json::object();
  std::vector<ReportLayer> layers;
  std::vector<std::pair<std::string, nlohmann::json>> files, page_data;
  std::vector<std::pair<std::string, std::string>> raw_files;
  std::vector<ReportTable> tables;
};

// One part of what a stage adds (0: hierarchy keys, 1: files, 2: raw files, 3: layers,
// 4: tables, 5: page data) into its member of `out`. The parts are independent, so each is a
// task of its own: the edge stage's hierarchy keys and its edge_links.json, the two largest
// records, are then built side by side instead of one after the other.
constexpr size_t kStageOutputParts = 6;
void CollectStageOutput(const PipelineStage& stage, const PipelineState& state, bool draw_layers,
                        size_t part, StageOutputs& out) {
  switch (part) {
    case 0:
      if (stage.to_json) stage.to_json(state, out.hierarchy);
      break;
    case 1:
      if (stage.files) out.files = stage.files(state);
      break;
    case 2:
      if (stage.raw_files) out.raw_files = stage.raw_files(state);
      break;
    case 3:
      if (draw_layers && stage.layers) out.layers = stage.layers(state);
      break;
    case 4:
      if (draw_layers && stage.tables) out.tables = stage.tables(state);
      break;
    case 5:
      if (draw_layers && stage.page_data) out.page_data = stage.page_data(state);
      break;
  }
}

template <class T>
void Append(std::vector<T>& to, std::vector<T>& from) {
  for (T& x : from) to.push_back(std::move(x));
}

// The 3D views and row pictures, drawn by OSMesa on the calling thread (its context is current
// there only).
struct Drawn3D {
  std::vector<ReportLayer> layers;
  std::vector<ReportPictures> pictures;
  ExportNode content;
  std::string gl_renderer;
  std::vector<std::pair<std::string, std::string>> timing_rows;
};

Drawn3D Draw3D(const StereoFrame& frame, const PipelineOptions& options, const Scene* scene,
               const std::vector<Layer3D>& layers_3d,
               const std::vector<RowPictures3D>& pictures_3d) {
  Drawn3D out;
  if (layers_3d.empty() && pictures_3d.empty()) return out;
  InspectionRenderer renderer(options.inspect);
  out.gl_renderer = renderer.gl_description();
  if (!layers_3d.empty()) {
    // 3D layers after every 2D one, each from the left camera and a ring around the objects.
    std::vector<std::pair<std::string, double>> ms;
    StageTimer timer(ms);
    const Eigen::AlignedBox3d focus =
        scene && !scene->objects.empty() ? SceneObjectBounds(*scene) : FeatureFocus(layers_3d);
    const std::vector<InspectionView> views = MakeInspectionViews(frame.rig, focus, options.views);
    DrawList backdrop;
    if (scene) AddSceneBackdrop(*scene, backdrop);
    out.layers = RenderReportLayers3D(layers_3d, backdrop, views, renderer);
    out.content = ExportTree(scene ? scene->name : "scene", layers_3d);
    timer.Done("3D views");
    out.timing_rows.push_back(
        {fmt::format("3D views: {} layers x {} views (ms)", layers_3d.size(), views.size()),
         fmt::format("{:.0f}", ms.back().second)});
  }
  if (!pictures_3d.empty()) {
    // The tables' rows: stills and animations from their own views.
    std::vector<std::pair<std::string, double>> ms;
    StageTimer timer(ms);
    long frames = 0;
    for (const RowPictures3D& p : pictures_3d) {
      out.pictures.push_back(RenderPictures(p, renderer));
      frames += p.frame_count;
    }
    timer.Done("pictures");
    out.timing_rows.push_back(
        {fmt::format("3D pictures: {} ({} frames) (ms)", pictures_3d.size(), frames),
         fmt::format("{:.0f}", ms.back().second)});
  }
  return out;
}

}  // namespace

AnalysisResult AnalyzeFrame(const StereoFrame& frame, const PipelineOptions& options,
                            bool draw_layers, const Scene* scene,
                            const std::function<void(const PipelineState&)>& inspect) {
  AnalysisResult result;
  PipelineState state(frame, scene);
  std::vector<Layer3D> layers_3d;
  std::vector<RowPictures3D> pictures_3d;
  std::vector<std::pair<std::string, std::string>> timing_rows;
  const std::vector<PipelineStage>& stages = PipelineStages();
  // What needs only the frame starts now, beside the stages (the texture branch's disparity
  // beside the edge branch); a future's destructor waits for it if a stage throws first.
  std::vector<std::future<void>> prepared(stages.size());
  for (size_t i = 0; i < stages.size(); ++i) {
    if (!stages[i].prepare) continue;
    prepared[i] =
        std::async(std::launch::async, stages[i].prepare, std::cref(options), std::ref(state));
  }
  // Each stage runs on what the earlier ones produced; what it shows of itself comes after.
  for (size_t i = 0; i < stages.size(); ++i) {
    const PipelineStage& stage = stages[i];
    if (prepared[i].valid()) prepared[i].get();  // rethrows its exception
    if (stage.run) {
      std::vector<std::pair<std::string, double>> timings_ms;
      stage.run(options, state, timings_ms);
      for (const auto& [step, ms] : timings_ms) {
        timing_rows.push_back(
            {fmt::format("{}: {} (ms)", stage.name, step), fmt::format("{:.0f}", ms)});
      }
    }
    if (stage.counts) {
      for (const StageCount& c : stage.counts(state)) {
        result.summary.push_back(
            {c.name, c.of >= 0 ? fmt::format("{} / {}", c.value, c.of) : std::to_string(c.value)});
        if (!c.headline.empty()) result.headline_counts.push_back({c.headline, c.value, "", c.of});
      }
    }
    if (draw_layers && stage.layers_3d) {
      for (Layer3D& l : stage.layers_3d(options, state)) layers_3d.push_back(std::move(l));
    }
    if (draw_layers && stage.pictures_3d) {
      for (RowPictures3D& p : stage.pictures_3d(options, state))
        pictures_3d.push_back(std::move(p));
    }
  }

  // The 3D views on a thread of their own (OSMesa's context, llvmpipe's own rasteriser threads)
  // while the stages' JSON records and 2D layers are built on the others: the two are
  // independent and each alone leaves a core idle much of the time.
  Drawn3D drawn;
  std::exception_ptr failed_3d;
  std::thread thread_3d;
  if (draw_layers) {
    thread_3d = std::thread([&] {
      try {
        drawn = Draw3D(frame, options, scene, layers_3d, pictures_3d);
      } catch (...) {
        failed_3d = std::current_exception();
      }
    });
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<StageOutputs> outputs(stages.size());
  std::exception_ptr failed_2d;
  try {
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, stages.size() * kStageOutputParts, 1),
        [&](const tbb::blocked_range<size_t>& r) {
          for (size_t k = r.begin(); k < r.end(); ++k) {
            const size_t i = k / kStageOutputParts;
            CollectStageOutput(stages[i], state, draw_layers, k % kStageOutputParts, outputs[i]);
          }
        },
        tbb::simple_partitioner());
  } catch (...) {
    failed_2d = std::current_exception();
  }
  const double records_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (thread_3d.joinable()) thread_3d.join();
  if (failed_2d) std::rethrow_exception(failed_2d);
  if (failed_3d) std::rethrow_exception(failed_3d);

  for (StageOutputs& o : outputs) {
    for (auto& [key, value] : o.hierarchy.items()) result.hierarchy[key] = std::move(value);
    Append(result.layers, o.layers);
    Append(result.files, o.files);
    Append(result.raw_files, o.raw_files);
    Append(result.tables, o.tables);
    Append(result.page_data, o.page_data);
  }
  timing_rows.push_back({draw_layers
                             ? "report: JSON records and 2D layers, beside the 3D views (ms)"
                             : "JSON records (ms)",
                         fmt::format("{:.0f}", records_ms)});
  Append(result.layers, drawn.layers);  // 3D layers after every 2D one
  result.pictures = std::move(drawn.pictures);
  result.content_3d = std::move(drawn.content);
  result.gl_renderer = drawn.gl_renderer;
  Append(timing_rows, drawn.timing_rows);
  for (auto& row : timing_rows) result.summary.push_back(std::move(row));
  if (inspect) inspect(state);
  return result;
}

}  // namespace ecvgrasp
