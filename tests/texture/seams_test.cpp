// SPDX-License-Identifier: MIT
// Seams on synthetic texlets with exactly known geometry: two parallel faces 2.5 mm apart that
// meet along a slanted line (two boxes side by side), seen through a contour that covers only a
// part of the line; against it, a print edge on one face, a step lost in noise, and a crease.
#include "core/texture/seams.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/common/errors.h"
#include "core/common/units.h"
#include "core/geometry/colour.h"

namespace ecvgrasp {
namespace {

const Eigen::Vector3f kGrey(0.2f, 0.2f, 0.2f);
const Eigen::Vector3f kYellow(0.8f, 0.7f, 0.1f);

// The faces meet along u = SeamU(v) for v in [kTop, kBottom]; face A (left) also rises above
// kTop up to kTopA (the taller box); nothing right of the line above kTop or below kBottom.
constexpr double kTop = 300, kBottom = 600, kTopA = 200, kLeft = 480, kRight = 820;
double SeamU(double v) { return 650 + 0.08 * (v - 450); }

struct Faces {
  StereoRig rig;
  HexGrid grid;
  std::vector<Texlet> texlets;
  std::vector<int> face;  // per texlet: 0 = A, 1 = B
  std::vector<LineSegment3D> segments;
  std::vector<Contour> contours;
};

// Face A: the plane through (0, 0, 0.6) m facing the camera and tilted up like a box front seen
// from above; face B: face A moved `step` m towards the camera along its normal, then turned by
// `tilt_deg` about `normal_b_tilt_axis`. Texlet positions carry `noise` m along the normal.
// With `top_c_deg` > 0, right of the line above kTop is face C (face index 2), B's box's top:
// B turned by that angle about the image rows' axis where B meets the line at kTop.
Faces MakeFaces(double step, double noise, const Eigen::Vector3d& normal_b_tilt_axis = {0, 1, 0},
                double tilt_deg = 0, unsigned seed = 7, double top_c_deg = 0) {
  Faces f;
  f.grid = HexGrid::For(f.rig.camera.width, f.rig.camera.height, TexletOptions{});
  const Eigen::Vector3d na = Eigen::Vector3d(0, -0.5, -1).normalized();
  const Eigen::Vector3d pa(0, 0, 0.6);
  const Eigen::Vector3d nb =
      Eigen::AngleAxisd(tilt_deg * kDegToRad, normal_b_tilt_axis.normalized()) * na;
  // B meets A's offset copy along the seam's middle: through pa + step * na.
  const Eigen::Vector3d pb = pa + step * na;
  const Eigen::Vector3d ray_top = f.rig.camera.RayZ1(SeamU(kTop), kTop);
  const Eigen::Vector3d pc = nb.dot(pb) / nb.dot(ray_top) * ray_top;
  const Eigen::Vector3d nc =
      Eigen::AngleAxisd(-top_c_deg * kDegToRad, Eigen::Vector3d::UnitX()) * nb;
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0, 1);
  std::vector<int> index(static_cast<size_t>(f.grid.rows) * f.grid.cols, -1);
  for (int row = 0; row < f.grid.rows; ++row) {
    for (int col = 0; col < f.grid.cols; ++col) {
      const Eigen::Vector2d c = f.grid.Centre(row, col);
      if (c.x() < kLeft || c.x() > kRight || c.y() < kTopA || c.y() > kBottom) continue;
      const bool right = c.x() > SeamU(c.y());
      const bool top = right && c.y() < kTop;
      if (top && top_c_deg <= 0) continue;
      const Eigen::Vector3d& n = top ? nc : right ? nb : na;
      const Eigen::Vector3d& p0 = top ? pc : right ? pb : pa;
      const Eigen::Vector3d ray = f.rig.camera.RayZ1(c.x(), c.y());
      Texlet t;
      t.id = TexletId(static_cast<int>(f.texlets.size()));
      t.grid_row = row;
      t.grid_col = col;
      t.cell_centre = t.pixel = c;
      t.position = n.dot(p0) / n.dot(ray) * ray + noise * gauss(rng) * n;
      t.normal = (n + 0.02 * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng))).normalized();
      t.colour = right ? kYellow : kGrey;
      index[row * f.grid.cols + col] = t.id.value;
      f.texlets.push_back(t);
      f.face.push_back(top ? 2 : right ? 1 : 0);
    }
  }
  // 3D links to every grid neighbour, across the seam too (a 2.5 mm step is well within the
  // texlets' link distance, as in a real render).
  for (Texlet& t : f.texlets) {
    for (int k = 0; k < kHexDirections; ++k) {
      int nr, nc;
      f.grid.Neighbour(t.grid_row, t.grid_col, k, nr, nc);
      if (!f.grid.Contains(nr, nc) || index[nr * f.grid.cols + nc] < 0) continue;
      t.grid_neighbours[k] = TexletId(index[nr * f.grid.cols + nc]);
      t.neighbours.push_back(t.grid_neighbours[k]);
    }
    std::sort(t.neighbours.begin(), t.neighbours.end());
  }
  return f;
}

