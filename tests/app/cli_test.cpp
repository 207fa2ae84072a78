// SPDX-License-Identifier: MIT
// End-to-end tests of the ecvgrasp executable: help, exit codes, error lines, the output
// contract of `render`, byte-for-byte determinism, and that bad input leaves nothing behind.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

#include "core/grasp/grasp_file.h"
#include "core/io/calib_io.h"
#include "core/io/image_io.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {
namespace fs = std::filesystem;
using testing::Quote;
using testing::RunEcvgrasp;
using testing::Slurp;

fs::path FirstDemoScene() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(testing::ScenesDir() / "demo")) {
    if (e.path().extension() == ".json") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files.at(0);
}

int Lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

TEST(Cli, HelpListsEveryCommandAndExitsZero) {
  const auto r = RunEcvgrasp("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* cmd : {"render", "analyze", "report", "demo"}) {
    EXPECT_NE(r.out.find(cmd), std::string::npos) << cmd;
  }
  for (const char* cmd : {"render", "analyze", "report", "demo"}) {
    const auto h = RunEcvgrasp(std::string(cmd) + " --help");
    EXPECT_EQ(h.exit_code, 0) << cmd;
    EXPECT_NE(h.out.find("--out"), std::string::npos) << cmd;
  }
}

TEST(Cli, BadUsageIsExitTwoWithOneLine) {
  for (const char* args : {"", "frobnicate", "render", "render nosuch.json", "report --out x",
                           "analyze --left a.png --out x"}) {
    const auto r = RunEcvgrasp(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(Lines(r.err), 1) << args << "\n" << r.err;
  }
}

TEST(Cli, BadOverridesAreExitTwoNamingTheOption) {
  const fs::path out = testing::ScratchDir() / "out";
  for (const char* set :
       {"render.spp=0", "render.spp=many", "render.nosuch=1", "nostage.x=1", "garbage"}) {
    const auto r =
        RunEcvgrasp("render " + Quote(FirstDemoScene()) + " --out " + Quote(out) + " --set " + set);
    EXPECT_EQ(r.exit_code, 2) << set << "\n" << r.err;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    const std::string name = std::string(set).substr(0, std::string(set).find('='));
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST(Cli, RenderWritesTheOutputContractDeterministically) {
  const fs::path dir = testing::ScratchDir();
  const std::string scene = Quote(FirstDemoScene());
  for (const char* name : {"a", "b"}) {
    const auto r =
        RunEcvgrasp("render " + scene + " --out " + Quote(dir / name) + " --set render.spp=1");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const fs::path a = dir / "a";
  for (const char* f :
       {"left.png", "right.png", "calib.yml", "gt/depth.tiff", "gt/ids.png", "gt/normals.tiff"}) {
    ASSERT_TRUE(fs::exists(a / f)) << f;
    EXPECT_EQ(Slurp(a / f), Slurp(dir / "b" / f)) << f << " differs between identical runs";
  }
  const CalibrationFile calib = ReadCalibration(a / "calib.yml");
  ASSERT_TRUE(calib.rectified);
  EXPECT_TRUE(calib.rig.world_from_cam.has_value());
  EXPECT_TRUE(calib.rig.table_plane_in_cam.has_value());
  const cv::Mat left = cv::imread((a / "left.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat ids = cv::imread((a / "gt/ids.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat depth = ReadFloatTiff(a / "gt/depth.tiff");
  const cv::Mat normals = ReadFloatTiff(a / "gt/normals.tiff");
  EXPECT_EQ(left.type(), CV_8UC3);
  EXPECT_EQ(left.cols, calib.rig.camera.width);
  EXPECT_EQ(left.rows, calib.rig.camera.height);
  EXPECT_EQ(ids.type(), CV_16UC1);
  EXPECT_EQ(depth.type(), CV_32FC1);
  EXPECT_EQ(normals.type(), CV_32FC3);
  double max_id = 0;
  cv::minMaxLoc(ids, nullptr, &max_id);
  EXPECT_GE(max_id, 2) << "no object visible";

  // Another seed changes the sensor noise.
  const auto r = RunEcvgrasp("render " + scene + " --out " + Quote(dir / "c") +
                             " --set render.spp=1 --seed 12345");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(Slurp(a / "left.png"), Slurp(dir / "c" / "left.png"));
}

// The malformed scene and model files of tests/data/malformed/ (listed with the field and the
// reason each must name in cases.json), given to every command that reads a scene: exit code 2,
// one line "<offending file>: <field>: <reason>", no output.
TEST(Cli, MalformedScenesAreExitTwoNamingFileAndFieldWithNoOutput) {
  const fs::path data = testing::SourceDir() / "tests" / "data" / "malformed";
  const nlohmann::json cases = nlohmann::json::parse(Slurp(data / "cases.json"));
  ASSERT_GE(cases.size(), 12u);
  const fs::path dir = testing::ScratchDir();
  int i = 0;
  for (const char* command : {"render", "analyze", "report"}) {
    for (const auto& c : cases) {
      const fs::path out = dir / ("out" + std::to_string(i++));
      const fs::path scene = data / c.at("file").get<std::string>();
      const auto r =
          RunEcvgrasp(std::string(command) + " " + Quote(scene) + " --out " + Quote(out));
      SCOPED_TRACE(std::string(command) + " " + scene.string());
      EXPECT_EQ(r.exit_code, 2) << r.err;
      EXPECT_EQ(Lines(r.err), 1) << r.err;
      const std::string named =
          fs::path(c.value("offending_file", scene.filename().string())).filename().string();
      const size_t at = r.err.find(named + ": " + c.at("field_substring").get<std::string>());
      EXPECT_NE(at, std::string::npos) << r.err;
      if (at != std::string::npos) {
        EXPECT_NE(r.err.find(c.at("what_substring").get<std::string>(), at), std::string::npos)
            << r.err;
      }
      EXPECT_FALSE(fs::exists(out));
    }
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 0)
      << "a failed run left something behind in " << dir;
}

TEST(Cli, AnalyzeRejectsBadRealPairs) {
  const fs::path dir = testing::ScratchDir();
  const auto r = RunEcvgrasp("render " + Quote(FirstDemoScene()) + " --out " + Quote(dir / "pair") +
                             " --set render.spp=1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path pair = dir / "pair";
  cv::Mat left = cv::imread((pair / "left.png").string());
  cv::Mat small;
  cv::resize(left, small, cv::Size(left.cols / 2, left.rows / 2));
  cv::imwrite((dir / "small.png").string(), small);
  std::ofstream(dir / "empty.png") << "";
  const std::string calib = " --calib " + Quote(pair / "calib.yml");
  struct Case {
    std::string args, expect;
  } cases[] = {
      {"--left " + Quote(pair / "left.png") + " --right " + Quote(dir / "small.png") + calib,
       "small.png"},
      {"--left " + Quote(dir / "empty.png") + " --right " + Quote(pair / "right.png") + calib,
       "empty.png"},
      {"--left " + Quote(pair / "left.png") + " --right " + Quote(pair / "right.png") +
           " --calib " + Quote(dir / "nosuch.yml"),
       "nosuch.yml"},
  };
  for (const Case& c : cases) {
    const auto a = RunEcvgrasp("analyze " + c.args + " --out " + Quote(dir / "out"));
    EXPECT_EQ(a.exit_code, 2) << a.err;
    EXPECT_EQ(Lines(a.err), 1) << a.err;
    EXPECT_NE(a.err.find(c.expect), std::string::npos) << a.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

TEST(Cli, ReportEscapesSceneStrings) {
  const fs::path dir = testing::ScratchDir();
  nlohmann::json scene = nlohmann::json::parse(Slurp(FirstDemoScene()));
  scene["name"] = "<script>alert(1)</script>";
  scene["category"] = "single/\"quoted\" & <b>bold</b>";
  // Keep model paths valid from the copy's folder: point them at the library by absolute path
  // inside a root that holds the library.
  fs::create_directories(dir / "suite" / "objects");
  fs::copy(testing::ScenesDir() / "objects", dir / "suite" / "objects",
           fs::copy_options::recursive);
  for (auto& o : scene["objects"]) {
    if (o.contains("model") && o["model"].is_string()) {
      std::string m = o["model"];
      m = m.substr(m.find("objects/"));
      o["model"] = m;
    }
  }
  std::ofstream(dir / "suite" / "evil.json") << scene.dump(1);
  const auto r = RunEcvgrasp("report " + Quote(dir / "suite" / "evil.json") + " --out " +
                             Quote(dir / "report") + " --set render.spp=1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string index = Slurp(dir / "report" / "index.html");
  EXPECT_EQ(index.find("<script>alert"), std::string::npos);
  EXPECT_NE(index.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  EXPECT_EQ(index.find("<b>bold</b>"), std::string::npos);
  bool found_page = false;
  for (const auto& e : fs::recursive_directory_iterator(dir / "report" / "scenes")) {
    if (e.path().filename() != "index.html") continue;
    found_page = true;
    const std::string page = Slurp(e.path());
    EXPECT_EQ(page.find("<script>alert"), std::string::npos);
    EXPECT_NE(page.find("&lt;script&gt;"), std::string::npos);
  }
  EXPECT_TRUE(found_page);
  EXPECT_NE(r.out.find("index.html"), std::string::npos);
}

}  // namespace
}  // namespace ecvgrasp

namespace ecvgrasp {
namespace {

TEST(Cli, AnalyzeWritesEveryHierarchyKeyDeterministicallyAndHonoursSet) {
  const fs::path dir = testing::ScratchDir();
  const std::string scene = Quote(FirstDemoScene());
  for (const char* name : {"a", "b"}) {
    const auto r =
        RunEcvgrasp("analyze " + scene + " --out " + Quote(dir / name) + " --set render.spp=1");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::string a = Slurp(dir / "a" / "hierarchy.json");
  EXPECT_EQ(a, Slurp(dir / "b" / "hierarchy.json")) << "hierarchy.json differs between runs";
  const nlohmann::json h = nlohmann::json::parse(a);
  for (const char* key : {"primitives2d", "segments3d", "contours", "contour_pairs", "texlets",
                          "surflings", "surfaces"}) {
    ASSERT_TRUE(h.contains(key)) << key;
    EXPECT_FALSE(h[key].empty()) << key;
  }
  // A coarser hex grid gives fewer texlets: --set reaches the texture branch.
  const auto r = RunEcvgrasp("analyze " + scene + " --out " + Quote(dir / "c") +
                             " --set render.spp=1 --set texlets.cell_radius=9");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json c = nlohmann::json::parse(Slurp(dir / "c" / "hierarchy.json"));
  EXPECT_LT(c["texlets"].size(), h["texlets"].size() * 0.7);
  const nlohmann::json options = nlohmann::json::parse(Slurp(dir / "c" / "options.json"));
  EXPECT_DOUBLE_EQ(options["texlets"]["cell_radius"].get<double>(), 9.0);
}

}  // namespace
}  // namespace ecvgrasp

namespace ecvgrasp {
namespace {

// The ten layers of the two branches, and the three ground-truth layers a real pair cannot have.
const char* const kBranchLayers[] = {
    "edges-primitives-left", "edges-primitives-right", "edges-segments",  "edges-contours",
    "edges-contour-pairs",   "texture-disparity",      "texture-texlets", "texture-surflings",
    "texture-surfaces",      "texture-boundaries"};
const char* const kGroundTruthLayers[] = {"gt-depth", "gt-ids", "gt-normals"};

// A 2D layer's picture as the page shows it by default: PNG for flat false colours and the
// surfaces layer (--compare matches it pixel for pixel), JPEG for drawings over the image.
std::string LayerFile(const std::string& layer) {
  const bool png =
      layer == "texture-disparity" || layer == "texture-surfaces" || layer.rfind("gt-", 0) == 0;
  return "layers/" + layer + (png ? ".png" : ".jpg");
}

TEST(Cli, ReportOfARealPairHasEveryBranchLayerAndNoGroundTruth) {
  const fs::path dir = testing::ScratchDir();
  const auto r = RunEcvgrasp("render " + Quote(FirstDemoScene()) + " --out " +
                             Quote(dir / "capture") + " --set render.spp=1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path pair = dir / "capture";
  const auto rep = RunEcvgrasp("report --left " + Quote(pair / "left.png") + " --right " +
                               Quote(pair / "right.png") + " --calib " + Quote(pair / "calib.yml") +
                               " --out " + Quote(dir / "report"));
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  const fs::path page_dir = dir / "report" / "scenes" / "capture-left";
  ASSERT_TRUE(fs::exists(page_dir / "index.html"));
  const std::string page = Slurp(page_dir / "index.html");
  for (const char* layer : kBranchLayers) {
    const std::string file = LayerFile(layer);
    EXPECT_TRUE(fs::exists(page_dir / file)) << layer;
    EXPECT_NE(page.find("data-layer=\"" + std::string(layer) + "\""), std::string::npos) << layer;
    EXPECT_NE(page.find("src=\"" + file + "\""), std::string::npos) << layer;
  }
  for (const char* layer : kGroundTruthLayers) {
    EXPECT_FALSE(fs::exists(page_dir / LayerFile(layer))) << layer;
    EXPECT_EQ(page.find("data-layer=\"" + std::string(layer) + "\""), std::string::npos) << layer;
  }
  EXPECT_FALSE(fs::exists(page_dir / "gt")) << "a real pair has no ground truth to write";
  EXPECT_NE(Slurp(dir / "report" / "index.html").find("real pair"), std::string::npos);
}

// The same scene's page has every layer, ground truth included (the real-pair test above would
// pass on a report without ground-truth layers at all otherwise).
TEST(Cli, ReportOfASceneHasEveryBranchAndGroundTruthLayer) {
  const fs::path dir = testing::ScratchDir();
  const auto rep = RunEcvgrasp("report " + Quote(FirstDemoScene()) + " --out " +
                               Quote(dir / "report") + " --set render.spp=1");
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  int pages = 0;
  for (const auto& e : fs::directory_iterator(dir / "report" / "scenes")) {
    ++pages;
    for (const char* layer : kBranchLayers) {
      EXPECT_TRUE(fs::exists(e.path() / LayerFile(layer))) << layer;
    }
    for (const char* layer : kGroundTruthLayers) {
      EXPECT_TRUE(fs::exists(e.path() / LayerFile(layer))) << layer;
    }
  }
  EXPECT_EQ(pages, 1);
}

// analyze on a real pair (the rendered pair read back from disk) succeeds and gives the same
// hierarchy as analysing the scene itself: the PNGs are lossless and calib.yml keeps every
// number the analysis uses.
TEST(Cli, AnalyzeOfARealPairSucceedsAndMatchesTheScene) {
  const fs::path dir = testing::ScratchDir();
  const std::string scene = Quote(FirstDemoScene());
  ASSERT_EQ(RunEcvgrasp("render " + scene + " --out " + Quote(dir / "pair") + " --set render.spp=1")
                .exit_code,
            0);
  const fs::path pair = dir / "pair";
  const auto a = RunEcvgrasp("analyze --left " + Quote(pair / "left.png") + " --right " +
                             Quote(pair / "right.png") + " --calib " + Quote(pair / "calib.yml") +
                             " --out " + Quote(dir / "real"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.err.find("error"), std::string::npos) << a.err;
  const auto b =
      RunEcvgrasp("analyze " + scene + " --out " + Quote(dir / "scene") + " --set render.spp=1");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const nlohmann::json real = nlohmann::json::parse(Slurp(dir / "real" / "hierarchy.json"));
  const nlohmann::json rendered = nlohmann::json::parse(Slurp(dir / "scene" / "hierarchy.json"));
  for (const char* key : {"primitives2d", "segments3d", "contours", "contour_pairs", "texlets",
                          "surflings", "surfaces"}) {
    ASSERT_TRUE(real.contains(key)) << key;
    EXPECT_FALSE(real[key].empty()) << key;
    EXPECT_EQ(real[key], rendered[key]) << key << " differs between the pair and the scene";
  }
  EXPECT_TRUE(fs::exists(dir / "real" / "options.json"));
}

// A --out folder that ecvgrasp did not write is never replaced: exit 2, one line naming --out,
// the user's files untouched and nothing left beside the folder.
TEST(Cli, ForeignOutFolderIsRefusedAndKept) {
  const fs::path dir = testing::ScratchDir();
  fs::create_directories(dir / "mine");
  std::ofstream(dir / "mine" / "thesis.tex") << "precious";
  for (const std::string& command : {std::string("render ") + Quote(FirstDemoScene()),
                                     std::string("analyze ") + Quote(FirstDemoScene()),
                                     std::string("report ") + Quote(FirstDemoScene())}) {
    const auto r = RunEcvgrasp(command + " --out " + Quote(dir / "mine") + " --set render.spp=1");
    SCOPED_TRACE(command);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("mine"), std::string::npos) << r.err;
    EXPECT_EQ(Slurp(dir / "mine" / "thesis.tex"), "precious");
    EXPECT_EQ(std::distance(fs::directory_iterator(dir / "mine"), fs::directory_iterator()), 1);
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1)
        << "something was left beside the refused folder";
  }
}

// A failure during work (here: the output cannot be written, as on a full disk) is exit code 1
// with one line saying what failed, and leaves no output behind. The shell caps the size of any
// file the process writes (ulimit -f, in KiB) and ignores SIGXFSZ, so writes beyond the cap fail
// with EFBIG as they would with ENOSPC.
TEST(Cli, FailureDuringWorkIsExitOneWithNoOutput) {
  const fs::path dir = testing::ScratchDir();
  const fs::path out = dir / "out";
  const std::string cmd = "bash -c \"trap '' XFSZ; ulimit -f 64; exec " +
                          Quote(testing::EcvgraspBinary()) + " render " + Quote(FirstDemoScene()) +
                          " --out " + Quote(out) + " --set render.spp=1\" 2>" +
                          Quote(dir / "stderr.txt") + " >/dev/null </dev/null";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal";
  const std::string err = Slurp(dir / "stderr.txt");
  EXPECT_EQ(WEXITSTATUS(status), 1) << err;
  // Progress lines ("ecvgrasp: ...") come first; the error is one line, the last, and nothing
  // else (a library's own message) is printed.
  std::vector<std::string> lines;
  std::stringstream in(err);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_FALSE(lines.empty());
  for (const std::string& line : lines) EXPECT_EQ(line.rfind("ecvgrasp: ", 0), 0u) << err;
  EXPECT_EQ(lines.back().rfind("ecvgrasp: error: ", 0), 0u) << err;
  EXPECT_NE(lines.back().find("cannot write"), std::string::npos) << err;
  EXPECT_EQ(err.find("error"), err.rfind("error")) << "more than one error line:\n" << err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1)
      << "a failed run left something behind in " << dir;
}

}  // namespace
}  // namespace ecvgrasp

namespace ecvgrasp {
namespace {

TEST(Cli, AnalyzeWritesGraspsInTheWorldFrameDeterministically) {
  const fs::path dir = testing::ScratchDir();
  const std::string scene = Quote(FirstDemoScene());
  for (const char* name : {"a", "b"}) {
    const auto r =
        RunEcvgrasp("analyze " + scene + " --out " + Quote(dir / name) + " --set render.spp=1");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::string a = Slurp(dir / "a" / "grasps.json");
  EXPECT_EQ(a, Slurp(dir / "b" / "grasps.json")) << "grasps.json differs between runs";
  const GraspFile file = ReadGraspFile(dir / "a" / "grasps.json");  // our own reader accepts it
  EXPECT_EQ(file.frame, "world");  // a rendered scene's calibration knows world_from_cam
  ASSERT_FALSE(file.grasps.empty());
  const std::set<std::string> types = {"e2EGA1", "e2EGA2", "e2EGA3", "s2EGA1", "s3EGA1", "s2EGA3"};
  for (const GraspRecord& g : file.grasps) {
    EXPECT_TRUE(types.count(g.type)) << g.type;
    EXPECT_EQ(g.fingers, g.type == "s3EGA1" ? 3 : 2);
    EXPECT_TRUE(g.preshape.has_value());
    EXPECT_EQ(g.contacts.size(), static_cast<size_t>(g.fingers));
  }
}

TEST(Cli, AnalyzeOfARealPairWithoutWorldFromCamWritesCameraFrameGrasps) {
  const fs::path dir = testing::ScratchDir();
  const auto r = RunEcvgrasp("render " + Quote(FirstDemoScene()) + " --out " +
                             Quote(dir / "capture") + " --set render.spp=1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path pair = dir / "capture";
  StereoRig rig = ReadCalibration(pair / "calib.yml").rig;
  rig.world_from_cam.reset();
  rig.table_plane_in_cam.reset();
  WriteCalibration(dir / "calib.yml", rig);
  const auto an = RunEcvgrasp("analyze --left " + Quote(pair / "left.png") + " --right " +
                              Quote(pair / "right.png") + " --calib " + Quote(dir / "calib.yml") +
                              " --out " + Quote(dir / "out"));
  ASSERT_EQ(an.exit_code, 0) << an.err;
  const nlohmann::json j = nlohmann::json::parse(Slurp(dir / "out" / "grasps.json"));
  EXPECT_EQ(j["frame"], "camera");
  ASSERT_FALSE(j["grasps"].empty());
  EXPECT_TRUE(j["grasps"][0].contains("camera_from_hand"));
  EXPECT_FALSE(j["grasps"][0].contains("world_from_hand"));
  EXPECT_EQ(ReadGraspFile(dir / "out" / "grasps.json").frame, "camera");
}

}  // namespace
}  // namespace ecvgrasp
