// SPDX-License-Identifier: MIT
// `ecvgrasp trial` end to end on hand-built grasp files: the outcomes the protocol promises,
// byte-identical results and frames run twice and with 1 and 2 jobs, absurd physics as
// sim_failure rows with the run going on, and bad input as one line, exit 2, no output; and
// `report` simulating the scene's own grasps, listing each outcome and q_lift on the page.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/sim/frames.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {
namespace fs = std::filesystem;
using testing::Quote;
using testing::RunEcvgrasp;
using testing::Slurp;

fs::path Data(const std::string& name) { return testing::SourceDir() / "tests/data/sim" / name; }

testing::CommandResult Trial(const std::string& scene, const std::string& grasps,
                             const fs::path& out, const std::string& extra = "") {
  return RunEcvgrasp("trial " + Quote(Data(scene)) + " --grasps " + Quote(Data(grasps)) +
                     " --out " + Quote(out) + " " + extra);
}

std::map<int, std::string> OutcomesById(const fs::path& trials_json) {
  std::map<int, std::string> out;
  const nlohmann::json json = nlohmann::json::parse(Slurp(trials_json));
  for (const auto& row : json.at("trials")) {
    out[row.at("grasp_id").get<int>()] = row.at("outcome").get<std::string>();
  }
  return out;
}

