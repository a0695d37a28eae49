#!/usr/bin/python3
"""The haptic loop against partusd stepping a labour scene: partus-bridge's simulated device
rests its hand on the fetal head (states at 1 kHz, partusd's models at its default 500 Hz) for
HAPTIC_BENCH_SECONDS (default 20) of wall time from the start of labour-lot, at the coarse
levator it ships with and at the thesis's full resolution; and, in the same run, the same bridge
against the analytic server end (partus-bridge-peer, as haptic_bench.sh runs it), so that the
scene's share of the loop's delay reads as a ratio:
  haptic.labour.rtt_ms.p50, .p99, .max       device -> partusd -> device
  haptic.labour.rtf                          partusd's real-time factor meanwhile (1 when it
                                             keeps to the wall clock, as it steps no faster)
  haptic.labour_full.rtt_ms.p50, .p99, .max
  haptic.labour_full.rtf
  haptic.labour_full.rtf_alone               the full scene in partusd with no bridge running
  haptic.analytic.rtt_ms.p50, .p99, .max     the analytic end
  haptic.labour.rtt_p99_over_analytic, haptic.labour_full.rtt_p99_over_analytic"""
import json
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "integration"))
from server_harness import BUILD, ROOT, TOKENS, Daemon  # noqa: E402

SECONDS = float(os.environ.get("HAPTIC_BENCH_SECONDS", "20"))


def scenario_dir(workdir):
    """labour-lot as shipped and at the full resolution, side by side."""
    with open(os.path.join(ROOT, "assets", "scenarios", "labour-lot.json")) as f:
        spec = json.load(f)
    d = os.path.join(workdir, "scenarios")
    os.makedirs(d)
    with open(os.path.join(d, "coarse.json"), "w") as f:
        json.dump(spec, f)
    for t in spec["tissues"]:
        t["anatomy"]["resolution"] = "full"
    with open(os.path.join(d, "full.json"), "w") as f:
        json.dump(spec, f)
    return d


def bridge(workdir, sock, token, name, while_running=None):
    """partus-bridge with a resting hand for SECONDS against the server at sock, calling
    while_running() every second meanwhile; its stats."""
    script = os.path.join(workdir, "rest.txt")
    with open(script, "w") as f:
        f.write(f"mode force\nmass 0.2\ndamping 2\nkey 0 0 0 0\nkey {SECONDS} 0 0 0\ntail 0\n")
    path = os.path.join(workdir, f"{name}.stats")
    p = subprocess.Popen([os.path.join(BUILD, "partus-bridge"), "--socket", sock, "--token", token,
                          "--device", f"sim:{script}", "--state-rate", "1000", "--stats", path, "--exit-when-done"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    while p.poll() is None:
        time.sleep(1)
        if while_running:
            while_running()
    if p.returncode != 0:
        sys.exit(f"haptic_labour_bench: partus-bridge on {name}: {p.stderr.read()}")
    stats = {}
    with open(path) as f:
        for line in f:
            key, value = line.split()
            stats[key] = float(value)
    if stats.get("link.rtt_samples", 0) < 100:
        sys.exit(f"haptic_labour_bench: only {stats.get('link.rtt_samples', 0):.0f} round trips on {name}")
    return stats


def partusd(workdir, scenarios, name, with_bridge=True):
    """The bridge's stats (None without one) and partusd's mean real-time factor (its 0.5 s
    windows, sampled every second after the first quarter of SECONDS) on scenario name."""
    sock = os.path.join(workdir, f"{name}.sock")
    d = Daemon(config={"scenario_dir": scenarios,
                       "haptic": {"socket": sock, "body": "head", "grasp_m": [[0, 0.1, 0]]}},
               scenario=f"{name}.json", workdir=os.path.join(workdir, name + ("" if with_bridge else "-alone")))
    d.start()
    start, rtfs = time.monotonic(), []

    def sample():
        if time.monotonic() - start > SECONDS / 4:
            rtfs.append(d.metric("partus_rtf"))
    try:
        if with_bridge:
            stats = bridge(workdir, sock, TOKENS["bridge"], name, sample)
        else:
            stats = None
            while time.monotonic() - start < SECONDS:
                time.sleep(1)
                sample()
    finally:
        d.stop()
    return stats, sum(rtfs) / len(rtfs)


def analytic(workdir):
    sock = os.path.join(workdir, "peer.sock")
    peer = subprocess.Popen([os.path.join(BUILD, "partus-bridge-peer"), "--socket", sock, "--token", "bench",
                             "--model", "spring", "--k", "300", "--rate", "1000", "--duration", str(SECONDS + 10)],
                            stderr=subprocess.DEVNULL)
    try:
        for _ in range(100):
            if os.path.exists(sock):
                break
            time.sleep(0.05)
        return bridge(workdir, sock, "bench", "analytic")
    finally:
        peer.kill()
        peer.wait()


def main(workdir):
    scenarios = scenario_dir(workdir)
    rtt = {"analytic": analytic(workdir)}
    rtt["labour"], rtf = partusd(workdir, scenarios, "coarse")
    print(f"haptic.labour.rtf {rtf:g}")
    rtt["labour_full"], rtf = partusd(workdir, scenarios, "full")
    print(f"haptic.labour_full.rtf {rtf:g}")
    _, rtf = partusd(workdir, scenarios, "full", with_bridge=False)
    print(f"haptic.labour_full.rtf_alone {rtf:g}")
    for name, s in rtt.items():
        for q in ("p50", "p99", "max"):
            print(f"haptic.{name}.rtt_ms.{q} {s['link.rtt_ms.' + q]:g}")
    for name in ("labour", "labour_full"):
        ratio = rtt[name]["link.rtt_ms.p99"] / rtt["analytic"]["link.rtt_ms.p99"]
        print(f"haptic.{name}.rtt_p99_over_analytic {ratio:.3f}")


with tempfile.TemporaryDirectory(prefix="haptic-labour-") as top:
    main(top)
