// SPDX-License-Identifier: MIT
#include "app/commands.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <set>

#include "app/compare.h"
#include "app/pipeline.h"
#include "app/report_writer.h"
#include "app/stages/stages.h"
#include "core/common/errors.h"
#include "core/common/options.h"
#include "core/io/image_io.h"
#include "core/io/json_file.h"
#include "core/io/output_dir.h"
#include "core/scene/scene_loader.h"
#include "core/scene/scene_warnings.h"
#include "core/scene/shapes.h"
#include "core/sim/trial_grasps.h"
#include "core/sim/trial_io.h"
#include "core/sim/trial_runner.h"
#include "core/stereo/rectify.h"
#include "render/embree/stereo_renderer.h"
#include "render/osmesa/gltf_export.h"

namespace ecvgrasp {
namespace fs = std::filesystem;

namespace {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Scene LoadSceneWithSeed(const fs::path& file, const CommonArgs& common) {
  SceneLoadOptions load;
  load.read_only_roots = common.scene_roots;
  Scene scene = LoadScene(file, load);
  if (common.seed) scene.seed = *common.seed;
  for (const std::string& w : SceneWarnings(scene))
    spdlog::warn("warning: {}: {}", file.string(), w);
  return scene;
}

// A folder name from a scene name: lower-case [a-z0-9-_], unique within `taken`.
std::string Slug(const std::string& name, std::set<std::string>& taken) {
  std::string s;
  for (char c : name) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u)) {
      s += static_cast<char>(std::tolower(u));
    } else if (c == '-' || c == '_') {
      s += c;
    } else if (!s.empty() && s.back() != '-') {
      s += '-';
    }
  }
  if (s.empty()) s = "scene";
  std::string unique = s;
  for (int i = 2; taken.count(unique); ++i) unique = fmt::format("{}-{}", s, i);
  taken.insert(unique);
  return unique;
}

std::string JoinOverrides(const std::vector<std::string>& set) {
  std::string out;
  for (const auto& s : set) out += (out.empty() ? "" : " ") + ("--set " + s);
  return out;
}

}  // namespace

std::string RunOptions(const std::string& stage, bool json, const CommonArgs& common) {
  const nlohmann::json catalogue = OptionCatalogue(MakePipelineOptions(common.set));
  nlohmann::json shown = nlohmann::json::array();
  std::vector<std::string> stages, branches;
  for (const auto& s : catalogue) {
    stages.push_back(s["stage"]);
    if (s["branch"] != s["stage"] && (branches.empty() || branches.back() != s["branch"])) {
      branches.push_back(s["branch"]);
    }
    if (stage.empty() || s["stage"] == stage || s["branch"] == stage) shown.push_back(s);
  }
  if (shown.empty()) {
    throw InputError("options", stage,
                     fmt::format("unknown stage or branch '{}' (stages: {}; branches: {})", stage,
                                 JoinNames(stages), JoinNames(branches)));
  }
  if (json) return shown.dump(2) + "\n";
  std::string out;
  for (const auto& s : shown) {
    out += fmt::format("{}  (--set {}.NAME=VALUE)\n", s["stage"].get<std::string>(),
                       s["stage"].get<std::string>());
    for (const auto& o : s["options"]) {
      std::string value = o["value"].dump();
      if (o["changed"].get<bool>()) value += " (default " + o["default"].dump() + ")";
      out += fmt::format("  {:<28} {:<10} {:<22} {:<20} {}\n", o["name"].get<std::string>(), value,
                         o["unit"].get<std::string>(), o["range"].get<std::string>(),
                         o["meaning"].get<std::string>());
    }
  }
  return out;
}

fs::path ScenesDir() {
  if (const char* env = std::getenv("ECVGRASP_SCENES"); env && *env) return env;
  return fs::path(ECVGRASP_SOURCE_DIR) / "scenes";
}

namespace {

constexpr const char* kRenderFormat = "ecvgrasp-render/1";

// render.json beside a rendered pair: which scene it shows, so `analyze` and `report` can take
// the folder instead of rendering again.
nlohmann::json RenderInfo(const Scene& scene, const PipelineOptions& options) {
  return {{"format", kRenderFormat}, {"scene_file", scene.file.string()},
          {"name", scene.name},      {"category", scene.category},
          {"seed", scene.seed},      {"render", OptionsToJson(options.render)}};
}

ReportObjectRow ObjectRow(const SceneObject& o) {
  const std::string shape = DescribeShape(o.shape);
  return {o.name,
          o.model_file.empty() ? "inline " + shape : o.model_file.string() + " (" + shape + ")"};
}

bool IsRenderDir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec) && fs::is_regular_file(p / "left.png", ec);
}

}  // namespace

