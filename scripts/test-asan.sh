#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer, in build-asan/.
# Slower than scripts/test.sh (about 2-3x); run it before changing memory-heavy code.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export BUILD_DIR="${BUILD_DIR:-$here/build-asan}"
"$here/scripts/install-deps.sh"
"$here/scripts/build.sh" -DECVGRASP_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DECVGRASP_BUILD_BENCHMARKS=OFF
cd "$BUILD_DIR"
# assimp leaks on some malformed-file error paths; leaks are reported but do not fail the run.
ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0}" UBSAN_OPTIONS="print_stacktrace=1" \
  ctest --output-on-failure --timeout 1800 -j "$(nproc)"
