// gabortrace design page (docs/DESIGN_TOOL.md). Everything is computed by the local
// server (`gabortrace design`): /api/noise (the 2D noise), /api/spectrum (analytic and
// measured power spectrum), /api/preview (a filtered render); this file holds the state,
// the widgets, the colour map and undo/redo. No third-party code.
'use strict';

const TWO_PI = 2 * Math.PI;
const $ = (id) => document.getElementById(id);

// ---------------------------------------------------------------- state and history
// S.spec is always the canonical spec JSON (gt::config::toJson): a "layers" array, every
// key written, F0/omega0 as [min, max] for sectors.
const S = {
  spec: null,
  selected: 0,
  cmap: { name: 'marble', stops: [[0, [0, 0, 0]], [1, [1, 1, 1]]] },
  range: 3,
  prefilter: true,
  fmax: 0.25,
};
let colormaps = {};
let scenes = [];
const undoStack = [], redoStack = [];
let committed = null;  // snapshot of the last committed state

function snapshot() {
  return JSON.stringify({ spec: S.spec, cmap: S.cmap, range: S.range, prefilter: S.prefilter, selected: S.selected });
}
function restore(text) {
  const o = JSON.parse(text);
  S.spec = o.spec; S.cmap = o.cmap; S.range = o.range; S.prefilter = o.prefilter;
  S.selected = Math.min(o.selected, S.spec.layers.length - 1);
  committed = text;
  refreshAll();
}
// Call after every finished edit (end of a drag, a changed input): one undo step.
function commit() {
  const now = snapshot();
  if (committed !== null && now !== committed) {
    undoStack.push(committed);
    if (undoStack.length > 200) undoStack.shift();
    redoStack.length = 0;
  }
  committed = now;
  updateUndoButtons();
}
function undo() { if (undoStack.length) { redoStack.push(snapshot()); restore(undoStack.pop()); updateUndoButtons(); } }
function redo() { if (redoStack.length) { undoStack.push(snapshot()); restore(redoStack.pop()); updateUndoButtons(); } }
function updateUndoButtons() { $('undo').disabled = !undoStack.length; $('redo').disabled = !redoStack.length; }

// ---------------------------------------------------------------- errors
function showError(message) {
  const e = $('error');
  e.textContent = message;
  e.hidden = false;
}
function clearError() { $('error').hidden = true; $('error').textContent = ''; }
async function errorOf(response) {
  try {
    const j = await response.json();
    return `HTTP ${response.status}: ${j.error}`;
  } catch (_) {
    return `HTTP ${response.status}`;
  }
}

// ---------------------------------------------------------------- layers
function layer() { return S.spec.layers[S.selected]; }
function range2(v) { return Array.isArray(v) ? v : [v, v]; }

function newLayer(type) {
  const L = { type, weight: 1, K: 1, a: 0.05, impulses: 30 };
  if (type === 'anisotropic') { L.F0 = 0.0625; L.omega0 = Math.PI / 4; L.theta0 = Math.PI / 2; }
  if (type === 'isotropic') { L.F0 = 0.0625; }
  if (type === 'sector') { L.F0 = [0.04, 0.09]; L.omega0 = [0, Math.PI / 2]; L.theta0 = [Math.PI / 2, Math.PI / 2]; }
  return L;
}

// Converts a layer to another band type, keeping its frequencies where they fit.
function convertLayer(L, type) {
  const f = range2(L.F0), w = L.omega0 === undefined ? [0, 0] : range2(L.omega0);
  const t = L.theta0 === undefined ? [Math.PI / 2, Math.PI / 2] : range2(L.theta0);
  const out = { type, weight: L.weight, K: L.K, a: L.a, impulses: L.impulses };
  if (type === 'anisotropic') { out.F0 = f[0]; out.omega0 = w[0]; out.theta0 = t[0]; }
  if (type === 'isotropic') { out.F0 = f[0]; }
  if (type === 'sector') {
    out.F0 = [f[0], Math.max(f[1], f[0] + L.a)];
    out.omega0 = [w[0], w[1] > w[0] ? w[1] : w[0] + Math.PI / 4];
    out.theta0 = t;
  }
  return out;
}

function renderLayers() {
  const ul = $('layers');
  ul.innerHTML = '';
  S.spec.layers.forEach((L, i) => {
    const li = document.createElement('li');
    const f = range2(L.F0);
    li.textContent = `${i}: ${L.type}  w=${num(L.weight)}  F0=${f[0] === f[1] ? num(f[0]) : num(f[0]) + '…' + num(f[1])}  a=${num(L.a)}`;
    if (i === S.selected) li.className = 'selected';
    li.onclick = () => { S.selected = i; refreshAll(); };
    ul.appendChild(li);
  });
  $('layer-remove').disabled = S.spec.layers.length <= 1;
  $('layer-up').disabled = S.selected === 0;
  $('layer-down').disabled = S.selected === S.spec.layers.length - 1;
  renderLayerParams();
}

