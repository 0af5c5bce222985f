#!/usr/bin/python3
"""Writes the convex hull of each binary STL mesh, outward-oriented, as binary STL: a small test
fixture that keeps what the capsule fitter needs. A capsule contains a mesh exactly when it
contains the mesh's convex hull, so primitives fitted to the hull also contain the mesh. Facets
that bend by less than 1 mm are merged and each facet pushed out until it holds every vertex of
the mesh: the result contains the mesh and stands out of its exact hull by the printed amount.

usage: scripts/hull_stl.py INPUT.stl [INPUT.stl ...] OUTPUT_DIR

NumPy and SciPy (python3-scipy). Used for test/data/g1 (its README.md gives the command).
"""
import os
import struct
import sys

import numpy as np
from scipy.spatial import ConvexHull, HalfspaceIntersection

# Facets merged where they bend by less than 1 mm (qhull C-0.001) keep few vertices; each facet
# of the hull of those vertices is then pushed out until it has every point of the mesh inside.
MERGE = 'Qt C-0.001'


def read_stl(path):
    with open(path, 'rb') as f:
        data = f.read()
    if data[:5].lower() == b'solid' and b'facet' in data[:400]:
        raise SystemExit(f'{path}: ASCII STL is not supported')
    (count,) = struct.unpack_from('<I', data, 80)
    record = np.dtype([('normal', '<f4', 3), ('v', '<f4', (3, 3)), ('attr', '<u2')])
    return np.frombuffer(data, dtype=record, count=count, offset=84)['v'].reshape(-1, 3).astype(np.float64)


def hull_triangles(points):
    """The triangles of a convex polytope that contains every point, and how far (m) its
    vertices moved out beyond the exact hull at most."""
    corners = points[ConvexHull(points, qhull_options=MERGE).vertices]
    hull = ConvexHull(corners)
    # Each facet plane pushed out to the farthest point beyond it: the intersection of those
    # half-spaces holds every point.
    push = np.maximum(0.0, (points @ hull.equations[:, :3].T + hull.equations[:, 3]).max(axis=0))
    halfspaces = hull.equations.copy()
    halfspaces[:, 3] -= push
    polytope = HalfspaceIntersection(halfspaces, corners.mean(axis=0))
    vertices = polytope.intersections
    outer = ConvexHull(vertices)
    centre = vertices.mean(axis=0)
    triangles = []
    for face in outer.simplices:
        a, b, c = vertices[face]
        if np.dot(np.cross(b - a, c - a), a - centre) < 0:  # wound inwards: flip
            b, c = c, b
        triangles.append((a, b, c))
    exact = ConvexHull(points)
    growth = float(max(0.0, (vertices @ exact.equations[:, :3].T + exact.equations[:, 3]).max()))
    return triangles, growth


def write_stl(path, triangles):
    with open(path, 'wb') as f:
        f.write(b'convex hull, scripts/hull_stl.py'.ljust(80, b' '))
        f.write(struct.pack('<I', len(triangles)))
        for a, b, c in triangles:
            n = np.cross(b - a, c - a)
            n = n / max(np.linalg.norm(n), 1e-300)
            f.write(struct.pack('<12fH', *n, *a, *b, *c, 0))


def main(argv):
    if len(argv) > 1 and argv[1] in ('-h', '--help'):
        print(__doc__)
        return 0
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    os.makedirs(argv[-1], exist_ok=True)
    for path in argv[1:-1]:
        points = read_stl(path)
        triangles, growth = hull_triangles(points)
        write_stl(os.path.join(argv[-1], os.path.basename(path)), triangles)
        print(f'{os.path.basename(path)}: {len(points) // 3} -> {len(triangles)} triangles, '
              f'grown by at most {growth * 1e3:.1f} mm')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
