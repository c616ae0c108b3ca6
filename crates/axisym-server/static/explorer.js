// The axisym explorer's page: the robot in 3D (three.js), its TCP dragged or
// typed, the readouts, the geometry editor, the workspace map and the radial
// sweep. Everything is computed by the server's JSON API (/api/...); this
// file only asks and draws.
import * as THREE from './vendor/three.module.min.js';

const ARM_COLORS = [0xe02020, 0x18a818, 0x2050e0];
const $ = (id) => document.getElementById(id);

// What a test (or a curious user) can read: frames drawn, poses applied,
// requests sent, the last request's round trip.
const stats = { frames: 0, ticks: 0, poses: 0, requests: 0, lastRoundTripMs: 0, drags: 0, renderMs: 0 };
window.explorerStats = stats;

const state = {
  info: null,        // /api/robot/spec
  good: null,        // the last pose with status ok
  tcp: [0, 0, 0],    // the TCP asked for last
  inflight: 0,       // pose requests out
  sent: 0,           // pose requests sent
  applied: 0,        // the newest answer applied
  pending: null,
  showAll: false,
  map: null,
  sweepKey: '',
  sweep: null,
  sweepInflight: false,
  allInflight: false,
  dirty: true,
  plotsAt: 0,
  textAt: 0,
  textPending: null,
  tcpInputsPending: false,
};

// ---------------------------------------------------------------- the 3D view
const canvas = $('view');
// no multisampling: with software WebGL (no GPU) it costs more than the
// rest of a frame together
const renderer = new THREE.WebGLRenderer({ canvas, antialias: false, powerPreference: 'high-performance' });
const FULL_RESOLUTION = Math.min(window.devicePixelRatio || 1, 2);
// While a gesture moves the view or the TCP, frames are drawn at this
// fraction of the resolution (with software WebGL the pixels are most of a
// frame's cost); on release the view is drawn again at full resolution.
const MOVING_RESOLUTION = 0.6;
renderer.setPixelRatio(FULL_RESOLUTION);
function moving(on) {
  const ratio = on ? FULL_RESOLUTION * MOVING_RESOLUTION : FULL_RESOLUTION;
  if (renderer.getPixelRatio() !== ratio) {
    renderer.setPixelRatio(ratio);
    resize();
  }
}
renderer.setClearColor(0xffffff);
const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 100);
camera.up.set(0, 0, 1);
scene.add(new THREE.AmbientLight(0xffffff, 1.9));
const sun = new THREE.DirectionalLight(0xffffff, 1.2);
sun.position.set(2, -3, 5);
scene.add(sun);

const grid = new THREE.GridHelper(4, 20, 0xcccccc, 0xe6e6e6);
grid.rotation.x = Math.PI / 2;
scene.add(grid);

const orbit = { azimuth: -1.0, elevation: 0.45, distance: 5, target: new THREE.Vector3(0.6, 0, 0) };
function placeCamera() {
  const o = orbit;
  const ce = Math.cos(o.elevation);
  camera.position.set(
    o.target.x + o.distance * ce * Math.cos(o.azimuth),
    o.target.y + o.distance * ce * Math.sin(o.azimuth),
    o.target.z + o.distance * Math.sin(o.elevation));
  camera.lookAt(o.target);
  state.dirty = true;
}

function resize() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (w === 0 || h === 0) return;
  renderer.setSize(w, h, false);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
  state.dirty = true;
}
new ResizeObserver(resize).observe(canvas);

const UNIT_CYLINDER = new THREE.CylinderGeometry(1, 1, 1, 12);
const UNIT_SPHERE = new THREE.SphereGeometry(1, 14, 10);
const Y = new THREE.Vector3(0, 1, 0);
const tmpA = new THREE.Vector3(), tmpB = new THREE.Vector3(), tmpD = new THREE.Vector3();

// A rod between two points: a unit cylinder moved, turned and stretched.
const tmpQ = new THREE.Quaternion(), tmpS = new THREE.Vector3(), tmpM = new THREE.Matrix4();
function rodMatrix(a, b, radius) {
  tmpA.fromArray(a); tmpB.fromArray(b);
  tmpD.subVectors(tmpB, tmpA);
  const len = tmpD.length();
  tmpA.add(tmpB).multiplyScalar(0.5);
  if (len > 1e-12) tmpQ.setFromUnitVectors(Y, tmpD.divideScalar(len)); else tmpQ.identity();
  tmpS.set(radius, Math.max(len, 1e-9), radius);
  return tmpM.compose(tmpA, tmpQ, tmpS);
}
function ballMatrix(at, radius) {
  tmpA.fromArray(at);
  tmpS.setScalar(radius);
  return tmpM.compose(tmpA, tmpQ.identity(), tmpS);
}

const COLUMN_COLOR = new THREE.Color(0xb8b8b8);
const JOINT_COLOR = new THREE.Color(0x707070);
const ARM_THREE_COLORS = ARM_COLORS.map((c) => new THREE.Color(c));

