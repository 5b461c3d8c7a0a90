// uavinspect-view's page (tools/viewer/web/viewer.js). Reads the `uavinspect-view/1` document
// embedded in the page (docs/viewer.md) and draws it with three.js (r111, Debian libjs-three):
// the object, the targets (one THREE.Points), each UAV's trajectory, position, Voronoi cell and
// inspection radius at the slider's time, and the completeness and H curves with a cursor.
// Live (`uavinspect run --view`): the embedded document names a Server-Sent-Events stream
// instead; its `init` event is the document without series and cells, each `frame` event
// appends one row (and first inspections, cells, agents' status), `end` brings summary.json.
// window.uavinspectViewer is a small read-only interface for tests (stats(), setTime(), play()).
(function () {
  'use strict';

  const UAV_COLOURS = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#8c564b', '#e377c2', '#17becf',
    '#bcbd22', '#393b79', '#637939', '#8c6d31', '#843c39', '#5254a3', '#ad494a'];
  const NOT_YET = new THREE.Color('#fb6a4a');    // target not inspected yet
  const INSPECTED = new THREE.Color('#41ab5d');  // inspected by the slider's time
  const BACKGROUND = '#f4f5f7';
  const MAX_TRAJECTORY_POINTS = 4000;            // per UAV, for drawing only
  const SPEEDS = [0.25, 0.5, 1, 2, 5, 10, 20, 50];
  const $ = (id) => document.getElementById(id);
  const uavColour = (i) => UAV_COLOURS[i % UAV_COLOURS.length];

  // ----------------------------------------------------------------------------------------
  // The data
  // ----------------------------------------------------------------------------------------

  /** A typed array of the document: {dtype, length, b64} (little-endian bytes, base64). */
  function decode(a) {
    const bin = atob(a.b64);
    const bytes = new Uint8Array(bin.length);
    for (let k = 0; k < bin.length; ++k) bytes[k] = bin.charCodeAt(k);
    const types = { f64: Float64Array, f32: Float32Array, i32: Int32Array, u32: Uint32Array, i8: Int8Array };
    const out = new types[a.dtype](bytes.buffer);
    if (out.length !== a.length) throw new Error('data: typed array of ' + out.length + ' values, expected ' + a.length);
    return out;
  }

  function loadModel(doc) {
    if (doc.format !== 'uavinspect-view/1') throw new Error('data: format ' + doc.format + ', expected uavinspect-view/1');
    const meta = doc.meta;
    const s = doc.series;
    const m = {
      meta: meta,
      n: meta.uav_count,
      t: decode(s.t), completeness: decode(s.completeness), cost: decode(s.H), p: decode(s.p),
      rows: s.rows,
      targetCount: doc.targets.count,
      q: decode(doc.targets.q), time: decode(doc.targets.time), by: decode(doc.targets.by),
      reachable: decode(doc.targets.reachable), centre: decode(doc.targets.centre),
      meshVertices: decode(doc.mesh.vertices), meshTriangles: decode(doc.mesh.triangles),
      frames: doc.cells.frames,
    };
    m.endTime = Math.max(meta.end_time_s, m.t[m.rows - 1]);
    // Inspected targets in the order of their inspection time (for incremental colouring).
    m.order = [];
    for (let l = 0; l < m.targetCount; ++l) if (m.time[l] >= 0) m.order.push(l);
    m.order.sort((a, b) => m.time[a] - m.time[b]);
    return m;
  }

  /** A live run's model from the stream's init event: no rows yet, every target not yet. */
  function liveModel(doc) {
    if (doc.format !== 'uavinspect-view/1') throw new Error('init: format ' + doc.format + ', expected uavinspect-view/1');
    const meta = doc.meta, n = meta.uav_count, cap = 1024;
    return {
      meta: meta, n: n, live: true, rows: 0, cap: cap,
      t: new Float64Array(cap), completeness: new Float64Array(cap), cost: new Float64Array(cap),
      p: new Float32Array(3 * n * cap),
      targetCount: doc.targets.count,
      q: decode(doc.targets.q), time: decode(doc.targets.time), by: decode(doc.targets.by),
      reachable: decode(doc.targets.reachable), centre: decode(doc.targets.centre),
      meshVertices: decode(doc.mesh.vertices), meshTriangles: decode(doc.mesh.triangles),
      frames: [], order: [], endTime: 0, agents: [], rtf: 0, step: 0, missed: null, ended: false,
    };
  }

  function grown(a, size) { const b = new a.constructor(size); b.set(a); return b; }

  /** Appends one frame event of the live stream to the model (docs/viewer.md, "Live frames"). */
  function appendFrame(m, f) {
    if (m.rows === m.cap) {
      m.cap *= 2;
      m.t = grown(m.t, m.cap); m.completeness = grown(m.completeness, m.cap); m.cost = grown(m.cost, m.cap);
      m.p = grown(m.p, 3 * m.n * m.cap);
    }
    const k = m.rows;
    m.t[k] = f.t; m.completeness[k] = f.completeness; m.cost[k] = f.H === null ? NaN : f.H;
    f.p.forEach((x, i) => m.p.set(x, 3 * (k * m.n + i)));
    m.rows = k + 1;
    for (const [l, i, t] of f.inspected) {
      if (m.time[l] >= 0) continue;
      m.time[l] = t; m.by[l] = i; m.order.push(l);  // events come in time order
    }
    if (f.cells) m.frames.push({ t: f.t, row: k, cells: f.cells });
    m.endTime = Math.max(m.endTime, f.t);
    m.agents = f.agents || m.agents; m.rtf = f.rtf || 0; m.step = f.step; m.missed = f.missed;
  }

  /** The largest k with xs[k] <= x (0 when x is before xs[0]); xs increasing. */
  function lastAtOrBefore(xs, x, count) {
    let lo = 0, hi = count - 1;
    if (!(x >= xs[0])) return 0;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (xs[mid] <= x) lo = mid; else hi = mid - 1;
    }
    return lo;
  }

  // ----------------------------------------------------------------------------------------
  // The scene
  // ----------------------------------------------------------------------------------------

  function discTexture(ring) {
    const c = document.createElement('canvas');
    c.width = c.height = 64;
    const g = c.getContext('2d');
    g.beginPath();
    g.arc(32, 32, ring ? 26 : 30, 0, 2 * Math.PI);
    if (ring) {
      g.lineWidth = 9; g.strokeStyle = '#fff'; g.stroke();
    } else {
      g.fillStyle = '#fff'; g.fill();
    }
    return new THREE.CanvasTexture(c);
  }

  function meshObject(m) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(m.meshVertices, 3));
    g.setIndex(new THREE.BufferAttribute(m.meshTriangles, 1));
    // Flat shading from per-face normals with Lambert (per-vertex) lighting: about twice the frame
    // rate of Phong's per-pixel flat shading under a software renderer (SwiftShader).
    const flat = g.toNonIndexed();
    flat.computeVertexNormals();
    const mat = new THREE.MeshLambertMaterial({
      color: 0xaeb3bb, side: THREE.DoubleSide,
      polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
    });
    return new THREE.Mesh(flat, mat);
  }

  function targetObjects(m) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(m.q, 3));
    g.setAttribute('color', new THREE.BufferAttribute(new Float32Array(3 * m.targetCount), 3));
    const size = m.targetCount > 5000 ? 3 : m.targetCount > 1000 ? 4 : 7;
    const points = new THREE.Points(g, new THREE.PointsMaterial({
      size: size, sizeAttenuation: false, vertexColors: THREE.VertexColors, map: discTexture(false), alphaTest: 0.5,
    }));
    const ids = [];
    for (let l = 0; l < m.targetCount; ++l) if (m.reachable[l] === 0) ids.push(l);
    const uq = new Float32Array(3 * ids.length);
    ids.forEach((l, k) => uq.set(m.q.subarray(3 * l, 3 * l + 3), 3 * k));
    const ug = new THREE.BufferGeometry();
    ug.setAttribute('position', new THREE.BufferAttribute(uq, 3));
    const unreachable = new THREE.Points(ug, new THREE.PointsMaterial({
      size: size + 8, sizeAttenuation: false, color: 0x111111, map: discTexture(true), alphaTest: 0.5,
    }));
    return { points: points, unreachable: unreachable, unreachableCount: ids.length };
  }

  /** Row indices drawn for a trajectory: every stride-th row and the last one. */
  function drawnRows(rows) {
    const stride = Math.max(1, Math.ceil(rows / MAX_TRAJECTORY_POINTS));
    const out = [];
    for (let k = 0; k < rows; k += stride) out.push(k);
    if (out[out.length - 1] !== rows - 1) out.push(rows - 1);
    return out;
  }

  function uavObjects(m, diag) {
    const rows = m.live ? [0] : drawnRows(m.rows);
    const capacity = m.live ? MAX_TRAJECTORY_POINTS + 1 : rows.length;  // live: room to grow
    const uavs = [];
    for (let i = 0; i < m.n; ++i) {
      const colour = new THREE.Color(uavColour(i));
      const full = new Float32Array(3 * capacity);
      rows.forEach((k, j) => full.set(m.p.subarray(3 * (k * m.n + i), 3 * (k * m.n + i) + 3), 3 * j));
      const fullGeom = new THREE.BufferGeometry();
      fullGeom.setAttribute('position', new THREE.BufferAttribute(full, 3));
      fullGeom.setDrawRange(0, rows.length);
      const whole = new THREE.Line(fullGeom, new THREE.LineBasicMaterial({ color: colour, transparent: true, opacity: 0.25 }));
      const past = new Float32Array(3 * (capacity + 1));  // + the interpolated current position
      past.set(full);
      const pastGeom = new THREE.BufferGeometry();
      pastGeom.setAttribute('position', new THREE.BufferAttribute(past, 3));
      const sofar = new THREE.Line(pastGeom, new THREE.LineBasicMaterial({ color: colour }));
      const marker = new THREE.Mesh(new THREE.SphereBufferGeometry(0.008 * diag, 20, 14),
        new THREE.MeshLambertMaterial({ color: colour }));
      marker.name = 'uav-' + i;
      const r = m.meta.inspection_distance_m;
      const sphere = new THREE.Group();
      sphere.add(new THREE.Mesh(new THREE.SphereBufferGeometry(r, 32, 18),
        new THREE.MeshBasicMaterial({ color: colour, transparent: true, opacity: 0.08, depthWrite: false })));
      sphere.add(new THREE.LineSegments(new THREE.WireframeGeometry(new THREE.SphereBufferGeometry(r, 16, 8)),
        new THREE.LineBasicMaterial({ color: colour, transparent: true, opacity: 0.25 })));
      const cell = new THREE.LineSegments(new THREE.BufferGeometry(),
        new THREE.LineBasicMaterial({ color: colour, transparent: true, opacity: 0.85 }));
      uavs.push({ whole: whole, sofar: sofar, marker: marker, sphere: sphere, cell: cell });
    }
    return { rows: rows, uavs: uavs };
  }

  /** The edges of a cell ({v: flat vertices, f: faces}) as line-segment positions. */
  function cellEdges(cell) {
    const seen = new Set();
    const out = [];
    for (const face of cell.f) {
      for (let k = 0; k < face.length; ++k) {
        const a = face[k], b = face[(k + 1) % face.length];
        const key = Math.min(a, b) * 100000 + Math.max(a, b);
        if (seen.has(key)) continue;
        seen.add(key);
        for (const v of [a, b]) out.push(cell.v[3 * v], cell.v[3 * v + 1], cell.v[3 * v + 2]);
      }
    }
    return new Float32Array(out);
  }

  function regionBox(lo, hi) {
    const size = new THREE.Vector3(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
    const box = new THREE.LineSegments(new THREE.EdgesGeometry(new THREE.BoxBufferGeometry(size.x, size.y, size.z)),
      new THREE.LineBasicMaterial({ color: 0x9aa0a8 }));
    box.position.set((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
    return box;
  }

  // ----------------------------------------------------------------------------------------
  // Charts (2D canvas): the curve is drawn once per size into a cached image, the cursor per time
  // ----------------------------------------------------------------------------------------

  function Chart(canvas, m, ys, label, format) {
    this.canvas = canvas; this.m = m; this.ys = ys; this.label = label; this.format = format;
    this.base = null;
  }
  Chart.prototype.layout = function () {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(50, this.canvas.clientWidth), h = Math.max(50, this.canvas.clientHeight);
    this.canvas.width = Math.round(w * dpr); this.canvas.height = Math.round(h * dpr);
    this.w = w; this.h = h; this.dpr = dpr;
    this.left = 58; this.right = w - 8; this.top = 16; this.bottom = h - 18;
    let lo = Infinity, hi = -Infinity;
    for (let k = 0; k < this.m.rows; ++k) { const y = this.ys(k); if (y < lo) lo = y; if (y > hi) hi = y; }
    if (this.label.startsWith('completeness')) { lo = 0; hi = 100; }
    if (!isFinite(lo) || !isFinite(hi)) { lo = 0; hi = 1; }  // live: no value yet
    if (!(hi > lo)) { hi = lo + 1; }
    this.lo = lo; this.hi = hi;
    this.base = document.createElement('canvas');
    this.base.width = this.canvas.width; this.base.height = this.canvas.height;
    this.drawBase(this.base.getContext('2d'));
  };
  Chart.prototype.x = function (t) { return this.left + (this.right - this.left) * t / (this.m.endTime || 1); };
  Chart.prototype.y = function (v) { return this.bottom - (this.bottom - this.top) * (v - this.lo) / (this.hi - this.lo); };
  Chart.prototype.drawBase = function (g) {
    g.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    g.fillStyle = '#fff'; g.fillRect(0, 0, this.w, this.h);
    g.strokeStyle = '#ccc'; g.lineWidth = 1;
    g.strokeRect(this.left, this.top, this.right - this.left, this.bottom - this.top);
    g.fillStyle = '#555'; g.font = '11px sans-serif';
    g.fillText(this.label, this.left, 11);
    g.textAlign = 'right';
    g.fillText(this.format(this.hi), this.left - 4, this.top + 8);
    g.fillText(this.format(this.lo), this.left - 4, this.bottom);
    g.textAlign = 'center';
    g.fillText('0', this.left, this.h - 4);
    g.fillText(this.m.endTime.toFixed(1) + ' s', this.right - 18, this.h - 4);
    // The curve, min and max of each pixel column (every row is used; only the drawing is thinned).
    g.strokeStyle = '#3465a4'; g.lineWidth = 1.5; g.beginPath();
    let col = null, lo = 0, hi = 0, started = false;
    const flush = () => {
      if (col === null) return;
      if (!started) { g.moveTo(col, this.y(lo)); started = true; } else g.lineTo(col, this.y(lo));
      g.lineTo(col, this.y(hi));
    };
    for (let k = 0; k < this.m.rows; ++k) {
      const x = Math.round(this.x(this.m.t[k])), v = this.ys(k);
      if (!isFinite(v)) continue;
      if (x !== col) { flush(); col = x; lo = hi = v; } else { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    }
    flush();
    g.stroke();
  };
  Chart.prototype.draw = function (t, k) {
    if (!this.base) this.layout();
    const g = this.canvas.getContext('2d');
    g.setTransform(1, 0, 0, 1, 0, 0);
    g.drawImage(this.base, 0, 0);
    g.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    const x = this.x(t);
    g.strokeStyle = '#d62728'; g.lineWidth = 1;
    g.beginPath(); g.moveTo(x, this.top); g.lineTo(x, this.bottom); g.stroke();
    g.fillStyle = '#d62728';
    if (isFinite(this.ys(k))) { g.beginPath(); g.arc(x, this.y(this.ys(k)), 3, 0, 2 * Math.PI); g.fill(); }
  };
  Chart.prototype.timeAt = function (clientX) {
    const r = this.canvas.getBoundingClientRect();
    return Math.min(this.m.endTime, Math.max(0, (clientX - r.left - this.left) / (this.right - this.left) * this.m.endTime));
  };

  // ----------------------------------------------------------------------------------------
  // The viewer
  // ----------------------------------------------------------------------------------------

  function Viewer(m) {
    this.m = m;
    this.time = 0;
    this.row = 0;
    this.frame = -1;
    this.inspectedShown = 0;   // targets of m.order coloured as inspected
    this.playing = false;
    this.speed = 1;
    this.dirty = true;
    this.renders = 0;
    this.hover = null;
    this.pickedId = -1;
    const lo = m.meta.region.lo, hi = m.meta.region.hi;
    this.diag = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);  // of Q: sizes, clipping
    // The views frame what there is to see: the object and the trajectories (Q can be far larger).
    const content = new THREE.Box3().setFromArray(m.meshVertices)
      .union(new THREE.Box3().setFromArray(m.p.subarray(0, 3 * m.n * m.rows)));
    this.centre = content.getCenter(new THREE.Vector3());
    this.fitDiag = content.getSize(new THREE.Vector3()).length();
    this.follow = !!m.live;    // live: the time follows the newest frame until the user moves it
    this.pending = [];         // live frames not yet applied
    this.drawStride = 1;       // live: every drawStride-th row is a trajectory point
    this.buildScene();
    this.buildUi();
    this.setView('reset');
    this.setTime(m.live ? m.endTime : 0);
  }

  Viewer.prototype.buildScene = function () {
    const m = this.m, view = $('view');
    // No MSAA: under a software renderer (SwiftShader) it halved the frame rate whatever the
    // scene. Instead a still picture is drawn at twice the resolution (supersampled), a moving
    // one (playing, camera dragged) at the screen's.
    this.renderer = new THREE.WebGLRenderer({ antialias: false });
    this.basePixelRatio = window.devicePixelRatio || 1;
    this.renderer.setPixelRatio(this.stillPixelRatio());
    this.renderer.setClearColor(BACKGROUND);
    view.insertBefore(this.renderer.domElement, view.firstChild);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(40, 1, this.diag / 2000, this.diag * 20);
    this.camera.up.set(0, 0, 1);
    this.controls = new THREE.OrbitControls(this.camera, this.renderer.domElement);
    this.controls.screenSpacePanning = true;
    this.controls.addEventListener('change', () => { this.dirty = true; });
    this.controls.addEventListener('start', () => { this.dragging = true; this.updateQuality(); });
    this.controls.addEventListener('end', () => { this.dragging = false; this.updateQuality(); });
    this.scene.add(new THREE.AmbientLight(0xffffff, 0.55));
    const sun = new THREE.DirectionalLight(0xffffff, 0.55);
    sun.position.set(-0.4, -0.7, 1);
    this.scene.add(sun);
    const fill = new THREE.DirectionalLight(0xffffff, 0.25);
    fill.position.set(0.6, 0.8, 0.3);
    this.scene.add(fill);
    this.mesh = meshObject(m);
    this.scene.add(this.mesh);
    const t = targetObjects(m);
    this.points = t.points; this.unreachable = t.unreachable; this.unreachableCount = t.unreachableCount;
    this.scene.add(this.points, this.unreachable);
    this.region = regionBox(m.meta.region.lo, m.meta.region.hi);
    this.scene.add(this.region);
    const u = uavObjects(m, this.diag);
    this.drawn = u.rows; this.uavs = u.uavs;
    for (const o of this.uavs) this.scene.add(o.whole, o.sofar, o.marker, o.sphere, o.cell);
    this.recolourAll();
  };

  Viewer.prototype.buildUi = function () {
    const m = this.m;
    $('end-time').textContent = m.endTime.toFixed(2);
    $('target-count').textContent = m.targetCount;
    const speed = $('speed');
    for (const s of SPEEDS) {
      const o = document.createElement('option');
      o.value = s; o.textContent = s + '\u00d7';
      speed.appendChild(o);
    }
    this.speed = SPEEDS.find((s) => s >= m.endTime / 30) || SPEEDS[SPEEDS.length - 1];
    speed.value = this.speed;
    speed.addEventListener('change', () => { this.speed = Number(speed.value); });
    $('play').addEventListener('click', () => (this.playing ? this.pause() : this.play()));
    $('slider').addEventListener('input', (e) => {
      this.follow = !!m.live && Number(e.target.value) >= 10000;
      this.setTime(Number(e.target.value) / 10000 * m.endTime, true);
    });
    for (const b of document.querySelectorAll('#cameras button')) {
      b.addEventListener('click', () => this.setView(b.dataset.view));
    }
    const layers = { 'show-mesh': [this.mesh], 'show-targets': [this.points, this.unreachable], 'show-region': [this.region],
      'show-trajectories': this.uavs.flatMap((o) => [o.whole, o.sofar]), 'show-cells': this.uavs.map((o) => o.cell),
      'show-radius': this.uavs.map((o) => o.sphere) };
    for (const id in layers) {
      const box = $(id);
      const apply = () => { for (const o of layers[id]) o.visible = box.checked; this.dirty = true; };
      box.addEventListener('change', apply);
      apply();
    }
    this.charts = [
      new Chart($('chart-completeness'), m, (k) => 100 * m.completeness[k], 'completeness [%]', (v) => v.toFixed(0)),
      new Chart($('chart-cost'), m, (k) => m.cost[k], 'H (eq. 9)', (v) => v.toPrecision(3)),
    ];
    for (const c of this.charts) {
      const seek = (e) => { if (e.buttons & 1) this.setTime(c.timeAt(e.clientX)); };
      c.canvas.addEventListener('pointerdown', seek);
      c.canvas.addEventListener('pointermove', seek);
    }
    $('legend').innerHTML = this.uavs.map((o, i) => '<span><i style="background:' + uavColour(i) + '"></i>UAV ' + i + '</span>').join('') +
      '<span><i style="background:#' + NOT_YET.getHexString() + '"></i>not yet</span>' +
      '<span><i style="background:#' + INSPECTED.getHexString() + '"></i>inspected</span>' +
      '<span><i style="border:2px solid #111;border-radius:50%;width:8px;height:8px"></i>no safe viewpoint (' + this.unreachableCount + ')</span>';
    this.updateAbout();
    if (m.live) { $('live').hidden = false; this.updateLive(); }
    const canvas = this.renderer.domElement;
    canvas.addEventListener('pointermove', (e) => { this.hover = { x: e.offsetX, y: e.offsetY, click: false }; });
    canvas.addEventListener('pointerleave', () => { this.hover = null; $('tooltip').hidden = true; });
    let down = null;
    canvas.addEventListener('pointerdown', (e) => { down = [e.offsetX, e.offsetY]; });
    canvas.addEventListener('pointerup', (e) => {
      if (down && Math.hypot(e.offsetX - down[0], e.offsetY - down[1]) < 4) this.hover = { x: e.offsetX, y: e.offsetY, click: true };
    });
    window.addEventListener('keydown', (e) => {
      if (e.target.tagName === 'INPUT' && e.target.type !== 'checkbox') return;
      if (e.key === ' ') { e.preventDefault(); this.playing ? this.pause() : this.play(); }
      if (e.key === 'r') this.setView('reset');
      if (e.key === 'ArrowRight') this.setTime(this.time + 0.5);
      if (e.key === 'ArrowLeft') this.setTime(this.time - 0.5);
    });
    new ResizeObserver(() => this.resize()).observe($('view'));
    this.resize();
  };

  Viewer.prototype.resize = function () {
    const view = $('view');
    const w = Math.max(1, view.clientWidth), h = Math.max(1, view.clientHeight);
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    for (const c of this.charts) c.base = null;
    this.drawCharts();
    this.dirty = true;
  };

  Viewer.prototype.updateAbout = function () {
    const m = this.m, meta = m.meta;
    const state = meta.live && !m.ended ? 'live, ' + m.endTime.toFixed(2) + ' s so far'
      : meta.complete ? 'complete at ' + meta.mission_time_s.toFixed(2) + ' s'
        : (meta.stalled ? 'stalled' : 'incomplete') + ' at ' + meta.end_time_s.toFixed(2) + ' s';
    $('about').textContent = [meta.runner, 'law ' + meta.law,
      'rule ' + meta.inspection_rule + ', r = ' + meta.inspection_distance_m + ' m',
      'dt ' + meta.dt_s + ' s', m.rows + ' rows, ' + m.frames.length + ' cell frames', state,
      'three.js r' + THREE.REVISION].join(' \u00b7 ');
  };

  /** The live panel: the stream's state, real-time factor, agents alive and messages lost. */
  Viewer.prototype.updateLive = function () {
    const m = this.m, alive = m.agents.filter((a) => a.alive).length;
    const lost = m.agents.reduce((s, a) => s + a.lost, 0);
    $('live-state').textContent = this.liveState || 'connecting';
    $('live-time').textContent = m.endTime.toFixed(2);
    $('live-rtf').textContent = m.rtf.toFixed(2);
    $('live-alive').textContent = alive + '/' + m.n;
    $('live-lost').textContent = lost;
    const missed = m.missed ? m.missed.samples + m.missed.inspections : 0;
    $('live-missed').textContent = missed ? ' \u00b7 the view missed ' + m.missed.samples + ' samples, ' + m.missed.inspections + ' inspections' : '';
    $('live-agents').innerHTML = m.agents.map((a, i) => '<span class="' + (a.alive ? 'alive' : 'dead') + '"><i style="background:' +
      uavColour(i) + '"></i>UAV ' + i + ' ' + (a.alive ? 'alive' : 'dead') + (a.lost ? ', ' + a.lost + ' lost' : '') + '</span>').join('');
  };

  /** Applies the live frames that arrived since the last animation frame. */
  Viewer.prototype.applyLive = function (now) {
    const m = this.m;
    if (!this.pending.length) return;
    for (const f of this.pending) {
      appendFrame(m, f);
      const k = m.rows - 1;
      if (k % this.drawStride === 0) this.drawn.push(k);
      if (this.drawn.length > MAX_TRAJECTORY_POINTS) {  // thin the drawing, never the data
        this.drawn = this.drawn.filter((r) => r % (2 * this.drawStride) === 0);
        this.drawStride *= 2;
      }
    }
    this.pending = [];
    this.uavs.forEach((o, i) => {
      const whole = o.whole.geometry.attributes.position, past = o.sofar.geometry.attributes.position;
      this.drawn.forEach((k, j) => {
        whole.array.set(m.p.subarray(3 * (k * m.n + i), 3 * (k * m.n + i) + 3), 3 * j);
        past.array.set(m.p.subarray(3 * (k * m.n + i), 3 * (k * m.n + i) + 3), 3 * j);
      });
      whole.needsUpdate = true;
      o.whole.geometry.setDrawRange(0, this.drawn.length);
      o.whole.geometry.computeBoundingSphere();
      o.sofar.geometry.computeBoundingSphere();
    });
    if (m.frames.length !== this.framesSeen) {  // a new cell frame: show it if it is the time's
      this.framesSeen = m.frames.length;
      this._frameTimes = null;
      this.frame = -2;
    }
    if (!this.chartsAt || now - this.chartsAt > 500) {  // the curves' scale follows the run
      for (const c of this.charts) c.base = null;
      this.chartsAt = now;
    }
    $('end-time').textContent = m.endTime.toFixed(2);
    if (this.follow) this.setTime(m.endTime); else this.setTime(this.time);
    this.updateLive();
    this.updateAbout();
  };

  Viewer.prototype.setView = function (name) {
    const dirs = { reset: [-0.55, -1.0, 0.75], top: [0, -0.001, 1], front: [0, -1, 0.0001], side: [1, 0, 0.0001] };
    const d = new THREE.Vector3().fromArray(dirs[name] || dirs.reset).normalize();
    // Far enough for Q's bounding sphere to fit the narrower of the two fields of view.
    const vfov = this.camera.fov * Math.PI / 180;
    const fov = Math.min(vfov, 2 * Math.atan(Math.tan(vfov / 2) * this.camera.aspect));
    const distance = 0.5 * this.fitDiag / Math.sin(fov / 2);
    this.camera.position.copy(this.centre).addScaledVector(d, distance * (name === 'reset' ? 0.95 : 0.9));
    this.controls.target.copy(this.centre);
    this.controls.update();
    this.dirty = true;
  };

  /** Target colours: every target from scratch. */
  Viewer.prototype.recolourAll = function () {
    const c = this.points.geometry.attributes.color;
    for (let l = 0; l < this.m.targetCount; ++l) NOT_YET.toArray(c.array, 3 * l);
    for (let k = 0; k < this.inspectedShown; ++k) INSPECTED.toArray(c.array, 3 * this.m.order[k]);
    c.needsUpdate = true;
  };

  /** Target colours at `t`: only those inspected between the old and the new time change. */
  Viewer.prototype.recolourTo = function (t) {
    const m = this.m, c = this.points.geometry.attributes.color;
    let k = this.inspectedShown;
    while (k < m.order.length && m.time[m.order[k]] <= t) INSPECTED.toArray(c.array, 3 * m.order[k++]);
    while (k > 0 && m.time[m.order[k - 1]] > t) NOT_YET.toArray(c.array, 3 * m.order[--k]);
    if (k !== this.inspectedShown) c.needsUpdate = true;
    this.inspectedShown = k;
  };

  Viewer.prototype.positionAt = function (i, t, out) {
    const m = this.m, k = lastAtOrBefore(m.t, t, m.rows), k1 = Math.min(k + 1, m.rows - 1);
    const a = m.t[k1] > m.t[k] ? Math.min(1, Math.max(0, (t - m.t[k]) / (m.t[k1] - m.t[k]))) : 0;
    for (let d = 0; d < 3; ++d) {
      out[d] = (1 - a) * m.p[3 * (k * m.n + i) + d] + a * m.p[3 * (k1 * m.n + i) + d];
    }
    return out;
  };

  Viewer.prototype.setTime = function (t, fromSlider) {
    const m = this.m;
    t = Math.min(m.endTime, Math.max(0, t));
    this.time = t;
    this.row = lastAtOrBefore(m.t, t, m.rows);
    const drawnUpTo = lastAtOrBefore(this.drawn, this.row, this.drawn.length);
    const p = [0, 0, 0];
    this.uavs.forEach((o, i) => {
      this.positionAt(i, t, p);
      o.marker.position.fromArray(p);
      o.sphere.position.fromArray(p);
      const attr = o.sofar.geometry.attributes.position;
      attr.array.set(p, 3 * (drawnUpTo + 1));
      attr.needsUpdate = true;
      o.sofar.geometry.setDrawRange(0, drawnUpTo + 2);
    });
    const f = m.frames.length ? lastAtOrBefore(this.frameTimes(), t, m.frames.length) : -1;
    if (f !== this.frame) this.showFrame(f);
    this.recolourTo(t);
    const completeness = 100 * m.completeness[this.row];
    $('time').textContent = t.toFixed(2);
    $('slider-time').textContent = t.toFixed(2) + ' s';
    $('completeness').textContent = completeness.toFixed(2);
    $('inspected').textContent = this.inspectedShown;
    $('cost').textContent = m.cost[this.row].toPrecision(6);
    if (!fromSlider) $('slider').value = Math.round(t / m.endTime * 10000);
    this.drawCharts();
    this.dirty = true;
  };

  Viewer.prototype.frameTimes = function () {
    if (!this._frameTimes) this._frameTimes = this.m.frames.map((f) => f.t);
    return this._frameTimes;
  };

  Viewer.prototype.showFrame = function (f) {
    this.frame = f;
    this.uavs.forEach((o, i) => {
      o.cell.geometry.dispose();
      const g = new THREE.BufferGeometry();
      if (f >= 0) g.setAttribute('position', new THREE.BufferAttribute(cellEdges(this.m.frames[f].cells[i]), 3));
      o.cell.geometry = g;
    });
  };

  Viewer.prototype.drawCharts = function () {
    for (const c of this.charts || []) c.draw(this.time, this.row);
  };

  Viewer.prototype.play = function (speed) {
    if (speed) { this.speed = speed; }
    if (this.time >= this.m.endTime) this.setTime(0);
    this.playing = true;
    this.last = null;
    $('play').innerHTML = '&#10074;&#10074;';
    this.updateQuality();
  };

  Viewer.prototype.pause = function () {
    this.playing = false;
    $('play').innerHTML = '&#9654;';
    this.updateQuality();
  };

  /** Twice the screen's resolution on a 1x screen, the screen's on a 2x one or finer. */
  Viewer.prototype.stillPixelRatio = function () {
    return Math.max(this.basePixelRatio, Math.min(2 * this.basePixelRatio, 2));
  };

  /** Supersampled when still, the screen's resolution when moving. */
  Viewer.prototype.updateQuality = function () {
    const ratio = this.playing || this.dragging ? this.basePixelRatio : this.stillPixelRatio();
    if (ratio === this.renderer.getPixelRatio()) return;
    this.renderer.setPixelRatio(ratio);
    this.dirty = true;
  };

  /** A function from a target id to its position on the canvas [px], or null behind the camera. */
  Viewer.prototype.projector = function () {
    const m = this.m, e = new THREE.Matrix4().multiplyMatrices(this.camera.projectionMatrix, this.camera.matrixWorldInverse).elements;
    const w = this.renderer.domElement.clientWidth, h = this.renderer.domElement.clientHeight;
    return (l) => {
      const a = m.q[3 * l], b = m.q[3 * l + 1], c = m.q[3 * l + 2];
      const cw = e[3] * a + e[7] * b + e[11] * c + e[15];
      if (cw <= 0) return null;
      return [((e[0] * a + e[4] * b + e[8] * c + e[12]) / cw + 1) * w / 2, (1 - (e[1] * a + e[5] * b + e[9] * c + e[13]) / cw) * h / 2];
    };
  };

  /** The target nearest to the pointer on screen (within 8 px), or -1. */
  Viewer.prototype.pick = function (x, y) {
    const project = this.projector();
    let best = -1, bestD = 64;
    for (let l = 0; l < this.m.targetCount; ++l) {
      const s = project(l);
      if (s === null) continue;
      const d = (s[0] - x) * (s[0] - x) + (s[1] - y) * (s[1] - y);
      if (d < bestD) { bestD = d; best = l; }
    }
    return best;
  };

  Viewer.prototype.describe = function (l) {
    const m = this.m, when = m.time[l];
    let state;
    if (when < 0) state = 'never inspected';
    else if (when <= this.time) state = 'inspected at ' + when.toFixed(2) + ' s by UAV ' + m.by[l];
    else state = 'not yet (UAV ' + m.by[l] + ' inspects it at ' + when.toFixed(2) + ' s)';
    const reach = m.reachable[l] === 0 ? ' \u00b7 no safe viewpoint' : '';
    return 'target ' + l + ' (' + (m.centre[l] ? 'centre' : 'vertex') + '): ' + state + reach;
  };

  Viewer.prototype.handleHover = function () {
    const h = this.hover;
    this.hover = null;
    const tip = $('tooltip');
    const l = this.points.visible ? this.pick(h.x, h.y) : -1;
    if (l < 0) { tip.hidden = true; return; }
    tip.textContent = this.describe(l);
    tip.style.left = (h.x + 14) + 'px'; tip.style.top = (h.y + 10) + 'px';
    tip.hidden = false;
    if (h.click) {
      this.pickedId = l;
      const m = this.m, q = m.q.subarray(3 * l, 3 * l + 3);
      $('picked').innerHTML = '';
      const text = document.createElement('div');
      text.textContent = this.describe(l) + ' \u00b7 q = (' + Array.from(q, (v) => v.toFixed(2)).join(', ') + ') m';
      $('picked').appendChild(text);
      if (m.time[l] >= 0) {
        const go = document.createElement('button');
        go.textContent = 'go to ' + m.time[l].toFixed(2) + ' s';
        go.addEventListener('click', () => this.setTime(m.time[l]));
        $('picked').appendChild(go);
      }
    }
  };

  Viewer.prototype.tick = function (now) {
    if (this.m.live) this.applyLive(now);
    if (this.playing) {
      if (this.last !== null) {
        const t = this.time + (now - this.last) / 1000 * this.speed;
        this.setTime(t);
        if (t >= this.m.endTime) { this.pause(); this.follow = !!this.m.live; }
      }
      this.last = now;
    }
    if (this.hover) this.handleHover();
    if (this.dirty) {
      this.renderer.render(this.scene, this.camera);
      this.renders++;
      this.dirty = false;
    }
    requestAnimationFrame((n) => this.tick(n));
  };

  Viewer.prototype.stats = function () {
    const m = this.m;
    const count = (o) => (o.visible ? 1 : 0);
    return {
      uavs: m.n,
      uavMarkers: this.scene.children.filter((o) => o.name.startsWith('uav-')).length,
      targets: this.points.geometry.attributes.position.count,
      unreachable: this.unreachableCount,
      meshVertices: m.meshVertices.length / 3,
      meshTriangles: this.mesh.geometry.attributes.position.count / 3,
      meshInScene: this.scene.children.includes(this.mesh),
      rows: m.rows,
      cellFrames: m.frames.length,
      cellFrame: this.frame,
      cellsShown: this.uavs.reduce((s, o) => s + count(o.cell) * (o.cell.geometry.attributes.position ? 1 : 0), 0),
      time: this.time,
      endTime: m.endTime,
      completenessPercent: 100 * m.completeness[this.row],
      completenessText: $('completeness').textContent,
      inspected: this.inspectedShown,
      summaryCompletenessPercent: m.meta.completeness_percent,
      playing: this.playing,
      renders: this.renders,
      pixelRatio: this.renderer.getPixelRatio(),
      loadMs: this.loadMs,
      threeRevision: THREE.REVISION,
      live: !!m.live,
      liveState: this.liveState || '',
      follow: this.follow,
      agentsAlive: m.live ? m.agents.filter((a) => a.alive).length : null,
      agentsAliveText: m.live ? $('live-alive').textContent : null,
      messagesLost: m.live ? m.agents.reduce((s, a) => s + a.lost, 0) : null,
      realTimeFactor: m.live ? m.rtf : null,
      step: m.live ? m.step : null,
      ended: !!m.ended,
    };
  };

  // ----------------------------------------------------------------------------------------

  function fail(e) {
    const box = $('error');
    box.textContent = 'uavinspect-view: ' + (e && e.message ? e.message : e);
    box.hidden = false;
    console.error('uavinspect-view:', e);
  }

  /** The interface the tests use (read-only but for the time, the camera and the layers). */
  function expose(viewer) {
    window.uavinspectViewer = Object.freeze({
      stats: () => viewer.stats(),
      setTime: (t) => viewer.setTime(t),
      play: (speed) => viewer.play(speed),
      pause: () => viewer.pause(),
      setView: (name) => viewer.setView(name),
      /** Where target `id` is in the page [CSS px] (null behind the camera), for pointer tests. */
      targetOnPage: (id) => {
        const s = viewer.projector()(id), r = viewer.renderer.domElement.getBoundingClientRect();
        return s && [r.left + s[0], r.top + s[1]];
      },
      show: (layer, on) => { const b = $('show-' + layer); b.checked = on; b.dispatchEvent(new Event('change')); },
    });
  }

  function start(model) {
    const viewer = new Viewer(model);
    viewer.renderer.render(viewer.scene, viewer.camera);
    viewer.loadMs = performance.now();
    requestAnimationFrame((n) => viewer.tick(n));
    expose(viewer);
    return viewer;
  }

  /** Live: the stream's init makes the model, its first frame the viewer; later frames queue
   *  until the next animation frame; end brings summary.json and closes the stream. */
  function startLive(url) {
    const source = new EventSource(url);
    let model = null, viewer = null;
    const state = (text) => { if (viewer) { viewer.liveState = text; viewer.updateLive(); } };
    source.addEventListener('init', (e) => {
      try { if (!model) model = liveModel(JSON.parse(e.data)); } catch (err) { fail(err); source.close(); }
    });
    source.addEventListener('frame', (e) => {
      try {
        const f = JSON.parse(e.data);
        if (!model) return;
        if (viewer) { viewer.pending.push(f); return; }
        appendFrame(model, f);
        viewer = start(model);
        state('receiving');
      } catch (err) { fail(err); source.close(); }
    });
    source.addEventListener('end', (e) => {
      source.close();
      const summary = JSON.parse(e.data);
      if (!model) return;
      model.ended = true;
      if (summary) {
        Object.assign(model.meta, { complete: summary.complete, mission_time_s: summary.mission_time_s,
          stalled: summary.stalled, end_time_s: summary.end_time_s, completeness_percent: summary.completeness_percent });
      }
      state(summary ? (summary.complete ? 'ended: complete' : 'ended: incomplete') + ' at ' + summary.end_time_s.toFixed(2) + ' s' : 'ended: no summary');
      if (viewer) viewer.updateAbout();
    });
    source.addEventListener('open', () => state('receiving'));
    // A lost connection: EventSource retries by itself (with Last-Event-ID, so no frame twice).
    source.addEventListener('error', () => { if (!model || !model.ended) state('disconnected, retrying'); });
  }

  try {
    const doc = JSON.parse($('uavinspect-data').textContent);
    if (doc.format === 'uavinspect-live/1') startLive(doc.events); else start(loadModel(doc));
  } catch (e) {
    fail(e);
  }
})();
