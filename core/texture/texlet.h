// SPDX-License-Identifier: MIT
// Texlets: a hexagonal grid over the left image; per cell the mean colour, a robust disparity
// and, where enough pixels were matched, a 3D patch (centre, normal) with links to the grid
// neighbours that stay close in 3D.
#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <ostream>
#include <vector>

#include "core/common/options.h"
#include "core/geometry/camera.h"
#include "core/texture/ids.h"

namespace ecvgrasp {

// Pixel-valued options are given for a 1280 px wide image and scaled by width / 1280, so the
// same defaults describe the same scene at any resolution.
struct TexletOptions {
  double cell_radius = 6.0;          // px at 1280 width: hexagon centre-to-corner distance
  double min_valid_fraction = 0.6;   // of the cell's pixels with a valid disparity
  double min_cell_fraction = 0.5;    // of a full hexagon's area inside the image
  double inlier_tolerance = 1.0;     // px: disparity residual to the cell's plane fit
  double min_inlier_fraction = 0.6;  // of the valid pixels agreeing with the plane fit
  // Cell radii: the farthest reach of the pixels a texlet's normal is fitted to (adaptive; 1 =
  // always the cell alone). A texlet whose normal is too noisy for the links' angle test
  // (normal_sigma above link_max_angle_deg / link_noise_sigmas, the most noise that test allows
  // for) refits its plane to the valid pixels on it (within inlier_tolerance of the latest
  // plane) within a reach growing by half a cell radius, until its normal_sigma fits, the reach
  // is this, or the wider plane fits worse than the cell's (normal_support_rms_ratio). Its
  // position, disparity and depth_sigma stay the cell's own (but see
  // normal_support_position_sigmas). Near, well-textured texlets keep
  // the cell alone; at 2-3 m and 640x480 one cell's normal is mostly noise (29 / 48 deg median
  // error on the scale suite). A fixed support of 2 moved two GraspDemo checks past their
  // thresholds, as does this one without the RMS stop: near a fold the wider plane takes in the
  // other face's first pixels.
  double normal_support = 4.0;
  // Ratio: the adaptive support stops growing when the wider plane's RMS disparity residual
  // exceeds this times the cell's (at least disparity_sigma): it reaches over a fold.
  double normal_support_rms_ratio = 1.5;
  // Sigmas: a texlet whose support widened takes its disparity, position, depth_sigma and normal
  // from the wider plane (unpinned) where that plane's disparity at the cell's centroid is within
  // this many of the cell's own disparity noise of the cell's; farther off, it took in another
  // surface and the cell's own stay. 0 = always the cell's own. On the scale suite (640x480) 3
  // takes the median texlet depth error at 1.2 / 2 / 3 m from 1.28 / 7.0 / 26.2 mm to 0.41 / 3.9 /
  // 22.5 mm and the table at 2 m from 19% to 77% in one surface.
  double normal_support_position_sigmas = 3.0;
  // A 3D link survives when the centres are at most this many grid spacings apart, the
  // spacing being the 3D length of one cell step at the pair's mean depth.
  double link_max_spacings = 3.0;
  bool link_use_orientation = true;  // also require similar normals for a 3D link
  double link_max_angle_deg = 20.0;  // deg: normal difference allowed across a 3D link
  // Offset between the two texlets' planes where they meet (the midpoint of the centres), in
  // grid spacings: a curved surface has none, two parallel faces a few mm apart do.
  double link_max_step_spacings = 0.25;
  // Each link test allows, on top of its threshold, this many standard deviations of the two
  // texlets' own noise (depth_sigma, normal_sigma), added in quadrature: a link is cut when
  // the measure exceeds sqrt(threshold^2 + (link_noise_sigmas * sigma)^2); the angle's
  // allowance is at most link_max_angle_deg (box folds stay cut). Depth noise grows as
  // Z^2 sigma_d / (f B) and normal noise as Z / B over smaller cells, so fixed thresholds that
  // fit 0.6 m at 1280x960 cut every link at 3 m or at 640x480 (issue 11). 0 = the thresholds
  // alone.
  double link_noise_sigmas = 3.0;
  // px: the least disparity noise per pixel a cell's fit assumes (its residuals can be smaller
  // where SGBM's smoothing flattens weak texture); sets depth_sigma and normal_sigma.
  double disparity_sigma = 0.1;
  // px/px per (px/px)^2: the disparity gradient's own noise on a slanted surface, per image axis:
  // slant_gradient_noise |g|^2 for a plane of gradient g (px/px) fitted to one cell, falling as
  // 1 / reach over a wider support (in cell radii). SGBM's fronto-parallel window and smoothness
  // bend a slanted face's disparities over regions of about a cell, so the cell's own residuals
  // do not show it (a cluster-robust estimate from them changes nothing). On the demo scenes the
  // median gradient error is 0.01 px/px on the table (|g| 0.17), 0.03-0.04 on box faces (0.2-0.27)
  // and 0.13 on the standing saltbox's shadowed face (0.45, seen at 66 deg): 0.5 |g|^2 matches
  // the boxes, and makes those texlets widen their support (normal_support). 0 = off, the
  // default: 0.5 halves the median texlet normal error on the demo box faces (the shadowed face
  // 11.1 -> 5.8 deg, the others 4-6 -> 2-4 deg) and with surflings.join_small_pools takes the
  // shadowed face to 55% in two surfaces (32% without), but demo/double_touching's two boxes then
  // share a surface (a surfling straddles the seam's end) and the near table's pinned
  // disparities become a surface of their own; with those fixed (session note s5-shadow),
  // GraspDemo's s2EGA1 contact normals are 18 deg off (15 allowed).
  double slant_gradient_noise = 0.0;