SceneInput SceneInputFromScene(Scene scene) {
  SceneInput in;
  in.name = scene.name;
  in.category = scene.category;
  in.file = scene.file.string();
  in.seed = scene.seed;
  in.warnings = SceneWarnings(scene);
  for (const SceneObject& o : scene.objects) in.objects.push_back(ObjectRow(o));
  in.scene = std::move(scene);
  return in;
}

SceneInput LoadSceneInput(const fs::path& path, const CommonArgs& common) {
  if (!IsRenderDir(path)) return SceneInputFromScene(LoadSceneWithSeed(path, common));
  // A folder `render` (or `analyze SCENE`) wrote: read the pair back instead of rendering.
  SceneInput in;
  const fs::path info_file = path / "render.json";
  std::error_code ec;
  if (fs::is_regular_file(info_file, ec)) {
    const nlohmann::json info = ReadJsonFile(info_file);
    if (!info.is_object() || info.value("format", "") != kRenderFormat) {
      throw InputError(info_file.string(), "format", std::string("expected ") + kRenderFormat);
    }
    const fs::path scene_file = info.value("scene_file", "");
    if (!scene_file.empty() && fs::is_regular_file(scene_file, ec)) {
      in = SceneInputFromScene(LoadSceneWithSeed(scene_file, common));
    }
    in.name = info.value("name", path.filename().string());
    in.category = info.value("category", "");
    in.seed = info.value("seed", 0);
  } else {
    in.name = path.filename().string();
    in.category = "rendered pair";
  }
  in.file = path.string();
  in.frame = ReadStereoFrameDir(path);
  return in;
}

StereoFrame FrameOf(SceneInput& in, const PipelineOptions& options) {
  if (in.frame) return *in.frame;
  spdlog::info("{}: rendering", in.name);
  return RenderStereo(*in.scene, options.render);
}

void RunRender(const fs::path& scene_file, const fs::path& out, const CommonArgs& common) {
  const PipelineOptions options = MakePipelineOptions(common.set);
  const Scene scene = LoadSceneWithSeed(scene_file, common);
  StagedOutputDir staged(out);
  spdlog::info("rendering {} ({}x{}, {} spp)", scene.name, scene.rig.camera.width,
               scene.rig.camera.height, options.render.samples_per_pixel);
  const StereoFrame frame = RenderStereo(scene, options.render);
  WriteStereoFrame(staged.path(), frame);
  WriteJsonFile(staged.path() / "render.json", RenderInfo(scene, options));
  staged.Commit();
  spdlog::info("wrote {}", staged.final_path().string());
}

// What RunAnalyze leaves to the process exit (see there); never read.
const AnalysisResult* g_analysis_kept_until_exit = nullptr;

void RunAnalyze(const AnalyzeInput& input, const fs::path& out, const CommonArgs& common) {
  const PipelineOptions options = MakePipelineOptions(common.set);
  // Read and check every input before the output folder is touched.
  std::optional<SceneInput> scene;
  StereoFrame frame;
  if (!input.scene.empty()) {
    scene = LoadSceneInput(input.scene, common);
  } else {
    frame = LoadStereoPair(input.left, input.right, input.calib);
  }
  StagedOutputDir staged(out);
  if (scene) {
    frame = FrameOf(*scene, options);
    // Keep the pair that was analysed: the folder can be analysed or reported again.
    WriteStereoFrame(staged.path(), frame);
    if (scene->scene) {
      WriteJsonFile(staged.path() / "render.json", RenderInfo(*scene->scene, options));
    }
  }
  AnalysisResult result = AnalyzeFrame(frame, options, /*draw_layers=*/false);
  // The files are independent: written side by side (hierarchy.json takes the longest).
  const fs::path& dir = staged.path();
  tbb::task_group writes;
  writes.run([&] {
    WriteJsonFile(dir / "hierarchy.json", result.hierarchy, OutputJsonLayout("hierarchy.json"));
  });
  writes.run([&] { WriteJsonFile(dir / "options.json", PipelineOptionsToJson(options)); });
  for (const auto& file : result.files) {
    writes.run([&] { WriteJsonFile(dir / file.first, file.second, OutputJsonLayout(file.first)); });
  }
  writes.run([&] { WriteRawFiles(dir, result.raw_files); });
  writes.wait();  // rethrows a failed write's exception
  staged.Commit();
  spdlog::info("wrote {}", (staged.final_path() / "hierarchy.json").string());
  // The process exits after this command (main returns): its records, a million small JSON
  // nodes, are left to the exit rather than freed one at a time (2% of the command's CPU, on
  // the critical path). Held by a global of external linkage, so they stay reachable for leak
  // checkers (a function-local static that is never read was optimised away: LSan reported the
  // 41 MB as leaked).
  g_analysis_kept_until_exit = new AnalysisResult(std::move(result));
}

