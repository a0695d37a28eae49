#!/usr/bin/python3
"""Neck assessment (thesis 3.2.3.11): each assessor's settings and the range of motion the head
reached go to a CSV with the columns of the thesis's results table."""
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from server_harness import Client, Daemon, run_cases, still_answers  # noqa: E402


async def assessor_rows_with_the_range_reached():
    with Daemon() as d:
        c = await Client.connect(d.url(role="instructor"))
        await c.ok("pause")
        await c.ok("set_param", {"path": "neck.k_axial_nm_per_deg", "value": 0.2})
        # the neck bench's loads: 0.2 N m of flexion until 8 s, the same of extension from 10 to 18 s,
        # 0.2 N m of axial rotation from 30 to 38 s; so flexion 20, extension 5, rotation 1 degree
        for _ in range(38):
            await c.ok("step", {"n": 1000})
        r = await c.ok("assessment_record", {"position": "midwife", "comments": 'extension "stiffer", not looser'})
        assert abs(r["flexion_rom_deg"] - 20.0) < 0.1, r
        assert abs(r["extension_rom_deg"] - 5.0) < 0.05, r
        assert abs(r["side_rotation_rom_deg"] - 1.0) < 0.01, r
        assert r["torsion_stiffness_nm_per_deg"] == 0.2 and r["bending_stiffness_nm_per_deg"] == 0.01, r
        # a second assessor after a reset starts from nothing
        await c.ok("reset")
        await c.ok("step", {"n": 100})
        r2 = await c.ok("assessment_record", {"position": "obstetrician"})
        assert r2["flexion_rom_deg"] < r["flexion_rom_deg"] and r2["extension_rom_deg"] == 0, r2
        with open(r["file"], newline="") as f:
            rows = list(csv.reader(f))
        assert rows[0] == ["position", "rotational_damping_nms_per_deg", "torsion_stiffness_nm_per_deg",
                           "torsion_damping_nms_per_deg", "side_rotation_rom_deg", "bending_stiffness_nm_per_deg",
                           "bending_damping_nms_per_deg", "flexion_rom_deg", "extension_rom_deg", "comments"], rows[0]
        assert rows[1][0] == "midwife" and rows[1][9] == 'extension "stiffer", not looser', rows[1]
        assert abs(float(rows[1][7]) - 20.0) < 0.1 and rows[2][0] == "obstetrician", rows
        await c.close()


async def bad_requests_and_roles():
    with Daemon() as d:
        c = await Client.connect(d.url(role="instructor"))
        for args, code in (({}, "bad_args"), ({"position": "x" * 80}, "bad_args"), ({"position": 3}, "bad_args"),
                           ({"position": "midwife", "colour": "red"}, "bad_args")):
            r = await c.call("assessment_record", args)
            assert not r["ok"] and r["error"]["code"] == code, (args, r)
        v = await Client.connect(d.url(role="viewer"))
        r = await v.call("assessment_record", {"position": "student"})
        assert not r["ok"] and r["error"]["code"] == "forbidden", r
        rec = os.path.join(d.dir, "rec")
        assert not os.path.isdir(rec) or not any(n.startswith("assessment") for n in os.listdir(rec)), os.listdir(rec)
        await v.close()
        await c.close()
        await still_answers(d)


if __name__ == "__main__":
    run_cases("server_assessment", [assessor_rows_with_the_range_reached, bad_requests_and_roles])
