// test_measure_patch.cpp -- the shape of the tension patch and of its
// homeostatic ring (tdv_measure_patch, tdv_measure.h) against closed forms
// on the triangular lattice patch of the fixtures, plain and sheared, and
// on a pentagon fan.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "mesh_fixtures.h"
extern "C" {
#include "tdv/tdv_measure.h"
}

namespace {
const double pi = 3.14159265358979323846;

// The fixture lattice of nx by ny points, spacing 1, with x scaled by a and
// y by 1/a (an area-preserving shear).
tdvt::mesh_ptr sheared_lattice(int nx, int ny, double a) {
  tdvt::tri_list t = tdvt::lattice(nx, ny, 1.0);
  for (size_t k = 0; k < t.xy.size(); k += 2) {
    t.xy[k] *= a;
    t.xy[k + 1] /= a;
  }
  return tdvt::build(t);
}
} // namespace

TEST_CASE("lattice patch: perimeter, isoperimetric ratio, ring, corner angle",
          "[unit][measure]") {
  // nx by ny points of the unit lattice (mesh_fixtures.h): the outline is
  // nx - 1 unit edges along the bottom and the top row and ny - 1 unit edges
  // up each zig-zag side, P = 2 (nx - 1) + 2 (ny - 1); the 2 (nx - 1)(ny - 1)
  // equilateral faces of area sqrt(3)/4 make A = (nx - 1)(ny - 1) sqrt(3)/2.
  // Faces without a boundary vertex are those of the interior points' own
  // (nx - 2) by (ny - 2) lattice: 2 (nx - 3)(ny - 3) of them.  Every corner
  // is 60 degrees, so the mean corner angle at the boundary is pi / 3.
  const int nx = 7, ny = 5;
  tdvt::mesh_ptr m = tdvt::build(tdvt::lattice(nx, ny, 1.0));
  REQUIRE(m);
  const std::vector<unsigned char> ring = tdvt::ring_of(m.get());
  tdv_patch_shape p{};
  REQUIRE(tdv_measure_patch(m.get(), ring.data(), &p, nullptr) == TDV_OK);
  const double P = 2.0 * (nx - 1) + 2.0 * (ny - 1), A = (nx - 1) * (ny - 1) * std::sqrt(3.0) / 2;
  CHECK(p.perimeter == Approx(P).epsilon(1e-14));
  CHECK(p.isoperimetric == Approx(4 * pi * A / (P * P)).epsilon(1e-14));
  const double faces = 2.0 * (nx - 1) * (ny - 1), inner = 2.0 * (nx - 3) * (ny - 3);
  CHECK(p.ring_fraction == Approx((faces - inner) / faces).epsilon(1e-15));
  CHECK(p.boundary_active == 0.0);  // the ring is exactly the faces at the boundary
  CHECK(p.boundary_obtuse == 0.0);  // every angle is 60 degrees
  CHECK(p.boundary_angle == Approx(pi / 3).epsilon(1e-15));
  // A ring that holds no face: every face at the boundary is active.
  const std::vector<unsigned char> none(m->nf, 0);
  REQUIRE(tdv_measure_patch(m.get(), none.data(), &p, nullptr) == TDV_OK);
  CHECK(p.ring_fraction == 0.0);
  CHECK(p.boundary_active == 1.0);
}

