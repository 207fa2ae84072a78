// SPDX-License-Identifier: MIT
// Whole-process fuzzer of the CLI (issue 12): mutated scene files (values replaced by extreme
// numbers or other types, keys deleted or added, array elements dropped or repeated, damaged
// bytes) rendered by the real `ecvgrasp render` at a tiny image size. Every run must end with
// exit code 0, 1 or 2 within the timeout (no signal, no hang); exit 2 prints exactly one error
// line on stderr, as its last line (lines before it can only be the log's own "ecvgrasp: "
// lines); a run that fails leaves no output folder and no staging folder behind, and one that
// succeeds leaves the rendered pair. ECVGRASP_CLI_FUZZ_SCENES=<n> sets the count (default 300,
// what CI runs) and ECVGRASP_CLI_FUZZ_FIRST=<i> the first scene's index (default 0); the exit
// code counts are printed at the end.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdlib>
#include <fstream>
#include <future>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using testing::Slurp;

// The base scenes: the demo scenes and every 16th benchmark scene, shrunk to 48 px wide (the
// intrinsics scaled alike) so one render takes a fraction of a second.
std::vector<json> BaseScenes() {
  std::vector<fs::path> files;
  for (const char* dir : {"demo", "bench"}) {
    std::vector<fs::path> in_dir;
    for (const auto& e : fs::directory_iterator(testing::ScenesDir() / dir)) {
      if (e.path().extension() == ".json") in_dir.push_back(e.path());
    }
    std::sort(in_dir.begin(), in_dir.end());
    for (size_t i = 0; i < in_dir.size(); i += std::string(dir) == "demo" ? 1 : 16) {
      files.push_back(in_dir[i]);
    }
  }
  std::vector<json> scenes;
  for (const auto& f : files) {
    json j = json::parse(Slurp(f));
    json& cam = j["camera"];
    const double k = 48.0 / cam["width"].get<double>();
    cam["width"] = 48;
    cam["height"] = std::max(16, static_cast<int>(std::lround(cam["height"].get<double>() * k)));
    for (const char* key : {"fx", "fy", "cx", "cy"}) cam[key] = cam[key].get<double>() * k;
    scenes.push_back(j);
  }
  return scenes;
}

class SceneMutator {
 public:
  explicit SceneMutator(uint32_t seed) : rng_(seed) {}

  std::string Mutate(json scene) {
    const int count = 1 + Below(3);
    for (int i = 0; i < count; ++i) MutateTree(scene);
    std::string text = scene.dump(1);
    if (Below(4) == 0) DamageBytes(text);
    return text;
  }

 private:
  int Below(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }

  // A random node: walk down from the root, stopping at each level with probability 1/3.
  json* Pick(json& root, json** parent, std::string* key, size_t* index) {
    json* node = &root;
    *parent = nullptr;
    while ((node->is_object() || node->is_array()) && !node->empty() && (Below(3) || !*parent)) {
      *parent = node;
      if (node->is_object()) {
        auto it = node->begin();
        std::advance(it, Below(static_cast<int>(node->size())));
        *key = it.key();
        node = &it.value();
      } else {
        *index = Below(static_cast<int>(node->size()));
        *key = "";
        node = &(*node)[*index];
      }
    }
    return node;
  }

  json Extreme() {
    static const std::array<json, 14> values = {-9223372036854775807.0 - 1,
                                                1e308,
                                                -1e308,
                                                0.0,
                                                -0.0,
                                                -1.0,
                                                1e-300,
                                                1e20,
                                                4294967296.0,
                                                100000.0,
                                                16385.0,
                                                65.0,
                                                1e-5,
                                                0.5};
    return values[Below(static_cast<int>(values.size()))];
  }

  json OtherType() {
    switch (Below(6)) {
      case 0:
        return nullptr;
      case 1:
        return true;
      case 2:
        return "x";
      case 3:
        return json::array();
      case 4:
        return json::object();
      default:
        return json::array({1, "a", nullptr});
    }
  }

