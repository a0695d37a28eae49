#!/usr/bin/python3
"""partus-bridge against a real partusd: a simulated hand pushes the fetal head through a device
on the neck bench (trunk held, NM03 neck, no scripted loads). The head turns in partusd; the
device feels the neck resist; and the angle it reaches equals the one the neck bench reaches
under the same load applied as a scenario load (the headless runner, an independent path through
the engine). Killing partusd zeroes the force within the watchdog's 100 ms + ramp."""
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
    with open(path) as f:
        header = f.readline().strip().split(",")
        return [dict(zip(header, map(float, line.split(",")))) for line in f if line.strip()]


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


def bench_angle(workdir, spec, force, torque, seconds):
    """Flexion (deg) the neck bench reaches under a constant load on the head, headless."""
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
    rows = read_csv(os.path.join(out, "metrics.csv"))
    return rows[-1]["neck_flexion_deg"], rows[-1]["neck_torque_bend_nm"]


async def push_the_head(bin_dir):
    server_harness.PARTUSD = os.path.join(bin_dir, "partusd")
    workdir = tempfile.mkdtemp(prefix="bridge-partusd-")
    scen_dir, spec = quiet_bench(workdir)
    sock = os.path.join(workdir, "haptic.sock")
    trace = os.path.join(workdir, "trace.csv")
    d = Daemon(config={"scenario_dir": scen_dir,
                       "haptic": {"socket": sock, "body": "head", "grasp_m": [GRASP], "model_rate_hz": 500}},
               scenario="neck-haptic.json", workdir=workdir)
    d.start()
    bridge = None
    try:
        script = os.path.join(workdir, "push.txt")
        with open(script, "w") as f:
            f.write(f"mode force\nmass 0.2\ndamping 2\nkey 0 0 0 0\nkey 0.5 0 0 0\nkey 1.5 0 0 {PUSH_N}\n"
                    f"key 60 0 0 {PUSH_N}\ntail 0\n")
        bridge = subprocess.Popen([os.path.join(bin_dir, "partus-bridge"), "--socket", sock, "--token", TOKENS["bridge"],
                                   "--device", f"sim:{script}", "--trace", trace, "--stats",
                                   os.path.join(workdir, "stats.txt")],
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        c = await Client.connect(d.url(role="instructor"))
        # Let the push settle: the damped NM03 neck creeps towards rest with a time constant of
        # about 1.2 s, so after 12 s of simulated push what is left is far below the tolerances.
        while (await c.ok("get_metrics", {"session": 1}))["time_s"] < 14.0:
            await asyncio.sleep(0.5)
        state = await c.ok("get_state", {"session": 1})
        metrics = await c.ok("get_metrics", {"session": 1})
        t1 = metrics["time_s"]
        while (metrics2 := await c.ok("get_metrics", {"session": 1}))["time_s"] < t1 + 1.0:
            await asyncio.sleep(0.2)
        await c.close()
        d.proc.kill()
        t_kill = time.monotonic()
        d.proc.wait()
        await asyncio.sleep(1.0)
        bridge.send_signal(signal.SIGTERM)
        _, err = bridge.communicate(timeout=30)
        assert bridge.returncode == 0, err
        bridge = None

        rows = read_csv(trace)
        before = [r for r in rows if t_kill - 1.5 <= r["t_s"] <= t_kill - 0.05]
        fx = sum(r["fx_n"] for r in before) / len(before)
        fy = sum(r["fy_n"] for r in before) / len(before)
        fz = sum(r["fz_n"] for r in before) / len(before)
        # At rest the device holds the hand: it pushes back with the hand's force.
        assert abs(fz + PUSH_N) < 0.03 * PUSH_N, f"device force z {fz} N against a {PUSH_N} N push"
        assert abs(fx) < 0.05 and abs(fy) < 0.05, (fx, fy)
        # The head turned in partusd (forwards: flexion) and has come to rest.
        flex = metrics["neck_flexion_rad"]
        assert abs(flex) > math.radians(1.0), f"the head turned only {math.degrees(flex)} deg"
        assert abs(metrics2["neck_flexion_rad"] - flex) < 0.01 * abs(flex), \
            f"the head is still moving: {flex} rad at {metrics['time_s']} s, {metrics2['neck_flexion_rad']} at {metrics2['time_s']} s"
        # The force on the head is the coupling's, -F_device (scale 1 workspace); its torque about
        # the head is what the neck resists. The same load as a scenario load, on the neck bench:
        head = next(b for b in state["bodies"] if b["name"] == "head")
        com_local = spec["bodies"][1].get("com_m", [0, 0, 0])
        arm = rotate(head["quat_xyzw"], [GRASP[i] - com_local[i] for i in range(3)])
        f_body = [-fx, -fy, -fz]
        torque = cross(arm, f_body)
        bench_deg, bench_torque = bench_angle(workdir, spec, f_body, torque, 20.0)
        print(f"  device force {fz:.4f} N; flexion {math.degrees(flex):.3f} deg, neck torque "
              f"{metrics['neck_torque_bend_nm']:.4f} N m; neck bench under the same load {bench_deg:.3f} deg, "
              f"{bench_torque:.4f} N m", flush=True)
        assert abs(math.degrees(flex) - bench_deg) < 0.01 * abs(bench_deg), \
            f"haptic push: {math.degrees(flex):.3f} deg; neck bench under the same load: {bench_deg:.3f} deg"
        assert abs(metrics["neck_torque_bend_nm"] - bench_torque) < 0.01 * abs(bench_torque), \
            (metrics["neck_torque_bend_nm"], bench_torque)
        # partusd killed: zero within 100 ms + the ramp, and latched.
        after = [r for r in rows if r["t_s"] >= t_kill + STALE_S + RAMP_S]
        assert after and all(r["fx_n"] == 0 and r["fy_n"] == 0 and r["fz_n"] == 0 for r in after)
        assert all(int(r["latch"]) != 0 for r in after)
    finally:
        if bridge and bridge.poll() is None:
            bridge.kill()
            bridge.communicate()
        if d.proc:
            d.stop(signal.SIGKILL)


async def pushing_the_head_moves_it_and_the_neck_resists():
    await push_the_head(BUILD)


async def pushing_the_head_under_asan():
    await push_the_head(os.path.join(BUILD, "asan"))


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
    run_cases("bridge_partusd", [pushing_the_head_moves_it_and_the_neck_resists, pushing_the_head_under_asan,
                                 a_bridge_with_a_wrong_token_is_refused, bad_config_case])
