// SPDX-License-Identifier: MIT
// Opens a report's index.html and its scene pages from file:// in Debian's headless Chromium
// and fails (exit 1, one "FAIL ..." line per problem on stderr) on:
//   - a console error, a page error, a dialog, a request that is not file://, an image that did
//     not load, a layer button that shows nothing, arrow keys that do not step;
//   - switching layers, or stepping a 3D layer's view (button, arrow key, drag), that leaves the
//     visible image unchanged; a 3D viewpoint that is not kept when switching 3D layers;
//   - an index that does not list every scene: fewer than --scenes N, fewer than the scene
//     folders beside it, or fewer than its own "N scene(s)" line says;
//   - layer images that are not the layers' own: two layers showing the same file or the same
//     pixels, or a layer other than "left" showing the stereo pair's left.png or right.png (or
//     the copies the page shows them from);
//   - a scene page without its Configuration section (a table of every stage's options equal
//     to options.json) or without its machine-readable files (hierarchy.json with the seven
//     hierarchy keys, calib.yml, options.json) linked and present;
//   - a stage table's filter menu that leaves rows without the chosen value (or hides none);
//     a keyed table row (a grasp) without pictures, or whose pictures do not show when it is
//     selected; an animation that does not advance by itself after its row is selected, or
//     whose step button or slider does not move it;
//   - markup that does not belong to the report: inline scripts, on* event attributes, elements
//     of class "injected"; with --literal TEXT, TEXT must show literally in the index's scene
//     table and in each scene page's title, heading and category line.
// Screenshots of what it saw go to --shots DIR (test artefacts: look at them).
//   - a simulated trial (a row of the trial table that has an outcome) without its animation;
//     an animation strip that does not load or is not frames x frame width wide; fewer than
//     --min-animations N animations played over the whole report;
//   - a selected grasp whose contacts are not drawn over the left image, or whose markers are
//     not where the page data (grasp_contacts.js) projects them (1 image px).
// Usage: node check_report.mjs <index.html> [--scenes N] [--literal TEXT] [--shots DIR]
//                              [--min-animations N]
import { chromium } from 'playwright-core';
import crypto from 'node:crypto';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const args = process.argv.slice(2);
const indexPath = args[0];
let expectScenes = null;
let expectLiteral = null;
let shotsDir = null;
let minAnimations = 0;
for (let i = 1; i < args.length; i += 2) {
  if (args[i] === '--scenes') expectScenes = Number(args[i + 1]);
  else if (args[i] === '--min-animations') minAnimations = Number(args[i + 1]);
  else if (args[i] === '--literal') expectLiteral = args[i + 1];
  else if (args[i] === '--shots') shotsDir = args[i + 1];
  else {
    console.error(`usage: node check_report.mjs <index.html> [--scenes N] [--literal TEXT] [--shots DIR] [--min-animations N]; unknown ${args[i]}`);
    process.exit(2);
  }
}
if (!indexPath || !fs.existsSync(indexPath) ||
    (expectScenes !== null && !(Number.isInteger(expectScenes) && expectScenes > 0))) {
  console.error(`usage: node check_report.mjs <index.html> [--scenes N] [--literal TEXT]; index: ${indexPath}`);
  process.exit(2);
}
const problems = [];
const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'ecvgrasp-chromium-'));
// A fresh profile per run (playwright passes it as --user-data-dir).
const context = await chromium.launchPersistentContext(userDataDir, {
  viewport: { width: 1400, height: 1000 },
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

if (shotsDir) fs.mkdirSync(shotsDir, { recursive: true });
let shotCount = 0;
async function shot(name, locator) {
  if (!shotsDir) return;
  const file = path.join(shotsDir, `${String(++shotCount).padStart(2, '0')}-${name}.png`);
  if (locator) await locator.screenshot({ path: file });
  else await page.screenshot({ path: file });
}

// The visible image of the active layer once it has loaded: its file's hash and, when
// `screen`, a screenshot of the layer view (what the user sees; slower, so taken only for a few
// steps).
async function visibleLayer(id, screen) {
  const sel = `#layer-${id}.active img:not([hidden])`;
  const ok = await page.waitForFunction((q) => {
    const el = document.querySelector(q);
    return el && el.complete && el.naturalWidth > 0;
  }, sel, { timeout: 10000 }).catch(() => null);
  if (!ok) return null;
  const src = await page.$eval(sel, (i) => i.src);
  const file = src.startsWith('file://') ? fileURLToPath(src) : '';
  const hash = file && fs.existsSync(file) ? sha1(file) : src;
  const pixels = screen ? await page.locator('.layer-view').screenshot() : null;
  return { src, hash, pixels };
}
// `b` shows something else than `a`: another file with other pixels (and on screen, when both
// were captured).
function changed(a, b) {
  if (!a || !b || a.src === b.src || a.hash === b.hash) return false;
  return !(a.pixels && b.pixels && a.pixels.equals(b.pixels));
}

async function brokenImages() {
  return page.$$eval('img', (imgs) => imgs
    .filter((i) => i.loading !== 'lazy' || i.offsetParent !== null)
    .filter((i) => !(i.complete && i.naturalWidth > 0)).map((i) => i.getAttribute('src')));
}

// Markup no report template writes: inline scripts, event-handler attributes, the marker class
// of the browser test's hostile scene strings.
async function foreignMarkup(where) {
  const found = await page.evaluate(() => {
    const out = [];
    for (const s of document.querySelectorAll('script:not([src])')) out.push(`inline script "${s.textContent.slice(0, 40)}"`);
    for (const el of document.querySelectorAll('*')) {
      for (const a of el.attributes) {
        if (a.name.toLowerCase().startsWith('on')) out.push(`<${el.tagName.toLowerCase()} ${a.name}=...>`);
      }
      if (el.classList.contains('injected')) out.push(`<${el.tagName.toLowerCase()} class="injected">`);
    }
    return out;
  });
  for (const f of found) problems.push(`${where}: markup from outside the templates: ${f}`);
}

function sha1(file) {
  return crypto.createHash('sha1').update(fs.readFileSync(file)).digest('hex');
}

const indexUrl = pathToFileURL(path.resolve(indexPath)).href;
await page.goto(indexUrl, { waitUntil: 'load' });
await shot('index');
const links = await page.$$eval('#scenes a[href$="index.html"]', (as) => [...new Set(as.map((a) => a.href))]);
if (links.length === 0) problems.push('index.html lists no scene pages');
for (const src of await brokenImages()) problems.push(`index: image not loaded: ${src}`);
await foreignMarkup('index');
// Every scene: as many as the caller expects, every scene folder beside the index, and as many
// as the index's own count says.
if (expectScenes !== null && links.length !== expectScenes) {
  problems.push(`index lists ${links.length} of ${expectScenes} scenes`);
}
const scenesDir = path.join(path.dirname(path.resolve(indexPath)), 'scenes');
const listed = new Set(links.map((l) => path.resolve(fileURLToPath(l))));
if (fs.existsSync(scenesDir)) {
  for (const d of fs.readdirSync(scenesDir)) {
    const p = path.join(scenesDir, d, 'index.html');
    if (fs.existsSync(p) && !listed.has(p)) problems.push(`index does not list the scene page scenes/${d}/index.html`);
  }
}
const countLine = await page.textContent('header .sub').catch(() => '');
const stated = /(\d+) scene\(s\)/.exec(countLine || '');
if (!stated) problems.push('index: no "N scene(s)" count in its header');
else if (Number(stated[1]) !== links.length) problems.push(`index says ${stated[1]} scene(s) but lists ${links.length}`);
// The scene table filters and sorts: a scene's name leaves only rows containing it; a numeric
// column sorts its rows.
if (await page.$('[data-filter-table="scenes"][data-filter-text]')) {
  const names = await page.$$eval('#scenes tbody tr td:nth-child(2) a', (as) => as.map((a) => a.textContent));
  if (names.length > 0) {
    await page.fill('[data-filter-table="scenes"][data-filter-text]', names[0]);
    const visible = await page.$$eval('#scenes tbody tr:not([hidden])', (rs) => rs.map((r) => r.textContent));
    if (visible.length === 0 || !visible.every((t) => t.includes(names[0]))) {
      problems.push(`index: filtering by "${names[0]}" leaves ${visible.length} row(s), not only that scene's`);
    }
    const counted = await page.textContent('[data-count-table="scenes"]');
    if (Number(counted) !== visible.length) problems.push(`index: the row count says ${counted}, ${visible.length} shown`);
    await page.fill('[data-filter-table="scenes"][data-filter-text]', '');
  }
  const timeHeader = page.locator('#scenes thead th', { hasText: 'Time (s)' });
  if (await timeHeader.count() === 1) {
    await timeHeader.click();
    const times = await page.$$eval('#scenes tbody tr', (rs) => rs.map((r) => parseFloat(r.cells[r.cells.length - 1].textContent)));
    if (!times.every((t, i) => i === 0 || times[i - 1] <= t)) problems.push(`index: sorting by time gives ${times.join(', ')}`);
  } else {
    problems.push('index: no sortable Time (s) column');
  }
  await shot('index-sorted');
}
if (expectLiteral) {
  const text = await page.textContent('#scenes');
  if (!text.includes(expectLiteral)) problems.push(`index: literal text not shown in the scene table: ${expectLiteral}`);
}

const kHierarchyKeys = ['primitives2d', 'segments3d', 'contours', 'contour_pairs', 'texlets', 'surflings', 'surfaces'];

let layersChecked = 0, viewsStepped = 0, filtersChecked = 0, animationsPlayed = 0, contactsChecked = 0;
const weights = [];
for (const link of links) {
  await page.goto(link, { waitUntil: 'load' });
  await shot('scene-top');
  const pageFile = fileURLToPath(link);
  const pageDir = path.dirname(pageFile);
  // Page weight fully viewed: the page and every file it references (every layer, every 3D
  // view, every strip and side view, scripts, style), each counted once. A figure, not a check.
  const referenced = await page.evaluate(() => [...new Set(
    [...document.querySelectorAll('img[src], script[src]')].map((e) => e.src)
      .concat([...document.querySelectorAll('link[rel="stylesheet"]')].map((e) => e.href)))]);
  let bytes = fs.statSync(pageFile).size;
  for (const u of referenced) {
    const f = u.startsWith('file://') ? fileURLToPath(u) : '';
    if (f && fs.existsSync(f)) bytes += fs.statSync(f).size;
  }
  weights.push(`${path.basename(pageDir)} ${(bytes / 1e6).toFixed(2)} MB`);
  for (const id of ['#img-left', '#img-right']) {
    const ok = await page.$eval(id, (i) => i.complete && i.naturalWidth > 0).catch(() => false);
    if (!ok) problems.push(`${link}: stereo image ${id} not loaded`);
  }
  await foreignMarkup(link);
  const buttons = await page.$$('[data-layer]');
  if (buttons.length === 0) problems.push(`${link}: no layer buttons`);
  let previous = null;
  const layers3d = [];
  for (const [k, b] of buttons.entries()) {
    const id = await b.getAttribute('data-layer');
    await b.click();
    const is3d = (await page.$(`#layer-${id}.layer-3d`)) !== null;
    // On screen for the first switches and the first switch to a 3D layer.
    const seen = await visibleLayer(id, k < 3 || (is3d && layers3d.length === 0));
    if (!seen) {
      problems.push(`${link}: layer ${id} not shown or its image did not load`);
      continue;
    }
    layersChecked++;
    if (previous && !changed(previous, seen)) {
      problems.push(`${link}: switching to layer ${id} left the visible image unchanged`);
    }
    previous = seen;
    if (is3d) layers3d.push(id);
  }
  // 3D layers: stepping the view (button, key, drag) changes the image; the view is shared.
  for (const [k, id] of layers3d.entries()) {
    await page.click(`[data-layer="${id}"]`);
    const before = await visibleLayer(id, k === 0);
    await page.click(`#layer-${id} [data-step="1"]`);
    const after = await visibleLayer(id, k === 0);
    if (!changed(before, after)) {
      problems.push(`${link}: stepping the 3D view of ${id} did not change the image`);
    } else {
      viewsStepped++;
    }
    if (k === 0) {
      await page.locator(`#layer-${id} .view-controls`).scrollIntoViewIfNeeded();
      await shot(`${id}-view`, page.locator('#layers'));
      await page.keyboard.press('ArrowRight');
      const keyed = await visibleLayer(id, false);
      if (!changed(after, keyed)) problems.push(`${link}: ArrowRight did not step the view of ${id}`);
      const box = await page.locator(`#layer-${id} .view-stage`).boundingBox();
      await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
      await page.mouse.down();
      await page.mouse.move(box.x + box.width / 2 - 100, box.y + box.height / 2, { steps: 8 });
      await page.mouse.up();
      const dragged = await visibleLayer(id, false);
      if (!changed(keyed, dragged)) problems.push(`${link}: dragging did not turn the view of ${id}`);
      await shot(`${id}-dragged`, page.locator('#layers'));
    }
  }
  if (layers3d.length > 1) {
    const a = layers3d[0], b = layers3d[layers3d.length - 1];
    await page.click(`[data-layer="${a}"]`);
    await page.click(`#layer-${a} [data-step="1"]`);
    const ia = await page.textContent(`#layer-${a} .view-index`);
    await page.click(`[data-layer="${b}"]`);
    const ib = await page.textContent(`#layer-${b} .view-index`);
    if (ia !== ib) problems.push(`${link}: 3D view not kept between layers (${a} at ${ia}, ${b} at ${ib})`);
    await visibleLayer(b, false);
    await page.locator(`#layer-${b} .view-controls`).scrollIntoViewIfNeeded();
    await shot(`${b}-same-view`, page.locator('#layers'));
  }
  // Each layer shows its own image: distinct files with distinct pixels; only the "left" layer
  // may show the stereo pair's left image.
  const layerImages = await page.$$eval('.layer', (ls) => ls.map((l) => ({
    id: l.id.replace(/^layer-/, ''), src: l.querySelector('img') ? l.querySelector('img').src : '' })));
  // The pair's lossless originals and the copies the page shows them from (JPEG by default).
  const pairShown = await page.$$eval('#img-left, #img-right', (is) => is.map((i) => i.src));
  const pairFiles = ['left.png', 'right.png'].map((f) => path.join(pageDir, f))
    .concat(pairShown.filter((s) => s.startsWith('file://')).map((s) => fileURLToPath(s)));
  const byFile = new Map();
  const byHash = new Map();
  for (const { id, src } of layerImages) {
    if (!src.startsWith('file://')) { problems.push(`${link}: layer ${id} has no image file`); continue; }
    const file = fileURLToPath(src);
    if (id !== 'left' && pairFiles.includes(file)) problems.push(`${link}: layer ${id} shows the stereo image ${path.basename(file)}, not its own`);
    if (byFile.has(file)) problems.push(`${link}: layers ${byFile.get(file)} and ${id} show the same file ${path.basename(file)}`);
    byFile.set(file, id);
    if (!fs.existsSync(file)) continue;  // reported as not loaded above
    const h = sha1(file);
    if (byHash.has(h)) problems.push(`${link}: layers ${byHash.get(h)} and ${id} show identical pixels`);
    byHash.set(h, id);
  }
  if (layerImages.length !== buttons.length) problems.push(`${link}: ${buttons.length} layer buttons but ${layerImages.length} layer panels`);

  // The Configuration section: one table per stage, every option with its value (as on the
  // page, 4 significant digits), unit, range and meaning; the same options as options.json.
  const config = await page.evaluate(() => {
    const s = document.querySelector('section#config');
    if (!s) return null;
    const h = s.querySelector('h2');
    const stages = {};
    for (const t of s.querySelectorAll('table.options')) {
      const stage = t.dataset.stage;
      stages[stage] = {};
      for (const tr of t.querySelectorAll('tbody tr')) {
        const cells = [...tr.querySelectorAll('td')].map((td) => td.textContent.trim());
        stages[stage][cells[0]] = { value: cells[1], unit: cells[3], range: cells[4], meaning: cells[5] };
      }
    }
    return { heading: h ? h.textContent.trim() : '', stages };
  });
  let configStages = null;
  if (!config) problems.push(`${link}: no Configuration section`);
  else {
    if (config.heading !== 'Configuration') problems.push(`${link}: the configuration section's heading is "${config.heading}"`);
    configStages = config.stages;
    const names = Object.keys(configStages);
    if (names.length === 0 || !names.every((st) => Object.keys(configStages[st]).length > 0)) {
      problems.push(`${link}: the Configuration section does not list every stage's options`);
    }
    for (const st of names) {
      for (const [opt, row] of Object.entries(configStages[st])) {
        if (!row.meaning) problems.push(`${link}: option ${opt} has no meaning on the page`);
      }
    }
  }
  // The machine-readable files beside the page: linked, present, readable.
  const hrefs = await page.$$eval('a[href]', (as) => as.map((a) => a.getAttribute('href')));
  for (const f of ['hierarchy.json', 'calib.yml', 'options.json']) {
    const file = path.join(pageDir, f);
    if (!hrefs.includes(f)) problems.push(`${link}: no link to ${f}`);
    if (!fs.existsSync(file)) { problems.push(`${link}: ${f} is missing`); continue; }
    const text = fs.readFileSync(file, 'utf8');
    if (f === 'hierarchy.json') {
      try {
        const h = JSON.parse(text);
        for (const k of kHierarchyKeys) if (!(k in h)) problems.push(`${link}: hierarchy.json has no key ${k}`);
      } catch (e) { problems.push(`${link}: hierarchy.json is not JSON (${e.message})`); }
    } else if (f === 'options.json') {
      try {
        const o = JSON.parse(text);
        if (configStages) {
          const same = (shown, v) => typeof v === 'number'
            ? Math.abs(Number(shown) - v) <= 1e-3 * Math.max(1, Math.abs(v)) : shown === String(v);
          const listed = Object.keys(configStages).sort().join(',');
          if (listed !== Object.keys(o).sort().join(',')) {
            problems.push(`${link}: the Configuration section's stages (${listed}) differ from options.json's`);
          }
          for (const [st, opts] of Object.entries(o)) {
            for (const [name, v] of Object.entries(opts)) {
              const row = configStages[st] && configStages[st][`${st}.${name}`];
              if (!row) problems.push(`${link}: the Configuration section lacks ${st}.${name}`);
              else if (!same(row.value, v)) problems.push(`${link}: ${st}.${name} is ${row.value} on the page but ${v} in options.json`);
            }
          }
        }
      } catch (e) { problems.push(`${link}: options.json is not JSON (${e.message})`); }
    } else if (!/^%YAML/.test(text) || !text.includes('P2')) {
      problems.push(`${link}: calib.yml is not an OpenCV calibration with P1/P2`);
    }
  }

  // Stage tables with filter menus: choosing a value leaves only rows with it in that column
  // (and counts them).
  for (const sel of await page.$$('select[data-filter-table][data-filter-column]')) {
    const table = await sel.getAttribute('data-filter-table');
    const column = Number(await sel.getAttribute('data-filter-column'));
    const values = await sel.$$eval('option', (os) => os.map((o) => o.value).filter((v) => v !== ''));
    if (values.length === 0) continue;
    const all = await page.$$eval(`table[data-table="${table}"] tbody tr`, (rs) => rs.length);
    const value = values[values.length - 1];
    await sel.selectOption(value);
    const cells = await page.$$eval(`table[data-table="${table}"] tbody tr:not([hidden])`,
      (rs, c) => rs.map((r) => (r.cells[c] ? r.cells[c].textContent.trim() : '')), column);
    if (cells.length === 0 || !cells.every((t) => t === value)) {
      problems.push(`${link}: filtering ${table} by column ${column} = "${value}" shows ${cells.length} row(s) with ${[...new Set(cells)].join(', ')}`);
    }
    const counted = await page.textContent(`[data-count-table="${table}"]`).catch(() => null);
    if (counted !== null && Number(counted) !== cells.length) problems.push(`${link}: ${table}'s row count says ${counted}, ${cells.length} shown`);
    if (values.length > 1 && cells.length === all) problems.push(`${link}: filtering ${table} by "${value}" hid no row of ${all}`);
    filtersChecked++;
    if (filtersChecked === 1) await shot(`${table}-filtered`, page.locator(`section#${table}`));
    await sel.selectOption('');
  }
  // Selecting a grasp row shows its pictures (every keyed row has them); an animation starts
  // and its frame advances on its own; the step buttons and slider move it.
  const keys = await page.$$eval('tr[data-row-key]', (rs) => [...new Set(rs.map((r) => r.getAttribute('data-row-key')))]);
  const blocks = new Set(await page.$$eval('.selection[data-key]', (bs) => bs.map((b) => b.getAttribute('data-key'))));
  for (const k of keys) if (!blocks.has(k)) problems.push(`${link}: row ${k} has no pictures to show`);
  // Every simulated trial (a trial-table row with an outcome) has its animation.
  const simulated = await page.$$eval('table[data-table="trial-list"] tbody tr[data-row-key]', (rs) => rs
    .filter((r) => r.cells[2] && !/^not simulated/.test(r.cells[2].textContent.trim()))
    .map((r) => r.getAttribute('data-row-key')));
  for (const k of simulated) {
    const has = await page.$(`.selection[data-key="${k}"] figure.anim, .selection[data-key="${k}"] figure.picture[id$="-trial"]`);
    if (!has) problems.push(`${link}: the simulated trial of ${k} has no animation`);
  }
  const animKey = await page.$$eval('.selection[data-key]', (bs) => {
    const b = bs.find((x) => x.querySelector('figure.anim'));
    return b ? b.getAttribute('data-key') : null;
  });
  const pick = animKey || keys[0];
  if (pick) {
    const row = page.locator(`tr[data-row-key="${pick}"]`).first();
    await row.scrollIntoViewIfNeeded();
    await row.click();
    const block = `.selection[data-key="${pick}"]`;
    const shownOk = await page.waitForFunction((q) => {
      const b = document.querySelector(q);
      if (!b || b.offsetParent === null) return false;
      return [...b.querySelectorAll('img')].every((i) => i.complete && i.naturalWidth > 0);
    }, block, { timeout: 10000 }).catch(() => null);
    if (!shownOk) problems.push(`${link}: selecting ${pick} did not show its pictures`);
    else if (!animKey) {
      await page.locator(block).scrollIntoViewIfNeeded();
      await shot(`${pick}-selected`, page.locator('section#selection'));
    }
    // What is on screen, not just the attribute (a CSS display rule can override `hidden`).
    const others = await page.$$eval('.selection[data-key]', (bs) => bs.filter((b) => b.offsetParent !== null).length);
    if (others !== 1) problems.push(`${link}: ${others} grasps' pictures shown after selecting one`);
    // The grasp's contacts over the left image, each marker where the page data puts it.
    const contacts = await page.evaluate(async (key) => {
      const d = window.ECVGRASP_DATA && window.ECVGRASP_DATA.grasp_contacts;
      const g = d && d.grasps && d.grasps[key];
      if (!g) return null;
      const fig = document.querySelector(`.selection[data-key="${key}"] figure.contacts-2d`);
      const image = fig && fig.querySelector('image');
      if (!fig || fig.offsetParent === null || !image) return { expected: g.contacts, shown: null };
      // The drawn image's full extent on screen (also where the zoom clips it) gives the
      // screen -> image px map: pixel c spans [c - 0.5, c + 0.5] (its centre at c).
      const box = image.getBoundingClientRect();
      const shown = [...fig.querySelectorAll('circle.contact')].map((c) => {
        const r = c.getBoundingClientRect();
        return { u: (r.left + r.width / 2 - box.left) * d.width / box.width - 0.5,
                 v: (r.top + r.height / 2 - box.top) * d.height / box.height - 0.5 };
      });
      const probe = new Image();
      probe.src = image.getAttribute('href');
      const loaded = await probe.decode().then(() => probe.naturalWidth === d.width, () => false);
      return { expected: g.contacts, shown, loaded };
    }, pick);
    if (contacts === null) {
      problems.push(`${link}: no contact data (grasp_contacts.js) for ${pick}`);
    } else if (contacts.shown === null) {
      problems.push(`${link}: selecting ${pick} shows no contacts over the left image`);
    } else {
      if (!contacts.loaded) problems.push(`${link}: the left image under ${pick}'s contacts did not load or is not the camera's size`);
      if (contacts.shown.length !== contacts.expected.length) {
        problems.push(`${link}: ${pick} shows ${contacts.shown.length} contact marker(s), its data has ${contacts.expected.length}`);
      } else if (contacts.expected.length === 0) {
        problems.push(`${link}: ${pick} has no contacts in the left image`);
      } else {
        contacts.expected.forEach((c, i) => {
          const m = contacts.shown[i];
          if (Math.abs(m.u - c.u) > 1 || Math.abs(m.v - c.v) > 1) {
            problems.push(`${link}: ${pick}'s contact marker ${i} is drawn at (${m.u.toFixed(1)}, ${m.v.toFixed(1)}), its data says (${c.u}, ${c.v})`);
          }
        });
        contactsChecked++;
      }
    }
    if (animKey) {
      const fig = `${block} figure.anim`;
      // The strip itself: loaded, every frame in it.
      const strip = await page.$eval(`${fig} .strip-window img`, (i) => ({ ok: i.complete, w: i.naturalWidth }));
      const frames = Number(await page.getAttribute(fig, 'data-frames'));
      const frameWidth = Number(await page.getAttribute(fig, 'data-frame-width'));
      if (!strip.ok || strip.w === 0) problems.push(`${link}: the animation strip of ${pick} did not load`);
      else if (strip.w !== frames * frameWidth) problems.push(`${link}: the strip of ${pick} is ${strip.w} px wide, not ${frames} x ${frameWidth}`);
      if (frames < 2) problems.push(`${link}: the animation of ${pick} has ${frames} frame(s)`);
      const first = await page.getAttribute(fig, 'data-frame');
      const moved = await page.waitForFunction(([q, f]) => {
        const el = document.querySelector(q);
        return el && el.getAttribute('data-frame') !== f;
      }, [fig, first], { timeout: 10000 }).catch(() => null);
      if (!moved) problems.push(`${link}: the animation of ${pick} did not advance from frame ${first}`);
      else animationsPlayed++;
      await page.locator(block).scrollIntoViewIfNeeded();
      await shot(`${pick}-playing`, page.locator('section#selection'));
      await page.click(`${fig} [data-anim="play"]`);  // pause
      const paused = Number(await page.getAttribute(fig, 'data-frame'));
      const count = Number(await page.getAttribute(fig, 'data-frames'));
      await page.click(`${fig} [data-anim="1"]`);
      const stepped = Number(await page.getAttribute(fig, 'data-frame'));
      if (stepped !== (paused + 1) % count) problems.push(`${link}: stepping the animation went from ${paused} to ${stepped}`);
      const transform = await page.$eval(`${fig} .strip-window img`, (i) => i.style.transform);
      const width = Number(await page.getAttribute(fig, 'data-frame-width'));
      if (transform !== `translateX(${-stepped * width}px)`) problems.push(`${link}: frame ${stepped} shows the strip at ${transform}`);
      await page.$eval(`${fig} input[type="range"]`, (r) => { r.value = r.max; r.dispatchEvent(new Event('input')); });
      const last = Number(await page.getAttribute(fig, 'data-frame'));
      if (last !== count - 1) problems.push(`${link}: the slider at its end shows frame ${last} of ${count}`);
      await shot(`${pick}-last-frame`, page.locator('section#selection'));
    }
  }

  // Keyboard stepping moves to the next layer.
  if (buttons.length > 1) {
    await buttons[0].click();
    await page.keyboard.press('ArrowDown');
    const second = await buttons[1].getAttribute('aria-pressed');
    if (second !== 'true') problems.push(`${link}: ArrowDown did not select the next layer`);
  }
  if (expectLiteral) {
    const shown = await page.evaluate(() => ({
      title: document.title,
      heading: (document.querySelector('header h1') || {}).textContent || '',
      category: (document.querySelector('header .sub') || {}).textContent || '',
    }));
    for (const [where, text] of Object.entries(shown)) {
      if (!text.includes(expectLiteral)) problems.push(`${link}: literal scene string not shown in the ${where} line`);
    }
  }
}
if (animationsPlayed < minAnimations) {
  problems.push(`${animationsPlayed} animation(s) played over the report, expected at least ${minAnimations}`);
}
await context.close();
fs.rmSync(userDataDir, { recursive: true, force: true });
if (problems.length > 0) {
  for (const p of problems) console.error(`FAIL ${p}`);
  process.exit(1);
}
console.log(`ok: ${links.length} scene page(s), ${layersChecked} layer(s) shown, ` +
            `${viewsStepped} 3D view step(s), ${filtersChecked} table filter(s), ` +
            `${animationsPlayed} animation(s) played, ${contactsChecked} grasp(s) with contacts in 2D, ` +
            'no console errors');
console.log(`page weight fully viewed (the page and every file it references): ${weights.join(', ')}`);

