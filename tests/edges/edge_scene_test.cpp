// SPDX-License-Identifier: MIT
// The edge branch on a rendered scene, against the renderer's ground truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "core/edges/edge_branch.h"
#include "core/io/stereo_frame.h"
#include "core/scene/scene_loader.h"
#include "render/embree/stereo_renderer.h"
#include "render/overlay/draw_util.h"
#include "render/overlay/edge_layers.h"
#include "tests/edges/edge_gt.h"
#include "tests/edges/edge_test_scene.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

constexpr double kPi = 3.14159265358979323846;

using testing::ContourObject;
using testing::Edge3D;
using testing::HasPair;
using testing::Median;
using testing::NearestSurfaceDepthError;

double DistanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

class EdgeScene : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new Scene(testing::EdgeTestScene());
    frame_ = new StereoFrame(RenderStereo(*scene_, RenderOptions{}));
    result_ = new EdgeBranchResult(RunEdgeBranch(*frame_, EdgeBranchOptions{}));
    // What was produced, for inspection when a test fails.
    const std::filesystem::path dir = std::filesystem::current_path() / "scratch" / "EdgeScene";
    std::filesystem::create_directories(dir);
    WriteStereoFrame(dir, *frame_);
    for (const ReportLayer& layer : DrawEdgeLayers(*frame_, *result_)) {
      cv::imwrite((dir / (layer.id + ".png")).string(), layer.image);
    }
  }
  static void TearDownTestSuite() {
    delete result_;
    delete frame_;
    delete scene_;
  }

  static std::array<Edge3D, 4> TopEdgesInCam(int object) {
    return testing::TopEdgesInCam(*scene_, object);
  }
  static std::vector<Eigen::Vector3d> VisibleSamples(const Edge3D& e) {
    return testing::VisibleSamples(e, *frame_);
  }
  static std::pair<int, double> BestCover(const std::vector<Eigen::Vector3d>& samples, double tol) {
    return testing::BestCover(result_->contours, samples, tol);
  }

  static Scene* scene_;
  static StereoFrame* frame_;
  static EdgeBranchResult* result_;
};

Scene* EdgeScene::scene_ = nullptr;
StereoFrame* EdgeScene::frame_ = nullptr;
EdgeBranchResult* EdgeScene::result_ = nullptr;

TEST_F(EdgeScene, SegmentDepthMedianErrorAtMost2mm) {
  const cv::Mat& depth = frame_->gt.depth;
  std::vector<double> errors, smooth_errors;
  for (const LineSegment3D& s : result_->segments) {
    // The left primitive's position (a bridge segment's own position, contour_bridges.h).
    const Eigen::Vector2d& position = s.position_left;
    errors.push_back(
        NearestSurfaceDepthError(depth, position.x(), position.y(), s.position.z(), 1));
    // Where the surface is continuous around the primitive (creases, texture edges), the
    // bilinear ground truth at the sub-pixel position itself is a fair reference.
    const int x = static_cast<int>(std::floor(position.x()));
    const int y = static_cast<int>(std::floor(position.y()));
    double lo = 1e9, hi = 0;
    for (int dv = -1; dv <= 2; ++dv) {
      for (int du = -1; du <= 2; ++du) {
        const float d = depth.at<float>(std::clamp(y + dv, 0, depth.rows - 1),
                                        std::clamp(x + du, 0, depth.cols - 1));
        lo = std::min<double>(lo, d);
        hi = std::max<double>(hi, d);
      }
    }
    if (lo > 0 && hi - lo < 0.004) {
      const double fx = position.x() - x, fy = position.y() - y;
      const double z =
          (1 - fy) * ((1 - fx) * depth.at<float>(y, x) + fx * depth.at<float>(y, x + 1)) +
          fy * ((1 - fx) * depth.at<float>(y + 1, x) + fx * depth.at<float>(y + 1, x + 1));
      smooth_errors.push_back(std::abs(s.position.z() - z));
    }
  }
  ASSERT_GE(errors.size(), 150u) << "too few 3D segments";
  const double median = Median(errors);
  std::printf(
      "%zu segments, median depth error %.2f mm (3x3 nearest surface); %zu on continuous "
      "surfaces: median %.2f mm at the primitive's own position\n",
      errors.size(), median * 1000, smooth_errors.size(), Median(smooth_errors) * 1000);
  EXPECT_LE(Median(smooth_errors), 0.002);
  RecordProperty("median_depth_error_mm", std::to_string(median * 1000));
  EXPECT_LE(median, 0.002) << "median depth error " << median * 1000 << " mm over " << errors.size()
                           << " segments";
  // Gross errors (wrong matches) stay rare.
  const auto gross = std::count_if(errors.begin(), errors.end(), [](double e) { return e > 0.02; });
  EXPECT_LT(gross, static_cast<long>(errors.size() / 10)) << gross << " segments off by > 2 cm";
}

