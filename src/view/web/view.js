// visforce view: the page. It asks the server (docs/viewer.md) for the scenario and its controls,
// sends the overrides of every change as a run request, and draws the answer: the arm (three.js),
// the time series (dygraphs), the camera's image and the verdicts. window.visforceView exposes the
// state the browser tests read.
'use strict';

const View = {
  ready: false,       // the first run is drawn
  runs: 0,            // runs drawn
  scenario: null,     // GET /api/scenario's answer
  overrides: new Map(),  // slider key -> value text
  extra: [],          // the "any key" overrides, KEY=VALUE
  run: null,          // {header, columns: {name: Float64Array}}
  latencies: [],      // ms from a change to its plots redrawn
  lastLatencyMs: null,
  lastPayloadBytes: null,
  margins: null,
  certificate: null,
  map: null,          // POST /api/map's answer
  problems: [],
  time: 0,
  playing: true,
  speed: 1,
};
window.visforceView = View;

const $ = (id) => document.getElementById(id);

// ---- requests ----------------------------------------------------------------------------------

function overrideList() {
  const out = [];
  for (const [k, v] of View.overrides) out.push(k + '=' + v);
  return out.concat(View.extra);
}

const pending = {};  // route -> AbortController of its request in flight
// This page's session: a queued run of an older generation is dropped by the server (409).
const session = Array.from(crypto.getRandomValues(new Uint8Array(12)), (b) => b.toString(16).padStart(2, '0')).join('');
let generation = 0;
async function post(route, body) {
  if (pending[route]) pending[route].abort();
  const ctl = new AbortController();
  pending[route] = ctl;
  const res = await fetch('api/' + route, {method: 'POST', body: JSON.stringify(body), signal: ctl.signal,
                                           headers: {'Content-Type': 'application/json'}});
  if (pending[route] === ctl) delete pending[route];
  return res;
}

// The run payload: magic, uint32 header length, header JSON, then the columns as float64.
function parsePayload(buffer) {
  const bytes = new Uint8Array(buffer);
  const magic = new TextDecoder().decode(bytes.subarray(0, 8));
  if (magic !== 'VFVIEW01') throw new Error('not a run payload: ' + magic);
  const length = new DataView(buffer).getUint32(8, true);
  const header = JSON.parse(new TextDecoder().decode(bytes.subarray(12, 12 + length)));
  const offset = 12 + length;
  const rows = header.rows;
  const columns = {};
  header.columns.forEach((name, c) => {
    columns[name] = new Float64Array(buffer, offset + 8 * c * rows, rows);
  });
  return {header, columns};
}

let changeStart = null;
let verdictTimer = null;
function changed() {
  if (changeStart === null) changeStart = performance.now();
  // The verdicts (margins, certificate) wait until the changes pause: a slider's drag runs at
  // every step, and they would take the cores from the next run.
  clearTimeout(verdictTimer);
  for (const route of ['margins', 'certify', 'map']) if (pending[route]) pending[route].abort();
  requestRun();
}

async function requestRun() {
  const started = changeStart;
  $('busy').hidden = false;
  let res;
  try {
    res = await post('run', {set: overrideList(), session, generation: ++generation});
  } catch (e) {
    if (e.name === 'AbortError') return;  // a newer change took its place
    showError('the server does not answer: ' + e.message);
    return;
  }
  if (res.status === 409) return;  // superseded: a later change's run is on its way
  if (res.status === 400) {
    const body = await res.json();
    showProblems(body.problems);
    $('busy').hidden = true;
    changeStart = null;
    return;
  }
  if (!res.ok) {
    const body = await res.json().catch(() => ({error: res.statusText}));
    showError(body.error || res.statusText);
    $('busy').hidden = true;
    changeStart = null;
    return;
  }
  const tResponse = performance.now();
  const buffer = await res.arrayBuffer();
  View.lastPayloadBytes = buffer.byteLength;
  View.run = parsePayload(buffer);
  const tParsed = performance.now();
  showProblems([]);
  drawRun();
  View.timing = {request: tResponse - started, parse: tParsed - tResponse, draw: performance.now() - tParsed};
  requestAnimationFrame(() => {
    if (started !== null) {
      View.lastLatencyMs = performance.now() - started;
      View.latencies.push(View.lastLatencyMs);
    }
    changeStart = null;
    View.runs += 1;
    View.ready = true;
    $('busy').hidden = true;
  });
  clearTimeout(verdictTimer);
  verdictTimer = setTimeout(requestVerdicts, 300);
}

