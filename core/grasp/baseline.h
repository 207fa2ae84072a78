// SPDX-License-Identifier: MIT
// What the baseline grasp generators share (DESIGN section 9: baselines run through the same
// trials so the numbers mean something): their grasps, counted like the EGAs', and one
// finishing step that gives a two-finger candidate the EGAs' hand pose (inverse kinematics,
// reachability) and their pre-grasp check against the visual scene. A baseline's grasps are
// grasps.json records (core/grasp/grasp_file.h) labelled with the baseline's name ("antipodal",
// "top-down"); source.baseline names it too.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/grasp/collision.h"
#include "core/grasp/ega.h"
#include "core/grasp/grasp_file.h"
#include "core/hand/hand_ik.h"
#include "core/hand/sdh2.h"

namespace ecvgrasp {

// Per baseline: what each step saw and removed. Keys are stable (outputs, tests).
struct BaselineCounts {
  long draws = 0;             // random draws made (first contacts, grasp positions)
  long rejected = 0;          // draws that gave no candidate (no antipodal partner, span...)
  long generated = 0;         // candidates turned into hand poses
  long unreachable = 0;       // generated, kept, marked unreachable
  long collision_visual = 0;  // generated, discarded
  long collision_table = 0;   // generated, discarded
  long kept = 0;              // in the grasp list (reachable or not)
  bool operator==(const BaselineCounts& o) const;
};

struct BaselineGrasps {
  std::string label;                // the grasps' type in outputs: "antipodal", "top-down"
  std::string frame = "camera";     // "camera" (left camera) or "world"
  std::vector<GraspRecord> grasps;  // kept, ids 0, 1, ... in list order
  BaselineCounts counts;
  std::vector<std::string> notes;  // why nothing was generated, e.g. "no table plane"
};

// What a baseline shares with the EGAs: the hand, its span and friction (GraspOptions: mu,
// min_span, max_span, ik, collision, check_collisions) and the visual scene the pre-grasp
// check uses (null: no check).
struct BaselineHand {
  const HandModel* hand = nullptr;
  const GraspOptions* grasps = nullptr;
  const VisualScene* scene = nullptr;
};

// A two-finger candidate: contacts (point, inward normal) and the approach (hand +z), all in
// the set's frame.
struct BaselineCandidate {
  std::vector<GraspContactPoint> contacts;  // 2
  Eigen::Vector3d approach = Eigen::Vector3d::UnitZ();
  nlohmann::json quality = nlohmann::json::object();  // baseline-specific measures
  nlohmann::json source = nlohmann::json::object();   // baseline-specific; "baseline" is added
};

// Solves the hand pose (two-finger mode, as the EGAs), marks it unreachable or checks it
// against the visual scene (reachable grasps only, as the EGAs), counts it and, unless it
// collides, appends it to `out` with the next id. Returns whether it was kept.
bool FinishBaselineGrasp(const BaselineCandidate& candidate, const BaselineHand& hand,
                         BaselineGrasps& out);

// Re-expresses every grasp (pose, contacts) in the world frame.
void TransformToWorld(BaselineGrasps& set, const Eigen::Isometry3d& world_from_cam);

// The grasps of several baselines as one grasps.json (ids renumbered 0, 1, ... in order; every
// set must be in the same frame).
GraspFile BaselinesToGraspFile(const std::vector<BaselineGrasps>& sets);

}  // namespace ecvgrasp
