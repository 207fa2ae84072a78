// SPDX-License-Identifier: MIT
// Grasp generation (the six EGAs, inverse kinematics, the visual collision check) per demo
// scene, on the hierarchy of its 1280x960 rendered pair (rendering and both ECV branches run
// once, outside the timing).
//
//   build/bench/grasp_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// Counters: grasps kept per type and in all, discarded for collisions. Target (issue 7):
// median under 100 ms per demo scene on the 2-core machine.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "core/edges/edge_branch.h"
#include "core/grasp/ega.h"
#include "core/scene/scene_loader.h"
#include "core/texture/texture_branch.h"
#include "render/embree/stereo_renderer.h"

namespace ecvgrasp {
namespace {

struct Prepared {
  StereoFrame frame;
  EdgeBranchResult edges;
  TextureBranchResult texture;
  GraspInput Input() const {
    GraspInput in;
    in.segments = &edges.segments;
    in.contours = &edges.contours;
    in.contour_pairs = &edges.contour_pairs;
    in.texlets = &texture.texlets;
    in.surflings = &texture.surflings;
    in.surfaces = &texture.surfaces;
    in.table = &texture.table;
    return in;
  }
};

const Prepared& Demo(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Prepared>> cache;
  auto& p = cache[name];
  if (!p) {
    p = std::make_unique<Prepared>();
    const auto file =
        std::filesystem::path(ECVGRASP_SOURCE_DIR) / "scenes" / "demo" / (name + ".json");
    p->frame = RenderStereo(LoadScene(file), RenderOptions{});
    p->edges = RunEdgeBranch(p->frame, EdgeBranchOptions{});
    p->texture = RunTextureBranch(p->frame, TextureBranchOptions{},
                                  {&p->edges.segments, &p->edges.contours});
  }
  return *p;
}

void BM_GenerateGrasps(benchmark::State& state, const std::string& scene) {
  const Prepared& p = Demo(scene);
  const HandModel hand = MakeSdh2();
  const GraspOptions options;
  GraspSet set;
  for (auto _ : state) {
    set = GenerateGrasps(p.Input(), hand, options);
    benchmark::DoNotOptimize(set.grasps.data());
  }
  long discarded = 0;
  for (EgaType t : kAllEgaTypes) {
    const EgaCounts& c = set.counts.at(t);
    state.counters[ToString(t)] = static_cast<double>(c.kept);
    discarded += c.collision_visual + c.collision_table;
  }
  state.counters["kept"] = static_cast<double>(set.grasps.size());
  state.counters["discarded"] = static_cast<double>(discarded);
}

BENCHMARK_CAPTURE(BM_GenerateGrasps, single_standing, std::string("single_standing"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GenerateGrasps, single_lying, std::string("single_lying"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GenerateGrasps, double_apart, std::string("double_apart"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GenerateGrasps, double_touching, std::string("double_touching"))
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ecvgrasp

BENCHMARK_MAIN();
