// The geometric traits table filled from the bridge (tdv_geom_cgal): every
// pointer for the four mode combinations, the modes really differ, and the
// bridge's status codes arrive as the core's codes with the message kept.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

extern "C" {
#include "tdv/tdv_geom.h"
}

namespace {

tdv_geom table(tdv_predicates p, tdv_constructions c) {
  tdv_geom g;
  tdv_geom_cgal(&g, p, c);
  return g;
}

}  // namespace

TEST_CASE("geom table: every pointer filled for the four modes", "[bridge]") {
  for (tdv_predicates p : {TDV_PREDICATES_EXACT, TDV_PREDICATES_NAIVE})
    for (tdv_constructions c : {TDV_CONSTRUCTIONS_DOUBLE, TDV_CONSTRUCTIONS_EXACT}) {
      const tdv_geom g = table(p, c);
      CHECK(g.predicates == p);
      CHECK(g.constructions == c);
      CHECK(g.orient2d != nullptr);
      CHECK(g.incircle != nullptr);
      CHECK(g.circumcenter != nullptr);
      CHECK(g.delaunay != nullptr);
      CHECK(g.lsq_solve != nullptr);
      CHECK(g.ldlt_alloc != nullptr);
      CHECK(g.ldlt_free != nullptr);
      CHECK(g.ldlt_solve != nullptr);
      // Every mode agrees where double arithmetic is exact.
      const double a[2] = {0, 0}, b[2] = {1, 0}, c2[2] = {0, 1}, d[2] = {0.25, 0.25};
      CHECK(g.orient2d(a, b, c2) == 1);
      CHECK(g.incircle(a, b, c2, d) == 1);
      double o[2];
      REQUIRE(g.circumcenter(a, b, c2, o, nullptr) == TDV_OK);
      CHECK(o[0] == 0.5);
      CHECK(o[1] == 0.5);
    }
}

TEST_CASE("geom table: out-of-range modes select the defaults", "[bridge]") {
  const tdv_geom g = table(static_cast<tdv_predicates>(7), static_cast<tdv_constructions>(9));
  CHECK(g.predicates == TDV_PREDICATES_EXACT);
  CHECK(g.constructions == TDV_CONSTRUCTIONS_DOUBLE);
}

TEST_CASE("geom table: the modes select different functions", "[bridge]") {
  // The in-circle input documented in test_bridge.cpp: exact -1, naive +1.
  const double a[2] = {0x1p-1, 0x1.0000000000001p-1};
  const double b[2] = {12.0, 0.5}, c[2] = {0.5, 12.0};
  const double d[2] = {0x1.0000000000005p-1, 0x1.ffffffffffff8p-2};
  CHECK(table(TDV_PREDICATES_EXACT, TDV_CONSTRUCTIONS_DOUBLE).incircle(a, b, c, d) == -1);
  CHECK(table(TDV_PREDICATES_NAIVE, TDV_CONSTRUCTIONS_DOUBLE).incircle(a, b, c, d) == +1);
  // Orientation 2^-53 off the line y = x (test_bridge.cpp): exact -1, naive 0.
  const double p[2] = {0x1.0000000000001p-1, 0x1p-1}, q[2] = {12, 12}, r[2] = {24, 24};
  CHECK(table(TDV_PREDICATES_EXACT, TDV_CONSTRUCTIONS_DOUBLE).orient2d(p, q, r) == -1);
  CHECK(table(TDV_PREDICATES_NAIVE, TDV_CONSTRUCTIONS_DOUBLE).orient2d(p, q, r) == 0);
  // A tiny proper triangle: degenerate in double (2 cross underflows), exact
  // centre (2^-601, 2^-601).
  const double t0[2] = {0, 0}, t1[2] = {0x1p-600, 0}, t2[2] = {0, 0x1p-600};
  double o[2];
  CHECK(table(TDV_PREDICATES_EXACT, TDV_CONSTRUCTIONS_DOUBLE).circumcenter(t0, t1, t2, o, nullptr) ==
        TDV_EDEGEN);
  REQUIRE(table(TDV_PREDICATES_EXACT, TDV_CONSTRUCTIONS_EXACT).circumcenter(t0, t1, t2, o, nullptr) ==
          TDV_OK);
  CHECK(o[0] == 0x1p-601);
}

