// SPDX-License-Identifier: MIT
// grasps.json: round trips, byte-identical writes, and one clear error per kind of bad file
// naming the grasp index and field.
#include "core/grasp/grasp_file.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/common/errors.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

using nlohmann::json;

GraspFile Sample() {
  GraspFile f;
  f.frame = "world";
  GraspRecord a;
  a.id = 0;
  a.type = "s3EGA1";
  a.fingers = 3;
  a.frame_from_hand.translation() = Eigen::Vector3d(0.01, -0.02, 0.25);
  a.frame_from_hand.linear() =
      Eigen::AngleAxisd(2.5, Eigen::Vector3d(0.3, -1, 0.2).normalized()).toRotationMatrix();
  JointVector q;
  q << 1.0, 0.1, -0.2, 0.3, -0.4, 0.5, -0.6;
  a.preshape = q;
  GraspRecordContact c;
  c.point = {0.01, 0.02, 0.1};
  c.normal = Eigen::Vector3d(1, 0, 0);
  c.region_axis = Eigen::Vector3d(0, 1, 0);
  c.region_half_length = 0.012;
  a.contacts = {c, c, c};
  a.quality = {{"span", 0.06}, {"reachable", true}};
  a.source = {{"surface", 3}};
  GraspRecord b;  // the minimal grasp another planner may write
  b.id = 7;
  b.type = "antipodal";
  b.fingers = 2;
  f.grasps = {a, b};
  return f;
}

