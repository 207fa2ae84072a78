// SPDX-License-Identifier: MIT
// Which grasps a capped run simulates (every type gets its share, deterministic), and a
// scene's trials through RunSceneTrials are the trials of the same grasps run one by one.
#include "core/sim/scene_trials.h"

#include <gtest/gtest.h>

#include <map>

#include "core/common/units.h"
#include "core/scene/scene_loader.h"
#include "core/sim/trial_grasps.h"
#include "core/sim/trial_io.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

std::vector<TrialGrasp> Typed(const std::vector<std::string>& types) {
  std::vector<TrialGrasp> out;
  for (size_t i = 0; i < types.size(); ++i) {
    TrialGrasp g;
    g.id = static_cast<int>(i);
    g.type = types[i];
    out.push_back(g);
  }
  return out;
}

TEST(SelectTrialGrasps, AllWhenTheyFitElseRoundRobinOverTypesInFileOrder) {
  // 5 of type a, 2 of b, 1 of c, interleaved as a planner might write them.
  const auto grasps = Typed({"a", "a", "b", "a", "c", "a", "b", "a"});
  EXPECT_EQ(SelectTrialGrasps(grasps, 8), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(SelectTrialGrasps(grasps, 100).size(), 8u);
  EXPECT_TRUE(SelectTrialGrasps(grasps, 0).empty());
  // Round 1: a0, b2, c4; round 2: a1, b6; round 3: a3 ...
  EXPECT_EQ(SelectTrialGrasps(grasps, 1), (std::vector<int>{0}));
  EXPECT_EQ(SelectTrialGrasps(grasps, 3), (std::vector<int>{0, 2, 4}));
  EXPECT_EQ(SelectTrialGrasps(grasps, 5), (std::vector<int>{0, 1, 2, 4, 6}));
  EXPECT_EQ(SelectTrialGrasps(grasps, 6), (std::vector<int>{0, 1, 2, 3, 4, 6}));
  EXPECT_EQ(SelectTrialGrasps(grasps, 7), (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
  // Per type, a cap of 3 gives each type one before any gets a second.
  std::map<std::string, int> per_type;
  for (int i : SelectTrialGrasps(grasps, 3)) ++per_type[grasps[i].type];
  EXPECT_EQ(per_type, (std::map<std::string, int>{{"a", 1}, {"b", 1}, {"c", 1}}));
}

GraspRecord Across(int id, double y) {
  GraspRecord g;
  g.id = id;
  g.type = y > 0.1 ? "far" : "across";
  g.fingers = 2;
  g.frame_from_hand.linear() = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  GraspRecordContact a, b;
  a.point = {-0.03, y, 0.12};
  a.normal = {1, 0, 0};
  b.point = {0.03, y, 0.12};
  b.normal = {-1, 0, 0};
  g.contacts = {a, b};
  return g;
}

TEST(SceneTrials, CappedRunSimulatesTheSelectionWithTheSameResultsAsSingleTrials) {
  SceneLoadOptions load;
  load.texels_per_metre = 50;
  const Scene scene = LoadScene(testing::SourceDir() / "tests/data/sim/box6.json", load);
  GraspFile file;
  file.frame = "world";
  file.grasps = {Across(7, 0.0), Across(8, 0.3), Across(9, 0.02)};
  const SimOptions options;
  const SceneTrials t = RunSceneTrials(scene, file, "test", options, 2);
  ASSERT_EQ(t.grasps.size(), 3u);
  EXPECT_EQ(t.tried, (std::vector<int>{0, 1}));  // one "across", one "far"
  ASSERT_EQ(t.results.size(), 2u);
  EXPECT_EQ(t.ResultIndexOf(0), 0);
  EXPECT_EQ(t.ResultIndexOf(1), 1);
  EXPECT_EQ(t.ResultIndexOf(2), -1);
  EXPECT_EQ(t.results[0].outcome, TrialOutcome::kNoSlip);
  EXPECT_EQ(t.results[1].outcome, TrialOutcome::kMiss);
  const HandModel hand = MakeSdh2();
  const SimSceneModel model = MakeSimSceneModel(scene, options);
  for (int k = 0; k < 2; ++k) {
    const TrialRun single = RunTrial(model, hand, t.grasps[t.tried[k]], options);
    EXPECT_EQ(single.result, t.results[k]) << k;
    EXPECT_EQ(single.frames, t.frames[k]) << k;
  }
  // The files: trials.csv then one frames file per tried grasp, named by grasp id.
  const auto files = SceneTrialFiles(t);
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0].first, "trials.csv");
  EXPECT_EQ(files[1].first, "frames/7.frames");
  EXPECT_EQ(files[2].first, "frames/8.frames");
  EXPECT_EQ(files[1].second, EncodeTrialFrames(t.frames[0]));
  const nlohmann::json json = SceneTrialsToJson(t, "box6.json", "");
  ASSERT_EQ(json.at("trials").size(), 2u);
  EXPECT_EQ(json.at("trials")[1].at("grasp_id"), 8);
  EXPECT_EQ(json.at("trials")[1].at("outcome"), "miss");
}

}  // namespace
}  // namespace ecvgrasp
