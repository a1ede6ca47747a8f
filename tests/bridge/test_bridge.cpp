// Bridge predicates and constructions (tdvcg.h): exact signs against known
// values and the GMP oracle, co-circular lattices, near-degenerate and
// scaled inputs, documented plain-double failures, circumcentres rounded
// once, the exception guard, and every status of these functions.
#include <catch2/catch.hpp>

#include <gmpxx.h>

#include <cfloat>
#include <cmath>
#include <cstring>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include <gsl/gsl_rng.h>

#include "oracle_gmp.h"
#include "tdvcg/tdvcg.h"
#include "../../cgal_bridge/src/guard.hpp"
#include "owners.h"

namespace {

struct Pt {
  double p[2];
};

Pt pt(double x, double y) { return Pt{{x, y}}; }

Pt scaled(Pt q, int e) {
  return pt(std::ldexp(q.p[0], e), std::ldexp(q.p[1], e));
}

// Exact circumcentre in rationals, the same closed formula as the double one:
//   u = (|b'|^2 perp(c') - |c'|^2 perp(b')) / (2 cross(b', c')), b' = b - a.
void exact_centre(const double a[2], const double b[2], const double c[2],
                  mpq_class out[2]) {
  const mpq_class bx = mpq_class(b[0]) - a[0], by = mpq_class(b[1]) - a[1];
  const mpq_class cx = mpq_class(c[0]) - a[0], cy = mpq_class(c[1]) - a[1];
  const mpq_class den = 2 * (bx * cy - by * cx);
  const mpq_class b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
  out[0] = mpq_class(a[0]) + (cy * b2 - by * c2) / den;
  out[1] = mpq_class(a[1]) + (bx * c2 - cx * b2) / den;
}

// r is a nearest double to q: no neighbour of r is strictly closer.
bool is_nearest(double r, const mpq_class &q) {
  const mpq_class d = abs(q - r);
  return d <= abs(q - std::nextafter(r, -INFINITY)) &&
         d <= abs(q - std::nextafter(r, INFINITY));
}

// Distance from r to the correctly rounded value in units of ulp(r).
double ulps_between(double r, double s) {
  return std::fabs(r - s) / (std::nextafter(std::fabs(s), INFINITY) - std::fabs(s));
}

// The 12 integer points on the circle x^2 + y^2 = 25.
std::vector<Pt> circle5() {
  return {pt(5, 0),  pt(4, 3),   pt(3, 4),   pt(0, 5),  pt(-3, 4), pt(-4, 3),
          pt(-5, 0), pt(-4, -3), pt(-3, -4), pt(0, -5), pt(3, -4), pt(4, -3)};
}

struct Orient {
  Pt a, b, c;
  int sign;
};

struct Incircle {
  Pt a, b, c, d;
  int sign;
};

// The sign of (b - a) x (c - a), worked out by hand in each comment.
const Orient kOrient[] = {
    {pt(0, 0), pt(1, 0), pt(0, 1), +1},      // 1*1 - 0*0 = 1
    {pt(0, 0), pt(0, 1), pt(1, 0), -1},      // 0*0 - 1*1 = -1
    {pt(0, 0), pt(1, 1), pt(2, 2), 0},       // 1*2 - 1*2 = 0
    {pt(-3, 7), pt(3, 9), pt(9, 11), 0},     // (6,2) x (12,4) = 24 - 24 = 0
    {pt(-3, 7), pt(3, 9), pt(9, 12), +1},    // (6,2) x (12,5) = 30 - 24 = 6
    {pt(5, 5), pt(-5, 4), pt(-100, 0), -1},  // (-10,-1) x (-105,-5) = 50 - 105
    {pt(9, 1), pt(10, 9), pt(1, 3), +1},     // (1,8) x (-8,2) = 2 + 64 = 66
};

// In-circle cases, a b c counter-clockwise unless said; sign by hand.
const Incircle kIncircle[] = {
    // Unit circle through (1,0), (0,1), (-1,0); d = origin: every lift is 1,
    // so det = sum of the three crosses = 2 area(abc) = 2 > 0: inside.
    {pt(1, 0), pt(0, 1), pt(-1, 0), pt(0, 0), +1},
    // d = (0,-1) lies on x^2 + y^2 = 1.
    {pt(1, 0), pt(0, 1), pt(-1, 0), pt(0, -1), 0},
    // d = (2,0): |d| = 2 > 1, outside.
    {pt(1, 0), pt(0, 1), pt(-1, 0), pt(2, 0), -1},
    // The same three points clockwise: the raw determinant flips sign.
    {pt(-1, 0), pt(0, 1), pt(1, 0), pt(0, 0), -1},
    // Circle through (0,0), (4,0), (0,2): centre (2,1), r^2 = 5.
    // (3,2): (1)^2 + (1)^2 = 2 < 5 inside; (4,2): 4 + 1 = 5 on; (5,1): 9 > 5.
    {pt(0, 0), pt(4, 0), pt(0, 2), pt(3, 2), +1},
    {pt(0, 0), pt(4, 0), pt(0, 2), pt(4, 2), 0},
    {pt(0, 0), pt(4, 0), pt(0, 2), pt(5, 1), -1},
};

}  // namespace

