// SPDX-License-Identifier: MIT
#include "core/grasp/grasp_file.h"

#include <fmt/format.h>

#include <cmath>
#include <set>

#include "core/common/errors.h"
#include "core/io/json_file.h"
#include "core/scene/json_check.h"

namespace ecvgrasp {
namespace {

using internal::JsonNode;
using nlohmann::json;

json Array(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

Eigen::Vector3d UnitVector(const JsonNode& n) {
  const Eigen::Vector3d v = n.Vector3();
  if (v.norm() < 1e-9) n.Fail("zero-length vector");
  return v.normalized();
}

Eigen::Isometry3d ReadPose(const JsonNode& n) {
  n.AllowOnly({"position", "quaternion_xyzw"});
  const Eigen::Vector3d p = n.At("position").Vector3();
  const JsonNode qn = n.At("quaternion_xyzw");
  const std::vector<JsonNode> items = qn.Items(4, 4);
  Eigen::Vector4d q;
  for (int i = 0; i < 4; ++i) q[i] = items[i].Number();
  if (q.norm() < 1e-9) qn.Fail("zero quaternion");
  const Eigen::Quaterniond rot(q[3], q[0], q[1], q[2]);  // w, x, y, z
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rot.normalized().toRotationMatrix();
  t.translation() = p;
  return t;
}

json PoseToJson(const Eigen::Isometry3d& t) {
  Eigen::Quaterniond q(t.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return {{"position", Array(t.translation())},
          {"quaternion_xyzw", json::array({q.x(), q.y(), q.z(), q.w()})}};
}

GraspRecordContact ReadContact(const JsonNode& n) {
  n.AllowOnly({"point", "normal", "region"});
  GraspRecordContact c;
  c.point = n.At("point").Vector3();
  c.normal = UnitVector(n.At("normal"));
  if (const auto r = n.Find("region")) {
    r->AllowOnly({"axis", "half_length"});
    c.region_axis = UnitVector(r->At("axis"));
    c.region_half_length = r->At("half_length").NonNegative();
  }
  return c;
}

GraspRecord ReadGrasp(const JsonNode& n, const std::string& frame) {
  const char* pose_key = frame == "world" ? "world_from_hand" : "camera_from_hand";
  n.AllowOnly({"id", "type", "fingers", pose_key, "preshape", "contacts", "quality", "source"});
  GraspRecord g;
  g.id = n.At("id").Integer(0, 1'000'000'000);
  g.type = n.At("type").String();
  if (g.type.empty()) n.At("type").Fail("empty type label");
  g.fingers = n.At("fingers").Integer(2, 3);
  if (!n.Has(pose_key))
    n.Fail(std::string("missing ") + pose_key + " (frame is \"" + frame + "\")");
  g.frame_from_hand = ReadPose(n.At(pose_key));
  if (const auto p = n.Find("preshape")) {
    const std::vector<JsonNode> items = p->Items(sdh2::kJointCount, sdh2::kJointCount);
    const HandModel hand = MakeSdh2();
    JointVector q;
    for (int i = 0; i < sdh2::kJointCount; ++i) {
      const double lo = hand.joints[i].lower, hi = hand.joints[i].upper;
      q[i] = items[i].Number();
      if (q[i] < lo - 1e-9 || q[i] > hi + 1e-9) {
        items[i].Fail(fmt::format("{} = {} rad outside the joint limits [{}, {}]",
                                  hand.joints[i].name, q[i], lo, hi));
      }
    }
    g.preshape = q;
  }
  if (const auto c = n.Find("contacts")) {
    for (const JsonNode& item : c->Items(0)) g.contacts.push_back(ReadContact(item));
  }
  if (const auto q = n.Find("quality")) {
    q->RequireObject();
    g.quality = q->json();
    if (const auto r = q->Find("reachable")) r->Bool();
  }
  if (const auto s = n.Find("source")) {
    s->RequireObject();
    g.source = s->json();
  }
  return g;
}

}  // namespace

bool GraspRecordContact::operator==(const GraspRecordContact& o) const {
  return point == o.point && normal == o.normal && region_axis == o.region_axis &&
         region_half_length == o.region_half_length;
}

bool GraspRecord::reachable() const {
  const auto it = quality.find("reachable");
  return it == quality.end() || !it->is_boolean() || it->get<bool>();
}

bool GraspRecord::operator==(const GraspRecord& o) const {
  return id == o.id && type == o.type && fingers == o.fingers &&
         frame_from_hand.matrix() == o.frame_from_hand.matrix() && preshape == o.preshape &&
         contacts == o.contacts && quality == o.quality && source == o.source;
}

GraspFile ParseGraspFile(const json& j, const std::string& where) {
  const JsonNode root(j, where, "");
  root.AllowOnly({"format", "frame", "grasps"});
  const std::string format = root.At("format").String();
  if (format != kGraspFileFormat) {
    root.At("format").Fail("expected \"" + std::string(kGraspFileFormat) + "\", got \"" + format +
                           "\"");
  }
  GraspFile file;
  file.frame = root.At("frame").String();
  if (file.frame != "world" && file.frame != "camera") {
    root.At("frame").Fail("expected \"world\" or \"camera\"");
  }
  std::set<int> ids;
  for (const JsonNode& item : root.At("grasps").Items(0)) {
    GraspRecord g = ReadGrasp(item, file.frame);
    if (!ids.insert(g.id).second) item.At("id").Fail(fmt::format("duplicate id {}", g.id));
    file.grasps.push_back(std::move(g));
  }
  return file;
}

GraspFile ReadGraspFile(const std::filesystem::path& file) {
  return ParseGraspFile(internal::ReadCheckedJsonFile(file), file.string());
}

json GraspFileToJson(const GraspFile& file) {
  json grasps = json::array();
  const char* pose_key = file.frame == "world" ? "world_from_hand" : "camera_from_hand";
  for (const GraspRecord& g : file.grasps) {
    json o = {{"id", g.id}, {"type", g.type}, {"fingers", g.fingers}};
    o[pose_key] = PoseToJson(g.frame_from_hand);
    if (g.preshape) {
      json q = json::array();
      for (int i = 0; i < sdh2::kJointCount; ++i) q.push_back((*g.preshape)[i]);
      o["preshape"] = q;
    }
    if (!g.contacts.empty()) {
      json cs = json::array();
      for (const GraspRecordContact& c : g.contacts) {
        json cj = {{"point", Array(c.point)}, {"normal", Array(c.normal)}};
        if (c.region_axis) {
          cj["region"] = {{"axis", Array(*c.region_axis)}, {"half_length", c.region_half_length}};
        }
        cs.push_back(cj);
      }
      o["contacts"] = cs;
    }
    if (!g.quality.empty()) o["quality"] = g.quality;
    if (!g.source.empty()) o["source"] = g.source;
    grasps.push_back(o);
  }
  return {{"format", kGraspFileFormat}, {"frame", file.frame}, {"grasps", grasps}};
}

void WriteGraspFile(const std::filesystem::path& path, const GraspFile& file) {
  WriteJsonFile(path, GraspFileToJson(file));
}

}  // namespace ecvgrasp
