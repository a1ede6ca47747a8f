/*
 * flatten.c -- least-squares flattening of the tension triangulation
 * (Levenberg-Marquardt, linear steps by the bridge) and the relaxation of
 * intrinsic tensions toward the geometric lengths.  PAPER: alg:tissue-sim;
 * reference_code.md §2.3, §3.
 *
 * Owns the residual vector and its Jacobian (as triplets) and the damping
 * schedule; the sparse linear algebra is the bridge's (geo->lsq_cg, or
 * geo->lsq_solve; STYLE §7).  Works on copies of the positions and writes
 * the mesh only on success.
 *
 * Unknowns are interleaved, column 2v = x of vertex v, 2v + 1 = y, so the
 * normal matrix has 2x2 blocks along the vertex adjacency.  Rows: edges
 * 0..ne-1, area pulls ne..ne+nf-1, anti-collapse terms ne+nf..ne+2nf-1
 * (inactive ones are empty rows with residual 0).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "tdv/tdv_flatten.h"

/* Default gradient tolerance, relative to the mean target Lbar.  The
 * gradient's round-off floor is about 1e-15 Lbar (a component sums ~12
 * terms |r| |dr/dx| built from coordinates of relative error 1e-16), so
 * 1e-10 keeps five decades of margin, and it is seven decades below the
 * target change of one feedback step (dt |g| ~ 1e-3 Lbar): the flattening
 * error never shows in the dynamics.  The reference's 1e-4 absolute (CG)
 * leaves errors comparable to a tenth of a step. */
#define FLATTEN_GTOL 1e-10

/* Default step tolerance, relative to Lbar + max |x|: an accepted step that
 * moves no coordinate by more than ~50 ulps of the largest coordinate can
 * change nothing further. */
#define FLATTEN_XTOL 1e-14

/* Default (and smallest) damping.  J^T J has diagonal entries ~3 (unit-vector
 * rows of ~6 edges per vertex); its smallest non-rigid eigenvalue on a
 * patch of N vertices is ~1/N (long-wavelength modes), >= 1e-5 up to
 * N = 1e5, so 1e-9 leaves Gauss-Newton steps unbiased to 1e-4 while keeping
 * the rigid-motion null space regular (condition <= ~1e10). */
#define FLATTEN_DAMPING 1e-9

/* Relative noise of the energy near the optimum: E is a sum of squares of
 * residuals computed to ~1e-16 relative, summed over up to ~1e6 terms, so
 * changes below ~1e-12 E cannot be resolved.  Within that band a step is
 * judged by the gradient instead. */
#define FLATTEN_E_NOISE 1e-12

/* Default forcing term of the multigrid solves.  With residuals of ~1e-3 at
 * the optimum (per-triangle increments are not compatible), a Gauss-Newton
 * step contracts the gradient by ~1e-3 however exactly it is solved, so a
 * linear residual of 1e-3 loses nothing and costs 3 decades of CG
 * (about 5 multigrid-preconditioned iterations). */
#define FLATTEN_FORCING 1e-3

/* Default CG iterations per multigrid solve: ~5 are typical, so 200 only
 * stops a solve that has stopped converging. */
#define FLATTEN_CG_MAX_ITER 200

/* Damping factor applied on each rejected (x10) or accepted (/10) step. */
#define FLATTEN_DAMPING_FACTOR 10.0

struct tdv_flatten_ws {
  tdv_idx nv, ne, nf;
  int32_t nrow, ncol; /* ne + 2 nf residuals, 2 nv unknowns */
  size_t nnz;         /* triplets of the current Jacobian */
  int32_t *rows, *cols;
  double *vals;       /* [4 ne + 12 nf] */
  double *r, *g;      /* residual [nrow], gradient [ncol] at the iterate */
  double *rt, *gt;    /* the same at the trial point */
  double *b, *dx;     /* -r [nrow], step [ncol] */
  double *x, *y;      /* iterate [nv] */
  double *xy;         /* iterate interleaved [2 nv], for the multigrid */
  double *tx, *ty;    /* trial point [nv] */
};

