"""Write textures/mask_opacity.png, the opacity of mask.xml:

    python3 tests/scenes/mitsuba-xml/textures/gen_mask.py

16 x 16, 8-bit grey: opaque (255) inside a disk of radius 0.3 about the centre, clear (0) in
a ring around it, and vertical bars of 160 and 0 beyond, so that a mask shows opaque, clear and
partly clear texels (with their bilinear blends) in one quad.
"""

import math
import pathlib
import struct
import zlib

HERE = pathlib.Path(__file__).resolve().parent
W = H = 16


def value(i, j):
    x, y = (i + 0.5) / W - 0.5, (j + 0.5) / H - 0.5
    r = math.hypot(x, y)
    if r < 0.3:
        return 255
    if r < 0.4:
        return 0
    return 160 if (i // 2) % 2 == 0 else 0


def png(path, rows):
    """A minimal 8-bit grey PNG (no dependency beyond zlib)."""
    raw = b"".join(b"\0" + bytes(r) for r in rows)

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, 0, 0, 0, 0))
    data += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    path.write_bytes(data)


png(HERE / "mask_opacity.png", [[value(i, j) for i in range(W)] for j in range(H)])
