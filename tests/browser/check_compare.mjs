// SPDX-License-Identifier: MIT
// Checks the compare section of a scene page made by `report ... --compare DIR` (issue 14 item
// 5) in headless Chromium from file://, and fails (exit 1, "FAIL ..." lines) when:
//   - the page logs a console or page error, or requests anything but file://;
//   - there is no compare section, or it does not list exactly the options whose values differ
//     between this page's options.json and the other run's (its folder is the section's
//     data-dir), with both values, or it does not list the option given with --option;
//   - either surfaces image does not load, or the two show the same pixels while the surface
//     counts differ;
//   - a count row is missing (surfaces, texlets in surfaces; per object with ground truth).
// Saves a screenshot of the section as <out.png>.
// Usage: node check_compare.mjs <scene page index.html> <out.png> [--option stage.name]
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const args = process.argv.slice(2);
const [pagePath, shot] = args;
const optIndex = args.indexOf('--option');
const mustList = optIndex >= 0 ? args[optIndex + 1] : null;
if (!pagePath || !shot || !fs.existsSync(pagePath)) {
  console.error('usage: node check_compare.mjs <scene page index.html> <out.png> [--option stage.name]');
  process.exit(2);
}
const dir = path.dirname(path.resolve(pagePath));
const mine = JSON.parse(fs.readFileSync(path.join(dir, 'options.json'), 'utf8'));
const problems = [];
const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'ecvgrasp-chromium-'));
const context = await chromium.launchPersistentContext(userDataDir, {
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  viewport: { width: 1500, height: 1000 },
  args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-quic',
         '--no-first-run', '--disable-component-update', '--disable-sync'],
});
const page = await context.newPage();
page.on('console', (m) => { if (m.type() === 'error') problems.push(`console error: ${m.text()}`); });
page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
page.on('request', (r) => { if (!r.url().startsWith('file://')) problems.push(`network request: ${r.url()}`); });
await page.goto(pathToFileURL(path.resolve(pagePath)).href, { waitUntil: 'load' });
const section = await page.$('#compare');
if (!section) {
  problems.push('no compare section');
} else {
  const info = await page.evaluate(() => {
    const s = document.getElementById('compare');
    const rows = Array.from(s.querySelectorAll('tr[data-option]')).map((tr) => {
      const td = tr.querySelectorAll('td');
      return { name: tr.getAttribute('data-option'), mine: td[1].textContent, other: td[2].textContent };
    });
    const counts = {};
    for (const tr of s.querySelectorAll('tr[data-count]')) {
      const td = tr.querySelectorAll('td');
      counts[tr.getAttribute('data-count')] = [td[1].textContent, td[2].textContent];
    }
    return { dir: s.getAttribute('data-dir'), rows, counts };
  });
  const otherOptions = JSON.parse(fs.readFileSync(path.join(info.dir, 'options.json'), 'utf8'));
  const text = (v) => (v === undefined ? '-' : typeof v === 'string' ? v : typeof v === 'number' && !Number.isInteger(v) ? String(Number(v.toPrecision(6))) : JSON.stringify(v));
  const expected = new Map();
  for (const [stage, opts] of Object.entries(mine)) {
    for (const [name, v] of Object.entries(opts)) {
      const w = (otherOptions[stage] || {})[name];
      if (JSON.stringify(v) !== JSON.stringify(w)) expected.set(`${stage}.${name}`, [text(v), text(w)]);
    }
  }
  for (const [stage, opts] of Object.entries(otherOptions)) {
    for (const [name, w] of Object.entries(opts)) {
      if (!(mine[stage] && name in mine[stage])) expected.set(`${stage}.${name}`, ['-', text(w)]);
    }
  }
  const listed = new Map(info.rows.map((r) => [r.name, [r.mine, r.other]]));
  for (const [name, [a, b]] of expected) {
    const got = listed.get(name);
    if (!got) problems.push(`option ${name} differs (${a} vs ${b}) but is not listed`);
    else if (got[0] !== a || got[1] !== b) problems.push(`option ${name}: listed ${got[0]} vs ${got[1]}, options.json say ${a} vs ${b}`);
  }
  for (const name of listed.keys()) if (!expected.has(name)) problems.push(`option ${name} listed but equal in both runs`);
  if (mustList && !listed.has(mustList)) problems.push(`the changed option ${mustList} is not listed`);
  // Both images load and, with different surface counts, differ.
  await page.locator('#compare').scrollIntoViewIfNeeded();
  await page.waitForFunction(() => Array.from(document.querySelectorAll('#compare figure img')).every((i) => i.complete), null, { timeout: 10000 }).catch(() => {});
  // Pixels are compared in node: a file:// image taints a canvas.
  const images = await page.evaluate(() => Array.from(document.querySelectorAll('#compare figure img')).map((img) => ({ src: img.getAttribute('src'), width: img.naturalWidth })));
  for (const im of images) {
    const f = path.join(dir, im.src);
    im.hash = fs.existsSync(f) ? fs.readFileSync(f).toString('base64') : '';
  }
  if (images.length !== 2) problems.push(`${images.length} images in the compare section, expected 2`);
  for (const im of images) if (!(im.width > 0)) problems.push(`compare image ${im.src} did not load`);
  for (const key of ['surfaces', 'texlets_in_surfaces']) {
    if (!info.counts[key]) problems.push(`no count row ${key}`);
  }
  if (fs.existsSync(path.join(dir, 'gt', 'ids.png')) && fs.existsSync(path.join(info.dir, 'gt', 'ids.png')) &&
      !Object.keys(info.counts).some((k) => k.startsWith('object_'))) {
    problems.push('both runs have ground truth but no per-object count rows');
  }
  if (images.length === 2 && info.counts.surfaces && info.counts.surfaces[0] !== info.counts.surfaces[1] &&
      images[0].hash === images[1].hash) {
    problems.push('the two surfaces images show the same pixels though the surface counts differ');
  }
  console.log(`compare: ${info.rows.length} option(s) differ (${info.rows.map((r) => `${r.name} ${r.mine} vs ${r.other}`).join('; ')}); counts ${JSON.stringify(info.counts)}`);
  await page.locator('#compare').screenshot({ path: shot });
}
await context.close();
fs.rmSync(userDataDir, { recursive: true, force: true });
if (problems.length > 0) {
  for (const p of problems) console.error(`FAIL ${p}`);
  process.exit(1);
}
console.log(`ok: compare section of ${path.basename(dir)} lists the differing options and shows both surfaces layers; screenshot ${shot}`);
