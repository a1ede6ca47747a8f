/*
 * tdv_geom.h -- the geometric traits: a table of function pointers through
 * which the core makes every geometric decision and construction.
 *
 * CGAL's traits idea as GSL's vtable.  geom_cgal/geom_cgal.c fills the table from
 * the bridge (cgal_bridge/), with exact or plain-double predicates and exact
 * or double circumcentres; nothing else in the core sees the bridge.  The
 * plain-double predicates are NOT robust: they exist to measure what
 * exactness buys (design §2).
 */
#ifndef TDV_GEOM_H
#define TDV_GEOM_H

#include <stddef.h>
#include <stdint.h>

#include "tdv_status.h"

typedef enum tdv_predicates {
  TDV_PREDICATES_EXACT = 0, /* exact signs (default) */
  TDV_PREDICATES_NAIVE = 1  /* plain double determinants */
} tdv_predicates;

typedef enum tdv_constructions {
  TDV_CONSTRUCTIONS_DOUBLE = 0, /* closed formula in double (default) */
  TDV_CONSTRUCTIONS_EXACT = 1   /* exact, rounded once */
} tdv_constructions;

/** Opaque state of a cached linear solver, allocated and freed through the
 *  table's spd_alloc / spd_free. */
typedef struct tdv_spd tdv_spd;

/** Opaque state of a cached sparse factorisation, allocated and freed
 *  through the table's ldlt_alloc / ldlt_free. */
typedef struct tdv_ldlt tdv_ldlt;

/** The schedule of a cached solver and the sizes of its last build (the
 *  bridge's tdvcg_spd_state, field for field; see tdvcg.h). */
typedef struct tdv_spd_state {
  int32_t np, nnz;      /* points and blocks of the last build; np 0: none */
  int64_t setups, solves_since_setup;
  double fresh_rate;
  int32_t stale, unused;
} tdv_spd_state;