// One drawn configuration of the robot: column, upper arms, links, platform.
// Every rod (upper arms, links, the yaw bar, the column) is one instance of
// one instanced cylinder and every joint one of an instanced sphere, each
// with its colour: three draw calls a view (with software WebGL the number
// of draw calls, not the pixels, is most of a frame's cost).
class RobotView {
  constructor(opacity, withColumn) {
    this.group = new THREE.Group();
    this.see = opacity < 1;
    this.opacity = opacity;
    this.withColumn = withColumn;
    this.material = new THREE.MeshLambertMaterial({
      color: 0xffffff, transparent: this.see, opacity, depthWrite: !this.see });
    this.plateMat = new THREE.MeshLambertMaterial({
      color: 0x8090a0, transparent: true, opacity: this.see ? opacity * 0.6 : 0.55,
      side: THREE.DoubleSide, depthWrite: false });
    this.rods = null;
    this.balls = null;
    this.plate = new THREE.Mesh(new THREE.BufferGeometry(), this.plateMat);
    this.group.add(this.plate);
    this.count = -1;
    scene.add(this.group);
  }

  build(n) {
    for (const m of [this.rods, this.balls]) {
      if (m) { this.group.remove(m); m.dispose(); }
    }
    // rods: an upper arm and a link per link, the yaw bar, the column;
    // balls: an elbow and a platform joint per link, the TCP
    this.rods = new THREE.InstancedMesh(UNIT_CYLINDER, this.material, 2 * n + 2);
    this.balls = new THREE.InstancedMesh(UNIT_SPHERE, this.material, 2 * n + 1);
    for (const m of [this.rods, this.balls]) {
      m.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
      m.frustumCulled = false;
      this.group.add(m);
    }
    this.plate.geometry.dispose();
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(n * 9), 3));
    this.plate.geometry = g;
    this.count = n;
  }

  update(s, scale) {
    const n = s.arms.reduce((k, a) => k + a.length, 0);
    if (n !== this.count) this.build(n);
    const thick = 0.018 * scale, thin = 0.008 * scale;
    let r = 0, b = 0;
    s.arms.forEach((arm, i) => {
      const color = ARM_THREE_COLORS[i % 3];
      for (const e of arm) {
        this.rods.setMatrixAt(r, rodMatrix(e.axis, e.elbow, thick)); this.rods.setColorAt(r++, color);
        this.rods.setMatrixAt(r, rodMatrix(e.elbow, e.platform, thin)); this.rods.setColorAt(r++, color);
        this.balls.setMatrixAt(b, ballMatrix(e.elbow, thick * 1.5)); this.balls.setColorAt(b++, color);
        this.balls.setMatrixAt(b, ballMatrix(e.platform, thin * 1.8)); this.balls.setColorAt(b++, JOINT_COLOR);
      }
    });
    const p = s.platform;
    const ya = 0.22 * scale;
    this.rods.setMatrixAt(r, rodMatrix(p.tcp, [p.tcp[0] + ya * Math.cos(p.phi), p.tcp[1] + ya * Math.sin(p.phi), p.tcp[2]], thin * 0.8));
    this.rods.setColorAt(r++, JOINT_COLOR);
    const c = s.column;
    this.rods.setMatrixAt(r, rodMatrix([0, 0, c.bottom], [0, 0, c.top], c.radius));
    this.rods.setColorAt(r++, COLUMN_COLOR);
    this.rods.count = this.withColumn ? r : r - 1;
    this.balls.setMatrixAt(b, ballMatrix(p.tcp, thin * 1.6)); this.balls.setColorAt(b++, JOINT_COLOR);
    this.balls.count = b;
    for (const m of [this.rods, this.balls]) {
      m.instanceMatrix.needsUpdate = true;
      m.instanceColor.needsUpdate = true;
    }
    // the plate: a fan of triangles from the TCP through the joints in angular order
    const pts = p.joints.map((j) => [Math.atan2(j[1] - p.tcp[1], j[0] - p.tcp[0]), j])
      .sort((u, v) => u[0] - v[0]).map((x) => x[1]);
    const pos = this.plate.geometry.attributes.position;
    for (let i = 0; i < pts.length; i++) {
      const u = pts[i], v = pts[(i + 1) % pts.length];
      pos.setXYZ(3 * i, p.tcp[0], p.tcp[1], p.tcp[2]);
      pos.setXYZ(3 * i + 1, u[0], u[1], p.tcp[2]);
      pos.setXYZ(3 * i + 2, v[0], v[1], p.tcp[2]);
    }
    pos.needsUpdate = true;
    this.plate.geometry.computeBoundingSphere();
    this.group.visible = true;
  }

  hide() { this.group.visible = false; }
}