TEST_CASE("orient2d: integer coordinates with hand-computed signs", "[bridge]") {
  for (const Orient &k : kOrient) {
    CHECK(tdvcg_orient2d(k.a.p, k.b.p, k.c.p) == k.sign);
    CHECK(tdvcg_orient2d_naive(k.a.p, k.b.p, k.c.p) == k.sign);
    CHECK(tdv_oracle_orient2d(k.a.p, k.b.p, k.c.p) == k.sign);
    // A cyclic rotation keeps the sign, a swap flips it.
    CHECK(tdvcg_orient2d(k.b.p, k.c.p, k.a.p) == k.sign);
    CHECK(tdvcg_orient2d(k.b.p, k.a.p, k.c.p) == -k.sign);
  }
}

TEST_CASE("incircle: integer coordinates with hand-computed signs", "[bridge]") {
  for (const Incircle &k : kIncircle) {
    CHECK(tdvcg_incircle(k.a.p, k.b.p, k.c.p, k.d.p) == k.sign);
    CHECK(tdvcg_incircle_naive(k.a.p, k.b.p, k.c.p, k.d.p) == k.sign);
    CHECK(tdv_oracle_incircle(k.a.p, k.b.p, k.c.p, k.d.p) == k.sign);
    // A cyclic rotation of a, b, c keeps the orientation and the sign.
    CHECK(tdvcg_incircle(k.c.p, k.a.p, k.b.p, k.d.p) == k.sign);
  }
}

TEST_CASE("incircle: co-circular lattices give exactly 0", "[bridge]") {
  SECTION("corners of lattice rectangles, any three against the fourth") {
    // A rectangle is inscribed in the circle on its diagonal.  Offsets by
    // 10^6 + 1/2 keep every coordinate exact.
    for (int w = 1; w <= 7; ++w)
      for (int h = 1; h <= 7; ++h) {
        const double x0 = 1e6 + 0.5, y0 = -1e6 + 0.5;
        const Pt q[4] = {pt(x0, y0), pt(x0 + w, y0), pt(x0 + w, y0 + h),
                         pt(x0, y0 + h)};
        for (int skip = 0; skip < 4; ++skip) {
          const Pt *r[3];
          int n = 0;
          for (int i = 0; i < 4; ++i)
            if (i != skip) r[n++] = &q[i];
          CHECK(tdvcg_incircle(r[0]->p, r[1]->p, r[2]->p, q[skip].p) == 0);
          CHECK(tdv_oracle_incircle(r[0]->p, r[1]->p, r[2]->p, q[skip].p) == 0);
        }
      }
  }
  SECTION("the 12 integer points on x^2 + y^2 = 25, all triples and a fourth") {
    const std::vector<Pt> c = circle5();
    const size_t n = c.size();
    int count = 0;
    for (size_t i = 0; i < n; ++i)
      for (size_t j = i + 1; j < n; ++j)
        for (size_t k = j + 1; k < n; ++k)
          for (size_t l = 0; l < n; ++l) {
            if (l == i || l == j || l == k) continue;
            count += tdvcg_incircle(c[i].p, c[j].p, c[k].p, c[l].p) == 0;
            count += tdv_oracle_incircle(c[i].p, c[j].p, c[k].p, c[l].p) == 0;
          }
    CHECK(count == 2 * 220 * 9);  // C(12,3) triples, 9 other points, 2 predicates
    // One step off the circle: (5,1) has 26 > 25, outside of CCW (5,0),(0,5),(-5,0).
    CHECK(tdvcg_incircle(c[0].p, c[3].p, c[6].p, pt(5, 1).p) == -1);
    CHECK(tdvcg_incircle(c[0].p, c[3].p, c[6].p, pt(4, 2).p) == +1);  // 20 < 25
  }
}