function num(v) { return Number(v.toPrecision(4)).toString(); }

// Numeric inputs of the selected layer (and the global keys).
function renderLayerParams() {
  const L = layer();
  const box = $('layer-params');
  box.innerHTML = '';
  const typeLabel = document.createElement('label');
  typeLabel.textContent = 'type ';
  const sel = document.createElement('select');
  sel.id = 'layer-type';
  for (const t of ['anisotropic', 'isotropic', 'sector']) {
    const o = document.createElement('option'); o.value = o.textContent = t; sel.appendChild(o);
  }
  sel.value = L.type;
  sel.onchange = () => { S.spec.layers[S.selected] = convertLayer(L, sel.value); changed(true); };
  typeLabel.appendChild(sel);
  box.appendChild(typeLabel);
  const field = (label, get, set) => {
    const l = document.createElement('label');
    l.textContent = label + ' ';
    const inp = document.createElement('input');
    inp.type = 'number'; inp.step = 'any'; inp.value = num(get());
    inp.id = 'p-' + label.replace(/[^a-zA-Z0-9]/g, '');
    inp.onchange = () => { const v = parseFloat(inp.value); if (Number.isFinite(v)) { set(v); changed(true); } };
    l.appendChild(inp);
    box.appendChild(l);
  };
  field('weight', () => L.weight, (v) => { L.weight = v; });
  field('K', () => L.K, (v) => { L.K = v; });
  field('a', () => L.a, (v) => { L.a = v; });
  field('impulses', () => L.impulses, (v) => { L.impulses = v; });
  if (L.type === 'sector') {
    field('F0 min', () => L.F0[0], (v) => { L.F0[0] = v; });
    field('F0 max', () => L.F0[1], (v) => { L.F0[1] = v; });
    field('ω0 min', () => L.omega0[0], (v) => { L.omega0[0] = v; });
    field('ω0 max', () => L.omega0[1], (v) => { L.omega0[1] = v; });
  } else {
    field('F0', () => L.F0, (v) => { L.F0 = v; });
    if (L.type === 'anisotropic') field('ω0', () => L.omega0, (v) => { L.omega0 = v; });
  }
}

function renderGlobals() {
  $('mode').value = S.spec.mode;
  $('seed').value = S.spec.seed;
  $('period').value = S.spec.period;
  $('tile_size').value = S.spec.tile_size;
  const fast = S.spec.mode === 'fast';
  $('window').checked = !!S.spec.window; $('window').disabled = !fast;
  $('stratified').checked = !!S.spec.stratified; $('stratified').disabled = !fast;
}

// ---------------------------------------------------------------- spectrum widgets
// Canvas pixel <-> frequency: the canvas spans [-fmax, fmax]^2 with y downwards, as the
// image and its periodogram (omega0 turns from +x towards screen-down).
const spec = $('spectrum');
function toCanvas(fx, fy) {
  const h = spec.width / 2;
  return [h + (fx / S.fmax) * h, h + (fy / S.fmax) * h];
}
function toFreq(px, py) {
  const h = spec.width / 2;
  return [((px - h) / h) * S.fmax, ((py - h) / h) * S.fmax];
}
const polar = (F, w) => [F * Math.cos(w), F * Math.sin(w)];

// The draggable handles of layer i, in frequency coordinates.
function handles(i) {
  const L = S.spec.layers[i];
  const out = [];
  if (L.type === 'anisotropic') {
    const mu = polar(L.F0, L.omega0);
    out.push({ name: 'lobe', f: mu }, { name: 'lobe-mirror', f: [-mu[0], -mu[1]] });
    // Width: the lobe's Gaussian exp(-pi |f - mu|^2 / a^2) (Eq. 7) drawn at radius a.
    out.push({ name: 'width', f: [mu[0] - L.a * Math.sin(L.omega0), mu[1] + L.a * Math.cos(L.omega0)] });
  } else if (L.type === 'isotropic') {
    const d = -Math.PI / 4;
    out.push({ name: 'ring', f: polar(L.F0, d) });
    out.push({ name: 'width', f: polar(L.F0 + L.a, d) });
  } else {
    const [f0, f1] = L.F0, [w0, w1] = L.omega0;
    const fm = 0.5 * (f0 + f1), wm = 0.5 * (w0 + w1);
    out.push({ name: 'F0min', f: polar(f0, wm) }, { name: 'F0max', f: polar(f1, wm) });
    out.push({ name: 'omega0min', f: polar(fm, w0) }, { name: 'omega0max', f: polar(fm, w1) });
  }
  return out;
}

