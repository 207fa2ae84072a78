// SPDX-License-Identifier: MIT
// Trials in parallel: the same results, byte for byte in the files, with 1 and 2 jobs and
// run twice; every trial reported once; a throwing callback stops the run with its error.
#include "core/sim/trial_runner.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

#include "core/common/units.h"
#include "core/scene/scene_loader.h"
#include "core/sim/trial_io.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

SimSceneModel Model(const std::string& file) {
  SceneLoadOptions load;
  load.texels_per_metre = 50;
  return MakeSimSceneModel(LoadScene(testing::SourceDir() / "tests/data/sim" / file, load), {});
}

// Two-finger top grasps across the box at a few offsets along its 9 cm side, and one far away.
std::vector<TrialGrasp> Grasps() {
  std::vector<TrialGrasp> out;
  int id = 0;
  for (double y : {0.0, 0.02, 0.04, 0.3}) {
    TrialGrasp g;
    g.id = id++;
    g.type = y > 0.1 ? "far" : "across";
    g.fingers = 2;
    g.world_from_hand.linear() =
        Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
    g.contacts = {{{-0.03, y, 0.12}, {1, 0, 0}}, {{0.03, y, 0.12}, {-1, 0, 0}}};
    out.push_back(g);
  }
  return out;
}

TEST(TrialRunner, OneAndTwoJobsAndTwoRunsGiveIdenticalFiles) {
  const SimSceneModel model = Model("box6.json");
  const HandModel hand = MakeSdh2();
  const std::vector<TrialGrasp> grasps = Grasps();
  std::vector<std::string> csv, json;
  std::vector<std::vector<TrialFrames>> frames;
  for (int jobs : {1, 2, 2}) {
    TrialRunnerOptions runner;
    runner.jobs = jobs;
    std::vector<TrialFrames> f(grasps.size());
    std::set<int> seen;
    runner.on_trial = [&](int i, const TrialRun& run) {
      EXPECT_TRUE(seen.insert(i).second) << "trial " << i << " reported twice";
      f[i] = run.frames;
    };
    int last_done = 0;
    runner.on_progress = [&](const TrialProgress& p) {
      EXPECT_EQ(p.done, last_done + 1);
      EXPECT_EQ(p.total, static_cast<int>(grasps.size()));
      last_done = p.done;
    };
    const TrialBatch batch = RunTrials(model, hand, grasps, {}, runner);
    EXPECT_EQ(seen.size(), grasps.size());
    csv.push_back(TrialsToCsv("box6", batch.results, {}));
    json.push_back(TrialsToJson({"box6", "box6.json", "g.json", {}}, batch.results, {}).dump());
    frames.push_back(f);
  }
  EXPECT_EQ(csv[0], csv[1]);
  EXPECT_EQ(csv[1], csv[2]);
  EXPECT_EQ(json[0], json[1]);
  EXPECT_EQ(json[1], json[2]);
  EXPECT_EQ(frames[0], frames[1]);
  EXPECT_EQ(frames[1], frames[2]);
  // The far grasp misses; the centred one holds.
  EXPECT_NE(csv[0].find(",far,2,miss,ObjectMissed,0,"), std::string::npos) << csv[0];
  EXPECT_NE(csv[0].find("box6,0,across,2,no_slip,Success,1,"), std::string::npos) << csv[0];
}

TEST(TrialRunner, AThrowingCallbackStopsTheRunWithItsError) {
  const SimSceneModel model = Model("box6.json");
  TrialRunnerOptions runner;
  runner.jobs = 2;
  runner.on_trial = [](int, const TrialRun&) { throw std::runtime_error("disk full"); };
  EXPECT_THROW(RunTrials(model, MakeSdh2(), Grasps(), {}, runner), std::runtime_error);
}

TEST(TrialSummary, CollisionsUnreachableAndFailuresAreCountedButNotAttempts) {
  std::vector<TrialResult> rs(6);
  const TrialOutcome o[] = {TrialOutcome::kNoSlip,      TrialOutcome::kLowSlip,
                            TrialOutcome::kDrop,        TrialOutcome::kCollision,
                            TrialOutcome::kUnreachable, TrialOutcome::kSimFailure};
  for (int i = 0; i < 6; ++i) {
    rs[i].outcome = o[i];
    rs[i].type = i < 3 ? "a" : "b";
  }
  const auto s = SummariseByType(rs);
  EXPECT_EQ(s.at("all").trials, 6);
  EXPECT_EQ(s.at("all").attempts, 3);
  EXPECT_EQ(s.at("all").successes, 2);
  EXPECT_DOUBLE_EQ(s.at("a").success_rate(), 2.0 / 3);
  EXPECT_EQ(s.at("b").attempts, 0);
  EXPECT_EQ(s.at("b").success_rate(), 0);
}

}  // namespace
}  // namespace ecvgrasp
