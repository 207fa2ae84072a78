// SPDX-License-Identifier: MIT
#include "core/sim/scene_trials.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/common/options.h"
#include "core/hand/sdh2.h"
#include "core/sim/trial_grasps.h"
#include "core/sim/trial_io.h"

namespace ecvgrasp {

int SceneTrials::ResultIndexOf(int g) const {
  const auto it = std::lower_bound(tried.begin(), tried.end(), g);
  return it != tried.end() && *it == g ? static_cast<int>(it - tried.begin()) : -1;
}

SceneTrials RunSceneTrials(const Scene& scene, const GraspFile& file, const std::string& where,
                           const SimOptions& options, int max_trials,
                           const TrialRunnerOptions& runner) {
  SceneTrials t;
  t.scene = scene.name;
  t.max_trials = max_trials;
  t.options = OptionsToJson(options);
  t.grasps = TrialGraspsFromFile(file, scene, where);
  t.tried = SelectTrialGrasps(t.grasps, max_trials);
  if (t.tried.empty()) return t;
  std::vector<TrialGrasp> run;
  run.reserve(t.tried.size());
  for (int i : t.tried) run.push_back(t.grasps[i]);
  const SimSceneModel model = MakeSimSceneModel(scene, options);
  static const HandModel hand = MakeSdh2();
  t.frames.resize(run.size());
  TrialRunnerOptions keep = runner;
  keep.on_trial = [&](int i, const TrialRun& r) {
    t.frames[i] = r.frames;
    if (runner.on_trial) runner.on_trial(i, r);
  };
  TrialBatch batch = RunTrials(model, hand, run, options, keep);
  t.results = std::move(batch.results);
  t.wall_ms = std::move(batch.wall_ms);
  t.wall_seconds = batch.wall_seconds;
  t.jobs = batch.jobs;
  return t;
}

std::vector<std::string> FramesFileNames(const SceneTrials& t) {
  std::vector<std::string> names(t.tried.size());
  for (size_t i = 0; i < t.tried.size(); ++i) {
    if (i < t.frames.size() && !t.frames[i].frames.empty()) {
      names[i] = fmt::format("frames/{}.frames", t.grasps[t.tried[i]].id);
    }
  }
  return names;
}

nlohmann::json SceneTrialsToJson(const SceneTrials& t, const std::string& scene_file,
                                 const std::string& grasps_file) {
  const TrialsFileInfo info{t.scene, scene_file, grasps_file, t.options};
  return TrialsToJson(info, t.results, FramesFileNames(t));
}

std::vector<std::pair<std::string, std::string>> SceneTrialFiles(const SceneTrials& t) {
  const std::vector<std::string> names = FramesFileNames(t);
  std::vector<std::pair<std::string, std::string>> out;
  out.push_back({"trials.csv", TrialsToCsv(t.scene, t.results, names)});
  for (size_t i = 0; i < names.size(); ++i) {
    if (!names[i].empty()) out.push_back({names[i], EncodeTrialFrames(t.frames[i])});
  }
  return out;
}

}  // namespace ecvgrasp
