#!/usr/bin/python3
"""Soft tissue on the wire: a real partusd runs assets/scenarios/tissue-demo.json (a rigid sphere
on a block of soft tissue fixed at its base). The scene lists the tissue and its mesh_url serves
the mesh; frames carry TISSUE_KEY / TISSUE_DELTA blocks whose keyframes and deltas, decoded here
with struct and zlib, reproduce the engine's displacements within the quantum. The engine's own
displacements come from a second run of the same scenario in another process
(build/tests/integration/tissue_reference, the same number of steps: its state hash must match
get_state's), and from the physics: nodes on the fixed base do not move, the node under the
sphere lies on the sphere, and the tissue carries the sphere's weight. Late joiners and viewers
that subscribe to a field set get a keyframe before any delta; the bytes per frame stay bounded;
frames larger than 64 KiB are chunked; a model swap starts the tissue stream afresh."""
import asyncio
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import urllib.error
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from server_harness import BUILD, ROOT, Client, Daemon, run_cases, still_answers  # noqa: E402

SCENARIO = "tissue-demo.json"
SCENARIO_PATH = os.path.join(ROOT, "assets", "scenarios", SCENARIO)
REFERENCE = os.path.join(BUILD, "tests", "integration", "tissue_reference")
FRAME_RATE = 30
KEY_INTERVAL = 2 * FRAME_RATE          # partusd sends a keyframe every 2 s of frames
G = 9.81


def spec():
    with open(SCENARIO_PATH) as f:
        return json.load(f)


def reference(steps, path=SCENARIO_PATH):
    """The engine's state after `steps` steps from the scenario's initial state, run here."""
    out = subprocess.run([REFERENCE, path, str(steps)], capture_output=True, text=True, timeout=300, check=True)
    return json.loads(out.stdout)


class Tissues:
    """A client's view of the tissue stream: the keyframe of each tissue, and the absolute
    displacements (m) of every frame it can decode (SPEC.md 6)."""

    def __init__(self):
        self.keys = {}       # tissue id -> (seq, int values)
        self.decoded = {}    # seq -> {tissue id: [m]}
        self.key_seqs = []
        self.undecodable = []

    def feed(self, frame):
        out = {}
        is_key = frame["base_seq"] == frame["seq"]
        assert bool(frame["flags"] & 1) == is_key, f"KEYFRAME flag disagrees with base_seq in {frame['seq']}"
        assert frame["base_seq"] <= frame["seq"]
        for t in frame["tissue"]:
            assert t["delta"] != is_key, f"frame {frame['seq']}: a {'delta' if t['delta'] else 'keyframe'} block " \
                                         f"in a {'keyframe' if is_key else 'delta frame'}"
            if not t["delta"]:
                self.keys[t["id"]] = (frame["seq"], t["values"])
                out[t["id"]] = [v * t["quantum"] for v in t["values"]]
                continue
            key = self.keys.get(t["id"])
            if not key or key[0] != frame["base_seq"]:
                self.undecodable.append(frame["seq"])
                continue
            out[t["id"]] = [(k + v) * t["quantum"] for k, v in zip(key[1], t["values"])]
        if is_key and frame["tissue"]:
            self.key_seqs.append(frame["seq"])
        self.decoded[frame["seq"]] = out
        return out


def decode_all(client):
    ts = Tissues()
    for f in client.frames:
        ts.feed(f)
    return ts


async def mesh(d, url):
    status, body = d.http(url)
    assert status == 200, status
    return json.loads(body)


def http_error(d, path):
    try:
        d.http(path)
    except urllib.error.HTTPError as e:
        return e.code, e.read().decode()
    return 200, ""


async def paused_at(c, steps):
    """Pauses, resets and takes `steps` steps; returns the state and the frame that shows it."""
    if (await c.ok("get_state"))["running"]:
        await c.ok("pause")
    await c.ok("reset")
    await c.ok("step", {"n": steps})
    state = await c.ok("get_state")
    await c.wait_for(lambda: c.frames and c.frames[-1]["time"] == state["time_s"], 20, "the frame of the paused state")
    return state, c.frames[-1]


