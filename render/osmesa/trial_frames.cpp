// SPDX-License-Identifier: MIT
#include "render/osmesa/trial_frames.h"

#include <fmt/format.h>

#include <string>

namespace ecvgrasp {
namespace {

Eigen::Isometry3d IsometryOf(const BodyPose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = p.orientation.cast<double>().normalized().toRotationMatrix();
  t.translation() = p.position.cast<double>();
  return t;
}

}  // namespace

std::vector<double> FrameTimes(const TrialFrames& recorded) {
  std::vector<double> times;
  for (const Frame& f : recorded.frames) times.push_back(f.time);
  return times;
}

std::vector<AnimationPose> AnimationPoses(const TrialFrames& recorded, const HandModel& model,
                                          size_t object_count, const std::vector<size_t>& picked) {
  std::vector<int> link_body(model.links.size(), -1);
  std::vector<int> object_body(object_count, -1);
  for (size_t b = 0; b < recorded.body_names.size(); ++b) {
    const std::string& name = recorded.body_names[b];
    for (size_t l = 0; l < model.links.size(); ++l) {
      if (model.links[l].name == name || (l == 0 && name == "palm")) link_body[l] = int(b);
    }
    if (name.rfind("object:", 0) == 0) {
      const size_t colon = name.find(':', 7);
      const std::string index = name.substr(7, colon == std::string::npos ? colon : colon - 7);
      if (!index.empty() && index.find_first_not_of("0123456789") == std::string::npos) {
        const size_t i = std::stoul(index);
        if (i < object_count) object_body[i] = int(b);
      }
    }
  }
  std::vector<AnimationPose> out;
  for (size_t k : picked) {
    if (k >= recorded.frames.size()) continue;
    const Frame& f = recorded.frames[k];
    AnimationPose pose;
    pose.time = f.time;
    pose.phase = TrialPhaseName(f.phase);
    for (int b : link_body) {
      if (b < 0 || static_cast<size_t>(b) >= f.poses.size()) break;
      pose.world_from_link.push_back(IsometryOf(f.poses[b]));
    }
    for (int b : object_body) {
      if (b < 0 || static_cast<size_t>(b) >= f.poses.size()) break;
      pose.world_from_object.push_back(IsometryOf(f.poses[b]));
    }
    out.push_back(std::move(pose));
  }
  return out;
}

TrialAnimation MakeTrialAnimation(const TrialFrames& recorded, const HandModel& model,
                                  size_t object_count, int max_frames) {
  TrialAnimation a;
  a.picked = PickAnimationFrames(FrameTimes(recorded), max_frames);
  a.poses = AnimationPoses(recorded, model, object_count, a.picked);
  for (const AnimationPose& p : a.poses) {
    a.labels.push_back(fmt::format("{:.2f} s \u00b7 {}", p.time, p.phase));
  }
  return a;
}

}  // namespace ecvgrasp