  template <class V>
  void Visit(V&& v) {
    v("cell_radius", cell_radius, "px at 1280 width: hexagon radius; in [2, 64]");
    v("min_valid_fraction", min_valid_fraction,
      "fraction: of cell pixels with disparity; in [0, 1]");
    v("min_cell_fraction", min_cell_fraction, "fraction: of a hexagon inside the image; in [0, 1]");
    v("inlier_tolerance", inlier_tolerance,
      "px: disparity residual to the cell plane; in (0, inf)");
    v("min_inlier_fraction", min_inlier_fraction,
      "fraction: of valid pixels on the cell plane; in [0, 1]");
    v("normal_support", normal_support,
      "cell radii: farthest reach of the pixels a noisy normal is refitted to (1 = the cell "
      "alone); in [1, 4]");
    v("normal_support_rms_ratio", normal_support_rms_ratio,
      "ratio: wider plane's RMS residual over the cell's that stops the support growing; "
      "in [1, inf)");
    v("normal_support_position_sigmas", normal_support_position_sigmas,
      "sigmas: a widened texlet's disparity comes from the wider plane when within this many of "
      "the cell's noise (0 = always the cell's); in [0, inf)");
    v("link_max_spacings", link_max_spacings,
      "grid spacings: max 3D distance of a link; in (0, inf)");
    v("link_use_orientation", link_use_orientation, "links also need similar normals");
    v("link_max_angle_deg", link_max_angle_deg,
      "deg: max normal change across a link; in (0, 180]");
    v("link_max_step_spacings", link_max_step_spacings,
      "grid spacings: max offset of the two planes where a link meets; in (0, inf)");
    v("link_noise_sigmas", link_noise_sigmas,
      "sigmas: the texlets' own depth and normal noise allowed on top of each link threshold, "
      "in quadrature (0 = off); in [0, inf)");
    v("disparity_sigma", disparity_sigma,
      "px: least disparity noise per pixel assumed in a cell's plane fit; in [0, inf)");
    v("slant_gradient_noise", slant_gradient_noise,
      "px/px per (px/px)^2: disparity-gradient noise of a slanted cell, times |gradient|^2, "
      "falling as 1 / reach (0 = off); in [0, inf)");
  }
  void Check() const;  // throws InputError("--set", "texlets.<field>", ...)
};

// Grid direction k of a cell's six neighbours: E, NE, NW, W, SW, SE (image y down).
constexpr int kHexDirections = 6;

struct Texlet {
  TexletId id;
  int grid_row = 0;  // hex grid cell (offset coordinates, odd rows shifted right)
  int grid_col = 0;
  Eigen::Vector2d cell_centre = Eigen::Vector2d::Zero();  // px, left image, the hexagon centre
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();        // px, centroid of the pixels used in 3D
  Eigen::Vector3f colour = Eigen::Vector3f::Zero();       // linear RGB mean over the cell
  double disparity = 0;       // px at `pixel` (the cell's disparity plane, or its widened one)
  double valid_fraction = 0;  // of the cell's pixels with a valid disparity
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, left camera frame
  Eigen::Vector3d normal = -Eigen::Vector3d::UnitZ();  // unit, towards the camera
  double confidence = 0;  // [0,1]: valid fraction x plane inlier fraction
  double plane_rms = 0;   // px: RMS disparity residual of the inliers to the cell plane
  // Standard deviations from the cell plane's fit (its residuals, at least
  // TexletOptions::disparity_sigma, neighbouring pixels counted as correlated, plus
  // slant_gradient_noise on the gradient): of the depth of
  // `position` (m, Z^2 sigma_d / (f B)) and of the normal's direction (rad).
  double depth_sigma = 0;
  double normal_sigma = 0;
  // Grid neighbours that are texlets too, per direction (invalid id where none).
  std::array<TexletId, kHexDirections> grid_neighbours{};
  // The grid neighbours that stay close (and similarly oriented) in 3D, ascending ids.
  std::vector<TexletId> neighbours;
  SurflingId surfling;    // set by BuildSurflings; invalid when its pool was too small
  bool on_table = false;  // on or below the table plane (not graspable, kept for display)

