#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Issue 11, deliverable 5: the whole `ecvgrasp analyze` process on a 1280x960 pair (reading the
# images, both branches, writing the outputs) against the whole process of bench/sgbm_to_ply
# (OpenCV StereoSGBM over the same disparity range, reprojection, a PLY), in one run. Both are
# timed by /usr/bin/time -v, alternating, RUNS times each; the medians and their ratio
# (target <= 1.5) are printed with the machine's load before and after. A benchmark, not a test:
# nothing is asserted.
#
#   bench/analyze_vs_sgbm.sh [BUILD_DIR] [PAIR_DIR]     (RUNS=7 by default; env RUNS=N)
#
# ECVGRASP=path times another ecvgrasp binary (an older build, for a before/after figure) against
# BUILD_DIR's sgbm_to_ply.
#
# PAIR_DIR holds left.png, right.png, calib.yml (what `ecvgrasp render` writes); without it the
# demo scene double_apart (the one edges_bench and texture_bench use) is rendered first.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(cd "${1:-$here/build}" && pwd)"
runs="${RUNS:-7}"
ecvgrasp="${ECVGRASP:-$build/app/ecvgrasp}"
reference="$build/bench/sgbm_to_ply"
for exe in "$ecvgrasp" "$reference" /usr/bin/time; do
  [[ -x "$exe" ]] || { echo "analyze_vs_sgbm: $exe missing (build first)" >&2; exit 2; }
done
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
pair="${2:-}"
if [[ -z "$pair" ]]; then
  pair="$work/pair"
  "$ecvgrasp" render "$here/scenes/demo/double_apart.json" --out "$pair" 2>/dev/null
fi
for f in left.png right.png calib.yml; do
  [[ -f "$pair/$f" ]] || { echo "analyze_vs_sgbm: $pair/$f missing" >&2; exit 2; }
done

# One timed run: prints "wall_s user_s sys_s max_rss_kb".
timed() {
  local log="$work/time.log"
  /usr/bin/time -v -o "$log" "$@" >/dev/null 2>"$work/stderr.log" ||
    { cat "$work/stderr.log" >&2; exit 1; }
  awk -F': ' '
    /Elapsed \(wall clock\)/ { n = split($2, p, ":"); w = 0; for (i = 1; i <= n; ++i) w = w * 60 + p[i] }
    /User time/ { u = $2 } /System time/ { s = $2 } /Maximum resident/ { m = $2 }
    END { printf "%.3f %.3f %.3f %d\n", w, u, s, m }' "$log"
}

median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

load_before="$(cut -d' ' -f1-3 /proc/loadavg)"
: >"$work/ref.txt"
: >"$work/ana.txt"
for ((i = 1; i <= runs; ++i)); do
  rm -rf "$work/out" "$work/cloud.ply"
  # Alternate which goes first, so a load change hits both alike.
  if ((i % 2)); then
    timed "$reference" "$pair/left.png" "$pair/right.png" "$pair/calib.yml" "$work/cloud.ply" >>"$work/ref.txt"
    timed "$ecvgrasp" analyze --left "$pair/left.png" --right "$pair/right.png" \
      --calib "$pair/calib.yml" --out "$work/out" >>"$work/ana.txt"
  else
    timed "$ecvgrasp" analyze --left "$pair/left.png" --right "$pair/right.png" \
      --calib "$pair/calib.yml" --out "$work/out" >>"$work/ana.txt"
    timed "$reference" "$pair/left.png" "$pair/right.png" "$pair/calib.yml" "$work/cloud.ply" >>"$work/ref.txt"
  fi
done
load_after="$(cut -d' ' -f1-3 /proc/loadavg)"

col() { awk -v c="$2" '{ print $c }' "$1" | median; }
cpu() { awk '{ print $2 + $3 }' "$1" | median; }
ref_wall="$(col "$work/ref.txt" 1)"
ana_wall="$(col "$work/ana.txt" 1)"
ref_cpu="$(cpu "$work/ref.txt")"
ana_cpu="$(cpu "$work/ana.txt")"
echo "analyze vs sgbm_to_ply on $(basename "$pair") ($runs runs each, $(nproc) cores)"
echo "load average before: $load_before, after: $load_after"
printf '%-14s %9s %9s %9s %9s %10s\n' process wall_s user_s sys_s cpu_s peak_mib
for name in sgbm_to_ply analyze; do
  f="$work/ref.txt"
  [[ "$name" == analyze ]] && f="$work/ana.txt"
  printf '%-14s %9s %9s %9s %9s %10.0f\n' "$name" "$(col "$f" 1)" "$(col "$f" 2)" "$(col "$f" 3)" \
    "$(cpu "$f")" "$(awk -v k="$(col "$f" 4)" 'BEGIN { print k / 1024 }')"
done
awk -v aw="$ana_wall" -v rw="$ref_wall" -v ac="$ana_cpu" -v rc="$ref_cpu" 'BEGIN {
  printf "ratio of medians (analyze / sgbm_to_ply): wall %.2f, cpu %.2f\n", aw / rw, ac / rc }'
echo "per-run wall s, sgbm_to_ply: $(awk '{ printf "%s ", $1 }' "$work/ref.txt")"
echo "per-run wall s, analyze:     $(awk '{ printf "%s ", $1 }' "$work/ana.txt")"
echo "outputs: $(cd "$work/out" && stat -c '%n %s B,' -- *.json | tr '\n' ' ')cloud.ply $(stat -c %s "$work/cloud.ply") B"
