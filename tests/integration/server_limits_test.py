#!/usr/bin/python3
"""Malformed and abusive input: bad JSON, bad envelopes, binary from a client, oversized
messages (close 1009), command floods (rate_limited), too many connections. Each violation gets
an error reply or a close code, leaves the simulation untouched, and every case ends by checking
that the server still answers."""
import asyncio
import json
import os
import sys

import websockets

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from server_harness import Client, Daemon, run_cases, still_answers  # noqa: E402


async def paused_hash(admin):
    return (await admin.ok("get_state"))["state_hash"]


async def malformed_json_and_envelopes():
    with Daemon() as d:
        admin = await Client.connect(d.url(role="instructor"))
        await admin.ok("pause")
        ref = await paused_hash(admin)
        c = await Client.connect(d.url(role="instructor"))
        cases = [("{", "bad_json"), ("", "bad_json"), ("nul\x00", "bad_json"), ("[1,2,3]", "bad_request"),
                 ('{"op":"pause"}', "bad_request"), ('{"id":1}', "bad_request"),
                 ('{"id":1,"op":"explode"}', "unknown_op"), ('{"id":1,"op":"step","args":[1]}', "bad_request"),
                 ('{"id":1,"op":"step","args":{"n":"many"}}', "bad_args"),
                 ('{"id":1,"op":"step","args":{"n":0}}', "out_of_range"),
                 ('{"id":1,"op":"step","args":{"n":1,"m":2}}', "bad_args"),
                 ('{"id":1,"op":"pause","pause":1}', "bad_request"),
                 ('{"id":1,"id":2,"op":"pause"}', "bad_json"),
                 ('{"id":1,"op":"get_state","args":{"a":' + "[" * 40 + "]" * 40 + "}}", "bad_json"),
                 ('{"id":1,"op":"get_state","args":{"session":77}}', "not_found"),
                 ('{"id":1,"op":"load_scenario","args":{"scenario":"../../etc/passwd"}}', "bad_args"),
                 ('{"id":1,"op":"load_scenario","args":{"scenario":"missing.json"}}', "not_found")]
        for i, (text, code) in enumerate(cases):
            rid = f"m{i}"
            c.replies.clear()
            await c.send_raw(text)
            await c.wait_for(lambda: c.replies, 5, f"reply to {text!r}")
            (got_id, reply), = c.replies.items()
            assert not reply["ok"] and reply["error"]["code"] == code, (text, reply)
            assert reply["error"]["message"], text
            del rid, got_id
        c.replies.clear()
        await c.send_raw(b"\x01\x00\x01\x00binary")
        await c.wait_for(lambda: c.replies, 5, "reply to binary")
        assert list(c.replies.values())[0]["error"]["code"] == "bad_request"
        assert await paused_hash(admin) == ref, "malformed input changed the simulation"
        assert (await c.ok("ping")) is not None, "the connection stopped answering"
        await c.close()
        await admin.close()
        await still_answers(d)


async def oversized_message_closes_1009():
    with Daemon(config={"limits": {"max_message_bytes": 4096}}) as d:
        admin = await Client.connect(d.url(role="instructor"))
        await admin.ok("pause")
        ref = await paused_hash(admin)
        c = await Client.connect(d.url(role="instructor"))
        big = json.dumps({"id": 1, "op": "step", "args": {"n": 1, "pad": "x" * 10000}})
        await c.send_raw(big)
        await c.wait_for(lambda: c.closed, 5, "close")
        assert c.closed.code == 1009, c.closed
        # fragmented: the cap applies to the reassembled message
        c = await Client.connect(d.url(role="instructor"))
        await c.ws.send(iter(['{"id":1,"op":"step","args":{"pad":"', "y" * 3000, "y" * 3000, '"}}']))
        await c.wait_for(lambda: c.closed, 5, "close")
        assert c.closed.code == 1009, c.closed
        # just under the cap is fine, and fragments are reassembled
        c = await Client.connect(d.url(role="instructor"))
        await c.ws.send(iter(['{"id":"f","op":"get_state",', '"args":{"session":1}}']))
        r = await c.wait_reply("f")
        assert r["ok"], r
        assert await paused_hash(admin) == ref
        await c.close()
        await admin.close()
        await still_answers(d)


async def command_flood_is_rate_limited():
    with Daemon(config={"limits": {"commands_per_s": 20, "commands_burst": 20}}) as d:
        admin = await Client.connect(d.url(role="instructor"))
        await admin.ok("pause")
        ref = await admin.ok("get_state")
        c = await Client.connect(d.url(role="instructor"))
        for i in range(80):
            await c.ws.send(json.dumps({"id": i, "op": "step", "args": {"n": 1}}))
        await c.wait_for(lambda: len(c.replies) == 80, 10, "80 replies")
        limited = [r for r in c.replies.values() if not r["ok"] and r["error"]["code"] == "rate_limited"]
        done = [r for r in c.replies.values() if r["ok"]]
        assert len(limited) >= 50 and len(done) >= 20 and len(done) + len(limited) == 80, (len(done), len(limited))
        # exactly the accepted steps happened
        st = await admin.ok("get_state")
        assert st["nstep"] == ref["nstep"] + len(done), (st["nstep"], ref["nstep"], len(done))
        await asyncio.sleep(1.2)
        assert (await c.ok("ping")) is not None, "the bucket never refilled"
        assert d.metric('partus_commands_total{result="rate_limited"}') >= 50
        await c.close()
        await admin.close()
        await still_answers(d)


async def connection_limit():
    with Daemon(config={"limits": {"max_connections": 3}}) as d:
        cs = [await Client.connect(d.url(role="viewer")) for _ in range(3)]
        try:
            await Client.connect(d.url(role="viewer"))
            raise AssertionError("a fourth connection was accepted")
        except websockets.InvalidHandshake:
            pass
        assert d.metric("partus_connections_rejected_total") >= 1
        await cs[0].close()
        await cs[1].wait_for(lambda: d.metric("partus_viewers") == 2, 5, "the slot to free")
        await still_answers(d)
        for c in cs[1:]:
            await c.close()


async def bad_config_is_refused():
    """The message names the file, then the key with its section, then what is wrong."""
    for cfg, word in (({"port": "eighty"}, '"port" must be an integer'),
                      ({"tokens": [{"token": "short", "role": "viewer"}]}, "tokens[0]"),
                      ({"limits": {"max_connections": 0}}, '"limits.max_connections" must be'),
                      ({"limits": {"commands_per_s": "fast"}}, '"limits.commands_per_s" must be a number'),
                      ({"limits": {"foo": 1}}, "limits.foo: unknown key"), ({"limits": 5}, '"limits" must be an object'),
                      ({"colour": 1}, "colour: unknown key")):
        d = Daemon(config=cfg)
        try:
            d.start()
            raise AssertionError(f"config {cfg} accepted")
        except RuntimeError:
            pass
        rc = d.proc.wait(10)
        log = open(d.log.name).read()
        assert rc == 2 and word in log and d.config_path in log, (rc, log)
        assert log.index(d.config_path) < log.index(word) and "unknown argument" not in log, log


run_cases("server_limits", [malformed_json_and_envelopes, oversized_message_closes_1009,
                            command_flood_is_rate_limited, connection_limit, bad_config_is_refused])
