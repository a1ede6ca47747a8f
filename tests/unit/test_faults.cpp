// test_faults.cpp -- the codes no input can cause (TDV_EBRIDGE, TDV_EGSL,
// TDV_EINTERNAL), reached through the real code paths by fault injection
// (tdv_test_fail): each is returned with its module's message, the state is
// the one documented for that code, and the injection is one-shot, so the
// same call succeeds again.  Also: tdv_strerror names every code.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <set>
#include <string>
#include <vector>

extern "C" {
#include <gsl/gsl_errno.h>

#include "tdv/tdv_geom.h"
#include "tdv/tdv_ltc.h"
#include "tdv/tdv_meanfield.h"
#include "tdv/tdv_status.h"
}

namespace {

bool starts_with(const char *s, const char *prefix) {
  return std::strncmp(s, prefix, std::strlen(prefix)) == 0;
}

} // namespace

TEST_CASE("faults: tdv_strerror names all 12 codes distinctly", "[unit][faults]") {
  const char *const expected[TDV_STATUS_COUNT] = {
      "TDV_OK",    "TDV_EINVAL",  "TDV_ENOMEM", "TDV_ERANGE", "TDV_EDEGEN", "TDV_ENOCONV",
      "TDV_ETOPO", "TDV_EPARSE", "TDV_EIO",    "TDV_EBRIDGE", "TDV_EGSL",  "TDV_EINTERNAL"};
  std::set<std::string> names;
  for (int k = 0; k < TDV_STATUS_COUNT; k++) {
    CHECK(std::string(tdv_strerror(static_cast<tdv_status>(k))) == expected[k]);
    names.insert(tdv_strerror(static_cast<tdv_status>(k)));
  }
  CHECK(names.size() == 12);
  CHECK(std::string(tdv_strerror(static_cast<tdv_status>(12))) == "TDV_(unknown status)");
  CHECK(std::string(tdv_strerror(static_cast<tdv_status>(-1))) == "TDV_(unknown status)");
}

TEST_CASE("faults: TDV_EBRIDGE through tdv_geom_cgal's circumcentre and Delaunay",
          "[unit][faults]") {
  tdv_geom g;
  tdv_geom_cgal(&g, TDV_PREDICATES_EXACT, TDV_CONSTRUCTIONS_DOUBLE);
  // Right triangle (0,0), (2,0), (0,2): circumcentre at the hypotenuse's
  // midpoint (1, 1).
  const double a[2] = {0, 0}, b[2] = {2, 0}, c[2] = {0, 2};
  double out[2] = {-7, -7};
  tdv_err err{};
  tdv_test_fail(TDV_EBRIDGE, 1);
  CHECK(g.circumcenter(a, b, c, out, &err) == TDV_EBRIDGE);
  CHECK(err.code == TDV_EBRIDGE);
  CHECK(std::string(err.msg) == "geom: injected fault (TDVCG_EINTERNAL)");
  out[0] = out[1] = -7;
  err = tdv_err{};
  CHECK(g.circumcenter(a, b, c, out, &err) == TDV_OK); // one-shot
  CHECK(out[0] == 1.0);
  CHECK(out[1] == 1.0);

  // The n-th call fails, not the first: unit square plus its centre (the
  // centre breaks the cocircular tie) gives four triangles.
  const double xy[10] = {0, 0, 1, 0, 1, 1, 0, 1, 0.5, 0.5};
  int32_t tri[3 * 8];
  size_t n_tri = 0;
  tdv_test_fail(TDV_EBRIDGE, 2);
  CHECK(g.delaunay(5, xy, tri, 8, &n_tri, &err) == TDV_OK);
  CHECK(n_tri == 4);
  err = tdv_err{};
  CHECK(g.delaunay(5, xy, tri, 8, &n_tri, &err) == TDV_EBRIDGE);
  CHECK(starts_with(err.msg, "geom: "));
  n_tri = 0;
  CHECK(g.delaunay(5, xy, tri, 8, &n_tri, &err) == TDV_OK);
  REQUIRE(n_tri == 4);
  // Canonical order: smallest id first, counter-clockwise, sorted.
  const std::vector<int32_t> expected = {0, 1, 4, 0, 4, 3, 1, 2, 4, 2, 3, 4};
  CHECK(std::vector<int32_t>(tri, tri + 12) == expected);

  // n = 0 turns an armed fault off.
  tdv_test_fail(TDV_EBRIDGE, 1);
  tdv_test_fail(TDV_EBRIDGE, 0);
  CHECK(g.circumcenter(a, b, c, out, &err) == TDV_OK);
}

