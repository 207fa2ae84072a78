// SPDX-License-Identifier: MIT
// Recorded trial frames (core/sim's ecvgrasp-frames/1, world frame) as animation poses for
// render/osmesa's AnimationScene. Its own small library (ecv_render_trial) so the inspection
// renderer itself stays free of core/sim and Bullet.
#pragma once

#include <string>
#include <vector>

#include "core/hand/sdh2.h"
#include "core/sim/frames.h"
#include "render/osmesa/trial_animation.h"

namespace ecvgrasp {

// Times of every recorded frame (s).
std::vector<double> FrameTimes(const TrialFrames& recorded);

// Frames `picked` (indices into recorded.frames) as poses: the hand's links matched by
// core/hand's names (body "palm" is the first link's frame), objects by their "object:<i>:"
// prefix. A link or object the file does not name ends that list (AnimationScene then draws
// the hand without the rest, and objects beyond it at the scene's pose).
std::vector<AnimationPose> AnimationPoses(const TrialFrames& recorded, const HandModel& model,
                                          size_t object_count, const std::vector<size_t>& picked);

// One trial as an animation: at most `max_frames` frames picked evenly over its time
// (PickAnimationFrames), their poses, and a label per frame ("0.53 s · close").
struct TrialAnimation {
  std::vector<size_t> picked;  // indices into the recorded frames
  std::vector<AnimationPose> poses;
  std::vector<std::string> labels;
};
TrialAnimation MakeTrialAnimation(const TrialFrames& recorded, const HandModel& model,
                                  size_t object_count, int max_frames);

}  // namespace ecvgrasp
