// SPDX-License-Identifier: MIT
// Time to render a 1280x960 stereo pair with ground truth (anti-aliased, shadows on) from the
// demo scenes, loaded with LoadScene exactly as `ecvgrasp render` does.
//
//   build/bench/render_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// The reported counters say what was rendered: samples per pixel, image size, lights. The CPU
// column is the whole process's CPU time (both cores), the time column wall-clock.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/scene/scene_loader.h"
#include "render/embree/stereo_renderer.h"

namespace ecvgrasp {
namespace {

std::filesystem::path DemoScene(const std::string& name) {
  return std::filesystem::path(ECVGRASP_SOURCE_DIR) / "scenes" / "demo" / (name + ".json");
}

void RenderDemoScene(benchmark::State& state, const std::string& name, int spp) {
  const Scene scene = LoadScene(DemoScene(name));
  RenderOptions options;
  if (spp > 0) options.samples_per_pixel = spp;
  for (auto _ : state) {
    StereoFrame frame = RenderStereo(scene, options);
    benchmark::DoNotOptimize(frame.left.data);
    benchmark::ClobberMemory();
  }
  state.counters["spp"] = options.samples_per_pixel;
  state.counters["width"] = scene.rig.camera.width;
  state.counters["height"] = scene.rig.camera.height;
  state.counters["lights"] = static_cast<double>(scene.lights.size());
  state.SetLabel(name);
}

// How the cost grows with the anti-aliasing sample count.
void BM_RenderSpp(benchmark::State& state) {
  RenderDemoScene(state, "double_touching", static_cast<int>(state.range(0)));
}
BENCHMARK(BM_RenderSpp)
    ->Arg(1)
    ->Arg(4)
    ->Arg(9)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// Default options (the spp that `ecvgrasp render` uses) on each demo scene.
const bool kDemoScenesRegistered = [] {
  for (const char* name : {"single_standing", "single_lying", "double_apart", "double_touching"}) {
    benchmark::RegisterBenchmark(
        (std::string("BM_RenderDemo/") + name).c_str(),
        [name](benchmark::State& state) { RenderDemoScene(state, name, 0); })
        ->Unit(benchmark::kMillisecond)
        ->MeasureProcessCPUTime()
        ->UseRealTime();
  }
  return true;
}();

}  // namespace
}  // namespace ecvgrasp

BENCHMARK_MAIN();