TEST_CASE("near-collinear points perturbed at 2^-50", "[bridge]") {
  const double eps = std::ldexp(1.0, -50);
  for (int k = -8; k <= 8; ++k) {
    // (0,0), (1,1), (2, 2 + k eps): cross = 1 (2 + k eps) - 1 * 2 = k eps,
    // exact in double, so the sign is sign(k).
    const int want = (k > 0) - (k < 0);
    const Pt a = pt(0, 0), b = pt(1, 1), c = pt(2, 2 + k * eps);
    CHECK(tdvcg_orient2d(a.p, b.p, c.p) == want);
    // Shifted by 1/2 and stretched: the shift makes the sign depend on bits
    // the naive evaluation rounds away; the oracle decides.
    for (int l = -8; l <= 8; ++l) {
      const Pt p = pt(0.5 + k * eps, 0.5 + l * eps), q = pt(12, 12), r = pt(24, 24);
      CHECK(tdvcg_orient2d(p.p, q.p, r.p) == tdv_oracle_orient2d(p.p, q.p, r.p));
      const Pt d = pt(0.5 + l * eps, 0.5 - k * eps);
      const Pt e = pt(12, 0.5), f = pt(0.5, 12);
      CHECK(tdvcg_incircle(p.p, e.p, f.p, d.p) ==
            tdv_oracle_incircle(p.p, e.p, f.p, d.p));
    }
  }
}

TEST_CASE("documented inputs on which the plain-double signs are wrong", "[bridge]") {
  SECTION("in-circle: d a few ulps from the circle through a, b, c") {
    // a = (1/2, 1/2 + 2^-53), b = (12, 1/2), c = (1/2, 12) counter-clockwise;
    // d = (1/2 + 5*2^-53, 1/2 - 8*2^-54), a few ulps from a along the tangent.
    // The exact determinant (GMP) is negative: d is outside.  incirclefast
    // rounds the lifted terms (~10^2 * 10^1 * 10^-15) and gets +1.
    const double a[2] = {0x1p-1, 0x1.0000000000001p-1};
    const double b[2] = {12.0, 0.5};
    const double c[2] = {0.5, 12.0};
    const double d[2] = {0x1.0000000000005p-1, 0x1.ffffffffffff8p-2};
    REQUIRE(tdv_oracle_orient2d(a, b, c) == 1);
    CHECK(tdv_oracle_incircle(a, b, c, d) == -1);
    CHECK(tdvcg_incircle(a, b, c, d) == -1);
    CHECK(tdvcg_incircle_naive(a, b, c, d) == +1);
  }
  SECTION("orientation: a 2^-53 off the line y = x") {
    // a = (1/2 + 2^-53, 1/2) is right of the line through (12,12), (24,24),
    // so a, b, c turn clockwise.  orient2dfast computes
    // (a - c) x (b - c) with a - c = -23.5 + 2^-53 rounded to -23.5: 0.
    const double a[2] = {0x1.0000000000001p-1, 0x1p-1};
    const double b[2] = {12.0, 12.0}, c[2] = {24.0, 24.0};
    CHECK(tdv_oracle_orient2d(a, b, c) == -1);
    CHECK(tdvcg_orient2d(a, b, c) == -1);
    CHECK(tdvcg_orient2d_naive(a, b, c) == 0);
  }
}

