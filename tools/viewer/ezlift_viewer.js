// The ezlift viewer: the page module that `ezlift view` inlines into its HTML (viewer.html).
// It reads the scene from the JSON element #ezlift-data (written by tools/cli/view_command.cpp)
// and draws three linked views:
//   - the lifted space (x, y, ψ) in 3D (three.js): every zone's solid, the paths, start, goal,
//     and a movable ψ plane that cuts the solids;
//   - the plan view at time t: every zone's planar region for the active aircraft's heading ψ(t);
//   - the heading slice: the zones' cross-sections at the ψ of the slider.
// The zones' planar regions come from each zone's sampled range table ρ(α) (α = ψ − λ), so any
// range model the library has is drawn without a change here. Binary arrays are little-endian
// base64 strings. The page reports its state in #ezlift-status: "ok: N zones, K paths" or
// "error: ...".
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const TAU = 2 * Math.PI;
const ZONE_COLOR = '#d62728';
const ZONE_HIGHLIGHT = '#ff9f1c';
const PATH_COLORS = ['#1f77b4', '#2ca02c', '#9467bd', '#8c564b', '#e377c2', '#17becf', '#bcbd22', '#7f7f7f'];

// ---------------------------------------------------------------- data

function decode(base64, Type) {
  const bin = atob(base64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return new Type(bytes.buffer);
}

const data = JSON.parse(document.getElementById('ezlift-data').textContent);
// The page's frame: the arrays (meshes, range tables, paths) are in units of the domain's larger
// side from its lower-left corner; everything is drawn in that frame, and shown in LU.
const pageFrame = data.frame;
const toLocal = (x, y) => [(x - pageFrame.origin[0]) / pageFrame.scale, (y - pageFrame.origin[1]) / pageFrame.scale];
const toWorld = (u, v) => [pageFrame.origin[0] + u * pageFrame.scale, pageFrame.origin[1] + v * pageFrame.scale];
const worldDomain = data.domain;
const dom = {
  x: [toLocal(worldDomain.x[0], 0)[0], toLocal(worldDomain.x[1], 0)[0]],
  y: [toLocal(0, worldDomain.y[0])[1], toLocal(0, worldDomain.y[1])[1]],
};
const start = [...toLocal(data.start[0], data.start[1]), data.start[2]];
const goal = [...toLocal(data.goal[0], data.goal[1]), data.goal[2]];
const zones = data.zones.map((z) => ({
  name: z.name, model: z.model, center: toLocal(z.center[0], z.center[1]), worldCenter: z.center,
  params: z.params, maxRange: z.max_range / pageFrame.scale,
  rho: decode(z.rho, Float32Array),
  positions: decode(z.mesh.positions, Float32Array),
  indices: decode(z.mesh.indices, Uint32Array),
}));
const paths = data.paths.map((p, i) => {
  const st = decode(p.states, Float32Array);  // t, x, y, ψ (unwrapped) per sample
  const n = st.length / 4;
  const t = new Float64Array(n);
  for (let k = 0; k < n; ++k) t[k] = st[4 * k];
  return {
    name: p.name, planner: p.planner, checker: p.checker, length: p.length, duration: p.duration,
    verified: p.verified, problem: p.problem,
    margin: p.margin, states: st, t, n,
    closestZone: decode(p.closest_zone, Int32Array), closestRatio: decode(p.closest_ratio, Float32Array),
    color: PATH_COLORS[i % PATH_COLORS.length],
  };
});
const duration = Math.max(0, ...paths.map((p) => p.duration));

/// ρ(α) of zone z by linear interpolation in its periodic table.
function rhoAt(z, alpha) {
  const n = z.rho.length;
  let u = ((alpha % TAU) + TAU) % TAU / TAU * n;
  const i = Math.floor(u) % n;
  u -= Math.floor(u);
  return z.rho[i] * (1 - u) + z.rho[(i + 1) % n] * u;
}

/// The boundary of zone z's planar region for heading ψ: r(θ) = ρ(ψ − θ) about the centre.
function regionPolygon(z, psi, count = 144) {
  const pts = [];
  for (let k = 0; k < count; ++k) {
    const th = TAU * k / count;
    const r = rhoAt(z, psi - th);
    pts.push([z.center[0] + r * Math.cos(th), z.center[1] + r * Math.sin(th)]);
  }
  return pts;
}

/// True iff (x, y) lies in zone z's planar region for heading ψ.
function inRegion(z, x, y, psi) {
  const dx = x - z.center[0], dy = y - z.center[1];
  const d = Math.hypot(dx, dy);
  return d <= rhoAt(z, psi - Math.atan2(dy, dx));
}

/// The state (t, x, y, ψ) of path p at time t, and the index of the nearest sample.
function stateAt(p, t) {
  const st = p.states;
  if (t <= 0 || p.n === 1) return { x: st[1], y: st[2], psi: st[3], k: 0 };
  if (t >= p.t[p.n - 1]) { const k = p.n - 1; return { x: st[4 * k + 1], y: st[4 * k + 2], psi: st[4 * k + 3], k }; }
  let lo = 0, hi = p.n - 1;
  while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (p.t[mid] <= t) lo = mid; else hi = mid; }
  const f = (t - p.t[lo]) / (p.t[hi] - p.t[lo] || 1);
  const a = 4 * lo, b = 4 * hi;
  return {
    x: st[a + 1] + f * (st[b + 1] - st[a + 1]), y: st[a + 2] + f * (st[b + 2] - st[a + 2]),
    psi: st[a + 3] + f * (st[b + 3] - st[a + 3]), k: f < 0.5 ? lo : hi,
  };
}

