// SPDX-License-Identifier: MIT
// Peak memory of a piece of work inside a test: the process's resident high-water mark is
// reset (/proc/self/clear_refs, Linux 4.0+) before `work` and read after, so the figure is what
// `work` itself needed above what was resident when it started.
#pragma once

#include <sys/resource.h>

#include <fstream>
#include <functional>
#include <string>

namespace ecvgrasp::testing {

struct WorkCost {
  double peak_mb = 0;      // VmHWM after `work` minus VmRSS before, MB
  double cpu_seconds = 0;  // user + system CPU time of the process during `work`
};

inline double ProcStatusMb(const char* key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key, 0) == 0) return std::stod(line.substr(std::string(key).size())) / 1024.0;
  }
  return -1;
}

inline double CpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

inline WorkCost MeasureWork(const std::function<void()>& work) {
  std::ofstream("/proc/self/clear_refs") << "5";
  const double rss_before = ProcStatusMb("VmRSS:");
  const double cpu_before = CpuSeconds();
  work();
  WorkCost c;
  c.cpu_seconds = CpuSeconds() - cpu_before;
  c.peak_mb = ProcStatusMb("VmHWM:") - rss_before;
  return c;
}

}  // namespace ecvgrasp::testing
