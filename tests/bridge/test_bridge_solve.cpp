// Bridge Delaunay triangulation and damped least squares (tdvcg.h): canonical
// order, the empty-circle property checked by the GMP oracle, independence
// from the input order, systems with closed-form solutions, and every status.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <gsl/gsl_rng.h>

#include "oracle_gmp.h"
#include "owners.h"
#include "tdvcg/tdvcg.h"

namespace {

using Tri = std::array<int32_t, 3>;

std::vector<Tri> triangulate(const std::vector<double> &xy) {
  const size_t n = xy.size() / 2;
  std::vector<int32_t> buf(3 * 2 * n);
  size_t nt = 0;
  tdvcg_error err;
  const tdvcg_status st = tdvcg_delaunay(n, xy.data(), buf.data(), 2 * n, &nt, &err);
  INFO(err.msg);
  REQUIRE(st == TDVCG_OK);
  std::vector<Tri> out(nt);
  for (size_t k = 0; k < nt; ++k) out[k] = {buf[3 * k], buf[3 * k + 1], buf[3 * k + 2]};
  return out;
}

const double *P(const std::vector<double> &xy, int32_t i) { return &xy[2 * i]; }

// Canonical form, manifold edges, Euler count and the empty circle.
void check_delaunay(const std::vector<double> &xy, const std::vector<Tri> &t) {
  const int32_t n = static_cast<int32_t>(xy.size() / 2);
  REQUIRE(std::is_sorted(t.begin(), t.end()));
  REQUIRE(std::adjacent_find(t.begin(), t.end()) == t.end());
  std::map<std::pair<int32_t, int32_t>, int> directed;
  for (const Tri &f : t) {
    for (int32_t v : f) REQUIRE((v >= 0 && v < n));
    REQUIRE((f[0] < f[1] && f[0] < f[2]));  // smallest id first
    REQUIRE(tdv_oracle_orient2d(P(xy, f[0]), P(xy, f[1]), P(xy, f[2])) == 1);
    for (int k = 0; k < 3; ++k) ++directed[{f[k], f[(k + 1) % 3]}];
  }
  // Each directed edge once; an edge without its reverse is on the hull.
  int hull = 0;
  for (const auto &e : directed) {
    REQUIRE(e.second == 1);
    hull += directed.count({e.first.second, e.first.first}) == 0;
  }
  // Euler for a triangulated point set with h hull edges: T = 2n - 2 - h
  // (no point is left out and the hull is a simple polygon).
  CHECK(static_cast<int>(t.size()) == 2 * n - 2 - hull);
  // Empty circle: no point strictly inside any triangle's circumcircle.
  for (const Tri &f : t)
    for (int32_t v = 0; v < n; ++v)
      REQUIRE(tdv_oracle_incircle(P(xy, f[0]), P(xy, f[1]), P(xy, f[2]), P(xy, v)) <= 0);
}

std::vector<double> random_points(unsigned long seed, int n) {
  tdvt::rng_ptr rng = tdvt::make_rng(seed);
  std::vector<double> xy(2 * n);
  for (double &v : xy) v = gsl_rng_uniform(rng.get());
  return xy;
}

}  // namespace

TEST_CASE("delaunay: a convex quad takes the diagonal the empty circle picks",
          "[bridge]") {
  // Rhombus 0 (4,0), 1 (2,1), 2 (0,0), 3 (2,-1).  The circle through 2, 3, 0
  // has centre (2,1.5) and radius 2.5; point 1 is 0.5 from the centre,
  // inside, so the long diagonal 0-2 is not Delaunay and the short one 1-3
  // is.  Triangles (2,3,1) and (3,0,1) are counter-clockwise; rotated to the
  // smallest id and sorted: (0,1,3), (1,2,3).
  const std::vector<double> xy = {4, 0, 2, 1, 0, 0, 2, -1};
  const std::vector<Tri> t = triangulate(xy);
  REQUIRE(t.size() == 2);
  CHECK(t[0] == Tri{0, 1, 3});
  CHECK(t[1] == Tri{1, 2, 3});
  check_delaunay(xy, t);
}

TEST_CASE("delaunay: seeded random points satisfy the empty-circle property",
          "[bridge]") {
  const std::vector<double> xy = random_points(42, 150);
  const std::vector<Tri> t = triangulate(xy);
  check_delaunay(xy, t);
  CHECK(triangulate(xy) == t);  // a function of xy alone
}

