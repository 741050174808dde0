#!/usr/bin/env python3
"""make_scenes.py: write envmap's OBJ/MTL test scenes into scenes/.

usage: python3 tools/make_scenes.py [OUTDIR]     (default: scenes/ next to tools/)

Writes lecture-room, cornell-box, textured-room and lit-room (.obj + .mtl) and the PNG
textures under textures/.  Python 3 standard library only and deterministic:
the same bytes on every run and machine (coordinates are rounded to 6
decimals, the sphere is built with square roots only, and the PNGs use
uncompressed deflate blocks, so no zlib version can change them).  The files
committed in scenes/ are this script's output; edit the script, not them.

Conventions, in every scene: +Y is up; a face is counter-clockwise seen from
the side its normal points to, and every normal points into the free space
where a probe would sit (into the room for walls, out of each object).
"""

import os
import struct
import sys
import zlib

# ---------------------------------------------------------------- vectors

def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def scale(a, s):
    return tuple(x * s for x in a)


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0])


def normalize(a):
    n = sum(x * x for x in a) ** 0.5
    return tuple(x / n for x in a)


def num(x):
    """A coordinate as text: at most 6 decimals, no trailing zeros, no -0."""
    s = "%.6f" % x
    s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def nums(t):
    return " ".join(num(x) for x in t)


def rect(centre, u, v):
    """Corners of the rectangle centre +- u +- v, counter-clockwise around
    the normal u x v (seen from the side u x v points to)."""
    return [add(add(centre, scale(u, su)), scale(v, sv))
            for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1))]


X, Y, Z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)


def box_faces(lo, hi):
    """The six faces of an axis-aligned box, normals pointing out."""
    c = scale(add(lo, hi), 0.5)
    h = scale(sub(hi, lo), 0.5)
    hx, hy, hz = scale(X, h[0]), scale(Y, h[1]), scale(Z, h[2])
    return [rect(add(c, hx), hy, hz), rect(sub(c, hx), hz, hy),   # +X, -X
            rect(add(c, hy), hz, hx), rect(sub(c, hy), hx, hz),   # +Y, -Y
            rect(add(c, hz), hx, hy), rect(sub(c, hz), hy, hx)]   # +Z, -Z


def room_walls(lo, hi):
    """The six walls of a box room, normals pointing into the room, in the
    order +X, -X, +Y, -Y, +Z, -Z (the wall at the + or - end of that axis)."""
    return [list(reversed(f)) for f in box_faces(lo, hi)]