async function requestVerdicts() {
  const body = {set: overrideList()};
  View.margins = null;
  View.certificate = null;
  setVerdict('rho', 'ρ at the operating point', 'computing…');
  setVerdict('delay', 'camera delay margin', 'computing…');
  setVerdict('cert', "Theorem 2 over analysis.region", 'computing…');
  try {
    const m = await post('margins', body);
    const mj = await m.json();
    View.margins = mj;
    if (!m.ok) {
      setVerdict('rho', 'ρ at the operating point', (mj.problems || [mj.error]).join('; '));
      setVerdict('delay', 'camera delay margin', '—');
    } else if (!mj.sampled) {
      setVerdict('rho', 'ρ at the operating point', 'continuous loop (no sensing)');
      setVerdict('delay', 'camera delay margin', '—');
    } else {
      setVerdict('rho', 'ρ at the operating point', mj.rho.toPrecision(5) + (mj.stable ? ' < 1: stable' : ' ≥ 1: unstable'),
                 mj.stable);
      setVerdict('delay', 'camera delay margin', mj.camera_delay_margin === null ? mj.camera_delay_margin_reason :
                 (1000 * mj.camera_delay_margin).toFixed(1) + ' ms (latency ' +
                 (1000 * mj.max_latency).toFixed(0) + ' ms searched)');
    }
  } catch (e) {
    if (e.name === 'AbortError') return;
  }
  requestMap(body);
  try {
    const c = await post('certify', body);
    const cj = await c.json();
    View.certificate = cj;
    if (!c.ok) {
      setVerdict('cert', 'Theorem 2 over analysis.region', (cj.problems || [cj.error]).join('; '));
    } else {
      const gamma = cj.certificate.gamma !== undefined ? cj.certificate.gamma : null;
      setVerdict('cert', 'Theorem 2 over analysis.region',
                 (cj.holds ? 'holds' : 'does not hold') + (gamma !== null ? ' (γ = ' + gamma + ')' : ''), cj.holds);
    }
  } catch (e) {
    if (e.name === 'AbortError') return;
  }
}

// ---- controls ----------------------------------------------------------------------------------

function toSlider(c, v) {
  if (c.scale === 'log') return 1000 * Math.log(v / c.min) / Math.log(c.max / c.min);
  return 1000 * (v - c.min) / (c.max - c.min);
}
function fromSlider(c, s) {
  if (c.scale === 'log') return c.min * Math.pow(c.max / c.min, s / 1000);
  return c.min + (c.max - c.min) * s / 1000;
}
function shortest(v) {
  for (let p = 3; p <= 17; ++p) {
    const t = Number(v.toPrecision(p));
    if (Math.abs(t - v) <= 1e-3 * Math.abs(v) || p === 17) return String(t);
  }
  return String(v);
}

function buildControls(list) {
  const root = $('sliders');
  root.innerHTML = '';
  for (const c of list) {
    const div = document.createElement('div');
    div.className = 'control';
    div.dataset.key = c.key;
    const label = document.createElement('label');
    const name = document.createElement('span');
    name.textContent = c.label + (c.unit ? ' [' + c.unit + ']' : '');
    name.title = c.key;
    const number = document.createElement('input');
    number.type = 'number';
    number.step = 'any';
    number.value = String(c.value);
    number.setAttribute('aria-label', c.key);
    label.append(name, number);
    const slider = document.createElement('input');
    slider.type = 'range';
    slider.min = 0;
    slider.max = 1000;
    slider.value = toSlider(c, c.value);
    slider.setAttribute('aria-label', c.key + ' slider');
    slider.dataset.key = c.key;
    const problem = document.createElement('div');
    problem.className = 'problem';
    div.append(label, slider, problem);
    root.append(div);
    slider.addEventListener('input', () => {
      changeStart = performance.now();
      const v = shortest(fromSlider(c, Number(slider.value)));
      number.value = v;
      View.overrides.set(c.key, v);
      changed();
    });
    number.addEventListener('change', () => {
      changeStart = performance.now();
      View.overrides.set(c.key, number.value.trim() === '' ? '' : number.value);
      const v = Number(number.value);
      if (Number.isFinite(v)) slider.value = toSlider(c, v);
      changed();
    });
  }
}

function showProblems(problems) {
  View.problems = problems;
  document.querySelectorAll('.control .problem').forEach((p) => { p.textContent = ''; });
  const rest = [];
  for (const line of problems) {
    // The validator's line starts with the key it names: shown beside that key's field.
    const key = line.split(/[ :=]/)[0];
    const field = document.querySelector('.control[data-key="' + CSS.escape(key) + '"] .problem');
    if (field) field.textContent += line + '\n';
    else rest.push(line);
  }
  $('set-problems').textContent = rest.join('\n');
  if (problems.length) setStatus('error', 'invalid');
}

function showError(text) {
  $('set-problems').textContent = text;
  setStatus('error', 'error');
}

function setStatus(cls, text) {
  const s = $('status');
  s.className = 'badge ' + cls;
  s.textContent = text;
}

function renderExtra() {
  const list = $('set-list');
  list.innerHTML = '';
  View.extra.forEach((e, i) => {
    const line = document.createElement('code');
    line.textContent = e + '  ';
    const x = document.createElement('a');
    x.href = '#';
    x.textContent = '×';
    x.addEventListener('click', (ev) => { ev.preventDefault(); View.extra.splice(i, 1); renderExtra(); changed(); });
    line.append(x);
    list.append(line);
  });
}

