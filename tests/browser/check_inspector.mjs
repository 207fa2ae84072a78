// SPDX-License-Identifier: MIT
// Checks a scene page's surface inspector (issue 14) in headless Chromium from file://, against
// the files beside the page (hierarchy.json, links.json), and fails (exit 1, "FAIL ..." lines)
// when:
//   - the page logs a console or page error, or requests anything but file://;
//   - clicking a texlet of the largest non-table surface does not open that surface's panel, or
//     the panel's texlets, surflings, boundary surflings, corners or plane RMS differ from
//     hierarchy.json;
//   - unticking a fate does not hide exactly the links of that fate and kind (as many as
//     links.json counts), or ticking it again does not bring them back;
//   - on a rendered scene (gt/ids.png beside the page) the ground-truth legend is missing, or on
//     a real pair it is shown;
//   - the surfling panel of the clicked texlet's surfling differs from hierarchy.json (texlets,
//     pool, the pool's size and its k-means split into surflings) or links.json (its links);
//   - with edge_links.json beside the page: the contour link layer is missing, its counts do not
//     add up, a fate's toggle does not hide exactly its lines, or a click on the longest contour
//     does not open that contour's panel.
// Saves screenshots of the inspector with the panels open as <out.png>, <out>-surfling.png and
// <out>-edges.png.
// Usage: node check_inspector.mjs <scene page index.html> <out.png>
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [pagePath, shot] = process.argv.slice(2);
if (!pagePath || !shot || !fs.existsSync(pagePath)) {
  console.error('usage: node check_inspector.mjs <scene page index.html> <out.png>');
  process.exit(2);
}
const dir = path.dirname(path.resolve(pagePath));
const hierarchy = JSON.parse(fs.readFileSync(path.join(dir, 'hierarchy.json'), 'utf8'));
const links = JSON.parse(fs.readFileSync(path.join(dir, 'links.json'), 'utf8'));
const hasGt = fs.existsSync(path.join(dir, 'gt', 'ids.png'));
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
const shown = await page.$eval('#inspector', (s) => !s.hidden).catch(() => false);
if (!shown) problems.push('no surface inspector section shown');

// Click the largest non-table surface at one of its texlets.
const surfaces = hierarchy.surfaces.filter((s) => !s.is_table).sort((a, b) => b.texlet_count - a.texlet_count);
const target = surfaces[0];
const member = hierarchy.surflings[target.surflings[0]];
const texlet = hierarchy.texlets[member.texlets[0]];
const svg = page.locator('#inspector-svg');
await svg.scrollIntoViewIfNeeded();
const box = await svg.boundingBox();
const size = await page.evaluate(() => window.ECVGRASP_DATA.texture_inspector.width + ' ' + window.ECVGRASP_DATA.texture_inspector.height);
const [W, H] = size.split(' ').map(Number);
await svg.click({ position: { x: texlet.pixel[0] * box.width / W, y: texlet.pixel[1] * box.height / H } });
const panel = await page.evaluate(() => {
  const p = document.getElementById('inspector-panel');
  const out = { surface: p.getAttribute('data-surface') };
  for (const dd of p.querySelectorAll('dd[data-key]')) out[dd.getAttribute('data-key')] = dd.textContent;
  out.neighbours = p.querySelectorAll('#inspector-neighbours > li').length;
  out.text = p.textContent;
  return out;
});
const expect = {
  surface: String(target.id),
  texlets: String(target.texlet_count),
  surflings: String(target.surflings.length),
  boundary: String(target.boundary.length),
  corners: String(target.boundary.filter((b) => b.corner).length),
  plane_rms_mm: (target.plane_rms * 1000).toFixed(2),
};
for (const [k, v] of Object.entries(expect)) {
  if (panel[k] !== v) problems.push(`panel of surface ${target.id}: ${k} shows "${panel[k]}", hierarchy.json says "${v}"`);
}
console.log(panel.text.replace(/\s+/g, ' '));
console.log(`clicked texlet ${texlet.id} at (${texlet.pixel[0].toFixed(1)}, ${texlet.pixel[1].toFixed(1)}): panel of surface ${panel.surface}, ${panel.neighbours} neighbouring surface(s)`);
await page.locator('#inspector').screenshot({ path: shot });

