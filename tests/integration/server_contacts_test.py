#!/usr/bin/python3
"""partusd's CONTACTS block against a real daemon: a ball resting on a floor is held up by
contacts whose normal forces add up to its weight, along the floor's normal, at the floor; a
rigid sphere resting on a block of soft tissue (assets/scenarios/tissue-demo.json) is held up by
the tissue's contact, at the top of the block under the sphere; with more contacts than a frame
carries, the heaviest bodies' contacts are the ones sent, strongest first; and "contacts" is a
subscription field of its own."""
import asyncio
import json
import math
import os
import tempfile

from server_harness import Client, Daemon, run_cases

G = 9.81
GRID = {"body": "floor", "grid": {"size_m": [1, 0, 1], "cells": [20, 0, 20]}}
FLOOR = {"name": "floor", "mass_kg": 1, "fixed": True, "inertia_kg_m2": [1, 1, 1]}


def scenario_dir(name, spec):
    d = tempfile.mkdtemp(prefix="partus-contacts-")
    with open(os.path.join(d, name), "w") as f:
        json.dump(spec, f)
    return d


async def settled_frame(d, steps):
    """Pauses the session, steps it from its start and returns the frame published after it."""
    c = await Client.connect(d.url(role="instructor"))
    await c.ok("subscribe")
    await c.ok("pause")
    await c.ok("reset")
    r = await c.ok("step", {"n": steps})
    await c.wait_for(lambda: c.frames and abs(c.frames[-1]["time"] - r["time_s"]) < 1e-9, 15, "the stepped frame")
    frame, scene = c.frames[-1], c.scene()
    await c.close()
    return frame, scene


async def ball_weight_rests_on_its_contacts():
    mass, radius = 1.3, 0.04
    ball = {"name": "ball", "mass_kg": mass, "linear_damping_ns_per_m": 20, "position_m": [0.013, radius + 0.002, -0.021],
            "shape": {"type": "sphere", "size_m": [radius, 0, 0]}}
    spec = {"name": "ball", "time_step_s": 0.001, "gravity": True, "bodies": [FLOOR, ball], "contact": {"meshes": [GRID]}}
    with Daemon(config={"scenario_dir": scenario_dir("ball.json", spec)}, scenario="ball.json") as d:
        f, scene = await settled_frame(d, 1500)
    names = [b["name"] for b in scene["bodies"]]
    cs = f["contacts"]
    assert cs, "no contact for a ball resting on the floor"
    assert all(names[c["body_a"]] == "ball" and names[c["body_b"]] == "floor" and c["tissue"] is None for c in cs), cs
    total = sum(c["force"] for c in cs)
    assert abs(total - mass * G) < 0.01 * mass * G, f"normal forces add up to {total} N, the ball weighs {mass * G} N"
    bone = f["metrics"][scene["metrics"].index("bone_force_n")]
    assert abs(bone - mass * G) < 0.01 * mass * G, f"the bone_force_n metric is {bone} N, the ball weighs {mass * G} N"
    for c in cs:
        assert abs(c["normal"][1] - 1) < 1e-3, f"normal {c['normal']} is not the floor's"
        assert abs(c["point"][1]) < 2e-3, f"contact point {c['point']} is not at the floor"
        ball_pos = f["poses"][names.index("ball")]
        assert math.hypot(c["point"][0] - ball_pos[0], c["point"][2] - ball_pos[2]) < 5e-3, (c, ball_pos)


