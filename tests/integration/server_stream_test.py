#!/usr/bin/python3
# partus-test: alone (compares the real-time factor with and without a stalled viewer)
"""Streaming: late joiners get the scene then the latest keyframe; reconnecting resumes the
stream of the same running session; frames are encoded once and shared; subscriptions choose
fields and rate, and a frame held back for a subscriber's rate never goes out after a newer
one, so a paused scene ends on its state, nor after a
subscription to another session; a client that stops reading is dropped and does not change the sim's
real-time factor by more than 5 %."""
import asyncio
import base64
import json
import os
import socket
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from server_harness import TOKENS, Client, Daemon, run_cases, still_answers  # noqa: E402


async def late_joiner_gets_scene_then_keyframe():
    with Daemon() as d:
        a = await Client.connect(d.url(role="viewer"))
        await a.ok("subscribe")
        await a.wait_frames(10)
        b = await Client.connect(d.url(role="viewer"))
        await b.ok("subscribe")
        await b.wait_frames(1)
        kinds = [k for k, _ in b.events]
        assert kinds[0] == "event" and b.events[0][1]["event"] == "scene", kinds[:3]
        first = b.frames[0]
        assert first["flags"] & 1 and first["base_seq"] == first["seq"], "first frame is not a keyframe"
        seen = [f["seq"] for f in a.frames]
        assert first["seq"] >= seen[9], (first["seq"], seen[9])
        assert len(first["poses"]) == len(b.scene()["bodies"])
        await a.close()
        await b.close()


async def reconnect_continues_the_session():
    with Daemon() as d:
        c = await Client.connect(d.url(role="viewer"))
        await c.ok("subscribe")
        frames = await c.wait_frames(5)
        t_before = frames[-1]["time"]
        await c.close()
        await asyncio.sleep(0.3)
        c = await Client.connect(d.url(role="viewer"))
        await c.ok("subscribe")
        frames = await c.wait_frames(3)
        assert c.scene() is not None
        assert frames[0]["time"] > t_before, "the session restarted instead of continuing"
        times = [f["time"] for f in frames]
        assert times == sorted(times)
        await c.close()
        await still_answers(d)


async def frames_encoded_once_and_shared():
    with Daemon() as d:
        cs = [await Client.connect(d.url(role="viewer")) for _ in range(6)]
        for c in cs:
            await c.ok("subscribe")
        await asyncio.gather(*(c.wait_frames(5) for c in cs))
        enc0, sent0 = d.metric("partus_frames_encoded_total"), d.metric("partus_frames_sent_total")
        await asyncio.gather(*(c.wait_frames(30) for c in cs))
        enc = d.metric("partus_frames_encoded_total") - enc0
        sent = d.metric("partus_frames_sent_total") - sent0
        assert sent >= 5 * enc, (enc, sent)
        # every viewer saw the same bytes for the same frame
        common = set(f["seq"] for f in cs[0].frames)
        for c in cs[1:]:
            common &= set(f["seq"] for f in c.frames)
        seq = max(common)
        blobs = {json.dumps(next(f for f in c.frames if f["seq"] == seq)["poses"]) for c in cs}
        assert len(blobs) == 1
        for c in cs:
            await c.close()


async def fields_and_rate():
    with Daemon() as d:
        c = await Client.connect(d.url(role="viewer"))
        r = await c.ok("subscribe", {"fields": ["metrics"], "rate_hz": 5})
        assert r["fields"] == ["metrics"] and r["rate_hz"] == 5
        frames = await c.wait_frames(6, timeout=10)
        assert all(f["poses"] is None and f["metrics"] for f in frames)
        # at 5 Hz the simulated time between frames is about 0.2 s (the scene runs in real time)
        gaps = [b["time"] - a["time"] for a, b in zip(frames, frames[1:])]
        assert statistics.median(gaps) > 0.15, gaps
        bad = await c.call("subscribe", {"fields": ["smell"]})
        assert bad["error"]["code"] == "bad_args"
        bad = await c.call("subscribe", {"rate_hz": 1000})
        assert bad["error"]["code"] == "out_of_range"
        await c.close()


