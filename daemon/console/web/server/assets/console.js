// The console page: one WebSocket for the live state (at most 30 updates a second, pushed by
// the daemon) and the test mode; fetch() for the panel file and saving. Everything it shows is
// the daemon's own numbers.
import { makeGauge, updateGauge, fmt } from './gauge.js';

const $ = id => document.getElementById(id);
let state = null;
let ws = null;
let fileVersion = null;
let lastRaw = new Map();   // channel key -> [raw, changes], to highlight the one that moved last
let movedKey = null;
let learning = false;      // between Start and Pick (the daemon counts every sample meanwhile)
let learned = null;        // the daemon's pick: { key, min, max, changes, switch }
let calPoints = [];        // [[raw, value], ...] for the input being calibrated
let outPairs = [];         // [[mark, device], ...] for the output being calibrated
let outTesting = null;     // index of the output in test mode from this page
let testPending = 0;       // test messages not answered yet: a push sent before them still shows no test mode
let gaugesKey = '';

function message(text, error = false) {
  const m = $('message');
  m.textContent = text;
  m.className = error ? 'error' : '';
}

function connect() {
  ws = new WebSocket(`ws://${location.host}/ws`);
  ws.onopen = () => { $('link-state').textContent = 'live'; $('link-state').className = 'badge live'; };
  ws.onclose = () => {
    $('link-state').textContent = 'disconnected'; $('link-state').className = 'badge down';
    outTesting = null;
    testPending = 0;
    setTimeout(connect, 1000);
  };
  ws.onmessage = ev => {
    const m = JSON.parse(ev.data);
    if (m.type === 'state') render(m);
    else if (m.type === 'reply' && m.op === 'learn_pick') learnPicked(m);
    else if (m.type === 'reply' && m.op === 'test') testAnswered(m);
    else if (m.type === 'reply' && !m.ok) message(`${m.op}: ${m.error}`, true);
  };
}

function send(msg) {
  if (!ws || ws.readyState !== WebSocket.OPEN) return false;
  ws.send(JSON.stringify(msg));
  return true;
}

async function loadFile() {
  const r = await fetch('/api/file');
  if (r.ok) fileVersion = (await r.json()).version;
}

async function save(changes, what) {
  const r = await fetch('/api/save', {
    method: 'POST', headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify({ version: fileVersion, changes }),
  });
  const body = await r.json();
  if (r.ok) {
    fileVersion = body.version;
    message(`${what}: saved, ${body.edits.length} edit(s), panel ${body.reloaded ? 'reloaded' : 'NOT reloaded'}`);
  } else if (r.status === 409) {
    message(`Not saved: ${body.error}`, true);
  } else {
    message(`Not saved: ${body.error}${body.errors ? ' ' + body.errors.join('; ') : ''}`, true);
  }
  return r.ok;
}

function cell(text, cls) { const td = document.createElement('td'); td.textContent = text; if (cls) td.className = cls; return td; }
function numCell(v) { return cell(fmt(v), 'num'); }

function fillTable(id, rows) {
  const body = $(id).querySelector('tbody');
  const frag = document.createDocumentFragment();
  for (const r of rows) frag.appendChild(r);
  body.replaceChildren(frag);
}

function channelValue(device, ch) {
  // The calibrated value of a mapped channel: the input it feeds.
  const key = `${device.name}/${ch.name}`;
  const input = state.inputs.find(i => i.from.includes(key));
  return input ? input.value : null;
}

