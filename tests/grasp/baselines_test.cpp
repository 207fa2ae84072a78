// SPDX-License-Identifier: MIT
// The baselines on synthetic point clouds of boxes on a table (the world frame z = 0, normal
// +z, taken as the cloud's frame): antipodal pairs really antipodal within the friction cone and
// within the hand's span, top-down grasps straight down over the object's footprint, both
// seeded (the same seed the same grasps, another seed others); and the cloud from a disparity.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/grasp/antipodal.h"
#include "core/grasp/point_cloud.h"
#include "core/grasp/predicates.h"
#include "core/grasp/top_down.h"

namespace ecvgrasp {
namespace {

using Eigen::Vector3d;

// The five faces of a box (not its bottom, which rests on the table) sampled every `step` m,
// outward normals, heights above the table z = 0.
void AddBox(std::vector<CloudPoint>& pts, const Vector3d& centre_xy, const Vector3d& size,
            double step = 0.004) {
  const Vector3d lo(centre_xy.x() - size.x() / 2, centre_xy.y() - size.y() / 2, 0);
  const Vector3d hi = lo + size;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      if (axis == 2 && side == 0) continue;  // the bottom
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const int nu = static_cast<int>(size[u] / step), nv = static_cast<int>(size[v] / step);
      for (int i = 0; i <= nu; ++i) {
        for (int j = 0; j <= nv; ++j) {
          Vector3d p;
          p[axis] = side ? hi[axis] : lo[axis];
          p[u] = lo[u] + size[u] * i / nu;
          p[v] = lo[v] + size[v] * j / nv;
          if (p.z() < 0.005) continue;  // on the table
          Vector3d n = Vector3d::Zero();
          n[axis] = side ? 1 : -1;
          pts.push_back({p, n, p.z()});
        }
      }
    }
  }
}

ObjectCloud OnTable(std::vector<CloudPoint> pts) {
  ObjectCloud c;
  c.points = std::move(pts);
  c.has_table = true;
  c.table_plane = Eigen::Vector4d(0, 0, 1, 0);
  return c;
}

struct Context {
  HandModel hand = MakeSdh2();
  GraspOptions grasps;
  BaselineHand Hand() const { return {&hand, &grasps, nullptr}; }
};

TEST(AntipodalBaseline, PairsAreAntipodalWithinTheConeAndTheSpan) {
  std::vector<CloudPoint> pts;
  AddBox(pts, Vector3d(0, 0, 0), Vector3d(0.06, 0.04, 0.10));
  const ObjectCloud cloud = OnTable(pts);
  const Context ctx;
  AntipodalOptions o;
  o.candidates = 25;
  const BaselineGrasps set = SampleAntipodalGrasps(cloud, ctx.Hand(), o);
  EXPECT_EQ(set.label, "antipodal");
  EXPECT_EQ(set.counts.generated, 25);  // a fixed number of candidates
  ASSERT_EQ(set.grasps.size(), 25u);    // no visual scene: nothing discarded
  const double beta = FrictionHalfAngle(ctx.grasps.mu);
  int reachable = 0;
  for (const GraspRecord& g : set.grasps) {
    SCOPED_TRACE(g.id);
    EXPECT_EQ(g.type, "antipodal");
    EXPECT_EQ(g.fingers, 2);
    EXPECT_EQ(g.source.at("baseline"), "antipodal");
    ASSERT_EQ(g.contacts.size(), 2u);
    const Vector3d& a = g.contacts[0].point;
    const Vector3d& b = g.contacts[1].point;
    const Vector3d d = b - a;
    EXPECT_GE(d.norm(), ctx.grasps.min_span);
    EXPECT_LE(d.norm(), ctx.grasps.max_span);
    // The line between the contacts inside both friction cones (normals push inwards).
    EXPECT_LE(std::acos(g.contacts[0].normal.dot(d.normalized())), beta + 1e-9);
    EXPECT_LE(std::acos(g.contacts[1].normal.dot(-d.normalized())), beta + 1e-9);
    EXPECT_TRUE(PairNormalsOppose(a, g.contacts[0].normal, b, g.contacts[1].normal, beta));
    // The hand approaches perpendicular to the closing line.
    const Vector3d approach = g.frame_from_hand.linear().col(2);
    EXPECT_LT(std::abs(approach.dot(d.normalized())), 1e-6);
    reachable += g.reachable();
  }
  EXPECT_GT(reachable, 0);
}

