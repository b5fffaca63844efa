// The page of a tacnav run (run.html): the map, the robot at the selected time, the trace, the steps.
// Its data is the JSON of the script element #tacnav-data (reasoner/run/viewer.py); with data.live it
// also follows the run through server-sent events (reasoner/run/live.py). No network otherwise.
(function () {
  'use strict';
  var SVGNS = 'http://www.w3.org/2000/svg';
  var EPS = 1e-6;
  var D = JSON.parse(document.getElementById('tacnav-data').textContent);

  var run = {
    ready: false, traj: [], samples: [], plans: [], failures: [], obstacles: [], steps: [],
    nodes: new Map(), end: 0, events: 0, result: null
  };
  var state = { t: 0, playing: false, speed: 5, selected: null, lastFrame: null, follow: true };
  var el = {
    title: document.getElementById('title'), outcome: document.getElementById('outcome'),
    live: document.getElementById('live-status'), play: document.getElementById('play'),
    speed: document.getElementById('speed'), time: document.getElementById('time'),
    clock: document.getElementById('clock'), svg: document.getElementById('map'),
    pose: document.getElementById('pose'), legend: document.getElementById('legend'),
    trace: document.getElementById('trace'), steps: document.getElementById('steps'),
    marks: document.getElementById('marks')
  };
  var layers = {};
  var colours = {};
  var nodeEls = new Map();   // trace node id -> {row, kids}
  var stepEls = [];
  var trajPoints = [];       // "x,y" per pose
  var dirty = true;

  function svg(tag, attrs, parent) {
    var e = document.createElementNS(SVGNS, tag);
    for (var k in attrs) { e.setAttribute(k, attrs[k]); }
    if (parent) { parent.appendChild(e); }
    return e;
  }
  function fmt(v, d) { return Number(v).toFixed(d === undefined ? 1 : d); }

  // -- the map, drawn once -------------------------------------------------------------
  function setup(data) {
    colours = data.colours || {};
    el.title.textContent = data.title || 'tacnav run';
    document.title = data.title || 'tacnav run';
    var m = data.map || { nodes: [], arcs: [], walls: [] };
    var x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    m.nodes.concat(m.walls.map(function (w) { return { rect: w }; })).forEach(function (n) {
      x0 = Math.min(x0, n.rect[0]); y0 = Math.min(y0, n.rect[1]);
      x1 = Math.max(x1, n.rect[2]); y1 = Math.max(y1, n.rect[3]);
    });
    if (!isFinite(x0)) { x0 = 0; y0 = 0; x1 = 10; y1 = 10; }
    var pad = 1.0;
    el.svg.innerHTML = '';
    layers.home = [x0 - pad, -(y1 + pad), (x1 - x0) + 2 * pad, (y1 - y0) + 2 * pad];
    el.svg.setAttribute('viewBox', layers.home.join(' '));
    el.svg.setAttribute('preserveAspectRatio', 'xMidYMid meet');
    var world = svg('g', { id: 'world', transform: 'scale(1,-1)' }, el.svg);
    layers.world = world;
    var nodeFill = colours.nodes || {};
    var gNodes = svg('g', { id: 'nodes' }, world);
    m.nodes.forEach(function (n) {
      var r = n.rect;
      var e = svg('rect', { x: r[0], y: r[1], width: r[2] - r[0], height: r[3] - r[1], fill: nodeFill[n.type] || '#eee',
        stroke: '#9a9a9a', 'stroke-width': 0.05, 'data-node': n.id }, gNodes);
      svg('title', {}, e).textContent = n.id + ' (' + n.type + ')';
    });
    var gWalls = svg('g', { id: 'walls', fill: colours.wall || '#3c3c3c' }, world);
    m.walls.forEach(function (w) { svg('rect', { x: w[0], y: w[1], width: w[2] - w[0], height: w[3] - w[1] }, gWalls); });
    var gDoors = svg('g', { id: 'doors', stroke: colours.door || '#a0522d', 'stroke-width': 0.25 }, world);
    m.arcs.forEach(function (a) {
      if (a.type === 'door') { svg('line', { x1: a.passage[0], y1: a.passage[1], x2: a.passage[2], y2: a.passage[3] }, gDoors); }
    });
    var gLabels = svg('g', { id: 'labels', 'font-size': 0.55, fill: '#303030', 'text-anchor': 'middle' }, el.svg);
    m.nodes.forEach(function (n) {
      var r = n.rect, w = r[2] - r[0], h = r[3] - r[1];
      if (n.id.length * 0.33 > Math.max(w, h) * 1.3) { return; }
      var t = svg('text', { x: (r[0] + r[2]) / 2, y: -(r[1] + 0.8 * h), 'paint-order': 'stroke', stroke: 'white',
        'stroke-width': 0.08, opacity: 0.8 }, gLabels);
      if (h > 1.5 * w) { t.setAttribute('x', r[0] + 0.25 * w); t.setAttribute('y', -(r[1] + r[3]) / 2);
        t.setAttribute('transform', 'rotate(-90 ' + (r[0] + 0.25 * w) + ' ' + (-(r[1] + r[3]) / 2) + ')'); }
      t.textContent = n.id;
    });
    layers.nodes = new Map(m.nodes.map(function (n) { return [n.id, n]; }));
    layers.arcs = new Map();
    m.arcs.forEach(function (a) { layers.arcs.set(a.a + '|' + a.b, a); layers.arcs.set(a.b + '|' + a.a, a); });
    layers.obstacles = svg('g', { id: 'obstacles' }, world);
    layers.plans = svg('g', { id: 'plans', fill: 'none', 'stroke-width': 0.12 }, world);
    layers.trajAll = svg('polyline', { id: 'traj-all', fill: 'none', stroke: '#9aa7c7', 'stroke-width': 0.08,
      'stroke-opacity': 0.6 }, world);
    layers.trajPast = svg('polyline', { id: 'traj-past', fill: 'none', stroke: colours.robot || '#1f4fd6',
      'stroke-width': 0.12, 'stroke-linejoin': 'round' }, world);
    layers.failures = svg('g', { id: 'failures' }, world);
    layers.people = svg('g', { id: 'people', fill: colours.people || '#e377c2' }, world);
    layers.sonar = svg('g', { id: 'sonar', stroke: '#2ca02c', 'stroke-width': 0.04, 'stroke-opacity': 0.8 }, world);
    var rr = Math.max(data.robot_radius || 0.25, 0.3);
    layers.robot = svg('circle', { id: 'robot', cx: 0, cy: 0, r: rr, fill: colours.robot || '#1f4fd6',
      stroke: 'black', 'stroke-width': 0.04 }, world);
    layers.heading = svg('line', { id: 'heading', stroke: 'black', 'stroke-width': 0.08 }, world);
    layers.robotRadius = rr;
    run.static = data;
    legend();
    run.ready = true;
  }

  // zoom (the wheel, about the pointer), pan (drag), back to the whole map (double-click)
  function view() { return el.svg.getAttribute('viewBox').split(' ').map(Number); }
  function toWorld(ev) {
    var p = new DOMPoint(ev.clientX, ev.clientY).matrixTransform(el.svg.getScreenCTM().inverse());
    return [p.x, p.y];
  }
  el.svg.addEventListener('wheel', function (ev) {
    if (!layers.home) { return; }
    ev.preventDefault();
    var v = view(), at = toWorld(ev), k = Math.pow(1.0015, ev.deltaY);
    var w = Math.min(Math.max(v[2] * k, layers.home[2] / 50), layers.home[2] * 2);
    k = w / v[2];
    el.svg.setAttribute('viewBox', [at[0] - (at[0] - v[0]) * k, at[1] - (at[1] - v[1]) * k, v[2] * k, v[3] * k].join(' '));
  }, { passive: false });
  var drag = null;
  el.svg.addEventListener('pointerdown', function (ev) { drag = toWorld(ev); el.svg.setPointerCapture(ev.pointerId); });
  el.svg.addEventListener('pointermove', function (ev) {
    if (!drag) { return; }
    var v = view(), at = toWorld(ev);
    el.svg.setAttribute('viewBox', [v[0] - (at[0] - drag[0]), v[1] - (at[1] - drag[1]), v[2], v[3]].join(' '));
  });
  el.svg.addEventListener('pointerup', function () { drag = null; });
  el.svg.addEventListener('dblclick', function () { if (layers.home) { el.svg.setAttribute('viewBox', layers.home.join(' ')); } });

  function legend() {
    var items = [];
    var nodeFill = colours.nodes || {};
    Object.keys(nodeFill).forEach(function (k) { items.push([nodeFill[k], k.replace('_', ' ')]); });
    items.push([colours.wall, 'wall'], [colours.door, 'door'], [colours.obstacle, 'obstacle'],
      [colours.robot, 'robot'], [colours.people, 'people'], ['#2ca02c', 'sonar reading']);
    el.legend.innerHTML = '';
    items.forEach(function (it) {
      var s = document.createElement('span');
      var i = document.createElement('i');
      i.style.background = it[0];
      s.appendChild(i);
      s.appendChild(document.createTextNode(it[1]));
      el.legend.appendChild(s);
    });
    var hint = document.createElement('span');
    hint.className = 'hint';
    hint.textContent = 'map: wheel to zoom, drag to move, double-click for the whole map';
    el.legend.appendChild(hint);
  }

  // -- what happened ---------------------------------------------------------------------
  function addTraj(rows) {
    rows.forEach(function (p) { run.traj.push(p); trajPoints.push(p[1] + ',' + p[2]); });
    if (layers.trajAll) { layers.trajAll.setAttribute('points', trajPoints.join(' ')); }
    if (run.traj.length) { run.end = Math.max(run.end, run.traj[run.traj.length - 1][0]); }
  }
  function addSample(s) { run.samples.push(s); run.end = Math.max(run.end, s[0]); }
  function planPoints(path) {
    var pts = [];
    for (var i = 0; i < path.length; i++) {
      var n = layers.nodes.get(path[i]);
      if (!n) { continue; }
      if (i > 0) {
        var a = layers.arcs.get(path[i - 1] + '|' + path[i]);
        if (a) { pts.push([(a.passage[0] + a.passage[2]) / 2, (a.passage[1] + a.passage[3]) / 2]); }
      }
      pts.push([(n.rect[0] + n.rect[2]) / 2, (n.rect[1] + n.rect[3]) / 2]);
    }
    return pts;
  }
  function addPlan(p) {
    var i = run.plans.length;
    var pal = colours.plans || ['#d62728'];
    var shift = [0.3, -0.3, 0.6, -0.6, 0.0, 0.9, -0.9][i % 7];
    var pts = planPoints(p.path).map(function (q) { return (q[0] + shift) + ',' + (q[1] + shift); });
    var e = svg('polyline', { points: pts.join(' '), stroke: pal[i % pal.length], 'stroke-dasharray': '0.5 0.25',
      'class': 'plan', 'data-at': p.at }, layers.plans);
    svg('title', {}, e).textContent = 'plan ' + (i + 1) + ' at ' + fmt(p.at) + ' s: ' + p.path.join(' \u2192 ');
    run.plans.push({ at: p.at, path: p.path, el: e });
  }
  function addFailure(f) {
    var c = (colours.failures || {})[f.kind] || (colours.failures || {}).other || '#e41a1c';
    var g = svg('g', { 'class': 'failure', 'data-at': f.at, transform: 'translate(' + f.x + ',' + f.y + ')' }, layers.failures);
    svg('path', { d: 'M-0.45,-0.45L0.45,0.45M-0.45,0.45L0.45,-0.45', stroke: 'black', 'stroke-width': 0.32 }, g);
    svg('path', { d: 'M-0.45,-0.45L0.45,0.45M-0.45,0.45L0.45,-0.45', stroke: c, 'stroke-width': 0.2 }, g);
    svg('title', {}, g).textContent = f.kind + (f.arc && f.arc.length ? '(' + f.arc.join(', ') + ')' : '') + ' at ' + fmt(f.at) + ' s';
    run.failures.push({ at: f.at, kind: f.kind, el: g });
  }
  function addObstacle(o) {
    var r = o.rect;
    var low = o.height !== null && o.height !== undefined && o.height < 0.3;
    var e = svg('rect', { x: r[0], y: r[1], width: r[2] - r[0], height: r[3] - r[1], 'data-at': o.at,
      fill: low ? 'white' : (colours.obstacle || '#111'), stroke: colours.obstacle || '#111', 'stroke-width': 0.05,
      'stroke-dasharray': low ? '0.15 0.1' : 'none' }, layers.obstacles);
    svg('title', {}, e).textContent = (low ? 'low obstacle (under the sonar)' : 'obstacle') + ' from ' + fmt(o.at) + ' s';
    run.obstacles.push({ at: o.at, el: e });
  }
  function addStep(t, text) {
    var li = document.createElement('li');
    var st = document.createElement('span');
    st.className = 'st';
    st.textContent = fmt(t) + ' s';
    li.appendChild(st);
    li.appendChild(document.createTextNode(text));
    li.dataset.t = t;
    li.addEventListener('click', function () { select(null); setTime(t); });
    el.steps.appendChild(li);
    stepEls.push({ t: t, el: li });
    run.steps.push([t, text]);
    run.end = Math.max(run.end, t);
  }
  function label(n) { return n.args ? n.name + '(' + n.args + ')' : n.name; }
  function addNode(n) {
    // n: {id, parent, label|name+args, outcome, reason, s0, s1}; s1 null while it runs
    var prev = run.lastId || 0;
    run.lastId = Math.max(prev, n.id);
    run.nodes.set(n.id, n);
    var parent = nodeEls.get(n.parent);
    var holder = parent ? parent.kids : el.trace;
    if (n.id - prev > 1 && prev > 0) {
      var gap = document.createElement('div');
      gap.className = 'elided';
      gap.textContent = '\u2026 ' + (n.id - prev - 1) + ' tactic applications elided \u2026';
      holder.appendChild(gap);
    }
    var row = document.createElement('div');
    row.className = 'tn pending';
    row.dataset.id = n.id;
    row.dataset.s0 = n.s0;
    row.addEventListener('click', function (ev) { ev.stopPropagation(); select(n.id); setTime(n.s0); });
    var kids = document.createElement('div');
    kids.className = 'kids';
    holder.appendChild(row);
    holder.appendChild(kids);
    nodeEls.set(n.id, { row: row, kids: kids });
    nodeText(n);
  }
  function nodeText(n) {
    var row = nodeEls.get(n.id).row;
    var text = (n.label || label(n));
    var times = ' [' + fmt(n.s0) + '\u2013' + (n.s1 === null || n.s1 === undefined ? '\u2026' : fmt(n.s1)) + ' s]';
    row.textContent = '';
    row.appendChild(document.createTextNode(text + ': ' + (n.outcome || 'running')));
    if (n.reason && n.outcome !== 'success') {
      var w = document.createElement('span');
      w.className = 'why';
      w.textContent = ' (' + n.reason + ')';
      row.appendChild(w);
    }
    row.appendChild(document.createTextNode(times));
    row.title = text;
  }
  function resetTrace() {
    run.nodes.clear();
    nodeEls.clear();
    run.lastId = 0;
    el.trace.innerHTML = '';
  }
  function closeNode(c) {
    var n = run.nodes.get(c.id);
    if (!n) { return; }
    n.outcome = c.outcome; n.reason = c.reason; n.s1 = c.s1;
    if (c.args) { n.args = c.args; n.label = null; }
    nodeText(n);
  }

  function load(data) {
    setup(data);
    addTraj(data.traj || []);
    (data.samples || []).forEach(addSample);
    (data.plans || []).forEach(addPlan);
    (data.failures || []).forEach(addFailure);
    (data.obstacles || []).forEach(addObstacle);
    (data.trace || []).forEach(addNode);
    (data.steps || []).forEach(function (s) { addStep(s[0], s[1]); });
    if (data.t_end) { run.end = Math.max(run.end, data.t_end); }
    if (data.result && data.result.outcome) { showResult(data.result); }
  }
  function showResult(r) {
    run.result = r;
    if (!r.outcome) { return; }
    el.outcome.textContent = r.outcome + (r.reason ? ': ' + r.reason : '');
    el.outcome.className = 'badge ' + r.outcome;
  }

  // -- the selected time -----------------------------------------------------------------
  function lastAtOrBefore(list, t, key) {
    var lo = 0, hi = list.length - 1, best = -1;
    while (lo <= hi) {
      var mid = (lo + hi) >> 1;
      if (key(list[mid]) <= t + EPS) { best = mid; lo = mid + 1; } else { hi = mid - 1; }
    }
    return best;
  }
  function poseAt(t) {
    var i = lastAtOrBefore(run.traj, t, function (p) { return p[0]; });
    return i < 0 ? (run.traj.length ? run.traj[0] : null) : run.traj[i];
  }
  function nodeAt(x, y) {
    var best = null, area = Infinity;
    layers.nodes.forEach(function (n) {
      var r = n.rect;
      if (x >= r[0] && x <= r[2] && y >= r[1] && y <= r[3]) {
        var a = (r[2] - r[0]) * (r[3] - r[1]);
        if (a < area) { area = a; best = n.id; }
      }
    });
    return best;
  }

  // the plans (triangles) and the failures (crosses) under the slider, where they happened in time
  function marks() {
    state.marksEnd = run.end;
    state.marksCount = run.plans.length + run.failures.length;
    el.marks.innerHTML = '';
    var span = run.end > 0 ? run.end : 1;
    function mark(at, text, colour, title) {
      var m = document.createElement('span');
      m.textContent = text;
      m.style.color = colour;
      m.style.left = (100 * at / span) + '%';
      m.title = title;
      m.addEventListener('click', function () { select(null); setTime(at); });
      el.marks.appendChild(m);
    }
    run.plans.forEach(function (p, i) {
      mark(p.at, '\u25b2', p.el.getAttribute('stroke'), 'plan ' + (i + 1) + ' at ' + fmt(p.at) + ' s');
    });
    run.failures.forEach(function (f) {
      var c = (colours.failures || {})[f.kind] || (colours.failures || {}).other || '#e41a1c';
      mark(f.at, '\u2715', c, f.kind + ' at ' + fmt(f.at) + ' s');
    });
  }

  function render() {
    dirty = false;
    if (!run.ready) { return; }
    var t = state.t;
    el.time.max = fmt(run.end);
    if (state.marksEnd !== run.end || state.marksCount !== run.plans.length + run.failures.length) { marks(); }
    if (Math.abs(Number(el.time.value) - t) > EPS) { el.time.value = fmt(t); }
    el.clock.textContent = 't = ' + fmt(t) + ' s';
    var i = lastAtOrBefore(run.traj, t, function (p) { return p[0]; });
    var upto = i < 0 ? 0 : i + 1;
    layers.trajPast.setAttribute('points', trajPoints.slice(0, upto).join(' '));
    var p = poseAt(t);
    if (p) {
      var rr = layers.robotRadius;
      layers.robot.setAttribute('cx', p[1]);
      layers.robot.setAttribute('cy', p[2]);
      layers.heading.setAttribute('x1', p[1] + rr * Math.cos(p[3]));
      layers.heading.setAttribute('y1', p[2] + rr * Math.sin(p[3]));
      layers.heading.setAttribute('x2', p[1] + 2.2 * rr * Math.cos(p[3]));
      layers.heading.setAttribute('y2', p[2] + 2.2 * rr * Math.sin(p[3]));
    }
    // the last sample: sonar and people
    var si = lastAtOrBefore(run.samples, t, function (s) { return s[0]; });
    layers.sonar.innerHTML = '';
    layers.people.innerHTML = '';
    var sonarText = '';
    if (si >= 0) {
      var s = run.samples[si];
      var geo = (run.static && run.static.sonar) || {};
      var angles = geo.angles || [];
      var rim = geo.rim || 0.25;
      var maxr = geo.max_range || 5;
      var near = Infinity;
      s[4].forEach(function (r, k) {
        var a = s[3] + (angles[k] || 0);
        var hit = r < maxr - 1e-6;
        near = Math.min(near, r);
        svg('line', { x1: s[1] + rim * Math.cos(a), y1: s[2] + rim * Math.sin(a),
          x2: s[1] + (rim + r) * Math.cos(a), y2: s[2] + (rim + r) * Math.sin(a),
          'stroke-opacity': hit ? 0.9 : 0.25, 'class': 'ray' }, layers.sonar);
        if (hit) { svg('circle', { cx: s[1] + (rim + r) * Math.cos(a), cy: s[2] + (rim + r) * Math.sin(a), r: 0.09,
          fill: '#2ca02c', stroke: 'none' }, layers.sonar); }
      });
      var pr = (run.static && run.static.person_radius) || 0.2;
      for (var k = 0; k + 1 < s[5].length; k += 2) {
        svg('circle', { cx: s[5][k], cy: s[5][k + 1], r: pr, 'class': 'person' }, layers.people);
      }
      sonarText = '; sonar at ' + fmt(s[0]) + ' s: nearest echo ' + (isFinite(near) ? fmt(near, 2) + ' m' : '-') +
        '; ' + (s[5].length / 2) + ' people';
    }
    run.plans.forEach(function (pl, j) {
      var shown = pl.at <= t + EPS;
      var latest = shown && (j === run.plans.length - 1 || run.plans[j + 1].at > t + EPS);
      pl.el.setAttribute('visibility', shown ? 'visible' : 'hidden');
      pl.el.setAttribute('stroke-opacity', latest ? 1.0 : 0.35);
    });
    run.failures.forEach(function (f) { f.el.setAttribute('visibility', f.at <= t + EPS ? 'visible' : 'hidden'); });
    run.obstacles.forEach(function (o) { o.el.setAttribute('visibility', o.at <= t + EPS ? 'visible' : 'hidden'); });
    if (p) {
      el.pose.textContent = 'robot at (' + fmt(p[1], 2) + ', ' + fmt(p[2], 2) + ') m, heading ' +
        fmt(p[3] * 180 / Math.PI, 0) + '\u00b0, in ' + (nodeAt(p[1], p[2]) || '?') + sonarText;
    }
    // the trace: each node's outcome at t; while playing, the newest running node is kept in sight
    var newest = null;
    run.nodes.forEach(function (n, id) {
      var row = nodeEls.get(id).row;
      var done = n.s1 !== null && n.s1 !== undefined && n.outcome && n.outcome !== 'running' && t + EPS >= n.s1;
      var cls = done ? n.outcome : (t + EPS >= n.s0 ? 'running' : 'pending');
      if (cls === 'running') { newest = id; }
      var want = 'tn ' + cls + (state.selected === id ? ' selected' : '');
      if (row.className !== want) { row.className = want; }
    });
    if (state.playing && newest !== null && newest !== state.shownNode) {
      state.shownNode = newest;
      keepInSight(el.trace.parentNode, nodeEls.get(newest).row);
    }
    // the steps: those after t faded, the last one at or before t marked
    var cur = lastAtOrBefore(stepEls, t, function (s) { return s.t; });
    stepEls.forEach(function (s, j) {
      var want = j === cur ? 'current' : (s.t > t + EPS ? 'future' : '');
      if (s.el.className !== want) { s.el.className = want; }
    });
    if (cur >= 0 && cur !== state.shownStep) {
      state.shownStep = cur;
      keepInSight(el.steps.parentNode, stepEls[cur].el);
    }
  }
  function keepInSight(box, item) {
    var top = item.getBoundingClientRect().top - box.getBoundingClientRect().top + box.scrollTop;
    if (top < box.scrollTop || top + item.offsetHeight > box.scrollTop + box.clientHeight) {
      box.scrollTop = top - box.clientHeight / 2;
    }
  }
  function schedule() {
    if (!dirty) { dirty = true; window.requestAnimationFrame(function () { if (dirty) { render(); } }); }
  }
  function setTime(t) {
    state.t = Math.max(0, Math.min(Number(t), run.end));
    schedule();
  }
  function select(id) { state.selected = id; schedule(); }

  // -- play / pause -----------------------------------------------------------------------
  function setPlaying(on) {
    state.playing = on;
    el.play.innerHTML = on ? '&#10074;&#10074; pause' : '&#9654; play';
    state.lastFrame = null;
    if (on) {
      if (!D.live && state.t >= run.end - EPS) { state.t = 0; }
      window.requestAnimationFrame(tick);
    }
  }
  function tick(now) {
    if (!state.playing) { return; }
    if (state.lastFrame !== null) {
      var next = state.t + (now - state.lastFrame) / 1000 * state.speed;
      if (next >= run.end) {
        next = run.end;
        if (!D.live || run.result) { state.t = next; render(); setPlaying(false); return; }
      }
      state.t = next;
      render();
    }
    state.lastFrame = now;
    window.requestAnimationFrame(tick);
  }

  el.play.addEventListener('click', function () { setPlaying(!state.playing); });
  el.speed.addEventListener('change', function () { state.speed = Number(el.speed.value); });
  el.time.addEventListener('input', function () { setTime(Number(el.time.value)); });
  document.addEventListener('keydown', function (ev) {
    if (ev.key === ' ' && ev.target === document.body) { ev.preventDefault(); setPlaying(!state.playing); }
  });
  state.speed = Number(el.speed.value);

  // -- a live run ---------------------------------------------------------------------------
  function apply(ev) {
    run.events += 1;
    switch (ev.k) {
      case 'init': if (!run.ready) { setup(ev.data); } break;
      case 'traj': addTraj(ev.rows); break;
      case 'sample': addSample(ev.s); break;
      case 'plan': addPlan(ev); break;
      case 'failure': addFailure(ev.f); break;
      case 'obstacle': addObstacle(ev.o); break;
      case 'step': addStep(ev.t, ev.text); break;
      case 'open':
        if (ev.n.id <= (run.lastId || 0)) { resetTrace(); }  // the trace started again (a new run in the session)
        addNode({ id: ev.n.id, parent: ev.n.parent, name: ev.n.name, args: ev.n.args, outcome: 'running',
        reason: '', s0: ev.n.s0, s1: null }); break;
      case 'close': closeNode(ev.n); break;
      case 'trace_cut':
        var cut = document.createElement('div');
        cut.className = 'elided';
        cut.textContent = '\u2026 the live view shows the first ' + ev.after +
          ' tactic applications; run.html has the trace as the run kept it \u2026';
        el.trace.appendChild(cut);
        break;
      case 'end': showResult(ev.result || {}); break;
      default: break;
    }
    schedule();
  }
  function follow(live) {
    var es = new EventSource(live.events);
    el.live.textContent = 'live: connecting';
    es.onopen = function () { el.live.textContent = 'live'; };
    es.onmessage = function (m) {
      var ev = JSON.parse(m.data);
      if (!run.ready && ev.k !== 'init') { return; }
      apply(ev);
      if (ev.k === 'end') { es.close(); el.live.textContent = 'live: the run ended'; }
    };
    es.onerror = function () {
      if (run.result) { es.close(); return; }
      el.live.textContent = 'live: reconnecting';
    };
  }

  // for tests and the curious: the page's state, read-only by convention
  window.tacnavView = {
    run: run, state: state, setTime: setTime, render: render,
    poseAt: poseAt, latest: function () { return run.end; }
  };

  if (D.map) { load(D); }
  render();
  if (D.live) { follow(D.live); setPlaying(true); }
})();
