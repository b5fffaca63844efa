// The page of a tacnav batch (index.html): every run, sortable by any column, filtered by strategy,
// outcome and reason. Its data is the JSON of #tacnav-data (reasoner/run/viewer.py); no network.
(function () {
  'use strict';
  var D = JSON.parse(document.getElementById('tacnav-data').textContent);
  var runs = D.runs || [];
  var body = document.querySelector('#runs tbody');
  var heads = Array.prototype.slice.call(document.querySelectorAll('#runs th'));
  var selects = Array.prototype.slice.call(document.querySelectorAll('#filters select'));
  var text = document.getElementById('f-text');
  var sort = { key: 'run_id', dir: 1, num: false };
  document.getElementById('title').textContent = D.title || 'tacnav batch';

  function naturalKey(s) {
    return String(s).split(/(\d+)/).map(function (p, i) { return i % 2 ? Number(p) : p; });
  }
  function compare(a, b) {
    var x = a[sort.key], y = b[sort.key];
    if (x === null || x === undefined) { x = sort.num ? -Infinity : ''; }
    if (y === null || y === undefined) { y = sort.num ? -Infinity : ''; }
    if (sort.num) { return sort.dir * (Number(x) - Number(y)); }
    var kx = naturalKey(x), ky = naturalKey(y);
    for (var i = 0; i < Math.max(kx.length, ky.length); i++) {
      var p = kx[i], q = ky[i];
      if (p === undefined) { return -sort.dir; }
      if (q === undefined) { return sort.dir; }
      if (p < q) { return -sort.dir; }
      if (p > q) { return sort.dir; }
    }
    return 0;
  }
  selects.forEach(function (sel) {
    var values = {};
    runs.forEach(function (r) { values[r[sel.dataset.key]] = true; });
    Object.keys(values).sort().forEach(function (v) {
      var o = document.createElement('option');
      o.value = v; o.textContent = v;
      sel.appendChild(o);
    });
    sel.addEventListener('change', draw);
  });
  text.addEventListener('input', draw);
  heads.forEach(function (th) {
    th.addEventListener('click', function () {
      if (sort.key === th.dataset.key) { sort.dir = -sort.dir; } else { sort.key = th.dataset.key; sort.dir = 1; }
      sort.num = !!th.dataset.num;
      draw();
    });
  });
  function cell(tr, value, cls) {
    var td = document.createElement('td');
    if (cls) { td.className = cls; }
    td.textContent = value === null || value === undefined ? '' : String(value);
    tr.appendChild(td);
    return td;
  }
  function draw() {
    var shown = runs.filter(function (r) {
      return selects.every(function (sel) { return !sel.value || String(r[sel.dataset.key]) === sel.value; }) &&
        (!text.value || r.run_id.indexOf(text.value) >= 0);
    });
    shown.sort(compare);
    body.innerHTML = '';
    shown.forEach(function (r) {
      var tr = document.createElement('tr');
      tr.className = r.outcome;
      tr.dataset.run = r.run_id;
      cell(tr, r.run_id); cell(tr, r.family); cell(tr, r.strategy); cell(tr, r.seed, 'num');
      cell(tr, r.outcome, 'outcome'); cell(tr, r.reason);
      cell(tr, r.sim_time === null || r.sim_time === undefined ? '' : Number(r.sim_time).toFixed(1), 'num');
      cell(tr, r.distance === null || r.distance === undefined ? '' : Number(r.distance).toFixed(1), 'num');
      var td = cell(tr, '');
      if (r.link) {
        var a = document.createElement('a');
        a.href = r.link; a.textContent = 'run.html';
        td.appendChild(a);
      }
      body.appendChild(tr);
    });
    heads.forEach(function (th) {
      th.className = th.dataset.key === sort.key ? (sort.dir > 0 ? 'asc' : 'desc') : '';
    });
    document.getElementById('shown').textContent = '(' + shown.length + ' of ' + runs.length + ')';
  }
  draw();
})();
