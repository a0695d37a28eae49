// partus.v1 decoder for the browser and node (plain ES module, no dependencies).
// Binary frames: 48-byte little-endian header, zlib-compressed payload split in chunks of at
// most 64 KiB, payload blocks (poses, tissue keyframe / delta, metrics, contacts). See protocol/SPEC.md.

export const VERSION = 1;
export const HEADER_SIZE = 48;
export const MAX_MESSAGE = 65536;
export const MSG_STATE = 1;
export const F_KEYFRAME = 1;
export const F_ZLIB = 2;
export const BLOCK = { POSES: 1, TISSUE_KEY: 2, TISSUE_DELTA: 3, METRICS: 4, CONTACTS: 5 };
export const CONTACT_TISSUE = 0x8000; // bodyB of a contact with a soft tissue: this bit | the tissue id
const CONTACT_BYTES = 32;
const MAX_FRAME = 64 * 1024 * 1024;

export class ProtocolError extends Error {}

const littleEndian = new Uint8Array(new Uint16Array([1]).buffer)[0] === 1;

function bytesOf(data) {
  if (data instanceof Uint8Array) return data;
  if (data instanceof ArrayBuffer) return new Uint8Array(data);
  if (ArrayBuffer.isView(data)) return new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  throw new ProtocolError('binary message expected');
}

// Reads and validates the header of one binary message.
export function readHeader(data) {
  const u8 = bytesOf(data);
  if (u8.length < HEADER_SIZE) throw new ProtocolError('message shorter than the header');
  const dv = new DataView(u8.buffer, u8.byteOffset, u8.byteLength);
  const h = {
    type: dv.getUint8(0),
    flags: dv.getUint8(1),
    version: dv.getUint16(2, true),
    session: dv.getUint32(4, true),
    simTime: dv.getFloat64(8, true),
    seq: Number(dv.getBigUint64(16, true)),
    baseSeq: Number(dv.getBigUint64(24, true)),
    rawLen: dv.getUint32(32, true),
    totalLen: dv.getUint32(36, true),
    chunkOffset: dv.getUint32(40, true),
    chunkLen: dv.getUint32(44, true),
  };
  if (h.version !== VERSION) throw new ProtocolError(`unsupported protocol version ${h.version}`);
  if (h.type !== MSG_STATE || (h.flags & ~(F_KEYFRAME | F_ZLIB)) !== 0) throw new ProtocolError('malformed frame header');
  if (!Number.isFinite(h.simTime) || h.baseSeq > h.seq) throw new ProtocolError('malformed frame header');
  if (h.rawLen > MAX_FRAME || h.totalLen > MAX_FRAME) throw new ProtocolError('frame too large');
  if (!(h.flags & F_ZLIB) && h.totalLen !== h.rawLen) throw new ProtocolError('malformed frame header');
  if (u8.length - HEADER_SIZE !== h.chunkLen || h.chunkLen > MAX_MESSAGE - HEADER_SIZE ||
      h.chunkOffset + h.chunkLen > h.totalLen) throw new ProtocolError('chunk out of bounds');
  return h;
}

async function inflate(u8) {
  const stream = new Blob([u8]).stream().pipeThrough(new DecompressionStream('deflate'));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}

// Collects the messages of one frame in order; push() resolves to {header, payload} when the
// frame is complete and to null while more chunks are needed. Errors reset it.
export class FrameAssembler {
  constructor() { this.reset(); }
  reset() { this.head = null; this.parts = []; this.have = 0; }
  async push(data) {
    const u8 = bytesOf(data);
    let h;
    try {
      h = readHeader(u8);
      if (h.chunkOffset === 0) {
        this.head = h; this.parts = []; this.have = 0;
      } else if (!this.head || h.seq !== this.head.seq || h.session !== this.head.session ||
                 h.totalLen !== this.head.totalLen || h.chunkOffset !== this.have) {
        throw new ProtocolError('chunk out of order');
      }
    } catch (e) { this.reset(); throw e; }
    this.parts.push(u8.subarray(HEADER_SIZE));
    this.have += h.chunkLen;
    if (this.have < this.head.totalLen) {
      if (h.chunkLen === 0) { this.reset(); throw new ProtocolError('empty chunk'); }
      return null;
    }
    const head = this.head;
    const stored = new Uint8Array(this.have);
    let at = 0;
    for (const p of this.parts) { stored.set(p, at); at += p.length; }
    this.reset();
    let payload = stored;
    if (head.flags & F_ZLIB) {
      try { payload = await inflate(stored); } catch { throw new ProtocolError('payload does not inflate'); }
    }
    if (payload.length !== head.rawLen) throw new ProtocolError('payload does not inflate to the announced size');
    return { header: head, payload };
  }
}

function f32Array(u8, offset, n) {
  if (littleEndian && (u8.byteOffset + offset) % 4 === 0) return new Float32Array(u8.buffer, u8.byteOffset + offset, n);
  const dv = new DataView(u8.buffer, u8.byteOffset + offset, 4 * n);
  const out = new Float32Array(n);
  for (let i = 0; i < n; i++) out[i] = dv.getFloat32(4 * i, true);
  return out;
}

