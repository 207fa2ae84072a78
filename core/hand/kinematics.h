// SPDX-License-Identifier: MIT
// Forward kinematics of the SDH-2 (hand_from_link for every link, fingertip points) and the
// closed-form planar inverse kinematics of one finger.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "core/hand/sdh2.h"

namespace ecvgrasp {

struct HandKinematics {
  // hand_from_link[i] for model.links[i]; world_from_link = world_from_hand * hand_from_link.
  std::vector<Eigen::Isometry3d> hand_from_link;
  // The end of each distal link on its axis, fingertip_in_hand[i] for finger i + 1.
  std::array<Eigen::Vector3d, sdh2::kFingerCount> fingertip_in_hand;
};

// parent_from_link of one link at joint angles q.
Eigen::Isometry3d ParentFromLink(const LinkSpec& link, const JointVector& q);

HandKinematics ForwardKinematics(const HandModel& model, const JointVector& q);

// The knuckle frame of finger `number` (1-3) at base rotation `rotation` (rad): origin on the
// base axis in the palm surface, +x the finger's closing direction, +z = hand +z, +y its
// proximal and distal joint axis.
Eigen::Isometry3d HandFromKnuckle(const HandModel& model, int number, double rotation);

// Closing direction of finger `number` in the hand frame (unit, in the palm plane).
Eigen::Vector3d ClosingDirection(const HandModel& model, int number, double rotation);

// A fingertip point in the finger's plane, knuckle coordinates: u along the closing direction
// from the base axis, v along hand z above the proximal axis (m). Positive angles close.
Eigen::Vector2d PlanarFingertip(const HandModel& model, double proximal, double distal);

struct PlanarFingerSolution {
  double proximal = 0;  // rad
  double distal = 0;    // rad
};

// Joint angles that put the fingertip at (u, v) (see PlanarFingertip), within the joint
// limits. Writes up to two solutions (the two elbow postures), returns how many.
int SolvePlanarFinger(const HandModel& model, double u, double v,
                      std::array<PlanarFingerSolution, 2>& solutions);

// Point on the distal link's closing-side (pad) surface, `depth_from_tip` from the tip along
// the link, in the hand frame.
Eigen::Vector3d PadPointInHand(const HandModel& model, const HandKinematics& kinematics, int number,
                               double depth_from_tip);

}  // namespace ecvgrasp
