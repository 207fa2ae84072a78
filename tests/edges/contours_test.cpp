// SPDX-License-Identifier: MIT
// Contours and contour relations on synthetic 3D line segments with exactly known geometry and
// colours: which segments chain into which contour, in what order, with what direction, length,
// polyline and side colours; and the coplanarity angle, colour distance, normal, degeneracy and
// table flag of contour pairs against their analytic values, and what the camera sees between
// two contours (ContourViews::TestBetween).
#include "core/edges/contours.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/common/units.h"
#include "core/edges/edge_link_decisions.h"
#include "core/edges/relations.h"
#include "core/geometry/colour.h"

namespace ecvgrasp {
namespace {

constexpr double kDeg = kDegToRad;

const Eigen::Vector3f kYellow(0.8f, 0.7f, 0.1f);
const Eigen::Vector3f kGrey(0.2f, 0.2f, 0.2f);
const Eigen::Vector3f kBlue(0.1f, 0.2f, 0.7f);

StereoRig Rig() {
  StereoRig rig;  // 1280 x 960, f = 1100 px, B = 0.12 m
  return rig;
}

// `n` segments every `step` m from `start` along unit `dir` (left camera frame), as matching
// would give them: left-image position and orientation from the projection, the 2D primitive's
// 6 px length back-projected at the segment's depth. Colours are given relative to `dir` as it
// appears in the left image (the EdgePrimitive2D side convention).
std::vector<LineSegment3D> Line(const Eigen::Vector3d& start, const Eigen::Vector3d& dir, int n,
                                double step, const Eigen::Vector3f& left,
                                const Eigen::Vector3f& right, const StereoRig& rig = Rig()) {
  std::vector<LineSegment3D> out;
  for (int i = 0; i < n; ++i) {
    LineSegment3D s;
    s.position = start + i * step * dir;
    s.direction = s.direction_stereo = dir;
    s.position_left = rig.camera.Project(s.position);
    const Eigen::Vector2d t = rig.camera.Project(s.position + 0.001 * dir) - s.position_left;
    double o = std::atan2(t.y(), t.x());
    // Orientation in [0, pi); a tangent pointing the other way swaps the sides.
    const bool flipped = o < 0 || o >= kPi;
    if (o < 0) o += kPi;
    if (o >= kPi) o -= kPi;
    s.orientation_left = o;
    s.length = 6.0 * s.position.z() / rig.camera.fx;
    s.disparity = rig.DisparityFromDepth(s.position.z());
    s.confidence = 0.8;
    s.colour_left = flipped ? right : left;
    s.colour_right = flipped ? left : right;
    s.colour_middle = 0.5f * (left + right);
    if (flipped) s.direction = s.direction_stereo = -dir;
    out.push_back(s);
  }
  return out;
}

void Append(std::vector<LineSegment3D>& to, const std::vector<LineSegment3D>& more) {
  to.insert(to.end(), more.begin(), more.end());
}

// Indices [first, first + n) in order or reversed.
bool ChainIs(const Contour& c, int first, int n) {
  std::vector<int> want(n);
  for (int i = 0; i < n; ++i) want[i] = first + i;
  if (c.segments == want) return true;
  std::reverse(want.begin(), want.end());
  return c.segments == want;
}

const Contour* ContourOf(const std::vector<Contour>& contours, int segment) {
  for (const Contour& c : contours) {
    if (std::find(c.segments.begin(), c.segments.end(), segment) != c.segments.end()) return &c;
  }
  return nullptr;
}

TEST(BuildContours, TwoParallelLinesGiveTwoOrderedStraightContours) {
  const double step = 0.003;  // m: ~5.5 px at 0.6 m, the primitives' spacing
  std::vector<LineSegment3D> segments;
  Append(segments, Line({-0.05, -0.03, 0.6}, Eigen::Vector3d::UnitX(), 30, step, kGrey, kYellow));
  Append(segments, Line({-0.05, 0.04, 0.6}, Eigen::Vector3d::UnitX(), 20, step, kYellow, kGrey));
  const std::vector<Contour> contours = BuildContours(segments, ContourOptions{});
  ASSERT_EQ(contours.size(), 2u);
  // Longest first, ids in output order.
  EXPECT_EQ(contours[0].id.value, 0);
  EXPECT_EQ(contours[1].id.value, 1);
  EXPECT_TRUE(ChainIs(contours[0], 0, 30));
  EXPECT_TRUE(ChainIs(contours[1], 30, 20));
  for (const Contour& c : contours) {
    const int n = static_cast<int>(c.segments.size());
    EXPECT_GT(std::abs(c.direction.dot(Eigen::Vector3d::UnitX())), std::cos(0.1 * kDeg)) << c;
    EXPECT_GT(c.direction.dot(c.points.back() - c.points.front()), 0) << c;
    EXPECT_NEAR(c.length, (n - 1) * step, 1e-9) << c;
    ASSERT_EQ(c.polyline.size(), 2u) << "a straight line simplifies to its two ends";
    EXPECT_NEAR(c.confidence, 0.8, 1e-12);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int i : c.segments) mean += segments[i].position;
    EXPECT_TRUE(c.centre.isApprox(mean / n, 1e-12));
  }
  // Side colours follow the chain direction as seen in the left image: +x appears as +u, so the
  // "right" side (+n = +v in the image, +y in the camera) of the first line is yellow.
  const Contour& a = *ContourOf(contours, 0);
  const bool along = a.direction.x() > 0;
  EXPECT_EQ(along ? a.colour_right : a.colour_left, kYellow);
  EXPECT_EQ(along ? a.colour_left : a.colour_right, kGrey);
}

TEST(BuildContours, ASharpTurnAColourChangeAndAShortChainBreakContours) {
  const double step = 0.003;
  std::vector<LineSegment3D> segments;
  // An L: 12 segments along x, then 12 along y from the corner (a 90 deg turn).
  Append(segments, Line({-0.05, -0.03, 0.6}, Eigen::Vector3d::UnitX(), 12, step, kGrey, kYellow));
  const Eigen::Vector3d corner(-0.05 + 12 * step, -0.03, 0.6);
  Append(segments, Line(corner, Eigen::Vector3d::UnitY(), 12, step, kYellow, kGrey));
  // A straight line whose sides change from yellow/grey to blue/grey halfway: both sides would
  // have to differ for a link to break, so blue on both sides of the second half.
  Append(segments, Line({-0.05, 0.06, 0.6}, Eigen::Vector3d::UnitX(), 10, step, kGrey, kYellow));
  Append(segments,
         Line({-0.05 + 10 * step, 0.06, 0.6}, Eigen::Vector3d::UnitX(), 10, step, kBlue, kBlue));
  // Three collinear segments: fewer than min_segments (4).
  Append(segments, Line({0.05, -0.03, 0.6}, Eigen::Vector3d::UnitY(), 3, step, kGrey, kYellow));
  const std::vector<Contour> contours = BuildContours(segments, ContourOptions{});
  ASSERT_EQ(contours.size(), 4u);
  // The corner's first segment of the second leg is 1 step from the last of the first leg but
  // turns by 90 deg: each leg is its own contour (possibly missing a segment at the corner).
  const Contour* leg_x = ContourOf(contours, 5);
  const Contour* leg_y = ContourOf(contours, 17);
  ASSERT_TRUE(leg_x && leg_y);
  EXPECT_NE(leg_x, leg_y);
  for (int i : leg_x->segments) EXPECT_LT(i, 12);
  for (int i : leg_y->segments) EXPECT_TRUE(i >= 12 && i < 24);
  EXPECT_GE(leg_x->segments.size(), 11u);
  EXPECT_GE(leg_y->segments.size(), 11u);
  // The colour change splits the straight line in its two halves, exactly.
  const Contour* first_half = ContourOf(contours, 24);
  const Contour* second_half = ContourOf(contours, 34);
  ASSERT_TRUE(first_half && second_half);
  EXPECT_TRUE(ChainIs(*first_half, 24, 10));
  EXPECT_TRUE(ChainIs(*second_half, 34, 10));
  // The short chain is no contour.
  for (int i = 44; i < 47; ++i) EXPECT_EQ(ContourOf(contours, i), nullptr) << i;
  // With min_segments 3 it is one.
  ContourOptions three;
  three.min_segments = 3;
  const std::vector<Contour> more = BuildContours(segments, three);
  ASSERT_NE(ContourOf(more, 45), nullptr);
  EXPECT_TRUE(ChainIs(*ContourOf(more, 45), 44, 3));
}

TEST(BuildContours, AGapIsBridgedOnlyByAStraightContinuation) {
  const double step = 0.003;
  std::vector<LineSegment3D> segments;
  // 10 segments, a gap of 6 steps (beyond max_link_distance 4.5 lengths, within
  // max_gap_distance 8), 10 more on the same line.
  Append(segments, Line({-0.05, 0.0, 0.6}, Eigen::Vector3d::UnitX(), 10, step, kGrey, kYellow));
  Append(segments,
         Line({-0.05 + 15 * step, 0.0, 0.6}, Eigen::Vector3d::UnitX(), 10, step, kGrey, kYellow));
  std::vector<Contour> contours = BuildContours(segments, ContourOptions{});
  ASSERT_EQ(contours.size(), 1u);
  EXPECT_TRUE(ChainIs(contours[0], 0, 20));
  // The same gap after a 10 deg bend (beyond max_gap_angle 6 deg): two contours.
  segments.resize(10);
  const Eigen::Vector3d bent(std::cos(10 * kDeg), std::sin(10 * kDeg), 0);
  Append(segments,
         Line(segments.back().position + 6 * step * bent, bent, 10, step, kGrey, kYellow));
  contours = BuildContours(segments, ContourOptions{});
  ASSERT_EQ(contours.size(), 2u);
  EXPECT_TRUE(ChainIs(*ContourOf(contours, 0), 0, 10));
  EXPECT_TRUE(ChainIs(*ContourOf(contours, 10), 10, 10));
}

// In the order of their lowest segment index (a chain may run either way).
void SortByFirstSegment(std::vector<Contour>& contours) {
  auto first = [](const Contour& c) {
    return *std::min_element(c.segments.begin(), c.segments.end());
  };
  std::sort(contours.begin(), contours.end(),
            [&](const Contour& x, const Contour& y) { return first(x) < first(y); });
}

// At 3 m in a 640 px image a segment is 19 mm long and its depth noise 14 mm (0.1 px of
// disparity), so where only every third sample of a curved outline (a can's rim; too curved
// for the straight gap links) is matched, neighbours differ in depth by more than the 86 mm
// link radius (4.5 lengths) although they are one edge (issue 11). The radius widens by
// noise_sigmas of the pair's depth noise; a real depth step of 0.3 m between two stretches
// that continue each other in the image still parts them.
TEST(BuildContours, FarAwayDepthNoiseDoesNotPartAnEdgeButADepthStepStillDoes) {
  StereoRig rig;
  rig.camera.width = 640;
  rig.camera.height = 480;
  rig.camera.fx = rig.camera.fy = 550;
  rig.camera.cx = 320;
  rig.camera.cy = 240;
  auto edge = [&](int step_at, double step) {
    // An arc turning 8 deg (beyond max_gap_angle) every 55 mm, facing the camera 3 m away:
    // the next but one (110 mm) is beyond even the widened radius (103 mm).
    const double turn = 8 * kDeg, radius = 0.055 / turn;
    std::vector<LineSegment3D> segments;
    for (int i = 0; i < 8; ++i) {
      const double a = (i - 3.5) * turn;
      const Eigen::Vector3d at(radius * std::sin(a), radius * (1 - std::cos(a)), 3.0);
      Append(segments,
             Line(at, Eigen::Vector3d(std::cos(a), std::sin(a), 0), 1, 0, kGrey, kYellow, rig));
      LineSegment3D& s = segments.back();
      const double z = s.position.z();
      s.length = 3.5 * z / rig.camera.fx;  // the 7 px primitive at 1280, scaled to 640
      // Along the viewing ray, so the left image sees the same outline: +-40 mm, 2.9 sigmas;
      // neighbours 97 mm apart.
      const double dz = (i % 2 ? 0.04 : -0.04) + (i >= step_at ? step : 0.0);
      s.position *= (z + dz) / z;
      s.disparity = rig.DisparityFromDepth(s.position.z());
      s.depth_sigma = s.position.z() * s.position.z() * 0.1 / (rig.camera.fx * rig.baseline);
    }
    return segments;
  };
  const std::vector<LineSegment3D> noisy = edge(8, 0);
  ContourLinkMeasure m;
  const auto lab = [](const Eigen::Vector3f& c) { return LinearRgbToLab(c); };
  ASSERT_EQ(TestContourLink(noisy[0], noisy[1], lab(kGrey), lab(kYellow), lab(kGrey), lab(kYellow),
                            ContourOptions{}, &m),
            ContourLinkTest::kPass);
  EXPECT_NEAR(m.noise_m, 3 * std::hypot(noisy[0].depth_sigma, noisy[1].depth_sigma), 1e-12);
  EXPECT_GT(m.distance_m, 4.5 * std::max(noisy[0].length, noisy[1].length));
  EXPECT_LT(m.distance_m, m.radius_m);
  std::vector<Contour> contours = BuildContours(noisy, ContourOptions{});
  ASSERT_EQ(contours.size(), 1u);
  EXPECT_TRUE(ChainIs(contours[0], 0, 8));
  // Without the allowance the same edge falls apart.
  ContourOptions off;
  off.noise_sigmas = 0;
  EXPECT_TRUE(BuildContours(noisy, off).empty());
  // A 0.3 m step behind the fourth segment: two contours of four.
  contours = BuildContours(edge(4, 0.3), ContourOptions{});
  ASSERT_EQ(contours.size(), 2u);
  SortByFirstSegment(contours);
  EXPECT_TRUE(ChainIs(contours[0], 0, 4));
  EXPECT_TRUE(ChainIs(contours[1], 4, 4));
}

// Two straight contours, 8 cm apart along y at 0.6 m, both along x.
std::vector<Contour> OppositeEdges(const Eigen::Vector3f& inner_a, const Eigen::Vector3f& inner_b,
                                   double tilt_b_deg = 0) {
  const double step = 0.003;
  std::vector<LineSegment3D> segments;
  Append(segments, Line({-0.03, -0.04, 0.6}, Eigen::Vector3d::UnitX(), 20, step, kGrey, inner_a));
  // Contour b turned by tilt_b about the joining direction (y) through its centre: its plane
  // with the joining vector turns by the same angle.
  const Eigen::Vector3d dir_b =
      Eigen::AngleAxisd(tilt_b_deg * kDeg, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d centre_b(-0.03 + 9.5 * step, 0.04, 0.6);
  Append(segments, Line(centre_b - 9.5 * step * dir_b, dir_b, 20, step, inner_b, kGrey));
  std::vector<Contour> contours = BuildContours(segments, ContourOptions{});
  SortByFirstSegment(contours);
  return contours;
}

TEST(EvaluatePair, OppositeEdgesOfAPlanarFaceAreCoplanarAndCocoloured) {
  const auto c = OppositeEdges(kYellow, kYellow);
  ASSERT_EQ(c.size(), 2u);
  const ContourRelation r = EvaluatePair(c[0], c[1], Rig(), RelationOptions{});
  EXPECT_FALSE(r.degenerate);
  EXPECT_LT(r.coplanarity_angle, 0.05 * kDeg);
  EXPECT_TRUE(r.coplanar);
  // The facing sides are the yellow ones; the outer (grey) sides do not count.
  EXPECT_LT(r.colour_distance, 1e-3);
  EXPECT_TRUE(r.cocoloured);
  // The common plane is z = 0.6: normal -z, towards the camera.
  EXPECT_GT(r.normal.dot(-Eigen::Vector3d::UnitZ()), std::cos(0.05 * kDeg)) << r.normal;
}

TEST(EvaluatePair, CoplanarityAngleIsTheTiltAndColourDistanceTheFacingSidesDeltaE) {
  for (double tilt : {5.0, 15.0}) {
    const auto c = OppositeEdges(kYellow, kBlue, tilt);
    ASSERT_EQ(c.size(), 2u);
    const RelationOptions options;  // max_coplanarity_angle 10 deg, max_colour_distance 20
    const ContourRelation r = EvaluatePair(c[0], c[1], Rig(), options);
    ASSERT_FALSE(r.degenerate);
    EXPECT_NEAR(r.coplanarity_angle / kDeg, tilt, 0.1) << tilt;
    EXPECT_EQ(r.coplanar, tilt <= options.max_coplanarity_angle) << tilt;
    EXPECT_NEAR(r.colour_distance, DeltaE(kYellow, kBlue), 1e-3);
    EXPECT_FALSE(r.cocoloured);
  }
}

TEST(EvaluatePair, CollinearTooCloseAndTooFarPairsAreDegenerate) {
  const double step = 0.003;
  std::vector<LineSegment3D> segments;
  Append(segments, Line({-0.10, 0.0, 0.6}, Eigen::Vector3d::UnitX(), 10, step, kGrey, kYellow));
  Append(segments, Line({0.05, 0.0, 0.6}, Eigen::Vector3d::UnitX(), 10, step, kGrey, kYellow));
  Append(segments, Line({-0.10, 0.4, 0.6}, Eigen::Vector3d::UnitX(), 10, step, kYellow, kGrey));
  std::vector<Contour> c = BuildContours(segments, ContourOptions{});
  SortByFirstSegment(c);
  ASSERT_EQ(c.size(), 3u);
  const RelationOptions options;
  EXPECT_TRUE(EvaluatePair(c[0], c[1], Rig(), options).degenerate) << "collinear";
  EXPECT_TRUE(EvaluatePair(c[0], c[2], Rig(), options).degenerate) << "0.4 m > max_distance";
  EXPECT_TRUE(EvaluatePair(c[0], c[0], Rig(), options).degenerate) << "the same contour";
  RelationOptions far = options;
  far.max_distance = 0.5;
  EXPECT_FALSE(EvaluatePair(c[0], c[2], Rig(), far).degenerate);
  EXPECT_TRUE(FindContourPairs(c, Rig(), options).empty());
}

TEST(FindContourPairs, APairWithAContourOnTheTableIsFlaggedAndOneAboveItIsNot) {
  const auto c = OppositeEdges(kYellow, kYellow);
  ASSERT_EQ(c.size(), 2u);
  StereoRig rig = Rig();
  // Both contours lie in the plane z = 0.6. A table plane 5 cm behind it: both are above it.
  rig.table_plane_in_cam = Eigen::Vector4d(0, 0, -1, 0.65);
  std::vector<ContourPair> pairs = FindContourPairs(c, rig, RelationOptions{});
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].a.value, 0);
  EXPECT_EQ(pairs[0].b.value, 1);
  EXPECT_FALSE(pairs[0].on_table);
  // The table plane through the contours: both lie on it.
  rig.table_plane_in_cam = Eigen::Vector4d(0, 0, -1, 0.6);
  pairs = FindContourPairs(c, rig, RelationOptions{});
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_TRUE(pairs[0].on_table);
  // Tilted about x so that only the contour at y = -0.04 lies within table_distance of it.
  const Eigen::Vector3d n = Eigen::Vector3d(0, 0.2, -1).normalized();
  const Eigen::Vector3d on_a(0, -0.04, 0.6);
  rig.table_plane_in_cam = Eigen::Vector4d(n.x(), n.y(), n.z(), -n.dot(on_a));
  pairs = FindContourPairs(c, rig, RelationOptions{});
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_TRUE(pairs[0].on_table) << "one contour on the table is enough";
  // No table known: never on the table.
  rig.table_plane_in_cam.reset();
  pairs = FindContourPairs(c, rig, RelationOptions{});
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_FALSE(pairs[0].on_table);
}

