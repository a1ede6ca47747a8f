/*
 * flatten.c -- least-squares flattening of the tension triangulation
 * (damped Newton, linear steps by the bridge) and the relaxation of
 * intrinsic tensions toward the geometric lengths.  PAPER: alg:tissue-sim;
 * reference_code.md §2.3, §3.
 *
 * Owns the residuals, the gradient, the Hessian (assembled here into 2x2
 * block CSR) or the Jacobian (triplets, for the Cholesky path), and the
 * damping and forcing schedules; the sparse linear algebra is the
 * bridge's (geo->spd_solve through a cached handle, or geo->lsq_solve;
 * STYLE §7), the predicted start flatten_predict.c's.  Works on copies of
 * the positions and writes the mesh only on success.
 *
 * Unknowns are interleaved, column 2v = x of vertex v, 2v + 1 = y, so the
 * Hessian has 2x2 blocks along the vertex adjacency.  Residual rows: edges
 * 0..ne-1, area pulls ne..ne+nf-1, anti-collapse terms ne+nf..ne+2nf-1
 * (inactive ones are 0).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "defaults.h"
#include "flatten_internal.h"
#include "internal.h"

/* The default gradient tolerance TDV_DEFAULT_GTOL (defaults.h), 1e-8
 * relative to the mean target Lbar.  The gradient's round-off floor is
 * about 1e-15 Lbar (a component sums ~12 terms |r| |dr/dx| built from
 * coordinates of relative error 1e-16), so 1e-8 keeps seven decades of
 * margin, and it is five decades below the target change of one feedback
 * step (dt |g| ~ 1e-3 Lbar).  The trade (bench/trade.md) measures what it
 * costs: against 1e-10 it moves the outputs by ~1e-7 relative (dt
 * 0.00125), and at the default dt the errors against the finest run agree
 * to five digits (aspect_ratio 0.0799805 against 0.0799806), while a time
 * step needs 2.2 Newton solves instead of 3.0 (docs/solver.md).  1e-6,
 * cheaper still, moves N's error from 1.31 to 1.57: outside.  The
 * reference's 1e-4 absolute (CG) leaves errors comparable to a tenth of a
 * step. */

/* Default step tolerance, relative to Lbar + max |x|: an accepted step that
 * moves no coordinate by more than ~50 ulps of the largest coordinate can
 * change nothing further. */
#define FLATTEN_XTOL 1e-14

/* Default (and smallest) damping.  The Hessian has diagonal entries ~3
 * (unit-vector rows of ~6 edges per vertex); its smallest non-rigid
 * eigenvalue on a patch of N vertices is ~1/N (long-wavelength modes),
 * >= 1e-5 up to N = 1e5, so 1e-9 leaves Newton steps unbiased to 1e-4 while
 * keeping the rigid-motion null space regular (condition <= ~1e10). */
#define FLATTEN_DAMPING 1e-9

/* Relative noise of the energy near the optimum: E is a sum of squares of
 * residuals computed to ~1e-16 relative, summed over up to ~1e6 terms, so
 * changes below ~1e-12 E cannot be resolved.  Within that band a step is
 * judged by the gradient instead. */
#define FLATTEN_E_NOISE 1e-12

/* Default largest forcing term (relative residual) of a multigrid solve;
 * see forcing_term.  From a warm start after a time step (max |grad| ~
 * 1e-2 Lbar) the first Newton step leaves ~1e-2 of the gradient through
 * the nonlinearity alone, so solving it further is wasted, and 0.1 costs
 * an extra solve (docs/solver.md). */
#define FLATTEN_FORCING 1e-2

/* Default CG iterations per multigrid solve: 2-10 are typical, so 200 only
 * stops a solve that has stopped converging. */
#define FLATTEN_CG_MAX_ITER 200

/* Damping factor applied on each rejected (x10) or accepted (/10) step. */
#define FLATTEN_DAMPING_FACTOR 10.0

tdv_flatten_opts tdv_flatten_opts_default(void) {
  tdv_flatten_opts o;
  o.mu_A = TDV_DEFAULT_MU_AREA;
  o.A0 = sqrt(3.0) / 4.0;
  o.mu_collapse = TDV_DEFAULT_MU_COLLAPSE;
  o.relu_frac = 0.25;
  o.gtol = TDV_DEFAULT_GTOL;
  o.xtol = FLATTEN_XTOL;
  o.damping = FLATTEN_DAMPING;
  o.max_iter = TDV_DEFAULT_MAX_ITER;
  o.solver = TDV_FLATTEN_MULTIGRID;
  o.forcing = FLATTEN_FORCING;
  o.cg_max_iter = FLATTEN_CG_MAX_ITER;
  o.area_target = NULL;
  o.predict = 1;
  return o;
}

tdv_status tdv_flatten_opts_check(const tdv_flatten_opts *o, tdv_err *err) {
  if (!o) return TDV_FAIL(err, TDV_EINVAL, "flatten: NULL options");
#define FLATTEN_REQUIRE(cond, field)                                        \
  if (!(cond))                                                             \
    return TDV_FAIL(err, TDV_EINVAL, "flatten: %s = %g out of range", #field, \
                    (double)o->field)
  FLATTEN_REQUIRE(isfinite(o->mu_A) && o->mu_A >= 0, mu_A);
  FLATTEN_REQUIRE(isfinite(o->A0) && o->A0 > 0, A0);
  FLATTEN_REQUIRE(isfinite(o->mu_collapse) && o->mu_collapse >= 0, mu_collapse);
  FLATTEN_REQUIRE(isfinite(o->relu_frac) && o->relu_frac >= 0, relu_frac);
  FLATTEN_REQUIRE(isfinite(o->gtol) && o->gtol > 0, gtol);
  FLATTEN_REQUIRE(isfinite(o->xtol) && o->xtol >= 0, xtol);
  FLATTEN_REQUIRE(isfinite(o->damping) && o->damping > 0, damping);
  FLATTEN_REQUIRE(o->max_iter >= 1, max_iter);
  FLATTEN_REQUIRE(o->solver == TDV_FLATTEN_MULTIGRID ||
                      o->solver == TDV_FLATTEN_CHOLESKY, solver);
  FLATTEN_REQUIRE(o->forcing > 0 && o->forcing < 1, forcing);
  FLATTEN_REQUIRE(o->cg_max_iter >= 1, cg_max_iter);
  FLATTEN_REQUIRE(o->predict == 0 || o->predict == 1, predict);
#undef FLATTEN_REQUIRE
  return TDV_OK;
}

