// The 3D view (three.js): the robot drawn with instanced meshes, its ghost at
// home, the other solutions, the TCP handle, the camera's orbit.
import * as THREE from './vendor/three.module.min.js';
import { $, state, stats } from './state.js';

const ARM_COLORS = [0xe02020, 0x18a818, 0x2050e0];

export const canvas = $('view');
// no multisampling: with software WebGL (no GPU) it costs more than the
// rest of a frame together
export const renderer = new THREE.WebGLRenderer({ canvas, antialias: false, powerPreference: 'high-performance' });
const FULL_RESOLUTION = Math.min(window.devicePixelRatio || 1, 2);
// While a gesture moves the view or the TCP, frames are drawn at this
// fraction of the resolution (with software WebGL the pixels are most of a
// frame's cost); on release the view is drawn again at full resolution.
const MOVING_RESOLUTION = 0.6;
renderer.setPixelRatio(FULL_RESOLUTION);
export function moving(on) {
  const ratio = on ? FULL_RESOLUTION * MOVING_RESOLUTION : FULL_RESOLUTION;
  if (renderer.getPixelRatio() !== ratio) {
    renderer.setPixelRatio(ratio);
    resize();
  }
}
renderer.setClearColor(0xffffff);
export const scene = new THREE.Scene();
export const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 100);
camera.up.set(0, 0, 1);
scene.add(new THREE.AmbientLight(0xffffff, 1.9));
const sun = new THREE.DirectionalLight(0xffffff, 1.2);
sun.position.set(2, -3, 5);
scene.add(sun);

const grid = new THREE.GridHelper(4, 20, 0xcccccc, 0xe6e6e6);
grid.rotation.x = Math.PI / 2;
scene.add(grid);

export const orbit = { azimuth: -1.0, elevation: 0.45, distance: 5, target: new THREE.Vector3(0.6, 0, 0) };
export function placeCamera() {
  const o = orbit;
  const ce = Math.cos(o.elevation);
  camera.position.set(
    o.target.x + o.distance * ce * Math.cos(o.azimuth),
    o.target.y + o.distance * ce * Math.sin(o.azimuth),
    o.target.z + o.distance * Math.sin(o.elevation));
  camera.lookAt(o.target);
  state.dirty = true;
}

export function resize() {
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
export class RobotView {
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

export const live = new RobotView(1, true);
export const ghost = new RobotView(0.22, false);
export const others = [];
export const handle = new THREE.Mesh(UNIT_SPHERE, new THREE.MeshBasicMaterial({
  color: 0xffc000, transparent: true, opacity: 0.85, depthTest: false }));
handle.renderOrder = 10;
scene.add(handle);
export const dragPlane = new THREE.Plane();
export const raycaster = new THREE.Raycaster();

function render() {
  const t0 = performance.now();
  renderer.render(scene, camera);
  stats.renderMs += performance.now() - t0;
  stats.frames += 1;
}

export function tick() {
  stats.ticks += 1;
  if (state.dirty) {
    state.dirty = false;
    render();
  }
  requestAnimationFrame(tick);
}

export function fitView(info) {
  const sc = info.scale;
  const h = info.home_tcp;
  orbit.target.set(0.5 * Math.hypot(h[0], h[1]), 0, 0.5 * (h[2] + info.home_scene.column.top) - 0.1 * sc);
  orbit.distance = 1.6 * sc + 0.9 * Math.hypot(h[0], h[1]);
  orbit.azimuth = -1.0; orbit.elevation = 0.45;
  placeCamera();
}

// Where the TCP handle is on the screen (for tests and scripts).
export function handleOnScreen() {
  const v = handle.position.clone().project(camera);
  const r = canvas.getBoundingClientRect();
  return { x: r.left + (v.x + 1) / 2 * r.width, y: r.top + (1 - v.y) / 2 * r.height };
}