const wrap = (a) => ((a % TAU) + TAU) % TAU;
const fmt = (v, d = 3) => (Number.isFinite(v) ? v.toFixed(d) : '∞');
function zoneText(z) {
  const params = Object.entries(z.params).map(([k, v]) => `${k} ${fmt(v, 4)}`).join(', ');
  return `${z.name}: ${z.model}\ncentre (${fmt(z.worldCenter[0])}, ${fmt(z.worldCenter[1])}) LU\n${params}`;
}

// ---------------------------------------------------------------- shared state and controls

const state = { t: 0, psi: 0, active: 0, playing: false, unwrap: false, cut: true, zones3d: true };
const initialView = parseHash();  // #view=...&t=...&psi=...&path=...&unwrap=1
const listeners = [];
const changed = () => listeners.forEach((f) => f());
const tooltip = document.getElementById('tooltip');
function showTooltip(text, ev) {
  if (!text) { tooltip.style.display = 'none'; return; }
  tooltip.textContent = text;
  tooltip.style.left = `${ev.clientX + 14}px`;
  tooltip.style.top = `${ev.clientY + 10}px`;
  tooltip.style.display = 'block';
}

function parseHash() {
  const h = new URLSearchParams(location.hash.slice(1));
  const num = (k) => (h.has(k) && Number.isFinite(Number(h.get(k))) ? Number(h.get(k)) : null);
  if (num('t') !== null) state.t = Math.min(1, Math.max(0, num('t'))) * duration;
  if (num('psi') !== null) state.psi = wrap(num('psi'));
  if (num('path') !== null && num('path') < paths.length) state.active = Math.max(0, Math.floor(num('path')));
  if (h.get('unwrap') === '1') state.unwrap = true;
  return h.get('view') || 'all';
}

function selectView(view) {
  const main = document.getElementById('views');
  main.className = view === 'all' ? 'layout-all' : 'layout-one';
  for (const id of ['lifted', 'plan', 'slice']) {
    document.getElementById(`view-${id}`).classList.toggle('shown', id === view);
  }
  for (const b of document.querySelectorAll('#tabs button')) b.classList.toggle('active', b.dataset.view === view);
  window.dispatchEvent(new Event('resize'));
}

// ---------------------------------------------------------------- 2D canvases

