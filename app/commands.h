// SPDX-License-Identifier: MIT
// The ecvgrasp subcommands. Each takes parsed arguments, does its work into a staged output
// folder (renamed into place only when complete) and throws InputError/WorkError on failure.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/pipeline.h"
#include "app/report_writer.h"
#include "core/scene/scene.h"

namespace ecvgrasp {

struct CommonArgs {
  std::vector<std::string> set;  // --set stage.option=value
  std::optional<int> seed;       // --seed, replaces every scene's seed
  // --scene-root: further read-only folders scenes may take meshes, models and textures from
  std::vector<std::filesystem::path> scene_roots;
  std::string command_line;  // for the report's "Run" section
};

struct AnalyzeInput {
  std::filesystem::path scene;  // a scene file, or empty when left/right/calib are given
  std::filesystem::path left, right, calib;
};

// One scene to work on: a scene file (rendered on demand), a folder that `render` or
// `analyze SCENE` wrote (read back, not rendered again; its scene file, when it still exists,
// gives the page its objects and the trials their true geometry), or a real pair.
struct SceneInput {
  std::string name, category, file;
  int seed = 0;
  std::vector<ReportObjectRow> objects;
  std::vector<std::string> warnings;  // core/scene/scene_warnings.h
  std::optional<Scene> scene;         // the scene, when known
  std::optional<StereoFrame> frame;   // the pair, when already rendered or read
};

// A scene file or a render output folder (see SceneInput). Throws InputError.
SceneInput LoadSceneInput(const std::filesystem::path& path, const CommonArgs& common);
// The input's pair: the one read, or rendered now.
StereoFrame FrameOf(SceneInput& input, const PipelineOptions& options);

void RunRender(const std::filesystem::path& scene, const std::filesystem::path& out,
               const CommonArgs& common);
void RunAnalyze(const AnalyzeInput& input, const std::filesystem::path& out,
                const CommonArgs& common);
// Scene files and/or one real pair, one page each. Returns the path of the written index.html.
// `compare`, when given, is another run of the same scene(s) (app/compare.h) that each page
// sets beside its own; it is read and checked before anything is written.
std::filesystem::path RunReport(const std::vector<std::filesystem::path>& scenes,
                                const std::optional<AnalyzeInput>& pair,
                                const std::filesystem::path& out, const CommonArgs& common,
                                const std::string& title, const std::string& pair_name = "",
                                const std::filesystem::path& compare = {});
// Simulates every grasp of a grasp file (DESIGN section 7, ours or another planner's) on the
// scene's true geometry: trials.csv, trials.json, timings.json and frames/<grasp id>.frames.
// jobs = 0: every hardware thread.
void RunTrialCommand(const std::filesystem::path& scene, const std::filesystem::path& grasps,
                     const std::filesystem::path& out, int jobs, const CommonArgs& common);

// The embedded default suite (scenes/demo/*.json). Returns the path of index.html.
std::filesystem::path RunDemo(const std::filesystem::path& out, const CommonArgs& common);

// `ecvgrasp options [STAGE]`: every stage option (or one stage's) with its value (default plus
// --set), unit, range and meaning, as text or JSON. Throws InputError for an unknown stage.
std::string RunOptions(const std::string& stage, bool json, const CommonArgs& common);

// Folder holding the scene library (objects/, demo/): $ECVGRASP_SCENES if set, else the
// source tree's scenes/ the binary was built from.
std::filesystem::path ScenesDir();

}  // namespace ecvgrasp
