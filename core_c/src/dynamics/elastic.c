/*
 * elastic.c -- the elastic model's cell vertices (tdv_elastic.h): the
 * energy as residuals with their analytic Jacobian, and the damped Newton
 * (Levenberg-Marquardt) solve on the Gauss-Newton Hessian model.
 * PAPER: sec:TDV-model; reference_code.md §5.2.  The linear algebra is the
 * bridge's (geo->lsq_solve); the cell-level measures built on the same
 * cell lists (centroids, pins, isogonal strain, interfaces) are in
 * elastic_cells.c.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "elastic_internal.h"
#include "internal.h"

/* Levenberg-Marquardt damping d, relative to the largest diagonal entry of
   the model (the stiffest unknown): it starts as an almost undamped
   Newton step, a rejected step raises it tenfold and an accepted one
   lowers it tenfold.  Its floor keeps the model's exact null modes (a
   common translation of a free patch) an eigenvalue d well above the
   bridge's test for a numerically singular matrix (pivot ratio about
   1e-13); past LM_DAMPING_MAX no descent is left to find in double
   arithmetic. */
#define LM_DAMPING_START 1e-8
#define LM_DAMPING_MIN 1e-11
#define LM_DAMPING_MAX 1e8

/* The energy is stationary to round-off when a step changes it by at most
   LM_FLAT relative (a few hundred ulps of a sum of some 10^4 terms) and
   moves no vertex more than LM_FLAT_STEPS x tol: near a soft mode the
   step can stay just above tol while the energy no longer changes. */
#define LM_FLAT 1e-13
#define LM_FLAT_STEPS 100

tdv_elastic_opts tdv_elastic_opts_default(void) {
  tdv_elastic_opts o;
  o.mu = 1.0;
  o.lambda = 1.0;
  o.iso = 0.0;
  o.iso_angle = 0.0;
  o.angle_penalty = 1000.0;
  o.eps_shape = 1e-3;
  o.eps_angle = 1e-3;
  o.ring_modulus = 0.2;
  o.boundary_modulus = 2.0;
  o.walls = TDV_WALLS_NONE;
  o.wall_position = 0.0;
  o.wall_weight = 5000.0;
  o.tol = 1e-6;
  o.max_iter = 1000;
  return o;
}

static int nonneg(double v) { return isfinite(v) && v >= 0.0; }

tdv_status tdv_elastic_opts_check(const tdv_elastic_opts *o, tdv_err *err) {
  if (!o) return TDV_FAIL(err, TDV_EINVAL, "elastic: NULL options");
  if (!nonneg(o->mu) || !nonneg(o->lambda) || !nonneg(o->angle_penalty) ||
      !nonneg(o->ring_modulus) || !nonneg(o->boundary_modulus) || !nonneg(o->wall_weight) ||
      !nonneg(o->wall_position))
    return TDV_FAIL(err, TDV_EINVAL,
                    "elastic: moduli, penalties and wall position must be finite and >= 0");
  if (!(fabs(o->iso) < 1.0) || !isfinite(o->iso_angle))
    return TDV_FAIL(err, TDV_EINVAL, "elastic: iso %g not in (-1, 1) or angle not finite",
                    o->iso);
  if (!(o->eps_shape > 0) || !(o->eps_angle > 0) || !isfinite(o->eps_shape) ||
      !isfinite(o->eps_angle))
    return TDV_FAIL(err, TDV_EINVAL, "elastic: mollifiers must be finite and > 0");
  if (o->walls < TDV_WALLS_NONE || o->walls > TDV_WALLS_PINNED)
    return TDV_FAIL(err, TDV_EINVAL, "elastic: walls %d", o->walls);
  if (!(o->tol > 0) || !isfinite(o->tol) || o->max_iter < 1)
    return TDV_FAIL(err, TDV_EINVAL, "elastic: tol %g, max_iter %d", o->tol, o->max_iter);
  return TDV_OK;
}