/// A canvas showing the domain, with a world → pixel transform kept fitted to its size.
class PlanCanvas {
  constructor(canvas, draw, hover) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.draw = draw;
    new ResizeObserver(() => this.render()).observe(canvas.parentElement);
    canvas.addEventListener('pointermove', (ev) => {
      const r = canvas.getBoundingClientRect();
      const [x, y] = this.toWorld(ev.clientX - r.left, ev.clientY - r.top);
      showTooltip(hover(x, y), ev);
    });
    canvas.addEventListener('pointerleave', () => showTooltip(null));
  }
  fit() {
    const dpr = window.devicePixelRatio || 1;
    const w = this.canvas.clientWidth, h = this.canvas.clientHeight;
    this.canvas.width = Math.max(1, Math.round(w * dpr));
    this.canvas.height = Math.max(1, Math.round(h * dpr));
    const pad = 28;
    const sx = dom.x[1] - dom.x[0], sy = dom.y[1] - dom.y[0];
    this.scale = Math.max(1e-9, Math.min((w - 2 * pad) / sx, (h - 2 * pad) / sy));
    this.ox = (w - this.scale * sx) / 2 - this.scale * dom.x[0];
    this.oy = (h + this.scale * sy) / 2 + this.scale * dom.y[0];
    this.ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  }
  px(x, y) { return [this.ox + this.scale * x, this.oy - this.scale * y]; }
  toWorld(u, v) { return [(u - this.ox) / this.scale, (this.oy - v) / this.scale]; }
  render() {
    if (!this.canvas.clientWidth) return;
    this.fit();
    const c = this.ctx;
    c.clearRect(0, 0, this.canvas.width, this.canvas.height);
    c.fillStyle = '#fff';
    c.fillRect(0, 0, this.canvas.width, this.canvas.height);
    this.draw(this);
  }
  polygon(pts, fill, stroke, width = 1) {
    const c = this.ctx;
    c.beginPath();
    pts.forEach(([x, y], i) => { const [u, v] = this.px(x, y); if (i) c.lineTo(u, v); else c.moveTo(u, v); });
    c.closePath();
    if (fill) { c.fillStyle = fill; c.fill(); }
    if (stroke) { c.strokeStyle = stroke; c.lineWidth = width; c.stroke(); }
  }
  domain() {
    const c = this.ctx;
    const [u0, v0] = this.px(dom.x[0], dom.y[1]);
    c.strokeStyle = '#000';
    c.lineWidth = 1.2;
    c.strokeRect(u0, v0, this.scale * (dom.x[1] - dom.x[0]), this.scale * (dom.y[1] - dom.y[0]));
    c.fillStyle = '#555';
    c.font = '11px sans-serif';
    c.textAlign = 'right';
    c.fillText(`x ∈ [${worldDomain.x[0]}, ${worldDomain.x[1]}] LU, y ∈ [${worldDomain.y[0]}, ${worldDomain.y[1]}] LU`,
      u0 + this.scale * (dom.x[1] - dom.x[0]), v0 + this.scale * (dom.y[1] - dom.y[0]) + 14);
    c.textAlign = 'left';
  }
  discs() {
    const c = this.ctx;
    c.setLineDash([4, 4]);
    c.strokeStyle = '#aaa';
    c.lineWidth = 1;
    for (const z of zones) {
      const [u, v] = this.px(z.center[0], z.center[1]);
      c.beginPath();
      c.arc(u, v, z.maxRange * this.scale, 0, TAU);
      c.stroke();
    }
    c.setLineDash([]);
  }
  path(p, upTo, width, alpha = 1) {
    const c = this.ctx;
    c.globalAlpha = alpha;
    c.strokeStyle = p.color;
    c.lineWidth = width;
    c.beginPath();
    const last = upTo === undefined ? p.n - 1 : upTo;
    for (let k = 0; k <= last; ++k) {
      const [u, v] = this.px(p.states[4 * k + 1], p.states[4 * k + 2]);
      if (k) c.lineTo(u, v); else c.moveTo(u, v);
    }
    c.stroke();
    c.globalAlpha = 1;
  }
  aircraft(x, y, psi, color, size = 11) {
    const c = this.ctx;
    const [u, v] = this.px(x, y);
    const a = -psi;  // canvas y points down
    const pt = (r, ang) => [u + r * Math.cos(a + ang), v + r * Math.sin(a + ang)];
    c.beginPath();
    c.moveTo(...pt(size, 0));
    c.lineTo(...pt(size * 0.7, 2.5));
    c.lineTo(...pt(size * 0.3, Math.PI));
    c.lineTo(...pt(size * 0.7, -2.5));
    c.closePath();
    c.fillStyle = color;
    c.fill();
    c.strokeStyle = '#000';
    c.lineWidth = 1;
    c.stroke();
  }
  endpoint(x, y, psi, label) {
    const c = this.ctx;
    const [u, v] = this.px(x, y);
    c.fillStyle = '#000';
    c.beginPath();
    c.arc(u, v, 4, 0, TAU);
    c.fill();
    if (psi !== null) {
      c.strokeStyle = '#000';
      c.lineWidth = 1.5;
      c.beginPath();
      c.moveTo(u, v);
      c.lineTo(u + 18 * Math.cos(psi), v - 18 * Math.sin(psi));
      c.stroke();
    }
    c.font = 'bold 11px sans-serif';
    const right = u + 6 + c.measureText(label).width < this.canvas.clientWidth;
    c.textAlign = right ? 'left' : 'right';
    c.fillText(label, right ? u + 6 : u - 6, v + 14);
    c.textAlign = 'left';
  }
  endpoints() {
    this.endpoint(start[0], start[1], start[2], 'start');
    this.endpoint(goal[0], goal[1], goal[2], goal[2] === null ? 'goal (any ψ)' : 'goal');
  }
}