let drag = null;  // { layer, name }
let design_handleAt = null, design_freqAt = null;

function hitTest(px, py) {
  const order = [S.selected, ...S.spec.layers.map((_, i) => i).filter((i) => i !== S.selected)];
  for (const i of order) {
    for (const h of handles(i)) {
      const [hx, hy] = toCanvas(h.f[0], h.f[1]);
      if (Math.hypot(px - hx, py - hy) <= 9) return { layer: i, name: h.name };
    }
  }
  // Anywhere on an isotropic ring drags its radius.
  for (const i of order) {
    const L = S.spec.layers[i];
    if (L.type !== 'isotropic') continue;
    const [c] = toCanvas(0, 0);
    const r = (L.F0 / S.fmax) * (spec.width / 2);
    if (Math.abs(Math.hypot(px - c, py - c) - r) <= 6) return { layer: i, name: 'ring' };
  }
  return null;
}

function applyDrag(d, fx, fy) {
  const L = S.spec.layers[d.layer];
  const F = Math.hypot(fx, fy);
  let w = Math.atan2(fy, fx);
  const clampA = (a) => Math.min(Math.max(a, 1e-4), 1e6);
  if (L.type === 'anisotropic') {
    if (d.name === 'lobe' || d.name === 'lobe-mirror') {
      if (d.name === 'lobe-mirror') w += Math.PI;
      L.F0 = F;
      L.omega0 = w;
    } else if (d.name === 'width') {
      const mu = polar(L.F0, L.omega0);
      L.a = clampA(Math.hypot(fx - mu[0], fy - mu[1]));
    }
  } else if (L.type === 'isotropic') {
    if (d.name === 'ring') L.F0 = F;
    else if (d.name === 'width') L.a = clampA(Math.abs(F - L.F0));
  } else {
    if (d.name === 'F0min') L.F0[0] = Math.min(F, L.F0[1]);
    if (d.name === 'F0max') L.F0[1] = Math.max(F, L.F0[0]);
    // Angles: keep the range within 2 pi and min <= max, unwrapping towards the other end.
    if (d.name === 'omega0min') {
      while (w > L.omega0[1]) w -= TWO_PI;
      while (w < L.omega0[1] - TWO_PI) w += TWO_PI;
      L.omega0[0] = w;
    }
    if (d.name === 'omega0max') {
      while (w < L.omega0[0]) w += TWO_PI;
      while (w > L.omega0[0] + TWO_PI) w -= TWO_PI;
      L.omega0[1] = w;
    }
  }
}

function eventPos(ev) {
  const r = spec.getBoundingClientRect();
  return [((ev.clientX - r.left) * spec.width) / r.width, ((ev.clientY - r.top) * spec.height) / r.height];
}
spec.addEventListener('pointerdown', (ev) => {
  const [px, py] = eventPos(ev);
  const hit = hitTest(px, py);
  if (!hit) return;
  drag = hit;
  S.selected = hit.layer;
  spec.setPointerCapture(ev.pointerId);
  renderLayers();
  ev.preventDefault();
});
spec.addEventListener('pointermove', (ev) => {
  if (!drag) return;
  const [px, py] = eventPos(ev);
  const [fx, fy] = toFreq(px, py);
  applyDrag(drag, fx, fy);
  changed(false);
});
// Where a handle is, in CSS pixels from the canvas's top-left corner (for tests).
design_handleAt = (name, i) => {
  const h = handles(i === undefined ? S.selected : i).find((x) => x.name === name);
  const r = spec.getBoundingClientRect();
  const [px, py] = toCanvas(h.f[0], h.f[1]);
  return { x: (px * r.width) / spec.width, y: (py * r.height) / spec.height, width: r.width, height: r.height };
};
// CSS pixels of a frequency on the spectrum canvas.
design_freqAt = (fx, fy) => {
  const r = spec.getBoundingClientRect();
  const [px, py] = toCanvas(fx, fy);
  return { x: (px * r.width) / spec.width, y: (py * r.height) / spec.height, width: r.width, height: r.height };
};
const endDrag = () => { if (drag) { drag = null; changed(true); } };
spec.addEventListener('pointerup', endDrag);
spec.addEventListener('pointercancel', endDrag);

// ---------------------------------------------------------------- drawing the spectrum
let lastSpectrum = null;  // { N, fmax, analytic, measured }

