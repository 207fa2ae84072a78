// SPDX-License-Identifier: MIT
// Trial results as files (DESIGN section 11): trials.csv and trials.json, one row per grasp,
// byte-identical for identical inputs (no wall-clock figures in them; those go to
// timings.json), and the per-type summary that reports and the benchmark use.
//
// trials.csv columns: scene, grasp_id, type, fingers, outcome, visgrab, success, q_lift,
// sim_seconds, object, fingers_in_contact, grip_force_n, hold_drift_mm, frames, detail.
// trials.json: {"format": "ecvgrasp-trials/1", "scene": .., "scene_file": .., "grasps_file": ..,
// "options": {sim options}, "trials": [row objects, the CSV's fields plus
// palm_displacement and object_displacement (m, world)], "per_type": {type: summary}}.
#pragma once

#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/sim/trial.h"

namespace ecvgrasp {

inline constexpr const char* kTrialsFileFormat = "ecvgrasp-trials/1";

// Outcome counts of one grasp type (or of all). Attempts are the trials that count in the
// statistics: collisions (a visual check could have caught them), unreachable grasps and
// simulator failures are counted but excluded, as in the paper.
struct TrialSummary {
  std::array<int, kTrialOutcomeCount> outcomes{};  // indexed by TrialOutcome
  int trials = 0;
  int attempts = 0;   // no_slip + low_slip + high_slip + drop + miss
  int successes = 0;  // no_slip + low_slip
  double success_rate() const { return attempts ? double(successes) / attempts : 0.0; }
  void Add(const TrialResult& r);
};
// Per type, plus "all".
std::map<std::string, TrialSummary> SummariseByType(const std::vector<TrialResult>& results);

struct TrialsFileInfo {
  std::string scene;                                  // scene name
  std::string scene_file;                             // as given
  std::string grasps_file;                            // as given, or "" for the scene's own grasps
  nlohmann::json options = nlohmann::json::object();  // the SimOptions used
};

// `frames[i]`: the recorded frames file of trial i relative to the output folder ("" none).
nlohmann::json TrialsToJson(const TrialsFileInfo& info, const std::vector<TrialResult>& results,
                            const std::vector<std::string>& frames);
std::string TrialsToCsv(const std::string& scene, const std::vector<TrialResult>& results,
                        const std::vector<std::string>& frames);

}  // namespace ecvgrasp
