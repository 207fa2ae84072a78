// SPDX-License-Identifier: MIT
#include "app/commands.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <set>

#include "app/pipeline.h"
#include "app/report_writer.h"
#include "core/common/errors.h"
#include "core/io/image_io.h"
#include "core/io/json_file.h"
#include "core/io/output_dir.h"
#include "core/scene/scene_loader.h"
#include "core/stereo/rectify.h"
#include "render/embree/stereo_renderer.h"

namespace ecvgrasp {
namespace fs = std::filesystem;

namespace {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Scene LoadSceneWithSeed(const fs::path& file, const CommonArgs& common) {
  Scene scene = LoadScene(file);
  if (common.seed) scene.seed = *common.seed;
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

fs::path ScenesDir() {
  if (const char* env = std::getenv("ECVGRASP_SCENES"); env && *env) return env;
  return fs::path(ECVGRASP_SOURCE_DIR) / "scenes";
}

void RunRender(const fs::path& scene_file, const fs::path& out, const CommonArgs& common) {
  const PipelineOptions options = MakePipelineOptions(common.set);
  const Scene scene = LoadSceneWithSeed(scene_file, common);
  StagedOutputDir staged(out);
  spdlog::info("rendering {} ({}x{}, {} spp)", scene.name, scene.rig.camera.width,
               scene.rig.camera.height, options.render.samples_per_pixel);
  const StereoFrame frame = RenderStereo(scene, options.render);
  WriteStereoFrame(staged.path(), frame);
  staged.Commit();
  spdlog::info("wrote {}", staged.final_path().string());
}

void RunAnalyze(const AnalyzeInput& input, const fs::path& out, const CommonArgs& common) {
  const PipelineOptions options = MakePipelineOptions(common.set);
  // Read and check every input before the output folder is touched.
  std::optional<Scene> scene;
  StereoFrame frame;
  if (!input.scene.empty()) {
    scene = LoadSceneWithSeed(input.scene, common);
  } else {
    frame = LoadStereoPair(input.left, input.right, input.calib);
  }
  StagedOutputDir staged(out);
  if (scene) frame = RenderStereo(*scene, options.render);
  const AnalysisResult result = AnalyzeFrame(frame, options, /*draw_layers=*/false);
  WriteJsonFile(staged.path() / "hierarchy.json", result.hierarchy);
  WriteJsonFile(staged.path() / "options.json", PipelineOptionsToJson(options));
  for (const auto& [name, content] : result.files) WriteJsonFile(staged.path() / name, content);
  staged.Commit();
  spdlog::info("wrote {}", (staged.final_path() / "hierarchy.json").string());
}

namespace {

// One page of a report: a scene (rendered first) or a real pair given on the command line.
struct ReportItem {
  std::string name, category, file;
  int seed = 0;
  std::vector<ReportObjectRow> objects;
  std::optional<Scene> scene;  // rendered when set
  StereoFrame pair;            // the real pair otherwise
};

ReportItem ItemFromScene(Scene scene) {
  ReportItem item;
  item.name = scene.name;
  item.category = scene.category;
  item.file = scene.file.string();
  item.seed = scene.seed;
  for (const SceneObject& o : scene.objects)
    item.objects.push_back({o.name, o.model_file.string()});
  item.scene = std::move(scene);
  return item;
}

ReportItem ItemFromPair(const AnalyzeInput& input) {
  ReportItem item;
  // "left" alone says little; the folder usually names the capture.
  const std::string folder = input.left.parent_path().filename().string();
  item.name =
      folder.empty() ? input.left.stem().string() : folder + "-" + input.left.stem().string();
  item.category = "real pair";
  item.file = input.left.string();
  item.pair = LoadStereoPair(input.left, input.right, input.calib);
  return item;
}

}  // namespace

fs::path RunReport(const std::vector<fs::path>& scene_files,
                   const std::optional<AnalyzeInput>& pair, const fs::path& out,
                   const CommonArgs& common, const std::string& title) {
  const PipelineOptions options = MakePipelineOptions(common.set);
  if (scene_files.empty() && !pair) {
    throw InputError("report", "SCENE", "give scene files or a pair (--left, --right, --calib)");
  }
  // Read and check every input before any work, so bad input leaves nothing behind.
  std::vector<ReportItem> items;
  for (const fs::path& f : scene_files)
    items.push_back(ItemFromScene(LoadSceneWithSeed(f, common)));
  if (pair) items.push_back(ItemFromPair(*pair));

  StagedOutputDir staged(out);
  IndexInput index;
  index.title = title;
  index.command = common.command_line;
  index.overrides = JoinOverrides(common.set);
  index.seed = common.seed ? std::to_string(*common.seed) : "each scene's own (see its page)";
  std::set<std::string> taken = {"assets"};
  for (size_t i = 0; i < items.size(); ++i) {
    ReportItem& item = items[i];
    const auto t0 = std::chrono::steady_clock::now();
    ScenePageInput page;
    StereoFrame frame;
    if (item.scene) {
      spdlog::info("[{}/{}] {}: rendering", i + 1, items.size(), item.name);
      frame = RenderStereo(*item.scene, options.render);
      page.summary.push_back({"render time (s)", fmt::format("{:.2f}", SecondsSince(t0))});
    } else {
      frame = std::move(item.pair);
    }
    spdlog::info("[{}/{}] {}: analysing", i + 1, items.size(), item.name);
    AnalysisResult result = AnalyzeFrame(frame, options, /*draw_layers=*/true);

    const std::string slug = Slug(item.name, taken);
    const fs::path dir = staged.path() / "scenes" / slug;
    fs::create_directories(dir);
    page.name = item.name;
    page.category = item.category;
    page.file = item.file;
    page.seed = item.seed;
    page.objects = item.objects;
    page.frame = &frame;
    page.layers = std::move(result.layers);
    for (auto& s : result.summary) page.summary.push_back(std::move(s));
    page.hierarchy = std::move(result.hierarchy);
    page.files = std::move(result.files);
    page.tables = std::move(result.tables);
    page.options = PipelineOptionsToJson(options);
    WriteScenePage(dir, page);

    cv::Mat thumb;
    cv::resize(frame.left, thumb, cv::Size(), 0.25, 0.25, cv::INTER_AREA);
    WritePng(dir / "thumb.png", thumb);

    IndexRow row;
    row.name = item.name;
    row.category = item.category;
    row.file = item.file;
    row.page = "scenes/" + slug + "/index.html";
    row.thumb = "scenes/" + slug + "/thumb.png";
    row.objects = static_cast<int>(item.objects.size());
    if (index.count_columns.empty()) {
      for (const auto& [name, value] : result.headline_counts) index.count_columns.push_back(name);
    }
    for (const auto& [name, value] : result.headline_counts) row.counts.push_back(value);
    row.seconds = SecondsSince(t0);
    index.rows.push_back(std::move(row));
  }
  WriteIndexPage(staged.path(), index);
  staged.Commit();
  return staged.final_path() / "index.html";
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
