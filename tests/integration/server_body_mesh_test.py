#!/usr/bin/python3
"""Bone meshes on the wire: partusd on the default labour scene lists a mesh_url for each body
that carries collision meshes (the pelvis's hip bones, the sacrum, the coccyx) and none for the
fetus; each URL serves an OBJ document in the body's frame whose vertex and face counts are the
scene's meshes (checked against `partus anatomy`'s export of the same gynecoid pelvis, a second
path to the same bones), and wrong URLs get a 404 that says what is missing. The scene in the
Visible Human Female pelvis serves that pelvis's bones the same way, read from the anatomy
directory at run time (skipped, with a note, without a mirror of it)."""
import asyncio
import os
import subprocess
import sys
import tempfile
import urllib.error
import json
import math

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from server_harness import BUILD, Client, Daemon, run_cases, still_answers  # noqa: E402


def obj_counts(text):
    v = sum(1 for line in text.splitlines() if line.startswith("v "))
    f = sum(1 for line in text.splitlines() if line.startswith("f "))
    return v, f


def anatomy_counts(*pelvis):
    """Vertex and face counts of a pelvis's bones from partus anatomy's OBJ export."""
    out = tempfile.mkdtemp(prefix="partus-anatomy-")
    subprocess.run([os.path.join(BUILD, "partus"), "anatomy", "--pelvis", *(pelvis or ("gynecoid",)), "--out", out],
                   check=True, capture_output=True, timeout=120)
    counts = {}
    for name in os.listdir(out):
        if name.endswith(".obj"):
            with open(os.path.join(out, name)) as f:
                counts[name[:-4]] = obj_counts(f.read())
    return counts


async def bones_are_served_as_obj():
    with Daemon(scenario="labour-lot.json") as d:
        c = await Client.connect(d.url(role="viewer"))
        await c.ok("subscribe", {"session": 1})
        await c.wait_for(lambda: c.scene() is not None, what="scene")
        bodies = {b["name"]: b for b in c.scene()["bodies"]}
        assert bodies["head"]["mesh_url"] is None and bodies["trunk"]["mesh_url"] is None, bodies["head"]
        assert c.scene()["credit"] is None, "a credit for the procedural pelvis"
        bones = anatomy_counts()
        want = {"pelvis": ["hip_bone_L", "hip_bone_R"], "sacrum": ["sacrum"], "coccyx": ["coccyx"]}
        for body, parts in want.items():
            url = bodies[body]["mesh_url"]
            assert url and url.endswith(".obj"), (body, url)
            status, text = d.http(url)
            got = obj_counts(text)
            expect = tuple(sum(bones[p][k] for p in parts) for k in (0, 1))
            assert status == 200 and got == expect, (body, status, got, expect, sorted(bones))
        for path, why in (("/api/sessions/1/bodies/3.obj", "no mesh for body 3"),
                          ("/api/sessions/9/bodies/0.obj", "no session 9"),
                          ("/api/sessions/1/bodies/x.obj", "not found")):
            try:
                d.http(path)
                raise AssertionError(f"{path} was served")
            except urllib.error.HTTPError as e:
                assert e.code == 404 and why in e.read().decode(), (path, e.code)
        await c.close()
        await still_answers(d)


async def the_visible_human_female_bones_are_served():
    root = os.environ.get("PARTUS_ROOT", ".")
    if not any(os.path.isdir(os.path.join(root, p)) for p in ("assets/anatomy/vhf", "../shared/anatomy/vhf-pelvis")):
        print("note: no Visible Human Female mirror, skipped")
        return
    with Daemon(scenario="labour-lot-vhf.json") as d:
        c = await Client.connect(d.url(role="viewer"))
        await c.ok("subscribe", {"session": 1})
        await c.wait_for(lambda: c.scene() is not None, what="scene")
        bodies = {b["name"]: b for b in c.scene()["bodies"]}
        bones = anatomy_counts("vhf", "--decimated")
        # the licence of the meshes asks for their credit wherever they are shown
        assert "https://doi.org/10.48539/HBM427.CCRP.887, CC BY 4.0" in (c.scene()["credit"] or ""), c.scene()["credit"]
        want = {"pelvis": ["hip_bone_L", "hip_bone_R"], "sacrum": ["sacrum"], "coccyx": ["coccyx"]}
        for body, parts in want.items():
            status, text = d.http(bodies[body]["mesh_url"])
            got = obj_counts(text)
            expect = tuple(sum(bones[p][k] for p in parts) for k in (0, 1))
            assert status == 200 and got == expect, (body, status, got, expect, sorted(bones))
        assert sum(bones[p][1] for parts in want.values() for p in parts) > 10000, bones
        await c.close()
        await still_answers(d)


def chord(size, q, n):
    """Chord through the centre along unit n of the ellipsoid with semi-axes size turned by q."""
    x, y, z, w = q
    # rotate n into the shape frame by the conjugate of q
    vx, vy, vz = n
    tx, ty, tz = 2 * (-y * vz + z * vy), 2 * (-z * vx + x * vz), 2 * (-x * vy + y * vx)
    lx = vx + w * tx + (-y * tz + z * ty)
    ly = vy + w * ty + (-z * tx + x * tz)
    lz = vz + w * tz + (-x * ty + y * tx)
    return 2 / math.sqrt((lx / size[0]) ** 2 + (ly / size[1]) ** 2 + (lz / size[2]) ** 2)


async def the_head_is_drawn_as_its_turned_ellipsoid():
    """The scene gives the head's semi-axes with the turn of its axes, so a viewer draws the term
    head's four diameters (BPD 9.4, OF 11.5, SOB 9.5 at 35 degrees, MV 13.5 cm at 120 degrees)."""
    with Daemon(scenario="labour-lot.json") as d:
        c = await Client.connect(d.url(role="viewer"))
        await c.ok("subscribe", {"session": 1})
        await c.wait_for(lambda: c.scene() is not None, what="scene")
        bodies = {b["name"]: b for b in c.scene()["bodies"]}
        head, trunk = bodies["head"], bodies["trunk"]
        assert head["shape"] == "ellipsoid" and trunk["shape_quat"] == [0, 0, 0, 1], (head, trunk)
        size, q = head["size_m"], head["shape_quat"]
        sag = lambda deg: (0, math.sin(math.radians(deg)), math.cos(math.radians(deg)))
        for n, want in (((1, 0, 0), 0.094), ((0, 0, 1), 0.115), (sag(35), 0.095), (sag(120), 0.135)):
            got = chord(size, q, n)
            assert abs(got - want) < 1e-6, (n, got, want)
        await c.close()


if __name__ == "__main__":
    run_cases("server_body_mesh", [bones_are_served_as_obj, the_visible_human_female_bones_are_served,
                                   the_head_is_drawn_as_its_turned_ellipsoid])
