// SPDX-License-Identifier: MIT
// Opens a report's index.html and its scene pages from file:// in Debian's headless Chromium
// and fails (exit 1) on: a console error, a page error, a request that is not file://, an image
// that did not load, a layer button that shows nothing, or markup injected from scene strings.
// Usage: node check_report.mjs <index.html> [<expected literal title text>]
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [indexPath, expectLiteral] = process.argv.slice(2);
if (!indexPath || !fs.existsSync(indexPath)) {
  console.error(`usage: node check_report.mjs <index.html>; not found: ${indexPath}`);
  process.exit(2);
}
const problems = [];
const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'ecvgrasp-chromium-'));
// A fresh profile per run (playwright passes it as --user-data-dir).
const context = await chromium.launchPersistentContext(userDataDir, {
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-quic',
         '--no-first-run', '--disable-component-update', '--disable-sync'],
});
const page = await context.newPage();
page.on('console', (m) => { if (m.type() === 'error') problems.push(`console error on ${page.url()}: ${m.text()}`); });
page.on('pageerror', (e) => problems.push(`page error on ${page.url()}: ${e.message}`));
page.on('dialog', async (d) => { problems.push(`dialog opened (injected script?): ${d.message()}`); await d.dismiss(); });
page.on('request', (r) => { if (!r.url().startsWith('file://')) problems.push(`network request: ${r.url()}`); });
page.on('requestfailed', (r) => problems.push(`failed request: ${r.url()}`));

async function brokenImages() {
  return page.$$eval('img', (imgs) => imgs
    .filter((i) => i.loading !== 'lazy' || i.offsetParent !== null)
    .filter((i) => !(i.complete && i.naturalWidth > 0)).map((i) => i.getAttribute('src')));
}

await page.goto(pathToFileURL(path.resolve(indexPath)).href, { waitUntil: 'load' });
const links = await page.$$eval('#scenes a[href$="index.html"]', (as) => [...new Set(as.map((a) => a.href))]);
if (links.length === 0) problems.push('index.html lists no scene pages');
for (const src of await brokenImages()) problems.push(`index: image not loaded: ${src}`);
if (expectLiteral) {
  const text = await page.textContent('body');
  if (!text.includes(expectLiteral)) problems.push(`index: literal text not shown: ${expectLiteral}`);
  const injected = await page.$$('#scenes script, #scenes b.injected, #scenes img[onerror]');
  if (injected.length > 0) problems.push('index: markup from a scene string was injected');
}

let layersChecked = 0;
for (const link of links) {
  await page.goto(link, { waitUntil: 'load' });
  for (const id of ['#img-left', '#img-right']) {
    const ok = await page.$eval(id, (i) => i.complete && i.naturalWidth > 0).catch(() => false);
    if (!ok) problems.push(`${link}: stereo image ${id} not loaded`);
  }
  const buttons = await page.$$('[data-layer]');
  if (buttons.length === 0) problems.push(`${link}: no layer buttons`);
  for (const b of buttons) {
    const id = await b.getAttribute('data-layer');
    await b.click();
    const img = await page.waitForFunction((layer) => {
      const el = document.querySelector(`#layer-${layer}.active img`);
      return el && el.complete && el.naturalWidth > 0;
    }, id, { timeout: 10000 }).catch(() => null);
    if (!img) problems.push(`${link}: layer ${id} not shown or its image did not load`);
    else layersChecked++;
  }
  // Keyboard stepping moves to the next layer.
  if (buttons.length > 1) {
    await buttons[0].click();
    await page.keyboard.press('ArrowDown');
    const second = await buttons[1].getAttribute('aria-pressed');
    if (second !== 'true') problems.push(`${link}: ArrowDown did not select the next layer`);
  }
  if (expectLiteral) {
    const text = await page.textContent('header');
    if (!text.includes(expectLiteral)) problems.push(`${link}: literal scene name not shown`);
  }
}
await context.close();
fs.rmSync(userDataDir, { recursive: true, force: true });
if (problems.length > 0) {
  for (const p of problems) console.error(`FAIL ${p}`);
  process.exit(1);
}
console.log(`ok: ${links.length} scene page(s), ${layersChecked} layer(s) shown, no console errors`);