  bool operator==(const Texlet& o) const;
};
std::ostream& operator<<(std::ostream& os, const Texlet& t);

// The hexagonal grid for an image size and options.
struct HexGrid {
  double radius = 6;     // px, centre to corner
  double col_pitch = 0;  // px, sqrt(3) radius
  double row_pitch = 0;  // px, 1.5 radius
  int rows = 0;
  int cols = 0;

  static HexGrid For(int width, int height, const TexletOptions& options);
  Eigen::Vector2d Centre(int row, int col) const;
  // Neighbour cell in direction k (may be outside the grid).
  void Neighbour(int row, int col, int k, int& nrow, int& ncol) const;
  bool Contains(int row, int col) const { return row >= 0 && col >= 0 && row < rows && col < cols; }
  // Nearest cell centre to pixel centre (u, v).
  void CellOf(double u, double v, int& row, int& col) const;
  // Hexagon corners (pointy top), px, for drawing.
  std::vector<Eigen::Vector2d> Polygon(int row, int col) const;
};

// 3D length (m) of one grid step at depth z (m) for a fronto-parallel surface.
double GridSpacingAt(const HexGrid& grid, const StereoRig& rig, double z);

// What a 3D link between two grid-neighbouring texlets is decided on, in the options' units.
// Each is what exceeds the two texlets' noise allowance (link_noise_sigmas standard deviations,
// removed in quadrature: sqrt(max(0, x^2 - (k sigma)^2))), so a link is cut exactly when a
// measure is above its option.
struct TexletLinkMeasure {
  double distance_spacings = 0;  // centre distance / grid spacing at their mean depth
  double angle_deg = 0;          // between the normals
  double step_spacings = 0;      // plane offset where they meet / grid spacing there
};
// What of a measured x (>= 0) exceeds a noise allowance, both in the same unit:
// sqrt(max(0, x^2 - noise^2)). x beyond it exceeds a threshold T exactly when
// x > sqrt(T^2 + noise^2).
double BeyondNoise(double x, double noise);

// The tests in the order they are applied; a link is cut by the first that fails.
enum class TexletLinkTest { kPass, kDistance, kNormalAngle, kStep };
// Measures the pair and applies link_max_spacings, link_max_angle_deg (when
// link_use_orientation) and link_max_step_spacings; the one decision ExtractTexlets uses.
TexletLinkTest TestTexletLink(const Texlet& a, const Texlet& b, const HexGrid& grid,
                              const StereoRig& rig, const TexletOptions& options,
                              TexletLinkMeasure* measure = nullptr);

// The texlets of the left image that have a valid 3D patch, with their grid neighbours and 3D
// links. `disparity` follows core/stereo/disparity.h (CV_32F px, NaN invalid).
std::vector<Texlet> ExtractTexlets(const cv::Mat& left_bgr, const cv::Mat& disparity,
                                   const StereoRig& rig, const TexletOptions& options);

}  // namespace ecvgrasp
