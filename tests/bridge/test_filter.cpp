// The semi-static filter in front of the exact predicates (cgal_bridge/src/
// filter.hpp).  On adversarial inputs -- a few ulps off a common circle,
// exactly co-circular lattice rectangles, near-collinear at 2^-50, exactly
// collinear points (on an integer lattice, and with differences that
// round), every one scaled by 2^e from the subnormal range (2^-1040) to
// overflow (2^+500, 2^+1000), and points of wildly mixed magnitudes -- a
// sign the filter gives never differs from the GMP oracle's, and neither
// does the bridge's, with the filter (tdvcg_orient2d, tdvcg_incircle) or
// CGAL's Epick alone (the _cgal forms `tdv bench` weighs it against).  At the ends of the range the filter abstains as its
// derivation says.  On random inputs it decides more than 99% of the calls,
// so the exact predicates cost about as much as plain doubles.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

#include <gsl/gsl_rng.h>

#include "oracle_gmp.h"
#include "tdvcg/tdvcg.h"
#include "../../cgal_bridge/src/filter.hpp"
#include "owners.h"

namespace {

// The seeded generator of tests/support/owners.h with the two draws used here.
struct Rng {
  tdvt::rng_ptr r;
  explicit Rng(unsigned long seed) : r(tdvt::make_rng(seed)) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * gsl_rng_uniform(r.get()); }
  // Integer in [-m, m].
  long integer(long m) {
    return static_cast<long>(gsl_rng_uniform_int(r.get(), 2 * static_cast<unsigned long>(m) + 1)) -
           m;
  }
};

// A configuration of up to four points (orient2d uses the first three).
struct Quad {
  double p[4][2];
};

// x moved by k ulps (k < 0: toward -inf).
double nudge(double x, long k) {
  for (; k > 0; --k) x = std::nextafter(x, INFINITY);
  for (; k < 0; ++k) x = std::nextafter(x, -INFINITY);
  return x;
}

Quad scaled(const Quad &q, int e) {
  Quad s;
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 2; ++k) s.p[i][k] = std::ldexp(q.p[i][k], e);
  return s;
}

// Four points on the circle of centre (cx, cy) and radius r, each rounded
// to doubles (within an ulp of the circle), then d moved by up to 4 ulps
// in each coordinate.
Quad near_cocircular(Rng &g) {
  const double cx = g.uniform(-1, 1), cy = g.uniform(-1, 1), r = g.uniform(0.1, 1);
  Quad q;
  for (auto &pt : q.p) {
    const double t = g.uniform(0, 6.283185307179586);  // [0, 2 pi)
    pt[0] = cx + r * std::cos(t);
    pt[1] = cy + r * std::sin(t);
  }
  q.p[3][0] = nudge(q.p[3][0], g.integer(4));
  q.p[3][1] = nudge(q.p[3][1], g.integer(4));
  return q;
}

// The corners of a rectangle with integer corners A, A + v, A + v + m v',
// A + m v' (v' = v turned by 90 degrees), |coordinates| < 2^30, times 2^-29,
// in a random cyclic order: exactly co-circular (on the circle over the
// diagonal), every coordinate exact.  The last corner is d.
Quad cocircular_rectangle(Rng &g) {
  const long X = g.integer(1L << 28), Y = g.integer(1L << 28);
  long p = 0, q = 0;
  while (p == 0 && q == 0) {
    p = g.integer(1L << 12);
    q = g.integer(1L << 12);
  }
  const long m = 1 + g.integer(127) + 127;  // 1 .. 255
  const long cx[4] = {X, X + p, X + p - m * q, X - m * q};
  const long cy[4] = {Y, Y + q, Y + q + m * p, Y + m * p};
  const int shift = static_cast<int>(gsl_rng_uniform_int(g.r.get(), 4));
  Quad r;
  for (int i = 0; i < 4; ++i) {
    const int j = (i + shift) % 4;
    r.p[i][0] = std::ldexp(static_cast<double>(cx[j]), -29);
    r.p[i][1] = std::ldexp(static_cast<double>(cy[j]), -29);
  }
  return r;
}

