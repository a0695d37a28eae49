#!/usr/bin/python3
# partus-test: alone (the devices render at 1 kHz against a partusd that keeps to the wall clock)
"""partus-bridge against a real partusd: simulated hands push the fetal head through one device
(flexion) or two (axial rotation) on the neck bench (trunk held, NM03 neck, no scripted loads).
The head turns in partusd; the devices feel the neck resist; and the angle and neck torque reached
equal those the neck bench reaches under the same load applied as a scenario load (the headless
runner, an independent path through the engine). Killing partusd zeroes the force within the
watchdog's 100 ms + ramp."""
import asyncio
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import server_harness  # noqa: E402
from server_harness import BUILD, ROOT, TOKENS, Client, Daemon, run_cases  # noqa: E402

# The scenarios written here live outside assets/: the neck presets are found through this.
os.environ["PARTUS_DATA_DIR"] = os.path.join(ROOT, "assets", "data")
STALE_S, RAMP_S = 0.100, 0.050
PUSH_N = 1.0                 # the hand's push, along +z (towards the face) at the vertex
GRASP = [0.0, 0.1, 0.0]      # head frame: 10 cm above the foramen magnum


def read_csv(path):
    """Rows of a CSV file with a header; a last line still being written is left out."""
    rows = []
    with open(path) as f:
        header = f.readline().strip().split(",")
        for line in f:
            if not line.endswith("\n") or len(line.split(",")) != len(header):
                break
            rows.append(dict(zip(header, map(float, line.split(",")))))
    return rows


def quiet_bench(workdir):
    """The neck bench with its scripted loads removed: only the hand acts on the head."""
    with open(os.path.join(ROOT, "assets", "scenarios", "neck-bench.json")) as f:
        spec = json.load(f)
    spec.pop("loads", None)
    spec["name"] = "neck-bench-haptic"
    spec["duration_s"] = 600
    d = os.path.join(workdir, "scenarios")
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "neck-haptic.json"), "w") as f:
        json.dump(spec, f)
    return d, spec


def rotate(q, v):
    x, y, z, w = q
    u = (x, y, z)
    t = [2 * (u[1] * v[2] - u[2] * v[1]), 2 * (u[2] * v[0] - u[0] * v[2]), 2 * (u[0] * v[1] - u[1] * v[0])]
    c = [u[1] * t[2] - u[2] * t[1], u[2] * t[0] - u[0] * t[2], u[0] * t[1] - u[1] * t[0]]
    return [v[i] + w * t[i] + c[i] for i in range(3)]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def bench_run(workdir, spec, force, torque, seconds):
    """The neck bench under a constant load on the head (at its centre of mass), headless: the
    last row of the runner's metrics."""
    bench = dict(spec)
    bench["name"] = "neck-bench-load"
    bench["duration_s"] = seconds
    bench["loads"] = [{"body": "head", "force_n": force, "torque_nm": torque, "start_s": 0, "end_s": seconds + 1}]
    path = os.path.join(workdir, "bench-load.json")
    with open(path, "w") as f:
        json.dump(bench, f)
    out = os.path.join(workdir, "bench-out")
    subprocess.run([os.path.join(BUILD, "partus"), "run", path, "--duration", str(seconds), "--out", out],
                   check=True, capture_output=True, timeout=300)
    return read_csv(os.path.join(out, "metrics.csv"))[-1]


def mean(rows, key):
    return sum(r[key] for r in rows) / len(rows)


