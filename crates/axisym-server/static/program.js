// The program view: a G-code program timed by the server (POST /api/program:
// the library's motion::gcode and motion::plan, as `axisym trajectory
// --gcode` times it, the same samples bit for bit), its path drawn in the
// 3D view, the TCP's speed against time beside the programmed feed, and the
// lines where the joints allow less than the program asks. "play" moves
// the TCP along the samples in real time; a line clicked puts the TCP at
// its start.
import * as THREE from './vendor/three.module.min.js';
import { $, state } from './state.js';
import { api } from './api.js';
import { scene } from './view.js';

const PATH_POINTS = 20000; // the most points of the path drawn in 3D
let pathLine = null;
let moveTcp = () => {};
let playing = null;

// `setTcp` is the page's: the TCP asked for and solved as a typed one.
export function initProgram(setTcp) {
  moveTcp = setTcp;
}

const triple = (text) => {
  const v = text.split(',').map((x) => Number(x.trim()));
  return v.length === 3 && v.every(Number.isFinite) ? v : null;
};
const show = (v) => v.map((x) => +x.toFixed(6)).join(',');

// A robot (at start, or a new one): the limits from its [drives] where it
// has them, else a placeholder to edit; the program's zero at home, and a
// program about it if the user has not written one.
export function programDefaults(info) {
  const d = info.spec.drives || {};
  $('program-velocity').value = d.velocity ? show(d.velocity) : '3,3,3';
  $('program-acceleration').value = d.acceleration ? show(d.acceleration) : '30,30,30';
  $('program-jerk').value = d.jerk ? show(d.jerk) : '';
  $('program-origin').value = show(info.home_tcp.map((v) => Math.round(v * 1000) / 1000));
  if (!state.programEdited) {
    $('program-text').value = [
      '(a square about the program zero, at home: mm, absolute)',
      'G21 G90 G17',
      'G0 X0 Y0 Z0',
      'G1 X60 Y0 F12000',
      'G3 X60 Y80 I0 J40',
      'G1 X-60 F9000',
      'G3 X-60 Y0 I0 J-40',
      'G1 Z-30 F3000',
      'G0 X0 Y0 Z0',
      'M2',
    ].join('\n');
  }
  clearProgram();
}

function clearProgram() {
  stop();
  state.program = null;
  if (pathLine) { scene.remove(pathLine); pathLine.geometry.dispose(); pathLine = null; }
  $('program-result').textContent = '';
  $('program-result').dataset.state = '';
  $('program-lines').innerHTML = '';
  $('program-play').hidden = true;
  drawProgram();
  state.dirty = true;
}

async function run() {
  const body = { program: $('program-text').value };
  for (const [key, id] of [['velocity', 'program-velocity'], ['acceleration', 'program-acceleration'],
    ['jerk', 'program-jerk'], ['origin', 'program-origin']]) {
    const text = $(id).value.trim();
    if (text === '') continue;
    const v = triple(text);
    if (!v) { fail(`${key}: three numbers a,b,c`); return; }
    body[key] = v;
  }
  const blend = Number($('program-blend').value), period = Number($('program-period').value);
  if (!(blend >= 0) || !(period > 0)) { fail('blend and period: a number (mm, ms), the period above 0'); return; }
  body.blend = blend / 1000;
  body.period = period / 1000;
  clearProgram();
  $('program-result').textContent = 'timing…';
  $('program-result').dataset.state = 'running';
  const r = await api('/api/program', {
    method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify(body),
  });
  if (!r.ok) { fail(r.body.error); return; }
  state.program = r.body;
  showProgram(r.body);
}

function fail(message) {
  $('program-result').innerHTML = '';
  const e = document.createElement('div');
  e.className = 'error';
  e.textContent = message;
  $('program-result').appendChild(e);
  $('program-result').dataset.state = 'error';
}

const mmPerMin = (v) => (v === null || v === undefined ? '—' : (v * 60000).toFixed(0));

function showProgram(p) {
  const n = p.t.length;
  const slowed = p.lines.filter((l) => l.programmed_feed !== null && l.allowed_feed !== null
    && l.allowed_feed < l.programmed_feed);
  const cost = p.jerk_cost === null ? '' : `, jerk-limited ${p.jerk_cost >= 0 ? '+' : ''}${(100 * p.jerk_cost).toFixed(1)} %`
    + ` (the third-order optimum ≥ ${p.third_order_lower_bound.toFixed(4)} s)`;
  const dwells = p.dwell_time > 0 ? `, ${p.dwell_time.toFixed(3)} s dwelling` : '';
  $('program-result').textContent = `${p.moves} moves, ${p.length.toFixed(4)} m, ${p.duration.toFixed(4)} s `
    + `(time-optimal without jerk ${p.second_order_optimum.toFixed(4)} s${cost}${dwells}), `
    + `${n} samples at ${(p.period * 1000).toPrecision(3)} ms; `
    + (slowed.length === 0 ? 'the joints allow every programmed feed'
      : `${slowed.length} line(s) where the joints allow less than programmed`);
  $('program-result').dataset.state = 'done';
  // the lines: programmed and allowed feeds, the arm that sets it
  const rows = ['<tr><th>line</th><th>code</th><th>programmed</th><th>allowed</th><th>arm</th><th>stop</th></tr>'];
  p.lines.forEach((l, i) => {
    const limited = slowed.includes(l);
    rows.push(`<tr data-index="${i}" class="${limited ? 'limited' : ''}" title="put the TCP at the line's start">`
      + `<td>${l.line}</td><td>${l.code}</td><td>${mmPerMin(l.programmed_feed)}</td>`
      + `<td>${mmPerMin(l.allowed_feed)}</td><td>${l.limited_by_arm ?? '—'}</td>`
      + `<td>${l.dwell !== null ? `G4 ${l.dwell} s` : l.exact_stop ? 'G61' : ''}</td></tr>`);
  });
  $('program-lines').innerHTML = `<caption>feeds in mm/min; red: the joints slow the line down</caption>${rows.join('')}`;
  $('program-lines').querySelectorAll('tr[data-index]').forEach((tr) => tr.addEventListener('click', () => {
    const l = p.lines[Number(tr.dataset.index)];
    const k = p.s.findIndex((s) => s >= l.from);
    if (k >= 0) moveTcp(p.tcp[k].slice());
  }));
  // the path in 3D
  const step = Math.max(1, Math.ceil(n / PATH_POINTS));
  const points = [];
  for (let k = 0; k < n; k += step) points.push(new THREE.Vector3(...p.tcp[k]));
  points.push(new THREE.Vector3(...p.tcp[n - 1]));
  pathLine = new THREE.Line(new THREE.BufferGeometry().setFromPoints(points),
    new THREE.LineBasicMaterial({ color: 0xff7a00 }));
  scene.add(pathLine);
  $('program-play').hidden = false;
  state.dirty = true;
  drawProgram();
}

