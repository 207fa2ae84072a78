// SPDX-License-Identifier: MIT
#include "core/sim/trial_grasps.h"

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

}  // namespace ecvgrasp
