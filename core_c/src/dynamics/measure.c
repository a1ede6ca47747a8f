/*
 * measure.c -- order parameters and patch shape at an output step
 * (tdv_measure.h).  PAPER: eq:LTC_definition; reference_code.md §7.
 */
#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include "internal.h"
#include "tdv/tdv_measure.h"
#include "tdv/tdv_gauge.h"
#include "tdv/tdv_t1.h"
#include "tdv/tdv_tension.h"
#include "tdv/tdv_voronoi.h"

/* The reference's box measure: 80th minus 20th percentile (reference §7). */
#define SPREAD_HIGH 0.8
#define SPREAD_LOW 0.2

struct tdv_measure_ws {
  tdv_idx nv, ne, nf;
  tdv_ltc *ltc;      /* [nf] */
  unsigned char *live; /* [nf] live faces: the slots the averages use */
  double *mx, *my;   /* [nv] vertex-mean centroids */
  unsigned char *is_cell; /* [nv] */
  double *buf;       /* [nv] sorted coordinates */
  tdv_measure_reference ref;
};

tdv_measure_ws *tdv_measure_ws_alloc(tdv_idx nv, tdv_idx ne, tdv_idx nf, tdv_err *err) {
  tdv_measure_ws *ws;
  if (nv < 1 || ne < 1 || nf < 1) {
    TDV_FAIL(err, TDV_EINVAL, "measure: empty mesh (%d vertices, %d edges, %d faces)", nv, ne, nf);
    return NULL;
  }
  ws = tdvi_calloc(1, sizeof *ws, "measure workspace", err);
  if (!ws) return NULL;
  ws->nv = nv;
  ws->ne = ne;
  ws->nf = nf;
  ws->ltc = tdvi_calloc((size_t)nf, sizeof *ws->ltc, "measure ltc", err);
  ws->live = tdvi_calloc((size_t)nf, 1, "measure live faces", err);
  ws->mx = tdvi_calloc((size_t)nv, sizeof(double), "measure centroids", err);
  ws->my = tdvi_calloc((size_t)nv, sizeof(double), "measure centroids", err);
  ws->is_cell = tdvi_calloc((size_t)nv, 1, "measure cells", err);
  ws->buf = tdvi_calloc((size_t)nv, sizeof(double), "measure buffer", err);
  if (!ws->ltc || !ws->live || !ws->mx || !ws->my || !ws->is_cell || !ws->buf) {
    tdv_measure_ws_free(ws);
    return NULL;
  }
  return ws;
}

void tdv_measure_ws_free(tdv_measure_ws *ws) {
  if (!ws) return;
  free(ws->ltc);
  free(ws->live);
  free(ws->mx);
  free(ws->my);
  free(ws->is_cell);
  free(ws->buf);
  free(ws);
}

const tdv_ltc *tdv_measure_ltc(const tdv_measure_ws *ws) { return ws->ltc; }

tdv_measure_reference *tdv_measure_reference_of(tdv_measure_ws *ws) { return &ws->ref; }

/* 80/20 percentile spread of the cell coordinates c[] (cells only). */
static double spread(tdv_measure_ws *ws, const double *c, tdv_idx ncell) {
  tdv_idx v, k = 0;
  for (v = 0; v < ws->nv; v++)
    if (ws->is_cell[v]) ws->buf[k++] = c[v];
  gsl_sort(ws->buf, 1, (size_t)ncell);
  return gsl_stats_quantile_from_sorted_data(ws->buf, 1, (size_t)ncell, SPREAD_HIGH) -
         gsl_stats_quantile_from_sorted_data(ws->buf, 1, (size_t)ncell, SPREAD_LOW);
}

/* Second-moment tensor (xx, xy, yy) of the cell centroids about their mean;
   sums in index order. */
