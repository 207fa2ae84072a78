// SPDX-License-Identifier: MIT
// Scene loading (parsing, tessellation, texture baking) of the demo suite, and the largest
// single bake, the 1.2 x 0.8 m wood table. Run: build/bench/scene_bench --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <filesystem>

#include "core/scene/scene_loader.h"
#include "core/scene/textures.h"

namespace {

namespace fs = std::filesystem;

void BM_LoadDemoSuite(benchmark::State& state) {
  const fs::path dir = fs::path(ECVGRASP_SOURCE_DIR) / "scenes/demo";
  for (auto _ : state) {
    size_t objects = 0;
    for (const char* name :
         {"single_standing", "single_lying", "double_apart", "double_touching"}) {
      objects += ecvgrasp::LoadScene(dir / (std::string(name) + ".json")).objects.size();
    }
    benchmark::DoNotOptimize(objects);
  }
}
BENCHMARK(BM_LoadDemoSuite)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BakeWoodTable(benchmark::State& state) {
  ecvgrasp::TextureSpec spec;
  spec.kind = ecvgrasp::TextureSpec::Kind::kWood;
  spec.seed = 1;
  spec.plank_width = 0.2;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ecvgrasp::BakeTexture(spec, {1.2, 0.8}, 2000).data);
  }
}
BENCHMARK(BM_BakeWoodTable)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BakeLabelCerealFront(benchmark::State& state) {
  ecvgrasp::TextureSpec spec;
  spec.kind = ecvgrasp::TextureSpec::Kind::kLabel;
  spec.seed = 23;
  spec.colour = {0.9f, 0.65f, 0.07f};
  spec.accents = {{0.58f, 0.005f, 0.03f}, {0.02f, 0.2f, 0.04f}, {1, 1, 1}};
  for (auto _ : state) {
    benchmark::DoNotOptimize(ecvgrasp::BakeTexture(spec, {0.19, 0.28}, 2000).data);
  }
}
BENCHMARK(BM_BakeLabelCerealFront)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