const live = new RobotView(1, true);
const ghost = new RobotView(0.22, false);
const others = [];
const handle = new THREE.Mesh(UNIT_SPHERE, new THREE.MeshBasicMaterial({
  color: 0xffc000, transparent: true, opacity: 0.85, depthTest: false }));
handle.renderOrder = 10;
scene.add(handle);
const dragPlane = new THREE.Plane();
const raycaster = new THREE.Raycaster();

function render() {
  const t0 = performance.now();
  renderer.render(scene, camera);
  stats.renderMs += performance.now() - t0;
  stats.frames += 1;
}

function tick() {
  stats.ticks += 1;
  if (state.dirty) {
    state.dirty = false;
    render();
  }
  requestAnimationFrame(tick);
}

// ------------------------------------------------------------ the mouse
let gesture = null;
function pointerRay(ev) {
  const r = canvas.getBoundingClientRect();
  const ndc = new THREE.Vector2(((ev.clientX - r.left) / r.width) * 2 - 1, -((ev.clientY - r.top) / r.height) * 2 + 1);
  raycaster.setFromCamera(ndc, camera);
  return raycaster.ray;
}

canvas.addEventListener('pointerdown', (ev) => {
  try { canvas.setPointerCapture(ev.pointerId); } catch (e) { /* not an active pointer */ }
  moving(true);
  const ray = pointerRay(ev);
  if (ev.button === 0 && raycaster.intersectObject(handle).length > 0) {
    // the TCP moves in the horizontal plane through it, or (Shift) in the
    // vertical plane through it that faces the camera
    const at = handle.position.clone();
    if (ev.shiftKey) {
      const n = new THREE.Vector3().subVectors(camera.position, at);
      n.z = 0;
      if (n.lengthSq() < 1e-12) n.set(1, 0, 0);
      dragPlane.setFromNormalAndCoplanarPoint(n.normalize(), at);
    } else {
      dragPlane.setFromNormalAndCoplanarPoint(new THREE.Vector3(0, 0, 1), at);
    }
    const hit = new THREE.Vector3();
    const offset = ray.intersectPlane(dragPlane, hit) ? at.clone().sub(hit) : new THREE.Vector3();
    gesture = { kind: 'tcp', offset };
    stats.drags += 1;
  } else {
    gesture = { kind: ev.button === 2 ? 'pan' : 'orbit', x: ev.clientX, y: ev.clientY };
  }
});
canvas.addEventListener('pointermove', (ev) => {
  if (!gesture) return;
  if (gesture.kind === 'tcp') {
    const hit = new THREE.Vector3();
    if (pointerRay(ev).intersectPlane(dragPlane, hit)) {
      hit.add(gesture.offset);
      setTcp([hit.x, hit.y, hit.z]);
    }
    return;
  }
  const dx = ev.clientX - gesture.x, dy = ev.clientY - gesture.y;
  gesture.x = ev.clientX; gesture.y = ev.clientY;
  if (gesture.kind === 'orbit') {
    orbit.azimuth -= dx * 0.008;
    orbit.elevation = Math.max(-1.5, Math.min(1.5, orbit.elevation + dy * 0.008));
  } else {
    const right = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 0);
    const up = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 1);
    const k = orbit.distance * 0.0015;
    orbit.target.addScaledVector(right, -dx * k).addScaledVector(up, dy * k);
  }
  placeCamera();
});
const endGesture = () => {
  if (gesture && gesture.kind === 'tcp') refreshExtras(true);
  gesture = null;
  flushText();
  moving(false);
};
canvas.addEventListener('pointerup', endGesture);
canvas.addEventListener('pointercancel', endGesture);
canvas.addEventListener('contextmenu', (ev) => ev.preventDefault());
canvas.addEventListener('wheel', (ev) => {
  ev.preventDefault();
  orbit.distance = Math.max(0.2, Math.min(40, orbit.distance * Math.exp(ev.deltaY * 0.001)));
  placeCamera();
}, { passive: false });

// ------------------------------------------------------------ talking to the server
async function api(path, options) {
  const res = await fetch(path, options);
  const text = await res.text();
  let body;
  try { body = JSON.parse(text); } catch (e) { body = { error: text }; }
  return { ok: res.ok, status: res.status, body };
}

function fmt(v, digits = 12) {
  return v === null || v === undefined ? '—' : Number(v).toPrecision(digits);
}

function setReadout(id, v, digits) {
  const el = $(id);
  el.textContent = fmt(v, digits);
  el.dataset.value = v === null || v === undefined ? '' : String(v);
}

// A new TCP: the inputs show it, the server solves it. Up to
// MAX_IN_FLIGHT requests are out at once (the round trip is mostly waiting
// for the browser's processes, not the server's microseconds); beyond
// that only the newest TCP waits, and an answer older than the last one
// applied is dropped.
const MAX_IN_FLIGHT = 3;
function setTcp(tcp) {
  state.tcp = tcp;
  if (!gesture) showTcpInputs(tcp); else state.tcpInputsPending = true;
  handle.position.fromArray(tcp);
  state.dirty = true;
  requestPose(tcp);
}

