// SPDX-License-Identifier: MIT
// Wall-clock time of a stage's steps for the report ("texlets: 41 ms"); speed itself is
// measured by the benchmarks, never asserted.
#pragma once

#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace ecvgrasp {

// Appends (step, ms since the previous Done or construction) to `out` at each Done().
class StageTimer {
 public:
  explicit StageTimer(std::vector<std::pair<std::string, double>>& out) : out_(out) {}
  void Done(const char* step) {
    const auto now = std::chrono::steady_clock::now();
    out_.emplace_back(step, std::chrono::duration<double, std::milli>(now - start_).count());
    start_ = now;
  }

 private:
  std::vector<std::pair<std::string, double>>& out_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace ecvgrasp