TEST_CASE("exact signs survive scaling by 2^250, 2^-250, 2^-400, 2^-600", "[bridge]") {
  // Scaling by a power of two maps the exact determinant D to 2^(2e) D
  // (orientation) or 2^(4e) D (in-circle): the sign cannot change.
  const int exps[] = {250, -250, -400, -600};
  for (int e : exps) {
    for (const Orient &k : kOrient) {
      const Pt a = scaled(k.a, e), b = scaled(k.b, e), c = scaled(k.c, e);
      CHECK(tdvcg_orient2d(a.p, b.p, c.p) == k.sign);
      CHECK(tdv_oracle_orient2d(a.p, b.p, c.p) == k.sign);
    }
    for (const Incircle &k : kIncircle) {
      const Pt a = scaled(k.a, e), b = scaled(k.b, e), c = scaled(k.c, e),
               d = scaled(k.d, e);
      CHECK(tdvcg_incircle(a.p, b.p, c.p, d.p) == k.sign);
      CHECK(tdv_oracle_incircle(a.p, b.p, c.p, d.p) == k.sign);
    }
  }
  // Where the plain-double products leave the double range:
  const Incircle &in = kIncircle[0];  // +1: origin inside the unit circle
  // 2^-400: each lifted term is ~2^-1600, below the smallest subnormal
  // 2^-1074, so every product is 0 and incirclefast answers 0.
  {
    const Pt a = scaled(in.a, -400), b = scaled(in.b, -400),
             c = scaled(in.c, -400), d = scaled(in.d, -400);
    CHECK(tdvcg_incircle_naive(a.p, b.p, c.p, d.p) == 0);
  }
  // 2^-600 for orientation: products ~2^-1200 underflow to 0 as well.
  {
    const Orient &o = kOrient[0];
    const Pt a = scaled(o.a, -600), b = scaled(o.b, -600), c = scaled(o.c, -600);
    CHECK(tdvcg_orient2d_naive(a.p, b.p, c.p) == 0);
  }
  // 2^250 with coordinates ~10^2: circle through (100,0), (0,100), (-100,0)
  // (centre 0, radius 100), d = (0,-50) inside.  With d as origin,
  // alift * bcdet = 12500 * 15000 * 2^1000 overflows to +inf and
  // blift * cadet = 22500 * (-10000) * 2^1000 to -inf; their sum is NaN,
  // which compares neither > 0 nor < 0, and incirclefast answers 0.
  {
    const Pt a = scaled(pt(100, 0), 250), b = scaled(pt(0, 100), 250),
             c = scaled(pt(-100, 0), 250), d = scaled(pt(0, -50), 250);
    CHECK(tdvcg_incircle(a.p, b.p, c.p, d.p) == 1);
    CHECK(tdv_oracle_incircle(a.p, b.p, c.p, d.p) == 1);
    CHECK(tdvcg_incircle_naive(a.p, b.p, c.p, d.p) == 0);
  }
}

TEST_CASE("exact signs agree with the GMP oracle on seeded random near-degenerate input",
          "[bridge]") {
  // Points snapped to a coarse grid plus a few-ulp jitter: many exact zeros
  // and near-zeros, where the filter must fall back to exact arithmetic.
  tdvt::rng_ptr owner = tdvt::make_rng(20240611);
  gsl_rng *rng = owner.get();
  const double jitter = std::ldexp(1.0, -52);
  auto draw = [&]() {
    const double gx = static_cast<double>(gsl_rng_uniform_int(rng, 5));
    const double gy = static_cast<double>(gsl_rng_uniform_int(rng, 5));
    const double jx = (static_cast<double>(gsl_rng_uniform_int(rng, 3)) - 1) * jitter;
    const double jy = (static_cast<double>(gsl_rng_uniform_int(rng, 3)) - 1) * jitter;
    return pt(gx + jx, gy + jy);
  };
  int zeros = 0;
  for (int t = 0; t < 3000; ++t) {
    const Pt a = draw(), b = draw(), c = draw(), d = draw();
    const int o = tdv_oracle_orient2d(a.p, b.p, c.p);
    const int s = tdv_oracle_incircle(a.p, b.p, c.p, d.p);
    REQUIRE(tdvcg_orient2d(a.p, b.p, c.p) == o);
    REQUIRE(tdvcg_incircle(a.p, b.p, c.p, d.p) == s);
    zeros += (o == 0) + (s == 0);
  }
  CHECK(zeros > 100);  // the sample does reach the degenerate cases
}

