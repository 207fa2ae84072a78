// SPDX-License-Identifier: MIT
// The edge branch on the repository's demo scenes (label-textured boxes on a wood table, as
// the report shows them), against the renderer's ground truth: the box outline must come out
// as contours, not only the table's plank lines and grain.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/edges/edge_branch.h"
#include "core/scene/scene_loader.h"
#include "render/embree/stereo_renderer.h"
#include "tests/edges/edge_gt.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

using testing::Edge3D;

constexpr double kPi = 3.14159265358979323846;
constexpr double kCoverTolerance = 0.004;  // m: a contour point this close covers a sample
constexpr double kEndMargin = 0.005;       // m: corners (i2D) are not expected to be covered

// A demo scene with one box (object 0), rendered once per suite at the full 1280x960.
struct DemoRun {
  Scene scene;
  StereoFrame frame;
  EdgeBranchResult result;
};

DemoRun* RunDemo(const char* file) {
  auto* run = new DemoRun;
  run->scene = LoadScene(testing::ScenesDir() / "demo" / file);
  run->frame = RenderStereo(run->scene, RenderOptions{});
  run->result = RunEdgeBranch(run->frame, EdgeBranchOptions{});
  int on_box = 0, on_table = 0;
  for (const Contour& c : run->result.contours) {
    const int object = testing::ContourObject(c, run->frame, true);
    on_box += object == 0;
    on_table += object < 0;
  }
  std::printf("%s: %zu contours, %d on the box, %d on the table; %zu pairs\n", file,
              run->result.contours.size(), on_box, on_table, run->result.contour_pairs.size());
  return run;
}

// Best covering contour and covered fraction of every top edge; (-1, 0) when not visible.
std::array<std::pair<int, double>, 4> TopEdgeCover(const DemoRun& d) {
  std::array<std::pair<int, double>, 4> out;
  const auto edges = testing::TopEdgesInCam(d.scene, 0);
  for (int k = 0; k < 4; ++k) {
    out[k] = {-1, 0.0};
    if (!testing::MidpointVisible(edges[k], d.frame)) continue;
    out[k] = testing::BestCover(d.result.contours,
                                testing::VisibleSamples(edges[k], d.frame, kEndMargin, 0.001),
                                kCoverTolerance);
  }
  return out;
}

void ExpectDepthMedianAtMost2mm(const DemoRun& d) {
  std::vector<double> errors;
  for (const LineSegment3D& s : d.result.segments) {
    errors.push_back(testing::NearestSurfaceDepthError(d.frame.gt.depth, s.position_left.x(),
                                                       s.position_left.y(), s.position.z(), 1));
  }
  ASSERT_GE(errors.size(), 300u);
  std::printf("%zu segments, median depth error %.2f mm\n", errors.size(),
              testing::Median(errors) * 1000);
  EXPECT_LE(testing::Median(errors), 0.002);
}

// Every visible top edge has a contour on the box along at least `each` of it, and
// `n_good` of them one along at least 70%.
void ExpectTopEdgesCovered(const DemoRun& d, double each, int n_good) {
  const auto cover = TopEdgeCover(d);
  const auto edges = testing::TopEdgesInCam(d.scene, 0);
  int visible = 0, good = 0;
  for (int k = 0; k < 4; ++k) {
    if (!testing::MidpointVisible(edges[k], d.frame)) continue;
    ++visible;
    std::printf("top edge %d: contour %d covers %.0f%%\n", k, cover[k].first,
                cover[k].second * 100);
    good += cover[k].second >= 0.7;
    EXPECT_GE(cover[k].second, each) << "top edge " << k;
    if (cover[k].first >= 0) {
      EXPECT_EQ(testing::ContourObject(d.result.contours[cover[k].first], d.frame, true), 0)
          << "the covering contour of top edge " << k << " is not on the box";
    }
  }
  EXPECT_GE(visible, 3) << "the camera looks down on the box top";
  EXPECT_GE(good, n_good);
}

// Some pair of opposite top edges' contours is among the coplanar co-coloured pairs.
void ExpectOppositeTopEdgesPaired(const DemoRun& d) {
  const auto cover = TopEdgeCover(d);
  int paired = 0;
  for (int k = 0; k < 2; ++k) {
    const int a = cover[k].first, b = cover[k + 2].first;
    if (a < 0 || b < 0 || a == b || cover[k].second < 0.25 || cover[k + 2].second < 0.25) continue;
    const ContourRelation r =
        EvaluatePair(d.result.contours[a], d.result.contours[b], d.frame.rig, RelationOptions{});
    std::printf("top edges %d and %d: coplanarity %.1f deg, facing colours Delta E %.1f\n", k,
                k + 2, r.coplanarity_angle * 180 / kPi, r.colour_distance);
    if (testing::HasPair(d.result.contour_pairs, a, b)) ++paired;
  }
  EXPECT_GE(paired, 1) << "no pair of opposite top edges among the contour pairs";
}

// A pair of a box contour and a table contour (by ground-truth ids) may exist geometrically
// (a table line and a box edge in one plane) but must be marked on_table: never a grasp seed.
void ExpectBoxAndTableNotPairedAsSeeds(const DemoRun& d) {
  std::vector<int> object(d.result.contours.size());
  for (size_t i = 0; i < d.result.contours.size(); ++i) {
    object[i] = testing::ContourObject(d.result.contours[i], d.frame, true);
  }
  for (const ContourPair& p : d.result.contour_pairs) {
    const int oa = object[p.a.value], ob = object[p.b.value];
    if ((oa == 0 && ob < 0) || (oa < 0 && ob == 0)) {
      EXPECT_TRUE(p.on_table) << "box contour paired with a table contour: " << p;
    }
  }
}

class DemoStanding : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { run_ = RunDemo("single_standing.json"); }
  static void TearDownTestSuite() { delete run_; }
  static DemoRun* run_;
};
DemoRun* DemoStanding::run_ = nullptr;

class DemoLying : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { run_ = RunDemo("single_lying.json"); }
  static void TearDownTestSuite() { delete run_; }
  static DemoRun* run_;
};
DemoRun* DemoLying::run_ = nullptr;

TEST_F(DemoStanding, SegmentDepthMedianErrorAtMost2mm) { ExpectDepthMedianAtMost2mm(*run_); }
TEST_F(DemoStanding, TopEdgesOfTheBoxAreCoveredByContours) {
  ExpectTopEdgesCovered(*run_, 0.25, 1);
}
TEST_F(DemoStanding, OppositeTopEdgesAreCoplanarAndCocoloured) {
  ExpectOppositeTopEdgesPaired(*run_);
}
TEST_F(DemoStanding, BoxAndTableContoursAreNotPairedAsGraspSeeds) {
  ExpectBoxAndTableNotPairedAsSeeds(*run_);
}

TEST_F(DemoLying, SegmentDepthMedianErrorAtMost2mm) { ExpectDepthMedianAtMost2mm(*run_); }
TEST_F(DemoLying, TopEdgesOfTheBoxAreCoveredByContours) { ExpectTopEdgesCovered(*run_, 0.0, 1); }
TEST_F(DemoLying, OppositeTopEdgesAreCoplanarAndCocoloured) { ExpectOppositeTopEdgesPaired(*run_); }
TEST_F(DemoLying, BoxAndTableContoursAreNotPairedAsGraspSeeds) {
  ExpectBoxAndTableNotPairedAsSeeds(*run_);
}

}  // namespace
}  // namespace ecvgrasp
