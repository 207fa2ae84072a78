// SPDX-License-Identifier: MIT
// Surflings: texlets pooled by colour similarity along their 3D links (transitively, by
// union-find), each pool split by k-means on 3D position into subsets of about `target`
// texlets; a plane fit of each subset gives its 6D pose, length and width.
#pragma once

#include <Eigen/Core>
#include <ostream>
#include <vector>

#include "core/common/options.h"
#include "core/geometry/camera.h"
#include "core/texture/ids.h"
#include "core/texture/texlet.h"

namespace ecvgrasp {

struct SurflingOptions {
  double colour_delta_e = 10.0;  // CIELAB Delta E (CIE76) allowed across a pooled link
  int target_texlets = 7;        // k = ceil(pool size / target) for the k-means split
  // Every surfling has between min_texlets and max_texlets texlets: k-means clusters above
  // the maximum are bisected along their principal axis, clusters below the minimum merge
  // into the nearest cluster of their pool. Pools still smaller than min_texlets after
  // join_small_pools are dropped (their texlets belong to no surfling), since a plane through
  // fewer points says nothing.
  int min_texlets = 3;
  int max_texlets = 10;
  // A colour pool smaller than min_texlets (a printed letter's few texlets, a mixed colour at a
  // print edge) first joins the neighbouring pool it shares the most 3D links with (ties: the
  // closest colour across a link), repeated while a small pool has a link out of it, so that
  // print leaves fewer holes in a face's surflings. Off by default. With fold_split_sigmas = 3
  // (issue 11): demo/single_standing's shadowed face, the two largest surfaces' cover 31% ->
  // 44% of its pixels, its best surface 39% -> 45% of its texlets; demo/double_touching face 4
  // 76% -> 97%; demo/lying_box's side purity 0.91 -> 0.96; the scale suite's large faces at
  // 0.6 m 640x480 72-86% -> 89-99%. But it also pools the texlets along a fold's ridge: with
  // texlet links across a fold their planes tilt the surflings next to it by 4 deg
  // (LinkDecisions.WithTexletLinksAcrossTheFoldItsSurflingLinksAreCutAtItsAngle allows 3).
  bool join_small_pools = false;
  // A cluster whose texlets lie on no plane straddles a fold (two faces pooled through a chain of
  // tilted texlets along the edge): when its plane fit's RMS distance exceeds this many times its
  // texlets' depth noise (depth_sigma, and at least 0.1 grid spacings), it is split in two by its
  // texlets' normals, and a part under min_texlets leaves its texlets in no surfling. On the
  // texture test scenes a planar cluster's RMS is under 0.05 spacings, a straddling one's
  // 0.1-0.45; 3 keeps demo/lying_box's side to its face (purity 0.86 -> 0.96 with
  // join_small_pools). 0 = off, the default: on its own it changes the surflings enough that
  // the near table, which SGBM pins at the search range's largest disparity (nearer than
  // z_min), becomes a fronto-parallel surface of 40 texlets (TableSurfaceIsTable...), and
  // masking those pixels moves the fold test's surfling angles past 3 deg.
  double fold_split_sigmas = 0.0;
  int kmeans_iterations = 20;  // Lloyd iterations at most
  int seed = 1;                // std::mt19937 seed for the k-means initialisation

  template <class V>
  void Visit(V&& v) {
    v("colour_delta_e", colour_delta_e,
      "CIELAB Delta E: max colour difference in a pool; in [0, inf)");
    v("target_texlets", target_texlets,
      "texlets: k-means target size of a surfling; in [min_texlets, max_texlets]");
    v("min_texlets", min_texlets,
      "texlets: smallest surfling (smaller pools are dropped); in [1, inf)");
    v("max_texlets", max_texlets, "texlets: largest surfling, at least 2 * min_texlets - 1");
    v("join_small_pools", join_small_pools,
      "pools under min_texlets join the neighbour pool they share most 3D links with");
    v("fold_split_sigmas", fold_split_sigmas,
      "sigmas: plane-fit RMS over depth noise beyond which a surfling is split at a fold "
      "(0 = off); in [0, inf)");
    v("kmeans_iterations", kmeans_iterations,
      "iterations: k-means iterations at most; in [1, inf)");
    v("seed", seed, "k-means initialisation seed");
  }
  void Check() const;  // throws InputError("--set", "surflings.<field>", ...)
};

struct Surfling {
  SurflingId id;
  std::vector<TexletId> texlets;  // members, ascending
  int pool = -1;                  // colour pool it was split from
  // 6D pose in the left camera frame: centre, unit normal towards the camera, unit in-plane
  // principal axis (the length direction); minor = normal x major.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();       // m
  Eigen::Vector3d normal = -Eigen::Vector3d::UnitZ();     // unit
  Eigen::Vector3d major_axis = Eigen::Vector3d::UnitX();  // unit, in the plane
  double length = 0;  // m, extent along major_axis (texlet centres plus one grid spacing)
  double width = 0;   // m, extent along the minor axis (same)
  Eigen::Vector3f colour = Eigen::Vector3f::Zero();  // linear RGB, mean of the texlets
  double confidence = 0;                             // mean texlet confidence
  // Standard deviations propagated from the member texlets' depth_sigma and normal_sigma (and
  // at least the fit's own residual): of the centre along the normal (m) and of the normal's
  // direction (rad).
  double centre_sigma = 0;
  double normal_sigma = 0;
  // Set by BuildSurfaces.
  SurfaceId surface;
  bool boundary = false;  // some texlet lacks a same-surface grid neighbour
  // unit, in the plane, outward and perpendicular to the local surface boundary (boundary only)
  Eigen::Vector3d boundary_direction = Eigen::Vector3d::Zero();
  // m: the surfling's outer edge along boundary_direction (boundary only)
  Eigen::Vector3d boundary_point = Eigen::Vector3d::Zero();
  bool corner = false;    // the boundary turns sharply here
  bool on_table = false;  // centre on or below the table plane (not graspable)

  Eigen::Vector3d minor_axis() const { return normal.cross(major_axis); }
  bool operator==(const Surfling& o) const;
};
std::ostream& operator<<(std::ostream& os, const Surfling& s);

// Pools, splits and fits; sets each member texlet's `surfling`.
std::vector<Surfling> BuildSurflings(std::vector<Texlet>& texlets, const HexGrid& grid,
                                     const StereoRig& rig, const SurflingOptions& options);

}  // namespace ecvgrasp
