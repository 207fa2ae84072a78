// SPDX-License-Identifier: MIT
// Grasp trials per second (issue 8 targets: >= 10 trials/s on 2 cores, peak memory < 1 GiB
// with 2 jobs).
//
//   build/bench/sim_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//
// BM_Trial/<case>: one trial per iteration (process CPU time), on the test scenes: a
// two-finger grasp across a 6 cm box (lifted), a three-finger grasp around a can (lifted),
// the box grasp 20 cm away (a miss: the fingers close to their limits).
// BM_DemoTrials/<jobs>: every object of the demo suite's scenes (scenes/demo) grasped from
// above, two- and three-finger, at several yaws and heights (generated from the true
// geometry, 64 trials), run by RunTrials with that many jobs: trials_per_s (wall),
// median_sim_s (simulated seconds per trial), success_fraction, peak_rss_mib.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <filesystem>
#include <vector>

#include "core/common/units.h"
#include "core/scene/scene_loader.h"
#include "core/sim/trial_runner.h"

namespace ecvgrasp {
namespace {

namespace fs = std::filesystem;

double PeakRssMib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // KiB on Linux
}

SimSceneModel Model(const fs::path& file) {
  SceneLoadOptions load;
  load.texels_per_metre = 20;
  return MakeSimSceneModel(LoadScene(file, load), SimOptions{});
}

const HandModel& Hand() {
  static const HandModel hand = MakeSdh2();
  return hand;
}

// A top grasp (approach = world -z) at `centre`, closing along the world direction at `yaw`,
// with contacts `half_width` either side (two fingers) or on a circle (three fingers).
TrialGrasp TopGrasp(int id, int fingers, const Eigen::Vector3d& centre, double yaw,
                    double half_width) {
  TrialGrasp g;
  g.id = id;
  g.type = fingers == 2 ? "top2" : "top3";
  g.fingers = fingers;
  g.world_from_hand.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  g.world_from_hand.translation() = centre + Eigen::Vector3d(0, 0, 0.2);
  const int n = fingers == 2 ? 2 : 3;
  for (int k = 0; k < n; ++k) {
    const double a = yaw + kPi + 2 * kPi * k / n;
    const Eigen::Vector3d d(std::cos(a), std::sin(a), 0);
    g.contacts.push_back({centre + half_width * d, -d});
  }
  return g;
}

// Half extent of an object along a horizontal world direction, from its tessellation, and
// its top height.
void Extent(const SceneObject& o, const Eigen::Vector3d& dir, double& half, double& top) {
  double lo = 1e9, hi = -1e9;
  top = -1e9;
  for (const MeshPart& p : o.parts) {
    for (const Eigen::Vector3f& v : p.mesh.vertices) {
      const Eigen::Vector3d w = o.world_from_object * v.cast<double>();
      lo = std::min(lo, w.dot(dir));
      hi = std::max(hi, w.dot(dir));
      top = std::max(top, w.z());
    }
  }
  half = (hi - lo) / 2;
}

struct DemoBatch {
  std::vector<SimSceneModel> models;
  std::vector<std::vector<TrialGrasp>> grasps;
  int count = 0;
};

const DemoBatch& Demo() {
  static const DemoBatch batch = [] {
    DemoBatch b;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(fs::path(ECVGRASP_SOURCE_DIR) / "scenes/demo")) {
      if (e.path().extension() == ".json") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    SceneLoadOptions load;
    load.texels_per_metre = 20;
    for (const fs::path& f : files) {
      const Scene scene = LoadScene(f, load);
      b.models.push_back(MakeSimSceneModel(scene, SimOptions{}));
      std::vector<TrialGrasp> grasps;
      int id = 0;
      for (const SceneObject& o : scene.objects) {
        const Eigen::Vector3d c = o.world_from_object.translation();
        for (double yaw_deg : {0.0, 45.0, 90.0, 135.0}) {
          const double yaw = yaw_deg * kDegToRad;
          double half = 0, top = 0;
          Extent(o, Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0), half, top);
          const Eigen::Vector3d centre(c.x(), c.y(), top);
          grasps.push_back(TopGrasp(id++, 2, centre, yaw, half));
          grasps.push_back(TopGrasp(id++, 3, centre, yaw, half));
        }
      }
      b.count += static_cast<int>(grasps.size());
      b.grasps.push_back(std::move(grasps));
    }
    return b;
  }();
  return batch;
}

void BM_Trial(benchmark::State& state, const char* scene, TrialGrasp grasp) {
  const SimSceneModel model = Model(fs::path(ECVGRASP_SOURCE_DIR) / "tests/data/sim" / scene);
  TrialResult r;
  for (auto _ : state) {
    r = RunTrial(model, Hand(), grasp, SimOptions{}).result;
  }
  state.counters["sim_s"] = r.sim_seconds;
  state.counters["q_lift"] = r.q_lift;
  state.counters["success"] = r.success();
}
BENCHMARK_CAPTURE(BM_Trial, box_two_finger, "box6.json",
                  TopGrasp(0, 2, Eigen::Vector3d(0, 0, 0.12), 0, 0.03))
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_Trial, can_three_finger, "can.json",
                  TopGrasp(0, 3, Eigen::Vector3d(0, 0, 0.12), 0, 0.033))
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_Trial, box_miss, "box6.json",
                  TopGrasp(0, 2, Eigen::Vector3d(0.2, 0, 0.12), 0, 0.03))
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();

void BM_DemoTrials(benchmark::State& state) {
  const DemoBatch& demo = Demo();
  std::vector<double> sim_seconds;
  int successes = 0;
  for (auto _ : state) {
    sim_seconds.clear();
    successes = 0;
    for (size_t s = 0; s < demo.models.size(); ++s) {
      TrialRunnerOptions runner;
      runner.jobs = static_cast<int>(state.range(0));
      const TrialBatch batch = RunTrials(demo.models[s], Hand(), demo.grasps[s], {}, runner);
      for (const TrialResult& r : batch.results) {
        sim_seconds.push_back(r.sim_seconds);
        successes += r.success();
      }
    }
  }
  std::nth_element(sim_seconds.begin(), sim_seconds.begin() + sim_seconds.size() / 2,
                   sim_seconds.end());
  state.counters["trials"] = demo.count;
  state.counters["trials_per_s"] =
      benchmark::Counter(demo.count, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["median_sim_s"] = sim_seconds[sim_seconds.size() / 2];
  state.counters["success_fraction"] = double(successes) / demo.count;
  state.counters["peak_rss_mib"] = PeakRssMib();
}
BENCHMARK(BM_DemoTrials)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace ecvgrasp

BENCHMARK_MAIN();
