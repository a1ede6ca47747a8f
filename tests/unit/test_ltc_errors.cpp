// test_ltc_errors.cpp -- every error tdv_ltc_triangle and tdv_ltc_faces
// return, the state they leave, and the exact versus double degeneracy
// tests.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "mesh_fixtures.h"
extern "C" {
#include "tdv/tdv_ltc.h"
}

namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();
const tdv_ltc kSentinel = {-7.0, -7.0, -7.0, -7.0, -7};

bool untouched(const tdv_ltc &l) {
  return l.q == kSentinel.q && l.psi == kSentinel.psi && l.phi == kSentinel.phi &&
         l.max_angle == kSentinel.max_angle && l.angle_class == kSentinel.angle_class;
}

// Status of tdv_ltc_triangle, with *l starting as the sentinel.
tdv_status run(const double a[2], const double b[2], const double c[2],
               const tdv_geom *g, tdv_ltc *l, tdv_err *err) {
  *l = kSentinel;
  return tdv_ltc_triangle(a, b, c, g, l, err);
}
} // namespace

TEST_CASE("ltc: non-finite corners are TDV_EINVAL", "[unit][ltc]") {
  const tdv_geom geo = tdvt::exact_geom();
  for (int k = 0; k < 6; k++)
    for (double bad : {kNaN, kInf, -kInf}) {
      double p[6] = {0, 0, 1, 0, 0, 1};
      p[k] = bad;
      tdv_ltc l;
      tdv_err err{};
      for (const tdv_geom *g : {(const tdv_geom *)nullptr, &geo}) {
        CHECK(run(p, p + 2, p + 4, g, &l, &err) == TDV_EINVAL);
        CHECK(err.code == TDV_EINVAL);
        CHECK(std::string(err.msg) == "ltc: non-finite corner coordinate");
        CHECK(untouched(l));
      }
    }
}

TEST_CASE("ltc: NULL arguments and an incomplete table are TDV_EINVAL", "[unit][ltc]") {
  const double a[2] = {0, 0}, b[2] = {1, 0}, c[2] = {0, 1};
  tdv_ltc l = kSentinel;
  tdv_err err{};
  CHECK(tdv_ltc_triangle(nullptr, b, c, nullptr, &l, &err) == TDV_EINVAL);
  CHECK(tdv_ltc_triangle(a, nullptr, c, nullptr, &l, &err) == TDV_EINVAL);
  CHECK(tdv_ltc_triangle(a, b, nullptr, nullptr, &l, &err) == TDV_EINVAL);
  CHECK(tdv_ltc_triangle(a, b, c, nullptr, nullptr, &err) == TDV_EINVAL);
  CHECK(std::string(err.msg) == "ltc: NULL corner or output");
  tdv_geom empty = tdvt::exact_geom();
  empty.orient2d = nullptr;
  CHECK(tdv_ltc_triangle(a, b, c, &empty, &l, &err) == TDV_EINVAL);
  CHECK(std::string(err.msg) == "ltc: geometry table without orient2d or dot_sign");
  CHECK(untouched(l));
  // The angle class needs the exact dot sign as much as the orientation.
  empty = tdvt::exact_geom();
  empty.dot_sign = nullptr;
  CHECK(tdv_ltc_triangle(a, b, c, &empty, &l, &err) == TDV_EINVAL);
  CHECK(untouched(l));
  // err may be NULL.
  CHECK(tdv_ltc_triangle(a, b, c, &empty, &l, nullptr) == TDV_EINVAL);
}

TEST_CASE("ltc: coincident and collinear corners are TDV_EDEGEN", "[unit][ltc]") {
  const tdv_geom geo = tdvt::exact_geom();
  const double o[2] = {0, 0}, x[2] = {1, 0}, y[2] = {0, 1}, x2[2] = {2, 0};
  tdv_ltc l;
  tdv_err err{};
  for (const tdv_geom *g : {(const tdv_geom *)nullptr, &geo}) {
    CHECK(run(o, o, y, g, &l, &err) == TDV_EDEGEN);
    CHECK(std::string(err.msg) == "ltc: corners 0 and 1 coincide");
    CHECK(run(o, y, y, g, &l, &err) == TDV_EDEGEN);
    CHECK(std::string(err.msg) == "ltc: corners 1 and 2 coincide");
    CHECK(run(y, x, y, g, &l, &err) == TDV_EDEGEN);
    CHECK(std::string(err.msg) == "ltc: corners 0 and 2 coincide");
    CHECK(run(o, o, o, g, &l, &err) == TDV_EDEGEN);
    CHECK(run(o, x, x2, g, &l, &err) == TDV_EDEGEN);
    CHECK(untouched(l));
  }
  CHECK(run(o, x, x2, &geo, &l, &err) == TDV_EDEGEN);
  CHECK(std::string(err.msg) == "ltc: corners collinear (exact orientation 0)");
  CHECK(run(o, x, x2, nullptr, &l, &err) == TDV_EDEGEN);
  CHECK(std::string(err.msg) == "ltc: corners collinear (double cross product 0)");
}