// ---- the verdicts ------------------------------------------------------------------------------

function setVerdict(id, label, text, holds) {
  let row = document.getElementById('verdict-' + id);
  if (!row) {
    row = document.createElement('tr');
    row.id = 'verdict-' + id;
    row.innerHTML = '<td></td><td></td>';
    $('verdicts').tBodies[0].append(row);
  }
  row.cells[0].textContent = label;
  row.cells[1].textContent = text;
  row.cells[1].className = holds === undefined ? '' : (holds ? 'holds' : 'fails');
}

function drawVerdicts(h) {
  setStatus(h.status, h.status.replace('_', ' '));
  const s = h.summary;
  setVerdict('status', 'run', h.status + ', ' + h.rows + ' samples, ' + h.wall_ms.toFixed(1) + ' ms');
  if (s.passivity_residual !== undefined) {
    // Zero for the continuous law (Lemma 1); a sampled loop's held torque is not the law's, and its
    // residual is what sampling costs (docs/sampled-loop.md).
    setVerdict('lemma1', 'Lemma 1: V(T) − V(0) − ∫uᵀν dt', Number(s.passivity_residual).toExponential(2) + ' J' +
               (s.sensing ? ' (sampled loop)' : ''));
  }
  if (s.empirical_l2_gain !== undefined && s.empirical_l2_gain !== null) {
    setVerdict('gain', 'measured L2 gain √(∫‖z‖²/∫‖w‖²)', Number(s.empirical_l2_gain).toPrecision(4));
  }
  const events = $('events');
  events.innerHTML = '';
  for (const e of s.events || []) {
    const li = document.createElement('li');
    li.textContent = 't = ' + e.t + ' s: ' + e.kind + ': ' + e.detail;
    events.append(li);
  }
}

// ---- the stability map ------------------------------------------------------------------------

// The map's cells: rates (log-spaced) upwards, latencies (evenly spaced) rightwards.
const MAP_MARGIN = {left: 48, right: 70, top: 8, bottom: 30};

async function requestMap(body) {
  let res;
  try {
    res = await post('map', body);
  } catch (e) {
    if (e.name === 'AbortError') return;
    throw e;
  }
  const m = await res.json();
  View.map = res.ok ? m : null;
  $('map-note').textContent = !res.ok ? (m.problems || [m.error]).join('; ') :
    (m.sampled ? 'click a cell to run it there; ○ the operating point, the line ρ = 1' :
                 'a continuous loop: no camera rate or latency (add a sensing section)');
  drawMap();
}

function mapGeometry() {
  const cv = $('map');
  const m = View.map;
  const w = cv.width - MAP_MARGIN.left - MAP_MARGIN.right, h = cv.height - MAP_MARGIN.top - MAP_MARGIN.bottom;
  const nr = m.rates.length, nl = m.latencies.length;
  return {cv, m, w, h, nr, nl, cw: w / nl, ch: h / nr};
}

function rhoColour(r) {
  if (r === null) return '#bbbbbb';
  if (r >= 1) {
    const a = Math.min(1, (r - 1) / 0.5);
    return `rgb(${Math.round(230 - 60 * a)}, ${Math.round(80 - 60 * a)}, ${Math.round(70 - 50 * a)})`;
  }
  // 0 → blue-green, 1 → pale yellow.
  return `rgb(${Math.round(40 + 210 * r)}, ${Math.round(120 + 110 * r)}, ${Math.round(140 - 20 * r)})`;
}

