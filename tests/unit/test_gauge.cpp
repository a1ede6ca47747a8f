// test_gauge.cpp -- the gauge map (tdv_gauge.h): a translated, rotated and
// scaled patch is mapped back onto its previous positions, the map's
// parts against closed forms, the refused reflection, and the errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "mesh_fixtures.h"
extern "C" {
#include "tdv/tdv_gauge.h"
}

namespace {
const double pi = std::acos(-1.0);

double wobble(int k) {  // deterministic numbers in [-1, 1]
  double v = k * 0.6180339887498949;
  return 2.0 * (v - std::floor(v)) - 1.0;
}

// A perturbed 7 x 6 lattice (so that no symmetry makes the rotation
// ambiguous), its positions kept as the "previous" step.
struct patch {
  tdvt::mesh_ptr m;
  std::vector<double> xp, yp;
  patch() {
    tdvt::tri_list t = tdvt::lattice(7, 6, 1.0);
    for (size_t k = 0; k < t.xy.size(); k++) t.xy[k] += 0.1 * wobble((int)k);
    m = tdvt::build(t);
    xp.assign(m->x, m->x + m->nv);
    yp.assign(m->y, m->y + m->nv);
  }
  // Move the current positions by x -> s R(a) x + (tx, ty).
  void move(double s, double a, double tx, double ty) {
    for (tdv_idx v = 0; v < m->nv; v++) {
      double x = m->x[v], y = m->y[v];
      m->x[v] = s * (std::cos(a) * x - std::sin(a) * y) + tx;
      m->y[v] = s * (std::sin(a) * x + std::cos(a) * y) + ty;
    }
  }
};
} // namespace

TEST_CASE("total area: sum of signed face areas", "[unit][gauge]") {
  // 4 x 3 unit lattice: 2 (3)(2) = 12 equilateral faces of area sqrt(3)/4.
  tdvt::mesh_ptr m = tdvt::build(tdvt::lattice(4, 3, 1.0));
  REQUIRE(m);
  CHECK(tdv_gauge_total_area(m.get(), m->x, m->y) ==
        Approx(12 * std::sqrt(3.0) / 4).epsilon(1e-15));
}

TEST_CASE("a moved patch is mapped back onto its previous positions",
          "[unit][gauge]") {
  // Current = s0 R(a0) prev + t.  The map must undo it: the area ratio gives
  // s = sqrt(A_prev / (s0^2 A_prev)) = 1/s0, the means give the
  // translation, and the Procrustes angle is -a0 (for an exact similarity
  // the centred sets satisfy a_i = s0 R(a0) b_i, so C/D = tan(-a0)).
  for (double a0 : {0.3, -2.0, 3.0}) {
    patch p;
    REQUIRE(p.m);
    p.move(1.7, a0, 5.0, -3.0);
    tdv_gauge_map g{};
    REQUIRE(tdv_gauge_apply(p.m.get(), p.xp.data(), p.yp.data(), &g, nullptr) == TDV_OK);
    CHECK(g.scale == Approx(1 / 1.7).epsilon(1e-14));
    CHECK(std::remainder(g.angle + a0, 2 * pi) == Approx(0.0).margin(1e-14));
    for (tdv_idx v = 0; v < p.m->nv; v++) {
      CHECK(p.m->x[v] == Approx(p.xp[v]).margin(1e-13));
      CHECK(p.m->y[v] == Approx(p.yp[v]).margin(1e-13));
    }
  }
}

TEST_CASE("gauge of a deformed patch: equal area, equal mean, best rotation",
          "[unit][gauge]") {
  patch p;
  REQUIRE(p.m);
  // A non-rigid change (as flattening makes): per-vertex wiggles plus a
  // rotation, a dilation and a drift.
  for (tdv_idx v = 0; v < p.m->nv; v++) {
    p.m->x[v] += 0.01 * wobble(v + 500);
    p.m->y[v] += 0.01 * wobble(v + 900);
  }
  p.move(1.05, 0.1, 0.2, 0.3);
  tdv_gauge_map g{};
  REQUIRE(tdv_gauge_apply(p.m.get(), p.xp.data(), p.yp.data(), &g, nullptr) == TDV_OK);
  const tdv_mesh *m = p.m.get();
  CHECK(tdv_gauge_total_area(m, m->x, m->y) ==
        Approx(tdv_gauge_total_area(m, p.xp.data(), p.yp.data())).epsilon(1e-14));
  double mx = 0, my = 0, mxp = 0, myp = 0;
  for (tdv_idx v = 0; v < m->nv; v++) {
    mx += m->x[v];
    my += m->y[v];
    mxp += p.xp[v];
    myp += p.yp[v];
  }
  CHECK(mx / m->nv == Approx(mxp / m->nv).margin(1e-13));
  CHECK(my / m->nv == Approx(myp / m->nv).margin(1e-13));
  // Optimal rotation: the misfit sum |x_i - p_i|^2 (means equal now) is
  // stationary and minimal in a further rotation t about the mean, i.e.
  // f(t) = sum |R(t) a_i - b_i|^2 has f(+-1e-4) > f(0), and its derivative
  // -2 sum a_i x b_i vanishes.
  double C = 0, D = 0;
  for (tdv_idx v = 0; v < m->nv; v++) {
    double ax = m->x[v] - mx / m->nv, ay = m->y[v] - my / m->nv;
    double bx = p.xp[v] - mxp / m->nv, by = p.yp[v] - myp / m->nv;
    C += ax * by - ay * bx;
    D += ax * bx + ay * by;
  }
  CHECK(std::fabs(C) <= 1e-12 * D);
  CHECK(D > 0);
}

