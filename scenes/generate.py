#!/usr/bin/env python3
"""Writes the OBJ/MTL files of Radiant's scenes. Run from anywhere: python3 scenes/generate.py

The geometry is written for this project: the Cornell box from Cornell's published measurements,
the others built here. Each scene's scene.toml is written by hand and kept beside its files.
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))


class Obj:
    """An OBJ being written: objects of faces (counter-clockwise = front), each with a material."""

    def __init__(self, mtllib):
        self.lines = [f"# Written by scenes/generate.py for Radiant.", f"mtllib {mtllib}"]
        self.count = 0

    def add(self, name, material, vertices, faces):
        self.lines.append(f"o {name}")
        for v in vertices:
            self.lines.append("v " + " ".join(f"{c:.6f}" for c in v))
        self.lines.append(f"usemtl {material}")
        for f in faces:
            self.lines.append("f " + " ".join(str(self.count + i + 1) for i in f))
        self.count += len(vertices)

    def quad(self, name, material, corners):
        self.add(name, material, corners, [(0, 1, 2, 3)])

    def write(self, path):
        with open(path, "w") as out:
            out.write("\n".join(self.lines) + "\n")


def write_mtl(path, materials):
    """materials: list of (name, {key: value-list})."""
    lines = ["# Written by scenes/generate.py for Radiant."]
    for name, keys in materials:
        lines.append(f"newmtl {name}")
        for k, v in keys.items():
            lines.append(f"{k} " + " ".join(f"{x:g}" for x in v))
    with open(path, "w") as out:
        out.write("\n".join(lines) + "\n")


def icosphere(subdivisions, centre, radius, inward=False):
    """Vertices and triangles of a subdivided icosahedron; outward-facing unless inward."""
    t = (1 + math.sqrt(5)) / 2
    verts = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
             (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    verts = [normalise(v) for v in verts]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
             (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(subdivisions):
        cache, new_faces = {}, []

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                cache[key] = len(verts)
                verts.append(normalise(tuple((x + y) / 2 for x, y in zip(verts[a], verts[b]))))
            return cache[key]

        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            new_faces += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = new_faces
    if inward:
        faces = [(a, c, b) for a, b, c in faces]
    return [tuple(centre[i] + radius * v[i] for i in range(3)) for v in verts], faces


def normalise(v):
    n = math.sqrt(sum(c * c for c in v))
    return tuple(c / n for c in v)


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def scale(a, s):
    return tuple(x * s for x in a)


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def box(obj, name, material, lo, hi):
    """An axis-aligned box, faces outward."""
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    v = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
         (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    faces = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 4, 7, 3), (1, 2, 6, 5), (0, 1, 5, 4), (3, 7, 6, 2)]
    obj.add(name, material, v, faces)


def cornell_box():
    """Cornell's measured box (www.graphics.cornell.edu/online/box/data.html), in metres."""
    mm = 0.001
    s = lambda pts: [tuple(c * mm for c in p) for p in pts]
    obj = Obj("cornell-box.mtl")
    obj.quad("floor", "white", s([(552.8, 0, 0), (0, 0, 0), (0, 0, 559.2), (549.6, 0, 559.2)]))
    obj.quad("ceiling", "white", s([(556, 548.8, 0), (556, 548.8, 559.2), (0, 548.8, 559.2), (0, 548.8, 0)]))
    obj.quad("back_wall", "white", s([(549.6, 0, 559.2), (0, 0, 559.2), (0, 548.8, 559.2), (556, 548.8, 559.2)]))
    obj.quad("right_wall", "green", s([(0, 0, 559.2), (0, 0, 0), (0, 548.8, 0), (0, 548.8, 559.2)]))
    obj.quad("left_wall", "red", s([(552.8, 0, 0), (549.6, 0, 559.2), (556, 548.8, 559.2), (556, 548.8, 0)]))
    short = [[(130, 165, 65), (82, 165, 225), (240, 165, 272), (290, 165, 114)],
             [(290, 0, 114), (290, 165, 114), (240, 165, 272), (240, 0, 272)],
             [(130, 0, 65), (130, 165, 65), (290, 165, 114), (290, 0, 114)],
             [(82, 0, 225), (82, 165, 225), (130, 165, 65), (130, 0, 65)],
             [(240, 0, 272), (240, 165, 272), (82, 165, 225), (82, 0, 225)]]
    tall = [[(423, 330, 247), (265, 330, 296), (314, 330, 456), (472, 330, 406)],
            [(423, 0, 247), (423, 330, 247), (472, 330, 406), (472, 0, 406)],
            [(472, 0, 406), (472, 330, 406), (314, 330, 456), (314, 0, 456)],
            [(314, 0, 456), (314, 330, 456), (265, 330, 296), (265, 0, 296)],
            [(265, 0, 296), (265, 330, 296), (423, 330, 247), (423, 0, 247)]]
    for name, block in (("short_block", short), ("tall_block", tall)):
        verts = [p for face in block for p in face]
        obj.add(name, "white", s(verts), [tuple(range(4 * i, 4 * i + 4)) for i in range(5)])
    # The light hangs 0.1 mm below the ceiling so the two never coincide; its winding faces down.
    obj.quad("light", "light", s([(343, 548.7, 227), (343, 548.7, 332), (213, 548.7, 332), (213, 548.7, 227)]))
    obj.write(os.path.join(HERE, "cornell-box", "cornell-box.obj"))
    write_mtl(os.path.join(HERE, "cornell-box", "cornell-box.mtl"), [
        ("white", {"Kd": (0.725, 0.71, 0.68)}),
        ("red", {"Kd": (0.63, 0.065, 0.05)}),
        ("green", {"Kd": (0.14, 0.45, 0.091)}),
        ("light", {"Kd": (0, 0, 0), "Ke": (17, 12, 4)}),
    ])