// Each fate's toggle hides exactly its links and brings them back.
async function visible() {
  return page.evaluate(() => {
    const out = {};
    for (const g of document.querySelectorAll('#inspector-svg g[data-reason]')) {
      const key = g.getAttribute('data-kind') + '/' + g.getAttribute('data-reason');
      out[key] = getComputedStyle(g).display === 'none' ? 0 : g.querySelectorAll('line').length;
    }
    return out;
  });
}
const boxes = await page.$$('#link-legend input[type=checkbox]');
if (boxes.length === 0) problems.push('no fate toggles');
for (const b of boxes) {
  const kind = await b.getAttribute('data-kind');
  const reason = await b.getAttribute('data-reason');
  const key = `${kind}/${reason}`;
  const count = links[`${kind}_links`].counts[reason];
  if (!(await b.isChecked())) await b.click();  // kept texlet links start hidden
  const before = await visible();
  await b.click();
  const after = await visible();
  if (before[key] !== count) problems.push(`${key}: ${before[key]} links drawn while ticked, links.json counts ${count}`);
  if (after[key] !== 0) problems.push(`${key}: ${after[key]} links still drawn after unticking`);
  for (const k of Object.keys(before)) {
    if (k !== key && before[k] !== after[k]) problems.push(`unticking ${key} changed ${k} from ${before[k]} to ${after[k]}`);
  }
  await b.click();
  const again = await visible();
  if (again[key] !== count) problems.push(`${key}: ${again[key]} links after ticking again, expected ${count}`);
}
// The surfling panel of the clicked texlet's surfling: its texlets, pool, and the pool's k-means
// split into surflings, as hierarchy.json has them.
const sf = hierarchy.surflings[texlet.surfling];
const poolMates = hierarchy.surflings.filter((x) => x.pool === sf.pool);
const spanel = await page.evaluate(() => {
  const p = document.getElementById('surfling-panel');
  if (!p) return null;
  const out = { surfling: p.getAttribute('data-surfling') };
  for (const dd of p.querySelectorAll('dd[data-key]')) out[dd.getAttribute('data-key')] = dd.textContent;
  const split = p.querySelector('[data-key="split"]');
  out.pool_texlets = split && split.getAttribute('data-pool-texlets');
  out.split = split && split.getAttribute('data-split');
  out.listed = Array.from(p.querySelectorAll('#surfling-split > li')).map((li) => li.getAttribute('data-surfling')).join(',');
  out.links = p.querySelectorAll('#surfling-links > li').length;
  out.text = p.textContent;
  return out;
});
if (!spanel) {
  problems.push('no surfling panel after a click');
} else {
  const sexpect = {
    surfling: String(texlet.surfling), texlets: String(sf.texlets.length), pool: String(sf.pool),
    pool_texlets: String(poolMates.reduce((n, x) => n + x.texlets.length, 0)), split: String(poolMates.length),
    listed: poolMates.map((x) => String(x.id)).join(','),
    links: links.surfling_links.rows.filter((r) => { const [a, b] = r.split(' ').map(Number); return a === sf.id || b === sf.id; }).length,
  };
  for (const [k, v] of Object.entries(sexpect)) {
    if (String(spanel[k]) !== String(v)) problems.push(`surfling panel of ${sf.id}: ${k} shows "${spanel[k]}", hierarchy.json/links.json say "${v}"`);
  }
  console.log(spanel.text.replace(/\s+/g, ' '));
  await page.locator('#inspector').screenshot({ path: shot.replace(/\.png$/, '-surfling.png') });
}

