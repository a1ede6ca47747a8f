/*
 * predicates.cpp -- orientation and in-circle signs: exact (a semi-static
 * double filter, filter.hpp, in front of CGAL's exact Epick predicates) and
 * plain double (Shewchuk's orient2dfast and incirclefast, NOT robust; kept
 * to measure what exactness buys, DESIGN §2).
 *
 * The exact path: the filter evaluates the same determinant as the naive
 * function plus an error bound, a handful of extra operations; only when it
 * abstains (near-degenerate input, or magnitudes near the ends of the double
 * range) does CGAL decide, in a separate non-inlined function so that the
 * common path stays a leaf.
 *
 * Sign conventions.  CGAL's orientation() returns LEFT_TURN (= +1) when c is
 * left of a->b, our +1.  CGAL's side_of_oriented_circle(a, b, c, d) returns
 * ON_POSITIVE_SIDE (= +1) when d lies left of the oriented circle a->b->c,
 * i.e. inside it when a, b, c are counter-clockwise: again our +1, and for
 * clockwise a, b, c it is the sign of the same determinant as the naive one.
 * So both CGAL enums map to int unchanged.
 *
 * The dot and cross signs of two differences, (b - a) . (d - c) and
 * (b - a) x (d - c), are no kernel predicate (the difference vectors would
 * be rounded constructions in Epick), so their exact fallback evaluates the
 * expression in CGAL::Mpzf, the exact floating-point type behind Epick's
 * own fallback: every double converts exactly and +, -, * are exact.
 */
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mpzf.h>

#include "filter.hpp"
#include "guard.hpp"

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P = K::Point_2;

/* Sign of a double; NaN (from inf - inf after overflow) counts as 0. */
int sign_of(double v) { return (v > 0.0) - (v < 0.0); }

/* Run an exact predicate; the filter's exact fallback allocates (GMP), and
 * an allocation failure there is the only way it can throw.  A predicate
 * cannot report an error, so it then answers 0: "collinear" / "co-circular",
 * the answer under which the core neither flips an edge nor accepts a
 * triangle as proper, so a failed decision never changes the topology. */
template <class F>
int guarded_sign(F &&body) noexcept {
  int s = 0;
  tdvcg_guarded(nullptr, [&]() {
    s = body();
    return TDVCG_OK;
  });
  return s;
}

#if defined(__GNUC__)
#define TDVCG_NOINLINE __attribute__((noinline))
#else
#define TDVCG_NOINLINE
#endif

TDVCG_NOINLINE int orient2d_exact(const double a[2], const double b[2],
                                  const double c[2]) noexcept {
  return guarded_sign([&]() {
    return static_cast<int>(
        CGAL::orientation(P(a[0], a[1]), P(b[0], b[1]), P(c[0], c[1])));
  });
}

TDVCG_NOINLINE int incircle_exact(const double a[2], const double b[2],
                                  const double c[2],
                                  const double d[2]) noexcept {
  return guarded_sign([&]() {
    return static_cast<int>(CGAL::side_of_oriented_circle(
        P(a[0], a[1]), P(b[0], b[1]), P(c[0], c[1]), P(d[0], d[1])));
  });
}

/* Exact sign of u v + s w z for the differences u = b - a, ... in Mpzf;
 * dot: (ux vx) + (uy vy), cross: (ux vy) - (uy vx). */
TDVCG_NOINLINE int difference_products_exact(const double a[2], const double b[2],
                                             const double c[2], const double d[2],
                                             bool is_cross) noexcept {
  return guarded_sign([&]() {
    using CGAL::Mpzf;
    const Mpzf ux = Mpzf(b[0]) - Mpzf(a[0]), uy = Mpzf(b[1]) - Mpzf(a[1]);
    const Mpzf vx = Mpzf(d[0]) - Mpzf(c[0]), vy = Mpzf(d[1]) - Mpzf(c[1]);
    const Mpzf v = is_cross ? ux * vy - uy * vx : ux * vx + uy * vy;
    return static_cast<int>(CGAL::sign(v));
  });
}

}  // namespace

int tdvcg_dot_sign(const double a[2], const double b[2], const double c[2],
                   const double d[2]) noexcept {
  const int s = tdvcg_filter::dot(a, b, c, d);
  return s != 0 ? s : difference_products_exact(a, b, c, d, false);
}

int tdvcg_cross_sign(const double a[2], const double b[2], const double c[2],
                     const double d[2]) noexcept {
  const int s = tdvcg_filter::cross(a, b, c, d);
  return s != 0 ? s : difference_products_exact(a, b, c, d, true);
}

int tdvcg_orient2d(const double a[2], const double b[2],
                   const double c[2]) noexcept {
  const int s = tdvcg_filter::orient2d(a, b, c);
  return s != 0 ? s : orient2d_exact(a, b, c);
}

int tdvcg_incircle(const double a[2], const double b[2], const double c[2],
                   const double d[2]) noexcept {
  const int s = tdvcg_filter::incircle(a, b, c, d);
  return s != 0 ? s : incircle_exact(a, b, c, d);
}

/* CGAL's Epick predicates alone (its own static and interval filters, no
 * filter.hpp in front): what the filter is measured against. */
int tdvcg_orient2d_cgal(const double a[2], const double b[2],
                        const double c[2]) noexcept {
  return orient2d_exact(a, b, c);
}

int tdvcg_incircle_cgal(const double a[2], const double b[2], const double c[2],
                        const double d[2]) noexcept {
  return incircle_exact(a, b, c, d);
}

/* Shewchuk's orient2dfast: c as origin, one 2x2 determinant. */
int tdvcg_orient2d_naive(const double a[2], const double b[2],
                         const double c[2]) noexcept {
  const double acx = a[0] - c[0], bcx = b[0] - c[0];
  const double acy = a[1] - c[1], bcy = b[1] - c[1];
  return sign_of(acx * bcy - acy * bcx);
}

/* Shewchuk's incirclefast: d as origin, the 3x3 lifted determinant
 *   | adx ady adx^2+ady^2 |
 *   | bdx bdy bdx^2+bdy^2 |
 *   | cdx cdy cdx^2+cdy^2 |
 * expanded along the lifted column. */
int tdvcg_incircle_naive(const double a[2], const double b[2],
                         const double c[2], const double d[2]) noexcept {
  const double adx = a[0] - d[0], ady = a[1] - d[1];
  const double bdx = b[0] - d[0], bdy = b[1] - d[1];
  const double cdx = c[0] - d[0], cdy = c[1] - d[1];
  const double abdet = adx * bdy - bdx * ady;
  const double bcdet = bdx * cdy - cdx * bdy;
  const double cadet = cdx * ady - adx * cdy;
  const double alift = adx * adx + ady * ady;
  const double blift = bdx * bdx + bdy * bdy;
  const double clift = cdx * cdx + cdy * cdy;
  return sign_of(alift * bcdet + blift * cadet + clift * abdet);
}
