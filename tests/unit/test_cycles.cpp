// test_cycles.cpp -- the T1 cycles of the faces and the mean of their
// minimum q (tdv_cycles.h): a kite flipped, reshaped and flipped back, with
// closed-form q of its triangles; faces of t = 0 open no cycle; errors leave
// the tracker alone; the q-only LTC path equals the full one.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <string>

#include "mesh_fixtures.h"
extern "C" {
#include "tdv/tdv_cycles.h"
#include "tdv/tdv_ltc.h"
}

namespace {
struct cycles_free {
  void operator()(tdv_cycles *c) const { tdv_cycles_free(c); }
};
using cycles_ptr = std::unique_ptr<tdv_cycles, cycles_free>;

int64_t completed(const tdv_cycles *c, double *mean) {
  int64_t n = 0;
  tdv_cycles_result(c, &n, mean);
  return n;
}
} // namespace

TEST_CASE("cycles: the minimum q between the flips that recreate a face", "[unit][cycles]") {
  // The square kite a = (0, 0), b = (2, 0), c = (1, 1), d = (1, -1): both
  // faces, before and after the flip of ab, are right isosceles, q = 1/2
  // (tdv_ltc.h).  After the flip face 0 = (d, c, a) and face 1 = (c, d, b)
  // (tdv_mesh_flip).  Moving a to (1 - sqrt 3, 0) makes face 0 equilateral
  // (side 2), q = 0, and leaves face 1 at 1/2.  So the cycles that the first
  // flip opens close at the flip back with minima 0 and 1/2: mean 1/4.
  const double a[2] = {0, 0}, b[2] = {2, 0}, c[2] = {1, 1}, d[2] = {1, -1};
  tdv_geom geo = tdvt::exact_geom();
  tdvt::mesh_ptr m = tdvt::build(tdvt::kite(a, b, c, d));
  REQUIRE(m);
  tdvt::mesh_ptr before(tdv_mesh_clone(m.get(), nullptr));
  cycles_ptr cy(tdv_cycles_alloc(m->nf, nullptr));
  REQUIRE(cy);
  double mean = -1;

  // A step without flips: the faces of t = 0 have no open cycle.
  REQUIRE(tdv_cycles_step(cy.get(), before.get(), m.get(), &geo, nullptr) == TDV_OK);
  CHECK(completed(cy.get(), &mean) == 0);
  CHECK(mean == 0.0);

  // Step 1 flips ab: both faces recreated, cycles open at q = 1/2.
  REQUIRE(tdv_mesh_flip(m.get(), 0, &geo, nullptr) == TDV_OK);
  REQUIRE(tdv_cycles_step(cy.get(), before.get(), m.get(), &geo, nullptr) == TDV_OK);
  CHECK(completed(cy.get(), &mean) == 0);

  // Step 2 reshapes face 0 to equilateral, step 3 back to right isosceles.
  before.reset(tdv_mesh_clone(m.get(), nullptr));
  m->x[0] = 1 - std::sqrt(3.0);
  REQUIRE(tdv_cycles_step(cy.get(), before.get(), m.get(), &geo, nullptr) == TDV_OK);
  before.reset(tdv_mesh_clone(m.get(), nullptr));
  m->x[0] = 0;
  REQUIRE(tdv_cycles_step(cy.get(), before.get(), m.get(), &geo, nullptr) == TDV_OK);
  CHECK(completed(cy.get(), &mean) == 0);

  // Step 4 flips back: both cycles close.
  before.reset(tdv_mesh_clone(m.get(), nullptr));
  REQUIRE(tdv_mesh_flip(m.get(), 0, &geo, nullptr) == TDV_OK);
  REQUIRE(tdv_cycles_step(cy.get(), before.get(), m.get(), &geo, nullptr) == TDV_OK);
  CHECK(completed(cy.get(), &mean) == 2);
  CHECK(mean == Approx(0.25).margin(1e-15));

  // Step 5 flips again: the cycles opened at step 4 (q = 1/2 throughout)
  // close, and the mean of the four minima is (0 + 1/2 + 1/2 + 1/2) / 4.
  before.reset(tdv_mesh_clone(m.get(), nullptr));
  REQUIRE(tdv_mesh_flip(m.get(), 0, &geo, nullptr) == TDV_OK);
  REQUIRE(tdv_cycles_step(cy.get(), before.get(), m.get(), &geo, nullptr) == TDV_OK);
  CHECK(completed(cy.get(), &mean) == 4);
  CHECK(mean == Approx(0.375).margin(1e-15));
}

TEST_CASE("cycles errors leave the tracker unchanged", "[unit][cycles]") {
  const double a[2] = {0, 0}, b[2] = {2, 0}, c[2] = {1, 1}, d[2] = {1, -1};
  tdv_geom geo = tdvt::exact_geom();
  tdvt::mesh_ptr m = tdvt::build(tdvt::kite(a, b, c, d));
  tdvt::mesh_ptr lattice = tdvt::build(tdvt::lattice(3, 3, 1.0));
  REQUIRE(m);
  REQUIRE(lattice);
  tdv_err err{};
  CHECK(tdv_cycles_alloc(0, &err) == nullptr);
  CHECK(err.code == TDV_EINVAL);
  cycles_ptr cy(tdv_cycles_alloc(m->nf, nullptr));
  REQUIRE(cy);
  CHECK(tdv_cycles_step(cy.get(), m.get(), lattice.get(), &geo, &err) == TDV_EINVAL);
  CHECK(tdv_cycles_step(nullptr, m.get(), m.get(), &geo, &err) == TDV_EINVAL);
  // A flat face: the LTC refuses it, naming the face.
  tdvt::mesh_ptr before(tdv_mesh_clone(m.get(), nullptr));
  REQUIRE(tdv_mesh_flip(m.get(), 0, &geo, nullptr) == TDV_OK);
  m->x[0] = 1;  // a onto the line of c and d: face 0 = (d, c, a) flat
  m->y[0] = 0.5;
  CHECK(tdv_cycles_step(cy.get(), before.get(), m.get(), &geo, &err) == TDV_EDEGEN);
  CHECK(std::string(err.msg).find("face 0") != std::string::npos);
  double mean = -1;
  CHECK(completed(cy.get(), &mean) == 0);
  tdv_cycles_free(nullptr);
}

TEST_CASE("the q of tdv_ltc_faces_q is tdv_ltc_faces's, bit for bit", "[unit][cycles]") {
  // The cycles take q every step from the q-only path; it must be the q of
  // series.csv.  A perturbed lattice gives triangles of every shape.
  tdvt::tri_list t = tdvt::lattice(9, 7, 1.0);
  for (size_t k = 0; k < t.xy.size(); k++) t.xy[k] += 0.2 * std::sin(7.3 * k * k + 0.1 * k);
  tdvt::mesh_ptr m = tdvt::build(t);
  REQUIRE(m);
  std::vector<tdv_ltc> full(m->nf), fast(m->nf);
  tdv_geom geo = tdvt::exact_geom();
  REQUIRE(tdv_ltc_faces(m.get(), &geo, full.data(), nullptr) == TDV_OK);
  REQUIRE(tdv_ltc_faces_q(m.get(), &geo, fast.data(), nullptr) == TDV_OK);
  int anisotropic = 0;
  for (tdv_idx f = 0; f < m->nf; f++) {
    CHECK(fast[f].q == full[f].q);
    CHECK(fast[f].psi == 0.0);
    anisotropic += full[f].q > 0.05;
  }
  CHECK(anisotropic > m->nf / 2);  // the comparison is not between zeros
}
