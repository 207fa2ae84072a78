// SPDX-License-Identifier: MIT
#include "app/bench_command.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "app/bench_report.h"
#include "app/pipeline.h"
#include "app/report_writer.h"
#include "core/common/errors.h"
#include "core/evaluation/statistics.h"
#include "core/grasp/grasp.h"
#include "core/grasp/grasp_file.h"
#include "core/io/json_file.h"
#include "core/io/output_dir.h"
#include "core/scene/scene_loader.h"
#include "core/sim/frames.h"
#include "core/sim/trial_grasps.h"
#include "core/sim/trial_io.h"
#include "core/sim/trial_runner.h"
#include "render/embree/stereo_renderer.h"

namespace ecvgrasp {
namespace fs = std::filesystem;

namespace {

constexpr const char* kBenchFormat = "ecvgrasp-bench/1";
constexpr const char* kSceneResultFormat = "ecvgrasp-bench-scene/1";

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Writes `text` to `file` whole: a temporary beside it, then a rename (atomic on POSIX), so a
// kill leaves either the old file or the new one.
void WriteFileAtomically(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp";
  WriteTextFile(tmp, text);
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec)
    throw WorkError(fmt::format("{}: cannot rename into place: {}", file.string(), ec.message()));
}
void WriteJsonAtomically(const fs::path& file, const nlohmann::json& j) {
  WriteFileAtomically(
      file,
      j.dump(OutputJsonLayout(file.filename().string()) == JsonLayout::kCompact ? -1 : 1) + "\n");
}

TrialOutcome OutcomeFromString(const std::string& s, const std::string& where) {
  for (int i = 0; i < kTrialOutcomeCount; ++i) {
    if (s == ToString(static_cast<TrialOutcome>(i))) return static_cast<TrialOutcome>(i);
  }
  throw InputError(where, "outcome", fmt::format("unknown outcome '{}'", s));
}

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d VecFrom(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

// One finished trial as one line of trials.jsonl; doubles round-trip exactly.
nlohmann::json TrialLine(int index, const TrialResult& r) {
  return {{"index", index},
          {"grasp_id", r.grasp_id},
          {"type", r.type},
          {"fingers", r.fingers},
          {"outcome", ToString(r.outcome)},
          {"q_lift", r.q_lift},
          {"sim_seconds", r.sim_seconds},
          {"object", r.object},
          {"palm_displacement", Vec(r.palm_displacement)},
          {"object_displacement", Vec(r.object_displacement)},
          {"fingers_in_contact", r.fingers_in_contact},
          {"grip_force", r.grip_force},
          {"hold_drift", r.hold_drift},
          {"detail", r.detail}};
}
TrialResult TrialFromLine(const nlohmann::json& j, const std::string& where) {
  TrialResult r;
  r.grasp_id = j.at("grasp_id").get<int>();
  r.type = j.at("type").get<std::string>();
  r.fingers = j.at("fingers").get<int>();
  r.outcome = OutcomeFromString(j.at("outcome").get<std::string>(), where);
  r.q_lift = j.at("q_lift").get<double>();
  r.sim_seconds = j.at("sim_seconds").get<double>();
  r.object = j.at("object").get<int>();
  r.palm_displacement = VecFrom(j.at("palm_displacement"));
  r.object_displacement = VecFrom(j.at("object_displacement"));
  r.fingers_in_contact = j.at("fingers_in_contact").get<int>();
  r.grip_force = j.at("grip_force").get<double>();
  r.hold_drift = j.at("hold_drift").get<double>();
  r.detail = j.at("detail").get<std::string>();
  return r;
}

// The finished trials of an interrupted scene, by grasp index. A torn last line (the kill
// came mid-write) is dropped and the file rewritten without it.
std::map<int, TrialResult> ReadTrialLines(const fs::path& file) {
  std::map<int, TrialResult> done;
  std::ifstream in(file, std::ios::binary);
  if (!in) return done;
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  std::string good;
  size_t start = 0;
  while (start < text.size()) {
    const size_t end = text.find('\n', start);
    if (end == std::string::npos) break;  // no newline: torn
    const std::string line = text.substr(start, end - start);
    nlohmann::json j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded()) break;
    done[j.at("index").get<int>()] = TrialFromLine(j, file.string());
    good += line + "\n";
    start = end + 1;
  }
  if (good.size() != text.size()) WriteFileAtomically(file, good);
  return done;
}

// The score that ranks a grasp by its visual quality (DESIGN section 6): confident features,
// opposing contact normals and features of at least 5 cm score highest; in [0, 1].
double RankScore(const nlohmann::json& quality) {
  const auto get = [&](const char* k) {
    return quality.contains(k) && quality[k].is_number() ? quality[k].get<double>() : 0.0;
  };
  return get("confidence") * get("normal_agreement") * std::min(1.0, get("feature_size") / 0.05);
}

// For the kill -9 test: with ECVGRASP_TEST_KILL_AFTER_TRIALS=K the run kills itself with
// SIGKILL after appending K trial lines, leaving a torn half line behind like a kill mid-write.
long KillAfterTrials() {
  const char* env = std::getenv("ECVGRASP_TEST_KILL_AFTER_TRIALS");
  return env && *env ? std::atol(env) : 0;
}

std::string ObjectLabel(const Scene& scene) {
  std::string s;
  for (const SceneObject& o : scene.objects) s += (s.empty() ? "" : "+") + o.name;
  return s;
}

std::vector<fs::path> SuiteScenes(const fs::path& suite, int max_scenes) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(suite, ec)) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  if (ec) throw InputError(suite.string(), "", "not a readable folder of scene files");
  if (files.empty()) throw InputError(suite.string(), "", "no scene files (*.json) in the suite");
  std::sort(files.begin(), files.end());
  if (max_scenes > 0 && static_cast<int>(files.size()) > max_scenes) files.resize(max_scenes);
  return files;
}

