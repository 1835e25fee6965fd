#!/usr/bin/env python3
"""Writes the glass objects of the glass furnace (tests/tests/glass.rs), flat-shaded (no vertex
normals), fronts outwards: python3 tests/scenes/glass-furnace/generate.py

They sit inside scenes/furnace's unit sphere, in view of its camera (at the origin, looking down
-z): a ball (icosphere, 320 facets), an axis-aligned block (total internal reflection at the
faces perpendicular to the one a ray entered by) and a tilted pane.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "scenes"))
from generate import Obj, box, icosphere  # noqa: E402


def write(name, build):
    obj = Obj(None)
    obj.lines = [f"# Written by tests/scenes/glass-furnace/generate.py for Radiant."]
    build(obj)
    obj.write(os.path.join(HERE, f"{name}.obj"))


write("ball", lambda o: o.add("ball", "glass", *icosphere(2, (-0.3, 0.1, -0.55), 0.25)))
write("block", lambda o: box(o, "block", "glass", (0.1, -0.35, -0.75), (0.45, 0.0, -0.45)))
write("pane", lambda o: o.quad("pane", "pane", [(-0.5, -0.55, -0.35), (-0.1, -0.55, -0.5),
                                               (-0.1, -0.25, -0.5), (-0.5, -0.25, -0.35)]))
