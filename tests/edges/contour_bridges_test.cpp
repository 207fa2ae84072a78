// SPDX-License-Identifier: MIT
// Contour bridges (core/edges/contour_bridges.h) on synthetic segments over a synthetic pair:
// a plane 0.6 m in front of the camera (disparity 220 px everywhere) shows a light figure on a
// dark background, and the segments lie on the figure's outline with gaps between them, as
// matching would give them where print breaks an outline. Checked: the bridge's disparity
// follows the line that most segments agree with, not one end that is off; a corner with a
// better conditioned line decides where only one segment beyond the gap is left; a gap longer
// than bridge_max_distance is not bridged.
#include "core/edges/contour_bridges.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "core/common/units.h"
#include "core/edges/primitives.h"

namespace ecvgrasp {
namespace {

constexpr double kZ = 0.6;     // m: the plane's depth
constexpr double kStep = 6.0;  // px between segments, about the primitives' spacing

// A pair of the rig's size showing a light figure on a dark background, both on the plane at
// kZ: `signed_distance` (px, positive inside the figure) at a left-image point, anti-aliased
// over one pixel. The right image is the left one shifted by the plane's disparity.
StereoFrame RenderPair(const std::function<double(const Eigen::Vector2d&)>& signed_distance) {
  StereoFrame frame;
  const int w = frame.rig.camera.width, h = frame.rig.camera.height;
  const double d = frame.rig.DisparityFromDepth(kZ);
  auto render = [&](double shift) {
    cv::Mat image(h, w, CV_8UC3);
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        const double inside =
            std::clamp(0.5 + signed_distance(Eigen::Vector2d(c + shift, r)), 0.0, 1.0);
        const auto v = static_cast<unsigned char>(std::lround(255 * (0.15 + 0.7 * inside)));
        image.at<cv::Vec3b>(r, c) = cv::Vec3b(v, v, v);
      }
    }
    return image;
  };
  frame.left = render(0);
  frame.right = render(d);  // right pixel u shows the left pixel u + d
  return frame;
}

// Signed distance to the line through `p` along unit `t`, positive on the side of n = (-t.y,
// t.x).
double Side(const Eigen::Vector2d& q, const Eigen::Vector2d& p, const Eigen::Vector2d& t) {
  return (q - p).dot(Eigen::Vector2d(-t.y(), t.x()));
}

// A matched segment at left-image position `p` on an outline along unit `t`, with `disparity`.
LineSegment3D Segment(const StereoRig& rig, const Eigen::Vector2d& p, const Eigen::Vector2d& t,
                      double disparity, int index) {
  LineSegment3D s;
  s.position = rig.Triangulate(p.x(), p.y(), disparity);
  s.direction = s.direction_stereo =
      (rig.Triangulate(p.x() + t.x(), p.y() + t.y(), disparity) - s.position).normalized();
  s.position_left = p;
  double o = std::atan2(t.y(), t.x());
  if (o < 0) o += kPi;
  if (o >= kPi) o -= kPi;
  s.orientation_left = o;
  s.length = kStep * s.position.z() / rig.camera.fx;
  s.disparity = disparity;
  s.confidence = 0.8;
  s.depth_sigma = 0.0003;
  s.left_index = s.right_index = index;
  return s;
}

double ColourOffset(const StereoFrame& frame) {
  const PrimitiveOptions p;
  return std::max(1.0, p.colour_offset * p.Scale(frame.left.cols));
}

Eigen::Vector2d Unit(double deg) {
  return Eigen::Vector2d(std::cos(deg * kDegToRad), std::sin(deg * kDegToRad));
}

// A straight outline at 30 deg to the rows through (640, 480): `before` segments, a gap of
// `gap` steps (no segments at gap - 1 positions), `after` segments; the first segment after
// the gap has its disparity off by `end_error` px.
std::vector<LineSegment3D> BrokenLine(const StereoFrame& frame, int before, int gap, int after,
                                      double end_error) {
  const Eigen::Vector2d p0(640, 480), t = Unit(30);
  const double d = frame.rig.DisparityFromDepth(kZ);
  std::vector<LineSegment3D> segments;
  for (int k = 0; k < before + gap + after; ++k) {
    if (k >= before && k < before + gap - 1) continue;
    const bool end = k == before + gap - 1;
    segments.push_back(Segment(frame.rig, p0 + (k - before) * kStep * t, t,
                               d + (end ? end_error : 0), static_cast<int>(segments.size())));
  }
  return segments;
}

StereoFrame HalfPlanePair() {
  const Eigen::Vector2d p0(640, 480), t = Unit(30);
  return RenderPair([=](const Eigen::Vector2d& q) { return Side(q, p0, t); });
}

