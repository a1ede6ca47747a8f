/*
 * tdvcg.h -- the whole C interface of tdv's geometry bridge.
 *
 * Exact predicates (CGAL's filtered exact kernel), circumcentres (double, or
 * exact then rounded once), Delaunay triangulations of point sets in
 * canonical order, and sparse damped least squares (Eigen).  The bridge
 * knows points (double x, y), ids (int32_t), triangles and sparse matrices
 * given as triplets; it knows nothing of tensions, time or files.
 *
 * Every function is noexcept: C++ exceptions are caught inside and become a
 * tdvcg_status with a message.  The bridge is stateless and thread-safe, and
 * keeps no pointer to caller memory.  Valid C11 and C++17.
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
  TDVCG_EDEGENERATE = 4, /* collinear triangle, duplicate points, < 3 points */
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
 * Scalar predicates cannot fail.
 */

/** Exact sign of the orientation of (a, b, c): +1 counter-clockwise (c left of
 *  a->b), 0 collinear, -1 clockwise.  Exact for every finite input. */
int tdvcg_orient2d(const double a[2], const double b[2],
                   const double c[2]) TDVCG_NOEXCEPT;

/** Exact sign of the in-circle test of d against the circle through a, b, c,
 *  which must be counter-clockwise: +1 d strictly inside, 0 on the circle
 *  (co-circular), -1 strictly outside.  For clockwise a, b, c the sign flips
 *  (the raw determinant's sign is returned).  Exact for every finite input. */
int tdvcg_incircle(const double a[2], const double b[2], const double c[2],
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
 *  finite double; the message says which).  out[2] untouched on failure. */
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
 *  points, fewer than 3 points, all collinear), TDVCG_ECAPACITY. */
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
 *  result).  x[n] untouched on failure. */
tdvcg_status tdvcg_lsq_solve(int32_t m, int32_t n, size_t nnz,
                             const int32_t *rows, const int32_t *cols,
                             const double *vals, const double *b,
                             double damping, double *x,
                             tdvcg_error *err) TDVCG_NOEXCEPT;

/** The same damped least squares, n = 2 np unknowns whose column pairs
 *  (2i, 2i+1) belong to point i at xy[2i], xy[2i+1] (the x, y unknowns of a
 *  mesh vertex), by conjugate gradients on the normal equations
 *  (A^T A + damping I) x = A^T b, preconditioned by a geometric multigrid
 *  V-cycle on regular grids over the points (lsq_cg.cpp).  x[n] holds the
 *  initial guess on entry and the solution on return; the iteration stops
 *  when |A^T b - (A^T A + damping I) x| <= rtol |A^T b|.  *iterations (may
 *  be NULL) gets the CG iterations done.  O(n) per iteration.
 *  Errors: TDVCG_EINVAL (bad sizes, index out of range, non-finite input or
 *  guess, damping not > 0, rtol not in (0, 1), max_iter < 0),
 *  TDVCG_ENOCONV (max_iter iterations without reaching rtol, a failed
 *  coarsest factorisation, or a non-finite result).  x untouched on
 *  failure. */
tdvcg_status tdvcg_lsq_cg(int32_t m, int32_t np, const double *xy, size_t nnz,
                          const int32_t *rows, const int32_t *cols,
                          const double *vals, const double *b, double damping,
                          double rtol, int32_t max_iter, double *x,
                          int32_t *iterations, tdvcg_error *err) TDVCG_NOEXCEPT;

#ifdef __cplusplus
}
#endif
#endif /* TDVCG_H */
