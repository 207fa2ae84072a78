// SPDX-License-Identifier: MIT
// The edge branch on the repository's demo scenes (label-textured objects on a wood table, as
// the report shows them), against the renderer's ground truth: every object's outline must come
// out as its own contours, not only the table's plank lines and grain, and every box must give
// a grasp seed (a coplanar, co-coloured pair of its own contours that is not on the table).
// Thresholds are the requirements' own: 70% of every visible top edge covered by one contour,
// and the relation options' coplanarity angle and colour distance.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/common/units.h"
#include "core/edges/edge_branch.h"
#include "core/scene/scene_loader.h"
#include "render/embree/stereo_renderer.h"
#include "tests/edges/edge_gt.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

using testing::Edge3D;

constexpr double kCoverTolerance = 0.004;  // m: a contour point this close covers a sample
constexpr double kEndMargin = 0.005;       // m: corners (i2D) are not expected to be covered
constexpr double kMinCover = 0.7;          // of a visible top edge, by one contour

// A demo scene rendered once per suite at the full 1280x960, with every contour's object.
struct DemoRun {
  Scene scene;
  StereoFrame frame;
  EdgeBranchResult result;
  std::vector<int> contour_object;  // ground-truth object per contour, -1 table or nothing
};

DemoRun* RunDemo(const char* file, const EdgeBranchOptions& options = EdgeBranchOptions{}) {
  auto* run = new DemoRun;
  run->scene = LoadScene(testing::ScenesDir() / "demo" / file);
  run->frame = RenderStereo(run->scene, RenderOptions{});
  run->result = RunEdgeBranch(run->frame, options);
  std::vector<int> per_object(run->scene.objects.size(), 0);
  int on_table = 0, seeds = 0;
  for (const Contour& c : run->result.contours) {
    const int object = testing::ContourObject(c, run->frame, true);
    run->contour_object.push_back(object);
    if (object >= 0) ++per_object[object];
    on_table += object < 0;
  }
  for (const ContourPair& p : run->result.contour_pairs) seeds += !p.on_table;
  std::printf("%s: %zu contours (", file, run->result.contours.size());
  for (size_t o = 0; o < per_object.size(); ++o) {
    std::printf("%d on %s, ", per_object[o], run->scene.objects[o].name.c_str());
  }
  std::printf("%d on the table); %zu pairs, %d not on the table\n", on_table,
              run->result.contour_pairs.size(), seeds);
  return run;
}

bool IsBox(const DemoRun& d, int object) {
  return d.scene.objects[object].shape.kind == Shape::Kind::kBox;
}

