// SPDX-License-Identifier: MIT
// A new user's first hour, end to end through the executable: meshes from outside the scene
// folder, discoverable options, warnings for scenes that are valid but probably wrong, reuse
// of a render folder, and the small things (names, JSON syntax errors, inline models).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/common/options.h"
#include "core/scene/scene_loader.h"
#include "core/scene/scene_warnings.h"
#include "core/texture/texture_branch.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {
namespace fs = std::filesystem;
using testing::Quote;
using testing::RunEcvgrasp;
using testing::Slurp;

constexpr const char* kPackagedPly = "/usr/share/assimp/models/PLY/cube.ply";

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

int Lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

// A small scene (320x240, 1 spp in the tests) in `dir`, whose objects/ is a symlink to the
// scene library, with `objects` as the JSON list of objects and `table` as the table size.
fs::path WriteScene(const fs::path& dir, const std::string& objects,
                    const std::string& table = "[1.2, 0.8]", const std::string& name = "user") {
  std::error_code ec;
  fs::create_symlink(testing::ScenesDir() / "objects", dir / "objects", ec);
  const fs::path file = dir / (name + ".json");
  std::ofstream(file) << R"({"format": "ecvgrasp-scene/1", "name": ")" << name
                      << R"(", "category": "test", "seed": 4,
 "camera": {"width": 320, "height": 240, "fx": 275, "fy": 275, "cx": 160, "cy": 120,
            "baseline": 0.12, "position": [-0.06, -0.46, 0.5], "look_at": [-0.06, 0, 0.05]},
 "lights": [{"type": "point", "position": [0.35, -0.45, 1.2], "intensity": 1.6}],
 "table": {"size": )" << table
                      << R"(, "texture": {"kind": "wood", "seed": 1}},
 "objects": )" << objects
                      << "}\n";
  return file;
}

std::string MeshObject(const std::string& mesh, double scale, const std::string& position) {
  return R"({"model": {"name": "cube", "shape": {"mesh": ")" + mesh + R"(", "scale": )" +
         std::to_string(scale) +
         R"(}, "mass": 0.1, "friction": 0.5, "texture": {"kind": "plain", "colour": "#808080"}},
      "position": )" +
         position + "}";
}

const char* kFast = " --set render.spp=1";