// What makes two runs the same run (or shards of one): everything but the shard.
nlohmann::json RunIdentity(const std::vector<fs::path>& files, const BenchArgs& args,
                           const CommonArgs& common) {
  nlohmann::json names = nlohmann::json::array();
  for (const auto& f : files) names.push_back(f.filename().string());
  return {{"format", kBenchFormat},
          {"scenes", names},
          {"set", common.set},
          {"seed", common.seed ? nlohmann::json(*common.seed) : nlohmann::json(nullptr)},
          {"draws", args.draws}};
}

struct SceneTimes {
  double render_s = 0, analyze_s = 0, trials_s = 0;
  long trials = 0;
  std::vector<std::pair<std::string, double>> stage_ms;
};

// Logs the suite's progress at most every 2 s: scenes, trials, rate and ETA.
class BenchProgress {
 public:
  BenchProgress(int scenes_total) : total_(scenes_total), t0_(Clock::now()) {}
  void SceneDone(long trials) {
    ++scenes_done_;
    trials_done_ += trials;
    Log(true);
  }
  void SceneSkipped() { ++skipped_; }
  void Trials(const std::string& scene, int done, int total) {
    current_ = fmt::format("{}: trials {}/{}", scene, done, total);
    current_trials_ = done;
    Log(false);
  }

 private:
  void Log(bool force) {
    const double t = SecondsSince(t0_);
    if (!force && t - last_ < 2.0) return;
    last_ = t;
    const int left = total_ - skipped_ - scenes_done_;
    const double per_scene = scenes_done_ ? t / scenes_done_ : 0;
    const double rate = t > 0 ? (trials_done_ + current_trials_ * !force) / t : 0;
    spdlog::info("bench: scenes {}/{} ({} already done), {:.2f} trials/s, ETA {}{}{}",
                 scenes_done_ + skipped_, total_, skipped_, rate,
                 scenes_done_ ? fmt::format("{:.0f} s", per_scene * left) : "?", force ? "" : " | ",
                 force ? "" : current_);
  }
  int total_, scenes_done_ = 0, skipped_ = 0;
  long trials_done_ = 0, current_trials_ = 0;
  Clock::time_point t0_;
  double last_ = -10;
  std::string current_;
};

