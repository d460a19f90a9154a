// The replay page of `pushgrasp view` (viz/src/replay.cc inlines this after `import * as THREE`).
// W is z-up, metres. Everything drawn comes from the page's JSON (#replay-data): see
// viz/include/pushgrasp/viz/replay.h and apps/run.cc for what the log holds.

const state = { ready: false, step: -1, steps: 0, errors: [], renders: 0 };
window.__replay = state;
const fail = (message) => {
  state.errors.push(String(message));
  let box = document.getElementById('error');
  if (!box) {
    box = document.createElement('div');
    box.id = 'error';
    document.body.prepend(box);
  }
  box.textContent = 'The replay could not be shown: ' + message;
};
window.addEventListener('error', (e) => fail(e.message));
window.addEventListener('unhandledrejection', (e) => fail(e.reason));

const el = (tag, attrs = {}, ...children) => {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
};
const fmt = (x, digits = 1) => (typeof x === 'number' && isFinite(x) ? x.toFixed(digits) : '–');
const nth = (k) => (k === 1 ? 'every pixel' : `every ${k}${k === 2 ? 'nd' : k === 3 ? 'rd' : 'th'} pixel across and down`);
const v3 = (a) => new THREE.Vector3(a[0], a[1], a[2]);

const COLOURS = {
  background: 0x14141e,
  graspable: 0x28dc3c,
  rejected: 0xeb2828,
  chosen: 0xffffff,
  push: 0xffd700,
  heavy: 0xff8c00,
  failed: 0xff4040,
  robot: 0x6fa8ff,
  bed: 0xb0a080,
  container: 0xc080ff,
  truth: 0x00e5ff,
};

function decodeBase64(text, Type) {
  const bin = atob(text);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return new Type(bytes.buffer, 0, bytes.length / Type.BYTES_PER_ELEMENT);
}

