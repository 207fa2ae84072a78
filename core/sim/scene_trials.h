// SPDX-License-Identifier: MIT
// The trials of one scene's grasps, as `report` runs them on the scene's own grasps (and as
// anyone may run a grasp file on a scene): the grasps in the world frame, the ones selected
// (SceneTrialOptions::max_per_scene), their results and recorded frames, and the files
// `trial` and `report` write for them (DESIGN section 11).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "core/grasp/grasp_file.h"
#include "core/scene/scene.h"
#include "core/sim/trial_runner.h"

namespace ecvgrasp {

struct SceneTrials {
  std::string scene;                 // scene name
  std::vector<TrialGrasp> grasps;    // every grasp, world frame, in file order
  std::vector<int> tried;            // indices into `grasps` that were simulated, ascending
  std::vector<TrialResult> results;  // per tried grasp
  std::vector<TrialFrames> frames;   // per tried grasp (empty when none were recorded)
  std::vector<double> wall_ms;       // per tried grasp (not deterministic)
  double wall_seconds = 0;
  int jobs = 1;
  int max_trials = 0;                                 // as asked
  nlohmann::json options = nlohmann::json::object();  // the SimOptions used
  // Index into `tried` / `results` of grasp `g`, or -1 when it was not simulated.
  int ResultIndexOf(int g) const;
};

// Simulates the grasps SelectTrialGrasps(grasps, max_trials) picks. `where` names the grasp
// file in errors (a camera-frame file needs the scene's world_from_cam). runner.on_trial is
// called with indices into the tried list.
SceneTrials RunSceneTrials(const Scene& scene, const GraspFile& file, const std::string& where,
                           const SimOptions& options, int max_trials,
                           const TrialRunnerOptions& runner = {});

// "frames/<grasp id>.frames" for a tried grasp with recorded frames, else "".
std::vector<std::string> FramesFileNames(const SceneTrials& t);
// trials.json (core/sim/trial_io.h) for the tried grasps.
nlohmann::json SceneTrialsToJson(const SceneTrials& t, const std::string& scene_file,
                                 const std::string& grasps_file);
// trials.csv, then every frames file: (path relative to the output folder, bytes).
std::vector<std::pair<std::string, std::string>> SceneTrialFiles(const SceneTrials& t);

}  // namespace ecvgrasp
