// SPDX-License-Identifier: MIT
// grasps.json (DESIGN section 7): the grasps of one scene, ours or any planner's, as
//
//   { "format": "ecvgrasp-grasps/1", "frame": "world" | "camera",
//     "grasps": [ { "id": 0, "type": "s3EGA1", "fingers": 3,
//                   "world_from_hand": { "position": [x, y, z],
//                                        "quaternion_xyzw": [x, y, z, w] },
//                   "preshape": [7 angles],                                  // optional
//                   "contacts": [ { "point": [..], "normal": [..] } ],       // optional
//                   "quality": { ... }, "source": { ... } } ] }             // optional
//
// A "camera" file carries camera_from_hand instead of world_from_hand (the left camera
// frame). Contacts may also carry "region": {"axis": [..], "half_length": m} (our surface
// grasps do). quality and source are free-form objects, except that quality.reachable, when
// present, must be a boolean: false marks a grasp the hand cannot reach (trials report it as
// `unreachable`). Preshape joints follow DESIGN section 7's order, radians, within the SDH-2
// limits.
//
// This library depends only on the hand and the JSON reader, so core/sim can read any
// planner's file without linking the vision stages.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/hand/sdh2.h"

namespace ecvgrasp {

inline constexpr const char* kGraspFileFormat = "ecvgrasp-grasps/1";

struct GraspRecordContact {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // m, the file's frame
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit after reading
  std::optional<Eigen::Vector3d> region_axis;        // unit after reading
  double region_half_length = 0;                     // m
  bool operator==(const GraspRecordContact& o) const;
};

struct GraspRecord {
  int id = 0;
  std::string type;  // one of the six EGA names, or any label
  int fingers = 2;   // 2 or 3
  // The hand pose in the file's frame (world_from_hand or camera_from_hand); the rotation is
  // normalised on reading.
  Eigen::Isometry3d frame_from_hand = Eigen::Isometry3d::Identity();
  std::optional<JointVector> preshape;  // rad
  std::vector<GraspRecordContact> contacts;
  nlohmann::json quality = nlohmann::json::object();
  nlohmann::json source = nlohmann::json::object();

  // quality.reachable, true when absent.
  bool reachable() const;
  bool operator==(const GraspRecord& o) const;
};

struct GraspFile {
  std::string frame = "world";  // "world" or "camera"
  std::vector<GraspRecord> grasps;
};

// Parses and validates. Throws InputError(where, "grasps[3].world_from_hand.quaternion_xyzw",
// what) on anything wrong: not JSON, wrong format string or frame, unknown keys, a missing or
// non-finite number (null, the writer's NaN), a zero quaternion, a preshape that is not 7
// angles within the joint limits, fingers other than 2 or 3, duplicate ids.
GraspFile ParseGraspFile(const nlohmann::json& j, const std::string& where);
GraspFile ReadGraspFile(const std::filesystem::path& file);

// The file's JSON (pose quaternions with w >= 0, so equal grasps give equal bytes).
nlohmann::json GraspFileToJson(const GraspFile& file);
void WriteGraspFile(const std::filesystem::path& path, const GraspFile& file);

}  // namespace ecvgrasp