function main() {
  const data = JSON.parse(document.getElementById('replay-data').textContent);
  if (data.format !== 'pushgrasp-replay') throw new Error('not a pushgrasp replay');
  const steps = data.steps;
  const scene3 = data.scene || null;
  const summary = data.summary || null;
  const run = data.run || {};
  state.steps = steps.length;

  // ---- page layout ----
  const app = document.getElementById('app');
  app.textContent = '';
  const runText = [
    run.scenario && `scenario ${run.scenario}`,
    run.seed !== undefined && `seed ${run.seed}`,
    run.camera && `camera ${run.camera}`,
    run.backend && `S1 ${run.backend}`,
    run.push !== undefined && (run.push ? 'pushing on' : 'pushing off'),
  ].filter(Boolean).join(' · ');
  let summaryText = 'no summary.json: the run did not finish';
  if (summary) {
    summaryText = `end: ${summary.stones_collected} of ${summary.stones_total} stones collected, ` +
      `${summary.grasps} grasps, ${summary.pushes} pushes, stop ${summary.stop_reason}` +
      (summary.stop_detail ? ` (${summary.stop_detail})` : '');
  }
  const notes = el('ul', { id: 'notes' });
  for (const n of data.notes || []) notes.append(el('li', { text: n }));
  if (!scene3) {
    notes.append(el('li', { text: 'The log has no trial line (a run folder from before log ' +
      'version 2): no bed, container, base pose, boxes in W or θ′ glyphs.' }));
  }
  const view = el('div', { id: 'view' });
  const labels = el('div', { id: 'labels' });
  view.append(labels);
  const stepTitle = el('h2', { id: 'step-title' });
  const reason = el('p', { id: 'reason' });
  const outcome = el('p', { id: 'outcome' });
  const lost = el('p', { id: 'lost', class: 'warn' });
  const missing = el('p', { id: 'missing', class: 'warn' });
  const theta = el('p', { id: 'theta' });
  const counts = el('div', { id: 'counts' });
  const cStones = el('b', { id: 'count-stones' });
  const cGrasps = el('b', { id: 'count-grasps' });
  const cPushes = el('b', { id: 'count-pushes' });
  const cStonesNote = el('span', { class: 'dim' });
  counts.append(el('span', { text: 'stones ' }), cStones, cStonesNote,
    el('span', { text: ' · grasps ' }), cGrasps, el('span', { text: ' · pushes ' }), cPushes);

  const layers = el('fieldset', { id: 'layers' }, el('legend', { text: 'show' }));
  const layerState = {};
  const addLayer = (key, text, on, colour) => {
    const box = el('input', { type: 'checkbox', id: 'layer-' + key });
    box.checked = on;
    layerState[key] = on;
    box.addEventListener('change', () => { layerState[key] = box.checked; refreshLayers(); });
    const label = el('label', { for: 'layer-' + key });
    if (colour !== undefined) {
      label.append(el('span', { class: 'swatch', style: `background:#${colour.toString(16).padStart(6, '0')}` }));
    }
    label.append(text);
    layers.append(el('div', {}, box, label));
  };
  addLayer('points', 'point cloud (segments in their colours)', true);
  addLayer('boxes', 'segment boxes: graspable / not', true, COLOURS.graspable);
  addLayer('theta', "θ′: executable / not / chosen", true, COLOURS.chosen);
  addLayer('push', 'push and the rod’s corridor', true, COLOURS.push);
  addLayer('memory', 'failed grasps (rings of ε_discard) / too heavy', true, COLOURS.failed);
  addLayer('robot', 'robot base, camera, views, container', true, COLOURS.robot);
  addLayer('labels', 'text labels', true);
  const hasTruth = steps.some((s) => Array.isArray(s.truth_stones) && s.truth_stones.length);
  if (hasTruth) addLayer('truth', 'true stones (simulator truth, never seen by the robot)', false, COLOURS.truth);

  const slider = el('input', { type: 'range', id: 'step', min: '0', max: String(Math.max(0, steps.length - 1)), value: '0' });
  slider.setAttribute('aria-label', 'step');
  const prev = el('button', { id: 'prev', title: 'step back (←)', text: '◀' });
  const play = el('button', { id: 'play', title: 'play / pause (space)', text: '▶ play' });
  const next = el('button', { id: 'next', title: 'step forward (→)', text: '▶' });
  const stepLabel = el('span', { id: 'step-label' });

  app.append(
    el('header', {}, el('h1', { text: data.title || 'pushgrasp replay' }),
      el('span', { id: 'run-info', text: runText }), el('span', { id: 'summary', text: summaryText })),
    notes,
    el('div', { id: 'main' }, view,
      el('aside', { id: 'side' }, stepTitle, counts, reason, theta, outcome, lost, missing, layers,
        el('p', { class: 'dim', text: 'Mouse: drag to orbit, right-drag or shift-drag to pan, ' +
          'wheel to zoom. Keys: ← → step, space play.' }),
        el('p', { class: 'dim', id: 'points-note' }))),
    el('footer', { id: 'timeline' }, prev, play, next, slider, stepLabel));

  // ---- renderer and camera ----
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    throw new Error('WebGL is not available in this browser (' + e.message + ')');
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(COLOURS.background);
  view.prepend(renderer.domElement);
  const world = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 50);
  camera.up.set(0, 0, 1);

  let frameScheduled = false;
  const bedCentre = scene3 && scene3.bed ? v3(scene3.bed.centre_W) : new THREE.Vector3(0.75, 0, 0.75);
  const controls = makeControls(renderer.domElement, camera, bedCentre.clone(), requestRender);
  controls.set(bedCentre.clone(), 1.05, 0.8, Math.PI + 0.5);

  function requestRender() {
    if (frameScheduled) return;
    frameScheduled = true;
    requestAnimationFrame(render);
  }
  const staticLabels = [];
  let labelSink = staticLabels;  // where addLabel puts its labels: the static scene's or a step's
  function render() {
    frameScheduled = false;
    const w = view.clientWidth, h = view.clientHeight;
    if (w > 0 && h > 0) {
      const size = renderer.getSize(new THREE.Vector2());
      if (size.x !== w || size.y !== h) {
        renderer.setSize(w, h, true);
        camera.aspect = w / h;
        camera.updateProjectionMatrix();
      }
    }
    renderer.render(world, camera);
    state.renders += 1;
    // The text labels: HTML over the canvas at their points' screen positions.
    const p = new THREE.Vector3();
    for (const item of [...staticLabels, ...(current ? current.labelItems : [])]) {
      p.copy(item.position).project(camera);
      const visible = layerState.labels && item.group.visible && p.z < 1 && Math.abs(p.x) < 1.2 && Math.abs(p.y) < 1.2;
      item.div.style.display = visible ? '' : 'none';
      if (visible) {
        item.div.style.left = `${((p.x + 1) / 2) * w}px`;
        item.div.style.top = `${((1 - p.y) / 2) * h}px`;
      }
    }
  }
  new ResizeObserver(requestRender).observe(view);

  // ---- drawing helpers ----
  const lineMaterials = new Map();
  const lineMaterial = (colour, opacity = 1, dashed = false) => {
    const key = `${colour}/${opacity}/${dashed}`;
    if (!lineMaterials.has(key)) {
      lineMaterials.set(key, dashed
        ? new THREE.LineDashedMaterial({ color: colour, dashSize: 0.01, gapSize: 0.008, transparent: opacity < 1, opacity })
        : new THREE.LineBasicMaterial({ color: colour, transparent: opacity < 1, opacity }));
    }
    return lineMaterials.get(key);
  };
  const segments = (points, colour, opacity = 1, dashed = false) => {
    const g = new THREE.BufferGeometry().setFromPoints(points);
    const l = new THREE.LineSegments(g, lineMaterial(colour, opacity, dashed));
    if (dashed) l.computeLineDistances();
    return l;
  };
  const BOX_EDGES = [[0, 1], [1, 3], [3, 2], [2, 0], [4, 5], [5, 7], [7, 6], [6, 4], [0, 4], [1, 5], [2, 6], [3, 7]];
  const boxLines = (corners, colour, opacity = 1, dashed = false) => {
    const pts = [];
    for (const [a, b] of BOX_EDGES) pts.push(corners[a], corners[b]);
    return segments(pts, colour, opacity, dashed);
  };
  // Corner k of an axis-aligned box [lo, hi] in a frame: bit 0 x, bit 1 y, bit 2 z.
  const boxCorners = (lo, hi, matrix) => {
    const out = [];
    for (let k = 0; k < 8; ++k) {
      const c = new THREE.Vector3(k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]);
      out.push(matrix ? c.applyMatrix4(matrix) : c);
    }
    return out;
  };
  const ring = (centre, radius, colour, z) => {
    const pts = [];
    const n = 40;
    for (let i = 0; i < n; ++i) {
      for (const j of [i, i + 1]) {
        const a = (2 * Math.PI * j) / n;
        pts.push(new THREE.Vector3(centre.x + radius * Math.cos(a), centre.y + radius * Math.sin(a), z));
      }
    }
    return segments(pts, colour);
  };
  const addLabel = (group, position, text, cls) => {
    const div = el('div', { class: 'label ' + (cls || ''), text });
    labels.append(div);
    labelSink.push({ group, position: position.clone(), div });
  };
  const planarPose = (base) => new THREE.Matrix4().makeRotationZ(base.yaw_rad).setPosition(base.x_m, base.y_m, 0);

  // ---- the static scene: bed and views ----
  const staticGroup = new THREE.Group();
  world.add(staticGroup);
  const robotStatic = new THREE.Group();
  staticGroup.add(robotStatic);
  if (scene3 && scene3.bed) {
    const b = scene3.bed;
    const c = v3(b.centre_W);
    const hx = b.length_m / 2, hy = b.width_m / 2, t = b.wall_thickness_m || 0.02;
    const zt = c.z + (b.wall_height_m || 0.06);
    const rect = (ex, ey, z) => {
      const q = [[-ex, -ey], [ex, -ey], [ex, ey], [-ex, ey]].map(([x, y]) => new THREE.Vector3(c.x + x, c.y + y, z));
      return [q[0], q[1], q[1], q[2], q[2], q[3], q[3], q[0]];
    };
    const pts = [...rect(hx, hy, c.z), ...rect(hx, hy, zt), ...rect(hx + t, hy + t, zt)];
    for (const [x, y] of [[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]]) {
      pts.push(new THREE.Vector3(c.x + x, c.y + y, c.z), new THREE.Vector3(c.x + x, c.y + y, zt));
    }
    staticGroup.add(segments(pts, COLOURS.bed));
    addLabel(staticGroup, new THREE.Vector3(c.x + hx + t, c.y - hy - t, zt), 'bed', 'bed');
  }
  if (scene3 && Array.isArray(scene3.views)) {
    scene3.views.forEach((v, i) => {
      const m = planarPose(v.base);
      const foot = new THREE.Vector3(0, 0, 0).applyMatrix4(m);
      const look = v3(v.look_at_W);
      robotStatic.add(segments([foot, look], COLOURS.robot, 0.35, true));
      robotStatic.add(ring(look, 0.015, COLOURS.robot, look.z));
      addLabel(robotStatic, look, `view ${i + 1}`, 'robot');
    });
  }

  // ---- one step ----
  const stepGroups = new Map();
  let current = null;
  function buildStep(i) {
    const s = steps[i];
    const g = { all: new THREE.Group(), labelItems: [] };
    labelSink = g.labelItems;
    for (const key of ['points', 'boxes', 'theta', 'push', 'memory', 'robot', 'truth']) {
      g[key] = new THREE.Group();
      g.all.add(g[key]);
    }
    const surface = scene3 && scene3.bed ? scene3.bed.centre_W[2] : bedCentre.z;
    // The point cloud.
    if (s.points && s.points.count > 0) {
      const q = decodeBase64(s.points.xyz_int16, Int16Array);
      const lab = s.points.labels && s.points.label_uint16 ? decodeBase64(s.points.label_uint16, Uint16Array) : null;
      const n = s.points.count;
      const pos = new Float32Array(3 * n), col = new Float32Array(3 * n);
      const o = s.points.origin, k = s.points.quantum_m;
      const palette = new Map();
      for (const seg of s.segment_colours || []) palette.set(seg.id, new THREE.Color(seg.colour));
      for (let j = 0; j < n; ++j) {
        const x = o[0] + k * q[3 * j], y = o[1] + k * q[3 * j + 1], z = o[2] + k * q[3 * j + 2];
        pos[3 * j] = x; pos[3 * j + 1] = y; pos[3 * j + 2] = z;
        const c = lab && lab[j] ? palette.get(lab[j]) : null;
        if (c) {
          col[3 * j] = c.r; col[3 * j + 1] = c.g; col[3 * j + 2] = c.b;
        } else {  // grey, lighter the higher above the bed
          const t = Math.min(1, Math.max(0, (z - surface + 0.03) / 0.12));
          const grey = (45 + 125 * t) / 255;
          col[3 * j] = col[3 * j + 1] = col[3 * j + 2] = grey;
        }
      }
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(pos, 3));
      geometry.setAttribute('color', new THREE.BufferAttribute(col, 3));
      g.points.add(new THREE.Points(geometry, new THREE.PointsMaterial({ size: 0.0045, vertexColors: true })));
    }
    // The camera of the frame (a small frustum).
    if (s.frame_camera) {
      const fc = s.frame_camera;
      const m = new THREE.Matrix4().compose(v3(fc.position_W),
        new THREE.Quaternion(fc.quaternion_W[1], fc.quaternion_W[2], fc.quaternion_W[3], fc.quaternion_W[0]),
        new THREE.Vector3(1, 1, 1));
      const d = 0.12;
      const corner = (u, v) => new THREE.Vector3(((u - fc.cx) / fc.fx) * d, ((v - fc.cy) / fc.fy) * d, d).applyMatrix4(m);
      const apex = new THREE.Vector3().applyMatrix4(m);
      const cs = [corner(0, 0), corner(fc.width, 0), corner(fc.width, fc.height), corner(0, fc.height)];
      const pts = [];
      for (let j = 0; j < 4; ++j) pts.push(apex, cs[j], cs[j], cs[(j + 1) % 4]);
      g.robot.add(segments(pts, COLOURS.robot));
      addLabel(g.robot, apex, 'camera', 'robot');
    }
    // The robot base (a 0.5 m square with its heading) and the container riding on it.
    if (s.base) {
      const m = planarPose(s.base);
      const sq = [[-0.25, -0.25], [0.25, -0.25], [0.25, 0.25], [-0.25, 0.25]].map(([x, y]) => new THREE.Vector3(x, y, 0.01).applyMatrix4(m));
      const pts = [sq[0], sq[1], sq[1], sq[2], sq[2], sq[3], sq[3], sq[0]];
      pts.push(new THREE.Vector3(0, 0, 0.01).applyMatrix4(m), new THREE.Vector3(0.4, 0, 0.01).applyMatrix4(m));
      g.robot.add(segments(pts, COLOURS.robot));
      addLabel(g.robot, new THREE.Vector3(0.4, 0, 0.01).applyMatrix4(m), 'robot base', 'robot');
      if (scene3 && scene3.container_B) {
        const cb = scene3.container_B, f = cb.floor_centre_B, h = cb.inner_m / 2;
        const corners = boxCorners([f[0] - h, f[1] - h, f[2]], [f[0] + h, f[1] + h, f[2] + cb.depth_m], m);
        g.robot.add(boxLines(corners, COLOURS.container));
        addLabel(g.robot, corners[7], 'container', 'container');
      }
    }
    // Segment boxes with their verdicts.
    for (const b of s.boxes_W || []) {
      const ok = b.verdict === 'graspable';
      const corners = b.corners_W.map(v3);
      g.boxes.add(boxLines(corners, ok ? COLOURS.graspable : COLOURS.rejected, b.verdict === 'too_small' ? 0.45 : 1));
      if (b.verdict !== 'too_small') {
        addLabel(g.boxes, corners[7], `#${b.segment}${ok ? '' : ' ' + b.verdict}`, ok ? 'ok' : 'bad');
      }
    }
    for (const b of s.boxes_centre_W || []) {  // an older log: centre and size only, no yaw
      if (!b.centre_W || !b.size_m) continue;
      const c = b.centre_W, z = b.size_m;
      const corners = boxCorners([c[0] - z[0] / 2, c[1] - z[1] / 2, c[2] - z[2] / 2], [c[0] + z[0] / 2, c[1] + z[1] / 2, c[2] + z[2] / 2]);
      const ok = b.verdict === 'graspable';
      g.boxes.add(boxLines(corners, ok ? COLOURS.graspable : COLOURS.rejected, 1, true));
      addLabel(g.boxes, corners[7], `#${b.segment} (yaw not logged)`, ok ? 'ok' : 'bad');
    }
    // theta' as gripper glyphs: two fingers across the closing axis, a palm bar, a wrist.
    (s.candidates || []).forEach((c, j) => {
      const chosen = j === s.chosen;
      const colour = chosen ? COLOURS.chosen : c.status === 'executable' ? COLOURS.graspable : COLOURS.rejected;
      const p = v3(c.position_W), x = v3(c.closing_W).normalize(), z = v3(c.approach_W).normalize();
      const top = p.clone().addScaledVector(z, -0.5 * (c.height_m || 0));
      const half = 0.5 * Math.max(c.opening_m || 0.03, 0.01) + 0.008;
      const palm = top.clone().addScaledVector(z, -0.02);
      const tipDepth = 0.5 * (c.height_m || 0.02) + 0.005;
      const pts = [];
      for (const side of [-1, 1]) {
        const f0 = palm.clone().addScaledVector(x, side * half);
        pts.push(f0, f0.clone().addScaledVector(z, 0.02 + tipDepth));
      }
      pts.push(palm.clone().addScaledVector(x, -half), palm.clone().addScaledVector(x, half));
      pts.push(palm, palm.clone().addScaledVector(z, -0.04));
      g.theta.add(segments(pts, colour));
      if (chosen) {
        const m = new THREE.Mesh(new THREE.SphereGeometry(0.006, 12, 8), new THREE.MeshBasicMaterial({ color: COLOURS.chosen }));
        m.position.copy(p);
        g.theta.add(m);
        addLabel(g.theta, palm.clone().addScaledVector(z, -0.04), 'chosen grasp', 'chosen');
      }
    });
    // The push: an arrow from the rod's start to its end, and the corridor the rod sweeps.
    if (s.decision === 'push' && s.push) {
      const a = v3(s.push.start), b = v3(s.push.end);
      const dir = b.clone().sub(a);
      const len = dir.length();
      if (len > 1e-6) {
        dir.normalize();
        g.push.add(new THREE.ArrowHelper(dir, a, len, COLOURS.push, Math.min(0.04, 0.4 * len), 0.025));
        const r = scene3 && scene3.rod_radius_m ? scene3.rod_radius_m : 0.012;
        const side = new THREE.Vector3(-dir.y, dir.x, 0).normalize().multiplyScalar(r);
        const q = [a.clone().add(side), b.clone().add(side), b.clone().sub(side), a.clone().sub(side)];
        const geometry = new THREE.BufferGeometry().setFromPoints([q[0], q[1], q[2], q[0], q[2], q[3]]);
        g.push.add(new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({ color: COLOURS.push, transparent: true, opacity: 0.3, side: THREE.DoubleSide, depthWrite: false })));
        g.push.add(segments([q[0], q[1], q[1], q[2], q[2], q[3], q[3], q[0]], COLOURS.push, 0.8));
        addLabel(g.push, b, `push (${s.push.kind})`, 'push');
      }
    }
    // Failure memory (rings of eps_discard) and the segments marked too heavy.
    const eps = scene3 && scene3.eps_discard_m ? scene3.eps_discard_m : 0.05;
    const heavyR = scene3 && scene3.heavy_match_m ? scene3.heavy_match_m : 0.04;
    for (const f of s.failed_W || []) {
      const p = v3(f);
      g.memory.add(ring(p, eps, COLOURS.failed, p.z));
      g.memory.add(segments([p.clone().add(new THREE.Vector3(-0.01, -0.01, 0)), p.clone().add(new THREE.Vector3(0.01, 0.01, 0)),
        p.clone().add(new THREE.Vector3(-0.01, 0.01, 0)), p.clone().add(new THREE.Vector3(0.01, -0.01, 0))], COLOURS.failed));

    }
    for (const f of s.too_heavy_W || []) {
      const p = v3(f);
      g.memory.add(ring(p, heavyR, COLOURS.heavy, p.z));
      g.memory.add(ring(p, heavyR * 0.8, COLOURS.heavy, p.z));
      const d = heavyR * 0.6;
      g.memory.add(segments([p.clone().add(new THREE.Vector3(-d, -d, 0)), p.clone().add(new THREE.Vector3(d, d, 0)),
        p.clone().add(new THREE.Vector3(-d, d, 0)), p.clone().add(new THREE.Vector3(d, -d, 0))], COLOURS.heavy));
      addLabel(g.memory, p, 'too heavy', 'heavy');
    }
    // The true stones (simulator), as their body-frame boxes.
    if (hasTruth && scene3 && Array.isArray(scene3.stones)) {
      const extent = new Map(scene3.stones.map((t) => [t.stone, t]));
      for (const t of s.truth_stones || []) {
        const e = extent.get(t.stone);
        if (!e) continue;
        const q = t.quaternion_W;
        const m = new THREE.Matrix4().compose(v3(t.position_W), new THREE.Quaternion(q[1], q[2], q[3], q[0]), new THREE.Vector3(1, 1, 1));
        const corners = boxCorners(e.min_S, e.max_S, m);
        g.truth.add(boxLines(corners, COLOURS.truth, 1, true));
        addLabel(g.truth, corners[7], `truth ${t.stone}`, 'truth');
      }
    }
    labelSink = staticLabels;
    return g;
  }

  function refreshLayers() {
    if (current) {
      for (const key of Object.keys(layerState)) if (current[key]) current[key].visible = layerState[key];
    }
    robotStatic.visible = layerState.robot;
    requestRender();
  }

  const outcomeText = (s) => {
    const o = s.outcome;
    if (s.decision === 'stop') return `The run stopped: ${s.stop || 'stop'}.`;
    if (s.decision === 'scan') return `Scan: move to view ${(s.next_view || 0) + 1}.`;
    if (!o) return 'No outcome logged: the run ended during this action.';
    if (o.skill === 'grasp') {
      return `Outcome: grasp ${o.grasp}, transport ${o.transport}, ` +
        (o.collected ? 'collected' : 'not collected') + ` (load ${fmt(o.load_N)} N).`;
    }
    if (o.skill === 'push') {
      return `Outcome: push ${o.push}, pushed ${fmt(100 * (o.pushed_m || 0))} cm, ` +
        `max force ${fmt(o.max_force_N)} N${o.too_heavy ? ', marked too heavy' : ''}.`;
    }
    return 'Outcome: ' + JSON.stringify(o);
  };

  function show(i) {
    if (!steps.length) return;
    i = Math.max(0, Math.min(steps.length - 1, i));
    if (current) {
      world.remove(current.all);
      for (const item of current.labelItems) item.div.style.display = 'none';
    }
    if (!stepGroups.has(i)) stepGroups.set(i, buildStep(i));
    current = stepGroups.get(i);
    world.add(current.all);
    refreshLayers();
    const s = steps[i];
    state.step = i;
    slider.value = String(i);
    let what = s.decision;
    if (s.decision === 'push' && s.push) what += ` (${s.push.kind})`;
    if (s.decision === 'stop' && s.stop) what += ` (${s.stop})`;
    stepTitle.textContent = `Step ${i + 1} of ${steps.length} · action ${s.file.slice(-3)} · ${what}`;
    stepLabel.textContent = `${i + 1} / ${steps.length}`;
    reason.textContent = 'Reason: ' + (s.reason || '–');
    theta.textContent = s.theta_prime !== undefined
      ? `θ′ ${s.theta_prime} hypotheses, ${s.theta_exec} executable; segments ` +
        Object.entries(s.segments || {}).map(([k, v]) => `${v} ${k}`).join(', ')
      : '';
    outcome.textContent = outcomeText(s);
    lost.textContent = (s.lost || []).map((l) => `Stone ${l.stone} left the ${l.from} (simulator truth).`).join(' ');
    missing.textContent = s.missing ? `${s.missing}: this step has no point cloud.` : '';
    missing.hidden = !s.missing;
    const c = s.counts;
    cStones.textContent = String(c.stones);
    cStonesNote.textContent = (run.stones_total !== undefined ? ` of ${run.stones_total}` : '') +
      (c.stones_truth ? ' (in the container)' : ' (by the robot’s sensors)');
    cGrasps.textContent = String(c.grasps);
    cPushes.textContent = String(c.pushes);
    const pts = s.points;
    document.getElementById('points-note').textContent = pts
      ? `Point cloud of ${s.file}.depth.png: ${pts.count} points, ${nth(pts.stride)} over the ` +
        `workspace, ${nth(pts.outside_stride)} elsewhere, quantised to ${1000 * pts.quantum_m} mm.`
      : '';
    requestRender();
  }

  // ---- timeline ----
  let timer = null;
  const stop = () => { if (timer) clearInterval(timer); timer = null; play.textContent = '▶ play'; };
  const start = () => {
    if (state.step >= steps.length - 1) show(0);
    timer = setInterval(() => { if (state.step >= steps.length - 1) stop(); else show(state.step + 1); }, 1200);
    play.textContent = '❚❚ pause';
  };
  slider.addEventListener('input', () => { stop(); show(Number(slider.value)); });
  prev.addEventListener('click', () => { stop(); show(state.step - 1); });
  next.addEventListener('click', () => { stop(); show(state.step + 1); });
  play.addEventListener('click', () => (timer ? stop() : start()));
  window.addEventListener('keydown', (e) => {
    if (e.target === slider) return;  // the slider has its own keys
    if (e.key === 'ArrowLeft') { stop(); show(state.step - 1); }
    else if (e.key === 'ArrowRight') { stop(); show(state.step + 1); }
    else if (e.key === ' ') { e.preventDefault(); timer ? stop() : start(); }
  });

  if (!steps.length) {
    stepTitle.textContent = 'The log holds no decision.';
    cStones.textContent = '0'; cGrasps.textContent = '0'; cPushes.textContent = '0';
    slider.disabled = true;
  }
  show(0);
  requestRender();
  state.ready = true;
}