void tdv_flatten_ws_free(tdv_flatten_ws *ws) {
  if (!ws) return;
  if (ws->spd) ws->spd_free(ws->spd);
  {
    void *buf[] = {ws->r,   ws->rt,  ws->g,     ws->gt,    ws->rhs,   ws->dx,
                   ws->x,   ws->y,   ws->tx,    ws->ty,    ws->xy,    ws->blk,
                   ws->nbr, ws->tag, ws->slot,  ws->dslot, ws->vals,  ws->trows,
                   ws->tcols, ws->tvals, ws->tb, ws->saved, ws->motion};
    for (size_t i = 0; i < sizeof buf / sizeof buf[0]; i++) free(buf[i]);
  }
  free(ws);
}

tdv_flatten_ws *tdv_flatten_ws_alloc(tdv_idx nv, tdv_idx ne, tdv_idx nf,
                                     tdv_err *err) {
  tdv_flatten_ws *ws;
  size_t nr, nc, n = (size_t)nv, nb;
  /* int32 indices: the Jacobian's rows and columns, and the Hessian's
   * entries, 4 (nv + 2 ne) of them. */
  if (nv < 1 || ne < 1 || nf < 1 || (int64_t)ne + 2 * (int64_t)nf > INT32_MAX ||
      4 * ((int64_t)nv + 2 * (int64_t)ne) > INT32_MAX) {
    TDV_FAIL(err, TDV_EINVAL, "flatten: bad sizes nv %d ne %d nf %d", (int)nv,
             (int)ne, (int)nf);
    return NULL;
  }
  if (!(ws = tdvi_calloc(1, sizeof *ws, "flatten workspace", err))) return NULL;
  ws->nv = nv;
  ws->ne = ne;
  ws->nf = nf;
  ws->nrow = (int32_t)(ne + 2 * nf);
  ws->ncol = (int32_t)(2 * nv);
  nr = (size_t)ws->nrow;
  nc = (size_t)ws->ncol;
  nb = n + 2 * (size_t)ne;
  if (!(ws->r = tdvi_calloc(nr, sizeof(double), "flatten r", err)) ||
      !(ws->rt = tdvi_calloc(nr, sizeof(double), "flatten r", err)) ||
      !(ws->g = tdvi_calloc(nc, sizeof(double), "flatten g", err)) ||
      !(ws->gt = tdvi_calloc(nc, sizeof(double), "flatten g", err)) ||
      !(ws->rhs = tdvi_calloc(nc, sizeof(double), "flatten rhs", err)) ||
      !(ws->dx = tdvi_calloc(nc, sizeof(double), "flatten dx", err)) ||
      !(ws->x = tdvi_calloc(n, sizeof(double), "flatten x", err)) ||
      !(ws->y = tdvi_calloc(n, sizeof(double), "flatten y", err)) ||
      !(ws->tx = tdvi_calloc(n, sizeof(double), "flatten x", err)) ||
      !(ws->ty = tdvi_calloc(n, sizeof(double), "flatten y", err)) ||
      !(ws->xy = tdvi_calloc(nc, sizeof(double), "flatten xy", err)) ||
      !(ws->motion = tdvi_calloc(nc, sizeof(double), "flatten motion", err)) ||
      !(ws->blk = tdvi_calloc(n + 1, sizeof(tdv_idx), "flatten blocks", err)) ||
      !(ws->nbr = tdvi_calloc(nb, sizeof(tdv_idx), "flatten blocks", err)) ||
      !(ws->tag = tdvi_calloc(nb, sizeof(tdv_idx), "flatten blocks", err)) ||
      !(ws->slot = tdvi_calloc(2 * (size_t)ne, sizeof(tdv_idx), "flatten slots", err)) ||
      !(ws->dslot = tdvi_calloc(n, sizeof(tdv_idx), "flatten slots", err)) ||
      !(ws->vals = tdvi_calloc(4 * nb, sizeof(double), "flatten Hessian", err))) {
    tdv_flatten_ws_free(ws);
    return NULL;
  }
  return ws;
}

tdv_status tdv_flatten_targets(const tdv_mesh *m, const tdv_fields *f,
                               tdv_boundary_target boundary, double *lbar, tdv_err *err) {
  if (!m || !f || !lbar) return TDV_FAIL(err, TDV_EINVAL, "flatten: NULL argument");
  if (f->nhe != 2 * m->ne)
    return TDV_FAIL(err, TDV_EINVAL, "flatten: fields hold %d half-edges, mesh %d",
                    (int)f->nhe, (int)(2 * m->ne));
  if (boundary != TDV_BOUNDARY_TARGET_MEAN && boundary != TDV_BOUNDARY_TARGET_FACE)
    return TDV_FAIL(err, TDV_EINVAL, "flatten: unknown boundary target %d", (int)boundary);
  for (tdv_idx e = 0; e < m->ne; e++) {
    const tdv_idx h = 2 * e;
    if (!tdv_mesh_edge_live(m, e)) {
      lbar[e] = 1.0; /* a free slot: never read */
      continue;
    }
    if (boundary == TDV_BOUNDARY_TARGET_FACE && !tdv_mesh_edge_interior(m, e))
      lbar[e] = f->T[m->he_face[h] != TDV_NONE ? h : h + 1];
    else
      lbar[e] = 0.5 * (f->T[h] + f->T[h + 1]);
    if (!(isfinite(lbar[e]) && lbar[e] > 0))
      return TDV_FAIL(err, TDV_EINVAL, "flatten: edge %d target %g not finite "
                      "and > 0", (int)e, lbar[e]);
  }
  return TDV_OK;
}

/* ---- residuals and gradient --------------------------------------------- */

/* The corners of face f, counter-clockwise from face_he[f], and its
 * half-edges h[i] from v[i] to v[i+1]. */
static inline void face_corners(const tdv_mesh *m, tdv_idx f, tdv_idx v[3], tdv_idx h[3]) {
  h[0] = m->face_he[f];
  h[1] = m->he_next[h[0]];
  h[2] = m->he_prev[h[0]];
  for (int i = 0; i < 3; i++) v[i] = m->he_orig[h[i]];
}

/* Signed area of the face with corners v[3], and its gradient d[i][2] =
 * (dA/dx_i, dA/dy_i) = ((y_{i+1} - y_{i-1}) / 2, (x_{i-1} - x_{i+1}) / 2),
 * written out corner by corner: the evaluation and the assembly call it
 * for every face several times a step. */
