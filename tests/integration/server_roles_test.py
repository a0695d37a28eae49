#!/usr/bin/python3
"""Roles and tokens: every op is tried with every role; a viewer can never change anything
(state hash, run state, sessions, recordings unchanged) and gets "forbidden" for every op the
role table does not grant. Tokens are checked at the handshake and in the first message."""
import asyncio
import os
import sys

import websockets

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from server_harness import TOKENS, Client, Daemon, run_cases, still_answers  # noqa: E402

# Arguments that would succeed for a role that may call the op.
ARGS = {
    "hello": {}, "ping": {}, "list_scenarios": {}, "list_sessions": {}, "get_state": {}, "get_params": {},
    "get_metrics": {}, "subscribe": {"rate_hz": 1},
    "load_scenario": {"scenario": "neck-bench.json", "session": 1},
    "start": {}, "pause": {}, "resume": {}, "step": {"n": 3}, "reset": {},
    "set_param": {"path": "neck.k_flexion_nm_per_deg", "value": 0.02},
    "apply_force": {"body": "head", "point": [0, 0.15, 0], "force": [1, 0, 0], "duration": 0.5},
    "snapshot": {}, "restore": {"snapshot": 0}, "record_start": {}, "record_stop": {},
    "assessment_record": {"position": "role test"}, "close_session": {"session": 99},
    "set_view": {"position_m": [0.8, 0.1, 0], "target_m": [0, 0.1, 0], "up": [0, 1, 0], "fov_deg": 35},
}
CONTROL = {"load_scenario", "close_session", "start", "pause", "resume", "step", "reset", "set_param",
           "apply_force", "snapshot", "restore", "record_start", "record_stop", "assessment_record", "set_view"}
ALLOWED = {
    "viewer": set(ARGS) - CONTROL,
    "instructor": set(ARGS),
    "script": set(ARGS) - {"set_view"},
    "bridge": (set(ARGS) - CONTROL) | {"apply_force"},
}


async def every_op_every_role():
    with Daemon(config={"limits": {"commands_per_s": 10000, "commands_burst": 10000}}) as d:
        admin = await Client.connect(d.url(role="instructor"))
        await admin.ok("pause")
        for role in ("viewer", "bridge", "instructor", "script"):
            c = await Client.connect(d.url(role=role))
            hello = await c.ok("hello")
            assert hello["role"] == role and set(hello["ops"]) == ALLOWED[role], (role, hello["ops"])
            for op, args in ARGS.items():
                before = await admin.ok("get_state")
                sessions = await admin.ok("list_sessions")
                r = await c.call(op, dict(args))
                if op in ALLOWED[role]:
                    assert r["ok"] or r["error"]["code"] not in ("forbidden", "unauthorized"), (role, op, r)
                else:
                    assert not r["ok"] and r["error"]["code"] == "forbidden", (role, op, r)
                    after = await admin.ok("get_state")
                    assert after["state_hash"] == before["state_hash"] and after["time_s"] == before["time_s"]
                    assert after["running"] == before["running"]
                    now = (await admin.ok("list_sessions"))["sessions"]
                    assert [(x["session"], x["scenario"], x["recording"]) for x in now] == \
                        [(x["session"], x["scenario"], x["recording"]) for x in sessions["sessions"]], (role, op)
                # put the session back in a known state for the next op
                st = await admin.ok("get_state")
                if st["running"]:
                    await admin.ok("pause")
                if (await admin.ok("list_sessions"))["sessions"][0]["recording"]:
                    await admin.ok("record_stop")
            await c.close()
        await admin.close()
        await still_answers(d)


async def viewer_changes_nothing_while_running():
    with Daemon() as d:
        v = await Client.connect(d.url(role="viewer"))
        admin = await Client.connect(d.url(role="instructor"))
        await admin.ok("pause")
        ref = await admin.ok("get_state")
        for op in sorted(CONTROL):
            for _ in range(3):
                r = await v.call(op, dict(ARGS[op]))
                assert r["error"]["code"] == "forbidden", (op, r)
        now = await admin.ok("get_state")
        assert now["state_hash"] == ref["state_hash"] and not now["running"]
        assert len((await admin.ok("list_sessions"))["sessions"]) == 1
        assert not os.path.exists(d.cfg["record_dir"]) or os.listdir(d.cfg["record_dir"]) == []
        await v.close()
        await admin.close()


async def tokens_at_handshake_and_first_message():
    with Daemon() as d:
        # a wrong token in the URL is refused at the handshake
        try:
            await Client.connect(d.url(token="not-a-valid-token"))
            raise AssertionError("bad URL token accepted")
        except websockets.InvalidHandshake:
            pass
        # no token: only hello is allowed, with a valid token
        c = await Client.connect(d.url())
        r = await c.call("get_state")
        assert r["error"]["code"] == "unauthorized", r
        await c.wait_for(lambda: c.closed, 5, "close after an unauthorized request")
        assert c.closed.code == 1008, c.closed
        c = await Client.connect(d.url())
        r = await c.call("hello", {"token": "wrong-token-xyz"})
        assert r["error"]["code"] == "unauthorized"
        await c.wait_for(lambda: c.closed, 5, "close after a bad token")
        c = await Client.connect(d.url())
        r = await c.ok("hello", {"token": TOKENS["instructor"]})
        assert r["role"] == "instructor"
        await c.ok("pause")
        await c.close()
        # the subprotocol is required
        ws = await websockets.connect(d.url(role="viewer"), open_timeout=5)
        try:
            await asyncio.wait_for(ws.recv(), 5)
            raise AssertionError("a connection without the partus.v1 subprotocol was served")
        except (websockets.ConnectionClosed, asyncio.TimeoutError):
            pass
        await still_answers(d)


async def anonymous_viewers_when_configured():
    with Daemon(config={"anonymous_role": "viewer"}) as d:
        c = await Client.connect(d.url())
        assert (await c.ok("hello"))["role"] == "viewer"
        assert (await c.call("pause"))["error"]["code"] == "forbidden"
        await c.close()


run_cases("server_roles", [every_op_every_role, viewer_changes_nothing_while_running,
                           tokens_at_handshake_and_first_message, anonymous_viewers_when_configured])
