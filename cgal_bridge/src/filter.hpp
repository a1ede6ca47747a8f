/*
 * filter.hpp -- semi-static floating-point filters for orient2d, incircle
 * and the dot and cross signs of two differences: the double evaluation of
 * the determinant together with an a-priori bound on its rounding error,
 * derived below.  When |det| exceeds the bound the
 * double sign is the exact sign; otherwise the filter abstains and
 * predicates.cpp asks CGAL's exact predicate.  Internal to the bridge (tests
 * include it to count abstentions); not installed.
 *
 * Arithmetic assumed: IEEE 754 binary64, round to nearest, every operation
 * rounded once to double (FLT_EVAL_METHOD == 0, and -ffp-contract=off, set
 * project-wide: a fused multiply-add would change the error terms), gradual
 * underflow.  Nobody changes the rounding mode (STYLE §6 rule 5).
 *
 * ERROR MODEL.  u = 2^-53 (unit roundoff), lambda = 2^-1075 (half the least
 * subnormal).  Each rounded operation gives fl(x op y) = (x op y)(1 + delta)
 * + eta with |delta| <= u and |eta| <= lambda; eta != 0 only for a product
 * whose result is below 2^-1022 (a sum or difference of doubles that lands
 * in the subnormal range is exact); none of this holds after an overflow.
 *   (R) a product of n factors (1 + delta_i) lies in [(1-u)^n, (1+u)^n], so
 *       it differs from 1 by at most g(n) = (1+u)^n - 1;
 *   (S) fl(S) has the sign of S and |S| >= |fl(S)| / (1 + u); so if the
 *       exact D satisfies |S - D| < |fl(S)| / (1 + u), then sign D = sign fl(S);
 *   (M) rounding is monotone and odd, so |fl(p - q)| <= fl(|p| + |q|), and a
 *       computed value is at most the computed value of its permanent.
 * Expand det as the sum of monomials m_j in the EXACT coordinate differences
 * (translation is exact in real arithmetic, so sum m_j = D, the true
 * determinant).  Its computed value before the last rounding is
 * S = sum m_j prod_j (1 + delta) + (underflow terms E_uf), hence by (R)
 *   |S - D| <= g(n) P + E_uf,   P = sum |m_j|,
 * n the largest number of roundings on one monomial, the last rounding
 * excepted: that one is absorbed by (S).  The computed bound perm >= P
 * (terms all non-negative, at most k roundings on each) satisfies
 * perm >= (1-u)^k P - E_uf, and bound = fl(C perm) >= (1-u) C perm when
 * C perm does not underflow.  So the filter's sign is exact when
 *   C >= (1+u) [g(n) (1-u)^-k (1 + e) + e] / (1-u)  and  E_uf <= e perm. (*)
 *
 * UNDERFLOW AND OVERFLOW are handled by abstaining.  Underflow: see each
 * function.  Overflow: an infinite intermediate makes the permanent of its
 * term infinite or NaN (inf * 0), and by (M) every computed value is at
 * most its permanent.  The filter decides only when perm passes a lower
 * threshold (false for NaN) and |det| > bound = C perm (false for bound =
 * inf or NaN and for a NaN det), so it abstains after any overflow inside a
 * term.
 * (Should only the last sum round to +-inf, |S| > DBL_MAX exceeds the bound
 * by a factor 10^14 and the sign of inf is still the sign of D.)
 */
#ifndef TDVCG_FILTER_HPP
#define TDVCG_FILTER_HPP

#include <cfloat>
#include <cmath>
#include <limits>

#if !defined(FLT_EVAL_METHOD) || FLT_EVAL_METHOD != 0
#error "filter.hpp: the error bounds need every double operation rounded once"
#endif
static_assert(std::numeric_limits<double>::is_iec559 && DBL_MANT_DIG == 53,
              "filter.hpp: the error bounds are for IEEE 754 binary64");

