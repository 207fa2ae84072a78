// SPDX-License-Identifier: MIT
// `ecvgrasp bench SUITE --out DIR` and `ecvgrasp merge DIR... --out DIR` (DESIGN sections 9
// and 11, issue 10): every scene of a suite rendered, analysed and every generated grasp
// simulated, then the statistics of core/evaluation.
//
// DIR is a resumable run, not a staged output: DIR/bench.json records what the run is (its
// scenes, shard, options); DIR/scenes/<scene>/ holds per scene, each file written whole and
// renamed into place: grasps.json (the EGAs' grasps, then the baselines') and analysis.json
// after the analysis, trials.jsonl (append-
// only, one finished trial per line, a torn last line ignored), and when every trial has run
// result.json and trials.csv. A run killed at any point (kill -9) and started again with the
// same command redoes only unfinished work and ends with the same bytes. The summary
// (summary.json, success_vs_n.csv, per_object.csv) depends only on the scenes' results, so
// shards merged give the same bytes as one run; timings.json holds the wall-clock figures.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "app/commands.h"

namespace ecvgrasp {

struct BenchArgs {
  std::filesystem::path suite;  // a folder of scene files (*.json, sorted by name)
  std::filesystem::path out;
  int shard_index = 1;  // 1..shard_count: this run takes scenes i-1, i-1+n, i-1+2n, ...
  int shard_count = 1;
  int jobs = 0;                   // trial threads, 0 = every core
  std::string hierarchy = "off";  // off | compact (no 2D primitives) | full: hierarchy.json kept
  bool frames = false;            // keep every trial's recorded frames (large)
  int draws = 20;                 // random draws per scene for the statistics
  int max_scenes = 0;             // > 0: only the first scenes of the suite (before sharding)
  // The baselines (antipodal, top-down) through the same trials, their grasps appended to each
  // scene's grasps.json after the EGAs' and reported as extra types (not in `combined`).
  // Either can be turned off alone with --set antipodal.enabled=false (top_down.enabled).
  bool baselines = true;
};

// Parses "i/n" (1 <= i <= n); throws InputError naming --shard.
void ParseShard(const std::string& text, BenchArgs& args);
void RunBench(const BenchArgs& args, const CommonArgs& common);
// Joins the scene results of finished runs (shards) into `out` (staged): their scene folders
// and the summary of all of them. The runs must share their options.
void RunMerge(const std::vector<std::filesystem::path>& runs, const std::filesystem::path& out);

}  // namespace ecvgrasp
