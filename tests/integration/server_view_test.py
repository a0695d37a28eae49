#!/usr/bin/python3
"""The instructor's camera (set_view) against a real partusd: the view an instructor sets reaches
every subscriber as a "view" event with the same numbers, a late joiner gets the latest view after
its scene and keyframe, other roles are refused, malformed views get errors naming the argument,
none of the refusals changes the stored view or stops the server, and recordings replay the views."""
import json
import os
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from server_harness import Client, Daemon, run_cases, still_answers  # noqa: E402

# Numbers that need all 17 digits to survive the trip through JSON.
VIEW_A = {"position_m": [0.1234567890123456, -0.31415926535897931, 0.8414709848078965],
          "target_m": [0.0, 0.13600000000000001, -0.012345678901234568],
          "up": [0.0, 0.99999999999999989, 1.4901161193847656e-08], "fov_deg": 35.000000000000007}
VIEW_B = {"position_m": [0.84, 0.11, 0.02], "target_m": [0.01, 0.12, 0.0], "up": [0, 0, 1], "fov_deg": 50}


def records(path):
    """(kind, bytes) of each record of a session recording (SPEC section 8)."""
    with open(path, "rb") as f:
        blob = f.read()
    assert blob[:8] == b"PTREC1\n\0", blob[:8]
    at, out = 8, []
    while at < len(blob):
        kind, length, _ = struct.unpack_from("<B3xId", blob, at)
        out.append((kind, blob[at + 16: at + 16 + length]))
        at += 16 + length
    return out


def views(client):
    return [e[1] for e in client.events if e[0] == "event" and e[1]["event"] == "view"]


async def subscriber(d, role="viewer"):
    c = await Client.connect(d.url(role=role))
    await c.ok("subscribe")
    await c.wait_frames(1)
    return c


async def late_view(d):
    """What a viewer joining now is given: its first view event, which follows scene and keyframe."""
    c = await Client.connect(d.url(role="viewer"))
    await c.ok("subscribe")
    await c.wait_for(lambda: views(c), 10, "the view a late joiner gets")
    kinds = [e[0] if e[0] == "frame" else e[1]["event"] for e in c.events]
    await c.close()
    assert kinds.index("scene") < kinds.index("frame") < kinds.index("view"), kinds
    return views(c)[0]


async def view_reaches_every_subscriber():
    with Daemon() as d:
        a, b = await subscriber(d), await subscriber(d)
        inst = await subscriber(d, "instructor")
        r = await inst.ok("set_view", VIEW_A)
        assert r == VIEW_A, r
        for c in (a, b, inst):
            await c.wait_for(lambda: views(c), 10, "the view event")
            (ev,) = views(c)
            assert ev["session"] == 1 and ev["data"] == VIEW_A, ev
        for c in (a, b, inst):
            await c.close()
        await still_answers(d)


async def late_joiner_gets_the_latest_view():
    with Daemon() as d:
        # before any set_view a joiner gets no view: scene, keyframe and frames only
        early = await subscriber(d)
        inst = await Client.connect(d.url(role="instructor"))
        await inst.ok("ping")
        await early.wait_frames(3)
        assert views(early) == [], views(early)
        await inst.ok("set_view", VIEW_A)
        await inst.ok("set_view", VIEW_B)
        await early.wait_for(lambda: len(views(early)) == 2, 10, "both views")
        assert [v["data"] for v in views(early)] == [VIEW_A, VIEW_B]
        assert (await late_view(d))["data"] == VIEW_B
        await early.close()
        await inst.close()


async def other_roles_are_refused():
    with Daemon() as d:
        watcher = await subscriber(d)
        inst = await Client.connect(d.url(role="instructor"))
        await inst.ok("set_view", VIEW_A)
        await watcher.wait_for(lambda: views(watcher), 10, "the first view")
        for role in ("viewer", "script", "bridge"):
            c = await Client.connect(d.url(role=role))
            r = await c.call("set_view", VIEW_B)
            assert not r["ok"] and r["error"]["code"] == "forbidden", (role, r)
            assert role in r["error"]["message"] and "set_view" in r["error"]["message"], r
            await c.close()
        assert (await late_view(d))["data"] == VIEW_A, "a refused set_view changed the stored view"
        # a later valid view is the next one subscribers see: nothing was pushed in between
        third = dict(VIEW_B, fov_deg=20)
        await inst.ok("set_view", third)
        await watcher.wait_for(lambda: len(views(watcher)) == 2, 10, "the second view")
        assert [v["data"] for v in views(watcher)] == [VIEW_A, third]
        await watcher.close()
        await inst.close()
        await still_answers(d)


def without(key):
    return {k: v for k, v in VIEW_B.items() if k != key}


