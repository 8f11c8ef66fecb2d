// explore.js: the page of `fingercap explore`. Every change of an input asks the server for the
// steady state (/api/solve) and redraws; one request is in flight at a time, and a change made
// meanwhile is sent as soon as it returns (the latest inputs win). The numbers shown are the
// server's, as `fingercap solve --json` prints them.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { ConvexGeometry } from 'three/addons/geometries/ConvexGeometry.js';

const $ = (id) => document.getElementById(id);
const KINDS = ['pull', 'soft', 'hard', 'weight', 'free'];
// the fingertip force arrow: 8 mm per N, kept between 15 and 90 mm so that any force reads, its value
// written at its head (the force sets get their own scale, shown)
const N_TO_MM = 8.0, ARROW_MIN = 15, ARROW_MAX = 90;

// timings for the benchmark: input event -> solve -> JSON -> frame drawn (ms)
window.fcTimings = { solve: [], forces: [], fetch: [], draw: [] };
let models = [], postures = [], state = null, forcesState = null, reachState = null;
let inFlight = false, pending = null, forcesInFlight = false, forcesPending = null;

// ---------------------------------------------------------------- the 3-D view
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
$('canvas').appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xffffff);
const camera = new THREE.PerspectiveCamera(35, 1, 1, 5000);
const controls = new OrbitControls(camera, renderer.domElement);
scene.add(new THREE.AmbientLight(0xffffff, 0.7));
const sun = new THREE.DirectionalLight(0xffffff, 0.8);
sun.position.set(100, 200, 300);
scene.add(sun);
const fingerGroup = new THREE.Group(), setsGroup = new THREE.Group();
scene.add(fingerGroup, setsGroup);
// base frame (x distal, y palmar, z radial) -> view (x right, y up): palmar is drawn downward
const V = (p) => new THREE.Vector3(p[0], -p[1], p[2]);

// a text label in the scene (a sprite that faces the camera), height h mm
function textSprite(text, colour = '#263238', h = 5) {
  const c = document.createElement('canvas'), g = c.getContext('2d'), px = 48;
  g.font = `${px}px system-ui, sans-serif`;
  c.width = Math.ceil(g.measureText(text).width) + 8;
  c.height = px + 12;
  g.font = `${px}px system-ui, sans-serif`;
  g.fillStyle = colour;
  g.textBaseline = 'middle';
  g.fillText(text, 4, c.height / 2);
  const tex = new THREE.CanvasTexture(c);
  const sp = new THREE.Sprite(new THREE.SpriteMaterial({ map: tex, depthTest: false, transparent: true }));
  sp.scale.set(h * c.width / c.height, h, 1);
  sp.userData.text = text;
  return sp;
}

// the base frame's axes at its origin (the MCP joint's centre), named as the outputs name them
const triad = new THREE.Group();
for (const [d, name, hex] of [[[1, 0, 0], 'x distal', 0xc62828], [[0, 1, 0], 'y palmar', 0x2e7d32], [[0, 0, 1], 'z radial', 0x1565c0]]) {
  const dir = V(d).normalize();
  triad.add(new THREE.ArrowHelper(dir, new THREE.Vector3(), 25, hex, 5, 3));
  const lab = textSprite(name, '#' + hex.toString(16).padStart(6, '0'), 4.5);
  lab.position.copy(dir.clone().multiplyScalar(33));
  lab.name = 'axis:' + name;
  triad.add(lab);
}
triad.name = 'triad: the base frame';
scene.add(triad);