TEST_CASE("geom table: bridge status codes map to core codes with the message",
          "[bridge]") {
  const tdv_geom g = table(TDV_PREDICATES_EXACT, TDV_CONSTRUCTIONS_EXACT);
  tdv_err err;
  double o[2];
  SECTION("collinear circumcentre: TDV_EDEGEN") {
    const double a[2] = {0, 0}, b[2] = {1, 1}, c[2] = {2, 2};
    CHECK(g.circumcenter(a, b, c, o, &err) == TDV_EDEGEN);
    CHECK(err.code == TDV_EDEGEN);
    CHECK(std::string(err.msg) ==
          "geom: circumcenter: points exactly collinear (TDVCG_EDEGENERATE)");
    CHECK(std::string(err.file).find("geom_cgal.c") != std::string::npos);
  }
  SECTION("non-finite input: TDV_EINVAL") {
    const double a[2] = {NAN, 0}, b[2] = {1, 0}, c[2] = {0, 1};
    CHECK(g.circumcenter(a, b, c, o, &err) == TDV_EINVAL);
    CHECK(std::string(err.msg).find("geom: circumcenter: non-finite") == 0);
  }
  SECTION("Delaunay buffer too small: TDV_ERANGE with the needed count") {
    const double xy[] = {4, 0, 2, 1, 0, 0, 2, -1};
    int32_t tri[3];
    size_t nt = 0;
    CHECK(g.delaunay(4, xy, tri, 1, &nt, &err) == TDV_ERANGE);
    CHECK(nt == 2);
    CHECK(std::string(err.msg).find("geom: delaunay:") == 0);
    const double dup[] = {0, 0, 1, 0, 0, 0};
    CHECK(g.delaunay(3, dup, tri, 1, &nt, &err) == TDV_EDEGEN);
  }
  SECTION("singular least squares: TDV_ENOCONV; bad index: TDV_EINVAL") {
    const int32_t rows[] = {0, 0}, cols[] = {0, 1};
    const double vals[] = {1, 1}, b[] = {2};
    double x[2];
    CHECK(g.lsq_solve(1, 2, 2, rows, cols, vals, b, 0.0, x, &err) == TDV_ENOCONV);
    CHECK(std::string(err.msg).find("geom: lsq:") == 0);
    const int32_t bad[] = {0, 5};
    CHECK(g.lsq_solve(1, 2, 2, rows, bad, vals, b, 0.0, x, &err) == TDV_EINVAL);
    REQUIRE(g.lsq_solve(1, 2, 2, rows, cols, vals, b, 1.0, x, nullptr) == TDV_OK);
    CHECK(x[0] == Approx(2.0 / 3.0));  // 2 / (2 + d), d = 1
  }
}

TEST_CASE("geom table: the LDLT solves an SPD block system and refuses an indefinite one",
          "[bridge]") {
  // Two points, blocks (xx, xy, yx, yy): the diagonal blocks 2 I, the
  // coupling -I, so x and y each see [[2, -1], [-1, 2]] (eigenvalues 1, 3).
  // b = (1, 0, 1, 3) interleaved: x = (1, 1) and y = (1, 2) solve it
  // (2 - 1 = 1, -1 + 2 = 1; 2 - 2 = 0, -1 + 4 = 3).
  const tdv_geom g = table(TDV_PREDICATES_EXACT, TDV_CONSTRUCTIONS_DOUBLE);
  const int32_t ptr[3] = {0, 2, 4}, cols[4] = {0, 1, 0, 1};
  const double spd[16] = {2, 0, 0, 2, -1, 0, 0, -1, -1, 0, 0, -1, 2, 0, 0, 2};
  const double b[4] = {1, 0, 1, 3};
  tdv_err err{};
  tdv_ldlt *h = g.ldlt_alloc(&err);
  REQUIRE(h);
  double x[4] = {0, 0, 0, 0};
  REQUIRE(g.ldlt_solve(h, 2, ptr, cols, spd, b, x, &err) == TDV_OK);
  const double want[4] = {1, 1, 1, 2};
  for (int k = 0; k < 4; k++) CHECK(x[k] == Approx(want[k]).margin(1e-15));
  // Coupling -2 I: [[1, -2], [-2, 1]] has the eigenvalue -1.  The LDLT
  // factorises it (pivots 1, -3) but says it is not positive definite.
  const double indefinite[16] = {1, 0, 0, 1, -2, 0, 0, -2, -2, 0, 0, -2, 1, 0, 0, 1};
  double keep[4] = {7, 7, 7, 7};
  CHECK(g.ldlt_solve(h, 2, ptr, cols, indefinite, b, keep, &err) == TDV_EDEGEN);
  CHECK(std::string(err.msg).find("not SPD") != std::string::npos);
  for (double v : keep) CHECK(v == 7);
  g.ldlt_free(h);
  g.ldlt_free(nullptr);
}