// log10 over the 3 decades below the maximum (as `gabortrace noise --spectrum`).
function logImage(ctx, values, N, size) {
  let peak = 0;
  for (const v of values) if (v > peak) peak = v;
  const img = ctx.createImageData(N, N);
  const hi = Math.log10(peak || 1), lo = hi - 3;
  for (let i = 0; i < N * N; i++) {
    const v = values[i] > 0 ? Math.log10(values[i]) : lo;
    const t = Math.min(Math.max((v - lo) / (hi - lo), 0), 1);
    img.data[4 * i] = 255 * Math.pow(t, 1.6);
    img.data[4 * i + 1] = 255 * Math.pow(t, 0.9) * 0.85;
    img.data[4 * i + 2] = 255 * Math.sqrt(t) * 0.6 + 40 * (1 - t);
    img.data[4 * i + 3] = 255;
  }
  const tmp = document.createElement('canvas');
  tmp.width = tmp.height = N;
  tmp.getContext('2d').putImageData(img, 0, 0);
  ctx.imageSmoothingEnabled = true;
  ctx.drawImage(tmp, 0, 0, size, size);
}

function drawSpectrum() {
  const ctx = spec.getContext('2d');
  ctx.fillStyle = '#000';
  ctx.fillRect(0, 0, spec.width, spec.height);
  if (lastSpectrum && lastSpectrum.fmax === S.fmax) logImage(ctx, lastSpectrum.analytic, lastSpectrum.N, spec.width);
  const [c] = toCanvas(0, 0);
  ctx.strokeStyle = 'rgba(255,255,255,0.15)';
  ctx.beginPath(); ctx.moveTo(0, c); ctx.lineTo(spec.width, c); ctx.moveTo(c, 0); ctx.lineTo(c, spec.height); ctx.stroke();
  const scale = (spec.width / 2) / S.fmax;
  S.spec.layers.forEach((L, i) => {
    const sel = i === S.selected;
    const col = sel ? '#fc6' : 'rgba(140,200,255,0.7)';
    ctx.strokeStyle = col; ctx.fillStyle = col; ctx.lineWidth = sel ? 2 : 1;
    if (L.type === 'anisotropic') {
      for (const s of [1, -1]) {
        const [x, y] = toCanvas(s * L.F0 * Math.cos(L.omega0), s * L.F0 * Math.sin(L.omega0));
        ctx.beginPath(); ctx.arc(x, y, L.a * scale, 0, TWO_PI); ctx.stroke();
      }
      const mu = polar(L.F0, L.omega0);
      const [x, y] = toCanvas(mu[0], mu[1]);
      ctx.setLineDash([3, 3]); ctx.beginPath(); ctx.moveTo(c, c); ctx.lineTo(x, y); ctx.stroke(); ctx.setLineDash([]);
    } else if (L.type === 'isotropic') {
      ctx.beginPath(); ctx.arc(c, c, L.F0 * scale, 0, TWO_PI); ctx.stroke();
      ctx.setLineDash([3, 4]);
      for (const r of [L.F0 - L.a, L.F0 + L.a]) if (r > 0) { ctx.beginPath(); ctx.arc(c, c, r * scale, 0, TWO_PI); ctx.stroke(); }
      ctx.setLineDash([]);
    } else {
      const [f0, f1] = L.F0, [w0, w1] = L.omega0;
      for (const s of [0, Math.PI]) {
        ctx.setLineDash(s ? [3, 3] : []);
        ctx.beginPath();
        ctx.arc(c, c, f1 * scale, w0 + s, w1 + s);
        ctx.arc(c, c, f0 * scale, w1 + s, w0 + s, true);
        ctx.closePath(); ctx.stroke();
      }
      ctx.setLineDash([]);
    }
    for (const h of handles(i)) {
      const [x, y] = toCanvas(h.f[0], h.f[1]);
      ctx.beginPath(); ctx.arc(x, y, sel ? 5 : 4, 0, TWO_PI);
      if (h.name === 'lobe-mirror') ctx.stroke(); else ctx.fill();
    }
  });
  ctx.lineWidth = 1;
}

function drawPeriodogram() {
  const cv = $('periodogram'), ctx = cv.getContext('2d');
  ctx.fillStyle = '#000'; ctx.fillRect(0, 0, cv.width, cv.height);
  if (lastSpectrum) logImage(ctx, lastSpectrum.measured, lastSpectrum.N, cv.width);
}