function drawMap() {
  const cv = $('map');
  const ctx = cv.getContext('2d');
  ctx.clearRect(0, 0, cv.width, cv.height);
  if (!View.map || !View.map.sampled) return;
  const g = mapGeometry();
  for (let i = 0; i < g.nr; ++i) {
    for (let j = 0; j < g.nl; ++j) {
      ctx.fillStyle = rhoColour(g.m.rho[i][j]);
      ctx.fillRect(MAP_MARGIN.left + j * g.cw, MAP_MARGIN.top + (g.nr - 1 - i) * g.ch, Math.ceil(g.cw), Math.ceil(g.ch));
    }
  }
  // ρ = 1: the edges between a stable cell and an unstable one.
  ctx.strokeStyle = '#111';
  ctx.lineWidth = 2;
  ctx.beginPath();
  const unstable = (i, j) => g.m.rho[i][j] === null || g.m.rho[i][j] >= 1;
  for (let i = 0; i < g.nr; ++i) {
    for (let j = 0; j < g.nl; ++j) {
      const x = MAP_MARGIN.left + j * g.cw, y = MAP_MARGIN.top + (g.nr - 1 - i) * g.ch;
      if (j + 1 < g.nl && unstable(i, j) !== unstable(i, j + 1)) { ctx.moveTo(x + g.cw, y); ctx.lineTo(x + g.cw, y + g.ch); }
      if (i + 1 < g.nr && unstable(i, j) !== unstable(i + 1, j)) { ctx.moveTo(x, y); ctx.lineTo(x + g.cw, y); }
    }
  }
  ctx.stroke();
  // Axes.
  ctx.fillStyle = '#222';
  ctx.font = '11px sans-serif';
  ctx.textAlign = 'right';
  for (let i = 0; i < g.nr; i += Math.max(1, Math.floor(g.nr / 6))) {
    ctx.fillText(g.m.rates[i] + ' Hz', MAP_MARGIN.left - 4, MAP_MARGIN.top + (g.nr - 0.5 - i) * g.ch + 4);
  }
  ctx.textAlign = 'center';
  for (let j = 0; j < g.nl; j += Math.max(1, Math.floor(g.nl / 6))) {
    ctx.fillText((1000 * g.m.latencies[j]).toFixed(0) + ' ms', MAP_MARGIN.left + (j + 0.5) * g.cw, cv.height - 12);
  }
  ctx.fillText('camera latency', MAP_MARGIN.left + g.w / 2, cv.height - 1);
  // The colour scale.
  for (let k = 0; k <= 20; ++k) {
    ctx.fillStyle = rhoColour(1.5 * (20 - k) / 20);
    ctx.fillRect(cv.width - MAP_MARGIN.right + 14, MAP_MARGIN.top + k * g.h / 21, 12, g.h / 21 + 1);
  }
  ctx.fillStyle = '#222';
  ctx.textAlign = 'left';
  ctx.fillText('ρ 1.5', cv.width - MAP_MARGIN.right + 30, MAP_MARGIN.top + 8);
  ctx.fillText('1', cv.width - MAP_MARGIN.right + 30, MAP_MARGIN.top + g.h / 3 + 4);
  ctx.fillText('0', cv.width - MAP_MARGIN.right + 30, MAP_MARGIN.top + g.h);
  // The operating point, where it falls among the cells' centres.
  const p = mapPoint(g, View.map.rate, View.map.latency);
  ctx.strokeStyle = '#000';
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.arc(p.x, p.y, 6, 0, 2 * Math.PI);
  ctx.stroke();
}

// A (rate, latency)'s place on the map: linear in latency, linear in log rate between the centres.
function mapPoint(g, rate, latency) {
  const l0 = g.m.latencies[0], l1 = g.m.latencies[g.nl - 1];
  const r0 = Math.log(g.m.rates[0]), r1 = Math.log(g.m.rates[g.nr - 1]);
  const fj = g.nl > 1 ? (latency - l0) / (l1 - l0) * (g.nl - 1) : 0;
  const fi = g.nr > 1 ? (Math.log(rate) - r0) / (r1 - r0) * (g.nr - 1) : 0;
  return {x: MAP_MARGIN.left + (fj + 0.5) * g.cw, y: MAP_MARGIN.top + (g.nr - 0.5 - fi) * g.ch};
}

function setControl(key, value) {
  View.overrides.set(key, String(value));
  const div = document.querySelector('.control[data-key="' + CSS.escape(key) + '"]');
  if (!div) return;
  const c = View.scenario.controls.find((x) => x.key === key);
  div.querySelector('input[type=number]').value = String(value);
  div.querySelector('input[type=range]').value = toSlider(c, value);
}

function bindMap() {
  $('map').addEventListener('click', (ev) => {
    if (!View.map || !View.map.sampled) return;
    const g = mapGeometry();
    const r = g.cv.getBoundingClientRect();
    const x = (ev.clientX - r.left) * g.cv.width / r.width - MAP_MARGIN.left;
    const y = (ev.clientY - r.top) * g.cv.height / r.height - MAP_MARGIN.top;
    const j = Math.floor(x / g.cw), i = g.nr - 1 - Math.floor(y / g.ch);
    if (i < 0 || i >= g.nr || j < 0 || j >= g.nl) return;
    changeStart = performance.now();
    setControl('sensing.camera.rate', g.m.rates[i]);
    setControl('sensing.camera.latency', g.m.latencies[j]);
    View.mapClicked = {rate: g.m.rates[i], latency: g.m.latencies[j], rho: g.m.rho[i][j]};
    changed();
  });
}

// ---- plots -------------------------------------------------------------------------------------

// The figures visforce plot draws, as panels of columns against t.
const PLOTS = [
  {id: 's', title: 's = (F_ex, c_ey), (15)', columns: ['s1', 's2'], labels: ['s1 [N]', 's2 [px]']},
  {id: 'xi', title: 'ξ = q̇ − u_d, (20): Fig. 4', columns: ['xi1', 'xi2'], labels: ['ξ1 [rad/s]', 'ξ2 [rad/s]']},
  {id: 'tau', title: 'torques τ, (19)', columns: ['tau1', 'tau2'], labels: ['τ1 [N m]', 'τ2 [N m]']},
  {id: 'force', title: 'contact force F', columns: ['Fx', 'Fy'], labels: ['Fx [N]', 'Fy [N]']},
  {id: 'image', title: 'image point f_y and the virtual image c_y', columns: ['fy', 'cy'], labels: ['f_y [px]', 'c_y [px]']},
  {id: 'storage', title: 'storage V and ∫uᵀν dt (Lemma 1)', columns: ['V', 'supplied'], labels: ['V [J]', 'V(0) + ∫uᵀν [J]']},
  {id: 'z', title: '‖z‖ (Theorem 2\'s output)', columns: ['z'], labels: ['‖z‖']},
];
const graphs = {};
View.graph = (id) => graphs[id];  // a plot's dygraph (.graph) and the run's rows it draws (.rows), for the tests