// a, b random; c on segment ab rounded to doubles, then moved by k 2^-50,
// |k| <= 4, in each coordinate.
Quad near_collinear(Rng &g) {
  Quad q{};
  for (int k = 0; k < 2; ++k) {
    q.p[0][k] = g.uniform(-1, 1);
    q.p[1][k] = g.uniform(-1, 1);
  }
  const double t = g.uniform(-1, 2);
  for (int k = 0; k < 2; ++k)
    q.p[2][k] = q.p[0][k] + t * (q.p[1][k] - q.p[0][k]) +
                static_cast<double>(g.integer(4)) * std::ldexp(1.0, -50);
  return q;
}

// Three points A, A + i v, A + j v on an integer line, |coordinates| < 2^30,
// times 2^-29: exactly collinear, every coordinate exact.
Quad collinear_lattice(Rng &g) {
  const long X = g.integer(1L << 28), Y = g.integer(1L << 28);
  const long vx = g.integer(1L << 12), vy = g.integer(1L << 12);
  const long i = g.integer(1L << 15), j = g.integer(1L << 15);
  const long x[3] = {X, X + i * vx, X + j * vx}, y[3] = {Y, Y + i * vy, Y + j * vy};
  Quad q{};
  for (int k = 0; k < 3; ++k) {
    q.p[k][0] = std::ldexp(static_cast<double>(x[k]), -29);
    q.p[k][1] = std::ldexp(static_cast<double>(y[k]), -29);
  }
  return q;
}

// Three multiples t_i q of one integer direction q, t_i = m_i 2^e_i with
// |m_i| < 2^40 and e_i in [-80, -50]: exactly collinear (through the
// origin), every coordinate exact, but the differences need up to 70 bits
// and round, so the double determinant need not be 0.
Quad collinear_mixed(Rng &g) {
  long qx = 0, qy = 0;
  while (qx == 0 && qy == 0) {
    qx = g.integer(1L << 10);
    qy = g.integer(1L << 10);
  }
  Quad q{};
  for (int k = 0; k < 3; ++k) {
    const long m = g.integer(1L << 20) * (1L << 20) + g.integer(1L << 19);
    const int e = -50 - static_cast<int>(gsl_rng_uniform_int(g.r.get(), 31));
    q.p[k][0] = std::ldexp(static_cast<double>(m * qx), e);
    q.p[k][1] = std::ldexp(static_cast<double>(m * qy), e);
  }
  return q;
}

// Points of wildly different magnitudes: a base point at scale 2^e0 and
// offsets from it at independent scales 2^ei, e in [-1070, 1000]: inner
// products underflow while others are large, which is where an error bound
// without an underflow guard fails.
Quad mixed_magnitudes(Rng &g) {
  const int e0 = static_cast<int>(g.integer(1035)) - 35;
  Quad q;
  const double bx = std::ldexp(g.uniform(-1, 1), e0), by = std::ldexp(g.uniform(-1, 1), e0);
  for (auto &pt : q.p) {
    const int e = static_cast<int>(g.integer(1035)) - 35;
    pt[0] = bx + std::ldexp(g.uniform(-1, 1), e);
    pt[1] = by + std::ldexp(g.uniform(-1, 1), e);
  }
  return q;
}

Quad random_unit(Rng &g) {
  Quad q;
  for (auto &pt : q.p) {
    pt[0] = g.uniform(0, 1);
    pt[1] = g.uniform(0, 1);
  }
  return q;
}

// The scales: the subnormal range, the lower guards (2^-900 for orient2d's
// permanent, 2^-440 for incircle's factors), plain values, overflow of
// incircle's degree-4 terms (2^+256 and up) and of orient2d's degree-2
// terms (2^+512 and up).
const int kScales[] = {-1040, -1000, -950, -900, -700, -500, -450, -300, -250,
                       -230,  -200,  -100, -50,  0,    50,   100,  200,  250,
                       255,   300,   500,  600,  1000};

struct Tally {
  long calls = 0, bridge_wrong = 0, filter_wrong = 0, filter_decided = 0;
};

void check_incircle(const Quad &q, Tally &t) {
  const int truth = tdv_oracle_incircle(q.p[0], q.p[1], q.p[2], q.p[3]);
  const int f = tdvcg_filter::incircle(q.p[0], q.p[1], q.p[2], q.p[3]);
  ++t.calls;
  t.bridge_wrong += tdvcg_incircle(q.p[0], q.p[1], q.p[2], q.p[3]) != truth;
  t.bridge_wrong += tdvcg_incircle_cgal(q.p[0], q.p[1], q.p[2], q.p[3]) != truth;
  t.filter_decided += f != 0;
  t.filter_wrong += f != 0 && f != truth;
}