// Two parallel contours in the plane z = 0.6 (OppositeEdges, y = -0.04 and 0.04, x in [-0.03,
// 0.027]) and a third contour between them in the image, 10 segments along x at y = 0 from x =
// -0.02, at depth `z_between` (0.6: on their plane). Contours 0 and 1 are the pair, 2 the middle.
struct PairWithMiddle {
  std::vector<LineSegment3D> segments;
  std::vector<Contour> contours;
};
PairWithMiddle OppositeEdgesWithMiddle(double z_between, double middle_y = 0.0,
                                       double depth_sigma = 0.0) {
  const double step = 0.003;
  PairWithMiddle out;
  Append(out.segments,
         Line({-0.03, -0.04, 0.6}, Eigen::Vector3d::UnitX(), 20, step, kGrey, kYellow));
  Append(out.segments,
         Line({-0.03, 0.04, 0.6}, Eigen::Vector3d::UnitX(), 20, step, kYellow, kGrey));
  // On the viewing rays of the points (x, middle_y, 0.6), so that it covers the same image area
  // at any depth.
  const double s = z_between / 0.6;
  Append(out.segments, Line(Eigen::Vector3d(-0.02, middle_y, 0.6) * s, Eigen::Vector3d::UnitX(), 10,
                            step * s, kBlue, kGrey));
  for (LineSegment3D& seg : out.segments) seg.depth_sigma = depth_sigma;
  out.contours = BuildContours(out.segments, ContourOptions{});
  SortByFirstSegment(out.contours);
  return out;
}

