/*
 * construct.cpp -- circumcentres: the closed formula in double, or exact
 * (CGAL Epeck) and rounded once to the nearest double.
 *
 * Why not CGAL::to_double of the lazy coordinate: that returns the midpoint
 * of the lazy interval (about 1e-5 relative when the interval is loose), and
 * even on the exact rational mpq_get_d truncates toward zero.  We force the
 * exact value and round it ourselves, to nearest with ties to even, so the
 * result is the correctly rounded centre whatever the rational type is.
 */
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>

#include "guard.hpp"

namespace {

using EK = CGAL::Exact_predicates_exact_constructions_kernel;

bool finite2(const double p[2]) {
  return std::isfinite(p[0]) && std::isfinite(p[1]);
}

bool even_significand(double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return (bits & 1u) == 0;
}

/* Round the exact rational v to the nearest double, ties to even.  Returns
 * false when v rounds to +-infinity, i.e. |v| >= DBL_MAX + ulp(DBL_MAX)/2.
 *
 *   lo ---------- mid ---------- hi      adjacent doubles, lo <= v <= hi
 *        v < mid -> lo,  v > mid -> hi,  v == mid -> the even one
 */
template <class ET>
bool round_nearest(const ET &v, double *out) {
  const ET big = ET(DBL_MAX) + ET(std::ldexp(1.0, 970)); /* DBL_MAX + ulp/2 */
  if (v >= big || v <= -big) return false;
  if (v >= ET(DBL_MAX) || v <= ET(-DBL_MAX)) {
    *out = v > 0 ? DBL_MAX : -DBL_MAX;
    return true;
  }
  /* A bracket from CGAL's interval, clamped to the finite range (valid: v is
   * strictly inside it now), then narrowed by bisection to adjacent doubles
   * in case the interval is wider than one ulp; at most ~64 halvings. */
  std::pair<double, double> iv = CGAL::to_interval(v);
  double lo = std::fmax(iv.first, -DBL_MAX), hi = std::fmin(iv.second, DBL_MAX);
  while (lo < hi && std::nextafter(lo, hi) != hi) {
    const double m = lo / 2 + hi / 2;
    if (m <= lo || m >= hi) break;
    if (ET(m) <= v) lo = m; else hi = m;
  }
  if (ET(lo) == v || lo == hi) { *out = lo; return true; }
  if (ET(hi) == v) { *out = hi; return true; }
  const ET mid = (ET(lo) + ET(hi)) / 2;
  if (v < mid) *out = lo;
  else if (v > mid) *out = hi;
  else *out = even_significand(lo) ? lo : hi;
  return true;
}

/* The closed formula with a as origin:
 *   u = (|b'|^2 perp(c') - |c'|^2 perp(b')) / (2 cross(b', c')),
 *   b' = b - a, c' = c - a,  centre = a + u. */
tdvcg_status centre_double(const double a[2], const double b[2],
                           const double c[2], double out[2],
                           tdvcg_error *err) {
  const double bx = b[0] - a[0], by = b[1] - a[1];
  const double cx = c[0] - a[0], cy = c[1] - a[1];
  const double den = 2.0 * (bx * cy - by * cx);
  if (den == 0.0)
    return tdvcg_fail(err, TDVCG_EDEGENERATE,
                      "circumcenter: cross product is 0 in double "
                      "(collinear or underflow)");
  const double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
  const double x = a[0] + (cy * b2 - by * c2) / den;
  const double y = a[1] + (bx * c2 - cx * b2) / den;
  if (!std::isfinite(x) || !std::isfinite(y))
    return tdvcg_fail(err, TDVCG_EDEGENERATE,
                      "circumcenter: centre not finite in double (%g, %g)", x,
                      y);
  out[0] = x;
  out[1] = y;
  return TDVCG_OK;
}

tdvcg_status centre_exact(const double a[2], const double b[2],
                          const double c[2], double out[2], tdvcg_error *err) {
  const EK::Point_2 pa(a[0], a[1]), pb(b[0], b[1]), pc(c[0], c[1]);
  if (CGAL::collinear(pa, pb, pc))
    return tdvcg_fail(err, TDVCG_EDEGENERATE,
                      "circumcenter: points exactly collinear");
  const EK::Point_2 cc = CGAL::circumcenter(pa, pb, pc);
  double x, y;
  if (!round_nearest(CGAL::exact(cc.x()), &x) ||
      !round_nearest(CGAL::exact(cc.y()), &y))
    return tdvcg_fail(err, TDVCG_EDEGENERATE,
                      "circumcenter: exact centre overflows double");
  out[0] = x;
  out[1] = y;
  return TDVCG_OK;
}

}  // namespace

tdvcg_status tdvcg_circumcenter(const double a[2], const double b[2],
                                const double c[2], int exact, double out[2],
                                tdvcg_error *err) noexcept {
  if (!a || !b || !c || !out)
    return tdvcg_fail(err, TDVCG_EINVAL, "circumcenter: NULL argument");
  if (!finite2(a) || !finite2(b) || !finite2(c))
    return tdvcg_fail(err, TDVCG_EINVAL, "circumcenter: non-finite input");
  return tdvcg_guarded(err, [&]() {
    return exact ? centre_exact(a, b, c, out, err)
                 : centre_double(a, b, c, out, err);
  });
}