tdv_elastic_ws *tdv_elastic_ws_alloc(const tdv_mesh *m, tdv_err *err) {
  tdv_elastic_ws *ws;
  size_t nv, ne, nf;
  if (!m) {
    TDV_FAIL(err, TDV_EINVAL, "elastic: NULL mesh");
    return NULL;
  }
  nv = (size_t)m->nv;
  ne = (size_t)m->ne;
  nf = (size_t)m->nf;
  ws = tdvi_calloc(1, sizeof *ws, "elastic workspace", err);
  if (!ws) return NULL;
  ws->nv = m->nv;
  ws->ne = m->ne;
  ws->nf = m->nf;
  /* A cell lists each of its faces once: at most 3 nf entries.  Residuals:
     4 per cell, 3 per edge, 2 per walled cell, and the curvature rows, 2
     per polygon edge and per edge.  Jacobian entries: 16 per cell face (4
     residuals x 2 polygon edges x 2 coordinates), 8 per cell face for
     walls, 12 per edge, 4 per curvature row. */
  ws->cap_res = 6 * nv + 3 * ne + 2 * 3 * nf + 2 * ne;
  ws->cap_jac = 24 * 3 * nf + 12 * ne + 8 * 3 * nf + 8 * ne;
  ws->cell_start = tdvi_calloc(nv + 1, sizeof *ws->cell_start, "elastic cells", err);
  ws->cell_faces = ws->cell_start ? tdvi_calloc(3 * nf, sizeof *ws->cell_faces, "elastic cells", err) : NULL;
  ws->cell_vertex = ws->cell_faces ? tdvi_calloc(nv, sizeof *ws->cell_vertex, "elastic cells", err) : NULL;
  ws->cell_weight = ws->cell_vertex ? tdvi_calloc(nv, sizeof *ws->cell_weight, "elastic cells", err) : NULL;
  ws->unknown = ws->cell_weight ? tdvi_calloc(nf, sizeof *ws->unknown, "elastic unknowns", err) : NULL;
  ws->res = ws->unknown ? tdvi_calloc(ws->cap_res, sizeof *ws->res, "elastic residuals", err) : NULL;
  ws->rows = ws->res ? tdvi_calloc(ws->cap_jac, sizeof *ws->rows, "elastic Jacobian", err) : NULL;
  ws->cols = ws->rows ? tdvi_calloc(ws->cap_jac, sizeof *ws->cols, "elastic Jacobian", err) : NULL;
  ws->vals = ws->cols ? tdvi_calloc(ws->cap_jac, sizeof *ws->vals, "elastic Jacobian", err) : NULL;
  ws->trial = ws->vals ? tdvi_calloc(2 * nf, sizeof *ws->trial, "elastic trial", err) : NULL;
  ws->dx = ws->trial ? tdvi_calloc(2 * nf, sizeof *ws->dx, "elastic step", err) : NULL;
  ws->minus_res = ws->dx ? tdvi_calloc(ws->cap_res, sizeof *ws->minus_res, "elastic rhs", err) : NULL;
  ws->row_sign = ws->minus_res ? tdvi_calloc(ws->cap_res, sizeof *ws->row_sign, "elastic rows", err) : NULL;
  if (!ws->row_sign) {
    tdv_elastic_ws_free(ws);
    return NULL;
  }
  return ws;
}

void tdv_elastic_ws_free(tdv_elastic_ws *ws) {
  if (!ws) return;
  free(ws->cell_start);
  free(ws->cell_faces);
  free(ws->cell_vertex);
  free(ws->cell_weight);
  free(ws->unknown);
  free(ws->res);
  free(ws->rows);
  free(ws->cols);
  free(ws->vals);
  free(ws->trial);
  free(ws->dx);
  free(ws->minus_res);
  free(ws->row_sign);
  free(ws);
}

/* ---- the cells of the current topology --------------------------------- */

/* Cell lists, weights and the unknowns of p's mesh (its topology may have
   changed since the last call: flips). */