async def push_the_head(bin_dir, grasps, pushes, angle, torque_key, bench_angle_key):
    """Each device's hand pushes its grasp point on the head with a constant force (world axes)
    until the head is at rest; returns nothing, asserts everything. angle / torque_key: the metric
    of partusd the push turns; bench_angle_key: the same angle (deg) in the runner's metrics."""
    server_harness.PARTUSD = os.path.join(bin_dir, "partusd")
    workdir = tempfile.mkdtemp(prefix="bridge-partusd-")
    scen_dir, spec = quiet_bench(workdir)
    sock = os.path.join(workdir, "haptic.sock")
    trace = os.path.join(workdir, "trace.csv")
    d = Daemon(config={"scenario_dir": scen_dir,
                       "haptic": {"socket": sock, "body": "head", "grasp_m": grasps, "model_rate_hz": 500}},
               scenario="neck-haptic.json", workdir=workdir)
    d.start()
    bridge = None
    try:
        devices = []
        for i, push in enumerate(pushes):
            script = os.path.join(workdir, f"push{i}.txt")
            p = " ".join(str(v) for v in push)
            with open(script, "w") as f:
                f.write(f"mode force\nmass 0.2\ndamping 2\nkey 0 0 0 0\nkey 0.5 0 0 0\nkey 1.5 {p}\nkey 60 {p}\ntail 0\n")
            devices += ["--device", f"sim:{script}"]
        bridge = subprocess.Popen([os.path.join(bin_dir, "partus-bridge"), "--socket", sock, "--token", TOKENS["bridge"],
                                   *devices, "--trace", trace, "--stats", os.path.join(workdir, "stats.txt")],
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        c = await Client.connect(d.url(role="instructor"))
        # Let the push settle: the damped NM03 neck creeps towards rest with a time constant of
        # about 1.2 s. Then take two readings 1 s of simulation apart that agree, with the servos
        # rendering undisturbed in between (a loaded machine may stall a process now and then,
        # and the watchdog ramps the force out, as it must): the forces are those of that window.
        while (await c.ok("get_metrics", {"session": 1}))["time_s"] < 13.0:
            await asyncio.sleep(0.5)
        rows = []
        for _ in range(20):
            t_a = time.monotonic()
            metrics = await c.ok("get_metrics", {"session": 1})
            state = await c.ok("get_state", {"session": 1})
            while (metrics2 := await c.ok("get_metrics", {"session": 1}))["time_s"] < metrics["time_s"] + 1.0:
                await asyncio.sleep(0.2)
            t_b = time.monotonic()
            await asyncio.sleep(0.2)
            window = [r for r in read_csv(trace) if t_a <= r["t_s"] <= t_b]
            steady = abs(metrics2[angle] - metrics[angle]) < 0.003 * abs(metrics[angle])
            undisturbed = window and all(r["latch"] == 0 and 0 <= r["age_s"] < STALE_S for r in window)
            if steady and undisturbed:
                rows = window
                break
        assert rows, "the head never came to rest with the devices undisturbed"
        await c.close()
        d.proc.kill()
        t_kill = time.monotonic()
        d.proc.wait()
        await asyncio.sleep(1.0)
        bridge.send_signal(signal.SIGTERM)
        _, err = bridge.communicate(timeout=30)
        assert bridge.returncode == 0, err
        bridge = None

        head = next(b for b in state["bodies"] if b["name"] == "head")
        com_local = spec["bodies"][1].get("com_m", [0, 0, 0])
        f_total, torque = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
        for i, push in enumerate(pushes):
            mine = [r for r in rows if r["device"] == i]
            f_dev = [mean(mine, "fx_n"), mean(mine, "fy_n"), mean(mine, "fz_n")]
            # At rest each device holds its hand: it pushes back with the hand's force.
            for a in range(3):
                assert abs(f_dev[a] + push[a]) < 0.03, f"device {i} force {f_dev} N against a push of {push} N"
            # The force on the head is the coupling's, -F_device (scale 1 workspace).
            f_body = [-v for v in f_dev]
            arm = rotate(head["quat_xyzw"], [grasps[i][k] - com_local[k] for k in range(3)])
            f_total = [f_total[k] + f_body[k] for k in range(3)]
            torque = [torque[k] + v for k, v in enumerate(cross(arm, f_body))]
        # The head turned in partusd.
        turned = metrics[angle]
        assert abs(turned) > math.radians(1.0), f"the head turned only {math.degrees(turned)} deg"
        # What the devices feel is what the neck resists: the neck bench under the same load
        # (as a scenario load through the headless runner) comes to the same angle and torque.
        bench = bench_run(workdir, spec, f_total, torque, 20.0)
        print(f"  {angle}: haptic {math.degrees(turned):.3f} deg, {metrics[torque_key]:.4f} N m; neck bench under "
              f"the same load {bench[bench_angle_key]:.3f} deg, {bench[torque_key]:.4f} N m", flush=True)
        assert abs(math.degrees(turned) - bench[bench_angle_key]) < 0.01 * abs(bench[bench_angle_key]), \
            f"haptic push: {math.degrees(turned):.3f} deg; neck bench: {bench[bench_angle_key]:.3f} deg"
        assert abs(metrics[torque_key] - bench[torque_key]) < 0.01 * abs(bench[torque_key]), \
            (metrics[torque_key], bench[torque_key])
        # partusd killed: zero within 100 ms + the ramp, and latched.
        after = [r for r in read_csv(trace) if r["t_s"] >= t_kill + STALE_S + RAMP_S]
        assert after and all(r["fx_n"] == 0 and r["fy_n"] == 0 and r["fz_n"] == 0 for r in after)
        assert all(int(r["latch"]) != 0 for r in after)
    finally:
        if bridge and bridge.poll() is None:
            bridge.kill()
            bridge.communicate()
        if d.proc:
            d.stop(signal.SIGKILL)


# One device at the vertex, pushed towards the face: flexion.
FLEX = ([GRASP], [[0, 0, PUSH_N]], "neck_flexion_rad", "neck_torque_bend_nm", "neck_flexion_deg")
# Two devices on either side of the head, pushed opposite ways: a couple about the neck's axis,
# axial rotation (the thesis's two-handed side rotation).
TWIST = ([[0.05, 0.05, 0], [-0.05, 0.05, 0]], [[0, 0, 2.5], [0, 0, -2.5]], "neck_axial_rad",
         "neck_torque_twist_nm", "neck_axial_rotation_deg")


async def pushing_the_head_moves_it_and_the_neck_resists():
    await push_the_head(BUILD, *FLEX)


async def two_hands_turn_the_head():
    await push_the_head(BUILD, *TWIST)


async def pushing_the_head_under_asan():
    await push_the_head(os.path.join(BUILD, "asan"), *FLEX)


async def a_bridge_with_a_wrong_token_is_refused():
    workdir = tempfile.mkdtemp(prefix="bridge-partusd-")
    scen_dir, _ = quiet_bench(workdir)
    sock = os.path.join(workdir, "haptic.sock")
    with Daemon(config={"scenario_dir": scen_dir, "haptic": {"socket": sock}}, scenario="neck-haptic.json",
                workdir=workdir) as d:
        script = os.path.join(workdir, "hold.txt")
        with open(script, "w") as f:
            f.write("mode path\nkey 0 0 0 0\nkey 5 0 0 0\n")
        p = subprocess.run([os.path.join(BUILD, "partus-bridge"), "--socket", sock, "--token", TOKENS["viewer"],
                            "--device", f"sim:{script}"], capture_output=True, text=True, timeout=30)
        assert p.returncode == 2 and "token" in p.stderr, (p.returncode, p.stderr)
        c = await Client.connect(d.url(role="viewer"))
        assert (await c.call("ping"))["ok"]
        await c.close()


def bad_haptic_config_is_refused():
    """A haptic block without a bridge token, or with a bad key, stops partusd with the reason."""
    workdir = tempfile.mkdtemp(prefix="bridge-partusd-")
    for haptic, tokens, expect in [({"socket": os.path.join(workdir, "s.sock")}, [], "bridge role"),
                                   ({"socket": "x", "grasp_m": [[0, 1]]}, None, "haptic.grasp_m"),
                                   ({"sockett": "x"}, None, "haptic.sockett")]:
        cfg = {"port": 0, "bind": "127.0.0.1", "haptic": haptic}
        if tokens is not None:
            cfg["tokens"] = tokens
        path = os.path.join(workdir, "cfg.json")
        with open(path, "w") as f:
            json.dump(cfg, f)
        p = subprocess.run([os.path.join(BUILD, "partusd"), "--config", path], capture_output=True, text=True,
                           timeout=30)
        assert p.returncode == 2 and expect in p.stderr, (haptic, p.returncode, p.stderr)


async def bad_config_case():
    bad_haptic_config_is_refused()


bad_config_case.__name__ = "bad_haptic_config_is_refused"

if __name__ == "__main__":
    run_cases("bridge_partusd", [pushing_the_head_moves_it_and_the_neck_resists, two_hands_turn_the_head,
                                 pushing_the_head_under_asan,
                                 a_bridge_with_a_wrong_token_is_refused, bad_config_case])
