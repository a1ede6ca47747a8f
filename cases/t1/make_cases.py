#!/usr/bin/env python3
"""Write the mesh-level T1 cases of cases/t1 (README.md there derives them).

Each case folder gets final.mesh (format version 2 of
core_c/include/tdv/tdv_mesh_io.h), expected.txt (its values from the closed
forms of README.md, evaluated here in Python, independently of tdv) and,
where the case needs T1 options, case.ini.  Run from anywhere:

    python3 cases/t1/make_cases.py           # write the case folders
    python3 cases/t1/make_cases.py --check   # exit 1 unless they are as written

The tensions are the geometric lengths (total = |t_a - t_b|, passive 0) on
both half-edges of every edge, as a run starts; cell vertices are the
circumcentres, cell centroids the area centroids of the Voronoi cells, ring
flags the faces touching the boundary.  Only positions, topology and
tensions enter a T1 stage; the rest makes the file a valid final.mesh.
"""
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
# --check: compare with the files instead of writing them.
CHECK = "--check" in sys.argv[1:]
DIFFERENT = []


def put(path, text):
    """Write text to path, or (--check) note when the file differs."""
    if CHECK:
        try:
            with open(path) as f:
                same = f.read() == text
        except OSError:
            same = False
        if not same:
            DIFFERENT.append(os.path.relpath(path, HERE))
        return
    with open(path, "w") as f:
        f.write(text)
# Relative tolerance of a real value: 2^-49 (about 8 ulp) of its scale.
REL = 2.0**-49


def circumcentre(a, b, c):
    d = 2 * (a[0] * (b[1] - c[1]) + b[0] * (c[1] - a[1]) + c[0] * (a[1] - b[1]))
    ux = ((a[0]**2 + a[1]**2) * (b[1] - c[1]) + (b[0]**2 + b[1]**2) * (c[1] - a[1]) +
          (c[0]**2 + c[1]**2) * (a[1] - b[1])) / d
    uy = ((a[0]**2 + a[1]**2) * (c[0] - b[0]) + (b[0]**2 + b[1]**2) * (a[0] - c[0]) +
          (c[0]**2 + c[1]**2) * (b[0] - a[0])) / d
    return (ux, uy)


def polygon_centroid(pts):
    area = cx = cy = 0.0
    for i, p in enumerate(pts):
        q = pts[(i + 1) % len(pts)]
        w = p[0] * q[1] - q[0] * p[1]
        area += w
        cx += (p[0] + q[0]) * w
        cy += (p[1] + q[1]) * w
    return (cx / (3 * area), cy / (3 * area))


def write_mesh(path, xy, tri):
    """final.mesh of points xy and counter-clockwise triangles tri."""
    nv, nf = len(xy), len(tri)
    face_of = {}  # directed edge -> face
    for f, t in enumerate(tri):
        for k in range(3):
            face_of[(t[k], t[(k + 1) % 3])] = f
    edges = sorted({(min(u, v), max(u, v)) for (u, v) in face_of})
    boundary = set()
    for (u, v) in edges:
        if (u, v) not in face_of or (v, u) not in face_of:
            boundary.update((u, v))
    cc = [circumcentre(xy[t[0]], xy[t[1]], xy[t[2]]) for t in tri]
    lines = ["# tdv mesh 2", "# revision cases/t1/make_cases.py",
             "# tensions: total = geometric length, passive 0 (make_cases.py)",
             "vertices %d" % nv]
    for v in range(nv):
        cx, cy = xy[v]
        if v not in boundary:
            around = [f for f, t in enumerate(tri) if v in t]
            around.sort(key=lambda f: math.atan2(cc[f][1] - xy[v][1], cc[f][0] - xy[v][0]))
            cx, cy = polygon_centroid([cc[f] for f in around])
        lines.append("%d %r %r %r %r %d" % (v, xy[v][0], xy[v][1], cx, cy, v not in boundary))
    lines.append("faces %d" % nf)
    for f, t in enumerate(tri):
        ring = any(v in boundary for v in t)
        lines.append("%d %d %d %d %r %r %d" % (f, t[0], t[1], t[2], cc[f][0], cc[f][1], ring))
    lines.append("half-edges %d" % (2 * len(edges)))
    for e, (u, v) in enumerate(edges):
        length = math.hypot(xy[v][0] - xy[u][0], xy[v][1] - xy[u][1])
        for h, (o, d) in enumerate(((u, v), (v, u))):
            lines.append("%d %d %d %d %r 0" % (2 * e + h, o, d, face_of.get((o, d), -1), length))
    put(path, "\n".join(lines) + "\n")


def tol(v, scale=1.0):
    return "%.2g" % (REL * max(abs(v), scale))


def write_case(name, xy, tri, flips, note, ini=None):
    """flips: [(a, b, c, d, T_total, T_active, T_passive)] in stage order."""
    d = os.path.join(HERE, name)
    if not CHECK:
        os.makedirs(d, exist_ok=True)
    write_mesh(os.path.join(d, "final.mesh"), xy, tri)
    out = ["# %s: %s (derivation: ../README.md)" % (name, note),
           "flips %d 0" % len(flips), "refused 0 0"]
    for k, (a, b, c, dd, T, Ta, Tp) in enumerate(flips, 1):
        out.append("flip %d %d %d %d %d" % (k, a, b, c, dd))
        for key, v in (("T_total", T), ("T_active", Ta), ("T_passive", Tp)):
            out.append("handover %d %s %.17g %s" % (k, key, v, tol(v)))
    put(os.path.join(d, "expected.txt"), "\n".join(out) + "\n")
    ini_path = os.path.join(d, "case.ini")
    if ini:
        put(ini_path, ini)
    elif os.path.exists(ini_path):
        if CHECK:
            DIFFERENT.append(os.path.relpath(ini_path, HERE))
        else:
            os.remove(ini_path)