TEST(AntipodalBaseline, SeededTheSameSeedTheSameGraspsAnotherSeedOthers) {
  std::vector<CloudPoint> pts;
  AddBox(pts, Vector3d(0, 0, 0), Vector3d(0.06, 0.04, 0.10));
  const ObjectCloud cloud = OnTable(pts);
  const Context ctx;
  AntipodalOptions o;
  o.candidates = 10;
  const auto json = [&](const AntipodalOptions& opt) {
    return GraspFileToJson(BaselinesToGraspFile({SampleAntipodalGrasps(cloud, ctx.Hand(), opt)}));
  };
  const nlohmann::json first = json(o);
  EXPECT_EQ(json(o), first);
  o.seed = 2;
  EXPECT_NE(json(o), first);
}

TEST(AntipodalBaseline, NoPairOnASinglePlaneAndNoneOnAnEmptyCloud) {
  // Only the top face: every normal is +z, no line between two of its points lies in a cone.
  std::vector<CloudPoint> pts;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j)
      pts.push_back({Vector3d(0.005 * i, 0.005 * j, 0.05), Vector3d::UnitZ(), 0.05});
  const Context ctx;
  AntipodalOptions o;
  o.max_draws = 200;
  const BaselineGrasps set = SampleAntipodalGrasps(OnTable(pts), ctx.Hand(), o);
  EXPECT_TRUE(set.grasps.empty());
  EXPECT_EQ(set.counts.draws, 200);
  EXPECT_EQ(set.counts.rejected, 200);
  EXPECT_FALSE(set.notes.empty());
  EXPECT_TRUE(SampleAntipodalGrasps(OnTable({}), ctx.Hand(), o).grasps.empty());
}

TEST(TopDownBaseline, GraspsComeStraightDownOverTheObjectsFootprint) {
  // Two boxes 30 cm apart: two objects, each grasped.
  std::vector<CloudPoint> pts;
  const Vector3d size(0.06, 0.04, 0.10);
  AddBox(pts, Vector3d(0.10, 0.05, 0), size);
  AddBox(pts, Vector3d(-0.20, 0.05, 0), size);
  const ObjectCloud cloud = OnTable(pts);
  const Context ctx;
  TopDownOptions o;
  o.candidates = 30;
  const BaselineGrasps set = SampleTopDownGrasps(cloud, ctx.Hand(), o);
  EXPECT_EQ(set.label, "top-down");
  EXPECT_EQ(set.counts.generated, 30);
  ASSERT_EQ(set.grasps.size(), 30u);
  std::set<int> objects;
  int reachable = 0;
  for (const GraspRecord& g : set.grasps) {
    SCOPED_TRACE(g.id);
    EXPECT_EQ(g.type, "top-down");
    EXPECT_EQ(g.source.at("baseline"), "top-down");
    // Straight down: hand +z is minus the table normal.
    EXPECT_LT((g.frame_from_hand.linear().col(2) - Vector3d(0, 0, -1)).norm(), 1e-9);
    ASSERT_EQ(g.contacts.size(), 2u);
    const int k = g.source.at("object").get<int>();
    objects.insert(k);
    const Vector3d centre = k == 0 ? Vector3d(0.10, 0.05, 0) : Vector3d(-0.20, 0.05, 0);
    for (const GraspRecordContact& c : g.contacts) {
      // On the object's outline where the closing line leaves it (within the band of points
      // that give the contacts), closing horizontally, grasp_depth below its top.
      EXPECT_LE(std::abs(c.point.x() - centre.x()), size.x() / 2 + o.band_half_width);
      EXPECT_LE(std::abs(c.point.y() - centre.y()), size.y() / 2 + o.band_half_width);
      EXPECT_NEAR(c.point.z(), size.z() - o.grasp_depth, 1e-9);
      EXPECT_NEAR(c.normal.z(), 0, 1e-9);
    }
    // The hand centred over the footprint (sampled in cells of half cluster_cell: at most a
    // cell's diagonal off it).
    const double cell_diagonal = o.cluster_cell / 2 * std::sqrt(2.0);
    const Vector3d mid = (g.contacts[0].point + g.contacts[1].point) / 2;
    EXPECT_LE(std::abs(mid.x() - centre.x()), size.x() / 2 + cell_diagonal);
    EXPECT_LE(std::abs(mid.y() - centre.y()), size.y() / 2 + cell_diagonal);
    if (g.reachable()) {
      ++reachable;
      EXPECT_GT(g.frame_from_hand.translation().z(), size.z());  // the palm above the box
    }
  }
  EXPECT_EQ(objects, (std::set<int>{0, 1}));
  EXPECT_GT(reachable, 0);
}

