// SPDX-License-Identifier: MIT
// The ecvgrasp subcommands. Each takes parsed arguments, does its work into a staged output
// folder (renamed into place only when complete) and throws InputError/WorkError on failure.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ecvgrasp {

struct CommonArgs {
  std::vector<std::string> set;  // --set stage.option=value
  std::optional<int> seed;       // --seed, replaces every scene's seed
  std::string command_line;      // for the report's "Run" section
};

struct AnalyzeInput {
  std::filesystem::path scene;  // a scene file, or empty when left/right/calib are given
  std::filesystem::path left, right, calib;
};

void RunRender(const std::filesystem::path& scene, const std::filesystem::path& out,
               const CommonArgs& common);
void RunAnalyze(const AnalyzeInput& input, const std::filesystem::path& out,
                const CommonArgs& common);
// Scene files and/or one real pair, one page each. Returns the path of the written index.html.
std::filesystem::path RunReport(const std::vector<std::filesystem::path>& scenes,
                                const std::optional<AnalyzeInput>& pair,
                                const std::filesystem::path& out, const CommonArgs& common,
                                const std::string& title);
// The embedded default suite (scenes/demo/*.json). Returns the path of index.html.
std::filesystem::path RunDemo(const std::filesystem::path& out, const CommonArgs& common);

// Folder holding the scene library (objects/, demo/): $ECVGRASP_SCENES if set, else the
// source tree's scenes/ the binary was built from.
std::filesystem::path ScenesDir();

}  // namespace ecvgrasp