function resize() {
  const el = $('canvas');
  const w = el.clientWidth || 600, h = el.clientHeight || 400;
  renderer.setSize(w, h, false);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', () => { resize(); draw(); });

function preset(which) {
  const c = new THREE.Vector3(50, -40, 0);
  controls.target.copy(c);
  if (which === 'top') camera.position.set(50, 320, 0.01);
  else camera.position.set(50, -40, 380);
  camera.up.set(0, 1, 0);
  controls.update();
  draw();
}
$('v_side').onclick = () => preset('side');
$('v_top').onclick = () => preset('top');
$('v_reset').onclick = () => preset('side');
controls.addEventListener('change', () => draw());

function colour(t, tmax) {
  // the colour bar: blue (0) to red (tmax)
  const stops = [[0x2c, 0x7b, 0xb6], [0xab, 0xd9, 0xe9], [0xff, 0xff, 0xbf], [0xfd, 0xae, 0x61], [0xd7, 0x19, 0x1c]];
  const u = Math.max(0, Math.min(1, tmax > 0 ? t / tmax : 0)) * (stops.length - 1);
  const i = Math.min(stops.length - 2, Math.floor(u)), f = u - i;
  const c = stops[i].map((a, k) => a + f * (stops[i + 1][k] - a));
  return new THREE.Color(c[0] / 255, c[1] / 255, c[2] / 255);
}

// the finger's objects are made once (per model) and moved on every state: no geometry or
// material is rebuilt while a slider moves
const boneMat = new THREE.MeshStandardMaterial({ color: 0xd7ccc8, roughness: 0.8 });
const jointMat = new THREE.MeshStandardMaterial({ color: 0x90a4ae });
const slackMat = new THREE.LineDashedMaterial({ color: 0x9e9e9e, dashSize: 2, gapSize: 2 });
const bones = [], joints = [];
for (let i = 0; i < 4; i++) { bones.push(new THREE.Mesh(new THREE.CylinderGeometry(4, 4, 1, 16), boneMat)); fingerGroup.add(bones[i]); }
for (let j = 0; j < 3; j++) { joints.push(new THREE.Mesh(new THREE.SphereGeometry(5, 16, 12), jointMat)); fingerGroup.add(joints[j]); }
const arrow = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 1, 0x6a1b9a, 6, 3);
fingerGroup.add(arrow);
let arrowLabel = null, tendonLabels = {};
let lines = {}; // element name -> { line, taut material }

function drawFinger(s) {
  const g = s.geometry;
  const pts = [[g.joints_mm[1][0] - 30, g.joints_mm[1][1], g.joints_mm[1][2]], g.joints_mm[1], g.joints_mm[2], g.joints_mm[3], g.tip_mm];
  const up = new THREE.Vector3(0, 1, 0);
  for (let i = 0; i < 4; i++) {
    const a = V(pts[i]), b = V(pts[i + 1]);
    bones[i].scale.set(1, a.distanceTo(b), 1);
    bones[i].position.copy(a.clone().add(b).multiplyScalar(0.5));
    bones[i].quaternion.setFromUnitVectors(up, b.clone().sub(a).normalize());
  }
  for (let j = 1; j < 4; j++) joints[j - 1].position.copy(V(g.joints_mm[j]));
  let tmax = 0;
  for (const e of g.elements) tmax = Math.max(tmax, e.tension_N);
  $('cb_hi').textContent = tmax.toPrecision(3) + ' N';
  const seen = {};
  for (const e of g.elements) {
    seen[e.name] = 1;
    let L = lines[e.name];
    const pos = new Float32Array(72); // up to 24 points
    e.path_mm.forEach((p, i) => { const v = V(p); pos[3 * i] = v.x; pos[3 * i + 1] = v.y; pos[3 * i + 2] = v.z; });
    if (!L) {
      const geo = new THREE.BufferGeometry();
      geo.setAttribute('position', new THREE.BufferAttribute(pos, 3));
      const taut = new THREE.LineBasicMaterial({ color: 0xffffff });
      L = lines[e.name] = { line: new THREE.Line(geo, taut), taut };
      L.line.name = 'element:' + e.name;
      fingerGroup.add(L.line);
    } else {
      L.line.geometry.attributes.position.array.set(pos);
      L.line.geometry.attributes.position.needsUpdate = true;
    }
    L.line.geometry.setDrawRange(0, e.path_mm.length);
    L.line.geometry.computeBoundingSphere();
    if (e.slack) { L.line.material = slackMat; L.line.computeLineDistances(); }
    else { L.line.material = L.taut; L.taut.color.copy(colour(e.tension_N, tmax)); }
  }
  for (const [name, L] of Object.entries(lines))
    if (!seen[name]) { fingerGroup.remove(L.line); L.line.geometry.dispose(); L.taut.dispose(); delete lines[name]; }
  // each tendon named at its proximal end
  const named = {};
  for (const e of g.elements) {
    if (!e.tendon || !e.path_mm.length) continue;
    named[e.tendon] = 1;
    let lab = tendonLabels[e.tendon];
    if (!lab) { lab = tendonLabels[e.tendon] = textSprite(e.tendon, '#37474f', 4); lab.name = 'tendon:' + e.tendon; fingerGroup.add(lab); }
    lab.position.copy(V(e.path_mm[0])).add(new THREE.Vector3(-8, 0, 0));
  }
  for (const [t, lab] of Object.entries(tendonLabels))
    if (!named[t]) { fingerGroup.remove(lab); lab.material.map.dispose(); lab.material.dispose(); delete tendonLabels[t]; }
  arrow.visible = false;
  if (arrowLabel) { fingerGroup.remove(arrowLabel); arrowLabel.material.map.dispose(); arrowLabel.material.dispose(); arrowLabel = null; }
  if (g.force_base_N) {
    const f = new THREE.Vector3(g.force_base_N[0], -g.force_base_N[1], g.force_base_N[2]);
    const len = f.length();
    if (len > 1e-9) {
      const shown = Math.min(ARROW_MAX, Math.max(ARROW_MIN, len * N_TO_MM));
      const dir = f.clone().normalize();
      arrow.position.copy(V(g.tip_mm)); arrow.setDirection(dir); arrow.setLength(shown, 6, 3); arrow.visible = true;
      arrowLabel = textSprite(`${len.toPrecision(3)} N`, '#6a1b9a', 5);
      arrowLabel.name = 'tipforce';
      arrowLabel.position.copy(V(g.tip_mm)).add(dir.multiplyScalar(shown + 8));
      fingerGroup.add(arrowLabel);
    }
  }
}