static tdv_status setup(tdv_elastic_ws *ws, const tdv_elastic_problem *p, tdv_err *err) {
  const tdv_mesh *m = p->m;
  const tdv_elastic_opts *o = p->opt;
  tdv_idx v, f, e, k = 0, nc = 0;
  tdv_status st;
  if (!ws || !p || !m || !o) return TDV_FAIL(err, TDV_EINVAL, "elastic: NULL argument");
  if (m->nv != ws->nv || m->ne != ws->ne || m->nf != ws->nf)
    return TDV_FAIL(err, TDV_EINVAL, "elastic: workspace for another mesh size");
  if ((st = tdv_elastic_opts_check(o, err)) != TDV_OK) return st;
  for (f = 0; f < m->nf; f++) ws->unknown[f] = TDV_NONE;
  for (v = 0; v < m->nv; v++) {
    int ring = 0, boundary = 0;
    tdv_idx n;
    if (tdv_mesh_vertex_boundary(m, v)) continue;
    ws->cell_start[nc] = k;
    n = tdvi_elastic_cell_faces(m, v, ws->cell_faces + k);
    for (tdv_idx i = 0; i < n; i++) {
      tdv_idx fi = ws->cell_faces[k + i], h = m->face_he[fi];
      ring |= p->ring && p->ring[fi];
      for (int j = 0; j < 3; j++, h = m->he_next[h])
        boundary |= tdv_mesh_vertex_boundary(m, m->he_orig[h]);
      ws->unknown[fi] = 0;
    }
    ws->cell_vertex[nc] = v;
    ws->cell_weight[nc] = (ring ? o->ring_modulus : 1.0) * (boundary ? o->boundary_modulus : 1.0);
    k += n;
    nc++;
  }
  ws->cell_start[nc] = k;
  ws->ncell = nc;
  ws->nunknown = 0;
  for (f = 0; f < m->nf; f++)
    if (ws->unknown[f] == 0) ws->unknown[f] = ws->nunknown++;
  ws->ninterior = 0;
  for (e = 0; e < m->ne; e++) ws->ninterior += tdvi_elastic_cell_interface(m, e);
  if (nc == 0 || ws->ninterior == 0)
    return TDV_FAIL(err, TDV_EDEGEN, "elastic: %d complete cells, %d interior edges", (int)nc,
                    (int)ws->ninterior);
  return TDV_OK;
}

/* ---- residuals and Jacobian -------------------------------------------- */

typedef struct assembly {
  tdv_elastic_ws *ws;
  size_t nres, njac;
  int jac;   /* 1: write the Jacobian entries too */
  int exact; /* 1: curvature rows of both signs (the Newton Hessian) */
} assembly;

static size_t add_residual(assembly *a, double value) {
  a->ws->res[a->nres] = value;
  a->ws->row_sign[a->nres] = 1;
  return a->nres++;
}

/* d residual(row) / d r_f[c] += val, for a free face. */
static void add_entry(assembly *a, size_t row, tdv_idx f, int c, double val) {
  tdv_elastic_ws *ws = a->ws;
  if (!a->jac || ws->unknown[f] == TDV_NONE || val == 0.0) return;
  ws->rows[a->njac] = (int32_t)row;
  ws->cols[a->njac] = 2 * ws->unknown[f] + c;
  ws->vals[a->njac] = val;
  a->njac++;
}

/* The second-order part of a block, sum_k rho_k d^2 rho_k / dl^2 = B
   (xx, xy, yy) for l = r_plus - r_minus, made positive semidefinite by
   dropping its negative eigenvalues, as rows L with L^T L = B+ and
   residual 0: appended to the Gauss-Newton rows they turn J^T J into
   J^T J + B+, a positive semidefinite Newton model (the gradient is
   unchanged, their residuals being 0).  With a->exact the negative
   eigenvalues give rows of sign -1 (J^T S J = J^T J + B, the Newton
   Hessian, for tests).  Only with the Jacobian. */
