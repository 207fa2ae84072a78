// SPDX-License-Identifier: MIT
// Bridges across print (issue 11 item 3): where print touches an object's outline, the outline
// loses its 2D primitives (a printed stripe or letters a few pixels inside the outline merge
// with it at the filter's scale, or make it i2D), and the contour breaks. Two segments that lie
// on one straight line in the left image, with a gap between them, define a 3D line (disparity
// is affine along the image of a 3D line). Its image position and disparity are fitted to the
// segments on it on both sides of the gap: the disparity line that most of them agree with, so
// one end's disparity error (1-2 px on a near-horizontal outline, where print shifts one view's
// primitive) is not copied into the whole gap. Where the line ends at a corner with a line that
// is better conditioned in disparity (at a larger angle to the epipolar lines, as a box's side
// edges are to its near-horizontal back edge), the corner's disparity from that line is a
// sample too, weighted by its conditioning, and bridge positions go on from the line's last
// segment to the corner. Where two bridged lines give the same positions, the one with more
// segments on it keeps them. At every primitive length along the gap, the
// outline is confirmed there when both images show a colour step across the line at the
// predicted position and the two views' colours agree on at least one side (the side that
// print does not touch: at an outline, print changes the object's side, not the background).
// Confirmed positions become bridge segments (left_index and right_index -1) that
// BuildContours links like any other.
#pragma once

#include <vector>

#include "core/edges/contours.h"
#include "core/io/stereo_frame.h"

namespace ecvgrasp {

// Bridge segments for the gaps between `segments` (a matched segment set, left camera frame).
// `colour_offset_px`: px, the side colour offset of the primitives (sides sampled this far
// from the line, as EdgePrimitive2D's). Uses options.bridge_*, max_colour_distance and
// min_segments (the fewest segments of a line that gives a corner);
// returns nothing when options.bridge_max_distance is 0. Deterministic: the same inputs give
// the same bridges in the same order.
std::vector<LineSegment3D> BridgeContourGaps(const StereoFrame& frame,
                                             const std::vector<LineSegment3D>& segments,
                                             const ContourOptions& options,
                                             double colour_offset_px);

}  // namespace ecvgrasp
