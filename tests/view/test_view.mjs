// A tec-view page in headless Chromium (Debian's, driven by playwright-core): it loads with no
// console error and no request beyond the file itself, draws the cloud, shows the target red
// where the target projects, switches fields, and the slider moves the agent along its path.
// Usage: node test_view.mjs PAGE.html [CHROMIUM]   (beside a node_modules with playwright-core)
import { chromium } from 'playwright-core';

const [page_path, browser_path = '/usr/bin/chromium', bowl_path = '', mesh_path = ''] = process.argv.slice(2);
const failures = [];
const check = (ok, what) => { if (!ok) failures.push(what); };

const browser = await chromium.launch({
  executablePath: browser_path,
  args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--no-sandbox'],
});
const context = await browser.newContext({ viewport: { width: 1100, height: 700 }, offline: true });
const page = await context.newPage();
const errors = [], requests = [];
page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
page.on('pageerror', (e) => errors.push(String(e)));
page.on('request', (r) => { if (!r.url().startsWith('file:')) requests.push(r.url()); });
await page.goto('file://' + page_path);
await page.waitForFunction(() => window.tecView && window.tecView.ready, null, { timeout: 60000 });
await page.waitForTimeout(500);

// Pixels of the WebGL canvas: how many are not background, how many are target red, and
// where the red ones are.
const pixels = () => page.evaluate(() => {
  const c = document.querySelector('#view canvas');
  const t = document.createElement('canvas');
  t.width = c.width; t.height = c.height;
  const ctx = t.getContext('2d');
  ctx.drawImage(c, 0, 0);
  const d = ctx.getImageData(0, 0, t.width, t.height).data;
  let drawn = 0, red = 0, rx = 0, ry = 0, ink = 0;
  for (let i = 0; i < d.length; i += 4) {
    if (d[i] < 245 || d[i + 1] < 245 || d[i + 2] < 245) ++drawn;
    ink += d[i] + d[i + 1] + d[i + 2];  // the colours, not only where something is drawn
    if (d[i] > 200 && d[i + 1] < 90 && d[i + 2] < 90) {
      ++red;
      const p = i / 4;
      rx += p % t.width; ry += Math.floor(p / t.width);
    }
  }
  return { drawn, red, rx: red ? rx / red : 0, ry: red ? ry / red : 0, w: t.width, h: t.height, ink };
});

const target = await pixels();
check(target.drawn > 0.02 * target.w * target.h, `the canvas is blank (${target.drawn} drawn pixels)`);
check(target.red > 50, `no target red on the page (${target.red} red pixels)`);
// Where the target's centre of mass projects (from the page's own data and camera).
const expected = await page.evaluate(() => {
  const data = JSON.parse(document.getElementById('tec-data').textContent);
  const f = data.fields.find((x) => x.name === 'target');
  const dec = (b) => { const s = atob(b.b64); const u = new Uint8Array(s.length); for (let i = 0; i < s.length; ++i) u[i] = s.charCodeAt(i); return new Float32Array(u.buffer); };
  const p = dec(data.buffers['field:target']), x = dec(data.buffers.positions);
  let w = 0; const m = [0, 0, 0];
  for (let i = 0; i < p.length; ++i) if (p[i] > 0.5 * f.max) { w += 1; for (let k = 0; k < 3; ++k) m[k] += x[3 * i + k]; }
  return window.tecView.project(m.map((v) => v / w));
});
const off = Math.hypot(target.rx - expected[0], target.ry - expected[1]);
check(off < 0.12 * Math.max(target.w, target.h), `the red pixels centre at (${target.rx.toFixed(0)}, ${target.ry.toFixed(0)}), the target projects to (${expected[0].toFixed(0)}, ${expected[1].toFixed(0)})`);

// Another field: no target red left, still drawn.
await page.selectOption('#field', 'coverage');
await page.waitForTimeout(300);
const coverage = await pixels();
check(coverage.red < 0.1 * target.red, `the field did not switch (${coverage.red} red pixels with coverage)`);
check(coverage.drawn > 0.02 * coverage.w * coverage.h, 'blank after switching the field');
check(await page.evaluate(() => window.tecView.state.field) === 'coverage', 'state.field is not coverage');

// The slider: the agent moves along the path; the replayed coverage grows with the step.
const steps = await page.evaluate(() => window.tecView.steps);
check(steps > 10, `only ${steps} steps`);
await page.locator('#step').fill('0');
const a0 = await page.evaluate(() => window.tecView.agentAt());
await page.locator('#step').fill(String(steps - 1));
const a1 = await page.evaluate(() => window.tecView.agentAt());
check(Math.hypot(a1[0] - a0[0], a1[1] - a0[1], a1[2] - a0[2]) > 0, 'the agent did not move with the slider');
check(await page.evaluate(() => window.tecView.state.step) === steps - 1, 'the slider did not set the step');
await page.selectOption('#field', 'replay');
await page.locator('#step').fill('1');
await page.waitForTimeout(300);
const early = await pixels();
await page.locator('#step').fill(String(steps - 1));
await page.waitForTimeout(300);
const late = await pixels();
check(JSON.stringify(early) !== JSON.stringify(late), 'the replayed coverage does not change with the step');
await page.click('#play');
await page.waitForTimeout(200);
check(await page.evaluate(() => window.tecView.state.playing), 'play did not start');