function requestPose(tcp) {
  if (state.inflight >= MAX_IN_FLIGHT) { state.pending = tcp; return; }
  state.inflight += 1;
  stats.requests += 1;
  const seq = ++state.sent;
  const t0 = performance.now();
  api(`/api/ik?x=${tcp[0]}&y=${tcp[1]}&z=${tcp[2]}`).then((r) => {
    stats.lastRoundTripMs = performance.now() - t0;
    if (seq < state.applied) return;
    state.applied = seq;
    applyPose(r.ok ? r.body : { status: r.body.status || 'invalid', reason: r.body.error });
  }).catch((e) => {
    if (seq >= state.applied) { state.applied = seq; applyPose({ status: 'invalid', reason: String(e) }); }
  }).finally(() => {
    state.inflight -= 1;
    if (state.pending) { const next = state.pending; state.pending = null; requestPose(next); }
  });
}

function showStatus(status, reason) {
  const el = $('status');
  el.textContent = status;
  el.className = status === 'ok' ? 'ok' : 'bad';
  $('reason').textContent = reason || '';
}

// A pose from the server: drawn and read out when ok; otherwise the status
// and the reason are shown and the last good pose stays drawn and read out.
// While the TCP is dragged, the numbers beside (the readouts, the status
// and the TCP inputs) follow at most every TEXT_INTERVAL ms, and exactly on
// release: with software rendering each change of text is rasterised and
// composited again, which costs the 3D view frames.
const TEXT_INTERVAL = 100;
function textDue() {
  const now = performance.now();
  if (gesture && now - state.textAt < TEXT_INTERVAL) return false;
  state.textAt = now;
  return true;
}

// The status and reason of `pose`, the numbers of the last good pose.
function showText(pose) {
  state.textPending = null;
  showStatus(pose.status, pose.reason);
  const good = state.good;
  if (pose.status === 'ok' && good) {
    setReadout('q1', good.q[0]); setReadout('q2', good.q[1]); setReadout('q3', good.q[2]);
    setReadout('phi', good.phi); setReadout('phi-p', good.phi_p, 6);
    setReadout('condition', good.condition, 6);
    const s = good.singularity;
    $('singularity').textContent = s ? `${fmt(s.nearest, 4)} (inverse ${fmt(s.inverse, 3)}, direct ${fmt(s.direct, 3)})${s.kind ? ' at a ' + s.kind + ' singularity' : ''}` : '—';
    $('method').textContent = good.method;
  }
}

function showTcpInputs(tcp) {
  state.tcpInputsPending = false;
  ['tcp-x', 'tcp-y', 'tcp-z'].forEach((id, i) => { $(id).value = String(+tcp[i].toFixed(6)); });
}

// The FK panel's readings: the last good pose's.
function showFkInputs() {
  if (state.fkStale && state.good) {
    state.fkStale = false;
    ['fk-q1', 'fk-q2', 'fk-q3'].forEach((id, i) => { $(id).value = String(+state.good.q[i].toFixed(9)); });
  }
}

// What a gesture held back, shown at its end.
function flushText() {
  if (state.tcpInputsPending) showTcpInputs(state.tcp);
  if (state.textPending) showText(state.textPending);
  showFkInputs();
}

function applyPose(pose) {
  stats.poses += 1;
  const ok = pose.status === 'ok' && pose.scene;
  if (ok) state.good = pose;
  if (textDue()) showText(pose); else state.textPending = pose;
  if (ok) {
    live.update(pose.scene, state.info.scale);
    handle.material.color.set(0xffc000);
    state.fkStale = true;
  } else {
    handle.material.color.set(0xff2000);
  }
  if (pose.tcp) handle.position.fromArray(pose.tcp);
  state.dirty = true;
  // while the TCP is dragged, the map's marker and the sweep follow at
  // most five times a second: each 2D redraw is composited again, which
  // with software rendering costs the 3D view frames
  const now = performance.now();
  if (!gesture || now - state.plotsAt > 200) {
    state.plotsAt = now;
    showFkInputs();
    drawMap();
    refreshExtras(!gesture);
  }
}

// The sweep through the TCP's height and azimuth, and every solution when
// asked: each one request at a time.
function refreshExtras(settled) {
  const good = state.good;
  if (!good) return;
  const [x, y, z] = good.tcp;
  const azimuth = Math.hypot(x, y) > 1e-9 ? Math.atan2(y, x) : 0;
  const key = `${z.toFixed(3)},${azimuth.toFixed(3)}`;
  if (key !== state.sweepKey && !state.sweepInflight) {
    state.sweepInflight = true;
    const asked = key;
    api(`/api/sweep?z=${z}&azimuth=${azimuth}`).then((r) => {
      if (r.ok) { state.sweep = r.body; state.sweepKey = asked; }
    }).finally(() => { state.sweepInflight = false; drawSweep(); if (settled) refreshExtras(false); });
  } else {
    drawSweep();
  }
  if (state.showAll && (settled || !state.allInflight)) showAll(good);
}