def icosphere(centre, radius, levels):
    """A geodesic sphere: an icosahedron split `levels` times, vertices on
    the sphere, faces counter-clockwise seen from outside."""
    p = (1.0 + 5.0 ** 0.5) / 2.0
    verts = [normalize(v) for v in (
        (-1, p, 0), (1, p, 0), (-1, -p, 0), (1, -p, 0),
        (0, -1, p), (0, 1, p), (0, -1, -p), (0, 1, -p),
        (p, 0, -1), (p, 0, 1), (-p, 0, -1), (-p, 0, 1))]
    tris = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11),
            (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6), (7, 1, 8),
            (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9),
            (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(levels):
        mid = {}

        def midpoint(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                verts.append(normalize(scale(add(verts[a], verts[b]), 0.5)))
                mid[key] = len(verts) - 1
            return mid[key]

        new = []
        for a, b, c in tris:
            ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
            new += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        tris = new
    return [[add(centre, scale(verts[i], radius)) for i in t] for t in tris]


def prism(centre_bottom, radius, height, sides):
    """A closed upright prism (a column) with a regular polygon base."""
    # The corners of a hexagon need only sqrt(3)/2; keep to sides == 6 so the
    # output does not depend on the platform's sin/cos.
    assert sides == 6
    s3 = 3.0 ** 0.5 / 2.0
    ring = [(1, 0), (0.5, s3), (-0.5, s3), (-1, 0), (-0.5, -s3), (0.5, -s3)]
    x0, y0, z0 = centre_bottom
    bottom = [(x0 + radius * c, y0, z0 - radius * s) for c, s in ring]
    top = [(x, y0 + height, z) for x, _, z in bottom]
    # ring runs counter-clockwise seen from above (+Y): x = c, z = -s.
    faces = [top, list(reversed(bottom))]
    for i in range(sides):
        j = (i + 1) % sides
        faces.append([bottom[i], bottom[j], top[j], top[i]])
    return faces


# ---------------------------------------------------------------- OBJ / MTL

class Obj:
    """Collects an OBJ file.  Each object's vertices are written just before
    its faces; positions (and texture coordinates, normals) are shared within
    an object, so a closed mesh is closed by index too."""

    def __init__(self, header, mtllib):
        self.lines = ["# " + l if l else "#" for l in header]
        self.lines += ["", "mtllib " + mtllib]
        self.count = {"v": 0, "vt": 0, "vn": 0}
        self.tris = 0

    def begin(self, name, comment=None):
        self.obj_name = name
        self.comment = comment
        self.index = {"v": {}, "vt": {}, "vn": {}}
        self.attr_lines = []
        self.face_lines = []
        self.group = self.material = None

    def _ref(self, kind, values):
        key = nums(values)
        table = self.index[kind]
        if key not in table:
            self.count[kind] += 1
            table[key] = self.count[kind]
            self.attr_lines.append("%s %s" % (kind, key))
        return table[key]

    def face(self, group, material, points, uvs=None, normal=None):
        if group != self.group:
            self.face_lines.append("g " + group)
            self.group = group
            self.material = None
        if material != self.material:
            self.face_lines.append("usemtl " + material)
            self.material = material
        refs = []
        n = self._ref("vn", normal) if normal else None
        for i, p in enumerate(points):
            r = str(self._ref("v", p))
            if uvs:
                r += "/%d" % self._ref("vt", uvs[i])
            if n:
                r += ("/" if uvs else "//") + str(n)
            refs.append(r)
        self.face_lines.append("f " + " ".join(refs))
        self.tris += len(points) - 2

    def end(self):
        self.lines.append("")
        if self.comment:
            self.lines += ["# " + l for l in self.comment]
        self.lines.append("o " + self.obj_name)
        self.lines += self.attr_lines + self.face_lines

    def text(self):
        return "\n".join(self.lines) + "\n"


def mtl_text(header, materials):
    out = ["# " + l if l else "#" for l in header]
    for m in materials:
        out.append("")
        for c in m.get("comment", []):
            out.append("# " + c)
        out.append("newmtl " + m["name"])
        out.append("Kd " + nums(m.get("Kd", (0, 0, 0))))
        out.append("Ks " + nums(m.get("Ks", (0, 0, 0))))
        out.append("Ke " + nums(m.get("Ke", (0, 0, 0))))
        out.append("Ns " + num(m.get("Ns", 1)))
        out.append("d 1")
        out.append("illum %d" % m.get("illum", 1))
        if "map_Kd" in m:
            out.append("map_Kd " + m["map_Kd"])
    return "\n".join(out) + "\n"


def kd_text(kd):
    return "Kd " + nums(kd)


# ---------------------------------------------------------------- PNG

def png_bytes(width, height, pixel):
    """An 8-bit RGB PNG; pixel(col, row) -> (r, g, b), row 0 at the top.
    The zlib stream is built from stored (uncompressed) deflate blocks, so
    the bytes do not depend on the zlib library's compressor."""
    raw = bytearray()
    for row in range(height):
        raw.append(0)                                   # filter: none
        for col in range(width):
            raw += bytes(pixel(col, row))
    z = bytearray(b"\x78\x01")
    for i in range(0, len(raw), 65535):
        block = raw[i:i + 65535]
        final = 1 if i + 65535 >= len(raw) else 0
        z += struct.pack("<BHH", final, len(block), len(block) ^ 0xFFFF)
        z += block
    z += struct.pack(">I", zlib.adler32(bytes(raw)))

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) +
            chunk(b"IDAT", bytes(z)) + chunk(b"IEND", b""))


