// The axisym explorer's page: its controls. The robot in 3D is view.js's,
// the map and the sweep plots.js's, the G-code program program.js's, the
// requests api.js's; everything is
// computed by the server's JSON API (/api/...); the page only asks and draws.
import * as THREE from './vendor/three.module.min.js';
import { $, state, stats } from './state.js';
import { api } from './api.js';
import {
  canvas, renderer, scene, camera, orbit, placeCamera, moving, resize, tick, fitView, handleOnScreen,
  RobotView, live, ghost, others, handle, dragPlane, raycaster,
} from './view.js';
import { mapCanvas, mapFrame, drawMap, loadMap, drawSweep } from './plots.js';
import { initProgram, programDefaults } from './program.js';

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


// A robot from the server (at start, after an edit, a file, a preset).
async function useRobot(info, toHome) {
  state.info = info;
  $('robot-error').textContent = '';
  $('robot-name').textContent = `${info.spec.name} (${info.clustering}, IK: ${info.method})`;
  buildEditor(info);
  designDefaults(info);
  programDefaults(info);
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
  handleOnScreen,
  state,
};

initProgram(setTcp);

async function start() {
  const presets = await api('/api/presets');
  if (!presets.ok) {
    // no token (the server needs it) or a refused host: say what to open
    showStatus(presets.body.status || 'invalid', presets.body.error);
    document.body.dataset.ready = 'refused';
    return;
  }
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
