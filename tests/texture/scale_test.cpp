// SPDX-License-Identifier: MIT
// One set of default options from 0.6 m to 3 m and from 640x480 to 2048x1536 (issue 11,
// deliverable 1), against the renderer's ground truth on the scale suite (scenes/scale, written
// by make_scale_scenes.py): the demo's boxes (a standing and a lying saltbox, the tea box) seen
// with the demo's camera set-up from 0.6, 1.2, 2 and 3 m, and a 1 m x 1 m printed board standing
// upright 2.5 m away. Only the working volume (the depth range searched, an option of the rig's
// set-up rather than a threshold) is set per scene, to the depth range the scene spans.
//
// Requirements, each asserted at its own threshold:
// - every box face holding at least 10 texlets has at least 90% of them in one surface, and
//   that surface is at least 90% that face's (so merging everything cannot pass);
// - the table is one surface: 90% of its texlets in one surface, flagged is_table;
// - the median texlet depth error is under 0.5% of the camera distance;
// - the median 3D segment depth error is under 0.5% of the camera distance;
// - the board is one surface (as a face above).
// Every test is its own process (CTest), so each renders its scene; the depth tests run only
// the stages they need.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "core/edges/edge_branch.h"
#include "core/scene/scene_loader.h"
#include "core/stereo/disparity.h"
#include "core/texture/texture_branch.h"
#include "render/embree/stereo_renderer.h"
#include "tests/edges/edge_gt.h"
#include "tests/testing/test_paths.h"
#include "tests/texture/texture_scenes.h"

namespace ecvgrasp::testing {
namespace {

constexpr double kMaxRelativeDepthError = 0.005;  // of the camera distance (median)
constexpr double kMinShare = 0.9;                 // of a face's texlets in one surface
constexpr double kMinPurity = 0.9;                // of that surface's texlets on the face
constexpr int kMinFaceTexlets = 10;

struct ScaleScene {
  const char* file;  // in scenes/scale, without .json
  double distance;   // m, camera to the point it looks at
};

std::string NameOf(const ::testing::TestParamInfo<ScaleScene>& info) {
  std::string s = info.param.file;
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return s;
}

// A scene of the suite rendered, with the working volume it spans.
struct Rendered {
  Scene scene;
  StereoFrame frame;
  double z_min = 0, z_max = 0;  // m: the ground truth's depth range, widened by 10% each way
};

Rendered Render(const std::string& file) {
  Rendered r;
  r.scene = LoadScene(ScenesDir() / "scale" / (file + ".json"));
  RenderOptions render;
  // A camera integrates over its pixels: at 640x480 the wood's 8 mm rings are 2-4 px from 1-2 m,
  // and 2 samples alias them differently in the two views (segment depth errors 3x those at 8
  // samples). 8 samples cost little at 640x480; at 2048x1536 one sample keeps the render cheap
  // and the texture is 3x coarser in pixels.
  render.samples_per_pixel = r.scene.rig.camera.width > 1280 ? 1 : 8;
  r.frame = RenderStereo(r.scene, render);
  double lo = 1e9, hi = 0;
  const cv::Mat& depth = r.frame.gt.depth;
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const float z = depth.at<float>(v, u);
      if (z > 0 && std::isfinite(z)) {
        lo = std::min(lo, static_cast<double>(z));
        hi = std::max(hi, static_cast<double>(z));
      }
    }
  }
  r.z_min = 0.9 * lo;
  r.z_max = 1.1 * hi;
  std::printf("%s: %dx%d, depth %.3f - %.3f m\n", file.c_str(), depth.cols, depth.rows, lo, hi);
  return r;
}

EdgeBranchOptions EdgeOptionsFor(const Rendered& r) {
  EdgeBranchOptions o;
  o.matching.z_min = r.z_min;
  o.matching.z_max = r.z_max;
  return o;
}

TextureBranchOptions TextureOptionsFor(const Rendered& r) {
  TextureBranchOptions o;
  o.disparity.z_min = r.z_min;
  o.disparity.z_max = r.z_max;
  return o;
}

