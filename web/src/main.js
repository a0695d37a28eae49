// The Partus viewer: connects with the token from the URL, follows one session (?session=N or
// the first), draws its scene and plots, and gives instructors the control panel. An
// instructor's camera is shared with the session (set_view); students may follow it.
import 'uplot/dist/uPlot.min.css';
import './style.css';
import { Connection, ServerError } from './connection.js';
import { SceneView } from './scene.js';
import { Plots } from './plots.js';
import { Series } from './series.js';
import { Timeline } from './timeline.js';
import { Panel } from './panel.js';
import { movementOf } from './cardinal.js';
import { resolveQuantities, positionName, stationWords, metricIndex, LABOUR_SIGNS } from './quantities.js';
import { QualityPolicy, SETTLE_MS, LAG_BUDGET_MS } from './quality.js';

const PLOT_INTERVAL_MS = 200;
const LAG_PROBE_MS = 100;
const VIEW_SEND_MS = 100; // an instructor's camera goes out at most ten times a second

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
// Without a token the server gives its anonymous role (students' plain URL).
const token = params.get('token');
const wsUrl = `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/${token ? `?token=${encodeURIComponent(token)}` : ''}`;

const state = {
  role: null, session: params.get('session') ? Number(params.get('session')) : null,
  scene: null, running: false, frames: 0, lastSeq: 0, simTime: 0,
  frameTimes: [], frameHz: 0, fps: 0, drawMs: 0, errors: [], startRotation: null, lowDetail: false, labour: false, tissues: false,
  replay: false, sharesView: false,
};
// Students' "follow instructor camera": on by default for a role that cannot set the view itself.
const follow = { on: false, defaulted: false, view: null, received: 0 };
const followBox = document.querySelector('#follow-view input');
const series = new Series();
const view = new SceneView($('view'), $('legend'), (e) => notify(e));
const plots = new Plots($('plots'));
const timeline = new Timeline($('timeline'));
let panel = null;
let metricNames = [];
let quantities = resolveQuantities([], false);
let labourSigns = [];
plots.setQuantities(quantities);

function notify(err, kind = 'error') {
  const text = err instanceof ServerError ? `${err.op ? `${err.op}: ` : ''}${err.message}` : String(err.message || err);
  state.errors.push(text);
  const li = document.createElement('li');
  li.className = kind;
  li.textContent = text;
  $('notices').prepend(li);
  while ($('notices').children.length > 5) $('notices').lastChild.remove();
  setTimeout(() => li.remove(), kind === 'error' ? 12000 : 4000);
}

function setStatus(text, cls) {
  $('conn').textContent = text;
  $('conn').className = cls;
}

const conn = new Connection(wsUrl, {
  open: () => { setStatus('connected', 'ok'); resync().catch(notify); },
  close: (info) => {
    if (!conn.connects) {
      setStatus(`no connection: the server is unreachable or refused the token in the address; retrying in ${(info.retryMs / 1000).toFixed(1)} s`, 'bad');
      return;
    }
    setStatus(`reconnecting in ${(info.retryMs / 1000).toFixed(1)} s (${info.reason || `code ${info.code}`})`, 'bad');
  },
  event: onEvent,
  frame: onFrame,
  error: (e) => notify(e),
});

// After every (re)connection: who am I, which session, then the scene and the latest frame.
async function resync() {
  const hello = await conn.request('hello', { client: 'partus-web' });
  setRole(hello.role, hello.ops || []);
  let sessions = hello.sessions || [];
  if (state.role === 'instructor') {
    const { scenarios } = await conn.request('list_scenarios');
    panel.setScenarios(scenarios.map((s) => s.name), sessions[0]?.scenario);
  }
  while (!sessions.some((s) => s.state === 'ready' || s.state === 'replay')) {
    $('session').textContent = 'waiting for a session';
    await new Promise((r) => setTimeout(r, 1000));
    if (!conn.connected) return;
    ({ sessions } = await conn.request('list_sessions'));
  }
  const chosen = sessions.find((s) => s.session === state.session) || sessions[0];
  state.session = chosen.session;
  state.running = chosen.running;
  state.replay = chosen.state === 'replay';
  quality.resubscribed();
  await conn.request('subscribe', { session: state.session });
  // the server may be a new one, or the session another: it gets this camera again
  viewSent = null;
  shareView();
  $('session').textContent = `session ${state.session}: ${chosen.scenario}`;
  if (panel) panel.setRunning(state.running);
}

