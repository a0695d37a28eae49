"""Shared helpers for the partusd integration tests: start a real partusd on a loopback port with
a throw-away config, talk to it with real WebSocket clients (python3-websockets), and decode
partus.v1 binary frames with an implementation independent of the C library (struct + zlib)."""
import asyncio
import json
import os
import re
import signal
import struct
import subprocess
import tempfile
import time
import urllib.request
import zlib

import websockets

ROOT = os.environ.get("PARTUS_ROOT", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
BUILD = os.environ.get("PARTUS_BUILD", os.path.join(ROOT, "build"))
PARTUSD = os.environ.get("PARTUSD", os.path.join(BUILD, "partusd"))
TOKENS = {"viewer": "viewer-token-0001", "instructor": "instructor-token-0001",
          "bridge": "bridge-token-0001", "script": "script-token-0001"}

failures = 0


def report(name, ok, detail=""):
    global failures
    if not ok:
        failures += 1
    print(f"{'PASS' if ok else 'FAIL'} {name}{'' if ok else ': ' + detail}", flush=True)


def run_cases(suite, cases):
    """Runs async test cases, each printing PASS/FAIL; exceptions count as failures."""
    for fn in cases:
        name = f"{suite}/{fn.__name__}"
        try:
            asyncio.run(asyncio.wait_for(fn(), 120))
            report(name, True)
        except Exception as e:  # the failure names what broke
            report(name, False, f"{type(e).__name__}: {e}")
    raise SystemExit(1 if failures else 0)


class Daemon:
    """A partusd process with its own config, state and recording directories."""

    def __init__(self, config=None, args=None, scenario="neck-bench.json", workdir=None):
        self.dir = workdir or tempfile.mkdtemp(prefix="partusd-test-")
        cfg = {"port": 0, "bind": "127.0.0.1", "scenario_dir": os.path.join(ROOT, "assets", "scenarios"),
               "state_dir": os.path.join(self.dir, "state"), "record_dir": os.path.join(self.dir, "rec"),
               "web_root": os.path.join(self.dir, "www"), "checkpoint_s": 0, "anonymous_role": None,
               "tokens": [{"token": t, "role": r} for r, t in TOKENS.items()]}
        cfg.update(config or {})
        os.makedirs(cfg["web_root"], exist_ok=True)
        with open(os.path.join(cfg["web_root"], "index.html"), "w") as f:
            f.write("<!doctype html><title>partus</title>\n")
        self.config_path = os.path.join(self.dir, "partusd.json")
        with open(self.config_path, "w") as f:
            json.dump(cfg, f)
        self.cfg = cfg
        self.args = list(args or [])
        if scenario and "--replay" not in self.args:
            self.args += ["--scenario", scenario]
        self.proc = None
        self.port = None

    def start(self, extra=None):
        self.log = open(os.path.join(self.dir, "partusd.log"), "a")
        env = dict(os.environ, PARTUS_DATA_DIR=os.path.join(ROOT, "assets", "data"))
        self.proc = subprocess.Popen([PARTUSD, "--config", self.config_path] + self.args + list(extra or []),
                                     stdout=subprocess.PIPE, stderr=self.log, text=True, env=env)
        line = self.proc.stdout.readline()
        m = re.search(r":(\d+)/", line)
        if not m:
            raise RuntimeError(f"partusd did not start: {line!r}; log {open(self.log.name).read()[-2000:]}")
        self.port = int(m.group(1))
        return self

    def url(self, token=None, role=None):
        tok = token or (TOKENS[role] if role else None)
        return f"ws://127.0.0.1:{self.port}/" + (f"?token={tok}" if tok else "")

    def http(self, path):
        with urllib.request.urlopen(f"http://127.0.0.1:{self.port}{path}", timeout=10) as r:
            return r.status, r.read().decode()

    def metric(self, name):
        _, text = self.http("/metrics")
        total = 0.0
        for line in text.splitlines():
            if line.startswith(name + " ") or line.startswith(name + "{"):
                total += float(line.rsplit(" ", 1)[1])
        return total

    def stop(self, sig=signal.SIGTERM, timeout=20):
        if not self.proc:
            return None
        self.proc.send_signal(sig)
        try:
            rc = self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            rc = self.proc.wait()
        self.proc.stdout.close()
        self.log.close()
        self.proc = None
        return rc

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()


class Client:
    """One WebSocket client: requests by id, events and binary frames kept in order of arrival."""

    def __init__(self, ws):
        self.ws = ws
        self.next_id = 0
        self.replies = {}
        self.events = []
        self.frames = []          # decoded frames
        self.binary_messages = 0
        self.assembler = Assembler()
        self.reader = asyncio.get_event_loop().create_task(self._read())
        self.closed = None

    @classmethod
    async def connect(cls, url, **kw):
        ws = await websockets.connect(url, subprotocols=["partus.v1"], max_size=2 ** 24, open_timeout=10,
                                      ping_interval=None, **kw)
        return cls(ws)

    async def _read(self):
        try:
            async for msg in self.ws:
                if isinstance(msg, bytes):
                    self.binary_messages += 1
                    frame = self.assembler.push(msg)
                    if frame:
                        self.frames.append(frame)
                        self.events.append(("frame", frame))
                else:
                    o = json.loads(msg)
                    if "event" in o:
                        self.events.append(("event", o))
                    else:
                        self.replies[o.get("id")] = o
        except websockets.ConnectionClosed as e:
            self.closed = e
        self.closed = self.closed or True

    async def send_raw(self, data):
        await self.ws.send(data)

    async def call(self, op, args=None, timeout=15, raw_id=None):
        self.next_id += 1
        rid = raw_id if raw_id is not None else self.next_id
        msg = {"id": rid, "op": op}
        if args is not None:
            msg["args"] = args
        await self.ws.send(json.dumps(msg))
        return await self.wait_reply(rid, timeout)

    async def wait_reply(self, rid, timeout=15):
        end = time.monotonic() + timeout
        while rid not in self.replies:
            if self.closed and rid not in self.replies:
                raise ConnectionError(f"closed before reply {rid}: {self.closed}")
            if time.monotonic() > end:
                raise TimeoutError(f"no reply to {rid}")
            await asyncio.sleep(0.005)
        return self.replies.pop(rid)

    async def ok(self, op, args=None):
        r = await self.call(op, args)
        if not r.get("ok"):
            raise AssertionError(f"{op} {args} failed: {r}")
        return r["result"]

    async def wait_for(self, pred, timeout=15, what="condition"):
        end = time.monotonic() + timeout
        while not pred():
            if time.monotonic() > end:
                raise TimeoutError(f"waiting for {what}")
            await asyncio.sleep(0.01)

    async def wait_frames(self, n, timeout=15):
        start = len(self.frames)
        await self.wait_for(lambda: len(self.frames) >= start + n, timeout, f"{n} frames")
        return self.frames[start:]

    def scene(self):
        scenes = [e[1] for e in self.events if e[0] == "event" and e[1]["event"] == "scene"]
        return scenes[-1]["data"] if scenes else None

    async def close(self):
        await self.ws.close()
        self.reader.cancel()


HEADER = struct.Struct("<BBHIdQQIIII")


class Assembler:
    """Reassembles chunked frames and decodes payload blocks (poses, tissue, metrics, contacts)."""

    def __init__(self):
        self.head = None
        self.parts = []

    def push(self, msg):
        (typ, flags, version, session, t, seq, base, raw_len, total, off, clen) = HEADER.unpack_from(msg)
        assert version == 1 and typ == 1 and len(msg) == 48 + clen and len(msg) <= 65536, "bad header"
        if off == 0:
            self.head = dict(type=typ, flags=flags, session=session, time=t, seq=seq, base_seq=base,
                             raw_len=raw_len, total=total, messages=0)
            self.parts = []
        assert self.head and seq == self.head["seq"] and off == sum(len(p) for p in self.parts), "chunk order"
        self.parts.append(msg[48:])
        self.head["messages"] += 1
        stored = b"".join(self.parts)
        if len(stored) < total:
            return None
        raw = zlib.decompress(stored) if flags & 2 else stored
        assert len(raw) == raw_len
        frame = dict(self.head)
        frame.update(decode_payload(raw))
        frame["wire_bytes"] = sum(len(p) + 48 for p in self.parts)
        self.head = None
        return frame


def decode_payload(raw):
    out = {"poses": None, "metrics": None, "tissue": [], "contacts": None}
    at = 0
    while at < len(raw):
        btype, _, blen = struct.unpack_from("<HHI", raw, at)
        body = raw[at + 8: at + 8 + blen]
        if btype == 1:
            n = struct.unpack_from("<I", body)[0]
            vals = struct.unpack_from(f"<{7 * n}f", body, 4)
            out["poses"] = [vals[7 * i: 7 * i + 7] for i in range(n)]
        elif btype == 4:
            n = struct.unpack_from("<I", body)[0]
            out["metrics"] = struct.unpack_from(f"<{n}f", body, 4)
        elif btype == 5:
            n = struct.unpack_from("<I", body)[0]
            out["contacts"] = []
            for i in range(n):
                a, b, *v = struct.unpack_from("<HH7f", body, 4 + 32 * i)
                out["contacts"].append(dict(body_a=a, body_b=b, tissue=b & 0x7FFF if b & 0x8000 else None,
                                            point=tuple(v[0:3]), normal=tuple(v[3:6]), force=v[6]))
        elif btype in (2, 3):
            tid, nnode, q = struct.unpack_from("<IIf", body)
            out["tissue"].append(dict(id=tid, delta=btype == 3, quantum=q,
                                      values=struct.unpack_from(f"<{3 * nnode}h", body, 12)))
        at += 8 + ((blen + 3) & ~3)
    return out


async def still_answers(d):
    """Every violation test ends here: a fresh client gets a reply and the sim still runs."""
    c = await Client.connect(d.url(role="viewer"))
    r = await c.ok("ping")
    s = await c.ok("get_state")
    await c.close()
    status, body = d.http("/healthz")
    assert status == 200 and body.strip() == "ok", "healthz"
    return r, s
