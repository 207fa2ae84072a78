// SPDX-License-Identifier: MIT
// `ecvgrasp report SCENE --compare DIR` (issue 14 item 5): two runs of one scene with different
// texture options, the second put beside the first; and DIR missing, not a run, or of another
// scene refused with one line, exit 2 and no output.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <sstream>

#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {
namespace fs = std::filesystem;
using testing::Quote;
using testing::RunEcvgrasp;
using testing::Slurp;

nlohmann::json ReadJson(const fs::path& p) { return nlohmann::json::parse(Slurp(p)); }

const fs::path kScene = testing::ScenesDir() / "demo" / "double_touching.json";
// Quick runs: one sample per pixel, no trials, no ring views.
const std::string kQuick =
    " --set render.spp=1 --set trials.max_per_scene=0 --set views.ring_views=0";

// The page's row of a count: {this, other}.
std::pair<long, long> CountRow(const std::string& page, const std::string& key) {
  const std::regex row("<tr data-count=\"" + key +
                       "\"><td>[^<]*</td><td class=\"num\">(\\d+)</td><td class=\"num\">(\\d+)"
                       "</td></tr>");
  std::smatch m;
  if (!std::regex_search(page, m, row)) return {-1, -1};
  return {std::stol(m[1]), std::stol(m[2])};
}

long TexletsInSurfaces(const nlohmann::json& h) {
  long n = 0;
  for (const auto& t : h["texlets"]) n += t["surfling"].get<int>() >= 0 ? 1 : 0;
  return n;
}

// Two reports of the touching boxes, the second with a stricter normal angle between surflings
// and --compare the first: the page lists exactly that option with both values, shows both
// surfaces layers (the first run's drawn again from its files, pixel for pixel its own layer)
// and both runs' counts as their hierarchy.json has them.
TEST(ReportCompare, ListsTheChangedOptionAndBothRunsSurfacesWithTheirCounts) {
  const fs::path dir = testing::ScratchDir();
  const auto a = RunEcvgrasp("report " + Quote(kScene) + " --out " + Quote(dir / "a") + kQuick);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto b =
      RunEcvgrasp("report " + Quote(kScene) + " --out " + Quote(dir / "b") + kQuick +
                  " --set surfaces.max_normal_angle_deg=5 --compare " + Quote(dir / "a"));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const fs::path pa = dir / "a" / "scenes" / "saltbox-teabox-touching";
  const fs::path pb = dir / "b" / "scenes" / "saltbox-teabox-touching";
  ASSERT_TRUE(fs::exists(pb / "index.html"));
  const std::string page = Slurp(pb / "index.html");
  EXPECT_EQ(Slurp(pa / "index.html").find("id=\"compare\""), std::string::npos);
  ASSERT_NE(page.find("<section id=\"compare\""), std::string::npos);
  EXPECT_NE(page.find("1 option(s) differ"), std::string::npos);
  EXPECT_NE(page.find("<tr data-option=\"surfaces.max_normal_angle_deg\"><td><code>surfaces."
                      "max_normal_angle_deg</code></td><td class=\"num\">5</td><td "
                      "class=\"num\">35</td></tr>"),
            std::string::npos);
  EXPECT_NE(page.find("href=\"../../../a/scenes/saltbox-teabox-touching/index.html\""),
            std::string::npos);

  // The other run's surfaces layer, drawn again from its hierarchy.json and options.json.
  const cv::Mat redrawn = cv::imread((pb / "compare" / "texture-surfaces.png").string());
  const cv::Mat own = cv::imread((pa / "layers" / "texture-surfaces.png").string());
  ASSERT_FALSE(redrawn.empty());
  ASSERT_EQ(redrawn.size(), own.size());
  EXPECT_EQ(cv::norm(redrawn, own, cv::NORM_INF), 0) << "the redrawn layer differs";
  const cv::Mat mine = cv::imread((pb / "layers" / "texture-surfaces.png").string());
  EXPECT_GT(cv::norm(mine, own, cv::NORM_INF), 0) << "the two runs' surfaces look the same";

  const nlohmann::json ha = ReadJson(pa / "hierarchy.json"), hb = ReadJson(pb / "hierarchy.json");
  EXPECT_EQ(CountRow(page, "surfaces"), std::make_pair(static_cast<long>(hb["surfaces"].size()),
                                                       static_cast<long>(ha["surfaces"].size())));
  EXPECT_EQ(CountRow(page, "texlets_in_surfaces"),
            std::make_pair(TexletsInSurfaces(hb), TexletsInSurfaces(ha)));
  EXPECT_GT(hb["surfaces"].size(), ha["surfaces"].size()) << "5 deg should split more";
  // Ground truth: per object the surfaces of 20+ texlets, as each run's inspector data says.
  for (const char* object : {"object_0", "object_1"}) {
    const auto row = CountRow(page, object);
    EXPECT_GE(row.first, 1) << object;
    EXPECT_GE(row.second, 1) << object;
  }

  // A scene folder of the report, and an `analyze` folder, do as well as the report.
  const auto c = RunEcvgrasp("report " + Quote(kScene) + " --out " + Quote(dir / "c") + kQuick +
                             " --compare " + Quote(pa));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(Slurp(dir / "c" / "scenes" / "saltbox-teabox-touching" / "index.html")
                .find("No option differs."),
            std::string::npos);
  const auto an = RunEcvgrasp("analyze " + Quote(kScene) + " --out " + Quote(dir / "an") + kQuick +
                              " --set surfaces.max_normal_angle_deg=5");
  ASSERT_EQ(an.exit_code, 0) << an.err;
  const auto d = RunEcvgrasp("report " + Quote(kScene) + " --out " + Quote(dir / "d") + kQuick +
                             " --compare " + Quote(dir / "an"));
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const std::string page_d = Slurp(dir / "d" / "scenes" / "saltbox-teabox-touching" / "index.html");
  EXPECT_EQ(CountRow(page_d, "surfaces").second, static_cast<long>(hb["surfaces"].size()));
  EXPECT_TRUE(cv::imread((dir / "d" / "scenes" / "saltbox-teabox-touching" / "compare" /
                          "texture-surfaces.png")
                             .string())
                  .size() == own.size());
}

// Bad --compare folders: one line on stderr naming the folder, exit 2, nothing written.
TEST(ReportCompare, AMissingForeignOrOtherSceneFolderIsExitTwoWithOneLineAndNoOutput) {
  const fs::path dir = testing::ScratchDir();
  fs::create_directories(dir / "not-a-run");
  std::ofstream(dir / "not-a-run" / "notes.txt") << "hello\n";
  const fs::path other = testing::ScenesDir() / "demo" / "double_apart.json";
  const auto an = RunEcvgrasp("analyze " + Quote(other) + " --out " + Quote(dir / "apart") +
                              " --set render.spp=1");
  ASSERT_EQ(an.exit_code, 0) << an.err;
  const std::vector<std::pair<fs::path, std::string>> cases = {
      {dir / "missing", "no such folder"},
      {dir / "not-a-run", "not a report or analysis of a scene"},
      {dir / "apart", "a run of scene"},
  };
  for (const auto& [compare, message] : cases) {
    const fs::path out = dir / ("out-" + compare.filename().string());
    const auto r = RunEcvgrasp("report " + Quote(kScene) + " --out " + Quote(out) + kQuick +
                               " --compare " + Quote(compare));
    EXPECT_EQ(r.exit_code, 2) << compare << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(compare.string()), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << out;
  }
}

}  // namespace
}  // namespace ecvgrasp