def furnace():
    """A closed unit sphere facing inwards: diffuse albedo 0.8 that also emits Le = 1."""
    obj = Obj("furnace.mtl")
    verts, faces = icosphere(3, (0, 0, 0), 1.0, inward=True)
    obj.add("sphere", "furnace", verts, faces)
    obj.write(os.path.join(HERE, "furnace", "furnace.obj"))
    write_mtl(os.path.join(HERE, "furnace", "furnace.mtl"), [
        ("furnace", {"Kd": (0.8, 0.8, 0.8), "Ke": (1, 1, 1)}),
    ])


# Veach's MIS scene (thesis fig. 9.2; the layout of Bitterli's "veach-mis"): the camera looks
# down at four plates stacked towards it, and a row of four spheres behind and above them.
VEACH_CAMERA = (0.0, 2.0, 15.0)
VEACH_LOOK_AT = (0.0, -0.8, 2.5)
VEACH_LIGHT_Y, VEACH_LIGHT_Z = 0.5, -1.5
VEACH_LIGHT_X = (-3.75, -1.25, 1.25, 3.75)
VEACH_LIGHT_RADII = (0.0333, 0.1, 0.3, 0.9)
# Plate centres, farthest (roughest) first; each plate is 9 wide and 1.1 deep.
VEACH_PLATES = ((0.0, -1.4, 0.0), (0.0, -1.75, 1.3), (0.0, -2.1, 2.6), (0.0, -2.45, 3.9))
VEACH_PLATE_HALF_WIDTH, VEACH_PLATE_HALF_DEPTH = 4.5, 0.55


