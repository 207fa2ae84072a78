#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# CTest entry: builds the demo report and a report of a scene whose name carries HTML, then
# checks both in headless Chromium. Usage: run_browser_test.sh <ecvgrasp binary> <scratch dir>
set -euo pipefail
bin="$1"; scratch="$2"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
rm -rf "$scratch"; mkdir -p "$scratch"
index="$("$bin" demo --out "$scratch/demo" --set render.spp=1 | tail -n 1)"
node "$here/check_report.mjs" "$index"

# A scene name and category with markup must show literally and inject nothing.
scenes="$(cd "$here/../../scenes" && pwd)"
mkdir -p "$scratch/evil/objects"
cp -r "$scenes/objects/." "$scratch/evil/objects/"
first="$(ls "$scenes/demo"/*.json | head -n 1)"
name='<script>alert(1)</script><b class="injected">x</b> & "q"'
node -e '
  const fs = require("fs");
  const s = JSON.parse(fs.readFileSync(process.argv[1], "utf8"));
  s.name = process.argv[2]; s.category = process.argv[2];
  const fix = (p) => p.replace(/^(\.\.\/)+objects\//, "objects/");
  for (const o of s.objects) if (typeof o.model === "string") o.model = fix(o.model);
  fs.writeFileSync(process.argv[3], JSON.stringify(s, null, 1));
' "$first" "$name" "$scratch/evil/scene.json"
index="$("$bin" report "$scratch/evil/scene.json" --out "$scratch/evil-report" --set render.spp=1 | tail -n 1)"
node "$here/check_report.mjs" "$index" '<script>alert(1)</script>'
