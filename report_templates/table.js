// SPDX-License-Identifier: MIT
// Sortable, filterable tables for the report pages (the suite's scene table, a scene's grasp
// table). Markup:
//   <table data-table="ID"> with <th data-sort="text|num"> headers (click sorts, click again
//   reverses); rows in <tbody>; a cell's sort key is its data-key attribute or its text.
//   <input data-filter-table="ID" data-filter-text>: rows whose text contains it (any case).
//   <select data-filter-table="ID" data-filter-column="N">: rows whose column N equals it
//   ("" = all).
//   <span data-count-table="ID">: how many rows are shown.
// Rows are hidden with the `hidden` attribute; nothing is inserted as HTML (textContent only).
// Works from file:// with no network and no libraries.
(function () {
  'use strict';
  function cellKey(row, column) {
    var cell = row.cells[column];
    if (!cell) return '';
    var key = cell.getAttribute('data-key');
    return key !== null ? key : cell.textContent.trim();
  }
  Array.prototype.slice.call(document.querySelectorAll('table[data-table]')).forEach(function (table) {
    var id = table.getAttribute('data-table');
    var body = table.tBodies[0];
    if (!body) return;
    var headers = Array.prototype.slice.call(table.querySelectorAll('thead th'));
    var textInputs = Array.prototype.slice.call(
      document.querySelectorAll('[data-filter-table="' + id + '"][data-filter-text]'));
    var selects = Array.prototype.slice.call(
      document.querySelectorAll('select[data-filter-table="' + id + '"][data-filter-column]'));
    var counters = Array.prototype.slice.call(document.querySelectorAll('[data-count-table="' + id + '"]'));

    function applyFilters() {
      var shown = 0;
      var needle = textInputs.map(function (i) { return i.value.trim().toLowerCase(); });
      Array.prototype.slice.call(body.rows).forEach(function (row) {
        var text = row.textContent.toLowerCase();
        var ok = needle.every(function (n) { return n === '' || text.indexOf(n) >= 0; });
        ok = ok && selects.every(function (s) {
          return s.value === '' || cellKey(row, parseInt(s.getAttribute('data-filter-column'), 10)) === s.value;
        });
        row.hidden = !ok;
        if (ok) shown++;
      });
      counters.forEach(function (c) { c.textContent = String(shown); });
    }
    textInputs.forEach(function (i) { i.addEventListener('input', applyFilters); });
    selects.forEach(function (s) { s.addEventListener('change', applyFilters); });

    headers.forEach(function (th, column) {
      var kind = th.getAttribute('data-sort');
      if (!kind) return;
      th.tabIndex = 0;
      th.classList.add('sortable');
      function sort() {
        var ascending = th.getAttribute('aria-sort') !== 'ascending';
        headers.forEach(function (h) { h.removeAttribute('aria-sort'); });
        th.setAttribute('aria-sort', ascending ? 'ascending' : 'descending');
        var rows = Array.prototype.slice.call(body.rows);
        rows.sort(function (a, b) {
          var x = cellKey(a, column), y = cellKey(b, column), d;
          if (kind === 'num') {
            var fx = parseFloat(x), fy = parseFloat(y);
            fx = isNaN(fx) ? -Infinity : fx;
            fy = isNaN(fy) ? -Infinity : fy;
            d = fx - fy;
          } else {
            d = x.localeCompare(y);
          }
          return ascending ? d : -d;
        });
        rows.forEach(function (r) { body.appendChild(r); });  // stable: Array sort is stable
      }
      th.addEventListener('click', sort);
      th.addEventListener('keydown', function (e) {
        if (e.key === 'Enter' || e.key === ' ') { e.preventDefault(); sort(); }
      });
    });
    applyFilters();
  });
})();