function render(s) {
  const reloaded = state && s.reloads !== state.reloads;
  state = s;
  if (reloaded) loadFile();
  $('panel-name').textContent = s.panel;
  $('status').textContent = s.status + (s.read_only ? ' · read-only' : '') + (s.can_save ? '' : ` · saving off: ${s.save_note}`);

  fillTable('devices', s.devices.map(d => {
    const tr = document.createElement('tr');
    const c = d.counters;
    tr.append(cell(d.name), cell(d.driver), cell(d.state, d.state), cell(d.reason), numCell(c.samples), numCell(c.writes),
              numCell(c.errors), numCell(c.reconnects), numCell(c.dropped));
    return tr;
  }));

  const rows = [];
  // The channel that moved last: of those the daemon counted a change of since the last
  // update (a press released before this push counts too), the largest relative change.
  let moved = -1;
  for (const d of s.devices) for (const ch of d.channels) {
    if (!ch.input) continue;
    const key = `${d.name}/${ch.name}`;
    const prev = lastRaw.get(key);
    if (prev !== undefined && ch.changes > prev[1]) {
      const change = Math.abs(ch.raw - prev[0]) / Math.max(1, Math.abs(prev[0]), Math.abs(ch.raw));
      if (change > moved) { moved = change; movedKey = key; }
    }
    lastRaw.set(key, [ch.raw, ch.changes]);
  }
  for (const d of s.devices) for (const ch of d.channels) {
    if (!ch.input) continue;
    const key = `${d.name}/${ch.name}`;
    const tr = document.createElement('tr');
    tr.dataset.channel = key;
    if (key === movedKey) tr.className = 'moved';
    if (!ch.mapped) tr.classList.add('unmapped');
    const v = channelValue(d, ch);
    const viz = document.createElement('td');
    if (ch.raw === 0 || ch.raw === 1) {
      const lamp = document.createElement('span'); lamp.className = 'lamp' + (ch.raw ? ' on' : ''); viz.append(lamp);
    } else {
      const bar = document.createElement('span'); bar.className = 'bar';
      const fill = document.createElement('span');
      const f = v !== null && v >= 0 && v <= 1 ? v : Math.min(1, Math.abs(ch.raw) / 1024);
      fill.style.width = `${(f * 100).toFixed(1)}%`;
      bar.append(fill); viz.append(bar);
    }
    tr.append(cell(key + (ch.mapped ? '' : ' (unmapped)')), numCell(ch.raw), cell(v === null ? '' : fmt(v), 'num'), viz);
    rows.push(tr);
  }
  fillTable('channels', rows);

  fillTable('datarefs', s.datarefs.map(d => {
    const tr = document.createElement('tr');
    // An unknown dataref has no value (null): '-', as the terminal's live view shows it.
    tr.append(cell(d.name), d.value === null ? cell('-', 'num') : numCell(d.value), cell(d.freshness, d.freshness),
              cell(d.writer || '-'));
    return tr;
  }));
  fillTable('blocks', s.blocks.map(b => {
    const tr = document.createElement('tr');
    tr.append(cell(b.name), numCell(b.angle), cell(b.visible ? 'yes' : 'no'));
    return tr;
  }));
  if (s.share) {
    // The share link (MQTT): its state, what this panel gives (and who else gives it), what it
    // takes and from whom.
    const sh = s.share;
    const gives = sh.gives.map(g => g.name + (g.also_given_by.length ? ` (also ${g.also_given_by.join(', ')})` : '')).join(', ');
    const takes = sh.takes.map(t => `${t.name} from ${t.publisher || '?'}${t.fresh ? '' : ' (not fresh)'}`).join(', ');
    $('share').textContent = `MQTT ${sh.state} · gives ${gives || 'nothing'} · takes ${takes || 'nothing'} · ` +
      `published ${sh.published}, received ${sh.received}, refused ${sh.refused}, reconnects ${sh.reconnects}`;
  }
  if (s.xplane) {
    const x = s.xplane;
    $('xplane').textContent = `${x.live ? 'live' : 'stale'} · sim ${x.host ?? 'not found yet'} · packets in ${x.packets_in}, values ${x.values_in}, ` +
      `DREF out ${x.drefs_out}, CMND out ${x.cmnds_out}, dropped ${x.dropped}, send errors ${x.send_errors}, resubscribes ${x.resubscribes}` +
      (x.aircraft ? ` · aircraft ${x.aircraft}` : '') +
      // The Web API (held commands, texts): its state, what it holds now, its last problem.
      (x.web ? ` · Web API ${x.web.state}` + (x.web.held.length ? ` · holding ${x.web.held.join(', ')}` : '') +
                (x.web.problem ? ` · ${x.web.problem}` : '') : '');
  }

  const key = s.outputs.map(o => o.kind + o.to).join('|') + s.inputs.map(i => i.from.join(',') + i.to).join('|') + s.reloads;
  const gauges = $('gauges');
  if (key !== gaugesKey) {
    gaugesKey = key;
    gauges.replaceChildren(...s.outputs.map((o, i) => makeGauge(o, i)));
    fillSelects();
  }
  s.outputs.forEach((o, i) => updateGauge(gauges.children[i], o));
  renderInputCal();
  renderOutputCal();
  const editable = !s.read_only && s.can_save;
  for (const id of ['learn-insert', 'cal-save', 'out-save']) if (!editable) $(id).disabled = true;
}

