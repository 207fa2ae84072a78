// SPDX-License-Identifier: MIT
// `ecvgrasp bench` and `merge` end to end on a three-scene suite at half resolution (never
// the full suite): every scene finished with its results, shards merged (also when GNU parallel
// runs them at once) equal one run byte for byte, a run killed with SIGKILL mid-trials and
// resumed equals an uninterrupted one, a scene's stored outputs stay under 3 MB, bad arguments
// are exit 2; the baselines (on by default) appear in the summary with trials and leave the
// EGAs' results as they are without them.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {
namespace fs = std::filesystem;
using testing::Quote;
using testing::RunEcvgrasp;
using testing::Slurp;

uintmax_t FolderBytes(const fs::path& dir) {
  uintmax_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) n += e.file_size();
  return n;
}

// Three scenes of scenes/bench at 320x240 (focal length scaled with the image), with the
// object models they use copied beside them (the scene root).
class BenchCli : public ::testing::Test {
 protected:
  // Per test (not per suite): each test gets its own scratch folder, so tests run in parallel.
  void SetUp() override {
    delete root_;
    root_ = new fs::path(testing::ScratchDir());
    fs::create_directories(*root_ / "objects");
    fs::create_directories(*root_ / "suite");
    for (const char* name : {"saltbox-standing-0", "tea_box-lying-1", "can+tea_box-touching-0"}) {
      nlohmann::json s = nlohmann::json::parse(
          Slurp(testing::ScenesDir() / "bench" / (std::string(name) + ".json")));
      auto& c = s["camera"];
      for (const char* k : {"width", "height"}) c[k] = c[k].get<int>() / 2;
      for (const char* k : {"fx", "fy", "cx", "cy"}) c[k] = c[k].get<double>() / 2;
      for (auto& o : s["objects"]) {
        const fs::path model = o["model"].get<std::string>();
        fs::copy_file(testing::ScenesDir() / "objects" / model.filename(),
                      *root_ / "objects" / model.filename(), fs::copy_options::skip_existing);
      }
      std::ofstream(*root_ / "suite" / (std::string(name) + ".json")) << s.dump(1);
    }
    // The reference: one uninterrupted run.
    const auto r = RunEcvgrasp("bench " + Quote(Suite()) + " --out " + Quote(Run("single")));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  void TearDown() override {
    delete root_;
    root_ = nullptr;
  }
  static fs::path Suite() { return *root_ / "suite"; }
  static fs::path Run(const std::string& name) { return *root_ / "runs" / name; }
  static std::vector<std::string> SceneNames() {
    return {"can+tea_box-touching-0", "saltbox-standing-0", "tea_box-lying-1"};
  }
  static void ExpectSameResults(const fs::path& a, const fs::path& b) {
    EXPECT_EQ(Slurp(a / "summary.json"), Slurp(b / "summary.json"));
    EXPECT_EQ(Slurp(a / "success_vs_n.csv"), Slurp(b / "success_vs_n.csv"));
    for (const std::string& s : SceneNames()) {
      for (const char* f : {"result.json", "trials.csv", "grasps.json"})
        EXPECT_EQ(Slurp(a / "scenes" / s / f), Slurp(b / "scenes" / s / f)) << s << "/" << f;
    }
  }
  static fs::path* root_;
};
fs::path* BenchCli::root_ = nullptr;

TEST_F(BenchCli, EveryScenesTrialsAreInItsResultAndTheSummary) {
  const fs::path run = Run("single");
  const nlohmann::json summary = nlohmann::json::parse(Slurp(run / "summary.json"));
  EXPECT_EQ(summary.at("scenes").at("all"), 3);
  EXPECT_EQ(summary.at("scenes").at("double/touching"), 1);
  for (const char* cat : {"single/standing", "single/lying", "double/touching", "all"}) {
    for (const char* type : {"e2EGA1", "s3EGA1", "combined"})
      EXPECT_EQ(summary.at("success_vs_n").at(cat).at(type).size(), 10u) << cat << " " << type;
  }
  // The baselines are on by default: their own curves, not in combined.
  EXPECT_EQ(summary.at("options").at("extra_types"),
            nlohmann::json::array({"antipodal", "top-down"}));
  for (const char* type : {"antipodal", "top-down"})
    EXPECT_EQ(summary.at("success_vs_n").at("all").at(type).size(), 10u) << type;
  long trials = 0;
  std::map<std::string, long> baseline_trials;
  for (const std::string& s : SceneNames()) {
    const fs::path dir = run / "scenes" / s;
    const nlohmann::json grasps = nlohmann::json::parse(Slurp(dir / "grasps.json"));
    const nlohmann::json result = nlohmann::json::parse(Slurp(dir / "result.json"));
    // One trial per generated (kept) grasp, in grasp order.
    ASSERT_EQ(result.at("trials").size(), grasps.at("grasps").size()) << s;
    for (size_t i = 0; i < grasps.at("grasps").size(); ++i)
      EXPECT_EQ(result["trials"][i]["grasp_id"], grasps["grasps"][i]["id"]) << s;
    bool baseline_seen = false;
    for (const auto& g : grasps.at("grasps")) {
      const std::string type = g.at("type").get<std::string>();
      if (type == "antipodal" || type == "top-down") {
        EXPECT_EQ(g.at("source").at("baseline"), type) << s;
        ++baseline_trials[type];
        baseline_seen = true;
      } else {
        EXPECT_FALSE(baseline_seen) << s << ": the EGAs' grasps come first";
        ++trials;
      }
    }
    EXPECT_FALSE(fs::exists(dir / "trials.jsonl")) << s;    // folded into result.json
    EXPECT_FALSE(fs::exists(dir / "hierarchy.json")) << s;  // off by default
    EXPECT_LT(FolderBytes(dir), 3u << 20) << s;
  }
  // "all" counts the EGAs' trials; each baseline's are counted under its name.
  long counted = 0;
  for (const auto& [outcome, n] : summary.at("outcomes").at("all").at("all").items())
    counted += n.get<long>();
  EXPECT_EQ(counted, trials);
  EXPECT_GT(trials, 0);
  // On these three scenes the antipodal sampler finds no pair that survives the checks (from
  // one view no two opposite faces are seen; README "Known limits"); top-down grasps do.
  EXPECT_GT(baseline_trials["top-down"], 0);
  for (const char* type : {"antipodal", "top-down"}) {
    EXPECT_TRUE(summary.at("generated_per_scene").at("all").contains(type)) << type;
    long n = 0;
    const auto& outcomes = summary.at("outcomes").at("all");
    if (outcomes.contains(type))
      for (const auto& [outcome, k] : outcomes.at(type).items()) n += k.get<long>();
    EXPECT_EQ(n, baseline_trials[type]) << type;
  }
  const std::string page = Slurp(run / "report.html");
  EXPECT_NE(page.find("The EGAs beat the baselines"), std::string::npos);
  EXPECT_NE(page.find(">top-down<"), std::string::npos);
}

// Everything but the baselines' entries: their keys anywhere, their grasps and trials.
nlohmann::json WithoutBaselines(nlohmann::json j) {
  if (j.is_object()) {
    j.erase("antipodal");
    j.erase("top-down");
    if (j.contains("extra_types")) j["extra_types"] = nlohmann::json::array();
    for (auto it = j.begin(); it != j.end(); ++it) *it = WithoutBaselines(*it);
    if (j.contains("grasps") && j["grasps"].is_array()) {
      nlohmann::json kept = nlohmann::json::array();
      for (const auto& g : j["grasps"])
        if (!g.contains("source") || !g["source"].contains("baseline")) kept.push_back(g);
      j["grasps"] = kept;
    }
    if (j.contains("trials") && j["trials"].is_array()) {
      nlohmann::json kept = nlohmann::json::array();
      for (const auto& t : j["trials"])
        if (t.at("type") != "antipodal" && t.at("type") != "top-down") kept.push_back(t);
      j["trials"] = kept;
    }
  } else if (j.is_array()) {
    for (auto it = j.begin(); it != j.end(); ++it) *it = WithoutBaselines(*it);
  }
  return j;
}

// The six EGA types' results are the same with the baselines on (the default) or off.
TEST_F(BenchCli, BaselinesOffLeaveTheEgaResultsAsTheyWere) {
  const auto r =
      RunEcvgrasp("bench " + Quote(Suite()) + " --no-baselines --out " + Quote(Run("off")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto json = [](const fs::path& f) { return nlohmann::json::parse(Slurp(f)); };
  const nlohmann::json off = json(Run("off") / "summary.json");
  EXPECT_EQ(off.at("options").at("extra_types"), nlohmann::json::array());
  EXPECT_FALSE(off.at("success_vs_n").at("all").contains("antipodal"));
  EXPECT_EQ(WithoutBaselines(json(Run("single") / "summary.json")), off);
  for (const std::string& s : SceneNames()) {
    for (const char* f : {"grasps.json", "result.json"}) {
      const nlohmann::json a = json(Run("single") / "scenes" / s / f);
      const nlohmann::json b = json(Run("off") / "scenes" / s / f);
      EXPECT_NE(a, b) << s << "/" << f << ": the baselines added nothing";
      EXPECT_EQ(WithoutBaselines(a), b) << s << "/" << f;
    }
  }
  EXPECT_EQ(Slurp(Run("off") / "report.html").find(">antipodal<"), std::string::npos);
}

TEST_F(BenchCli, ShardsMergedEqualOneRunByteForByte) {
  for (const char* shard : {"1/2", "2/2"}) {
    const auto r = RunEcvgrasp("bench " + Quote(Suite()) + " --shard " + shard + " --out " +
                               Quote(Run(std::string("shard") + shard[0])));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  // Shard 1/2 holds scenes 1 and 3 of the sorted suite, 2/2 scene 2.
  EXPECT_TRUE(fs::exists(Run("shard1") / "scenes" / "can+tea_box-touching-0" / "result.json"));
  EXPECT_FALSE(fs::exists(Run("shard1") / "scenes" / "saltbox-standing-0"));
  const auto m = RunEcvgrasp("merge " + Quote(Run("shard2")) + " " + Quote(Run("shard1")) +
                             " --out " + Quote(Run("merged")));
  ASSERT_EQ(m.exit_code, 0) << m.err;
  ExpectSameResults(Run("single"), Run("merged"));
  // A merge missing a shard says which scene is missing.
  const auto bad = RunEcvgrasp("merge " + Quote(Run("shard1")) + " --out " + Quote(Run("m2")));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("saltbox-standing-0"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(Run("m2")));
}

// The README's GNU parallel line, run for real: two shards at once under `parallel`, merged,
// equal the single run byte for byte (scripts/install-deps.sh installs GNU parallel).
TEST_F(BenchCli, ShardsRunUnderGnuParallelAndMergedEqualOneRun) {
  const std::string command = "parallel --will-cite --halt now,fail=1 -j 2 " +
                              Quote(testing::EcvgraspBinary()) + " bench " + Quote(Suite()) +
                              " --shard {}/2 --jobs 1 --out " + Quote(*root_ / "runs" / "par.{}") +
                              " ::: 1 2 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_EQ(status, 0) << command;
  const auto m = RunEcvgrasp("merge " + Quote(Run("par.1")) + " " + Quote(Run("par.2")) +
                             " --out " + Quote(Run("par")));
  ASSERT_EQ(m.exit_code, 0) << m.err;
  ExpectSameResults(Run("single"), Run("par"));
}

TEST_F(BenchCli, KilledMidTrialsAndResumedEqualsUninterrupted) {
  const fs::path run = Run("killed");
  // The run kills itself (SIGKILL) after its third trial line, mid-way through the next line.
  setenv("ECVGRASP_TEST_KILL_AFTER_TRIALS", "3", 1);
  const auto k = RunEcvgrasp("bench " + Quote(Suite()) + " --out " + Quote(run));
  unsetenv("ECVGRASP_TEST_KILL_AFTER_TRIALS");
  EXPECT_NE(k.exit_code, 0);
  EXPECT_FALSE(fs::exists(run / "summary.json"));
  // It left one scene unfinished: its append-only file ends in a torn line.
  int unfinished = 0;
  for (const std::string& s : SceneNames()) {
    const fs::path lines_file = run / "scenes" / s / "trials.jsonl";
    if (!fs::exists(lines_file)) continue;
    ++unfinished;
    EXPECT_FALSE(fs::exists(run / "scenes" / s / "result.json"));
    const std::string lines = Slurp(lines_file);
    ASSERT_FALSE(lines.empty());
    EXPECT_NE(lines.back(), '\n');
  }
  EXPECT_EQ(unfinished, 1);
  const auto r = RunEcvgrasp("bench " + Quote(Suite()) + " --out " + Quote(run));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ExpectSameResults(Run("single"), run);
  // The resumed run did not redo the finished trials.
  const nlohmann::json t = nlohmann::json::parse(Slurp(run / "timings.json"));
  const nlohmann::json ref = nlohmann::json::parse(Slurp(Run("single") / "timings.json"));
  EXPECT_EQ(t.at("trials").get<long>() + 3, ref.at("trials").get<long>());
}

TEST_F(BenchCli, BadArgumentsAreExitTwoWithOneLine) {
  for (const std::string& args :
       {"bench " + Quote(Suite()) + " --shard 3/2 --out " + Quote(Run("bad1")),
        "bench " + Quote(Suite()) + " --shard x --out " + Quote(Run("bad2")),
        "bench " + Quote(*root_ / "nosuch") + " --out " + Quote(Run("bad3")),
        "bench " + Quote(Suite()) + " --hierarchy some --out " + Quote(Run("bad4"))}) {
    const auto r = RunEcvgrasp(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  // Resuming into a folder of another run (other shard) is refused.
  const auto r =
      RunEcvgrasp("bench " + Quote(Suite()) + " --shard 1/2 --out " + Quote(Run("single")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bench.json"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace ecvgrasp
