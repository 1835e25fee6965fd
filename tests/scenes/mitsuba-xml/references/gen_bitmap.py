"""Render only bitmap.xml's reference (the settings of generate.py, which lists it too)."""
import pathlib
import mitsuba as mi

mi.set_variant("scalar_rgb")
HERE = pathlib.Path(__file__).resolve().parent
scene = mi.load_file(str(HERE.parent / "bitmap.xml"), spp=16384, rfilter="box")
mi.util.write_bitmap(str(HERE / "bitmap.exr"), mi.render(scene, spp=16384, seed=0))
