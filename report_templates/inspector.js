// SPDX-License-Identifier: MIT
// Surface inspector (issue 14): draws the texture branch's link decisions over the surfaces
// layer, a toggle per fate, and on a click the panel of the surface under the pointer. Its data
// is texture_inspector.js beside the page (window.ECVGRASP_DATA); every text goes in through
// textContent, so nothing in the data can become markup.

// The picture the page shows for a 2D layer (its format follows page.* options: PNG or JPEG).
function ecvLayerFile(id) {
  var img = document.querySelector('#layer-' + id + ' img');
  return img ? img.getAttribute('src') : 'layers/' + id + '.png';
}

(function () {
  'use strict';
  var data = window.ECVGRASP_DATA && window.ECVGRASP_DATA.texture_inspector;
  var section = document.getElementById('inspector');
  if (!data || !section) return;
  section.hidden = false;
  var SVG = 'http://www.w3.org/2000/svg';
  var colours = {
    'kept': '#b0b0b0', 'distance': '#1e88e5', 'normal angle': '#e53935', 'step': '#fb8c00',
    'seam': '#8e24aa', 'colour': '#43a047', 'plane distance': '#00acc1'
  };
  function el(tag, text, attrs) {
    var e = document.createElement(tag);
    if (text !== undefined && text !== null) e.textContent = String(text);
    for (var k in attrs || {}) e.setAttribute(k, attrs[k]);
    return e;
  }
  function sv(tag, attrs) {
    var e = document.createElementNS(SVG, tag);
    for (var k in attrs || {}) e.setAttribute(k, attrs[k]);
    return e;
  }
  function rows(kind) {
    if (!data.links) return [];
    return data.links[kind].rows.map(function (r) { return r.split(' ').map(Number); });
  }
  var fates = data.links ? data.links.fates : [];
  var W = data.width, H = data.height, px = data.texlet_px;
  var surfling = data.surflings;  // [surface, pool, texlets, boundary, corner, u, v]
  var texletSurface = data.texlet_surfling.map(function (s) { return s >= 0 ? surfling[s][0] : -1; });
  var links = { texlet: rows('texlet_links'), surfling: rows('surfling_links') };

  var view = document.getElementById('inspector-view');
  var img = el('img', null, { src: ecvLayerFile('texture-surfaces'), alt: 'surfaces layer' });
  view.appendChild(img);
  var svg = sv('svg', { viewBox: '0 0 ' + W + ' ' + H, preserveAspectRatio: 'none', id: 'inspector-svg' });
  view.appendChild(svg);
  var groups = {};
  ['texlet', 'surfling'].forEach(function (kind) {
    var byFate = {};
    links[kind].forEach(function (r) {
      var f = fates[r[2]];
      if (!byFate[f]) {
        byFate[f] = sv('g', { 'data-kind': kind, 'data-reason': f, stroke: colours[f] || '#000',
                              'stroke-width': kind === 'surfling' ? 2.5 : 1.2,
                              'stroke-dasharray': kind === 'surfling' ? '5 3' : 'none' });
      }
      var a, b;
      if (kind === 'texlet') a = [px[2 * r[0]], px[2 * r[0] + 1]], b = [px[2 * r[1]], px[2 * r[1] + 1]];
      else a = [surfling[r[0]][5], surfling[r[0]][6]], b = [surfling[r[1]][5], surfling[r[1]][6]];
      byFate[f].appendChild(sv('line', { x1: a[0], y1: a[1], x2: b[0], y2: b[1] }));
    });
    groups[kind] = byFate;
  });
  var gtGroup = sv('g', { id: 'inspector-gt', fill: '#ff1744', stroke: 'none' });
  var highlight = sv('g', { id: 'inspector-highlight', fill: 'none', stroke: '#ffffff', 'stroke-width': 1.5 });
  // Surfling links over texlet links; kept links (most of them) start hidden.
  ['texlet', 'surfling'].forEach(function (kind) {
    Object.keys(groups[kind]).forEach(function (f) {
      var g = groups[kind][f];
      if (f === 'kept') g.style.display = 'none';
      svg.appendChild(g);
    });
  });
  gtGroup.style.display = 'none';
  svg.appendChild(gtGroup);
  svg.appendChild(highlight);

  var legend = document.getElementById('link-legend');
  ['texlet', 'surfling'].forEach(function (kind) {
    if (!data.links) return;
    var info = data.links[kind + '_links'];
    legend.appendChild(el('div', kind === 'texlet' ? 'Texlet links (' + info.counts.considered + ')'
                                                    : 'Surfling links, dashed (' + info.counts.considered + ')',
                          { 'class': 'hint' }));
    fates.forEach(function (f) {
      var n = info.counts[f];
      if (!n) return;
      var box = el('input', null, { type: 'checkbox', 'data-kind': kind, 'data-reason': f });
      box.checked = groups[kind][f].style.display !== 'none';
      box.addEventListener('change', function () {
        groups[kind][f].style.display = box.checked ? '' : 'none';
      });
      var label = el('label');
      label.appendChild(box);
      label.appendChild(el('span', null, { 'class': 'swatch', style: 'background-color: ' + (colours[f] || '#000'),
                                           'data-coloured': colours[f] ? 'yes' : 'no' }));
      var t = info.thresholds[f];
      label.appendChild(document.createTextNode(f + ': ' + n + (t ? ' (' + t.option + ' = ' + t.value + ')' : '')));
      legend.appendChild(label);
    });
  });

  if (data.gt) {
    var gl = document.getElementById('gt-legend');
    gl.hidden = false;
    var r = Math.max(1.5, 0.5 * data.cell_radius_px);
    data.gt.foreign_texlets.forEach(function (i) {
      gtGroup.appendChild(sv('circle', { cx: px[2 * i], cy: px[2 * i + 1], r: r }));
    });
    var box = el('input', null, { type: 'checkbox', id: 'gt-toggle' });
    box.addEventListener('change', function () { gtGroup.style.display = box.checked ? '' : 'none'; });
    var label = el('label');
    label.appendChild(box);
    label.appendChild(el('span', null, { 'class': 'swatch', style: 'background-color: #ff1744' }));
    label.appendChild(document.createTextNode('texlets of a surface that is mostly another object: ' +
                                              data.gt.foreign_texlets.length));
    gl.appendChild(label);
    var list = el('ul', null, { id: 'gt-objects' });
    data.gt.objects.forEach(function (o) {
      list.appendChild(el('li', o.name + ' (GT id ' + o.gt_id + '): majority of ' + o.surfaces +
                                ' surface(s) of 20+ texlets', { 'data-gt-id': o.gt_id, 'data-surfaces': o.surfaces }));
    });
    gl.appendChild(list);
  }

  function fmt(v, d) { return Number(v).toFixed(d); }
  var unitsOf = { 'distance': 'grid spacings', 'normal angle': 'deg', 'step': 'grid spacings',
                  'colour': 'Delta E', 'plane distance': 'grid spacings' };
  // The measured value of the test that cut a link, by kind and fate (columns of links.json).
  function measured(kind, r) {
    var f = fates[r[2]];
    var col = kind === 'texlet' ? { 'distance': 3, 'normal angle': 4, 'step': 5, 'colour': 6 }
                                : { 'normal angle': 3, 'plane distance': 4, 'step': 5 };
    if (!(f in col)) return null;
    return r[col[f]];
  }
  function describe(kind, r) {
    var f = fates[r[2]];
    var v = measured(kind, r);
    var t = data.links[kind + '_links'].thresholds[f];
    var text = kind + 's ' + r[0] + '–' + r[1] + ': ' + f;
    if (v !== null && t) text += ' ' + fmt(v, 2) + ' ' + unitsOf[f] + ' > ' + t.option + ' = ' + t.value;
    if (f === 'seam') text += ' (3D tests passed: step ' + fmt(r[5], 2) + ', angle ' + fmt(r[4], 1) + ' deg)';
    return text;
  }

  var panel = document.getElementById('inspector-panel');
  function inspect(sid) {
    var s = data.surfaces[sid];
    panel.textContent = '';
    panel.setAttribute('data-surface', String(sid));
    panel.appendChild(el('h3', 'Surface ' + sid + (s.is_table ? ' (the table)' : s.on_table ? ' (on the table)' : '')));
    var dl = el('dl');
    function row(key, name, value) {
      dl.appendChild(el('dt', name));
      dl.appendChild(el('dd', value, { 'data-key': key }));
    }
    row('texlets', 'texlets', s.texlets);
    row('surflings', 'surflings', s.surflings);
    row('boundary', 'boundary surflings', s.boundary);
    row('corners', 'corners', s.corners);
    row('plane_rms_mm', 'plane fit RMS (mm)', fmt(s.plane_rms_mm, 2));
    row('normal', 'normal (camera)', s.normal.map(function (x) { return fmt(x, 3); }).join(', '));
    if ('purity' in s) {
      row('gt_id', 'majority GT object', s.gt_id === 1 ? 'table (GT id 1)' : s.gt_id === 0 ? 'nothing' : 'object ' + (s.gt_id - 2) + ' (GT id ' + s.gt_id + ')');
      row('purity', 'purity', fmt(100 * s.purity, 1) + '%');
    }
    panel.appendChild(dl);
    // Per neighbouring surface: the surfling links between them (each cut, or they would be one
    // surface) and the texlet links between their texlets, by fate.
    var nb = {};
    function entry(o) { return nb[o] || (nb[o] = { surfling: [], texlet: {} }); }
    links.surfling.forEach(function (r) {
      var a = surfling[r[0]][0], b = surfling[r[1]][0];
      if (a === b || (a !== sid && b !== sid)) return;
      entry(a === sid ? b : a).surfling.push(r);
    });
    links.texlet.forEach(function (r) {
      var a = texletSurface[r[0]], b = texletSurface[r[1]];
      if (a < 0 || b < 0 || a === b || (a !== sid && b !== sid)) return;
      var e = entry(a === sid ? b : a), f = fates[r[2]];
      (e.texlet[f] = e.texlet[f] || []).push(r);
    });
    // On rendered scenes: the kept surfling links inside this surface between surflings of
    // different ground-truth objects, i.e. what joined two objects into one surface.
    if (data.gt && data.gt.surfling_gt) {
      var sg = data.gt.surfling_gt, so = data.links ? data.links.surfling_links.thresholds : {};
      var joins = links.surfling.filter(function (r) {
        return fates[r[2]] === 'kept' && surfling[r[0]][0] === sid && surfling[r[1]][0] === sid && sg[r[0]] !== sg[r[1]];
      });
      function obj(g) { return g === 1 ? 'table' : g === 0 ? 'nothing' : 'object ' + (g - 2); }
      panel.appendChild(el('h4', 'Kept surfling links joining two ground-truth objects: ' + joins.length));
      var jl = el('ul', null, { id: 'inspector-joins' });
      joins.forEach(function (r) {
        jl.appendChild(el('li', 'surflings ' + r[0] + '–' + r[1] + ' (' + obj(sg[r[0]]) + ' | ' + obj(sg[r[1]]) + '): kept, normal angle ' +
                                fmt(r[3], 2) + ' deg ≤ ' + so['normal angle'].option + ' = ' + so['normal angle'].value + ', plane distance ' +
                                fmt(r[4], 2) + ' ≤ ' + so['plane distance'].value + ', step ' + fmt(r[5], 2) + ' ≤ ' + so.step.value + ' grid spacings',
                          { 'data-kind': 'surfling', 'data-reason': 'kept' }));
      });
      panel.appendChild(jl);
    }
    var others = Object.keys(nb).map(Number).sort(function (a, b) { return a - b; });
    panel.appendChild(el('h4', 'Neighbouring surfaces: ' + others.length));
    var ul = el('ul', null, { id: 'inspector-neighbours' });
    others.forEach(function (o) {
      var li = el('li', null, { 'data-neighbour': o });
      li.appendChild(el('b', 'surface ' + o + ' (' + data.surfaces[o].texlets + ' texlets)'));
      var inner = el('ul');
      nb[o].surfling.forEach(function (r) { inner.appendChild(el('li', describe('surfling', r), { 'data-kind': 'surfling', 'data-reason': fates[r[2]] })); });
      Object.keys(nb[o].texlet).forEach(function (f) {
        var list = nb[o].texlet[f];
        var text = list.length + ' texlet link(s) ' + (f === 'kept' ? 'kept' : 'cut by ' + f);
        if (f !== 'kept' && f !== 'seam') {
          var vs = list.map(function (r) { return measured('texlet', r); }).sort(function (a, b) { return a - b; });
          text += ', median ' + fmt(vs[Math.floor(vs.length / 2)], 2) + ' ' + unitsOf[f] + ' > ' +
                  data.links.texlet_links.thresholds[f].option + ' = ' + data.links.texlet_links.thresholds[f].value;
        }
        inner.appendChild(el('li', text, { 'data-kind': 'texlet', 'data-reason': f, 'data-count': list.length }));
      });
      li.appendChild(inner);
      ul.appendChild(li);
    });
    panel.appendChild(ul);
    highlight.textContent = '';
    var r = Math.max(1.5, 0.6 * data.cell_radius_px);
    for (var i = 0; i < texletSurface.length; i++) {
      if (texletSurface[i] === sid) highlight.appendChild(sv('circle', { cx: px[2 * i], cy: px[2 * i + 1], r: r }));
    }
  }
  // The surfling under the pointer: its numbers, its colour pool and how k-means split that pool
  // into surflings (each drawn in its own colour), the texlet links that bound the pool (why it
  // did not grow further) and the surfling's own links to its neighbouring surflings.
  var sPanel = el('div', null, { id: 'surfling-panel' });
  panel.parentNode.appendChild(sPanel);
  var split = sv('g', { id: 'inspector-split', stroke: '#000000', 'stroke-width': 0.5 });
  svg.appendChild(split);
  var poolOf = {}, texletsOf = [];
  surfling.forEach(function (s, i) { (poolOf[s[1]] = poolOf[s[1]] || []).push(i); });
  data.texlet_surfling.forEach(function (s, i) { if (s >= 0) (texletsOf[s] = texletsOf[s] || []).push(i); });
  var splitColours = ['#ffeb3b', '#00e5ff', '#ff4081', '#76ff03', '#ff9100', '#d500f9', '#1de9b6', '#ffffff'];
  function inspectSurfling(id) {
    var s = surfling[id], so = data.surfling_options || {};
    sPanel.textContent = '';
    sPanel.setAttribute('data-surfling', String(id));
    sPanel.appendChild(el('h3', 'Surfling ' + id + ' (surface ' + s[0] + ')'));
    var dl = el('dl');
    function row(key, name, value) {
      dl.appendChild(el('dt', name));
      dl.appendChild(el('dd', value, { 'data-key': key }));
    }
    row('texlets', 'texlets', s[2]);
    row('pool', 'colour pool', s[1]);
    if (s.length > 7) {
      row('size_mm', 'length x width (mm)', fmt(s[7], 1) + ' x ' + fmt(s[8], 1));
      row('normal', 'normal (camera)', [s[9], s[10], s[11]].map(function (x) { return fmt(x, 3); }).join(', '));
      row('depth_mm', 'depth (mm)', fmt(s[12], 1));
    }
    row('boundary', 'boundary / corner', (s[3] ? 'boundary' : 'inner') + (s[4] ? ', corner' : ''));
    sPanel.appendChild(dl);
    var siblings = poolOf[s[1]] || [id];
    var poolSize = siblings.reduce(function (n, i) { return n + surfling[i][2]; }, 0);
    var text = 'Pool ' + s[1] + ': ' + poolSize + ' texlets, joined along kept texlet links whose colours differ by at most ' +
               'surflings.colour_delta_e = ' + so.colour_delta_e + ' (Delta E); split by k-means on 3D position into ' +
               siblings.length + ' surfling(s)';
    if (so.target_texlets) {
      var chunk = 16 * so.target_texlets;
      text += poolSize > chunk
          ? ' (the pool first cut at position medians into chunks of at most ' + chunk + ' texlets, each split into k = ceil(chunk size / surflings.target_texlets = ' + so.target_texlets + ')'
          : ' (k = ceil(' + poolSize + ' / surflings.target_texlets = ' + so.target_texlets + ') = ' + Math.ceil(poolSize / so.target_texlets);
      text += '; sizes then kept in [min_texlets, max_texlets] = [' + so.min_texlets + ', ' + so.max_texlets + '] by bisecting and merging)';
    }
    sPanel.appendChild(el('p', text + ':', { 'data-key': 'split', 'data-pool-texlets': poolSize, 'data-split': siblings.length }));
    var ul = el('ul', null, { id: 'surfling-split' });
    split.textContent = '';
    var r = Math.max(1.5, 0.45 * data.cell_radius_px);
    siblings.forEach(function (i, k) {
      var colour = splitColours[k % splitColours.length];
      var li = el('li', null, { 'data-surfling': i });
      li.appendChild(el('span', null, { 'class': 'swatch', style: 'background-color: ' + colour }));
      li.appendChild(document.createTextNode('surfling ' + i + ': ' + surfling[i][2] + ' texlets, surface ' + surfling[i][0] + (i === id ? ' (this one)' : '')));
      if (i === id) li.style.fontWeight = 'bold';
      ul.appendChild(li);
      (texletsOf[i] || []).forEach(function (t) {
        split.appendChild(sv('circle', { cx: px[2 * t], cy: px[2 * t + 1], r: i === id ? 1.4 * r : r, fill: colour }));
      });
    });
    sPanel.appendChild(ul);
    // Texlet links with one end in the pool: what kept the pool from growing.
    var inPool = {};
    siblings.forEach(function (i) { (texletsOf[i] || []).forEach(function (t) { inPool[t] = true; }); });
    var bound = {};
    links.texlet.forEach(function (l) {
      if (!inPool[l[0]] === !inPool[l[1]]) return;
      var f = fates[l[2]];
      (bound[f] = bound[f] || []).push(l);
    });
    sPanel.appendChild(el('h4', 'Texlet links out of the pool'));
    var bl = el('ul', null, { id: 'surfling-pool-links' });
    Object.keys(bound).forEach(function (f) {
      var list = bound[f];
      var t = data.links.texlet_links.thresholds[f];
      var line = list.length + ' cut by ' + f;
      var v = list.map(function (l) { return measured('texlet', l); }).filter(function (x) { return x !== null; }).sort(function (a, b) { return a - b; });
      if (v.length && t) line += ', smallest ' + fmt(v[0], 2) + ' ' + unitsOf[f] + ' > ' + t.option + ' = ' + t.value;
      bl.appendChild(el('li', line, { 'data-reason': f, 'data-count': list.length }));
    });
    if (!Object.keys(bound).length) bl.appendChild(el('li', 'none'));
    sPanel.appendChild(bl);
    // The surfling's links to its neighbouring surflings (surfaces.*).
    var own = links.surfling.filter(function (l) { return l[0] === id || l[1] === id; });
    sPanel.appendChild(el('h4', 'Links to neighbouring surflings: ' + own.length));
    var sl = el('ul', null, { id: 'surfling-links' });
    own.forEach(function (l) {
      var o = l[0] === id ? l[1] : l[0];
      var line = fates[l[2]] === 'kept' ? 'surflings ' + l[0] + '–' + l[1] + ': kept (normal angle ' + fmt(l[3], 1) +
                 ' deg, plane distance ' + fmt(l[4], 2) + ', step ' + fmt(l[5], 2) + ' grid spacings)' : describe('surfling', l);
      sl.appendChild(el('li', line + (surfling[o][0] !== s[0] ? ' [surface ' + surfling[o][0] + ']' : ''),
                        { 'data-kind': 'surfling', 'data-reason': fates[l[2]], 'data-other': o }));
    });
    sPanel.appendChild(sl);
  }
  svg.addEventListener('click', function (e) {
    var box = svg.getBoundingClientRect();
    var x = (e.clientX - box.left) * W / box.width, y = (e.clientY - box.top) * H / box.height;
    var best = -1, bestD = Infinity;
    for (var i = 0; i < texletSurface.length; i++) {
      var d = (px[2 * i] - x) * (px[2 * i] - x) + (px[2 * i + 1] - y) * (px[2 * i + 1] - y);
      if (d < bestD) { bestD = d; best = i; }
    }
    if (best < 0 || bestD > 4 * data.cell_radius_px * data.cell_radius_px) return;
    if (texletSurface[best] < 0) {
      panel.textContent = '';
      panel.removeAttribute('data-surface');
      panel.appendChild(el('p', 'Texlet ' + best + ' belongs to no surfling (its colour pool was smaller than surflings.min_texlets).'));
      sPanel.textContent = '';
      sPanel.removeAttribute('data-surfling');
      split.textContent = '';
      return;
    }
    inspect(texletSurface[best]);
    inspectSurfling(data.texlet_surfling[best]);
  });
})();