static void add_curvature(assembly *a, const double B[3], tdv_idx plus, tdv_idx minus) {
  const double mean = 0.5 * (B[0] + B[2]), rad = hypot(0.5 * (B[0] - B[2]), B[1]);
  const double th = 0.5 * atan2(2 * B[1], B[0] - B[2]);
  const double lam[2] = {mean + rad, mean - rad};
  const double v[2][2] = {{cos(th), sin(th)}, {-sin(th), cos(th)}};
  if (!a->jac) return;
  for (int k = 0; k < 2; k++) {
    size_t row;
    double w;
    if (!(lam[k] > 0) && !(a->exact && lam[k] < 0)) continue;
    w = sqrt(fabs(lam[k]));
    row = add_residual(a, 0.0);
    if (lam[k] < 0) a->ws->row_sign[row] = -1;
    for (int q = 0; q < 2; q++) {
      add_entry(a, row, plus, q, w * v[k][q]);
      add_entry(a, row, minus, q, -w * v[k][q]);
    }
  }
}

/* S0 as (xx, xy, yy). */
static void rest_shape(const tdv_elastic_opts *o, double s0[3]) {
  const double c = cos(o->iso_angle), s = sin(o->iso_angle), lx = sqrt(3.0) * (1 - o->iso),
               ly = sqrt(3.0) * (1 + o->iso);
  s0[0] = c * c * lx + s * s * ly;
  s0[1] = c * s * (lx - ly);
  s0[2] = s * s * lx + c * c * ly;
}