std::string ErrorOf(const json& j) {
  try {
    ParseGraspFile(j, "g.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(GraspFile, RoundTripsAndWritesTheSameBytesTwice) {
  const GraspFile f = Sample();
  const json j = GraspFileToJson(f);
  EXPECT_EQ(j.dump(), GraspFileToJson(f).dump());
  EXPECT_EQ(j["format"], "ecvgrasp-grasps/1");
  EXPECT_TRUE(j["grasps"][0].contains("world_from_hand"));
  EXPECT_FALSE(j["grasps"][1].contains("preshape"));  // optional keys stay out when absent
  const GraspFile back = ParseGraspFile(j, "mem");
  ASSERT_EQ(back.grasps.size(), 2u);
  const GraspRecord& a = back.grasps[0];
  EXPECT_EQ(a.type, "s3EGA1");
  EXPECT_EQ(a.fingers, 3);
  EXPECT_LT((a.frame_from_hand.matrix() - f.grasps[0].frame_from_hand.matrix()).norm(), 1e-12);
  EXPECT_EQ(*a.preshape, *f.grasps[0].preshape);
  EXPECT_EQ(a.contacts, f.grasps[0].contacts);
  EXPECT_EQ(a.quality, f.grasps[0].quality);
  EXPECT_TRUE(a.reachable());
  EXPECT_EQ(back.grasps[1].id, 7);
  EXPECT_FALSE(back.grasps[1].preshape.has_value());
  // A written-and-read file writes the same bytes again.
  EXPECT_EQ(GraspFileToJson(back).dump(), j.dump());
}

TEST(GraspFile, CameraFramesCarryCameraFromHand) {
  GraspFile f = Sample();
  f.frame = "camera";
  const json j = GraspFileToJson(f);
  EXPECT_TRUE(j["grasps"][0].contains("camera_from_hand"));
  EXPECT_FALSE(j["grasps"][0].contains("world_from_hand"));
  EXPECT_EQ(ParseGraspFile(j, "mem").frame, "camera");
  // world_from_hand in a camera file is a key that does not belong there.
  json wrong = j;
  wrong["grasps"][0]["world_from_hand"] = wrong["grasps"][0]["camera_from_hand"];
  wrong["grasps"][0].erase("camera_from_hand");
  EXPECT_NE(ErrorOf(wrong).find("g.json: grasps[0].world_from_hand: unknown key"),
            std::string::npos)
      << ErrorOf(wrong);
}

TEST(GraspFile, ReachableFalseMarksUnreachable) {
  GraspFile f = Sample();
  f.grasps[0].quality["reachable"] = false;
  EXPECT_FALSE(ParseGraspFile(GraspFileToJson(f), "mem").grasps[0].reachable());
  json j = GraspFileToJson(f);
  j["grasps"][0]["quality"]["reachable"] = "no";
  EXPECT_NE(ErrorOf(j).find("grasps[0].quality.reachable"), std::string::npos) << ErrorOf(j);
}

TEST(GraspFile, BadFilesAreRejectedNamingTheGraspAndField) {
  const json good = GraspFileToJson(Sample());
  struct Case {
    const char* what;
    std::function<void(json&)> edit;
    const char* expected;  // substring of the one-line message
  };
  const std::vector<Case> cases = {
      {"zero quaternion",
       [](json& j) {
         j["grasps"][1]["world_from_hand"]["quaternion_xyzw"] = {0, 0, 0, 0};
       },
       "g.json: grasps[1].world_from_hand.quaternion_xyzw: zero quaternion"},
      {"quaternion of 3",
       [](json& j) {
         j["grasps"][0]["world_from_hand"]["quaternion_xyzw"] = {0, 0, 1};
       },
       "grasps[0].world_from_hand.quaternion_xyzw"},
      {"6 joints", [](json& j) { j["grasps"][0]["preshape"].erase(6); }, "grasps[0].preshape"},
      {"8 joints", [](json& j) { j["grasps"][0]["preshape"].push_back(0.0); },
       "grasps[0].preshape"},
      // nlohmann writes NaN as null: a NaN that went out comes back as a non-number.
      {"NaN", [](json& j) { j["grasps"][0]["preshape"][2] = std::nan(""); },
       "grasps[0].preshape[2]"},
      {"NaN position",
       [](json& j) { j["grasps"][1]["world_from_hand"]["position"][0] = std::nan(""); },
       "grasps[1].world_from_hand.position"},
      {"joint beyond its limit", [](json& j) { j["grasps"][0]["preshape"][0] = 2.0; },
       "grasps[0].preshape[0]: base_rotation = 2 rad outside the joint limits"},
      {"unknown key", [](json& j) { j["grasps"][1]["colour"] = "red"; },
       "grasps[1].colour: unknown key"},
      {"unknown contact key", [](json& j) { j["grasps"][0]["contacts"][2]["force"] = 1; },
       "grasps[0].contacts[2].force: unknown key"},
      {"unknown top key", [](json& j) { j["version"] = 2; }, "version: unknown key"},
      {"zero normal",
       [](json& j) {
         j["grasps"][0]["contacts"][1]["normal"] = {0, 0, 0};
       },
       "grasps[0].contacts[1].normal: zero-length vector"},
      {"four fingers", [](json& j) { j["grasps"][1]["fingers"] = 4; }, "grasps[1].fingers"},
      {"no pose", [](json& j) { j["grasps"][1].erase("world_from_hand"); },
       "grasps[1]: missing world_from_hand"},
      {"duplicate id", [](json& j) { j["grasps"][1]["id"] = 0; }, "grasps[1].id: duplicate id 0"},
      {"wrong format", [](json& j) { j["format"] = "ecvgrasp-grasps/2"; }, "format"},
      {"wrong frame", [](json& j) { j["frame"] = "table"; }, "frame"},
      {"grasps not a list", [](json& j) { j["grasps"] = 3; }, "grasps"},
  };
  for (const Case& c : cases) {
    json j = good;
    c.edit(j);
    const std::string error = ErrorOf(j);
    EXPECT_NE(error.find(c.expected), std::string::npos) << c.what << ": " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << c.what;  // one line
  }
}

TEST(GraspFile, FilesThatAreNotJsonAreRejectedWithTheirName) {
  const std::filesystem::path dir = testing::ScratchDir();
  const std::filesystem::path bad = dir / "bad.json";
  std::ofstream(bad) << "{\"format\": \"ecvgrasp-grasps/1\", \"grasps\": [ {\"id\": NaN";
  try {
    ReadGraspFile(bad);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    // The file, where the parser stopped, and why.
    EXPECT_NE(std::string(e.what()).find(bad.string() + ": grasps[0].id: malformed JSON at line 1"),
              std::string::npos)
        << e.what();
  }
  const std::filesystem::path huge = dir / "huge.json";
  std::ofstream(huge) << "{\"format\": \"ecvgrasp-grasps/1\", \"frame\": \"world\",\n"
                         "\"grasps\": [{\"id\": 0, \"type\": \"x\", \"fingers\": 2,\n"
                         "\"world_from_hand\": {\"position\": [0, 1e999, 0]}}]}";
  try {
    ReadGraspFile(huge);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("grasps[0].world_from_hand.position[1]: number out of range"),
        std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ReadGraspFile(dir / "missing.json"), InputError);
  // And a good file through the file functions.
  const std::filesystem::path good = dir / "grasps.json";
  WriteGraspFile(good, Sample());
  EXPECT_EQ(ReadGraspFile(good).grasps.size(), 2u);
}

}  // namespace
}  // namespace ecvgrasp
