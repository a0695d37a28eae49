#!/usr/bin/python3
"""partusctl against a real partusd on a loopback port: every answer is checked against an
independent client (python3-websockets, with the harness's own frame decoder) talking to the
same daemon. Runs the normal build and, for the JSON-lines and error cases, the ASan+UBSan one."""
import asyncio
import json
import math
import os
import socket
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from server_harness import BUILD, TOKENS, Client, Daemon, run_cases  # noqa: E402

CTL = os.environ.get("PARTUSCTL", os.path.join(BUILD, "partusctl"))
CTL_ASAN = os.path.join(BUILD, "asan", "partusctl")
K_FLEX = "neck.k_flexion_nm_per_deg"


async def ctl(d, *args, role="script", stdin=None, binary=CTL, env=None, token=True):
    """Runs partusctl; returns (exit status, stdout, stderr)."""
    cmd = [binary, "--url", f"ws://127.0.0.1:{d.port}/"] if d else [binary]
    if token and role:
        cmd += ["--token", TOKENS[role]]
    e = dict(os.environ, PARTUS_TOKEN="", PARTUS_URL="")
    e.update(env or {})
    p = await asyncio.create_subprocess_exec(*cmd, *args, stdin=asyncio.subprocess.PIPE,
                                             stdout=asyncio.subprocess.PIPE, stderr=asyncio.subprocess.PIPE, env=e)
    out, err = await asyncio.wait_for(p.communicate(stdin.encode() if stdin else None), 60)
    if "AddressSanitizer" in err.decode() or "runtime error" in err.decode():
        raise AssertionError(f"sanitizer report from {args}: {err.decode()[-2000:]}")
    return p.returncode, out.decode(), err.decode()


async def usage_errors():
    rc, out, err = await ctl(None, "--help", role=None)
    assert rc == 0 and "exit status" in out and "--jsonl" in out, out
    for args, words in ((["frobnicate"], "unknown command"), (["set", K_FLEX, "stiff"], "must be a number"),
                        (["get"], "get needs"), (["--timeout", "x", "ping"], "--timeout"), ([], "no command"),
                        (["watch", "cats"], "watch needs"), (["call", "fly"], "not a partus.v1 op"),
                        (["force", "head", "1,2"], "three numbers")):
        rc, out, err = await ctl(None, *args, role=None)
        assert rc == 2 and words in err and not out, (args, rc, err)


async def connection_errors():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()  # nothing listens there now
    rc, out, err = await ctl(None, "--url", f"ws://127.0.0.1:{port}/", "ping", role=None)
    assert rc == 3 and "cannot connect" in err, (rc, err)
    with Daemon() as d:
        rc, _, err = await ctl(None, "--url", f"ws://127.0.0.1:{d.port}/?token=not-a-known-token", "ping", role=None)
        assert rc == 3 and "refused the WebSocket upgrade" in err, (rc, err)


async def load_set_get():
    with Daemon() as d:
        c = await Client.connect(d.url(role="script"))
        rc, out, err = await ctl(d, "load", "neck-bench")
        assert rc == 0 and "session: 2" in out, (rc, out, err)
        listed = await c.ok("list_sessions")
        assert [s["session"] for s in listed["sessions"]] == [1, 2], listed
        rc, out, _ = await ctl(d, "--json", "--session", "2", "get", "state")
        mine = json.loads(out)
        theirs = await c.ok("get_state", {"session": 2})
        assert rc == 0 and mine["state_hash"] == theirs["state_hash"] and mine["time_s"] == 0, (mine, theirs)
        rc, out, err = await ctl(d, "set", K_FLEX, "0.02")
        assert rc == 0, err
        params = {p["path"]: p for p in (await c.ok("get_params"))["params"]}
        assert params[K_FLEX]["value"] == 0.02, params[K_FLEX]
        rc, out, _ = await ctl(d, "--json", "get", K_FLEX)
        assert rc == 0 and json.loads(out) == params[K_FLEX], out
        rc, out, _ = await ctl(d, "get", "params")
        assert rc == 0 and len(out.splitlines()) == len(params) and K_FLEX in out
        rc, out, _ = await ctl(d, "scenarios")
        listed = sorted(n for n in os.listdir(d.cfg["scenario_dir"]) if n.endswith(".json") and not n.startswith("."))
        assert rc == 0 and out.split() == listed and "neck-bench.json" in listed, out
        await c.close()


