// SPDX-License-Identifier: MIT
#include "core/sim/trial_runner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

namespace ecvgrasp {

TrialBatch RunTrials(const SimSceneModel& scene, const HandModel& hand,
                     const std::vector<TrialGrasp>& grasps, const SimOptions& options,
                     const TrialRunnerOptions& runner) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const int total = static_cast<int>(grasps.size());
  TrialBatch batch;
  batch.results.resize(total);
  batch.wall_ms.resize(total, 0.0);
  int jobs = runner.jobs > 0 ? runner.jobs : static_cast<int>(std::thread::hardware_concurrency());
  jobs = std::clamp(jobs, 1, std::max(1, total));
  batch.jobs = jobs;

  std::atomic<int> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;  // guards the callbacks, `done` and `error`
  int done = 0;
  std::exception_ptr error;

  auto worker = [&] {
    while (!stop) {
      const int i = next++;
      if (i >= total) return;
      const auto start = Clock::now();
      TrialRun run = RunTrial(scene, hand, grasps[i], options);
      const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
      std::lock_guard<std::mutex> lock(mutex);
      try {
        if (runner.on_trial) runner.on_trial(i, run);
        batch.results[i] = std::move(run.result);
        batch.wall_ms[i] = ms;
        ++done;
        if (runner.on_progress) {
          runner.on_progress(
              {done, total, std::chrono::duration<double>(Clock::now() - t0).count()});
        }
      } catch (...) {
        if (!error) error = std::current_exception();
        stop = true;
      }
    }
  };
  std::vector<std::thread> threads;
  for (int k = 1; k < jobs; ++k) threads.emplace_back(worker);
  worker();  // the calling thread works too
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  batch.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return batch;
}

}  // namespace ecvgrasp
