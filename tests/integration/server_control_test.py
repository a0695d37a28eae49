#!/usr/bin/python3
"""partusd control ops against a real daemon: HTTP endpoints, sessions, pause/step/reset,
set_param, snapshot/restore, apply_force (up to a blow that crushes the demo's tissue), and frames
that agree with get_state."""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from server_harness import Client, Daemon, run_cases, still_answers  # noqa: E402


async def http_endpoints():
    with Daemon() as d:
        status, body = d.http("/healthz")
        assert status == 200 and body.strip() == "ok"
        status, body = d.http("/api/sessions")
        import json
        sessions = json.loads(body)["sessions"]
        assert len(sessions) == 1 and sessions[0]["scenario"] == "neck-bench.json", sessions
        _, text = d.http("/metrics")
        for name in ("partus_rtf{", "partus_step_seconds{", "partus_viewers ", "partus_bytes_sent_total ",
                     "partus_frames_dropped_total ", 'partus_commands_total{result="ok"}'):
            assert name in text, f"/metrics lacks {name}"
        status, body = d.http("/")
        assert status == 200 and "partus" in body


async def pause_step_reset():
    with Daemon() as d:
        c = await Client.connect(d.url(role="instructor"))
        await c.ok("pause")
        s0 = await c.ok("get_state")
        r = await c.ok("step", {"n": 250})
        dt = c_dt = 0.001
        assert r["steps"] == 250 and math.isclose(r["time_s"], s0["time_s"] + 250 * c_dt, abs_tol=1e-9), r
        # paused: time stands still
        s1 = await c.ok("get_state")
        assert s1["time_s"] == r["time_s"] and not s1["running"]
        # step while running is refused and changes nothing
        await c.ok("resume")
        bad = await c.call("step", {"n": 1})
        assert not bad["ok"] and bad["error"]["code"] == "conflict", bad
        await c.ok("pause")
        again = await c.call("pause")
        assert again["error"]["code"] == "conflict"
        # reset gives the initial state: same hash as a fresh session of the same scenario
        r = await c.ok("reset")
        assert r["time_s"] == 0
        fresh = await c.ok("load_scenario", {"scenario": "neck-bench.json"})
        f = await c.ok("get_state", {"session": fresh["session"]})
        assert f["time_s"] == 0 and f["state_hash"] == r["state_hash"], (f["state_hash"], r["state_hash"])
        listed = await c.ok("list_sessions")
        assert [s["session"] for s in listed["sessions"]] == [1, fresh["session"]]
        del dt
        await c.close()
        await still_answers(d)


async def params_and_ranges():
    with Daemon() as d:
        c = await Client.connect(d.url(role="script"))
        await c.ok("pause")
        params = (await c.ok("get_params"))["params"]
        p = next(x for x in params if x["path"] == "neck.k_flexion_nm_per_deg")
        before = await c.ok("get_state")
        for value in (p["max"] * 2, -1, "stiff"):
            r = await c.call("set_param", {"path": p["path"], "value": value})
            assert not r["ok"] and r["error"]["code"] in ("out_of_range", "bad_args"), r
        r = await c.call("set_param", {"path": "neck.no_such", "value": 1})
        assert r["error"]["code"] == "not_found"
        after = await c.ok("get_state")
        assert after["state_hash"] == before["state_hash"], "a refused set_param changed the state"
        await c.ok("set_param", {"path": p["path"], "value": p["value"] * 2})
        params = (await c.ok("get_params"))["params"]
        assert next(x for x in params if x["path"] == p["path"])["value"] == p["value"] * 2
        r = await c.call("set_param", {"path": "time_scale", "value": 0})
        assert r["error"]["code"] == "out_of_range"
        await c.ok("set_param", {"path": "time_scale", "value": 4})
        assert (await c.ok("get_state"))["time_scale"] == 4
        await c.close()
        await still_answers(d)