typedef struct tdv_geom {
  tdv_predicates predicates;
  tdv_constructions constructions;

  /** +1 counter-clockwise, 0 collinear, -1 clockwise.  Finite input. */
  int (*orient2d)(const double a[2], const double b[2], const double c[2]);

  /** +1 d inside circle(a, b, c) (a, b, c counter-clockwise), 0 on, -1 out. */
  int (*incircle)(const double a[2], const double b[2], const double c[2],
                  const double d[2]);

  /** Exact signs of (b - a) . (d - c) and of (b - a) x (d - c) (+1, 0, -1)
   *  for every finite input, whatever the mix of magnitudes; in both
   *  predicate modes (no plain-double counterpart is measured).  At a
   *  corner o, dot_sign(o, p, o, r) < 0 says the angle p-o-r is obtuse. */
  int (*dot_sign)(const double a[2], const double b[2], const double c[2],
                  const double d[2]);
  int (*cross_sign)(const double a[2], const double b[2], const double c[2],
                    const double d[2]);

  /** Circumcentre of (a, b, c) into out[2].  TDV_EDEGEN when collinear or not
   *  representable; TDV_EINVAL on non-finite input; out untouched then. */
  tdv_status (*circumcenter)(const double a[2], const double b[2],
                             const double c[2], double out[2], tdv_err *err);

  /** Delaunay triangulation of n points xy[2n] into tri[3*cap], canonical
   *  order (smallest id first, CCW, sorted); *n_tri = count, or the count
   *  needed on TDV_ERANGE.  TDV_EDEGEN for duplicates / collinear sets. */
  tdv_status (*delaunay)(size_t n, const double *xy, int32_t *tri, size_t cap,
                         size_t *n_tri, tdv_err *err);

  /** x[n] = argmin |A x - b|^2 + damping |x|^2 for the m x n sparse A given
   *  as nnz triplets.  TDV_ENOCONV when the factorisation fails. */
  tdv_status (*lsq_solve)(int32_t m, int32_t n, size_t nnz,
                          const int32_t *rows, const int32_t *cols,
                          const double *vals, const double *b, double damping,
                          double *x, tdv_err *err);

  /** Cached solver of sparse symmetric positive definite systems (the
   *  bridge's tdvcg_spd): a caller-owned handle that keeps a multigrid
   *  hierarchy between solves.  spd_alloc: NULL on TDV_ENOMEM; spd_free:
   *  NULL is a no-op. */
  tdv_spd *(*spd_alloc)(tdv_err *err);
  void (*spd_free)(tdv_spd *s);

  /** Solve K x = b, K symmetric positive definite of 2x2 blocks (block i
   *  for point i at xy[2i], xy[2i+1]) in block CSR with both triangles
   *  stored: block row i holds block columns cols[row_ptr[i]..row_ptr[i+1]-1]
   *  ascending, the diagonal among them, block k = vals[4k..4k+3] = (xx,
   *  xy, yx, yy); b, x [2 np]; x holds the initial guess on entry; stops at
   *  |b - K x| <= rtol |b| (0 < rtol < 1), else TDV_ENOCONV after max_iter
   *  iterations; TDV_EDEGEN when K is found not positive definite;
   *  TDV_EINVAL for a malformed or non-symmetric K; x untouched on failure.
   *  *iterations may be NULL.  When the hierarchy is reused or rebuilt:
   *  tdvcg.h. */
  tdv_status (*spd_solve)(tdv_spd *s, int32_t np, const int32_t *row_ptr,
                          const int32_t *cols, const double *vals,
                          const double *xy, const double *b, double *x,
                          double rtol, int32_t max_iter, int32_t *iterations,
                          tdv_err *err);

  /** Save a handle (its state, and with non-NULL arrays the matrix
   *  row_ptr[np+1], cols[nnz], vals[4 nnz] and points xy[2 np] of its last
   *  build), and make another one give the same results from there
   *  (rebuilding that hierarchy).  TDV_EINVAL for bad input; restore also
   *  the errors of a build.  tdvcg.h: tdvcg_spd_save, tdvcg_spd_restore. */
  tdv_status (*spd_save)(const tdv_spd *s, tdv_spd_state *state, int32_t *row_ptr,
                         int32_t *cols, double *vals, double *xy, tdv_err *err);
  tdv_status (*spd_restore)(tdv_spd *s, const tdv_spd_state *state,
                            const int32_t *row_ptr, const int32_t *cols,
                            const double *vals, const double *xy, tdv_err *err);

  /** Cached sparse factorisation of symmetric positive definite systems
   *  (the bridge's tdvcg_spd_lib, Eigen's SimplicialLDLT with AMD
   *  ordering): K in spd_solve's block CSR (no points), x = K^-1 b to
   *  round-off.  The handle keeps the symbolic analysis (ordering and the
   *  factor's structure) while the block pattern stays the same and
   *  refactorises the values at every call; the result is a function of
   *  the call's K and b alone, so the handle is no state of a run.
   *  ldlt_alloc: NULL on TDV_ENOMEM; ldlt_free: NULL is a no-op.
   *  ldlt_solve: TDV_EINVAL for a malformed K or non-finite input,
   *  TDV_EDEGEN when a pivot is not positive (K not positive definite),
   *  TDV_ENOCONV for a non-finite result, TDV_ENOMEM; x untouched on
   *  failure. */
  tdv_ldlt *(*ldlt_alloc)(tdv_err *err);
  void (*ldlt_free)(tdv_ldlt *s);
  tdv_status (*ldlt_solve)(tdv_ldlt *s, int32_t np, const int32_t *row_ptr,
                           const int32_t *cols, const double *vals,
                           const double *b, double *x, tdv_err *err);
} tdv_geom;

/** Fill *g with the bridge's functions for the given modes.  Defined in
 *  geom_cgal/geom_cgal.c (library tdv_geom_cgal), the only core file that sees the
 *  bridge header. */
void tdv_geom_cgal(tdv_geom *g, tdv_predicates p, tdv_constructions c);

#endif /* TDV_GEOM_H */
