// SPDX-License-Identifier: MIT
// Trial animations: the recorded body poses of a grasp trial (core/sim's frames: the hand's
// links and every scene object, world frame) drawn frame by frame from one view. Kept free of
// core/sim (Bullet): callers convert the recorded frames into AnimationPose.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/hand/sdh2.h"
#include "core/scene/scene.h"
#include "render/osmesa/draw_list.h"

namespace ecvgrasp {

struct AnimationPose {
  double time = 0;                                 // s since the trial's start
  std::string phase;                               // what the trial is doing ("close", "lift", ...)
  std::vector<Eigen::Isometry3d> world_from_link;  // per HandModel::links entry
  std::vector<Eigen::Isometry3d> world_from_object;  // per scene object, the scene's order
};

// Indices of at most `max_frames` (>= 2) frames evenly spread over the trial's time, always the
// first and the last; every frame when there are fewer.
std::vector<size_t> PickAnimationFrames(const std::vector<double>& times, int max_frames);

// Draws the frames of trials in one scene: the table, each object's parts at its recorded pose
// (their mean colours) and the hand's links. The scene and model must outlive it.
class AnimationScene {
 public:
  AnimationScene(const Scene& scene, const HandModel& model);
  // Objects beyond the pose's list stay where the scene puts them.
  DrawList Frame(const AnimationPose& pose) const;

 private:
  const Scene& scene_;
  const HandModel& model_;
  DrawList table_;
  std::vector<std::vector<Rgba>> part_colours_;  // per object, per part
};

}  // namespace ecvgrasp