void check_orient(const Quad &q, Tally &t) {
  const int truth = tdv_oracle_orient2d(q.p[0], q.p[1], q.p[2]);
  const int f = tdvcg_filter::orient2d(q.p[0], q.p[1], q.p[2]);
  ++t.calls;
  t.bridge_wrong += tdvcg_orient2d(q.p[0], q.p[1], q.p[2]) != truth;
  t.bridge_wrong += tdvcg_orient2d_cgal(q.p[0], q.p[1], q.p[2]) != truth;
  t.filter_decided += f != 0;
  t.filter_wrong += f != 0 && f != truth;
}

constexpr int kPerScale = 2500;

}  // namespace

TEST_CASE("filter: in-circle signs agree with the GMP oracle on adversarial inputs",
          "[bridge]") {
  Rng g(20240612);
  Tally all;
  for (int e : kScales) {
    Tally near, rect;
    for (int i = 0; i < kPerScale; ++i) {
      check_incircle(scaled(near_cocircular(g), e), near);
      const Quad r = scaled(cocircular_rectangle(g), e);
      // Down to 2^-1045 the scaled integers are still exact doubles.
      if (e >= -1045) REQUIRE(tdv_oracle_incircle(r.p[0], r.p[1], r.p[2], r.p[3]) == 0);
      check_incircle(r, rect);
    }
    INFO("scale 2^" << e);
    CHECK(near.bridge_wrong == 0);
    CHECK(near.filter_wrong == 0);
    CHECK(rect.bridge_wrong == 0);
    // Exactly co-circular: only the exact predicate may answer.
    CHECK(rect.filter_decided == 0);
    // Lifts and minors below 2^-440 (at 2^-230 they are below 12 2^-460),
    // or their product above DBL_MAX (at 2^300, about 2^1200): the filter
    // abstains on every input.
    if (e <= -230 || e >= 300) CHECK(near.filter_decided == 0);
    all.calls += near.calls + rect.calls;
  }
  Tally mixed;
  for (int i = 0; i < 20000; ++i) check_incircle(mixed_magnitudes(g), mixed);
  CHECK(mixed.bridge_wrong == 0);
  CHECK(mixed.filter_wrong == 0);
  CHECK(mixed.filter_decided > 0);
  CHECK(all.calls + mixed.calls >= 130000);
}

TEST_CASE("filter: orientation signs agree with the GMP oracle on adversarial inputs",
          "[bridge]") {
  Rng g(20240613);
  Tally all;
  for (int e : kScales) {
    Tally near, line;
    for (int i = 0; i < kPerScale; ++i) {
      check_orient(scaled(near_collinear(g), e), near);
      const Quad l = scaled(collinear_lattice(g), e);
      if (e >= -1045) REQUIRE(tdv_oracle_orient2d(l.p[0], l.p[1], l.p[2]) == 0);
      check_orient(l, line);
      // Integers times 2^-80 at the finest (times 2^e): exact from 2^-990 up.
      const Quad m = scaled(collinear_mixed(g), e);
      if (e >= -980) REQUIRE(tdv_oracle_orient2d(m.p[0], m.p[1], m.p[2]) == 0);
      check_orient(m, line);
    }
    INFO("scale 2^" << e);
    CHECK(near.bridge_wrong == 0);
    CHECK(near.filter_wrong == 0);
    CHECK(line.bridge_wrong == 0);
    CHECK(line.filter_wrong == 0);
    if (e >= -980) CHECK(line.filter_decided == 0);
    // Permanent below 2^-900 (scale <= 2^-451) or infinite (>= 2^512).
    if (e <= -500 || e >= 600) CHECK(near.filter_decided == 0);
    all.calls += near.calls + line.calls;
  }
  Tally mixed;
  for (int i = 0; i < 20000; ++i) check_orient(mixed_magnitudes(g), mixed);
  CHECK(mixed.bridge_wrong == 0);
  CHECK(mixed.filter_wrong == 0);
  CHECK(mixed.filter_decided > 0);
  CHECK(all.calls + mixed.calls >= 190000);
}