// ---------------------------------------------------------------- colour map
function stopsLut(stops) {
  // 256 entries of sRGB bytes from linear stops [[t, [r, g, b]], ...].
  const lut = new Uint8ClampedArray(256 * 3);
  for (let i = 0; i < 256; i++) {
    const t = i / 255;
    let k = 0;
    while (k < stops.length - 2 && t > stops[k + 1][0]) k++;
    const [t0, c0] = stops[k], [t1, c1] = stops[k + 1];
    const u = t1 > t0 ? Math.min(Math.max((t - t0) / (t1 - t0), 0), 1) : 0;
    for (let ch = 0; ch < 3; ch++) lut[3 * i + ch] = 255 * linearToSrgb(c0[ch] + u * (c1[ch] - c0[ch]));
  }
  return lut;
}
function linearToSrgb(v) {
  v = Math.min(Math.max(v, 0), 1);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * Math.pow(v, 1 / 2.4) - 0.055;
}
function srgbToLinear(v) { return v <= 0.04045 ? v / 12.92 : Math.pow((v + 0.055) / 1.055, 2.4); }
function hexOf(c) {
  return '#' + c.map((v) => Math.round(255 * linearToSrgb(v)).toString(16).padStart(2, '0')).join('');
}
function linearOfHex(h) {
  return [1, 3, 5].map((i) => Number(srgbToLinear(parseInt(h.substr(i, 2), 16) / 255).toFixed(4)));
}

function renderColormap() {
  $('cmap-preset').value = colormaps[S.cmap.name] ? S.cmap.name : '';
  $('cmap-range').value = S.range;
  $('cmap-prefilter').checked = S.prefilter;
  const bar = $('cmap-bar'), ctx = bar.getContext('2d');
  const lut = stopsLut(S.cmap.stops);
  for (let i = 0; i < 256; i++) {
    ctx.fillStyle = `rgb(${lut[3 * i]},${lut[3 * i + 1]},${lut[3 * i + 2]})`;
    ctx.fillRect(i, 0, 1, bar.height);
  }
  const box = $('cmap-stops');
  box.innerHTML = '';
  const n = S.cmap.stops.length;
  S.cmap.stops.forEach((s, k) => {
    const row = document.createElement('div');
    row.className = 'stop';
    const pos = document.createElement('input');
    pos.type = 'number'; pos.step = '0.01'; pos.value = s[0]; pos.disabled = k === 0 || k === n - 1;
    pos.onchange = () => {
      const v = parseFloat(pos.value);
      const lo = S.cmap.stops[k - 1][0], hi = S.cmap.stops[k + 1][0];
      if (Number.isFinite(v) && v > lo && v < hi) { s[0] = v; S.cmap.name = ''; changed(true); } else pos.value = s[0];
    };
    const col = document.createElement('input');
    col.type = 'color'; col.value = hexOf(s[1]);
    col.oninput = () => { s[1] = linearOfHex(col.value); S.cmap.name = ''; changed(false, true); };
    col.onchange = () => commit();
    const del = document.createElement('button');
    del.textContent = '×'; del.disabled = k === 0 || k === n - 1;
    del.onclick = () => { S.cmap.stops.splice(k, 1); S.cmap.name = ''; changed(true); };
    row.append(pos, col, del);
    box.appendChild(row);
  });
}

// ---------------------------------------------------------------- the live noise
const noiseCanvas = $('noise');
let noiseBusy = false, noiseDirty = true;
const design = {  // read by the browser tests (tests/app/design_browser_test.py)
  state: S, noiseUpdates: 0, noiseShownSpec: null, noiseInfo: null, lastNoise: null,
  spectrumShownSpec: null, previewPasses: 0, updateTimes: [], imports: 0,
};
window.gtDesign = design;
design.handleAt = (name, i) => design_handleAt(name, i);
design.freqAt = (fx, fy) => design_freqAt(fx, fy);

function drawNoise() {
  const n = design.lastNoise, info = design.noiseInfo;
  if (!n) return;
  const W = info.width, H = info.height;
  const ctx = noiseCanvas.getContext('2d');
  const img = ctx.createImageData(W, H);
  const lut = stopsLut(S.cmap.stops);
  // t = 0.5 + 0.5 n / (range sigma), the mapping of texture slots (docs/COLORMAPS.md).
  const k = info.variance > 0 ? (0.5 / (S.range * Math.sqrt(info.variance))) * 255 : 0;
  const d = img.data;
  for (let i = 0, j = 0; i < W * H; i++, j += 4) {
    let t = (127.5 + k * n[i]) | 0;
    t = t < 0 ? 0 : t > 255 ? 255 : t;
    d[j] = lut[3 * t]; d[j + 1] = lut[3 * t + 1]; d[j + 2] = lut[3 * t + 2]; d[j + 3] = 255;
  }
  ctx.putImageData(img, 0, 0);
}

