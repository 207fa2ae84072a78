// SPDX-License-Identifier: MIT
// The benchmark's statistics after the paper (DESIGN section 9), on a table of trial outcomes:
//
// - Attempts: a scene's simulated grasps of one type, without the trials the paper does not
//   consider (`collision`: the hand touches the scene at its start pose; `unreachable`;
//   `sim_failure`). These exclusions, and the grasps the pre-grasp visual check discarded, are
//   counted by reason.
// - Success at N for one type in one scene: N attempts drawn at random without replacement (all
//   of them when there are fewer than N); success if any succeeds (no_slip or low_slip). A type
//   without attempts in a scene fails there (the paper: touching pairs are harder because some
//   types generate no collision-free grasp). Combined: N attempts of every type together.
// - Each scene is drawn `draws` times (20 in the paper); a scene's rate is the fraction of
//   successful draws, a category's the mean over its scenes. Draw d of a scene is one random
//   permutation per type, so the curve of a draw is non-decreasing in N and the combined draw
//   uses the same grasps as the per-type ones. `draws` = 0 gives the exact expectation instead
//   (hypergeometric: 1 - C(n-k, m) / C(n, m), m = min(N, n)), for checking by hand.
// - The random stream of (scene, type, draw) depends only on the seed and the scene's and type's
//   names, so results do not depend on the order or the subset (shard) of scenes evaluated.
// - Ranking: at N = 1, the attempt of highest visual score (ties: lowest grasp id) instead of a
//   random one; combined = the top attempt of every type.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/sim/trial.h"

namespace ecvgrasp {

inline constexpr const char* kSummaryFileFormat = "ecvgrasp-summary/1";
inline constexpr const char* kCombinedType = "combined";
inline constexpr const char* kAllCategories = "all";

// One simulated grasp.
struct GraspOutcome {
  int grasp_id = 0;
  std::string type;  // "s3EGA1", a baseline's label, ...
  TrialOutcome outcome = TrialOutcome::kMiss;
  double rank_score = 0;  // visual quality, higher is better (ranking only)
  bool operator==(const GraspOutcome& o) const;
};

// Everything the statistics need of one scene.
struct SceneOutcomes {
  std::string scene;     // unique name
  std::string category;  // "single/standing", "single/lying", "double/apart", "double/touching"
  std::string object;    // the object's name, or "a+b" for a pair
  std::vector<GraspOutcome> grasps;
  // Grasps generated but discarded before simulation, per type and reason
  // ("collision_visual", "collision_table").
  std::map<std::string, std::map<std::string, long>> discarded;
  bool operator==(const SceneOutcomes& o) const;
};

struct EvaluationOptions {
  int draws = 20;  // random draws per scene; 0 = exact expectation; in [0, 100000]
  int max_n = 10;  // curves for N = 1..max_n; in [1, 1000]
  uint64_t seed = 1;
  // Types with curves, in output order; `combined` joins these. Default: the six EGAs.
  std::vector<std::string> types = {"e2EGA1", "e2EGA2", "e2EGA3", "s2EGA1", "s3EGA1", "s2EGA3"};
  // Further types reported on their own but not in `combined` (baselines).
  std::vector<std::string> extra_types;
  void Check() const;  // throws InputError naming the field
};

struct CountStats {
  double mean = 0;  // per scene
  long min = 0;
  long max = 0;
  long total = 0;
  long zero_scenes = 0;  // scenes with none
  bool operator==(const CountStats& o) const;
};

// Maps are keyed by category (plus "all"), then type (plus "combined" where stated).
struct EvaluationSummary {
  EvaluationOptions options;
  std::map<std::string, int> scenes;  // per category
  // [category][type or combined][N - 1]
  std::map<std::string, std::map<std::string, std::vector<double>>> success_vs_n;
  // [category][object][type or combined]: success at N = 1
  std::map<std::string, std::map<std::string, std::map<std::string, double>>> per_object_n1;
  // [category][type or combined]: success at N = 1 with the top-ranked attempt(s)
  std::map<std::string, std::map<std::string, double>> ranked_n1;
  // [category][type]: generated grasps per scene (kept + discarded), and attempts per scene
  std::map<std::string, std::map<std::string, CountStats>> generated_per_scene;
  std::map<std::string, std::map<std::string, CountStats>> attempts_per_scene;
  // [category][type][reason]: collision_visual, collision_table, collision, unreachable,
  // sim_failure; type "all" sums `types` (not extra_types), here and in `outcomes`
  std::map<std::string, std::map<std::string, std::map<std::string, long>>> exclusions;
  // [category][type][outcome]: every trial outcome, counted
  std::map<std::string, std::map<std::string, std::map<std::string, long>>> outcomes;
};

// Scenes in any order; their names must be unique (InputError otherwise).
EvaluationSummary Evaluate(const std::vector<SceneOutcomes>& scenes,
                           const EvaluationOptions& options);

// summary.json (DESIGN section 11: success_vs_n[category][type] = list for N = 1..max_n).
nlohmann::json SummaryToJson(const EvaluationSummary& s);
// success_vs_n as CSV: category,type,n,success (one row per point).
std::string SuccessVsNToCsv(const EvaluationSummary& s);
// per_object_n1 as CSV: category,object,type,success.
std::string PerObjectToCsv(const EvaluationSummary& s);

namespace internal {
// A uniform integer in [0, bound) from a stream seeded by (seed, names, draw); exposed for tests.
class DrawStream {
 public:
  DrawStream(uint64_t seed, const std::string& scene, const std::string& type, int draw);
  uint64_t Next();
  uint64_t Below(uint64_t bound);  // bound > 0; unbiased (rejection)

 private:
  uint64_t state_;
};
// Exact P(at least one success among min(n_draw, n) drawn from n with k successes).
double ExactAnySuccess(int n, int k, int n_draw);
}  // namespace internal

}  // namespace ecvgrasp