TEST_CASE("faults: TDV_EINTERNAL through the LTC output check", "[unit][faults]") {
  // Equilateral triangle: q = 0 (an isotropic shape), largest angle pi/3.
  const double a[2] = {0, 0}, b[2] = {1, 0}, c[2] = {0.5, std::sqrt(3.0) / 2};
  const tdv_ltc sentinel = {-7.0, -7.0, -7.0, -7.0, -7};
  tdv_ltc l = sentinel;
  tdv_err err{};
  tdv_test_fail(TDV_EINTERNAL, 1);
  CHECK(tdv_ltc_triangle(a, b, c, nullptr, &l, &err) == TDV_EINTERNAL);
  CHECK(err.code == TDV_EINTERNAL);
  CHECK(std::string(err.msg) == "ltc: non-finite LTC");
  // *out untouched on failure
  CHECK((l.q == sentinel.q && l.psi == sentinel.psi && l.phi == sentinel.phi &&
         l.max_angle == sentinel.max_angle && l.angle_class == sentinel.angle_class));
  err = tdv_err{};
  CHECK(tdv_ltc_triangle(a, b, c, nullptr, &l, &err) == TDV_OK);
  CHECK(l.q == Approx(0.0).margin(1e-12));
  CHECK(l.max_angle == Approx(std::acos(-1.0) / 3).epsilon(1e-12));
}

TEST_CASE("faults: TDV_EGSL through the mean-field ODE driver", "[unit][faults]") {
  gsl_set_error_handler_off();
  tdv_meanfield_scene s;
  tdv_meanfield_scene_default(&s);
  s.seed = 1;
  s.duration = 0.5;
  s.output_dt = 0.1;
  const tdv_idx n = tdv_meanfield_time_count(&s);
  REQUIRE(n == 6);
  std::vector<double> t(n);
  tdv_meanfield_times(&s, t.data(), n);
  tdv_err err{};
  std::vector<tdv_meanfield_row> ref(n), rows(n);
  REQUIRE(tdv_meanfield_ode(&s, t.data(), n, ref.data(), &err) == TDV_OK);

  // The third driver step (t = 0.2 -> 0.3) reports failure after it ran
  // (the driver's t is then 0.3); rows[0..2] stay valid.
  tdv_test_fail(TDV_EGSL, 3);
  CHECK(tdv_meanfield_ode(&s, t.data(), n, rows.data(), &err) == TDV_EGSL);
  CHECK(err.code == TDV_EGSL);
  INFO(err.msg);
  CHECK(starts_with(err.msg, "meanfield: ode: gsl_odeiv2_driver_apply at t = 0.3: "));
  CHECK(std::string(err.msg).find(gsl_strerror(GSL_EFAILED)) != std::string::npos);
  CHECK(rows[0].q == Approx(s.q_init).epsilon(1e-12));
  for (int k = 0; k < 3; k++) {
    CHECK(rows[k].t == ref[k].t);
    CHECK(rows[k].q == ref[k].q);
    CHECK(rows[k].N == ref[k].N);
  }

  // One-shot: the same call succeeds and gives the same bytes as before.
  err = tdv_err{};
  CHECK(tdv_meanfield_ode(&s, t.data(), n, rows.data(), &err) == TDV_OK);
  CHECK(std::memcmp(rows.data(), ref.data(), n * sizeof rows[0]) == 0);
}