function zoneHover(x, y, psi) {
  let best = null;
  for (const z of zones) {
    const d = Math.hypot(x - z.center[0], y - z.center[1]);
    if (d <= z.maxRange && (best === null || d < best.d)) best = { z, d, inside: inRegion(z, x, y, psi) };
  }
  if (!best) return null;
  return zoneText(best.z) + (best.inside ? `\n(x, y) is inside its region at ψ = ${fmt(psi)}` : '');
}

// -- plan view over time
const planReadout = document.getElementById('plan-readout');
const plan = new PlanCanvas(document.getElementById('plan-canvas'), (pc) => {
  const p = paths[state.active];
  const s = p ? stateAt(p, state.t) : { x: start[0], y: start[1], psi: start[2], k: 0 };
  const hi = p ? p.closestZone[s.k] : -1;
  pc.discs();
  zones.forEach((z, i) => {
    const pts = regionPolygon(z, s.psi);
    if (i === hi) pc.polygon(pts, 'rgba(255,159,28,0.55)', ZONE_HIGHLIGHT, 2.5);
    else pc.polygon(pts, 'rgba(214,39,40,0.40)', ZONE_COLOR, 1.2);
  });
  pc.domain();
  pc.endpoints();
  paths.forEach((q) => pc.path(q, undefined, 1.2, 0.45));
  paths.forEach((q) => pc.path(q, stateAt(q, state.t).k, 2.5));
  paths.forEach((q, i) => { if (i !== state.active) { const a = stateAt(q, state.t); pc.aircraft(a.x, a.y, a.psi, q.color, 8); } });
  if (p) pc.aircraft(s.x, s.y, s.psi, p.color, 12);
  let text = `t = ${fmt(state.t)} / ${fmt(duration)} TU`;
  if (p) {
    const [wx, wy] = toWorld(s.x, s.y);
    text += `   ${p.name}: (x, y) = (${fmt(wx)}, ${fmt(wy)}) LU, ψ = ${fmt(wrap(s.psi))} rad`;
    if (hi >= 0) {
      text += `\nclosest zone (smallest d/ρ): ${zones[hi].name} (${zones[hi].model}), d/ρ = ${fmt(p.closestRatio[s.k])}`;
    }
    if (p.margin !== null && p.margin !== undefined) text += `; path margin (min d/ρ over the path) ${fmt(p.margin, 4)}`;
  }
  planReadout.textContent = text;
}, (x, y) => {
  const p = paths[state.active];
  return zoneHover(x, y, p ? stateAt(p, state.t).psi : 0);
});

// -- heading slice
const sliceReadout = document.getElementById('slice-readout');
const slice = new PlanCanvas(document.getElementById('slice-canvas'), (pc) => {
  pc.discs();
  for (const z of zones) pc.polygon(regionPolygon(z, state.psi), 'rgba(214,39,40,0.45)', ZONE_COLOR, 1.2);
  pc.domain();
  pc.endpoints();
  const c = pc.ctx;
  let marks = 0;
  for (const p of paths) {
    pc.path(p, undefined, 1.5, 0.6);
    // The path's states whose heading is within 3° of the slice: where it crosses this plane.
    c.fillStyle = p.color;
    for (let k = 0; k < p.n; ++k) {
      const dpsi = Math.abs(wrap(p.states[4 * k + 3] - state.psi + Math.PI) - Math.PI);
      if (dpsi < 3 * Math.PI / 180) {
        const [u, v] = pc.px(p.states[4 * k + 1], p.states[4 * k + 2]);
        c.beginPath();
        c.arc(u, v, 3.5, 0, TAU);
        c.fill();
        ++marks;
      }
    }
  }
  sliceReadout.textContent = `ψ = ${fmt(state.psi)} rad (${fmt(state.psi * 180 / Math.PI, 1)}°): the positions where an aircraft ` +
    `flying with heading ψ is inside a zone\ndots: the paths' states with heading within 3° of ψ (${marks})`;
}, (x, y) => zoneHover(x, y, state.psi));