TEST(TrialCli, HandBuiltGraspsGiveTheOutcomesTheProtocolPromises) {
  const fs::path out = testing::ScratchDir() / "box";
  const auto r = Trial("box6.json", "box6_grasps.json", out, "--jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto outcomes = OutcomesById(out / "trials.json");
  EXPECT_EQ(outcomes.at(0), "no_slip");    // centred across the 6 cm box
  EXPECT_EQ(outcomes.at(1), "miss");       // the same grasp 20 cm away
  EXPECT_EQ(outcomes.at(2), "collision");  // fingers through the table
  EXPECT_EQ(outcomes.at(5), "collision");  // palm housing through the table
  EXPECT_EQ(outcomes.at(4), "unreachable");
  const auto json = nlohmann::json::parse(Slurp(out / "trials.json"));
  for (const auto& row : json.at("trials")) {
    if (row.at("grasp_id") == 3) {  // the very corner of the box: slips or fails
      EXPECT_TRUE(row.at("q_lift").get<double>() < 0.9 || !row.at("success").get<bool>()) << row;
    }
  }
  EXPECT_EQ(json.at("per_type").at("all").at("trials"), 6);
  // Frames of a lifted trial: every body, phases in order, the object rising 12 cm.
  const TrialFrames frames = ReadTrialFrames(out / "frames/0.frames");
  EXPECT_EQ(frames.body_names.front(), "palm");
  EXPECT_EQ(frames.body_names.back(), "object:0:box6");
  EXPECT_EQ(frames.body_names.size(), 11u);
  EXPECT_NEAR(frames.frames.back().poses.back().position.z() -
                  frames.frames.front().poses.back().position.z(),
              0.12, 0.005);
  EXPECT_EQ(frames.frames.back().phase, TrialPhase::kEnd);
  EXPECT_NE(r.err.find("trials 6/6"), std::string::npos) << r.err;  // the progress line
  EXPECT_NE(r.err.find("/s, ETA"), std::string::npos) << r.err;
}

TEST(TrialCli, ResultsAndFramesAreIdenticalRunTwiceAndWithOneOrTwoJobs) {
  const fs::path dir = testing::ScratchDir();
  ASSERT_EQ(Trial("can.json", "can_grasps.json", dir / "a", "--jobs 1").exit_code, 0);
  ASSERT_EQ(Trial("can.json", "can_grasps.json", dir / "b", "--jobs 2").exit_code, 0);
  ASSERT_EQ(Trial("can.json", "can_grasps.json", dir / "c", "--jobs 2").exit_code, 0);
  for (const char* f : {"trials.csv", "trials.json"}) {
    EXPECT_EQ(Slurp(dir / "a" / f), Slurp(dir / "b" / f)) << f;
    EXPECT_EQ(Slurp(dir / "b" / f), Slurp(dir / "c" / f)) << f;
  }
  int frames = 0;
  for (const auto& e : fs::directory_iterator(dir / "a" / "frames")) {
    const fs::path name = e.path().filename();
    EXPECT_EQ(Slurp(e.path()), Slurp(dir / "b" / "frames" / name)) << name;
    EXPECT_EQ(Slurp(e.path()), Slurp(dir / "c" / "frames" / name)) << name;
    ++frames;
  }
  EXPECT_EQ(frames, 3);
  const auto outcomes = OutcomesById(dir / "a" / "trials.json");
  EXPECT_TRUE(outcomes.at(0) == "no_slip" || outcomes.at(0) == "low_slip") << outcomes.at(0);
  EXPECT_EQ(outcomes.at(1), "miss");
}

// A mass of 1e308 kg is beyond the loader's bounds (scenes/README.md, Bounds: [0.001, 1000] kg),
// so it never reaches Bullet: exit 2 naming the field, no output. (A scene built in code with
// such a mass still ends its trials in sim_failure: Trial.AbsurdMassesAreASimFailureNotACrash.)
TEST(TrialCli, AbsurdMassIsRefusedAtLoadNamingTheField) {
  const fs::path out = testing::ScratchDir() / "absurd";
  const auto r = Trial("absurd_heavy.json", "box6_grasps.json", out);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("absurd_heavy.json: objects[0].model.mass: must be in [0.001, 1000] kg"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(TrialCli, BadInputIsOneLineExitTwoAndNoOutput) {
  const fs::path dir = testing::ScratchDir();
  std::ofstream(dir / "bad.json") << R"({"format": "ecvgrasp-grasps/1", "frame": "world",
    "grasps": [{"id": 0, "type": "x", "fingers": 4,
                "world_from_hand": {"position": [0, 0, 0.3], "quaternion_xyzw": [1, 0, 0, 0]}}]})";
  for (const std::string& args :
       {"trial " + Quote(Data("box6.json")) + " --grasps " + Quote(dir / "bad.json") + " --out " +
            Quote(dir / "o1"),
        "trial " + Quote(Data("box6.json")) + " --grasps " + Quote(dir / "missing.json") +
            " --out " + Quote(dir / "o2"),
        "trial " + Quote(Data("box6.json")) + " --grasps " + Quote(Data("box6_grasps.json")) +
            " --out " + Quote(dir / "o3") + " --set sim.time_step=1",
        "trial " + Quote(Data("box6.json")) + " --out " + Quote(dir / "o4")}) {
    const auto r = RunEcvgrasp(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  for (const char* o : {"o1", "o2", "o3", "o4"}) EXPECT_FALSE(fs::exists(dir / o)) << o;
}

// `report` runs the trials of the grasps its grasp stage kept: trials.csv, trials.json and the
// frames beside grasps.json are byte for byte what `trial --grasps <that grasps.json> --jobs 1`
// writes (report uses every core), and the page lists every grasp's outcome and q_lift and,
// per type, successes of attempts counted from those rows.
TEST(ReportTrials, TheScenePageListsEveryOwnGraspsTrialAndThePerTypeSuccess) {
  const fs::path dir = testing::ScratchDir();
  // The standing saltbox: grasps of three types.
  const fs::path scene = testing::ScenesDir() / "demo" / "single_standing.json";
  const auto rep = RunEcvgrasp("report " + Quote(scene) + " --out " + Quote(dir / "report") +
                               " --set render.spp=1");
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  fs::path page;
  for (const auto& e : fs::directory_iterator(dir / "report" / "scenes")) page = e.path();
  ASSERT_FALSE(page.empty());
  const nlohmann::json grasps = nlohmann::json::parse(Slurp(page / "grasps.json"));
  const size_t n = grasps.at("grasps").size();
  ASSERT_GE(n, 3u) << "the standing saltbox should give grasps of several types to simulate";
  ASSERT_TRUE(fs::exists(page / "trials.json"));
  const nlohmann::json trials = nlohmann::json::parse(Slurp(page / "trials.json"));
  ASSERT_EQ(trials.at("trials").size(), n) << "every grasp simulated (fewer than the cap)";
  EXPECT_NE(rep.err.find(fmt::format("trials {}/{}", n, n)), std::string::npos) << rep.err;

  const auto tr = RunEcvgrasp("trial " + Quote(scene) + " --grasps " + Quote(page / "grasps.json") +
                              " --out " + Quote(dir / "trial") + " --jobs 1");
  ASSERT_EQ(tr.exit_code, 0) << tr.err;
  EXPECT_EQ(Slurp(page / "trials.csv"), Slurp(dir / "trial" / "trials.csv"));
  const nlohmann::json alone = nlohmann::json::parse(Slurp(dir / "trial" / "trials.json"));
  EXPECT_EQ(trials.at("trials"), alone.at("trials"));
  EXPECT_EQ(trials.at("per_type"), alone.at("per_type"));
  int frames = 0;
  for (const auto& e : fs::directory_iterator(dir / "trial" / "frames")) {
    EXPECT_TRUE(Slurp(e.path()) == Slurp(page / "frames" / e.path().filename())) << e.path();
    ++frames;
  }
  EXPECT_GT(frames, 0);

  // The page: one row per grasp with its outcome and q_lift, and the per-type counts.
  const std::string html = Slurp(page / "index.html");
  const auto list = html.find("id=\"trial-list\"");
  ASSERT_NE(list, std::string::npos);
  const std::string table = html.substr(list, html.find("</section>", list) - list);
  std::map<std::string, std::pair<int, int>> per_type;  // successes, attempts
  for (const auto& row : trials.at("trials")) {
    const std::string outcome = row.at("outcome");
    const std::string q =
        fmt::format("<td class=\"num\">{:.3f}</td>", row.at("q_lift").get<double>());
    const std::string id_cell =
        fmt::format("</span>{}</td><td>{}</td><td>{}</td>", row.at("grasp_id").get<int>(),
                    row.at("type").get<std::string>(), outcome);
    const auto at = table.find(id_cell);
    ASSERT_NE(at, std::string::npos) << id_cell;
    EXPECT_NE(table.substr(at, table.find("</tr>", at) - at).find(q), std::string::npos) << q;
    auto& c = per_type[row.at("type")];
    const bool success = outcome == "no_slip" || outcome == "low_slip";
    const bool attempt =
        success || outcome == "high_slip" || outcome == "drop" || outcome == "miss";
    c.first += success;
    c.second += attempt;
  }
  const auto success = html.find("id=\"trial-success\"");
  ASSERT_NE(success, std::string::npos);
  const std::string counts = html.substr(success, html.find("</section>", success) - success);
  for (const auto& [type, c] : per_type) {
    const auto at = counts.find("</span>" + type + "</td>");
    ASSERT_NE(at, std::string::npos) << type;
    const std::string row = counts.substr(at, counts.find("</tr>", at) - at);
    EXPECT_NE(row.find(fmt::format(">{} / {}<", c.first, c.second)), std::string::npos)
        << type << ": " << row;
  }
  EXPECT_NE(html.find("href=\"trials.csv\""), std::string::npos);
  EXPECT_NE(html.find("href=\"trials.json\""), std::string::npos);
}

}  // namespace
}  // namespace ecvgrasp
