// SPDX-License-Identifier: MIT
// Baseline: random top-down grasps over the detected objects (DESIGN section 9), without any
// ground truth. Objects are the clusters of the object cloud (core/grasp/point_cloud.h: the
// SGBM points above the table plane), connected through occupied cells of `cluster_cell`. A
// grasp picks an object at random, a random position within its footprint (the cells of half
// `cluster_cell` its points cover on the table plane, each equally likely, uniform inside the
// cell) and a random
// rotation about the vertical; the hand approaches straight down (minus the table normal) and
// closes as a parallel gripper (SDH-2, base rotation 0) along the horizontal line through the
// position at that rotation: contacts where the object's points within `band_half_width` of
// the line end, `grasp_depth` below the object's top there. Then the EGAs' inverse kinematics,
// reachability and pre-grasp collision check (core/grasp/baseline.h). Seeded.
#pragma once

#include "core/common/options.h"
#include "core/grasp/baseline.h"
#include "core/grasp/point_cloud.h"

namespace ecvgrasp {

inline constexpr const char* kTopDownLabel = "top-down";

struct TopDownOptions {
  bool enabled = false;         // the pipeline runs it (`bench` turns it on; --no-baselines there)
  int candidates = 30;          // grasps per scene turned into hand poses (fewer if none fit)
  int max_draws = 600;          // random positions drawn before giving up
  double cluster_cell = 0.01;   // m: cells connecting the points of one object
  int min_cluster_points = 30;  // points: smaller clusters are noise, not objects
  double band_half_width = 0.01;     // m: points this close to the closing line give its contacts
  double grasp_depth = 0.02;         // m: contacts this far below the object's top
  double min_contact_height = 0.02;  // m: contacts at least this high above the table
  int seed = 1;                      // std::mt19937 seed

  template <class V>
  void Visit(V&& v) {
    v("enabled", enabled, "generate the random top-down baseline's grasps (bench: on by default)");
    v("candidates", candidates, "grasps: per scene turned into hand poses; in [1, 10000]");
    v("max_draws", max_draws, "draws: random grasp positions before giving up; in [1, 1000000]");
    v("cluster_cell", cluster_cell, "m: cell size of the object clustering; in [0.002, 0.05]");
    v("min_cluster_points", min_cluster_points,
      "points: smallest cluster taken for an object; in [1, 1000000]");
    v("band_half_width", band_half_width,
      "m: distance from the closing line of the points giving the contacts; in (0, 0.05]");
    v("grasp_depth", grasp_depth, "m: contacts below the object's top; in [0, 0.2]");
    v("min_contact_height", min_contact_height,
      "m: lowest contact height above the table; in [0, 0.2]");
    v("seed", seed, "seed of the sampler; in [0, inf)");
  }
  void Check() const;  // throws InputError("--set", "top_down.<field>", ...)
};

// Grasps in the cloud's (left camera) frame, labelled "top-down"; none without a table plane.
// quality: span (m), object_points; source: object (cluster index, largest first), the
// position on the table plane and the rotation (deg).
BaselineGrasps SampleTopDownGrasps(const ObjectCloud& cloud, const BaselineHand& hand,
                                   const TopDownOptions& options);

namespace internal {
// The clusters of the cloud's points (indices), largest first (ties: lowest first index);
// clusters under min_points left out.
std::vector<std::vector<int>> ClusterPoints(const std::vector<CloudPoint>& points, double cell,
                                            int min_points);
}  // namespace internal

}  // namespace ecvgrasp
