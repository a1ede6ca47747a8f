// test_fields.cpp -- per-half-edge tensions: allocation, the geometric
// initial state, the implied active tension.
#include <catch2/catch.hpp>

#include <cmath>

#include "mesh_fixtures.h"
extern "C" {
#include "tdv/tdv_fields.h"
}

namespace {
using tdvt::fields_ptr;
} // namespace

TEST_CASE("fields alloc zeroes, refuses a negative count", "[unit][fields]") {
  tdv_err err{};
  fields_ptr f(tdv_fields_alloc(10, &err));
  REQUIRE(f);
  CHECK(f->nhe == 10);
  for (tdv_idx h = 0; h < 10; h++) {
    CHECK(f->T[h] == 0.0);
    CHECK(f->Tp[h] == 0.0);
  }
  fields_ptr empty(tdv_fields_alloc(0, &err));
  CHECK(empty);
  CHECK(tdv_fields_alloc(-1, &err) == nullptr);
  CHECK(err.code == TDV_EINVAL);
  tdv_fields_free(nullptr);
}

TEST_CASE("geometric init: T = edge length on both half-edges, Tp = 0", "[unit][fields]") {
  // Triangle (0,0), (3,4), (-4,3): sides 5, 5 and |(7,1)| = sqrt(50).
  tdvt::tri_list t;
  t.xy = {0, 0, 3, 4, -4, 3};
  t.tri = {0, 1, 2};
  tdvt::mesh_ptr m = tdvt::build(t);
  REQUIRE(m);
  fields_ptr f(tdv_fields_alloc(2 * m->ne, nullptr));
  REQUIRE(f);
  for (tdv_idx h = 0; h < f->nhe; h++) f->Tp[h] = 7.0;  // overwritten
  tdv_fields_set_geometric(f.get(), m.get());
  const double len[3] = {5.0, 5.0, std::sqrt(50.0)};  // edges 0-1, 0-2, 1-2
  for (tdv_idx h = 0; h < f->nhe; h++) {
    CHECK(f->T[h] == Approx(len[h / 2]).epsilon(1e-15));
    CHECK(f->Tp[h] == 0.0);
    CHECK(tdv_fields_active(f.get(), h) == f->T[h]);
  }
  // Active tension is T - Tp: 5 - 2 = 3 exactly.
  f->Tp[0] = 2.0;
  CHECK(tdv_fields_active(f.get(), 0) == 3.0);
}

TEST_CASE("geometric init on a lattice: every tension is the spacing", "[unit][fields]") {
  const double a = 1.5;
  tdvt::mesh_ptr m = tdvt::build(tdvt::lattice(5, 4, a));
  REQUIRE(m);
  fields_ptr f(tdv_fields_alloc(2 * m->ne, nullptr));
  REQUIRE(f);
  tdv_fields_set_geometric(f.get(), m.get());
  for (tdv_idx h = 0; h < f->nhe; h++) CHECK(f->T[h] == Approx(a).epsilon(1e-14));
}