function derived(run) {
  // V(0) + ∫ uᵀν dt by the trapezoid rule on the output grid: the storage's supply (Lemma 1).
  const t = run.columns.t, uv = run.columns.uv, V = run.columns.V;
  const out = new Float64Array(t.length);
  if (t.length) out[0] = V[0];
  for (let k = 1; k < t.length; ++k) out[k] = out[k - 1] + 0.5 * (uv[k] + uv[k - 1]) * (t[k] - t[k - 1]);
  run.columns.supplied = out;
}

function buildPlots() {
  const root = $('plots');
  for (const p of PLOTS) {
    const title = document.createElement('div');
    title.className = 'plot-title';
    title.textContent = p.title;
    const div = document.createElement('div');
    div.className = 'plot';
    div.id = 'plot-' + p.id;
    const cursor = document.createElement('div');
    cursor.className = 'cursor';
    root.append(title, div);
    graphs[p.id] = {spec: p, div, cursor, graph: null};
  }
}

// The rows a plot draws: per pixel column of its width, the first, the last and each series'
// smallest and largest sample (the M4 reduction), so that the lines drawn are those of every sample
// while dygraphs gets a few thousand rows, not the run's 10,000 or 100,000.
function m4Rows(t, cols, lo, hi, width) {
  const n = t.length;
  let a = 0, b = n - 1;
  while (a < n && t[a] < lo) ++a;
  while (b > a && t[b] > hi) --b;
  if (b - a + 1 <= 4 * width) {
    const all = [];
    for (let k = Math.max(0, a - 1); k <= Math.min(n - 1, b + 1); ++k) all.push(k);
    return all;
  }
  const rows = [];
  const span = (t[b] - t[a]) || 1;
  const m = cols.length;
  const picks = new Int32Array(2 + 2 * m);
  if (a > 0) rows.push(a - 1);  // the line into the window
  let k = a;
  for (let bucket = 0; k <= b; ++bucket) {
    const end = bucket === width - 1 ? Infinity : t[a] + span * (bucket + 1) / width;
    if (t[k] >= end) continue;
    let np = 0;
    picks[np++] = k;
    const first = k;
    for (let i = 0; i < m; ++i) { picks[1 + 2 * i] = first; picks[2 + 2 * i] = first; }
    for (; k <= b && t[k] < end; ++k) {
      for (let i = 0; i < m; ++i) {
        const v = cols[i][k];
        if (v < cols[i][picks[1 + 2 * i]]) picks[1 + 2 * i] = k;
        if (v > cols[i][picks[2 + 2 * i]]) picks[2 + 2 * i] = k;
      }
    }
    np = 1 + 2 * m;
    picks[np++] = k - 1;  // the bucket's last
    const sorted = Array.from(picks.subarray(0, np)).sort((x, y) => x - y);
    for (let i = 0; i < sorted.length; ++i) if (i === 0 || sorted[i] !== sorted[i - 1]) rows.push(sorted[i]);
  }
  if (b < n - 1) rows.push(b + 1);  // the line out of it
  return rows;
}

function plotData(g, lo, hi) {
  const run = View.run;
  const t = run.columns.t;
  const cols = g.spec.columns.map((c) => run.columns[c]);
  const width = Math.max(100, g.div.clientWidth || 600);
  const rows = m4Rows(t, cols, lo, hi, width);
  g.rows = rows;
  return rows.map((k) => [t[k]].concat(cols.map((c) => c[k])));
}

function drawPlots() {
  const t = View.run.columns.t;
  const lo = t[0], hi = t[t.length - 1];
  for (const id in graphs) {
    const g = graphs[id];
    const data = plotData(g, lo, hi);
    const options = {labels: ['t'].concat(g.spec.labels), legend: 'always', animatedZooms: false, logscale: id === 'z',
                     strokeWidth: 1.2, colors: ['#1d3557', '#e63946'], dateWindow: null,
                     axes: {y: {axisLabelWidth: 56,
                                axisLabelFormatter: (v) => (id === 'z' ? Number(v).toExponential(0) : String(Number(v.toPrecision(4))))}},
                     clickCallback: (e, x) => setTime(x), drawCallback: () => placeCursor(g),
                     zoomCallback: (x0, x1) => {
                       // Zoomed in: the samples of the window, reduced again to its width.
                       const full = x0 <= lo && x1 >= hi;
                       g.graph.updateOptions({file: plotData(g, full ? lo : x0, full ? hi : x1)});
                     }};
    if (!g.graph) {
      g.graph = new Dygraph(g.div, data, options);
      g.div.append(g.cursor);
    } else {
      g.graph.updateOptions({file: data, dateWindow: null});  // the other options are the first run's
    }
  }
}

