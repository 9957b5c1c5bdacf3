// The page tec-view writes: a point cloud coloured by a chosen field, the agent's path with a
// time slider that replays the coverage growing step by step, the line L⊥ at the current
// step, the metric curve, the run's parameters and history. Everything it shows is embedded
// in the page (#tec-data); it loads nothing.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const COLORMAPS = {
  // The same anchors as tec-eval's renderings (lib/tec/plot/render_figure.cpp, colormap).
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

// Vertices drawn nearer the camera by `bias` (scene units): a path on the surface stays in front of
// it (the surface's triangles and splats are at the points, the path at the surface the agent
// fitted, and either may be the nearer by a fraction of a spacing), and is still hidden by the
// object's far side, which is more than a bias away.
function biased(color, bias) {
  return new THREE.ShaderMaterial({
    uniforms: { color: { value: new THREE.Color(color) }, bias: { value: bias } },
    side: THREE.DoubleSide,
    vertexShader: `uniform float bias;
      void main() {
        vec4 mv = modelViewMatrix * vec4(position, 1.0);
        mv.xyz += normalize(-mv.xyz) * bias;
        gl_Position = projectionMatrix * mv;
      }`,
    fragmentShader: `uniform vec3 color; void main() { gl_FragColor = vec4(color, 1.0); }`,
  });
}

