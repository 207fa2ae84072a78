// SPDX-License-Identifier: MIT
// The fuzz targets (fuzz_targets.h) as seeded GoogleTest loops, so the normal (gcc) build and
// CI exercise every reader without clang: each seed file as it is, then a fixed number of
// mutations of it (fuzz_mutator.h, std::mt19937 seeded from the target and the seed's index).
// A reader that throws anything but InputError or WorkError fails the test with the input saved
// beside the test's scratch folder; a crash or abort kills the test, and the input that did it
// is the scratch folder's current.bin. ECVGRASP_FUZZ_MUTATIONS=<n> overrides the count per seed;
// ECVGRASP_FUZZ_SAVE=<seed>:<mutation> saves that input as saved-<seed>-<mutation>.bin too (to
// turn a reported input into a regression case again).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>

#include "tests/fuzz/fuzz_mutator.h"
#include "tests/fuzz/fuzz_targets.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp::fuzz {
namespace {
namespace fs = std::filesystem;

void Save(const fs::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
}

// Mutations per seed file: the scene and mesh loaders cost most per execution and have the
// most seeds.
int MutationsPerSeed(const std::string& target) {
  if (const char* env = std::getenv("ECVGRASP_FUZZ_MUTATIONS")) return std::atoi(env);
  if (target == "scene") return 40;
  if (target == "mesh") return 300;
  return 1000;
}

class FuzzLoop : public ::testing::TestWithParam<std::string> {};

TEST_P(FuzzLoop, ReadersOnlyThrowInputOrWorkErrors) {
  const FuzzTarget* target = FindTarget(GetParam());
  ASSERT_NE(target, nullptr);
  const fs::path scratch = testing::ScratchDir();
  const std::vector<std::string> seeds = target->seeds();
  ASSERT_GE(seeds.size(), 2u) << "too few seeds for " << target->name;
  const std::vector<std::string> dictionary =
      ReadDictionary(testing::SourceDir() / "tests" / "fuzz" / target->dict);
  ASSERT_GE(dictionary.size(), 5u);
  const int mutations = MutationsPerSeed(target->name);
  const auto start = std::chrono::steady_clock::now();
  long long executions = 0;
  const char* save = std::getenv("ECVGRASP_FUZZ_SAVE");
  int failures = 0;
  for (size_t seed = 0; seed < seeds.size() && failures < 5; ++seed) {
    Mutator mutator(static_cast<uint32_t>(seed * 7919 + std::hash<std::string>{}(target->name)),
                    dictionary);
    for (int i = -1; i < mutations && failures < 5; ++i) {
      const std::string input = i < 0 ? seeds[seed] : mutator.Mutate(seeds[seed]);
      Save(scratch / "current.bin", input);
      const std::string id = std::to_string(seed) + ":" + std::to_string(i);
      if (save && id == save)
        Save(scratch / ("saved-" + std::to_string(seed) + "-" + std::to_string(i) + ".bin"), input);
      ++executions;
      try {
        target->run(reinterpret_cast<const uint8_t*>(input.data()), input.size());
      } catch (const std::exception& e) {
        const std::string name =
            "failure-" + std::to_string(seed) + "-" + std::to_string(i) + ".bin";
        Save(scratch / name, input);
        ADD_FAILURE() << target->name << ": seed " << seed << " mutation " << i << " threw a "
                      << typeid(e).name() << " (" << e.what() << "); input in " << (scratch / name);
        ++failures;
      }
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%s: %lld executions from %zu seeds in %.1f s\n", target->name, executions,
              seeds.size(), seconds);
  fs::remove(scratch / "current.bin");
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzLoop,
                         ::testing::Values("scene", "mesh", "calibration", "image", "grasp_file",
                                           "trial_frames"),
                         [](const auto& info) { return info.param; });

TEST(FuzzMutator, IsDeterministicAndChangesItsInput) {
  const std::vector<std::string> dict = {"\"camera\"", "\xff\x00"};
  Mutator a(3, dict), b(3, dict);
  const std::string seed = R"({"camera": {"width": 64, "fx": 55.5}})";
  int changed = 0;
  for (int i = 0; i < 200; ++i) {
    const std::string ma = a.Mutate(seed);
    EXPECT_EQ(ma, b.Mutate(seed));
    changed += ma != seed;
  }
  EXPECT_GT(changed, 150);
}

TEST(FuzzMutator, DictionariesParseWithEscapes) {
  const fs::path file = testing::ScratchDir() / "t.dict";
  Save(file, "# comment\nkw=\"end_header\"\n\"\\x00\\xffA\\\"\"\n\n");
  const std::vector<std::string> tokens = ReadDictionary(file);
  ASSERT_EQ(tokens.size(), 2u);
  EXPECT_EQ(tokens[0], "end_header");
  EXPECT_EQ(tokens[1], std::string("\0\xff"
                                   "A\"",
                                   4));
}

}  // namespace
}  // namespace ecvgrasp::fuzz