static void second_moment(const tdv_measure_ws *ws, tdv_idx ncell, double M[3]) {
  double sx = 0, sy = 0, cx, cy;
  tdv_idx v;
  M[0] = M[1] = M[2] = 0;
  for (v = 0; v < ws->nv; v++)
    if (ws->is_cell[v]) {
      sx += ws->mx[v];
      sy += ws->my[v];
    }
  cx = sx / ncell;
  cy = sy / ncell;
  for (v = 0; v < ws->nv; v++)
    if (ws->is_cell[v]) {
      double dx = ws->mx[v] - cx, dy = ws->my[v] - cy;
      M[0] += dx * dx;
      M[1] += dx * dy;
      M[2] += dy * dy;
    }
  M[0] /= ncell;
  M[1] /= ncell;
  M[2] /= ncell;
}

/* Eigenvalues l1 >= l2 of the symmetric 2x2 (xx, xy, yy). */
static void sym_eig(const double M[3], double *l1, double *l2) {
  double h = 0.5 * (M[0] + M[2]), d = hypot(0.5 * (M[0] - M[2]), M[1]);
  *l1 = h + d;
  *l2 = h - d;
}

/* S^{-1/2} of a symmetric positive definite 2x2 (xx, xy, yy), by the
   closed form sqrt(S) = (S + sqrt(det) I) / sqrt(tr + 2 sqrt(det)). */
static int sym_isqrt(const double S[3], double out[3]) {
  double det = S[0] * S[2] - S[1] * S[1], sd, t, r[3], rdet;
  if (!(det > 0) || !(S[0] > 0)) return 0;
  sd = sqrt(det);
  t = sqrt(S[0] + S[2] + 2 * sd);
  r[0] = (S[0] + sd) / t;
  r[1] = S[1] / t;
  r[2] = (S[2] + sd) / t;
  rdet = r[0] * r[2] - r[1] * r[1];
  out[0] = r[2] / rdet;
  out[1] = -r[1] / rdet;
  out[2] = r[0] / rdet;
  return 1;
}

/* sqrt(m1/m2) of A M A, A symmetric (xx, xy, yy). */
static double relative_aspect(const double A[3], const double M[3]) {
  /* B = A M, then C = B A (symmetric). */
  double b00 = A[0] * M[0] + A[1] * M[1], b01 = A[0] * M[1] + A[1] * M[2];
  double b10 = A[1] * M[0] + A[2] * M[1], b11 = A[1] * M[1] + A[2] * M[2];
  double C[3] = {b00 * A[0] + b01 * A[1], b00 * A[1] + b01 * A[2], b10 * A[1] + b11 * A[2]};
  double l1, l2;
  sym_eig(C, &l1, &l2);
  return sqrt(l1 / l2);
}

static tdv_status shape(tdv_measure_ws *ws, tdv_idx ncell, int set_reference, tdv_measure *out,
                        tdv_err *err) {
  double dx = spread(ws, ws->mx, ncell), dy = spread(ws, ws->my, ncell), M[3];
  second_moment(ws, ncell, M);
  if (!(dx > 0) || !(dy > 0))
    return TDV_FAIL(err, TDV_EDEGEN, "measure: cell patch has zero spread (dx %g, dy %g)", dx, dy);
  if (set_reference || !ws->ref.has_reference) {
    if (!sym_isqrt(M, ws->ref.m0_isqrt))
      return TDV_FAIL(err, TDV_EDEGEN, "measure: reference second moment is singular");
    ws->ref.dx0 = dx;
    ws->ref.dy0 = dy;
    ws->ref.has_reference = 1;
  }
  out->elongation = sqrt((dx / dy) / (ws->ref.dx0 / ws->ref.dy0));
  out->aspect_ratio = relative_aspect(ws->ref.m0_isqrt, M);
  if (!isfinite(out->elongation) || !isfinite(out->aspect_ratio))
    return TDV_FAIL(err, TDV_ERANGE, "measure: non-finite patch shape (elongation %g, aspect %g)",
                    out->elongation, out->aspect_ratio);
  return TDV_OK;
}

