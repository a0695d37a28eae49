#!/usr/bin/python3
"""examples/neck_stiffness.py against a real partusd: the stiffness it measures on each axis
(applied torque / steady angle) matches Table 4.5 of the thesis as stored in
assets/data/neck-presets.json, times each requested scale; a viewer token is refused with a
clear message; the session the script opened is gone afterwards."""
import asyncio
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from server_harness import ROOT, TOKENS, Client, Daemon, run_cases  # noqa: E402

EXAMPLE = os.path.join(ROOT, "examples", "neck_stiffness.py")
PRESET = json.load(open(os.path.join(ROOT, "assets", "data", "neck-presets.json")))["presets"]["NM03-table-4.5"]
KEYS = {"flexion": "k_flexion_nm_per_deg", "extension": "k_extension_nm_per_deg",
        "lateral bending": "k_lateral_nm_per_deg", "axial rotation": "k_axial_nm_per_deg"}


async def example(d, *args, role="script"):
    p = await asyncio.create_subprocess_exec(EXAMPLE, "--url", f"ws://127.0.0.1:{d.port}/", "--token", TOKENS[role],
                                             *args, stdout=asyncio.subprocess.PIPE, stderr=asyncio.subprocess.PIPE)
    out, err = await asyncio.wait_for(p.communicate(), 90)
    return p.returncode, out.decode(), err.decode()


async def stiffness_table_matches_thesis():
    with Daemon() as d:
        rc, out, err = await example(d, "--scales", "1,2", "--json")
        rows = [json.loads(line) for line in out.splitlines()]
        assert rc == 0 and len(rows) == 8, (rc, out, err)
        for r in rows:
            thesis = PRESET[KEYS[r["axis"]]] * r["scale"]
            assert abs(r["configured_nm_per_deg"] - thesis) < 1e-12 * thesis, r
            # flexion is the softest axis and the slowest to settle: 0.2 % within the 8 s load
            assert r["steady"] and abs(r["measured_nm_per_deg"] - thesis) <= 2e-3 * thesis, r
        c = await Client.connect(d.url(role="viewer"))
        sessions = (await c.ok("list_sessions"))["sessions"]
        assert [s["session"] for s in sessions] == [1], sessions
        await c.close()


async def table_output():
    with Daemon() as d:
        rc, out, err = await example(d)
        lines = out.splitlines()
        assert rc == 0 and len(lines) == 6 and "measured (N m/deg)" in lines[1], out
        assert [line.split()[0] for line in lines[2:]] == ["flexion", "extension", "lateral", "axial"], lines


async def viewer_is_refused():
    with Daemon() as d:
        rc, out, err = await example(d, role="viewer")
        assert rc != 0 and not out and "role viewer may not run experiments" in err, (rc, out, err)


if __name__ == "__main__":
    run_cases("ctl_example", [stiffness_table_matches_thesis, table_output, viewer_is_refused])