TEST(TopDownBaseline, SeededAndNothingWithoutATable) {
  std::vector<CloudPoint> pts;
  AddBox(pts, Vector3d(0, 0, 0), Vector3d(0.06, 0.04, 0.10));
  const Context ctx;
  TopDownOptions o;
  o.candidates = 10;
  const auto json = [&](const TopDownOptions& opt) {
    return GraspFileToJson(
        BaselinesToGraspFile({SampleTopDownGrasps(OnTable(pts), ctx.Hand(), opt)}));
  };
  const nlohmann::json first = json(o);
  EXPECT_EQ(json(o), first);
  o.seed = 7;
  EXPECT_NE(json(o), first);
  ObjectCloud no_table = OnTable(pts);
  no_table.has_table = false;
  const BaselineGrasps none = SampleTopDownGrasps(no_table, ctx.Hand(), o);
  EXPECT_TRUE(none.grasps.empty());
  EXPECT_FALSE(none.notes.empty());
}

TEST(TopDownBaseline, ClustersAreTheSeparateObjectsLargestFirst) {
  std::vector<CloudPoint> pts;
  AddBox(pts, Vector3d(0, 0, 0), Vector3d(0.04, 0.04, 0.04));
  AddBox(pts, Vector3d(0.2, 0, 0), Vector3d(0.06, 0.06, 0.10));
  const auto clusters = internal::ClusterPoints(pts, 0.01, 10);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].size() + clusters[1].size(), pts.size());
  EXPECT_GT(clusters[0].size(), clusters[1].size());
  EXPECT_GT(pts[clusters[0][0]].position.x(), 0.1);  // the larger box
}

TEST(ObjectCloud, APlaneFacingTheCameraHasNormalsTowardsItAndIsGoneAsTheTable) {
  StereoRig rig;
  rig.camera.width = 160;
  rig.camera.height = 120;
  rig.camera.fx = rig.camera.fy = 140;
  rig.camera.cx = 80;
  rig.camera.cy = 60;
  const double z = 0.8;
  cv::Mat disparity(120, 160, CV_32FC1, cv::Scalar(rig.DisparityFromDepth(z)));
  disparity.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
  PointCloudOptions o;
  o.pixel_step = 2;  // 11 mm between points at 0.8 m
  o.normal_radius = 0.05;
  const ObjectCloud all = MakeObjectCloud(disparity, rig, nullptr, o);
  EXPECT_FALSE(all.has_table);
  EXPECT_EQ(all.valid_pixels, 80 * 60 - 1);
  ASSERT_GT(all.points.size(), 4000u);
  for (const CloudPoint& p : all.points) {
    EXPECT_NEAR(p.position.z(), z, 1e-6);
    EXPECT_GT(-p.normal.z(), 0.999);
  }
  TablePlane table;
  table.source = TablePlane::Source::kCalibration;
  table.plane_in_cam = Eigen::Vector4d(0, 0, -1, z);  // n towards the camera
  EXPECT_TRUE(MakeObjectCloud(disparity, rig, &table, o).points.empty());
}

}  // namespace
}  // namespace ecvgrasp
