/*
 * elastic_cells.c -- what the elastic model reads off its cell vertices:
 * the cells' faces and centroids, the pinned cells, the signed interfaces
 * (the T1 criterion's and the bowties'), the warm start after a flip and
 * the isogonal strain.  PAPER: sec:isogonal; reference_code.md §4.4, §7.
 */
#include <math.h>

#include <gsl/gsl_math.h>

#include "elastic_internal.h"
#include "internal.h"

tdv_idx tdvi_elastic_cell_faces(const tdv_mesh *m, tdv_idx v, tdv_idx *faces) {
  /* Around v counter-clockwise: the half-edge leaving v after h is the
     twin of the one entering v in h's face. */
  const tdv_idx h0 = m->vert_he[v];
  tdv_idx h = h0, n = 0;
  do {
    faces[n++] = m->he_face[h];
    h = tdv_he_twin(m->he_prev[h]);
  } while (h != h0);
  return n;
}

void tdvi_elastic_scatter(const tdv_elastic_ws *ws, const tdv_mesh *m, const double *u,
                          double *out) {
  for (tdv_idx f = 0; f < m->nf; f++)
    if (ws->unknown[f] != TDV_NONE) {
      out[2 * f] = u[2 * ws->unknown[f]];
      out[2 * f + 1] = u[2 * ws->unknown[f] + 1];
    }
}

void tdvi_elastic_gather(const tdv_elastic_ws *ws, const tdv_mesh *m, const double *v,
                         double *out) {
  for (tdv_idx f = 0; f < m->nf; f++)
    if (ws->unknown[f] != TDV_NONE) {
      out[2 * ws->unknown[f]] = v[2 * f];
      out[2 * ws->unknown[f] + 1] = v[2 * f + 1];
    }
}

void tdvi_elastic_add_step(const tdv_elastic_ws *ws, const tdv_mesh *m, const double *dx,
                           double *r) {
  for (tdv_idx f = 0; f < m->nf; f++)
    if (ws->unknown[f] != TDV_NONE) {
      r[2 * f] += dx[2 * ws->unknown[f]];
      r[2 * f + 1] += dx[2 * ws->unknown[f] + 1];
    }
}

/* Vertex mean of cell v's polygon (v interior); *touches = 1 when one of
   its faces has a boundary vertex. */
static void centroid(const tdv_mesh *m, const double *r, tdv_idx v, double c[2], int *touches) {
  const tdv_idx h0 = m->vert_he[v];
  tdv_idx h = h0, n = 0;
  c[0] = c[1] = 0.0;
  *touches = 0;
  do {
    const tdv_idx f = m->he_face[h];
    tdv_idx g = m->face_he[f];
    for (int k = 0; k < 3; k++, g = m->he_next[g])
      *touches |= tdv_mesh_vertex_boundary(m, m->he_orig[g]);
    c[0] += r[2 * f];
    c[1] += r[2 * f + 1];
    n++;
    h = tdv_he_twin(m->he_prev[h]);
  } while (h != h0);
  c[0] /= (double)n;
  c[1] /= (double)n;
}

void tdv_elastic_centroids(const tdv_mesh *m, const double *r, double *c) {
  for (tdv_idx v = 0; v < m->nv; v++) {
    int touches;
    if (tdv_mesh_vertex_boundary(m, v))
      c[2 * v] = c[2 * v + 1] = NAN;
    else
      centroid(m, r, v, c + 2 * v, &touches);
  }
}

void tdv_elastic_pin(const tdv_mesh *m, const double *r, double *pins, tdv_idx *npinned) {
  tdv_idx n = 0;
  for (tdv_idx v = 0; v < m->nv; v++) {
    int touches = 0;
    double c[2] = {NAN, NAN};
    if (!tdv_mesh_vertex_boundary(m, v)) centroid(m, r, v, c, &touches);
    pins[2 * v] = touches ? c[0] : NAN;
    pins[2 * v + 1] = touches ? c[1] : NAN;
    n += touches;
  }
  *npinned = n;
}

tdv_idx tdv_elastic_cells_inside(const tdv_mesh *m, const double *r, double position) {
  tdv_idx n = 0;
  for (tdv_idx v = 0; v < m->nv; v++) {
    int touches;
    double c[2];
    if (tdv_mesh_vertex_boundary(m, v)) continue;
    centroid(m, r, v, c, &touches);
    n += fabs(c[1]) < position;
  }
  return n;
}

/* u = r_f' - r_f of interior edge e, and the exact sign of u x (b - a). */
static int interface_sign(const tdv_mesh *m, const double *r, tdv_idx e, const tdv_geom *geo,
                          double u[2]) {
  const tdv_idx f = m->he_face[2 * e], g = m->he_face[2 * e + 1];
  const tdv_idx va = m->he_orig[2 * e], vb = m->he_orig[2 * e + 1];
  const double a[2] = {m->x[va], m->y[va]}, b[2] = {m->x[vb], m->y[vb]};
  u[0] = r[2 * g] - r[2 * f];
  u[1] = r[2 * g + 1] - r[2 * f + 1];
  return geo->cross_sign(r + 2 * f, r + 2 * g, a, b);
}

