"""Write textures/sky.exr, the envmap of envmap.xml: a 32 x 16 latitude-longitude map (rows
from the zenith, +y, down; columns in Mitsuba's azimuth) with a sky gradient, a warmer half, a
dark ground and a 2 x 2 bright sun, so that orientation errors and poor importance sampling
both show.  python3 textures/make_sky.py"""

import pathlib

import mitsuba as mi
import numpy as np

mi.set_variant("scalar_rgb")
W, H = 32, 16
img = np.zeros((H, W, 3), dtype=np.float32)
for y in range(H):
    for x in range(W):
        t = y / (H - 1)
        sky = np.array([0.3 + 0.5 * t, 0.5 + 0.3 * t, 1.0], dtype=np.float32)
        if x < W // 2:
            sky *= np.array([1.4, 1.0, 0.7], dtype=np.float32)
        if t > 0.55:
            # A ground that varies from texel to texel: no region of the image is constant
            # (where Radiant's pixel variance is 0 and Mitsuba's half-float reference rounds).
            sky = np.array([0.15 + 0.01 * x, 0.12 + 0.02 * y, 0.08 + 0.005 * ((x * 7) % 5)],
                           dtype=np.float32)
        img[y, x] = sky
img[4:6, 5:7] = np.array([300.0, 260.0, 200.0], dtype=np.float32)
mi.Bitmap(img).write(str(pathlib.Path(__file__).resolve().parent / "sky.exr"))