function fillSelects() {
  const ins = $('cal-input'), outs = $('out-select'), at = $('learn-at');
  const keepIn = ins.value, keepOut = outs.value;
  const inputText = (inp, i) => `${i}: ${inp.from.join(', ')} → ${inp.to}`;
  ins.replaceChildren(...state.inputs.map((inp, i) => new Option(inputText(inp, i), i)).filter((_, i) => state.inputs[i].kind === 'axis'));
  outs.replaceChildren(...state.outputs.map((o, i) => new Option(`${i}: ${o.from} → ${o.to}`, i)));
  at.replaceChildren(new Option('at the end of inputs:', 'end'), ...state.inputs.map((inp, i) => new Option(`before ${inputText(inp, i)}`, i)));
  if (keepIn !== '' && [...ins.options].some(o => o.value === keepIn)) ins.value = keepIn;
  if (keepOut !== '' && [...outs.options].some(o => o.value === keepOut)) outs.value = keepOut;
  outTesting = null;
}

// ---- learn ----
// The daemon counts every sample of every channel between Start and Pick (so a short press
// between two pushes is not missed) and picks the channel that moved most.
$('learn-start').onclick = () => {
  send({ op: 'learn_start' });
  learning = true;
  learned = null;
  $('learn-result').textContent = 'move the control...';
  $('learn-stop').disabled = false;
  $('learn-insert').disabled = true;
};
$('learn-stop').onclick = () => { if (learning) send({ op: 'learn_pick' }); };
function learnPicked(m) {
  learning = false;
  $('learn-stop').disabled = true;
  if (!m.ok) { $('learn-result').textContent = m.error; return; }
  learned = m.pick;
  $('learn-result').textContent = learnEntryText();
  $('learn-insert').disabled = !state.can_save;
}
function learnEntry() {
  const to = $('learn-to').value.trim() || 'sim/CHANGE/ME';
  const e = { from: learned.key, to };
  if (!learned.switch) e.calibrate = [[learned.min, 0], [learned.max, 1]];
  return e;
}
function learnEntryText() {
  const e = learnEntry();
  let t = `  - from: ${e.from}\n    to: ${e.to}\n`;
  if (e.calibrate) t += `    calibrate: [[${e.calibrate[0][0]}, 0], [${e.calibrate[1][0]}, 1]]\n`;
  return t;
}
$('learn-to').oninput = () => { if (learned) $('learn-result').textContent = learnEntryText(); };
$('learn-insert').onclick = async () => {
  if (!learned) return;
  if (!$('learn-to').value.trim()) { message('Learn: type the dataref the control writes first', true); return; }
  const at = $('learn-at').value;
  const change = at === 'end' ? { append: ['inputs'], entry: learnEntry() } : { insert: ['inputs', Number(at)], entry: learnEntry() };
  if (await save([change], 'Learn')) { learned = null; $('learn-insert').disabled = true; }
};