TEST_CASE("delaunay: a co-circular lattice does not depend on the input order",
          "[bridge]") {
  // A 5 x 5 unit grid: every unit square is co-circular, so each diagonal is
  // decided by CGAL's symbolic perturbation, which looks at coordinates only.
  std::vector<double> xy;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      xy.push_back(i);
      xy.push_back(j);
    }
  const std::vector<Tri> t = triangulate(xy);
  CHECK(t.size() == 32);  // 16 squares, 2 triangles each
  check_delaunay(xy, t);
  // Reverse the input order: map ids back through the permutation.
  const int32_t n = 25;
  std::vector<double> rev(xy.size());
  for (int32_t i = 0; i < n; ++i) {
    rev[2 * i] = xy[2 * (n - 1 - i)];
    rev[2 * i + 1] = xy[2 * (n - 1 - i) + 1];
  }
  std::vector<Tri> back;
  for (const Tri &f : triangulate(rev)) {
    Tri g = {n - 1 - f[0], n - 1 - f[1], n - 1 - f[2]};
    std::rotate(g.begin(), std::min_element(g.begin(), g.end()), g.end());
    back.push_back(g);
  }
  std::sort(back.begin(), back.end());
  CHECK(back == t);
}

TEST_CASE("delaunay: every status", "[bridge]") {
  tdvcg_error err;
  int32_t tri[12] = {-9, -9, -9, -9, -9, -9, -9, -9, -9, -9, -9, -9};
  size_t nt = 77;
  const std::vector<double> quad = {4, 0, 2, 1, 0, 0, 2, -1};
  SECTION("capacity: the needed count is reported, tri untouched") {
    CHECK(tdvcg_delaunay(4, quad.data(), tri, 1, &nt, &err) == TDVCG_ECAPACITY);
    CHECK(nt == 2);
    CHECK(err.code == TDVCG_ECAPACITY);
    CHECK(tri[0] == -9);
    // A size query: no buffer at all.
    CHECK(tdvcg_delaunay(4, quad.data(), nullptr, 0, &nt, nullptr) == TDVCG_ECAPACITY);
    CHECK(nt == 2);
  }
  SECTION("degenerate inputs") {
    const std::vector<double> dup = {0, 0, 1, 0, 0, 1, 1, 0};
    CHECK(tdvcg_delaunay(4, dup.data(), tri, 4, &nt, &err) == TDVCG_EDEGENERATE);
    CHECK(std::string(err.msg) == "delaunay: points 1 and 3 coincide");
    const std::vector<double> line = {0, 0, 1, 1, 2, 2, 3, 3};
    CHECK(tdvcg_delaunay(4, line.data(), tri, 4, &nt, &err) == TDVCG_EDEGENERATE);
    CHECK(std::string(err.msg).find("collinear") != std::string::npos);
    CHECK(tdvcg_delaunay(2, quad.data(), tri, 4, &nt, &err) == TDVCG_EDEGENERATE);
    CHECK(tdvcg_delaunay(0, nullptr, tri, 4, &nt, &err) == TDVCG_EDEGENERATE);
  }
  SECTION("invalid arguments") {
    const std::vector<double> bad = {0, 0, 1, NAN, 0, 1};
    CHECK(tdvcg_delaunay(3, bad.data(), tri, 4, &nt, &err) == TDVCG_EINVAL);
    CHECK(std::string(err.msg) == "delaunay: coordinate 1 of point 1 not finite");
    CHECK(tdvcg_delaunay(4, nullptr, tri, 4, &nt, &err) == TDVCG_EINVAL);
    CHECK(tdvcg_delaunay(4, quad.data(), nullptr, 4, &nt, &err) == TDVCG_EINVAL);
    CHECK(tdvcg_delaunay(4, quad.data(), tri, 4, nullptr, &err) == TDVCG_EINVAL);
    CHECK(tdvcg_delaunay(size_t(INT32_MAX) + 1, quad.data(), tri, 4, &nt, &err) ==
          TDVCG_EINVAL);
  }
  CHECK(tri[0] == -9);
}

TEST_CASE("lsq: overdetermined line fit with a known solution", "[bridge]") {
  // Fit y = p + q t to (t, y) = (0,1), (1,3), (2,2), (3,5).  Normal
  // equations [4 6; 6 14] [p q]^T = [11 22]^T, determinant 20:
  // p = (11*14 - 6*22)/20 = 1.1,  q = (4*22 - 6*11)/20 = 1.1.
  // The entry (3,1) = 3 is given as two triplets 1 + 2 (summed).
  const int32_t rows[] = {0, 0, 1, 1, 2, 2, 3, 3, 3};
  const int32_t cols[] = {0, 1, 0, 1, 0, 1, 0, 1, 1};
  const double vals[] = {1, 0, 1, 1, 1, 2, 1, 1, 2};
  const double b[] = {1, 3, 2, 5};
  double x[2];
  tdvcg_error err;
  REQUIRE(tdvcg_lsq_solve(4, 2, 9, rows, cols, vals, b, 0.0, x, &err) == TDVCG_OK);
  CHECK(x[0] == Approx(1.1).epsilon(1e-14));
  CHECK(x[1] == Approx(1.1).epsilon(1e-14));
}