// ---------------------------------------------------------------- lifted 3D

const lifted = (() => {
  const host = document.getElementById('lifted-host');
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setClearColor(0xffffff, 1);
  renderer.localClippingEnabled = true;
  host.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  const sx = dom.x[1] - dom.x[0], sy = dom.y[1] - dom.y[0];
  const L = Math.max(sx, sy);
  const zs = L / TAU;  // ψ in rad → scene height: one turn of heading is as tall as the domain is wide
  const camera = new THREE.PerspectiveCamera(35, 1, L * 0.01, L * 100);
  camera.up.set(0, 0, 1);
  const cx = (dom.x[0] + dom.x[1]) / 2, cy = (dom.y[0] + dom.y[1]) / 2;
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.set(cx, cy, Math.PI * zs);
  // Until the user moves the camera, it frames the whole box (domain × one turn of ψ) from the
  // front-right, for the canvas's aspect.
  let userMoved = false;
  controls.addEventListener('start', () => { userMoved = true; });
  function fitCamera() {
    const radius = 0.5 * Math.hypot(sx, sy, TAU * zs);
    const half = THREE.MathUtils.degToRad(camera.fov / 2);
    const fit = Math.min(Math.tan(half), Math.tan(half) * camera.aspect);
    const dist = 1.1 * radius / Math.sin(Math.atan(fit));
    const dir = new THREE.Vector3(0.55, -0.7, 0.45).normalize();
    camera.position.copy(controls.target).addScaledVector(dir, dist);
    controls.update();
  }
  scene.add(new THREE.AmbientLight(0xffffff, 0.9));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(1, -2, 3);
  scene.add(sun);
  const fill = new THREE.DirectionalLight(0xffffff, 0.6);
  fill.position.set(-2, 1, -1);
  scene.add(fill);

  const cutPlane = new THREE.Plane(new THREE.Vector3(0, 0, -1), 0);
  // With ψ unwrapped, the solids' copies are cut to the paths' range of ψ.
  const lowPlane = new THREE.Plane(new THREE.Vector3(0, 0, 1), 1e9);
  const highPlane = new THREE.Plane(new THREE.Vector3(0, 0, -1), 1e9);
  const zoneGroup = new THREE.Group();
  zoneGroup.scale.set(1, 1, zs);
  scene.add(zoneGroup);
  const zoneMeshes = zones.map((z, i) => {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(z.positions, 3));
    g.setIndex(new THREE.BufferAttribute(z.indices, 1));
    g.computeVertexNormals();
    const m = new THREE.Mesh(g, new THREE.MeshPhongMaterial({
      color: ZONE_COLOR, flatShading: true, side: THREE.DoubleSide, clippingPlanes: [cutPlane, lowPlane, highPlane], shininess: 20,
    }));
    m.userData.zone = i;
    zoneGroup.add(m);
    return m;
  });

  // The cut: the ψ plane (translucent) and every zone's exact cross-section outline on it.
  const planeMesh = new THREE.Mesh(new THREE.PlaneGeometry(sx, sy),
    new THREE.MeshBasicMaterial({ color: 0x3366cc, transparent: true, opacity: 0.12, side: THREE.DoubleSide, depthWrite: false }));
  planeMesh.position.set(cx, cy, 0);
  scene.add(planeMesh);
  const outline = new THREE.Group();
  scene.add(outline);
  const outlineMaterial = new THREE.LineBasicMaterial({ color: 0x7a0000 });

  // Frame: the domain box over one turn of heading (or the unwrapped range), and labels.
  const frame = new THREE.Group();
  scene.add(frame);
  function label(text, x, y, z) {
    const cv = document.createElement('canvas');
    cv.width = 128; cv.height = 48;
    const c = cv.getContext('2d');
    c.font = '28px sans-serif';
    c.fillStyle = '#333';
    c.textAlign = 'center';
    c.textBaseline = 'middle';
    c.fillText(text, 64, 24);
    const sp = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(cv), depthTest: false }));
    sp.position.set(x, y, z);
    sp.scale.set(L * 0.16, L * 0.06, 1);
    frame.add(sp);
  }
  const pathGroup = new THREE.Group();
  scene.add(pathGroup);
  const tubeRadius = L * 0.005;
  function tube(points, color) {
    if (points.length < 2) return;
    const curve = new THREE.CurvePath();
    for (let i = 1; i < points.length; ++i) curve.add(new THREE.LineCurve3(points[i - 1], points[i]));
    const g = new THREE.TubeGeometry(curve, Math.max(2, points.length - 1), tubeRadius, 6, false);
    pathGroup.add(new THREE.Mesh(g, new THREE.MeshPhongMaterial({ color })));
  }
  function ball(x, y, psi, color, r = 2.2) {
    const m = new THREE.Mesh(new THREE.SphereGeometry(tubeRadius * r, 16, 12), new THREE.MeshPhongMaterial({ color }));
    m.position.set(x, y, psi * zs);
    pathGroup.add(m);
  }
  const aircraft = new THREE.Mesh(new THREE.ConeGeometry(tubeRadius * 2.5, tubeRadius * 8, 12),
    new THREE.MeshPhongMaterial({ color: 0x000000 }));
  scene.add(aircraft);

  // With ψ unwrapped the solids repeat every 2π (heading is periodic): copies sharing the meshes.
  const zoneCopies = new THREE.Group();
  scene.add(zoneCopies);
  let raycastTargets = zoneMeshes;

  function rebuild() {
    frame.clear();
    pathGroup.clear();
    zoneCopies.clear();
    raycastTargets = zoneMeshes.slice();
    let lo = 0, hi = TAU;
    if (state.unwrap) {
      for (const p of paths) for (let k = 0; k < p.n; ++k) { lo = Math.min(lo, p.states[4 * k + 3]); hi = Math.max(hi, p.states[4 * k + 3]); }
      for (let turn = Math.floor(lo / TAU); turn < Math.ceil(hi / TAU); ++turn) {
        if (turn === 0) continue;
        const copy = zoneGroup.clone();
        copy.position.z = turn * TAU * zs;
        zoneCopies.add(copy);
        copy.traverse((o) => { if (o.isMesh) raycastTargets.push(o); });
      }
    }
    lowPlane.constant = state.unwrap ? -lo * zs : 1e9;
    highPlane.constant = state.unwrap ? hi * zs : 1e9;
    const box = new THREE.LineSegments(new THREE.EdgesGeometry(new THREE.BoxGeometry(sx, sy, (hi - lo) * zs)),
      new THREE.LineBasicMaterial({ color: 0x888888 }));
    box.position.set(cx, cy, (lo + hi) / 2 * zs);
    frame.add(box);
    label('x', cx, dom.y[0] - 0.08 * L, lo * zs);
    label('y', dom.x[1] + 0.08 * L, cy, lo * zs);
    const rad = (v) => `ψ ${fmt(Math.abs(v) < 0.005 ? 0 : v, 2)}`;
    label(state.unwrap ? rad(lo) : 'ψ = 0', dom.x[0] - 0.1 * L, dom.y[0], lo * zs);
    label(state.unwrap ? rad(hi) : 'ψ = 2π', dom.x[0] - 0.1 * L, dom.y[0], hi * zs);
    for (const p of paths) {
      let run = [];
      let prevTurn = null;
      for (let k = 0; k < p.n; ++k) {
        const psi = p.states[4 * k + 3];
        const turn = state.unwrap ? 0 : Math.floor(psi / TAU);
        const shown = state.unwrap ? psi : psi - turn * TAU;
        if (prevTurn !== null && turn !== prevTurn) { tube(run, p.color); run = []; }
        prevTurn = turn;
        run.push(new THREE.Vector3(p.states[4 * k + 1], p.states[4 * k + 2], shown * zs));
      }
      tube(run, p.color);
    }
    const shownPsi = (psi) => (state.unwrap ? psi : wrap(psi));
    ball(start[0], start[1], shownPsi(start[2]), 0x000000);
    if (goal[2] === null) {
      const g = new THREE.Mesh(new THREE.CylinderGeometry(tubeRadius, tubeRadius, (hi - lo) * zs, 8),
        new THREE.MeshPhongMaterial({ color: 0x000000 }));
      g.rotation.x = Math.PI / 2;
      g.position.set(goal[0], goal[1], (lo + hi) / 2 * zs);
      pathGroup.add(g);
    } else {
      ball(goal[0], goal[1], shownPsi(goal[2]), 0x000000);
    }
  }

  function update() {
    const c = state.psi * zs;
    cutPlane.constant = state.cut ? c : 1e9;
    planeMesh.position.z = c;
    outline.clear();
    for (const z of zones) {
      const pts = regionPolygon(z, state.psi).map(([x, y]) => new THREE.Vector3(x, y, c));
      outline.add(new THREE.LineLoop(new THREE.BufferGeometry().setFromPoints(pts), outlineMaterial));
    }
    zoneGroup.visible = state.zones3d;
    zoneCopies.visible = state.zones3d;
    const p = paths[state.active];
    aircraft.visible = Boolean(p);
    if (p) {
      const s = stateAt(p, state.t);
      const psi = state.unwrap ? s.psi : wrap(s.psi);
      aircraft.position.set(s.x, s.y, psi * zs);
      // The cone points along the direction of flight in the lifted frame: (cos ψ, sin ψ, ψ').
      aircraft.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0),
        new THREE.Vector3(Math.cos(s.psi), Math.sin(s.psi), 0).normalize());
    }
  }

  function resize() {
    const w = host.clientWidth, h = host.clientHeight;
    if (!w || !h) return;
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setSize(w, h, false);
    renderer.domElement.style.width = '100%';
    renderer.domElement.style.height = '100%';
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    if (!userMoved) fitCamera();
  }
  new ResizeObserver(() => { resize(); render(); }).observe(host);
  function render() { renderer.render(scene, camera); }
  controls.addEventListener('change', render);

  const raycaster = new THREE.Raycaster();
  renderer.domElement.addEventListener('pointermove', (ev) => {
    const r = renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2((ev.clientX - r.left) / r.width * 2 - 1, -((ev.clientY - r.top) / r.height) * 2 + 1);
    raycaster.setFromCamera(ndc, camera);
    const hits = state.zones3d ? raycaster.intersectObjects(raycastTargets, false) : [];
    const hit = hits.find((h) => (!state.cut || h.point.z <= state.psi * zs) &&
      h.point.z >= -lowPlane.constant && h.point.z <= highPlane.constant);
    showTooltip(hit ? zoneText(zones[hit.object.userData.zone]) : null, ev);
  });
  renderer.domElement.addEventListener('pointerleave', () => showTooltip(null));

  rebuild();
  /// The pixel (client coordinates) of a point (x, y, ψ) of the lifted space.
  function clientPoint(x, y, psi) {
    const v = new THREE.Vector3(x, y, psi * zs).project(camera);
    const r = renderer.domElement.getBoundingClientRect();
    return [r.left + (v.x + 1) / 2 * r.width, r.top + (1 - v.y) / 2 * r.height];
  }
  return { rebuild, update, render, resize, clientPoint, canvas: renderer.domElement, gl: renderer.getContext() };
})();

