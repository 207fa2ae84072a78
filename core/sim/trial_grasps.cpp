// SPDX-License-Identifier: MIT
#include "core/sim/trial_grasps.h"

#include <algorithm>
#include <map>

#include "core/common/errors.h"

namespace ecvgrasp {

std::vector<TrialGrasp> TrialGraspsFromFile(const GraspFile& file, const Scene& scene,
                                            const std::string& where) {
  Eigen::Isometry3d world_from_frame = Eigen::Isometry3d::Identity();
  if (file.frame == "camera") {
    if (!scene.rig.world_from_cam) {
      throw InputError(where, "frame", "camera-frame grasps need a scene with a camera pose");
    }
    world_from_frame = *scene.rig.world_from_cam;
  }
  std::vector<TrialGrasp> out;
  out.reserve(file.grasps.size());
  for (const GraspRecord& g : file.grasps) {
    TrialGrasp t;
    t.id = g.id;
    t.type = g.type;
    t.fingers = g.fingers;
    t.world_from_hand = world_from_frame * g.frame_from_hand;
    t.preshape = g.preshape;
    for (const GraspRecordContact& c : g.contacts) {
      t.contacts.push_back({world_from_frame * c.point, world_from_frame.linear() * c.normal});
    }
    t.reachable = g.reachable();
    out.push_back(std::move(t));
  }
  return out;
}

std::vector<int> SelectTrialGrasps(const std::vector<TrialGrasp>& grasps, int max_trials) {
  const int n = static_cast<int>(grasps.size());
  std::vector<int> chosen;
  if (max_trials >= n) {
    for (int i = 0; i < n; ++i) chosen.push_back(i);
    return chosen;
  }
  // Each type's grasps in file order, the types in order of first appearance.
  std::vector<std::vector<int>> by_type;
  std::map<std::string, size_t> slot;
  for (int i = 0; i < n; ++i) {
    const auto [it, added] = slot.emplace(grasps[i].type, by_type.size());
    if (added) by_type.emplace_back();
    by_type[it->second].push_back(i);
  }
  for (size_t round = 0; static_cast<int>(chosen.size()) < max_trials; ++round) {
    for (const std::vector<int>& list : by_type) {
      if (round < list.size() && static_cast<int>(chosen.size()) < max_trials) {
        chosen.push_back(list[round]);
      }
    }
  }
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

}  // namespace ecvgrasp