// Best covering contour and covered fraction of every top edge of a box; (-1, 0) when the
// edge's midpoint is not visible.
std::array<std::pair<int, double>, 4> TopEdgeCover(const DemoRun& d, int object) {
  std::array<std::pair<int, double>, 4> out;
  const auto edges = testing::TopEdgesInCam(d.scene, object);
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

// Every visible top edge of a box is covered along at least 70% by one contour, and that
// contour lies on the box. The camera looks down on the box, so at least three are visible.
void ExpectTopEdgesCovered(const DemoRun& d, int object) {
  ASSERT_TRUE(IsBox(d, object));
  const auto cover = TopEdgeCover(d, object);
  const auto edges = testing::TopEdgesInCam(d.scene, object);
  int visible = 0;
  for (int k = 0; k < 4; ++k) {
    if (!testing::MidpointVisible(edges[k], d.frame)) continue;
    ++visible;
    // Along the edge, one character per visible sample: '#' the best contour, 'c' another.
    const std::string map = testing::CoverMap(
        d.result.contours, testing::VisibleSamples(edges[k], d.frame, kEndMargin, 0.001),
        kCoverTolerance, cover[k].first);
    std::printf("%s top edge %d: contour %d covers %.0f%%  %s\n",
                d.scene.objects[object].name.c_str(), k, cover[k].first, cover[k].second * 100,
                map.c_str());
    EXPECT_GE(cover[k].second, kMinCover)
        << d.scene.objects[object].name << " top edge " << k << ": best contour " << cover[k].first
        << " covers " << cover[k].second * 100 << "%";
    if (cover[k].first >= 0) {
      EXPECT_EQ(d.contour_object[cover[k].first], object)
          << "the covering contour of top edge " << k << " is not on "
          << d.scene.objects[object].name;
    }
  }
  EXPECT_GE(visible, 3) << "the camera looks down on " << d.scene.objects[object].name;
}

// Issue 13: in the two-object scenes each box gets top-edge contours of its own, not only the
// table's: at least two of its visible top edges are each covered along a third or more by one
// contour that lies on the box. (The full requirement, 70% of every visible top edge, is
// ExpectTopEdgesCovered.)
constexpr double kMinOwnCover = 1.0 / 3.0;
void ExpectOwnTopEdgeContours(const DemoRun& d, int object) {
  ASSERT_TRUE(IsBox(d, object));
  const auto cover = TopEdgeCover(d, object);
  int own = 0;
  for (int k = 0; k < 4; ++k) {
    if (cover[k].first < 0) continue;
    const bool on_box = d.contour_object[cover[k].first] == object;
    std::printf("%s top edge %d: contour %d (%s) covers %.0f%%\n",
                d.scene.objects[object].name.c_str(), k, cover[k].first,
                on_box ? "on the box" : "not on the box", cover[k].second * 100);
    own += on_box && cover[k].second >= kMinOwnCover;
  }
  EXPECT_GE(own, 2) << d.scene.objects[object].name << ": " << own
                    << " top edges covered along a third by one of its own contours";
}

// Both pairs of opposite top edges (where both edges are visible): their covering contours are
// coplanar within RelationOptions::max_coplanarity_angle, their facing sides co-coloured within
// max_colour_distance, and the pair is among the contour pairs as a grasp seed (not on_table).
void ExpectOppositeTopEdgesPaired(const DemoRun& d, int object) {
  ASSERT_TRUE(IsBox(d, object));
  const RelationOptions options;
  const auto cover = TopEdgeCover(d, object);
  const auto edges = testing::TopEdgesInCam(d.scene, object);
  const std::string name = d.scene.objects[object].name;
  int checked = 0;
  for (int k = 0; k < 2; ++k) {
    if (!testing::MidpointVisible(edges[k], d.frame) ||
        !testing::MidpointVisible(edges[k + 2], d.frame)) {
      continue;
    }
    ++checked;
    const int a = cover[k].first, b = cover[k + 2].first;
    SCOPED_TRACE(name + " top edges " + std::to_string(k) + " and " + std::to_string(k + 2));
    if (a < 0 || b < 0 || a == b) {
      ADD_FAILURE() << "no two distinct covering contours (" << a << ", " << b << ")";
      continue;
    }
    const ContourRelation r =
        EvaluatePair(d.result.contours[a], d.result.contours[b], d.frame.rig, options);
    std::printf(
        "%s top edges %d and %d: contours %d and %d, %s, coplanarity %.1f deg, facing "
        "colours Delta E %.1f\n",
        name.c_str(), k, k + 2, a, b, r.degenerate ? "degenerate" : "not degenerate",
        r.coplanarity_angle * kRadToDeg, r.colour_distance);
    EXPECT_FALSE(r.degenerate);
    EXPECT_LE(r.coplanarity_angle * kRadToDeg, options.max_coplanarity_angle);
    EXPECT_LE(r.colour_distance, options.max_colour_distance);
    bool seed = false;
    for (const ContourPair& p : d.result.contour_pairs) {
      if ((p.a.value == a && p.b.value == b) || (p.a.value == b && p.b.value == a)) {
        seed = !p.on_table;
      }
    }
    EXPECT_TRUE(seed) << "contours " << a << " and " << b << " are not a grasp seed";
  }
  EXPECT_GE(checked, 1) << "no pair of opposite top edges of " << name << " is visible";
}

// A pair of an object contour and a table contour (by ground-truth ids) may exist
// geometrically (a table line and a box edge in one plane) but must be marked on_table: never a
// grasp seed.
void ExpectObjectAndTableNotPairedAsSeeds(const DemoRun& d) {
  int mixed = 0;
  for (const ContourPair& p : d.result.contour_pairs) {
    const int oa = d.contour_object[p.a.value], ob = d.contour_object[p.b.value];
    if ((oa >= 0) != (ob >= 0)) {
      ++mixed;
      EXPECT_TRUE(p.on_table) << "object contour paired with a table contour: " << p;
    }
  }
  std::printf("%d pairs of an object and a table contour\n", mixed);
}

// Every pair of two contours of one object that stand clear of the table (every point at least
// 2 x RelationOptions::table_distance above the true table plane) is a grasp seed: on_table is
// false. Every box has at least one seed pair of its own contours.
void ExpectObjectPairsAreSeeds(const DemoRun& d) {
  const double clearance = 2 * RelationOptions{}.table_distance;
  const Eigen::Vector4d table = *d.frame.rig.table_plane_in_cam;
  auto clear = [&](const Contour& c) {
    return std::all_of(c.points.begin(), c.points.end(), [&](const Eigen::Vector3d& p) {
      return table.head<3>().dot(p) + table.w() >= clearance;
    });
  };
  std::vector<int> seeds(d.scene.objects.size(), 0), clear_pairs(d.scene.objects.size(), 0);
  for (const ContourPair& p : d.result.contour_pairs) {
    const int oa = d.contour_object[p.a.value], ob = d.contour_object[p.b.value];
    if (oa < 0 || oa != ob) continue;
    seeds[oa] += !p.on_table;
    if (!clear(d.result.contours[p.a.value]) || !clear(d.result.contours[p.b.value])) continue;
    ++clear_pairs[oa];
    EXPECT_FALSE(p.on_table) << "a pair of two contours of " << d.scene.objects[oa].name
                             << " above the table is flagged on the table: " << p;
  }
  for (size_t o = 0; o < d.scene.objects.size(); ++o) {
    std::printf("%s: %d pairs of its own contours clear of the table, %d seed pairs\n",
                d.scene.objects[o].name.c_str(), clear_pairs[o], seeds[o]);
    if (IsBox(d, static_cast<int>(o))) {
      EXPECT_GE(seeds[o], 1) << d.scene.objects[o].name << " has no seed pair of its own contours";
    }
  }
}

// The top rim of a cylinder is covered along at least 70% of its visible part by one contour
// of the cylinder.
void ExpectRimCovered(const DemoRun& d, int object) {
  ASSERT_EQ(d.scene.objects[object].shape.kind, Shape::Kind::kCylinder);
  const auto samples = testing::VisibleRimSamples(d.scene, object, d.frame);
  ASSERT_GE(samples.size(), 20u);
  const auto [contour, fraction] = testing::BestCover(d.result.contours, samples, kCoverTolerance);
  std::printf("%s rim: contour %d covers %.0f%% of %zu visible samples\n",
              d.scene.objects[object].name.c_str(), contour, fraction * 100, samples.size());
  EXPECT_GE(fraction, kMinCover);
  if (contour >= 0) {
    EXPECT_EQ(d.contour_object[contour], object);
  }
}

#define ECVGRASP_DEMO_FIXTURE(Fixture, file)               \
  class Fixture : public ::testing::Test {                 \
   protected:                                              \
    static void SetUpTestSuite() { run_ = RunDemo(file); } \
    static void TearDownTestSuite() { delete run_; }       \
    static DemoRun* run_;                                  \
  };                                                       \
  DemoRun* Fixture::run_ = nullptr

ECVGRASP_DEMO_FIXTURE(DemoStanding, "single_standing.json");
ECVGRASP_DEMO_FIXTURE(DemoLying, "single_lying.json");
ECVGRASP_DEMO_FIXTURE(DemoDoubleApart, "double_apart.json");        // can 0, tea box 1
ECVGRASP_DEMO_FIXTURE(DemoDoubleTouching, "double_touching.json");  // saltbox 0, tea box 1

TEST_F(DemoStanding, SegmentDepthMedianErrorAtMost2mm) { ExpectDepthMedianAtMost2mm(*run_); }
TEST_F(DemoStanding, TopEdgesOfTheBoxAreCoveredByContours) { ExpectTopEdgesCovered(*run_, 0); }
TEST_F(DemoStanding, OppositeTopEdgesAreCoplanarAndCocoloured) {
  ExpectOppositeTopEdgesPaired(*run_, 0);
}
TEST_F(DemoStanding, BoxAndTableContoursAreNotPairedAsGraspSeeds) {
  ExpectObjectAndTableNotPairedAsSeeds(*run_);
}
TEST_F(DemoStanding, PairsOfTheBoxsContoursAreSeedsNotOnTable) { ExpectObjectPairsAreSeeds(*run_); }

// Every bridge segment is where the renderer's depth has a surface (within 3 mm), but for a
// tenth of them; and at least 20 bridges.
void ExpectBridgesOnTheTrueSurfaces(const DemoRun& d) {
  int bridges = 0, off = 0;
  for (const LineSegment3D& s : d.result.segments) {
    if (s.left_index >= 0) continue;
    ++bridges;
    off += testing::NearestSurfaceDepthError(d.frame.gt.depth, s.position_left.x(),
                                             s.position_left.y(), s.position.z(), 1) > 0.003;
  }
  std::printf("%d bridge segments, %d more than 3 mm off the true depth\n", bridges, off);
  EXPECT_GE(bridges, 20);
  EXPECT_LE(off, bridges / 10);
}

// Issue 11 item 3, bridges across print (core/edges/contour_bridges.h, on by default): they lie
// on the true surfaces.
TEST_F(DemoStanding, BridgeSegmentsLieOnTheTrueSurfaces) { ExpectBridgesOnTheTrueSurfaces(*run_); }
TEST_F(DemoLying, BridgeSegmentsLieOnTheTrueSurfaces) { ExpectBridgesOnTheTrueSurfaces(*run_); }

TEST_F(DemoLying, SegmentDepthMedianErrorAtMost2mm) { ExpectDepthMedianAtMost2mm(*run_); }
TEST_F(DemoLying, TopEdgesOfTheBoxAreCoveredByContours) { ExpectTopEdgesCovered(*run_, 0); }
TEST_F(DemoLying, OppositeTopEdgesAreCoplanarAndCocoloured) {
  ExpectOppositeTopEdgesPaired(*run_, 0);
}
TEST_F(DemoLying, BoxAndTableContoursAreNotPairedAsGraspSeeds) {
  ExpectObjectAndTableNotPairedAsSeeds(*run_);
}
TEST_F(DemoLying, PairsOfTheBoxsContoursAreSeedsNotOnTable) { ExpectObjectPairsAreSeeds(*run_); }

TEST_F(DemoDoubleApart, SegmentDepthMedianErrorAtMost2mm) { ExpectDepthMedianAtMost2mm(*run_); }
TEST_F(DemoDoubleApart, CanRimIsCoveredByOneOfItsContours) { ExpectRimCovered(*run_, 0); }
TEST_F(DemoDoubleApart, TeaBoxTopEdgesAreCoveredByItsOwnContours) {
  ExpectTopEdgesCovered(*run_, 1);
}
TEST_F(DemoDoubleApart, TeaBoxOppositeTopEdgesAreCoplanarAndCocoloured) {
  ExpectOppositeTopEdgesPaired(*run_, 1);
}
TEST_F(DemoDoubleApart, ObjectAndTableContoursAreNotPairedAsGraspSeeds) {
  ExpectObjectAndTableNotPairedAsSeeds(*run_);
}
TEST_F(DemoDoubleApart, EveryBoxHasASeedPairOfItsOwnContours) { ExpectObjectPairsAreSeeds(*run_); }
TEST_F(DemoDoubleApart, TeaBoxHasTopEdgeContoursOfItsOwn) { ExpectOwnTopEdgeContours(*run_, 1); }

TEST_F(DemoDoubleTouching, SegmentDepthMedianErrorAtMost2mm) { ExpectDepthMedianAtMost2mm(*run_); }
TEST_F(DemoDoubleTouching, SaltboxTopEdgesAreCoveredByItsOwnContours) {
  ExpectTopEdgesCovered(*run_, 0);
}
TEST_F(DemoDoubleTouching, TeaBoxTopEdgesAreCoveredByItsOwnContours) {
  ExpectTopEdgesCovered(*run_, 1);
}
TEST_F(DemoDoubleTouching, SaltboxOppositeTopEdgesAreCoplanarAndCocoloured) {
  ExpectOppositeTopEdgesPaired(*run_, 0);
}
TEST_F(DemoDoubleTouching, TeaBoxOppositeTopEdgesAreCoplanarAndCocoloured) {
  ExpectOppositeTopEdgesPaired(*run_, 1);
}
TEST_F(DemoDoubleTouching, ObjectAndTableContoursAreNotPairedAsGraspSeeds) {
  ExpectObjectAndTableNotPairedAsSeeds(*run_);
}
TEST_F(DemoDoubleTouching, EveryBoxHasASeedPairOfItsOwnContours) {
  ExpectObjectPairsAreSeeds(*run_);
}
TEST_F(DemoDoubleTouching, EveryBoxHasTopEdgeContoursOfItsOwn) {
  ExpectOwnTopEdgeContours(*run_, 0);
  ExpectOwnTopEdgeContours(*run_, 1);
}

}  // namespace
}  // namespace ecvgrasp
