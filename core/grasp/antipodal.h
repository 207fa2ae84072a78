// SPDX-License-Identifier: MIT
// Baseline: the dense-stereo antipodal sampler (DESIGN section 9), the way point-cloud grasp
// detectors generate candidates (after Dex-Net's antipodal sampler and GPG): a random point of
// the object cloud (core/grasp/point_cloud.h), a partner found along the line through it
// against its normal, the pair kept when the line between them lies inside both friction cones
// (Coulomb, the EGAs' mu: half angle atan(mu)) and its length is within the EGAs' span
// [min_span, max_span]. The hand closes along the line as a parallel gripper (SDH-2, base
// rotation 0: DESIGN section 7) and approaches perpendicular to it, from above: the downward
// table normal (the camera's viewing ray without a table) projected off the line, turned about
// it by a random angle within +-approach_spread_deg. Then the EGAs' inverse kinematics,
// reachability and pre-grasp collision check (core/grasp/baseline.h). Seeded: the same cloud
// and options give the same grasps.
#pragma once

#include <cstdint>

#include "core/common/options.h"
#include "core/grasp/baseline.h"
#include "core/grasp/point_cloud.h"

namespace ecvgrasp {

inline constexpr const char* kAntipodalLabel = "antipodal";

struct AntipodalOptions {
  bool enabled = false;  // the pipeline runs it (`bench` turns it on; --no-baselines there)
  int candidates = 30;   // antipodal pairs turned into grasps per scene (or fewer if not found)
  int max_draws = 3000;  // first contacts drawn before giving up
  double approach_spread_deg = 45;  // deg: approach turned about the closing line within +-this
  int seed = 1;                     // std::mt19937 seed

  template <class V>
  void Visit(V&& v) {
    v("enabled", enabled, "generate the antipodal baseline's grasps (bench: on by default)");
    v("candidates", candidates,
      "pairs: antipodal pairs per scene turned into grasps; in [1, 10000]");
    v("max_draws", max_draws, "draws: random first contacts before giving up; in [1, 1000000]");
    v("approach_spread_deg", approach_spread_deg,
      "deg: random turn of the approach about the closing line; in [0, 180]");
    v("seed", seed, "seed of the sampler; in [0, inf)");
  }
  void Check() const;  // throws InputError("--set", "antipodal.<field>", ...)
};

// Grasps in the cloud's (left camera) frame, labelled "antipodal"; quality: span (m),
// cone_angle_deg (the larger angle between the line and an inward normal), normal_agreement
// ((1 - n_a . n_b) / 2); source: the cloud indices of the two contacts.
BaselineGrasps SampleAntipodalGrasps(const ObjectCloud& cloud, const BaselineHand& hand,
                                     const AntipodalOptions& options);

}  // namespace ecvgrasp
