// SPDX-License-Identifier: MIT
// The benchmark statistics on hand-made outcome tables; expected curves computed by hand in
// the comments (DESIGN section 9).
#include "core/evaluation/statistics.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/common/errors.h"

namespace ecvgrasp {
namespace {

using O = TrialOutcome;

GraspOutcome G(int id, const std::string& type, O outcome, double score = 0) {
  return {id, type, outcome, score};
}

// Scene A (single/standing, "can"):
//   s2EGA1: attempts ids 0..3, one success (id 2, the best score); plus a collision (id 4,
//           the highest score of all, excluded) and an unreachable grasp (id 5); 2 grasps
//           discarded by the table check.
//   e2EGA1: attempts ids 10, 11 (equal scores), the lower id fails, 11 succeeds.
// Scene B (single/standing, "cup"): no attempts at all; 3 s3EGA1 discarded by the visual check.
// Scene C (double/touching, "can+cup"): s3EGA1 three attempts, all failing.
std::vector<SceneOutcomes> Table() {
  SceneOutcomes a{"a_scene", "single/standing", "can", {}, {}};
  a.grasps = {G(0, "s2EGA1", O::kMiss, 0.1),      G(1, "s2EGA1", O::kDrop, 0.2),
              G(2, "s2EGA1", O::kNoSlip, 0.9),    G(3, "s2EGA1", O::kHighSlip, 0.3),
              G(4, "s2EGA1", O::kCollision, 5.0), G(5, "s2EGA1", O::kUnreachable, 4.0),
              G(10, "e2EGA1", O::kMiss, 0.5),     G(11, "e2EGA1", O::kLowSlip, 0.5)};
  a.discarded["s2EGA1"]["collision_table"] = 2;
  SceneOutcomes b{"b_scene", "single/standing", "cup", {}, {}};
  b.discarded["s3EGA1"]["collision_visual"] = 3;
  SceneOutcomes c{"c_scene", "double/touching", "can+cup", {}, {}};
  c.grasps = {G(0, "s3EGA1", O::kDrop), G(1, "s3EGA1", O::kMiss), G(2, "s3EGA1", O::kSimFailure),
              G(3, "s3EGA1", O::kHighSlip)};
  return {a, b, c};
}

EvaluationOptions Exact() {
  EvaluationOptions o;
  o.draws = 0;
  return o;
}

void ExpectCurve(const std::vector<double>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-6) << "N = " << i + 1;
}

TEST(ExactAnySuccess, HypergeometricByHand) {
  EXPECT_DOUBLE_EQ(internal::ExactAnySuccess(4, 1, 1), 0.25);
  EXPECT_DOUBLE_EQ(internal::ExactAnySuccess(4, 1, 2), 0.5);  // 1 - 3/4 * 2/3
  EXPECT_DOUBLE_EQ(internal::ExactAnySuccess(5, 2, 2), 0.7);  // 1 - 3/5 * 2/4
  EXPECT_DOUBLE_EQ(internal::ExactAnySuccess(4, 1, 9), 1.0);  // more draws than grasps
  EXPECT_DOUBLE_EQ(internal::ExactAnySuccess(0, 0, 3), 0.0);  // no grasp: failure
  EXPECT_DOUBLE_EQ(internal::ExactAnySuccess(3, 0, 3), 0.0);
}

TEST(Evaluate, ExactCurvesPerTypeAndCombinedMatchHandComputation) {
  const EvaluationSummary s = Evaluate(Table(), Exact());
  EXPECT_EQ(s.scenes.at("single/standing"), 2);
  EXPECT_EQ(s.scenes.at("double/touching"), 1);
  EXPECT_EQ(s.scenes.at("all"), 3);
  const auto& st = s.success_vs_n.at("single/standing");
  // s2EGA1 in A: 1/4, 1/2, 3/4, then 1; B has none (0). Mean over the two scenes:
  ExpectCurve(st.at("s2EGA1"), {0.125, 0.25, 0.375, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5});
  // e2EGA1 in A: 1/2, then 1.
  ExpectCurve(st.at("e2EGA1"), {0.25, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5});
  // Types with no grasp anywhere in the category fail everywhere.
  ExpectCurve(st.at("s3EGA1"), std::vector<double>(10, 0.0));
  ExpectCurve(st.at("e2EGA3"), std::vector<double>(10, 0.0));
  // Combined in A: N = 1: 1 - 3/4 * 1/2 = 5/8; N >= 2: 1 (e2EGA1 takes both). B: 0.
  ExpectCurve(st.at("combined"), {0.3125, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5});
  // C: every attempt fails (the sim_failure is excluded, not a success).
  ExpectCurve(s.success_vs_n.at("double/touching").at("combined"), std::vector<double>(10, 0.0));
  // All three scenes: A's numbers over 3.
  ExpectCurve(s.success_vs_n.at("all").at("s2EGA1"), {0.25 / 3, 0.5 / 3, 0.75 / 3, 1 / 3.0, 1 / 3.0,
                                                      1 / 3.0, 1 / 3.0, 1 / 3.0, 1 / 3.0, 1 / 3.0});
}

TEST(Evaluate, RandomDrawsAreExactWhereTheDrawCannotMatter) {
  const EvaluationSummary s = Evaluate(Table(), EvaluationOptions{});  // 20 draws
  const auto& st = s.success_vs_n.at("single/standing");
  // N >= 4 takes all of A's s2EGA1 attempts; N >= 2 both e2EGA1 ones.
  for (int n = 4; n <= 10; ++n) EXPECT_DOUBLE_EQ(st.at("s2EGA1")[n - 1], 0.5);
  for (int n = 2; n <= 10; ++n) {
    EXPECT_DOUBLE_EQ(st.at("e2EGA1")[n - 1], 0.5);
    EXPECT_DOUBLE_EQ(st.at("combined")[n - 1], 0.5);
  }
  // N = 1 is a fraction of 20 draws of A, halved by B.
  const double v = st.at("s2EGA1")[0] * 2 * 20;
  EXPECT_NEAR(v, std::round(v), 1e-6);
}

TEST(Evaluate, RandomDrawsConvergeToTheExactExpectation) {
  EvaluationOptions many;
  many.draws = 20000;
  const EvaluationSummary r = Evaluate(Table(), many);
  const EvaluationSummary e = Evaluate(Table(), Exact());
  for (const std::string t : {"s2EGA1", "e2EGA1", "combined"})
    for (int n = 0; n < 10; ++n)
      EXPECT_NEAR(r.success_vs_n.at("single/standing").at(t)[n],
                  e.success_vs_n.at("single/standing").at(t)[n], 0.01)
          << t << " N = " << n + 1;
}

TEST(Evaluate, CurvesNeverDecreaseAndCombinedIsAtLeastEveryType) {
  // Many random scenes of mixed outcomes.
  std::vector<SceneOutcomes> scenes;
  internal::DrawStream gen(7, "table", "", 0);
  const std::vector<std::string> types = EvaluationOptions{}.types;
  for (int i = 0; i < 30; ++i) {
    SceneOutcomes s{"s" + std::to_string(i), "double/apart", "x", {}, {}};
    for (int g = 0; g < 25; ++g)
      s.grasps.push_back(
          G(g, types[gen.Below(types.size())], static_cast<O>(gen.Below(kTrialOutcomeCount))));
    scenes.push_back(s);
  }
  const EvaluationSummary s = Evaluate(scenes, EvaluationOptions{});
  const auto& c = s.success_vs_n.at("double/apart");
  for (const auto& [t, curve] : c) {
    for (int n = 1; n < 10; ++n) EXPECT_GE(curve[n], curve[n - 1]) << t;
    for (int n = 0; n < 10; ++n) EXPECT_GE(c.at("combined")[n], curve[n]) << t;
  }
}

TEST(Evaluate, IndependentOfSceneOrderAndSubsetButNotOfSeed) {
  auto table = Table();
  const std::string once = SummaryToJson(Evaluate(table, EvaluationOptions{})).dump();
  std::reverse(table.begin(), table.end());
  EXPECT_EQ(SummaryToJson(Evaluate(table, EvaluationOptions{})).dump(), once);
  // A scene's draws do not depend on the other scenes (what shards rely on).
  const auto alone = Evaluate({Table()[0]}, EvaluationOptions{});
  const auto all = Evaluate(Table(), EvaluationOptions{});
  EXPECT_DOUBLE_EQ(alone.success_vs_n.at("single/standing").at("s2EGA1")[0],
                   2 * all.success_vs_n.at("single/standing").at("s2EGA1")[0]);
  // Some seed among a few changes a draw (each N = 1 value is k/20 with k ~ Binomial).
  bool changed = false;
  for (uint64_t seed = 2; seed < 6 && !changed; ++seed) {
    EvaluationOptions o;
    o.seed = seed;
    changed = SummaryToJson(Evaluate(Table(), o)).dump() != once;
  }
  EXPECT_TRUE(changed);
}

TEST(Evaluate, RankingTakesTheBestScoredAttemptLowestIdOnTies) {
  const EvaluationSummary s = Evaluate(Table(), Exact());
  const auto& r = s.ranked_n1.at("single/standing");
  // s2EGA1: id 2 (0.9) succeeds; the collision (5.0) and unreachable (4.0) are not attempts.
  EXPECT_DOUBLE_EQ(r.at("s2EGA1"), 0.5);
  // e2EGA1: ids 10 and 11 tie; 10 is taken and fails.
  EXPECT_DOUBLE_EQ(r.at("e2EGA1"), 0.0);
  EXPECT_DOUBLE_EQ(r.at("combined"), 0.5);
  EXPECT_DOUBLE_EQ(s.ranked_n1.at("double/touching").at("combined"), 0.0);
}

TEST(Evaluate, PerObjectAtOneGraspCountsAndExclusions) {
  const EvaluationSummary s = Evaluate(Table(), Exact());
  const auto& po = s.per_object_n1.at("single/standing");
  EXPECT_DOUBLE_EQ(po.at("can").at("s2EGA1"), 0.25);
  EXPECT_DOUBLE_EQ(po.at("can").at("combined"), 0.625);
  EXPECT_DOUBLE_EQ(po.at("cup").at("combined"), 0.0);
  EXPECT_DOUBLE_EQ(s.per_object_n1.at("double/touching").at("can+cup").at("combined"), 0.0);
  // Generated s2EGA1: A 4 attempts + collision + unreachable + 2 discarded = 8, B 0.
  const CountStats g = s.generated_per_scene.at("single/standing").at("s2EGA1");
  EXPECT_EQ(g, (CountStats{4.0, 0, 8, 8, 1}));
  const CountStats a = s.attempts_per_scene.at("single/standing").at("s2EGA1");
  EXPECT_EQ(a, (CountStats{2.0, 0, 4, 4, 1}));
  EXPECT_EQ(s.generated_per_scene.at("single/standing").at("s3EGA1"),
            (CountStats{1.5, 0, 3, 3, 1}));
  const auto& ex = s.exclusions.at("single/standing");
  EXPECT_EQ(ex.at("s2EGA1").at("collision"), 1);
  EXPECT_EQ(ex.at("s2EGA1").at("unreachable"), 1);
  EXPECT_EQ(ex.at("s2EGA1").at("collision_table"), 2);
  EXPECT_EQ(ex.at("s3EGA1").at("collision_visual"), 3);
  EXPECT_EQ(ex.at("all").at("collision_visual"), 3);
  EXPECT_EQ(s.exclusions.at("double/touching").at("s3EGA1").at("sim_failure"), 1);
  EXPECT_EQ(s.outcomes.at("single/standing").at("all").at("miss"), 2);
  EXPECT_EQ(s.outcomes.at("all").at("s3EGA1").at("drop"), 1);
}

TEST(Evaluate, ExtraTypesAreReportedButNotCombined) {
  auto table = Table();
  table[1].grasps.push_back(G(0, "antipodal", O::kNoSlip));  // B: only the baseline succeeds
  EvaluationOptions o = Exact();
  o.extra_types = {"antipodal"};
  const EvaluationSummary s = Evaluate(table, o);
  const auto& st = s.success_vs_n.at("single/standing");
  ExpectCurve(st.at("antipodal"), std::vector<double>(10, 0.5));
  EXPECT_NEAR(st.at("combined")[0], 0.3125, 1e-9);
  // "all" in outcomes and exclusions sums the combined types only: as without the baseline.
  const EvaluationSummary without = Evaluate(Table(), Exact());
  EXPECT_EQ(s.outcomes.at("all").at("antipodal").at("no_slip"), 1);
  EXPECT_EQ(s.outcomes.at("all").at("all"), without.outcomes.at("all").at("all"));
  EXPECT_EQ(s.exclusions.at("all").at("all"), without.exclusions.at("all").at("all"));
}

TEST(Evaluate, RejectsBadOptionsAndDuplicateScenes) {
  EvaluationOptions o;
  o.draws = -1;
  EXPECT_THROW(Evaluate(Table(), o), InputError);
  o = {};
  o.max_n = 0;
  EXPECT_THROW(Evaluate(Table(), o), InputError);
  o = {};
  o.extra_types = {"s2EGA1"};
  EXPECT_THROW(Evaluate(Table(), o), InputError);
  auto table = Table();
  table.push_back(table[0]);
  EXPECT_THROW(Evaluate(table, EvaluationOptions{}), InputError);
}

TEST(SummaryFiles, JsonKeysAndCsvRows) {
  const EvaluationSummary s = Evaluate(Table(), Exact());
  const nlohmann::json j = SummaryToJson(s);
  EXPECT_EQ(j.at("format"), kSummaryFileFormat);
  EXPECT_EQ(j.at("success_vs_n").at("single/standing").at("combined").size(), 10u);
  EXPECT_DOUBLE_EQ(j.at("success_vs_n").at("single/standing").at("combined")[0].get<double>(),
                   0.3125);
  const std::string csv = SuccessVsNToCsv(s);
  EXPECT_EQ(csv.rfind("category,type,n,success\n", 0), 0u);
  EXPECT_NE(csv.find("single/standing,combined,1,0.312500\n"), std::string::npos);
  // 2 categories + all, 7 curves each (6 types + combined), 10 points.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 3 * 7 * 10);
  EXPECT_NE(PerObjectToCsv(s).find("single/standing,can,s2EGA1,0.250000\n"), std::string::npos);
}

}  // namespace
}  // namespace ecvgrasp