namespace tdvcg_filter {

/* Unit roundoff of binary64, round to nearest. */
constexpr double kU = 0x1p-53;

/* orient2d, c as origin: det = acx bcy - acy bcx, acx = fl(ax - cx), ...
 * Monomial (ax-cx)(by-cy): 2 differences + 1 product, n = 3;
 * perm = fl(|acx bcy| + |acy bcx|), k = 4.  The only eta are those of the
 * two products, E_uf <= 2 lambda, so perm >= kOrientPermMin = 2^-900 gives
 * e = 2^-174 (and keeps C perm >= 2^-952 normal).  (*) asks
 * C >= 3u + 21.000000000000007 u^2 (evaluated in exact rationals, with
 * e = 2^-172 >= either predicate's e), so C = (3 + 32u) u.  Exactly
 * representable: 3 + 2^-48 fits 53 bits. */
constexpr double kOrientC = (3.0 + 32.0 * kU) * kU;
constexpr double kOrientPermMin = 0x1p-900;

/* incircle, d as origin: det = (alift bc + blift ca) + clift ab with
 * alift = fl(fl(adx^2) + fl(ady^2)), bc = fl(fl(bdx cdy) - fl(cdx bdy)).
 * Monomial adx^2 bdx cdy: adx twice, the square, the lift sum (4); bdx, cdy,
 * the product, the minor (4); the product with the lift (1); the first sum
 * (1): n = 10 (monomials of the c term: 9).
 * The bound is perm = L M, L = (alift + blift) + clift, M = (ma + mb) + mc,
 * ma = |bdx cdy| + |cdx bdy| (the permanent of minor bc), ...; L M >= P
 * because P = sum lift_i m_i is three of its nine products.  Roundings:
 * lift 4 + 2 sums, minor permanent 4 + 2 sums, the product: k = 13.
 * Underflow: an eta inside a lift is multiplied by a minor (<= M), one
 * inside a minor by a lift (<= L), those of the three outer products stand
 * alone: E_uf <= 3 lambda (L + M) + 4 lambda.  Abstaining unless
 * L, M >= kIncircleFactorMin = 2^-440 gives L M >= 2^-880 (C L M normal) and
 * E_uf <= 3 lambda (1/M + 1/L) L M + 4 lambda <= 2^-190 L M, so e = 2^-190.
 * (*) asks C >= 10u + 195.00000000000023 u^2 (exact rationals, e =
 * 2^-172), so C = (10 + 256u) u; exact: 10 + 2^-45 fits 53 bits.  L M
 * counts all nine products lift_i m_j where P counts three, so it
 * overestimates P about threefold; the filter still decides all but a
 * vanishing fraction of random inputs (a test asks for more than 99%), and
 * L M saves three products and two sums over Shewchuk's tighter permanent. */
constexpr double kIncircleC = (10.0 + 256.0 * kU) * kU;
constexpr double kIncircleFactorMin = 0x1p-440;

/** Sign of u v - w z, where left = fl(u v), right = fl(w z) and each of
 *  u, v, w, z is one rounded difference of input coordinates (a negation,
 *  being exact, may stand in front of a product): the error model of
 *  orient2d above (n = 3, k = 4), whose constants it uses.  0 when the
 *  filter abstains. */
inline int product_difference(double left, double right) noexcept {
  const double det = left - right;
  const double perm = std::fabs(left) + std::fabs(right);
  const double bound = kOrientC * perm;
  if (perm >= kOrientPermMin && std::fabs(det) > bound) return det > 0 ? 1 : -1;
  return 0;
}

/** Sign of the orientation of (a, b, c) (+1 counter-clockwise, -1
 *  clockwise) when the double evaluation certifies it; 0 when the filter
 *  abstains (near-collinear, collinear, underflow, overflow).  Never returns
 *  a wrong sign for finite input.  A collinear triple always gets 0 here;
 *  only the exact predicate says "collinear".  About 12 flops. */
inline int orient2d(const double a[2], const double b[2],
                    const double c[2]) noexcept {
  const double acx = a[0] - c[0], bcx = b[0] - c[0];
  const double acy = a[1] - c[1], bcy = b[1] - c[1];
  return product_difference(acx * bcy, acy * bcx);
}

/** Sign of (b - a) . (d - c) when certified, else 0 (the monomials
 *  (bx - ax)(dx - cx) are those of orient2d: two differences, a product). */
inline int dot(const double a[2], const double b[2], const double c[2],
               const double d[2]) noexcept {
  const double ux = b[0] - a[0], uy = b[1] - a[1];
  const double vx = d[0] - c[0], vy = d[1] - c[1];
  return product_difference(ux * vx, -(uy * vy));
}

/** Sign of (b - a) x (d - c) = ux vy - uy vx when certified, else 0. */
inline int cross(const double a[2], const double b[2], const double c[2],
                 const double d[2]) noexcept {
  const double ux = b[0] - a[0], uy = b[1] - a[1];
  const double vx = d[0] - c[0], vy = d[1] - c[1];
  return product_difference(ux * vy, uy * vx);
}

/** Sign of the in-circle determinant of d against (a, b, c) (+1 inside for
 *  counter-clockwise a, b, c) when the double evaluation certifies it; 0
 *  when the filter abstains (near-co-circular, co-circular, underflow,
 *  overflow).  Never returns a wrong sign for finite input.  About 45
 *  flops. */
inline int incircle(const double a[2], const double b[2], const double c[2],
                    const double d[2]) noexcept {
  const double adx = a[0] - d[0], ady = a[1] - d[1];
  const double bdx = b[0] - d[0], bdy = b[1] - d[1];
  const double cdx = c[0] - d[0], cdy = c[1] - d[1];
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  const double alift = adx * adx + ady * ady;
  const double blift = bdx * bdx + bdy * bdy;
  const double clift = cdx * cdx + cdy * cdy;
  const double det = (alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy)) +
                     clift * (adxbdy - bdxady);
  const double lifts = (alift + blift) + clift;
  const double minors = ((std::fabs(bdxcdy) + std::fabs(cdxbdy)) +
                         (std::fabs(cdxady) + std::fabs(adxcdy))) +
                        (std::fabs(adxbdy) + std::fabs(bdxady));
  const double bound = kIncircleC * (lifts * minors);
  /* One comparison for both factors.  lifts is never NaN (squares and sums,
   * at worst inf); a NaN minors (inf * 0 after an overflowed difference)
   * fails "lifts < minors", so smaller = NaN and the filter abstains. */
  const double smaller = lifts < minors ? lifts : minors;
  if (smaller >= kIncircleFactorMin && std::fabs(det) > bound)
    return det > 0 ? 1 : -1;
  return 0;
}

}  // namespace tdvcg_filter

#endif /* TDVCG_FILTER_HPP */
