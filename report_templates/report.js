// SPDX-License-Identifier: MIT
// Layer viewer for scene pages: one layer visible at a time; buttons, arrow keys, or the URL
// hash (#layer-<id>) select it. Works from file:// with no network and no libraries.
(function () {
  'use strict';
  document.documentElement.classList.remove('no-js');
  var buttons = Array.prototype.slice.call(document.querySelectorAll('[data-layer]'));
  if (buttons.length === 0) return;
  function show(id, remember) {
    buttons.forEach(function (b) {
      var on = b.getAttribute('data-layer') === id;
      b.setAttribute('aria-pressed', on ? 'true' : 'false');
      var panel = document.getElementById('layer-' + b.getAttribute('data-layer'));
      if (panel) panel.classList.toggle('active', on);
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
  document.addEventListener('keydown', function (e) {
    if (e.target && (e.target.tagName === 'INPUT' || e.target.tagName === 'TEXTAREA')) return;
    var i = current();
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