// an element under the pointer: its name (its tendon's), tension and slack, in a tooltip
const ray = new THREE.Raycaster();
ray.params.Line.threshold = 2.5;
function elementAt(clientX, clientY) {
  const r = renderer.domElement.getBoundingClientRect();
  const p = new THREE.Vector2(((clientX - r.left) / r.width) * 2 - 1, -((clientY - r.top) / r.height) * 2 + 1);
  ray.setFromCamera(p, camera);
  const hits = ray.intersectObjects(Object.values(lines).map((L) => L.line), false);
  if (!hits.length || !state) return null;
  const name = hits[0].object.name.slice('element:'.length);
  const e = state.geometry.elements.find((x) => x.name === name);
  if (!e) return null;
  return `${e.tendon ? e.tendon + ' (element ' + e.name + ')' : 'element ' + e.name}: ${Number(e.tension_N).toFixed(2)} N` +
    (e.slack ? `, slack ${fmt(state.slack_mm[e.name], 2)} mm` : '');
}
renderer.domElement.addEventListener('pointermove', (ev) => {
  const t = elementAt(ev.clientX, ev.clientY), tip = $('tooltip');
  if (!t) { tip.hidden = true; return; }
  const r = $('view').getBoundingClientRect();
  tip.textContent = t;
  tip.style.left = `${ev.clientX - r.left + 12}px`;
  tip.style.top = `${ev.clientY - r.top + 12}px`;
  tip.hidden = false;
});
renderer.domElement.addEventListener('pointerleave', () => { $('tooltip').hidden = true; });
// for the browser test: the scene's labels (tendons, axes, the tip force) and where an element's middle is
window.fcLabels = () => {
  const out = {};
  scene.traverse((o) => { if (o.isSprite && o.visible && o.userData.text) out[o.name] = o.userData.text; });
  return out;
};
window.fcScreenOf = (name, frac = 0.5) => {
  const L = lines[name];
  if (!L) return null;
  const n = L.line.geometry.drawRange.count, a = L.line.geometry.attributes.position.array, k = Math.floor((n - 1) * frac);
  const v = new THREE.Vector3(a[3 * k], a[3 * k + 1], a[3 * k + 2]).project(camera);
  const r = renderer.domElement.getBoundingClientRect();
  return { x: r.left + (v.x + 1) / 2 * r.width, y: r.top + (1 - v.y) / 2 * r.height };
};

