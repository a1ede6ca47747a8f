/*
 * voronoi.c -- the cell tiling as the Voronoi dual of the tension
 * triangulation: circumcentres (through geo), signed interface lengths by
 * cotangents, and cell polygons (area, area centroid, vertex mean).
 * PAPER: eq:Delaunay.  Does not decide flips (t1.c).
 */
#include <math.h>

#include "internal.h"
#include "tdv/tdv_voronoi.h"

static void position(const tdv_mesh *m, tdv_idx v, double p[2]) {
  p[0] = m->x[v];
  p[1] = m->y[v];
}

tdv_status tdv_voronoi_vertices(const tdv_mesh *m, const tdv_geom *geo,
                                double *cc, tdv_err *err) {
  if (!geo || !geo->circumcenter)
    return TDV_FAIL(err, TDV_EINVAL, "voronoi: no circumcentre construction");
  for (tdv_idx f = 0; f < m->nf; f++) {
    tdv_idx h = m->face_he[f];
    double p[3][2];
    tdv_err sub = {TDV_OK, NULL, 0, ""};
    tdv_status st;
    if (!tdv_mesh_face_live(m, f)) { /* a free slot: no cell vertex */
      cc[2 * f] = cc[2 * f + 1] = 0.0;
      continue;
    }
    for (int k = 0; k < 3; k++) {
      position(m, m->he_orig[h], p[k]);
      h = m->he_next[h];
    }
    st = geo->circumcenter(p[0], p[1], p[2], cc + 2 * f, &sub);
    if (st != TDV_OK)
      return TDV_FAIL(err, st, "voronoi: face %d: %s", (int)f, sub.msg);
    /* A construction may round a huge but finite centre to infinity. */
    if (!isfinite(cc[2 * f]) || !isfinite(cc[2 * f + 1]))
      return TDV_FAIL(err, TDV_EDEGEN,
                      "voronoi: face %d: circumcentre not representable", (int)f);
  }
  return TDV_OK;
}

/* cot of the angle at o, and the cross product it divides by.  The two
 * side vectors are first multiplied by the one power of two that brings
 * their largest component into [1, 2): exact, and it cancels in the ratio,
 * so the value is bit for bit the unscaled formula's wherever that neither
 * under- nor overflows, and a triangle and its 2^k multiple give the same
 * bits up to the ends of the double range (2^-1074 to 2^1023; the products
 * of coordinates themselves would underflow below 2^-537 and overflow
 * above 2^511).  *cross is then exactly 0 only for collinear sides (or a
 * side 2^1074 times shorter than the other). */
static double cot_cross(const double p[2], const double o[2], const double r[2],
                        double *cross) {
  double d[4] = {p[0] - o[0], p[1] - o[1], r[0] - o[0], r[1] - o[1]};
  double big = fmax(fmax(fabs(d[0]), fabs(d[1])), fmax(fabs(d[2]), fabs(d[3])));
  if (big > 0.0 && isfinite(big)) {
    int s = ilogb(big);
    for (int k = 0; k < 4; k++) d[k] = ldexp(d[k], -s);
  }
  *cross = d[0] * d[3] - d[1] * d[2];
  return (d[0] * d[2] + d[1] * d[3]) / fabs(*cross);
}

/* The angle at o is unsigned, in (0, pi): |cross| makes the value the same
 * for either order of p and r, i.e. for either orientation of the
 * triangle. */
double tdv_voronoi_cot(const double p[2], const double o[2], const double r[2]) {
  double cross;
  return cot_cross(p, o, r, &cross);
}

/* cot of the angle opposite half-edge h in its face, the apex being the
 * origin of prev(h).  0 when h has no face (the missing side contributes
 * nothing).  *degenerate = 1 when the face's cross product is exactly 0.
 *
 *          apex                  h runs a -> b, face on its left
 *          /  \
 *         a -h-> b
 */
static double side_cot(const tdv_mesh *m, tdv_idx h, int *degenerate) {
  double a[2], b[2], c[2], cross, cot;
  *degenerate = 0;
  if (m->he_face[h] == TDV_NONE) return 0.0;
  position(m, m->he_orig[h], a);
  position(m, m->he_orig[tdv_he_twin(h)], b);
  position(m, m->he_orig[m->he_prev[h]], c);
  cot = cot_cross(a, c, b, &cross);
  if (cross == 0.0) {
    *degenerate = 1;
    return 0.0;
  }
  return cot;
}