async def range_error_keeps_state():
    for binary in (CTL, CTL_ASAN):
        with Daemon() as d:
            c = await Client.connect(d.url(role="script"))
            await c.ok("pause")
            before = await c.ok("get_state")
            k_before = next(p for p in (await c.ok("get_params"))["params"] if p["path"] == K_FLEX)["value"]
            rc, out, err = await ctl(d, "set", K_FLEX, "1e9", binary=binary)
            # the server's own range message, in its words, after partusctl's plain words
            assert rc == 1 and not out, (rc, out)
            assert "outside its allowed range (out_of_range)" in err and "outside the allowed range 0 to 10000" in err, err
            rc, _, err = await ctl(d, "set", "neck.no_such", "1", binary=binary)
            assert rc == 1 and "(not_found)" in err, err
            rc, _, err = await ctl(d, "--session", "7", "pause", binary=binary)
            assert rc == 1 and "no session 7" in err, err
            after = await c.ok("get_state")
            k_after = next(p for p in (await c.ok("get_params"))["params"] if p["path"] == K_FLEX)["value"]
            assert after["state_hash"] == before["state_hash"] and k_after == k_before
            await c.close()


async def roles():
    with Daemon() as d:
        c = await Client.connect(d.url(role="script"))
        await c.ok("pause")
        before = await c.ok("get_state")
        for cmd in (["pause"], ["resume"], ["set", K_FLEX, "0.03"], ["load", "neck-bench"], ["record", "start"]):
            rc, out, err = await ctl(d, *cmd, role="viewer")
            assert rc == 4 and "(forbidden)" in err and "role viewer may not call" in err, (cmd, rc, err)
        rc, out, _ = await ctl(d, "get", "state", role="viewer")
        assert rc == 0 and "paused" in out, out
        rc, _, err = await ctl(d, "ping", role=None, token=False)
        assert rc == 4 and "(unauthorized)" in err, err
        rc, _, err = await ctl(d, "--token", "wrong-token-0000", "ping", role=None)
        assert rc == 4 and "unknown token" in err, err
        # the token may come from the environment or a file instead of the command line
        rc, _, _ = await ctl(d, "pause", role=None, env={"PARTUS_TOKEN": TOKENS["instructor"]})
        assert rc == 1, "instructor could not reach pause"  # conflict: already paused
        path = os.path.join(d.dir, "token")
        with open(path, "w") as f:
            f.write(TOKENS["script"] + "\n")
        rc, out, _ = await ctl(d, "--token-file", path, "step", "3", role=None)
        assert rc == 0 and "steps: 3" in out, out
        after = await c.ok("get_state")
        assert after["nstep"] == before["nstep"] + 3 and (await c.ok("list_sessions"))["sessions"][0]["session"] == 1
        await c.close()


JSONL = """\
# a comment, then a blank line: neither is answered

{"op": "pause"}
{"id": "mine", "op": "get_state"}
step 25
get neck.k_axial_nm_per_deg
set neck.k_axial_nm_per_deg -5
{"op": "fly"}
not-a-command
{"op": "step", "args": {"n": 1
call step '{"n": 5}'
{"id": "after", "op": "get_state"}
"""