// The whole pipeline as `analyze` runs it: the edge branch, then the texture branch with its
// contours (seams).
struct Analysed {
  Rendered r;
  EdgeBranchResult edges;
  TextureBranchResult texture;
  FaceLabels faces;
  std::vector<int> texlet_face, texlet_gt_id;  // per texlet, at its pixel
  std::vector<int> texlet_surface;             // per texlet, -1 when in no surface
};

std::unique_ptr<Analysed> Analyse(const std::string& file) {
  auto a = std::make_unique<Analysed>();
  a->r = Render(file);
  a->edges = RunEdgeBranch(a->r.frame, EdgeOptionsFor(a->r));
  a->texture = RunTextureBranch(a->r.frame, TextureOptionsFor(a->r),
                                {&a->edges.segments, &a->edges.contours});
  a->faces = LabelPlanarFaces(a->r.frame.gt);
  for (const Texlet& t : a->texture.texlets) {
    const int u = static_cast<int>(std::lround(t.pixel.x()));
    const int v = static_cast<int>(std::lround(t.pixel.y()));
    a->texlet_face.push_back(a->faces.labels.at<int>(v, u));
    a->texlet_gt_id.push_back(a->r.frame.gt.ids.at<std::uint16_t>(v, u));
    a->texlet_surface.push_back(
        t.surfling.valid() ? a->texture.surflings[t.surfling.value].surface.value : -1);
  }
  std::printf("%s: %zu texlets, %zu surflings, %zu surfaces, %zu segments, %zu contours\n",
              file.c_str(), a->texture.texlets.size(), a->texture.surflings.size(),
              a->texture.surfaces.size(), a->edges.segments.size(), a->edges.contours.size());
  return a;
}

struct Share {
  int texlets = 0;    // of the group
  int surface = -1;   // the surface holding most of them
  double share = 0;   // of the group's texlets in it
  double purity = 0;  // of that surface's texlets in the group
};

// The surface holding most texlets of a group (texlets for which `in_group` holds).
template <class F>
Share BestSurface(const Analysed& a, F&& in_group) {
  Share s;
  std::map<int, int> by_surface;
  for (size_t i = 0; i < a.texture.texlets.size(); ++i) {
    if (!in_group(i)) continue;
    ++s.texlets;
    if (a.texlet_surface[i] >= 0) ++by_surface[a.texlet_surface[i]];
  }
  int best_n = 0;
  for (auto [sid, n] : by_surface) {
    if (n > best_n) {
      s.surface = sid;
      best_n = n;
    }
  }
  if (s.texlets == 0 || s.surface < 0) return s;
  s.share = static_cast<double>(best_n) / s.texlets;
  s.purity = static_cast<double>(best_n) / a.texture.surfaces[s.surface].texlet_count;
  return s;
}

// Fates of the texlet links and surfling links inside each group, for the failure messages:
// which threshold cut a face apart.
template <class F>
std::string LinkFates(const Analysed& a, F&& in_group) {
  std::array<long, kLinkFates> texlet{}, surfling{};
  for (const TexletLinkDecision& d : a.texture.links.texlet_links) {
    if (in_group(d.a.value) && in_group(d.b.value)) ++texlet[static_cast<int>(d.fate)];
  }
  auto surfling_in_group = [&](SurflingId id) {
    int in = 0;
    const Surfling& s = a.texture.surflings[id.value];
    for (TexletId t : s.texlets) in += in_group(t.value);
    return 2 * in > static_cast<int>(s.texlets.size());
  };
  for (const SurflingLinkDecision& d : a.texture.links.surfling_links) {
    if (surfling_in_group(d.a) && surfling_in_group(d.b)) ++surfling[static_cast<int>(d.fate)];
  }
  std::string out = "texlet links";
  for (int f = 0; f < kLinkFates; ++f) {
    if (texlet[f])
      out +=
          std::string(" ") + ToString(static_cast<LinkFate>(f)) + " " + std::to_string(texlet[f]);
  }
  out += "; surfling links";
  for (int f = 0; f < kLinkFates; ++f) {
    if (surfling[f])
      out +=
          std::string(" ") + ToString(static_cast<LinkFate>(f)) + " " + std::to_string(surfling[f]);
  }
  return out;
}

