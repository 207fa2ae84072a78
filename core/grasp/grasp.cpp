// SPDX-License-Identifier: MIT
#include "core/grasp/grasp.h"

namespace ecvgrasp {

const char* ToString(EgaType t) {
  switch (t) {
    case EgaType::kE2Ega1:
      return "e2EGA1";
    case EgaType::kE2Ega2:
      return "e2EGA2";
    case EgaType::kE2Ega3:
      return "e2EGA3";
    case EgaType::kS2Ega1:
      return "s2EGA1";
    case EgaType::kS3Ega1:
      return "s3EGA1";
    case EgaType::kS2Ega3:
      return "s2EGA3";
  }
  return "?";
}

std::optional<EgaType> EgaTypeFromString(const std::string& s) {
  for (EgaType t : kAllEgaTypes) {
    if (s == ToString(t)) return t;
  }
  return std::nullopt;
}

int FingerCount(EgaType t) { return t == EgaType::kS3Ega1 ? 3 : 2; }

const char* ToString(DiscardReason r) {
  switch (r) {
    case DiscardReason::kVisualCollision:
      return "collision_visual";
    case DiscardReason::kTableCollision:
      return "collision_table";
  }
  return "?";
}

bool GraspContact::operator==(const GraspContact& o) const {
  return point == o.point && normal == o.normal && region_axis == o.region_axis &&
         region_half_length == o.region_half_length && finger == o.finger;
}

bool GraspSource::operator==(const GraspSource& o) const {
  return contours == o.contours && contour_pair == o.contour_pair && surface == o.surface &&
         surflings == o.surflings;
}

bool GraspQuality::operator==(const GraspQuality& o) const {
  return feature_size == o.feature_size && confidence == o.confidence && span == o.span &&
         centroid_distance == o.centroid_distance && normal_agreement == o.normal_agreement;
}

bool Grasp::operator==(const Grasp& o) const {
  return id == o.id && type == o.type && fingers == o.fingers && contacts == o.contacts &&
         approach == o.approach && frame_from_hand.matrix() == o.frame_from_hand.matrix() &&
         preshape == o.preshape && contact_q == o.contact_q && reachable == o.reachable &&
         source == o.source && quality == o.quality;
}

bool EgaCounts::operator==(const EgaCounts& o) const {
  return candidates == o.candidates && table == o.table && span == o.span &&
         friction == o.friction && region == o.region && spanning == o.spanning &&
         cones == o.cones && generated == o.generated && unreachable == o.unreachable &&
         collision_visual == o.collision_visual && collision_table == o.collision_table &&
         kept == o.kept;
}

std::ostream& operator<<(std::ostream& os, const Grasp& g) {
  os << "Grasp{" << g.id << " " << ToString(g.type) << " fingers=" << g.fingers
     << (g.reachable ? "" : " unreachable")
     << " hand=" << g.frame_from_hand.translation().transpose()
     << " approach=" << g.approach.transpose() << " contacts=[";
  for (const GraspContact& c : g.contacts) {
    os << "(" << c.point.transpose() << " n=" << c.normal.transpose() << " f" << c.finger << ")";
  }
  return os << "]}";
}

void TransformToWorld(GraspSet& set, const Eigen::Isometry3d& world_from_cam) {
  if (set.frame == "world") return;
  auto transform = [&](Grasp& g) {
    for (GraspContact& c : g.contacts) {
      c.point = world_from_cam * c.point;
      c.normal = world_from_cam.linear() * c.normal;
      c.region_axis = world_from_cam.linear() * c.region_axis;
    }
    g.approach = world_from_cam.linear() * g.approach;
    g.frame_from_hand = world_from_cam * g.frame_from_hand;
  };
  for (Grasp& g : set.grasps) transform(g);
  for (auto& d : set.discarded) transform(d.first);
  set.frame = "world";
}

}  // namespace ecvgrasp

namespace ecvgrasp {

GraspFile ToGraspFile(const GraspSet& set) {
  GraspFile file;
  file.frame = set.frame;
  for (const Grasp& g : set.grasps) {
    GraspRecord r;
    r.id = g.id;
    r.type = ToString(g.type);
    r.fingers = g.fingers;
    r.frame_from_hand = g.frame_from_hand;
    r.preshape = g.preshape;
    nlohmann::json fingers = nlohmann::json::array();
    for (const GraspContact& c : g.contacts) {
      GraspRecordContact rc;
      rc.point = c.point;
      rc.normal = c.normal;
      if (!c.region_axis.isZero()) {
        rc.region_axis = c.region_axis;
        rc.region_half_length = c.region_half_length;
      }
      r.contacts.push_back(rc);
      fingers.push_back(c.finger);
    }
    r.quality = {{"feature_size", g.quality.feature_size},
                 {"confidence", g.quality.confidence},
                 {"span", g.quality.span},
                 {"centroid_distance", g.quality.centroid_distance},
                 {"normal_agreement", g.quality.normal_agreement},
                 {"reachable", g.reachable}};
    nlohmann::json source = nlohmann::json::object();
    if (!g.source.contours.empty()) {
      nlohmann::json ids = nlohmann::json::array();
      for (ContourId c : g.source.contours) ids.push_back(c.value);
      source["contours"] = ids;
      source["contour_pair"] = g.source.contour_pair;
    }
    if (g.source.surface.valid()) {
      nlohmann::json ids = nlohmann::json::array();
      for (SurflingId s : g.source.surflings) ids.push_back(s.value);
      source["surface"] = g.source.surface.value;
      source["surflings"] = ids;
    }
    source["contact_fingers"] = fingers;
    r.source = source;
    file.grasps.push_back(std::move(r));
  }
  return file;
}

}  // namespace ecvgrasp