// Orbit (left drag), pan (right drag, shift-drag or middle drag) and zoom (wheel) about a target,
// z up.
function makeControls(dom, camera, target, onChange) {
  let radius = 2, polar = 1, azimuth = 0;
  const update = () => {
    const s = Math.sin(polar);
    camera.position.set(target.x + radius * s * Math.cos(azimuth), target.y + radius * s * Math.sin(azimuth), target.z + radius * Math.cos(polar));
    camera.lookAt(target);
    onChange();
  };
  let drag = null;
  dom.addEventListener('contextmenu', (e) => e.preventDefault());
  dom.addEventListener('pointerdown', (e) => {
    drag = { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.button === 1 || e.shiftKey };
    dom.setPointerCapture(e.pointerId);
  });
  dom.addEventListener('pointerup', (e) => { drag = null; dom.releasePointerCapture(e.pointerId); });
  dom.addEventListener('pointermove', (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX; drag.y = e.clientY;
    if (drag.pan) {
      const scale = (2 * radius * Math.tan((camera.fov * Math.PI) / 360)) / Math.max(1, dom.clientHeight);
      const right = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 0);
      const up = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 1);
      target.addScaledVector(right, -dx * scale).addScaledVector(up, dy * scale);
    } else {
      azimuth -= dx * 0.006;
      polar = Math.min(Math.PI - 0.05, Math.max(0.05, polar - dy * 0.006));
    }
    update();
  });
  dom.addEventListener('wheel', (e) => {
    e.preventDefault();
    radius = Math.min(20, Math.max(0.05, radius * Math.exp(e.deltaY * 0.001)));
    update();
  }, { passive: false });
  return {
    set(t, r, p, a) { target.copy(t); radius = r; polar = p; azimuth = a; update(); },
  };
}

try {
  main();
} catch (e) {
  fail(e && e.message ? e.message : e);
  console.error(e);
}