// exact: the image `gabortrace noise` writes, bit for bit (the batch path); otherwise the
// same noise splatted (GaborNoise2D::rasterize), equal up to rounding and several times
// faster: what is shown while a widget is being dragged.
async function fetchNoise(specJson, exact) {
  const r = await fetch('/api/noise', { method: 'POST', body: JSON.stringify({ spec: specJson, size: 512, exact }) });
  if (!r.ok) throw new Error(await errorOf(r));
  const buf = await r.arrayBuffer();
  const h = (k) => r.headers.get(k);
  return {
    data: new Float32Array(buf),
    info: { width: +h('X-Width'), height: +h('X-Height'), variance: +h('X-Variance'),
            sampleVariance: +h('X-Sample-Variance'), seconds: +h('X-Seconds') },
  };
}

async function pumpNoise() {
  if (noiseBusy || !noiseDirty) return;
  noiseDirty = false;
  noiseBusy = true;
  const text = JSON.stringify(S.spec), exact = drag === null;
  try {
    const { data, info } = await fetchNoise(JSON.parse(text), exact);
    design.lastNoise = data; design.noiseInfo = info;
    design.noiseShownSpec = exact ? text : null;
    drawNoise();
    design.noiseUpdates++;
    const now = performance.now();
    design.updateTimes.push(now);
    while (design.updateTimes.length && now - design.updateTimes[0] > 2000) design.updateTimes.shift();
    $('variance').textContent =
      `variance: analytic ${info.variance.toPrecision(5)} (Eq. 9, summed over layers), sample ${info.sampleVariance.toPrecision(5)}`;
    $('fps').textContent = `noise ${(1000 * info.seconds).toFixed(0)} ms on the server (${exact ? 'exact' : 'live'}) · ${design.updateTimes.length / 2} updates/s`;
    clearError();
  } catch (e) {
    showError(e.message);
  } finally {
    noiseBusy = false;
    pumpNoise();
  }
}

// Measures the whole update loop (request, transfer, colour map, draw) over n updates.
design.benchNoise = async function (n, exact) {
  const t0 = performance.now();
  for (let i = 0; i < n; i++) {
    const { data, info } = await fetchNoise(S.spec, exact);
    design.lastNoise = data; design.noiseInfo = info;
    drawNoise();
  }
  return (1000 * n) / (performance.now() - t0);
};

// ---------------------------------------------------------------- spectrum requests
let specBusy = false, specDirty = true;
async function pumpSpectrum() {
  if (specBusy || !specDirty) return;
  specDirty = false;
  specBusy = true;
  const text = JSON.stringify(S.spec), fmax = S.fmax, exact = drag === null;
  try {
    const r = await fetch('/api/spectrum', { method: 'POST', body: JSON.stringify({ spec: JSON.parse(text), grid: 128, fmax, size: 512, exact }) });
    if (!r.ok) throw new Error(await errorOf(r));
    const all = new Float32Array(await r.arrayBuffer());
    const N = +r.headers.get('X-Grid');
    lastSpectrum = { N, fmax, analytic: all.subarray(0, N * N), measured: all.subarray(N * N) };
    design.spectrumShownSpec = exact ? text : null;
    $('spectrum-info').textContent = `analytic (Eq. 10/12) and measured, ${(1000 * +r.headers.get('X-Seconds')).toFixed(0)} ms`;
    drawSpectrum();
    drawPeriodogram();
  } catch (e) {
    showError(e.message);
  } finally {
    specBusy = false;
    pumpSpectrum();
  }
}