TEST_CASE("lsq: damping selects the small solution of a rank-deficient system",
          "[bridge]") {
  // One equation x0 + x1 = 2 in two unknowns.  The damped solution is
  // x = A^T (A A^T + d)^-1 b = (1,1) * 2 / (2 + d), which tends to the
  // minimum-norm solution (1,1) as d -> 0.  The normal matrix has condition
  // number (2 + d)/d, so the tolerance is a few (2/d) eps.
  const int32_t rows[] = {0, 0};
  const int32_t cols[] = {0, 1};
  const double vals[] = {1, 1};
  const double b[] = {2};
  tdvcg_error err;
  for (double d : {1.0, 1e-3, 1e-8}) {
    double x[2];
    REQUIRE(tdvcg_lsq_solve(1, 2, 2, rows, cols, vals, b, d, x, &err) == TDVCG_OK);
    const double want = 2.0 / (2.0 + d);
    CHECK(x[0] == Approx(want).epsilon(10 * (2 / d) * 2.2e-16));
    CHECK(x[1] == Approx(want).epsilon(10 * (2 / d) * 2.2e-16));
  }
  // A column A never mentions gets exactly 0 once damped: its normal
  // equation is d x2 = 0.
  double x3[3];
  REQUIRE(tdvcg_lsq_solve(1, 3, 2, rows, cols, vals, b, 0.5, x3, &err) == TDVCG_OK);
  CHECK(x3[2] == 0.0);
  CHECK(x3[0] == Approx(2.0 / 2.5));
}

TEST_CASE("lsq: a consistent sparse chain of 2000 unknowns is solved exactly",
          "[bridge]") {
  // Rows x_i - x_{i+1} = x*_i - x*_{i+1} plus an anchor x_0 = x*_0: full
  // column rank, consistent, so the least-squares solution is x* itself
  // (up to round-off grown by the chain's condition number ~ n^2).
  const int32_t n = 2000, m = n;
  std::vector<int32_t> rows, cols;
  std::vector<double> vals, b(m), xs(n), x(n);
  for (int32_t i = 0; i < n; ++i) xs[i] = std::sin(0.01 * i) + 0.001 * i;
  rows.push_back(0), cols.push_back(0), vals.push_back(1), b[0] = xs[0];
  for (int32_t i = 0; i + 1 < n; ++i) {
    rows.push_back(i + 1), cols.push_back(i), vals.push_back(1);
    rows.push_back(i + 1), cols.push_back(i + 1), vals.push_back(-1);
    b[i + 1] = xs[i] - xs[i + 1];
  }
  tdvcg_error err;
  REQUIRE(tdvcg_lsq_solve(m, n, vals.size(), rows.data(), cols.data(), vals.data(),
                          b.data(), 0.0, x.data(), &err) == TDVCG_OK);
  double worst = 0;
  for (int32_t i = 0; i < n; ++i) worst = std::max(worst, std::fabs(x[i] - xs[i]));
  CHECK(worst < 1e-8);
}

TEST_CASE("lsq: a free gauge is numerically singular unless damped", "[bridge]") {
  // Weighted differences x_i - x_j on the edges of a 20 x 20 triangulated
  // grid, no anchor: the constants are a null space of A.  Round-off leaves
  // a last LDLT pivot ~1e-15 relative instead of 0, caught by the pivot
  // ratio test.  Damped, the solution is the one orthogonal to the null
  // space: A^T b is orthogonal to the constants and (N + d I) maps that
  // subspace to itself, so sum(x) = 0 up to round-off.
  const int W = 20, n = W * W;
  std::vector<int32_t> rows, cols;
  std::vector<double> vals, b;
  int32_t row = 0;
  for (int i = 0; i < W; ++i)
    for (int j = 0; j < W; ++j) {
      const int nb[3][2] = {{i + 1, j}, {i, j + 1}, {i + 1, j + 1}};
      for (const auto &q : nb) {
        if (q[0] >= W || q[1] >= W) continue;
        const double w = 1 + 0.37 * std::sin(1.3 * row);
        rows.push_back(row), cols.push_back(i * W + j), vals.push_back(w);
        rows.push_back(row), cols.push_back(q[0] * W + q[1]), vals.push_back(-w);
        b.push_back(std::cos(row));
        ++row;
      }
    }
  std::vector<double> x(n, -7.0);
  tdvcg_error err;
  CHECK(tdvcg_lsq_solve(row, n, vals.size(), rows.data(), cols.data(), vals.data(),
                        b.data(), 0.0, x.data(), &err) == TDVCG_ENOCONV);
  CHECK(std::string(err.msg).find("lsq: normal matrix numerically singular") == 0);
  CHECK(x[0] == -7.0);
  REQUIRE(tdvcg_lsq_solve(row, n, vals.size(), rows.data(), cols.data(), vals.data(),
                          b.data(), 1e-6, x.data(), &err) == TDVCG_OK);
  double sum = 0, norm = 0;
  for (double v : x) sum += v, norm += std::fabs(v);
  CHECK(std::fabs(sum) < 1e-8 * norm);
}