async def tissue_contact_carries_the_sphere():
    with open(os.path.join(os.environ.get("PARTUS_ROOT", "."), "assets", "scenarios", "tissue-demo.json")) as fh:
        spec = json.load(fh)
    mass = spec["bodies"][0]["mass_kg"]
    top = spec["tissues"][0]["box"]["hi_m"][1]
    with Daemon(scenario="tissue-demo.json") as d:
        f, scene = await settled_frame(d, 2500)  # at rest on the tissue under its weight, before the load
    names = [b["name"] for b in scene["bodies"]]
    cs = [c for c in f["contacts"] if c["tissue"] is not None]
    assert len(cs) == 1, f["contacts"]
    c = cs[0]
    assert c["tissue"] == 0 and names[c["body_a"]] == "head", c
    assert abs(c["force"] - mass * G) < 0.03 * mass * G, f"the tissue holds {c['force']} N, the sphere weighs {mass * G} N"
    assert c["normal"][1] > 0.99, f"the tissue pushes along {c['normal']}"
    head = f["poses"][names.index("head")]
    assert math.hypot(c["point"][0] - head[0], c["point"][2] - head[2]) < 5e-3, (c["point"], head)
    assert top - 0.005 < c["point"][1] < top, f"contact centroid at y = {c['point'][1]}, the block's top at {top}"
    # one tissue touching one body: its contact is the whole tissue force the metrics report
    metric = f["metrics"][scene["metrics"].index("tissue_force_n")]
    assert abs(metric - c["force"]) < 1e-3 * c["force"], (metric, c["force"])


async def capped_to_the_strongest():
    boxes = [{"name": f"box{i}", "mass_kg": 0.1 * (i + 1), "linear_damping_ns_per_m": 5,
              "position_m": [-0.35 + 0.1 * (i % 8), 0.0201, -0.1 + 0.2 * (i // 8)],
              "shape": {"type": "box", "size_m": [0.03, 0.02, 0.03]}} for i in range(15)]
    spec = {"name": "boxes", "time_step_s": 0.001, "gravity": True, "bodies": [FLOOR] + boxes,
            "contact": {"meshes": [GRID]}}
    with Daemon(config={"scenario_dir": scenario_dir("boxes.json", spec)}, scenario="boxes.json") as d:
        f, scene = await settled_frame(d, 1000)
    names = [b["name"] for b in scene["bodies"]]
    cs = f["contacts"]
    assert len(cs) == 64, f"{len(cs)} contacts sent"
    forces = [c["force"] for c in cs]
    assert forces == sorted(forces, reverse=True), "not strongest first"
    per_box = {}
    for c in cs:
        per_box.setdefault(names[c["body_a"]], []).append(c["force"])
    masses = {b["name"]: b["mass_kg"] for b in boxes}
    # every box's contacts share its weight equally, so the heaviest boxes are sent whole
    heaviest = sorted(masses, key=masses.get, reverse=True)
    whole = [n for n in heaviest if n in per_box and len(per_box[n]) == len(per_box[heaviest[0]])]
    assert whole == heaviest[:len(whole)] and len(whole) >= 10, (whole, per_box.keys())
    for n in whole:
        assert abs(sum(per_box[n]) - masses[n] * G) < 0.01 * masses[n] * G, (n, per_box[n])
    assert heaviest[-1] not in per_box, "the lightest box's contacts were sent before heavier ones"


async def contacts_are_a_field():
    with Daemon(scenario="tissue-demo.json") as d:
        c = await Client.connect(d.url(role="viewer"))
        r = await c.ok("subscribe")
        assert r["fields"] == ["poses", "metrics", "tissues", "contacts"], r
        only = await Client.connect(d.url(role="viewer"))
        r = await only.ok("subscribe", {"fields": ["contacts"]})
        assert r["fields"] == ["contacts"], r
        plain = await Client.connect(d.url(role="viewer"))
        await plain.ok("subscribe", {"fields": ["poses", "metrics"]})
        await asyncio.gather(only.wait_frames(5), plain.wait_frames(5))
        assert all(f["contacts"] is not None and f["poses"] is None and f["tissue"] == [] for f in only.frames)
        assert all(f["contacts"] is None for f in plain.frames)
        bad = await c.call("subscribe", {"fields": ["contact"]})
        assert not bad["ok"] and bad["error"]["code"] == "bad_args" and "contacts" in bad["error"]["message"], bad
        # the refused subscription left the old one in place
        await c.wait_frames(3)
        assert c.frames[-1]["contacts"] is not None
        for x in (c, only, plain):
            await x.close()


if __name__ == "__main__":
    run_cases("server_contacts", [contacts_are_a_field, ball_weight_rests_on_its_contacts,
                                  tissue_contact_carries_the_sphere, capped_to_the_strongest])