async function showAll(good) {
  if (state.allInflight) return;
  state.allInflight = true;
  try {
    const [x, y, z] = good.tcp, [q1, q2, q3] = good.q;
    const [ik, fk] = await Promise.all([
      api(`/api/ik/all?x=${x}&y=${y}&z=${z}`), api(`/api/fk/all?q1=${q1}&q2=${q2}&q3=${q3}`)]);
    const views = [];
    const lines = [];
    for (const [label, r] of [['IK', ik], ['FK', fk]]) {
      if (!r.ok) continue;
      lines.push(`<b>${label}</b>: ${r.body.solutions.length} ${label === 'IK' ? 'solutions' : 'assemblies'}${r.body.reason ? ' — ' + r.body.reason : ''}`);
      r.body.solutions.forEach((s, i) => {
        lines.push(`<div>${i + 1} ${s.modes} ${s.branch.padEnd(8)} q=${s.q.map((v) => v.toFixed(4)).join(',')} φ=${s.phi.toFixed(4)}${label === 'FK' ? ' tcp=' + s.tcp.map((v) => v.toFixed(3)).join(',') : ''}</div>`);
        if (s.branch !== 'home') views.push(s.scene);
      });
    }
    while (others.length < views.length) others.push(new RobotView(0.3, false));
    others.forEach((v, i) => (i < views.length && state.showAll ? v.update(views[i], state.info.scale) : v.hide()));
    $('solutions').innerHTML = state.showAll ? lines.join('') : '';
    state.dirty = true;
  } finally {
    state.allInflight = false;
  }
}

$('show-all').addEventListener('change', (ev) => {
  state.showAll = ev.target.checked;
  if (!state.showAll) { others.forEach((v) => v.hide()); $('solutions').innerHTML = ''; state.dirty = true; }
  else if (state.good) showAll(state.good);
});

['tcp-x', 'tcp-y', 'tcp-z'].forEach((id) => $(id).addEventListener('change', () => {
  const tcp = ['tcp-x', 'tcp-y', 'tcp-z'].map((k) => Number($(k).value));
  if (tcp.every(Number.isFinite)) setTcp(tcp);
  else showStatus('invalid', 'a TCP coordinate is not a number');
}));
$('go-home').addEventListener('click', () => setTcp(state.info.home_tcp.slice()));

$('fk-apply').addEventListener('click', async () => {
  const q = ['fk-q1', 'fk-q2', 'fk-q3'].map((k) => Number($(k).value));
  const r = await api(`/api/fk?q1=${q[0]}&q2=${q[1]}&q3=${q[2]}`);
  const pose = r.ok ? r.body : { status: r.body.status || 'invalid', reason: r.body.error };
  if (pose.status === 'ok') {
    state.tcp = pose.tcp;
    ['tcp-x', 'tcp-y', 'tcp-z'].forEach((id, i) => { $(id).value = String(+pose.tcp[i].toFixed(9)); });
  }
  applyPose(pose);
});

// ------------------------------------------------------------ the map
const mapCanvas = $('map');
function mapColor(field, k) {
  const m = state.map;
  const status = m.status[k];
  if (field === 'status') {
    return [[70, 160, 90], [238, 238, 238], [200, 40, 40], [240, 160, 40], [170, 100, 200], [150, 200, 230], [120, 120, 120]][status] || [0, 0, 0];
  }
  if (status !== 0) return status === 1 ? [238, 238, 238] : [205, 205, 205];
  const v = m[field][k];
  if (v === null) return [205, 205, 205];
  let t;
  if (field === 'condition') t = Math.min(1, Math.log10(Math.max(1, v)) / 2);
  else t = Math.min(1, Math.abs(v) / Math.max(1e-9, state.mapYawScale));
  // dark blue → teal → yellow
  return [Math.round(40 + 215 * t), Math.round(40 + 180 * Math.min(1, t * 1.4)), Math.round(130 * (1 - t) + 40)];
}

let mapImage = null;
function renderMapImage() {
  const m = state.map, n = m.resolution, field = $('map-field').value;
  if (field === 'phi_p') {
    state.mapYawScale = m.phi_p.reduce((a, v, k) => (v !== null && m.status[k] === 0 ? Math.max(a, Math.abs(v)) : a), 0);
  }
  const off = document.createElement('canvas');
  off.width = n; off.height = n;
  const ctx = off.getContext('2d');
  const img = ctx.createImageData(n, n);
  for (let j = 0; j < n; j++) {
    for (let i = 0; i < n; i++) {
      const [r, g, b] = mapColor(field, j * n + i);
      const o = 4 * ((n - 1 - j) * n + i); // z up
      img.data[o] = r; img.data[o + 1] = g; img.data[o + 2] = b; img.data[o + 3] = 255;
    }
  }
  ctx.putImageData(img, 0, 0);
  mapImage = off;
  const info = field === 'condition' ? 'colour: log10(condition) 0–2'
    : field === 'phi_p' ? `colour: |φp| 0–${state.mapYawScale.toFixed(3)} rad`
      : `${m.reachable} reachable cells, ${m.area.toFixed(3)} m², scan ${(m.seconds * 1000).toFixed(0)} ms`;
  $('map-info').textContent = info;
}