async def jsonl_mode():
    for binary in (CTL, CTL_ASAN):
        with Daemon() as d:
            c = await Client.connect(d.url(role="script"))
            rc, out, err = await ctl(d, "--jsonl", stdin=JSONL, binary=binary)
            lines = [json.loads(line) for line in out.splitlines()]
            assert rc == 1 and len(lines) == 10, (rc, out, err)
            by_id = {r["id"]: r for r in lines}
            assert [r["ok"] for r in lines] == [True, True, True, True, False, False, False, False, True, True], lines
            assert by_id["mine"]["result"]["running"] is False
            assert by_id[5]["result"]["steps"] == 25
            assert by_id[6]["result"]["path"] == "neck.k_axial_nm_per_deg"
            assert by_id[7]["error"]["code"] == "out_of_range" and "0 to 10000" in by_id[7]["error"]["message"]
            assert by_id[8]["error"]["code"] == "unknown_op"
            assert by_id[9]["error"]["code"] == "bad_request" and "unknown command" in by_id[9]["error"]["message"]
            assert by_id[10]["error"]["code"] == "bad_json"
            assert by_id["after"]["result"]["nstep"] == by_id["mine"]["result"]["nstep"] + 30
            theirs = await c.ok("get_state")
            assert theirs["state_hash"] == by_id["after"]["result"]["state_hash"]
            # all good: exit 0; events on request
            rc, out, _ = await ctl(d, "--jsonl", "--events", stdin='{"op":"subscribe","args":{"fields":["metrics"]}}\n'
                                   'resume\npause\n', binary=binary)
            kinds = [("event:" + o["event"]) if "event" in o else "reply" for o in map(json.loads, out.splitlines())]
            assert rc == 0 and kinds.count("reply") == 3 and "event:scene" in kinds, kinds
            await c.close()


async def rate_limit_is_retried():
    with Daemon(config={"limits": {"commands_per_s": 20, "commands_burst": 5}}) as d:
        rc, out, err = await ctl(d, "--jsonl", stdin="ping\n" * 40)
        replies = [json.loads(line) for line in out.splitlines()]
        assert rc == 0 and len(replies) == 40 and all(r["ok"] for r in replies), (rc, err, replies[-1:])
        assert [r["id"] for r in replies] == list(range(1, 41))
        # the server did refuse some: partusctl waited and sent them again
        assert d.metric('partus_commands_total{result="rate_limited"}') > 0


async def watch_events():
    for binary in (CTL, CTL_ASAN):
        with Daemon() as d:
            c = await Client.connect(d.url(role="script"))
            p = asyncio.create_task(ctl(d, "--json", "watch", "events", "--count", "3", "--for", "30", binary=binary))
            await c.wait_for(lambda: d.metric("partus_session_viewers") >= 1, 15, "the watcher to subscribe")
            await c.ok("pause")
            await c.ok("reset")
            rc, out, _ = await p
            events = [json.loads(line) for line in out.splitlines()]
            assert rc == 0 and [e["event"] for e in events] == ["scene", "state", "state"], events
            assert [e["data"]["change"] for e in events[1:]] == ["pause", "reset"]
            assert events[0]["data"]["metrics"][0] == "neck_flexion_rad"
            # a stream ends cleanly at --for, and on the session's end
            rc, out, _ = await ctl(d, "metrics", "--follow", "--for", "0.5", binary=binary)
            assert rc == 0 and out.splitlines()[0].startswith("neck_flexion_rad,"), out
            await c.ok("load_scenario", {"scenario": "neck-bench.json"})
            p = asyncio.create_task(ctl(d, "--session", "2", "watch", "frames", "--for", "30", binary=binary))
            await c.wait_for(lambda: d.metric("partus_session_viewers") >= 1, 15, "the watcher to subscribe")
            await c.ok("close_session", {"session": 2})
            rc, out, err = await p
            assert rc == 0 and "the session was closed" in err, (rc, out, err)
            await c.close()