TEST_CASE("circumcenter: closed forms and correct rounding", "[bridge]") {
  tdvcg_error err;
  double o[2];
  for (int exact = 0; exact <= 1; ++exact) {
    // Right angle at a: the centre is the midpoint of the hypotenuse (Thales).
    const double a[2] = {0, 0}, b[2] = {1, 0}, c[2] = {0, 1};
    REQUIRE(tdvcg_circumcenter(a, b, c, exact, o, &err) == TDVCG_OK);
    CHECK(o[0] == 0.5);
    CHECK(o[1] == 0.5);
    const double p[2] = {1, 1}, q[2] = {5, 1}, r[2] = {1, 4};
    REQUIRE(tdvcg_circumcenter(p, q, r, exact, o, &err) == TDVCG_OK);
    CHECK(o[0] == 3.0);  // (1 + 5) / 2
    CHECK(o[1] == 2.5);  // (1 + 4) / 2
    // Clockwise input gives the same centre.
    REQUIRE(tdvcg_circumcenter(p, r, q, exact, o, &err) == TDVCG_OK);
    CHECK(o[0] == 3.0);
    CHECK(o[1] == 2.5);
  }
  {
    // (0,0), (1/2,0), (1/4,3/4): x = 1/4 on the bisector of the base; y from
    // |c - o|^2 = |a - o|^2:  (3/4 - y)^2 = (1/4)^2 + y^2
    // -> 9/16 - (3/2) y = 1/16 -> y = 1/3, which 1.0/3.0 rounds correctly.
    const double a[2] = {0, 0}, b[2] = {0.5, 0}, c[2] = {0.25, 0.75};
    REQUIRE(tdvcg_circumcenter(a, b, c, 1, o, &err) == TDVCG_OK);
    CHECK(o[0] == 0.25);
    CHECK(o[1] == 1.0 / 3.0);
    // Scaled by 2: (0,0), (1,0), (1/2,3/2) -> (1/2, 2/3).
    const double p[2] = {0, 0}, q[2] = {1, 0}, r[2] = {0.5, 1.5};
    REQUIRE(tdvcg_circumcenter(p, q, r, 1, o, &err) == TDVCG_OK);
    CHECK(o[0] == 0.5);
    CHECK(o[1] == 2.0 / 3.0);
  }
  SECTION("exact mode is the nearest double on seeded random triangles") {
    tdvt::rng_ptr owner = tdvt::make_rng(7);
    gsl_rng *rng = owner.get();
    int checked = 0;
    for (int t = 0; t < 500; ++t) {
      double v[6];
      for (double &x : v) x = gsl_rng_uniform(rng) * 10 - 5;
      if (tdv_oracle_orient2d(v, v + 2, v + 4) == 0) continue;
      mpq_class q[2];
      exact_centre(v, v + 2, v + 4, q);
      REQUIRE(tdvcg_circumcenter(v, v + 2, v + 4, 1, o, &err) == TDVCG_OK);
      CHECK(is_nearest(o[0], q[0]));
      CHECK(is_nearest(o[1], q[1]));
      ++checked;
    }
    CHECK(checked == 500);
  }
}