bool HasPair(const std::vector<ContourPair>& pairs, int a, int b) {
  return std::any_of(pairs.begin(), pairs.end(),
                     [&](const ContourPair& p) { return p.a.value == a && p.b.value == b; });
}

TEST(FindContourPairs, APairWithOffPlaneContourPointsSeenBetweenItIsDroppedAndOneWithOnPlaneKept) {
  const RelationOptions options;  // between: 1 cm off the plane, 3 points
  struct Case {
    double z;
    double y;
    bool kept;
    const char* what;
  };
  for (const Case& c :
       {Case{0.6, 0.0, true, "on the plane"}, Case{0.605, 0.0, true, "5 mm behind, within 1 cm"},
        Case{0.55, 0.0, false, "5 cm in front"},
        Case{0.65, 0.0, false, "5 cm behind, seen through the plane"},
        Case{0.55, 0.1, true, "5 cm in front but beside the pair in the image"}}) {
    const PairWithMiddle m = OppositeEdgesWithMiddle(c.z, c.y);
    ASSERT_EQ(m.contours.size(), 3u) << c.what;
    ASSERT_EQ(m.contours[2].points.size(), 10u) << c.what;
    const std::vector<ContourPair> pairs = FindContourPairs(m.contours, m.segments, Rig(), options);
    EXPECT_EQ(HasPair(pairs, m.contours[0].id.value, m.contours[1].id.value), c.kept) << c.what;
    ContourRelation r = EvaluatePair(m.contours[0], m.contours[1], Rig(), options);
    ASSERT_TRUE(r.coplanar && r.cocoloured) << c.what;
    ContourViews(m.contours, m.segments).TestBetween(0, 1, options, r);
    EXPECT_TRUE(r.between_tested);
    EXPECT_EQ(r.points_between, c.y == 0.0 ? 10 : 0) << c.what;
    EXPECT_EQ(r.off_plane_between, c.kept ? 0 : 10) << c.what;
    EXPECT_EQ(r.seen_through, !c.kept) << c.what;
  }
}

