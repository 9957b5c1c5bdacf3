// The page tec-view writes: a point cloud coloured by a chosen field, the agent's path with a
// time slider that replays the coverage growing step by step, the line L⊥ at the current
// step, the metric curve, the run's parameters and history. Everything it shows is embedded
// in the page (#tec-data); it loads nothing.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const COLORMAPS = {
  // The same anchors as tec-eval's renderings (lib/tec/eval/plot.cpp).
  coolwarm: [[0.23, 0.30, 0.75], [0.87, 0.87, 0.87], [0.86, 0.0, 0.0]],
  viridis: [[0.27, 0.00, 0.33], [0.23, 0.32, 0.55], [0.13, 0.57, 0.55], [0.37, 0.79, 0.38], [0.99, 0.91, 0.14]],
  'grey-red': [[0.75, 0.75, 0.75], [1.0, 0.0, 0.0]],
};

function colormap(name, t) {
  const a = COLORMAPS[name] || COLORMAPS.viridis;
  t = Number.isFinite(t) ? Math.min(1, Math.max(0, t)) : 0;
  const pos = t * (a.length - 1);
  const i = Math.min(Math.floor(pos), a.length - 2);
  const f = pos - i;
  return [0, 1, 2].map((k) => a[i][k] + f * (a[i + 1][k] - a[i][k]));
}