/* Shape residuals of cell i (and the wall residuals of its centroid). */
static void cell_terms(assembly *a, const tdv_elastic_problem *p, const double *r, tdv_idx i,
                       const double s0[3]) {
  tdv_elastic_ws *ws = a->ws;
  const tdv_elastic_opts *o = p->opt;
  const tdv_idx *cf = ws->cell_faces + ws->cell_start[i];
  const tdv_idx n = ws->cell_start[i + 1] - ws->cell_start[i], v = ws->cell_vertex[i];
  const double eps2 = o->eps_shape * o->eps_shape, w = ws->cell_weight[i];
  const double cxx = sqrt(w * o->mu), cxy = sqrt(2 * w * o->mu), cb = sqrt(w * o->lambda);
  double S[3] = {0, 0, 0}, c[2] = {0, 0};
  size_t row;
  for (tdv_idx j = 0; j < n; j++) {
    const tdv_idx f0 = cf[j], f1 = cf[(j + 1) % n];
    const double lx = r[2 * f1] - r[2 * f0], ly = r[2 * f1 + 1] - r[2 * f0 + 1];
    const double g = 1.0 / sqrt(lx * lx + ly * ly + eps2);
    S[0] += lx * lx * g;
    S[1] += lx * ly * g;
    S[2] += ly * ly * g;
    c[0] += r[2 * f0];
    c[1] += r[2 * f0 + 1];
  }
  row = add_residual(a, cxx * (S[0] - s0[0]));
  add_residual(a, cxx * (S[2] - s0[2]));
  add_residual(a, cxy * (S[1] - s0[1]));
  add_residual(a, cb * (S[0] + S[2] - s0[0] - s0[2]));
  if (a->jac) {
    const double *rho = ws->res + row;
    /* sum_k rho_k d^2 rho_k = d^2 (g l^T W l) per polygon edge */
    const double Wxx = rho[0] * cxx + rho[3] * cb, Wyy = rho[1] * cxx + rho[3] * cb,
                 Wxy = 0.5 * rho[2] * cxy;
    for (tdv_idx j = 0; j < n; j++) {
      const tdv_idx f0 = cf[j], f1 = cf[(j + 1) % n];
      const double lx = r[2 * f1] - r[2 * f0], ly = r[2 * f1 + 1] - r[2 * f0 + 1];
      const double g = 1.0 / sqrt(lx * lx + ly * ly + eps2), g3 = g * g * g, g5 = g3 * g * g;
      const double Wl[2] = {Wxx * lx + Wxy * ly, Wxy * lx + Wyy * ly};
      const double q = lx * Wl[0] + ly * Wl[1];
      /* 2 W g - 2 g^3 (W l l^T + l l^T W) + q (-g^3 I + 3 g^5 l l^T) */
      const double B[3] = {2 * Wxx * g - 4 * g3 * Wl[0] * lx + q * (-g3 + 3 * g5 * lx * lx),
                           2 * Wxy * g - 2 * g3 * (Wl[0] * ly + Wl[1] * lx) + 3 * q * g5 * lx * ly,
                           2 * Wyy * g - 4 * g3 * Wl[1] * ly + q * (-g3 + 3 * g5 * ly * ly)};
      add_curvature(a, B, f1, f0);
    }
    for (tdv_idx j = 0; j < n; j++) {
      const tdv_idx f0 = cf[j], f1 = cf[(j + 1) % n];
      const double lx = r[2 * f1] - r[2 * f0], ly = r[2 * f1 + 1] - r[2 * f0 + 1];
      const double g = 1.0 / sqrt(lx * lx + ly * ly + eps2), g3 = g * g * g;
      /* d(S_xx, S_yy, S_xy)/d(l_x, l_y) of l l^T g, g = (|l|^2 + eps^2)^(-1/2) */
      const double d[3][2] = {{2 * lx * g - lx * lx * lx * g3, -lx * lx * ly * g3},
                              {-lx * ly * ly * g3, 2 * ly * g - ly * ly * ly * g3},
                              {ly * g - lx * lx * ly * g3, lx * g - lx * ly * ly * g3}};
      for (int q = 0; q < 2; q++) {
        const double dxx = cxx * d[0][q], dyy = cxx * d[1][q], dxy = cxy * d[2][q],
                     dtr = cb * (d[0][q] + d[1][q]);
        add_entry(a, row, f1, q, dxx);
        add_entry(a, row, f0, q, -dxx);
        add_entry(a, row + 1, f1, q, dyy);
        add_entry(a, row + 1, f0, q, -dyy);
        add_entry(a, row + 2, f1, q, dxy);
        add_entry(a, row + 2, f0, q, -dxy);
        add_entry(a, row + 3, f1, q, dtr);
        add_entry(a, row + 3, f0, q, -dtr);
      }
    }
  }
  /* Walls act on the vertex mean c of the polygon: dc/dr_f = 1/n. */
  c[0] /= (double)n;
  c[1] /= (double)n;
  if (o->walls == TDV_WALLS_NONE) return;
  {
    const double sw = sqrt(o->wall_weight), dn = sw / (double)n;
    if (o->walls == TDV_WALLS_SLIP_Y) {
      const double y = c[1], beyond = y > o->wall_position    ? y - o->wall_position
                                      : y < -o->wall_position ? y + o->wall_position
                                                              : 0.0;
      if (beyond == 0.0) return;
      row = add_residual(a, sw * beyond);
      for (tdv_idx j = 0; j < n; j++) add_entry(a, row, cf[j], 1, dn);
    } else if (p->pins && isfinite(p->pins[2 * v])) {
      row = add_residual(a, sw * (c[0] - p->pins[2 * v]));
      add_residual(a, sw * (c[1] - p->pins[2 * v + 1]));
      for (tdv_idx j = 0; j < n; j++) {
        add_entry(a, row, cf[j], 0, dn);
        add_entry(a, row + 1, cf[j], 1, dn);
      }
    }
  }
}

