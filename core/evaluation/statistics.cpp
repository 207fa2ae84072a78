// SPDX-License-Identifier: MIT
#include "core/evaluation/statistics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "core/common/errors.h"

namespace ecvgrasp {

bool GraspOutcome::operator==(const GraspOutcome& o) const {
  return grasp_id == o.grasp_id && type == o.type && outcome == o.outcome &&
         rank_score == o.rank_score;
}

bool SceneOutcomes::operator==(const SceneOutcomes& o) const {
  return scene == o.scene && category == o.category && object == o.object && grasps == o.grasps &&
         discarded == o.discarded;
}

bool CountStats::operator==(const CountStats& o) const {
  return mean == o.mean && min == o.min && max == o.max && total == o.total &&
         zero_scenes == o.zero_scenes;
}

void EvaluationOptions::Check() const {
  const char* where = "evaluation";
  if (draws < 0 || draws > 100000) throw InputError(where, "draws", "must be in [0, 100000]");
  if (max_n < 1 || max_n > 1000) throw InputError(where, "max_n", "must be in [1, 1000]");
  if (types.empty()) throw InputError(where, "types", "must name at least one type");
  std::set<std::string> seen;
  for (const auto* list : {&types, &extra_types}) {
    for (const std::string& t : *list) {
      if (t.empty() || t == kCombinedType || t == "all")
        throw InputError(where, "types", fmt::format("'{}' is not a type name", t));
      if (!seen.insert(t).second)
        throw InputError(where, "types", fmt::format("'{}' listed twice", t));
    }
  }
}

namespace internal {

namespace {
uint64_t SplitMix(uint64_t& x) {
  uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
uint64_t Fnv1a(uint64_t h, const std::string& s) {
  for (unsigned char c : s) h = (h ^ c) * 0x100000001B3ull;
  return (h ^ 0xFF) * 0x100000001B3ull;  // a separator, so ("ab","c") != ("a","bc")
}
}  // namespace

DrawStream::DrawStream(uint64_t seed, const std::string& scene, const std::string& type, int draw) {
  uint64_t h = Fnv1a(Fnv1a(0xCBF29CE484222325ull, scene), type);
  uint64_t x = seed ^ h;
  state_ = SplitMix(x) ^ (static_cast<uint64_t>(draw) * 0xD1B54A32D192ED03ull);
}

uint64_t DrawStream::Next() { return SplitMix(state_); }

uint64_t DrawStream::Below(uint64_t bound) {
  // Reject the top partial block so every residue is equally likely.
  const uint64_t limit =
      std::numeric_limits<uint64_t>::max() - std::numeric_limits<uint64_t>::max() % bound;
  uint64_t r;
  do r = Next();
  while (r >= limit);
  return r % bound;
}

double ExactAnySuccess(int n, int k, int n_draw) {
  if (n <= 0 || k <= 0) return 0.0;
  const int m = std::min(n_draw, n);
  // P(all m drawn fail) = prod_{i<m} (n - k - i) / (n - i)
  double fail = 1.0;
  for (int i = 0; i < m; ++i) {
    if (n - k - i <= 0) return 1.0;
    fail *= double(n - k - i) / double(n - i);
  }
  return 1.0 - fail;
}

}  // namespace internal

namespace {

bool IsExcluded(TrialOutcome o) {
  return o == TrialOutcome::kCollision || o == TrialOutcome::kUnreachable ||
         o == TrialOutcome::kSimFailure;
}

struct Attempt {
  int id;
  bool success;
  double score;
};

// Per scene: rates per type (and combined) for N = 1..max_n, ranked N = 1 values.
struct SceneRates {
  std::map<std::string, std::vector<double>> curve;
  std::map<std::string, double> ranked;
};

SceneRates RatesOfScene(const SceneOutcomes& s, const EvaluationOptions& opt,
                        const std::vector<std::string>& all_types) {
  std::map<std::string, std::vector<Attempt>> pools;
  for (const std::string& t : all_types) pools[t];
  for (const GraspOutcome& g : s.grasps) {
    auto it = pools.find(g.type);
    if (it == pools.end() || IsExcluded(g.outcome)) continue;
    it->second.push_back({g.grasp_id, IsSuccess(g.outcome), g.rank_score});
  }
  for (auto& [t, pool] : pools)
    std::sort(pool.begin(), pool.end(),
              [](const Attempt& a, const Attempt& b) { return a.id < b.id; });
  const std::set<std::string> combined(opt.types.begin(), opt.types.end());
  SceneRates r;
  const int max_n = opt.max_n;
  for (const std::string& t : all_types) r.curve[t].assign(max_n, 0.0);
  r.curve[kCombinedType].assign(max_n, 0.0);

  if (opt.draws == 0) {
    std::vector<double> all_fail(max_n, 1.0);
    for (const std::string& t : all_types) {
      const auto& pool = pools[t];
      const int k = static_cast<int>(
          std::count_if(pool.begin(), pool.end(), [](const Attempt& a) { return a.success; }));
      for (int n = 1; n <= max_n; ++n) {
        const double p = internal::ExactAnySuccess(static_cast<int>(pool.size()), k, n);
        r.curve[t][n - 1] = p;
        if (combined.count(t)) all_fail[n - 1] *= 1.0 - p;
      }
    }
    for (int n = 0; n < max_n; ++n) r.curve[kCombinedType][n] = 1.0 - all_fail[n];
  } else {
    std::vector<long> hits_combined(max_n, 0);
    std::map<std::string, std::vector<long>> hits;
    for (int d = 0; d < opt.draws; ++d) {
      int first_combined = std::numeric_limits<int>::max();
      for (const std::string& t : all_types) {
        const auto& pool = pools[t];
        std::vector<int> order(pool.size());
        for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
        internal::DrawStream stream(opt.seed, s.scene, t, d);
        for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[stream.Below(i)]);
        int first = std::numeric_limits<int>::max();  // position of the first success
        for (size_t i = 0; i < order.size(); ++i)
          if (pool[order[i]].success) {
            first = static_cast<int>(i);
            break;
          }
        auto& h = hits[t];
        h.resize(max_n, 0);
        for (int n = 1; n <= max_n; ++n)
          if (first < n) ++h[n - 1];
        if (combined.count(t)) first_combined = std::min(first_combined, first);
      }
      for (int n = 1; n <= max_n; ++n)
        if (first_combined < n) ++hits_combined[n - 1];
    }
    for (const std::string& t : all_types)
      for (int n = 0; n < max_n; ++n) r.curve[t][n] = double(hits[t][n]) / opt.draws;
    for (int n = 0; n < max_n; ++n)
      r.curve[kCombinedType][n] = double(hits_combined[n]) / opt.draws;
  }