static inline double face_area(const tdv_idx v[3], const double *x, const double *y,
                               double d[3][2]) {
  d[0][0] = 0.5 * (y[v[1]] - y[v[2]]);
  d[0][1] = 0.5 * (x[v[2]] - x[v[1]]);
  d[1][0] = 0.5 * (y[v[2]] - y[v[0]]);
  d[1][1] = 0.5 * (x[v[0]] - x[v[2]]);
  d[2][0] = 0.5 * (y[v[0]] - y[v[1]]);
  d[2][1] = 0.5 * (x[v[1]] - x[v[0]]);
  return 0.5 * ((x[v[1]] - x[v[0]]) * (y[v[2]] - y[v[0]]) -
                (x[v[2]] - x[v[0]]) * (y[v[1]] - y[v[0]]));
}

tdv_status tdv_flatten_area_targets(const tdv_mesh *m, const unsigned char *ring,
                                    tdv_area_pull mode, double A0, double *target,
                                    tdv_err *err) {
  double sum = 0.0, shift = 0.0;
  tdv_idx n = 0;
  const int ring_mode = mode == TDV_AREA_PULL_RING_FREE || mode == TDV_AREA_PULL_RING_MEAN;
  if (!m || !ring || !target) return TDV_FAIL(err, TDV_EINVAL, "flatten: NULL argument");
  if (mode < TDV_AREA_PULL_ABSOLUTE || mode > TDV_AREA_PULL_RING_MEAN)
    return TDV_FAIL(err, TDV_EINVAL, "flatten: unknown area pull %d", (int)mode);
  if (!(isfinite(A0) && A0 > 0))
    return TDV_FAIL(err, TDV_EINVAL, "flatten: A0 = %g not finite and > 0", A0);
  /* The faces the mode aims at their areas (all, or the ring's) get
   * their own area first, summed; the others keep A0. */
  for (tdv_idx f = 0; f < m->nf; f++) {
    tdv_idx v[3], h[3];
    double d[3][2];
    target[f] = A0;
    if (!tdv_mesh_face_live(m, f) || mode == TDV_AREA_PULL_ABSOLUTE || (ring_mode && !ring[f]))
      continue;
    face_corners(m, f, v, h);
    target[f] = face_area(v, m->x, m->y, d);
    sum += target[f];
    n++;
  }
  if (mode == TDV_AREA_PULL_ABSOLUTE) return TDV_OK;
  if (n == 0) return TDV_FAIL(err, TDV_EINVAL, "flatten: area pull %d without %s faces",
                              (int)mode, ring_mode ? "ring" : "live");
  shift = mode == TDV_AREA_PULL_RING_MEAN ? A0 - sum / (double)n : 0.0;
  for (tdv_idx f = 0; f < m->nf; f++) {
    if (!tdv_mesh_face_live(m, f) || (ring_mode && !ring[f])) continue;
    target[f] = mode == TDV_AREA_PULL_MEAN ? sum / (double)n : target[f] + shift;
  }
  return TDV_OK;
}

/* The area face f's pull aims at (tdv_flatten_opts.area_target). */
static double area_target(const tdv_flatten_opts *o, tdv_idx f) {
  return o->area_target ? o->area_target[f] : o->A0;
}

/* Edge residuals r_e = |t_a - t_b| - lbar_e with gradient r_e (u, -u), u
 * the unit vector b -> a; the area pull sqrt(mu_A)(A - A0_f) and the
 * anti-collapse sqrt(mu_C) relu(c A0 - A), with gradient r dA/dt times
 * sqrt(mu_A) and -sqrt(mu_C). */
tdv_idx tdvi_flatten_evaluate(const tdv_mesh *m, const double *x, const double *y,
                              const double *lbar, const tdv_flatten_opts *o,
                              tdv_flatten_ws *ws, double *r, double *g, double *E) {
  const double sa = sqrt(o->mu_A), sr = sqrt(o->mu_collapse);
  const double floor_A = o->relu_frac * o->A0;
  double s = 0;
  memset(g, 0, (size_t)ws->ncol * sizeof *g);
  memset(r, 0, (size_t)ws->nrow * sizeof *r); /* the rows of free slots stay 0 */
  for (tdv_idx e = 0; e < m->ne; e++) {
    tdv_idx a, b;
    double dx, dy, l, ux, uy;
    if (!tdv_mesh_edge_live(m, e)) continue;
    a = m->he_orig[2 * e];
    b = m->he_orig[2 * e + 1];
    dx = x[a] - x[b];
    dy = y[a] - y[b];
    l = sqrt(dx * dx + dy * dy);
    if (!(l > 0)) return e;
    ux = dx / l;
    uy = dy / l;
    r[e] = l - lbar[e];
    g[2 * a] += r[e] * ux;
    g[2 * a + 1] += r[e] * uy;
    g[2 * b] -= r[e] * ux;
    g[2 * b + 1] -= r[e] * uy;
  }
  for (tdv_idx f = 0; f < m->nf; f++) {
    tdv_idx v[3], h[3];
    double d[3][2], A, ga;
    const int32_t ra = ws->ne + f, rr = ws->ne + ws->nf + f;
    if (!tdv_mesh_face_live(m, f)) continue;
    face_corners(m, f, v, h);
    A = face_area(v, x, y, d);
    r[ra] = sa * (A - area_target(o, f));
    r[rr] = A < floor_A ? sr * (floor_A - A) : 0.0;
    ga = sa * r[ra] - sr * r[rr]; /* dE/dA */
    for (int i = 0; i < 3; i++) {
      g[2 * v[i]] += ga * d[i][0];
      g[2 * v[i] + 1] += ga * d[i][1];
    }
  }
  for (int32_t i = 0; i < ws->nrow; i++) s += r[i] * r[i];
  *E = 0.5 * s;
  return TDV_NONE;
}

static double max_abs(const double *v, int32_t n) {
  double mx = 0;
  for (int32_t i = 0; i < n; i++) mx = fmax(mx, fabs(v[i]));
  return mx;
}