function decode(buffer) {
  const bin = atob(buffer.b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  if (buffer.dtype === 'f32') return new Float32Array(bytes.buffer);
  if (buffer.dtype === 'u32') return new Uint32Array(bytes.buffer);
  if (buffer.dtype === 'u8') return bytes;
  throw new Error('unknown buffer type ' + buffer.dtype);
}

function element(tag, attrs = {}, text = '') {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

function main() {
  const data = JSON.parse(document.getElementById('tec-data').textContent);
  const buffers = {};
  for (const [name, b] of Object.entries(data.buffers)) buffers[name] = decode(b);
  const positions = buffers.positions;
  const n = positions.length / 3;

  // Scene: the cloud centred at the origin, the camera along the least-spread axis given.
  const view = document.getElementById('view');
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  view.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xffffff);
  const c = data.center, size = data.size;
  const geometry = new THREE.BufferGeometry();
  const centred = new Float32Array(positions.length);
  for (let i = 0; i < n; ++i) for (let k = 0; k < 3; ++k) centred[3 * i + k] = positions[3 * i + k] - c[k];
  geometry.setAttribute('position', new THREE.BufferAttribute(centred, 3));
  const colors = new Float32Array(3 * n);
  geometry.setAttribute('color', new THREE.BufferAttribute(colors, 3));
  const material = new THREE.PointsMaterial({ size: data.point_size, vertexColors: true, sizeAttenuation: true });
  scene.add(new THREE.Points(geometry, material));
  const camera = new THREE.PerspectiveCamera(35, 1, size * 1e-3, size * 100);
  const eye = data.view;
  const dist = 1.6 * size;
  camera.position.set(-eye[0] * dist, -eye[1] * dist, -eye[2] * dist);
  camera.up.set(data.up[0], data.up[1], data.up[2]);
  camera.lookAt(0, 0, 0);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.set(0, 0, 0);
  controls.update();

  // The trajectory, the agent and L⊥.
  const traj = data.trajectory;
  const steps = traj ? traj.steps : 0;
  let pathLine = null, agent = null, normalLine = null;
  const path = traj ? buffers.path : null, normals = traj ? buffers.normal : null;
  if (traj) {
    const p = new Float32Array(path.length);
    for (let i = 0; i < steps; ++i) for (let k = 0; k < 3; ++k) p[3 * i + k] = path[3 * i + k] - c[k];
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(p, 3));
    pathLine = new THREE.Line(g, new THREE.LineBasicMaterial({ color: 0x000000 }));
    scene.add(pathLine);
    agent = new THREE.Mesh(new THREE.SphereGeometry(traj.radius * 0.5, 16, 12), new THREE.MeshBasicMaterial({ color: 0x7b2cbf }));
    scene.add(agent);
    const lg = new THREE.BufferGeometry();
    lg.setAttribute('position', new THREE.BufferAttribute(new Float32Array(6), 3));
    normalLine = new THREE.Line(lg, new THREE.LineBasicMaterial({ color: 0x2a9d8f }));
    scene.add(normalLine);
    const start = new THREE.Mesh(new THREE.SphereGeometry(traj.radius * 0.4, 16, 12), new THREE.MeshBasicMaterial({ color: 0x00b000 }));
    start.position.set(p[0], p[1], p[2]);
    scene.add(start);
  }

  // The sponge's true contact (a tec-track simulate log), orange.
  if (buffers.contact && buffers.contact.length) {
    const q = new Float32Array(buffers.contact.length);
    for (let i = 0; i < q.length; ++i) q[i] = buffers.contact[i] - c[i % 3];
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(q, 3));
    scene.add(new THREE.Points(g, new THREE.PointsMaterial({ color: 0xff8800, size: data.point_size * 0.6, sizeAttenuation: true })));
  }

  // Coverage replayed from the footprints: touches per step (CSR), counted up to the step.
  const touchPtr = buffers.touch_ptr, touchIdx = buffers.touch_idx;
  const counts = touchPtr ? new Float32Array(n) : null;
  let countedTo = -1;  // counts hold steps 0..countedTo
  function countTo(t) {
    if (t < countedTo) {
      counts.fill(0);
      countedTo = -1;
    }
    for (let s = countedTo + 1; s <= t; ++s) for (let j = touchPtr[s]; j < touchPtr[s + 1]; ++j) counts[touchIdx[j]] += 1;
    countedTo = t;
  }

  const state = { step: steps > 0 ? steps - 1 : 0, field: data.default_field, playing: false };
  const select = document.getElementById('field');
  for (const f of data.fields) select.appendChild(element('option', { value: f.name }, f.label));
  if (touchPtr) select.appendChild(element('option', { value: 'replay' }, 'coverage, replayed to the step'));
  select.value = state.field;
  const bar = document.getElementById('colorbar');

  function drawColorbar(name, lo, hi, label) {
    const ctx = bar.getContext('2d');
    const w = bar.width, h = bar.height;
    ctx.clearRect(0, 0, w, h);
    for (let y = 0; y < h - 40; ++y) {
      const [r, g, b] = colormap(name, 1 - y / (h - 41));
      ctx.fillStyle = `rgb(${255 * r},${255 * g},${255 * b})`;
      ctx.fillRect(0, y + 20, 24, 1);
    }
    ctx.fillStyle = '#000';
    ctx.font = '12px sans-serif';
    ctx.fillText(hi.toPrecision(3), 28, 26);
    ctx.fillText(lo.toPrecision(3), 28, h - 20);
    ctx.fillText(label, 0, 12);
  }

  function colour() {
    let values, lo, hi, name, label;
    if (state.field === 'replay') {
      countTo(state.step);
      values = counts;
      lo = 0;
      hi = 0;
      for (let i = 0; i < n; ++i) hi = Math.max(hi, counts[i]);
      name = 'viridis';
      label = 'steps under the footprint';
    } else {
      const f = data.fields.find((x) => x.name === state.field);
      values = buffers['field:' + f.name];
      lo = f.min;
      hi = f.max;
      name = f.colormap;
      label = f.label;
    }
    if (name === 'rgb') {  // the camera's colours, as they are
      for (let i = 0; i < 3 * n; ++i) colors[i] = values[i] / 255;
      geometry.attributes.color.needsUpdate = true;
      bar.getContext('2d').clearRect(0, 0, bar.width, bar.height);
      return;
    }
    const span = hi > lo ? hi - lo : 1;
    for (let i = 0; i < n; ++i) {
      const rgb = colormap(name, (values[i] - lo) / span);
      colors[3 * i] = rgb[0];
      colors[3 * i + 1] = rgb[1];
      colors[3 * i + 2] = rgb[2];
    }
    geometry.attributes.color.needsUpdate = true;
    drawColorbar(name, lo, hi, label);
  }

  // The metric curve with the current step marked.
  const curve = document.getElementById('metric');
  const metric = buffers.metric;
  function drawMetric() {
    const ctx = curve.getContext('2d');
    const w = curve.width, h = curve.height, m = 30;
    ctx.clearRect(0, 0, w, h);
    if (!metric) return;
    let hi = 0;
    for (const v of metric) hi = Math.max(hi, v);
    hi = hi > 0 ? hi : 1;
    ctx.strokeStyle = '#000';
    ctx.strokeRect(m, 8, w - m - 8, h - m - 8);
    ctx.beginPath();
    ctx.strokeStyle = '#1f77b4';
    for (let t = 0; t < metric.length; ++t) {
      const x = m + (t / Math.max(1, metric.length - 1)) * (w - m - 8), y = h - m - (metric[t] / hi) * (h - m - 16);
      if (t) ctx.lineTo(x, y);
      else ctx.moveTo(x, y);
    }
    ctx.stroke();
    const xs = m + (state.step / Math.max(1, metric.length - 1)) * (w - m - 8);
    ctx.strokeStyle = '#d62728';
    ctx.beginPath();
    ctx.moveTo(xs, 8);
    ctx.lineTo(xs, h - m);
    ctx.stroke();
    ctx.fillStyle = '#000';
    ctx.font = '12px sans-serif';
    ctx.fillText(data.metric_name + ' = ' + metric[Math.min(state.step, metric.length - 1)].toPrecision(4), m + 4, h - 10);
  }

  const slider = document.getElementById('step');
  const stepLabel = document.getElementById('step-label');
  slider.max = String(Math.max(0, steps - 1));
  slider.value = String(state.step);

  function placeAgent() {
    if (!traj) return;
    const t = state.step;
    pathLine.geometry.setDrawRange(0, t + 1);
    const x = [0, 1, 2].map((k) => path[3 * t + k] - c[k]);
    agent.position.set(x[0], x[1], x[2]);
    const nl = [0, 1, 2].map((k) => normals[3 * t + k]);
    const L = data.size * 0.25;
    const arr = normalLine.geometry.attributes.position.array;
    for (let k = 0; k < 3; ++k) {
      arr[k] = x[k] - 0.2 * L * nl[k];
      arr[3 + k] = x[k] + L * nl[k];
    }
    normalLine.geometry.attributes.position.needsUpdate = true;
    stepLabel.textContent = `step ${t + 1} / ${steps}  (t = ${(t * traj.dt).toFixed(1)} s)`;
  }

  function setStep(t) {
    state.step = Math.max(0, Math.min(steps - 1, Math.round(t)));
    slider.value = String(state.step);
    placeAgent();
    if (state.field === 'replay') colour();
    drawMetric();
  }
  function setField(name) {
    state.field = name;
    select.value = name;
    colour();
  }
  slider.addEventListener('input', () => setStep(Number(slider.value)));
  select.addEventListener('change', () => setField(select.value));
  const play = document.getElementById('play');
  if (!traj) {
    document.getElementById('timeline').style.display = 'none';
  }
  play.addEventListener('click', () => {
    state.playing = !state.playing;
    play.textContent = state.playing ? 'pause' : 'play';
    if (state.playing && state.step >= steps - 1) setStep(0);
  });

  // The side panel: what the run was.
  document.getElementById('params').textContent = JSON.stringify(data.parameters, null, 1);
  const hist = document.getElementById('history');
  for (const line of data.history) hist.appendChild(element('li', {}, line));
  document.getElementById('note').textContent = data.note + (data.contact ? `; orange: the sponge's contact (${data.contact.samples} samples of ${data.contact.log})` : '');

  function resize() {
    const w = view.clientWidth, h = view.clientHeight;
    renderer.setSize(w, h);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
  }
  window.addEventListener('resize', resize);
  resize();
  colour();
  setStep(state.step);
  const perFrame = Math.max(1, Math.round(steps / 600));  // a whole run in about ten seconds
  function frame() {
    if (state.playing) {
      if (state.step >= steps - 1) {
        state.playing = false;
        play.textContent = 'play';
      } else {
        setStep(state.step + perFrame);
      }
    }
    controls.update();
    renderer.render(scene, camera);
    requestAnimationFrame(frame);
  }
  frame();
  // For scripts and tests: the state and the two controls a user has.
  // project(x): where a point of the cloud (file coordinates) lands on the canvas, in pixels.
  function project(x) {
    const v = new THREE.Vector3(x[0] - c[0], x[1] - c[1], x[2] - c[2]).project(camera);
    const el = renderer.domElement;
    return [(v.x + 1) / 2 * el.width, (1 - v.y) / 2 * el.height];
  }
  function agentAt() {
    return [agent.position.x + c[0], agent.position.y + c[1], agent.position.z + c[2]];
  }
  window.tecView = { state, setStep, setField, project, agentAt: traj ? agentAt : null, steps, points: n, ready: true };
}

main();