  bool any_top = false;
  for (const std::string& t : all_types) {
    const auto& pool = pools[t];
    const Attempt* top = nullptr;  // pool is in id order: strict > keeps the lowest id on ties
    for (const Attempt& a : pool)
      if (!top || a.score > top->score) top = &a;
    const bool ok = top && top->success;
    r.ranked[t] = ok ? 1.0 : 0.0;
    if (ok && combined.count(t)) any_top = true;
  }
  r.ranked[kCombinedType] = any_top ? 1.0 : 0.0;
  return r;
}

double Round6(double x) { return std::round(x * 1e6) / 1e6; }

CountStats StatsOf(const std::vector<long>& v) {
  CountStats c;
  if (v.empty()) return c;
  c.min = *std::min_element(v.begin(), v.end());
  c.max = *std::max_element(v.begin(), v.end());
  for (long x : v) {
    c.total += x;
    if (x == 0) ++c.zero_scenes;
  }
  c.mean = Round6(double(c.total) / v.size());
  return c;
}

}  // namespace

EvaluationSummary Evaluate(const std::vector<SceneOutcomes>& scenes_in,
                           const EvaluationOptions& options) {
  options.Check();
  std::vector<const SceneOutcomes*> scenes;
  for (const auto& s : scenes_in) scenes.push_back(&s);
  std::sort(scenes.begin(), scenes.end(),
            [](const SceneOutcomes* a, const SceneOutcomes* b) { return a->scene < b->scene; });
  for (size_t i = 1; i < scenes.size(); ++i)
    if (scenes[i]->scene == scenes[i - 1]->scene)
      throw InputError(scenes[i]->scene, "scene", "the same scene name appears twice");

  std::vector<std::string> all_types = options.types;
  all_types.insert(all_types.end(), options.extra_types.begin(), options.extra_types.end());
  std::vector<std::string> curve_types = all_types;
  curve_types.push_back(kCombinedType);
  const std::set<std::string> combined_types(options.types.begin(), options.types.end());

  EvaluationSummary out;
  out.options = options;
  // Sums in scene-name order, so any split of the scenes gives the same numbers.
  std::map<std::string, std::map<std::string, std::vector<double>>> sum_curve;
  std::map<std::string, std::map<std::string, double>> sum_ranked;
  std::map<std::string, std::map<std::string, std::map<std::string, double>>> sum_object;
  std::map<std::string, std::map<std::string, int>> object_scenes;
  std::map<std::string, std::map<std::string, std::vector<long>>> generated, attempts;
  for (const SceneOutcomes* s : scenes) {
    const SceneRates r = RatesOfScene(*s, options, all_types);
    std::map<std::string, long> gen_count, att_count;
    for (const std::string& t : all_types) gen_count[t] = att_count[t] = 0;
    for (const auto& [t, reasons] : s->discarded)
      for (const auto& [reason, n] : reasons) gen_count[t] += n;
    for (const GraspOutcome& g : s->grasps) {
      ++gen_count[g.type];
      if (!IsExcluded(g.outcome)) ++att_count[g.type];
    }
    for (const std::string& cat : {s->category, std::string(kAllCategories)}) {
      ++out.scenes[cat];
      for (const std::string& t : curve_types) {
        auto& sum = sum_curve[cat][t];
        sum.resize(options.max_n, 0.0);
        for (int n = 0; n < options.max_n; ++n) sum[n] += r.curve.at(t)[n];
        sum_ranked[cat][t] += r.ranked.at(t);
        sum_object[cat][s->object][t] += r.curve.at(t)[0];
      }
      ++object_scenes[cat][s->object];
      for (const auto& [t, n] : gen_count) generated[cat][t].push_back(n);
      for (const auto& [t, n] : att_count) attempts[cat][t].push_back(n);
      auto& excl = out.exclusions[cat];
      auto& outc = out.outcomes[cat];
      // "all" sums the types of `combined` only, so extra types (baselines) leave it as is.
      for (const auto& [t, reasons] : s->discarded)
        for (const auto& [reason, n] : reasons) {
          excl[t][reason] += n;
          if (combined_types.count(t)) excl["all"][reason] += n;
        }
      for (const GraspOutcome& g : s->grasps) {
        const std::string o = ToString(g.outcome);
        const bool in_all = combined_types.count(g.type) > 0;
        if (IsExcluded(g.outcome)) {
          ++excl[g.type][o];
          if (in_all) ++excl["all"][o];
        }
        ++outc[g.type][o];
        if (in_all) ++outc["all"][o];
      }
    }
  }
  for (const auto& [cat, per_type] : sum_curve) {
    const double n_scenes = out.scenes.at(cat);
    for (const auto& [t, sum] : per_type) {
      auto& curve = out.success_vs_n[cat][t];
      for (double v : sum) curve.push_back(Round6(v / n_scenes));
      out.ranked_n1[cat][t] = Round6(sum_ranked[cat][t] / n_scenes);
    }
  }
  for (const auto& [cat, objects] : sum_object)
    for (const auto& [obj, per_type] : objects)
      for (const auto& [t, v] : per_type)
        out.per_object_n1[cat][obj][t] = Round6(v / object_scenes[cat][obj]);
  for (const auto& [cat, per_type] : generated)
    for (const auto& [t, v] : per_type) out.generated_per_scene[cat][t] = StatsOf(v);
  for (const auto& [cat, per_type] : attempts)
    for (const auto& [t, v] : per_type) out.attempts_per_scene[cat][t] = StatsOf(v);
  return out;
}

namespace {
nlohmann::json CountsJson(const std::map<std::string, std::map<std::string, CountStats>>& m) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [cat, per_type] : m)
    for (const auto& [t, c] : per_type)
      j[cat][t] = {{"mean", c.mean},
                   {"min", c.min},
                   {"max", c.max},
                   {"total", c.total},
                   {"zero_scenes", c.zero_scenes}};
  return j;
}
}  // namespace

