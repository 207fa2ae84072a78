// SPDX-License-Identifier: MIT
// Layer viewer for scene pages: one layer visible at a time; buttons, the up/down arrow keys,
// or the URL hash (#layer-<id>) select it. A 3D layer holds one image per viewpoint; the
// viewpoint is stepped with its buttons, the left/right arrow keys or by dragging the image,
// and is shared by every 3D layer so layers compare from the same side. Works from file://
// with no network and no libraries; text from the page is only ever set with textContent.
(function () {
  'use strict';
  document.documentElement.classList.remove('no-js');
  var buttons = Array.prototype.slice.call(document.querySelectorAll('[data-layer]'));
  if (buttons.length === 0) return;
  var view = 0;  // the current viewpoint of every 3D layer

  function panel(id) { return document.getElementById('layer-' + id); }
  function activePanel() {
    var b = buttons[current()];
    return b ? panel(b.getAttribute('data-layer')) : null;
  }
  function viewsOf(p) {
    return p ? Array.prototype.slice.call(p.querySelectorAll('.view-stage img')) : [];
  }
  // Shows viewpoint `view` (modulo the layer's count) of a 3D layer panel.
  function showView(p) {
    var imgs = viewsOf(p);
    if (imgs.length === 0) return;
    var k = ((view % imgs.length) + imgs.length) % imgs.length;
    imgs.forEach(function (img, i) {
      img.hidden = i !== k;
      // Fetch the neighbours too, so stepping shows them at once.
      if (Math.abs(i - k) <= 1 || Math.abs(i - k) === imgs.length - 1) img.loading = 'eager';
    });
    var title = p.querySelector('.view-title');
    if (title) title.textContent = imgs[k].getAttribute('alt');
    var index = p.querySelector('.view-index');
    if (index) index.textContent = (k + 1) + ' / ' + imgs.length;
  }
  function step(delta) {
    var p = activePanel();
    var n = viewsOf(p).length;
    if (n === 0) return;
    view = (((view + delta) % n) + n) % n;
    showView(p);
  }
  function show(id, remember) {
    buttons.forEach(function (b) {
      var on = b.getAttribute('data-layer') === id;
      b.setAttribute('aria-pressed', on ? 'true' : 'false');
      var p = panel(b.getAttribute('data-layer'));
      if (p) p.classList.toggle('active', on);
      if (on) showView(p);
    });
    if (remember && history.replaceState) history.replaceState(null, '', '#layer-' + id);
  }
  function current() {
    for (var i = 0; i < buttons.length; i++) {
      if (buttons[i].getAttribute('aria-pressed') === 'true') return i;
    }
    return 0;
  }
  buttons.forEach(function (b) {
    b.addEventListener('click', function () { show(b.getAttribute('data-layer'), true); });
  });
  Array.prototype.slice.call(document.querySelectorAll('[data-step]')).forEach(function (b) {
    b.addEventListener('click', function () { step(parseInt(b.getAttribute('data-step'), 10)); });
  });
  // Dragging: every 40 px sideways turns the ring one view (drag left: the camera moves right).
  Array.prototype.slice.call(document.querySelectorAll('.view-stage')).forEach(function (stage) {
    var start = null;
    stage.addEventListener('pointerdown', function (e) {
      start = e.clientX;
      if (stage.setPointerCapture) stage.setPointerCapture(e.pointerId);
      e.preventDefault();
    });
    stage.addEventListener('pointermove', function (e) {
      if (start === null) return;
      var steps = Math.trunc((e.clientX - start) / 40);
      if (steps !== 0) {
        step(-steps);
        start += steps * 40;
      }
    });
    ['pointerup', 'pointercancel'].forEach(function (t) {
      stage.addEventListener(t, function () { start = null; });
    });
  });
  document.addEventListener('keydown', function (e) {
    if (e.target && /^(INPUT|TEXTAREA|SELECT)$/.test(e.target.tagName)) return;
    var i = current();
    var is3d = viewsOf(activePanel()).length > 0;
    if (is3d && (e.key === 'ArrowLeft' || e.key === 'ArrowRight')) {
      e.preventDefault();
      step(e.key === 'ArrowRight' ? 1 : -1);
      return;
    }
    if (e.key === 'ArrowDown' || e.key === 'ArrowRight') i = Math.min(buttons.length - 1, i + 1);
    else if (e.key === 'ArrowUp' || e.key === 'ArrowLeft') i = Math.max(0, i - 1);
    else return;
    e.preventDefault();
    show(buttons[i].getAttribute('data-layer'), true);
    buttons[i].focus();
  });
  var fromHash = (location.hash || '').replace(/^#layer-/, '');
  var known = buttons.some(function (b) { return b.getAttribute('data-layer') === fromHash; });
  show(known ? fromHash : buttons[0].getAttribute('data-layer'), false);
})();

// Surface inspector (issue 14): draws the texture branch's link decisions over the surfaces
// layer, a toggle per fate, and on a click the panel of the surface under the pointer. Its data
// is texture_inspector.js beside the page (window.ECVGRASP_DATA); every text goes in through
// textContent, so nothing in the data can become markup.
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
  var img = el('img', null, { src: 'layers/texture-surfaces.png', alt: 'surfaces layer' });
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
      label.appendChild(el('span', null, { 'class': 'swatch', style: 'background-color: ' + (colours[f] || '#000') }));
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
      return;
    }
    inspect(texletSurface[best]);
  });
})();

