// SPDX-License-Identifier: MIT
// Ground-truth helpers shared by the edge-branch scene tests: depth error against the
// renderer's depth, object attribution of contours by ground-truth ids, box edges in the
// camera frame, and contour coverage of a true edge.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "core/edges/edge_branch.h"
#include "core/io/stereo_frame.h"
#include "core/scene/scene.h"

namespace ecvgrasp::testing {

// Smallest |z - gt| over a (2r+1)^2 window of ground-truth depth around pixel (u, v): edges sit
// on depth discontinuities, where the pixel itself may show the surface behind.
double NearestSurfaceDepthError(const cv::Mat& depth, double u, double v, double z, int r = 2);

double Median(std::vector<double> v);  // 1e9 when empty

struct Edge3D {
  Eigen::Vector3d a, b;  // left camera frame, m
};

// The four top edges of a box object in the left camera frame, in order around the top face
// (edges k and k + 2 are opposite). The top face is the face whose outward normal is nearest
// the world's up (+z), so a lying box works too.
std::array<Edge3D, 4> TopEdgesInCam(const Scene& scene, int object);

// Points every `step` m along an edge, `margin` m away from its ends, that the left camera
// sees (inside the image, ground-truth depth within 2 mm in a 3x3 window).
std::vector<Eigen::Vector3d> VisibleSamples(const Edge3D& e, const StereoFrame& frame,
                                            double margin = 0.012, double step = 0.002);

// Whether the edge's midpoint is seen by the left camera (not occluded, inside the image).
bool MidpointVisible(const Edge3D& e, const StereoFrame& frame);

// Points every `step` m along the top rim of a cylinder object (left camera frame) that the
// left camera sees (as VisibleSamples).
std::vector<Eigen::Vector3d> VisibleRimSamples(const Scene& scene, int object,
                                               const StereoFrame& frame, double step = 0.002);

// The contour that covers most samples (a contour point within `tol` m), and that fraction.
std::pair<int, double> BestCover(const std::vector<Contour>& contours,
                                 const std::vector<Eigen::Vector3d>& samples, double tol);

// One character per sample, for the tests' printed diagnostics: '#' covered by contour `best`
// (within `tol` m), 'c' by another contour only, '.' by none.
std::string CoverMap(const std::vector<Contour>& contours,
                     const std::vector<Eigen::Vector3d>& samples, double tol, int best);

// Ground-truth object of a contour: the most frequent object index (ids - 2) over its points,
// each point voting for the id of the pixel (in a 5x5 window around its left-image projection)
// whose depth is nearest its own; -1 for the table (id 1) or nothing. With `table_votes` a
// table pixel counts as a vote for -1, so table contours attribute to it.
int ContourObject(const Contour& c, const StereoFrame& frame, bool table_votes = false);

bool HasPair(const std::vector<ContourPair>& pairs, int a, int b);

}  // namespace ecvgrasp::testing
