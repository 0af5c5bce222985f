#!/usr/bin/python3
"""Writes the collision/visual meshes of the second robot, biped7 (urdf/biped7.urdf), into
urdf/meshes/biped7/: closed, outward-oriented triangle meshes, a few KB each, in the link frames
the URDF uses (limbs hang from their proximal joint along -z).

usage: scripts/make_meshes.py [OUTPUT_DIR]   (default: urdf/meshes/biped7/)

Python 3 standard library only; the output is byte-for-byte reproducible. Formats: binary STL for
most links, the torso in millimetres (the URDF scales it by 0.001, which the fitter must apply),
and the head as Wavefront OBJ (the fitter reads STL, COLLADA and OBJ).
"""
import math
import os
import struct
import sys


def superellipse(c, s, p):
    """Point on the unit superellipse |x|^p + |y|^p = 1 at the angle with cos c, sin s."""
    def f(v):
        return math.copysign(abs(v) ** (2.0 / p), v)
    return f(c), f(s)


def revolved(z_top, z_bottom, r_top, r_bottom, around, rings, end_power=4.0, section_power=2.0,
             sx=1.0, sy=1.0, center=(0.0, 0.0)):
    """A closed limb-like solid along z from z_top down to z_bottom: its cross-section a
    superellipse (section_power 2: an ellipse) with half-axes r*sx, r*sy, the radius tapering
    linearly from r_top to r_bottom, the ends rounded by the profile (1 - |u|^end_power)^(1/end_power)
    (u = -1 at the bottom, +1 at the top). Returns (vertices, triangles)."""
    verts = [(center[0], center[1], z_top)]
    for k in range(1, rings + 1):
        u = 1.0 - 2.0 * k / (rings + 1)  # top -> bottom, poles excluded
        t = (1.0 - u) / 2.0
        z = z_top + (z_bottom - z_top) * t
        r = (r_top + (r_bottom - r_top) * t) * (1.0 - abs(u) ** end_power) ** (1.0 / end_power)
        for i in range(around):
            a = 2.0 * math.pi * i / around
            x, y = superellipse(math.cos(a), math.sin(a), section_power)
            verts.append((center[0] + r * sx * x, center[1] + r * sy * y, z))
    verts.append((center[0], center[1], z_bottom))
    tris = []
    north, south = 0, len(verts) - 1

    def idx(ring, i):
        return 1 + (ring - 1) * around + (i % around)

    for i in range(around):
        tris.append((north, idx(1, i), idx(1, i + 1)))
        tris.append((south, idx(rings, i + 1), idx(rings, i)))
        for k in range(1, rings):
            a, b = idx(k, i), idx(k, i + 1)
            c, d = idx(k + 1, i), idx(k + 1, i + 1)
            tris.append((a, c, d))
            tris.append((a, d, b))
    return verts, tris


def superellipsoid(center, half, around, rings, power=4.0):
    """A rounded box: |x/hx|^p + |y/hy|^p + |z/hz|^p <= 1 (p = 2 an ellipsoid)."""
    verts = [(center[0], center[1], center[2] + half[2])]
    for k in range(1, rings + 1):
        theta = math.pi * k / (rings + 1)  # from the top pole
        cz, sz = superellipse(math.cos(theta), math.sin(theta), power)
        for i in range(around):
            a = 2.0 * math.pi * i / around
            cx, sy = superellipse(math.cos(a), math.sin(a), power)
            verts.append((center[0] + half[0] * sz * cx, center[1] + half[1] * sz * sy, center[2] + half[2] * cz))
    verts.append((center[0], center[1], center[2] - half[2]))
    tris = []
    north, south = 0, len(verts) - 1

    def idx(ring, i):
        return 1 + (ring - 1) * around + (i % around)

    for i in range(around):
        tris.append((north, idx(1, i), idx(1, i + 1)))
        tris.append((south, idx(rings, i + 1), idx(rings, i)))
        for k in range(1, rings):
            a, b = idx(k, i), idx(k, i + 1)
            c, d = idx(k + 1, i), idx(k + 1, i + 1)
            tris.append((a, c, d))
            tris.append((a, d, b))
    return verts, tris


def scaled(mesh, factor):
    verts, tris = mesh
    return [(x * factor, y * factor, z * factor) for x, y, z in verts], tris


