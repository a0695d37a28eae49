// The JS decoder against a live partusd: connects with the partus.v1 subprotocol, subscribes,
// decodes real frames with StreamDecoder and checks them against get_state once paused.
//   node --experimental-websocket protocol/js/live_check.mjs ws://127.0.0.1:PORT/?token=T
// Prints "PASS server_js/<case>" / "FAIL server_js/<case>" lines.
import { StreamDecoder } from './partus-proto.mjs';

const url = process.argv[2];
const ws = new WebSocket(url, 'partus.v1');
ws.binaryType = 'arraybuffer';
const decoder = new StreamDecoder();
const replies = new Map();
const frames = [];
let scene = null;
let failures = 0;
let chain = Promise.resolve();

ws.onmessage = (ev) => {
  if (typeof ev.data === 'string') {
    const o = JSON.parse(ev.data);
    if (o.event === 'scene') scene = o.data;
    else if ('id' in o) replies.set(o.id, o);
    return;
  }
  // frames decode in order of arrival
  chain = chain.then(() => decoder.feed(ev.data)).then((f) => { if (f) frames.push(f); });
};

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
async function until(pred, what, ms = 10000) {
  const end = Date.now() + ms;
  while (!pred()) { if (Date.now() > end) throw new Error(`timed out waiting for ${what}`); await sleep(5); }
}
let nextId = 0;
async function call(op, args) {
  const id = ++nextId;
  ws.send(JSON.stringify({ id, op, args }));
  await until(() => replies.has(id), `reply to ${op}`);
  const r = replies.get(id);
  if (!r.ok) throw new Error(`${op}: ${JSON.stringify(r.error)}`);
  return r.result;
}
function report(name, ok, why = '') {
  if (!ok) failures++;
  console.log(`${ok ? 'PASS' : 'FAIL'} server_js/${name}${ok ? '' : ': ' + why}`);
}

try {
  await until(() => ws.readyState === 1, 'open');
  report('subprotocol', ws.protocol === 'partus.v1', ws.protocol);
  const hello = await call('hello', {});
  report('hello', hello.protocol === 'partus.v1' && hello.version === 1, JSON.stringify(hello));
  await call('subscribe', { rate_hz: 30 });
  await until(() => frames.length >= 10, '10 frames');
  const bad = frames.filter((f) => f.nbody !== scene.bodies.length || f.metrics.length !== scene.metrics.length);
  report('frames_match_scene', scene && bad.length === 0, `${bad.length} frames disagree with the scene`);
  await call('pause', {});
  const state = await call('get_state', {});
  await until(() => frames.length && frames.at(-1).header.simTime === state.time_s, 'the paused frame');
  const f = frames.at(-1);
  let worst = 0;
  state.bodies.forEach((b, i) => [...b.pos_m, ...b.quat_xyzw].forEach((v, k) => {
    worst = Math.max(worst, Math.abs(f.poses[7 * i + k] - v));
  }));
  report('paused_frame_matches_state', worst <= 1e-6, `differs by ${worst}`);
  await call('resume', {});
} catch (e) {
  report('live', false, e.message);
}
ws.close();
process.exit(failures ? 1 : 0);