TEST(FindContourPairs, OffPlaneDistanceAllowsForThePointsDepthNoiseAndTheTestCanBeOff) {
  // 2 cm in front of the plane; each point's depth noise 1 cm along the viewing ray, which is
  // nearly the plane's normal: allowed hypot(1 cm, 3 x 1 cm) = 3.2 cm.
  const PairWithMiddle m = OppositeEdgesWithMiddle(0.58, 0.0, 0.01);
  ASSERT_EQ(m.contours.size(), 3u);
  const int a = m.contours[0].id.value, b = m.contours[1].id.value;
  RelationOptions options;
  EXPECT_TRUE(HasPair(FindContourPairs(m.contours, m.segments, Rig(), options), a, b));
  options.between_noise_sigmas = 0;
  EXPECT_FALSE(HasPair(FindContourPairs(m.contours, m.segments, Rig(), options), a, b));
  // Without segments the points have no depth noise either.
  EXPECT_FALSE(HasPair(FindContourPairs(m.contours, Rig(), RelationOptions{}), a, b));
  options.between_min_points = 11;  // 10 points off the plane
  EXPECT_TRUE(HasPair(FindContourPairs(m.contours, m.segments, Rig(), options), a, b));
  options.between_min_points = 0;
  EXPECT_TRUE(HasPair(FindContourPairs(m.contours, m.segments, Rig(), options), a, b));
}