function mapFrame() {
  const m = state.map, W = mapCanvas.width, H = mapCanvas.height;
  const sr = W / (m.r[1] - m.r[0]), sz = H / (m.z[1] - m.z[0]);
  const s = Math.min(sr, sz);
  const w = (m.r[1] - m.r[0]) * s, h = (m.z[1] - m.z[0]) * s;
  return { s, x0: 0, y0: (H - h) / 2, w, h };
}

function drawMap() {
  if (!state.map || !mapImage) return;
  const ctx = mapCanvas.getContext('2d');
  const m = state.map, f = mapFrame();
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, mapCanvas.width, mapCanvas.height);
  ctx.imageSmoothingEnabled = false;
  ctx.drawImage(mapImage, f.x0, f.y0, f.w, f.h);
  const at = (r, z) => [f.x0 + (r - m.r[0]) * f.s, f.y0 + f.h - (z - m.z[0]) * f.s];
  const cross = (r, z, color, size) => {
    const [x, y] = at(r, z);
    ctx.strokeStyle = color; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(x - size, y - size); ctx.lineTo(x + size, y + size);
    ctx.moveTo(x - size, y + size); ctx.lineTo(x + size, y - size); ctx.stroke();
  };
  const h = state.info.home_tcp;
  cross(Math.hypot(h[0], h[1]), h[2], '#555', 4);
  const t = state.tcp;
  const [x, y] = at(Math.hypot(t[0], t[1]), t[2]);
  ctx.strokeStyle = state.good && state.good.tcp.every((v, i) => v === t[i]) ? '#000' : '#d00';
  ctx.lineWidth = 2;
  ctx.beginPath(); ctx.arc(x, y, 5, 0, 2 * Math.PI); ctx.stroke();
  ctx.fillStyle = '#333'; ctx.font = '10px sans-serif';
  ctx.fillText(`r ${m.r[0].toFixed(1)}–${m.r[1].toFixed(2)} m, z ${m.z[0].toFixed(2)}–${m.z[1].toFixed(2)} m`, 4, mapCanvas.height - 4);
}

mapCanvas.addEventListener('click', (ev) => {
  if (!state.map) return;
  const rect = mapCanvas.getBoundingClientRect();
  const px = (ev.clientX - rect.left) * (mapCanvas.width / rect.width);
  const py = (ev.clientY - rect.top) * (mapCanvas.height / rect.height);
  const m = state.map, f = mapFrame();
  const r = m.r[0] + (px - f.x0) / f.s, z = m.z[0] + (f.y0 + f.h - py) / f.s;
  const t = state.tcp;
  const az = Math.hypot(t[0], t[1]) > 1e-9 ? Math.atan2(t[1], t[0]) : 0;
  setTcp([r * Math.cos(az), r * Math.sin(az), z]);
});
$('map-field').addEventListener('change', () => { if (state.map) { renderMapImage(); drawMap(); } });

async function loadMap() {
  const r = await api('/api/map?n=200');
  if (!r.ok) { $('map-info').textContent = r.body.error; return; }
  state.map = r.body;
  renderMapImage();
  drawMap();
}

