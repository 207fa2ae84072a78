// SPDX-License-Identifier: MIT
// ecvgrasp command line. Exit codes: 0 success, 1 failure during work, 2 bad usage or input
// (one line on stderr saying what and where).
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <optional>

#include "app/bench_command.h"
#include "app/commands.h"
#include "app/heap.h"
#include "app/version.h"
#include "core/common/errors.h"

namespace {

void AddCommon(CLI::App* cmd, ecvgrasp::CommonArgs& common) {
  cmd->add_option("--set", common.set,
                  "Override a stage option, stage.option=value (repeatable), e.g. "
                  "--set render.spp=8");
  cmd->add_option("--seed", common.seed, "Seed replacing every scene's seed (noise, sampling)");
  cmd->add_option("--scene-root", common.scene_roots,
                  "Also let scenes read meshes, models and textures from this folder, by "
                  "absolute or relative path (repeatable; read only)");
}

int Fail(int code, const std::string& message) {
  // One line whatever the message holds (a library's multi-line text, a quoted user string).
  std::fprintf(stderr, "ecvgrasp: error: %s\n", ecvgrasp::OneLine(message).c_str());
  return code;
}

// --left/--right/--calib: all three or none; throws InputError naming the missing one.
std::optional<ecvgrasp::AnalyzeInput> PairArgs(const std::string& command,
                                               const std::filesystem::path& left,
                                               const std::filesystem::path& right,
                                               const std::filesystem::path& calib) {
  if (left.empty() && right.empty() && calib.empty()) return std::nullopt;
  for (const auto& [name, value] :
       {std::pair{"--left", &left}, {"--right", &right}, {"--calib", &calib}}) {
    if (value->empty()) {
      throw ecvgrasp::InputError(command, name,
                                 "missing (a real pair needs --left, --right and --calib)");
    }
  }
  return ecvgrasp::AnalyzeInput{{}, left, right, calib};
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  ecvgrasp::PrepareHeap();  // before any thread: see heap.h
  auto logger = spdlog::stderr_logger_st("ecvgrasp");
  logger->set_pattern("ecvgrasp: %v");
  spdlog::set_default_logger(logger);

  CLI::App app{
      "ecvgrasp: grasping unknown objects from stereo with an Early Cognitive Vision hierarchy.\n"
      "Exit codes: 0 success, 1 failure during work, 2 bad usage or bad input."};
  app.set_version_flag("--version", ecvgrasp::kVersion);
  app.require_subcommand(1, 1);

  ecvgrasp::CommonArgs common;
  for (int i = 0; i < argc; ++i) common.command_line += (i ? " " : "") + std::string(argv[i]);

  fs::path scene, out, left, right, calib;
  std::vector<fs::path> scenes;
  std::string title = "ecvgrasp report";
  std::string pair_name;

  CLI::App* render = app.add_subcommand(
      "render",
      "Render a scene into a rectified stereo pair with calibration and ground truth:\n"
      "left.png, right.png, calib.yml, gt/depth.tiff, gt/ids.png, gt/normals.tiff");
  render->add_option("SCENE", scene, "Scene file (ecvgrasp-scene/1 JSON)")->required();
  render->add_option("--out", out, "Output folder (created; replaced if an earlier output)")
      ->required();
  AddCommon(render, common);

  CLI::App* analyze = app.add_subcommand(
      "analyze",
      "Build the ECV hierarchy of a scene (rendered first) or of a real rectified pair;\n"
      "writes hierarchy.json and options.json");
  analyze->add_option("SCENE", scene,
                      "Scene file, or a folder `render` wrote (not rendered again); or give "
                      "--left, --right and --calib");
  analyze->add_option("--left", left, "Left image of a real pair");
  analyze->add_option("--right", right, "Right image of a real pair");
  analyze->add_option("--calib", calib,
                      "Calibration of a real pair (calib.yml or OpenCV stereo YAML)");
  analyze->add_option("--out", out, "Output folder")->required();
  AddCommon(analyze, common);

  CLI::App* report = app.add_subcommand(
      "report",
      "Run the whole pipeline on scenes and write static HTML: index.html plus one page\n"
      "per scene (opens from disk, no network)");
  report->add_option("SCENE", scenes,
                     "Scene files, or folders `render` wrote (not rendered again)");
  report->add_option("--left", left, "Left image of a real pair (adds a page for it)");
  report->add_option("--right", right, "Right image of the real pair");
  report->add_option("--calib", calib, "Calibration of the real pair");
  report->add_option("--out", out, "Output folder")->required();
  report->add_option("--title", title, "Title of the index page");
  report->add_option("--name", pair_name,
                     "Name of the real pair's page (default: from its folder)");
  fs::path compare;
  report->add_option("--compare", compare,
                     "Another run of the same scene (a report, one of its scene folders, or an "
                     "analyze folder): each page lists the options that differ and shows both "
                     "runs' surfaces with their counts");
  AddCommon(report, common);

  fs::path grasps;
  int jobs = 0;
  CLI::App* trial = app.add_subcommand(
      "trial",
      "Simulate the grasps of a grasp file (ours or another planner's, DESIGN section 7) with\n"
      "the SDH-2 in Bullet on the scene's true geometry: trials.csv, trials.json,\n"
      "timings.json and frames/<grasp id>.frames (recorded body poses)");
  trial->add_option("SCENE", scene, "Scene file (ecvgrasp-scene/1 JSON)")->required();
  trial->add_option("--grasps", grasps, "Grasp file (ecvgrasp-grasps/1 JSON)")->required();
  trial->add_option("--out", out, "Output folder")->required();
  trial->add_option("--jobs", jobs, "Parallel trials (default 0: every core)");
  AddCommon(trial, common);

  CLI::App* demo = app.add_subcommand(
      "demo",
      "Run the embedded default suite (scenes/demo) end to end and print the path of its "
      "index.html");
  demo->add_option("--out", out, "Output folder")->required();
  AddCommon(demo, common);

  std::string options_stage;
  bool options_json = false;
  CLI::App* options = app.add_subcommand(
      "options",
      "List every stage option (or one stage's) with its value, unit, range and meaning; "
      "--set shows the values it would use");
  options->add_option("STAGE", options_stage,
                      "Only this stage (e.g. texlets) or branch (edges, texture)");
  options->add_flag("--json", options_json, "Print JSON instead of a table");
  options->add_option("--set", common.set, "Override a stage option, stage.option=value");

  ecvgrasp::BenchArgs bench_args;
  std::string shard = "1/1";
  std::vector<fs::path> runs;
  CLI::App* bench = app.add_subcommand(
      "bench",
      "The benchmark (DESIGN 9): render, analyze and simulate every generated grasp of every\n"
      "scene in SUITE (a folder of scene files); resumable (run the same command again);\n"
      "writes summary.json, success_vs_n.csv, per_object.csv, timings.json, scenes/*/");
  bench->add_option("SUITE", bench_args.suite, "Folder of scene files, e.g. scenes/bench")
      ->required();
  bench->add_option("--out", bench_args.out, "Run folder (created, or resumed)")->required();
  bench->add_option("--shard", shard, "i/n: this run takes scenes i, i+n, ... (1-based)");
  bench->add_option("--jobs", bench_args.jobs, "Trial threads (0: every core)");
  bench->add_option("--hierarchy", bench_args.hierarchy,
                    "Keep hierarchy.json per scene: off (default), compact (no 2D primitives) "
                    "or full");
  bench->add_flag("--frames", bench_args.frames, "Keep every trial's recorded frames");
  bench->add_option("--draws", bench_args.draws, "Random draws per scene (default 20)");
  bench->add_option("--max-scenes", bench_args.max_scenes,
                    "Only the first scenes of the suite (0: all)");
  bool no_baselines = false;
  bench->add_flag("--no-baselines", no_baselines,
                  "Leave out the baselines (antipodal, top-down) that otherwise run through "
                  "the same trials and are reported beside the EGAs");
  AddCommon(bench, common);

  CLI::App* merge = app.add_subcommand(
      "merge", "Join finished bench shards: their scene results and one summary.json");
  merge->add_option("DIR", runs, "Bench run folders (every shard of one run)")->required();
  merge->add_option("--out", out, "Output folder")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return Fail(2, std::string(e.what()) + " (see ecvgrasp --help)");
  }