async def snapshot_force_restore():
    with Daemon() as d:
        c = await Client.connect(d.url(role="instructor"))
        await c.ok("pause")
        snap = await c.ok("snapshot")
        await c.ok("step", {"n": 200})
        free = await c.ok("get_state")
        r = await c.ok("restore", {"snapshot": snap["snapshot"]})
        assert r["state_hash"] == snap["state_hash"] and r["time_s"] == snap["time_s"]
        await c.ok("step", {"n": 200})
        again = await c.ok("get_state")
        assert again["state_hash"] == free["state_hash"], "restore then step differs from stepping"
        await c.ok("restore", {"snapshot": snap["snapshot"]})
        head = next(b for b in free["bodies"] if b["name"] == "head")
        await c.ok("apply_force", {"body": "head", "point": head["pos_m"], "force": [5.0, 0, 0], "duration": 0.1})
        await c.ok("step", {"n": 200})
        pushed = await c.ok("get_state")
        hx_free = head["pos_m"][0]
        hx_pushed = next(b for b in pushed["bodies"] if b["name"] == "head")["pos_m"][0]
        assert hx_pushed > hx_free + 1e-5, (hx_free, hx_pushed)
        for bad in ({"body": "nose", "point": [0, 0, 0], "force": [1, 0, 0], "duration": 1},
                    {"body": "head", "point": [0, 0, 0], "force": [1e9, 0, 0], "duration": 1},
                    {"body": "head", "point": [0, 0], "force": [1, 0, 0], "duration": 1},
                    {"body": "head", "point": [0, 0, 0], "force": [1, 0, 0], "duration": -1}):
            r = await c.call("apply_force", bad)
            assert not r["ok"], bad
        r = await c.call("restore", {"snapshot": 7})
        assert r["error"]["code"] == "not_found"
        await c.close()
        await still_answers(d)


async def frames_match_state():
    with Daemon() as d:
        c = await Client.connect(d.url(role="instructor"))
        sub = await c.ok("subscribe", {"rate_hz": 30})
        assert sub["session"] == 1
        await c.wait_frames(3)
        scene = c.scene()
        assert [b["name"] for b in scene["bodies"]] == ["trunk", "head"]
        await c.ok("pause")
        await c.ok("step", {"n": 5})
        state = await c.ok("get_state")
        await c.wait_for(lambda: c.frames and abs(c.frames[-1]["time"] - state["time_s"]) < 1e-12, 5,
                         "a frame of the paused state")
        f = c.frames[-1]
        assert len(f["poses"]) == len(scene["bodies"]) and f["tissue"] == []
        for pose, body in zip(f["poses"], state["bodies"]):
            for a, b in zip(pose, body["pos_m"] + body["quat_xyzw"]):
                assert abs(a - b) <= 1e-6 * max(1, abs(b)), (pose, body)
            assert abs(sum(q * q for q in pose[3:]) - 1) < 1e-5
        assert len(f["metrics"]) == len(scene["metrics"])
        assert abs(f["metrics"][scene["metrics"].index("sim_time_s")] - state["time_s"]) < 1e-6
        assert f["flags"] & 1 and f["base_seq"] == f["seq"], "a scene without tissue sends keyframes"
        await c.close()


LABOUR = {
    "name": "labour-free", "time_step_s": 0.001, "gravity": False,
    "bodies": [
        {"name": "trunk", "mass_kg": 2.5, "position_m": [0, 0, 0], "linear_damping_ns_per_m": 100,
         "rotational_damping_nms_per_deg": 0.05, "shape": {"type": "ellipsoid", "size_m": [0.06, 0.1, 0.045]}},
        {"name": "head", "mass_kg": 1.5, "position_m": [0, 0.136, 0], "linear_damping_ns_per_m": 100,
         "rotational_damping_nms_per_deg": 0.01, "shape": {"type": "ellipsoid", "size_m": [0.047, 0.05, 0.0575]}}],
    "neck": {"preset": "NM03-table-4.5", "parent": "trunk", "child": "head", "parent_anchor_m": [0, 0.1, 0]},
    "labour": {"fetal_position": "LOT", "head_position_m": [0, 0.1, 0], "interspinous_y_m": -0.04,
               "outlet_y_m": -0.09, "stall_s": 5,
               "expulsion": {"base_n": 30, "peak_start_n": 30, "peak_max_n": 30}},
}


