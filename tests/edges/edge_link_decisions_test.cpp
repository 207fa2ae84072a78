// SPDX-License-Identifier: MIT
// The edge branch's link records (issue 14 item 6) against the hierarchy they describe, counted
// from the JSON files alone (hierarchy.json's segments3d, contours and contour_pairs;
// edge_links.json): the counts per fate add up to the links considered, which are every segment
// pair within reach and every pair of contours; the kept links are the contours' consecutive
// segments and the kept contour pairs are the hierarchy's; every cut exceeds the threshold of
// its test and every link that passed meets all of them (a contour pair seen through, with
// enough off-plane contour points between its contours, is not the hierarchy's).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/edges/edge_branch.h"
#include "core/scene/scene_loader.h"
#include "render/embree/stereo_renderer.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

struct EdgeRun {
  EdgeBranchOptions options;
  EdgeBranchResult result;
  nlohmann::json hierarchy, links;
};

std::vector<std::vector<double>> Rows(const nlohmann::json& kind) {
  std::vector<std::vector<double>> out;
  for (const auto& r : kind["rows"]) {
    std::istringstream in(r.get<std::string>());
    std::vector<double> v;
    double x;
    while (in >> x) v.push_back(x);
    out.push_back(v);
  }
  return out;
}

Eigen::Vector3d Vec(const nlohmann::json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

class EdgeLinks : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    run_ = new EdgeRun;
    const Scene scene = LoadScene(testing::ScenesDir() / "demo" / "double_touching.json");
    RenderOptions render;
    render.samples_per_pixel = 1;
    frame_ = new StereoFrame(RenderStereo(scene, render));
    run_->result = RunEdgeBranch(*frame_, run_->options);
    run_->hierarchy = EdgeHierarchyToJson(run_->result);
    run_->links = EdgeLinkDecisionsToJson(run_->result.links);
  }
  static void TearDownTestSuite() {
    delete run_;
    delete frame_;
  }
  static EdgeRun* run_;
  static StereoFrame* frame_;
};
EdgeRun* EdgeLinks::run_ = nullptr;
StereoFrame* EdgeLinks::frame_ = nullptr;