async function refreshParams() {
  const { params: list } = await conn.request('get_params', { session: state.session });
  panel.setParams(list);
}

function setRole(role, ops) {
  state.role = role;
  $('role').textContent = role;
  document.body.dataset.role = role;
  const controls = role === 'instructor' || ops.includes('set_param');
  if (controls && !panel) {
    panel = new Panel($('panel'), {
      load: (name) => command('load_scenario', { session: state.session, scenario: name }),
      run: (op) => command(op === 'start' && state.simTime > 0 ? 'resume' : op, { session: state.session }),
      setParam: (path, value) => command('set_param', { session: state.session, path, value })
        .then((r) => (r ? panel.showValue(path, r.value) : refreshParams().catch(notify))),
      push: (body, force, duration) => {
        const b = view.bodyByName(body);
        const point = b ? b.position.toArray() : [0, 0, 0];
        return command('apply_force', { session: state.session, body, point, force, duration });
      },
    });
  }
  $('panel').hidden = !controls;
  state.sharesView = ops.includes('set_view');
  $('follow-view').hidden = state.sharesView;
  if (!state.sharesView && !follow.defaulted) {
    follow.defaulted = true;
    setFollow(true);
  }
}

// Sends this page's camera when it changed, at most every VIEW_SEND_MS; a change within that
// time goes out when it is over, so the last position always arrives.
let viewSent = null, viewSentAt = -Infinity, viewTimer = 0;
function shareView() {
  if (!state.sharesView || state.replay || state.session === null || !conn.connected) return;
  const v = view.cameraView();
  if (viewSent && JSON.stringify(v) === JSON.stringify(viewSent)) return;
  const wait = viewSentAt + VIEW_SEND_MS - performance.now();
  if (wait > 0) {
    if (!viewTimer) viewTimer = setTimeout(() => { viewTimer = 0; shareView(); }, wait);
    return;
  }
  viewSent = v;
  viewSentAt = performance.now();
  conn.request('set_view', { session: state.session, ...v }).catch((e) => { viewSent = null; notify(e); });
}

function setFollow(on) {
  follow.on = on;
  followBox.checked = on;
  if (on && follow.view) view.guideTo(follow.view);
  if (!on) view.stopGuide();
}

// Commands from the panel: the outcome is shown in words; resolves to the result, or to null
// when the server refused.
function command(op, args) {
  return conn.request(op, args).then((r) => { notify(`${op}: done`, 'info'); return r; },
                                     (e) => { notify(e); return null; });
}

function onEvent(msg) {
  if (msg.session && state.session && msg.session !== state.session) return;
  if (msg.event === 'scene') { setScene(msg.data); return; }
  if (msg.event === 'session_closed') {
    notify(`session ${state.session} was closed`);
    state.session = null;
    follow.view = null;
    resync().catch(notify);
    return;
  }
  if (msg.event === 'view') {
    follow.view = msg.data;
    follow.received++;
    if (follow.on) view.guideTo(msg.data);
    return;
  }
  if (msg.event === 'warning') { notify(`engine warning: ${msg.data.message || 'a step was rolled back'}`); return; }
  if (msg.event === 'state') {
    state.running = !!msg.data.running;
    if (panel) panel.setRunning(state.running);
    if (msg.data.change === 'reset' || msg.data.change === 'restore') { timeline.reset(); state.startRotation = null; }
    return;
  }
  const movement = movementOf(msg);
  if (movement) timeline.light(movement, msg.data?.time_s ?? msg.t ?? state.simTime, msg.data?.arrest);
}

function setScene(desc) {
  const same = state.scene && JSON.stringify(state.scene) === JSON.stringify(desc);
  state.scene = desc;
  refreshRunState();
  if (same) return;
  metricNames = desc.metrics || [];
  state.labour = false;
  labourSigns = LABOUR_SIGNS.map((n) => metricNames.indexOf(n)).filter((i) => i >= 0);
  state.tissues = (desc.tissues || []).length > 0;
  state.contact = (desc.bodies || []).some((b) => b.mesh_url);
  quantities = resolveQuantities(metricNames, false, state.tissues, state.contact);
  series.reset(metricNames);
  timeline.reset();
  state.startRotation = null;
  plots.setQuantities(quantities);
  view.setScene(desc);
  // a scenario loaded into the session since the page joined it names itself here too
  if (desc.session === state.session) $('session').textContent = `session ${desc.session}: ${desc.scenario}`;
  // the licence of the anatomy drawn (the Visible Human Female pelvis) asks for its credit
  $('credit').textContent = desc.credit || '';
  $('credit').hidden = !desc.credit;
  if (panel) panel.setBodies((desc.bodies || []).filter((b) => !b.fixed).map((b) => b.name));
}