// ---------------------------------------------------------------- surface preview
// Progressive: passes of 2 spp with successive seeds, averaged here, until 32 spp; any
// change restarts it after a short pause.
const previewCanvas = $('preview');
let previewGen = 0, previewTimer = null, previewRunning = false;
function previewRequest(seed) {
  const scene = $('preview-scene').value;
  const body = {
    spec: S.spec, scene, slot: $('preview-slot').value, colormap: { stops: S.cmap.stops },
    prefilter: S.prefilter, filter: $('preview-filter').checked,
    width: previewCanvas.width / 2, height: previewCanvas.height / 2, spp: 2, seed,
  };
  if (scene !== 'scene') body.scale = parseFloat($('preview-scale').value) || 100;
  return body;
}
function schedulePreview() {
  previewGen++;
  design.previewIdle = false;
  clearTimeout(previewTimer);
  previewTimer = setTimeout(runPreview, 250);
}
async function runPreview() {
  if (previewRunning) { previewTimer = setTimeout(runPreview, 100); return; }
  previewRunning = true;
  design.previewIdle = false;
  const gen = previewGen;
  const W = previewCanvas.width / 2, H = previewCanvas.height / 2;
  const acc = new Float32Array(W * H * 3);
  let passes = 0;
  try {
    while (gen === previewGen && passes < 16) {
      const r = await fetch('/api/preview', { method: 'POST', body: JSON.stringify(previewRequest(passes)) });
      if (!r.ok) { showError(await errorOf(r)); break; }
      const rgb = new Float32Array(await r.arrayBuffer());
      if (gen !== previewGen) break;
      for (let i = 0; i < acc.length; i++) acc[i] += rgb[i];
      passes++;
      design.previewPasses++;
      const ctx = previewCanvas.getContext('2d');
      const img = ctx.createImageData(W, H);
      for (let i = 0; i < W * H; i++) {
        for (let c = 0; c < 3; c++) img.data[4 * i + c] = 255 * linearToSrgb(acc[3 * i + c] / passes);
        img.data[4 * i + 3] = 255;
      }
      const tmp = document.createElement('canvas');
      tmp.width = W; tmp.height = H;
      tmp.getContext('2d').putImageData(img, 0, 0);
      ctx.drawImage(tmp, 0, 0, previewCanvas.width, previewCanvas.height);
      $('preview-info').textContent = `${2 * passes} spp, ${(1000 * +r.headers.get('X-Seconds')).toFixed(0)} ms per pass`;
    }
  } catch (e) {
    showError(e.message);
  } finally {
    previewRunning = false;
    design.previewIdle = gen === previewGen;
  }
}

function fillSlots() {
  const sc = scenes.find((s) => s.id === $('preview-scene').value) || scenes[0];
  const sel = $('preview-slot');
  sel.innerHTML = '';
  for (const s of sc.slots) { const o = document.createElement('option'); o.value = o.textContent = s; sel.appendChild(o); }
  $('preview-scale').disabled = sc.id === 'scene';
}

// ---------------------------------------------------------------- wiring
// Something changed: redraw now, request new images; `done` ends an edit (undo step).
function changed(done, colourOnly) {
  if (!colourOnly) { noiseDirty = true; specDirty = true; pumpNoise(); pumpSpectrum(); }
  drawNoise();
  drawSpectrum();
  if (done) { renderLayers(); renderGlobals(); renderColormap(); commit(); }
  else if (!colourOnly) renderLayers();
  else renderColormap();
  schedulePreview();
}
function refreshAll() {
  renderLayers(); renderGlobals(); renderColormap();
  $('fmax').value = String(S.fmax);
  changed(false);
}