// Every top edge with at least 10 visible samples has at least 4 segments on it, 90% of them
// within 10 deg of the edge's direction; the camera sees at least six of the eight top edges.
TEST_F(EdgeScene, TopEdgeDirectionsWithin10Deg) {
  int checked = 0;
  for (int object = 0; object < 2; ++object) {
    for (const Edge3D& e : TopEdgesInCam(object)) {
      const Eigen::Vector3d dir = (e.b - e.a).normalized();
      std::vector<double> angles, stereo_angles;
      for (const LineSegment3D& s : result_->segments) {
        if (DistanceToSegment(s.position, e.a, e.b) > 0.003) continue;
        if (std::min((s.position - e.a).norm(), (s.position - e.b).norm()) < 0.01) continue;
        angles.push_back(std::acos(std::min(1.0, std::abs(s.direction.dot(dir)))) * 180 / kPi);
        stereo_angles.push_back(std::acos(std::min(1.0, std::abs(s.direction_stereo.dot(dir)))) *
                                180 / kPi);
      }
      if (!angles.empty()) {
        std::printf(
            "object %d top edge: %zu segments, median direction error %.1f deg "
            "(two-plane stereo direction alone: %.1f deg)\n",
            object, angles.size(), Median(angles), Median(stereo_angles));
      }
      if (VisibleSamples(e).size() < 10) continue;
      ++checked;
      ASSERT_GE(angles.size(), 4u) << "object " << object << ": too few segments on a top edge";
      const auto within =
          std::count_if(angles.begin(), angles.end(), [](double a) { return a < 10; });
      EXPECT_GE(within, static_cast<long>(0.9 * angles.size()))
          << "object " << object << ": median angle " << Median(angles) << " deg";
    }
  }
  EXPECT_GE(checked, 6) << "the scene should show most top edges";
}

TEST_F(EdgeScene, EveryVisibleTopEdgeCoveredByOneContour) {
  int checked = 0;
  for (int object = 0; object < 2; ++object) {
    for (const Edge3D& e : TopEdgesInCam(object)) {
      const auto samples = VisibleSamples(e);
      if (samples.size() < 10) continue;
      ++checked;
      const auto [contour, fraction] = BestCover(samples, 0.004);
      std::printf("object %d top edge: contour %d covers %.0f%% of %zu visible samples\n", object,
                  contour, fraction * 100, samples.size());
      EXPECT_GE(fraction, 0.7) << "object " << object << " top edge: best contour " << contour
                               << " covers " << fraction * 100 << "% of " << samples.size()
                               << " visible samples";
    }
  }
  EXPECT_GE(checked, 6) << "the scene should show most top edges";
}

TEST_F(EdgeScene, OppositeTopEdgesOfABoxAreCoplanarAndCocoloured) {
  const auto edges = TopEdgesInCam(0);
  std::array<int, 4> contour{};
  for (int k = 0; k < 4; ++k) {
    const auto [c, fraction] = BestCover(VisibleSamples(edges[k]), 0.004);
    contour[k] = fraction >= 0.5 ? c : -1;
  }
  int pairs_checked = 0;
  for (int k = 0; k < 2; ++k) {
    if (contour[k] < 0 || contour[k + 2] < 0 || contour[k] == contour[k + 2]) continue;
    ++pairs_checked;
    const Contour& a = result_->contours[contour[k]];
    const Contour& b = result_->contours[contour[k + 2]];
    EXPECT_EQ(ContourObject(a, *frame_), 0);
    EXPECT_EQ(ContourObject(b, *frame_), 0);
    const ContourRelation r = EvaluatePair(a, b, frame_->rig, RelationOptions{});
    std::printf("opposite top edges: coplanarity %.1f deg, facing colours Delta E %.1f\n",
                r.coplanarity_angle * 180 / kPi, r.colour_distance);
    EXPECT_TRUE(r.coplanar) << "angle " << r.coplanarity_angle * 180 / kPi << " deg";
    EXPECT_TRUE(r.cocoloured) << "colour distance " << r.colour_distance;
    EXPECT_TRUE(HasPair(result_->contour_pairs, a.id.value, b.id.value)) << a << "\n" << b;
    // The common plane is the box top: its normal is the world up direction.
    const Eigen::Vector3d up =
        scene_->rig.world_from_cam->inverse().linear() * Eigen::Vector3d::UnitZ();
    EXPECT_GT(std::abs(r.normal.dot(up)), std::cos(10 * kPi / 180));
  }
  EXPECT_GE(pairs_checked, 1);
}