TEST(FindContourPairs, APairOnTheTableIsNotTestedForWhatLiesBetween) {
  const PairWithMiddle m = OppositeEdgesWithMiddle(0.55);
  StereoRig rig = Rig();
  rig.table_plane_in_cam = Eigen::Vector4d(0, 0, -1, 0.6);  // through the pair
  const std::vector<ContourPair> pairs =
      FindContourPairs(m.contours, m.segments, rig, RelationOptions{});
  ASSERT_TRUE(HasPair(pairs, m.contours[0].id.value, m.contours[1].id.value));
  for (const ContourPair& p : pairs) {
    if (p.a == m.contours[0].id && p.b == m.contours[1].id) {
      EXPECT_TRUE(p.on_table);
    }
  }
}

TEST(RecordEdgeLinkDecisions, APairSeenThroughIsRecordedAsOffPlaneBetweenAndCountsAddUp) {
  for (double z : {0.55, 0.6}) {
    const PairWithMiddle m = OppositeEdgesWithMiddle(z);
    ASSERT_EQ(m.contours.size(), 3u);
    const RelationOptions ro;
    const std::vector<ContourPair> pairs = FindContourPairs(m.contours, m.segments, Rig(), ro);
    const EdgeLinkDecisions d =
        RecordEdgeLinkDecisions(m.segments, m.contours, {}, Rig(), ContourOptions{}, ro);
    ASSERT_EQ(d.contour_pairs.size(), 3u);
    long kept = 0;
    for (const ContourPairDecision& p : d.contour_pairs) {
      const bool in_pairs = std::any_of(pairs.begin(), pairs.end(), [&](const ContourPair& q) {
        return q.a == p.a && q.b == p.b;
      });
      EXPECT_EQ(p.fate == ContourPairFate::kKept, in_pairs) << p.a.value << " " << p.b.value;
      kept += p.fate == ContourPairFate::kKept;
      if (p.a == m.contours[0].id && p.b == m.contours[1].id) {
        EXPECT_EQ(p.fate, z == 0.6 ? ContourPairFate::kKept : ContourPairFate::kOffPlaneBetween);
        EXPECT_EQ(p.relation.off_plane_between, z == 0.6 ? 0 : 10);
      }
    }
    const auto counts = d.PairCounts();
    long sum = 0;
    for (long n : counts) sum += n;
    EXPECT_EQ(sum, 3);
    EXPECT_EQ(kept, static_cast<long>(pairs.size()));
    EXPECT_EQ(counts[static_cast<int>(ContourPairFate::kOffPlaneBetween)], z == 0.6 ? 0 : 1);
    const nlohmann::json j = EdgeLinkDecisionsToJson(d);
    const nlohmann::json& c = j["contour_pairs"]["counts"];
    EXPECT_EQ(c["considered"].get<long>(), 3);
    EXPECT_EQ(c.value("off-plane between", 0L), z == 0.6 ? 0 : 1) << c.dump();
  }
}

}  // namespace
}  // namespace ecvgrasp