TEST_F(EdgeLinks, SegmentLinkCountsAddUpToEveryPairWithinReachAndKeptOnesAreTheContours) {
  const nlohmann::json& h = run_->hierarchy;
  const nlohmann::json& l = run_->links["contour_links"];
  const ContourOptions& o = run_->options.contours;
  const auto& segs = h["segments3d"];
  // Independently: every pair of segments within max(max_link_distance, max_gap_distance) times
  // the longer one's length, widened in quadrature by noise_sigmas of their depth sigmas.
  const double reach = std::max(o.max_link_distance, o.max_gap_distance);
  std::set<std::pair<int, int>> within;
  for (size_t i = 0; i < segs.size(); ++i) {
    for (size_t j = i + 1; j < segs.size(); ++j) {
      const double len = std::max(segs[i]["length"].get<double>(), segs[j]["length"].get<double>());
      const double noise = o.noise_sigmas * std::hypot(segs[i]["depth_sigma"].get<double>(),
                                                       segs[j]["depth_sigma"].get<double>());
      if ((Vec(segs[i]["position"]) - Vec(segs[j]["position"])).norm() <=
          std::hypot(reach * len, noise)) {
        within.insert({static_cast<int>(i), static_cast<int>(j)});
      }
    }
  }
  const auto rows = Rows(l);
  ASSERT_GT(rows.size(), 1000u);
  EXPECT_EQ(l["counts"]["considered"].get<long>(), static_cast<long>(rows.size()));
  long sum = 0;
  for (const auto& [fate, n] : l["counts"].items()) {
    if (fate != "considered") sum += n.get<long>();
  }
  EXPECT_EQ(sum, static_cast<long>(rows.size()));
  std::set<std::pair<int, int>> recorded;
  for (const auto& r : rows) recorded.insert({static_cast<int>(r[0]), static_cast<int>(r[1])});
  EXPECT_EQ(recorded.size(), rows.size()) << "a pair recorded twice";
  EXPECT_EQ(recorded, within);
  // Kept: exactly the consecutive segments of the hierarchy's contours.
  std::set<std::pair<int, int>> consecutive;
  for (const auto& c : h["contours"]) {
    const auto& s = c["segments"];
    for (size_t k = 1; k < s.size(); ++k) {
      consecutive.insert(std::minmax(s[k - 1].get<int>(), s[k].get<int>()));
    }
  }
  const auto fates = l["fates"];
  std::set<std::pair<int, int>> kept;
  std::map<std::string, long> per_fate;
  const auto& t = l["thresholds"];
  for (const auto& r : rows) {
    const std::string fate = fates[static_cast<int>(r[2])];
    ++per_fate[fate];
    if (fate == "kept") kept.insert({static_cast<int>(r[0]), static_cast<int>(r[1])});
    const bool gap = r[3] > 0.5;
    const double distance = r[4], angle = r[5], turn = r[6], colour = r[7];
    // Values are rounded to 0.01 in the file.
    const double angle_limit =
        (gap ? t["gap"]["angle"]["value"] : t["angle"]["value"]).get<double>();
    const double turn_limit =
        (gap ? t["gap"]["angle"]["value"] : t["direction change"]["value"]).get<double>();
    if (fate == "kept" || fate == "short chain" || fate == "end taken") {
      EXPECT_LE(angle, angle_limit + 0.01);
      EXPECT_LE(turn, turn_limit + 0.01);
      EXPECT_LE(colour, t["colour"]["value"].get<double>() + 0.01);
      EXPECT_LE(distance, t["gap"]["distance"]["value"].get<double>() + 0.01);
    } else if (fate == "angle") {
      EXPECT_FALSE(gap);
      EXPECT_GT(angle, angle_limit - 0.01);
    } else if (fate == "direction change") {
      EXPECT_FALSE(gap);
      EXPECT_GT(turn, turn_limit - 0.01);
    } else if (fate == "distance") {
      EXPECT_TRUE(gap);
      EXPECT_GT(distance, t["distance"]["value"].get<double>() - 0.01);
      EXPECT_GT(std::max(angle, turn), angle_limit - 0.01);
    } else if (fate == "colour") {
      EXPECT_GT(colour, t["colour"]["value"].get<double>() - 0.01);
    }
  }
  EXPECT_EQ(kept, consecutive);
  for (const auto& [fate, n] : per_fate) {
    EXPECT_EQ(l["counts"][fate].get<long>(), n) << fate;
    std::printf("contour links: %s %ld\n", fate.c_str(), n);
  }
  std::printf("contour links considered: %zu\n", rows.size());
}