TEST(CliUser, PackagedMeshByAbsolutePathRendersWithSceneRootAndTheErrorNamesIt) {
  ASSERT_TRUE(fs::exists(kPackagedPly)) << "install Debian's assimp-testmodels";
  const fs::path dir = testing::ScratchDir();
  const fs::path scene = WriteScene(dir, "[" + MeshObject(kPackagedPly, 0.02, "[0, 0.02]") + "]");
  const fs::path out = dir / "out";
  const auto refused = RunEcvgrasp("render " + Quote(scene) + " --out " + Quote(out) + kFast);
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_EQ(Lines(refused.err), 1) << refused.err;
  EXPECT_NE(refused.err.find("objects[0].model.shape.mesh"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--scene-root"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(out));

  const auto ok = RunEcvgrasp("render " + Quote(scene) + " --out " + Quote(out) +
                              " --scene-root /usr/share/assimp/models" + kFast);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_TRUE(fs::exists(out / "left.png"));
  EXPECT_TRUE(fs::exists(out / "gt/ids.png"));
}

TEST(CliUser, OptionsListsEveryTextureOptionWithItsUnit) {
  const auto r = RunEcvgrasp("options texture");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Independently of the app's catalogue: the texture branch's own field list.
  int listed = 0;
  for (const OptionInfo& o : DescribeOptions(TextureBranchOptions{})) {
    SCOPED_TRACE(o.stage + "." + o.name);
    const auto at = r.out.find("\n  " + o.name + " ", r.out.find(o.stage + "  (--set"));
    ASSERT_NE(at, std::string::npos) << r.out;
    const std::string line = r.out.substr(at + 1, r.out.find('\n', at + 1) - at - 1);
    EXPECT_NE(line.find(o.meaning), std::string::npos) << line;
    EXPECT_TRUE(o.unit.empty() || line.find(o.unit) != std::string::npos) << line;
    EXPECT_TRUE(o.range.empty() || line.find(o.range) != std::string::npos) << line;
    ++listed;
  }
  EXPECT_GT(listed, 30);
  EXPECT_EQ(r.out.find("primitives"), std::string::npos) << "an edge stage in the texture list";

  const auto changed = RunEcvgrasp("options texlets --set texlets.cell_radius=8");
  EXPECT_NE(changed.out.find("(default 6"), std::string::npos) << changed.out;
  const auto unknown = RunEcvgrasp("options textur");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("texture"), std::string::npos) << unknown.err;
}

const char* kTeaBox = R"([{"model": "objects/tea_box.json", "position": [0, 0.02]}])";

TEST(CliUser, MisspeltOptionListsTheValidNames) {
  const fs::path dir = testing::ScratchDir();
  const fs::path scene = WriteScene(dir, kTeaBox);
  const auto r =
      RunEcvgrasp("render " + Quote(scene) + " --out " + Quote(dir / "o") + " --set render.sppp=8");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("render.sppp"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("spp,"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o"));
}

struct WarningCase {
  const char* name;
  std::string objects;
  std::string table;
  const char* expected;  // a phrase of the warning
};

TEST(CliUser, EachWarningIsTriggeredByItsSceneOnceOnStderrAndOnThePage) {
  ASSERT_TRUE(fs::exists(kPackagedPly)) << "install Debian's assimp-testmodels";
  const std::string tea = R"({"model": "objects/tea_box.json", "position": )";
  const std::vector<WarningCase> cases = {
      {"invisible", "[" + tea + "[1.4, 1.4]}]", "[3, 3]", "not visible in either camera"},
      {"too-large",
       R"([{"model": {"name": "slab", "shape": {"box": [1.5, 0.2, 0.02]}, "mass": 1,
          "friction": 0.5, "texture": {"kind": "noise", "seed": 1, "colour": "#806040"}}, "position": [0, 0]}])",
       "[1.2, 0.8]", "larger than the table"},
      {"overhang", "[" + tea + "[0.58, 0]}]", "[1.2, 0.8]", "hangs over the edge"},
      {"mesh-size", "[" + MeshObject(kPackagedPly, 2.0, "[0, 0]") + "]", "[9, 9]",
       "expected 1 cm to 1 m"},
      {"untextured-mesh", "[" + MeshObject(kPackagedPly, 0.02, "[0, 0]") + "]", "[1.2, 0.8]",
       "no texture or vertex colours"},
  };
  for (const WarningCase& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path dir = testing::ScratchDir() / c.name;
    fs::create_directories(dir);
    const fs::path scene = WriteScene(dir, c.objects, c.table, c.name);
    const auto r = RunEcvgrasp("report " + Quote(scene) + " --out " + Quote(dir / "report") +
                               " --scene-root /usr/share/assimp/models" + kFast);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(Count(r.err, c.expected), 1) << r.err;
    const std::string page = Slurp(dir / "report/scenes" / c.name / "index.html");
    EXPECT_NE(page.find("id=\"warnings\""), std::string::npos);
    EXPECT_EQ(Count(page, c.expected), 1);
  }
}

TEST(CliUser, DemoScenesHaveNoWarnings) {
  for (const auto& e : fs::directory_iterator(testing::ScenesDir() / "demo")) {
    if (e.path().extension() != ".json") continue;
    SceneLoadOptions fast;
    fast.texels_per_metre = 200;
    const std::vector<std::string> w = SceneWarnings(LoadScene(e.path(), fast));
    EXPECT_TRUE(w.empty()) << e.path() << ": " << (w.empty() ? "" : w.front());
  }
}

