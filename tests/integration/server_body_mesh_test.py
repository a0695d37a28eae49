#!/usr/bin/python3
"""Bone meshes on the wire: partusd on the default labour scene lists a mesh_url for each body
that carries collision meshes (the pelvis's hip bones, the sacrum, the coccyx) and none for the
fetus; each URL serves an OBJ document in the body's frame whose vertex and face counts are the
scene's meshes (checked against `partus anatomy`'s export of the same gynecoid pelvis, a second
path to the same bones), and wrong URLs get a 404 that says what is missing."""
import asyncio
import os
import subprocess
import sys
import tempfile
import urllib.error
import json

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from server_harness import BUILD, Client, Daemon, run_cases, still_answers  # noqa: E402


def obj_counts(text):
    v = sum(1 for line in text.splitlines() if line.startswith("v "))
    f = sum(1 for line in text.splitlines() if line.startswith("f "))
    return v, f


def anatomy_counts():
    """Vertex and face counts of the gynecoid bones from partus anatomy's OBJ export."""
    out = tempfile.mkdtemp(prefix="partus-anatomy-")
    subprocess.run([os.path.join(BUILD, "partus"), "anatomy", "--pelvis", "gynecoid", "--out", out],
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


if __name__ == "__main__":
    run_cases("server_body_mesh", [bones_are_served_as_obj])
