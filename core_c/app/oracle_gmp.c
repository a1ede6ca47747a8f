/*
 * oracle_gmp.c -- exact predicate signs in GMP rationals (see oracle_gmp.h).
 *
 * Each point is translated exactly (rational subtraction), then the
 * determinant is expanded in rationals.  No CGAL, no floating point after
 * the exact conversion of the inputs.
 */
#include "oracle_gmp.h"

#include <gmp.h>

/* dst = p[k] - o[k] exactly, for k = 0, 1. */
static void diff(mpq_t dst[2], const double p[2], const double o[2]) {
  mpq_t t;
  mpq_init(t);
  for (int k = 0; k < 2; ++k) {
    mpq_set_d(dst[k], p[k]);
    mpq_set_d(t, o[k]);
    mpq_sub(dst[k], dst[k], t);
  }
  mpq_clear(t);
}

/* dst = u[0] v[1] - u[1] v[0]. */
static void cross(mpq_t dst, mpq_t u[2], mpq_t v[2]) {
  mpq_t t;
  mpq_init(t);
  mpq_mul(dst, u[0], v[1]);
  mpq_mul(t, u[1], v[0]);
  mpq_sub(dst, dst, t);
  mpq_clear(t);
}

/* dst = u[0]^2 + u[1]^2. */
static void norm2(mpq_t dst, mpq_t u[2]) {
  mpq_t t;
  mpq_init(t);
  mpq_mul(dst, u[0], u[0]);
  mpq_mul(t, u[1], u[1]);
  mpq_add(dst, dst, t);
  mpq_clear(t);
}

static void init2(mpq_t v[2]) { mpq_init(v[0]); mpq_init(v[1]); }
static void clear2(mpq_t v[2]) { mpq_clear(v[0]); mpq_clear(v[1]); }

int tdv_oracle_orient2d(const double a[2], const double b[2],
                        const double c[2]) {
  mpq_t u[2], v[2], det;
  int s;
  init2(u);
  init2(v);
  mpq_init(det);
  diff(u, b, a);
  diff(v, c, a);
  cross(det, u, v);
  s = mpq_sgn(det);
  mpq_clear(det);
  clear2(u);
  clear2(v);
  return s;
}

int tdv_oracle_incircle(const double a[2], const double b[2],
                        const double c[2], const double d[2]) {
  mpq_t p[3][2], lift, minor, det;
  const double *pts[3] = {a, b, c};
  int s, k;
  mpq_init(lift);
  mpq_init(minor);
  mpq_init(det);
  for (k = 0; k < 3; ++k) {
    init2(p[k]);
    diff(p[k], pts[k], d);
  }
  /* Expansion along the lifted column: sum over k of
   * |p_k|^2 * cross(p_{k+1}, p_{k+2}), indices mod 3 (cyclic cofactors). */
  for (k = 0; k < 3; ++k) {
    norm2(lift, p[k]);
    cross(minor, p[(k + 1) % 3], p[(k + 2) % 3]);
    mpq_mul(lift, lift, minor);
    mpq_add(det, det, lift);
  }
  s = mpq_sgn(det);
  for (k = 0; k < 3; ++k) clear2(p[k]);
  mpq_clear(det);
  mpq_clear(minor);
  mpq_clear(lift);
  return s;
}
