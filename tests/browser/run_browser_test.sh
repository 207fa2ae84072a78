#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# CTest entry: builds the demo report and a report of a scene whose name carries HTML, checks
# both in headless Chromium, then checks that the checker itself fails on edited copies of
# them: each edit breaks one thing the checker promises to catch, and the checker must exit 1
# naming it. Screenshots (test artefacts: look at them) are left in <scratch dir>/shots-demo
# and shots-evil. Usage: run_browser_test.sh <ecvgrasp binary> <scratch dir>
set -euo pipefail
bin="$1"; scratch="$2"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
scenes="$(cd "$here/../../scenes" && pwd)"
rm -rf "$scratch"; mkdir -p "$scratch"
demo_scenes="$(ls "$scenes/demo"/*.json | wc -l)"
index="$("$bin" demo --out "$scratch/demo" --set render.spp=1 | tail -n 1)"
node "$here/check_report.mjs" "$index" --scenes "$demo_scenes" --shots "$scratch/shots-demo" \
  --min-animations 1
# The surface inspector of the two touching boxes: panel numbers, fate toggles (issue 14).
node "$here/check_inspector.mjs" "$scratch/demo/scenes/saltbox-teabox-touching/index.html" \
  "$scratch/inspector-double_touching.png"

# A scene name and category with markup must show literally and inject nothing.
mkdir -p "$scratch/evil/objects"
cp -r "$scenes/objects/." "$scratch/evil/objects/"
# single_standing: a scene with animated trials (the edits below remove them).
first="$scenes/demo/single_standing.json"
name='<img src=x onerror=alert(1)><script>alert(1)</script><b class="injected">x</b> & "q"'
node -e '
  const fs = require("fs");
  const s = JSON.parse(fs.readFileSync(process.argv[1], "utf8"));
  s.name = process.argv[2]; s.category = process.argv[2];
  const fix = (p) => p.replace(/^(\.\.\/)+objects\//, "objects/");
  for (const o of s.objects) if (typeof o.model === "string") o.model = fix(o.model);
  fs.writeFileSync(process.argv[3], JSON.stringify(s, null, 1));
' "$first" "$name" "$scratch/evil/scene.json"
evil="$("$bin" report "$scratch/evil/scene.json" --out "$scratch/evil-report" --set render.spp=1 | tail -n 1)"
node "$here/check_report.mjs" "$evil" --scenes 1 --literal '<img src=x onerror=alert(1)><script>alert(1)</script>' \
  --shots "$scratch/shots-evil"

# The checker must fail on each edited report. `edit <case> <report> <node script> [args]`
# copies the report to $scratch/edited/<case> and runs the script on the copy (arguments: the
# copy's folder, then args), and
# `expect_fail <case> <pattern> <checker args...>` asserts exit code 1 and a FAIL line matching
# the pattern.
edit() {
  local case="$1" from="$2" script="$3"; shift 3
  rm -rf "$scratch/edited/$case"; mkdir -p "$scratch/edited"
  cp -r "$from" "$scratch/edited/$case"
  node -e "$script" "$scratch/edited/$case" "$@"
}
expect_fail() {
  local case="$1" pattern="$2"; shift 2
  local code=0
  node "$here/check_report.mjs" "$scratch/edited/$case/index.html" "$@" \
    >"$scratch/edited/$case.out" 2>"$scratch/edited/$case.err" || code=$?
  if [[ "$code" != 1 ]]; then
    echo "checker exited $code, not 1, on the edited report '$case':" >&2
    cat "$scratch/edited/$case.err" >&2
    exit 1
  fi
  if ! grep -Eq "^FAIL .*$pattern" "$scratch/edited/$case.err"; then
    echo "checker failed on '$case' but not for the edit (no FAIL line matching '$pattern'):" >&2
    cat "$scratch/edited/$case.err" >&2
    exit 1
  fi
  echo "ok: the checker rejects the edited report '$case'"
}
# Helpers for the edit scripts: the scene pages of a report copy.
pages='const fs = require("fs"), path = require("path"); const dir = process.argv[1];
  const pages = fs.readdirSync(path.join(dir, "scenes")).map((d) => path.join(dir, "scenes", d, "index.html"));
  const edit = (file, f) => fs.writeFileSync(file, f(fs.readFileSync(file, "utf8")));'
demo="$(dirname "$index")"
evil_dir="$(dirname "$evil")"

# 1. The index lists 1 of the 4 scenes (rows removed, its count line edited to match).
edit index-one-scene "$demo" "$pages"'
  edit(path.join(dir, "index.html"), (s) => {
    let seen = 0;
    s = s.replace(/<tr>\s*<td[^>]*><a href="scenes\/[\s\S]*?<\/tr>/g, (row) => (seen++ === 0 ? row : ""));
    return s.replace(/\d+ scene\(s\)/, "1 scene(s)");
  });'
expect_fail index-one-scene "lists 1 of $demo_scenes scenes" --scenes "$demo_scenes"
# ... and without the expected count, the scene folders it does not list give it away.
expect_fail index-one-scene "does not list the scene page"

# The page edits below use the one-scene report (a Chromium pass over it is quick).
# 2. Every layer image points at the page's left.png; 2c. ... at the JPEG copy the page shows.
edit layers-all-left "$evil_dir" "$pages"'
  for (const p of pages) edit(p, (s) => s.replace(/src="layers\/[^"]+\.(png|jpg)"/g, "src=\"left.png\""));'
expect_fail layers-all-left "shows the stereo image left.png" --scenes 1
edit layers-all-left-copy "$evil_dir" "$pages"'
  for (const p of pages) edit(p, (s) => s.replace(/src="layers\/[^"]+\.(png|jpg)"/g, "src=\"left.jpg\""));'
