// SPDX-License-Identifier: MIT
#include "render/osmesa/trial_animation.h"

#include <algorithm>
#include <cmath>

#include "render/osmesa/hand_drawing.h"
#include "render/osmesa/layers_3d.h"

namespace ecvgrasp {

std::vector<size_t> PickAnimationFrames(const std::vector<double>& times, int max_frames) {
  std::vector<size_t> out;
  const size_t n = times.size();
  if (n == 0) return out;
  max_frames = std::max(max_frames, 2);
  if (n <= static_cast<size_t>(max_frames)) {
    for (size_t i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  // The frame nearest to each of max_frames evenly spaced times (frames are in time order).
  const double t0 = times.front(), t1 = times.back();
  size_t j = 0;
  for (int k = 0; k < max_frames; ++k) {
    const double t = t0 + (t1 - t0) * k / (max_frames - 1);
    while (j + 1 < n && std::abs(times[j + 1] - t) <= std::abs(times[j] - t)) ++j;
    if (out.empty() || out.back() != j) out.push_back(j);
  }
  if (out.back() != n - 1) out.push_back(n - 1);
  return out;
}

AnimationScene::AnimationScene(const Scene& scene, const HandModel& model)
    : scene_(scene), model_(model) {
  const TriangleStyle context{/*lit=*/true, /*context=*/true};
  table_.AddMesh(scene.table.part.mesh, Eigen::Isometry3d::Identity(),
                 Opaque(MeanColour(scene.table.part)), context);
  for (const SceneObject& o : scene.objects) {
    part_colours_.emplace_back();
    for (const MeshPart& part : o.parts) part_colours_.back().push_back(Opaque(MeanColour(part)));
  }
}

DrawList AnimationScene::Frame(const AnimationPose& pose) const {
  DrawList draw = table_;
  const TriangleStyle context{/*lit=*/true, /*context=*/true};
  for (size_t i = 0; i < scene_.objects.size(); ++i) {
    const SceneObject& o = scene_.objects[i];
    const Eigen::Isometry3d& world_from_object =
        i < pose.world_from_object.size() ? pose.world_from_object[i] : o.world_from_object;
    for (size_t k = 0; k < o.parts.size(); ++k) {
      draw.AddMesh(o.parts[k].mesh, world_from_object, part_colours_[i][k], context);
    }
  }
  AddHandLinks(draw, model_, pose.world_from_link, Rgba(0.55f, 0.57f, 0.62f, 1.0f));
  return draw;
}

}  // namespace ecvgrasp
