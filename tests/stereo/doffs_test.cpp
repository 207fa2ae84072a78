// SPDX-License-Identifier: MIT
// A rectified right camera whose principal point differs from the left one (Middlebury's
// doffs, P2's cx from stereoRectify without CALIB_ZERO_DISPARITY): the same rendered pair with
// its right image shifted by a known doffs, and the calibration saying so, gives the same 3D
// features as the unshifted pair; the calibration ignoring the shift does not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "core/common/units.h"
#include "core/edges/edge_branch.h"
#include "core/scene/scene_loader.h"
#include "core/texture/texture_branch.h"
#include "render/embree/stereo_renderer.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

constexpr int kShift = 13;  // px: the right image's content moves right, cx_right = cx + 13

// Position and direction (texlet normal; segment direction from the two cameras' planes alone,
// before any contour refinement).
struct Feature {
  Eigen::Vector3d position;
  Eigen::Vector3d direction;
};

struct Features {
  std::map<std::pair<int, int>, Feature> texlets;  // by hex grid cell
  std::map<int, Feature> segments;                 // by left primitive
};

Features Extract(const StereoFrame& frame) {
  Features f;
  for (const Texlet& t : RunTextureBranch(frame, TextureBranchOptions{}).texlets) {
    f.texlets[{t.grid_row, t.grid_col}] = {t.position, t.normal};
  }
  for (const LineSegment3D& s : RunEdgeBranch(frame, EdgeBranchOptions{}).segments) {
    // Matched segments, by left primitive (bridge segments have none: contour_bridges.h).
    if (s.left_index >= 0) f.segments[s.left_index] = {s.position, s.direction_stereo};
  }
  return f;
}

// Right image content moved right by `shift` px; the uncovered columns repeat column 0.
cv::Mat ShiftRight(const cv::Mat& image, int shift) {
  cv::Mat out;
  cv::copyMakeBorder(image(cv::Rect(0, 0, image.cols - shift, image.rows)), out, 0, 0, shift, 0,
                     cv::BORDER_REPLICATE);
  return out;
}

struct Comparison {
  double matched = 0;     // fraction of the reference's features found again
  double median_mm = 0;   // distance between the two positions of a feature
  double within = 0;      // fraction of matched features within 0.5 mm
  double median_deg = 0;  // angle between the two directions of a feature
};

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

template <class Map>
Comparison Compare(const Map& ref, const Map& other) {
  std::vector<double> d, a;
  for (const auto& [key, f] : ref) {
    const auto it = other.find(key);
    if (it == other.end()) continue;
    d.push_back((it->second.position - f.position).norm() * 1000);
    const double c = std::min(1.0, std::abs(it->second.direction.dot(f.direction)));
    a.push_back(std::acos(c) * kRadToDeg);
  }
  Comparison c;
  if (ref.empty() || d.empty()) return c;
  c.matched = static_cast<double>(d.size()) / ref.size();
  c.within = std::count_if(d.begin(), d.end(), [](double x) { return x <= 0.5; }) /
             static_cast<double>(d.size());
  c.median_mm = Median(d);
  c.median_deg = Median(a);
  return c;
}

TEST(Doffs, ShiftedRightImageWithItsDoffsGivesTheSame3dFeatures) {
  // The standing saltbox at 640x480 (the demo camera at half resolution, to keep it quick).
  Scene scene = LoadScene(testing::ScenesDir() / "demo" / "single_standing.json");
  PinholeCamera& cam = scene.rig.camera;
  cam.width /= 2;
  cam.height /= 2;
  cam.fx /= 2;
  cam.fy /= 2;
  cam.cx = (cam.cx + 0.5) / 2 - 0.5;
  cam.cy = (cam.cy + 0.5) / 2 - 0.5;
  const StereoFrame reference = RenderStereo(scene, RenderOptions{});
  ASSERT_DOUBLE_EQ(reference.rig.doffs, 0.0);
  const Features ref = Extract(reference);
  ASSERT_GT(ref.texlets.size(), 500u);
  ASSERT_GT(ref.segments.size(), 100u);

  StereoFrame shifted = reference;
  shifted.right = ShiftRight(reference.right, kShift);
  shifted.rig.doffs = kShift;
  const Features with_doffs = Extract(shifted);
  const Comparison t = Compare(ref.texlets, with_doffs.texlets);
  const Comparison s = Compare(ref.segments, with_doffs.segments);
  std::printf(
      "doffs %d px: texlets matched %.3f, median %.4f mm / %.4f deg, within 0.5 mm "
      "%.4f; segments matched %.3f, median %.4f mm / %.4f deg, within 0.5 mm %.4f\n",
      kShift, t.matched, t.median_mm, t.median_deg, t.within, s.matched, s.median_mm, s.median_deg,
      s.within);
  // Only features whose match falls in or near the first 13 columns of the right image (the
  // repeated column) may differ: 2% of the width. Measured: 99.6% of the texlets and 97.4% of
  // the segments found again; 99.2% and 99.7% of them within 0.5 mm.
  EXPECT_GT(t.matched, 0.98);
  EXPECT_GT(t.within, 0.98);
  EXPECT_LT(t.median_mm, 0.5);
  EXPECT_LT(t.median_deg, 0.1);
  EXPECT_GT(s.matched, 0.95);
  EXPECT_GT(s.within, 0.98);
  EXPECT_LT(s.median_mm, 0.5);
  EXPECT_LT(s.median_deg, 0.1);

  // The same shifted pair with a calibration that ignores the shift: every depth is off (13 px
  // of about 70 px of disparity), so the comparison above can fail.
  shifted.rig.doffs = 0;
  const Features without = Extract(shifted);
  const Comparison tn = Compare(ref.texlets, without.texlets);
  const Comparison sn = Compare(ref.segments, without.segments);
  std::printf("ignored: texlets median %.1f mm / %.2f deg, segments median %.1f mm / %.2f deg\n",
              tn.median_mm, tn.median_deg, sn.median_mm, sn.median_deg);
  EXPECT_GT(tn.median_mm, 20.0);
  EXPECT_GT(sn.median_mm, 20.0);
}

}  // namespace
}  // namespace ecvgrasp
