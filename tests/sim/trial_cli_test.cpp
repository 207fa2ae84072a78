// SPDX-License-Identifier: MIT
// `ecvgrasp trial` end to end on hand-built grasp files: the outcomes the protocol promises,
// byte-identical results and frames run twice and with 1 and 2 jobs, absurd physics as
// sim_failure rows with the run going on, and bad input as one line, exit 2, no output.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/sim/frames.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {
namespace fs = std::filesystem;
using testing::RunEcvgrasp;

std::string Quote(const fs::path& p) { return "'" + p.string() + "'"; }

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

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

TEST(TrialCli, AbsurdMassesGiveSimFailureRowsAndTheRunGoesOn) {
  const fs::path out = testing::ScratchDir() / "absurd";
  const auto r = Trial("absurd_heavy.json", "box6_grasps.json", out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto outcomes = OutcomesById(out / "trials.json");
  ASSERT_EQ(outcomes.size(), 6u);
  for (int id : {0, 1, 3}) EXPECT_EQ(outcomes.at(id), "sim_failure") << id;
  EXPECT_EQ(outcomes.at(2), "collision");  // decided before any step
  EXPECT_NE(Slurp(out / "trials.csv").find("SimulationFailure"), std::string::npos);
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

}  // namespace
}  // namespace ecvgrasp