/* Angle residuals of interior edge e. */
static void edge_terms(assembly *a, const tdv_elastic_problem *p, const double *r, tdv_idx e,
                       double coef) {
  const tdv_mesh *m = p->m;
  const tdv_idx f = m->he_face[2 * e], g = m->he_face[2 * e + 1];
  const tdv_idx va = m->he_orig[2 * e], vb = m->he_orig[2 * e + 1];
  const double dx = m->x[vb] - m->x[va], dy = m->y[vb] - m->y[va], L = hypot(dx, dy);
  const double tx = dy / L, ty = -dx / L;
  const double ux = r[2 * g] - r[2 * f], uy = r[2 * g + 1] - r[2 * f + 1];
  const double e1 = p->opt->eps_angle, h = 1.0 / sqrt(ux * ux + uy * uy + e1 * e1), h3 = h * h * h;
  const size_t row = add_residual(a, coef * (ux * h - tx));
  add_residual(a, coef * (uy * h - ty));
  add_residual(a, coef * e1 * h);
  if (!a->jac) return;
  {
    /* sum_k rho_k d^2 rho_k / du^2 with v = e - t:
       coef^2 [-h^3 (v u^T + u v^T) + (v.u + eps1^2 h) (-h^3 I + 3 h^5 u u^T)] */
    const double vx = ux * h - tx, vy = uy * h - ty, c2 = coef * coef;
    const double s2 = vx * ux + vy * uy + e1 * e1 * h, h5 = h3 * h * h;
    const double B[3] = {c2 * (-2 * h3 * vx * ux + s2 * (-h3 + 3 * h5 * ux * ux)),
                         c2 * (-h3 * (vx * uy + ux * vy) + s2 * 3 * h5 * ux * uy),
                         c2 * (-2 * h3 * vy * uy + s2 * (-h3 + 3 * h5 * uy * uy))};
    add_curvature(a, B, g, f);
  }
  {
    /* d(e_x, e_y, eps1 h)/d(u_x, u_y); u = r_g - r_f */
    const double d[3][2] = {{h - ux * ux * h3, -ux * uy * h3},
                            {-ux * uy * h3, h - uy * uy * h3},
                            {-e1 * ux * h3, -e1 * uy * h3}};
    for (int k = 0; k < 3; k++)
      for (int q = 0; q < 2; q++) {
        add_entry(a, row + (size_t)k, g, q, coef * d[k][q]);
        add_entry(a, row + (size_t)k, f, q, -coef * d[k][q]);
      }
  }
}

/* Residuals (and the Jacobian when jac: 1 with the model's curvature
   rows, 2 with the Newton Hessian's) at r; *F = sum of squares. */
static tdv_status assemble(tdv_elastic_ws *ws, const tdv_elastic_problem *p, const double *r,
                           int jac, double *F, tdv_err *err) {
  assembly a = {ws, 0, 0, jac != 0, jac == 2};
  const double coef = sqrt(0.5 * p->opt->angle_penalty * (double)ws->ncell / (double)ws->ninterior);
  double s0[3], sum = 0.0;
  rest_shape(p->opt, s0);
  for (tdv_idx i = 0; i < ws->ncell; i++) cell_terms(&a, p, r, i, s0);
  for (tdv_idx e = 0; e < p->m->ne; e++)
    if (tdvi_elastic_cell_interface(p->m, e)) edge_terms(&a, p, r, e, coef);
  for (size_t k = 0; k < a.nres; k++) sum += ws->res[k] * ws->res[k];
  if (!isfinite(sum)) {
    for (tdv_idx f = 0; f < p->m->nf; f++)
      if (!isfinite(r[2 * f]) || !isfinite(r[2 * f + 1]))
        return TDV_FAIL(err, TDV_ERANGE, "elastic: cell vertex of face %d is not finite", (int)f);
    return TDV_FAIL(err, TDV_ERANGE, "elastic: energy not finite (a collapsed tension edge)");
  }
  ws->nres = a.nres;
  ws->njac = a.njac;
  *F = sum;
  return TDV_OK;
}

