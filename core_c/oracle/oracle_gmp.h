/*
 * oracle_gmp.h -- exact orientation, in-circle, dot and cross signs, and correctly
 * rounded circumcentres, in GMP rationals, independent of CGAL: the
 * reference the bridge is tested against, and the "truth" of `tdv bench`.
 *
 * Every finite double is a rational (mpq_set_d is exact), so the
 * determinants below are evaluated without any rounding.  Slow (allocates
 * per call); for tests and benchmarks only, never in a run.
 */
#ifndef TDV_ORACLE_GMP_H
#define TDV_ORACLE_GMP_H

#ifdef __cplusplus
extern "C" {
#endif

/** Exact sign of det [b - a, c - a]: +1 counter-clockwise (c left of a->b),
 *  0 collinear, -1 clockwise.  Precondition (not checked): every coordinate
 *  finite.  Cannot fail; GMP aborts on out-of-memory.  O(1). */
int tdv_oracle_orient2d(const double a[2], const double b[2],
                        const double c[2]);

/** Exact sign of the in-circle determinant (d as origin)
 *      | ax-dx  ay-dy  (ax-dx)^2+(ay-dy)^2 |
 *      | bx-dx  by-dy  (bx-dx)^2+(by-dy)^2 |
 *      | cx-dx  cy-dy  (cx-dx)^2+(cy-dy)^2 |
 *  +1 d inside the circle through counter-clockwise a, b, c, 0 on it, -1
 *  outside; the sign flips for clockwise a, b, c.  Precondition (not
 *  checked): every coordinate finite.  Cannot fail.  O(1). */
int tdv_oracle_incircle(const double a[2], const double b[2],
                        const double c[2], const double d[2]);

/** Exact signs of (b - a) . (d - c) and of (b - a) x (d - c) = (bx - ax)
 *  (dy - cy) - (by - ay)(dx - cx).  Precondition (not checked): every
 *  coordinate finite.  Cannot fail.  O(1). */
int tdv_oracle_dot_sign(const double a[2], const double b[2],
                        const double c[2], const double d[2]);
int tdv_oracle_cross_sign(const double a[2], const double b[2],
                          const double c[2], const double d[2]);

/** The circumcentre of triangle (a, b, c), either orientation, computed in
 *  rationals and rounded once to the nearest double per coordinate (ties to
 *  even; the subnormal range included): the reference for the error of the
 *  bridge's constructions.  Returns 0 and writes out[2]; -1 when the points
 *  are collinear or a coordinate rounds beyond DBL_MAX (out untouched).
 *  Precondition (not checked): every coordinate finite.  O(1). */
int tdv_oracle_circumcenter(const double a[2], const double b[2],
                            const double c[2], double out[2]);

#ifdef __cplusplus
}
#endif
#endif /* TDV_ORACLE_GMP_H */