async def held_frames_never_follow_newer_ones():
    # At 2 Hz against 30 Hz published, the newest frame is nearly always held back for its time;
    # subscribing again sends the newest frame at once, and the held one must not follow it.
    with Daemon() as d:
        c = await Client.connect(d.url(role="instructor"))
        await c.ok("subscribe", {"rate_hz": 2})
        await c.wait_frames(2)
        for _ in range(4):
            await asyncio.sleep(0.2)
            await c.ok("subscribe", {"rate_hz": 2})
        await c.wait_frames(3)
        seqs = [f["seq"] for f in c.frames]
        assert all(b > a for a, b in zip(seqs, seqs[1:])), f"frame numbers not rising: {seqs}"
        # a paused scene ends on the frame of its state, whatever was held when it paused
        for k in range(4):
            await c.ok("pause")
            await c.ok("reset")
            await asyncio.sleep(0.6)
            last = c.frames[-1]["time"]
            assert last == 0, f"round {k}: paused at 0 after reset, but the last frame is at {last} s"
            await c.ok("resume")
            await asyncio.sleep(0.3 + 0.1 * k)
        await c.close()


async def a_held_frame_stays_with_its_session():
    # At 1 Hz, frames of session 1 are held back for up to 0.9 s; subscribing to another session
    # in that time must not bring the held one after the new session's frames.
    with Daemon() as d:
        c = await Client.connect(d.url(role="instructor"))
        s2 = (await c.ok("load_scenario", {"scenario": "neck-bench.json"}))["session"]
        for _ in range(3):
            await c.ok("subscribe", {"session": 1, "rate_hz": 1})
            await c.wait_frames(2, timeout=5)
            await c.ok("subscribe", {"session": s2, "rate_hz": 1})
            await c.wait_for(lambda: c.frames[-1]["session"] == s2, 5, "a frame of the new session")
            first = len(c.frames) - 1
            await asyncio.sleep(1.2)
            strays = [f["seq"] for f in c.frames[first:] if f["session"] != s2]
            assert not strays, f"frames {strays} of session 1 arrived after subscribing to session {s2}"
        await c.close()


def stalled_viewer(port, token):
    """A WebSocket client that subscribes and then never reads (tiny receive buffer)."""
    s = socket.socket()
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 2048)
    s.connect(("127.0.0.1", port))
    key = base64.b64encode(os.urandom(16)).decode()
    s.sendall((f"GET /?token={token} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
               f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n"
               "Sec-WebSocket-Protocol: partus.v1\r\n\r\n").encode())
    head = b""
    while b"\r\n\r\n" not in head:
        head += s.recv(1)
    assert b" 101 " in head.split(b"\r\n")[0], head
    payload = json.dumps({"id": 1, "op": "subscribe"}).encode()
    mask = os.urandom(4)
    s.sendall(bytes([0x81, 0x80 | len(payload)]) + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))
    return s


async def rtf_samples(c, n):
    out = []
    for _ in range(n):
        await asyncio.sleep(0.55)
        out.append((await c.ok("get_state"))["rtf"])
    return out


async def stalled_client_does_not_slow_the_sim():
    with Daemon(config={"frame_rate_hz": 120, "limits": {"slow_viewer_frames": 60,
                                                             "socket_send_buffer": 8192}}) as d:
        c = await Client.connect(d.url(role="viewer"))
        await c.ok("subscribe")
        await asyncio.sleep(1.0)
        before = await rtf_samples(c, 5)
        stalled = stalled_viewer(d.port, TOKENS["viewer"])
        during = await rtf_samples(c, 6)
        await c.wait_for(lambda: d.metric("partus_viewers_dropped_total") >= 1, 60, "the stalled viewer to be dropped")
        after = await rtf_samples(c, 3)
        # medians: one window where another process took the CPU should not decide the outcome
        ratio = statistics.median(during + after) / statistics.median(before)
        assert abs(ratio - 1) <= 0.05, (before, during, after)
        assert d.metric("partus_frames_dropped_total") >= 60
        # the healthy viewer kept receiving frames all along
        n = len(c.frames)
        await c.wait_frames(10)
        assert len(c.frames) >= n + 10
        stalled.close()
        await c.close()
        await still_answers(d)


run_cases("server_stream", [late_joiner_gets_scene_then_keyframe, reconnect_continues_the_session,
                            frames_encoded_once_and_shared, fields_and_rate, held_frames_never_follow_newer_ones,
                            a_held_frame_stays_with_its_session,
                            stalled_client_does_not_slow_the_sim])