tdv_status tdv_measure_take(tdv_measure_ws *ws, const tdv_mesh *m, const tdv_geom *geo,
                            const double *cc, int set_reference, tdv_measure *out,
                            tdv_err *err) {
  tdv_status s;
  tdv_idx v, e, ncell = 0, bowties = 0;
  if (m->nv != ws->nv || m->ne != ws->ne || m->nf != ws->nf)
    return TDV_FAIL(err, TDV_EINVAL, "measure: workspace sized for another mesh");
  s = tdv_ltc_faces(m, geo, ws->ltc, err);
  if (s != TDV_OK) return s;
  for (tdv_idx f = 0; f < m->nf; f++) ws->live[f] = (unsigned char)tdv_mesh_face_live(m, f);
  tdv_ltc_average(ws->ltc, m->nf, ws->live, &out->q, &out->N, &out->Q, &out->theta);

  tdv_voronoi_cells(m, cc, NULL, NULL, NULL, ws->mx, ws->my, ws->is_cell);
  for (v = 0; v < m->nv; v++) ncell += ws->is_cell[v];
  out->cells = ncell;
  if (ncell < 2)
    return TDV_FAIL(err, TDV_EDEGEN, "measure: %d cells; a patch needs at least 2", ncell);

  /* A bowtie's sign is decided exactly (by geo): a co-circular kite whose
     double length rounds to -1e-17 is not one. */
  for (e = 0; e < m->ne; e++) {
    int sign;
    if (!tdv_mesh_edge_interior(m, e)) continue;
    s = tdv_t1_incircle(m, e, geo, &sign, err);
    if (s != TDV_OK) return s;
    bowties += sign > 0;
  }
  out->bowties = bowties;
  return shape(ws, ncell, set_reference, out, err);
}

tdv_status tdv_measure_patch(const tdv_mesh *m, const unsigned char *ring, tdv_patch_shape *out,
                             tdv_err *err) {
  const double pi = 3.14159265358979323846;
  double perimeter = 0, area;
  tdv_idx f, e, v, live = 0, in_ring = 0, at_boundary = 0, active_at_boundary = 0, nb = 0, obtuse = 0;
  int64_t corners = 0;
  tdv_patch_shape p;
  if (!m || !ring || !out) return TDV_FAIL(err, TDV_EINVAL, "measure: NULL mesh, ring or output");
  for (f = 0; f < m->nf; f++) {
    int touches;
    if (!tdv_mesh_face_live(m, f)) continue;
    touches = tdv_tension_face_homeostatic(m, f);
    live++;
    in_ring += ring[f] != 0;
    at_boundary += touches;
    active_at_boundary += touches && !ring[f];
  }
  /* The corners at boundary vertex v: its faces, counter-clockwise from its
     boundary half-edge (face TDV_NONE) until the fan reaches the boundary
     again. */
  for (v = 0; v < m->nv; v++) {
    tdv_idx h;
    if (!tdv_mesh_vertex_boundary(m, v)) continue;
    for (h = m->he_prev[m->vert_he[v]] ^ 1; m->he_face[h] != TDV_NONE; h = m->he_prev[h] ^ 1)
      corners++;
  }
  for (e = 0; e < m->ne; e++) {
    if (!tdv_mesh_edge_live(m, e) || tdv_mesh_edge_interior(m, e)) continue;
    nb++;
    perimeter += tdv_mesh_edge_length(m, e);
    /* one-sided: (|e| / 2) cot of the angle opposite e in its one face */
    obtuse += tdv_voronoi_interface_length(m, e) < 0;
  }
  area = tdv_gauge_total_area(m, m->x, m->y);
  if (nb == 0 || !(area > 0) || !(perimeter > 0))
    return TDV_FAIL(err, TDV_EDEGEN, "measure: patch without boundary or area (%d boundary "
                    "edges, perimeter %g, area %g)", nb, perimeter, area);
  p.perimeter = perimeter;
  p.isoperimetric = 4 * pi * area / (perimeter * perimeter);
  p.ring_fraction = (double)in_ring / live;
  p.boundary_active = at_boundary ? (double)active_at_boundary / at_boundary : 0.0;
  p.boundary_obtuse = (double)obtuse / nb;
  p.boundary_angle = pi * (nb - 2) / (double)corners;
  if (!isfinite(p.perimeter) || !isfinite(p.isoperimetric))
    return TDV_FAIL(err, TDV_ERANGE, "measure: non-finite patch perimeter %g or area %g",
                    perimeter, area);
  *out = p;
  return TDV_OK;
}