// ------------------------------------------------------------ the sweep plot
function drawSweep() {
  const c = $('sweep'), ctx = c.getContext('2d');
  const W = c.width, H = c.height, L = 40, R = 40, T = 10, B = 24;
  ctx.fillStyle = '#fff'; ctx.fillRect(0, 0, W, H);
  const s = state.sweep;
  if (!s) return;
  const r0 = s.r[0], r1 = s.r[s.r.length - 1];
  const X = (r) => L + (r - r0) / (r1 - r0) * (W - L - R);
  const yaw = s.phi.map((v) => (v === null ? null : v * 180 / Math.PI));
  const cond = s.condition.map((v) => (v === null ? null : Math.log10(Math.max(1, v))));
  const range = (vs) => {
    const f = vs.filter((v) => v !== null);
    if (f.length === 0) return [0, 1];
    let lo = Math.min(...f), hi = Math.max(...f);
    if (hi - lo < 1e-9) { lo -= 0.5; hi += 0.5; }
    return [lo, hi];
  };
  const [y0, y1] = range(yaw), [c0, c1] = [0, Math.max(1, range(cond)[1])];
  const Yy = (v) => T + (1 - (v - y0) / (y1 - y0)) * (H - T - B);
  const Yc = (v) => T + (1 - (v - c0) / (c1 - c0)) * (H - T - B);
  ctx.strokeStyle = '#999'; ctx.lineWidth = 1;
  ctx.strokeRect(L, T, W - L - R, H - T - B);
  const curve = (vs, Yf, color) => {
    ctx.strokeStyle = color; ctx.lineWidth = 1.6; ctx.beginPath();
    let on = false;
    vs.forEach((v, k) => {
      if (v === null) { on = false; return; }
      const x = X(s.r[k]), y = Yf(v);
      if (on) ctx.lineTo(x, y); else ctx.moveTo(x, y);
      on = true;
    });
    ctx.stroke();
  };
  curve(yaw, Yy, '#c03090');
  curve(cond, Yc, '#1070a0');
  ctx.fillStyle = '#333'; ctx.font = '10px sans-serif';
  ctx.fillText(`${y1.toFixed(2)}°`, 2, T + 8); ctx.fillText(`${y0.toFixed(2)}°`, 2, H - B);
  ctx.fillText(`10^${c1.toFixed(1)}`, W - R + 3, T + 8); ctx.fillText('1', W - R + 3, H - B);
  ctx.fillText(`r = ${r0.toFixed(2)} … ${r1.toFixed(2)} m (z = ${s.z.toFixed(3)} m)`, L, H - 8);
  const t = state.good ? state.good.tcp : state.tcp;
  const r = Math.hypot(t[0], t[1]);
  ctx.strokeStyle = '#000'; ctx.setLineDash([3, 3]);
  ctx.beginPath(); ctx.moveTo(X(r), T); ctx.lineTo(X(r), H - B); ctx.stroke();
  ctx.setLineDash([]);
}

// ------------------------------------------------------------ the robot and its editor
const EDIT_FIELDS = [['a', (l) => l.a], ['theta', (l) => l.theta || 0], ['h', (l) => l.h], ['l', (l) => l.l],
  ['px', (l) => l.p[0]], ['py', (l) => l.p[1]], ['pz', (l) => l.p[2]]];

function buildEditor(info) {
  const spec = info.spec;
  const rows = [];
  rows.push('<table><tr><th></th>' + ['a', 'θ', 'h', 'l', 'p x', 'p y', 'p z'].map((h) => `<th>${h}</th>`).join('') + '</tr>');
  spec.arm.forEach((arm, ai) => {
    rows.push(`<tr class="armhead"><td colspan="8">arm ${ai + 1} <select data-arm="${ai + 1}" data-field="mode" id="edit-${ai + 1}-mode">
      <option${arm.mode === 'right' ? ' selected' : ''}>right</option><option${arm.mode === 'left' ? ' selected' : ''}>left</option></select>${ai + 1 === info.coupled_arm ? ' (coupled)' : ''}</td></tr>`);
    arm.link.forEach((link, li) => {
      rows.push(`<tr><td>link ${li + 1}</td>` + EDIT_FIELDS.map(([f, get]) =>
        `<td><input type="number" step="0.001" id="edit-${ai + 1}-${li + 1}-${f}" data-arm="${ai + 1}" data-link="${li + 1}" data-field="${f}" value="${get(link)}"></td>`).join('') + '</tr>');
    });
  });
  rows.push('<tr class="armhead"><td colspan="8">home</td></tr><tr><td></td>' +
    ['x', 'y', 'z', 'yaw'].map((f, i) => `<td><input type="number" step="0.001" id="edit-home-${f}" data-field="home.${f}" value="${i < 3 ? spec.home.tcp[i] : spec.home.yaw}" title="home ${f}"></td>`).join('') + '</tr>');
  rows.push('</table>');
  $('editor').innerHTML = rows.join('');
  $('editor').querySelectorAll('input, select').forEach((el) => el.addEventListener('change', () => edit(el)));
}

async function edit(el) {
  const body = { field: el.dataset.field };
  if (el.dataset.arm) body.arm = Number(el.dataset.arm);
  if (el.dataset.link) body.link = Number(el.dataset.link);
  body.value = el.tagName === 'SELECT' ? el.value : Number(el.value);
  body.rehome = $('rehome').value;
  const r = await api('/api/robot/edit', { method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify(body) });
  if (r.ok) {
    await useRobot(r.body, false);
  } else {
    el.classList.add('invalid');
    $('robot-error').textContent = `not applied, the robot is kept: ${r.body.error}`;
  }
}

$('robot-apply').addEventListener('click', async () => {
  const r = await api('/api/robot', { method: 'POST', headers: { 'content-type': 'application/toml' }, body: $('robot-text').value });
  if (r.ok) await useRobot(r.body, true);
  else $('robot-error').textContent = `not applied, the robot is kept: ${r.body.error}`;
});

