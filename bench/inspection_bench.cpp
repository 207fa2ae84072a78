// SPDX-License-Identifier: MIT
// Time to draw one 3D inspection view with OSMesa (llvmpipe): the demo scene's true geometry
// from the left camera's view, with 1 and 4 MSAA samples, at 640 px wide; and the fixed cost
// of a view with nothing in it (clear, resolve, read back).
//
//   build/bench/inspection_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <filesystem>

#include "core/scene/scene_loader.h"
#include "render/osmesa/inspection_renderer.h"
#include "render/osmesa/layers_3d.h"

namespace ecvgrasp {
namespace {

void RenderView(benchmark::State& state) {
  const Scene scene = LoadScene(std::filesystem::path(ECVGRASP_SOURCE_DIR) / "scenes" / "demo" /
                                "single_standing.json");
  const bool empty = state.range(1) != 0;
  DrawList draw;
  if (empty) {
    draw.AddLine({0, 0, 0}, {0.001, 0, 0}, Rgba(0, 0, 0, 0), 1);
  } else {
    AddSceneGeometry(scene, draw);
  }
  InspectionRenderOptions options;
  options.samples = static_cast<int>(state.range(0));
  InspectionRenderer renderer(options);
  InspectionViewOptions vo;
  const std::vector<InspectionView> views =
      MakeInspectionViews(scene.rig, SceneObjectBounds(scene), vo);
  for (auto _ : state) {
    cv::Mat image = renderer.Render(draw, views[0]);
    benchmark::DoNotOptimize(image.data);
  }
  state.counters["samples"] = renderer.samples();
  state.counters["width"] = views[0].camera.width;
  state.counters["triangles"] = static_cast<double>(draw.triangle_count());
  state.SetLabel(empty ? "empty view" : "scene geometry");
}
BENCHMARK(RenderView)
    ->Args({1, 1})
    ->Args({4, 1})
    ->Args({1, 0})
    ->Args({4, 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ecvgrasp

BENCHMARK_MAIN();