// Not asserted: how much SGBM's sub-pixel disparities lock to whole pixels. The mean error
// against the truth's disparity, in 1/8 px bins of the truth's fractional part (matches more than
// 2 px off left out): unbiased disparities give about 0 in every bin, disparities locked to the
// nearest whole pixel give -frac below 0.5 and 1 - frac above. And the share of disparities on a
// whole pixel (SGBM's steps are 1/16 px: 6.25% when the fractional parts are uniform).
void PrintPixelLocking(const cv::Mat& disparity, const Rendered& r) {
  std::array<double, 8> sum{}, count{};
  long valid = 0, whole = 0;
  for (int v = 0; v < disparity.rows; ++v) {
    for (int u = 0; u < disparity.cols; ++u) {
      const float d = disparity.at<float>(v, u);
      const float z = r.frame.gt.depth.at<float>(v, u);
      if (!std::isfinite(d) || !(z > 0) || !std::isfinite(z)) continue;
      ++valid;
      whole += d == std::floor(d);
      const double truth = r.frame.rig.DisparityFromDepth(z);
      if (std::abs(d - truth) > 2) continue;
      const int bin = std::min(7, static_cast<int>(8 * (truth - std::floor(truth))));
      sum[bin] += d - truth;
      ++count[bin];
    }
  }
  std::printf("disparity error (px) by the truth's fractional part in 1/8 px bins:");
  for (int b = 0; b < 8; ++b) std::printf(" %+.2f", count[b] > 0 ? sum[b] / count[b] : 0.0);
  std::printf("; %.1f%% of %ld disparities on a whole pixel\n", 100.0 * whole / std::max(1L, valid),
              valid);
}

class ScaleSuite : public ::testing::TestWithParam<ScaleScene> {};

TEST_P(ScaleSuite, EveryBoxFaceIsOneSurface) {
  const auto a = Analyse(GetParam().file);
  int checked = 0;
  for (size_t f = 1; f < a->faces.face_id.size(); ++f) {
    const int id = a->faces.face_id[f];
    if (id < 2) continue;  // objects only
    auto on_face = [&](size_t i) { return a->texlet_face[i] == static_cast<int>(f); };
    const Share s = BestSurface(*a, on_face);
    if (s.texlets < kMinFaceTexlets) continue;
    ++checked;
    std::printf("%s face %zu: %d texlets, %.1f%% in surface %d (%.1f%% pure); %s\n",
                a->r.scene.objects[id - 2].name.c_str(), f, s.texlets, 100 * s.share, s.surface,
                100 * s.purity, LinkFates(*a, on_face).c_str());
    EXPECT_GE(s.share, kMinShare) << a->r.scene.objects[id - 2].name << " face " << f << ", "
                                  << s.texlets << " texlets";
    EXPECT_GE(s.purity, kMinPurity) << a->r.scene.objects[id - 2].name << " face " << f;
  }
  std::printf("%d faces with %d or more texlets\n", checked, kMinFaceTexlets);
}

TEST_P(ScaleSuite, TableIsOneSurface) {
  const auto a = Analyse(GetParam().file);
  auto on_table = [&](size_t i) { return a->texlet_gt_id[i] == kGroundTruthTable; };
  const Share s = BestSurface(*a, on_table);
  std::printf("table: %d texlets, %.1f%% in surface %d (%.1f%% pure); %s\n", s.texlets,
              100 * s.share, s.surface, 100 * s.purity, LinkFates(*a, on_table).c_str());
  ASSERT_GE(s.texlets, 100);
  ASSERT_GE(s.surface, 0);
  EXPECT_GE(s.share, kMinShare);
  EXPECT_TRUE(a->texture.surfaces[s.surface].is_table) << a->texture.surfaces[s.surface];
}