tdv_status tdv_elastic_energy(tdv_elastic_ws *ws, const tdv_elastic_problem *p, const double *r,
                              double *E, double *grad, tdv_err *err) {
  double F;
  tdv_status st = r && E ? setup(ws, p, err) : TDV_FAIL(err, TDV_EINVAL, "elastic: NULL argument");
  if (st == TDV_OK) st = assemble(ws, p, r, grad != NULL, &F, err);
  if (st != TDV_OK) return st;
  *E = F / (double)ws->ncell;
  if (grad) {
    /* dE/dr = 2 J^T rho / Nc */
    memset(ws->dx, 0, 2 * (size_t)ws->nunknown * sizeof *ws->dx);
    for (size_t k = 0; k < ws->njac; k++)
      ws->dx[ws->cols[k]] += 2.0 * ws->vals[k] * ws->res[ws->rows[k]] / (double)ws->ncell;
    memset(grad, 0, 2 * (size_t)p->m->nf * sizeof *grad);
    tdvi_elastic_scatter(ws, p->m, ws->dx, grad);
  }
  return TDV_OK;
}

tdv_status tdv_elastic_residuals(tdv_elastic_ws *ws, const tdv_elastic_problem *p,
                                 const double *r, double *res, size_t cap, size_t *n,
                                 tdv_idx *ncell, tdv_err *err) {
  double F;
  tdv_status st = r && res && n && ncell ? setup(ws, p, err)
                                         : TDV_FAIL(err, TDV_EINVAL, "elastic: NULL argument");
  if (st == TDV_OK) st = assemble(ws, p, r, 0, &F, err);
  if (st != TDV_OK) return st;
  *n = ws->nres;
  *ncell = ws->ncell;
  if (ws->nres > cap)
    return TDV_FAIL(err, TDV_ERANGE, "elastic: %zu residuals, room for %zu", ws->nres, cap);
  memcpy(res, ws->res, ws->nres * sizeof *res);
  return TDV_OK;
}

tdv_status tdv_elastic_hessian_apply(tdv_elastic_ws *ws, const tdv_elastic_problem *p,
                                     const double *r, int exact, const double *v, double *Hv,
                                     tdv_err *err) {
  double F;
  tdv_status st = r && v && Hv ? setup(ws, p, err)
                               : TDV_FAIL(err, TDV_EINVAL, "elastic: NULL argument");
  if (st == TDV_OK) st = assemble(ws, p, r, exact ? 2 : 1, &F, err);
  if (st != TDV_OK) return st;
  /* Jv into minus_res, then 2 J^T (Jv) / Nc */
  memset(ws->minus_res, 0, ws->nres * sizeof *ws->minus_res);
  tdvi_elastic_gather(ws, p->m, v, ws->trial);
  for (size_t k = 0; k < ws->njac; k++)
    ws->minus_res[ws->rows[k]] += ws->vals[k] * ws->trial[ws->cols[k]];
  memset(ws->dx, 0, 2 * (size_t)ws->nunknown * sizeof *ws->dx);
  for (size_t k = 0; k < ws->njac; k++)
    ws->dx[ws->cols[k]] += 2.0 * ws->row_sign[ws->rows[k]] * ws->vals[k] *
                           ws->minus_res[ws->rows[k]] / (double)ws->ncell;
  memset(Hv, 0, 2 * (size_t)p->m->nf * sizeof *Hv);
  tdvi_elastic_scatter(ws, p->m, ws->dx, Hv);
  return TDV_OK;
}

/* ---- the solve ---------------------------------------------------------- */

/* The largest diagonal entry of J^T J over the n unknowns, the sum of the
   squares of each column's entries (a column's repeated entries, which
   the bridge sums, counted apart: within a factor 2, enough for a scale).
   dx is scratch. */
static double largest_diagonal(tdv_elastic_ws *ws, int32_t n) {
  double big = 0.0;
  memset(ws->dx, 0, (size_t)n * sizeof *ws->dx);
  for (size_t k = 0; k < ws->njac; k++) ws->dx[ws->cols[k]] += ws->vals[k] * ws->vals[k];
  for (int32_t j = 0; j < n; j++) big = fmax(big, ws->dx[j]);
  return big > 0 ? big : 1.0;
}