// Row selection and animations: a table row with data-row-key shows the .selection block of
// that key (a grasp from the side, its trial) and marks every row with the key, in any table.
// An animation is one strip of equally wide frames; the shown frame is the figure's
// data-frame. Selecting a row starts its animations from frame 0; they loop until paused.
(function () {
  'use strict';
  var rows = Array.prototype.slice.call(document.querySelectorAll('tr[data-row-key]'));
  var blocks = Array.prototype.slice.call(document.querySelectorAll('.selection[data-key]'));
  var none = document.querySelector('.selection-none');
  var players = [];

  function Player(fig) {
    var n = parseInt(fig.getAttribute('data-frames'), 10) || 1;
    var width = parseInt(fig.getAttribute('data-frame-width'), 10) || 0;
    var ms = Math.max(40, parseInt(fig.getAttribute('data-frame-ms'), 10) || 150);
    var labels = (fig.getAttribute('data-labels') || '').split('|');
    var img = fig.querySelector('.strip-window img');
    var range = fig.querySelector('input[type="range"]');
    var label = fig.querySelector('.frame-label');
    var play = fig.querySelector('[data-anim="play"]');
    var timer = null, frame = 0;
    function show(k) {
      frame = ((k % n) + n) % n;
      fig.setAttribute('data-frame', String(frame));
      if (img) img.style.transform = 'translateX(' + (-frame * width) + 'px)';
      if (range) range.value = String(frame);
      if (label) label.textContent = (labels[frame] || '') + ' (' + (frame + 1) + ' / ' + n + ')';
    }
    function stop() {
      if (timer !== null) clearInterval(timer);
      timer = null;
      if (play) play.textContent = '▶';
    }
    function start() {
      stop();
      timer = setInterval(function () { show(frame + 1); }, ms);
      if (play) play.textContent = '❚❚';
    }
    if (play) play.addEventListener('click', function () { if (timer === null) start(); else stop(); });
    Array.prototype.slice.call(fig.querySelectorAll('[data-anim]')).forEach(function (b) {
      var d = parseInt(b.getAttribute('data-anim'), 10);
      if (!isNaN(d)) b.addEventListener('click', function () { stop(); show(frame + d); });
    });
    if (range) range.addEventListener('input', function () { stop(); show(parseInt(range.value, 10)); });
    var stage = fig.querySelector('.strip-window'), startX = null;
    if (stage) {
      stage.addEventListener('pointerdown', function (e) {
        startX = e.clientX;
        stop();
        if (stage.setPointerCapture) stage.setPointerCapture(e.pointerId);
        e.preventDefault();
      });
      stage.addEventListener('pointermove', function (e) {
        if (startX === null) return;
        var steps = Math.trunc((e.clientX - startX) / 12);
        if (steps !== 0) { show(frame + steps); startX += steps * 12; }
      });
      ['pointerup', 'pointercancel'].forEach(function (t) {
        stage.addEventListener(t, function () { startX = null; });
      });
    }
    show(0);
    return { fig: fig, show: show, start: start, stop: stop };
  }
  Array.prototype.slice.call(document.querySelectorAll('figure.anim')).forEach(function (fig) {
    players.push(Player(fig));
  });

  function select(key) {
    rows.forEach(function (r) {
      var on = r.getAttribute('data-row-key') === key;
      r.classList.toggle('selected', on);
      r.setAttribute('aria-selected', on ? 'true' : 'false');
    });
    var found = false;
    blocks.forEach(function (b) {
      var on = b.getAttribute('data-key') === key;
      b.hidden = !on;
      found = found || on;
    });
    if (none) none.hidden = found;
    players.forEach(function (p) {
      var block = p.fig.closest('.selection');
      if (block && !block.hidden) { p.show(0); p.start(); } else { p.stop(); }
    });
  }
  rows.forEach(function (r) {
    r.addEventListener('click', function () { select(r.getAttribute('data-row-key')); });
    r.addEventListener('keydown', function (e) {
      if (e.key === 'Enter' || e.key === ' ') { e.preventDefault(); select(r.getAttribute('data-row-key')); }
    });
  });
})();