TEST_P(ScaleSuite, MedianTexletDepthErrorUnderHalfAPercent) {
  const Rendered r = Render(GetParam().file);
  const TextureBranchOptions o = TextureOptionsFor(r);
  const cv::Mat disparity = ComputeDisparity(r.frame.left, r.frame.right, r.frame.rig, o.disparity);
  PrintPixelLocking(disparity, r);
  const std::vector<Texlet> texlets =
      ExtractTexlets(r.frame.left, disparity, r.frame.rig, o.texlets);
  std::vector<double> err, normal_err, normal_sigma;
  for (const Texlet& t : texlets) {
    Eigen::Vector3d gt;
    if (GroundTruthPoint(r.frame.gt, r.frame.rig, t.pixel.x(), t.pixel.y(), gt)) {
      err.push_back(std::abs(t.position.z() - gt.z()));
      const cv::Vec3f n = r.frame.gt.normals.at<cv::Vec3f>(
          static_cast<int>(std::lround(t.pixel.y())), static_cast<int>(std::lround(t.pixel.x())));
      normal_err.push_back(
          std::acos(std::clamp(t.normal.dot(Eigen::Vector3d(n[0], n[1], n[2])), -1.0, 1.0)) * 180 /
          M_PI);
      normal_sigma.push_back(t.normal_sigma * 180 / M_PI);
    }
  }
  ASSERT_GE(err.size(), 200u);
  // Not asserted: how far the texlets' normals are from the truth, and what they predict.
  std::printf("median normal error %.1f deg, median normal_sigma %.1f deg\n", Median(normal_err),
              Median(normal_sigma));
  const double median = Median(err);
  std::printf("%zu texlets, median depth error %.2f mm = %.3f%% of %.1f m\n", err.size(),
              median * 1000, 100 * median / GetParam().distance, GetParam().distance);
  EXPECT_LT(median, kMaxRelativeDepthError * GetParam().distance);
}

TEST_P(ScaleSuite, MedianSegmentDepthErrorUnderHalfAPercent) {
  const Rendered r = Render(GetParam().file);
  const EdgeBranchResult edges = RunEdgeBranch(r.frame, EdgeOptionsFor(r));
  std::vector<double> err;
  for (const LineSegment3D& s : edges.segments) {
    err.push_back(NearestSurfaceDepthError(r.frame.gt.depth, s.position_left.x(),
                                           s.position_left.y(), s.position.z(), 1));
  }
  ASSERT_GE(err.size(), 100u);
  const double median = Median(err);
  std::printf("%zu segments, median depth error %.2f mm = %.3f%% of %.1f m\n", err.size(),
              median * 1000, 100 * median / GetParam().distance, GetParam().distance);
  EXPECT_LT(median, kMaxRelativeDepthError * GetParam().distance);
}

INSTANTIATE_TEST_SUITE_P(Boxes, ScaleSuite,
                         ::testing::Values(ScaleScene{"boxes-0.6m-640x480", 0.6},
                                           ScaleScene{"boxes-1.2m-640x480", 1.2},
                                           ScaleScene{"boxes-2m-640x480", 2.0},
                                           ScaleScene{"boxes-3m-640x480", 3.0},
                                           ScaleScene{"boxes-3m-2048x1536", 3.0}),
                         NameOf);

// The board: 1 m x 1 m, printed, upright, its face 2.5 m from the camera at 1280x960.
TEST(ScaleBoard, BoardIsOneSurface) {
  const auto a = Analyse("board-2.5m-1280x960");
  auto on_board = [&](size_t i) { return a->texlet_gt_id[i] == GroundTruthObjectId(0); };
  const Share s = BestSurface(*a, on_board);
  std::printf("board: %d texlets, %.1f%% in surface %d (%.1f%% pure); %s\n", s.texlets,
              100 * s.share, s.surface, 100 * s.purity, LinkFates(*a, on_board).c_str());
  ASSERT_GE(s.texlets, 1000);
  EXPECT_GE(s.share, kMinShare);
  EXPECT_GE(s.purity, kMinPurity);
}

}  // namespace
}  // namespace ecvgrasp::testing