const setMat = { 0x1565c0: null, 0xef6c00: null };
function drawSets() {
  while (setsGroup.children.length) { const o = setsGroup.children.pop(); if (o.geometry) o.geometry.dispose(); if (o.dispose) o.dispose(); }
  if (!forcesState || !state || !state.geometry) return;
  const tip = V(state.geometry.tip_mm);
  // the sets drawn at a scale that makes the larger one 60 mm across (printed beside them)
  let fmax = 0;
  for (const set of [forcesState.compliant, forcesState.torque_map])
    if (set && set.vertices_N) for (const v of set.vertices_N) fmax = Math.max(fmax, Math.hypot(v[0], v[1], v[2]));
  const scale = fmax > 0 ? 60 / fmax : 1;
  $('forces_scale').textContent = `force sets drawn at ${scale.toPrecision(2)} mm per N from the fingertip`;
  const add = (set, colourHex) => {
    if (!set || !set.vertices_N || set.vertices_N.length < 4) return;
    const pts = set.vertices_N.map((v) => new THREE.Vector3(v[0], -v[1], v[2]).multiplyScalar(scale).add(tip));
    try {
      const geo = new ConvexGeometry(pts);
      if (!setMat[colourHex]) setMat[colourHex] = [new THREE.MeshStandardMaterial({ color: colourHex, transparent: true, opacity: 0.25, depthWrite: false }),
        new THREE.LineBasicMaterial({ color: colourHex })];
      setsGroup.add(new THREE.Mesh(geo, setMat[colourHex][0]));
      setsGroup.add(new THREE.LineSegments(new THREE.EdgesGeometry(geo), setMat[colourHex][1]));
    } catch (err) { /* a flat set (rank 2): its vertices only */ }
    const R = state.geometry.distal_frame; // columns x_d, y_d, z_d
    const dirs = { palmar: [R[1], R[4], R[7]], dorsal: [-R[1], -R[4], -R[7]], distal: [R[0], R[3], R[6]], proximal: [-R[0], -R[3], -R[6]],
      radial: [R[2], R[5], R[8]], ulnar: [-R[2], -R[5], -R[8]] };
    for (const [name, m] of Object.entries(set.max_strict_N || {})) {
      if (!m || !dirs[name]) continue;
      const d = new THREE.Vector3(dirs[name][0], -dirs[name][1], dirs[name][2]).normalize();
      setsGroup.add(new THREE.ArrowHelper(d, tip, Math.max(1e-3, m.force * scale), colourHex, 4, 2));
    }
  };
  if ($('show_compliant').checked) add(forcesState.compliant, 0x1565c0);
  if ($('show_static').checked) add(forcesState.torque_map, 0xef6c00);
}

function draw() { renderer.render(scene, camera); }

// ---------------------------------------------------------------- the numbers
const fmt = (x, d = 4) => (x === null || x === undefined || Number.isNaN(x)) ? '' : Number(x).toFixed(d);

function table(id, head, rows, rowClass) {
  const t = $(id);
  t.innerHTML = '';
  const tr = t.insertRow();
  for (const h of head) { const th = document.createElement('th'); th.textContent = h; tr.appendChild(th); }
  rows.forEach((r, i) => {
    const row = t.insertRow();
    if (rowClass) row.className = rowClass(i);
    for (const c of r) row.insertCell().textContent = c;
  });
}