void AnalyseScene(const Scene& scene, const fs::path& dir, const PipelineOptions& options,
                  const BenchArgs& args, const fs::path& scene_file, SceneTimes& times) {
  auto t0 = Clock::now();
  const StereoFrame frame = RenderStereo(scene, options.render);
  times.render_s = SecondsSince(t0);
  t0 = Clock::now();
  nlohmann::json discarded = nlohmann::json::object();
  AnalysisResult result =
      AnalyzeFrame(frame, options, false, nullptr, [&](const PipelineState& state) {
        if (!state.grasps) return;
        for (const auto& [type, c] : state.grasps->counts) {
          discarded[ToString(type)] = {{"collision_visual", c.collision_visual},
                                       {"collision_table", c.collision_table}};
        }
        for (const BaselineGrasps& b : state.baselines)
          discarded[b.label] = {{"collision_visual", b.counts.collision_visual},
                                {"collision_table", b.counts.collision_table}};
      });
  times.analyze_s = SecondsSince(t0);
  for (const auto& [name, value] : result.summary) {
    const std::string suffix = " (ms)";
    if (name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      times.stage_ms.push_back({name.substr(0, name.size() - suffix.size()), std::stod(value)});
  }
  nlohmann::json grasps, baseline_grasps;
  for (auto& [name, content] : result.files) {
    if (name == "grasps.json") grasps = content;
    if (name == "baseline_grasps.json") baseline_grasps = content;
  }
  if (grasps.is_null()) throw WorkError(scene.name + ": the pipeline wrote no grasps.json");
  if (!baseline_grasps.is_null()) {
    // The baselines' grasps after the EGAs', ids continuing, so the EGAs' grasps (and trials)
    // are the same with the baselines on or off.
    if (baseline_grasps.at("frame") != grasps.at("frame"))
      throw WorkError(scene.name + ": baseline grasps in another frame than the EGAs'");
    auto& list = grasps.at("grasps");
    int next = 0;
    for (const auto& g : list) next = std::max(next, g.at("id").get<int>() + 1);
    for (auto g : baseline_grasps.at("grasps")) {
      g["id"] = next++;
      list.push_back(std::move(g));
    }
  }
  if (args.hierarchy != "off") {
    if (args.hierarchy == "compact") result.hierarchy.erase("primitives2d");
    WriteJsonAtomically(dir / "hierarchy.json", result.hierarchy);
  }
  WriteJsonAtomically(dir / "grasps.json", grasps);
  nlohmann::json timings = nlohmann::json::object();
  for (const auto& [k, v] : times.stage_ms) timings[k] = v;
  // Written last: its presence says the analysis is complete.
  WriteJsonAtomically(dir / "analysis.json", {{"scene", scene.name},
                                              {"scene_file", scene_file.filename().string()},
                                              {"category", scene.category},
                                              {"object", ObjectLabel(scene)},
                                              {"discarded", discarded},
                                              {"render_seconds", times.render_s},
                                              {"analyze_seconds", times.analyze_s},
                                              {"stage_ms", timings}});
}

// Runs (or finishes) one scene; returns its times.
SceneTimes RunScene(const fs::path& scene_file, const fs::path& dir, const PipelineOptions& options,
                    const BenchArgs& args, const CommonArgs& common, BenchProgress& progress) {
  SceneTimes times;
  fs::create_directories(dir);
  Scene scene = LoadScene(scene_file);
  if (common.seed) scene.seed = *common.seed;
  if (!fs::exists(dir / "analysis.json"))
    AnalyseScene(scene, dir, options, args, scene_file, times);
  const nlohmann::json analysis = ReadJsonFile(dir / "analysis.json");
  const GraspFile file = ReadGraspFile(dir / "grasps.json");
  const std::vector<TrialGrasp> grasps =
      TrialGraspsFromFile(file, scene, (dir / "grasps.json").string());

  const fs::path lines_file = dir / "trials.jsonl";
  std::map<int, TrialResult> done = ReadTrialLines(lines_file);
  std::vector<int> todo;
  std::vector<TrialGrasp> todo_grasps;
  for (size_t i = 0; i < grasps.size(); ++i) {
    if (!done.count(static_cast<int>(i))) {
      todo.push_back(static_cast<int>(i));
      todo_grasps.push_back(grasps[i]);
    }
  }
  if (!todo.empty()) {
    const SimOptions& sim = options.sim;
    SceneLoadOptions physics_load;  // textures play no part in physics
    physics_load.texels_per_metre = 20;
    const SimSceneModel model = MakeSimSceneModel(LoadScene(scene_file, physics_load), sim);
    const HandModel hand = MakeSdh2();
    std::ofstream out(lines_file, std::ios::binary | std::ios::app);
    if (!out) throw WorkError(lines_file.string() + ": cannot open for appending");
    if (args.frames) fs::create_directories(dir / "frames");
    TrialRunnerOptions runner;
    runner.jobs = args.jobs;
    runner.on_trial = [&](int k, const TrialRun& run) {
      const int i = todo[k];
      if (args.frames && !run.frames.frames.empty())
        WriteTrialFrames(dir / "frames" / fmt::format("{}.frames", grasps[i].id), run.frames);
      out << TrialLine(i, run.result).dump() << '\n';
      out.flush();
      if (!out) throw WorkError(lines_file.string() + ": write failed");
      done[i] = run.result;
      static long lines_written = 0;
      static const long kill_after = KillAfterTrials();
      if (kill_after > 0 && ++lines_written == kill_after) {
        out << "{\"index\": " << std::flush;
        std::raise(SIGKILL);
      }
    };
    const int before = static_cast<int>(grasps.size() - todo.size());
    runner.on_progress = [&](const TrialProgress& p) {
      progress.Trials(scene.name, before + p.done, static_cast<int>(grasps.size()));
    };
    const auto t0 = Clock::now();
    RunTrials(model, hand, todo_grasps, sim, runner);
    times.trials_s = SecondsSince(t0);
    times.trials = static_cast<long>(todo.size());
  }
  std::vector<TrialResult> results;
  std::vector<std::string> frames;
  nlohmann::json rows = nlohmann::json::array();
  for (size_t i = 0; i < grasps.size(); ++i) {
    const TrialResult& r = done.at(static_cast<int>(i));
    results.push_back(r);
    frames.push_back(args.frames ? fmt::format("frames/{}.frames", grasps[i].id) : "");
    rows.push_back({{"grasp_id", r.grasp_id},
                    {"type", r.type},
                    {"outcome", ToString(r.outcome)},
                    {"q_lift", r.q_lift},
                    {"rank_score", RankScore(file.grasps[i].quality)}});
  }
  WriteFileAtomically(dir / "trials.csv", TrialsToCsv(scene.name, results, frames));
  WriteJsonAtomically(dir / "result.json", {{"format", kSceneResultFormat},
                                            {"scene", analysis.at("scene")},
                                            {"category", analysis.at("category")},
                                            {"object", analysis.at("object")},
                                            {"discarded", analysis.at("discarded")},
                                            {"trials", rows}});
  std::error_code ec;
  fs::remove(lines_file, ec);  // result.json holds them now
  return times;
}

SceneOutcomes OutcomesFromResult(const fs::path& file) {
  const nlohmann::json j = ReadJsonFile(file);
  const std::string where = file.string();
  if (j.value("format", "") != kSceneResultFormat)
    throw InputError(where, "format", std::string("must be ") + kSceneResultFormat);
  SceneOutcomes s;
  s.scene = j.at("scene").get<std::string>();
  s.category = j.at("category").get<std::string>();
  s.object = j.at("object").get<std::string>();
  for (const auto& [type, reasons] : j.at("discarded").items())
    for (const auto& [reason, n] : reasons.items()) s.discarded[type][reason] = n.get<long>();
  for (const auto& t : j.at("trials")) {
    s.grasps.push_back({t.at("grasp_id").get<int>(), t.at("type").get<std::string>(),
                        OutcomeFromString(t.at("outcome").get<std::string>(), where),
                        t.at("rank_score").get<double>()});
  }
  return s;
}

// The run's baselines (bench.json "baselines"; none in runs from before them).
std::vector<std::string> BaselineTypes(const nlohmann::json& identity) {
  std::vector<std::string> types;
  if (identity.contains("baselines"))
    for (const auto& t : identity.at("baselines")) types.push_back(t.get<std::string>());
  return types;
}

// summary.json, success_vs_n.csv and per_object.csv of the scene folders named in `names`;
// `baselines` are reported as extra types (on their own, not in `combined`).
void WriteSummary(const fs::path& out, const std::vector<std::string>& scene_dirs, int draws,
                  const std::vector<std::string>& baselines) {
  std::vector<SceneOutcomes> scenes;
  for (const auto& d : scene_dirs)
    scenes.push_back(OutcomesFromResult(out / "scenes" / d / "result.json"));
  EvaluationOptions opt;
  opt.draws = draws;
  opt.extra_types = baselines;
  const EvaluationSummary s = Evaluate(scenes, opt);
  const nlohmann::json summary = SummaryToJson(s);
  WriteJsonAtomically(out / "summary.json", summary);
  WriteFileAtomically(out / "report.html", BenchReportHtml(summary));
  WriteFileAtomically(out / "success_vs_n.csv", SuccessVsNToCsv(s));
  WriteFileAtomically(out / "per_object.csv", PerObjectToCsv(s));
}

std::string SceneDirName(const fs::path& scene_file) { return scene_file.stem().string(); }

}  // namespace

