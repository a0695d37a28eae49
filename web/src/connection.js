// The partus.v1 WebSocket client: token in the URL, request/reply by id, pushed events, binary
// frames decoded in arrival order, and reconnection with back-off after a dropped connection.
import { StreamDecoder, HEADER_SIZE, MAX_MESSAGE } from '../../protocol/js/partus-proto.mjs';

const SUBPROTOCOL = 'partus.v1';
const RETRY_MIN_MS = 300;
const RETRY_MAX_MS = 5000;
const REQUEST_TIMEOUT_MS = 10000;

export class ServerError extends Error {
  constructor(op, code, message) {
    super(message);
    this.op = op;
    this.code = code;
  }
}

export class Connection {
  // handlers: {open(conn), close(info), event(msg), frame(frame), error(err)}
  constructor(url, handlers) {
    this.url = url;
    this.h = handlers;
    this.nextId = 1;
    this.pending = new Map();
    this.ws = null;
    this.retryMs = RETRY_MIN_MS;
    this.connects = 0;
    this.lastFrameBytes = 0;
  }

  start() { this.open(); }

  // Drops the socket as a network failure would; the client reconnects by itself.
  drop() { if (this.ws) this.ws.close(4000, 'dropped by the page'); }

  get connected() { return this.ws !== null && this.ws.readyState === WebSocket.OPEN; }

  open() {
    const ws = new WebSocket(this.url, SUBPROTOCOL);
    ws.binaryType = 'arraybuffer';
    this.ws = ws;
    // Each connection gets its own decoder: keyframes and deltas never cross connections.
    const decoder = new StreamDecoder();
    let chain = Promise.resolve();
    ws.onopen = () => {
      this.retryMs = RETRY_MIN_MS;
      this.connects++;
      this.h.open(this);
    };
    ws.onmessage = (ev) => {
      if (typeof ev.data === 'string') { this.onText(ev.data); return; }
      // Frames span several messages and inflate asynchronously: keep them in arrival order.
      chain = chain.then(() => decoder.feed(ev.data)).then((frame) => {
        if (!frame) return;
        const chunks = Math.max(1, Math.ceil(frame.header.totalLen / (MAX_MESSAGE - HEADER_SIZE)));
        this.lastFrameBytes = frame.header.totalLen + chunks * HEADER_SIZE;
        this.h.frame(frame);
      }, (err) => this.h.error(err));
    };
    ws.onclose = (ev) => {
      if (this.ws !== ws) return;
      this.ws = null;
      for (const p of this.pending.values()) p.reject(new ServerError(p.op, 'disconnected', 'the connection to the server was lost'));
      this.pending.clear();
      this.h.close({ code: ev.code, reason: ev.reason, retryMs: this.retryMs });
      setTimeout(() => this.open(), this.retryMs);
      this.retryMs = Math.min(RETRY_MAX_MS, this.retryMs * 2);
    };
  }

  onText(text) {
    let msg;
    try { msg = JSON.parse(text); } catch { this.h.error(new Error('the server sent a message that is not JSON')); return; }
    if (msg.event) { this.h.event(msg); return; }
    const p = this.pending.get(msg.id);
    if (!p) {
      if (msg.ok === false) this.h.error(new ServerError('', msg.error.code, msg.error.message));
      return;
    }
    this.pending.delete(msg.id);
    clearTimeout(p.timer);
    if (msg.ok) p.resolve(msg.result);
    else p.reject(new ServerError(p.op, msg.error.code, msg.error.message));
  }

  // Sends {"id","op","args"}; resolves to the result, rejects with a ServerError.
  request(op, args = {}) {
    if (!this.connected) return Promise.reject(new ServerError(op, 'disconnected', 'not connected to the server'));
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      const timer = setTimeout(() => {
        this.pending.delete(id);
        reject(new ServerError(op, 'timeout', `the server did not answer "${op}" within ${REQUEST_TIMEOUT_MS / 1000} s`));
      }, REQUEST_TIMEOUT_MS);
      this.pending.set(id, { op, resolve, reject, timer });
      this.ws.send(JSON.stringify({ id, op, args }));
    });
  }
}
