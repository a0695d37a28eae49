// Decodes every golden vector in protocol/vectors with partus-proto.mjs and compares it with the
// vector's .json description; then feeds malformed messages and expects ProtocolError.
// Prints "PASS proto_js/<case>" / "FAIL proto_js/<case>" lines.
import { readFileSync } from 'node:fs';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { FrameAssembler, parsePayload, StreamDecoder, ProtocolError, readHeader } from './partus-proto.mjs';

const dir = join(dirname(fileURLToPath(import.meta.url)), '..', 'vectors');
let failures = 0;

function messages(name) {
  const buf = readFileSync(join(dir, `${name}.frames`));
  const out = [];
  for (let at = 0; at + 4 <= buf.length;) {
    const len = buf.readUInt32LE(at);
    out.push(new Uint8Array(buf.subarray(at + 4, at + 4 + len)));
    at += 4 + len;
  }
  return out;
}

function assert(cond, what) { if (!cond) throw new Error(what); }

function checkValues(values, exp) {
  if (exp.values) {
    assert(values.length === exp.values.length, `length ${values.length} != ${exp.values.length}`);
    exp.values.forEach((v, i) => assert(values[i] === v, `value ${i}: ${values[i]} != ${v}`));
    return;
  }
  let sum = 0n, sumsq = 0n;
  for (const v of values) { sum += BigInt(v); sumsq += BigInt(v) * BigInt(v); }
  assert(sum === BigInt(exp.values_sum), `sum ${sum} != ${exp.values_sum}`);
  assert(sumsq === BigInt(exp.values_sumsq), `sumsq ${sumsq} != ${exp.values_sumsq}`);
  exp.values_head.forEach((v, i) => assert(values[i] === v, `head ${i}`));
}

async function decodeVector(name) {
  const exp = JSON.parse(readFileSync(join(dir, `${name}.json`), 'utf8'));
  const msgs = messages(name);
  assert(msgs.length === exp.messages, `messages ${msgs.length} != ${exp.messages}`);
  const asm = new FrameAssembler();
  let done = null;
  for (let i = 0; i < msgs.length; i++) {
    assert(msgs[i].length <= 65536, 'message over 64 KiB');
    done = await asm.push(msgs[i]);
    assert((done !== null) === (i === msgs.length - 1), `completion at message ${i}`);
  }
  const h = done.header, eh = exp.header;
  for (const [k, js] of [['type', 'type'], ['flags', 'flags'], ['version', 'version'], ['session', 'session'],
                         ['sim_time', 'simTime'], ['seq', 'seq'], ['base_seq', 'baseSeq'], ['raw_len', 'rawLen']])
    assert(h[js] === eh[k], `header ${k}: ${h[js]} != ${eh[k]}`);
  const f = parsePayload(done.payload);
  assert(f.nbody === exp.poses.length, 'nbody');
  exp.poses.forEach((p, i) => p.forEach((v, k) => assert(f.poses[7 * i + k] === Math.fround(v), `pose ${i}.${k}`)));
  assert(f.tissue.length === exp.tissue.length, 'tissue count');
  exp.tissue.forEach((t, i) => {
    const d = f.tissue[i];
    assert(d.id === t.id && d.nnode === t.nnode && d.delta === t.delta, 'tissue fields');
    assert(d.quantum === Math.fround(t.quantum), 'quantum');
    checkValues(d.values, t);
  });
  assert((f.metrics ? f.metrics.length : 0) === exp.metrics.length, 'metric count');
  exp.metrics.forEach((v, i) => assert(f.metrics[i] === Math.fround(v), `metric ${i}`));
  const contacts = exp.contacts || [];
  assert((f.contacts ? f.contacts.length : 0) === contacts.length, 'contact count');
  assert(contacts.length === 0 || f.contacts !== null, 'contact block');
  contacts.forEach((c, i) => {
    const d = f.contacts[i];
    assert(d.bodyA === c.body_a && d.bodyB === c.body_b, `contact ${i} bodies`);
    assert(d.tissue === (c.body_b & 0x8000 ? c.body_b & 0x7fff : null), `contact ${i} tissue`);
    c.point.forEach((v, k) => assert(d.point[k] === Math.fround(v), `contact ${i} point ${k}`));
    c.normal.forEach((v, k) => assert(d.normal[k] === Math.fround(v), `contact ${i} normal ${k}`));
    assert(d.force === Math.fround(c.force), `contact ${i} force`);
  });
}

async function deltaAfterKeyframe() {
  const exp = JSON.parse(readFileSync(join(dir, 'tissue_delta.json'), 'utf8'));
  const dec = new StreamDecoder();
  const key = await dec.feed(messages('tissue_key')[0]);
  assert(key.displacements.get(7) !== null, 'keyframe displacements');
  const delta = await dec.feed(messages('tissue_delta')[0]);
  const disp = delta.displacements.get(7);
  const abs = exp.tissue[0].absolute.values;
  const q = Math.fround(exp.tissue[0].quantum);
  abs.forEach((v, i) => assert(disp[i] === Math.fround(v * q), `displacement ${i}: ${disp[i]} != ${v * q}`));
  // a delta without its keyframe is refused
  const fresh = new StreamDecoder();
  const orphan = await fresh.feed(messages('tissue_delta')[0]);
  assert(orphan.displacements.get(7) === null, 'orphan delta accepted');
}

async function expectError(fn, what) {
  try { await fn(); } catch (e) { if (e instanceof ProtocolError) return; throw e; }
  throw new Error(`${what} accepted`);
}

async function malformed() {
  const good = messages('poses')[0];
  await expectError(() => readHeader(good.subarray(0, 20)), 'short header');
  await expectError(() => readHeader(good.subarray(0, good.length - 1)), 'truncated message');
  const v = Uint8Array.from(good); v[2] = 9;
  await expectError(() => readHeader(v), 'wrong version');
  const z = Uint8Array.from(good); z[48 + 3] ^= 0x55;
  const asm = new FrameAssembler();
  await expectError(() => asm.push(z), 'corrupt zlib');
  assert(await asm.push(good) !== null, 'no recovery after an error');
  const chunks = messages('chunked');
  const a2 = new FrameAssembler();
  await expectError(() => a2.push(chunks[1]), 'chunk without its first');
  await expectError(() => parsePayload(new Uint8Array([1, 0, 0, 0, 200, 0, 0, 0])), 'overrunning block');
  await expectError(() => parsePayload(new Uint8Array([1, 0, 0])), 'truncated block');
  // a contact block whose count says 2 but holds 1
  await expectError(() => parsePayload(new Uint8Array([5, 0, 0, 0, 36, 0, 0, 0, 2, 0, 0, 0, ...new Array(32).fill(0)])), 'short contact block');
}

const cases = [
  ...['poses', 'stored', 'tissue_key', 'tissue_delta', 'chunked', 'contacts'].map((n) => [`golden_${n}`, () => decodeVector(n)]),
  ['delta_after_keyframe', deltaAfterKeyframe],
  ['malformed_rejected', malformed],
];
for (const [name, fn] of cases) {
  try { await fn(); console.log(`PASS proto_js/${name}`); } catch (e) { failures++; console.log(`FAIL proto_js/${name}: ${e.message}`); }
}
process.exit(failures ? 1 : 0);