  void MutateTree(json& root) {
    json* parent;
    std::string key;
    size_t index = 0;
    json* node = Pick(root, &parent, &key, &index);
    switch (Below(7)) {
      case 0:
      case 1:  // an extreme number (numbers are the most common leaves)
        *node = Extreme();
        break;
      case 2:  // another type
        *node = OtherType();
        break;
      case 3:  // delete the key or element
        if (parent && parent->is_object()) {
          parent->erase(key);
        } else if (parent && parent->is_array()) {
          parent->erase(index);
        }
        break;
      case 4:  // repeat an element, or add an unknown key
        if (parent && parent->is_array()) {
          parent->push_back(*node);
        } else if (node->is_object()) {
          (*node)["unknown_key"] = 1;
        }
        break;
      case 5:  // a number scaled by a power of ten
        if (node->is_number()) *node = node->get<double>() * std::pow(10.0, Below(13) - 6);
        break;
      default:  // a string replaced by a path or text elsewhere
        if (node->is_string()) {
          static const std::array<const char*, 6> strings = {
              "../objects/none.json",         "/dev/zero", "../../../../etc/passwd", "",
              "../objects/meshes/carton.obj", "\x01\n\t"};
          *node = strings[Below(static_cast<int>(strings.size()))];
        } else {
          *node = Extreme();
        }
        break;
    }
  }

  void DamageBytes(std::string& text) {
    if (text.empty()) return;
    const size_t at = static_cast<size_t>(Below(static_cast<int>(text.size())));
    switch (Below(4)) {
      case 0:
        text.resize(at);
        break;
      case 1:
        text[at] = static_cast<char>(Below(256));
        break;
      case 2:
        text.erase(at, 1 + Below(20));
        break;
      default:
        text.insert(at, Below(2) ? "1e999" : "\xff\xfe");
        break;
    }
  }

  std::mt19937 rng_;
};

struct RenderRun {
  int status = 0;  // waitpid status
  std::string err;
  std::vector<std::string> left_behind;  // files beside scene.json after a failed run
  bool output_complete = false;
};

// Renders `text` as <dir>/scene.json into <dir>/out, at most 120 s (then TERM, KILL 10 s later).
RenderRun RenderScene(const fs::path& dir, const std::string& text) {
  fs::create_directories(dir);
  std::ofstream(dir / "scene.json", std::ios::binary) << text;
  const std::string cmd = "timeout -k 10 120 '" + testing::EcvgraspBinary().string() +
                          "' render '" + (dir / "scene.json").string() + "' --out '" +
                          (dir / "out").string() +
                          "' --set render.spp=1 --set render.threads=1"
                          " >/dev/null 2>'" +
                          (dir / "stderr.txt").string() + "' </dev/null";
  RenderRun r;
  r.status = std::system(cmd.c_str());
  r.err = Slurp(dir / "stderr.txt");
  fs::remove(dir / "stderr.txt");
  r.output_complete =
      fs::exists(dir / "out" / "render.json") && fs::exists(dir / "out" / "left.png");
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name != "scene.json" && name != "out") r.left_behind.push_back(name);
  }
  if (fs::exists(dir / "out")) r.left_behind.push_back("out");
  return r;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

int EnvInt(const char* name, int fallback) {
  const char* env = std::getenv(name);
  return env ? std::atoi(env) : fallback;
}