TEST_CASE("filter: hand-built inputs at the edges of the double range", "[bridge]") {
  // Unit right triangle, d at its centroid: inside, clearly.
  const double a[2] = {0, 0}, b[2] = {1, 0}, c[2] = {0, 1}, d[2] = {0.25, 0.25};
  for (int e : {-1074 + 60, -1000, -600, -229, -200, 0, 200, 255, 256, 500, 1000}) {
    const double sa[2] = {std::ldexp(a[0], e), std::ldexp(a[1], e)};
    const double sb[2] = {std::ldexp(b[0], e), std::ldexp(b[1], e)};
    const double sc[2] = {std::ldexp(c[0], e), std::ldexp(c[1], e)};
    const double sd[2] = {std::ldexp(d[0], e), std::ldexp(d[1], e)};
    INFO("scale 2^" << e);
    CHECK(tdvcg_incircle(sa, sb, sc, sd) == 1);
    CHECK(tdvcg_orient2d(sa, sb, sc) == 1);
    // Lifts and minors are ~2^(2e): the filter decides from 2^-220 (factors
    // >= 2^-440) to 2^255 (product < DBL_MAX) and abstains outside.
    const int f = tdvcg_filter::incircle(sa, sb, sc, sd);
    CHECK(f == ((e >= -220 && e <= 255) ? 1 : 0));
    // orient2d's permanent is 2^(2e): decided from 2^-450 to 2^511.
    CHECK(tdvcg_filter::orient2d(sa, sb, sc) == ((e >= -450 && e <= 511) ? 1 : 0));
  }
  // Overflowing differences: inf - finite in the determinant, still exact.
  const double big = 0x1.fffffffffffffp+1023;
  const double p[2] = {-big, -big}, q[2] = {big, -big}, r[2] = {0, big}, s[2] = {0, 0};
  CHECK(tdvcg_filter::orient2d(p, q, r) == 0);
  CHECK(tdvcg_filter::incircle(p, q, r, s) == 0);
  CHECK(tdvcg_orient2d(p, q, r) == tdv_oracle_orient2d(p, q, r));
  CHECK(tdvcg_incircle(p, q, r, s) == tdv_oracle_incircle(p, q, r, s));
  CHECK(tdv_oracle_incircle(p, q, r, s) == 1);
}

TEST_CASE("filter: decides more than 99% of random inputs", "[bridge]") {
  Rng g(20240614);
  constexpr int n = 100000;
  long in_decided = 0, or_decided = 0, scaled_decided = 0;
  for (int i = 0; i < n; ++i) {
    const Quad q = random_unit(g);
    in_decided += tdvcg_filter::incircle(q.p[0], q.p[1], q.p[2], q.p[3]) != 0;
    or_decided += tdvcg_filter::orient2d(q.p[0], q.p[1], q.p[2]) != 0;
    // The same at a random scale inside the filter's range.
    const Quad s = scaled(q, static_cast<int>(g.integer(200)));
    scaled_decided += tdvcg_filter::incircle(s.p[0], s.p[1], s.p[2], s.p[3]) != 0;
  }
  CHECK(in_decided > 0.99 * n);
  CHECK(or_decided > 0.99 * n);
  CHECK(scaled_decided > 0.99 * n);
  // And far fewer of the inputs a few ulps off a circle or a line.
  long near_in = 0, near_or = 0;
  for (int i = 0; i < 10000; ++i) {
    const Quad c = near_cocircular(g), l = near_collinear(g);
    near_in += tdvcg_filter::incircle(c.p[0], c.p[1], c.p[2], c.p[3]) != 0;
    near_or += tdvcg_filter::orient2d(l.p[0], l.p[1], l.p[2]) != 0;
  }
  CHECK(near_in < 10000);
  CHECK(near_or < 10000);
}