// The path as a ribbon `width` wide lying on the surface (across the step and the normal),
// lifted by `lift` along the normal: a line of one pixel is lost among the points. Six vertices
// per step, so that drawing the first t steps is a draw range.
function ribbon(p, normals, steps, width, lift) {
  const v = new Float32Array(Math.max(0, steps - 1) * 18);
  let side = [0, 0, 0];
  const at = (i, k) => p[3 * i + k] + lift * normals[3 * i + k];
  for (let i = 0; i + 1 < steps; ++i) {
    const d = [0, 1, 2].map((k) => p[3 * (i + 1) + k] - p[3 * i + k]);
    const nn = [0, 1, 2].map((k) => normals[3 * i + k]);
    const s = [d[1] * nn[2] - d[2] * nn[1], d[2] * nn[0] - d[0] * nn[2], d[0] * nn[1] - d[1] * nn[0]];
    const len = Math.hypot(s[0], s[1], s[2]);
    if (len > 0) side = s.map((x) => (0.5 * width * x) / len);  // a step of zero length keeps the last side
    const a0 = [0, 1, 2].map((k) => at(i, k) - side[k]), a1 = [0, 1, 2].map((k) => at(i, k) + side[k]);
    const b0 = [0, 1, 2].map((k) => at(i + 1, k) - side[k]), b1 = [0, 1, 2].map((k) => at(i + 1, k) + side[k]);
    [a0, a1, b1, a0, b1, b0].forEach((q, j) => { for (let k = 0; k < 3; ++k) v[18 * i + 3 * j + k] = q[k]; });
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(v, 3));
  const mesh = new THREE.Mesh(g, biased(0x000000, width));
  mesh.renderOrder = 1;
  return mesh;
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
  // Round splats, lit like small spheres (a radial ramp the vertex colour is multiplied by),
  // so the surface reads as a surface and not as square dots.
  const sprite = document.createElement('canvas');
  sprite.width = sprite.height = 64;
  {
    const g = sprite.getContext('2d');
    const grad = g.createRadialGradient(26, 24, 2, 32, 32, 31);
    grad.addColorStop(0, '#ffffff');
    grad.addColorStop(0.7, '#d8d8d8');
    grad.addColorStop(1, '#a8a8a8');
    g.fillStyle = grad;
    g.beginPath();
    g.arc(32, 32, 31, 0, 2 * Math.PI);
    g.fill();
  }
  const spriteTexture = new THREE.CanvasTexture(sprite);
  // three.js attenuates a point's size by H / (2 z) without the lens's tan(fov / 2): divide
  // by it so a splat is data.point_size across in the scene, as the page meant.
  const fov = 35, baseSize = data.point_size / Math.tan((fov / 2) * Math.PI / 180);
  const material = new THREE.PointsMaterial({
    size: baseSize, vertexColors: true, sizeAttenuation: true, map: spriteTexture, alphaTest: 0.5, transparent: false,
  });
  const points = new THREE.Points(geometry, material);
  scene.add(points);
  // The surface as triangles (the file's faces, or the fans of its points: lib/tec/view), with
  // the points' colours, shaded by a headlight: |n · view| takes no side of the normals, whose
  // signs a point cloud does not settle.
  let surface = null;
  if (buffers.triangles) {
    // Its own geometry, sharing the points' positions and colours (a recolouring shows in both).
    const mesh = new THREE.BufferGeometry();
    mesh.setAttribute('position', geometry.getAttribute('position'));
    mesh.setAttribute('color', geometry.getAttribute('color'));
    mesh.setAttribute('normal', new THREE.BufferAttribute(buffers.normals, 3));
    mesh.setIndex(new THREE.BufferAttribute(buffers.triangles, 1));
    const shaded = new THREE.ShaderMaterial({
      vertexColors: true,
      side: THREE.DoubleSide,
      vertexShader: `varying vec3 vColor; varying vec3 vNormal; varying vec3 vView;
        void main() {
          vec4 mv = modelViewMatrix * vec4(position, 1.0);
          vColor = color; vNormal = normalMatrix * normal; vView = -mv.xyz;
          gl_Position = projectionMatrix * mv;
        }`,
      fragmentShader: `varying vec3 vColor; varying vec3 vNormal; varying vec3 vView;
        void main() {
          float l = abs(dot(normalize(vNormal), normalize(vView)));
          gl_FragColor = vec4(vColor * (0.55 + 0.45 * l), 1.0);
        }`,
    });
    surface = new THREE.Mesh(mesh, shaded);
    scene.add(surface);
    points.visible = false;
  }
  const camera = new THREE.PerspectiveCamera(fov, 1, size * 1e-3, size * 100);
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
    pathLine = ribbon(p, normals, steps, 0.5 * data.point_size, 0.3 * data.point_size);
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
  function niceTicks(lo, hi, target) {
    if (!(hi > lo)) return { ticks: [lo], step: 1 };
    const raw = (hi - lo) / target, mag = Math.pow(10, Math.floor(Math.log10(raw)));
    const r = raw / mag, step = (r < 1.5 ? 1 : r < 3 ? 2 : r < 7 ? 5 : 10) * mag;
    const out = [];
    for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) out.push(Math.abs(v) < 1e-12 * step ? 0 : v);
    return { ticks: out, step };
  }
  function tickText(v, step) {
    const decimals = Math.max(0, Math.ceil(-Math.log10(step) - 1e-9));
    return v.toFixed(decimals);
  }
  function drawMetric() {
    const ctx = curve.getContext('2d');
    const w = curve.width, h = curve.height;
    const left = 42, right = 8, top = 8, bottom = 34;
    ctx.clearRect(0, 0, w, h);
    if (!metric) return;
    let hi = 0;
    for (const v of metric) hi = Math.max(hi, v);
    hi = hi > 0 ? 1.05 * hi : 1;
    const last = Math.max(1, metric.length - 1);
    const X = (t) => left + (t / last) * (w - left - right), Y = (v) => h - bottom - (v / hi) * (h - top - bottom);
    ctx.strokeStyle = '#000';
    ctx.lineWidth = 1;
    ctx.strokeRect(left, top, w - left - right, h - top - bottom);
    ctx.fillStyle = '#000';
    ctx.font = '11px sans-serif';
    const ys = niceTicks(0, hi, 4);
    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    for (const v of ys.ticks) {
      ctx.beginPath(); ctx.moveTo(left - 4, Y(v)); ctx.lineTo(left, Y(v)); ctx.stroke();
      ctx.fillText(tickText(v, ys.step), left - 6, Y(v));
    }
    // The x axis in seconds (step × dt) when the run has a time step, else in steps.
    const dt = traj ? traj.dt : 1;
    const xs = niceTicks(0, last * dt, 4);
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    for (const v of xs.ticks) {
      const x = X(v / dt);
      ctx.beginPath(); ctx.moveTo(x, h - bottom); ctx.lineTo(x, h - bottom + 4); ctx.stroke();
      ctx.fillText(tickText(v, xs.step), x, h - bottom + 6);
    }
    ctx.fillText(traj ? 'time (s)' : 'step', left + (w - left - right) / 2, h - 14);
    ctx.beginPath();
    ctx.strokeStyle = '#0072b2';
    ctx.lineWidth = 1.5;
    for (let t = 0; t < metric.length; ++t) {
      if (t) ctx.lineTo(X(t), Y(metric[t]));
      else ctx.moveTo(X(t), Y(metric[t]));
    }
    ctx.stroke();
    const xsNow = X(Math.min(state.step, last));
    ctx.strokeStyle = '#d55e00';
    ctx.beginPath();
    ctx.moveTo(xsNow, top);
    ctx.lineTo(xsNow, h - bottom);
    ctx.stroke();
    ctx.textAlign = 'left';
    ctx.fillStyle = '#000';
    ctx.fillText(data.metric_name + ' = ' + metric[Math.min(state.step, metric.length - 1)].toPrecision(4), left + 4, top + 2);
  }

  const slider = document.getElementById('step');
  const stepLabel = document.getElementById('step-label');
  slider.max = String(Math.max(0, steps - 1));
  slider.value = String(state.step);

  function placeAgent() {
    if (!traj) return;
    const t = state.step;
    pathLine.geometry.setDrawRange(0, 6 * t);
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
    // Steps count from 0 like the time: step t of steps − 1 is at t·dt seconds.
    stepLabel.textContent = `step ${t} of ${steps - 1}, t = ${(t * traj.dt).toFixed(1)} s of ${((steps - 1) * traj.dt).toFixed(1)} s`;
  }

  function setStep(t) {
    state.step = Math.max(0, Math.min(steps - 1, Math.round(t)));
    slider.value = String(state.step);
    placeAgent();
    if (state.field === 'replay') colour();
    drawMetric();
    saveHash();
  }
  function setField(name) {
    state.field = name;
    select.value = name;
    colour();
    saveHash();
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
  // Parameters as a table of dotted keys (cover.alpha, file.tool ...), not raw JSON.
  const table = document.getElementById('params');
  function rows(prefix, v) {
    if (v !== null && typeof v === 'object' && !Array.isArray(v)) {
      for (const [k, x] of Object.entries(v)) rows(prefix ? prefix + '.' + k : k, x);
      return;
    }
    const tr = element('tr');
    tr.appendChild(element('td', {}, prefix));
    tr.appendChild(element('td', {}, Array.isArray(v) ? v.join(', ') : String(v)));
    table.appendChild(tr);
  }
  rows('', data.parameters);
  const hist = document.getElementById('history');
  for (const line of data.history) hist.appendChild(element('li', {}, line));
  document.getElementById('note').textContent = data.note + (data.contact ? `; orange: the sponge's contact (${data.contact.samples} samples of ${data.contact.log})` : '');

  // Surface or points: the triangles by default, the points themselves on request.
  const drawSelect = document.getElementById('draw');
  if (!surface) drawSelect.parentElement.style.display = 'none';
  function setDraw(mode) {
    state.draw = surface && mode === 'surface' ? 'surface' : 'points';
    drawSelect.value = state.draw;
    if (surface) surface.visible = state.draw === 'surface';
    points.visible = state.draw === 'points';
    saveHash();
  }
  drawSelect.addEventListener('change', () => setDraw(drawSelect.value));
  state.draw = surface ? 'surface' : 'points';
  // Point size: a factor on the spacing-derived size the page was written with.
  const sizeSlider = document.getElementById('point-size');
  function setPointSize(f) {
    state.pointSize = Math.max(0.25, Math.min(4, Number(f) || 1));
    sizeSlider.value = String(state.pointSize);
    material.size = baseSize * state.pointSize;
    saveHash();
  }
  sizeSlider.addEventListener('input', () => setPointSize(sizeSlider.value));
  // The view as it is drawn, as a PNG file (the drawing buffer is preserved for this).
  document.getElementById('png').addEventListener('click', () => {
    renderer.render(scene, camera);
    const a = element('a', { href: renderer.domElement.toDataURL('image/png'), download: (data.title || 'tec-view') + '.png' });
    state.lastPng = a.getAttribute('href');
    document.body.appendChild(a);
    a.click();
    a.remove();
  });
  // The view in the URL's hash (#step=…&field=…&size=…&cam=…): a link or a reload shows the same.
  let hashTimer = null;
  function saveHash() {
    if (hashTimer) return;
    hashTimer = setTimeout(() => {
      hashTimer = null;
      const p = camera.position, q = controls.target;
      const h = `step=${state.step}&field=${encodeURIComponent(state.field)}&size=${state.pointSize}&draw=${state.draw}` +
        `&cam=${[p.x, p.y, p.z, q.x, q.y, q.z].map((v) => v.toPrecision(6)).join(',')}`;
      history.replaceState(null, '', '#' + h);
    }, 150);
  }
  function loadHash() {
    const h = new URLSearchParams(location.hash.slice(1));
    if (h.has('field') && [...select.options].some((o) => o.value === h.get('field'))) state.field = h.get('field');
    if (h.has('step')) state.step = Math.max(0, Math.min(Math.max(0, steps - 1), Math.round(Number(h.get('step')) || 0)));
    if (h.has('size')) setPointSize(h.get('size'));
    if (h.has('draw')) setDraw(h.get('draw'));
    const cam = (h.get('cam') || '').split(',').map(Number);
    if (cam.length === 6 && cam.every(Number.isFinite)) {
      camera.position.set(cam[0], cam[1], cam[2]);
      controls.target.set(cam[3], cam[4], cam[5]);
      controls.update();
    }
  }
  state.pointSize = 1;
  loadHash();
  select.value = state.field;
  controls.addEventListener('change', saveHash);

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
  window.tecView = { state, setStep, setField, setPointSize, setDraw, project, agentAt: traj ? agentAt : null, steps, points: n,
                     surface: data.surface || null, ready: true };
}

main();
