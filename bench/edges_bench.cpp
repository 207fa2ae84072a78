// SPDX-License-Identifier: MIT
// The whole ECV edge branch (both images' primitives, matching, contours, relations) on a
// 1280x960 rendered demo pair, next to OpenCV's StereoSGBM alone on the same pair, in one run.
//
//   build/bench/edges_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// BM_EdgesVsSgbm alternates the two in every iteration and reports both medians and their
// ratio (target <= 1.0), in wall time and in process CPU time (all threads; the branch runs the
// two images' primitives on two threads, so its CPU time exceeds its wall time). SGBM: the
// disparity range the same working volume implies (matching.z_min .. z_max), blockSize 5,
// MODE_SGBM, grey images, P1/P2 = 8/32 * 25, with OpenCV's default thread count (reported as
// cv_threads; MODE_SGBM itself runs on one thread). branch_peak_mib is the resident-memory peak
// while the branch runs (the peak is reset through /proc/self/clear_refs first), process_peak_mib
// that of the whole process (scene and render).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "core/edges/edge_branch.h"
#include "core/scene/scene_loader.h"
#include "render/embree/stereo_renderer.h"

namespace ecvgrasp {
namespace {

const StereoFrame& DemoFrame() {
  static const StereoFrame frame = [] {
    const auto file =
        std::filesystem::path(ECVGRASP_SOURCE_DIR) / "scenes" / "demo" / "double_apart.json";
    return RenderStereo(LoadScene(file), RenderOptions{});
  }();
  return frame;
}

double ProcessPeakMib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // KiB on Linux
}

// VmHWM after resetting it (Linux >= 4.0: writing 5 to clear_refs resets the peak RSS).
void ResetPeakRss() { std::ofstream("/proc/self/clear_refs") << "5"; }
double PeakRssMib() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // kB
  }
  return 0;
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

cv::Ptr<cv::StereoSGBM> MakeSgbm(const StereoFrame& frame, const MatchingOptions& m) {
  const int min_d = static_cast<int>(std::floor(frame.rig.DisparityFromDepth(m.z_max)));
  const int max_d = static_cast<int>(std::ceil(frame.rig.DisparityFromDepth(m.z_min)));
  const int num = ((max_d - min_d + 15) / 16) * 16;
  constexpr int kBlock = 5;
  return cv::StereoSGBM::create(min_d, num, kBlock, 8 * kBlock * kBlock, 32 * kBlock * kBlock, 1,
                                63, 10, 100, 2, cv::StereoSGBM::MODE_SGBM);
}

// CPU time of the whole process (all threads), ms: less sensitive to a busy machine than wall time.
double ProcessCpuMs() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return (usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) * 1e3 +
         (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) / 1e3;
}

double Ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void BM_EdgeBranch(benchmark::State& state) {
  const StereoFrame& frame = DemoFrame();
  const EdgeBranchOptions options;
  EdgeBranchResult r;
  ResetPeakRss();
  const double before = PeakRssMib();
  for (auto _ : state) {
    r = RunEdgeBranch(frame, options);
    benchmark::DoNotOptimize(r.segments.data());
  }
  for (const auto& [step, ms] : r.timings_ms) state.counters[step + "_ms"] = ms;
  state.counters["primitives"] = static_cast<double>(r.left.size() + r.right.size());
  state.counters["segments"] = static_cast<double>(r.segments.size());
  state.counters["contours"] = static_cast<double>(r.contours.size());
  state.counters["pairs"] = static_cast<double>(r.contour_pairs.size());
  state.counters["rss_before_mib"] = before;
  state.counters["branch_peak_mib"] = PeakRssMib();
}
BENCHMARK(BM_EdgeBranch)->Unit(benchmark::kMillisecond)->UseRealTime();

// Stages alone, single-threaded where they allow it: one image's primitives, matching.
void BM_PrimitivesLeftImage(benchmark::State& state) {
  const StereoFrame& frame = DemoFrame();
  const PrimitiveOptions options;
  size_t n = 0;
  for (auto _ : state) {
    const std::vector<EdgePrimitive2D> p = ExtractPrimitives(frame.left, options);
    n = p.size();
    benchmark::DoNotOptimize(p.data());
  }
  state.counters["primitives"] = static_cast<double>(n);
}
BENCHMARK(BM_PrimitivesLeftImage)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Matching(benchmark::State& state) {
  const StereoFrame& frame = DemoFrame();
  const std::vector<EdgePrimitive2D> left = ExtractPrimitives(frame.left, PrimitiveOptions{});
  const std::vector<EdgePrimitive2D> right = ExtractPrimitives(frame.right, PrimitiveOptions{});
  size_t n = 0;
  for (auto _ : state) {
    const std::vector<LineSegment3D> s = MatchPrimitives(left, right, frame.rig, MatchingOptions{});
    n = s.size();
    benchmark::DoNotOptimize(s.data());
  }
  state.counters["segments"] = static_cast<double>(n);
}
BENCHMARK(BM_Matching)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StereoSgbmAlone(benchmark::State& state) {
  const StereoFrame& frame = DemoFrame();
  cv::Mat left_grey, right_grey;
  cv::cvtColor(frame.left, left_grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(frame.right, right_grey, cv::COLOR_BGR2GRAY);
  const cv::Ptr<cv::StereoSGBM> sgbm = MakeSgbm(frame, MatchingOptions{});
  for (auto _ : state) {
    cv::Mat disparity;
    sgbm->compute(left_grey, right_grey, disparity);
    benchmark::DoNotOptimize(disparity.data);
  }
  state.counters["num_disparities"] = sgbm->getNumDisparities();
  state.counters["min_disparity"] = sgbm->getMinDisparity();
  state.counters["cv_threads"] = cv::getNumThreads();
}
BENCHMARK(BM_StereoSgbmAlone)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_EdgesVsSgbm(benchmark::State& state) {
  const StereoFrame& frame = DemoFrame();
  const EdgeBranchOptions options;
  cv::Mat left_grey, right_grey;
  cv::cvtColor(frame.left, left_grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(frame.right, right_grey, cv::COLOR_BGR2GRAY);
  std::vector<double> sgbm_ms, branch_ms, sgbm_cpu, branch_cpu;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    double c0 = ProcessCpuMs();
    cv::Mat disparity;
    MakeSgbm(frame, options.matching)->compute(left_grey, right_grey, disparity);
    benchmark::DoNotOptimize(disparity.data);
    sgbm_ms.push_back(Ms(t0));
    sgbm_cpu.push_back(ProcessCpuMs() - c0);
    t0 = std::chrono::steady_clock::now();
    c0 = ProcessCpuMs();
    const EdgeBranchResult r = RunEdgeBranch(frame, options);
    benchmark::DoNotOptimize(r.segments.data());
    branch_ms.push_back(Ms(t0));
    branch_cpu.push_back(ProcessCpuMs() - c0);
  }
  state.counters["sgbm_ms"] = Median(sgbm_ms);
  state.counters["branch_ms"] = Median(branch_ms);
  state.counters["ratio"] = Median(branch_ms) / Median(sgbm_ms);
  state.counters["sgbm_cpu_ms"] = Median(sgbm_cpu);
  state.counters["branch_cpu_ms"] = Median(branch_cpu);
  state.counters["cpu_ratio"] = Median(branch_cpu) / Median(sgbm_cpu);
  state.counters["cv_threads"] = cv::getNumThreads();
  state.counters["process_peak_mib"] = ProcessPeakMib();
}
BENCHMARK(BM_EdgesVsSgbm)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(7);

}  // namespace
}  // namespace ecvgrasp

BENCHMARK_MAIN();