function showNumbers(s) {
  const joints = ['ab', 'mcp', 'pip', 'dip'];
  table('t_angles', ['joint', 'deg', 'limit', 'reaction N mm'], joints.map((j) => [j, fmt(s.q_deg[j]), s.on_limit[j], fmt(s.reaction_Nmm[j], 3)]));
  joints.forEach((j, i) => { $('t_angles').rows[i + 1].cells[1].id = 'ang_' + j; });
  const deg1 = (x) => fmt(Math.abs(x) < 0.05 ? 0 : x, 1); /* no "-0.0" */
  $('reached').textContent = 'reached: ' + joints.map((j) => `${j} ${deg1(s.q_deg[j])}`).join(', ') + ' deg';
  $('convergence').textContent = `${s.status}: ${s.iterations} iterations in ${s.continuation_steps} continuation steps; largest residual ` +
    `${Number(s.residual_joint_Nmm).toExponential(2)} N mm (joints), ${Number(s.residual_node_N).toExponential(2)} N (nodes)` + (s.snap_through ? '; snap-through on the way' : '');
  if (s.tip_force_N) {
    table('t_tip', ['tared force N', 'x', 'y', 'z'], [['base', ...s.tip_force_N.base.map((v) => fmt(v, 3))], ['distal', ...s.tip_force_N.distal.map((v) => fmt(v, 3))]]);
  } else {
    table('t_tip', ['fingertip mm', 'x', 'y', 'z'], [['base', ...s.tip_mm.map((v) => fmt(v, 2))]]);
  }
  const names = Object.keys(s.tension_N);
  table('t_elements', ['element', 'T N', 'slack mm', 'r_ab', 'r_mcp', 'r_pip', 'r_dip'],
    names.map((n) => [n, fmt(s.tension_N[n], 3), fmt(s.slack_mm[n], 3), ...joints.map((j) => (j in s.moment_arm_mm[n]) ? fmt(s.moment_arm_mm[n][j], 2) : '')]),
    (i) => (s.slack_mm[names[i]] > 0 ? 'slack' : ''));
  $('slips').textContent = `proximal slip ${fmt(s.proximal_slip_N, 3)} N, terminal slip ${fmt(s.terminal_slip_N, 3)} N`;
  // a tendon the load drives above its maximal force: the elastic model's answer, not a force the finger can make
  const over = s.over_fmax || [];
  $('overfmax').textContent = over.length ? `above maximal force: ${over.map((t) => `${t} (max ${fmt(s.fmax_N[t], 1)} N)`).join(', ')}` : '';
  table('t_exc', ['tendon', 'mm'], Object.entries(s.excursion_mm).map(([k, v]) => [k, fmt(v, 3)]));
  $('provenance').textContent = `fingercap ${s.fingercap} | model ${s.model} | params ${s.params_checksum}`;
}

function setStatus(ok, text) {
  const el = $('status');
  el.className = 'status ' + (ok ? 'ok' : 'stale');
  el.textContent = text;
}

// ---------------------------------------------------------------- inputs -> request
function model() { return models.find((m) => m.name === $('model').value) || models[0]; }

function postureArg() {
  if ($('posture').value !== '(angles)') return $('posture').value;
  return ['ab', 'mcp', 'pip', 'dip'].map((j) => Number($('q_' + j).value)).join(',');
}

function solveQuery() {
  const q = new URLSearchParams();
  q.set('model', $('model').value);
  q.set('from', postureArg());
  if ($('lock').checked) q.set('lock', '1');
  const c = $('contact').value;
  if (c === 'plane') q.set('contact', 'plane:0,-1,0');
  else if (c !== 'none' && !$('lock').checked) q.set('contact', c);
  if ($('friction').checked) q.set('friction', '1');
  for (const t of model().tendons) {
    const kind = $('kind_' + t.name).value;
    q.set(t.name, (kind === 'pull' || kind === 'weight') ? `${kind}:${Number($('val_' + t.name).value)}` : kind);
  }
  return q.toString();
}

// The API's calls go over one WebSocket (/api/ws: "ID /api/CALL?QUERY" answered by "ID STATUS
// JSON"): a fetch costs the browser several milliseconds of set-up, a message about one. Without
// the socket (refused, or closed) the calls are plain fetches.
let socket = null, nextId = 1, retryMs = 1000;
const waiting = new Map();
window.fcTransport = 'fetch';