// A contour on the seam for v in [v0, v1], one segment every 6 px, halfway between the faces,
// its sides grey and yellow. Its segments for v in [measured_v0, measured_v1] are measured ones
// (left_index set, as matching gives them); the others are contour bridges (left_index -1). By
// default none is measured, and the seam is tested on the whole contour.
void AddSeamContour(Faces& f, double v0, double v1, double step, double measured_v0 = 1,
                    double measured_v1 = 0) {
  Contour c;
  c.id = ContourId{static_cast<int>(f.contours.size())};
  const Eigen::Vector3d na = Eigen::Vector3d(0, -0.5, -1).normalized();
  for (double v = v1; v >= v0; v -= 6) {
    LineSegment3D s;
    s.position_left = {SeamU(v), v};
    const Eigen::Vector3d ray = f.rig.camera.RayZ1(SeamU(v), v);
    // Halfway between the faces.
    s.position = (na.dot(Eigen::Vector3d(0, 0, 0.6)) + 0.5 * step) / na.dot(ray) * ray;
    s.colour_left = kYellow;
    s.colour_right = kGrey;
    if (v >= measured_v0 && v <= measured_v1) s.left_index = static_cast<int>(f.segments.size());
    c.segments.push_back(static_cast<int>(f.segments.size()));
    c.points.push_back(s.position);
    f.segments.push_back(s);
  }
  for (const auto& p : c.points) c.centre += p;
  c.centre /= static_cast<double>(c.points.size());
  c.colour_left = kYellow;
  c.colour_right = kGrey;
  f.contours.push_back(c);
}

int LinksBetweenFaces(const Faces& f) {
  int n = 0;
  for (const Texlet& t : f.texlets) {
    for (TexletId j : t.neighbours)
      n += t.id.value < j.value && f.face[t.id.value] != f.face[j.value];
  }
  return n;
}

int Links(const Faces& f) {
  int n = 0;
  for (const Texlet& t : f.texlets) n += static_cast<int>(t.neighbours.size());
  return n / 2;
}

TEST(Seams, TwoParallelFacesAStepApartGiveOneSeamExtendedToTheirCommonHeight) {
  Faces f = MakeFaces(0.0025, 0.0003);
  // The contour covers 80 of the 300 px the faces share.
  AddSeamContour(f, 420, 500, 0.0025);
  const std::vector<Seam> seams =
      FindSeams(f.contours, f.segments, f.texlets, f.grid, f.rig, SeamOptions{});
  ASSERT_EQ(seams.size(), 1u);
  const Seam& s = seams[0];
  EXPECT_EQ(s.contour.value, 0);
  EXPECT_NEAR(s.step, 0.0025, 0.0003) << s;
  EXPECT_NEAR(s.side_delta_e, DeltaE(kGrey, kYellow), 1e-3);
  // Along the line, from where face B starts to where both end, within one and a half grid
  // spacings (the extension's window and stride).
  const double tol = 1.5 * f.grid.col_pitch;
  EXPECT_NEAR(std::min(s.a.y(), s.b.y()), kTop, tol) << s;
  EXPECT_NEAR(std::max(s.a.y(), s.b.y()), kBottom, tol) << s;
  // On the line.
  for (const Eigen::Vector2d& e : {s.a, s.b}) EXPECT_NEAR(e.x(), SeamU(e.y()), 1.0) << s;

  // Cutting removes exactly the links between the faces.
  const int total = Links(f), between = LinksBetweenFaces(f);
  ASSERT_GT(between, 40);
  const int cut = CutLinksAcrossSeams(seams, f.texlets);
  EXPECT_EQ(cut, between);
  EXPECT_EQ(LinksBetweenFaces(f), 0);
  EXPECT_EQ(Links(f), total - between) << "links within a face were cut";
}