TEST(CliUser, ReportOfARenderFolderEqualsReportOfTheSceneWithoutRenderingAgain) {
  const fs::path dir = testing::ScratchDir();
  const fs::path scene = WriteScene(
      dir, R"([{"model": "objects/tea_box.json", "position": [0, 0.02], "rpy_deg": [0, 0, 20]}])");
  ASSERT_EQ(RunEcvgrasp("render " + Quote(scene) + " --out " + Quote(dir / "r") + kFast).exit_code,
            0);
  const auto from_scene =
      RunEcvgrasp("report " + Quote(scene) + " --out " + Quote(dir / "a") + kFast);
  const auto from_folder =
      RunEcvgrasp("report " + Quote(dir / "r") + " --out " + Quote(dir / "b") + kFast);
  ASSERT_EQ(from_scene.exit_code, 0) << from_scene.err;
  ASSERT_EQ(from_folder.exit_code, 0) << from_folder.err;
  EXPECT_NE(from_scene.err.find("rendering"), std::string::npos) << from_scene.err;
  EXPECT_EQ(from_folder.err.find("rendering"), std::string::npos) << from_folder.err;
  const fs::path a = dir / "a/scenes/user", b = dir / "b/scenes/user";
  ASSERT_TRUE(fs::exists(b / "hierarchy.json"));
  EXPECT_EQ(Slurp(a / "hierarchy.json"), Slurp(b / "hierarchy.json"));
  EXPECT_EQ(Slurp(dir / "r/left.png"), Slurp(b / "left.png"));
  // The folder's scene file gives the page its objects.
  EXPECT_NE(Slurp(b / "index.html").find("tea_box"), std::string::npos);
}

TEST(CliUser, AnalyzeKeepsThePairItAnalysedAndCanAnalyseItAgain) {
  const fs::path dir = testing::ScratchDir();
  const fs::path scene = WriteScene(dir, R"([{"model": "objects/can.json", "position": [0, 0]}])");
  ASSERT_EQ(RunEcvgrasp("analyze " + Quote(scene) + " --out " + Quote(dir / "x") + kFast).exit_code,
            0);
  for (const char* f : {"left.png", "right.png", "calib.yml", "gt/depth.tiff", "gt/ids.png",
                        "gt/normals.tiff", "render.json", "hierarchy.json"}) {
    EXPECT_TRUE(fs::exists(dir / "x" / f)) << f;
  }
  const auto again = RunEcvgrasp("analyze " + Quote(dir / "x") + " --out " + Quote(dir / "y"));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.err.find("rendering"), std::string::npos) << again.err;
  EXPECT_EQ(Slurp(dir / "x/hierarchy.json"), Slurp(dir / "y/hierarchy.json"));
}

TEST(CliUser, RealPairReportTakesAName) {
  const fs::path dir = testing::ScratchDir();
  const fs::path scene = WriteScene(dir, kTeaBox);
  ASSERT_EQ(RunEcvgrasp("render " + Quote(scene) + " --out " + Quote(dir / "r") + kFast).exit_code,
            0);
  const fs::path r = dir / "r";
  const auto rep = RunEcvgrasp("report --left " + Quote(r / "left.png") + " --right " +
                               Quote(r / "right.png") + " --calib " + Quote(r / "calib.yml") +
                               " --name 'Lab pair 3' --out " + Quote(dir / "rep"));
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  EXPECT_TRUE(fs::exists(dir / "rep/scenes/lab-pair-3/index.html"));
  EXPECT_NE(Slurp(dir / "rep/index.html").find("Lab pair 3"), std::string::npos);
}

TEST(CliUser, JsonSyntaxErrorsGiveLineColumnAndWhatWasExpected) {
  const fs::path file = testing::ScratchDir() / "broken.json";
  std::ofstream(file) << "{\"format\": \"ecvgrasp-scene/1\",\n \"name\": \"x\"\n \"seed\": 1}\n";
  const auto r = RunEcvgrasp("render " + Quote(file) + " --out " + Quote(file.parent_path() / "o"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("line 3, column"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("expected '}'"), std::string::npos) << r.err;
}

TEST(CliUser, InlineModelShowsItsNameAndShapeOnThePage) {
  const fs::path dir = testing::ScratchDir();
  const fs::path scene = WriteScene(dir, R"([{"model": {"name": "vase", "shape": {"revolution":
      {"profile": [[0, 0], [0.03, 0], [0.04, 0.06], [0.02, 0.12]]}}, "mass": 0.3, "friction": 0.5,
      "texture": {"kind": "noise", "seed": 3, "colour": "#806040"}}, "position": [0, 0.02]}])");
  const auto r = RunEcvgrasp("report " + Quote(scene) + " --out " + Quote(dir / "rep") + kFast);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string page = Slurp(dir / "rep/scenes/user/index.html");
  EXPECT_NE(page.find("vase — inline revolution, 4 profile points, 12.0 cm tall"),
            std::string::npos);
}

}  // namespace
}  // namespace ecvgrasp
