"""Write the Mitsuba `serialized` meshes of tests/scenes/mitsuba-xml (Mitsuba 3 reads the format
but cannot write it), and the hostile files of malformed/:

    python3 tests/scenes/mitsuba-xml/meshes/gen_serialized.py

Layout (Mitsuba 3.9.1, src/shapes/serialized.cpp): per mesh a little-endian u16 0x041C, u16
version, then a zlib stream of u32 flags, (version 4) a NUL-terminated name, u64 vertex and
triangle counts, positions, normals (0x0001), uvs (0x0002), colours (0x0008) as f32 or f64
(0x2000), u32 index triples; the file ends with each mesh's offset (u64 in version 4, u32 in 3)
and a u32 mesh count. Deterministic: zlib level 9 on fixed data.
"""

import pathlib
import struct
import zlib

HERE = pathlib.Path(__file__).resolve().parent
MALFORMED = HERE.parent / "malformed"

NORMALS, UVS, COLORS, SINGLE, DOUBLE = 0x1, 0x2, 0x8, 0x1000, 0x2000


def pyramid():
    """The square pyramid of pyramid_*.ply, uv = (x + 0.5, z + 0.5)."""
    p = [(-0.5, 0, -0.5), (0.5, 0, -0.5), (0.5, 0, 0.5), (-0.5, 0, 0.5), (0, 1, 0)]
    f = [(0, 1, 2), (0, 2, 3), (3, 2, 4), (2, 1, 4), (1, 0, 4), (0, 3, 4)]
    uv = [(x + 0.5, z + 0.5) for x, _, z in p]
    return p, f, uv


def octahedron():
    """A unit-radius octahedron about (0, 0, 0), vertex normals along the positions (smooth)."""
    p = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
    f = [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4),
         (2, 0, 5), (1, 2, 5), (3, 1, 5), (0, 3, 5)]
    return p, f, [v for v in p]


def payload(version, flags, name, p, f, normals=None, uvs=None, colors=None, nv=None, nf=None):
    fmt = "d" if flags & DOUBLE else "f"
    out = struct.pack("<I", flags)
    if version == 4:
        out += name.encode() + b"\0"
    out += struct.pack("<QQ", len(p) if nv is None else nv, len(f) if nf is None else nf)
    for arr in [p, normals, uvs, colors]:
        if arr is not None:
            out += b"".join(struct.pack("<" + fmt * len(v), *v) for v in arr)
    out += b"".join(struct.pack("<III", *t) for t in f)
    return out


def serialized(version, payloads):
    data, offsets = b"", []
    for body in payloads:
        offsets.append(len(data))
        data += struct.pack("<HH", 0x041C, version) + zlib.compress(body, 9)
    data += b"".join(struct.pack("<Q" if version == 4 else "<I", o) for o in offsets)
    return data + struct.pack("<I", len(offsets))


def main():
    pp, pf, puv = pyramid()
    op, of, on = octahedron()
    colors = [(0.2, 0.4, 0.6)] * len(pp)
    # Version 4: a textured single-precision pyramid (with colours, read past), then a smooth
    # double-precision octahedron.
    v4 = serialized(4, [
        payload(4, SINGLE | UVS | COLORS, "pyramid", pp, pf, uvs=puv, colors=colors),
        payload(4, DOUBLE | NORMALS, "octahedron", op, of, normals=on),
    ])
    # Version 3 (no names, u32 offsets): the octahedron without normals, then the pyramid.
    v3 = serialized(3, [
        payload(3, SINGLE, "", op, of),
        payload(3, SINGLE | NORMALS, "", pp, pf, normals=[(0, 1, 0)] * len(pp)),
    ])
    (HERE / "meshes_v4.serialized").write_bytes(v4)
    (HERE / "meshes_v3.serialized").write_bytes(v3)
    # Hostile files, each loaded by malformed/bad_serialized.xml.
    bad = {
        # Cut inside the first mesh's zlib stream.
        "truncated": v4[:40],
        "bad_header": b"\x1d\x04" + v4[2:],
        "bad_version": v4[:2] + b"\x05\x00" + v4[4:],
        # Claims a million vertices: the stream holds 5.
        "lying_count": serialized(4, [payload(4, SINGLE, "liar", pp, pf, nv=1_000_000)]),
        "garbage_zlib": v4[:4] + bytes((i * 37 + 11) % 256 for i in range(200)),
    }
    for name, data in bad.items():
        (MALFORMED / f"{name}.serialized").write_bytes(data)


if __name__ == "__main__":
    main()
