#!/usr/bin/python3
# partus-test: alone (the servo loop's 1 kHz ticks and watchdog deadlines are wall-clock times)
"""partus-bridge with simulated devices against partus-bridge-peer (the analytic server end of
the haptic link): real processes on a UNIX socket, each case with its own time-outs. What the
device felt is read back from the bridge's trace (one row per servo tick) and checked against
the device's limits, the watchdog's deadlines, the work done on the hand, and the analytic neck.
Every case runs with the normal build and again with the ASan+UBSan build."""
import math
import os
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import time

BUILD = os.environ.get("PARTUS_BUILD", os.path.abspath("build"))
CLAMP_N = 3.3            # Touch/Omni peak force, thesis Table 3.4
TOUCH_K = 400.0          # usable stiffness of the Touch, N/m (DESIGN.md section 6)
STALE_S, RAMP_S, LATCH_S = 0.100, 0.050, 0.250
LATCH_STALE, LATCH_LINK, LATCH_NAN = 1, 2, 4


class Run:
    """Processes and files of one case; everything is killed and removed at the end."""

    def __init__(self, variant):
        self.bin = BUILD if variant == "" else os.path.join(BUILD, "asan")
        self.dir = tempfile.TemporaryDirectory(prefix="partus-bridge-")
        self.sock = os.path.join(self.dir.name, "haptic.sock")
        self.procs = []

    def path(self, name):
        return os.path.join(self.dir.name, name)

    def write(self, name, text):
        with open(self.path(name), "w") as f:
            f.write(text)
        return self.path(name)

    def peer(self, *args, token="tok-123"):
        p = subprocess.Popen([os.path.join(self.bin, "partus-bridge-peer"), "--socket", self.sock,
                              "--token", token, *map(str, args)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.procs.append(p)
        deadline = time.monotonic() + 10
        while not os.path.exists(self.sock) and time.monotonic() < deadline and p.poll() is None:
            time.sleep(0.01)
        return p

    def bridge(self, *args, token="tok-123", tag=""):
        p = subprocess.Popen([os.path.join(self.bin, "partus-bridge"), "--socket", self.sock,
                              "--token", token, "--trace", self.path(f"trace{tag}.csv"),
                              "--stats", self.path(f"stats{tag}.txt"), *map(str, args)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.procs.append(p)
        return p

    def wait(self, p, timeout=60):
        out, err = p.communicate(timeout=timeout)
        return p.returncode, out, err

    def trace(self, name="trace.csv"):
        rows = []
        with open(self.path(name)) as f:
            header = f.readline().strip().split(",")
            for line in f:
                rows.append(dict(zip(header, map(float, line.split(",")))))
        return rows

    def stats(self, tag=""):
        out = {}
        with open(self.path(f"stats{tag}.txt")) as f:
            for line in f:
                k, v = line.split()
                out[k] = float(v)
        return out

    def close(self):
        for p in self.procs:
            if p.poll() is None:
                p.kill()
            try:
                p.communicate(timeout=10)
            except Exception:
                pass
        self.dir.cleanup()


def fnorm(r):
    return math.sqrt(r["fx_n"] ** 2 + r["fy_n"] ** 2 + r["fz_n"] ** 2)


def hold_script(seconds, caps="touch"):
    return f"mode path\ncaps {caps}\nkey 0 0 0 0\nkey {seconds} 0 0 0\ntail 0\n"


def spring_2n():
    """A spring whose anchor is 5 mm from a hand held at the origin: 400 N/m * 5 mm = 2 N along +x
    (the peer asks for 1000 N/m; the servo brings it to the Touch's 400 N/m)."""
    return ["--model", "spring", "--k", 1000, "--anchor", "0.005,0,0"]


def settled(rows, t_from, t_to):
    return [r for r in rows if t_from <= r["t_s"] <= t_to]


def rendering(rows, newtons):
    """True when the rows render `newtons` unlatched, except where the model was stale: the machine
    may stall a process now and then, and the watchdog then ramps out as it must (the trace says
    so in its age column). Most rows must be at full force."""
    full = sum(1 for r in rows if abs(fnorm(r) - newtons) < 1e-9)
    explained = all(r["latch"] == 0 and (abs(fnorm(r) - newtons) < 1e-9 or r["age_s"] >= STALE_S - 1e-3)
                    for r in rows)
    return bool(rows) and explained and full >= 0.9 * len(rows)


# ---------------------------------------------------------------------------------------------

def case_force_clamped_at_1e6(run):
    """A 1e6 N/m spring: the force never exceeds 3.3 N, reaches it, and under the clamp is the
    device's stiffness limit times the displacement, not 1e6 N/m."""
    run.peer("--model", "spring", "--k", "1e6", "--anchor", "0,0,0", "--rate", 500)
    script = run.write("path.txt", "mode path\nkey 0 0 0 0\nkey 0.3 0 0 0\nkey 0.8 0.03 0 0\n"
                       "key 1.3 -0.03 0.01 0\nkey 1.8 0 0 0\ntail 0.1\n")
    rc, _, err = run.wait(run.bridge("--device", f"sim:{script}", "--exit-when-done"))
    assert rc == 0, err
    rows = run.trace()
    fmax = max(fnorm(r) for r in rows)
    assert fmax <= CLAMP_N * (1 + 1e-12), f"force {fmax} N over the clamp"
    assert fmax >= CLAMP_N * 0.999, f"the clamp was never reached ({fmax} N): the case checks nothing"
    # Where the passivity controller left the force alone, it is F = -400 x.
    checked = 0
    for r in rows:
        x = (r["x_m"], r["y_m"], r["z_m"])
        v = (r["vx_m_s"], r["vy_m_s"], r["vz_m_s"])
        f = (r["fx_n"], r["fy_n"], r["fz_n"])
        dist = math.sqrt(sum(a * a for a in x))
        if r["gain"] == 1 and r["latch"] == 0 and r["pc"] == 0 and 0.5e-3 < dist < 7e-3:
            for a, b in zip(f, x):
                assert abs(a + TOUCH_K * b) <= 1e-6 + 1e-6 * abs(a), f"F {f} at x {x}: not -400 N/m x"
            checked += 1
    assert checked > 10, f"only {checked} samples under the clamp"
    st = run.stats()
    assert st["bridge.d0.max_force_n"] <= CLAMP_N * (1 + 1e-12)


def wait_for_force(run, newtons, timeout=20):
    """Waits until the trace shows the servo rendering `newtons`; returns when it does."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if os.path.exists(run.path("trace.csv")):
            try:
                if any(abs(fnorm(r) - newtons) < 1e-9 for r in run.trace()[-200:]):
                    return
            except (ValueError, KeyError):
                pass  # a row being written
        time.sleep(0.05)
    raise AssertionError(f"the servo never rendered {newtons} N")


def case_zero_after_server_killed_and_latched(run):
    """Kill the server: the force is zero within 100 ms + the ramp, stays zero (latched) while a
    new server sends fresh models, and comes back only when that server re-arms the bridge."""
    peer = run.peer(*spring_2n())
    bridge = run.bridge("--device", f"sim:{run.write('hold.txt', hold_script(60))}")
    wait_for_force(run, 2.0)
    time.sleep(0.5)
    peer.kill()
    t_kill = time.monotonic()
    peer.wait()
    time.sleep(0.5)
    run.peer(*spring_2n(), "--arm-at", 1.5)
    time.sleep(1.0)
    wait_for_force(run, 2.0)
    time.sleep(0.3)
    bridge.send_signal(signal.SIGTERM)
    rc, _, err = run.wait(bridge)
    assert rc == 0, err
    rows = run.trace()
    before = settled(rows, t_kill - 0.4, t_kill - 0.01)
    assert rendering(before, 2.0), "not 2 N before the kill"
    i_kill = next(i for i, r in enumerate(rows) if r["t_s"] >= t_kill)
    i_latch = next(i for i in range(i_kill, len(rows)) if rows[i]["latch"] != 0)
    i_back = next(i for i in range(i_latch, len(rows)) if rows[i]["latch"] == 0)
    first_zero = next(r for r in rows[i_kill:] if fnorm(r) == 0.0)
    assert first_zero["t_s"] - t_kill <= STALE_S + RAMP_S, f"{first_zero['t_s'] - t_kill} s to zero"
    after = [r for r in rows[i_kill:i_back] if r["t_s"] >= t_kill + STALE_S + RAMP_S]
    assert after and all(fnorm(r) == 0.0 for r in after), "force after the kill"
    assert all(int(r["latch"]) & (LATCH_LINK | LATCH_STALE) for r in after), "not latched after the kill"
    # The new server's models were in use for a second, fresh, and the output stayed at zero.
    fresh = [r for r in after if 0 <= r["age_s"] < STALE_S and r["t_s"] > t_kill + 0.5]
    assert len(fresh) > 500, f"only {len(fresh)} latched ticks with a fresh model"
    rearmed = rows[i_back + int(RAMP_S * 1000) + 10:]
    assert len(rearmed) > 100 and rendering(rearmed, 2.0), "the force did not come back after re-arming"
    assert run.stats()["link.lost"] >= 1


def case_silent_server_ramps_then_latches(run):
    """The server stops sending models but stays up: full force up to 100 ms of model age, a
    linear ramp to zero over the next 50 ms, latched past 250 ms."""
    run.peer(*spring_2n(), "--silent-at", 1.5)
    rc, _, err = run.wait(run.bridge("--device", f"sim:{run.write('hold.txt', hold_script(2.5))}",
                                     "--exit-when-done"))
    assert rc == 0, err
    rows = [r for r in run.trace() if r["age_s"] >= 0]
    full = [r for r in rows if 0.02 < r["age_s"] < STALE_S - 0.002]
    ramp = [r for r in rows if STALE_S + 0.002 < r["age_s"] < STALE_S + RAMP_S - 0.002]
    zero = [r for r in rows if r["age_s"] > STALE_S + RAMP_S]
    assert full and ramp and zero
    assert all(abs(fnorm(r) - 2.0) < 1e-9 for r in full)
    for r in ramp:
        expect = 2.0 * (1 - (r["age_s"] - STALE_S) / RAMP_S)
        assert abs(fnorm(r) - expect) < 2.0 * 0.002 / RAMP_S + 1e-6, f"{fnorm(r)} N at age {r['age_s']}, want {expect}"
        assert r["latch"] == 0
    assert all(fnorm(r) == 0.0 for r in zero)
    assert all(int(r["latch"]) & LATCH_STALE for r in rows if r["age_s"] > LATCH_S + 0.002)
    assert not any(int(r["latch"]) for r in rows if r["age_s"] < LATCH_S - 0.002)


def case_stale_models_rejected(run):
    """Models stamped 300 ms old are refused on arrival: nothing is rendered. The same server
    stamping 60 ms old (fresh enough) is rendered in full."""
    run.peer(*spring_2n(), "--stamp-age-ms", 300)
    rc, _, err = run.wait(run.bridge("--device", f"sim:{run.write('hold.txt', hold_script(1.0))}",
                                     "--exit-when-done"))
    assert rc == 0, err
    st = run.stats()
    assert st["link.models"] > 100, "the server sent no models"
    # (The servo takes the newest model at each tick; models arriving within one tick coalesce.)
    assert st["bridge.d0.rejected_stale"] > 0.5 * st["link.models"], st
    assert st["bridge.d0.models_taken"] == 0
    assert max(fnorm(r) for r in run.trace()) == 0.0
    run.close_peers()
    run.peer(*spring_2n(), "--stamp-age-ms", 60)
    rc, _, err = run.wait(run.bridge("--device", f"sim:{run.write('hold.txt', hold_script(1.0))}",
                                     "--exit-when-done"))
    assert rc == 0, err
    st = run.stats()
    # (A model delayed by a stall of the machine on top of its 60 ms may still arrive too old.)
    assert st["bridge.d0.rejected_stale"] < 0.05 * st["link.models"] and st["bridge.d0.models_taken"] > 100, st
    assert abs(st["bridge.d0.max_force_n"] - 2.0) < 1e-9, st


def case_nan_model_latches_until_armed(run):
    """Models holding a NaN: refused, the output latched at zero although valid models keep
    coming, until the server re-arms."""
    run.peer(*spring_2n(), "--nan-at", 1.2, "--arm-at", 2.2)
    rc, _, err = run.wait(run.bridge("--device", f"sim:{run.write('hold.txt', hold_script(3.5))}",
                                     "--exit-when-done"))
    assert rc == 0, err
    rows = run.trace()
    st = run.stats()
    assert st["bridge.d0.rejected_nan"] >= 1, st
    i_nan = next(i for i, r in enumerate(rows) if int(r["latch"]) & LATCH_NAN)
    i_back = next(i for i in range(i_nan, len(rows)) if rows[i]["latch"] == 0)
    assert rendering(rows[i_nan - 200:i_nan], 2.0), "not 2 N before the NaN"
    latched = rows[i_nan:i_back]
    assert len(latched) > 500 and all(fnorm(r) == 0.0 for r in latched)
    fresh = sum(1 for r in latched[50:] if r["age_s"] < STALE_S)
    assert fresh > 0.9 * len(latched[50:]), f"valid models stopped while latched ({fresh} of {len(latched) - 50})"
    after = rows[i_back + 60:]
    # a stall of the machine longer than the watchdog's 250 ms latches the output again, as it
    # must; judge the re-armed rendering up to such a latch
    stalled = next((i for i, r in enumerate(after) if int(r["latch"]) & LATCH_STALE), len(after))
    assert stalled > 300 and rendering(after[:stalled], 2.0), \
        f"not 2 N after re-arming ({stalled} rows before a stale latch, latches {sorted({int(r['latch']) for r in after})})"


def closed_circle_script():
    """Four turns of a 2 cm circle at 2 Hz in the x-y plane, starting and ending at rest at (2 cm, 0, 0)."""
    lines = ["mode path", "key 0 0.02 0 0", "key 0.6 0.02 0 0"]
    n = 80
    for i in range(1, n + 1):
        a = 2 * math.pi * 4 * i / n
        lines.append(f"key {0.6 + 2.0 * i / n:.6f} {0.02 * math.cos(a):.9f} {0.02 * math.sin(a):.9f} 0")
    lines += ["key 3.2 0.02 0 0", "tail 0.1"]
    return "\n".join(lines) + "\n"


def net_work(rows):
    """Work the commanded force did on the hand: sum of F_n . (x_{n+1} - x_n)."""
    w = 0.0
    for a, b in zip(rows, rows[1:]):
        w += a["fx_n"] * (b["x_m"] - a["x_m"]) + a["fy_n"] * (b["y_m"] - a["y_m"]) + a["fz_n"] * (b["z_m"] - a["z_m"])
    return w


def case_energy_over_closed_path(run):
    """A spring the server evaluates from the last state and sends as a pure force lags by the
    round trip, so it gives the hand energy on every turn. With the passivity observer the net
    work over the closed path is <= 0; without it, positive (so the environment is active)."""
    script = run.write("circle.txt", closed_circle_script())
    results = {}
    for mode in ("off", "on"):
        run.peer("--model", "force-spring", "--k", 150, "--anchor", "0,0,0", "--rate", 1000)
        extra = ["--no-passivity"] if mode == "off" else []
        rc, _, err = run.wait(run.bridge("--device", f"sim:{script}", "--exit-when-done", *extra))
        assert rc == 0, err
        rows = run.trace()
        start, end = rows[0], rows[-1]
        assert abs(start["x_m"] - end["x_m"]) < 1e-12 and abs(start["y_m"] - end["y_m"]) < 1e-12, "path not closed"
        assert max(fnorm(r) for r in rows) > 2.5, "the spring was not felt"
        results[mode] = (net_work(rows), run.stats()["bridge.d0.passivity_ticks"])
        run.close_peers()
    w_off, w_on = results["off"][0], results["on"][0]
    assert w_off > 1e-3, f"without the observer the hand gained only {w_off} J: the environment is not active"
    assert w_on <= 1e-9, f"with the observer the hand gained {w_on} J"
    assert results["on"][1] > 0


def case_pushing_the_neck(run):
    """The hand pushes the grasp point on the vertex (10 cm above the foramen magnum) along +x with
    1.5 N. At rest the device pushes back with 1.5 N, and that is the neck's resisting torque
    k * theta over the lever arm r cos(theta) at the angle the head has turned to."""
    k_neck, r_arm, push = 1.404, 0.1, 1.5  # 0.0245 N m/deg, thesis 3.2.3.10 (flexion)
    run.peer("--model", "neck", "--neck-k", k_neck, "--neck-c", 0.05, "--inertia", 2e-3,
             "--grasp", f"0,{r_arm},0", "--log", run.path("neck.csv"), "--rate", 500)
    script = run.write("push.txt", f"mode force\nmass 0.2\ndamping 2\nkey 0 0 0 0\nkey 0.3 0 0 0\n"
                       f"key 1.3 {push} 0 0\nkey 4.5 {push} 0 0\ntail 0\n")
    rc, _, err = run.wait(run.bridge("--device", f"sim:{script}", "--exit-when-done"))
    assert rc == 0, err
    run.close_peers()
    rows = run.trace()
    t0 = rows[0]["t_s"]
    win = settled(rows, t0 + 3.5, t0 + 4.4)
    fx = sum(r["fx_n"] for r in win) / len(win)
    fy = sum(r["fy_n"] for r in win) / len(win)
    neck = run.trace("neck.csv")
    nwin = settled(neck, t0 + 3.5, t0 + 4.4)
    theta = sum(r["theta_z"] for r in nwin) / len(nwin)
    torque = sum(r["torque_z"] for r in nwin) / len(nwin)
    # Sign: the head turns the way it is pushed (about -z) and the device pushes back (-x).
    assert theta < 0 and fx < 0, f"theta {theta} rad, fx {fx} N"
    assert abs(fx + push) < 0.01 * push, f"device force {fx} N, hand {push} N"
    assert abs(fy) < 0.02 * push
    # Torque-angle curve of the analytic neck: tau = -k theta.
    assert abs(torque + k_neck * theta) < 1e-6
    felt = k_neck * abs(theta) / (r_arm * math.cos(theta))
    assert abs(-fx - felt) < 0.02 * felt, f"device force {-fx} N, from the neck's curve {felt} N"
    # And the angle solves k theta = r F cos(theta) for the hand's force.
    th = 0.0
    for _ in range(100):
        th = r_arm * push * math.cos(th) / k_neck
    assert abs(abs(theta) - th) < 0.02 * th, f"angle {abs(theta)} rad, analytic {th} rad"


def case_two_devices(run):
    """Two devices at once: each has its own servo, state stream and models."""
    hold = run.write("hold.txt", hold_script(1.2))
    run.peer(*spring_2n())
    rc, _, err = run.wait(run.bridge("--device", f"sim:{hold}", "--device", f"sim:{hold}", "--exit-when-done"))
    assert rc == 0, err
    st = run.stats()
    rows = run.trace()
    for d in (0, 1):
        assert st[f"bridge.d{d}.models_taken"] > 100, st
        assert abs(st[f"bridge.d{d}.max_force_n"] - 2.0) < 1e-9, st
        assert sum(1 for r in rows if r["device"] == d) > 1000


def case_replay_plays_the_recorded_hand(run):
    """A recorded trace replayed: the replayed hand passes through the recorded positions in order."""
    run.peer(*spring_2n())
    script = run.write("path.txt", "mode path\nkey 0 0 0 0\nkey 0.4 0.01 0.02 0\nkey 0.8 -0.01 0 0.01\ntail 0\n")
    rc, _, err = run.wait(run.bridge("--device", f"sim:{script}", "--exit-when-done"))
    assert rc == 0, err
    os.rename(run.path("trace.csv"), run.path("recorded.csv"))
    rc, _, err = run.wait(run.bridge("--device", f"replay:{run.path('recorded.csv')}#0", "--exit-when-done"))
    assert rc == 0, err
    recorded = [(r["x_m"], r["y_m"], r["z_m"]) for r in run.trace("recorded.csv")]
    replayed = [(r["x_m"], r["y_m"], r["z_m"]) for r in run.trace()]
    assert len(replayed) > 0.8 * len(recorded)
    index = {p: i for i, p in reversed(list(enumerate(recorded)))}
    last = -1
    for p in replayed:
        assert p in index, f"replayed position {p} was never recorded"
        assert index[p] >= last, "replayed out of order"
        last = index[p]
    assert replayed[-1] == recorded[-1], "the replay stopped early"


def header(msg_type, seq=1, session=0, device=0, version=1, magic=b"PTHB"):
    return magic + struct.pack("<BBBBII", version, msg_type, device, 0, seq, session)


def case_bad_input_refused_and_state_intact(run):
    """Malformed datagrams at the server, a wrong token, a second bridge and bad arguments: each is
    refused with a clear message and what is running carries on."""
    peer = run.peer(*spring_2n())
    bridge = run.bridge("--device", f"sim:{run.write('hold.txt', hold_script(60))}")
    time.sleep(1.0)
    s = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    garbage = [b"", b"x", b"\0" * 15, header(4)[:-1], header(4) + b"\0" * 127,  # STATE one byte short
               header(4, magic=b"XXXX") + b"\0" * 128, header(4, version=9) + b"\0" * 128,
               header(77) + b"\0" * 128, header(4, device=5) + b"\0" * 128, b"\xff" * 1000,
               header(4, session=12345) + b"\0" * 128, header(5) + b"\0" * 184]
    for _ in range(20):
        for g in garbage:
            s.sendto(g, run.sock)
    s.close()
    # A HELLO of another protocol version is answered with a refusal naming the version.
    s = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    s.bind(b"\0partus-bridge-test-%d" % os.getpid())
    s.settimeout(5)
    s.sendto(header(1, version=2) + b"\0" * 336, run.sock)
    answer = s.recv(512)
    s.close()
    assert answer[:4] == b"PTHB" and answer[5] == 3 and struct.unpack_from("<I", answer, 16)[0] == 3, answer[:24]
    assert b"version 2" in answer, answer
    # A second bridge while the first is connected, and one with the wrong token.
    second = run.bridge("--device", f"sim:{run.path('hold.txt')}", tag="2")
    rc2, _, err2 = run.wait(second, 20)
    wrong = run.bridge("--device", f"sim:{run.path('hold.txt')}", token="not-the-token", tag="3")
    rc3, _, err3 = run.wait(wrong, 20)
    time.sleep(0.5)
    bridge.send_signal(signal.SIGTERM)
    rc, _, err = run.wait(bridge)
    peer.send_signal(signal.SIGTERM)
    _, _, perr = run.wait(peer)
    assert rc2 == 2 and "another bridge" in err2, (rc2, err2)
    assert rc3 == 2 and "token" in err3, (rc3, err3)
    assert rc == 0, err
    # The first bridge rendered 2 N throughout: never latched, never lost.
    rows = run.trace()
    rows = [r for r in rows if r["t_s"] > rows[0]["t_s"] + 0.5]
    assert rendering(rows, 2.0), "the running bridge was disturbed"
    assert run.stats()["link.lost"] == 0
    bad = int(perr.split(" bad datagrams")[0].rsplit(", ", 1)[1])
    assert bad >= 20 * (len(garbage) - 1), perr
    # Arguments the bridge refuses, each with its reason, before touching any device.
    bad_script = run.write("bad.txt", "key 0 0 0\n")
    cases = [(["--device", "wiggle:1"], "unknown backend"),
             (["--device", f"sim:{bad_script}"], "bad.txt:1: key needs four numbers"),
             (["--device", "sim:/nonexistent.txt"], "No such file"),
             (["--device", "replay:/nonexistent.csv"], "No such file"),
             (["--device", f"sim:{run.path('hold.txt')}", "--state-rate", "5000"], "state rate 5000"),
             (["--device", "openhaptics"], "libHD.so is not installed")]
    env = dict(os.environ, PARTUS_LIBHD="/nonexistent/libHD.so")
    for args, expect in cases:
        p = subprocess.run([os.path.join(run.bin, "partus-bridge"), "--socket", run.sock, "--token", "t", *args],
                           capture_output=True, text=True, timeout=20, env=env)
        assert p.returncode == 1 and expect in p.stderr, (args, p.returncode, p.stderr)


def case_bad_input_leaves_rendering_intact(run):
    """While garbage arrives at the server, the bridge keeps rendering the spring unlatched."""
    run.peer(*spring_2n())
    bridge = run.bridge("--device", f"sim:{run.write('hold.txt', hold_script(2.0))}", "--exit-when-done")
    time.sleep(0.8)
    s = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    t_from = time.monotonic()
    for i in range(500):
        s.sendto(os.urandom(i % 300), run.sock)
    s.close()
    t_to = time.monotonic()
    rc, _, err = run.wait(bridge)
    assert rc == 0, err
    rows = settled(run.trace(), t_from - 0.1, t_to + 0.3)
    assert rendering(rows, 2.0), "the bridge was disturbed"
    assert run.stats()["link.lost"] == 0


def close_peers(self):
    for p in self.procs:
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)
            p.communicate(timeout=10)
    self.procs = []
    if os.path.exists(self.sock):
        os.unlink(self.sock)


Run.close_peers = close_peers

CASES = [case_force_clamped_at_1e6, case_zero_after_server_killed_and_latched,
         case_silent_server_ramps_then_latches, case_stale_models_rejected,
         case_nan_model_latches_until_armed, case_energy_over_closed_path, case_pushing_the_neck,
         case_two_devices, case_replay_plays_the_recorded_hand, case_bad_input_refused_and_state_intact,
         case_bad_input_leaves_rendering_intact]


def main():
    only = sys.argv[1:]
    failed = 0
    for variant in ("", "asan"):
        for case in CASES:
            name = f"bridge_servo{'_asan' if variant else ''}/{case.__name__[5:]}"
            if only and case.__name__[5:] not in only:
                continue
            run = Run(variant)
            try:
                case(run)
                print(f"PASS {name}", flush=True)
            except Exception as e:  # noqa: BLE001 - every failure is reported as a FAIL line
                failed += 1
                print(f"FAIL {name}: {type(e).__name__}: {e}", flush=True)
            finally:
                run.close()
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
