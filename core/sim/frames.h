// SPDX-License-Identifier: MIT
// Recorded body poses of one trial, for animations (render/osmesa) and inspection.
//
// File format `ecvgrasp-frames/1` (one `.frames` file per trial; little-endian, no padding):
//
//   bytes 0-15   magic "ecvgrasp-frames1" (16 ASCII bytes, no terminator)
//   uint32       body_count B
//   uint32       joint_count J (7: SDHLibrary axis order, DESIGN section 7)
//   uint32       frame_count F
//   float64      frame_rate (Hz); frame k is at time k / frame_rate from the trial's start
//   B times:     uint16 name length L, then L bytes of UTF-8 name
//   F times:     float32 time (s), uint8 phase (TrialPhase), J x float32 joint angles (rad),
//                B x 7 float32 pose: position x y z (m, world), quaternion x y z w (unit)
//
// Body names, in order: "palm", then the hand's links under their core/hand names (for the
// SDH-2: the knuckles, proximal and distal links of fingers 1-3), then "object:<i>:<name>" for
// every scene object i in the scene's order. A pose is the world_from_body of that body's own
// frame: the palm frame is the hand frame (DESIGN 7), a link's frame is core/hand's link frame,
// an object's frame is the scene's object frame. With 11 bodies and 7 joints one frame is
// 5 + 28 + 308 = 341 bytes; a 2 s trial at 30 Hz is about 20 KB.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace ecvgrasp {

// What the trial is doing at a frame (stored with each frame so an animation can label it).
enum class TrialPhase : std::uint8_t { kStart = 0, kClose = 1, kLift = 2, kHold = 3, kEnd = 4 };
const char* TrialPhaseName(TrialPhase p);

struct BodyPose {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();               // m, world
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();  // world_from_body
  bool operator==(const BodyPose& o) const {
    return position == o.position && orientation.coeffs() == o.orientation.coeffs();
  }
};

struct Frame {
  float time = 0;  // s since the trial's start
  TrialPhase phase = TrialPhase::kStart;
  std::vector<float> joints;    // rad, joint_count values
  std::vector<BodyPose> poses;  // one per body name
  bool operator==(const Frame& o) const {
    return time == o.time && phase == o.phase && joints == o.joints && poses == o.poses;
  }
};

struct TrialFrames {
  double frame_rate = 30.0;  // Hz
  int joint_count = 7;
  std::vector<std::string> body_names;
  std::vector<Frame> frames;
  bool operator==(const TrialFrames& o) const {
    return frame_rate == o.frame_rate && joint_count == o.joint_count &&
           body_names == o.body_names && frames == o.frames;
  }
};

// The file's bytes (what WriteTrialFrames writes).
std::string EncodeTrialFrames(const TrialFrames& frames);
// Throws WorkError when the file cannot be written.
void WriteTrialFrames(const std::filesystem::path& file, const TrialFrames& frames);
// Throws InputError naming the file on a missing, truncated or foreign file.
TrialFrames ReadTrialFrames(const std::filesystem::path& file);

}  // namespace ecvgrasp
