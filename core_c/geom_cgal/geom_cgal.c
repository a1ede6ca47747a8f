/*
 * geom_cgal.c -- fills the geometric traits table (tdv_geom.h) from the
 * bridge; the only core file that sees tdvcg.h.
 *
 * Predicates are the bridge functions themselves (same signature, cannot
 * fail).  Constructions, Delaunay and least squares go through adapters that
 * map the bridge's status one to one where the meaning is the same, and
 * anything else (a caught C++ exception) to TDV_EBRIDGE, keeping the
 * bridge's message behind a "geom: " prefix.
 */
#include "tdv/tdv_geom.h"

#include "internal.h"
#include "tdvcg/tdvcg.h"

static tdv_status from_bridge(tdvcg_status s, const tdvcg_error *be,
                              tdv_err *err) {
  const char *msg = be->msg;
  tdv_status code;
  if (s == TDVCG_OK) {
    if (!tdvi_fault(TDV_EBRIDGE)) return TDV_OK;
    s = TDVCG_EINTERNAL; /* an injected fault (tdv_test_fail) */
    msg = "injected fault";
  }
  switch (s) {
    case TDVCG_EINVAL: code = TDV_EINVAL; break;
    case TDVCG_ENOMEM: code = TDV_ENOMEM; break;
    case TDVCG_ECAPACITY: code = TDV_ERANGE; break;
    case TDVCG_EDEGENERATE: code = TDV_EDEGEN; break;
    case TDVCG_ENOCONV: code = TDV_ENOCONV; break;
    default: code = TDV_EBRIDGE; break;
  }
  return TDV_FAIL(err, code, "geom: %s (%s)", msg, tdvcg_strstatus(s));
}

static tdv_status circumcenter_double(const double a[2], const double b[2],
                                      const double c[2], double out[2],
                                      tdv_err *err) {
  tdvcg_error be = {TDVCG_OK, ""};
  return from_bridge(tdvcg_circumcenter(a, b, c, 0, out, &be), &be, err);
}

static tdv_status circumcenter_exact(const double a[2], const double b[2],
                                     const double c[2], double out[2],
                                     tdv_err *err) {
  tdvcg_error be = {TDVCG_OK, ""};
  return from_bridge(tdvcg_circumcenter(a, b, c, 1, out, &be), &be, err);
}

static tdv_status delaunay(size_t n, const double *xy, int32_t *tri,
                           size_t cap, size_t *n_tri, tdv_err *err) {
  tdvcg_error be = {TDVCG_OK, ""};
  return from_bridge(tdvcg_delaunay(n, xy, tri, cap, n_tri, &be), &be, err);
}

static tdv_status lsq_solve(int32_t m, int32_t n, size_t nnz,
                            const int32_t *rows, const int32_t *cols,
                            const double *vals, const double *b,
                            double damping, double *x, tdv_err *err) {
  tdvcg_error be = {TDVCG_OK, ""};
  return from_bridge(
      tdvcg_lsq_solve(m, n, nnz, rows, cols, vals, b, damping, x, &be), &be,
      err);
}

/* The core's tdv_spd is the bridge's tdvcg_spd under another name: the
 * pointer is only ever converted back here. */
static tdv_spd *spd_alloc(tdv_err *err) {
  tdvcg_error be = {TDVCG_OK, ""};
  tdvcg_spd *s = tdvcg_spd_alloc(&be);
  if (!s) from_bridge(be.code, &be, err);
  return (tdv_spd *)(void *)s;
}

static void spd_free(tdv_spd *s) { tdvcg_spd_free((tdvcg_spd *)(void *)s); }

static tdv_status spd_solve(tdv_spd *s, int32_t np, const int32_t *row_ptr,
                            const int32_t *cols, const double *vals,
                            const double *xy, const double *b, double *x,
                            double rtol, int32_t max_iter, int32_t *iterations,
                            tdv_err *err) {
  tdvcg_error be = {TDVCG_OK, ""};
  return from_bridge(tdvcg_spd_solve((tdvcg_spd *)(void *)s, np, row_ptr, cols,
                                     vals, xy, b, x, rtol, max_iter, iterations,
                                     &be),
                     &be, err);
}

