// SPDX-License-Identifier: MIT
// fuzz_seeds <target> <folder>: writes the target's seed corpus (fuzz_targets.cpp) into the
// folder as seed-000, seed-001, ... for libFuzzer (scripts/fuzz.sh). With no arguments, lists
// the targets and their dictionaries.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/fuzz/fuzz_targets.h"

int main(int argc, char** argv) {
  namespace fuzz = ecvgrasp::fuzz;
  if (argc == 1) {
    for (const auto& t : fuzz::Targets()) std::printf("%s %s\n", t.name, t.dict);
    return 0;
  }
  const fuzz::FuzzTarget* t = argc == 3 ? fuzz::FindTarget(argv[1]) : nullptr;
  if (!t) {
    std::fprintf(stderr, "usage: fuzz_seeds [<target> <folder>]\n");
    return 2;
  }
  std::filesystem::create_directories(argv[2]);
  const auto seeds = t->seeds();
  for (size_t i = 0; i < seeds.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "seed-%03zu", i);
    std::ofstream(std::filesystem::path(argv[2]) / name, std::ios::binary) << seeds[i];
  }
  std::printf("%zu seeds\n", seeds.size());
  return 0;
}