void ParseShard(const std::string& text, BenchArgs& args) {
  int i = 0, n = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &i, &slash, &n, &extra) != 3 || slash != '/' || n < 1 ||
      i < 1 || i > n)
    throw InputError("bench", "--shard", fmt::format("'{}' is not i/n with 1 <= i <= n", text));
  args.shard_index = i;
  args.shard_count = n;
}

void RunBench(const BenchArgs& args, const CommonArgs& common) {
  // The baselines on unless --no-baselines; the user's --set still wins (it comes later).
  std::vector<std::string> set;
  if (args.baselines) set = {"antipodal.enabled=true", "top_down.enabled=true"};
  set.insert(set.end(), common.set.begin(), common.set.end());
  const PipelineOptions options = MakePipelineOptions(set);
  std::vector<std::string> baselines;
  if (options.antipodal.enabled) baselines.push_back(kAntipodalLabel);
  if (options.top_down.enabled) baselines.push_back(kTopDownLabel);
  if (args.jobs < 0) throw InputError("bench", "--jobs", "must be >= 0 (0: every core)");
  if (args.hierarchy != "off" && args.hierarchy != "compact" && args.hierarchy != "full")
    throw InputError("bench", "--hierarchy", "must be off, compact or full");
  if (args.draws < 1 || args.draws > 100000)
    throw InputError("bench", "--draws", "must be in [1, 100000]");
  const std::vector<fs::path> files = SuiteScenes(args.suite, args.max_scenes);
  std::vector<fs::path> mine;
  for (size_t k = 0; k < files.size(); ++k)
    if (static_cast<int>(k % args.shard_count) == args.shard_index - 1) mine.push_back(files[k]);

  nlohmann::json identity = RunIdentity(files, args, common);
  identity["baselines"] = baselines;
  identity["shard"] = fmt::format("{}/{}", args.shard_index, args.shard_count);
  identity["storage"] = {{"hierarchy", args.hierarchy}, {"frames", args.frames}};
  const fs::path bench_file = args.out / "bench.json";
  if (fs::exists(bench_file)) {
    if (ReadJsonFile(bench_file) != identity)
      throw InputError(bench_file.string(), "",
                       "holds a different run (scenes, shard or options); resume with the same "
                       "command or use another --out");
  } else {
    if (fs::exists(args.out) && !fs::is_empty(args.out))
      throw InputError(args.out.string(), "", "exists and is not a bench run; use another --out");
    fs::create_directories(args.out / "scenes");
    WriteJsonAtomically(bench_file, identity);
  }
  spdlog::info("bench: {} of {} scenes (shard {}/{}) into {}", mine.size(), files.size(),
               args.shard_index, args.shard_count, args.out.string());
  BenchProgress progress(static_cast<int>(mine.size()));
  nlohmann::json scene_times = nlohmann::json::object();
  const auto t0 = Clock::now();
  long trials_run = 0;
  std::map<std::string, double> stage_totals;  // s, summed over this session's scenes
  std::vector<std::string> dirs;
  for (const fs::path& f : mine) {
    const std::string name = SceneDirName(f);
    dirs.push_back(name);
    const fs::path dir = args.out / "scenes" / name;
    if (fs::exists(dir / "result.json")) {
      progress.SceneSkipped();
      continue;
    }
    const SceneTimes t = RunScene(f, dir, options, args, common, progress);
    trials_run += t.trials;
    nlohmann::json stages = nlohmann::json::object();
    for (const auto& [k, v] : t.stage_ms) {
      stages[k] = v;
      stage_totals[k] += v / 1000.0;
    }
    stage_totals["render"] += t.render_s;
    stage_totals["trials"] += t.trials_s;
    scene_times[name] = {{"render_seconds", t.render_s},
                         {"analyze_seconds", t.analyze_s},
                         {"trials_seconds", t.trials_s},
                         {"trials", t.trials},
                         {"stage_ms", stages}};
    progress.SceneDone(t.trials);
  }
  WriteSummary(args.out, dirs, args.draws, baselines);
  const double wall = SecondsSince(t0);
  // This session's wall-clock figures (a resumed run times only what it did).
  WriteJsonAtomically(args.out / "timings.json",
                      {{"wall_seconds", wall},
                       {"trials", trials_run},
                       {"trials_per_second", wall > 0 ? trials_run / wall : 0.0},
                       {"stage_seconds_total", stage_totals},
                       {"scenes", scene_times}});
  spdlog::info("bench: {} scenes done, {} trials run in {:.0f} s; wrote {}", mine.size(),
               trials_run, wall, (args.out / "summary.json").string());
}