/* ---- the Newton model ---------------------------------------------------
 *
 * H = J^T J + sum_k r_k d^2 r_k, the exact Hessian of E:
 *   edge e:  r_e d^2 l_e = (r_e / l_e) n n^T on (t_a, -t_b), n the unit
 *            normal of the edge (negative for a compressed edge);
 *   face f:  s H_A with s = mu_A (A - A0_f) + mu_C (A - c A0) [relu active]
 *            (dE/dA), H_A the constant Hessian of the area: d^2 A / dx_i
 *            dy_j = K_ij / 2, K_ij = +1 for j = i+1, -1 for j = i-1 (mod 3).
 * Near the minimiser H is positive definite but for the rigid motions, so
 * Newton converges quadratically: max |grad| 9.2e-3 -> 1.8e-4 -> 3.9e-9 ->
 * 1.1e-12 after a feedback step on a 144-vertex patch (exact solves),
 * where Gauss-Newton (J^T J alone) went 6.8e-5 -> 4.9e-8 -> 2.1e-10 after
 * the first step (~1e-3 a step).  Keeping only each term's positive part
 * (the stretched edges' curvature) is worse than Gauss-Newton (1.2e-7,
 * 7.1e-10): on the soft long-wavelength modes the edges' curvatures
 * cancel, and half of them do not.  Away from the
 * minimiser H need not be positive: along the rotation about the centroid,
 * whose J^T J part is 0, its curvature is exactly g . (x - c) / |x - c|^2
 * (E is rotation invariant), which the damping then exceeds
 * (rotation_shift); any other negative curvature that the solver meets
 * (TDV_EDEGEN) makes that iterate fall back to Gauss-Newton. */

/* The coefficient s of H_A for a face of area A (see above) and the weight
 * wA of dA dA^T. */
static void face_coefs(const tdv_flatten_opts *o, tdv_idx f, double A, double *wA,
                       double *s) {
  const double floor_A = o->relu_frac * o->A0;
  const int relu = A < floor_A;
  *wA = o->mu_A + (relu ? o->mu_collapse : 0.0);
  *s = o->mu_A * (A - area_target(o, f)) + (relu ? o->mu_collapse * (A - floor_A) : 0.0);
}

/* The block pattern of H for the current topology, in O(ne): block row v
 * holds v and its neighbours in ascending order; slot[h] and dslot[v]
 * are the blocks that the edges and faces add to. */
static void build_pattern(const tdv_mesh *m, tdv_flatten_ws *ws) {
  const tdv_idx nv = m->nv, nhe = 2 * m->ne;
  tdv_idx *blk = ws->blk, *fill = ws->dslot; /* dslot is rewritten below */
  memset(blk, 0, ((size_t)nv + 1) * sizeof *blk);
  for (tdv_idx h = 0; h < nhe; h++)
    if (m->he_orig[h] != TDV_NONE) blk[m->he_orig[h] + 1]++; /* free slots add none */
  for (tdv_idx v = 0; v < nv; v++) blk[v + 1] += blk[v] + 1;
  for (tdv_idx v = 0; v < nv; v++) {
    ws->nbr[blk[v]] = v;
    ws->tag[blk[v]] = TDV_NONE;
    fill[v] = blk[v] + 1;
  }
  for (tdv_idx h = 0; h < nhe; h++) {
    if (m->he_orig[h] == TDV_NONE) continue;
    const tdv_idx p = fill[m->he_orig[h]]++;
    ws->nbr[p] = m->he_orig[h ^ 1];
    ws->tag[p] = h;
  }
  for (tdv_idx v = 0; v < nv; v++) {
    const tdv_idx b0 = blk[v], b1 = blk[v + 1];
    /* Insertion sort of the ~7 blocks of the row by column vertex. */
    for (tdv_idx i = b0 + 1; i < b1; i++)
      for (tdv_idx j = i; j > b0 && ws->nbr[j - 1] > ws->nbr[j]; j--) {
        const tdv_idx tn = ws->nbr[j], tt = ws->tag[j];
        ws->nbr[j] = ws->nbr[j - 1];
        ws->tag[j] = ws->tag[j - 1];
        ws->nbr[j - 1] = tn;
        ws->tag[j - 1] = tt;
      }
    for (tdv_idx k = b0; k < b1; k++) {
      if (ws->tag[k] == TDV_NONE) ws->dslot[v] = k;
      else ws->slot[ws->tag[k]] = k;
    }
  }
}

/* Add the 2x2 block [[xx, xy], [yx, yy]] to block k. */
static inline void add_block(double *vals, tdv_idx k, double xx, double xy, double yx,
                             double yy) {
  double *p = vals + 4 * k;
  p[0] += xx;
  p[1] += xy;
  p[2] += yx;
  p[3] += yy;
}

/* Add face block (i, j) to block k: wA d_i d_j^T plus the area curvature
 * qk = q K_ij in the off-diagonal entries (with the sign of K_ij, and
 * q 0.0 on the diagonal, the same terms as q K_ij itself). */
static inline void add_face_block(double *vals, tdv_idx k, double wA, const double di[2],
                                  const double dj[2], double qk) {
  add_block(vals, k, wA * (di[0] * dj[0]), wA * (di[0] * dj[1]) + qk,
            wA * (di[1] * dj[0]) - qk, wA * (di[1] * dj[1]));
}

/* H + lambda I at positions (x, y) into the blocks of build_pattern;
 * full = 0 leaves out the curvature terms (Gauss-Newton).  Mirror entries
 * get the same terms in the same order, each computed once or as a
 * commuted product, so H is exactly symmetric.  No edge has zero length
 * (evaluate accepted x, y). */
static void assemble(const tdv_mesh *m, const double *x, const double *y,
                     const double *lbar, const tdv_flatten_opts *o, int full,
                     double lambda, tdv_flatten_ws *ws) {
  double *vals = ws->vals;
  for (tdv_idx v = 0; v < m->nv; v++) { /* row by row: lambda on the diagonal */
    memset(vals + 4 * ws->blk[v], 0,
           4 * (size_t)(ws->blk[v + 1] - ws->blk[v]) * sizeof *vals);
    vals[4 * ws->dslot[v]] = vals[4 * ws->dslot[v] + 3] = lambda;
  }
  for (tdv_idx e = 0; e < m->ne; e++) {
    if (!tdv_mesh_edge_live(m, e)) continue;
    const tdv_idx a = m->he_orig[2 * e], b = m->he_orig[2 * e + 1];
    const double dx = x[a] - x[b], dy = y[a] - y[b];
    const double l = sqrt(dx * dx + dy * dy), ux = dx / l, uy = dy / l;
    const double c = full ? (l - lbar[e]) / l : 0.0;
    /* u u^T + c n n^T, n = (-uy, ux) */
    const double kxx = ux * ux + c * (uy * uy), kyy = uy * uy + c * (ux * ux);
    const double kxy = (1.0 - c) * (ux * uy);
    add_block(vals, ws->dslot[a], kxx, kxy, kxy, kyy);
    add_block(vals, ws->dslot[b], kxx, kxy, kxy, kyy);
    add_block(vals, ws->slot[2 * e], -kxx, -kxy, -kxy, -kyy);
    add_block(vals, ws->slot[2 * e + 1], -kxx, -kxy, -kxy, -kyy);
  }
  for (tdv_idx f = 0; f < m->nf; f++) {
    tdv_idx v[3], h[3];
    double d[3][2], wA, s, q;
    if (!tdv_mesh_face_live(m, f)) continue;
    face_corners(m, f, v, h);
    face_coefs(o, f, face_area(v, x, y, d), &wA, &s);
    q = full ? 0.5 * s : 0.0; /* s d^2A/dx_i dy_j = (s/2) K_ij */
    /* Block (i, j) of the face: the diagonal, j = i + 1 (K_ij = 1, the
     * half-edge h[i] from v[i] to v[j]) and j = i - 1 (K_ij = -1, the twin
     * of h[j] from v[j] to v[i]). */
    for (int i = 0; i < 3; i++) {
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      add_face_block(vals, ws->dslot[v[i]], wA, d[i], d[i], q * 0.0);
      add_face_block(vals, ws->slot[h[i]], wA, d[i], d[j], q);
      add_face_block(vals, ws->slot[h[k] ^ 1], wA, d[i], d[k], -q);
    }
  }
}

