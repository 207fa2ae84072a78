// SPDX-License-Identifier: MIT
#include "render/osmesa/trial_animation.h"

#include <algorithm>
#include <cmath>

#include "core/common/units.h"
#include "core/geometry/pose.h"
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

Eigen::AlignedBox3d AnimationScene::MovingBounds(const AnimationPose& pose,
                                                 const AnimationPose& rest) const {
  DrawList moving;
  AddHandLinks(moving, model_, pose.world_from_link, Rgba(1, 1, 1, 1));
  for (size_t i = 0; i < scene_.objects.size() && i < pose.world_from_object.size(); ++i) {
    const Eigen::Isometry3d& now = pose.world_from_object[i];
    const Eigen::Isometry3d& before = i < rest.world_from_object.size()
                                          ? rest.world_from_object[i]
                                          : scene_.objects[i].world_from_object;
    // 5 mm at the origin, or a rotation moving a point 10 cm away by as much.
    const double moved = (now.translation() - before.translation()).norm() +
                         0.1 * (now.linear() - before.linear()).norm();
    if (moved <= 0.005) continue;
    for (const MeshPart& part : scene_.objects[i].parts) {
      moving.AddMesh(part.mesh, now, Rgba(1, 1, 1, 1));
    }
  }
  return moving.bounds();
}

InspectionView TrialView(const AnimationScene& scene, const std::vector<AnimationPose>& poses,
                         const Eigen::Vector3d& up, const Eigen::Vector3d& toward_eye, int width,
                         int height, double elevation_deg, double margin) {
  Eigen::AlignedBox3d box;
  for (const AnimationPose& p : poses) {
    // Each frame's movers, and where they were at the first frame.
    box.extend(scene.MovingBounds(p, poses.front()));
    box.extend(scene.MovingBounds(poses.front(), p));
  }
  if (box.isEmpty()) box.extend(Eigen::Vector3d::Zero());
  const Eigen::Vector3d centre = box.center();
  const double radius = 0.5 * box.diagonal().norm() + margin;
  Eigen::Vector3d side = toward_eye - toward_eye.dot(up) * up;
  if (side.norm() < 1e-9) side = up.unitOrthogonal();
  side.normalize();
  InspectionView view;
  view.id = "trial";
  view.title = "trial";
  view.camera.width = width;
  view.camera.height = height;
  const double half_fov_x = 25.0 * kDegToRad;
  view.camera.fx = view.camera.fy = 0.5 * width / std::tan(half_fov_x);
  view.camera.cx = 0.5 * width - 0.5;
  view.camera.cy = 0.5 * height - 0.5;
  const double half_fov =
      std::atan(std::tan(half_fov_x) * std::min(width, height) / std::max(width, height));
  const double distance = radius / std::sin(half_fov);
  const double e = elevation_deg * kDegToRad;
  view.world_from_cam =
      LookAt(centre + distance * (std::cos(e) * side + std::sin(e) * up), centre, up);
  return view;
}

cv::Mat RenderStrip(InspectionRenderer& renderer, const InspectionView& view, int frame_count,
                    const std::function<DrawList(int)>& frame) {
  const int w = view.camera.width, h = view.camera.height;
  cv::Mat strip(h, w * std::max(frame_count, 0), CV_8UC3);
  for (int k = 0; k < frame_count; ++k) {
    renderer.Render(frame(k), view).copyTo(strip(cv::Rect(k * w, 0, w, h)));
  }
  return strip;
}

}  // namespace ecvgrasp