def veach_mis():
    """Veach's thesis fig. 9.2 set-up: four plates, each tilted so its mirror direction from the
    camera meets the centre of the row of lights, and four spherical lights of radii
    0.0333 .. 0.9 with equal power (Le ∝ 1/r²), in front of a dim diffuse floor and back wall."""
    obj = Obj("veach-mis.mtl")
    light_centre = (0.0, VEACH_LIGHT_Y, VEACH_LIGHT_Z)
    for i, centre in enumerate(VEACH_PLATES):
        to_camera = normalise(sub(VEACH_CAMERA, centre))
        to_light = normalise(sub(light_centre, centre))
        n = normalise(add(to_camera, to_light))
        along = normalise(cross((1, 0, 0), n))  # in the plate, towards the camera
        hx, hd = VEACH_PLATE_HALF_WIDTH, VEACH_PLATE_HALF_DEPTH
        corners = [add(centre, add(scale((1, 0, 0), sx * hx), scale(along, sd * hd)))
                   for sx, sd in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
        # Order the corners so the front (counter-clockwise) side faces n.
        if dot(cross(sub(corners[1], corners[0]), sub(corners[2], corners[0])), n) < 0:
            corners.reverse()
        obj.quad(f"plate{i}", f"plate{i}", corners)
    for i, (x, r) in enumerate(zip(VEACH_LIGHT_X, VEACH_LIGHT_RADII)):
        verts, faces = icosphere(3, (x, VEACH_LIGHT_Y, VEACH_LIGHT_Z), r)
        obj.add(f"light{i}", f"light{i}", verts, faces)
    obj.quad("floor", "backdrop", [(-12, -4, 8), (12, -4, 8), (12, -4, -6), (-12, -4, -6)])
    obj.quad("back_wall", "backdrop", [(-12, -4, -6), (12, -4, -6), (12, 8, -6), (-12, 8, -6)])
    obj.write(os.path.join(HERE, "veach-mis", "veach-mis.obj"))
    # The plates' BSDFs are set in scene.toml (rough conductors); Kd here is a placeholder.
    mats = [(f"plate{i}", {"Kd": (0.5, 0.5, 0.5)}) for i in range(4)]
    # Equal power Φ = π · 4πr² · Le: Le = 0.5/r² (451 for the smallest, 0.62 for the largest).
    for i, r in enumerate(VEACH_LIGHT_RADII):
        le = 0.5 / r ** 2
        mats.append((f"light{i}", {"Kd": (0, 0, 0), "Ke": (le, le, le)}))
    mats.append(("backdrop", {"Kd": (0.2, 0.2, 0.2)}))
    write_mtl(os.path.join(HERE, "veach-mis", "veach-mis.mtl"), mats)


def many_lights():
    """A 10 × 4 × 10 room with an 8 × 8 grid of small ceiling lights whose radiance spans
    three orders of magnitude (10^-1 .. 10^2), plus two boxes."""
    obj = Obj("many-lights.mtl")
    obj.quad("floor", "white", [(-5, 0, -5), (-5, 0, 5), (5, 0, 5), (5, 0, -5)])
    obj.quad("ceiling", "white", [(-5, 4, -5), (5, 4, -5), (5, 4, 5), (-5, 4, 5)])
    obj.quad("back", "white", [(-5, 0, -5), (5, 0, -5), (5, 4, -5), (-5, 4, -5)])
    obj.quad("left", "red", [(-5, 0, -5), (-5, 4, -5), (-5, 4, 5), (-5, 0, 5)])
    obj.quad("right", "green", [(5, 0, -5), (5, 0, 5), (5, 4, 5), (5, 4, -5)])
    box(obj, "box_a", "white", (-2.5, 0, -2.0), (-0.5, 1.5, 0.0))
    box(obj, "box_b", "white", (1.0, 0, -3.0), (2.5, 2.5, -1.5))
    mats = [("white", {"Kd": (0.7, 0.7, 0.7)}), ("red", {"Kd": (0.6, 0.1, 0.1)}),
            ("green", {"Kd": (0.1, 0.5, 0.1)})]
    k = 0
    for row in range(8):
        for col in range(8):
            x, z = -4.2 + col * 1.2, -4.2 + row * 1.2
            h = 0.1
            # Counter-clockwise seen from below: the lights face down.
            corners = [(x - h, 3.99, z - h), (x + h, 3.99, z - h), (x + h, 3.99, z + h), (x - h, 3.99, z + h)]
            obj.quad(f"light{k:02}", f"light{k:02}", corners)
            le = 0.1 * 10 ** (3 * ((k * 37) % 64) / 63)
            mats.append((f"light{k:02}", {"Kd": (0, 0, 0), "Ke": (le, 0.9 * le, 0.8 * le)}))
            k += 1
    obj.write(os.path.join(HERE, "many-lights", "many-lights.obj"))
    write_mtl(os.path.join(HERE, "many-lights", "many-lights.mtl"), mats)


if __name__ == "__main__":
    for d in ("cornell-box", "furnace", "veach-mis", "many-lights"):
        os.makedirs(os.path.join(HERE, d), exist_ok=True)
    cornell_box()
    furnace()
    veach_mis()
    many_lights()