// Box A (yellow top, 12 cm tall) and box B (blue top, 9 cm): a top edge of one and a top
// edge of the other are never a contour pair. Pairs the relation cannot judge (too close, too
// far, collinear) are not pairs by construction, so at least four pairs of covering contours
// must be ones the relation does judge, and each of those fails coplanarity (different heights)
// or co-colority (different colours) at the relation options' own thresholds.
TEST_F(EdgeScene, TopEdgesOfDifferentObjectsAreNotPaired) {
  const RelationOptions options;
  const auto edges_a = TopEdgesInCam(0), edges_b = TopEdgesInCam(1);
  int judged = 0;
  for (const Edge3D& ea : edges_a) {
    const auto [ca, fa] = BestCover(VisibleSamples(ea), 0.004);
    if (ca < 0 || fa < 0.5) continue;
    for (const Edge3D& eb : edges_b) {
      const auto [cb, fb] = BestCover(VisibleSamples(eb), 0.004);
      if (cb < 0 || fb < 0.5 || ca == cb) continue;
      const Contour& a = result_->contours[ca];
      const Contour& b = result_->contours[cb];
      ASSERT_EQ(ContourObject(a, *frame_), 0);
      ASSERT_EQ(ContourObject(b, *frame_), 1);
      EXPECT_FALSE(HasPair(result_->contour_pairs, a.id.value, b.id.value)) << a << "\n" << b;
      const ContourRelation r = EvaluatePair(a, b, frame_->rig, options);
      std::printf(
          "box A / box B top edges: %s, coplanarity %.1f deg, facing colours Delta E %.1f\n",
          r.degenerate ? "degenerate" : "judged", r.coplanarity_angle * 180 / kPi,
          r.colour_distance);
      if (r.degenerate) continue;
      ++judged;
      EXPECT_TRUE(r.coplanarity_angle * 180 / kPi > options.max_coplanarity_angle ||
                  r.colour_distance > options.max_colour_distance)
          << a << "\n"
          << b;
    }
  }
  EXPECT_GE(judged, 4);
}

TEST_F(EdgeScene, HierarchyJsonHasTheFourKeys) {
  const nlohmann::json j = EdgeHierarchyToJson(*result_);
  ASSERT_TRUE(j.contains("primitives2d"));
  EXPECT_EQ(j["primitives2d"]["left"].size(), result_->left.size());
  EXPECT_EQ(j["primitives2d"]["right"].size(), result_->right.size());
  // One row of numbers per primitive in the order of "columns", at single precision.
  const auto& columns = j["primitives2d"]["columns"];
  ASSERT_EQ(columns.size(), 18u);
  EXPECT_EQ(columns[0], "u");
  EXPECT_EQ(columns[8], "kind");
  EXPECT_EQ(columns[17], "right_b");
  ASSERT_FALSE(result_->right.empty());
  const EdgePrimitive2D& p = result_->right.back();
  const auto& row = j["primitives2d"]["right"].back();
  ASSERT_EQ(row.size(), columns.size());
  EXPECT_EQ(row[0].get<float>(), static_cast<float>(p.position.x()));
  EXPECT_EQ(row[1].get<float>(), static_cast<float>(p.position.y()));
  EXPECT_EQ(row[2].get<float>(), static_cast<float>(p.orientation));
  EXPECT_EQ(j["primitives2d"]["kinds"][row[8].get<int>()], ToString(p.kind));
  EXPECT_EQ(row[12].get<float>(), p.colour_middle.x());
  EXPECT_EQ(row[17].get<float>(), p.colour_right.z());
  EXPECT_EQ(j["segments3d"].size(), result_->segments.size());
  EXPECT_EQ(j["contours"].size(), result_->contours.size());
  EXPECT_EQ(j["contour_pairs"].size(), result_->contour_pairs.size());
  if (!result_->segments.empty()) {
    const auto& s = j["segments3d"][0];
    EXPECT_DOUBLE_EQ(s["position"][2].get<double>(), result_->segments[0].position.z());
  }
}

long CountOf(const ReportLayer& layer, const std::string& name) {
  for (const auto& [n, v] : layer.counts) {
    if (n == name) return v;
  }
  return -1;
}