TEST(BridgeContourGaps, BridgeFollowsTheLineOfTheMajorityNotAnEndThatIsOff) {
  const StereoFrame frame = HalfPlanePair();
  const double d = frame.rig.DisparityFromDepth(kZ);
  // 8 segments, a gap of 9 steps, 8 segments; the one right after the gap 1.5 px off.
  const std::vector<LineSegment3D> segments = BrokenLine(frame, 8, 9, 8, 1.5);
  const ContourOptions options;
  const std::vector<LineSegment3D> bridges =
      BridgeContourGaps(frame, segments, options, ColourOffset(frame));
  // Every position of the gap (8 of them, a step apart) is confirmed, at the majority's
  // disparity: interpolating to the end that is off would put the last one 1.3 px off. The end
  // that is off does not close the gap from the last segment before it to the segment after
  // it (matching at another depth), so that gap gives one more position, at its place.
  ASSERT_EQ(bridges.size(), 9u);
  const Eigen::Vector2d p0(640, 480), t = Unit(30);
  int at_end = 0;
  for (const LineSegment3D& b : bridges) {
    EXPECT_EQ(b.left_index, -1);
    EXPECT_EQ(b.right_index, -1);
    EXPECT_NEAR(b.disparity, d, 0.05) << "bridge at " << b.position_left.transpose();
    EXPECT_NEAR(Side(b.position_left, p0, t), 0.0, 0.05);
    // From the first position of the gap (p0) to the end that is off (8 steps on).
    const double along = (b.position_left - p0).dot(t);
    EXPECT_GT(along, -0.5 * kStep);
    EXPECT_LT(along, 8.5 * kStep);
    at_end += along > 7.5 * kStep;
    EXPECT_NEAR(b.position.z(), kZ, 1e-4);
  }
  EXPECT_EQ(at_end, 1);
}

TEST(BridgeContourGaps, AGapLongerThanTheMaximumDistanceIsNotBridged) {
  const StereoFrame frame = HalfPlanePair();
  // A gap of 20 segment lengths: more than bridge_max_distance (16) ...
  const std::vector<LineSegment3D> segments = BrokenLine(frame, 8, 20, 8, 0.0);
  ContourOptions options;
  ASSERT_LT(options.bridge_max_distance, 20);
  EXPECT_TRUE(BridgeContourGaps(frame, segments, options, ColourOffset(frame)).empty());
  // ... but within 24, which bridges it; and 0 turns bridges off.
  options.bridge_max_distance = 24;
  EXPECT_EQ(BridgeContourGaps(frame, segments, options, ColourOffset(frame)).size(), 19u);
  options.bridge_max_distance = 0;
  EXPECT_TRUE(BridgeContourGaps(frame, segments, options, ColourOffset(frame)).empty());
}

// A corner at (700, 400): a near-horizontal outline (20 deg to the rows, as a box's back edge)
// leaves it towards the upper left, a steep one (60 deg) towards the lower left, the figure
// between them. On the near-horizontal outline, 6 segments, a gap of 9 steps, and one segment
// 2 steps before the corner, 1.2 px off: the line through it agrees with all 7 segments, the
// true one with 6. The steep outline has 8 segments.
struct CornerCase {
  StereoFrame frame;
  std::vector<LineSegment3D> segments;
  Eigen::Vector2d corner{700, 400};
  Eigen::Vector2d along_near = -Unit(20);   // from the corner
  Eigen::Vector2d along_steep = Unit(120);  // from the corner, 60 deg to the rows
  int steep_first = 0;                      // index of the first steep segment
};

CornerCase MakeCorner() {
  CornerCase c;
  const Eigen::Vector2d x = c.corner, u = c.along_near, v = c.along_steep;
  // Inside: on the lower side of the near outline and to the right of the steep one.
  const double su = Side(x + v, x, u) > 0 ? 1 : -1;
  const double sv = Side(x + u, x, v) > 0 ? 1 : -1;
  c.frame = RenderPair(
      [=](const Eigen::Vector2d& q) { return std::min(su * Side(q, x, u), sv * Side(q, x, v)); });
  const double d = c.frame.rig.DisparityFromDepth(kZ);
  auto add = [&](const Eigen::Vector2d& p, const Eigen::Vector2d& t, double disparity) {
    c.segments.push_back(
        Segment(c.frame.rig, p, t, disparity, static_cast<int>(c.segments.size())));
  };
  add(x + 2 * kStep * u, u, d + 1.2);
  for (int k = 11; k < 17; ++k) add(x + k * kStep * u, u, d);
  c.steep_first = static_cast<int>(c.segments.size());
  for (int k = 1; k <= 8; ++k) add(x + k * kStep * v, v, d);
  return c;
}

TEST(BridgeContourGaps, ACornerWithABetterConditionedLineDecidesTheBridgesDisparity) {
  const CornerCase c = MakeCorner();
  const double d = c.frame.rig.DisparityFromDepth(kZ);
  const ContourOptions options;
  auto along_near = [&](const LineSegment3D& s) {
    return (s.position_left - c.corner).dot(c.along_near);
  };
  // With the steep outline: the gap's bridges at the true disparity, and one more position
  // between the last segment and the corner.
  const std::vector<LineSegment3D> bridges =
      BridgeContourGaps(c.frame, c.segments, options, ColourOffset(c.frame));
  int in_gap = 0, to_corner = 0;
  for (const LineSegment3D& b : bridges) {
    EXPECT_NEAR(b.disparity, d, 0.1) << "bridge at " << b.position_left.transpose();
    const double s = along_near(b);
    in_gap += s > 2.5 * kStep && s < 10.5 * kStep;
    to_corner += s > 0.5 * kStep && s < 1.5 * kStep;
  }
  EXPECT_EQ(in_gap, 8);
  EXPECT_EQ(to_corner, 1);
  // Without it (its segments left out), the line through the segment that is off wins and the
  // bridges lean towards it: the test above would fail without the corner.
  const std::vector<LineSegment3D> alone(c.segments.begin(), c.segments.begin() + c.steep_first);
  const std::vector<LineSegment3D> leaning =
      BridgeContourGaps(c.frame, alone, options, ColourOffset(c.frame));
  double worst = 0;
  for (const LineSegment3D& b : leaning) worst = std::max(worst, std::abs(b.disparity - d));
  EXPECT_GT(worst, 0.8);
}

}  // namespace
}  // namespace ecvgrasp