# (arguments, error code, text the message must contain)
BAD = [
    (without("position_m"), "bad_args", '"position_m"'),
    (without("fov_deg"), "bad_args", '"fov_deg"'),
    (dict(VIEW_B, position_m=[1, 2]), "bad_args", '"position_m"'),
    (dict(VIEW_B, position_m="front"), "bad_args", '"position_m"'),
    (dict(VIEW_B, target_m=[0, "x", 0]), "bad_args", '"target_m"[1]'),
    (dict(VIEW_B, up=[0, 0, 0, 1]), "bad_args", '"up"'),
    (dict(VIEW_B, position_m=[1e4, 0, 0]), "out_of_range", '"position_m"[0]'),
    (dict(VIEW_B, up=[0, 0, 0]), "out_of_range", '"up"'),
    (dict(VIEW_B, target_m=VIEW_B["position_m"]), "out_of_range", '"position_m" and "target_m"'),
    (dict(VIEW_B, fov_deg=1), "out_of_range", '"fov_deg"'),
    (dict(VIEW_B, fov_deg=179), "out_of_range", '"fov_deg"'),
    (dict(VIEW_B, fov_deg=-40), "out_of_range", '"fov_deg"'),
    (dict(VIEW_B, fov_deg="wide"), "bad_args", '"fov_deg"'),
    (dict(VIEW_B, fov_deg=True), "bad_args", '"fov_deg"'),
    (dict(VIEW_B, zoom=2), "bad_args", '"zoom"'),
    (dict(VIEW_B, session=77), "not_found", "77"),
]


async def malformed_views_get_errors():
    with Daemon() as d:
        inst = await Client.connect(d.url(role="instructor"))
        await inst.ok("set_view", VIEW_A)
        for args, code, text in BAD:
            r = await inst.call("set_view", args)
            assert not r["ok"] and r["error"]["code"] == code and text in r["error"]["message"], (args, r)
        # numbers JSON cannot carry are refused before any op sees them (the reply's id is null)
        for raw in ("NaN", "Infinity", "1e999"):
            inst.replies.clear()
            await inst.send_raw('{"id":"raw","op":"set_view","args":{"position_m":[%s,0,0],"target_m":[0,0,0],'
                                '"up":[0,1,0],"fov_deg":35}}' % raw)
            r = await inst.wait_reply(None)
            assert not r["ok"] and r["error"]["code"] == "bad_json", (raw, r)
        assert (await inst.ok("ping")) is not None, "the connection stopped answering"
        assert (await late_view(d))["data"] == VIEW_A, "a refused set_view changed the stored view"
        await inst.close()
        await still_answers(d)


async def views_count_against_the_command_rate():
    with Daemon(config={"limits": {"commands_per_s": 20, "commands_burst": 5}}) as d:
        inst = await Client.connect(d.url(role="instructor"))
        for i in range(30):
            await inst.ws.send(json.dumps({"id": i, "op": "set_view", "args": dict(VIEW_B, fov_deg=10 + i)}))
        await inst.wait_for(lambda: len(inst.replies) == 30, 10, "30 replies")
        done = sorted(i for i, r in inst.replies.items() if r["ok"])
        limited = [r for r in inst.replies.values() if not r["ok"] and r["error"]["code"] == "rate_limited"]
        assert len(done) >= 5 and len(done) + len(limited) == 30 and limited, (done, len(limited))
        assert (await late_view(d))["data"]["fov_deg"] == 10 + done[-1], "the stored view is not the last accepted"
        await inst.close()
        await still_answers(d)


async def views_are_recorded_and_replayed():
    d = Daemon().start()
    inst = await subscriber(d, "instructor")
    await inst.ok("set_view", VIEW_A)
    rec = await inst.ok("record_start")
    await inst.wait_frames(10)
    await inst.ok("set_view", VIEW_B)
    await inst.wait_for(lambda: len(views(inst)) == 2, 10, "the second view")
    await inst.wait_frames(10)
    await inst.ok("record_stop")
    await inst.close()
    d.stop()

    # the file: the scene and the view current when the recording started, later the one set during it
    pushed = [json.loads(data) for kind, data in records(rec["file"]) if kind == 2]
    kinds = [x["event"] for x in pushed]
    assert kinds[:2] == ["scene", "view"] and kinds.count("view") == 2, kinds
    assert [x["data"] for x in pushed if x["event"] == "view"] == [VIEW_A, VIEW_B]

    # the replay pushes them as they come; a subscriber joining after one gets it as the latest
    p = Daemon(args=["--replay", rec["file"]]).start()
    v = await subscriber(p)
    await v.wait_for(lambda: views(v) and views(v)[-1]["data"] == VIEW_B, 20, "the replayed second view")
    assert [x["data"] for x in views(v)] in ([VIEW_A, VIEW_B], [VIEW_B]), views(v)
    late = await subscriber(p)
    await late.wait_for(lambda: views(late), 10, "the latest view of the replay")
    assert [x["data"] for x in views(late)] == [VIEW_B], views(late)
    await late.close()
    i = await Client.connect(p.url(role="instructor"))
    r = await i.call("set_view", VIEW_A)
    assert not r["ok"] and r["error"]["code"] == "conflict" and "replays" in r["error"]["message"], r
    await i.close()
    await v.close()
    await still_answers(p)
    p.stop()


run_cases("server_view", [view_reaches_every_subscriber, late_joiner_gets_the_latest_view, other_roles_are_refused,
                          malformed_views_get_errors, views_count_against_the_command_rate,
                          views_are_recorded_and_replayed])
