// SPDX-License-Identifier: MIT
// The suite page from a hand-made summary: the paper's findings judged from our numbers (and
// "not tested" for a category the suite lacks), user strings escaped, one plot per category,
// same summary same bytes.
#include "app/bench_report.h"

#include <gtest/gtest.h>

#include <optional>

#include "core/evaluation/statistics.h"

namespace ecvgrasp {
namespace {

// `baseline`: with an "antipodal" baseline whose one attempt per scene has this outcome.
nlohmann::json HandMadeSummary(std::optional<TrialOutcome> baseline = std::nullopt) {
  // Standing: one object whose only attempt, an s3EGA1, succeeds. Lying: every attempt fails.
  SceneOutcomes st{
      "st", "single/standing", "<b>&box", {{0, "s3EGA1", TrialOutcome::kNoSlip, 1}}, {}};
  SceneOutcomes ly{"ly",
                   "single/lying",
                   "tub",
                   {{0, "e2EGA2", TrialOutcome::kDrop, 1}, {1, "s2EGA1", TrialOutcome::kMiss, 1}},
                   {}};
  EvaluationOptions o;
  o.draws = 0;
  if (baseline) {
    o.extra_types = {"antipodal"};
    st.grasps.push_back({5, "antipodal", *baseline, 0});
    ly.grasps.push_back({5, "antipodal", *baseline, 0});
  }
  return SummaryToJson(Evaluate({st, ly}, o));
}

TEST(BenchReport, FindingsFollowTheNumbers) {
  const std::vector<Finding> f = CheckFindings(HandMadeSummary());
  ASSERT_EQ(f.size(), 8u);
  // Surface types: s3EGA1 0.5 over all scenes; edge types 0.
  EXPECT_TRUE(f[0].testable && f[0].reproduced) << f[0].evidence;
  EXPECT_TRUE(f[1].testable && f[1].reproduced) << f[1].evidence;  // s3EGA1 best standing
  // Every type but s3EGA1 ties at 0: a tie does not make e2EGA2 the worst.
  EXPECT_TRUE(f[2].testable && !f[2].reproduced) << f[2].evidence;
  EXPECT_NE(f[2].evidence.find("worst e2EGA1, e2EGA2, e2EGA3, s2EGA1, s2EGA3 (0.00, tied)"),
            std::string::npos)
      << f[2].evidence;
  EXPECT_TRUE(f[4].testable && f[4].reproduced) << f[4].evidence;   // lying 0 < standing 1
  EXPECT_FALSE(f[5].testable);                                      // no pairs in the suite
  EXPECT_TRUE(f[6].testable && !f[6].reproduced) << f[6].evidence;  // 0-1 grasps per scene
  EXPECT_FALSE(f[7].testable);                                      // no baselines
}

TEST(BenchReport, EgasBeatTheBaselinesWhenTheirMeanIsHigherAtOneAndTenGrasps) {
  // The EGA types' mean at N = 1 over all scenes: s3EGA1 0.5, the others 0 -> 1/12.
  const Finding worse = CheckFindings(HandMadeSummary(TrialOutcome::kMiss)).at(7);
  EXPECT_TRUE(worse.testable && worse.reproduced) << worse.evidence;
  EXPECT_NE(worse.evidence.find("antipodal 0.00 / 0.00"), std::string::npos) << worse.evidence;
  const Finding better = CheckFindings(HandMadeSummary(TrialOutcome::kLowSlip)).at(7);
  EXPECT_TRUE(better.testable && !better.reproduced) << better.evidence;
  const std::string page = BenchReportHtml(HandMadeSummary(TrialOutcome::kMiss));
  EXPECT_NE(page.find("<th>antipodal</th>"), std::string::npos);
}

TEST(BenchReport, E2Ega2IsWorstOnlyWhenStrictlyLowest) {
  // e2EGA2 at 0 with e2EGA3 (the full run's case: pinches that never pass the collision
  // check), the rest above: tied, not reproduced; with e2EGA3 above too: reproduced.
  const auto findings = [](TrialOutcome e2ega3) {
    std::vector<GraspOutcome> a;
    int id = 0;
    for (const char* t : {"e2EGA1", "e2EGA3", "s2EGA1", "s3EGA1", "s2EGA3"})
      a.push_back({id++, t, std::string(t) == "e2EGA3" ? e2ega3 : TrialOutcome::kNoSlip, 1});
    a.push_back({id++, "e2EGA2", TrialOutcome::kDrop, 1});
    SceneOutcomes s{"s", "single/standing", "box", a, {}};
    EvaluationOptions o;
    o.draws = 0;
    return CheckFindings(SummaryToJson(Evaluate({s}, o)));
  };
  const std::vector<Finding> tied = findings(TrialOutcome::kMiss);
  EXPECT_FALSE(tied[2].reproduced) << tied[2].evidence;
  EXPECT_NE(tied[2].evidence.find("worst e2EGA2, e2EGA3 (0.00, tied)"), std::string::npos)
      << tied[2].evidence;
  const std::vector<Finding> alone = findings(TrialOutcome::kNoSlip);
  EXPECT_TRUE(alone[2].reproduced) << alone[2].evidence;
  EXPECT_NE(alone[2].evidence.find("worst e2EGA2 (0.00)"), std::string::npos) << alone[2].evidence;
}

TEST(BenchReport, PageEscapesNamesHasAPlotPerCategoryAndIsDeterministic) {
  const nlohmann::json s = HandMadeSummary();
  const std::string page = BenchReportHtml(s);
  EXPECT_EQ(page.find("<b>&box"), std::string::npos);
  EXPECT_NE(page.find("&lt;b&gt;&amp;box"), std::string::npos);
  EXPECT_NE(page.find("not tested"), std::string::npos);
  EXPECT_NE(page.find("aria-label=\"success versus N, single/lying\""), std::string::npos);
  EXPECT_NE(page.find("aria-label=\"success versus N, all\""), std::string::npos);
  // Offline: nothing fetched (the only URL is the SVG namespace).
  EXPECT_EQ(page.find("https://"), std::string::npos);
  EXPECT_EQ(page.find("src="), std::string::npos);
  EXPECT_EQ(page, BenchReportHtml(s));
}

}  // namespace
}  // namespace ecvgrasp
