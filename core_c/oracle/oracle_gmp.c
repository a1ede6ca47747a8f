/*
 * oracle_gmp.c -- exact predicate signs and correctly rounded circumcentres
 * in GMP rationals (see oracle_gmp.h).
 *
 * Signs: the coordinates become integers under one common power of two,
 * then the determinant is expanded in integers.  Circumcentres: rationals,
 * rounded once at the end.  No CGAL, no floating point after the exact
 * conversion of the inputs.
 */
#include "oracle_gmp.h"

#include <math.h>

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

/* The n coordinates v[n] (n <= 8) as integers z[k] = v[k] 2^-e0, e0 the
 * smallest weight of a last significant bit among them.  Exact: a nonzero
 * double is m 2^e with m a 53-bit integer (frexp, then 2^53).  Every
 * coordinate is scaled by the same 2^-e0 > 0, which multiplies a
 * determinant homogeneous of degree g in the coordinate differences by
 * 2^(-g e0) and so keeps its sign; integers need no gcd, as rationals
 * would after every operation. */
static void to_integers(int n, const double *v, mpz_t *z) {
  double m[8];
  int e[8], e0 = 0, have = 0, k;
  for (k = 0; k < n; ++k) {
    int ex;
    m[k] = 0.0;
    e[k] = 0;
    if (v[k] == 0.0) continue;
    m[k] = ldexp(frexp(v[k], &ex), 53);
    e[k] = ex - 53;
    if (!have || e[k] < e0) e0 = e[k];
    have = 1;
  }
  for (k = 0; k < n; ++k) {
    mpz_set_d(z[k], m[k]);
    if (m[k] != 0.0) mpz_mul_2exp(z[k], z[k], (mp_bitcnt_t)(e[k] - e0));
  }
}

/* Sign of (b - a) . (d - c) (is_cross = 0) or (b - a) x (d - c). */
static int difference_products(const double a[2], const double b[2],
                               const double c[2], const double d[2],
                               int is_cross) {
  const double v[8] = {a[0], a[1], b[0], b[1], c[0], c[1], d[0], d[1]};
  mpz_t z[8], det, t;
  int s, k;
  for (k = 0; k < 8; ++k) mpz_init(z[k]);
  mpz_init(det);
  mpz_init(t);
  to_integers(8, v, z);
  mpz_sub(z[2], z[2], z[0]); /* u = b - a */
  mpz_sub(z[3], z[3], z[1]);
  mpz_sub(z[6], z[6], z[4]); /* w = d - c */
  mpz_sub(z[7], z[7], z[5]);
  if (is_cross) {
    mpz_mul(det, z[2], z[7]);
    mpz_mul(t, z[3], z[6]);
    mpz_sub(det, det, t);
  } else {
    mpz_mul(det, z[2], z[6]);
    mpz_mul(t, z[3], z[7]);
    mpz_add(det, det, t);
  }
  s = mpz_sgn(det);
  mpz_clear(t);
  mpz_clear(det);
  for (k = 0; k < 8; ++k) mpz_clear(z[k]);
  return s;
}

int tdv_oracle_orient2d(const double a[2], const double b[2],
                        const double c[2]) {
  /* det [b - a, c - a] = (b - a) x (c - a). */
  return difference_products(a, b, a, c, 1);
}

int tdv_oracle_dot_sign(const double a[2], const double b[2],
                        const double c[2], const double d[2]) {
  return difference_products(a, b, c, d, 0);
}

int tdv_oracle_cross_sign(const double a[2], const double b[2],
                          const double c[2], const double d[2]) {
  return difference_products(a, b, c, d, 1);
}

int tdv_oracle_incircle(const double a[2], const double b[2],
                        const double c[2], const double d[2]) {
  const double v[8] = {a[0], a[1], b[0], b[1], c[0], c[1], d[0], d[1]};
  mpz_t z[8], lift, minor, t, det;
  int s, k;
  for (k = 0; k < 8; ++k) mpz_init(z[k]);
  mpz_init(lift);
  mpz_init(minor);
  mpz_init(t);
  mpz_init(det);
  to_integers(8, v, z);
  for (k = 0; k < 6; ++k) mpz_sub(z[k], z[k], z[6 + k % 2]); /* p_k - d */
  /* Expansion along the lifted column: sum over k of
   * |p_k|^2 * cross(p_{k+1}, p_{k+2}), indices mod 3 (cyclic cofactors). */
  for (k = 0; k < 3; ++k) {
    const int i = 2 * k, j = 2 * ((k + 1) % 3), l = 2 * ((k + 2) % 3);
    mpz_mul(lift, z[i], z[i]);
    mpz_mul(t, z[i + 1], z[i + 1]);
    mpz_add(lift, lift, t);
    mpz_mul(minor, z[j], z[l + 1]);
    mpz_mul(t, z[j + 1], z[l]);
    mpz_sub(minor, minor, t);
    mpz_mul(lift, lift, minor);
    mpz_add(det, det, lift);
  }
  s = mpz_sgn(det);
  mpz_clear(det);
  mpz_clear(t);
  mpz_clear(minor);
  mpz_clear(lift);
  for (k = 0; k < 8; ++k) mpz_clear(z[k]);
  return s;
}