TEST_CASE("ltc: the exact and the double degeneracy tests differ", "[unit][ltc]") {
  const tdv_geom geo = tdvt::exact_geom();
  tdv_ltc l;
  tdv_err err{};
  // (0.5, 0.5 + 2^-53), (12, 12), (24, 24): not collinear (exact det
  // 3 * 2^-53 != 0), but b - a rounds to (11.5, 11.5), parallel to c - b, so
  // the double cross product is 0.
  const double a[2] = {0.5, 0x1.0000000000001p-1}, b[2] = {12, 12}, c[2] = {24, 24};
  CHECK(run(a, b, c, &geo, &l, &err) == TDV_OK);
  CHECK(l.q == 1.0); // a needle at double precision: finite, no NaN
  CHECK(std::isfinite(l.psi));
  CHECK(std::isfinite(l.phi));
  CHECK(std::isfinite(l.max_angle));
  CHECK(run(a, b, c, nullptr, &l, &err) == TDV_EDEGEN);
  // Three points with x = 3y exactly (exactly collinear), whose rounded
  // differences give a nonzero double cross product (3.55e-15).
  const double p[2] = {0x1.d6692315c6bdbp-23, 0x1.399b6cb92f292p-24};
  const double q[2] = {0x1.8d0561c96c107p-18, 0x1.08ae4130f2b5ap-19};
  const double r[2] = {0x1.f9039c46b9adcp+23, 0x1.50ad12d9d11e8p+22};
  REQUIRE(p[0] == 3 * p[1]);
  REQUIRE(q[0] == 3 * q[1]);
  REQUIRE(r[0] == 3 * r[1]);
  CHECK(run(p, q, r, &geo, &l, &err) == TDV_EDEGEN);
  CHECK(run(p, q, r, nullptr, &l, &err) == TDV_OK);
  CHECK(std::isfinite(l.q));
}

TEST_CASE("ltc: corners near the double range stay finite", "[unit][ltc]") {
  // Differences of corners near +-DBL_MAX overflow unless halved first.
  const double big = std::numeric_limits<double>::max();
  const double a[2] = {-big, -big}, b[2] = {big, -big}, c[2] = {-big, big};
  tdv_ltc l;
  REQUIRE(run(a, b, c, nullptr, &l, nullptr) == TDV_OK);
  CHECK(l.q == Approx(0.5).epsilon(1e-15)); // right isosceles
  CHECK(l.max_angle == Approx(std::acos(0.0)).epsilon(1e-15));
  // Subnormal corners: the power-of-two scaling brings them up exactly.
  const double t = std::numeric_limits<double>::denorm_min();
  const double u[2] = {0, 0}, v[2] = {4 * t, 0}, w[2] = {0, 4 * t};
  REQUIRE(run(u, v, w, nullptr, &l, nullptr) == TDV_OK);
  CHECK(l.q == Approx(0.5).epsilon(1e-15));
}

TEST_CASE("ltc_faces: errors name the face: earlier faces are written", "[unit][ltc]") {
  tdv_err err{};
  std::vector<tdv_ltc> out(8, kSentinel);
  CHECK(tdv_ltc_faces(nullptr, nullptr, out.data(), &err) == TDV_EINVAL);
  CHECK(std::string(err.msg) == "ltc: NULL mesh or output");
  // Kite a, b, c, d with face 1 = (b, a, d) flattened onto the line ab: the
  // mesh builds (topology only) and face 1 is degenerate.
  const double a[2] = {0, 0}, b[2] = {2, 0}, c[2] = {1, 1}, d[2] = {3, 0};
  tdvt::mesh_ptr m = tdvt::build(tdvt::kite(a, b, c, d));
  REQUIRE(m);
  CHECK(tdv_ltc_faces(m.get(), nullptr, nullptr, &err) == TDV_EINVAL);
  tdv_geom empty = tdvt::exact_geom();
  empty.orient2d = nullptr;
  CHECK(tdv_ltc_faces(m.get(), &empty, out.data(), &err) == TDV_EINVAL);
  const tdv_geom geo = tdvt::exact_geom();
  CHECK(tdv_ltc_faces(m.get(), &geo, out.data(), &err) == TDV_EDEGEN);
  CHECK(err.code == TDV_EDEGEN);
  CHECK(std::string(err.msg) == "ltc: face 1: corners collinear (exact orientation 0)");
  // Face 0 = (a, b, c) is the right isosceles triangle: written.
  CHECK(out[0].q == Approx(0.5).epsilon(1e-15));
  CHECK(untouched(out[1]));
  // A non-finite vertex position: TDV_EINVAL naming the face.
  m->x[2] = kNaN;
  CHECK(tdv_ltc_faces(m.get(), &geo, out.data(), &err) == TDV_EINVAL);
  CHECK(std::string(err.msg) == "ltc: face 0: non-finite corner coordinate");
}
