// SPDX-License-Identifier: MIT
// libFuzzer entry point of one target (-DECVGRASP_FUZZ=ON builds fuzz_<target>, the target's
// name compiled in as ECVGRASP_FUZZ_TARGET); scripts/fuzz.sh runs them.
#include <cstdio>
#include <cstdlib>

#include "tests/fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const ecvgrasp::fuzz::FuzzTarget* target = [] {
    const auto* t = ecvgrasp::fuzz::FindTarget(ECVGRASP_FUZZ_TARGET);
    if (!t) {
      std::fprintf(stderr, "no fuzz target %s\n", ECVGRASP_FUZZ_TARGET);
      std::abort();
    }
    return t;
  }();
  target->run(data, size);
  return 0;
}