def checker_pixel(col, row):
    """64x64: 8x8 squares of 8 px, light and dark."""
    return (224, 224, 216) if (col // 8 + row // 8) % 2 == 0 else (48, 48, 56)


def bricks_pixel(col, row):
    """64x64: four courses of bricks 32 x 16 px with 2 px mortar, every
    other course shifted by half a brick; each brick a slightly different red
    (a fixed table, no randomness).  Tiles seamlessly."""
    course = row // 16
    shifted = col + (16 if course % 2 else 0)
    if row % 16 < 2 or shifted % 32 < 2:
        return (196, 192, 180)                          # mortar
    brick = course * 2 + (shifted // 32) % 2
    shade = (0, 14, -10, 6, -16, 10, -4, 18)[brick]
    return (150 + shade, 60 + shade // 2, 44 + shade // 3)


def uvgrid_pixel(col, row):
    """64x64: red rises with u (left to right), green with v (bottom to top,
    as OBJ's vt), a white line every 16 px: shows orientation and mirroring."""
    if col % 16 == 0 or row % 16 == 0:
        return (255, 255, 255)
    u = (col + 0.5) / 64
    v = 1 - (row + 0.5) / 64
    return (int(u * 255 + 0.5), int(v * 255 + 0.5), 64)


# ---------------------------------------------------------------- lecture room

# Wall Kd values: multiples of 1/8, exact in binary16 and binary32.
LECTURE_WALLS = [  # (axis label, centre seen from the origin, name, Kd)
    ("+X", (2, 0, 0), "wall_red", (0.75, 0.125, 0.125)),
    ("-X", (-2, 0, 0), "wall_green", (0.125, 0.75, 0.125)),
    ("+Y", (0, 1.5, 0), "ceiling_white", (0.875, 0.875, 0.875)),
    ("-Y", (0, -1.5, 0), "floor_grey", (0.5, 0.5, 0.5)),
    ("+Z", (0, 0, 2), "wall_blue", (0.125, 0.125, 0.75)),
    ("-Z", (0, 0, -2), "wall_yellow", (0.75, 0.75, 0.125)),
]
LECTURE_GROUPS = ["wall_px", "wall_nx", "ceiling", "floor", "wall_pz", "wall_nz"]


def lecture_shell(obj, lo, hi):
    """The object "room": six single-quad walls with LECTURE_WALLS' materials."""
    obj.begin("room", ["The shell: six walls, one quad each."])
    for wall, group, (_, _, mat, _) in zip(room_walls(lo, hi), LECTURE_GROUPS, LECTURE_WALLS):
        obj.face(group, mat, wall)
    obj.end()


def lecture_wall_materials():
    what = {"+Y": "the ceiling (+Y)", "-Y": "the floor (-Y)"}
    return [dict(name=name, Kd=kd, comment=[what.get(axis, "the %s wall" % axis)])
            for axis, _, name, kd in LECTURE_WALLS]


def lecture_room():
    lo, hi = (-2.0, -1.5, -2.0), (2.0, 1.5, 2.0)
    header = [
        "lecture-room.obj: the setting of the environment-mapping lecture, a",
        "closed box room seen from its centre.  Generated by",
        "tools/make_scenes.py: edit that, not this file.",
        "",
        "Units: metres.  +Y is up.  The room is 4 x 3 x 4 m: x -2..2, y -1.5..1.5,",
        "z -2..2, so its centre is the origin.  Suggested probe: 0 0 0.",
        "",
        "Winding: faces are counter-clockwise seen from inside the room, i.e.",
        "normals point into the room.  The shell (object room) is closed: every",
        "edge is shared by exactly two of its faces.  The objects in the room are",
        "closed too and counter-clockwise seen from outside them (normals point",
        "out of the object, again into the room's free space).",
        "",
        "Wall colours (Kd, exact; multiples of 1/8, so exact in binary16 and",
        "binary32; Ke 0, Ks 0 on every wall), and the wall centre:",
    ]
    for axis, c, name, kd in LECTURE_WALLS:
        header.append("  %-3s %-11s %-14s %s" % (axis, "(%s)" % nums(c), name, kd_text(kd)))
    header += [
        "",
        "Clear view: from the origin every direction with cube-face coordinates",
        "max(|s_c|, |t_c|) / |m_a| <= 0.5 about an axis (a square cone of half-width",
        "atan(0.5) = 26.57 degrees, the central half of a cube face) reaches that",
        "axis's wall and nothing else: the light, the mirror and the objects all",
        "lie outside these six cones.  So the texel looking at a wall centre sees",
        "exactly that wall's Kd in an albedo bake.",
        "",
        "Also in the room: a ceiling light (quad 1 cm below the ceiling, Kd 0,",
        "Ke 15 15 15), a mirror on the -X wall (illum 3, Ks 1, Kd 0), a box, a",
        "geodesic sphere and a hexagonal column standing on the floor in three",
        "corners of the room.",
    ]
    obj = Obj(header, "lecture-room.mtl")

    lecture_shell(obj, lo, hi)

    obj.begin("ceiling_light",
              ["1.2 x 0.6 m, 1 cm below the ceiling, off the ceiling's centre;",
               "faces down."])
    obj.face("ceiling_light", "light", rect((0.0, 1.49, 1.15), scale(X, 0.6), scale(Z, 0.3)))
    obj.end()

    obj.begin("mirror",
              ["0.7 x 1.0 m, 1 cm in front of the -X (green) wall, off its centre;",
               "faces +X."])
    obj.face("mirror", "mirror", rect((-1.99, 0.1, 1.45), scale(Y, 0.5), scale(Z, 0.35)))
    obj.end()

    obj.begin("box", ["0.6 m cube on the floor in the +X -Z corner."])
    for f in box_faces((0.9, -1.5, -1.5), (1.5, -0.9, -0.9)):
        obj.face("box", "box_purple", f)
    obj.end()

    obj.begin("sphere",
              ["Geodesic sphere, radius 0.4 m (320 triangles), resting on the floor in",
               "the -X -Z corner."])
    tris = icosphere((0.0, 0.0, 0.0), 0.4, 2)
    lift = -1.5 - min(p[1] for t in tris for p in t)     # rest on the floor
    for t in tris:
        obj.face("sphere", "sphere_orange", [add(p, (-1.1, lift, -1.1)) for p in t])
    obj.end()

    obj.begin("column",
              ["Hexagonal column, radius 0.25 m, 2 m tall, in the +X +Z corner."])
    for f in prism((1.2, -1.5, 1.2), 0.25, 2.0, 6):
        obj.face("column", "column_teal", f)
    obj.end()

    mats = lecture_wall_materials()
    mats += [
        dict(name="light", Kd=(0, 0, 0), Ke=(15, 15, 15),
             comment=["ceiling area light: emits, reflects nothing"]),
        dict(name="mirror", Kd=(0, 0, 0), Ks=(1, 1, 1), Ns=1000, illum=3,
             comment=["perfect mirror"]),
        dict(name="box_purple", Kd=(0.5, 0.25, 0.75)),
        dict(name="sphere_orange", Kd=(0.875, 0.5, 0.125)),
        dict(name="column_teal", Kd=(0.25, 0.625, 0.625)),
    ]
    mtl = mtl_text(["lecture-room.mtl: materials of lecture-room.obj.",
                    "Generated by tools/make_scenes.py: edit that, not this file."], mats)
    return obj, mtl


# ---------------------------------------------------------------- Cornell box

# Cornell University Program of Computer Graphics, "Cornell Box Data",
# http://www.graphics.cornell.edu/online/box/data.html (millimetres).
CORNELL = [  # (object, material, published quads)
    ("floor", "white", [[(552.8, 0.0, 0.0), (0.0, 0.0, 0.0),
                         (0.0, 0.0, 559.2), (549.6, 0.0, 559.2)]]),
    ("back_wall", "white", [[(549.6, 0.0, 559.2), (0.0, 0.0, 559.2),
                             (0.0, 548.8, 559.2), (556.0, 548.8, 559.2)]]),
    ("right_wall", "green", [[(0.0, 0.0, 559.2), (0.0, 0.0, 0.0),
                              (0.0, 548.8, 0.0), (0.0, 548.8, 559.2)]]),
    ("left_wall", "red", [[(552.8, 0.0, 0.0), (549.6, 0.0, 559.2),
                           (556.0, 548.8, 559.2), (556.0, 548.8, 0.0)]]),
    ("short_block", "white", [
        [(130.0, 165.0, 65.0), (82.0, 165.0, 225.0), (240.0, 165.0, 272.0), (290.0, 165.0, 114.0)],
        [(290.0, 0.0, 114.0), (290.0, 165.0, 114.0), (240.0, 165.0, 272.0), (240.0, 0.0, 272.0)],
        [(130.0, 0.0, 65.0), (130.0, 165.0, 65.0), (290.0, 165.0, 114.0), (290.0, 0.0, 114.0)],
        [(82.0, 0.0, 225.0), (82.0, 165.0, 225.0), (130.0, 165.0, 65.0), (130.0, 0.0, 65.0)],
        [(240.0, 0.0, 272.0), (240.0, 165.0, 272.0), (82.0, 165.0, 225.0), (82.0, 0.0, 225.0)]]),
    ("tall_block", "white", [
        [(423.0, 330.0, 247.0), (265.0, 330.0, 296.0), (314.0, 330.0, 456.0), (472.0, 330.0, 406.0)],
        [(423.0, 0.0, 247.0), (423.0, 330.0, 247.0), (472.0, 330.0, 406.0), (472.0, 0.0, 406.0)],
        [(472.0, 0.0, 406.0), (472.0, 330.0, 406.0), (314.0, 330.0, 456.0), (314.0, 0.0, 456.0)],
        [(314.0, 0.0, 456.0), (314.0, 330.0, 456.0), (265.0, 330.0, 296.0), (265.0, 0.0, 296.0)],
        [(265.0, 0.0, 296.0), (265.0, 330.0, 296.0), (423.0, 330.0, 247.0), (423.0, 0.0, 247.0)]]),
]
CORNELL_CEILING = [(556.0, 548.8, 0.0), (556.0, 548.8, 559.2),
                   (0.0, 548.8, 559.2), (0.0, 548.8, 0.0)]
CORNELL_LIGHT = [(343.0, 548.8, 227.0), (343.0, 548.8, 332.0),
                 (213.0, 548.8, 332.0), (213.0, 548.8, 227.0)]
CORNELL_PROBE = (278.0, 274.4, 160.0)


def cornell_box():
    header = [
        "cornell-box.obj: the Cornell box.  Generated by tools/make_scenes.py:",
        "edit that, not this file.",
        "",
        "Geometry: the Cornell University Program of Computer Graphics \"Cornell",
        "Box Data\" (http://www.graphics.cornell.edu/online/box/data.html), every",
        "published vertex as published, in the published order, in millimetres as",
        "published.  +Y is up; the box is open at z = 0, where the published",
        "camera stands (278 273 -800, looking +Z).  The walls are not quite square",
        "(the floor is 552.8/549.6 wide, the ceiling 556) and the left wall is",
        "slightly non-planar, as published; the blocks have no bottom faces.",
        "The published faces are counter-clockwise seen from inside the box (walls)",
        "and from outside the blocks: normals point into the free space.",
        "",
        "One change: the light lies in the plane of the ceiling (y = 548.8), so the",
        "ceiling is cut into a 3 x 3 grid (x at 213 and 343, z at 227 and 332) and",
        "its middle cell left out: the light fills that opening at its published",
        "position instead of overlapping the ceiling.",
        "",
        "Colours: the data give reflectance spectra; these are the commonly used",
        "RGB approximations of B. Bitterli's version of the scene (Rendering",
        "Resources, for Tungsten, Mitsuba and PBRT): white Kd 0.725 0.71 0.68,",
        "red Kd 0.63 0.065 0.05, green Kd 0.14 0.45 0.091, light Ke 17 12 4, Kd 0.",
        "Red is the left wall (x = 556) and green the right wall (x = 0) as seen",
        "from the camera.",
        "",
        "Suggested probe: %s: on the camera's axis at mid-height, 109 mm" % nums(CORNELL_PROBE),
        "above the short block, which is the nearest surface.  The centre of the",
        "box's bounds, 278 274.4 279.6, is only 12 mm from the tall block.",
    ]
    obj = Obj(header, "cornell-box.mtl")
    for name, mat, quads in CORNELL[:1]:
        obj.begin(name)
        for q in quads:
            obj.face(name, mat, q)
        obj.end()

    obj.begin("ceiling", ["The published ceiling quad as a 3 x 3 grid without its middle cell."])
    xs, zs = (0.0, 213.0, 343.0, 556.0), (0.0, 227.0, 332.0, 559.2)
    for i in range(3):
        for j in range(3):
            if i == 1 and j == 1:
                continue
            x0, x1, z0, z1 = xs[i], xs[i + 1], zs[j], zs[j + 1]
            # same corner order as the published ceiling (normal -Y)
            obj.face("ceiling", "white", [(x1, 548.8, z0), (x1, 548.8, z1),
                                          (x0, 548.8, z1), (x0, 548.8, z0)])
    obj.end()

    obj.begin("light", ["The published light, 130 x 105 mm, facing down."])
    obj.face("light", "light", CORNELL_LIGHT)
    obj.end()

    for name, mat, quads in CORNELL[1:]:
        obj.begin(name)
        for q in quads:
            obj.face(name, mat, q)
        obj.end()

    mats = [
        dict(name="white", Kd=(0.725, 0.71, 0.68),
             comment=["floor, ceiling, back wall, both blocks"]),
        dict(name="red", Kd=(0.63, 0.065, 0.05), comment=["left wall"]),
        dict(name="green", Kd=(0.14, 0.45, 0.091), comment=["right wall"]),
        dict(name="light", Kd=(0, 0, 0), Ke=(17, 12, 4),
             comment=["the ceiling light: emits, reflects nothing"]),
    ]
    mtl = mtl_text([
        "cornell-box.mtl: materials of cornell-box.obj.  Generated by",
        "tools/make_scenes.py: edit that, not this file.",
        "RGB approximations of the published reflectance spectra, as commonly",
        "used (B. Bitterli's Tungsten, Mitsuba and PBRT versions of the scene)."], mats)
    return obj, mtl


# ---------------------------------------------------------------- textured room

def textured_room():
    lo, hi = (-2.0, 0.0, -2.0), (2.0, 2.5, 2.0)
    header = [
        "textured-room.obj: a small room exercising map_Kd, vt, vn and relative",
        "indices.  Generated by tools/make_scenes.py: edit that, not this file.",
        "",
        "Units: metres.  +Y is up.  The room is 4 x 2.5 x 4 m: x -2..2, y 0..2.5,",
        "z -2..2 (the floor at y = 0).  Suggested probe: 0 1.25 0, its centre.",
        "",
        "Winding: counter-clockwise seen from inside the room (normals into the",
        "room); the crate is counter-clockwise seen from outside.  vt follows OBJ:",
        "v = 0 is the bottom row of the image; textures repeat (the MTL default).",
        "",
        "Faces: the walls use v//vn or v/vt/vn; the crate uses v/vt with negative",
        "(relative) indices; the light and the painting use v and v/vt.",
        "  floor (-Y)     floor_checker  map_Kd textures/checker.png, 2 x 2 tiles",
        "  -Z wall        wall_bricks    map_Kd textures/bricks.png, 2 x 1.25 tiles",
        "  +X wall        wall_sand      Kd 0.75 0.625 0.5",
        "  -X wall        wall_sage      Kd 0.5 0.625 0.5",
        "  +Z wall        wall_sky       Kd 0.5 0.625 0.75",
        "  ceiling (+Y)   ceiling_white  Kd 0.875 0.875 0.875",
        "  ceiling light  light          Ke 12 12 12, Kd 0 (1 x 1 m, 1 cm below the ceiling)",
        "  painting       painting_uv    map_Kd textures/uv-grid.png, once, on the +X wall",
        "  crate          crate_checker  map_Kd textures/checker.png tinted by Kd",
    ]
    obj = Obj(header, "textured-room.mtl")
    walls = room_walls(lo, hi)
    inward = [(-1, 0, 0), (1, 0, 0), (0, -1, 0), (0, 1, 0), (0, 0, -1), (0, 0, 1)]

    obj.begin("room", ["The shell: six walls, one quad each."])
    # floor: u along +x, v along -z; 2 tiles across 4 m.
    floor = walls[3]
    obj.face("floor", "floor_checker", floor,
             uvs=[((p[0] + 2) / 2, (2 - p[2]) / 2) for p in floor], normal=inward[3])
    # back wall (-Z), seen from inside: u along +x, v up; 2 x 1.25 tiles.
    back = walls[5]
    obj.face("wall_nz", "wall_bricks", back,
             uvs=[((p[0] + 2) / 2, p[1] / 2) for p in back], normal=inward[5])
    for i, group, mat in ((0, "wall_px", "wall_sand"), (1, "wall_nx", "wall_sage"),
                          (4, "wall_pz", "wall_sky"), (2, "ceiling", "ceiling_white")):
        obj.face(group, mat, walls[i], normal=inward[i])
    obj.end()

    obj.begin("ceiling_light", ["1 x 1 m, centred, 1 cm below the ceiling, facing down."])
    obj.face("ceiling_light", "light", rect((0.0, 2.49, 0.0), scale(X, 0.5), scale(Z, 0.5)))
    obj.end()

    obj.begin("painting",
              ["1.5 x 1 m, 1 cm in front of the +X wall, facing -X.  Seen from the",
               "room, u runs along +Z (to the right) and v up: the image is upright",
               "and not mirrored."])
    q = rect((1.99, 1.4, 0.0), scale(Z, 0.75), scale(Y, 0.5))   # normal z x y = -x
    obj.face("painting", "painting_uv", q, uvs=[(0, 0), (1, 0), (1, 1), (0, 1)])
    obj.end()

    # The crate: written by hand with relative indices, 4 v and 4 vt per face.
    obj.lines += ["", "# 0.6 m crate on the floor; every face textured once (vt 0..1),",
                  "# written with negative (relative) indices.", "o crate", "g crate",
                  "usemtl crate_checker"]
    for f in box_faces((-1.5, 0.0, 0.9), (-0.9, 0.6, 1.5)):
        obj.lines += ["v " + nums(p) for p in f]
        obj.lines += ["vt " + nums(uv) for uv in ((0, 0), (1, 0), (1, 1), (0, 1))]
        obj.lines.append("f -4/-4 -3/-3 -2/-2 -1/-1")
        obj.count["v"] += 4
        obj.count["vt"] += 4
        obj.tris += 2

    mats = [
        dict(name="floor_checker", Kd=(1, 1, 1), map_Kd="textures/checker.png"),
        dict(name="wall_bricks", Kd=(1, 1, 1), map_Kd="textures/bricks.png"),
        dict(name="wall_sand", Kd=(0.75, 0.625, 0.5)),
        dict(name="wall_sage", Kd=(0.5, 0.625, 0.5)),
        dict(name="wall_sky", Kd=(0.5, 0.625, 0.75)),
        dict(name="ceiling_white", Kd=(0.875, 0.875, 0.875)),
        dict(name="light", Kd=(0, 0, 0), Ke=(12, 12, 12)),
        dict(name="painting_uv", Kd=(1, 1, 1), map_Kd="textures/uv-grid.png"),
        dict(name="crate_checker", Kd=(0.875, 0.75, 0.5), map_Kd="textures/checker.png",
             comment=["Kd multiplies the texture: a tinted checker"]),
    ]
    mtl = mtl_text(["textured-room.mtl: materials of textured-room.obj.",
                    "Generated by tools/make_scenes.py: edit that, not this file.",
                    "map_Kd paths are relative to this file; Kd multiplies the texture."],
                   mats)
    return obj, mtl


# ---------------------------------------------------------------- lit room

LIT_ROOM_PROBE = (-0.5, 1.4, 0.6)
LIT_ROOM_LIGHT = (0.6, 2.98, -0.4)     # the emitter's centre


def lit_room():
    lo, hi = (-2.0, 0.0, -2.0), (2.0, 3.0, 2.0)
    header = [
        "lit-room.obj: a closed box room lit only by a small two-sided emitter",
        "2 cm under the ceiling: the benchmark scene of issue 9 (bench/), where",
        "the ceiling next to the emitter is the hard part.  Generated by",
        "tools/make_scenes.py: edit that, not this file.",
        "",
        "Units: metres.  +Y is up.  The room is 4 x 3 x 4 m: x -2..2, y 0..3,",
        "z -2..2 (the floor at y = 0).  Suggested probe: %s (off-centre)." % nums(LIT_ROOM_PROBE),
        "",
        "Winding: the walls are counter-clockwise seen from inside (normals into",
        "the room); the shell is closed.  Walls as in lecture-room (Kd exact,",
        "Ke 0, Ks 0):",
    ]
    for axis, _, name, kd in LECTURE_WALLS:
        header.append("  %-3s %-14s %s" % (axis, name, kd_text(kd)))
    header += [
        "",
        "The emitter: a 0.5 x 0.5 m quad at y = 2.98 centred at x = 0.6, z = -0.4,",
        "Kd 0, Ke 20 20 20, facing down; it emits from both sides (two-sided",
        "emission, as Blender Cycles does), so the ceiling above it is lit too.",
    ]
    obj = Obj(header, "lit-room.mtl")

    lecture_shell(obj, lo, hi)

    obj.begin("emitter", ["0.5 x 0.5 m, 2 cm below the ceiling, off its centre; faces down",
                          "(emits on both sides)."])
    obj.face("emitter", "emitter", rect(LIT_ROOM_LIGHT, scale(X, 0.25), scale(Z, 0.25)))
    obj.end()

    mats = lecture_wall_materials()
    mats.append(dict(name="emitter", Kd=(0, 0, 0), Ke=(20, 20, 20),
                     comment=["the only light: emits on both sides, reflects nothing"]))
    mtl = mtl_text(["lit-room.mtl: materials of lit-room.obj.",
                    "Generated by tools/make_scenes.py: edit that, not this file."], mats)
    return obj, mtl


# ---------------------------------------------------------------- main

def write(path, data):
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(path, mode, **({} if mode == "wb" else {"newline": "\n", "encoding": "ascii"})) as f:
        f.write(data)


def main(argv):
    here = os.path.dirname(os.path.abspath(__file__))
    out = argv[1] if len(argv) > 1 else os.path.join(here, "..", "scenes")
    os.makedirs(os.path.join(out, "textures"), exist_ok=True)
    for name, make in (("lecture-room", lecture_room), ("cornell-box", cornell_box),
                       ("textured-room", textured_room), ("lit-room", lit_room)):
        obj, mtl = make()
        write(os.path.join(out, name + ".obj"), obj.text())
        write(os.path.join(out, name + ".mtl"), mtl)
        print("%s.obj: %d v, %d triangles" % (name, obj.count["v"], obj.tris))
    for name, pixel in (("checker", checker_pixel), ("bricks", bricks_pixel),
                        ("uv-grid", uvgrid_pixel)):
        data = png_bytes(64, 64, pixel)
        write(os.path.join(out, "textures", name + ".png"), data)
        print("textures/%s.png: 64x64, %d bytes" % (name, len(data)))


if __name__ == "__main__":
    main(sys.argv)