// ---------------------------------------------------------------- wiring

function renderAll() {
  lifted.update();
  lifted.render();
  plan.render();
  slice.render();
}
listeners.push(renderAll);

const timeSlider = document.getElementById('time');
const psiSlider = document.getElementById('psi');
function syncSliders() {
  timeSlider.value = duration > 0 ? Math.round(state.t / duration * 1000) : 0;
  psiSlider.value = Math.round(state.psi / TAU * 1000);
}
timeSlider.addEventListener('input', () => { state.t = timeSlider.value / 1000 * duration; changed(); });
psiSlider.addEventListener('input', () => { state.psi = psiSlider.value / 1000 * TAU; changed(); });
const playButton = document.getElementById('play');
let lastFrame = null;
function animate(now) {
  if (!state.playing) return;
  if (lastFrame !== null) {
    state.t += (now - lastFrame) / 1000 * duration / 10;  // the whole flight in 10 s
    if (state.t >= duration) { state.t = duration; state.playing = false; playButton.textContent = '▶ play'; }
    syncSliders();
    changed();
  }
  lastFrame = now;
  if (state.playing) requestAnimationFrame(animate);
}
playButton.addEventListener('click', () => {
  state.playing = !state.playing;
  playButton.textContent = state.playing ? '⏸ pause' : '▶ play';
  if (state.playing) {
    if (state.t >= duration) state.t = 0;
    lastFrame = null;
    requestAnimationFrame(animate);
  }
});
for (const [id, key, rebuild] of [['unwrap', 'unwrap', true], ['cut', 'cut', false], ['zones3d', 'zones3d', false]]) {
  const box = document.getElementById(id);
  box.checked = state[key];
  box.addEventListener('change', () => { state[key] = box.checked; if (rebuild) lifted.rebuild(); changed(); });
}
for (const b of document.querySelectorAll('#tabs button')) {
  b.addEventListener('click', () => { history.replaceState(null, '', `#view=${b.dataset.view}`); selectView(b.dataset.view); });
}