// Contour link layer (issue 14 item 6): every segment pair the contour grouping considered and
// every contour pair the relations considered (edge_inspector.js beside the page), coloured by fate
// over the contours layer, a toggle per fate; a click on a contour lists its contour pairs with
// the coplanarity angle and colour distance against their thresholds, and the cut links at its
// two ends (why it stops there).
(function () {
  'use strict';
  var data = window.ECVGRASP_DATA && window.ECVGRASP_DATA.edge_inspector;
  var after = document.getElementById('inspector') || document.getElementById('layers');
  if (!data || !after) return;
  var SVG = 'http://www.w3.org/2000/svg';
  var colours = {
    'kept': '#b0b0b0', 'short chain': '#fdd835', 'end taken': '#6d4c41', 'coincident': '#000000',
    'distance': '#1e88e5', 'angle': '#e53935', 'direction change': '#fb8c00', 'colour': '#43a047',
    'collinear': '#8e24aa', 'coplanarity angle': '#e53935', 'off-plane between': '#00acc1'
  };
  function el(tag, text, attrs) {
    var e = document.createElement(tag);
    if (text !== undefined && text !== null) e.textContent = String(text);
    for (var k in attrs || {}) e.setAttribute(k, attrs[k]);
    return e;
  }
  function sv(tag, attrs) {
    var e = document.createElementNS(SVG, tag);
    for (var k in attrs || {}) e.setAttribute(k, attrs[k]);
    return e;
  }
  function fmt(v, d) { return Number(v).toFixed(d); }
  var kinds = { link: data.links.contour_links, pair: data.links.contour_pairs };
  var rows = {};
  Object.keys(kinds).forEach(function (k) {
    rows[k] = kinds[k].rows.map(function (r) { return r.split(' ').map(Number); });
  });
  var W = data.width, H = data.height, px = data.segment_px, cpx = data.contour_px;

  var section = el('section', null, { id: 'edge-inspector' });
  section.appendChild(el('h2', 'Why contours join or break'));
  section.appendChild(el('p', 'Every pair of 3D line segments the contour grouping considered (solid) and every pair of contours the ' +
                              'relations considered (dashed, between contour centres), over the contours layer, coloured by fate: kept, ' +
                              'or the test that cut it. Tick a fate to show its links. Click a contour for its pairs and the links cut at its ends.',
                         { 'class': 'hint' }));
  var box = el('div', null, { 'class': 'inspector' });
  var view = el('div', null, { 'class': 'inspector-view' });
  view.appendChild(el('img', null, { src: ecvLayerFile('edges-contours'), alt: 'contours layer' }));
  var svg = sv('svg', { viewBox: '0 0 ' + W + ' ' + H, preserveAspectRatio: 'none', id: 'edge-svg' });
  view.appendChild(svg);
  var side = el('div', null, { 'class': 'inspector-side' });
  var legend = el('fieldset', null, { id: 'edge-legend' });
  legend.appendChild(el('legend', 'Links by fate (count; threshold)'));
  side.appendChild(legend);
  var panel = el('div', null, { id: 'edge-panel' });
  panel.appendChild(el('p', 'Click a contour in the image.', { 'class': 'hint' }));
  side.appendChild(panel);
  box.appendChild(view);
  box.appendChild(side);
  section.appendChild(box);
  after.parentNode.insertBefore(section, after.nextSibling);

  var groups = { link: {}, pair: {} };
  ['link', 'pair'].forEach(function (kind) {
    var fates = kinds[kind].fates;
    rows[kind].forEach(function (r) {
      var f = fates[r[2]];
      if (!groups[kind][f]) {
        groups[kind][f] = sv('g', { 'data-kind': kind, 'data-reason': f, stroke: colours[f] || '#000',
                                    'stroke-width': kind === 'pair' ? 1.5 : 1.2,
                                    'stroke-dasharray': kind === 'pair' ? '6 4' : 'none' });
      }
      var a = kind === 'link' ? [px[2 * r[0]], px[2 * r[0] + 1]] : [cpx[2 * r[0]], cpx[2 * r[0] + 1]];
      var b = kind === 'link' ? [px[2 * r[1]], px[2 * r[1] + 1]] : [cpx[2 * r[1]], cpx[2 * r[1] + 1]];
      groups[kind][f].appendChild(sv('line', { x1: a[0], y1: a[1], x2: b[0], y2: b[1] }));
    });
  });
  // Shown at first: the cut segment links but the many cut by distance (every pair between
  // max_link_distance and max_gap_distance that is not a straight continuation), and the contour
  // pairs themselves (the other contour pairs are many: every pair of contours).
  function shownAtFirst(kind, f) { return kind === 'link' ? f !== 'kept' && f !== 'distance' : f === 'kept'; }
  ['link', 'pair'].forEach(function (kind) {
    Object.keys(groups[kind]).forEach(function (f) {
      groups[kind][f].style.display = shownAtFirst(kind, f) ? '' : 'none';
      svg.appendChild(groups[kind][f]);
    });
  });
  var highlight = sv('g', { id: 'edge-highlight', fill: '#ffffff', stroke: '#000000', 'stroke-width': 0.5 });
  svg.appendChild(highlight);

  ['link', 'pair'].forEach(function (kind) {
    var info = kinds[kind];
    legend.appendChild(el('div', (kind === 'link' ? 'Segment links (' : 'Contour pairs, dashed (') + info.counts.considered + ')', { 'class': 'hint' }));
    info.fates.forEach(function (f) {
      var n = info.counts[f];
      if (!n) return;
      var input = el('input', null, { type: 'checkbox', 'data-kind': kind, 'data-reason': f });
      input.checked = shownAtFirst(kind, f);
      input.addEventListener('change', function () { groups[kind][f].style.display = input.checked ? '' : 'none'; });
      var label = el('label');
      label.appendChild(input);
      label.appendChild(el('span', null, { 'class': 'swatch', style: 'background-color: ' + (colours[f] || '#000'),
                                           'data-coloured': colours[f] ? 'yes' : 'no' }));
      var t = info.thresholds[f];
      label.appendChild(document.createTextNode(f + ': ' + n + (t ? ' (' + t.option + ' = ' + t.value + ')' : '')));
      legend.appendChild(label);
    });
  });

  var lt = kinds.link.thresholds, pt = kinds.pair.thresholds;
  // A segment link's decisive number against its option ([a, b, fate, gap, distance, angle, turn, colour]).
  function describeLink(r) {
    var f = kinds.link.fates[r[2]];
    var text = 'segments ' + r[0] + '–' + r[1] + ': ' + f;
    if (f === 'distance') {
      var gapAngle = Math.max(r[5], r[6]);
      text += ' ' + fmt(r[4], 2) + ' segment lengths beyond the depth noise > ' + lt.distance.option + ' = ' + lt.distance.value +
              ', not straight enough to bridge a gap (' + fmt(gapAngle, 1) + ' deg > ' + lt.gap.angle.option + ' = ' + lt.gap.angle.value + ')';
    } else if (f === 'angle') {
      text += ' ' + fmt(r[5], 1) + ' deg > ' + lt.angle.option + ' = ' + lt.angle.value;
    } else if (f === 'direction change') {
      text += ' ' + fmt(r[6], 1) + ' deg > ' + lt['direction change'].option + ' = ' + lt['direction change'].value;
    } else if (f === 'colour') {
      text += ' ' + fmt(r[7], 1) + ' Delta E > ' + lt.colour.option + ' = ' + lt.colour.value;
    } else if (f === 'end taken') {
      text += ' (passed every test at ' + fmt(r[4], 2) + ' segment lengths, ' + fmt(r[5], 1) + ' deg; a better link held an end)';
    }
    return text;
  }
  // [a, b, fate, distance_mm, joining_deg, coplanarity_deg, colour, points_between, off_plane_between]
  function describePair(r) {
    var f = kinds.pair.fates[r[2]];
    var text = 'contours ' + r[0] + '–' + r[1] + ': ' + (f === 'kept' ? 'a contour pair' : 'cut by ' + f);
    if (f === 'distance') text += ', centres ' + fmt(r[3], 0) + ' mm apart, outside ' + pt.distance.value + ' mm';
    else if (f === 'collinear') text += ', joining angle ' + fmt(r[4], 1) + ' deg < ' + pt.collinear.option + ' = ' + pt.collinear.value;
    else {
      text += '; coplanarity angle ' + fmt(r[5], 1) + ' deg ' + (r[5] > pt['coplanarity angle'].value ? '>' : '≤') + ' ' +
              pt['coplanarity angle'].option + ' = ' + pt['coplanarity angle'].value;
      if (f !== 'coplanarity angle') {
        text += ', colour ' + fmt(r[6], 1) + ' Delta E ' + (r[6] > pt.colour.value ? '>' : '≤') + ' ' + pt.colour.option + ' = ' + pt.colour.value;
      }
      // Tested only off the table: points of other contours seen between the two, and how many of
      // them lie off the common plane (no surface between when there are enough).
      var ob = pt['off-plane between'];
      if (r.length > 8 && ob) {
        text += '; ' + r[8] + ' of ' + r[7] + ' contour points seen between them off their plane by > ' + ob.off_plane.value +
                ' mm (' + ob.off_plane.option + ', widened by ' + ob.noise.value + ' depth sigmas) ' +
                (r[8] >= ob.value ? '≥' : '<') + ' ' + ob.option + ' = ' + ob.value;
      }
    }
    return text;
  }
  var contourOf = data.segment_contour;
  function inspect(c) {
    panel.textContent = '';
    panel.setAttribute('data-contour', String(c));
    var members = [];
    contourOf.forEach(function (k, i) { if (k === c) members.push(i); });
    panel.appendChild(el('h3', 'Contour ' + c + ' (' + members.length + ' segments)'));
    var pairs = rows.pair.filter(function (r) { return (r[0] === c || r[1] === c) && kinds.pair.fates[r[2]] !== 'distance'; });
    var order = { 'kept': 0, 'off-plane between': 1, 'colour': 2, 'coplanarity angle': 3, 'collinear': 4 };
    pairs.sort(function (x, y) { return order[kinds.pair.fates[x[2]]] - order[kinds.pair.fates[y[2]]] || (x[5] || 0) - (y[5] || 0); });
    panel.appendChild(el('h4', 'Contour pairs within reach: ' + pairs.length));
    var ul = el('ul', null, { id: 'edge-pairs' });
    pairs.slice(0, 40).forEach(function (r) { ul.appendChild(el('li', describePair(r), { 'data-reason': kinds.pair.fates[r[2]] })); });
    if (pairs.length > 40) ul.appendChild(el('li', '… and ' + (pairs.length - 40) + ' more'));
    panel.appendChild(ul);
    // The links cut at the contour's two end segments (why it stops there).
    var inC = {};
    members.forEach(function (i) { inC[i] = true; });
    var ends = rows.link.filter(function (r) {
      var f = kinds.link.fates[r[2]];
      return f !== 'kept' && (inC[r[0]] !== inC[r[1]]) && (inC[r[0]] || inC[r[1]]);
    });
    var tally = {};
    ends.forEach(function (r) { var f = kinds.link.fates[r[2]]; (tally[f] = tally[f] || []).push(r); });
    panel.appendChild(el('h4', 'Links from its segments to segments of no or other contours: ' + ends.length));
    var ul2 = el('ul', null, { id: 'edge-end-links' });
    Object.keys(tally).forEach(function (f) {
      var list = tally[f];
      var li = el('li', list.length + ' ' + f, { 'data-reason': f, 'data-count': list.length });
      var inner = el('ul');
      list.slice(0, 3).forEach(function (r) { inner.appendChild(el('li', describeLink(r))); });
      li.appendChild(inner);
      ul2.appendChild(li);
    });
    panel.appendChild(ul2);
    highlight.textContent = '';
    members.forEach(function (i) { highlight.appendChild(sv('circle', { cx: px[2 * i], cy: px[2 * i + 1], r: 3 })); });
  }
  svg.addEventListener('click', function (e) {
    var b = svg.getBoundingClientRect();
    var x = (e.clientX - b.left) * W / b.width, y = (e.clientY - b.top) * H / b.height;
    var best = -1, bestD = Infinity;
    for (var i = 0; i < contourOf.length; i++) {
      if (contourOf[i] < 0) continue;
      var d = (px[2 * i] - x) * (px[2 * i] - x) + (px[2 * i + 1] - y) * (px[2 * i + 1] - y);
      if (d < bestD) { bestD = d; best = i; }
    }
    if (best < 0 || bestD > 400) return;
    inspect(contourOf[best]);
  });
})();