// A new model starts paused and with its own parameters; the scene event says neither.
function refreshRunState() {
  conn.request('get_state', { session: state.session }).then((st) => {
    state.running = st.running;
    timeline.reset();
    for (const e of st.events || []) { const k = movementOf({ event: 'cardinal', data: e }); if (k) timeline.light(k, e.time_s, e.arrest); }
    if (panel) { panel.setRunning(st.running); refreshParams().catch(notify); }
  }, notify);
}

function onFrame(frame) {
  const now = performance.now();
  state.frames++;
  state.lastSeq = frame.header.seq;
  state.simTime = frame.header.simTime;
  state.frameTimes.push(now);
  while (state.frameTimes.length > 1 && now - state.frameTimes[0] > 2000) state.frameTimes.shift();
  if (frame.metrics) {
    series.push(frame.header.simTime, frame.metrics);
    // The labour metrics are all 0 without a labour section: plot them once they say something.
    if (!state.labour && labourSigns.some((i) => frame.metrics[i] !== 0)) {
      state.labour = true;
      quantities = resolveQuantities(metricNames, true, state.tissues, state.contact);
      plots.setQuantities(quantities);
    }
  }
  latestMetrics = frame.metrics;
  // Poses and tissues of the newest frame only are drawn, at the next display refresh.
  latestFrame = frame;
}
let latestMetrics = null, latestFrame = null;

function describePosition() {
  const m = latestMetrics;
  if (!m) return '';
  const q = quantities.rotation;
  const parts = [];
  if (q.index >= 0 && q.labour) {
    const deg = m[q.index] * q.scale;
    if (state.startRotation === null) state.startRotation = deg;
    const from = positionName(state.startRotation), to = positionName(deg);
    parts.push(from === to ? to : `${from} -> ${to}`);
  }
  const st = metricIndex(metricNames, ['station_cm']);
  if (st >= 0 && state.labour) parts.push(stationWords(m[st]));
  if (!parts.length) {
    const angles = ['flexion', 'rotation', 'lateral'].map((k) => quantities[k]).filter((x) => x.index >= 0);
    return angles.map((x) => `${x.title.toLowerCase()} ${(m[x.index] * x.scale).toFixed(1)} ${x.unit}`).join(', ');
  }
  return parts.join(', ');
}

// Rendering follows the display; plots and the status line refresh a few times a second.
let lastPlot = 0, fpsCount = 0, fpsT = performance.now(), drawTotal = 0;
function applyLatest() {
  if (latestFrame) { view.applyFrame(latestFrame); latestFrame = null; }
}

function tick(now) {
  const t0 = performance.now();
  applyLatest();
  if (view.render()) { fpsCount++; drawTotal += performance.now() - t0; }
  if (now - fpsT >= 1000) {
    state.fps = (fpsCount * 1000) / (now - fpsT);
    state.drawMs = fpsCount ? drawTotal / fpsCount : 0;
    fpsCount = 0; fpsT = now; drawTotal = 0;
    const n = state.frameTimes.length;
    state.frameHz = n > 1 ? ((n - 1) * 1000) / (state.frameTimes[n - 1] - state.frameTimes[0]) : 0;
    adaptQuality(now);
  }
  if (now - lastPlot > PLOT_INTERVAL_MS) {
    lastPlot = now;
    plots.update(series);
    $('time').textContent = `t = ${state.simTime.toFixed(2)} s`;
    $('position').textContent = describePosition();
    $('rate').textContent = `${state.fps.toFixed(0)} fps, ${state.frameHz.toFixed(0)} frames/s, ${(conn.lastFrameBytes / 1024).toFixed(1)} KiB/frame`;
  }
  requestAnimationFrame(tick);
}

