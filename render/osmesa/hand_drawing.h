// SPDX-License-Identifier: MIT
// The SDH-2 in the inspection views and the glTF export, drawn from core/hand's collision shapes
// (boxes, capsules, cylinders at their real sizes), so what the page shows is what the
// collision checks and the simulator use.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "core/hand/sdh2.h"
#include "render/osmesa/draw_list.h"

namespace ecvgrasp {

// Every collision shape of the hand with link i at world_from_link[i] (as the recorded trial
// frames give them); fingertip pads in a darker shade of `colour`. Lit, not context geometry.
void AddHandLinks(DrawList& draw, const HandModel& model,
                  const std::vector<Eigen::Isometry3d>& world_from_link, const Rgba& colour);

// The hand at world_from_hand with joint angles q (forward kinematics).
void AddHand(DrawList& draw, const HandModel& model, const Eigen::Isometry3d& world_from_hand,
             const JointVector& q, const Rgba& colour);

}  // namespace ecvgrasp