// Legend: the paths (the active one drives the plan view's zones) and the zones.
const legend = document.getElementById('legend');
paths.forEach((p, i) => {
  const item = document.createElement('label');
  const radio = document.createElement('input');
  radio.type = 'radio';
  radio.name = 'active-path';
  radio.checked = i === state.active;
  radio.addEventListener('change', () => { state.active = i; changed(); });
  const sw = document.createElement('span');
  sw.className = 'swatch';
  sw.style.background = p.color;
  item.append(radio, sw, `${p.name} (${p.planner}, ${p.checker}; length ${fmt(p.length)} LU, ${fmt(p.duration)} TU; ` +
    `${p.verified ? 'verified' : 'FAILS verification: ' + p.problem})`);
  if (!p.verified) item.style.color = '#b00';
  legend.append(item);
});
const zoneItem = document.createElement('span');
const zsw = document.createElement('span');
zsw.className = 'swatch';
zsw.style.background = ZONE_COLOR;
zoneItem.append(zsw, `${zones.length} zones (${[...new Set(zones.map((z) => z.model))].join(', ') || 'none'}; meshes within ` +
  `${data.mesh_max_error} LU); highlighted: the active aircraft's closest zone (smallest d/ρ) · hover a zone for its model`);
legend.append(zoneItem);

