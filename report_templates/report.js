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

// Row selection and animations: a table row with data-row-key shows the .selection block of
// that key (its contacts over the left image, a grasp from the side, its trial) and marks every
// row with the key, in any table.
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

  // The selected grasp's contacts over the left image (grasp_contacts.js: pixel positions of
  // the contacts and of a point 2 cm along each push direction), one marker and arrow per
  // contact, zoomed onto the contacts. SVG user units are image pixels with pixel centres at
  // integers (the camera model's convention): the image spans [-0.5, W - 0.5].
  var contactData = window.ECVGRASP_DATA && window.ECVGRASP_DATA.grasp_contacts;
  var SVG = 'http://www.w3.org/2000/svg';
  var contactFigure = null;
  function svgEl(tag, attrs) {
    var e = document.createElementNS(SVG, tag);
    for (var k in attrs) e.setAttribute(k, attrs[k]);
    return e;
  }
  // The shown part of the image: the contacts and arrows with room around them, the image's
  // aspect, at least a fifth of its width, inside the image where it fits.
  function zoom(g, W, H) {
    var us = [], vs = [];
    g.contacts.forEach(function (c) { us.push(c.u, c.nu); vs.push(c.v, c.nv); });
    if (us.length === 0) return [-0.5, -0.5, W, H];
    var u0 = Math.min.apply(null, us), u1 = Math.max.apply(null, us);
    var v0 = Math.min.apply(null, vs), v1 = Math.max.apply(null, vs);
    var w = Math.min(W, Math.max(W / 5, 2.2 * (u1 - u0), 2.2 * (v1 - v0) * W / H));
    var h = w * H / W;
    var x = Math.min(Math.max((u0 + u1) / 2 - w / 2, -0.5), W - 0.5 - w);
    var y = Math.min(Math.max((v0 + v1) / 2 - h / 2, -0.5), H - 0.5 - h);
    return [x, y, w, h];
  }
  function showContacts(key, block) {
    var g = contactData && contactData.grasps && contactData.grasps[key];
    if (!g || !block) { if (contactFigure) contactFigure.hidden = true; return; }
    var W = contactData.width, H = contactData.height;
    if (!contactFigure) {
      contactFigure = document.createElement('figure');
      contactFigure.className = 'picture contacts-2d';
      contactFigure.id = 'contacts-2d';
      var stage = document.createElement('div');
      stage.className = 'contacts-stage';
      stage.appendChild(svgEl('svg', { preserveAspectRatio: 'xMidYMid slice' }));
      contactFigure.appendChild(stage);
      contactFigure.appendChild(document.createElement('figcaption'));
    }
    var svg = contactFigure.querySelector('svg');
    svg.textContent = '';
    var box = zoom(g, W, H);
    svg.setAttribute('viewBox', box.join(' '));
    var image = svgEl('image', { x: -0.5, y: -0.5, width: W, height: H, preserveAspectRatio: 'none' });
    image.setAttribute('href', document.getElementById('img-left').getAttribute('src'));
    svg.appendChild(image);
    var r = box[2] / 60;  // marker size relative to the zoomed view
    var defs = svgEl('defs', {});
    var marker = svgEl('marker', { id: 'contact-arrow', viewBox: '0 0 10 10', refX: 8, refY: 5,
                                   markerWidth: 4, markerHeight: 4, orient: 'auto-start-reverse' });
    marker.appendChild(svgEl('path', { d: 'M 0 0 L 10 5 L 0 10 z', fill: '#fff', stroke: '#000', 'stroke-opacity': 0.6 }));
    defs.appendChild(marker);
    svg.appendChild(defs);
    g.contacts.forEach(function (c, i) {
      // A dark halo under a white arrow: visible on light and dark surfaces.
      svg.appendChild(svgEl('line', { x1: c.u, y1: c.v, x2: c.nu, y2: c.nv, stroke: '#000',
                                      'stroke-opacity': 0.6, 'stroke-width': r / 1.2 }));
      svg.appendChild(svgEl('line', { x1: c.u, y1: c.v, x2: c.nu, y2: c.nv, stroke: '#fff',
                                      'stroke-width': r / 2.5, 'marker-end': 'url(#contact-arrow)',
                                      'class': 'contact-normal' }));
    });
    g.contacts.forEach(function (c, i) {
      svg.appendChild(svgEl('circle', { cx: c.u, cy: c.v, r: r, fill: g.colour, stroke: '#fff',
                                        'stroke-width': r / 3, 'class': 'contact', 'data-contact': i }));
    });
    var cap = contactFigure.querySelector('figcaption');
    cap.textContent = '';
    var b = document.createElement('b');
    b.textContent = 'Grasp ' + g.id + ' (' + g.type + ') in the left image';
    cap.appendChild(b);
    cap.appendChild(document.createTextNode('. ' + g.contacts.length + ' contact(s), fingers ' +
      g.contacts.map(function (c) { return c.finger; }).join(', ') +
      '; arrows: 2 cm along each push direction' + (g.reachable ? '' : '; unreachable') +
      '. Zoomed to ' + Math.round(box[2]) + ' × ' + Math.round(box[3]) + ' px of the image.'));
    contactFigure.setAttribute('data-key', key);
    block.insertBefore(contactFigure, block.firstChild);
    contactFigure.hidden = false;
  }

  function select(key) {
    rows.forEach(function (r) {
      var on = r.getAttribute('data-row-key') === key;
      r.classList.toggle('selected', on);
      r.setAttribute('aria-selected', on ? 'true' : 'false');
    });
    var found = null;
    blocks.forEach(function (b) {
      var on = b.getAttribute('data-key') === key;
      b.hidden = !on;
      if (on) found = b;
    });
    showContacts(key, found);
    if (none) none.hidden = found !== null;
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