TEST_CASE("sheared lattice: the top and bottom faces turn obtuse past a^4 = 3",
          "[unit][measure]") {
  // x -> a x, y -> y / a.  A bottom-row edge (length a) faces an apex at
  // (a/2, sqrt(3)/(2a)) above its midpoint: the apex vectors (-+a/2,
  // -sqrt(3)/(2a)) have dot product 3/(4 a^2) - a^2/4, negative (apex angle
  // > pi/2) exactly when a^4 > 3; the top row likewise.  The side edges
  // (length sqrt(a^2/4 + 3/(4 a^2))) face apices on their own row with dot
  // product a^2/2 > 0.  The area is unchanged, so
  // P = 2 (nx - 1) a + 2 (ny - 1) sqrt(a^2/4 + 3/(4 a^2)).
  const int nx = 6, ny = 4;
  const double nb = 2.0 * (nx - 1) + 2.0 * (ny - 1);
  for (double a : {1.2, std::sqrt(2.0)}) {
    tdvt::mesh_ptr m = sheared_lattice(nx, ny, a);
    REQUIRE(m);
    const std::vector<unsigned char> ring = tdvt::ring_of(m.get());
    tdv_patch_shape p{};
    REQUIRE(tdv_measure_patch(m.get(), ring.data(), &p, nullptr) == TDV_OK);
    const double side = std::sqrt(a * a / 4 + 3 / (4 * a * a));
    const double P = 2.0 * (nx - 1) * a + 2.0 * (ny - 1) * side;
    const double A = (nx - 1) * (ny - 1) * std::sqrt(3.0) / 2;
    CHECK(p.perimeter == Approx(P).epsilon(1e-14));
    CHECK(p.isoperimetric == Approx(4 * pi * A / (P * P)).epsilon(1e-13));
    const double obtuse = a * a * a * a > 3 ? 2.0 * (nx - 1) / nb : 0.0;
    CHECK(p.boundary_obtuse == Approx(obtuse).epsilon(1e-15));
    CHECK(p.boundary_angle == Approx(pi / 3).epsilon(1e-15));  // topological
  }
}

TEST_CASE("pentagon fan: five corners short of the lattice's mean angle", "[unit][measure]") {
  // A centre joined to the 5 corners of a regular pentagon: 5 boundary
  // vertices holding 2 corners each, so the corners there average
  // pi (5 - 2) / 10 = 0.3 pi (the pentagon's 108-degree angles halved).
  tdvt::tri_list t;
  t.xy = {0.0, 0.0};
  for (int k = 0; k < 5; k++) {
    t.xy.push_back(std::cos(2 * pi * k / 5));
    t.xy.push_back(std::sin(2 * pi * k / 5));
  }
  for (tdv_idx k = 1; k <= 5; k++) t.tri.insert(t.tri.end(), {0, k, k % 5 + 1});
  tdvt::mesh_ptr m = tdvt::build(t);
  REQUIRE(m);
  const std::vector<unsigned char> ring = tdvt::ring_of(m.get());
  tdv_patch_shape p{};
  REQUIRE(tdv_measure_patch(m.get(), ring.data(), &p, nullptr) == TDV_OK);
  CHECK(p.boundary_angle == Approx(0.3 * pi).epsilon(1e-15));
  CHECK(p.perimeter == Approx(10 * std::sin(pi / 5)).epsilon(1e-14));  // 5 chords 2 sin(pi/5)
  CHECK(p.ring_fraction == 1.0);
}

TEST_CASE("patch shape errors", "[unit][measure]") {
  tdvt::mesh_ptr m = tdvt::build(tdvt::lattice(3, 3, 1.0));
  REQUIRE(m);
  const std::vector<unsigned char> ring = tdvt::ring_of(m.get());
  tdv_patch_shape p{};
  tdv_err err{};
  CHECK(tdv_measure_patch(nullptr, ring.data(), &p, &err) == TDV_EINVAL);
  CHECK(tdv_measure_patch(m.get(), nullptr, &p, &err) == TDV_EINVAL);
  // Mirrored positions make the total area negative: no patch.
  for (tdv_idx v = 0; v < m->nv; v++) m->x[v] = -m->x[v];
  p.perimeter = -7;
  CHECK(tdv_measure_patch(m.get(), ring.data(), &p, &err) == TDV_EDEGEN);
  CHECK(std::string(err.msg).find("area") != std::string::npos);
  CHECK(p.perimeter == -7);  // untouched on failure
}
