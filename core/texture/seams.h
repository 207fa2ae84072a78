// SPDX-License-Identifier: MIT
// Seams: where two objects touch with parallel faces a few millimetres apart (boxes side by
// side), the texlets resolve the step between the faces but the surflings, a few texlets each,
// do not: a surfling straddling the seam sits halfway and surfaces chain across it. The edge
// branch sees the seam as a 3D contour whose two sides differ in colour. A print edge on one
// face looks the same in colour; what tells a seam apart is the step between the planes of the
// texlets on its two sides, fitted over the whole band along the contour, where the texlets'
// sub-millimetre noise averages out. Along a seam the texture branch cuts the texlets' 3D links,
// so neither surflings nor surfaces grow across it (DESIGN section 5, "Surfaces").
//
// A seam is the contour's straight line in the left image, extended beyond the contour's ends
// for as long as the texlets on its two sides stay on their own side's plane (contours often
// cover only part of a seam).
#pragma once

#include <Eigen/Core>
#include <ostream>
#include <vector>

#include "core/common/options.h"
#include "core/edges/contours.h"
#include "core/edges/matching.h"
#include "core/geometry/camera.h"
#include "core/texture/texlet.h"

namespace ecvgrasp {

// Distances in the left image are in grid spacings (the hex grid's column pitch), distances in
// 3D in grid spacings at the contour's depth (GridSpacingAt), so both scale with image size.
struct SeamOptions {
  bool enabled = true;
  double min_side_delta_e = 20.0;  // CIELAB Delta E between the contour's two side colours
  // RMS distance of the contour's left-image positions from their line, grid spacings: seams
  // between boxes are straight.
  double max_line_residual_spacings = 0.2;
  double band_spacings = 3.0;  // texlets within this of the line on each side: the side's band
  double gap_spacings = 0.75;  // ... except nearer than this (cells that straddle the line)
  // Each side's plane is fitted to the texlets 3D-linked to its band beside the contour, up to
  // this far from the line (and beyond the contour's ends), whose normals are within
  // face_angle_deg of the band's mean normal (the links alone may turn round a rounded crease).
  double face_spacings = 8.0;
  double face_angle_deg = 15.0;
  int min_side_texlets = 8;           // texlets on each side for the two plane fits
  double max_normal_angle_deg = 3.0;  // the two sides' planes are this parallel (at a crease
                                      // the texlet links break anyway)
  double min_step_spacings = 0.15;    // step between the two planes along the contour
  double max_step_spacings = 2.0;     // steps beyond this already break the texlet links
  double min_step_to_rms = 4.0;       // the step over each side's RMS distance to its plane
  // Extension beyond the contour's ends, in steps of half a grid spacing: a window of this half
  // length along the line must hold at least min_window_texlets texlets on each side, each
  // side's median distance to its own plane under half the step, to the other's over half.
  double window_spacings = 1.5;
  int min_window_texlets = 3;

  template <class V>
  void Visit(V&& v) {
    v("enabled", enabled, "cut texlet links along seams between touching objects");
    v("min_side_delta_e", min_side_delta_e,
      "CIELAB Delta E: a seam's two sides differ at least this; in [0, inf)");
    v("max_line_residual_spacings", max_line_residual_spacings,
      "grid spacings: RMS distance of a seam contour from its line; in (0, inf)");
    v("band_spacings", band_spacings,
      "grid spacings: band on each side fitted by a plane; in (0, inf)");
    v("gap_spacings", gap_spacings,
      "grid spacings: texlets nearer the line are left out; in [0, band_spacings)");
    v("face_spacings", face_spacings, "grid spacings: reach of each side's plane fit; in (0, inf)");
    v("face_angle_deg", face_angle_deg, "deg: texlet normals of a side's plane fit; in (0, 90]");
    v("min_side_texlets", min_side_texlets,
      "texlets: on each side for the plane fits; in [3, inf)");
    v("max_normal_angle_deg", max_normal_angle_deg,
      "deg: the two sides' planes are parallel; in (0, 90]");
    v("min_step_spacings", min_step_spacings,
      "grid spacings: smallest step between the sides; in (0, inf)");
    v("max_step_spacings", max_step_spacings,
      "grid spacings: largest step between the sides; in (min_step_spacings, inf)");
    v("min_step_to_rms", min_step_to_rms,
      "ratio: the step over each side's plane-fit RMS; in [0, inf)");
    v("window_spacings", window_spacings,
      "grid spacings: half length of an extension window; in (0, inf)");
    v("min_window_texlets", min_window_texlets,
      "texlets: per side in an extension window; in [1, inf)");
  }
  void Check() const;  // throws InputError("--set", "seams.<field>", ...)
};

struct Seam {
  ContourId contour;                            // the edge-branch contour it was found on
  Eigen::Vector2d a = Eigen::Vector2d::Zero();  // px, left image: the cut line's ends
  Eigen::Vector2d b = Eigen::Vector2d::Zero();  // (the contour's line, extended)
  double step = 0;                              // m, between the two sides' planes
  double side_delta_e = 0;                      // the contour's side colours' Delta E
  int side_texlets[2] = {0, 0};                 // texlets of the two plane fits
  bool operator==(const Seam& o) const;
};
std::ostream& operator<<(std::ostream& os, const Seam& s);

// The seams among the contours (the edge branch's, in the left camera frame; `segments` are
// the ones the contours index). Empty when !options.enabled.
std::vector<Seam> FindSeams(const std::vector<Contour>& contours,
                            const std::vector<LineSegment3D>& segments,
                            const std::vector<Texlet>& texlets, const HexGrid& grid,
                            const StereoRig& rig, const SeamOptions& options);

// Removes every 3D link between two texlets whose cell centres lie on opposite sides of a seam
// (the segment joining them crosses the seam's line); returns the number of links removed.
int CutLinksAcrossSeams(const std::vector<Seam>& seams, std::vector<Texlet>& texlets);

}  // namespace ecvgrasp
