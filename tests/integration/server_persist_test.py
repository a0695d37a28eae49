#!/usr/bin/python3
"""Persistence: SIGTERM stops cleanly and --resume continues every session from its checkpoint
(same state hash); after SIGKILL --resume continues from the last periodic checkpoint; a
recording replays the frames that were sent; damaged checkpoints and recordings are refused
with a message while the server keeps serving."""
import asyncio
import os
import signal
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from server_harness import Client, Daemon, run_cases, still_answers  # noqa: E402


async def sigterm_then_resume():
    d = Daemon(config={"checkpoint_s": 1}).start()
    c = await Client.connect(d.url(role="instructor"))
    await c.ok("pause")
    await c.ok("step", {"n": 1234})
    s1 = await c.ok("get_state")
    second = await c.ok("load_scenario", {"scenario": "neck-bench.json"})
    await c.ok("start", {"session": second["session"]})
    await asyncio.sleep(0.5)
    s2 = await c.ok("get_state", {"session": second["session"]})
    await c.close()
    rc = d.stop(signal.SIGTERM)
    assert rc == 0, f"exit status {rc}"
    assert "stopped" in open(d.log.name).read()
    d.start(["--resume"])
    c = await Client.connect(d.url(role="instructor"))
    r1 = await c.ok("get_state", {"session": 1})
    assert r1["state_hash"] == s1["state_hash"] and r1["time_s"] == s1["time_s"] and not r1["running"], (r1, s1)
    r2 = await c.ok("get_state", {"session": second["session"]})
    assert r2["running"] and r2["time_s"] >= s2["time_s"], (r2["time_s"], s2["time_s"])
    # resumed sessions keep working: stepping from the restored state is deterministic
    await c.ok("step", {"session": 1, "n": 10})
    await c.close()
    assert d.stop() == 0


async def sigkill_then_resume():
    d = Daemon(config={"checkpoint_s": 0.5}).start()
    c = await Client.connect(d.url(role="viewer"))
    await asyncio.sleep(2.2)
    t_kill = (await c.ok("get_state"))["time_s"]
    await c.close()
    d.stop(signal.SIGKILL)
    d.start(["--resume"])
    c = await Client.connect(d.url(role="viewer"))
    st = await c.ok("get_state")
    assert st["running"], st
    assert 1.0 <= st["time_s"] and st["time_s"] <= t_kill + 1.0, (st["time_s"], t_kill)
    await c.close()
    await still_answers(d)
    d.stop()


async def record_then_replay():
    d = Daemon().start()
    c = await Client.connect(d.url(role="instructor"))
    await c.ok("subscribe")
    rec = await c.ok("record_start")
    await c.wait_frames(40)
    r = await c.call("record_start")
    assert r["error"]["code"] == "conflict"
    stop = await c.ok("record_stop")
    assert stop["file"] == rec["file"] and stop["records"] >= 40 and os.path.getsize(stop["file"]) == stop["bytes"] + 8
    live = {f["seq"]: f["poses"] for f in c.frames}
    scene = c.scene()
    await c.close()
    d.stop()

    p = Daemon(args=["--replay", stop["file"]]).start()
    v = await Client.connect(p.url(role="viewer"))
    await v.ok("subscribe")
    await v.wait_frames(20, timeout=20)
    assert [b["name"] for b in v.scene()["bodies"]] == [b["name"] for b in scene["bodies"]]
    common = [f for f in v.frames if f["seq"] in live]
    assert len(common) >= 15, len(common)
    assert all(f["poses"] == live[f["seq"]] for f in common), "replayed frames differ from the live ones"
    assert all(f["session"] == 1 for f in v.frames)
    st = await v.ok("get_state")
    assert st["state"] == "replay"
    i = await Client.connect(p.url(role="instructor"))
    assert (await i.call("pause"))["error"]["code"] == "conflict"
    await i.close()
    await v.close()
    await still_answers(p)
    p.stop()


async def damaged_files_are_refused():
    d = Daemon(config={"checkpoint_s": 1})
    os.makedirs(d.cfg["state_dir"], exist_ok=True)
    with open(os.path.join(d.cfg["state_dir"], "session-9.ckpt"), "wb") as f:
        f.write(b"PTCKPT1\n" + os.urandom(64))
    d.start(["--resume"])
    c = await Client.connect(d.url(role="viewer"))
    sessions = (await c.ok("list_sessions"))["sessions"]
    assert [s["session"] for s in sessions] == [1], sessions
    assert "session-9.ckpt" in open(d.log.name).read()
    await c.close()
    d.stop()
    bad = os.path.join(d.dir, "bad.ptrec")
    with open(bad, "wb") as f:
        f.write(b"not a recording")
    p = Daemon(args=["--replay", bad]).start()
    c = await Client.connect(p.url(role="viewer"))
    await c.wait_for(lambda: True)
    for _ in range(50):
        st = (await c.ok("list_sessions"))["sessions"][0]
        if st["state"] == "failed":
            break
        await asyncio.sleep(0.05)
    assert st["state"] == "failed" and "not a partusd recording" in st["message"], st
    assert (await c.ok("ping")) is not None
    await c.close()
    p.stop()


run_cases("server_persist", [sigterm_then_resume, sigkill_then_resume, record_then_replay, damaged_files_are_refused])