namespace {

// Dot and cross signs of two differences, (b - a) . (d - c) and
// (b - a) x (d - c), against the GMP oracle: bridge and filter.
struct DiffTally {
  Tally dot, cross;
};

void check_differences(const Quad &q, DiffTally &t) {
  const double *a = q.p[0], *b = q.p[1], *c = q.p[2], *d = q.p[3];
  const int dot = tdv_oracle_dot_sign(a, b, c, d), cross = tdv_oracle_cross_sign(a, b, c, d);
  const int fd = tdvcg_filter::dot(a, b, c, d), fc = tdvcg_filter::cross(a, b, c, d);
  ++t.dot.calls;
  ++t.cross.calls;
  t.dot.bridge_wrong += tdvcg_dot_sign(a, b, c, d) != dot;
  t.cross.bridge_wrong += tdvcg_cross_sign(a, b, c, d) != cross;
  t.dot.filter_decided += fd != 0;
  t.cross.filter_decided += fc != 0;
  t.dot.filter_wrong += fd != 0 && fd != dot;
  t.cross.filter_wrong += fc != 0 && fc != cross;
}

// Integer points times 2^-29 (every coordinate and difference exact): a,
// b = a + v, and elsewhere c, d = c + m perp(v), perp(x, y) = (-y, x), so
// (b - a) . (d - c) = m (vx (-vy) + vy vx) = 0 exactly.
Quad perpendicular_lattice(Rng &g) {
  const long X = g.integer(1L << 28), Y = g.integer(1L << 28);
  const long vx = g.integer(1L << 12), vy = g.integer(1L << 12);
  const long m = g.integer(1L << 15), X2 = g.integer(1L << 28), Y2 = g.integer(1L << 28);
  const long x[4] = {X, X + vx, X2, X2 - m * vy}, y[4] = {Y, Y + vy, Y2, Y2 + m * vx};
  Quad q{};
  for (int k = 0; k < 4; ++k) {
    q.p[k][0] = std::ldexp(static_cast<double>(x[k]), -29);
    q.p[k][1] = std::ldexp(static_cast<double>(y[k]), -29);
  }
  return q;
}

// The same with d - c = m v: parallel, cross sign 0.
Quad parallel_lattice(Rng &g) {
  Quad q = perpendicular_lattice(g);
  // w = d - c = m (-vy, vx), so d' = c + (wy, -wx) = c + m (vx, vy) = c + m v
  // (exact: the coordinates are small integers times 2^-29).
  const double wx = q.p[3][0] - q.p[2][0], wy = q.p[3][1] - q.p[2][1];
  q.p[3][0] = q.p[2][0] + wy;
  q.p[3][1] = q.p[2][1] - wx;
  return q;
}

}  // namespace

TEST_CASE("filter: dot and cross signs of differences agree with the GMP oracle",
          "[bridge]") {
  Rng g(20261222);
  for (int e : kScales) {
    DiffTally random, zero_dot, zero_cross, near;
    for (int i = 0; i < 1000; ++i) {
      check_differences(scaled(random_unit(g), e), random);
      const Quad p = scaled(perpendicular_lattice(g), e), l = scaled(parallel_lattice(g), e);
      // Down to 2^-1045 the scaled integers are still exact doubles.
      if (e >= -1045) {
        REQUIRE(tdv_oracle_dot_sign(p.p[0], p.p[1], p.p[2], p.p[3]) == 0);
        REQUIRE(tdv_oracle_cross_sign(l.p[0], l.p[1], l.p[2], l.p[3]) == 0);
      }
      check_differences(p, zero_dot);
      check_differences(l, zero_cross);
      // Near-collinear a, b, c with d = c + (b - a) turned a hair: both
      // signs close to a tie.
      Quad n = near_collinear(g);
      n.p[3][0] = n.p[2][0] + (n.p[1][1] - n.p[0][1]) + std::ldexp(1.0, -50) * g.integer(4);
      n.p[3][1] = n.p[2][1] - (n.p[1][0] - n.p[0][0]);
      check_differences(scaled(n, e), near);
    }
    INFO("scale 2^" << e);
    for (const DiffTally *t : {&random, &zero_dot, &zero_cross, &near}) {
      CHECK(t->dot.bridge_wrong == 0);
      CHECK(t->cross.bridge_wrong == 0);
      CHECK(t->dot.filter_wrong == 0);
      CHECK(t->cross.filter_wrong == 0);
    }
    // An exact tie is left to the exact arithmetic.
    if (e >= -1045) {
      CHECK(zero_dot.dot.filter_decided == 0);
      CHECK(zero_cross.cross.filter_decided == 0);
    }
    // Inside the filter's range it decides nearly every random input.
    if (e >= -400 && e <= 500) {
      CHECK(random.dot.filter_decided > 950);
      CHECK(random.cross.filter_decided > 950);
    }
  }
  DiffTally mixed;
  for (int i = 0; i < 20000; ++i) check_differences(mixed_magnitudes(g), mixed);
  CHECK(mixed.dot.bridge_wrong == 0);
  CHECK(mixed.cross.bridge_wrong == 0);
  CHECK(mixed.dot.filter_wrong == 0);
  CHECK(mixed.cross.filter_wrong == 0);
}