def worst_difference(a, b):
    return max(abs(x - y) for x, y in zip(a, b))


async def scene_lists_the_tissue_and_serves_its_mesh():
    with Daemon(scenario=SCENARIO) as d:
        c = await Client.connect(d.url(role="viewer"))
        await c.ok("subscribe")
        await c.wait_frames(1)
        scene = c.scene()
        assert len(scene["tissues"]) == 1, scene["tissues"]
        t = scene["tissues"][0]
        assert t["id"] == 0 and t["name"] == "block" and t["mesh_url"] == "/api/sessions/1/tissues/0.json", t
        box = spec()["tissues"][0]["box"]
        nx, ny, nz = box["cells"]
        assert t["nnode"] == (nx + 1) * (ny + 1) * (nz + 1), t
        # the boundary of a box of cells: two triangles per cell face on each of its six sides
        assert t["ntri"] == 4 * (nx * ny + ny * nz + nx * nz), t
        m = await mesh(d, t["mesh_url"])
        assert m["nnode"] == t["nnode"] and len(m["nodes"]) == 3 * t["nnode"], (m["nnode"], len(m["nodes"]))
        assert m["ntri"] == t["ntri"] and len(m["triangles"]) == 3 * t["ntri"]
        assert all(0 <= i < t["nnode"] for i in m["triangles"])
        xyz = [m["nodes"][k::3] for k in range(3)]
        for k in range(3):
            assert abs(min(xyz[k]) - box["lo_m"][k]) < 1e-9 and abs(max(xyz[k]) - box["hi_m"][k]) < 1e-9, k
        # every surface node lies on a face of the box
        on_face = lambda n: any(abs(m["nodes"][3 * n + k] - box[s][k]) < 1e-9 for k in range(3) for s in ("lo_m", "hi_m"))
        assert all(on_face(n) for n in set(m["triangles"]))
        # the frames' tissue blocks have the mesh's node count
        assert c.frames[-1]["tissue"][0]["id"] == 0 and len(c.frames[-1]["tissue"][0]["values"]) == 3 * t["nnode"]
        assert "tissue_force_n" in scene["metrics"] and "tissue_max_stretch" in scene["metrics"]
        for path, words in [("/api/sessions/1/tissues/1.json", "no tissue 1"), ("/api/sessions/9/tissues/0.json", "no session 9"),
                            ("/api/sessions/1/tissues/0.jsonx", "not found"), ("/api/sessions/1/tissues/x.json", "not found"),
                            ("/api/sessions/1/tissues/-1.json", "not found"), ("/api/sessions/01x/tissues/0.json", "not found")]:
            code, text = http_error(d, path)
            assert code == 404 and words in text, (path, code, text)
        await c.close()
        await still_answers(d)