def rhombus(u):
    """a = (0,0), b = (2,0), c = (1,u), d = (1,-u): faces (a,b,c), (b,a,d)."""
    return [(0.0, 0.0), (2.0, 0.0), (1.0, u), (1.0, -u)], [(0, 1, 2), (1, 0, 3)]


def rhombus_handover(u):
    """Geometric tensions: T = |cd| = 2u, Ta = 2 sqrt(1+u^2) - 2, Tp = T - Ta."""
    T, Ta = 2 * u, 2 * math.sqrt(1 + u * u) - 2
    return T, Ta, T - Ta


def square_lattice(nx, ny, a):
    """Vertex j nx + i at (x_i, y_j), x_i = a i and y_j = a j rounded once
    each, so every square is an exact rectangle; diagonal (i,j)-(i+1,j+1)."""
    xs, ys = [a * i for i in range(nx)], [a * j for j in range(ny)]
    xy = [(xs[i], ys[j]) for j in range(ny) for i in range(nx)]
    tri = []
    for j in range(ny - 1):
        for i in range(nx - 1):
            v00 = j * nx + i
            v10, v01, v11 = v00 + 1, v00 + nx, v00 + nx + 1
            tri += [(v00, v10, v11), (v00, v11, v01)]
    return xy, tri


def main():
    xy, tri = rhombus(1.0)
    write_case("four_fold_kite", xy, tri, [],
               "a square kite, exactly co-circular: no flip under the exact criterion")
    write_case("four_fold_kite_threshold", xy, tri,
               [(0, 1, 2, 3) + rhombus_handover(1.0)],
               "the same square with the code's threshold 0.06: l = 0 <= 0.06 flips",
               "; the reference code's criterion: flip when l <= 0.06\n[t1]\nthreshold = 0.06\n")
    u = 1.0 - 2.0**-20
    xy, tri = rhombus(u)
    write_case("four_fold_kite_nudged", xy, tri, [(0, 1, 2, 3) + rhombus_handover(u)],
               "the square with its apices pulled in by 2^-20: strictly past, flips")

    xy, tri = square_lattice(6, 5, 0.875)
    write_case("cocircular_lattice", xy, tri, [],
               "square lattice, spacing 7/8: every diagonal's kite co-circular, none flips")
    xy, tri = square_lattice(6, 5, 0.3)
    write_case("cocircular_lattice_rounded", xy, tri, [],
               "the same with spacing 0.3 (rounded coordinates): still exact rectangles")

    u1, u2 = 0.95, 0.9
    xy = [(0.0, 0.0), (2.0, 0.0), (1.0, u1), (1.0, -u1), (4.0, 0.0), (6.0, 0.0), (5.0, u2),
          (5.0, -u2), (3.0, 2.0), (3.0, -2.0)]
    tri = [(0, 1, 2), (1, 0, 3), (4, 5, 6), (5, 4, 7), (1, 4, 8), (1, 8, 2), (4, 6, 8),
           (1, 3, 9), (1, 9, 4), (4, 9, 7)]
    write_case("two_rhombi_order", xy, tri,
               [(4, 5, 6, 7) + rhombus_handover(u2), (0, 1, 2, 3) + rhombus_handover(u1)],
               "two illegal rhombi: the more negative interface (u = 0.9) flips first")

    # Triangular lattice 5 x 5 of spacing 1 (vertex j*5 + i at
    # (i + (j mod 2)/2, j sqrt(3)/2)) with the rhombus 6, 7, 12, 11 cut by
    # its long diagonal 7-11 instead of the short 6-12: the stage flips it
    # back.
    h = math.sqrt(3) / 2
    xy = [(i + 0.5 * (j % 2), j * h) for j in range(5) for i in range(5)]
    tri = []
    for j in range(4):
        for i in range(4):
            v = j * 5 + i
            if j % 2 == 0:
                tri += [(v, v + 1, v + 5), (v + 1, v + 6, v + 5)]
            else:
                tri += [(v, v + 1, v + 6), (v, v + 6, v + 5)]
    tri[tri.index((6, 7, 12))] = (6, 7, 11)
    tri[tri.index((6, 12, 11))] = (7, 12, 11)
    T, Ta = 1.0, 2.0 - math.sqrt(3)
    write_case("lattice_long_diagonal", xy, tri, [(7, 11, 6, 12, T, Ta, T - Ta)],
               "a lattice rhombus cut by its long diagonal flips back to the short one")


if __name__ == "__main__":
    main()
    if CHECK:
        for path in DIFFERENT:
            print("make_cases.py: %s differs from what make_cases.py writes" % path)
        print("make_cases.py: %s" % ("%d files differ" % len(DIFFERENT) if DIFFERENT else
                                     "every case file is as written"))
        sys.exit(1 if DIFFERENT else 0)
