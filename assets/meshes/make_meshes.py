#!/usr/bin/env python3
"""Writes findpath's meshes (OBJ with an MTL colour): made here from boxes and prisms."""
import math

def box(lo, hi):
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    faces = [  # normal, four corners counter-clockwise seen from outside
        ((1, 0, 0), [(x1, y0, z0), (x1, y1, z0), (x1, y1, z1), (x1, y0, z1)]),
        ((-1, 0, 0), [(x0, y1, z0), (x0, y0, z0), (x0, y0, z1), (x0, y1, z1)]),
        ((0, 1, 0), [(x1, y1, z0), (x0, y1, z0), (x0, y1, z1), (x1, y1, z1)]),
        ((0, -1, 0), [(x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1)]),
        ((0, 0, 1), [(x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]),
        ((0, 0, -1), [(x0, y1, z0), (x1, y1, z0), (x1, y0, z0), (x0, y0, z0)]),
    ]
    return faces

def prism(cx, cy, r, z0, z1, sides):
    faces = []
    pts = [(cx + r * math.cos(2 * math.pi * k / sides), cy + r * math.sin(2 * math.pi * k / sides)) for k in range(sides)]
    for k in range(sides):
        (ax, ay), (bx, by) = pts[k], pts[(k + 1) % sides]
        a = 2 * math.pi * (k + 0.5) / sides
        faces.append(((math.cos(a), math.sin(a), 0), [(ax, ay, z0), (bx, by, z0), (bx, by, z1), (ax, ay, z1)]))
    faces.append(((0, 0, 1), [(x, y, z1) for x, y in pts]))
    faces.append(((0, 0, -1), [(x, y, z0) for x, y in reversed(pts)]))
    return faces

def write(name, colour, parts, comment):
    with open(name + ".mtl", "w") as m:
        m.write("newmtl %s\nKd %.3f %.3f %.3f\n" % ((name,) + colour))
    with open(name + ".obj", "w") as f:
        f.write("# %s\n# made by make_meshes.py\nmtllib %s.mtl\nusemtl %s\n" % (comment, name, name))
        for faces in parts:
            for normal, quad in faces:
                f.write("vn %.6f %.6f %.6f\n" % normal)
        # Vertices and faces, each face with its own normal (flat shading).
        v = vn = 0
        for faces in parts:
            for normal, quad in faces:
                vn += 1
                for p in quad:
                    f.write("v %.6f %.6f %.6f\n" % p)
                idx = list(range(v + 1, v + len(quad) + 1))
                v += len(quad)
                for k in range(1, len(quad) - 1):
                    f.write("f %d//%d %d//%d %d//%d\n" % (idx[0], vn, idx[k], vn, idx[k + 1], vn))

# A pillar: an octagonal prism, radius 1, height 1 (scale it in the scenario).
write("pillar", (0.62, 0.60, 0.56), [prism(0, 0, 1.0, 0.0, 1.0, 8)], "pillar: radius 1, z from 0 to 1")

# A shelf: two sides and four boards, 1 wide (x), 0.4 deep (y), 1 high (z), centred on x and y.
shelf = [box((-0.5, -0.2, 0), (-0.46, 0.2, 1)), box((0.46, -0.2, 0), (0.5, 0.2, 1))]
for z in (0.02, 0.34, 0.66, 0.96):
    shelf.append(box((-0.46, -0.2, z), (0.46, 0.2, z + 0.04)))
write("shelf", (0.55, 0.40, 0.25), shelf, "shelf: 1 x 0.4 x 1, four boards")

# A wall with a square opening: 1 x 1 in the x-z plane, 0.1 thick in y, a 0.4 x 0.4 hole in the middle.
wall = [box((-0.5, -0.05, 0), (0.5, 0.05, 0.3)), box((-0.5, -0.05, 0.7), (0.5, 0.05, 1.0)),
        box((-0.5, -0.05, 0.3), (-0.2, 0.05, 0.7)), box((0.2, -0.05, 0.3), (0.5, 0.05, 0.7))]
write("wall_window", (0.70, 0.66, 0.60), wall, "wall: 1 x 0.1 x 1 with a 0.4 x 0.4 opening centred at z = 0.5")

# A quadrotor-like model: a body, two crossed arms and four rotor discs, facing +x.
quad = [box((-0.25, -0.25, -0.1), (0.25, 0.25, 0.15))]
quad.append(box((-0.7, -0.06, -0.03), (0.7, 0.06, 0.03)))
quad.append(box((-0.06, -0.7, -0.03), (0.06, 0.7, 0.03)))
for cx, cy in ((0.7, 0), (-0.7, 0), (0, 0.7), (0, -0.7)):
    quad.append(prism(cx, cy, 0.3, 0.04, 0.08, 12))
quad.append(box((0.25, -0.08, -0.05), (0.4, 0.08, 0.08)))  # a nose, so the heading shows
write("quadrotor", (0.20, 0.20, 0.22), quad, "quadrotor: about 1.4 across, nose along +x")