double tdv_elastic_interface_length(const tdv_mesh *m, const double *r, tdv_idx e,
                                    const tdv_geom *geo) {
  double u[2];
  const int sign = interface_sign(m, r, e, geo, u);
  return sign < 0 ? -hypot(u[0], u[1]) : hypot(u[0], u[1]);
}

tdv_idx tdv_elastic_bowties(const tdv_mesh *m, const double *r, const tdv_geom *geo) {
  tdv_idx n = 0;
  for (tdv_idx e = 0; e < m->ne; e++) {
    double u[2];
    if (tdvi_elastic_cell_interface(m, e)) n += interface_sign(m, r, e, geo, u) < 0;
  }
  return n;
}

/*
 * After the flip of e, 2e runs d -> c in f0 and 2e+1 runs c -> d in f1
 * (tdv_mesh_flip); the new t is (c - d) rotated by -90 degrees.  The old
 * interface u = r_f1 - r_f0, rotated by 90 degrees about its midpoint, is
 * the warm start: the rotation whose image points along t.
 */
void tdv_elastic_after_flip(const tdv_mesh *m, tdv_idx e, double *r) {
  const tdv_idx f0 = m->he_face[2 * e], f1 = m->he_face[2 * e + 1];
  const tdv_idx vd = m->he_orig[2 * e], vc = m->he_orig[2 * e + 1];
  const double tx = m->y[vc] - m->y[vd], ty = -(m->x[vc] - m->x[vd]);
  const double ux = r[2 * f1] - r[2 * f0], uy = r[2 * f1 + 1] - r[2 * f0 + 1];
  const double mx = 0.5 * (r[2 * f0] + r[2 * f1]), my = 0.5 * (r[2 * f0 + 1] + r[2 * f1 + 1]);
  double wx = -uy, wy = ux; /* counter-clockwise */
  if (wx * tx + wy * ty < 0) {
    wx = -wx;
    wy = -wy;
  }
  r[2 * f0] = mx - 0.5 * wx;
  r[2 * f0 + 1] = my - 0.5 * wy;
  r[2 * f1] = mx + 0.5 * wx;
  r[2 * f1 + 1] = my + 0.5 * wy;
}

/* M = C T^T (T T^T)^-1 of one kite (tdv_elastic.h), added to sum[4]
   (row-major); 0 when T T^T is singular (a collinear kite). */
static int add_kite_map(const tdv_mesh *m, const double *cent, const tdv_idx k[4], double sum[4]) {
  double tm[2] = {0, 0}, cm[2] = {0, 0}, A[3] = {0, 0, 0}, B[4] = {0, 0, 0, 0}, det;
  for (int i = 0; i < 4; i++) {
    tm[0] += 0.25 * m->x[k[i]];
    tm[1] += 0.25 * m->y[k[i]];
    cm[0] += 0.25 * cent[2 * k[i]];
    cm[1] += 0.25 * cent[2 * k[i] + 1];
  }
  for (int i = 0; i < 4; i++) {
    const double t[2] = {m->x[k[i]] - tm[0], m->y[k[i]] - tm[1]};
    const double c[2] = {cent[2 * k[i]] - cm[0], cent[2 * k[i] + 1] - cm[1]};
    A[0] += t[0] * t[0];
    A[1] += t[0] * t[1];
    A[2] += t[1] * t[1];
    B[0] += c[0] * t[0];
    B[1] += c[0] * t[1];
    B[2] += c[1] * t[0];
    B[3] += c[1] * t[1];
  }
  det = A[0] * A[2] - A[1] * A[1];
  if (!(det > 0)) return 0;
  /* B A^-1 with A^-1 = [A2 -A1; -A1 A0] / det */
  sum[0] += (B[0] * A[2] - B[1] * A[1]) / det;
  sum[1] += (-B[0] * A[1] + B[1] * A[0]) / det;
  sum[2] += (B[2] * A[2] - B[3] * A[1]) / det;
  sum[3] += (-B[2] * A[1] + B[3] * A[0]) / det;
  return 1;
}

void tdv_elastic_iso_strain(const tdv_mesh *m, const double *r, double *cent, double *strain,
                            double *angle) {
  double sum[4] = {0, 0, 0, 0}, a, b, d, half_trace, dev;
  tdv_idx n = 0;
  tdv_elastic_centroids(m, r, cent);
  for (tdv_idx e = 0; e < m->ne; e++) {
    tdv_idx k[4];
    int complete = 1;
    if (!tdv_mesh_edge_interior(m, e)) continue;
    tdv_mesh_kite(m, e, k, NULL);
    for (int i = 0; i < 4; i++) complete &= !tdv_mesh_vertex_boundary(m, k[i]);
    if (complete) n += add_kite_map(m, cent, k, sum);
  }
  *strain = *angle = 0.0;
  if (n == 0) return;
  /* U = sym(mean M) = [a b; b d]: eigenvalues (a+d)/2 +- dev */
  a = sum[0] / (double)n;
  d = sum[3] / (double)n;
  b = 0.5 * (sum[1] + sum[2]) / (double)n;
  half_trace = 0.5 * (a + d);
  dev = hypot(0.5 * (a - d), b);
  if (!(half_trace > 0)) return;
  *strain = dev / half_trace;
  *angle = dev > 0 ? 0.5 * atan2(2 * b, a - d) : 0.0;
  if (*angle < 0) *angle += M_PI;
}