/* Add d to the diagonal of the assembled H (more damping on one model). */
static void shift_diagonal(tdv_flatten_ws *ws, double d) {
  for (tdv_idx v = 0; v < ws->nv; v++) {
    double *p = ws->vals + 4 * ws->dslot[v];
    p[0] += d;
    p[3] += d;
  }
}

/* The damping that makes the rotation about the centroid c a direction of
 * positive curvature: its curvature is g . (x - c) / |x - c|^2 (see
 * above), and twice its magnitude when negative leaves a margin for its
 * coupling to the other modes (of the order of |g|^2). */
static double rotation_shift(const tdv_flatten_ws *ws) {
  double cx = 0, cy = 0, gx = 0, xx = 0;
  for (tdv_idx v = 0; v < ws->nv; v++) {
    cx += ws->x[v];
    cy += ws->y[v];
  }
  cx /= ws->nv;
  cy /= ws->nv;
  for (tdv_idx v = 0; v < ws->nv; v++) {
    const double ax = ws->x[v] - cx, ay = ws->y[v] - cy;
    gx += ws->g[2 * v] * ax + ws->g[2 * v + 1] * ay;
    xx += ax * ax + ay * ay;
  }
  return xx > 0 && gx < 0 ? -2.0 * gx / xx : 0.0;
}

/* Remove from the step dx its translation and its rotation about the
 * centroid c (mutually orthogonal: the rotation field (-(y - cy), x - cx)
 * sums to 0).  A Gauss-Newton step has neither (J maps both to 0, and
 * J^T r is orthogonal to them), so the solution keeps the gauge of the
 * warm start as the Cholesky path's does; a Newton step has both
 * (H (rotation) = the rotated gradient), which E ignores to first order. */
static void remove_rigid(tdv_flatten_ws *ws) {
  double cx = 0, cy = 0, mx = 0, my = 0, rot = 0, rr = 0;
  const double n = (double)ws->nv;
  for (tdv_idx v = 0; v < ws->nv; v++) {
    cx += ws->x[v];
    cy += ws->y[v];
    mx += ws->dx[2 * v];
    my += ws->dx[2 * v + 1];
  }
  cx /= n;
  cy /= n;
  mx /= n;
  my /= n;
  for (tdv_idx v = 0; v < ws->nv; v++) {
    const double ax = ws->x[v] - cx, ay = ws->y[v] - cy;
    rot += ax * ws->dx[2 * v + 1] - ay * ws->dx[2 * v];
    rr += ax * ax + ay * ay;
  }
  rot = rr > 0 ? rot / rr : 0.0;
  for (tdv_idx v = 0; v < ws->nv; v++) {
    const double ax = ws->x[v] - cx, ay = ws->y[v] - cy;
    ws->dx[2 * v] -= mx - rot * ay;
    ws->dx[2 * v + 1] -= my + rot * ax;
  }
}

/* ---- the Jacobian as triplets (Cholesky path: Gauss-Newton) ------------- */

static tdv_status alloc_rows(tdv_flatten_ws *ws, tdv_err *err) {
  const size_t cap = 4 * (size_t)ws->ne + 12 * (size_t)ws->nf;
  if (ws->trows) return TDV_OK;
  if (!(ws->trows = tdvi_calloc(cap, sizeof(int32_t), "flatten rows", err)) ||
      !(ws->tcols = tdvi_calloc(cap, sizeof(int32_t), "flatten cols", err)) ||
      !(ws->tvals = tdvi_calloc(cap, sizeof(double), "flatten vals", err)) ||
      !(ws->tb = tdvi_calloc((size_t)ws->nrow, sizeof(double), "flatten b", err))) {
    free(ws->trows);
    free(ws->tcols);
    free(ws->tvals);
    ws->trows = ws->tcols = NULL;
    ws->tvals = NULL;
    return TDV_ENOMEM;
  }
  return TDV_OK;
}

static void put(tdv_flatten_ws *ws, int32_t row, int32_t col, double v) {
  ws->trows[ws->tnnz] = row;
  ws->tcols[ws->tnnz] = col;
  ws->tvals[ws->tnnz] = v;
  ws->tnnz++;
}

/* J at (x, y) as triplets and b = -r: edge rows (u, -u), area rows
 * sqrt(mu_A) dA, active anti-collapse rows -sqrt(mu_C) dA. */
static void build_rows(const tdv_mesh *m, const double *x, const double *y,
                       const tdv_flatten_opts *o, tdv_flatten_ws *ws) {
  const double sa = sqrt(o->mu_A), sr = sqrt(o->mu_collapse);
  ws->tnnz = 0;
  for (tdv_idx e = 0; e < m->ne; e++) {
    if (!tdv_mesh_edge_live(m, e)) continue;
    const tdv_idx a = m->he_orig[2 * e], b = m->he_orig[2 * e + 1];
    const double dx = x[a] - x[b], dy = y[a] - y[b];
    const double l = sqrt(dx * dx + dy * dy), ux = dx / l, uy = dy / l;
    put(ws, e, 2 * a, ux);
    put(ws, e, 2 * a + 1, uy);
    put(ws, e, 2 * b, -ux);
    put(ws, e, 2 * b + 1, -uy);
  }
  for (tdv_idx f = 0; f < m->nf; f++) {
    tdv_idx v[3], h[3];
    double d[3][2];
    const int32_t ra = ws->ne + f, rr = ws->ne + ws->nf + f;
    if (!tdv_mesh_face_live(m, f)) continue;
    face_corners(m, f, v, h);
    (void)face_area(v, x, y, d);
    for (int i = 0; i < 3; i++) {
      put(ws, ra, 2 * v[i], sa * d[i][0]);
      put(ws, ra, 2 * v[i] + 1, sa * d[i][1]);
      if (ws->r[rr] > 0) {
        put(ws, rr, 2 * v[i], -sr * d[i][0]);
        put(ws, rr, 2 * v[i] + 1, -sr * d[i][1]);
      }
    }
  }
  for (int32_t i = 0; i < ws->nrow; i++) ws->tb[i] = -ws->r[i];
}

