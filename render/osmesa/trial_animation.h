// SPDX-License-Identifier: MIT
// Trial animations: the recorded body poses of a grasp trial (core/sim's frames: the hand's
// links and every scene object, world frame) drawn frame by frame from one view. Kept free of
// core/sim (Bullet): callers convert the recorded frames into AnimationPose.
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/hand/sdh2.h"
#include "core/scene/scene.h"
#include "render/osmesa/draw_list.h"
#include "render/osmesa/inspection_renderer.h"
#include "render/osmesa/views.h"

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
  // Bounds (m, world) of what moves in a frame: the hand's shapes and the objects whose pose
  // differs from `rest` by more than 5 mm (e.g. the first frame's: the grasped object).
  Eigen::AlignedBox3d MovingBounds(const AnimationPose& pose, const AnimationPose& rest) const;

 private:
  const Scene& scene_;
  const HandModel& model_;
  DrawList table_;
  std::vector<std::vector<Rgba>> part_colours_;  // per object, per part
};

// A 3/4 view of a trial: looking at the middle of everything that moves in `poses` (the
// hand, the objects it moves, from their first pose on; AnimationScene::MovingBounds) from the
// horizontal direction `toward_eye` (e.g. from a grasp's contacts towards its side view's eye),
// `elevation_deg` above, far enough that the bounding sphere grown by `margin` m fits the
// narrower side of a `width` x `height` px image with a 50 degree horizontal field of view.
InspectionView TrialView(const AnimationScene& scene, const std::vector<AnimationPose>& poses,
                         const Eigen::Vector3d& up, const Eigen::Vector3d& toward_eye, int width,
                         int height, double elevation_deg = 25, double margin = 0.01);

// Frames 0 .. frame_count-1 (`frame(k)`'s draw list) seen from `view`, side by side in one
// CV_8UC3 BGR image frame_count x view.camera.width px wide: an animation's strip (a still
// when frame_count is 1). Every frame is drawn on `renderer`'s one context.
cv::Mat RenderStrip(InspectionRenderer& renderer, const InspectionView& view, int frame_count,
                    const std::function<DrawList(int)>& frame);

}  // namespace ecvgrasp