function placeCursor(g) {
  if (!g.graph) return;
  const x = g.graph.toDomXCoord(View.time);
  g.cursor.style.left = x + 'px';
  g.cursor.style.display = Number.isFinite(x) ? 'block' : 'none';
}

// ---- the arm -----------------------------------------------------------------------------------

const scene = {};

function buildScene(tree) {
  const el = $('scene');
  const renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(el.clientWidth, el.clientHeight);
  el.append(renderer.domElement);
  const s = new THREE.Scene();
  s.background = new THREE.Color(0xffffff);
  const l = tree.arm.lengths;
  const reach = l[0] + l[1];
  const x0 = tree.wall.rest_point[0];
  const camera = new THREE.OrthographicCamera(-1, 1, 1, -1, -1, 1);
  camera.position.z = 0.5;
  const flat = (color) => new THREE.MeshBasicMaterial({color, transparent: true, opacity: 1});
  // The wall fills x < x0 (docs/paper-notes.md), as visforce plot draws it: a band behind its rest surface.
  const wall = new THREE.Mesh(new THREE.PlaneGeometry(0.15, 4 * reach), flat(0xe3e3e3));
  wall.position.set(x0 - 0.075, 0, -0.2);
  const surface = new THREE.Mesh(new THREE.PlaneGeometry(0.003, 4 * reach), flat(0x9aa5b1));
  surface.position.set(x0, 0, -0.15);
  s.add(surface);
  s.add(wall);
  const grid = new THREE.GridHelper(4 * reach, 40, 0xdddddd, 0xeeeeee);
  grid.rotation.x = Math.PI / 2;
  grid.position.z = -0.3;
  s.add(grid);
  const link = (color) => {
    const m = new THREE.Mesh(new THREE.PlaneGeometry(1, 0.018), flat(color));
    s.add(m);
    return m;
  };
  const disc = (r, color, z) => {
    const m = new THREE.Mesh(new THREE.CircleGeometry(r, 24), flat(color));
    m.position.z = z;
    s.add(m);
    return m;
  };
  // The camera's footprint on the target plane: the image (640 × 480 px) times depth / λ.
  const m_per_px = tree.camera.depth / tree.camera.focal_length;
  const fw = 640 * m_per_px, fh = 480 * m_per_px;
  const footprint = new THREE.Mesh(new THREE.PlaneGeometry(fw, fh),
                                   new THREE.MeshBasicMaterial({color: 0x457b9d, transparent: true, opacity: 0.15}));
  footprint.position.z = -0.1;
  s.add(footprint);
  Object.assign(scene, {renderer, scene: s, camera, l, x0, footprint, aspect: el.clientWidth / el.clientHeight,
                        link1: link(0x1d3557), link2: link(0x1d3557),
                        base: disc(0.015, 0x333333, 0.05), elbow: disc(0.011, 0x333333, 0.05),
                        tool: disc(0.01, 0xe9a23b, 0.06), target: disc(0.008, 0xe63946, 0.07)});
}

// Frames the run: the base, the tool's and the target's paths and the wall's surface, with a margin.
function frameRun(run) {
  const c = run.columns;
  let lo = [Math.min(0, scene.x0 - 0.05), 0], hi = [Math.max(0, scene.x0), 0];
  for (const [xs, ys] of [[c.x, c.y], [c.xo, c.yo]]) {
    for (let k = 0; k < xs.length; ++k) {
      lo = [Math.min(lo[0], xs[k]), Math.min(lo[1], ys[k])];
      hi = [Math.max(hi[0], xs[k]), Math.max(hi[1], ys[k])];
    }
  }
  const cx = 0.5 * (lo[0] + hi[0]), cy = 0.5 * (lo[1] + hi[1]);
  let hw = 0.6 * (hi[0] - lo[0]) + 0.05, hh = 0.6 * (hi[1] - lo[1]) + 0.05;
  if (hw / hh > scene.aspect) hh = hw / scene.aspect; else hw = hh * scene.aspect;
  Object.assign(scene.camera, {left: cx - hw, right: cx + hw, top: cy + hh, bottom: cy - hh});
  scene.camera.updateProjectionMatrix();
}

function placeLink(mesh, ax, ay, bx, by) {
  const dx = bx - ax, dy = by - ay;
  mesh.position.set(0.5 * (ax + bx), 0.5 * (ay + by), 0);
  mesh.scale.set(Math.hypot(dx, dy), 1, 1);
  mesh.rotation.z = Math.atan2(dy, dx);
}

function sampleAt(time) {
  const t = View.run.columns.t;
  let lo = 0, hi = t.length - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (t[mid] <= time) lo = mid; else hi = mid - 1;
  }
  return lo;
}