/* ---- damped Newton ------------------------------------------------------ */

/* Common argument checks of energy and solve; *Lbar = mean target. */
static tdv_status check_args(const tdv_mesh *m, const double *lbar,
                             const tdv_flatten_opts *o, const tdv_flatten_ws *ws,
                             double *Lbar, tdv_err *err) {
  double s = 0;
  tdv_idx live = 0;
  tdv_status st;
  if (!m || !lbar || !ws) return TDV_FAIL(err, TDV_EINVAL, "flatten: NULL argument");
  if ((st = tdv_flatten_opts_check(o, err)) != TDV_OK) return st;
  if (m->nv != ws->nv || m->ne != ws->ne || m->nf != ws->nf)
    return TDV_FAIL(err, TDV_EINVAL, "flatten: mesh (%d, %d, %d) does not match "
                    "workspace (%d, %d, %d)", (int)m->nv, (int)m->ne, (int)m->nf,
                    (int)ws->nv, (int)ws->ne, (int)ws->nf);
  for (tdv_idx e = 0; e < m->ne; e++) {
    if (!tdv_mesh_edge_live(m, e)) continue;
    if (!(isfinite(lbar[e]) && lbar[e] > 0))
      return TDV_FAIL(err, TDV_EINVAL, "flatten: target of edge %d = %g not "
                      "finite and > 0", (int)e, lbar[e]);
    s += lbar[e];
    live++;
  }
  for (tdv_idx v = 0; v < m->nv; v++)
    if (!isfinite(m->x[v]) || !isfinite(m->y[v]))
      return TDV_FAIL(err, TDV_EINVAL, "flatten: vertex %d position not finite",
                      (int)v);
  *Lbar = s / live;
  return TDV_OK;
}

tdv_status tdv_flatten_energy(const tdv_mesh *m, const double *lbar,
                              const tdv_flatten_opts *opt, tdv_flatten_ws *ws,
                              double *E, double *grad, tdv_err *err) {
  double Lbar, e;
  tdv_idx bad;
  tdv_status st = check_args(m, lbar, opt, ws, &Lbar, err);
  if (st != TDV_OK) return st;
  if (!E) return TDV_FAIL(err, TDV_EINVAL, "flatten: NULL energy");
  if ((bad = tdvi_flatten_evaluate(m, m->x, m->y, lbar, opt, ws, ws->r, ws->g, &e)) != TDV_NONE)
    return TDV_FAIL(err, TDV_EDEGEN, "flatten: edge %d has zero length", (int)bad);
  *E = e;
  if (grad) memcpy(grad, ws->g, (size_t)ws->ncol * sizeof *grad);
  return TDV_OK;
}

static tdv_flatten_report make_report(const tdv_mesh *m, const tdv_flatten_ws *ws, double E,
                                      double gmax, int it, long cg) {
  tdv_flatten_report rep;
  double s = 0;
  tdv_idx live = 0;
  for (tdv_idx e = 0; e < ws->ne; e++) {
    s += ws->r[e] * ws->r[e]; /* 0 on a free slot */
    live += tdv_mesh_edge_live(m, e);
  }
  rep.iterations = it;
  rep.linear_iterations = cg;
  rep.rms_edge = sqrt(s / live);
  rep.max_grad = gmax;
  rep.energy = E;
  return rep;
}

/* The relative residual asked of a multigrid solve at an iterate of
 * max |grad| = gmax.  A Newton step solved to relative residual eta leaves
 * a gradient of about eta gmax + C gmax^2 / Lbar, the second term from the
 * nonlinearity; on the flattening's problems C ~ 0.3..10 (docs/solver.md),
 * so
 *     eta = FLATTEN_NEWTON_C gmax / Lbar
 * keeps the convergence quadratic while solving little further than the
 * nonlinearity lets the step get; 1e-2 caps it (opt->forcing, which the
 * first step of a time step meets).  Nor further than the stop test
 * needs: eta >= FLATTEN_FORCING_MARGIN target / gmax (a 2-norm residual
 * that small leaves a max-norm gradient below the target with room to
 * spare).  Unlike Eisenstat-Walker's choice 0.9 (|g_k| / |g_{k-1}|)^2, it
 * does not read the previous step's linear residual as nonlinearity, and
 * needs fewer CG iterations for the same solves (docs/solver.md). */
#define FLATTEN_NEWTON_C 3.0
#define FLATTEN_FORCING_MARGIN 0.5
static double forcing_term(const tdv_flatten_opts *o, double target, double gmax,
                           double Lbar) {
  const double eta = fmax(FLATTEN_NEWTON_C * gmax / Lbar,
                          FLATTEN_FORCING_MARGIN * target / gmax);
  return fmin(eta, o->forcing);
}

/* One damped trial from the iterate: solve (H + lambda I) dx = -g (H the
 * assembled one, which holds lambda, or J^T J), evaluate E there.  *accept says whether the step lowers E, or keeps it
 * within its round-off band while lowering max |grad|.  A trial through a
 * zero-length edge or with non-finite E is rejected (finite E implies finite
 * positions: every vertex is in a face, whose area residual would not be
 * finite).  *cg gets the CG iterations (0 for Cholesky). */
static tdv_status trial(const tdv_mesh *m, const double *lbar,
                        const tdv_geom *geo, const tdv_flatten_opts *o,
                        tdv_flatten_ws *ws, double lambda, double eta, double E,
                        double gmax, double *Et, int *accept, int32_t *cg,
                        tdv_err *err) {
  tdv_status st;
  *cg = 0;
  *accept = 0;
  if (o->solver == TDV_FLATTEN_CHOLESKY) {
    st = geo->lsq_solve(ws->nrow, ws->ncol, ws->tnnz, ws->trows, ws->tcols,
                        ws->tvals, ws->tb, lambda, ws->dx, err);
  } else { /* lambda is in the assembled H */
    for (int32_t i = 0; i < ws->ncol; i++) {
      ws->rhs[i] = -ws->g[i];
      ws->dx[i] = 0.0;
    }
    st = geo->spd_solve(ws->spd, ws->nv, ws->blk, ws->nbr, ws->vals, ws->xy,
                        ws->rhs, ws->dx, eta, o->cg_max_iter, cg, err);
  }
  if (st != TDV_OK) return st;
  if (o->solver == TDV_FLATTEN_MULTIGRID) remove_rigid(ws);
  for (tdv_idx v = 0; v < ws->nv; v++) {
    ws->tx[v] = ws->x[v] + ws->dx[2 * v];
    ws->ty[v] = ws->y[v] + ws->dx[2 * v + 1];
  }
  *accept = tdvi_flatten_evaluate(m, ws->tx, ws->ty, lbar, o, ws, ws->rt, ws->gt, Et) ==
                TDV_NONE &&
            isfinite(*Et) &&
            (*Et <= E ||
             (*Et <= E * (1 + FLATTEN_E_NOISE) && max_abs(ws->gt, ws->ncol) < gmax));
  return TDV_OK;
}