/* PAPER: eq:Delaunay.  l = (|e|/2)(cot alpha + cot alpha') is the distance
 * between the two circumcentres, negative when they lie in the wrong order
 * across the edge (alpha + alpha' > pi). */
double tdv_voronoi_interface_length(const tdv_mesh *m, tdv_idx e) {
  int deg0, deg1;
  double cot0 = side_cot(m, 2 * e, &deg0), cot1 = side_cot(m, 2 * e + 1, &deg1);
  return 0.5 * tdv_mesh_edge_length(m, e) * (cot0 + cot1);
}

tdv_status tdv_voronoi_interface_lengths(const tdv_mesh *m, double *ell,
                                         tdv_err *err) {
  for (tdv_idx e = 0; e < m->ne; e++) {
    if (!tdv_mesh_edge_live(m, e)) {
      ell[e] = 0.0; /* a free slot: no interface */
      continue;
    }
    for (tdv_idx h = 2 * e; h <= 2 * e + 1; h++) {
      int deg;
      side_cot(m, h, &deg);
      if (deg)
        return TDV_FAIL(err, TDV_EDEGEN,
                        "voronoi: face %d of edge %d is degenerate (collinear)",
                        (int)m->he_face[h], (int)e);
    }
    ell[e] = tdv_voronoi_interface_length(m, e);
    if (!isfinite(ell[e]))
      return TDV_FAIL(err, TDV_ERANGE,
                      "voronoi: interface length of edge %d not finite", (int)e);
  }
  return TDV_OK;
}

/* Shoelace sums of the circumcentre polygon around interior vertex v, in
 * coordinates relative to t_v (the centre of the cell, so the products stay
 * small and cancel little).  Faces are taken counter-clockwise: from
 * vert_he[v], h -> twin(prev(h)).
 *
 *        f2 ---- f1          the faces of v's outgoing half-edges,
 *       /   \  /   \         counter-clockwise around v; their
 *     f3 --- v ---- f0       circumcentres are the cell's corners
 *       \   /  \   /
 *        f4 ---- f5
 */
typedef struct poly_sums {
  double a2;         /* twice the signed area */
  double sx, sy;     /* sums of (x_k + x_{k+1}) cross_k, same for y */
  double mx, my;     /* sums of corner coordinates */
  tdv_idx n;         /* corners */
} poly_sums;

static poly_sums cell_sums(const tdv_mesh *m, const double *cc, tdv_idx v) {
  poly_sums s = {0.0, 0.0, 0.0, 0.0, 0.0, 0};
  tdv_idx h0 = m->vert_he[v], h = h0;
  do {
    tdv_idx g = tdv_he_twin(m->he_prev[h]);
    const double *p = cc + 2 * m->he_face[h], *q = cc + 2 * m->he_face[g];
    double px = p[0] - m->x[v], py = p[1] - m->y[v];
    double qx = q[0] - m->x[v], qy = q[1] - m->y[v];
    double cr = px * qy - qx * py;
    s.a2 += cr;
    s.sx += (px + qx) * cr;
    s.sy += (py + qy) * cr;
    s.mx += px;
    s.my += py;
    s.n++;
    h = g;
  } while (h != h0);
  return s;
}

void tdv_voronoi_cells(const tdv_mesh *m, const double *cc, double *area,
                       double *cx, double *cy, double *mx, double *my,
                       unsigned char *is_cell) {
  for (tdv_idx v = 0; v < m->nv; v++) {
    int cell = !tdv_mesh_vertex_boundary(m, v);
    double a = 0.0, gx = 0.0, gy = 0.0, ax = 0.0, ay = 0.0;
    if (cell) {
      poly_sums s = cell_sums(m, cc, v);
      a = 0.5 * s.a2;
      ax = s.mx / (double)s.n;
      ay = s.my / (double)s.n;
      /* Area centroid (1 / 6A) sum (p_k + p_{k+1}) cross_k; a polygon of
       * zero area has none, and takes its vertex mean. */
      gx = a != 0.0 ? s.sx / (3.0 * s.a2) : ax;
      gy = a != 0.0 ? s.sy / (3.0 * s.a2) : ay;
    }
    if (area) area[v] = a;
    if (cx) cx[v] = m->x[v] + gx;
    if (cy) cy[v] = m->y[v] + gy;
    if (mx) mx[v] = m->x[v] + ax;
    if (my) my[v] = m->y[v] + ay;
    if (is_cell) is_cell[v] = (unsigned char)cell;
  }
}