async def paused_frame_matches_the_engine():
    with Daemon(scenario=SCENARIO) as d:
        c = await Client.connect(d.url(role="instructor"))
        await c.ok("subscribe")
        await c.wait_frames(1)
        scene = c.scene()
        steps = 2500  # 2.5 s: the sphere has come to rest under its own weight
        state, frame = await paused_at(c, steps)
        ref = reference(steps)
        assert state["nstep"] == steps and state["state_hash"] == ref["state_hash"], (state["state_hash"], ref["state_hash"])
        ts = decode_all(c)
        assert not ts.undecodable, f"deltas without their keyframe: {ts.undecodable}"
        u = ts.decoded[frame["seq"]][0]
        q = frame["tissue"][0]["quantum"]
        worst = worst_difference(u, ref["tissues"][0]["u"])
        print(f"# decoded displacements vs the engine: worst {worst * 1e6:.3f} um (quantum {q * 1e6:.1f} um), "
              f"frame {frame['wire_bytes']} bytes, {'keyframe' if frame['flags'] & 1 else 'delta'}")
        assert worst <= 0.5 * q * (1 + 1e-6), worst
        # the physics: the base does not move, the tissue under the sphere follows the sphere
        m = await mesh(d, scene["tissues"][0]["mesh_url"])
        x0 = m["nodes"]
        n = len(x0) // 3
        assert all(u[3 * i + k] == 0 for i in range(n) if x0[3 * i + 1] <= 0 for k in range(3)), "a fixed node moved"
        r = spec()["bodies"][0]["shape"]["size_m"][0]
        top = spec()["tissues"][0]["box"]["hi_m"][1]
        centre = frame["poses"][0][:3]
        surface = [i for i in range(n) if abs(x0[3 * i + 1] - top) < 1e-9]
        below = min(surface, key=lambda i: (x0[3 * i] - centre[0]) ** 2 + (x0[3 * i + 2] - centre[2]) ** 2)
        lowest = centre[1] - r
        depth = top - lowest
        assert depth > 1e-3, f"the sphere sank only {depth * 1e3:.3f} mm"
        assert abs(x0[3 * below + 1] + u[3 * below + 1] - lowest) < 0.05 * depth, (x0[3 * below + 1] + u[3 * below + 1], lowest)
        biggest = max(math.sqrt(sum(u[3 * i + k] ** 2 for k in range(3))) for i in range(n))
        assert biggest <= depth * 1.05 and biggest >= 0.9 * depth, (biggest, depth)
        # no node inside the sphere by more than a quantum
        inside = min(math.dist([x0[3 * i + k] + u[3 * i + k] for k in range(3)], centre) for i in range(n))
        assert inside >= r - 2 * q, (inside, r)
        # the metrics: the tissue carries the weight, and its stretch is the engine's
        metrics = dict(zip(scene["metrics"], frame["metrics"]))
        weight = spec()["bodies"][0]["mass_kg"] * G
        assert abs(metrics["tissue_force_n"] - math.hypot(*ref["tissues"][0]["force_n"])) < 1e-4 * weight
        assert abs(metrics["tissue_force_n"] - weight) < 0.005 * weight, metrics["tissue_force_n"]
        assert abs(metrics["tissue_max_stretch"] - ref["tissues"][0]["max_stretch"]) < 1e-6
        assert metrics["tissue_max_stretch"] > 1.0
        await c.close()


async def deltas_of_a_running_scene_decode():
    with Daemon(scenario=SCENARIO) as d:
        c = await Client.connect(d.url(role="instructor"))
        await c.ok("subscribe")
        await c.wait_frames(1)
        await paused_at(c, 2900)
        start = len(c.frames)
        await c.ok("resume")  # the 15 N load comes on at 3 s: the sphere presses in
        await c.wait_for(lambda: c.frames[-1]["time"] > 3.6, 60, "the scene to run past 3.6 s")
        await c.ok("pause")
        state = await c.ok("get_state")
        await c.wait_for(lambda: c.frames[-1]["time"] == state["time_s"], 20, "the paused frame")
        ts = decode_all(c)
        running = c.frames[start:]
        deltas = [f for f in running if f["base_seq"] != f["seq"]]
        assert not ts.undecodable, f"deltas without their keyframe: {ts.undecodable}"
        assert len(deltas) >= len(running) // 2, (len(deltas), len(running))
        # every delta refers to the newest keyframe before it
        for f in deltas:
            assert f["base_seq"] == max(k for k in ts.key_seqs if k <= f["seq"]), f["seq"]
        gaps = [b - a for a, b in zip(ts.key_seqs, ts.key_seqs[1:])]
        assert all(g <= KEY_INTERVAL for g in gaps), gaps
        ref = reference(state["nstep"])
        assert ref["state_hash"] == state["state_hash"], "partusd's run and the reference differ"
        last = c.frames[-1]
        worst = worst_difference(ts.decoded[last["seq"]][0], ref["tissues"][0]["u"])
        assert worst <= 0.5 * last["tissue"][0]["quantum"] * (1 + 1e-6), worst
        moving = max(max(abs(v) for v in f["tissue"][0]["values"]) for f in deltas)
        assert moving > 50, "the deltas never left zero while the sphere pressed in"
        print(f"# {len(running)} frames while running, {len(ts.key_seqs)} keyframes, largest delta {moving} quanta")
        await c.close()


