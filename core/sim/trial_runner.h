// SPDX-License-Identifier: MIT
// Many trials of one scene in parallel, one trial per thread at a time. Every trial builds its
// own Bullet world from the shared read-only models, so its result is the same bit for bit
// whatever the number of jobs and whichever thread runs it; results come back in grasp order.
#pragma once

#include <functional>
#include <vector>

#include "core/sim/trial.h"

namespace ecvgrasp {

struct TrialProgress {
  int done = 0;
  int total = 0;
  double elapsed_seconds = 0;  // wall time since the run started
};

struct TrialRunnerOptions {
  int jobs = 0;  // threads; 0 = every hardware thread
  // Called with every finished trial as it finishes (in completion order, one call at a time,
  // from a worker thread): e.g. to write its frames and let them go. `index` is the grasp's
  // position in the input. May be empty.
  std::function<void(int index, const TrialRun& run)> on_trial;
  // Called after each trial (one call at a time). May be empty.
  std::function<void(const TrialProgress&)> on_progress;
};

struct TrialBatch {
  std::vector<TrialResult> results;  // in grasp order
  std::vector<double> wall_ms;       // per trial, wall time (not deterministic)
  double wall_seconds = 0;           // whole run
  int jobs = 1;                      // threads used
};

// Exceptions from callbacks are rethrown on the calling thread after the workers stop.
TrialBatch RunTrials(const SimSceneModel& scene, const HandModel& hand,
                     const std::vector<TrialGrasp>& grasps, const SimOptions& options,
                     const TrialRunnerOptions& runner = {});

}  // namespace ecvgrasp
