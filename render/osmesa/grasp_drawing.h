// SPDX-License-Identifier: MIT
// Grasps in 3D: contacts with their push normals and friction cones, the SDH-2 at the grasp,
// in the colour of the grasp's EGA type (render/overlay's EgaColour), and a viewpoint that
// shows one grasp from the side. Grasp sets come in the world frame when the rig knows
// world_from_cam, else in the left camera frame: the same frame the views use
// (ViewWorldFromCam), so no transform is needed.
#pragma once

#include <Eigen/Geometry>

#include "core/grasp/grasp.h"
#include "core/hand/sdh2.h"
#include "render/osmesa/draw_list.h"
#include "render/osmesa/layers_3d.h"
#include "render/osmesa/views.h"

namespace ecvgrasp {

Rgba EgaRgba(EgaType type, float alpha = 1.0f);

enum class HandPose { kNone, kPreshape, kContact };

// The grasp's contacts (ball, push-normal arrow, friction cone of coefficient mu) and, unless
// kNone, the hand at the grasp's pose with the pre-shape or the contact joint angles. Contacts
// are `size` m across their arrows.
void AddGrasp(DrawList& draw, const Grasp& grasp, const HandModel& model, double mu, HandPose hand,
              double size = 0.025);

// The "3d-grasps" layer: every kept grasp's contacts and normals in its type's colour (no hands:
// dozens would hide each other); its glTF export holds one node per grasp with the hand at its
// pre-grasp pose, the contacts and friction cones.
Layer3D GraspsLayer3D(const GraspSet& set, const HandModel& model, double mu);

// The "3d-grasp-hands" layer: for each EGA type, its first reachable kept grasp (else its first)
// with the hand at the pre-grasp pose, its contacts and friction cones.
Layer3D GraspHandsLayer3D(const GraspSet& set, const HandModel& model, double mu);

// A view of one grasp from the side: looking at the contacts' centre across the line between
// the contacts (for three fingers, across the thumb's push direction), from above by
// `elevation_deg`, on the side of `eye_hint` (e.g. the left camera's position), far enough to
// hold the hand. `up` is the world's up direction.
InspectionView GraspView(const Grasp& grasp, const Eigen::Vector3d& up,
                         const Eigen::Vector3d& eye_hint, int width, int height,
                         double elevation_deg = 30, double distance = 0.42);

}  // namespace ecvgrasp
