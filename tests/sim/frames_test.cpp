// SPDX-License-Identifier: MIT
// Recorded frames survive a write/read round trip exactly; foreign or truncated files are
// input errors naming the file; the byte layout is the documented one.
#include "core/sim/frames.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/common/errors.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

TrialFrames Example() {
  TrialFrames f;
  f.frame_rate = 30;
  f.joint_count = 7;
  f.body_names = {"palm", "finger1_knuckle", "object:0:saltbox"};
  for (int k = 0; k < 4; ++k) {
    Frame fr;
    fr.time = static_cast<float>(k / 30.0);
    fr.phase = k < 2 ? TrialPhase::kClose : TrialPhase::kLift;
    for (int j = 0; j < 7; ++j) fr.joints.push_back(0.1f * j + k);
    for (int b = 0; b < 3; ++b) {
      BodyPose p;
      p.position = Eigen::Vector3f(b, k * 0.01f, -0.5f);
      p.orientation = Eigen::Quaternionf(Eigen::AngleAxisf(0.3f * b + k, Eigen::Vector3f::UnitZ()));
      fr.poses.push_back(p);
    }
    f.frames.push_back(fr);
  }
  return f;
}

TEST(TrialFrames, RoundTripIsExactAndTheSizeIsTheDocumentedOne) {
  const auto file = testing::ScratchDir() / "t.frames";
  const TrialFrames f = Example();
  WriteTrialFrames(file, f);
  EXPECT_EQ(ReadTrialFrames(file), f);
  // header 16 + 3*4 + 8, names 3*2 + 4 + 15 + 16, frames 4 * (5 + 7*4 + 3*28)
  EXPECT_EQ(std::filesystem::file_size(file), 36u + 41u + 4u * (5 + 28 + 84));
}

// Found by tests/fuzz: a joint count of 0x82007be (negative as an int) overflowed the frame size
// (undefined behaviour) and resized the joint vectors to a negative size; a phase byte beyond
// the phases.
TEST(TrialFrames, DamagedCountsAndPhasesAreInputErrors) {
  const std::filesystem::path file =
      testing::SourceDir() / "tests/data/malformed/frames/joint_count_overflow.frames";
  try {
    ReadTrialFrames(file);
    ADD_FAILURE() << "read without error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("implausible body or joint count"), std::string::npos)
        << e.what();
  }
  TrialFrames t;
  t.body_names = {"palm"};
  Frame f;
  f.joints.assign(7, 0.f);
  f.poses.resize(1);
  t.frames = {f};
  std::string bytes = EncodeTrialFrames(t);
  bytes[16 + 12 + 8 + 2 + 4 + 4] = 9;  // the first frame's phase, after its time
  const std::filesystem::path bad = testing::ScratchDir() / "phase.frames";
  std::ofstream(bad, std::ios::binary) << bytes;
  try {
    ReadTrialFrames(bad);
    ADD_FAILURE() << "read without error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown trial phase"), std::string::npos) << e.what();
  }
}

TEST(TrialFrames, TruncatedAndForeignFilesAreInputErrorsNamingTheFile) {
  const auto dir = testing::ScratchDir();
  WriteTrialFrames(dir / "ok.frames", Example());
  const auto size = std::filesystem::file_size(dir / "ok.frames");
  std::filesystem::copy_file(dir / "ok.frames", dir / "short.frames");
  std::filesystem::resize_file(dir / "short.frames", size - 3);
  std::ofstream(dir / "foreign.frames") << "{\"json\": true, \"not\": \"frames\"}";
  for (const char* name : {"short.frames", "foreign.frames", "missing.frames"}) {
    try {
      ReadTrialFrames(dir / name);
      ADD_FAILURE() << name << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace ecvgrasp