TEST_CASE("circumcenter: exact mode rounds to nearest, ties to even", "[bridge]") {
  tdvcg_error err;
  double o[2];
  // Right angle at a = (x1, 2) between b = (x1, 0) and c = (x2, 2): the
  // centre is the midpoint of bc, ((x1 + x2)/2, 1) (Thales).  With x1, x2
  // adjacent doubles the midpoint is a tie, which goes to the even one;
  // truncation (mpq_get_d) would always give x1.
  const double one = 1.0, u = 0x1p-52;
  {
    const double a[2] = {one, 2}, b[2] = {one, 0}, c[2] = {one + u, 2};
    REQUIRE(tdvcg_circumcenter(a, b, c, 1, o, &err) == TDVCG_OK);
    CHECK(o[0] == 1.0);  // 1 + 2^-53: 1 (even) beats 1 + 2^-52 (odd)
    CHECK(o[1] == 1.0);
  }
  {
    const double a[2] = {one + u, 2}, b[2] = {one + u, 0}, c[2] = {one + 2 * u, 2};
    REQUIRE(tdvcg_circumcenter(a, b, c, 1, o, &err) == TDVCG_OK);
    CHECK(o[0] == one + 2 * u);  // 1 + 3*2^-53: 1 + 2^-51 (even) wins
  }
  {
    // The same with negative coordinates: ties to even is symmetric.
    const double a[2] = {-one - u, 2}, b[2] = {-one - u, 0}, c[2] = {-one - 2 * u, 2};
    REQUIRE(tdvcg_circumcenter(a, b, c, 1, o, &err) == TDVCG_OK);
    CHECK(o[0] == -one - 2 * u);
  }
  {
    // Subnormal result: legs 2^-1070, centre (2^-1071, 2^-1071), exact.
    const double a[2] = {0, 0}, b[2] = {0x1p-1070, 0}, c[2] = {0, 0x1p-1070};
    REQUIRE(tdvcg_circumcenter(a, b, c, 1, o, &err) == TDVCG_OK);
    CHECK(o[0] == 0x1p-1071);
    CHECK(o[1] == 0x1p-1071);
  }
  // Near DBL_MAX = M, with d = ulp(M) = 2^971: a = (M, h), c = (M, -h),
  // b = (M - d, 0).  The centre (M + w, 0) is equidistant from a and b:
  // w^2 + h^2 = (w + d)^2, so w = (h^2 - d^2) / (2 d).
  const double M = DBL_MAX, d = 0x1p971;
  {
    // h = 1: w = -d/2 + 1/(2d), just above the midpoint of M - d and M:
    // rounds up to M.
    const double a[2] = {M, 1}, b[2] = {M - d, 0}, c[2] = {M, -1};
    REQUIRE(tdvcg_circumcenter(a, b, c, 1, o, &err) == TDVCG_OK);
    CHECK(o[0] == M);
    CHECK(o[1] == 0.0);
  }
  {
    // h = 1.25 d: w = 0.28125 d, above M but below M + d/2: rounds to M.
    const double a[2] = {M, 1.25 * d}, b[2] = {M - d, 0}, c[2] = {M, -1.25 * d};
    REQUIRE(tdvcg_circumcenter(a, b, c, 1, o, &err) == TDVCG_OK);
    CHECK(o[0] == M);
  }
  {
    // h = 1.5 d: w = 0.625 d > d/2: the nearest "double" is infinity.
    const double a[2] = {M, 1.5 * d}, b[2] = {M - d, 0}, c[2] = {M, -1.5 * d};
    CHECK(tdvcg_circumcenter(a, b, c, 1, o, &err) == TDVCG_EDEGENERATE);
  }
}

TEST_CASE("circumcenter: double and exact differ by ulps on a skinny triangle",
          "[bridge]") {
  // c lies 5e-4 off the line through a and b: the double formula loses
  // digits in 2 cross(b - a, c - a) and in the lifted terms.
  const double a[2] = {0.1, 0.2}, b[2] = {0.7, 0.3};
  const double c[2] = {0x1.99d6bf6563ecdp-2, 0x1.0079dc1d6892cp-2};
  tdvcg_error err;
  double od[2], oe[2];
  REQUIRE(tdvcg_circumcenter(a, b, c, 0, od, &err) == TDVCG_OK);
  REQUIRE(tdvcg_circumcenter(a, b, c, 1, oe, &err) == TDVCG_OK);
  mpq_class q[2];
  exact_centre(a, b, c, q);
  CHECK(is_nearest(oe[0], q[0]));
  CHECK(is_nearest(oe[1], q[1]));
  // Measured: 96 and 143 ulps; assert the order of magnitude only.
  CHECK(ulps_between(od[0], oe[0]) > 8);
  CHECK(ulps_between(od[1], oe[1]) > 8);
  CHECK(ulps_between(od[0], oe[0]) < 1e4);
  CHECK(ulps_between(od[1], oe[1]) < 1e4);
}