// ---- input calibration ----
function currentInput() { const i = parseInt($('cal-input').value, 10); return Number.isNaN(i) ? null : [i, state.inputs[i]]; }
function valueRange(inp) {
  const ys = inp.calibrate.map(p => p[1]);
  return ys.length ? [Math.min(...ys), Math.max(...ys)] : [0, 1];
}
function capture(value) {
  const c = currentInput();
  if (!c) return;
  const raw = c[1].raw;
  calPoints = calPoints.filter(p => p[0] !== raw && p[1] !== value);
  calPoints.push([raw, value]);
  calPoints.sort((a, b) => a[0] - b[0]);
  $('cal-save').disabled = calPoints.length < 2 || !state.can_save;
  renderInputCal();
}
$('cal-input').onchange = () => { calPoints = []; renderInputCal(); };
$('cal-min').onclick = () => { const c = currentInput(); if (c) capture(valueRange(c[1])[0]); };
$('cal-max').onclick = () => { const c = currentInput(); if (c) capture(valueRange(c[1])[1]); };
$('cal-centre').onclick = () => { const c = currentInput(); if (c) { const [lo, hi] = valueRange(c[1]); capture((lo + hi) / 2); } };
$('cal-point').onclick = () => { const v = parseFloat($('cal-point-value').value); if (!Number.isNaN(v)) capture(v); };
$('cal-clear').onclick = () => { calPoints = []; $('cal-save').disabled = true; renderInputCal(); };
$('cal-save').onclick = async () => {
  const c = currentInput();
  if (!c || calPoints.length < 2) return;
  if (await save([{ set: ['inputs', c[0], 'calibrate'], value: calPoints }], 'Input calibration')) { calPoints = []; $('cal-save').disabled = true; }
};

function renderInputCal() {
  const c = currentInput();
  const svg = $('cal-curve');
  if (!c) { svg.replaceChildren(); return; }
  const inp = c[1];
  $('cal-raw').textContent = fmt(inp.raw);
  $('cal-value').textContent = fmt(inp.value);
  $('cal-points').textContent = JSON.stringify(calPoints.length ? calPoints : inp.calibrate);
  // The preview: the captured table (or the file's), with the lever's raw value now.
  const pts = calPoints.length ? calPoints : inp.calibrate;
  const xs = pts.map(p => p[0]).concat([inp.raw]), ys = pts.map(p => p[1]).concat([0, 1]);
  const x0 = Math.min(...xs), x1 = Math.max(...xs), y0 = Math.min(...ys), y1 = Math.max(...ys);
  const X = x => 10 + 180 * (x1 > x0 ? (x - x0) / (x1 - x0) : 0.5), Y = y => 110 - 100 * (y1 > y0 ? (y - y0) / (y1 - y0) : 0.5);
  const NS = 'http://www.w3.org/2000/svg';
  const kids = [];
  const poly = document.createElementNS(NS, 'polyline');
  poly.setAttribute('points', pts.map(p => `${X(p[0]).toFixed(1)},${Y(p[1]).toFixed(1)}`).join(' '));
  kids.push(poly);
  for (const p of pts) { const dot = document.createElementNS(NS, 'circle'); dot.setAttribute('cx', X(p[0])); dot.setAttribute('cy', Y(p[1])); dot.setAttribute('r', 3); kids.push(dot); }
  const now = document.createElementNS(NS, 'line');
  now.setAttribute('class', 'now'); now.setAttribute('x1', X(inp.raw)); now.setAttribute('x2', X(inp.raw)); now.setAttribute('y1', 5); now.setAttribute('y2', 115);
  kids.push(now);
  svg.replaceChildren(...kids);
}