def normal(a, b, c):
    u = [b[i] - a[i] for i in range(3)]
    v = [c[i] - a[i] for i in range(3)]
    n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    length = math.sqrt(sum(x * x for x in n)) or 1.0
    return tuple(x / length for x in n)


def check_closed_outward(name, mesh):
    """Every directed edge once and its reverse once (closed, consistently oriented), and a
    positive enclosed volume (outward normals)."""
    verts, tris = mesh
    edges = {}
    volume = 0.0
    for a, b, c in tris:
        for e in ((a, b), (b, c), (c, a)):
            edges[e] = edges.get(e, 0) + 1
        p, q, r = verts[a], verts[b], verts[c]
        volume += (p[0] * (q[1] * r[2] - q[2] * r[1]) - p[1] * (q[0] * r[2] - q[2] * r[0]) +
                   p[2] * (q[0] * r[1] - q[1] * r[0])) / 6.0
    for (a, b), n in edges.items():
        if n != 1 or edges.get((b, a)) != 1:
            raise SystemExit(f"{name}: not a closed, consistently oriented mesh (edge {a}-{b})")
    if volume <= 0.0:
        raise SystemExit(f"{name}: inward-facing triangles (volume {volume})")
    return volume


def write_stl(path, mesh, name):
    verts, tris = mesh
    header = f"biped7 {name} (scripts/make_meshes.py)".encode()[:80].ljust(80, b" ")
    with open(path, "wb") as f:
        f.write(header)
        f.write(struct.pack("<I", len(tris)))
        for a, b, c in tris:
            f.write(struct.pack("<3f", *normal(verts[a], verts[b], verts[c])))
            for v in (verts[a], verts[b], verts[c]):
                f.write(struct.pack("<3f", *v))
            f.write(struct.pack("<H", 0))


def write_obj(path, mesh, name):
    verts, tris = mesh
    with open(path, "w") as f:
        f.write(f"# biped7 {name} (scripts/make_meshes.py), metres\no {name}\n")
        for v in verts:
            f.write("v %.6f %.6f %.6f\n" % v)
        for a, b, c in tris:
            f.write(f"f {a + 1} {b + 1} {c + 1}\n")


# Link frames and dimensions, matching urdf/biped7.urdf (metres).
MESHES = {
    # Pelvis: a rounded box around the hip joints (hips at y = +-0.09, z = -0.05).
    "pelvis.stl": superellipsoid((0.0, 0.0, 0.0), (0.11, 0.15, 0.085), 12, 7),
    # Torso above the waist joint: a barrel widening from the belly to the shoulders, boxy
    # cross-section; written in millimetres (scale 0.001 in the URDF).
    "torso.stl": scaled(revolved(0.45, 0.02, 0.19, 0.14, 12, 8, end_power=6.0, section_power=3.0,
                                 sx=0.6, sy=1.0), 1000.0),
    # Head above the neck pitch joint: an ellipsoid, as OBJ.
    "head.obj": superellipsoid((0.01, 0.0, 0.12), (0.10, 0.085, 0.115), 12, 7, power=2.0),
    # Arm links hang from their proximal joint along -z.
    "upper_arm.stl": revolved(0.035, -0.29, 0.055, 0.047, 10, 8),
    "forearm.stl": revolved(0.025, -0.27, 0.045, 0.036, 10, 8),
    # Hand below the wrist-roll joint: flat (thin along y, the palm faces the body).
    "hand.stl": revolved(0.01, -0.17, 0.045, 0.04, 10, 6, sx=1.0, sy=0.5),
    # Legs: thigh below the hip, shin below the knee, foot below the ankle.
    "thigh.stl": revolved(0.03, -0.41, 0.08, 0.055, 10, 8),
    "shin.stl": revolved(0.02, -0.39, 0.056, 0.042, 10, 8),
    "foot.stl": superellipsoid((0.04, 0.0, -0.045), (0.13, 0.055, 0.035), 12, 5),
}


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    if len(sys.argv) > 1 and sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "urdf", "meshes", "biped7")
    os.makedirs(out, exist_ok=True)
    for name, mesh in MESHES.items():
        volume = check_closed_outward(name, mesh)
        path = os.path.join(out, name)
        (write_obj if name.endswith(".obj") else write_stl)(path, mesh, name.split(".")[0])
        print(f"{path}: {len(mesh[0])} vertices, {len(mesh[1])} triangles, volume {volume:.6g}, "
              f"{os.path.getsize(path)} bytes")


if __name__ == "__main__":
    main()