TEST_CASE("circumcenter: every status", "[bridge]") {
  tdvcg_error err;
  double o[2] = {-7, -7};
  const double a[2] = {0, 0}, b[2] = {1, 1}, c[2] = {2, 2};
  for (int exact = 0; exact <= 1; ++exact) {
    INFO("exact = " << exact);
    // Exactly collinear.
    CHECK(tdvcg_circumcenter(a, b, c, exact, o, &err) == TDVCG_EDEGENERATE);
    CHECK(err.code == TDVCG_EDEGENERATE);
    CHECK(std::string(err.msg).find("circumcenter:") == 0);
    // Non-finite input and NULL.
    const double nan[2] = {NAN, 0}, inf[2] = {0, INFINITY};
    CHECK(tdvcg_circumcenter(nan, b, c, exact, o, &err) == TDVCG_EINVAL);
    CHECK(tdvcg_circumcenter(a, inf, c, exact, o, &err) == TDVCG_EINVAL);
    CHECK(tdvcg_circumcenter(a, b, nullptr, exact, o, &err) == TDVCG_EINVAL);
    CHECK(tdvcg_circumcenter(a, b, c, exact, nullptr, nullptr) == TDVCG_EINVAL);
    // Centre beyond DBL_MAX: base 2^1000 long, apex 2^-100 above it; the
    // centre's y is about (2^999)^2 / 2^-99 = 2^2097.
    const double p[2] = {0, 0}, q[2] = {0x1p1000, 0}, r[2] = {0x1p999, 0x1p-100};
    CHECK(tdvcg_circumcenter(p, q, r, exact, o, &err) == TDVCG_EDEGENERATE);
    CHECK(std::string(err.msg).find(exact ? "overflows" : "not finite") !=
          std::string::npos);
    // err may be NULL.
    CHECK(tdvcg_circumcenter(a, b, c, exact, o, nullptr) == TDVCG_EDEGENERATE);
  }
  CHECK(o[0] == -7);  // untouched by every failure
  CHECK(o[1] == -7);
  // Tiny but proper triangle: 2 cross = 2^-1199 underflows to 0 in double
  // (degenerate there), while the exact centre (2^-601, 2^-601) is a double.
  const double t0[2] = {0, 0}, t1[2] = {0x1p-600, 0}, t2[2] = {0, 0x1p-600};
  CHECK(tdvcg_circumcenter(t0, t1, t2, 0, o, &err) == TDVCG_EDEGENERATE);
  REQUIRE(tdvcg_circumcenter(t0, t1, t2, 1, o, &err) == TDVCG_OK);
  CHECK(o[0] == 0x1p-601);
  CHECK(o[1] == 0x1p-601);
}

TEST_CASE("guard: exceptions become status codes with their message", "[bridge]") {
  tdvcg_error err;
  CHECK(tdvcg_guarded(&err, []() -> tdvcg_status { throw std::bad_alloc(); }) ==
        TDVCG_ENOMEM);
  CHECK(err.code == TDVCG_ENOMEM);
  CHECK(tdvcg_guarded(&err, []() -> tdvcg_status {
          throw std::runtime_error("CGAL precondition violated");
        }) == TDVCG_EINTERNAL);
  CHECK(std::string(err.msg) == "bridge: CGAL precondition violated");
  CHECK(tdvcg_guarded(&err, []() -> tdvcg_status { throw 42; }) == TDVCG_EINTERNAL);
  CHECK(std::string(err.msg) == "bridge: unknown C++ exception");
  CHECK(tdvcg_guarded(nullptr, []() { return TDVCG_ECAPACITY; }) == TDVCG_ECAPACITY);
  // A message longer than err.msg is truncated, still terminated.
  const std::string longer(400, 'x');
  tdvcg_fail(&err, TDVCG_EINVAL, "%s", longer.c_str());
  CHECK(std::strlen(err.msg) == sizeof err.msg - 1);
}

TEST_CASE("tdvcg_strstatus names every code", "[bridge]") {
  CHECK(std::string(tdvcg_strstatus(TDVCG_OK)) == "TDVCG_OK");
  CHECK(std::string(tdvcg_strstatus(TDVCG_EINVAL)) == "TDVCG_EINVAL");
  CHECK(std::string(tdvcg_strstatus(TDVCG_ENOMEM)) == "TDVCG_ENOMEM");
  CHECK(std::string(tdvcg_strstatus(TDVCG_ECAPACITY)) == "TDVCG_ECAPACITY");
  CHECK(std::string(tdvcg_strstatus(TDVCG_EDEGENERATE)) == "TDVCG_EDEGENERATE");
  CHECK(std::string(tdvcg_strstatus(TDVCG_ENOCONV)) == "TDVCG_ENOCONV");
  CHECK(std::string(tdvcg_strstatus(TDVCG_EINTERNAL)) == "TDVCG_EINTERNAL");
  CHECK(std::string(tdvcg_strstatus(static_cast<tdvcg_status>(99))) ==
        "TDVCG_(unknown status)");
}