// The TCP's speed (finite differences of the samples) against time, the
// programmed feed of each sample's line dashed, the slowed lines shaded.
export function drawProgram() {
  const c = $('program-plot'), ctx = c.getContext('2d');
  const W = c.width, H = c.height, L = 40, R = 8, T = 8, B = 22;
  ctx.fillStyle = '#fff'; ctx.fillRect(0, 0, W, H);
  const p = state.program;
  if (!p || p.t.length < 2) return;
  const n = p.t.length, duration = p.t[n - 1];
  const speed = new Float64Array(n);
  for (let k = 1; k < n; k++) {
    const a = p.tcp[k - 1], b = p.tcp[k];
    speed[k] = Math.hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]) / (p.t[k] - p.t[k - 1]);
  }
  speed[0] = speed[1];
  // the scale of the programmed feeds (rapids, at the joints' own speed,
  // run off the top), or of the speed when nothing is programmed
  const feeds = p.lines.map((l) => l.programmed_feed).filter((v) => v !== null);
  const top = (feeds.length > 0 ? Math.max(...feeds) : Math.max(1e-9, ...speed)) * 1.15;
  const X = (t) => L + (t / duration) * (W - L - R), Y = (v) => T + Math.max(0, 1 - v / top) * (H - T - B);
  // a line's span in time: from the first sample at its start to the last before its end
  let k = 0;
  for (const l of p.lines) {
    while (k < n && p.s[k] < l.from) k++;
    let e = k;
    while (e < n - 1 && p.s[e + 1] <= l.to) e++;
    const limited = l.programmed_feed !== null && l.allowed_feed !== null && l.allowed_feed < l.programmed_feed;
    if (limited) { ctx.fillStyle = '#fbe3e3'; ctx.fillRect(X(p.t[k]), T, X(p.t[e]) - X(p.t[k]), H - T - B); }
    if (l.programmed_feed !== null) {
      ctx.strokeStyle = '#888'; ctx.setLineDash([4, 3]); ctx.lineWidth = 1;
      ctx.beginPath(); ctx.moveTo(X(p.t[k]), Y(l.programmed_feed)); ctx.lineTo(X(p.t[e]), Y(l.programmed_feed)); ctx.stroke();
      ctx.setLineDash([]);
    }
  }
  ctx.strokeStyle = '#999'; ctx.strokeRect(L, T, W - L - R, H - T - B);
  ctx.strokeStyle = '#d06000'; ctx.lineWidth = 1.5; ctx.beginPath();
  const every = Math.max(1, Math.floor(n / (2 * (W - L - R))));
  for (let j = 0; j < n; j += every) { if (j === 0) ctx.moveTo(X(p.t[j]), Y(speed[j])); else ctx.lineTo(X(p.t[j]), Y(speed[j])); }
  ctx.stroke();
  if (playing) {
    ctx.strokeStyle = '#000'; ctx.beginPath(); ctx.moveTo(X(playing.at), T); ctx.lineTo(X(playing.at), H - B); ctx.stroke();
  }
  ctx.fillStyle = '#333'; ctx.font = '10px sans-serif';
  ctx.fillText(`${(top * 1000).toFixed(0)} mm/s`, 2, T + 8); ctx.fillText('0', 2, H - B);
  ctx.fillText(`TCP speed, programmed feed dashed; t = 0 … ${duration.toFixed(3)} s`, L, H - 8);
}

// Real time along the samples: the TCP set where the trajectory is now.
function play() {
  const p = state.program;
  if (!p) return;
  if (playing) { stop(); return; }
  playing = { started: performance.now(), at: 0, k: 0 };
  $('program-play').textContent = 'stop';
  const frame = () => {
    if (!playing || state.program !== p) return;
    playing.at = (performance.now() - playing.started) / 1000;
    while (playing.k < p.t.length - 1 && p.t[playing.k + 1] <= playing.at) playing.k++;
    moveTcp(p.tcp[playing.k].slice());
    drawProgram();
    if (playing.k >= p.t.length - 1) { stop(); return; }
    requestAnimationFrame(frame);
  };
  requestAnimationFrame(frame);
}

function stop() {
  playing = null;
  $('program-play').textContent = 'play';
  drawProgram();
}

$('program-run').addEventListener('click', run);
$('program-play').addEventListener('click', play);
$('program-text').addEventListener('input', () => { state.programEdited = true; });
$('program-file').addEventListener('change', async (ev) => {
  const file = ev.target.files[0];
  if (!file) return;
  $('program-text').value = await file.text();
  state.programEdited = true;
});