await page.click('#play');  // pause again
await page.selectOption('#field', 'target');

// Issue 33: the path is drawn over the surface, not under it, at the default point size, whether
// the surface is drawn as triangles or as points: where a step of the path faces the camera, the
// pixel it projects to is the path's black (the target's colours are grey to red, never black).
const pathShown = (mode) => page.evaluate((mode) => {
  const v = window.tecView;
  v.setDraw(mode);
  v.setField('target');
  v.setStep(v.steps - 1);
  return new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(() => {
    const data = JSON.parse(document.getElementById('tec-data').textContent);
    const dec = (b) => { const s = atob(b.b64); const u = new Uint8Array(s.length); for (let i = 0; i < s.length; ++i) u[i] = s.charCodeAt(i); return new Float32Array(u.buffer); };
    const p = dec(data.buffers.path), nor = dec(data.buffers.normal);
    const c = document.querySelector('#view canvas');
    const t = document.createElement('canvas');
    t.width = c.width; t.height = c.height;
    const ctx = t.getContext('2d');
    ctx.drawImage(c, 0, 0);
    const img = ctx.getImageData(0, 0, t.width, t.height).data;
    const dark = (x, y) => {
      for (let dy = -1; dy <= 1; ++dy) for (let dx = -1; dx <= 1; ++dx) {
        const i = 4 * ((Math.round(y) + dy) * t.width + Math.round(x) + dx);
        if (img[i] < 40 && img[i + 1] < 40 && img[i + 2] < 40) return true;
      }
      return false;
    };
    // The camera in file coordinates, from the projection of two points (the page's own API
    // gives pixels; the eye is what faces need): the state's hash holds it.
    const cam = new URLSearchParams(location.hash.slice(1)).get('cam');
    let facing = 0, seen = 0;
    const eye = cam ? cam.split(',').map(Number).slice(0, 3).map((x, k) => x + data.center[k]) : null;
    for (let i = 0; i + 5 < v.steps; i += 5) {
      const x = [p[3 * i], p[3 * i + 1], p[3 * i + 2]], nn = [nor[3 * i], nor[3 * i + 1], nor[3 * i + 2]];
      if (!eye) break;
      const e = [0, 1, 2].map((k) => eye[k] - x[k]), el = Math.hypot(...e);
      if (Math.abs(e[0] * nn[0] + e[1] * nn[1] + e[2] * nn[2]) < 0.5 * el) continue;  // grazing: may hide behind a rim
      const [px, py] = v.project(x);
      if (px < 2 || py < 2 || px > t.width - 3 || py > t.height - 3) continue;
      ++facing;
      if (dark(px, py)) ++seen;
    }
    resolve({ facing, seen });
  })));
}, mode);
await page.waitForTimeout(400);  // the hash (with the camera) is written 150 ms after a change
for (const mode of ['surface', 'points']) {
  const s = await pathShown(mode);
  check(s.facing >= 10, `${mode}: only ${s.facing} path steps face the camera`);
  check(s.seen >= 0.8 * s.facing, `${mode}: the path shows at ${s.seen} of ${s.facing} steps facing the camera`);
}
check(await page.evaluate(() => window.tecView.surface && window.tecView.surface.from) === 'fans', 'a cloud is not drawn as its fans');

// Point size: larger splats cover more of the canvas (pixels, not the DOM).
await page.evaluate(() => window.tecView.setDraw('points'));
await page.locator('#point-size').fill('0.3');
await page.waitForTimeout(300);
const small = await pixels();
await page.locator('#point-size').fill('3');
await page.waitForTimeout(300);
const large = await pixels();
check(large.drawn > 1.3 * small.drawn, `the point size slider does not change the drawing (${small.drawn} → ${large.drawn} pixels)`);
check(await page.evaluate(() => window.tecView.state.pointSize) === 3, 'state.pointSize is not 3');

// The metric plot has axes: tick labels in its left margin (dark pixels there), not only a line.
const axisInk = await page.evaluate(() => {
  const c = document.getElementById('metric'), d = c.getContext('2d').getImageData(0, 0, 38, c.height).data;
  let ink = 0;
  for (let i = 3; i < d.length; i += 4) if (d[i] > 128) ++ink;
  return ink;
});
check(axisInk > 40, `the metric plot has no tick labels (${axisInk} pixels of ink left of its frame)`);