function drawScene() {
  if (!View.run) return;
  const c = View.run.columns;
  const k = sampleAt(View.time);
  const q1 = c.q1[k], q2 = c.q2[k];
  const ex = scene.l[0] * Math.cos(q1), ey = scene.l[0] * Math.sin(q1);
  const x = c.x[k], y = c.y[k];
  placeLink(scene.link1, 0, 0, ex, ey);
  placeLink(scene.link2, ex, ey, x, y);
  scene.elbow.position.set(ex, ey, 0.05);
  scene.tool.position.set(x, y, 0.06);
  scene.target.position.set(c.xo[k], c.yo[k], 0.07);
  scene.footprint.position.set(x, y, -0.1);
  scene.footprint.rotation.z = c.theta[k];
  scene.renderer.render(scene.scene, scene.camera);
  drawCamera(k);
  $('time').textContent = 't = ' + View.time.toFixed(3) + ' s';
  const T = c.t[c.t.length - 1] || 1;
  $('scrub').value = Math.round(1000 * View.time / T);
  for (const id in graphs) placeCursor(graphs[id]);
}

// The camera's image: the planar camera sees one coordinate, f_y; the desired image c_d at the centre line.
function drawCamera(k) {
  const cv = $('camera-view');
  const ctx = cv.getContext('2d');
  const w = cv.width, h = cv.height;
  ctx.fillStyle = '#111';
  ctx.fillRect(0, 0, w, h);
  const c = View.run.columns;
  const scale = w / 640;  // the nominal 640 px wide image
  const u = (px) => w / 2 + scale * px;
  const cd = Number((View.scenario.scenario.controller || {}).desired_image || 0);
  ctx.strokeStyle = '#2a9d8f';
  ctx.setLineDash([4, 4]);
  ctx.beginPath();
  ctx.moveTo(u(cd), 0);
  ctx.lineTo(u(cd), h);
  ctx.stroke();
  ctx.setLineDash([]);
  ctx.fillStyle = '#e63946';
  ctx.beginPath();
  ctx.arc(u(c.fy[k]), h / 2, 8, 0, 2 * Math.PI);
  ctx.fill();
  ctx.fillStyle = '#ddd';
  ctx.font = '12px sans-serif';
  let text = 'f_y = ' + c.fy[k].toFixed(1) + ' px   (dashed: desired c_d)';
  const frames = View.run.header.camera_frames;
  if (frames) {
    // The rendered camera: the detected image of the frame in use (+), beside the model's (●).
    const fi = frameAt(frames, View.time);
    if (fi >= 0 && frames.found[fi]) {
      ctx.strokeStyle = '#00ff66';
      ctx.lineWidth = 2;
      const x = u(frames.fy[fi]);
      ctx.beginPath();
      ctx.moveTo(x - 9, h / 2); ctx.lineTo(x + 9, h / 2);
      ctx.moveTo(x, h / 2 - 9); ctx.lineTo(x, h / 2 + 9);
      ctx.stroke();
      text += '   + detected ' + frames.fy[fi].toFixed(1) + ' px';
    }
    // The frame itself is rendered on request (a GL context and a render on the server): shown
    // when paused or scrubbed, not at every frame of the animation.
    if (!View.playing) showFrame(fi);
    else if (frameRequest.shown < 0) $('frame-note').textContent = 'pause to see the rendered frame in use';
  }
  ctx.fillText(text, 8, 16);
}

// ---- the rendered camera's frames --------------------------------------------------------------

// The frame in use at `time`: the last one captured at or before it (camera_frames' t ascend).
function frameAt(frames, time) {
  let lo = -1, hi = frames.t.length - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (frames.t[mid] <= time) lo = mid; else hi = mid - 1;
  }
  return lo;
}

const frameRequest = {inFlight: false, shown: -1, wanted: -1};
function showFrame(fi) {
  frameRequest.wanted = fi;
  if (frameRequest.inFlight || fi === frameRequest.shown || fi < 0) return;
  const f = View.run.header.camera_frames;
  frameRequest.inFlight = true;
  const body = {set: overrideList(), q: [f.q1[fi], f.q2[fi]], p_wo: [f.xo[fi], f.yo[fi]]};
  fetch('api/frame', {method: 'POST', body: JSON.stringify(body), headers: {'Content-Type': 'application/json'}})
    .then(async (res) => {
      if (!res.ok) {
        const e = await res.json().catch(() => ({error: res.statusText}));
        $('frame-note').textContent = e.error || (e.problems || []).join('; ');
        return;
      }
      drawFrame(await res.arrayBuffer(), fi, f);
    })
    .catch(() => {})
    .finally(() => {
      frameRequest.inFlight = false;
      if (View.run && View.run.header.camera_frames && frameRequest.wanted !== frameRequest.shown) {
        showFrame(frameRequest.wanted);
      }
    });
}

