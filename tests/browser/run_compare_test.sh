#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# CTest entry (issue 14 items 3, 5, 6): two reports of the demo's touching boxes with different
# texture options, the second with --compare the first; checks the compare section, then the
# second page's inspector (surface and surfling panels, texture and contour link layers) in
# headless Chromium. Screenshots (test artefacts: look at them) are left in <scratch dir>/shots.
# Usage: run_compare_test.sh <ecvgrasp binary> <scratch dir>
set -euo pipefail
bin="$1"; scratch="$2"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
scene="$(cd "$here/../../scenes/demo" && pwd)/double_touching.json"
rm -rf "$scratch"; mkdir -p "$scratch/shots"
quick=(--set render.spp=1 --set trials.max_per_scene=0 --set views.ring_views=0)
"$bin" report "$scene" --out "$scratch/a" "${quick[@]}" >/dev/null
"$bin" report "$scene" --out "$scratch/b" "${quick[@]}" --set surfaces.max_normal_angle_deg=5 \
  --compare "$scratch/a" >/dev/null
page="$scratch/b/scenes/saltbox-teabox-touching/index.html"
node "$here/check_compare.mjs" "$page" "$scratch/shots/compare.png" --option surfaces.max_normal_angle_deg
node "$here/check_inspector.mjs" "$page" "$scratch/shots/inspector.png"
