"""Render the plugin scenes of tests/scenes/mitsuba-xml with Mitsuba 3 into references/NAME.exr.

    python -m venv venv && venv/bin/pip install mitsuba==3.9.1
    venv/bin/python tests/scenes/mitsuba-xml/references/generate.py [NAME ...]

scalar_rgb variant (no LLVM needed), 16384 spp, seed 0, each scene's own film (32 x 24), with
the box filter (rfilter=box): at the border of so small an image the two renderers' tent
filters weight samples differently (Mitsuba splats only samples inside the film), which moves
the mean by about 0.2%. tests/tests/mitsuba_xml.rs compares Radiant's image means with these.

The scenes with a glass cube resting on the floor (LIFTED: its bottom face in the floor's plane)
are rendered with the cube lifted 1e-3 (block_y=0.351). Mitsuba renders the contact itself
wrongly: a ray leaving either surface is offset by RayEpsilon * (1 + max|p|) ~ 1.7e-4 along the
normal, past the other surface, and which of the two a ray arriving from inside the glass
reports is left to rounding (about half the rays see the floor with no glass interface between,
the others the glass's bottom face with no floor behind it). A gap of 1e-3 its offsets resolve,
and the answer has converged there: the cube-only scene (coplanar.xml) gives image means
0.105367, 0.105384, 0.105387 for gaps of 3e-4, 1e-3, 2e-3, against 0.10601 on the floor and
0.10510 for gaps of 1e-5 and 1e-4. Radiant renders the contact as the limit of a gap shrinking to
zero (docs/mitsuba-import.md, "Coplanar contacts").
"""

import pathlib
import sys

import mitsuba as mi

mi.set_variant("scalar_rgb")

HERE = pathlib.Path(__file__).resolve().parent
# Scene names given on the command line render only those (e.g. `generate.py plastic`).
SCENES = ["obj", "ply", "rectangle", "cube", "sphere", "twosided", "diffuse",
          "conductor", "roughconductor", "area", "constant", "bitmap", "dielectric",
          "thindielectric", "plastic", "roughplastic", "thinlens", "orthographic", "disk",
          "cylinder", "roughdielectric", "point", "spot", "directional", "hide_emitters",
          "direct", "coplanar", "envmap", "serialized", "normalmap", "instance", "mask"]
SPP = 16384
LIFTED = {"dielectric", "roughdielectric", "coplanar"}

for name in [] if sys.argv[1:] == ["filters"] else sys.argv[1:] or SCENES:
    lift = {"block_y": "0.351"} if name in LIFTED else {}
    scene = mi.load_file(str(HERE.parent / f"{name}.xml"), spp=SPP, rfilter="box", **lift)
    image = mi.render(scene, spp=SPP, seed=0)
    mi.util.write_bitmap(str(HERE / f"{name}.exr"), image)
    print(name)

# The pixel filters (tests/tests/mitsuba_xml.rs, pixel by pixel): `cube` with each filter that
# has negative lobes, splatted by both renderers, into references/cube-FILTER.exr (run with
# `generate.py filters`).
FILTERS = ["mitchell", "catmullrom", "lanczos"]
if sys.argv[1:] == ["filters"]:
    for rfilter in FILTERS:
        scene = mi.load_file(str(HERE.parent / "cube.xml"), spp=SPP, rfilter=rfilter)
        image = mi.render(scene, spp=SPP, seed=0)
        mi.util.write_bitmap(str(HERE / f"cube-{rfilter}.exr"), image)
        print(rfilter)
