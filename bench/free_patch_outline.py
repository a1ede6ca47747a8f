#!/usr/bin/env python3
"""free_patch_outline.py DIR -- the outline and the ring of a free patch over time.

DIR holds snapshots snap_<step>.mesh (the final.mesh of one run stopped at
those steps and resumed: bench/free_patch.sh's `outline` campaign), the
run's scene.ini and its events.csv.  Prints one markdown row per snapshot,
the boundary edges split by the side of the initial outline they started
on (x: the first snapshot's edge lies closer to the x axis than to the y
axis, the top and bottom of the lattice; y: the left and right; an edge
that was not on the first outline is left out):

* per side: the count of those edges, their mean length, the mean of
  base / legs (the boundary edge's length over the mean length of the two
  other edges of its face: 1 for an equilateral face) and the share whose
  face is obtuse opposite the boundary edge (where a boundary exchange lets
  the face leave);
* the extent of the patch along x and y (max - min of the tension
  vertices), the perimeter; the mean area of the ring's faces (ring 1 in the file) and
  of the others, over A0 = sqrt(3)/4;
* the ring's drive along x: the homeostatic rates of the ring's half-edges,
  dT_i/dt = -ring_rate (T_i - the mean T of its face), projected on the
  edge's axis, sum of dT_i (cos^2 - sin^2) over the ring's sum of T (per
  tau; < 0: the homeostasis moves tension from the ring's edges along x to
  those along y, shortening the ring along x);
* the corners of the outline past 3 pi / 2 (where a boundary exchange lets
  a face in).

Then the T1s after t = 1.5 tau by the graph distance of the flipped edge's
nearer end from the boundary (0: a boundary vertex, an edge between two
ring faces), on the last snapshot (the fixed outline keeps its vertices):
their count, share and mean cos 2 theta of the edge before the flip, taken
as the new edge's axis (events.csv `angle`) turned by pi / 2 (the old and
the new diagonal of a flip cross; docs/free_patch.md's late T1 axis is the
exact series column, weighted by rows).  Only the files' own numbers are
used.
"""
import csv
import glob
import math
import os
import sys

A0 = math.sqrt(3.0) / 4.0


def read_mesh(path):
    verts, faces, hes = [], [], []
    section = None
    with open(path) as fp:
        for line in fp:
            tok = line.split()
            if not tok or tok[0] == "#":
                continue
            if tok[0] in ("vertices", "faces", "half-edges"):
                section = tok[0]
                continue
            if section == "vertices":
                verts.append((float(tok[1]), float(tok[2]), int(tok[5])))
            elif section == "faces":
                faces.append((int(tok[1]), int(tok[2]), int(tok[3]), int(tok[6])))
            else:
                hes.append((int(tok[1]), int(tok[2]), int(tok[3]), float(tok[4])))
    return verts, faces, hes


def dist(verts, a, b):
    return math.hypot(verts[a][0] - verts[b][0], verts[a][1] - verts[b][1])


def area(verts, f):
    (ax, ay, _), (bx, by, _), (cx, cy, _) = (verts[f[0]], verts[f[1]], verts[f[2]])
    return 0.5 * ((bx - ax) * (cy - ay) - (cx - ax) * (by - ay))


def mean(v):
    return sum(v) / len(v) if v else float("nan")


def boundary_distance(verts, hes):
    """Graph distance of every vertex from the boundary (cell flag 0)."""
    nbr = {}
    for a, b, _, _ in hes:
        nbr.setdefault(a, []).append(b)
    d = {v: 0 for v in range(len(verts)) if verts[v][2] == 0}
    front = list(d)
    while front:
        nxt = []
        for v in front:
            for w in nbr.get(v, []):
                if w not in d:
                    d[w] = d[v] + 1
                    nxt.append(w)
        front = nxt
    return d


def ring_rate(run):
    """[passive] ring_rate of the run's scene.ini."""
    with open(os.path.join(run, "scene.ini")) as fp:
        for line in fp:
            tok = line.split(";")[0].split("=")
            if len(tok) == 2 and tok[0].strip() == "ring_rate":
                return float(tok[1])
    raise SystemExit("free_patch_outline.py: no ring_rate in %s/scene.ini" % run)