TEST_F(EdgeLinks, ContourPairCountsAddUpToEveryPairOfContoursAndKeptOnesAreTheHierarchys) {
  const nlohmann::json& h = run_->hierarchy;
  const nlohmann::json& p = run_->links["contour_pairs"];
  const long n = static_cast<long>(h["contours"].size());
  ASSERT_GT(n, 10);
  const auto rows = Rows(p);
  EXPECT_EQ(static_cast<long>(rows.size()), n * (n - 1) / 2);
  long sum = 0;
  for (const auto& [fate, c] : p["counts"].items()) {
    if (fate != "considered") sum += c.get<long>();
  }
  EXPECT_EQ(sum, p["counts"]["considered"].get<long>());
  EXPECT_EQ(sum, static_cast<long>(rows.size()));
  std::map<std::pair<int, int>, nlohmann::json> pairs;
  for (const auto& q : h["contour_pairs"]) pairs[{q["a"].get<int>(), q["b"].get<int>()}] = q;
  const auto& t = p["thresholds"];
  const double max_coplanarity = t["coplanarity angle"]["value"].get<double>();
  const double max_colour = t["colour"]["value"].get<double>();
  const RelationOptions& ro = run_->options.relations;
  const double min_between = t["off-plane between"]["value"].get<double>();
  EXPECT_EQ(min_between, ro.between_min_points);
  long kept = 0, seen_through = 0;
  for (const auto& r : rows) {
    const std::string fate = p["fates"][static_cast<int>(r[2])];
    const std::pair<int, int> key{static_cast<int>(r[0]), static_cast<int>(r[1])};
    // The centres' distance, independently from hierarchy.json.
    const double d =
        (Vec(h["contours"][key.first]["centre"]) - Vec(h["contours"][key.second]["centre"])).norm();
    EXPECT_NEAR(r[3], d * 1000, 0.006);
    if (fate == "kept") {
      ++kept;
      ASSERT_TRUE(pairs.count(key)) << key.first << " " << key.second;
      EXPECT_NEAR(r[5], pairs[key]["coplanarity_angle_deg"].get<double>(), 0.006);
      EXPECT_NEAR(r[6], pairs[key]["colour_distance"].get<double>(), 0.006);
      EXPECT_LE(r[5], max_coplanarity + 0.01);
      EXPECT_LE(r[6], max_colour + 0.01);
    } else {
      EXPECT_FALSE(pairs.count(key)) << key.first << " " << key.second << " " << fate;
    }
    if (fate == "distance") {
      EXPECT_EQ(r.size(), 4u);
      EXPECT_TRUE(d < ro.min_distance || d > ro.max_distance);
    } else if (fate == "collinear") {
      EXPECT_EQ(r.size(), 5u);
      EXPECT_LT(r[4], ro.min_joining_angle + 0.01);
    } else if (fate == "coplanarity angle") {
      EXPECT_GT(r[5], max_coplanarity - 0.01);
    } else if (fate == "colour") {
      EXPECT_LE(r[5], max_coplanarity + 0.01);
      EXPECT_GT(r[6], max_colour - 0.01);
    } else if (fate == "off-plane between") {
      // Coplanar and co-coloured, but enough points of other contours seen between the two lie
      // off their common plane.
      ++seen_through;
      ASSERT_EQ(r.size(), 9u);
      EXPECT_LE(r[5], max_coplanarity + 0.01);
      EXPECT_LE(r[6], max_colour + 0.01);
      EXPECT_LE(r[8], r[7]);
      EXPECT_GE(r[8], min_between);
    }
    if (fate == "kept" && r.size() > 7) {
      // Tested for what lies between it (not on the table): too few points off its plane.
      ASSERT_EQ(r.size(), 9u);
      EXPECT_LT(r[8], min_between);
      EXPECT_FALSE(pairs[key]["on_table"].get<bool>());
    }
    if (fate == "kept" && r.size() == 7u) {
      EXPECT_TRUE(pairs[key]["on_table"].get<bool>());
    }
  }
  EXPECT_EQ(kept, static_cast<long>(h["contour_pairs"].size()));
  EXPECT_EQ(seen_through, p["counts"].value("off-plane between", 0L));
  std::printf("contour pairs considered: %zu, counts %s\n", rows.size(),
              p["counts"].dump().c_str());
  std::printf("edge_links.json: %zu bytes\n", run_->links.dump().size());
}

TEST_F(EdgeLinks, RecordingChangesNothingAndIsOffOnRequest) {
  EdgeBranchOptions off = run_->options;
  off.edge_links.record = false;
  const EdgeBranchResult r = RunEdgeBranch(*frame_, off);
  EXPECT_FALSE(r.links.recorded);
  EXPECT_TRUE(r.links.contour_links.empty());
  EXPECT_EQ(EdgeHierarchyToJson(r), run_->hierarchy);
}

}  // namespace
}  // namespace ecvgrasp