// "VFFRAME1", width, height (uint32), then RGB rows from the top: drawn with the detector's centroid.
function drawFrame(buffer, fi, f) {
  const dv = new DataView(buffer);
  const w = dv.getUint32(8, true), h = dv.getUint32(12, true);
  const rgb = new Uint8Array(buffer, 16, w * h * 3);
  const cv = $('camera-frame');
  cv.width = w;
  cv.height = h;
  const ctx = cv.getContext('2d');
  const img = ctx.createImageData(w, h);
  for (let i = 0, o = 0; i < rgb.length; i += 3, o += 4) {
    img.data[o] = rgb[i];
    img.data[o + 1] = rgb[i + 1];
    img.data[o + 2] = rgb[i + 2];
    img.data[o + 3] = 255;
  }
  ctx.putImageData(img, 0, 0);
  if (f.found[fi]) {
    ctx.strokeStyle = '#00ff66';
    ctx.lineWidth = 2;
    const u = f.u[fi], v = f.v[fi];
    ctx.beginPath();
    ctx.moveTo(u - 12, v); ctx.lineTo(u + 12, v);
    ctx.moveTo(u, v - 12); ctx.lineTo(u, v + 12);
    ctx.stroke();
  }
  frameRequest.shown = fi;
  View.frameShown = fi;
  $('frame-note').textContent = 'frame ' + f.j[fi] + ' captured at t = ' + f.t[fi].toFixed(3) + ' s: ' +
    (f.found[fi] ? 'target found at (' + f.u[fi].toFixed(1) + ', ' + f.v[fi].toFixed(1) + ') px (+)' : 'no target found');
}

function drawRun() {
  derived(View.run);
  $('rendered').hidden = !View.run.header.camera_frames;
  frameRequest.shown = -1;
  drawPlots();
  drawVerdicts(View.run.header);
  const T = View.run.columns.t[View.run.columns.t.length - 1] || 0;
  if (View.time > T) View.time = 0;
  frameRun(View.run);
  drawScene();
}

// ---- playback ----------------------------------------------------------------------------------

function setTime(t) {
  View.time = Math.max(0, t);
  drawScene();
}

let lastFrame = null;
function tick(now) {
  // A run in flight shows how long it has taken; the next change cancels it (its answer is dropped).
  if (!$('busy').hidden && changeStart !== null) {
    $('busy').textContent = 'running… ' + ((now - changeStart) / 1000).toFixed(1) + ' s';
  }
  if (View.run && View.playing && lastFrame !== null) {
    const c = View.run.columns.t;
    const T = c[c.length - 1] || 0;
    View.time += View.speed * (now - lastFrame) / 1000;
    if (View.time > T) View.time = 0;
    drawScene();
  }
  lastFrame = now;
  requestAnimationFrame(tick);
}

function bindPlayer() {
  $('play').addEventListener('click', () => {
    View.playing = !View.playing;
    $('play').textContent = View.playing ? 'pause' : 'play';
  });
  $('scrub').addEventListener('input', () => {
    View.playing = false;
    $('play').textContent = 'play';
    const c = View.run.columns.t;
    setTime((c[c.length - 1] || 0) * Number($('scrub').value) / 1000);
  });
  $('speed').addEventListener('change', () => { View.speed = Number($('speed').value); });
}

// ---- saving ------------------------------------------------------------------------------------

function bindSave() {
  $('save-yaml').addEventListener('click', async () => {
    const res = await post('validate', {set: overrideList()});
    const body = await res.json();
    if (!res.ok) { showProblems(body.problems || [body.error]); return; }
    const a = document.createElement('a');
    a.href = URL.createObjectURL(new Blob([body.yaml], {type: 'text/yaml'}));
    a.download = body.name + '.yaml';
    a.click();
  });
  const onServer = (what) => async () => {
    $('save-result').textContent = 'saving…';
    const res = await post('save', {set: overrideList(), what});
    const body = await res.json();
    $('save-result').textContent = res.ok ? 'written: ' + body.written : (body.problems || [body.error]).join('\n');
  };
  $('save-server').addEventListener('click', onServer('scenario'));
  $('save-run').addEventListener('click', onServer('run'));
  $('save-figures').addEventListener('click', onServer('figures'));
  $('reset').addEventListener('click', () => {
    View.overrides.clear();
    View.extra = [];
    renderExtra();
    buildControls(View.scenario.controls);
    changeStart = performance.now();
    changed();
  });
  $('set-form').addEventListener('submit', (ev) => {
    ev.preventDefault();
    const text = $('set-input').value.trim();
    if (!text) return;
    View.extra.push(text);
    $('set-input').value = '';
    renderExtra();
    changeStart = performance.now();
    changed();
  });
}

async function start() {
  buildPlots();
  bindPlayer();
  bindMap();
  bindSave();
  const res = await fetch('api/scenario');
  View.scenario = await res.json();
  $('scenario-name').textContent = View.scenario.name;
  document.title = 'visforce view: ' + View.scenario.name;
  buildControls(View.scenario.controls);
  buildScene(View.scenario.scenario);
  requestAnimationFrame(tick);
  requestRun();
}

start();