function openSocket() {
  return new Promise((resolve) => {
    let ws;
    try { ws = new WebSocket(`ws://${location.host}/api/ws`); } catch (e) { resolve(false); return; }
    const timer = setTimeout(() => { ws.close(); resolve(false); }, 2000);
    ws.onopen = () => { clearTimeout(timer); socket = ws; retryMs = 1000; window.fcTransport = 'websocket'; resolve(true); };
    ws.onerror = () => { clearTimeout(timer); resolve(false); };
    ws.onclose = () => {
      if (socket === ws) { socket = null; window.fcTransport = 'fetch'; }
      for (const w of waiting.values()) w.reject(new Error('the connection to the server closed'));
      waiting.clear();
      /* fetches meanwhile; a new socket tried after 1 s, then 2, 4, ... up to 30 s apart */
      clearTimeout(timer);
      setTimeout(openSocket, retryMs);
      retryMs = Math.min(2 * retryMs, 30000);
    };
    ws.onmessage = (e) => {
      const t = String(e.data), a = t.indexOf(' '), b = t.indexOf(' ', a + 1);
      const w = waiting.get(Number(t.slice(0, a)));
      if (!w) return;
      waiting.delete(Number(t.slice(0, a)));
      w.resolve({ status: Number(t.slice(a + 1, b)), text: t.slice(b + 1) });
    };
  });
}

window.fcDropSocket = () => { if (socket) socket.close(); };

async function getJSON(url) {
  if (socket && socket.readyState === WebSocket.OPEN) {
    const id = nextId++;
    const r = await new Promise((resolve, reject) => { waiting.set(id, { resolve, reject }); socket.send(`${id} ${url}`); });
    const body = JSON.parse(r.text);
    if (r.status !== 200) throw new Error(body.error || `status ${r.status}`);
    return body;
  }
  const r = await fetch(url);
  const body = await r.json();
  if (!r.ok) throw new Error(body.error || r.statusText);
  return body;
}

function afterFrame() { return new Promise((res) => requestAnimationFrame(() => res())); }

async function solve(t0) {
  window.fcIdle = false;
  if (inFlight) { pending = t0; return; }
  inFlight = true;
  try {
    const s = await getJSON('/api/solve?' + solveQuery());
    const t1 = performance.now();
    window.fcTimings.fetch.push(t1 - t0);
    if (s.converged) {
      state = s;
      drawFinger(s);
      drawSets();
      showNumbers(s);
      setStatus(true, 'converged');
      $('cmdline').value = s.command;
    } else {
      setStatus(false, `not converged (${s.status}, residual ${Number(s.residual).toExponential(2)}): the drawing is the last converged state (stale)`);
      $('cmdline').value = s.command;
    }
    draw();
    window.fcTimings.draw.push(performance.now() - t1);
    await afterFrame();
    window.fcTimings.solve.push(performance.now() - t0);
    if ($('show_compliant').checked || $('show_static').checked) forces(performance.now());
  } catch (err) {
    setStatus(false, 'error: ' + err.message + ' (the drawing is the last converged state)');
  } finally {
    inFlight = false;
    window.fcIdle = !pending;
    if (pending !== null) { const p = pending; pending = null; solve(p); }
  }
}