// Slow drawing or slow frames: the measured policy of quality.js, and what it did in words.
const quality = new QualityPolicy({
  setPixelRatio: (r) => view.setPixelRatio(r),
  setSurfaceOnly: () => view.setSurfaceOnly(true),
  limitRate: (hz) => conn.request('subscribe', { session: state.session, rate_hz: hz }).catch(notify),
});
// How late a timer of this page fires, summed over the second: a main thread kept busy by
// anything (decoding, plots, drawing) delays it, a slow link does not.
let lagTotal = 0, lagCount = 0, lagDue = performance.now() + LAG_PROBE_MS;
function probeLag() {
  const now = performance.now();
  lagTotal += Math.max(0, now - lagDue);
  lagCount++;
  lagDue = now + LAG_PROBE_MS;
  setTimeout(probeLag, LAG_PROBE_MS);
}
setTimeout(probeLag, LAG_PROBE_MS);

function adaptQuality(now) {
  const settled = now - view.changedAt > SETTLE_MS;
  const lagMs = lagCount ? lagTotal / lagCount : 0;
  lagTotal = 0; lagCount = 0;
  quality.update({ now, drawMs: settled ? state.drawMs : null, lagMs, fps: state.fps, frameHz: state.frameHz,
                   running: state.running, offeredHz: state.scene?.frame_rate_hz || 0, pixelRatio: view.pixelRatio });
  const late = quality.lagMs > LAG_BUDGET_MS || quality.cause === 'page';
  state.lowDetail = view.pixelRatio < Math.min(2, window.devicePixelRatio || 1);
  $('quality').textContent = [late ? `busy page: timers ${quality.lagMs.toFixed(0)} ms late` : '',
    quality.cause === 'link' ? `slow link: ${state.frameHz.toFixed(1)} frames/s` : '',
    state.lowDetail ? 'reduced resolution' : '', quality.surfaceOnly ? 'tissues as plain surfaces' : '',
    quality.rateHz ? `frames limited to ${quality.rateHz}/s` : ''].filter(Boolean).join(', ');
}

function download(name, href) {
  const a = document.createElement('a');
  a.href = href; a.download = name;
  document.body.append(a); a.click(); a.remove();
}

$('csv').onclick = () => {
  const url = URL.createObjectURL(new Blob([series.csv()], { type: 'text/csv' }));
  download(`partus-session${state.session}-series.csv`, url);
  setTimeout(() => URL.revokeObjectURL(url), 1000);
};
$('png').onclick = () => { applyLatest(); download(`partus-session${state.session}-t${state.simTime.toFixed(2)}.png`, view.png()); };
// A student's own camera move (a preset, a drag, the wheel) ends following the instructor.
for (const b of document.querySelectorAll('[data-preset]')) b.onclick = () => { if (follow.on) setFollow(false); view.choosePreset(b.dataset.preset); };
view.onUserCamera = () => { if (follow.on) setFollow(false); };
view.onCameraChange = shareView;
followBox.onchange = () => setFollow(followBox.checked);
for (const c of document.querySelectorAll('[data-show]')) c.onchange = () => view.setShown(c.dataset.show, c.checked);

// Read-only status for scripts and tests driving the page.
window.partus = {
  get status() {
    return { role: state.role, session: state.session, connected: conn.connected, connects: conn.connects,
             frames: state.frames, seq: state.lastSeq, simTime: state.simTime, running: state.running,
             fps: state.fps, frameHz: state.frameHz, drawMs: state.drawMs, lagMs: quality.lagMs, surfaceOnly: quality.surfaceOnly,
             rateHz: quality.rateHz,
             frameBytes: conn.lastFrameBytes, samples: series.length,
             plotPoints: Object.fromEntries([...plots.plots.keys()].map((k) => [k, plots.points(k)])),
             plotLast: Object.fromEntries([...plots.plots.keys()].map((k) => [k, plots.last(k)])),
             bodies: view.bodies.map((b) => b.name), metrics: metricNames, errors: state.errors.slice(),
             movements: timeline.lit(), renders: view.renders, pixelRatio: view.pixelRatio,
             camera: view.cameraView(), followInstructor: follow.on, viewsReceived: follow.received,
             instructorView: follow.view };
  },
  pixelStats: () => { applyLatest(); return view.pixelStats(); },
  csv: () => series.csv(),
  request: (op, args) => conn.request(op, args),
  dropConnection: () => conn.drop(),
};

// The soft tissues and contact highlights as drawn (tissues.js, contacts.js), for scripts and tests.
Object.defineProperty(window.partus, 'tissues', { get: () => view.tissueStatus() });
Object.defineProperty(window.partus, 'contacts', { get: () => view.contactStatus() });

conn.start();
requestAnimationFrame(tick);