namespace {

SceneInput SceneInputFromPair(const AnalyzeInput& input, const std::string& name) {
  SceneInput in;
  // "left" alone says little; the folder usually names the capture.
  const std::string folder = input.left.parent_path().filename().string();
  in.name = !name.empty()    ? name
            : folder.empty() ? input.left.stem().string()
                             : folder + "-" + input.left.stem().string();
  in.category = "real pair";
  in.file = input.left.string();
  in.frame = LoadStereoPair(input.left, input.right, input.calib);
  return in;
}

}  // namespace

fs::path RunReport(const std::vector<fs::path>& scene_files,
                   const std::optional<AnalyzeInput>& pair, const fs::path& out,
                   const CommonArgs& common, const std::string& title, const std::string& pair_name,
                   const fs::path& compare) {
  const PipelineOptions options = MakePipelineOptions(common.set);
  if (scene_files.empty() && !pair) {
    throw InputError("report", "SCENE", "give scene files or a pair (--left, --right, --calib)");
  }
  // Read and check every input before any work, so bad input leaves nothing behind.
  std::vector<SceneInput> items;
  for (const fs::path& f : scene_files) items.push_back(LoadSceneInput(f, common));
  if (pair) items.push_back(SceneInputFromPair(*pair, pair_name));
  std::set<std::string> taken = {"assets"};
  std::vector<std::string> slugs;
  for (const SceneInput& item : items) slugs.push_back(Slug(item.name, taken));
  std::vector<CompareRun> others;
  if (!compare.empty()) {
    for (size_t i = 0; i < items.size(); ++i) {
      const SceneInput& item = items[i];
      const int width = item.frame ? item.frame->left.cols : item.scene->rig.camera.width;
      const int height = item.frame ? item.frame->left.rows : item.scene->rig.camera.height;
      others.push_back(LoadCompareRun(compare, item.name, slugs[i], width, height));
    }
  }

  StagedOutputDir staged(out);
  IndexInput index;
  index.title = title;
  index.command = common.command_line;
  index.overrides = JoinOverrides(common.set);
  index.seed = common.seed ? std::to_string(*common.seed) : "each scene's own (see its page)";
  for (size_t i = 0; i < items.size(); ++i) {
    SceneInput& item = items[i];
    const auto t0 = std::chrono::steady_clock::now();
    ScenePageInput page;
    StereoFrame frame;
    spdlog::info("[{}/{}] {}", i + 1, items.size(), item.name);
    if (item.frame) {
      frame = std::move(*item.frame);
    } else {
      frame = FrameOf(item, options);
      page.summary.push_back({"render time (s)", fmt::format("{:.2f}", SecondsSince(t0))});
    }
    spdlog::info("[{}/{}] {}: analysing", i + 1, items.size(), item.name);
    AnalysisResult result =
        AnalyzeFrame(frame, options, /*draw_layers=*/true, item.scene ? &*item.scene : nullptr);

    const std::string& slug = slugs[i];
    const fs::path dir = staged.path() / "scenes" / slug;
    fs::create_directories(dir);
    page.name = item.name;
    page.category = item.category;
    page.file = item.file;
    page.seed = item.seed;
    page.objects = item.objects;
    page.warnings = item.warnings;
    page.frame = &frame;
    page.layers = std::move(result.layers);
    for (auto& s : result.summary) page.summary.push_back(std::move(s));
    page.hierarchy = std::move(result.hierarchy);
    page.files = std::move(result.files);
    page.raw_files = std::move(result.raw_files);
    page.tables = std::move(result.tables);
    page.page_data = std::move(result.page_data);
    page.pictures = std::move(result.pictures);
    page.options = PipelineOptionsToJson(options);
    page.option_catalogue = OptionCatalogue(options);
    page.gl_renderer = result.gl_renderer;
    page.page_options = options.page;
    if (!others.empty()) {
      const SurfaceCounts mine = CountSurfaces(page.hierarchy, frame.gt.ids, item.name);
      std::vector<std::string> names;
      for (const ReportObjectRow& o : item.objects) names.push_back(o.name);
      std::string link;
      if (others[i].is_page) {
        std::error_code ec;
        const fs::path final_dir = fs::absolute(staged.final_path() / "scenes" / slug, ec);
        const fs::path rel =
            fs::relative(fs::absolute(others[i].dir / "index.html", ec), final_dir, ec);
        if (!ec && !rel.empty()) link = rel.generic_string();
      }
      page.compare = CompareSection(others[i], page.options, mine, names, link);
      page.compare_image = others[i].surfaces_image;
    }
    // scene.glb is written beside the page's own files (assimp's exporter is one thread).
    tbb::task_group gltf;
    if (!result.content_3d.children.empty()) {
      page.gltf_file = "scene.glb";
      gltf.run([&] { WriteGltf(dir / page.gltf_file, result.content_3d); });
    }
    try {
      WriteScenePage(dir, page);
    } catch (...) {
      gltf.wait();
      throw;
    }
    gltf.wait();

    // A small JPEG: the index of a 256-scene suite loads 256 of them.
    cv::Mat thumb;
    cv::resize(frame.left, thumb, cv::Size(), 0.25, 0.25, cv::INTER_AREA);
    WriteJpeg(dir / "thumb.jpg", thumb, 80);

    IndexRow row;
    row.name = item.name;
    row.category = item.category;
    row.file = item.file;
    row.page = "scenes/" + slug + "/index.html";
    row.thumb = "scenes/" + slug + "/thumb.jpg";
    row.thumb_width = thumb.cols;
    row.thumb_height = thumb.rows;
    row.objects = static_cast<int>(item.objects.size());
    if (index.count_columns.empty()) {
      for (const StageCount& c : result.headline_counts) index.count_columns.push_back(c.name);
    }
    for (const StageCount& c : result.headline_counts) {
      row.counts.push_back(c.value);
      row.count_of.push_back(c.of);
    }
    row.seconds = SecondsSince(t0);
    row.bytes = FolderBytes(dir);
    index.rows.push_back(std::move(row));
  }
  WriteIndexPage(staged.path(), index);
  staged.Commit();
  return staged.final_path() / "index.html";
}

