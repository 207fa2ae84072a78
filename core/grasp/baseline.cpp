// SPDX-License-Identifier: MIT
#include "core/grasp/baseline.h"

#include "core/common/errors.h"

namespace ecvgrasp {

bool BaselineCounts::operator==(const BaselineCounts& o) const {
  return draws == o.draws && rejected == o.rejected && generated == o.generated &&
         unreachable == o.unreachable && collision_visual == o.collision_visual &&
         collision_table == o.collision_table && kept == o.kept;
}

bool FinishBaselineGrasp(const BaselineCandidate& c, const BaselineHand& hand,
                         BaselineGrasps& out) {
  const GraspOptions& o = *hand.grasps;
  BaselineCounts& cnt = out.counts;
  ++cnt.generated;
  const Eigen::Vector3d approach = c.approach.normalized();
  const GraspHandPose pose =
      SolveGraspPose(*hand.hand, FingerMode::kTwoFinger, c.contacts, approach, o.ik);
  if (!pose.reachable) {
    ++cnt.unreachable;  // kept and marked, as the EGAs' unreachable grasps
  } else if (o.check_collisions && hand.scene) {
    if (const auto reason = hand.scene->Check(*hand.hand, pose.world_from_hand, pose.preshape)) {
      ++(*reason == DiscardReason::kTableCollision ? cnt.collision_table : cnt.collision_visual);
      return false;
    }
  }
  GraspRecord r;
  r.id = static_cast<int>(out.grasps.size());
  r.type = out.label;
  r.fingers = 2;
  r.frame_from_hand = pose.world_from_hand;
  r.preshape = pose.preshape;
  for (const GraspContactPoint& p : c.contacts) r.contacts.push_back({p.point, p.normal, {}, 0});
  r.quality = c.quality;
  r.quality["reachable"] = pose.reachable;
  r.source = c.source;
  r.source["baseline"] = out.label;
  r.source["contact_fingers"] = pose.finger_of_contact;
  out.grasps.push_back(std::move(r));
  ++cnt.kept;
  return true;
}

void TransformToWorld(BaselineGrasps& set, const Eigen::Isometry3d& world_from_cam) {
  if (set.frame == "world") return;
  for (GraspRecord& g : set.grasps) {
    g.frame_from_hand = world_from_cam * g.frame_from_hand;
    for (GraspRecordContact& c : g.contacts) {
      c.point = world_from_cam * c.point;
      c.normal = world_from_cam.linear() * c.normal;
    }
  }
  set.frame = "world";
}

GraspFile BaselinesToGraspFile(const std::vector<BaselineGrasps>& sets) {
  GraspFile file;
  if (!sets.empty()) file.frame = sets.front().frame;
  for (const BaselineGrasps& s : sets) {
    if (s.frame != file.frame)
      throw WorkError("baselines: grasp sets in different frames (" + s.frame + ", " + file.frame +
                      ")");
    for (GraspRecord r : s.grasps) {
      r.id = static_cast<int>(file.grasps.size());
      file.grasps.push_back(std::move(r));
    }
  }
  return file;
}

}  // namespace ecvgrasp