// Parameters as a table, not raw JSON.
const rows = await page.evaluate(() => document.querySelectorAll('#params tr').length);
check(rows > 3, `the parameter table has ${rows} rows`);
check(await page.evaluate(() => document.getElementById('side').scrollWidth <= document.getElementById('side').clientWidth + 1),
      'the side panel scrolls sideways');

// PNG export: the view as a PNG of the canvas's size.
await page.click('#png');
const png = await page.evaluate(async () => {
  const url = window.tecView.state.lastPng || '';
  if (!url.startsWith('data:image/png;base64,')) return { ok: false, url: url.slice(0, 30) };
  const img = new Image();
  await new Promise((r) => { img.onload = r; img.src = url; });
  const c = document.querySelector('#view canvas');
  return { ok: true, w: img.width, h: img.height, cw: c.width, ch: c.height };
});
check(png.ok && png.w === png.cw && png.h === png.ch, `save PNG did not give the canvas as a PNG (${JSON.stringify(png)})`);

// The view state in the URL: a page opened with it shows the same step, field and size.
await page.evaluate(() => { window.tecView.setStep(7); window.tecView.setField('coverage'); });
await page.waitForTimeout(400);
const hash = await page.evaluate(() => location.hash);
check(/step=7/.test(hash) && /field=coverage/.test(hash) && /size=3/.test(hash) && /cam=/.test(hash), `the URL hash does not hold the view: ${hash}`);
const again = await context.newPage();
again.on('pageerror', (e) => errors.push(String(e)));
await again.goto('file://' + page_path + hash);
await again.waitForFunction(() => window.tecView && window.tecView.ready, null, { timeout: 60000 });
const restored = await again.evaluate(() => ({ step: window.tecView.state.step, field: window.tecView.state.field, size: window.tecView.state.pointSize }));
check(restored.step === 7 && restored.field === 'coverage' && restored.size === 3, `a page opened with the hash shows ${JSON.stringify(restored)}`);

// Issue 33: no see-through gaps. A background pixel with drawn pixels within 12 px on all four
// sides is a hole in the surface; a uniform random 10k bowl and a mesh must have none to speak of.
const holes = (p) => p.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(() => {
  const c = document.querySelector('#view canvas');
  const t = document.createElement('canvas');
  t.width = c.width; t.height = c.height;
  const ctx = t.getContext('2d');
  ctx.drawImage(c, 0, 0);
  const d = ctx.getImageData(0, 0, t.width, t.height).data, w = t.width, h = t.height;
  const drawn = (x, y) => { const i = 4 * (y * w + x); return d[i] < 245 || d[i + 1] < 245 || d[i + 2] < 245; };
  let ink = 0, enclosed = 0;
  for (let y = 12; y < h - 12; ++y) for (let x = 12; x < w - 12; ++x) {
    if (drawn(x, y)) { ++ink; continue; }
    const hit = (dx, dy) => { for (let s = 1; s <= 12; ++s) if (drawn(x + s * dx, y + s * dy)) return true; return false; };
    if (hit(1, 0) && hit(-1, 0) && hit(0, 1) && hit(0, -1)) ++enclosed;
  }
  resolve({ ink, enclosed });
}))));
for (const [what, path, from] of [['the 10k bowl', bowl_path, 'fans'], ['the mesh', mesh_path, 'faces']]) {
  if (!path) continue;
  const p = await context.newPage();
  p.on('pageerror', (e) => errors.push(String(e)));
  p.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await p.goto('file://' + path);
  await p.waitForFunction(() => window.tecView && window.tecView.ready, null, { timeout: 60000 });
  check(await p.evaluate(() => window.tecView.surface && window.tecView.surface.from) === from, `${what} is not drawn from its ${from}`);
  const s = await holes(p);
  check(s.ink > 0.05 * 1100 * 700, `${what}: hardly drawn (${s.ink} pixels)`);
  check(s.enclosed < 0.002 * s.ink, `${what}: ${s.enclosed} see-through pixels in ${s.ink} drawn`);
  await p.evaluate(() => window.tecView.setDraw('points'));
  const pts = await holes(p);
  console.log(`test_view: ${what}: ${s.enclosed} see-through pixels of ${s.ink} as a surface, ${pts.enclosed} of ${pts.ink} as points`);
}

check(errors.length === 0, 'console errors: ' + errors.join(' | '));
check(requests.length === 0, 'network requests: ' + requests.join(' '));
await browser.close();
if (failures.length) {
  console.error('test_view: FAIL\n  ' + failures.join('\n  '));
  process.exit(1);
}
console.log(`test_view: ok (${target.red} target pixels, ${steps} steps)`);