function i16Array(u8, offset, n) {
  if (littleEndian && (u8.byteOffset + offset) % 2 === 0) return new Int16Array(u8.buffer, u8.byteOffset + offset, n);
  const dv = new DataView(u8.buffer, u8.byteOffset + offset, 2 * n);
  const out = new Int16Array(n);
  for (let i = 0; i < n; i++) out[i] = dv.getInt16(2 * i, true);
  return out;
}

// Splits a payload into its blocks. poses: Float32Array of nbody x 7 (px py pz qx qy qz qw, m);
// tissue: [{id, nnode, quantum (m), delta, values: Int16Array nnode x 3}]; metrics: Float32Array;
// contacts: null when the frame has no contact block, else [{bodyA, bodyB, tissue (id or null),
// point [3] (m), normal [3] (unit, from B towards A), force (N)}], strongest first.
export function parsePayload(data) {
  const u8 = bytesOf(data);
  const dv = new DataView(u8.buffer, u8.byteOffset, u8.byteLength);
  const out = { nbody: 0, poses: null, tissue: [], metrics: null, contacts: null };
  let at = 0;
  while (at < u8.length) {
    if (u8.length - at < 8) throw new ProtocolError('truncated block header');
    const type = dv.getUint16(at, true);
    const body = dv.getUint32(at + 4, true);
    const padded = (body + 3) & ~3;
    if (padded > u8.length - at - 8) throw new ProtocolError('block overruns the payload');
    const p = at + 8;
    if (type === BLOCK.POSES) {
      const n = body >= 4 ? dv.getUint32(p, true) : -1;
      if (out.poses || body < 4 || (body - 4) !== n * 28) throw new ProtocolError('malformed pose block');
      out.nbody = n;
      out.poses = f32Array(u8, p + 4, 7 * n);
    } else if (type === BLOCK.TISSUE_KEY || type === BLOCK.TISSUE_DELTA) {
      if (body < 12 || out.tissue.length === 16) throw new ProtocolError('malformed tissue block');
      const nnode = dv.getUint32(p + 4, true);
      if (body - 12 !== nnode * 6) throw new ProtocolError('malformed tissue block');
      const quantum = dv.getFloat32(p + 8, true);
      if (!(quantum > 0)) throw new ProtocolError('malformed tissue block');
      out.tissue.push({ id: dv.getUint32(p, true), nnode, quantum, delta: type === BLOCK.TISSUE_DELTA,
                        values: i16Array(u8, p + 12, 3 * nnode) });
    } else if (type === BLOCK.METRICS) {
      const n = body >= 4 ? dv.getUint32(p, true) : -1;
      if (out.metrics || body < 4 || body - 4 !== 4 * n) throw new ProtocolError('malformed metric block');
      out.metrics = f32Array(u8, p + 4, n);
    } else if (type === BLOCK.CONTACTS) {
      const n = body >= 4 ? dv.getUint32(p, true) : -1;
      if (out.contacts || body < 4 || body - 4 !== CONTACT_BYTES * n) throw new ProtocolError('malformed contact block');
      out.contacts = [];
      for (let i = 0, q = p + 4; i < n; i++, q += CONTACT_BYTES) {
        const f = (k) => dv.getFloat32(q + 4 * k, true);
        const bodyB = dv.getUint16(q + 2, true);
        out.contacts.push({ bodyA: dv.getUint16(q, true), bodyB,
                            tissue: bodyB & CONTACT_TISSUE ? bodyB & ~CONTACT_TISSUE : null,
                            point: [f(1), f(2), f(3)], normal: [f(4), f(5), f(6)], force: f(7) });
      }
    }
    at += 8 + padded;
  }
  return out;
}

// Turns keyframes and deltas into absolute displacements. A delta whose base keyframe this
// state does not hold is refused (returns null for that tissue): the server sends the keyframe.
export class TissueState {
  constructor() { this.keys = new Map(); }
  apply(header, tissue) {
    if (!tissue.delta) {
      this.keys.set(tissue.id, { seq: header.seq, values: Int16Array.from(tissue.values) });
      return Float32Array.from(tissue.values, (v) => v * tissue.quantum);
    }
    const key = this.keys.get(tissue.id);
    if (!key || key.seq !== header.baseSeq || key.values.length !== tissue.values.length) return null;
    const out = new Float32Array(tissue.values.length);
    for (let i = 0; i < out.length; i++) out[i] = (key.values[i] + tissue.values[i]) * tissue.quantum;
    return out;
  }
}

// Convenience: a whole-connection decoder. feed() resolves to a decoded frame or null.
export class StreamDecoder {
  constructor() { this.assembler = new FrameAssembler(); this.tissue = new TissueState(); }
  async feed(data) {
    const done = await this.assembler.push(data);
    if (!done) return null;
    const frame = parsePayload(done.payload);
    frame.header = done.header;
    frame.displacements = new Map();
    for (const t of frame.tissue) frame.displacements.set(t.id, this.tissue.apply(done.header, t));
    return frame;
  }
}