async function forces(t0) {
  if (!state) return;
  if (forcesInFlight) { forcesPending = t0; return; }
  forcesInFlight = true;
  try {
    const q = ['ab', 'mcp', 'pip', 'dip'].map((j) => state.q_deg[j].toFixed(6)).join(',');
    const c = $('contact').value === 'weld' ? 'weld' : 'pin';
    const set = $('show_static').checked ? 'both' : 'compliant';
    const wo = $('without').value.trim();
    /* bounds as the [bounds] keys, "FDP_max_N=20 DI_min_N=2" (blanks or commas between) */
    const bq = $('bounds').value.trim().split(/[\s,]+/).filter((w) => w.includes('='))
      .map((w) => { const [k, v] = w.split('='); return `&${encodeURIComponent(k)}=${encodeURIComponent(v)}`; }).join('');
    forcesState = await getJSON(`/api/forces?model=${encodeURIComponent($('model').value)}&posture=${q}&contact=${c}&set=${set}` +
      (wo ? `&without=${encodeURIComponent(wo)}` : '') + bq);
    drawSets();
    draw();
    await afterFrame();
    window.fcTimings.forces.push(performance.now() - t0);
    const lines = [];
    const maxima = (m) => Object.entries(m).map(([k, v]) => `${k} ${v ? v.force.toFixed(2) : 'none'}`).join(', ');
    if (wo) lines.push(`without ${wo}`);
    if (bq) lines.push(`bounds ${$('bounds').value.trim()}`);
    for (const [label, s] of [['compliant', forcesState.compliant], ['static', forcesState.torque_map]]) {
      if (!s || (label === 'static' && !$('show_static').checked) || (label === 'compliant' && !$('show_compliant').checked)) continue;
      /* the static set drawn is the torque map's (one slack pattern's linear map, a tangent that
         follows the sliders); its strict maxima can miss the exact ones, listed beside it */
      const name = label === 'static' ? 'static (torque map of 10 N)' : label;
      lines.push(`${name}: volume ${Number(s.volume_N3).toPrecision(4)} N^3; strict maxima (N): ${maxima(s.max_strict_N)}`);
      if (label === 'static' && forcesState.exact)
        lines.push(`exact static strict maxima over the slack patterns (N): ${maxima(forcesState.exact.max_strict_N)}`);
    }
    $('forces_info').textContent = lines.join(' | ');
    $('cmdline_forces').value = forcesState.command;
  } catch (err) {
    $('forces_info').textContent = 'force set: ' + err.message;
  } finally {
    forcesInFlight = false;
    if (forcesPending !== null) { const p = forcesPending; forcesPending = null; forces(p); }
  }
}

async function reach() {
  const cv = $('reach');
  cv.hidden = !$('show_reach').checked;
  if (cv.hidden) return;
  reachState = await getJSON(`/api/reach?model=${encodeURIComponent($('model').value)}&samples=1000`);
  drawReach();
}

function drawReach() {
  const cv = $('reach');
  if (cv.hidden || !reachState) return;
  const g = cv.getContext('2d'), W = cv.width, H = cv.height, m = model();
  const [p0, p1] = m.range_deg.pip, [d0, d1] = m.range_deg.dip;
  const X = (p) => 30 + (p - p0) / (p1 - p0) * (W - 40), Y = (d) => H - 25 - (d - d0) / (d1 - d0) * (H - 35);
  g.clearRect(0, 0, W, H);
  g.fillStyle = '#90a4ae';
  for (const [p, d] of reachState.pip_dip_deg) g.fillRect(X(p) - 1, Y(d) - 1, 2, 2);
  g.strokeStyle = '#1565c0';
  g.beginPath();
  reachState.hull_deg.forEach(([p, d], i) => (i ? g.lineTo(X(p), Y(d)) : g.moveTo(X(p), Y(d))));
  g.closePath();
  g.stroke();
  if (state) { g.fillStyle = '#d7191c'; g.beginPath(); g.arc(X(state.q_deg.pip), Y(state.q_deg.dip), 4, 0, 7); g.fill(); }
  g.fillStyle = '#222';
  g.fillText('PIP (deg)', W / 2 - 20, H - 6);
  g.fillText('DIP', 2, 12);
  g.fillText(`reachable area ${reachState.area_deg2.toFixed(0)} deg^2 (${reachState.converged} states)`, 34, 12);
}

// ---------------------------------------------------------------- building the controls
function tendonRows() {
  const tb = $('tendons').tBodies[0];
  const keep = {};
  for (const row of tb.rows) keep[row.dataset.tendon] = [$('kind_' + row.dataset.tendon).value, $('val_' + row.dataset.tendon).value];
  tb.innerHTML = '';
  for (const t of model().tendons) {
    const row = tb.insertRow();
    row.dataset.tendon = t.name;
    row.insertCell().textContent = t.name;
    const sel = document.createElement('select');
    sel.id = 'kind_' + t.name;
    for (const k of KINDS) sel.add(new Option(k, k));
    sel.value = keep[t.name] ? keep[t.name][0] : 'soft';
    row.insertCell().appendChild(sel);
    const slider = document.createElement('input');
    slider.type = 'range'; slider.id = 'slide_' + t.name;
    const box = document.createElement('input');
    box.type = 'number'; box.id = 'val_' + t.name; box.step = 'any';
    const setRange = () => {
      if (sel.value === 'pull') { slider.min = -10; slider.max = 20; slider.step = 0.1; }
      else { slider.min = 0; slider.max = Math.min(200, t.max_force_N); slider.step = 0.1; }
      slider.disabled = box.disabled = !(sel.value === 'pull' || sel.value === 'weight');
    };
    box.value = keep[t.name] ? keep[t.name][1] : 0;
    setRange();
    slider.value = box.value;
    slider.oninput = () => { box.value = slider.value; solve(performance.now()); };
    box.onchange = () => { slider.value = box.value; solve(performance.now()); };
    sel.onchange = () => { setRange(); solve(performance.now()); };
    row.insertCell().appendChild(slider);
    row.insertCell().appendChild(box);
  }
}