TEST_CASE("lsq: every status", "[bridge]") {
  const int32_t rows[] = {0, 0};
  const int32_t cols[] = {0, 1};
  const double vals[] = {1, 1};
  const double b[] = {2};
  double x[2] = {-7, -7};
  tdvcg_error err;
  SECTION("singular without damping: ENOCONV") {
    // A^T A = [1 1; 1 1]: the second LDLT pivot is 1 - 1*1 = 0 exactly.
    CHECK(tdvcg_lsq_solve(1, 2, 2, rows, cols, vals, b, 0.0, x, &err) == TDVCG_ENOCONV);
    CHECK(std::string(err.msg).find("lsq: LDLT") == 0);
    // An unknown no row mentions: a structurally zero pivot.
    CHECK(tdvcg_lsq_solve(1, 2, 1, rows, cols, vals, b, 0.0, x, &err) == TDVCG_ENOCONV);
  }
  SECTION("finite input whose normal matrix overflows: ENOCONV") {
    // A = 1e200 [1 1; 1 -1]: A^T A has entries 2e400 = inf and
    // 1e400 - 1e400 = inf - inf = NaN; the solution is not finite.
    const int32_t r[] = {0, 0, 1, 1}, c[] = {0, 1, 0, 1};
    const double v[] = {1e200, 1e200, 1e200, -1e200}, bb[] = {1, 1};
    CHECK(tdvcg_lsq_solve(2, 2, 4, r, c, v, bb, 0.0, x, &err) == TDVCG_ENOCONV);
    CHECK(std::string(err.msg) == "lsq: normal matrix not finite (A^T A overflows)");
  }
  SECTION("finite factorisation, solution beyond DBL_MAX: ENOCONV") {
    // A = [1e-160], b = [1e300]: N = 1e-320 (subnormal, finite), A^T b =
    // 1e140, x = 1e460 overflows.
    const int32_t r[] = {0}, c[] = {0};
    const double v[] = {1e-160}, bb[] = {1e300};
    CHECK(tdvcg_lsq_solve(1, 1, 1, r, c, v, bb, 0.0, x, &err) == TDVCG_ENOCONV);
    CHECK(std::string(err.msg) == "lsq: x[0] not finite");
  }
  SECTION("invalid arguments: EINVAL") {
    const int32_t bad_row[] = {0, 1}, bad_col[] = {0, -1};
    CHECK(tdvcg_lsq_solve(1, 2, 2, bad_row, cols, vals, b, 0.0, x, &err) == TDVCG_EINVAL);
    CHECK(std::string(err.msg) == "lsq: triplet 1 at (1, 1) outside 1 x 2");
    CHECK(tdvcg_lsq_solve(1, 2, 2, rows, bad_col, vals, b, 0.0, x, &err) == TDVCG_EINVAL);
    const double nan_val[] = {1, NAN}, nan_b[] = {INFINITY};
    CHECK(tdvcg_lsq_solve(1, 2, 2, rows, cols, nan_val, b, 0.0, x, &err) == TDVCG_EINVAL);
    CHECK(tdvcg_lsq_solve(1, 2, 2, rows, cols, vals, nan_b, 0.0, x, &err) == TDVCG_EINVAL);
    CHECK(tdvcg_lsq_solve(1, 2, 2, rows, cols, vals, b, -1.0, x, &err) == TDVCG_EINVAL);
    CHECK(tdvcg_lsq_solve(1, 2, 2, rows, cols, vals, b, NAN, x, &err) == TDVCG_EINVAL);
    CHECK(tdvcg_lsq_solve(-1, 2, 2, rows, cols, vals, b, 0.0, x, &err) == TDVCG_EINVAL);
    CHECK(tdvcg_lsq_solve(1, 0, 2, rows, cols, vals, b, 0.0, x, &err) == TDVCG_EINVAL);
    CHECK(tdvcg_lsq_solve(1, 2, 2, nullptr, cols, vals, b, 0.0, x, &err) == TDVCG_EINVAL);
    CHECK(tdvcg_lsq_solve(1, 2, 2, rows, cols, vals, nullptr, 0.0, x, &err) == TDVCG_EINVAL);
    CHECK(tdvcg_lsq_solve(1, 2, 2, rows, cols, vals, b, 0.0, nullptr, nullptr) ==
          TDVCG_EINVAL);
  }
  CHECK(x[0] == -7);  // untouched by every failure
  CHECK(x[1] == -7);
}
