// The 2D plots: the workspace map of the (r, z) section and the radial sweep.
import { $, state } from './state.js';
import { api } from './api.js';

export const mapCanvas = $('map');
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
export function renderMapImage() {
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

export function mapFrame() {
  const m = state.map, W = mapCanvas.width, H = mapCanvas.height;
  const sr = W / (m.r[1] - m.r[0]), sz = H / (m.z[1] - m.z[0]);
  const s = Math.min(sr, sz);
  const w = (m.r[1] - m.r[0]) * s, h = (m.z[1] - m.z[0]) * s;
  return { s, x0: 0, y0: (H - h) / 2, w, h };
}

export function drawMap() {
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

$('map-field').addEventListener('change', () => { if (state.map) { renderMapImage(); drawMap(); } });

export async function loadMap() {
  const r = await api('/api/map?n=200');
  if (!r.ok) { $('map-info').textContent = r.body.error; return; }
  state.map = r.body;
  renderMapImage();
  drawMap();
}

// ------------------------------------------------------------ the sweep plot
export function drawSweep() {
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