/* The solver the options ask for, ready: the table has it, and the
 * multigrid's handle (kept in ws across calls) or the Jacobian's triplets
 * exist. */
static tdv_status prepare_solver(const tdv_geom *geo, const tdv_flatten_opts *o,
                                 tdv_flatten_ws *ws, tdv_err *err) {
  if (o->solver == TDV_FLATTEN_CHOLESKY) {
    if (!geo || !geo->lsq_solve)
      return TDV_FAIL(err, TDV_EINVAL, "flatten: geometry table lacks the "
                      "cholesky solver");
    return alloc_rows(ws, err);
  }
  if (!geo || !geo->spd_alloc || !geo->spd_free || !geo->spd_solve)
    return TDV_FAIL(err, TDV_EINVAL, "flatten: geometry table lacks the "
                    "multigrid solver");
  if (ws->spd && ws->spd_alloc != geo->spd_alloc) { /* another bridge */
    ws->spd_free(ws->spd);
    ws->spd = NULL;
  }
  if (!ws->spd) {
    if (!(ws->spd = geo->spd_alloc(err))) return TDV_ENOMEM;
    ws->spd_alloc = geo->spd_alloc;
    ws->spd_free = geo->spd_free;
  }
  return TDV_OK;
}

tdv_status tdv_flatten_solve(tdv_mesh *m, const double *lbar,
                             const tdv_geom *geo, const tdv_flatten_opts *o,
                             tdv_flatten_ws *ws, tdv_flatten_report *rep,
                             tdv_err *err) {
  double Lbar, E, Et, gmax, eta = 0, xmax = 0, lambda, damped = 0, target;
  int it = 0, done, accept, fresh = 1, full = 1;
  const int mg = o && o->solver == TDV_FLATTEN_MULTIGRID;
  long cg_total = 0;
  tdv_flatten_report fin;
  tdv_idx bad;
  tdv_status st = check_args(m, lbar, o, ws, &Lbar, err);
  if (st != TDV_OK) return st;
  if ((st = prepare_solver(geo, o, ws, err)) != TDV_OK) return st;
  memcpy(ws->x, m->x, (size_t)m->nv * sizeof *ws->x);
  memcpy(ws->y, m->y, (size_t)m->nv * sizeof *ws->y);
  for (tdv_idx v = 0; v < m->nv; v++)
    xmax = fmax(xmax, fmax(fabs(m->x[v]), fabs(m->y[v])));
  target = o->gtol * Lbar;
  bad = tdvi_flatten_evaluate(m, ws->x, ws->y, lbar, o, ws, ws->r, ws->g, &E);
  if (o->predict && ws->moved && (bad != TDV_NONE || max_abs(ws->g, ws->ncol) > target))
    tdvi_flatten_predicted_start(m, lbar, o, ws, &bad, &E);
  if (bad != TDV_NONE)
    return TDV_FAIL(err, TDV_EDEGEN, "flatten: edge %d has zero length", (int)bad);
  /* The topology is the mesh's, fixed during the call: one pattern; and
   * the points of the multigrid's grids when it builds them. */
  if (mg) {
    build_pattern(m, ws);
    for (tdv_idx v = 0; v < m->nv; v++) {
      ws->xy[2 * v] = m->x[v];
      ws->xy[2 * v + 1] = m->y[v];
    }
  }
  gmax = max_abs(ws->g, ws->ncol);
  lambda = o->damping;
  done = gmax <= target;
  while (!done && it < o->max_iter) {
    int32_t cg;
    if (fresh) { /* the model at a new iterate */
      damped = mg ? fmax(lambda, rotation_shift(ws)) : lambda;
      if (mg) assemble(m, ws->x, ws->y, lbar, o, full, damped, ws);
      else build_rows(m, ws->x, ws->y, o, ws);
      eta = forcing_term(o, target, gmax, Lbar);
      fresh = 0;
    } else if (mg) { /* after a rejected step: the same model, more damping */
      const double d = fmax(lambda, rotation_shift(ws));
      shift_diagonal(ws, d - damped);
      damped = d;
    }
    st = trial(m, lbar, geo, o, ws, mg ? damped : lambda, eta, E, gmax, &Et, &accept,
               &cg, err);
    if (st == TDV_EDEGEN && mg && full) { /* negative curvature: Gauss-Newton */
      full = 0;
      fresh = 1;
      continue;
    }
    if (st != TDV_OK) return st;
    it++;
    cg_total += cg;
    if (!accept) {
      lambda *= FLATTEN_DAMPING_FACTOR;
      continue;
    }
    tdvi_flatten_take_trial(ws);
    E = Et;
    fresh = 1;
    full = 1;
    gmax = max_abs(ws->g, ws->ncol);
    lambda = fmax(lambda / FLATTEN_DAMPING_FACTOR, o->damping);
    done = gmax <= target || max_abs(ws->dx, ws->ncol) <= o->xtol * (Lbar + xmax);
  }
  fin = make_report(m, ws, E, gmax, it, cg_total);
  if (rep) *rep = fin;
  if (!done)
    return TDV_FAIL(err, TDV_ENOCONV, "flatten: no convergence after %d solves: "
                    "max |grad| %.3g > %.3g, rms edge residual %.3g", it, gmax,
                    target, fin.rms_edge);
  tdvi_flatten_predictor_record(ws, m);
  memcpy(m->x, ws->x, (size_t)m->nv * sizeof *m->x);
  memcpy(m->y, ws->y, (size_t)m->nv * sizeof *m->y);
  return TDV_OK;
}

/* ---- the solver's state for a checkpoint -------------------------------- */