// ---- output calibration and the test mode ----
function currentOutput() { const i = parseInt($('out-select').value, 10); return Number.isNaN(i) ? null : [i, state.outputs[i]]; }
function sliderRange(o) {
  if (o.limits) return o.limits;
  const ys = o.calibrate.map(p => p[1]);
  if (ys.length) { const lo = Math.min(...ys), hi = Math.max(...ys), pad = (hi - lo) * 0.25; return [lo - pad, hi + pad]; }
  return [0, 3000];
}
function driveTo(v) {
  const c = currentOutput();
  if (!c) return;
  const [lo, hi] = sliderRange(c[1]);
  v = Math.min(hi, Math.max(lo, v));
  $('out-slider').value = v;
  if (!send({ op: 'test', output: c[0], value: v })) return;
  outTesting = c[0];
  testPending++;
}
function testAnswered(m) {
  testPending = Math.max(0, testPending - 1);
  if (!m.ok) { outTesting = null; message(`Test mode: ${m.error}`, true); }
}
$('out-select').onchange = () => { if (outTesting !== null) send({ op: 'test_end', output: outTesting }); outTesting = null; outPairs = []; renderOutputCal(); };
$('out-test').onclick = () => { const c = currentOutput(); if (c) driveTo(c[1].device_value); };
$('out-leave').onclick = () => { if (outTesting !== null) send({ op: 'test_end', output: outTesting }); outTesting = null; };
$('out-zero').onclick = () => { const c = currentOutput(); if (c && outTesting === c[0]) send({ op: 'set_zero', output: c[0] }); };
$('out-slider').oninput = () => driveTo(parseFloat($('out-slider').value));
$('out-minus').onclick = () => { const c = currentOutput(); if (c && outTesting === c[0]) driveTo(c[1].device_value - parseFloat($('out-step').value)); };
$('out-plus').onclick = () => { const c = currentOutput(); if (c && outTesting === c[0]) driveTo(c[1].device_value + parseFloat($('out-step').value)); };
$('out-mark-live').onclick = () => { const c = currentOutput(); if (c) $('out-mark').value = c[1].from_value; };
$('out-capture').onclick = () => {
  const c = currentOutput();
  const mark = parseFloat($('out-mark').value);
  if (!c || Number.isNaN(mark) || !c[1].testing) return;
  outPairs = outPairs.filter(p => p[0] !== mark);
  outPairs.push([mark, c[1].device_value]);
  outPairs.sort((a, b) => a[0] - b[0]);
  $('out-save').disabled = outPairs.length < 2 || !state.can_save;
  renderOutputCal();
};
$('out-clear').onclick = () => { outPairs = []; $('out-save').disabled = true; renderOutputCal(); };
$('out-save').onclick = async () => {
  const c = currentOutput();
  if (!c || outPairs.length < 2) return;
  const pairs = outPairs;
  if (outTesting !== null) send({ op: 'test_end', output: outTesting });
  outTesting = null;
  if (await save([{ set: ['outputs', c[0], 'calibrate'], value: pairs }], 'Output calibration')) { outPairs = []; $('out-save').disabled = true; }
};
let lampsOn = false;
$('lamps-test').onclick = () => { lampsOn = !lampsOn; send({ op: 'lamps', on: lampsOn }); $('lamps-test').textContent = lampsOn ? 'Lamps back' : 'Test all lamps'; };

function renderOutputCal() {
  const c = currentOutput();
  if (!c) return;
  const o = c[1];
  const [lo, hi] = sliderRange(o);
  const slider = $('out-slider');
  slider.min = lo; slider.max = hi;
  const mine = o.testing && outTesting === c[0];
  // Ended by the daemon (idle, reload): once every test message is answered, a push without
  // the test mode is not one sent before it began.
  if (!mine && outTesting === c[0] && testPending === 0) outTesting = null;
  slider.disabled = !mine;
  if (!mine) slider.value = o.device_value;
  $('out-leave').disabled = !mine;
  $('out-zero').hidden = o.driver !== 'stepper';
  $('out-zero').disabled = !mine;
  $('out-capture').disabled = !mine;
  $('out-device').textContent = fmt(o.device_value) + (o.testing ? ' (test mode)' : '');
  $('out-units').textContent = o.units;
  $('out-pairs').textContent = JSON.stringify(outPairs.length ? outPairs : o.calibrate);
}

window.addEventListener('beforeunload', () => { if (outTesting !== null) send({ op: 'test_end_all' }); });
loadFile();
connect();