$('preset').addEventListener('change', async (ev) => {
  const r = await api(`/api/robot/preset?name=${encodeURIComponent(ev.target.value)}`, { method: 'POST' });
  if (r.ok) await useRobot(r.body, true);
  else $('robot-error').textContent = r.body.error;
});

function fitView(info) {
  const sc = info.scale;
  const h = info.home_tcp;
  orbit.target.set(0.5 * Math.hypot(h[0], h[1]), 0, 0.5 * (h[2] + info.home_scene.column.top) - 0.1 * sc);
  orbit.distance = 1.6 * sc + 0.9 * Math.hypot(h[0], h[1]);
  orbit.azimuth = -1.0; orbit.elevation = 0.45;
  placeCamera();
}

// A robot from the server (at start, after an edit, a file, a preset).
async function useRobot(info, toHome) {
  state.info = info;
  $('robot-error').textContent = '';
  $('robot-name').textContent = `${info.spec.name} (${info.clustering}, IK: ${info.method})`;
  buildEditor(info);
  designDefaults(info);
  ghost.update(info.home_scene, info.scale);
  handle.scale.setScalar(0.03 * info.scale);
  const text = await fetch('/api/robot').then((r) => r.text());
  $('robot-text').value = text;
  state.sweepKey = '';
  state.map = null;
  loadMap();
  setTcp(toHome || !state.good ? info.home_tcp.slice() : state.tcp.slice());
}

// The design of the layout over a radial sweep (it does not replace the
// robot; "use this design" does).
let designed = null;
function designDefaults(info) {
  const h = info.home_tcp, r = Math.hypot(h[0], h[1]);
  $('design-r0').value = (0.7 * r).toFixed(2);
  $('design-r1').value = (1.3 * r).toFixed(2);
  $('design-z').value = h[2].toFixed(2);
  $('design-result').textContent = '';
  $('design-use').hidden = true;
}
$('design-run').addEventListener('click', async () => {
  const q = ['r0', 'r1', 'z', 'evaluations'].map((k) => `${k}=${encodeURIComponent($('design-' + k).value)}`).join('&');
  $('design-result').textContent = 'designing…';
  $('design-use').hidden = true;
  const r = await api(`/api/design?${q}`, { method: 'POST' });
  if (!r.ok) { $('design-result').textContent = r.body.error; return; }
  const d = r.body, deg = (v) => (v === null ? '—' : (v * 180 / Math.PI).toFixed(3) + '°');
  const cond = (v) => (v === null ? '—' : v.toFixed(1));
  designed = d.robot_file;
  $('design-result').innerHTML = `${d.outcome}${d.feasible ? '' : ' (not feasible: ' + d.after.violations.join('; ') + ')'}, ` +
    `${d.evaluations} evaluations, ${(d.seconds * 1000).toFixed(0)} ms<br>yaw span ${deg(d.before.yaw_span)} → ${deg(d.after.yaw_span)}, ` +
    `worst condition ${cond(d.before.worst_condition)} → ${cond(d.after.worst_condition)}<br>` +
    d.changes.map((c) => `${c.name} ${c.start.toFixed(4)} → ${c.value.toFixed(4)}`).join(', ');
  $('design-use').hidden = d.outcome !== 'improved';
});
$('design-use').addEventListener('click', async () => {
  if (!designed) return;
  const r = await api('/api/robot', { method: 'POST', headers: { 'content-type': 'application/toml' }, body: designed });
  if (r.ok) await useRobot(r.body, false);
  else $('robot-error').textContent = `not applied, the robot is kept: ${r.body.error}`;
});

async function download(name, blob) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

$('download-robot').addEventListener('click', async () => {
  const text = await fetch('/api/robot').then((r) => r.text());
  download(`${state.info.spec.name}.toml`, new Blob([text], { type: 'application/toml' }));
});
$('download-pose').addEventListener('click', () => {
  const g = state.good;
  const row = g ? [...g.tcp, ...g.q, g.phi].map(String).join(',') + ',ok' : ',,,,,,,';
  download('pose.csv', new Blob([`x,y,z,q1,q2,q3,phi,status\n${row}\n`], { type: 'text/csv' }));
});
$('reset-view').addEventListener('click', () => fitView(state.info));

// For tests and scripts: where the TCP handle is on the screen.
window.explorer = {
  renderer,
  scene,
  handleOnScreen() {
    const v = handle.position.clone().project(camera);
    const r = canvas.getBoundingClientRect();
    return { x: r.left + (v.x + 1) / 2 * r.width, y: r.top + (1 - v.y) / 2 * r.height };
  },
  state,
};

async function start() {
  const presets = await api('/api/presets');
  $('preset').innerHTML = presets.body.map((p) => `<option title="${p.description}">${p.name}</option>`).join('');
  const info = await api('/api/robot/spec');
  $('preset').value = info.body.spec.name;
  resize();
  fitView(info.body);
  await useRobot(info.body, true);
  requestAnimationFrame(tick);
  document.body.dataset.ready = '1';
}
start();