syncSliders();
selectView(initialView);
lifted.resize();
renderAll();
if (!lifted.gl || lifted.gl.isContextLost()) throw new Error('no WebGL context');

/// With #selftest=1 (the browser tests): hovering zone 0 in each view shown gives its tooltip, and
/// play advances the time. Returns the failures.
async function selfTest() {
  const failures = [];
  if (state.cut && state.psi < 0.5) { state.psi = Math.PI; syncSliders(); changed(); }  // solids to hover
  await new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve)));  // laid out
  const z = zones[0];
  const hover = (target, x, y) => {
    target.dispatchEvent(new PointerEvent('pointermove', { clientX: x, clientY: y, bubbles: true }));
    return tooltip.style.display === 'block' ? tooltip.textContent : '';
  };
  if (z) {
    for (const [name, pc] of [['plan', plan], ['slice', slice]]) {
      if (!pc.canvas.clientWidth) continue;  // not shown
      const r = pc.canvas.getBoundingClientRect();
      const [u, v] = pc.px(z.center[0], z.center[1]);
      const text = hover(pc.canvas, r.left + u, r.top + v);
      if (!text.startsWith(`${z.name}: ${z.model}`)) failures.push(`hover ${name}: '${text}'`);
    }
    // The lifted view: the ray to a point inside zone 0's solid (halfway up to the cut, half its
    // widest range from the centre, opposite the cusp) hits a zone's solid.
    if (lifted.canvas.clientWidth) {
      const h = state.psi / 2, r = rhoAt(z, Math.PI) / 2;
      const [x, y] = lifted.clientPoint(z.center[0] + r * Math.cos(h + Math.PI), z.center[1] + r * Math.sin(h + Math.PI), h);
      const text = hover(lifted.canvas, x, y);
      if (!/^ez_\d+: /.test(text)) failures.push(`hover lifted: '${text}'`);
    }
    showTooltip(null);
  }
  if (paths.length && duration > 0) {
    const saved = state.t;
    const t0 = state.t = 0;
    playButton.click();
    // Two animation frames 100 ms apart, called directly (headless browsers pace their frames
    // as they please): the time and its slider advance by a hundredth of the flight.
    animate(1000);
    animate(1100);
    if (state.playing) playButton.click();
    if (!(state.t > t0) || Number(timeSlider.value) === 0) failures.push('play did not advance the time');
    state.t = saved;
    syncSliders();
    changed();
  }
  return failures;
}

const plural = (n, w) => `${n} ${w}${n === 1 ? '' : 's'}`;
let summary = `ok: ${plural(zones.length, 'zone')}, ${plural(paths.length, 'path')}`;
if (new URLSearchParams(location.hash.slice(1)).get('selftest') === '1') {
  const failures = await selfTest();
  if (failures.length) throw new Error(`selftest: ${failures.join('; ')}`);
  summary += ' (selftest passed)';
}
if (window.ezliftErrors.length === 0) {
  const status = document.getElementById('ezlift-status');
  status.textContent = summary;
  status.className = 'ok';
}