function anglesFromPosture() {
  const p = postures.find((x) => x.name === $('posture').value);
  if (p) for (const j of ['ab', 'mcp', 'pip', 'dip']) $('q_' + j).value = p.deg[j];
}

// ---------------------------------------------------------------- downloads
function save(name, type, data) {
  const a = document.createElement('a');
  a.href = typeof data === 'string' && data.startsWith('data:') ? data : URL.createObjectURL(new Blob([data], { type }));
  a.download = name;
  a.click();
}
$('dl_json').onclick = () => state && save('fingercap_state.json', 'application/json', JSON.stringify(state, null, 1));
$('dl_csv').onclick = () => {
  if (!state) return;
  const joints = ['ab', 'mcp', 'pip', 'dip'];
  let csv = `# fingercap ${state.fingercap} | model ${state.model} | params ${state.params_checksum}\n# command: ${state.command}\n`;
  csv += 'element,tension_N,slack_mm,' + joints.map((j) => 'r_' + j + '_mm').join(',') + '\n';
  for (const n of Object.keys(state.tension_N))
    csv += [n, state.tension_N[n], state.slack_mm[n], ...joints.map((j) => (j in state.moment_arm_mm[n]) ? state.moment_arm_mm[n][j] : '')].join(',') + '\n';
  save('fingercap_state.csv', 'text/csv', csv);
};
$('dl_png').onclick = () => { draw(); save('fingercap_view.png', 'image/png', renderer.domElement.toDataURL('image/png')); };

// ---------------------------------------------------------------- start
async function start() {
  resize();
  preset('side'); /* a first frame (the axes) before the first answer arrives */
  draw();
  await openSocket();
  const ms = await getJSON('/api/models');
  models = ms.models;
  for (const m of models) $('model').add(new Option(m.name, m.name));
  $('model').value = ms.default;
  postures = (await getJSON('/api/postures')).postures;
  for (const p of postures) $('posture').add(new Option(p.name, p.name));
  $('posture').add(new Option('(angles)', '(angles)'));
  $('posture').value = postures.find((p) => p.name === 'flexed') ? 'flexed' : postures[0].name;
  anglesFromPosture();
  tendonRows();
  $('model').onchange = () => { tendonRows(); forcesState = null; reachState = null; solve(performance.now()); reach(); };
  $('posture').onchange = () => { anglesFromPosture(); solve(performance.now()); };
  for (const j of ['ab', 'mcp', 'pip', 'dip']) $('q_' + j).onchange = () => { $('posture').value = '(angles)'; solve(performance.now()); };
  for (const id of ['lock', 'contact', 'friction']) $(id).onchange = () => solve(performance.now());
  $('without').onchange = $('bounds').onchange = () => { if ($('show_compliant').checked || $('show_static').checked) forces(performance.now()); };
  $('show_compliant').onchange = $('show_static').onchange = () => { if (!$('show_compliant').checked && !$('show_static').checked) { forcesState = null; drawSets(); draw(); } else forces(performance.now()); };
  $('show_reach').onchange = () => reach();
  await solve(performance.now());
  window.fcReady = true;
}
window.fcSolve = () => solve(performance.now());
start().catch((err) => setStatus(false, 'cannot start: ' + err.message));
