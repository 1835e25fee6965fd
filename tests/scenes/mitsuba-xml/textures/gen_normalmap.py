"""Write textures/bumps_normal.png, the tangent-space normal map of normalmap.xml:

    python3 tests/scenes/mitsuba-xml/textures/gen_normalmap.py

32 x 32, 8-bit RGB: the normal of the height field h = 0.15 sin(2π·2u) sin(2π·3v) (u right,
v down the image), encoded c = (n + 1)/2 as Mitsuba's `normalmap` reads it (with raw=true).
"""

import math
import pathlib
import zlib
import struct

HERE = pathlib.Path(__file__).resolve().parent
W = H = 32


def png(path, rows):
    """A minimal 8-bit RGB PNG (no dependency beyond zlib)."""
    raw = b"".join(b"\0" + bytes(r) for r in rows)

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, 2, 0, 0, 0))
    data += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    path.write_bytes(data)


rows = []
for y in range(H):
    row = []
    for x in range(W):
        u, v = (x + 0.5) / W, (y + 0.5) / H
        a = 0.15 * 2 * math.pi
        dhdu = a * 2 * math.cos(2 * math.pi * 2 * u) * math.sin(2 * math.pi * 3 * v)
        dhdv = a * 3 * math.sin(2 * math.pi * 2 * u) * math.cos(2 * math.pi * 3 * v)
        n = (-dhdu, -dhdv, 1.0)
        length = math.sqrt(sum(c * c for c in n))
        row += [round(255 * (c / length + 1) / 2) for c in n]
    rows.append(row)
png(HERE / "bumps_normal.png", rows)