TEST(CliFuzz, MutatedScenesExitCleanlyWithoutPartialOutput) {
  const fs::path scratch = testing::ScratchDir();
  // The scenes name their models as ../objects/<name>.json.
  fs::create_symlink(testing::ScenesDir() / "objects", scratch / "objects");
  const std::vector<json> bases = BaseScenes();
  ASSERT_GE(bases.size(), 10u);
  // Scenes first .. first + count - 1: a long run can be split into pieces.
  const int count = EnvInt("ECVGRASP_CLI_FUZZ_SCENES", 300);
  const int start = EnvInt("ECVGRASP_CLI_FUZZ_FIRST", 0);
  std::map<std::string, int> outcomes;  // "exit 0", "exit 2", "signal 9", ...
  int extra_log_lines = 0;
  int failures = 0;
  // Two renders at a time (the machine's cores); each scene's mutation depends only on its
  // index, so the run is the same whatever the scheduling.
  for (int first = start; first < start + count && failures < 10; first += 2) {
    std::vector<std::future<std::pair<std::string, RenderRun>>> jobs;
    for (int i = first; i < std::min(start + count, first + 2); ++i) {
      jobs.push_back(std::async(std::launch::async, [&, i] {
        SceneMutator mutator(static_cast<uint32_t>(i) * 2654435761u + 12);
        const std::string text = mutator.Mutate(bases[i % bases.size()]);
        const fs::path dir = scratch / ("s" + std::to_string(i % 2));
        fs::remove_all(dir);
        return std::make_pair(text, RenderScene(dir, text));
      }));
    }
    for (size_t k = 0; k < jobs.size(); ++k) {
      const int i = first + static_cast<int>(k);
      auto [text, r] = jobs[k].get();
      std::string outcome;
      bool ok = true;
      std::string why;
      // timeout(1) exits 124 when the time ran out and 128 + N when ecvgrasp died of signal N.
      const int code = WIFEXITED(r.status) ? WEXITSTATUS(r.status) : -1;
      if (code >= 0 && code < 124) {
        outcome = "exit " + std::to_string(code);
        const std::vector<std::string> lines = Lines(r.err);
        if (code != 0 && code != 1 && code != 2) {
          ok = false;
          why = "exit code " + std::to_string(code);
        }
        if (code == 2) {
          int errors = 0;
          for (const auto& l : lines) errors += l.rfind("ecvgrasp: error: ", 0) == 0;
          bool logs_only = true;
          for (size_t l = 0; l + 1 < lines.size(); ++l) {
            logs_only &=
                lines[l].rfind("ecvgrasp: ", 0) == 0 && lines[l].rfind("ecvgrasp: error: ", 0) != 0;
          }
          if (errors != 1 || lines.empty() || lines.back().rfind("ecvgrasp: error: ", 0) != 0 ||
              !logs_only) {
            ok = false;
            why = "exit 2 without exactly one error line last";
          }
          extra_log_lines += lines.size() > 1;
        }
        if (code != 0 && !r.left_behind.empty()) {
          ok = false;
          why = "a failed run left " + r.left_behind.front();
        }
        if (code == 0 && !r.output_complete) {
          ok = false;
          why = "exit 0 without the rendered pair";
        }
      } else {
        outcome = code == 124  ? "timeout"
                  : code > 128 ? "signal " + std::to_string(code - 128)
                               : "status " + std::to_string(r.status);
        ok = false;
        why = outcome;
      }
      ++outcomes[outcome];
      if (!ok) {
        ++failures;
        const fs::path saved = scratch / ("failure-" + std::to_string(i) + ".json");
        std::ofstream(saved, std::ios::binary) << text;
        ADD_FAILURE() << "scene " << i << ": " << why << "; stderr: " << r.err.substr(0, 500)
                      << "; scene saved as " << saved;
      }
    }
  }
  std::string summary;
  for (const auto& [outcome, n] : outcomes) summary += outcome + ": " + std::to_string(n) + ", ";
  std::printf("%d scenes from #%d: %s%d exit-2 runs with log lines before the error\n", count,
              start, summary.c_str(), extra_log_lines);
  RecordProperty("outcomes", summary);
  // The mutations must reach both sides: scenes that still render and scenes refused.
  EXPECT_GT(outcomes["exit 0"], 0);
  EXPECT_GT(outcomes["exit 2"], 0);
}

}  // namespace
}  // namespace ecvgrasp