def snapshot_row(step, verts, faces, hes, side, k):
    """The numbers of one snapshot (see the module's text)."""
    ring = [f for f in faces if f[3] == 1]
    act = [f for f in faces if f[3] == 0]
    per_side = {"x": [], "y": []}  # (length, base / legs, obtuse) of each boundary edge
    drive = total = 0.0
    inner = {}
    for a, b, f, T in hes:
        if f >= 0:
            inner[(a, b)] = T
    for a, b, f, _ in hes:
        if f != -1 or (a, b) not in side:
            continue
        # the face of the boundary edge is that of its twin b -> a
        face = next(g for g in faces if g[3] >= 0 and (b, a) in
                    ((g[0], g[1]), (g[1], g[2]), (g[2], g[0])))
        c = [v for v in face[:3] if v not in (a, b)][0]
        base, l1, l2 = dist(verts, a, b), dist(verts, b, c), dist(verts, c, a)
        per_side[side[(a, b)]].append((base, base / (0.5 * (l1 + l2)),
                                       base * base > l1 * l1 + l2 * l2))
    for f in ring:
        cyc = ((f[0], f[1]), (f[1], f[2]), (f[2], f[0]))
        T = [inner[e] for e in cyc]
        Tbar = sum(T) / 3.0
        for (a, b), Ti in zip(cyc, T):
            dx = verts[b][0] - verts[a][0]
            dy = verts[b][1] - verts[a][1]
            drive += -k * (Ti - Tbar) * (dx * dx - dy * dy) / (dx * dx + dy * dy)
            total += Ti
    # corners of the outline past 3 pi / 2 (where an exchange lets a face in)
    nxt = {a: b for a, b, f, _ in hes if f == -1}
    prev = {b: a for a, b in nxt.items()}
    reflex = 0
    for v in nxt:
        a, c = prev[v], nxt[v]
        # interior angle at v of the ccw outline traversed a -> v -> c
        ang_in = math.atan2(verts[a][1] - verts[v][1], verts[a][0] - verts[v][0])
        ang_out = math.atan2(verts[c][1] - verts[v][1], verts[c][0] - verts[v][0])
        interior = (ang_in - ang_out) % (2 * math.pi)
        reflex += interior > 1.5 * math.pi
    cells = []
    for s_ in ("x", "y"):
        e = per_side[s_]
        cells += [len(e), mean([q[0] for q in e]), mean([q[1] for q in e]),
                  mean([float(q[2]) for q in e])]
    bnd = [(a, b) for a, b, f, _ in hes if f == -1]
    xs = [v[0] for v in verts]
    ys = [v[1] for v in verts]
    return [step] + cells + [max(xs) - min(xs), max(ys) - min(ys),
                             sum(dist(verts, a, b) for a, b in bnd),
                             mean([area(verts, f) for f in ring]) / A0,
                             mean([area(verts, f) for f in act]) / A0,
                             drive / total if total else float("nan"), reflex]


def main():
    run = sys.argv[1]
    snaps = sorted(glob.glob(os.path.join(run, "snap_*.mesh")),
                   key=lambda p: int(p.rsplit("_", 1)[1].split(".")[0]))
    k = ring_rate(run)
    side = None
    print("| step | x edges | x length | x base/legs | x obtuse | y edges | y length | y base/legs"
          " | y obtuse | extent x | extent y | perimeter | ring area/A0 | active area/A0 | ring drive along x /tau"
          " | corners > 270 deg |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for path in snaps:
        step = int(path.rsplit("_", 1)[1].split(".")[0])
        verts, faces, hes = read_mesh(path)
        if side is None:  # the side each boundary edge started on
            side = {}
            for a, b, f, _ in hes:
                if f == -1:
                    dx = abs(verts[a][0] - verts[b][0])
                    dy = abs(verts[a][1] - verts[b][1])
                    side[(a, b)] = "x" if dx >= dy else "y"
        r = snapshot_row(step, verts, faces, hes, side, k)
        print("| %d | %d | %.3f | %.3f | %.3f | %d | %.3f | %.3f | %.3f | %.1f | %.1f | %.1f"
              " | %.3f | %.3f"
              " | %+.4f | %d |" % tuple(r))
    # Where the late T1s happen, on the last snapshot's distances (the
    # boundary vertex set of a fixed outline does not change).
    verts, faces, hes = read_mesh(snaps[-1])
    d = boundary_distance(verts, hes)
    groups = {}
    with open(os.path.join(run, "events.csv")) as fp:
        for row in csv.DictReader(fp):
            if float(row["t"]) <= 1.5:
                continue
            a, b, c, dd = (int(row[k]) for k in "abcd")
            k = min(d.get(a, 99), d.get(b, 99))
            k = k if k < 3 else 3
            # the old edge a-b is perpendicular to the new one c-d
            th = float(row["angle"]) + math.pi / 2
            groups.setdefault(k, []).append(math.cos(2 * th))
    n = sum(len(v) for v in groups.values())
    print()
    print("| distance of the flipped edge from the boundary | T1s after 1.5 tau | share | mean cos 2 theta |")
    print("|---|---|---|---|")
    for k in sorted(groups):
        print("| %s | %d | %.3f | %+.3f |" % ("3 or more" if k == 3 else str(k), len(groups[k]),
                                              len(groups[k]) / n, mean(groups[k])))


if __name__ == "__main__":
    main()