TEST_CASE("dot and cross signs: hand-computed values at the ends of the range",
          "[bridge]") {
  struct Case {
    double a[2], b[2], c[2], d[2];
    int dot, cross;
  };
  const double big = 0x1.fffffffffffffp+1023, tiny = 0x1p-1074;
  const Case cases[] = {
      // u = (1, 0), w = (0, 1): dot 0, cross 1*1 - 0*0 = +1.
      {{0, 0}, {1, 0}, {0, 0}, {0, 1}, 0, 1},
      // u = (1, 2), w = (3, -1): dot 3 - 2 = +1, cross -1 - 6 = -7.
      {{1, 1}, {2, 3}, {-1, 4}, {2, 3}, 1, -1},
      // A zero difference: both 0 exactly.
      {{5, 5}, {5, 5}, {0, 0}, {1, 1}, 0, 0},
      {{1e300, -1e300}, {3, 4}, {-7, 2}, {-7, 2}, 0, 0},
      // u = (1e300, 0), w = (1e-300, 1e-300): dot 1 > 0, cross 1 > 0; the
      // products are of order 1, the coordinates 600 decades apart.
      {{0, 0}, {1e300, 0}, {0, 0}, {1e-300, 1e-300}, 1, 1},
      // The corner c = (t, t) of `tdv ltc 0 0 1e300 0 1e-300 1e-300`, t =
      // 1e-300, B = 1e300 (as doubles): u = a - c = (-t, -t), w = b - c =
      // (B - t, -t); dot = -t (B - t) + t^2 = -t B + 2 t^2 < 0 (obtuse),
      // cross = (-t)(-t) - (-t)(B - t) = t B > 0.
      {{1e-300, 1e-300}, {0, 0}, {1e-300, 1e-300}, {1e300, 0}, -1, 1},
      // Subnormal differences: u = (2^-1074, 0), w = (0, 2^-1074): the
      // products underflow to 0 in double, the exact values are 0 and
      // 2^-2148 > 0.
      {{0, 0}, {tiny, 0}, {0, 0}, {0, tiny}, 0, 1},
      {{0, 0}, {tiny, tiny}, {0, 0}, {tiny, -tiny}, 0, -1},
      {{0, 0}, {tiny, tiny}, {0, 0}, {tiny, tiny}, 1, 0},
      // Differences that overflow (big - (-big) = inf in double): the exact
      // dot of u = (2 big, 0) and w = (2 big, -2 big) is 4 big^2 > 0, the
      // cross -4 big^2 < 0.
      {{-big, 0}, {big, 0}, {-big, big}, {big, -big}, 1, -1},
      // A perpendicular pair at the top of the range: u = (2 big, 2 big), w =
      // (-2 big, 2 big): dot -4 big^2 + 4 big^2 = 0, cross 8 big^2 > 0.
      {{-big, -big}, {big, big}, {big, -big}, {-big, big}, 0, 1},
  };
  int k = 0;
  for (const Case &t : cases) {
    INFO("case " << k++);
    // The hand-computed signs hold for the oracle and the bridge alike.
    CHECK(tdv_oracle_dot_sign(t.a, t.b, t.c, t.d) == t.dot);
    CHECK(tdv_oracle_cross_sign(t.a, t.b, t.c, t.d) == t.cross);
    CHECK(tdvcg_dot_sign(t.a, t.b, t.c, t.d) == t.dot);
    CHECK(tdvcg_cross_sign(t.a, t.b, t.c, t.d) == t.cross);
    // Swapping the pairs: dot symmetric, cross antisymmetric.
    CHECK(tdvcg_dot_sign(t.c, t.d, t.a, t.b) == t.dot);
    CHECK(tdvcg_cross_sign(t.c, t.d, t.a, t.b) == -t.cross);
    // cross(a, b, a, c) is the orientation of (a, b, c).
    CHECK(tdvcg_cross_sign(t.a, t.b, t.a, t.d) == tdvcg_orient2d(t.a, t.b, t.d));
  }
}