function addLayer(type) {
  S.spec.layers.push(newLayer(type));
  S.selected = S.spec.layers.length - 1;
  changed(true);
}
$('add-anisotropic').onclick = () => addLayer('anisotropic');
$('add-isotropic').onclick = () => addLayer('isotropic');
$('add-sector').onclick = () => addLayer('sector');
$('layer-remove').onclick = () => {
  if (S.spec.layers.length <= 1) return;
  S.spec.layers.splice(S.selected, 1);
  S.selected = Math.min(S.selected, S.spec.layers.length - 1);
  changed(true);
};
const move = (d) => {
  const i = S.selected, j = i + d, Ls = S.spec.layers;
  if (j < 0 || j >= Ls.length) return;
  [Ls[i], Ls[j]] = [Ls[j], Ls[i]];
  S.selected = j;
  changed(true);
};
$('layer-up').onclick = () => move(-1);
$('layer-down').onclick = () => move(1);
$('mode').onchange = () => {
  S.spec.mode = $('mode').value;
  // window and stratified exist only in fast mode (the parser refuses them otherwise).
  if (S.spec.mode !== 'fast') { S.spec.window = false; S.spec.stratified = false; }
  changed(true);
};
$('window').onchange = () => { S.spec.window = $('window').checked; changed(true); };
$('stratified').onchange = () => { S.spec.stratified = $('stratified').checked; changed(true); };
const intInput = (id, set) => {
  $(id).onchange = () => {
    const v = Number($(id).value);
    if (Number.isInteger(v) && v >= 0) { set(v); changed(true); } else renderGlobals();
  };
};
intInput('seed', (v) => { S.spec.seed = v; });
intInput('period', (v) => { S.spec.period = v; if (v) S.spec.tile_size = 0; });
$('tile_size').onchange = () => {
  const v = Number($('tile_size').value);
  if (Number.isFinite(v) && v >= 0) { S.spec.tile_size = v; if (v) S.spec.period = 0; changed(true); } else renderGlobals();
};
$('fmax').onchange = () => { S.fmax = parseFloat($('fmax').value); specDirty = true; pumpSpectrum(); drawSpectrum(); };
$('cmap-preset').onchange = () => {
  const name = $('cmap-preset').value;
  if (colormaps[name]) { S.cmap = { name, stops: JSON.parse(JSON.stringify(colormaps[name])) }; changed(true, true); commit(); }
};
$('cmap-range').onchange = () => {
  const v = parseFloat($('cmap-range').value);
  if (v > 0) { S.range = v; changed(true, true); commit(); }
};
$('cmap-prefilter').onchange = () => { S.prefilter = $('cmap-prefilter').checked; changed(true, true); commit(); };
$('cmap-add').onclick = () => {
  // Split the widest gap.
  const st = S.cmap.stops;
  let k = 0;
  for (let i = 0; i < st.length - 1; i++) if (st[i + 1][0] - st[i][0] > st[k + 1][0] - st[k][0]) k = i;
  const t = 0.5 * (st[k][0] + st[k + 1][0]);
  st.splice(k + 1, 0, [Number(t.toFixed(4)), st[k][1].map((v, c) => 0.5 * (v + st[k + 1][1][c]))]);
  S.cmap.name = '';
  changed(true, true); commit();
};
$('preview-scene').onchange = () => { fillSlots(); schedulePreview(); };
$('preview-slot').onchange = schedulePreview;
$('preview-scale').onchange = schedulePreview;
$('preview-filter').onchange = schedulePreview;
$('undo').onclick = undo;
$('redo').onclick = redo;
document.addEventListener('keydown', (ev) => {
  if (ev.target.tagName === 'TEXTAREA' || ev.target.tagName === 'INPUT') return;
  if ((ev.ctrlKey || ev.metaKey) && ev.key.toLowerCase() === 'z') { ev.shiftKey ? redo() : undo(); ev.preventDefault(); }
});

function exportSpec() {
  const text = JSON.stringify(S.spec, null, 2);
  $('spec-text').value = text;
  $('download').href = 'data:application/json;charset=utf-8,' + encodeURIComponent(text + '\n');
  $('download').download = 'noise.json';
  return text;
}
design.exportSpec = exportSpec;
$('export').onclick = exportSpec;
$('export-slot').onclick = () => {
  const slot = { noise: S.spec, colormap: { stops: S.cmap.stops }, range: S.range, prefilter: S.prefilter };
  const text = JSON.stringify(slot, null, 2);
  $('spec-text').value = text;
  $('download').href = 'data:application/json;charset=utf-8,' + encodeURIComponent(text + '\n');
  $('download').download = 'slot.json';
};
// Import: the server parses the text (src/config/noise_json), so errors carry the same
// JSON pointers as `gabortrace noise --spec`.
$('import').onclick = async () => {
  try {
    const r = await fetch('/api/spec', { method: 'POST', body: $('spec-text').value });
    if (!r.ok) { showError('import: ' + (await errorOf(r))); return; }
    S.spec = await r.json();
    S.selected = 0;
    clearError();
    changed(true);
    design.imports++;
  } catch (e) {
    showError(e.message);
  }
};

async function start() {
  const r = await fetch('/api/state');
  if (!r.ok) { showError(await errorOf(r)); return; }
  const st = await r.json();
  S.spec = st.spec;
  // Stops arrive as floats widened to double (0.1 -> 0.10000000149); six digits suffice.
  const r6 = (v) => Number(v.toPrecision(6));
  colormaps = {};
  for (const [name, stops] of Object.entries(st.colormaps)) colormaps[name] = stops.map(([t, c]) => [r6(t), c.map(r6)]);
  scenes = st.scenes;
  const preset = $('cmap-preset');
  const none = document.createElement('option'); none.value = ''; none.textContent = '(custom)'; preset.appendChild(none);
  for (const name of Object.keys(colormaps)) { const o = document.createElement('option'); o.value = o.textContent = name; preset.appendChild(o); }
  if (colormaps.marble) S.cmap = { name: 'marble', stops: JSON.parse(JSON.stringify(colormaps.marble)) };
  const ss = $('preview-scene');
  for (const s of scenes) { const o = document.createElement('option'); o.value = s.id; o.textContent = s.name; ss.appendChild(o); }
  if (scenes.some((s) => s.id === 'scene')) ss.value = 'scene';
  fillSlots();
  committed = snapshot();
  updateUndoButtons();
  refreshAll();
  exportSpec();
  design.ready = true;
}
start().catch((e) => showError(e.message));