async def late_joiner_gets_a_keyframe_first():
    with Daemon(scenario=SCENARIO) as d:
        a = await Client.connect(d.url(role="instructor"))
        await a.ok("subscribe")
        await a.wait_frames(KEY_INTERVAL // 2)
        # while running: the first frame is a keyframe, and everything after it decodes
        b = await Client.connect(d.url(role="viewer"))
        await b.ok("subscribe")
        await b.wait_frames(10)
        assert b.events[0][0] == "event" and b.events[0][1]["event"] == "scene", b.events[:2]
        first = b.frames[0]
        assert first["flags"] & 1 and first["base_seq"] == first["seq"] and first["tissue"], first["seq"]
        assert not first["tissue"][0]["delta"]
        tb, ta = decode_all(b), decode_all(a)
        assert not tb.undecodable, tb.undecodable
        common = sorted(set(tb.decoded) & set(ta.decoded))
        assert common and all(tb.decoded[s] == ta.decoded[s] for s in common if tb.decoded[s] and ta.decoded[s])
        # paused with a delta as the latest frame: the joiner gets that delta's keyframe, then it
        await a.ok("pause")
        while True:
            # every command publishes a frame: step until the latest one is a delta
            n = len(a.frames)
            await a.ok("step", {"n": 1})
            state = await a.ok("get_state")
            await a.wait_for(lambda: len(a.frames) > n and a.frames[-1]["time"] == state["time_s"], 20, "the stepped frame")
            await asyncio.sleep(0.1)
            if a.frames[-1]["base_seq"] != a.frames[-1]["seq"]:
                break
        nstep = state["nstep"]
        latest = a.frames[-1]
        view = {"position_m": [0.3, 0.2, 0.3], "target_m": [0, 0.04, 0], "up": [0, 1, 0], "fov_deg": 35}
        await a.ok("set_view", view)
        late = await Client.connect(d.url(role="viewer"))
        await late.ok("subscribe")
        await late.wait_for(lambda: len(late.frames) >= 2 and any(e[0] == "event" and e[1]["event"] == "view" for e in late.events),
                            20, "the keyframe, the latest frame and the view")
        # scene, the keyframe, the latest frame, then the instructor's view
        order = [e[1]["event"] if e[0] == "event" else "frame" for e in late.events]
        assert order[:4] == ["scene", "frame", "frame", "view"], order
        k, f = late.frames[0], late.frames[1]
        assert k["seq"] == latest["base_seq"] and k["flags"] & 1 and not k["tissue"][0]["delta"], (k["seq"], latest["base_seq"])
        assert f["seq"] == latest["seq"] and f["base_seq"] == k["seq"], (f["seq"], f["base_seq"])
        tl, ta = decode_all(late), decode_all(a)
        assert tl.decoded[latest["seq"]] == ta.decoded[latest["seq"]], "the late joiner decodes another state"
        ref = reference(nstep)
        worst = worst_difference(tl.decoded[latest["seq"]][0], ref["tissues"][0]["u"])
        assert worst <= 0.5 * f["tissue"][0]["quantum"] * (1 + 1e-6), worst
        for c in (a, b, late):
            await c.close()


async def fields_choose_the_tissues():
    with Daemon(scenario=SCENARIO) as d:
        only = await Client.connect(d.url(role="viewer"))
        r = await only.ok("subscribe", {"fields": ["tissues"]})
        assert r["fields"] == ["tissues"], r
        plain = await Client.connect(d.url(role="viewer"))
        r = await plain.ok("subscribe", {"fields": ["poses", "metrics"]})
        assert r["fields"] == ["poses", "metrics"], r
        everything = await Client.connect(d.url(role="viewer"))
        r = await everything.ok("subscribe")
        assert r["fields"] == ["poses", "metrics", "tissues", "contacts"], r
        await asyncio.gather(only.wait_frames(20), plain.wait_frames(20), everything.wait_frames(20))
        assert all(f["poses"] is None and f["metrics"] is None and len(f["tissue"]) == 1 for f in only.frames)
        assert all(f["tissue"] == [] and f["flags"] & 1 and f["base_seq"] == f["seq"] and f["poses"] for f in plain.frames)
        t = decode_all(only)
        assert not t.undecodable and t.key_seqs and t.key_seqs[0] == only.frames[0]["seq"]
        # the tissue blocks are the same bytes whatever else a frame holds: one base_seq per frame
        full = {f["seq"]: f for f in everything.frames}
        same = [f for f in only.frames if f["seq"] in full]
        assert same and all(full[f["seq"]]["tissue"] == f["tissue"] and full[f["seq"]]["base_seq"] == f["base_seq"] for f in same)
        bad = await only.call("subscribe", {"fields": ["tissue"]})
        assert bad["error"]["code"] == "bad_args" and '"tissues"' in bad["error"]["message"], bad
        for c in (only, plain, everything):
            await c.close()


async def a_slow_subscription_never_misses_its_keyframe():
    with Daemon(scenario=SCENARIO) as d:
        full = await Client.connect(d.url(role="viewer"))
        await full.ok("subscribe")
        slow = await Client.connect(d.url(role="viewer"))
        await slow.ok("subscribe", {"rate_hz": 2})
        # about 2.5 keyframe intervals: most keyframes fall between the slow viewer's frames
        await slow.wait_for(lambda: len(slow.frames) >= 10, 60, "10 frames at 2 Hz")
        ts, tf = decode_all(slow), decode_all(full)
        assert not ts.undecodable, ts.undecodable
        caught_up = [f for f in slow.frames[1:] if f["flags"] & 1 and f["poses"] is None]
        assert caught_up, "every keyframe happened to be a 2 Hz frame"
        assert all(tf.decoded.get(f["seq"], {}) in ({}, ts.decoded[f["seq"]]) for f in slow.frames)
        print(f"# 2 Hz viewer: {len(slow.frames)} frames, {len(caught_up)} keyframes sent to catch up")
        await full.close()
        await slow.close()


async def bandwidth_stays_bounded():
    with Daemon(scenario=SCENARIO) as d:
        c = await Client.connect(d.url(role="viewer"))
        await c.ok("subscribe")
        await c.wait_frames(1)
        nnode = c.scene()["tissues"][0]["nnode"]
        # the sphere falls, settles within a second and rests until the load comes on at 3 s
        await c.wait_for(lambda: c.frames[-1]["time"] > 2.9, 60, "the scene to run to 2.9 s")
        frames = c.frames
        # the uncompressed size of a keyframe frame: header, poses, a tissue keyframe, metrics
        nmetric = len(c.scene()["metrics"])
        raw_key = 48 + (8 + 4 + 28) + (8 + 12 + ((6 * nnode + 3) & ~3)) + (8 + 4 + 4 * nmetric)
        per_frame = sum(f["wire_bytes"] for f in frames) / len(frames)
        keys = [f for f in frames if f["flags"] & 1]
        # deltas against a keyframe taken at rest are near zero and cost a fraction of a keyframe
        key_at_rest = next(k for k in keys if k["time"] > 1.5)
        resting = [f for f in frames if f["base_seq"] == key_at_rest["seq"] and f is not key_at_rest]
        rest_bytes = sum(f["wire_bytes"] for f in resting) / len(resting)
        print(f"# {nnode} nodes: {per_frame:.0f} bytes per frame on average ({per_frame * FRAME_RATE:.0f} bytes/s at "
              f"{FRAME_RATE} Hz); at rest a keyframe is {key_at_rest['wire_bytes']} bytes, a delta {rest_bytes:.0f}; "
              f"uncompressed {raw_key}")
        assert per_frame < raw_key / 2, (per_frame, raw_key)
        assert len(keys) <= len(frames) / KEY_INTERVAL + 2, (len(keys), len(frames))
        assert rest_bytes < key_at_rest["wire_bytes"] / 3, (rest_bytes, key_at_rest["wire_bytes"])
        # several viewers share the encoded frames
        more = [await Client.connect(d.url(role="viewer")) for _ in range(3)]
        for m in more:
            await m.ok("subscribe")
        await asyncio.gather(*(m.wait_frames(5) for m in more))
        enc0, sent0 = d.metric("partus_frames_encoded_total"), d.metric("partus_frames_sent_total")
        await asyncio.gather(*(m.wait_frames(30) for m in more + [c]))
        enc = d.metric("partus_frames_encoded_total") - enc0
        sent = d.metric("partus_frames_sent_total") - sent0
        assert sent >= 3 * enc, (enc, sent)
        for m in more + [c]:
            await m.close()


async def large_tissue_frames_are_chunked():
    work = tempfile.mkdtemp(prefix="partus-tissue-")
    shutil.copy(SCENARIO_PATH, work)
    big = spec()
    big["name"] = "thin sheet"
    big["tissues"][0]["box"] = {"lo_m": [-0.08, 0, -0.08], "hi_m": [0.08, 0.004, 0.08], "cells": [75, 1, 75]}
    with open(os.path.join(work, "sheet.json"), "w") as f:
        json.dump(big, f)
    # stored payloads (zlib level 0): a keyframe of 76 x 2 x 76 nodes is 69 KiB, two messages
    with Daemon(scenario=SCENARIO, config={"scenario_dir": work, "zlib_level": 0}) as d:
        c = await Client.connect(d.url(role="instructor"))
        r = await c.ok("load_scenario", {"scenario": "sheet.json"})
        await c.ok("subscribe", {"session": r["session"]})
        await c.wait_for(lambda: c.frames, 20, "the first frame of the paused session")
        nnode = c.scene()["tissues"][0]["nnode"]
        assert nnode == 76 * 2 * 76
        await c.ok("step", {"session": r["session"], "n": 20})
        await c.wait_for(lambda: abs(c.frames[-1]["time"] - 0.02) < 1e-9, 60, "the stepped frame")
        assert all(f["messages"] >= 2 for f in c.frames), [f["messages"] for f in c.frames]
        assert all(len(f["tissue"][0]["values"]) == 3 * nnode for f in c.frames)
        ts = decode_all(c)
        assert not ts.undecodable
        m = await mesh(d, c.scene()["tissues"][0]["mesh_url"])
        assert len(m["nodes"]) == 3 * nnode, "the mesh of a large tissue arrived incomplete"
        ref = reference(20, os.path.join(work, "sheet.json"))
        worst = worst_difference(ts.decoded[c.frames[-1]["seq"]][0], ref["tissues"][0]["u"])
        assert worst <= 0.5 * c.frames[-1]["tissue"][0]["quantum"] * (1 + 1e-6), worst
        await c.close()
    shutil.rmtree(work, ignore_errors=True)


async def model_swap_restarts_the_tissue_stream():
    with Daemon(scenario=SCENARIO) as d:
        c = await Client.connect(d.url(role="instructor"))
        await c.ok("subscribe")
        await c.wait_frames(3)
        url = c.scene()["tissues"][0]["mesh_url"]
        bad = await c.call("load_scenario", {"session": 1, "scenario": "no-such.json"})
        assert bad["error"]["code"] == "not_found"
        assert (await mesh(d, url))["nnode"] == c.scene()["tissues"][0]["nnode"], "a refused load changed the mesh"
        await c.ok("load_scenario", {"session": 1, "scenario": "neck-bench.json"})
        await c.wait_for(lambda: c.scene()["tissues"] == [], 20, "the scene without tissue")
        n = len(c.frames)
        await c.ok("start")
        await c.wait_for(lambda: len(c.frames) >= n + 5, 20, "frames of the neck bench")
        assert all(f["tissue"] == [] and f["flags"] & 1 for f in c.frames[n + 1:])
        code, text = http_error(d, url)
        assert code == 404 and "no tissue 0" in text, (code, text)
        # counted before the load: the new model's first frame may arrive with its scene event
        n = len(c.frames)
        await c.ok("load_scenario", {"session": 1, "scenario": SCENARIO})
        await c.wait_for(lambda: c.scene()["tissues"] != [], 20, "the tissue scene again")
        await c.ok("step", {"n": 500})
        await c.wait_for(lambda: abs(c.frames[-1]["time"] - 0.5) < 1e-9, 20, "the stepped frame")
        after = [f for f in c.frames[n:] if f["tissue"]]
        assert after and after[0]["flags"] & 1, "the new model's tissue stream did not start with a keyframe"
        ts = Tissues()
        for f in after:
            ts.feed(f)
        assert not ts.undecodable
        worst = worst_difference(ts.decoded[c.frames[-1]["seq"]][0], reference(500)["tissues"][0]["u"])
        assert worst <= 0.5 * c.frames[-1]["tissue"][0]["quantum"] * (1 + 1e-6), worst
        await c.close()
        await still_answers(d)


async def a_recording_replays_decodable_tissue():
    d = Daemon(scenario=SCENARIO).start()
    c = await Client.connect(d.url(role="instructor"))
    await c.ok("subscribe")
    await c.wait_frames(5)
    n = len(c.frames)
    await c.ok("record_start")
    await c.wait_frames(int(2.5 * KEY_INTERVAL), timeout=60)
    stop = await c.ok("record_stop")
    live = decode_all(c)
    await c.close()
    d.stop()
    recorded = [f for f in c.frames[n:] if f["tissue"]]
    # the recording starts with a keyframe even though the stream was running
    assert recorded[0]["flags"] & 1 or recorded[1]["flags"] & 1, [f["flags"] for f in recorded[:3]]

    p = Daemon(args=["--replay", stop["file"]]).start()
    v = await Client.connect(p.url(role="viewer"))
    await v.ok("subscribe")
    await v.wait_frames(3, timeout=20)
    await asyncio.sleep(1.5)  # join the replay again mid-way, between its keyframes
    late = await Client.connect(p.url(role="viewer"))
    await late.ok("subscribe")
    await late.wait_frames(10, timeout=20)
    for who in (v, late):
        assert who.frames[0]["flags"] & 1 and who.frames[0]["tissue"], "the first replayed frame is not a keyframe"
        t = decode_all(who)
        assert not t.undecodable, t.undecodable
        common = [s for s in t.decoded if s in live.decoded and t.decoded[s]]
        assert len(common) >= 5 and all(t.decoded[s] == live.decoded[s] for s in common), "replayed tissue differs"
    await v.close()
    await late.close()
    p.stop()


run_cases("server_tissue", [scene_lists_the_tissue_and_serves_its_mesh, paused_frame_matches_the_engine,
                            deltas_of_a_running_scene_decode, late_joiner_gets_a_keyframe_first,
                            fields_choose_the_tissues, a_slow_subscription_never_misses_its_keyframe,
                            bandwidth_stays_bounded, large_tissue_frames_are_chunked,
                            model_swap_restarts_the_tissue_stream, a_recording_replays_decodable_tissue])
