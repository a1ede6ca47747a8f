/*
 * tdvcg.h -- the whole C interface of tdv's geometry bridge.
 *
 * Exact predicates (CGAL's filtered exact kernel), circumcentres (double, or
 * exact then rounded once), Delaunay triangulations of point sets in
 * canonical order, sparse damped least squares (Eigen), and a cached
 * multigrid-preconditioned solver of sparse SPD systems.  The bridge knows
 * points (double x, y), ids (int32_t), triangles and sparse matrices given
 * as triplets or block CSR; it knows nothing of tensions, time or files.
 *
 * Every function is noexcept: C++ exceptions are caught inside and become a
 * tdvcg_status with a message.  The bridge is thread-safe and keeps no
 * pointer to caller memory; its one state is the caller-owned tdvcg_spd
 * handle (see there).  Valid C11 and C++17.
 */
#ifndef TDVCG_H
#define TDVCG_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
#define TDVCG_NOEXCEPT noexcept
extern "C" {
#else
#define TDVCG_NOEXCEPT
#endif

/** Status codes; never renumbered. */
typedef enum tdvcg_status {
  TDVCG_OK = 0,
  TDVCG_EINVAL = 1,      /* bad argument (NULL, negative size, non-finite) */
  TDVCG_ENOMEM = 2,      /* allocation failed */
  TDVCG_ECAPACITY = 3,   /* output buffer too small; the needed size is reported */
  TDVCG_EDEGENERATE = 4, /* collinear triangle, duplicate points, < 3 points;
                            a matrix found not positive definite */
  TDVCG_ENOCONV = 5,     /* the linear solve failed (Eigen info() != Success) */
  TDVCG_EINTERNAL = 6    /* a C++ or CGAL exception; its what() is kept */
} tdvcg_status;

/** Optional error detail; every fallible function takes it last, may be NULL. */
typedef struct tdvcg_error {
  tdvcg_status code;
  char msg[192];
} tdvcg_error;

/** Name of a status code ("TDVCG_OK", ...); never NULL. */
const char *tdvcg_strstatus(tdvcg_status s) TDVCG_NOEXCEPT;

/* ---------------------------------------------------------------- predicates
 * Signs are +1, 0, -1.  Precondition (not checked): every coordinate finite.
 * Scalar predicates cannot report a failure: the exact ones answer 0 when
 * their exact fallback runs out of memory (below).
 */

/** Exact sign of the orientation of (a, b, c): +1 counter-clockwise (c left of
 *  a->b), 0 collinear, -1 clockwise.  Exact for every finite input, with
 *  one exception: near-degenerate input is decided in exact arithmetic,
 *  which allocates, and if that allocation fails the answer is 0 (the sign
 *  under which the core neither accepts a triangle nor flips an edge, so a
 *  failed decision never changes the topology). */
int tdvcg_orient2d(const double a[2], const double b[2],
                   const double c[2]) TDVCG_NOEXCEPT;

/** Exact sign of the in-circle test of d against the circle through a, b, c,
 *  which must be counter-clockwise: +1 d strictly inside, 0 on the circle
 *  (co-circular), -1 strictly outside.  For clockwise a, b, c the sign flips
 *  (the raw determinant's sign is returned).  Exact for every finite input,
 *  with the exception of tdvcg_orient2d: 0 when the exact arithmetic of a
 *  near-degenerate input cannot allocate. */
int tdvcg_incircle(const double a[2], const double b[2], const double c[2],
                   const double d[2]) TDVCG_NOEXCEPT;

/** Exact sign of the dot product (b - a) . (d - c) of two differences: +1,
 *  0 (perpendicular, or a zero difference), -1.  Exact for every finite
 *  input, however the magnitudes mix (a 2^-1074 difference against a
 *  2^1023 one), with the exception of tdvcg_orient2d: 0 when the exact
 *  arithmetic of a near-degenerate input cannot allocate.  At a corner,
 *  tdvcg_dot_sign(o, p, o, r) < 0 says the angle p-o-r is obtuse. */
int tdvcg_dot_sign(const double a[2], const double b[2], const double c[2],
                   const double d[2]) TDVCG_NOEXCEPT;

/** Exact sign of the cross product (b - a) x (d - c) = (bx - ax)(dy - cy)
 *  - (by - ay)(dx - cx): +1 when d - c turns counter-clockwise from b - a,
 *  0 parallel (or a zero difference), -1 clockwise; exact as
 *  tdvcg_dot_sign.  tdvcg_cross_sign(a, b, a, c) = tdvcg_orient2d(a, b, c). */
int tdvcg_cross_sign(const double a[2], const double b[2], const double c[2],
                     const double d[2]) TDVCG_NOEXCEPT;

/** The exact signs of tdvcg_orient2d and tdvcg_incircle from CGAL's Epick
 *  predicates alone, without the bridge's semi-static filter in front
 *  (filter.hpp): the same signs, for `tdv bench` to weigh the filter.
 *  Same preconditions; never fail. */
int tdvcg_orient2d_cgal(const double a[2], const double b[2],
                        const double c[2]) TDVCG_NOEXCEPT;
int tdvcg_incircle_cgal(const double a[2], const double b[2], const double c[2],
                        const double d[2]) TDVCG_NOEXCEPT;

/** Plain-double orientation: the sign of the 2x2 determinant evaluated in
 *  double arithmetic, as in Shewchuk's orient2dfast.  NOT ROBUST: can return a
 *  wrong sign near degeneracy, and 0 where products underflow. */
int tdvcg_orient2d_naive(const double a[2], const double b[2],
                         const double c[2]) TDVCG_NOEXCEPT;

/** Plain-double in-circle (Shewchuk's incirclefast).  NOT ROBUST. */
int tdvcg_incircle_naive(const double a[2], const double b[2],
                         const double c[2], const double d[2]) TDVCG_NOEXCEPT;

/* ------------------------------------------------------------- constructions */

/** Circumcentre of triangle (a, b, c), either orientation.
 *  exact = 0: closed formula in double arithmetic.
 *  exact = 1: computed exactly (CGAL Epeck, exact() forced) and rounded once
 *             to the nearest double per coordinate.
 *  Errors: TDVCG_EINVAL (NULL or non-finite input), TDVCG_EDEGENERATE (the
 *  points are exactly collinear, or the centre is not representable as a
 *  finite double; the message says which), TDVCG_ENOMEM (exact = 1: the
 *  exact arithmetic could not allocate), TDVCG_EINTERNAL (an exception of
 *  CGAL, kept in the message).  out[2] untouched on failure. */
tdvcg_status tdvcg_circumcenter(const double a[2], const double b[2],
                                const double c[2], int exact, double out[2],
                                tdvcg_error *err) TDVCG_NOEXCEPT;

/* ------------------------------------------------------------------ Delaunay */

/** Delaunay triangulation of the n points xy[2n] (x0 y0 x1 y1 ...).  Vertex i
 *  of the output is point i.  Writes up to tri_cap triangles to
 *  tri[3*tri_cap]: each triangle counter-clockwise with its smallest id
 *  first, the list sorted lexicographically (canonical order: CGAL's
 *  internal order never leaks).  *n_tri gets the count, or the count needed
 *  on TDVCG_ECAPACITY (2n is always enough).  Co-circular ties are broken by
 *  CGAL's symbolic perturbation, which depends on the coordinates only, so
 *  the output is a function of xy alone.
 *  Errors: TDVCG_EINVAL (NULL, non-finite), TDVCG_EDEGENERATE (duplicate
 *  points, fewer than 3 points, all collinear), TDVCG_ECAPACITY,
 *  TDVCG_ENOMEM (the triangulation could not allocate), TDVCG_EINTERNAL
 *  (an exception of CGAL, kept in the message).  tri[] untouched on
 *  failure. */
tdvcg_status tdvcg_delaunay(size_t n, const double *xy, int32_t *tri,
                            size_t tri_cap, size_t *n_tri,
                            tdvcg_error *err) TDVCG_NOEXCEPT;

/* ------------------------------------------------------------ least squares */

/** Damped sparse linear least squares:
 *      x = argmin |A x - b|^2 + damping |x|^2,
 *  A given as nnz triplets (rows[k], cols[k], vals[k]) of an m x n matrix
 *  (duplicates are summed), b[m], x[n].  Solved by a sparse Cholesky (LDLT)
 *  factorisation of A^T A + damping I with a fill-reducing ordering.
 *  damping >= 0; with damping = 0, A must have full column rank.
 *  Errors: TDVCG_EINVAL (bad sizes, index out of range, non-finite input,
 *  negative damping), TDVCG_ENOCONV (factorisation failed, or non-finite
 *  result), TDVCG_ENOMEM (the matrices or the factorisation could not
 *  allocate), TDVCG_EINTERNAL (an exception of Eigen).  x[n] untouched on
 *  failure. */
tdvcg_status tdvcg_lsq_solve(int32_t m, int32_t n, size_t nnz,
                             const int32_t *rows, const int32_t *cols,
                             const double *vals, const double *b,
                             double damping, double *x,
                             tdvcg_error *err) TDVCG_NOEXCEPT;

/* ------------------------------------------------- cached SPD solver handle
 * tdvcg_spd is the one stateful object of the bridge, a deliberate extension
 * of "stateless" (STYLE §7): building a multigrid hierarchy costs about as
 * much as ten CG iterations, and the flattening solves a slowly changing
 * matrix thousands of times (the measurements behind this design:
 * docs/solver.md).  The caller allocates the handle here, owns it, and
 * frees it here (nothing crosses the allocator line); all state lives in
 * the handle, none is global, so the bridge stays thread-safe with one
 * handle per thread.  The handle keeps no pointer to caller memory between
 * calls.  What it does with a call (reuse or rebuild) depends only on the
 * sequence of calls made on it, so a repeated sequence gives bit-identical
 * results.
 * Memory: a call that builds a hierarchy allocates it (grids, Galerkin
 * operators, the coarsest factorisation) and may fail with TDVCG_ENOMEM; a
 * call that reuses one allocates nothing once the handle has solved a
 * system of the same np and block count (its work vectors keep their
 * capacity), so after the first call only the rebuilds below allocate.
 */
typedef struct tdvcg_spd tdvcg_spd;

/** A new solver with no hierarchy; NULL on TDVCG_ENOMEM (err filled). */
tdvcg_spd *tdvcg_spd_alloc(tdvcg_error *err) TDVCG_NOEXCEPT;

/** Free; NULL is a no-op. */
void tdvcg_spd_free(tdvcg_spd *s) TDVCG_NOEXCEPT;

/** Solve K x = b for a symmetric positive definite K of 2x2 blocks, block
 *  i belonging to point i at xy[2i], xy[2i+1] (the x, y unknowns of a mesh
 *  vertex), by conjugate gradients preconditioned by a geometric multigrid
 *  V-cycle on regular grids over the points (spd.cpp).  K is block CSR
 *  with both triangles stored: block row i holds block columns
 *  cols[row_ptr[i] .. row_ptr[i+1]-1], strictly increasing, the diagonal
 *  among them, block k being vals[4k..4k+3] = (xx, xy, yx, yy); row_ptr[0]
 *  = 0; block (j, i) must be the exact transpose of block (i, j).  b and
 *  x are [2 np], interleaved; x holds the initial guess on entry and the
 *  solution on return; the iteration stops when |b - K x| <= rtol |b|
 *  (2-norms).  *iterations (may be NULL) gets the CG iterations done.
 *  Reuse: the hierarchy (grids from xy, coarse Galerkin operators, the
 *  coarsest factorisation) is built from the K and xy of one call and then
 *  reused, as a preconditioner only: CG and the finest smoother always use
 *  the K of the call, so a stale hierarchy costs iterations, never
 *  accuracy.  It is rebuilt (and memory allocated) at the first call, when
 *  np changes, every 32 solves, after a failed solve, and after a slow one
 *  (residual falling by less than 1/2 per iteration and than the square
 *  root of the first solve's rate after the build), but not for a changed
 *  pattern alone: a Galerkin hierarchy of one SPD matrix preconditions a
 *  nearby one of another pattern as well (the flattening's T1 flips change
 *  a few rows in most time steps; docs/solver.md).  A pattern of another
 *  block count reallocates the work vectors.  tdvcg_spd_setups counts the
 *  builds.  Cost: O(np) per iteration; a build costs about ten.
 *  Errors (x untouched): TDVCG_EINVAL (NULL, np < 1, a malformed or
 *  non-symmetric K, non-finite input or guess, rtol not in (0, 1),
 *  max_iter < 0; the handle is unchanged), TDVCG_EDEGENERATE (K, a coarse
 *  operator or the preconditioner found not positive definite),
 *  TDVCG_ENOCONV (max_iter iterations without reaching rtol, a non-finite
 *  result), TDVCG_ENOMEM (a build or the work vectors could not allocate;
 *  the hierarchy is rebuilt at the next call), TDVCG_EINTERNAL (an
 *  exception of Eigen). */
tdvcg_status tdvcg_spd_solve(tdvcg_spd *s, int32_t np, const int32_t *row_ptr,
                             const int32_t *cols, const double *vals,
                             const double *xy, const double *b, double *x,
                             double rtol, int32_t max_iter, int32_t *iterations,
                             tdvcg_error *err) TDVCG_NOEXCEPT;

/** Hierarchies built by s so far (0 for NULL). */
int64_t tdvcg_spd_setups(const tdvcg_spd *s) TDVCG_NOEXCEPT;

/** What, besides the calls to come, a handle's results depend on: its
 *  rebuild schedule and the matrix and points of its last build (a build
 *  is a function of them alone).  Saved and restored, another handle gives
 *  the same bits: a stopped run resumes exactly. */
typedef struct tdvcg_spd_state {
  int32_t np, nnz;      /* points and blocks of the last build; np 0: none */
  int64_t setups, solves_since_setup;
  double fresh_rate;    /* first solve's contraction after the build; -1 none */
  int32_t stale, unused; /* stale 1: the next call rebuilds; unused 0 */
} tdvcg_spd_state;

/** *state of s, and with row_ptr, cols, vals, xy non-NULL and np > 0 the
 *  build's block CSR matrix and points into row_ptr[np+1], cols[nnz],
 *  vals[4 nnz], xy[2 np] (learn the sizes with NULL arrays first).
 *  TDVCG_EINVAL for NULL s or state.  O(nnz). */
tdvcg_status tdvcg_spd_save(const tdvcg_spd *s, tdvcg_spd_state *state,
                            int32_t *row_ptr, int32_t *cols, double *vals,
                            double *xy, tdvcg_error *err) TDVCG_NOEXCEPT;

/** Make s give the results the saved handle would: rebuild the hierarchy
 *  from the saved matrix and points, take the schedule and the count of
 *  builds.  Errors: TDVCG_EINVAL (NULL, bad sizes, a malformed or
 *  non-symmetric matrix, non-finite points), and those of a build
 *  (TDVCG_EDEGENERATE, TDVCG_ENOMEM); s then rebuilds at its next solve.
 *  Cost: one build. */
tdvcg_status tdvcg_spd_restore(tdvcg_spd *s, const tdvcg_spd_state *state,
                               const int32_t *row_ptr, const int32_t *cols,
                               const double *vals, const double *xy,
                               tdvcg_error *err) TDVCG_NOEXCEPT;

/* ------------------------------------------------------ library solvers
 * The systems of tdvcg_spd_solve solved by well-kept libraries instead of
 * the multigrid (spd_lib.cpp), so that `tdv bench` can weigh them on the
 * flattening's real matrices; the LDLT is also the core's factorisation of
 * SPD systems (the elastic model's Newton steps).  A handle keeps its symbolic analysis (the
 * ordering and the factor's structure) and redoes it only when the block
 * pattern changes; the numeric factorisation is redone at every call. */
typedef enum tdvcg_spd_lib_method {
  TDVCG_SPD_LIB_ICCG = 0,   /* Eigen ConjugateGradient, IncompleteCholesky (AMD), from x */
  TDVCG_SPD_LIB_LDLT = 1,   /* Eigen SimplicialLDLT, AMD ordering */
  TDVCG_SPD_LIB_CHOLMOD = 2 /* SuiteSparse CHOLMOD supernodal LLT (Eigen CholmodSupport) */
} tdvcg_spd_lib_method;

typedef struct tdvcg_spd_lib tdvcg_spd_lib;

/** A new handle of one method; NULL on TDVCG_EINVAL (unknown method) or
 *  TDVCG_ENOMEM, err filled. */
tdvcg_spd_lib *tdvcg_spd_lib_alloc(tdvcg_spd_lib_method method,
                                   tdvcg_error *err) TDVCG_NOEXCEPT;

/** Free; NULL is a no-op. */
void tdvcg_spd_lib_free(tdvcg_spd_lib *s) TDVCG_NOEXCEPT;

/** Solve K x = b with the arguments of tdvcg_spd_solve (no points: the
 *  libraries need none).  ICCG starts from x and stops at |b - K x| <=
 *  rtol |b| within max_iter iterations (*iterations, may be NULL, gets
 *  them); the factorisations solve to round-off and set *iterations to 0.
 *  Errors (x untouched): TDVCG_EINVAL (NULL, np < 1, a malformed pattern,
 *  non-finite K, rtol not in (0, 1), max_iter < 0), TDVCG_EDEGENERATE (the
 *  factorisation failed, or a pivot of the LDLT is <= 0: K not positive
 *  definite), TDVCG_ENOCONV (no
 *  convergence, a non-finite result), TDVCG_ENOMEM, TDVCG_EINTERNAL. */
tdvcg_status tdvcg_spd_lib_solve(tdvcg_spd_lib *s, int32_t np,
                                 const int32_t *row_ptr, const int32_t *cols,
                                 const double *vals, const double *b, double *x,
                                 double rtol, int32_t max_iter,
                                 int32_t *iterations,
                                 tdvcg_error *err) TDVCG_NOEXCEPT;

/** Symbolic analyses done so far (one per change of pattern; 0 for NULL). */
int64_t tdvcg_spd_lib_analyses(const tdvcg_spd_lib *s) TDVCG_NOEXCEPT;

#ifdef __cplusplus
}
#endif
#endif /* TDVCG_H */