/* The fixed faces' cell vertices: their circumcentres. */
static tdv_status fixed_faces(const tdv_elastic_ws *ws, const tdv_mesh *m, const tdv_geom *geo,
                              double *r, tdv_err *err) {
  for (tdv_idx f = 0; f < m->nf; f++) {
    tdv_idx h = m->face_he[f];
    double pt[3][2];
    tdv_status st;
    if (ws->unknown[f] != TDV_NONE) continue;
    for (int k = 0; k < 3; k++, h = m->he_next[h]) {
      pt[k][0] = m->x[m->he_orig[h]];
      pt[k][1] = m->y[m->he_orig[h]];
    }
    st = geo->circumcenter(pt[0], pt[1], pt[2], r + 2 * f, err);
    if (st != TDV_OK) return st;
  }
  return TDV_OK;
}

tdv_status tdv_elastic_solve(tdv_elastic_ws *ws, const tdv_elastic_problem *p, const tdv_geom *geo,
                             double *r, tdv_elastic_report *rep, tdv_err *err) {
  double F = 0.0, damping = LM_DAMPING_START, step = INFINITY, stiff = 0.0;
  int flat = 0; /* stationary to round-off */
  int it = 0;
  tdv_status st;
  if (!geo || !geo->lsq_solve || !geo->circumcenter || !r)
    return TDV_FAIL(err, TDV_EINVAL, "elastic: NULL geometry or cell vertices");
  st = setup(ws, p, err);
  if (st == TDV_OK) st = fixed_faces(ws, p->m, geo, r, err);
  if (st == TDV_OK) st = assemble(ws, p, r, 1, &F, err);
  while (st == TDV_OK && step > p->opt->tol && !flat) {
    double Ft;
    const int32_t n = 2 * ws->nunknown;
    if (it == p->opt->max_iter)
      return TDV_FAIL(err, TDV_ENOCONV,
                      "elastic: not converged after %d iterations (last step %.3g > tol %.3g)",
                      it, step, p->opt->tol);
    if (damping > LM_DAMPING_MAX)
      return TDV_FAIL(err, TDV_ENOCONV,
                      "elastic: no descent at damping %.3g (energy %.17g, iteration %d)", damping,
                      F / (double)ws->ncell, it);
    it++;
    for (size_t k = 0; k < ws->nres; k++) ws->minus_res[k] = -ws->res[k];
    stiff = largest_diagonal(ws, n);
    st = geo->lsq_solve((int32_t)ws->nres, n, ws->njac, ws->rows, ws->cols, ws->vals,
                        ws->minus_res, damping * stiff, ws->dx, err);
    if (st != TDV_OK) return st;
    step = 0.0;
    for (int32_t j = 0; j < n; j++) step = fmax(step, fabs(ws->dx[j]));
    memcpy(ws->trial, r, 2 * (size_t)p->m->nf * sizeof *r);
    tdvi_elastic_add_step(ws, p->m, ws->dx, ws->trial);
    /* The trial's residuals overwrite those at r: r's are rebuilt when
       the iteration goes on from r. */
    Ft = INFINITY;
    if (assemble(ws, p, ws->trial, 0, &Ft, NULL) == TDV_OK && Ft <= F) {
      /* Stationary to round-off: a short step that changes the energy
         by no more than its rounding has nothing left to gain. */
      if (F - Ft <= LM_FLAT * F && step <= LM_FLAT_STEPS * p->opt->tol) flat = 1;
      memcpy(r, ws->trial, 2 * (size_t)p->m->nf * sizeof *r);
      F = Ft;
      damping = fmax(damping / 10, LM_DAMPING_MIN);
    } else if (step > p->opt->tol) {
      if (Ft - F <= LM_FLAT * F && step <= LM_FLAT_STEPS * p->opt->tol) flat = 1;
      damping *= 10;
    }
    /* A step within tol ends the solve whether or not it lowered the
       energy: at the minimum a Newton step is round-off. */
    if (step > p->opt->tol && !flat) st = assemble(ws, p, r, 1, &F, err);
  }
  if (st != TDV_OK) return st;
  if (rep) {
    rep->energy = F / (double)ws->ncell;
    rep->residual = step;
    rep->iterations = it;
  }
  return TDV_OK;
}