nlohmann::json SummaryToJson(const EvaluationSummary& s) {
  nlohmann::json j;
  j["format"] = kSummaryFileFormat;
  j["options"] = {{"draws", s.options.draws},
                  {"max_n", s.options.max_n},
                  {"seed", s.options.seed},
                  {"types", s.options.types},
                  {"extra_types", s.options.extra_types}};
  j["scenes"] = s.scenes;
  j["success_vs_n"] = s.success_vs_n;
  j["ranked_n1"] = s.ranked_n1;
  j["per_object_n1"] = s.per_object_n1;
  j["generated_per_scene"] = CountsJson(s.generated_per_scene);
  j["attempts_per_scene"] = CountsJson(s.attempts_per_scene);
  j["exclusions"] = s.exclusions;
  j["outcomes"] = s.outcomes;
  return j;
}

std::string SuccessVsNToCsv(const EvaluationSummary& s) {
  std::ostringstream os;
  os << "category,type,n,success\n";
  for (const auto& [cat, per_type] : s.success_vs_n)
    for (const auto& [t, curve] : per_type)
      for (size_t n = 0; n < curve.size(); ++n)
        os << cat << ',' << t << ',' << n + 1 << ',' << fmt::format("{:.6f}", curve[n]) << '\n';
  return os.str();
}

std::string PerObjectToCsv(const EvaluationSummary& s) {
  std::ostringstream os;
  os << "category,object,type,success\n";
  for (const auto& [cat, objects] : s.per_object_n1)
    for (const auto& [obj, per_type] : objects)
      for (const auto& [t, v] : per_type)
        os << cat << ',' << obj << ',' << t << ',' << fmt::format("{:.6f}", v) << '\n';
  return os.str();
}

}  // namespace ecvgrasp