void RunTrialCommand(const fs::path& scene_file, const fs::path& grasps_file, const fs::path& out,
                     int jobs, const CommonArgs& common) {
  const PipelineOptions options = MakePipelineOptions(common.set);
  if (jobs < 0) throw InputError("trial", "--jobs", "must be >= 0 (0: every core)");
  // Read and check every input before the output folder is touched. Textures play no part
  // in physics: baked coarsely.
  SceneLoadOptions load;
  load.texels_per_metre = 20;
  load.read_only_roots = common.scene_roots;
  Scene scene = LoadScene(scene_file, load);
  if (common.seed) scene.seed = *common.seed;
  const GraspFile file = ReadGraspFile(grasps_file);
  const std::vector<TrialGrasp> grasps = TrialGraspsFromFile(file, scene, grasps_file.string());
  const SimSceneModel model = MakeSimSceneModel(scene, options.sim);
  const HandModel hand = MakeSdh2();

  StagedOutputDir staged(out);
  fs::create_directories(staged.path() / "frames");
  std::vector<std::string> frames(grasps.size());
  TrialRunnerOptions runner;
  runner.jobs = jobs;
  runner.on_trial = [&](int i, const TrialRun& run) {
    if (run.frames.frames.empty()) return;
    frames[i] = fmt::format("frames/{}.frames", grasps[i].id);
    WriteTrialFrames(staged.path() / frames[i], run.frames);
  };
  runner.on_progress = TrialProgressLog(scene.name);
  spdlog::info("{}: {} grasps from {}", scene.name, grasps.size(), grasps_file.string());
  const TrialBatch batch = RunTrials(model, hand, grasps, options.sim, runner);

  TrialsFileInfo info{scene.name, scene_file.string(), grasps_file.string(),
                      OptionsToJson(options.sim)};
  WriteJsonFile(staged.path() / "trials.json", TrialsToJson(info, batch.results, frames));
  WriteTextFile(staged.path() / "trials.csv", TrialsToCsv(scene.name, batch.results, frames));
  // Wall-clock figures vary from run to run, so they stay out of the results files.
  nlohmann::json timings;
  timings["wall_seconds"] = batch.wall_seconds;
  timings["trials_per_second"] = batch.wall_seconds > 0 ? grasps.size() / batch.wall_seconds : 0;
  timings["jobs"] = batch.jobs;
  nlohmann::json rows = nlohmann::json::array();
  for (size_t i = 0; i < grasps.size(); ++i) {
    rows.push_back({{"grasp_id", grasps[i].id}, {"wall_ms", batch.wall_ms[i]}});
  }
  timings["trials"] = std::move(rows);
  WriteJsonFile(staged.path() / "timings.json", timings);
  staged.Commit();
  const TrialSummary all = SummariseByType(batch.results).at("all");
  spdlog::info("{}: {} trials, {} successes of {} attempts; wrote {}", scene.name, all.trials,
               all.successes, all.attempts, staged.final_path().string());
}

fs::path RunDemo(const fs::path& out, const CommonArgs& common) {
  const fs::path dir = ScenesDir() / "demo";
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  if (ec || files.empty()) {
    throw InputError(dir.string(), "",
                     "no demo scenes found (set ECVGRASP_SCENES to the scenes/ folder)");
  }
  std::sort(files.begin(), files.end());
  return RunReport(files, std::nullopt, out, common, "ecvgrasp demo suite");
}

}  // namespace ecvgrasp