async def metrics_and_frames():
    with Daemon() as d:
        c = await Client.connect(d.url(role="script"))
        await c.ok("pause")
        await c.ok("step", {"n": 500})
        theirs = {k: v for k, v in (await c.ok("get_metrics")).items() if isinstance(v, (int, float))}
        rc, out, _ = await ctl(d, "metrics", "--csv")
        head, row = out.splitlines()
        mine = dict(zip(head.split(","), map(float, row.split(","))))
        assert rc == 0 and set(mine) == set(theirs), (mine, theirs)
        for k, v in theirs.items():
            if k not in ("rtf", "step_time_s"):
                assert math.isclose(mine[k], v, rel_tol=1e-8, abs_tol=1e-12), (k, mine[k], v)
        # frames: partusctl decodes with libpartus-proto, the harness with its own decoder; both
        # watch the running session and compare the frames they both received
        await c.ok("resume")
        await c.ok("subscribe", {"fields": ["poses", "metrics"]})
        await c.wait_frames(1)
        rc, out, _ = await ctl(d, "--json", "watch", "frames", "--count", "5")
        rc2, csv_out, _ = await ctl(d, "metrics", "--follow", "--csv", "--count", "5")
        await c.ok("pause")
        ref = {f["seq"]: f for f in c.frames}
        mine = [json.loads(line) for line in out.splitlines()]
        common = [f for f in mine if f["seq"] in ref]
        assert rc == rc2 == 0 and len(mine) == 5 and len(common) >= 3, (len(mine), len(common))
        for f in common:
            r = ref[f["seq"]]
            assert f["t"] == r["time"] and f["poses"] == [list(map(float, p)) for p in r["poses"]], (f, r)
        rows = csv_out.splitlines()
        assert rows[0].split(",") == c.scene()["metrics"] and len(rows) == 6, rows
        # printed with 9 digits, which is exact for a float32
        f32 = [tuple(struct.unpack("<f", struct.pack("<f", float(v)))[0] for v in r.split(",")) for r in rows[1:]]
        known = {tuple(f["metrics"]) for f in c.frames}
        assert sum(row in known for row in f32) >= 3, (f32, list(known)[:3])
        await c.close()


async def session_ops():
    with Daemon() as d:
        c = await Client.connect(d.url(role="script"))
        await c.ok("pause")
        rc, out, _ = await ctl(d, "--json", "snapshot")
        snap = json.loads(out)
        rc2, _, _ = await ctl(d, "force", "head", "0,0,2", "--at", "0,0.05,0", "--duration", "0.05")
        rc3, _, _ = await ctl(d, "step", "100")
        moved = await c.ok("get_state")
        assert rc == rc2 == rc3 == 0 and moved["state_hash"] != snap["state_hash"]
        assert any(abs(v) > 1e-6 for v in moved["bodies"][1]["vel_m_s"]), moved["bodies"][1]
        rc, out, _ = await ctl(d, "--json", "restore", str(snap["snapshot"]))
        assert rc == 0 and json.loads(out)["state_hash"] == snap["state_hash"]
        assert (await c.ok("get_state"))["state_hash"] == snap["state_hash"]
        rc, out, _ = await ctl(d, "--json", "record", "start")
        path = json.loads(out)["file"]
        await ctl(d, "step", "10")
        rc2, out, _ = await ctl(d, "--json", "record", "stop")
        stopped = json.loads(out)
        assert rc == rc2 == 0 and os.path.getsize(path) >= stopped["bytes"] > 0 and stopped["records"] >= 1, stopped
        rc, _, err = await ctl(d, "record", "stop")
        assert rc == 1 and "(conflict)" in err and "not recording" in err, err
        rc, _, _ = await ctl(d, "load", "neck-bench")
        rc2, out, _ = await ctl(d, "close", "2")
        assert rc == rc2 == 0 and [s["session"] for s in (await c.ok("list_sessions"))["sessions"]] == [1]
        await c.close()


if __name__ == "__main__":
    run_cases("ctl_cli", [usage_errors, connection_errors, load_set_get, range_error_keeps_state, roles,
                          jsonl_mode, rate_limit_is_retried, watch_events, metrics_and_frames, session_ops])