/* Nearest double to q, ties to even, with the subnormal spacing 2^-1074
 * below 2^-1022.  e is the weight of the last of 53 significant bits of
 * |q| (at least -1074), so m = floor(|q| / 2^e) has 53 bits (fewer in the
 * subnormal range) and |q| = (m + r / d) 2^e with 0 <= r < d:
 *     round up when r / d > 1/2, or r / d = 1/2 and m is odd.
 * Returns -1 when the result is infinite. */
static int round_nearest(const mpq_t q, double *out) {
  const int sgn = mpq_sgn(q);
  mpz_t n, d, m, r;
  long e;
  double v;
  if (sgn == 0) {
    *out = 0.0;
    return 0;
  }
  mpz_init(n);
  mpz_init(d);
  mpz_init(m);
  mpz_init(r);
  /* n / d lies in (2^(bn - bd - 1), 2^(bn - bd + 1)): m has 53 or 54 bits
   * with this e; one more step fixes 54. */
  e = (long)mpz_sizeinbase(mpq_numref(q), 2) - (long)mpz_sizeinbase(mpq_denref(q), 2) - 53;
  for (;;) {
    if (e < -1074) e = -1074;
    mpz_abs(n, mpq_numref(q));
    mpz_set(d, mpq_denref(q));
    if (e >= 0)
      mpz_mul_2exp(d, d, (mp_bitcnt_t)e);
    else
      mpz_mul_2exp(n, n, (mp_bitcnt_t)-e);
    mpz_tdiv_qr(m, r, n, d); /* |q| / 2^e = n / d = m + r / d */
    if (mpz_sizeinbase(m, 2) <= 53 || e == -1074) break;
    e++;
  }
  mpz_mul_2exp(r, r, 1);
  {
    const int cmp = mpz_cmp(r, d);
    if (cmp > 0 || (cmp == 0 && mpz_odd_p(m))) mpz_add_ui(m, m, 1);
  }
  /* m <= 2^53 converts exactly; the scaling is exact unless it overflows. */
  v = ldexp(mpz_get_d(m), (int)e);
  mpz_clear(n);
  mpz_clear(d);
  mpz_clear(m);
  mpz_clear(r);
  if (isinf(v)) return -1;
  *out = sgn < 0 ? -v : v;
  return 0;
}

/* The closed formula with a as origin, in rationals (b' = b - a,
 * c' = c - a, den = 2 cross(b', c')):
 *   x = a.x + (c'.y |b'|^2 - b'.y |c'|^2) / den,
 *   y = a.y + (b'.x |c'|^2 - c'.x |b'|^2) / den. */
int tdv_oracle_circumcenter(const double a[2], const double b[2],
                            const double c[2], double out[2]) {
  mpq_t u[2], v[2], den, b2, c2, t, x[2];
  double r[2];
  int k, status = 0;
  init2(u);
  init2(v);
  init2(x);
  mpq_init(den);
  mpq_init(b2);
  mpq_init(c2);
  mpq_init(t);
  diff(u, b, a);
  diff(v, c, a);
  cross(den, u, v);
  if (mpq_sgn(den) == 0) status = -1;
  if (status == 0) {
    mpq_add(den, den, den);
    norm2(b2, u);
    norm2(c2, v);
    mpq_mul(x[0], v[1], b2);
    mpq_mul(t, u[1], c2);
    mpq_sub(x[0], x[0], t);
    mpq_mul(x[1], u[0], c2);
    mpq_mul(t, v[0], b2);
    mpq_sub(x[1], x[1], t);
    for (k = 0; k < 2 && status == 0; ++k) {
      mpq_div(x[k], x[k], den);
      mpq_set_d(t, a[k]);
      mpq_add(x[k], x[k], t);
      status = round_nearest(x[k], &r[k]);
    }
  }
  if (status == 0) {
    out[0] = r[0];
    out[1] = r[1];
  }
  mpq_clear(t);
  mpq_clear(c2);
  mpq_clear(b2);
  mpq_clear(den);
  clear2(x);
  clear2(v);
  clear2(u);
  return status;
}
