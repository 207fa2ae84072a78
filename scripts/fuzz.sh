#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the libFuzzer targets (clang, -DECVGRASP_FUZZ=ON, into build-fuzz/ or $BUILD_DIR) and
# runs them at low priority:
#   scripts/fuzz.sh [-t SECONDS | -n RUNS] [-o OUT] [TARGET ...]
# -t: seconds per target (default 60); -n: executions per target instead. TARGETs: scene mesh
# calibration image grasp_file trial_frames (default all). OUT (default fuzz-out/): corpus/<t>
# (kept between runs), crashes/<t>-* (libFuzzer's artifacts), logs/<t>.log. A target that
# crashes is restarted with what is left of its time (its corpus kept) up to 10 times. Prints
# one line per target: executions, crashes, and the totals; exits 1 when anything crashed.
# FUZZ_NO_BUILD=1 skips the build (for runs in parallel on one build).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$here/build-fuzz}"
seconds=60
runs=""
out="$here/fuzz-out"
while getopts "t:n:o:" opt; do
  case $opt in
    t) seconds=$OPTARG ;;
    n) runs=$OPTARG ;;
    o) out=$OPTARG ;;
    *) sed -n 3,10p "$0"; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scene mesh calibration image grasp_file trial_frames)

if [ -z "${FUZZ_NO_BUILD:-}" ]; then
launcher=()
if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
CC=clang-14 CXX=clang++-14 cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DECVGRASP_FUZZ=ON -DECVGRASP_BUILD_BENCHMARKS=OFF "${launcher[@]}" >/dev/null
nice -n 19 cmake --build "$build" -j "$(nproc)" --target fuzz_seeds \
  "${targets[@]/#/fuzz_}" >/dev/null
fi

export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$here/tests/fuzz/lsan.supp}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
mkdir -p "$out/logs" "$out/crashes"
total_runs=0
total_crashes=0
for t in "${targets[@]}"; do
  corpus="$out/corpus/$t"
  seeds="$out/seeds/$t"
  mkdir -p "$corpus"
  rm -rf "$seeds"
  "$build/tests/fuzz/fuzz_seeds" "$t" "$seeds" >/dev/null
  # assimp's own test models (Debian's assimp-testmodels), when installed, seed the mesh target
  # too: small files of the formats LoadMeshFile reads.
  if [ "$t" = mesh ] && [ -d /usr/share/assimp/models ]; then
    find /usr/share/assimp/models -type f -size -16k \( -iname '*.ply' -o -iname '*.stl' \
      -o -iname '*.off' -o -iname '*.obj' -o -iname '*.gltf' -o -iname '*.glb' \) |
      while read -r f; do cp "$f" "$seeds/assimp-$(echo "$f" | md5sum | cut -c1-8)"; done
  fi
  log="$out/logs/$t.log"
  : >"$log"
  executions=0
  crashes=0
  start=$(date +%s)
  for attempt in $(seq 1 10); do
    limit=()
    if [ -n "$runs" ]; then
      left=$((runs - executions))
      [ "$left" -gt 0 ] || break
      limit=(-runs="$left")
    else
      left=$((seconds - ($(date +%s) - start)))
      [ "$left" -gt 0 ] || break
      limit=(-max_total_time="$left")
    fi
    set +e
    (cd "$out" && nice -n 19 "$build/tests/fuzz/fuzz_$t" "${limit[@]}" \
      -dict="$here/tests/fuzz/$t.dict" -timeout=20 -rss_limit_mb=2560 -max_len=65536 \
      -print_final_stats=1 -artifact_prefix="$out/crashes/$t-" "$corpus" "$seeds") >>"$log" 2>&1
    rc=$?
    set -e
    n=$(grep -a "stat::number_of_executed_units" "$log" | tail -1 | awk '{print $2}')
    executions=$((executions + ${n:-0}))
    # The next attempt's stats line is its own: mark this one as counted.
    sed -i 's/^stat::number_of_executed_units/counted::number_of_executed_units/' "$log"
    [ "$rc" -eq 0 ] && break
    crashes=$((crashes + 1))
    echo "=== $t: exit $rc (attempt $attempt), restarting" >>"$log"
  done
  echo "$t: $executions executions, $crashes crashes ($(($(date +%s) - start)) s; log $log)"
  total_runs=$((total_runs + executions))
  total_crashes=$((total_crashes + crashes))
done
echo "total: $total_runs executions, $total_crashes crashes; artifacts in $out/crashes"
[ "$total_crashes" -eq 0 ]