void RunMerge(const std::vector<fs::path>& runs, const fs::path& out) {
  if (runs.empty()) throw InputError("merge", "DIR", "give at least one bench run");
  nlohmann::json identity;
  std::set<int> shards_seen;
  int shard_count = 0;
  std::map<std::string, fs::path> scene_dirs;  // name -> run holding it
  for (const fs::path& run : runs) {
    const fs::path bench_file = run / "bench.json";
    nlohmann::json id = ReadJsonFile(bench_file);
    const std::string shard = id.value("shard", "");
    BenchArgs parsed;
    ParseShard(shard, parsed);
    id.erase("shard");
    id.erase("storage");
    if (identity.is_null()) {
      identity = id;
      shard_count = parsed.shard_count;
    } else if (id != identity || parsed.shard_count != shard_count) {
      throw InputError(
          bench_file.string(), "",
          "is not a shard of the same run as " + (runs.front() / "bench.json").string());
    }
    if (!shards_seen.insert(parsed.shard_index).second)
      throw InputError(bench_file.string(), "shard", "shard " + shard + " given twice");
    for (const auto& e : fs::directory_iterator(run / "scenes")) {
      if (!fs::exists(e.path() / "result.json")) continue;
      scene_dirs[e.path().filename().string()] = run;
    }
  }
  std::vector<std::string> names;
  for (const auto& f : identity.at("scenes")) {
    const std::string name = fs::path(f.get<std::string>()).stem().string();
    if (!scene_dirs.count(name))
      throw InputError("merge", name,
                       "no finished result in any run (a shard missing or unfinished)");
    names.push_back(name);
  }
  StagedOutputDir staged(out);
  fs::create_directories(staged.path() / "scenes");
  for (const std::string& name : names)
    fs::copy(scene_dirs[name] / "scenes" / name, staged.path() / "scenes" / name,
             fs::copy_options::recursive);
  nlohmann::json merged = identity;
  merged["shard"] = "1/1";
  merged["merged_from"] = shard_count;
  WriteJsonFile(staged.path() / "bench.json", merged);
  WriteSummary(staged.path(), names, identity.at("draws").get<int>(), BaselineTypes(identity));
  staged.Commit();
  spdlog::info("merge: {} scenes from {} runs; wrote {}", names.size(), runs.size(),
               (staged.final_path() / "summary.json").string());
}

}  // namespace ecvgrasp