expect_fail layers-all-left-copy "shows the stereo image left.jpg" --scenes 1

# 2b. Every layer file replaced by a copy of one layer (same pixels under different names).
edit layers-same-pixels "$evil_dir" "$pages"'
  for (const p of pages) {
    const layers = path.join(path.dirname(p), "layers");
    const files = fs.readdirSync(layers).filter((f) => /\.(png|jpg)$/.test(f));
    for (const f of files) fs.copyFileSync(path.join(layers, files[0]), path.join(layers, f));
  }'
expect_fail layers-same-pixels "show identical pixels" --scenes 1

# 3. A scene page without its Configuration section.
edit no-configuration "$evil_dir" "$pages"'
  edit(pages[0], (s) => s.replace(/<section id="config">[\s\S]*?<\/section>/, ""));'
expect_fail no-configuration "no Configuration section" --scenes 1

# 3b. ... and one whose Configuration shows a value options.json does not have.
edit config-value "$evil_dir" "$pages"'
  edit(pages[0], (s) => s.replace(/(<td><code>render\.spp<\/code><\/td><td class="num">)[^<]*/, "$1" + "77"));'
expect_fail config-value "render.spp is 77 on the page" --scenes 1

# 4. A scene page whose machine-readable files are gone (links kept).
edit no-machine-readable "$evil_dir" "$pages"'
  for (const f of ["hierarchy.json", "options.json", "calib.yml"]) fs.rmSync(path.join(path.dirname(pages[0]), f));'
expect_fail no-machine-readable "hierarchy.json is missing" --scenes 1

# 4b. ... and one whose links to them are gone (files kept).
edit no-machine-readable-links "$evil_dir" "$pages"'
  edit(pages[0], (s) => s.replace(/<p class="hint">Machine-readable[\s\S]*?<\/p>/, ""));'
expect_fail no-machine-readable-links "no link to options.json" --scenes 1

# 5. Raw markup in the hostile scene page's category line (the scene strings unescaped there).
edit raw-category "$evil_dir" "$pages"'
  const raw = process.argv[2];
  edit(pages[0], (s) => s.replace(/(<div class="sub">)[^·]*·/, (m, open) => open + raw + " ·"));' \
  "$name"
expect_fail raw-category "category line|markup from outside the templates|dialog opened" \
  --scenes 1 --literal '<script>alert(1)</script>'

# 6. A grasp table filter wired to the wrong column (ids compared with type names).
edit filter-wrong-column "$evil_dir" "$pages"'
  edit(pages[0], (s) => s.replace(/data-filter-table="grasp-list" data-filter-column="1"/, "data-filter-table=\"grasp-list\" data-filter-column=\"0\""));'
expect_fail filter-wrong-column "filtering grasp-list by column 0" --scenes 1

# 7. A grasp row whose pictures are gone.
edit no-grasp-pictures "$evil_dir" "$pages"'
  edit(pages[0], (s) => s.replace(/<div class="selection" data-key="grasp-0"[\s\S]*?<\/figure>\s*<\/div>/, ""));'
expect_fail no-grasp-pictures "row grasp-0 has no pictures" --scenes 1

# Both failures of an edited report, its FAIL lines in $scratch/edited/<case>.err.
expect_also() {
  if ! grep -Eq "^FAIL .*$2" "$scratch/edited/$1.err"; then
    echo "checker failed on '$1' but not also for '$2':" >&2
    cat "$scratch/edited/$1.err" >&2
    exit 1
  fi
}
# 8. A simulated trial whose animation is gone (and with it every animation of the page).
edit no-trial-animation "$evil_dir" "$pages"'
  edit(pages[0], (s) => s.replace(/<figure class="picture anim"[\s\S]*?<\/figure>/g, ""));'
expect_fail no-trial-animation "has no animation" --scenes 1 --min-animations 1
expect_also no-trial-animation "animation\(s\) played over the report, expected at least 1"

# 9. An animation strip that does not load (its file gone), and contact markers drawn off their
# projected pixels (6 px to the right of their data).
edit strip-gone-contacts-shifted "$evil_dir" "$pages"'
  const pics = path.join(path.dirname(pages[0]), "pictures");
  for (const f of fs.readdirSync(pics)) if (f.endsWith("-trial.jpg")) fs.rmSync(path.join(pics, f));
  edit(path.join(dir, "assets", "report.js"), (s) => s.replace("cx: c.u,", "cx: c.u + 6,"));'
expect_fail strip-gone-contacts-shifted "strip of .* did not load|did not show its pictures" --scenes 1
expect_also strip-gone-contacts-shifted "contact marker 0 is drawn at"