TEST(Seams, AContourBridgedPastTheCornerIsTestedOnItsMeasuredRun) {
  // Above kTop, right of the line, is face C (B's box's top, 60 deg from B). The contour's
  // measured segments cover v 420-500; contour bridges carry it on up to v 230, where its right
  // side is face C. Its measured run sees A and B and gives the seam, extended by the windows
  // down to where the faces end and up to where B ends.
  Faces f = MakeFaces(0.0025, 0.0003, {0, 1, 0}, 0, 7, 60);
  AddSeamContour(f, 230, 500, 0.0025, 420, 500);
  const std::vector<Seam> seams =
      FindSeams(f.contours, f.segments, f.texlets, f.grid, f.rig, SeamOptions{});
  ASSERT_EQ(seams.size(), 1u);
  const Seam& s = seams[0];
  EXPECT_NEAR(s.step, 0.0025, 0.0003) << s;
  const double tol = 1.5 * f.grid.col_pitch;
  EXPECT_NEAR(std::min(s.a.y(), s.b.y()), kTop, tol) << s;
  EXPECT_NEAR(std::max(s.a.y(), s.b.y()), kBottom, tol) << s;

  // The same contour with every segment measured is tested whole: its right side mixes B and C,
  // no plane fits it, and there is no seam. This is what the runs are for.
  Faces whole = MakeFaces(0.0025, 0.0003, {0, 1, 0}, 0, 7, 60);
  AddSeamContour(whole, 230, 500, 0.0025, 230, 500);
  EXPECT_TRUE(
      FindSeams(whole.contours, whole.segments, whole.texlets, whole.grid, whole.rig, SeamOptions{})
          .empty());
}

TEST(Seams, APrintEdgeOnOneFaceIsNoSeam) {
  // The same colours and contour, the same plane on both sides.
  Faces f = MakeFaces(0.0, 0.0003);
  AddSeamContour(f, 420, 500, 0.0);
  EXPECT_TRUE(FindSeams(f.contours, f.segments, f.texlets, f.grid, f.rig, SeamOptions{}).empty());
}

TEST(Seams, AStepLostInTheNoiseIsNoSeam) {
  // 2.5 mm against 1 mm of texlet noise: under min_step_to_rms (4) times the scatter.
  Faces f = MakeFaces(0.0025, 0.001);
  AddSeamContour(f, 420, 500, 0.0025);
  EXPECT_TRUE(FindSeams(f.contours, f.segments, f.texlets, f.grid, f.rig, SeamOptions{}).empty());
}

TEST(Seams, AStepBelowMinStepIsNoSeam) {
  // 0.3 mm (a label's thickness) measured well above its 0.02 mm noise, but under
  // min_step_spacings (0.15 grid spacings, ~0.8 mm at 0.6 m).
  Faces f = MakeFaces(0.0003, 0.00002);
  AddSeamContour(f, 420, 500, 0.0003);
  EXPECT_TRUE(FindSeams(f.contours, f.segments, f.texlets, f.grid, f.rig, SeamOptions{}).empty());
  SeamOptions fine;
  fine.min_step_spacings = 0.02;
  EXPECT_EQ(FindSeams(f.contours, f.segments, f.texlets, f.grid, f.rig, fine).size(), 1u);
}

TEST(Seams, FacesMeetingAtACreaseAreNoSeam) {
  // Face B turned by 20 deg about the seam: not parallel, the texlet links break there anyway.
  Faces f = MakeFaces(0.0, 0.0003, {0.08, 1, 0}, 20);
  AddSeamContour(f, 420, 500, 0.0);
  EXPECT_TRUE(FindSeams(f.contours, f.segments, f.texlets, f.grid, f.rig, SeamOptions{}).empty());
}

TEST(Seams, AContourWhoseSidesAgreeInColourOrThatIsDisabledGivesNone) {
  Faces f = MakeFaces(0.0025, 0.0003);
  AddSeamContour(f, 420, 500, 0.0025);
  SeamOptions off;
  off.enabled = false;
  EXPECT_TRUE(FindSeams(f.contours, f.segments, f.texlets, f.grid, f.rig, off).empty());
  f.contours[0].colour_left = f.contours[0].colour_right;
  EXPECT_TRUE(FindSeams(f.contours, f.segments, f.texlets, f.grid, f.rig, SeamOptions{}).empty());
  EXPECT_EQ(CutLinksAcrossSeams({}, f.texlets), 0);
}

TEST(Seams, NonsenseOptionsAreRejectedNamingTheField) {
  SeamOptions o;
  o.gap_spacings = 5;  // beyond band_spacings
  try {
    o.Check();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "seams.gap_spacings");
  }
}

}  // namespace
}  // namespace ecvgrasp
