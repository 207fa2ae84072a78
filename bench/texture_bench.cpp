// SPDX-License-Identifier: MIT
// The whole texture branch (disparity included) on a 1280x960 rendered demo pair, next to
// OpenCV's StereoSGBM alone with the branch's own parameters on the same pair, in one run.
//
//   build/bench/texture_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// BM_TextureVsSgbm alternates the two in every iteration and reports the medians of wall time
// and their ratio (target <= 1.5), also against SGBM on the pair padded as the branch pads it;
// BM_TextureBranch and BM_StereoSgbmAlone give process CPU time (all threads), which a busy
// machine disturbs less. peak_rss_mib is the process's peak resident memory.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/scene/scene_loader.h"
#include "core/texture/texture_branch.h"
#include "render/embree/stereo_renderer.h"

namespace ecvgrasp {
namespace {

const StereoFrame& DemoFrame() {
  static const StereoFrame frame = [] {
    const auto file =
        std::filesystem::path(ECVGRASP_SOURCE_DIR) / "scenes" / "demo" / "double_touching.json";
    return RenderStereo(LoadScene(file), RenderOptions{});
  }();
  return frame;
}

double PeakRssMib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // ru_maxrss is in KiB on Linux
}

void GreyPair(const StereoFrame& frame, cv::Mat& left_grey, cv::Mat& right_grey) {
  cv::cvtColor(frame.left, left_grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(frame.right, right_grey, cv::COLOR_BGR2GRAY);
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// SGBM exactly as the branch configures it, on the unpadded grey pair.
double SgbmAloneMs(const StereoFrame& frame, const TextureBranchOptions& options,
                   const cv::Mat& left_grey, const cv::Mat& right_grey) {
  const DisparitySearchRange range = DisparityRangeFor(frame.rig, options.disparity);
  const auto start = std::chrono::steady_clock::now();
  cv::Mat fixed;
  MakeStereoSgbm(range, options.disparity, frame.left.cols)->compute(left_grey, right_grey, fixed);
  benchmark::DoNotOptimize(fixed.data);
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

void BM_TextureBranch(benchmark::State& state) {
  const StereoFrame& frame = DemoFrame();
  const TextureBranchOptions options;
  size_t surfaces = 0;
  std::vector<std::pair<std::string, double>> stages;
  for (auto _ : state) {
    const TextureBranchResult r = RunTextureBranch(frame, options);
    surfaces = r.surfaces.size();
    stages = r.timings_ms;
    benchmark::DoNotOptimize(r.surflings.data());
  }
  for (const auto& [stage, ms] : stages) state.counters[stage + "_ms"] = ms;
  state.counters["surfaces"] = static_cast<double>(surfaces);
  state.counters["peak_rss_mib"] = PeakRssMib();
}
BENCHMARK(BM_TextureBranch)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

void BM_StereoSgbmAlone(benchmark::State& state) {
  const StereoFrame& frame = DemoFrame();
  const TextureBranchOptions options;
  cv::Mat left_grey, right_grey;
  GreyPair(frame, left_grey, right_grey);
  const DisparitySearchRange range = DisparityRangeFor(frame.rig, options.disparity);
  for (auto _ : state) {
    cv::Mat fixed;
    MakeStereoSgbm(range, options.disparity, frame.left.cols)
        ->compute(left_grey, right_grey, fixed);
    benchmark::DoNotOptimize(fixed.data);
  }
  state.counters["num_disparities"] = range.num_disparities;
  state.counters["peak_rss_mib"] = PeakRssMib();
}
BENCHMARK(BM_StereoSgbmAlone)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// The branch's disparity stage alone (padding, SGBM, texture check).
void BM_ComputeDisparity(benchmark::State& state) {
  const StereoFrame& frame = DemoFrame();
  const TextureBranchOptions options;
  for (auto _ : state) {
    const cv::Mat d = ComputeDisparity(frame.left, frame.right, frame.rig, options.disparity);
    benchmark::DoNotOptimize(d.data);
  }
}
BENCHMARK(BM_ComputeDisparity)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// The stages after the disparity, on a precomputed disparity image.
void BM_StagesAfterDisparity(benchmark::State& state) {
  const StereoFrame& frame = DemoFrame();
  const TextureBranchOptions options;
  const cv::Mat disparity = ComputeDisparity(frame.left, frame.right, frame.rig, options.disparity);
  const HexGrid grid = HexGrid::For(frame.left.cols, frame.left.rows, options.texlets);
  for (auto _ : state) {
    std::vector<Texlet> texlets = ExtractTexlets(frame.left, disparity, frame.rig, options.texlets);
    std::vector<Surfling> surflings = BuildSurflings(texlets, grid, frame.rig, options.surflings);
    std::vector<Surface> surfaces =
        BuildSurfaces(texlets, surflings, grid, frame.rig, options.surfaces);
    const TablePlane table = FindTablePlane(texlets, frame.rig, options.table);
    FlagOnTable(table, options.table, texlets, surflings, surfaces);
    benchmark::DoNotOptimize(surfaces.data());
  }
}
BENCHMARK(BM_StagesAfterDisparity)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

void BM_TextureVsSgbm(benchmark::State& state) {
  const StereoFrame& frame = DemoFrame();
  const TextureBranchOptions options;
  cv::Mat left_grey, right_grey;
  GreyPair(frame, left_grey, right_grey);
  // SGBM on the pair padded on the left as the branch pads it (so the left band is matched).
  const int pad = DisparityRangeFor(frame.rig, options.disparity).num_disparities;
  cv::Mat left_padded, right_padded;
  cv::copyMakeBorder(left_grey, left_padded, 0, 0, pad, 0, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::copyMakeBorder(right_grey, right_padded, 0, 0, pad, 0, cv::BORDER_CONSTANT, cv::Scalar(0));
  std::vector<double> sgbm_ms, padded_ms, branch_ms;
  for (auto _ : state) {
    sgbm_ms.push_back(SgbmAloneMs(frame, options, left_grey, right_grey));
    padded_ms.push_back(SgbmAloneMs(frame, options, left_padded, right_padded));
    const auto start = std::chrono::steady_clock::now();
    const TextureBranchResult r = RunTextureBranch(frame, options);
    benchmark::DoNotOptimize(r.texlets.data());
    branch_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
  }
  state.counters["sgbm_ms"] = Median(sgbm_ms);
  state.counters["branch_ms"] = Median(branch_ms);
  state.counters["ratio"] = Median(branch_ms) / Median(sgbm_ms);
  state.counters["sgbm_padded_ms"] = Median(padded_ms);
  state.counters["ratio_vs_padded"] = Median(branch_ms) / Median(padded_ms);
  state.counters["peak_rss_mib"] = PeakRssMib();
}
BENCHMARK(BM_TextureVsSgbm)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(9);

}  // namespace
}  // namespace ecvgrasp

BENCHMARK_MAIN();