tdv_flatten_opts tdv_flatten_opts_default(void) {
  tdv_flatten_opts o;
  o.mu_A = 0.01;
  o.A0 = sqrt(3.0) / 4.0;
  o.relu_weight = 100.0;
  o.relu_frac = 0.25;
  o.gtol = FLATTEN_GTOL;
  o.xtol = FLATTEN_XTOL;
  o.damping = FLATTEN_DAMPING;
  o.max_iter = 50;
  o.solver = TDV_FLATTEN_MULTIGRID;
  o.forcing = FLATTEN_FORCING;
  o.cg_max_iter = FLATTEN_CG_MAX_ITER;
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
  FLATTEN_REQUIRE(isfinite(o->relu_weight) && o->relu_weight >= 0, relu_weight);
  FLATTEN_REQUIRE(isfinite(o->relu_frac) && o->relu_frac >= 0, relu_frac);
  FLATTEN_REQUIRE(isfinite(o->gtol) && o->gtol > 0, gtol);
  FLATTEN_REQUIRE(isfinite(o->xtol) && o->xtol >= 0, xtol);
  FLATTEN_REQUIRE(isfinite(o->damping) && o->damping > 0, damping);
  FLATTEN_REQUIRE(o->max_iter >= 1, max_iter);
  FLATTEN_REQUIRE(o->solver == TDV_FLATTEN_MULTIGRID ||
                      o->solver == TDV_FLATTEN_CHOLESKY, solver);
  FLATTEN_REQUIRE(o->forcing > 0 && o->forcing < 1, forcing);
  FLATTEN_REQUIRE(o->cg_max_iter >= 1, cg_max_iter);
#undef FLATTEN_REQUIRE
  return TDV_OK;
}

void tdv_flatten_ws_free(tdv_flatten_ws *ws) {
  if (!ws) return;
  free(ws->rows);
  free(ws->cols);
  free(ws->vals);
  free(ws->r);
  free(ws->g);
  free(ws->rt);
  free(ws->gt);
  free(ws->b);
  free(ws->dx);
  free(ws->x);
  free(ws->y);
  free(ws->xy);
  free(ws->tx);
  free(ws->ty);
  free(ws);
}

