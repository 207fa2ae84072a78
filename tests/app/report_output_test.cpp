// SPDX-License-Identifier: MIT
// Where a report goes: an existing folder that is not an ecvgrasp output (or a file) is refused
// with exit 2 and left untouched; a report killed midway leaves the previous report intact and
// byte-identical, and the next report replaces it and clears what the killed one left behind.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/inotify.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "tests/testing/test_paths.h"

extern char** environ;

namespace ecvgrasp {
namespace {
namespace fs = std::filesystem;
using testing::Quote;
using testing::RunEcvgrasp;
using testing::Slurp;

const fs::path Scene() { return testing::ScenesDir() / "demo" / "single_standing.json"; }
const char* const kQuick = " --set render.spp=1 --set views.width=160 --set views.ring_views=2";

TEST(ReportOutput, AForeignFolderOrAFileIsRefusedAndKept) {
  const fs::path dir = testing::ScratchDir();
  fs::create_directories(dir / "thesis");
  std::ofstream(dir / "thesis" / "chapter1.tex") << "precious";
  const auto r =
      RunEcvgrasp("report " + Quote(Scene()) + " --out " + Quote(dir / "thesis") + kQuick);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("refusing"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(Slurp(dir / "thesis" / "chapter1.tex"), "precious");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "thesis"), fs::directory_iterator()), 1);
  std::ofstream(dir / "file.txt") << "x";
  const auto f =
      RunEcvgrasp("report " + Quote(Scene()) + " --out " + Quote(dir / "file.txt") + kQuick);
  EXPECT_EQ(f.exit_code, 2);
  EXPECT_EQ(Slurp(dir / "file.txt"), "x");
  // Nothing was staged beside them.
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".partial-"), std::string::npos) << e.path();
  }
}

TEST(ReportOutput, AReportKilledMidwayLeavesThePreviousReportIntact) {
  const fs::path dir = testing::ScratchDir();
  const fs::path out = dir / "report";
  const auto first = RunEcvgrasp("report " + Quote(Scene()) + " --out " + Quote(out) + kQuick);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const std::string index = Slurp(out / "index.html");
  const fs::path page = out / "scenes" / "saltbox-standing" / "index.html";
  const std::string scene_page = Slurp(page);
  ASSERT_FALSE(index.empty());

  // Watch the parent folder; the second report's staging folder appearing means it has started
  // writing (the event, not a timer, tells us when).
  const int watch = inotify_init1(IN_CLOEXEC);
  ASSERT_GE(watch, 0);
  ASSERT_GE(inotify_add_watch(watch, dir.c_str(), IN_CREATE), 0);
  const std::string bin = testing::EcvgraspBinary().string();
  const std::string scene = Scene().string(), out_s = out.string();
  std::vector<std::string> args = {bin, "report", scene, "--out", out_s, "--set", "render.spp=4"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t child = -1;
  ASSERT_EQ(posix_spawn(&child, bin.c_str(), &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  const std::string staging_prefix = ".report.partial-" + std::to_string(child) + "-";
  bool started = false;
  alignas(inotify_event) char buffer[4096];
  while (!started) {
    const ssize_t n = read(watch, buffer, sizeof(buffer));
    ASSERT_GT(n, 0);
    for (char* p = buffer; p < buffer + n;) {
      const auto* e = reinterpret_cast<const inotify_event*>(p);
      if (e->len > 0 && std::string(e->name).rfind(staging_prefix, 0) == 0) started = true;
      p += sizeof(inotify_event) + e->len;
    }
  }
  close(watch);
  ASSERT_EQ(kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the report finished before it was killed";

  EXPECT_EQ(Slurp(out / "index.html"), index);
  EXPECT_EQ(Slurp(page), scene_page);
  EXPECT_TRUE(fs::exists(out / ".ecvgrasp-output"));

  // The next report replaces it and removes what the killed one left.
  const auto again =
      RunEcvgrasp("report " + Quote(Scene()) + " --out " + Quote(out) + kQuick + " --title again");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(Slurp(out / "index.html").find("again"), std::string::npos);
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".partial-"), std::string::npos) << e.path();
  }
}

}  // namespace
}  // namespace ecvgrasp