/* The layout of ws->saved (see the struct); returns its size in bytes. */
static size_t saved_layout(const tdv_flatten_ws *ws, double **vals, double **xy,
                           double **motion, int32_t **ptr, int32_t **cols) {
  const size_t nb = (size_t)ws->nv + 2 * (size_t)ws->ne, nv = (size_t)ws->nv;
  if (ws->saved) {
    *vals = (double *)(void *)(ws->saved + sizeof(tdv_spd_state));
    *xy = *vals + 4 * nb;
    *motion = *xy + 2 * nv; /* then moved, one double */
    *ptr = (int32_t *)(void *)(*motion + 2 * nv + 1);
    *cols = *ptr + nv + 1;
  }
  return sizeof(tdv_spd_state) + (4 * nb + 4 * nv + 1) * sizeof(double) +
         (nv + 1 + nb) * sizeof(int32_t);
}

/* A handle built on the flattening's Hessian has the workspace's sizes. */
static int state_fits(const tdv_flatten_ws *ws, const tdv_spd_state *st) {
  return st->np == 0 ||
         (st->np == ws->nv && (size_t)st->nnz <= (size_t)ws->nv + 2 * (size_t)ws->ne);
}

tdv_status tdv_flatten_ws_save(tdv_flatten_ws *ws, const tdv_geom *geo, void **state,
                               size_t *bytes, tdv_err *err) {
  tdv_spd_state st = {0, 0, 0, 0, -1.0, 1, 0};
  double *vals = NULL, *xy = NULL, *motion = NULL;
  int32_t *ptr = NULL, *cols = NULL;
  size_t n;
  tdv_status s = TDV_OK;
  if (!ws || !state || !bytes) return TDV_FAIL(err, TDV_EINVAL, "flatten: NULL argument");
  n = saved_layout(ws, &vals, &xy, &motion, &ptr, &cols);
  if (!ws->saved) {
    if (!(ws->saved = tdvi_calloc(n, 1, "flatten solver state", err))) return TDV_ENOMEM;
    (void)saved_layout(ws, &vals, &xy, &motion, &ptr, &cols);
  }
  tdvi_flatten_predictor_save(ws, motion);
  if (ws->spd) {
    if (!geo || !geo->spd_save)
      return TDV_FAIL(err, TDV_EINVAL, "flatten: geometry table cannot save the solver");
    s = geo->spd_save(ws->spd, &st, NULL, NULL, NULL, NULL, err);
    if (s == TDV_OK && !state_fits(ws, &st))
      s = TDV_FAIL(err, TDV_EINTERNAL, "flatten: solver built for %d points and %d blocks",
                   (int)st.np, (int)st.nnz);
    if (s == TDV_OK && st.np != 0) s = geo->spd_save(ws->spd, &st, ptr, cols, vals, xy, err);
    if (s != TDV_OK) return s;
  }
  memcpy(ws->saved, &st, sizeof st);
  *state = ws->saved;
  *bytes = n;
  return TDV_OK;
}

tdv_status tdv_flatten_ws_restore(tdv_flatten_ws *ws, const tdv_geom *geo, tdv_err *err) {
  tdv_spd_state st;
  double *vals, *xy, *motion;
  int32_t *ptr, *cols;
  tdv_status s;
  if (!ws || !ws->saved)
    return TDV_FAIL(err, TDV_EINVAL, "flatten: no saved solver state to restore");
  (void)saved_layout(ws, &vals, &xy, &motion, &ptr, &cols);
  if ((s = tdvi_flatten_predictor_restore(ws, motion, err)) != TDV_OK) return s;
  memcpy(&st, ws->saved, sizeof st);
  if (st.np == 0 && st.setups == 0) return TDV_OK; /* never solved: nothing to rebuild */
  if (!state_fits(ws, &st))
    return TDV_FAIL(err, TDV_EINVAL, "flatten: saved solver of %d points and %d blocks, "
                    "workspace of %d and %d", (int)st.np, (int)st.nnz, (int)ws->nv,
                    (int)(ws->nv + 2 * ws->ne));
  if (!geo || !geo->spd_restore)
    return TDV_FAIL(err, TDV_EINVAL, "flatten: geometry table cannot restore the solver");
  {
    tdv_flatten_opts o = tdv_flatten_opts_default(); /* the multigrid's handle */
    if ((s = prepare_solver(geo, &o, ws, err)) != TDV_OK) return s;
  }
  return geo->spd_restore(ws->spd, &st, ptr, cols, vals, xy, err);
}

/* ---- relaxation of intrinsic tensions ----------------------------------- */

/* T relaxed toward the length l of its edge, keeping the fraction keep of
 * T - l; keep = 0 returns l itself, so the reset is exact bit for bit
 * (l + (T - l) * 0 would turn an infinite T into NaN). */
static double relaxed(double T, double l, double keep) {
  return keep == 0.0 ? l : l + (T - l) * keep;
}

tdv_status tdv_flatten_relax(const tdv_mesh *m, tdv_fields *f, double relax,
                             double dt, tdv_err *err) {
  double keep;
  if (!m || !f) return TDV_FAIL(err, TDV_EINVAL, "flatten: NULL mesh or fields");
  if (!(relax >= 0) || !(isfinite(dt) && dt > 0))
    return TDV_FAIL(err, TDV_EINVAL, "flatten: relax %g (>= 0 or inf) or dt %g "
                    "(> 0) out of range", relax, dt);
  if (f->nhe != 2 * m->ne)
    return TDV_FAIL(err, TDV_EINVAL, "flatten: fields hold %d half-edges, mesh %d",
                    (int)f->nhe, (int)(2 * m->ne));
  /* The fraction of the mismatch T - l kept over dt; 0 for the exact reset. */
  keep = isinf(relax) ? 0.0 : exp(-relax * dt);
  /* Check every new value first, then write: f is untouched on failure. */
  for (tdv_idx e = 0; e < m->ne; e++) {
    if (!tdv_mesh_edge_live(m, e)) continue;
    const double l = tdv_mesh_edge_length(m, e);
    for (tdv_idx h = 2 * e; h <= 2 * e + 1; h++) {
      const double T = relaxed(f->T[h], l, keep);
      if (!(isfinite(T) && T > 0))
        return TDV_FAIL(err, TDV_ERANGE, "flatten: relaxed T of half-edge %d = %g "
                        "not finite and > 0", (int)h, T);
    }
  }
  for (tdv_idx e = 0; e < m->ne; e++) {
    if (!tdv_mesh_edge_live(m, e)) continue;
    const double l = tdv_mesh_edge_length(m, e);
    f->T[2 * e] = relaxed(f->T[2 * e], l, keep);
    f->T[2 * e + 1] = relaxed(f->T[2 * e + 1], l, keep);
  }
  return TDV_OK;
}