  try {
    if (render->parsed()) {
      ecvgrasp::RunRender(scene, out, common);
    } else if (analyze->parsed()) {
      const auto pair = PairArgs("analyze", left, right, calib);
      if (pair.has_value() == !scene.empty()) {
        return Fail(2, "analyze: give either SCENE or all of --left, --right and --calib");
      }
      ecvgrasp::RunAnalyze(pair ? *pair : ecvgrasp::AnalyzeInput{scene, {}, {}, {}}, out, common);
    } else if (report->parsed()) {
      const auto pair = PairArgs("report", left, right, calib);
      const fs::path index =
          ecvgrasp::RunReport(scenes, pair, out, common, title, pair_name, compare);
      std::cout << index.string() << "\n";
    } else if (options->parsed()) {
      std::cout << ecvgrasp::RunOptions(options_stage, options_json, common);
    } else if (trial->parsed()) {
      ecvgrasp::RunTrialCommand(scene, grasps, out, jobs, common);
    } else if (bench->parsed()) {
      ecvgrasp::ParseShard(shard, bench_args);
      bench_args.baselines = !no_baselines;
      ecvgrasp::RunBench(bench_args, common);
    } else if (merge->parsed()) {
      ecvgrasp::RunMerge(runs, out);
    } else if (demo->parsed()) {
      const fs::path index = ecvgrasp::RunDemo(out, common);
      std::cout << index.string() << "\n";
    }
  } catch (const ecvgrasp::InputError& e) {
    return Fail(2, e.what());
  } catch (const ecvgrasp::WorkError& e) {
    return Fail(1, e.what());
  } catch (const std::exception& e) {
    return Fail(1, e.what());
  }
  return 0;
}