TEST_CASE("gauge refuses a reflection and bad input, leaving positions alone",
          "[unit][gauge]") {
  patch p;
  REQUIRE(p.m);
  tdv_err err{};
  tdv_gauge_map g{};
  SECTION("mirrored current patch: total area < 0") {
    for (tdv_idx v = 0; v < p.m->nv; v++) p.m->x[v] = -p.m->x[v];
    std::vector<double> x(p.m->x, p.m->x + p.m->nv);
    CHECK(tdv_gauge_apply(p.m.get(), p.xp.data(), p.yp.data(), &g, &err) == TDV_EDEGEN);
    CHECK(std::string(err.msg).find("mirrored") != std::string::npos);
    for (tdv_idx v = 0; v < p.m->nv; v++) CHECK(p.m->x[v] == x[v]);
  }
  SECTION("mirrored previous positions") {
    for (double &y : p.yp) y = -y;
    CHECK(tdv_gauge_solve(p.m.get(), p.xp.data(), p.yp.data(), &g, &err) == TDV_EDEGEN);
  }
  SECTION("collapsed current patch: total area 0") {
    for (tdv_idx v = 0; v < p.m->nv; v++) p.m->y[v] = 0;
    CHECK(tdv_gauge_solve(p.m.get(), p.xp.data(), p.yp.data(), &g, &err) == TDV_EDEGEN);
  }
  SECTION("scale not finite: TDV_ERANGE") {
    // A_prev ~ 1e301 (coordinates x 1e150), A_cur ~ 1e-19 (x 1e-10): the
    // ratio 1e320 overflows.
    for (double &x : p.xp) x *= 1e150;
    for (double &y : p.yp) y *= 1e150;
    p.move(1e-10, 0, 0, 0);
    CHECK(tdv_gauge_solve(p.m.get(), p.xp.data(), p.yp.data(), &g, &err) == TDV_ERANGE);
    CHECK(std::string(err.msg).find("scale") != std::string::npos);
  }
  SECTION("image not finite: TDV_ERANGE naming the vertex, nothing moved") {
    // The current patch squashed by diag(1e160, 1e-160) keeps its area
    // (~30), so s = sqrt(A_prev / A_cur) ~ 3e149 is finite with A_prev ~
    // 1e301, but s |x - c2| ~ 3e149 x 3e160 overflows.
    for (double &x : p.xp) x *= 1e150;
    for (double &y : p.yp) y *= 1e150;
    for (tdv_idx v = 0; v < p.m->nv; v++) {
      p.m->x[v] *= 1e160;
      p.m->y[v] *= 1e-160;
    }
    std::vector<double> x(p.m->x, p.m->x + p.m->nv), y(p.m->y, p.m->y + p.m->nv);
    CHECK(tdv_gauge_apply(p.m.get(), p.xp.data(), p.yp.data(), &g, &err) == TDV_ERANGE);
    CHECK(std::string(err.msg).find("vertex") != std::string::npos);
    for (tdv_idx v = 0; v < p.m->nv; v++) CHECK((p.m->x[v] == x[v] && p.m->y[v] == y[v]));
  }
  SECTION("non-finite or NULL input: TDV_EINVAL") {
    p.xp[2] = std::numeric_limits<double>::quiet_NaN();
    CHECK(tdv_gauge_solve(p.m.get(), p.xp.data(), p.yp.data(), &g, &err) == TDV_EINVAL);
    CHECK(tdv_gauge_solve(p.m.get(), nullptr, p.yp.data(), &g, &err) == TDV_EINVAL);
  }
}
