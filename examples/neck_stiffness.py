#!/usr/bin/python3
"""The neck bench of the thesis (section 3.2.3) against a live partusd: the trunk is held, the
scenario's loads turn the head about each anatomical axis in turn (assets/scenarios/neck-bench.json:
+0.2 N m flexion over 0-8 s, -0.2 N m extension over 10-18 s, 1 N m lateral bending over 20-28 s,
0.2 N m axial rotation over 30-38 s), and the steady angle at the end of each load gives the
neck's stiffness (applied torque / steady angle). For each stiffness scale the script sets every axis's stiffness to the scale
times the scenario's value, steps the session to each steady state, and prints the measured
stiffness next to the configured one.

    examples/neck_stiffness.py --url ws://127.0.0.1:8080/ --token TOKEN [--scales 1,2] [--json]

The token needs a role that may control a session (instructor or script). The script works in a
session of its own (load_scenario) and closes it at the end. Only python3-websockets is needed."""
import argparse
import asyncio
import itertools
import json
import math
import os
import sys

import websockets

SCENARIO = "neck-bench.json"
DT_S = 0.001  # the scenario's time step
# axis, its stiffness parameter, the metrics of its angle and of the neck's reaction torque, the
# torque the scenario applies (N m) and the end of that load (s)
AXES = [
    ("flexion", "neck.k_flexion_nm_per_deg", "neck_flexion_rad", "neck_torque_bend_nm", 0.2, 8.0),
    ("extension", "neck.k_extension_nm_per_deg", "neck_flexion_rad", "neck_torque_bend_nm", 0.2, 18.0),
    ("lateral bending", "neck.k_lateral_nm_per_deg", "neck_lateral_rad", "neck_torque_lateral_nm", 1.0, 28.0),
    ("axial rotation", "neck.k_axial_nm_per_deg", "neck_axial_rad", "neck_torque_twist_nm", 0.2, 38.0),
]
SETTLE_S = (0.6, 0.1)  # read twice before the load ends: the angle must have stopped moving
STEADY_REL = 1e-3


class ServerError(Exception):
    def __init__(self, op, error):
        super().__init__(f"{op} refused ({error.get('code')}): {error.get('message')}")


class Session:
    """One partus.v1 connection; requests are sent one at a time and matched by id."""

    def __init__(self, ws):
        self.ws = ws
        self.ids = itertools.count(1)
        self.session = None

    async def call(self, op, **args):
        if self.session is not None and op not in ("hello", "ping", "list_scenarios", "list_sessions",
                                                   "load_scenario", "close_session"):
            args.setdefault("session", self.session)
        rid = next(self.ids)
        await self.ws.send(json.dumps({"id": rid, "op": op, "args": args}))
        while True:
            msg = await asyncio.wait_for(self.ws.recv(), 60)
            if isinstance(msg, bytes):
                continue  # frames: this script reads state by request only
            reply = json.loads(msg)
            if "event" in reply or reply.get("id") not in (rid, None):
                continue
            if reply.get("ok"):
                return reply["result"]
            if reply.get("error", {}).get("code") == "rate_limited":
                await asyncio.sleep(0.1)
                await self.ws.send(json.dumps({"id": rid, "op": op, "args": args}))
                continue
            raise ServerError(op, reply.get("error", {}))

    async def run_to(self, t_s):
        """Steps the paused session up to simulated time t_s."""
        now = (await self.call("get_state"))["time_s"]
        n = int(round((t_s - now) / DT_S))
        while n > 0:
            chunk = min(n, 100000)  # the server's largest step request
            await self.call("step", n=chunk)
            n -= chunk


async def measure(s, scale, configured):
    rows = []
    for axis, path, angle_key, torque_key, torque, load_end in AXES:
        await s.call("reset")  # back to t = 0 with the scenario's parameters
        for _, p, _, _, _, _ in AXES:
            await s.call("set_param", path=p, value=configured[p] * scale)
        readings = []
        for before in SETTLE_S:
            await s.run_to(load_end - before)
            readings.append(await s.call("get_metrics"))
        a0, a1 = (math.degrees(r[angle_key]) for r in readings)
        angle = abs(a1)
        rows.append({"axis": axis, "scale": scale, "torque_nm": torque, "angle_deg": angle,
                     "reaction_nm": abs(readings[-1][torque_key]),
                     "configured_nm_per_deg": configured[path] * scale,
                     "measured_nm_per_deg": torque / angle if angle > 0 else float("inf"),
                     "steady": abs(a1 - a0) <= STEADY_REL * max(abs(a1), 1e-9)})
    return rows


def print_table(rows):
    print(f"{'axis':<16} {'scale':>5} {'torque (N m)':>12} {'reaction (N m)':>14} {'angle (deg)':>12} "
          f"{'configured (N m/deg)':>21} {'measured (N m/deg)':>19} {'error':>8}  steady")
    for r in rows:
        err = (r["measured_nm_per_deg"] - r["configured_nm_per_deg"]) / r["configured_nm_per_deg"]
        print(f"{r['axis']:<16} {r['scale']:>5g} {r['torque_nm']:>12.4g} {r['reaction_nm']:>14.4g} "
              f"{r['angle_deg']:>12.4g} "
              f"{r['configured_nm_per_deg']:>21.4g} {r['measured_nm_per_deg']:>19.4g} {100 * err:>7.3f}%  "
              f"{'yes' if r['steady'] else 'no'}")


async def main(args):
    token = args.token or os.environ.get("PARTUS_TOKEN")
    async with websockets.connect(args.url, subprotocols=["partus.v1"], max_size=2 ** 24,
                                  open_timeout=args.timeout) as ws:
        s = Session(ws)
        hello = await s.call("hello", client="neck_stiffness.py", **({"token": token} if token else {}))
        if "load_scenario" not in hello["ops"]:
            raise SystemExit(f"role {hello['role']} may not run experiments: use an instructor or script token")
        s.session = (await s.call("load_scenario", scenario=SCENARIO))["session"]
        try:
            params = {p["path"]: p["value"] for p in (await s.call("get_params"))["params"]}
            configured = {path: params[path] for _, path, _, _, _, _ in AXES}
            rows = []
            for scale in args.scales:
                rows += await measure(s, scale, configured)
        finally:
            await s.call("close_session", session=s.session)
    if args.json:
        for r in rows:
            print(json.dumps(r))
    else:
        print(f"neck bench, {SCENARIO}, session {s.session} on {args.url}")
        print_table(rows)


def scales(text):
    values = [float(v) for v in text.split(",")]
    if not values or any(not (v > 0 and math.isfinite(v)) for v in values):
        raise argparse.ArgumentTypeError("scales are positive numbers, e.g. 1,2")
    return values


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--url", default=os.environ.get("PARTUS_URL", "ws://127.0.0.1:8080/"))
    ap.add_argument("--token", help="default: $PARTUS_TOKEN")
    ap.add_argument("--scales", type=scales, default=[1.0], help="stiffness scales to measure, e.g. 1,2")
    ap.add_argument("--timeout", type=float, default=10.0)
    ap.add_argument("--json", action="store_true", help="one JSON object per row instead of the table")
    a = ap.parse_args()
    try:
        asyncio.run(main(a))
    except ServerError as e:
        sys.exit(f"neck_stiffness: {e}")
    except (OSError, websockets.WebSocketException, asyncio.TimeoutError) as e:
        sys.exit(f"neck_stiffness: cannot talk to {a.url}: {e}")