async def cardinal_events_pushed():
    import json
    import shutil
    import tempfile
    scen = tempfile.mkdtemp(prefix="partus-scen-")
    shutil.copy(os.path.join(os.environ.get("PARTUS_ROOT", "."), "assets", "scenarios", "neck-bench.json"), scen)
    with open(os.path.join(scen, "labour-free.json"), "w") as f:
        json.dump(LABOUR, f)
    with Daemon(config={"scenario_dir": scen}) as d:
        c = await Client.connect(d.url(role="instructor"))
        names = [x["name"] for x in (await c.ok("list_scenarios"))["scenarios"]]
        assert names == ["labour-free.json", "neck-bench.json"], names
        s = (await c.ok("load_scenario", {"scenario": "labour-free.json"}))["session"]
        await c.ok("subscribe", {"session": s})
        await c.ok("start", {"session": s})
        await c.wait_for(lambda: any(e[1].get("data", {}).get("movement") == "expulsion"
                                     for e in c.events if e[0] == "event"), 30, "expulsion")
        await c.ok("pause", {"session": s})
        state = await c.ok("get_state", {"session": s})
        pushed = [e[1]["data"] for e in c.events if e[0] == "event" and e[1]["event"] == "cardinal"]
        assert sorted((p["movement"], p["time_s"]) for p in pushed) == \
            sorted((e["movement"], e["time_s"]) for e in state["events"]), (pushed, state["events"])
        assert {"descent", "engagement", "expulsion"} <= {p["movement"] for p in pushed}, pushed
        # the labour metrics in the frames agree with get_metrics once paused
        metrics = await c.ok("get_metrics", {"session": s})
        await c.wait_for(lambda: c.frames and c.frames[-1]["time"] == metrics["time_s"], 5, "paused frame")
        names = c.scene()["metrics"]
        for key in ("station_cm", "expulsion_n", "leading_y_m"):
            got = c.frames[-1]["metrics"][names.index(key)]
            assert abs(got - metrics[key]) <= 1e-5 * max(1, abs(metrics[key])), (key, got, metrics[key])
        assert metrics["station_cm"] > 0, metrics
        await c.close()
    shutil.rmtree(scen)


async def broken_scenarios_refused():
    import shutil
    import tempfile
    scen = tempfile.mkdtemp(prefix="partus-scen-")
    shutil.copy(os.path.join(os.environ.get("PARTUS_ROOT", "."), "assets", "scenarios", "neck-bench.json"), scen)
    with open(os.path.join(scen, "broken.json"), "w") as f:
        f.write('{"time_step_s": -1, "bodies": []}')
    with Daemon(config={"scenario_dir": scen}) as d:
        c = await Client.connect(d.url(role="instructor"))
        before = await c.ok("get_state")
        r = await c.call("load_scenario", {"scenario": "broken.json"})
        assert not r["ok"] and r["error"]["code"] == "engine" and "time_step_s" in r["error"]["message"], r
        listed = (await c.ok("list_sessions"))["sessions"]
        assert [s["session"] for s in listed] == [1], listed
        # into the running session: refused, and the old model keeps running
        r = await c.call("load_scenario", {"scenario": "broken.json", "session": 1})
        assert r["error"]["code"] == "engine", r
        after = await c.ok("get_state")
        assert after["running"] and after["time_s"] > before["time_s"] and after["scenario"] == "neck-bench.json"
        # a good swap resets the session onto the new model, paused
        r = await c.ok("load_scenario", {"scenario": "neck-bench.json", "session": 1})
        st = await c.ok("get_state")
        assert not st["running"] and st["time_s"] == 0, st
        await c.close()
        await still_answers(d)
    shutil.rmtree(scen)


async def a_blow_leaves_the_tissue_demo_running():
    """The largest force apply_force accepts, 10 kN down on the demo's head for a quarter of a
    second: the session steps on, and by 6.5 s the head rests where an unstruck session's does."""
    with Daemon(scenario="tissue-demo.json") as d:
        c = await Client.connect(d.url(role="instructor"))
        await c.ok("pause")
        await c.ok("step", {"n": 2000})
        state = await c.ok("get_state")
        head = next(b for b in state["bodies"] if b["name"] == "head")
        await c.ok("apply_force", {"body": "head", "point": head["pos_m"], "force": [0, -10000, 0],
                                   "duration": 0.25})
        await c.ok("step", {"n": 500})
        struck = await c.ok("get_state")
        await c.ok("step", {"n": 4000})
        after = await c.ok("get_state")
        fresh = (await c.ok("load_scenario", {"scenario": "tissue-demo.json"}))["session"]
        await c.ok("step", {"session": fresh, "n": 6500})
        unstruck = await c.ok("get_state", {"session": fresh})

        def head_y(st):
            return next(b for b in st["bodies"] if b["name"] == "head")["pos_m"][1]
        assert struck["warnings"] > state["warnings"], (state["warnings"], struck["warnings"])
        assert after["warnings"] == struck["warnings"], "steps were still refused long after the blow"
        assert abs(head_y(after) - head_y(unstruck)) < 5e-5, (head_y(after), head_y(unstruck))
        await c.close()
        await still_answers(d)

run_cases("server_control", [broken_scenarios_refused, http_endpoints, pause_step_reset, params_and_ranges, snapshot_force_restore,
                             frames_match_state, cardinal_events_pushed,
                             a_blow_leaves_the_tissue_demo_running])
