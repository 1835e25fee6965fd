"""Render the plugin scenes of tests/scenes/mitsuba-xml with Mitsuba 3 into references/NAME.exr.

    python -m venv venv && venv/bin/pip install mitsuba==3.9.1
    venv/bin/python tests/scenes/mitsuba-xml/references/generate.py [NAME ...]

scalar_rgb variant (no LLVM needed), 16384 spp, seed 0, each scene's own film (32 x 24), with
the box filter (rfilter=box): at the border of so small an image the two renderers' tent
filters weight samples differently (Mitsuba splats only samples inside the film), which moves
the mean by about 0.2%. tests/tests/mitsuba_xml.rs compares Radiant's image means with these.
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
          "direct", "envmap", "serialized", "normalmap"]
SPP = 16384

for name in [] if sys.argv[1:] == ["filters"] else sys.argv[1:] or SCENES:
    scene = mi.load_file(str(HERE.parent / f"{name}.xml"), spp=SPP, rfilter="box")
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