// The contour link layer (edge_links.json): each fate's toggle hides exactly its lines; a click
// on a contour opens its panel.
const edgeFile = path.join(dir, 'edge_links.json');
let edgeToggles = 0;
if (fs.existsSync(edgeFile)) {
  const edge = JSON.parse(fs.readFileSync(edgeFile, 'utf8'));
  const shownEdge = await page.$('#edge-inspector');
  if (!shownEdge) problems.push('edge_links.json beside the page but no contour link layer');
  async function edgeVisible() {
    return page.evaluate(() => {
      const out = {};
      for (const g of document.querySelectorAll('#edge-svg g[data-reason]')) {
        const key = g.getAttribute('data-kind') + '/' + g.getAttribute('data-reason');
        out[key] = getComputedStyle(g).display === 'none' ? 0 : g.querySelectorAll('line').length;
      }
      return out;
    });
  }
  const kindFile = { link: 'contour_links', pair: 'contour_pairs' };
  for (const kind of ['link', 'pair']) {
    const c = edge[kindFile[kind]].counts;
    let sum = 0;
    for (const [k, v] of Object.entries(c)) if (k !== 'considered') sum += v;
    if (sum !== c.considered) problems.push(`edge_links.json ${kindFile[kind]}: counts add up to ${sum}, considered ${c.considered}`);
  }
  // Every fate drawn has its own colour (a fate added in the C++ but not in inspector.js is drawn
  // black, like 'coincident').
  const uncoloured = await page.$$eval('#edge-legend span.swatch[data-coloured=no]',
                                       (l) => l.map((s) => s.parentNode.textContent));
  for (const u of uncoloured) problems.push(`contour layer fate without a colour: ${u}`);
  const eboxes = await page.$$('#edge-legend input[type=checkbox]');
  edgeToggles = eboxes.length;
  if (shownEdge && eboxes.length === 0) problems.push('no contour link fate toggles');
  for (const b of eboxes) {
    const kind = await b.getAttribute('data-kind');
    const reason = await b.getAttribute('data-reason');
    const key = `${kind}/${reason}`;
    const count = edge[kindFile[kind]].counts[reason];
    const initially = await b.isChecked();
    if (!initially) await b.click();
    const before = await edgeVisible();
    await b.click();
    const after = await edgeVisible();
    if (before[key] !== count) problems.push(`contour layer ${key}: ${before[key]} lines while ticked, edge_links.json counts ${count}`);
    if (after[key] !== 0) problems.push(`contour layer ${key}: ${after[key]} lines still drawn after unticking`);
    for (const k of Object.keys(before)) {
      if (k !== key && before[k] !== after[k]) problems.push(`unticking ${key} changed ${k} from ${before[k]} to ${after[k]}`);
    }
    if (initially) {
      await b.click();
      const again = await edgeVisible();
      if (again[key] !== count) problems.push(`contour layer ${key}: ${again[key]} lines after ticking again, expected ${count}`);
    }
  }
  // Click the middle segment of the longest contour.
  const contour = hierarchy.contours[0];
  if (shownEdge && contour) {
    const seg = hierarchy.segments3d[contour.segments[Math.floor(contour.segments.length / 2)]];
    const esvg = page.locator('#edge-svg');
    await esvg.scrollIntoViewIfNeeded();
    const ebox = await esvg.boundingBox();
    await esvg.click({ position: { x: seg.position_left[0] * ebox.width / W, y: seg.position_left[1] * ebox.height / H } });
    const shownContour = await page.$eval('#edge-panel', (p) => p.getAttribute('data-contour'));
    if (shownContour !== String(contour.id)) problems.push(`clicking contour ${contour.id} opened contour ${shownContour}`);
    const ptext = await page.$eval('#edge-panel', (p) => p.textContent);
    console.log(ptext.replace(/\s+/g, ' ').slice(0, 600));
    await page.locator('#edge-inspector').screenshot({ path: shot.replace(/\.png$/, '-edges.png') });
  }
}
const gtShown = await page.$eval('#gt-legend', (g) => !g.hidden).catch(() => false);
if (hasGt && !gtShown) problems.push('rendered scene without the ground-truth legend');
if (!hasGt && gtShown) problems.push('real pair shows a ground-truth legend');
await context.close();
fs.rmSync(userDataDir, { recursive: true, force: true });
if (problems.length > 0) {
  for (const p of problems) console.error(`FAIL ${p}`);
  process.exit(1);
}
console.log(`ok: inspector of ${path.basename(dir)}: panel numbers match hierarchy.json, ${boxes.length} fate toggles hide exactly their links, surfling panel, ${edgeToggles} contour link toggles; screenshots ${shot} (-surfling, -edges)`);