TEST_F(EdgeScene, LayersDrawEveryFeatureWithCounts) {
  const std::vector<ReportLayer> layers = DrawEdgeLayers(*frame_, *result_);
  const std::vector<std::string> ids = {"edges-primitives-left", "edges-primitives-right",
                                        "edges-segments", "edges-contours", "edges-contour-pairs"};
  ASSERT_EQ(layers.size(), ids.size());
  const cv::Mat background = DimmedBackground(frame_->left);
  for (size_t k = 0; k < ids.size(); ++k) {
    const ReportLayer& l = layers[k];
    EXPECT_EQ(l.id, ids[k]);
    EXPECT_EQ(l.branch, "edges");
    EXPECT_FALSE(l.title.empty());
    EXPECT_FALSE(l.caption.empty());
    EXPECT_FALSE(l.counts.empty());
    ASSERT_EQ(l.image.type(), CV_8UC3);
    ASSERT_EQ(l.image.size(), frame_->left.size());
  }
  EXPECT_EQ(CountOf(layers[0], "primitives"), static_cast<long>(result_->left.size()));
  EXPECT_EQ(CountOf(layers[0], "i1D") + CountOf(layers[0], "i2D"),
            static_cast<long>(result_->left.size()));
  EXPECT_EQ(CountOf(layers[1], "primitives"), static_cast<long>(result_->right.size()));
  EXPECT_EQ(CountOf(layers[2], "segments"), static_cast<long>(result_->segments.size()));
  EXPECT_EQ(CountOf(layers[3], "contours"), static_cast<long>(result_->contours.size()));
  EXPECT_EQ(CountOf(layers[4], "pairs"), static_cast<long>(result_->contour_pairs.size()));
  // Every left primitive leaves a mark at its position.
  cv::Mat diff;
  cv::absdiff(layers[0].image, background, diff);
  int marked = 0;
  for (const EdgePrimitive2D& p : result_->left) {
    const cv::Vec3b d = diff.at<cv::Vec3b>(static_cast<int>(std::lround(p.position.y())),
                                           static_cast<int>(std::lround(p.position.x())));
    if (d[0] + d[1] + d[2] > 0) ++marked;
  }
  EXPECT_GE(marked, static_cast<int>(0.95 * result_->left.size()));
  // Each contour is drawn in its own colour at its first polyline point.
  for (const Contour& c : result_->contours) {
    const Eigen::Vector2d uv = frame_->rig.camera.Project(c.polyline.front());
    const cv::Vec3b px = layers[3].image.at<cv::Vec3b>(static_cast<int>(std::lround(uv.y())),
                                                       static_cast<int>(std::lround(uv.x())));
    const cv::Scalar want = DistinctColour(c.id.value);
    EXPECT_LT(std::abs(px[0] - want[0]) + std::abs(px[1] - want[1]) + std::abs(px[2] - want[2]), 60)
        << c;
  }
}

}  // namespace
}  // namespace ecvgrasp
namespace ecvgrasp {
namespace {

// A demo scene as the app renders it: label-textured objects on a wood-grain table, whose
// repetitive grain is the hard case for sparse matching (the neighbourhood-support test and the
// weak orientation term are what keep it from producing wrong depths).
TEST(EdgeDemoScene, SegmentsAreAtTheRightDepthOnWoodAndLabels) {
  const StereoFrame f =
      RenderStereo(LoadScene(testing::ScenesDir() / "demo" / "double_apart.json"), RenderOptions{});
  const EdgeBranchResult r = RunEdgeBranch(f, EdgeBranchOptions{});
  std::vector<double> errors;
  for (const LineSegment3D& s : r.segments) {
    errors.push_back(NearestSurfaceDepthError(f.gt.depth, s.position_left.x(), s.position_left.y(),
                                              s.position.z(), 1));
  }
  ASSERT_GE(errors.size(), 500u);
  const auto gross = std::count_if(errors.begin(), errors.end(), [](double e) { return e > 0.02; });
  std::printf(
      "demo scene: %zu + %zu primitives, %zu segments, median depth error %.2f mm, %ld "
      "off by > 2 cm, %zu contours, %zu pairs\n",
      r.left.size(), r.right.size(), r.segments.size(), Median(errors) * 1000,
      static_cast<long>(gross), r.contours.size(), r.contour_pairs.size());
  EXPECT_LE(Median(errors), 0.002);
  EXPECT_LT(gross, static_cast<long>(errors.size() / 10));
  EXPECT_FALSE(r.contours.empty());
}

}  // namespace
}  // namespace ecvgrasp