static tdv_status spd_save(const tdv_spd *s, tdv_spd_state *state, int32_t *row_ptr,
                           int32_t *cols, double *vals, double *xy, tdv_err *err) {
  tdvcg_error be = {TDVCG_OK, ""};
  tdvcg_spd_state bs;
  tdv_status st = from_bridge(tdvcg_spd_save((const tdvcg_spd *)(const void *)s, state ? &bs : NULL,
                                             row_ptr, cols, vals, xy, &be),
                              &be, err);
  if (st == TDV_OK) {
    state->np = bs.np;
    state->nnz = bs.nnz;
    state->setups = bs.setups;
    state->solves_since_setup = bs.solves_since_setup;
    state->fresh_rate = bs.fresh_rate;
    state->stale = bs.stale;
    state->unused = 0;
  }
  return st;
}

static tdv_status spd_restore(tdv_spd *s, const tdv_spd_state *state, const int32_t *row_ptr,
                              const int32_t *cols, const double *vals, const double *xy,
                              tdv_err *err) {
  tdvcg_error be = {TDVCG_OK, ""};
  tdvcg_spd_state bs = {0, 0, 0, 0, -1, 1, 0};
  if (state) {
    bs.np = state->np;
    bs.nnz = state->nnz;
    bs.setups = state->setups;
    bs.solves_since_setup = state->solves_since_setup;
    bs.fresh_rate = state->fresh_rate;
    bs.stale = state->stale;
  }
  return from_bridge(tdvcg_spd_restore((tdvcg_spd *)(void *)s, state ? &bs : NULL, row_ptr,
                                       cols, vals, xy, &be),
                     &be, err);
}

/* tdv_ldlt is the bridge's tdvcg_spd_lib of the LDLT method, converted
 * back only here. */
static tdv_ldlt *ldlt_alloc(tdv_err *err) {
  tdvcg_error be = {TDVCG_OK, ""};
  tdvcg_spd_lib *s = tdvcg_spd_lib_alloc(TDVCG_SPD_LIB_LDLT, &be);
  if (!s) from_bridge(be.code, &be, err);
  return (tdv_ldlt *)(void *)s;
}

static void ldlt_free(tdv_ldlt *s) { tdvcg_spd_lib_free((tdvcg_spd_lib *)(void *)s); }

static tdv_status ldlt_solve(tdv_ldlt *s, int32_t np, const int32_t *row_ptr,
                             const int32_t *cols, const double *vals, const double *b,
                             double *x, tdv_err *err) {
  tdvcg_error be = {TDVCG_OK, ""};
  /* a factorisation reads neither the tolerance nor the iteration limit */
  return from_bridge(tdvcg_spd_lib_solve((tdvcg_spd_lib *)(void *)s, np, row_ptr, cols, vals,
                                         b, x, 0.5, 0, NULL, &be),
                     &be, err);
}

/* A mode value outside its enum selects the default (exact predicates,
 * double constructions), which g->predicates / g->constructions then name. */
void tdv_geom_cgal(tdv_geom *g, tdv_predicates p, tdv_constructions c) {
  const int naive = p == TDV_PREDICATES_NAIVE;
  g->predicates = naive ? TDV_PREDICATES_NAIVE : TDV_PREDICATES_EXACT;
  g->constructions = c == TDV_CONSTRUCTIONS_EXACT ? TDV_CONSTRUCTIONS_EXACT
                                                  : TDV_CONSTRUCTIONS_DOUBLE;
  g->orient2d = naive ? tdvcg_orient2d_naive : tdvcg_orient2d;
  g->incircle = naive ? tdvcg_incircle_naive : tdvcg_incircle;
  g->dot_sign = tdvcg_dot_sign;
  g->cross_sign = tdvcg_cross_sign;
  g->circumcenter = g->constructions == TDV_CONSTRUCTIONS_EXACT
                        ? circumcenter_exact
                        : circumcenter_double;
  g->delaunay = delaunay;
  g->lsq_solve = lsq_solve;
  g->spd_alloc = spd_alloc;
  g->spd_free = spd_free;
  g->spd_solve = spd_solve;
  g->spd_save = spd_save;
  g->spd_restore = spd_restore;
  g->ldlt_alloc = ldlt_alloc;
  g->ldlt_free = ldlt_free;
  g->ldlt_solve = ldlt_solve;
}
