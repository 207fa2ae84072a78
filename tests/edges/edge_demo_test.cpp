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

// The standing saltbox (single_standing.json), rendered once at the full 1280x960.
class DemoStanding : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new Scene(LoadScene(testing::ScenesDir() / "demo" / "single_standing.json"));
    frame_ = new StereoFrame(RenderStereo(*scene_, RenderOptions{}));
    result_ = new EdgeBranchResult(RunEdgeBranch(*frame_, EdgeBranchOptions{}));
    int on_box = 0, on_table = 0;
    for (const Contour& c : result_->contours) {
      const int object = testing::ContourObject(c, *frame_, true);
      on_box += object == 0;
      on_table += object < 0;
    }
    std::printf("saltbox: %zu contours, %d on the box, %d on the table; %zu pairs\n",
                result_->contours.size(), on_box, on_table, result_->contour_pairs.size());
  }
  static void TearDownTestSuite() {
    delete result_;
    delete frame_;
    delete scene_;
  }
  // Best covering contour and covered fraction of every top edge; -1 / 0 when not visible.
  static std::array<std::pair<int, double>, 4> TopEdgeCover() {
    std::array<std::pair<int, double>, 4> out;
    const auto edges = testing::TopEdgesInCam(*scene_, 0);
    for (int k = 0; k < 4; ++k) {
      out[k] = {-1, 0.0};
      if (!testing::MidpointVisible(edges[k], *frame_)) continue;
      out[k] = testing::BestCover(result_->contours,
                                  testing::VisibleSamples(edges[k], *frame_, kEndMargin, 0.001),
                                  kCoverTolerance);
    }
    return out;
  }
  static Scene* scene_;
  static StereoFrame* frame_;
  static EdgeBranchResult* result_;
};
Scene* DemoStanding::scene_ = nullptr;
StereoFrame* DemoStanding::frame_ = nullptr;
EdgeBranchResult* DemoStanding::result_ = nullptr;

TEST_F(DemoStanding, SegmentDepthMedianErrorAtMost2mm) {
  std::vector<double> errors;
  for (const LineSegment3D& s : result_->segments) {
    errors.push_back(testing::NearestSurfaceDepthError(frame_->gt.depth, s.position_left.x(),
                                                       s.position_left.y(), s.position.z(), 1));
  }
  ASSERT_GE(errors.size(), 300u);
  std::printf("saltbox: %zu segments, median depth error %.2f mm\n", errors.size(),
              testing::Median(errors) * 1000);
  EXPECT_LE(testing::Median(errors), 0.002);
}

TEST_F(DemoStanding, TopEdgesOfTheBoxAreCoveredByContours) {
  const auto cover = TopEdgeCover();
  int visible = 0, covered_70 = 0;
  for (int k = 0; k < 4; ++k) {
    if (!testing::MidpointVisible(testing::TopEdgesInCam(*scene_, 0)[k], *frame_)) continue;
    ++visible;
    std::printf("saltbox top edge %d: contour %d covers %.0f%%\n", k, cover[k].first,
                cover[k].second * 100);
    covered_70 += cover[k].second >= 0.7;
    // Every visible top edge carries a contour along a good part of it.
    EXPECT_GE(cover[k].second, 0.25) << "top edge " << k;
    if (cover[k].first >= 0) {
      EXPECT_EQ(testing::ContourObject(result_->contours[cover[k].first], *frame_, true), 0)
          << "the covering contour of top edge " << k << " is not on the box";
    }
  }
  EXPECT_EQ(visible, 4) << "the camera looks down on the box top";
  EXPECT_GE(covered_70, 1);
}

TEST_F(DemoStanding, OppositeTopEdgesAreCoplanarAndCocoloured) {
  const auto cover = TopEdgeCover();
  int paired = 0;
  for (int k = 0; k < 2; ++k) {
    const int a = cover[k].first, b = cover[k + 2].first;
    if (a < 0 || b < 0 || a == b || cover[k].second < 0.25 || cover[k + 2].second < 0.25) continue;
    const ContourRelation r =
        EvaluatePair(result_->contours[a], result_->contours[b], frame_->rig, RelationOptions{});
    std::printf("saltbox top edges %d and %d: coplanarity %.1f deg, facing colours Delta E %.1f\n",
                k, k + 2, r.coplanarity_angle * 180 / kPi, r.colour_distance);
    if (testing::HasPair(result_->contour_pairs, a, b)) ++paired;
  }
  EXPECT_GE(paired, 1) << "no pair of opposite top edges among the contour pairs";
}

TEST_F(DemoStanding, BoxAndTableContoursAreNotPairedAsGraspSeeds) {
  std::vector<int> object(result_->contours.size());
  for (size_t i = 0; i < result_->contours.size(); ++i) {
    object[i] = testing::ContourObject(result_->contours[i], *frame_, true);
  }
  int mixed = 0;
  for (const ContourPair& p : result_->contour_pairs) {
    const int oa = object[p.a.value], ob = object[p.b.value];
    if ((oa == 0 && ob < 0) || (oa < 0 && ob == 0)) {
      // Such a pair may exist geometrically (a table line and a box edge in one plane), but
      // must be marked as on the table: never a grasp seed.
      if (!p.on_table) {
        ++mixed;
        ADD_FAILURE() << "box contour paired with a table contour: " << p;
      }
    }
  }
  EXPECT_EQ(mixed, 0);
}

}  // namespace
}  // namespace ecvgrasp