tdv_flatten_ws *tdv_flatten_ws_alloc(tdv_idx nv, tdv_idx ne, tdv_idx nf,
                                     tdv_err *err) {
  tdv_flatten_ws *ws;
  size_t cap, nr, nc, n = (size_t)nv;
  if (nv < 1 || ne < 1 || nf < 1 || (int64_t)ne + 2 * (int64_t)nf > INT32_MAX ||
      2 * (int64_t)nv > INT32_MAX) {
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
  cap = 4 * (size_t)ne + 12 * (size_t)nf;
  nr = (size_t)ws->nrow;
  nc = (size_t)ws->ncol;
  if (!(ws->rows = tdvi_calloc(cap, sizeof(int32_t), "flatten rows", err)) ||
      !(ws->cols = tdvi_calloc(cap, sizeof(int32_t), "flatten cols", err)) ||
      !(ws->vals = tdvi_calloc(cap, sizeof(double), "flatten vals", err)) ||
      !(ws->r = tdvi_calloc(nr, sizeof(double), "flatten r", err)) ||
      !(ws->rt = tdvi_calloc(nr, sizeof(double), "flatten r", err)) ||
      !(ws->b = tdvi_calloc(nr, sizeof(double), "flatten b", err)) ||
      !(ws->g = tdvi_calloc(nc, sizeof(double), "flatten g", err)) ||
      !(ws->gt = tdvi_calloc(nc, sizeof(double), "flatten g", err)) ||
      !(ws->dx = tdvi_calloc(nc, sizeof(double), "flatten dx", err)) ||
      !(ws->x = tdvi_calloc(n, sizeof(double), "flatten x", err)) ||
      !(ws->y = tdvi_calloc(n, sizeof(double), "flatten y", err)) ||
      !(ws->xy = tdvi_calloc(2 * n, sizeof(double), "flatten xy", err)) ||
      !(ws->tx = tdvi_calloc(n, sizeof(double), "flatten x", err)) ||
      !(ws->ty = tdvi_calloc(n, sizeof(double), "flatten y", err))) {
    tdv_flatten_ws_free(ws);
    return NULL;
  }
  return ws;
}

tdv_status tdv_flatten_targets(const tdv_mesh *m, const tdv_fields *f,
                               double *lbar, tdv_err *err) {
  if (!m || !f || !lbar) return TDV_FAIL(err, TDV_EINVAL, "flatten: NULL argument");
  if (f->nhe != 2 * m->ne)
    return TDV_FAIL(err, TDV_EINVAL, "flatten: fields hold %d half-edges, mesh %d",
                    (int)f->nhe, (int)(2 * m->ne));
  for (tdv_idx e = 0; e < m->ne; e++) {
    lbar[e] = 0.5 * (f->T[2 * e] + f->T[2 * e + 1]);
    if (!(isfinite(lbar[e]) && lbar[e] > 0))
      return TDV_FAIL(err, TDV_EINVAL, "flatten: edge %d target %g not finite "
                      "and > 0", (int)e, lbar[e]);
  }
  return TDV_OK;
}

/* ---- residuals, gradient, Jacobian -------------------------------------- */

static void put(tdv_flatten_ws *ws, int32_t row, int32_t col, double v) {
  ws->rows[ws->nnz] = row;
  ws->cols[ws->nnz] = col;
  ws->vals[ws->nnz] = v;
  ws->nnz++;
}

/* Edge residuals r[e] = |t_a - t_b| - lbar_e, their gradient terms into g
 * and, with jac, their Jacobian rows (u, -u), u the unit vector b -> a.
 * A zero-length edge has no direction: returns its id, else TDV_NONE. */
static tdv_idx edge_terms(const tdv_mesh *m, const double *x, const double *y,
                          const double *lbar, tdv_flatten_ws *ws, int jac,
                          double *r, double *g) {
  for (tdv_idx e = 0; e < m->ne; e++) {
    const tdv_idx a = m->he_orig[2 * e], b = m->he_orig[2 * e + 1];
    const double dx = x[a] - x[b], dy = y[a] - y[b];
    const double l = sqrt(dx * dx + dy * dy);
    double ux, uy;
    if (!(l > 0)) return e;
    ux = dx / l;
    uy = dy / l;
    r[e] = l - lbar[e];
    g[2 * a] += r[e] * ux;
    g[2 * a + 1] += r[e] * uy;
    g[2 * b] -= r[e] * ux;
    g[2 * b + 1] -= r[e] * uy;
    if (jac) {
      put(ws, e, 2 * a, ux);
      put(ws, e, 2 * a + 1, uy);
      put(ws, e, 2 * b, -ux);
      put(ws, e, 2 * b + 1, -uy);
    }
  }
  return TDV_NONE;
}

/* Adds s * dA/dt to the gradient (and, with jac, row `row` of J), dA the
 * area gradient of the face with corners v[3]:
 *   dA/dx_i = (y_{i+1} - y_{i-1}) / 2,   dA/dy_i = (x_{i-1} - x_{i+1}) / 2. */
static void area_row(tdv_flatten_ws *ws, const tdv_idx v[3], const double *x,
                     const double *y, int32_t row, double s, double res,
                     int jac, double *g) {
  for (int i = 0; i < 3; i++) {
    const tdv_idx p = v[(i + 1) % 3], q = v[(i + 2) % 3];
    const double ax = s * 0.5 * (y[p] - y[q]), ay = s * 0.5 * (x[q] - x[p]);
    g[2 * v[i]] += res * ax;
    g[2 * v[i] + 1] += res * ay;
    if (jac) {
      put(ws, row, 2 * v[i], ax);
      put(ws, row, 2 * v[i] + 1, ay);
    }
  }
}

/* Face residuals: the area pull sqrt(mu_A)(A - A0) and the anti-collapse
 * sqrt(w mu_A) relu(c A0 - A), with their gradient terms and rows. */
static void face_terms(const tdv_mesh *m, const double *x, const double *y,
                       const tdv_flatten_opts *o, tdv_flatten_ws *ws, int jac,
                       double *r, double *g) {
  const double sa = sqrt(o->mu_A), sr = sqrt(o->relu_weight * o->mu_A);
  const double floor_A = o->relu_frac * o->A0;
  for (tdv_idx f = 0; f < m->nf; f++) {
    const tdv_idx h = m->face_he[f];
    const tdv_idx v[3] = {m->he_orig[h], m->he_orig[m->he_next[h]],
                          m->he_orig[m->he_prev[h]]};
    const double A = 0.5 * ((x[v[1]] - x[v[0]]) * (y[v[2]] - y[v[0]]) -
                            (x[v[2]] - x[v[0]]) * (y[v[1]] - y[v[0]]));
    const int32_t ra = ws->ne + f, rr = ws->ne + ws->nf + f;
    r[ra] = sa * (A - o->A0);
    area_row(ws, v, x, y, ra, sa, r[ra], jac, g);
    r[rr] = A < floor_A ? sr * (floor_A - A) : 0.0;
    if (r[rr] > 0) area_row(ws, v, x, y, rr, -sr, r[rr], jac, g);
  }
}

/* r, g and E = |r|^2 / 2 at positions (x, y); with jac also the Jacobian
 * triplets (replacing the previous ones).  Returns the id of a zero-length
 * edge (nothing else valid then), or TDV_NONE. */
static tdv_idx evaluate(const tdv_mesh *m, const double *x, const double *y,
                        const double *lbar, const tdv_flatten_opts *o,
                        tdv_flatten_ws *ws, int jac, double *r, double *g,
                        double *E) {
  double s = 0;
  tdv_idx bad;
  memset(g, 0, (size_t)ws->ncol * sizeof *g);
  if (jac) ws->nnz = 0;
  if ((bad = edge_terms(m, x, y, lbar, ws, jac, r, g)) != TDV_NONE) return bad;
  face_terms(m, x, y, o, ws, jac, r, g);
  for (int32_t i = 0; i < ws->nrow; i++) s += r[i] * r[i];
  *E = 0.5 * s;
  return TDV_NONE;
}

static double max_abs(const double *v, int32_t n) {
  double mx = 0;
  for (int32_t i = 0; i < n; i++) mx = fmax(mx, fabs(v[i]));
  return mx;
}

/* Common argument checks of energy and solve; *Lbar = mean target. */
static tdv_status check_args(const tdv_mesh *m, const double *lbar,
                             const tdv_flatten_opts *o, const tdv_flatten_ws *ws,
                             double *Lbar, tdv_err *err) {
  double s = 0;
  tdv_status st;
  if (!m || !lbar || !ws) return TDV_FAIL(err, TDV_EINVAL, "flatten: NULL argument");
  if ((st = tdv_flatten_opts_check(o, err)) != TDV_OK) return st;
  if (m->nv != ws->nv || m->ne != ws->ne || m->nf != ws->nf)
    return TDV_FAIL(err, TDV_EINVAL, "flatten: mesh (%d, %d, %d) does not match "
                    "workspace (%d, %d, %d)", (int)m->nv, (int)m->ne, (int)m->nf,
                    (int)ws->nv, (int)ws->ne, (int)ws->nf);
  for (tdv_idx e = 0; e < m->ne; e++) {
    if (!(isfinite(lbar[e]) && lbar[e] > 0))
      return TDV_FAIL(err, TDV_EINVAL, "flatten: target of edge %d = %g not "
                      "finite and > 0", (int)e, lbar[e]);
    s += lbar[e];
  }
  for (tdv_idx v = 0; v < m->nv; v++)
    if (!isfinite(m->x[v]) || !isfinite(m->y[v]))
      return TDV_FAIL(err, TDV_EINVAL, "flatten: vertex %d position not finite",
                      (int)v);
  *Lbar = s / m->ne;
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
  if ((bad = evaluate(m, m->x, m->y, lbar, opt, ws, 0, ws->r, ws->g, &e)) !=
      TDV_NONE)
    return TDV_FAIL(err, TDV_EDEGEN, "flatten: edge %d has zero length", (int)bad);
  *E = e;
  if (grad) memcpy(grad, ws->g, (size_t)ws->ncol * sizeof *grad);
  return TDV_OK;
}

/* ---- Levenberg-Marquardt ------------------------------------------------ */

static tdv_flatten_report make_report(const tdv_flatten_ws *ws, double E,
                                      double gmax, int it) {
  tdv_flatten_report rep;
  double s = 0;
  for (tdv_idx e = 0; e < ws->ne; e++) s += ws->r[e] * ws->r[e];
  rep.iterations = it;
  rep.rms_edge = sqrt(s / ws->ne);
  rep.max_grad = gmax;
  rep.energy = E;
  return rep;
}

/* One damped Gauss-Newton trial from the iterate: solve for dx, evaluate
 * E there.  *accept says whether the step lowers E, or keeps it within its
 * round-off band while lowering max |grad|.  A trial through a zero-length
 * edge or with non-finite E is rejected (finite E implies finite positions:
 * every vertex is in a face, whose area residual would not be finite). */
static tdv_status trial(const tdv_mesh *m, const double *lbar,
                        const tdv_geom *geo, const tdv_flatten_opts *o,
                        tdv_flatten_ws *ws, double lambda, double E, double gmax,
                        double *Et, int *accept, tdv_err *err) {
  tdv_status st;
  for (int32_t i = 0; i < ws->nrow; i++) ws->b[i] = -ws->r[i];
  if (o->solver == TDV_FLATTEN_CHOLESKY) {
    st = geo->lsq_solve(ws->nrow, ws->ncol, ws->nnz, ws->rows, ws->cols,
                        ws->vals, ws->b, lambda, ws->dx, err);
  } else {
    for (tdv_idx v = 0; v < ws->nv; v++) {
      ws->xy[2 * v] = ws->x[v];
      ws->xy[2 * v + 1] = ws->y[v];
      ws->dx[2 * v] = ws->dx[2 * v + 1] = 0.0;
    }
    st = geo->lsq_cg(ws->nrow, ws->nv, ws->xy, ws->nnz, ws->rows, ws->cols,
                     ws->vals, ws->b, lambda, o->forcing, o->cg_max_iter, ws->dx,
                     NULL, err);
  }
  if (st != TDV_OK) return st;
  for (tdv_idx v = 0; v < ws->nv; v++) {
    ws->tx[v] = ws->x[v] + ws->dx[2 * v];
    ws->ty[v] = ws->y[v] + ws->dx[2 * v + 1];
  }
  *accept = evaluate(m, ws->tx, ws->ty, lbar, o, ws, 0, ws->rt, ws->gt, Et) ==
                TDV_NONE &&
            isfinite(*Et) &&
            (*Et <= E ||
             (*Et <= E * (1 + FLATTEN_E_NOISE) && max_abs(ws->gt, ws->ncol) < gmax));
  return TDV_OK;
}

tdv_status tdv_flatten_solve(tdv_mesh *m, const double *lbar,
                             const tdv_geom *geo, const tdv_flatten_opts *o,
                             tdv_flatten_ws *ws, tdv_flatten_report *rep,
                             tdv_err *err) {
  double Lbar, E, Et, gmax, xmax = 0, lambda;
  int it = 0, done, accept;
  tdv_flatten_report fin;
  tdv_idx bad;
  tdv_status st = check_args(m, lbar, o, ws, &Lbar, err);
  if (st != TDV_OK) return st;
  if (!geo || !(o->solver == TDV_FLATTEN_CHOLESKY ? geo->lsq_solve != NULL
                                                   : geo->lsq_cg != NULL))
    return TDV_FAIL(err, TDV_EINVAL, "flatten: geometry table lacks the %s solver",
                    o->solver == TDV_FLATTEN_CHOLESKY ? "cholesky" : "multigrid");
  memcpy(ws->x, m->x, (size_t)m->nv * sizeof *ws->x);
  memcpy(ws->y, m->y, (size_t)m->nv * sizeof *ws->y);
  for (tdv_idx v = 0; v < m->nv; v++)
    xmax = fmax(xmax, fmax(fabs(m->x[v]), fabs(m->y[v])));
  if ((bad = evaluate(m, ws->x, ws->y, lbar, o, ws, 1, ws->r, ws->g, &E)) !=
      TDV_NONE)
    return TDV_FAIL(err, TDV_EDEGEN, "flatten: edge %d has zero length", (int)bad);
  gmax = max_abs(ws->g, ws->ncol);
  lambda = o->damping;
  done = gmax <= o->gtol * Lbar;
  while (!done && it < o->max_iter) {
    st = trial(m, lbar, geo, o, ws, lambda, E, gmax, &Et, &accept, err);
    if (st != TDV_OK) return st;
    it++;
    if (!accept) {
      lambda *= FLATTEN_DAMPING_FACTOR;
      continue;
    }
    memcpy(ws->x, ws->tx, (size_t)m->nv * sizeof *ws->x);
    memcpy(ws->y, ws->ty, (size_t)m->nv * sizeof *ws->y);
    (void)evaluate(m, ws->x, ws->y, lbar, o, ws, 1, ws->r, ws->g, &E);
    gmax = max_abs(ws->g, ws->ncol);
    lambda = fmax(lambda / FLATTEN_DAMPING_FACTOR, o->damping);
    done = gmax <= o->gtol * Lbar ||
           max_abs(ws->dx, ws->ncol) <= o->xtol * (Lbar + xmax);
  }
  fin = make_report(ws, E, gmax, it);
  if (rep) *rep = fin;
  if (!done)
    return TDV_FAIL(err, TDV_ENOCONV, "flatten: no convergence after %d solves: "
                    "max |grad| %.3g > %.3g, rms edge residual %.3g", it, gmax,
                    o->gtol * Lbar, fin.rms_edge);
  memcpy(m->x, ws->x, (size_t)m->nv * sizeof *m->x);
  memcpy(m->y, ws->y, (size_t)m->nv * sizeof *m->y);
  return TDV_OK;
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
    const double l = tdv_mesh_edge_length(m, e);
    for (tdv_idx h = 2 * e; h <= 2 * e + 1; h++) {
      const double T = relaxed(f->T[h], l, keep);
      if (!(isfinite(T) && T > 0))
        return TDV_FAIL(err, TDV_ERANGE, "flatten: relaxed T of half-edge %d = %g "
                        "not finite and > 0", (int)h, T);
    }
  }
  for (tdv_idx e = 0; e < m->ne; e++) {
    const double l = tdv_mesh_edge_length(m, e);
    f->T[2 * e] = relaxed(f->T[2 * e], l, keep);
    f->T[2 * e + 1] = relaxed(f->T[2 * e + 1], l, keep);
  }
  return TDV_OK;
}
