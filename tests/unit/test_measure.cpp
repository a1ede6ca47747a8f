// test_measure.cpp -- the measurements of an output row (tdv_measure.h,
// tdv_sim_measure) against closed forms: the patch shape and nematic axis
// of an affine map of a lattice, the T1 rate of a known sequence of flips,
// and the shape of the tension patch and its ring (tdv_measure_patch) on
// the lattice patch of the fixtures, plain and sheared, and a pentagon fan.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <string>
#include <vector>

extern "C" {
#include "tdv/tdv_fields.h"
#include "tdv/tdv_measure.h"
#include "tdv/tdv_mesh_io.h"
#include "tdv/tdv_scene.h"
#include "tdv/tdv_sim.h"
#include "tdv/tdv_tension.h"
#include "tdv/tdv_voronoi.h"
}
#include "mesh_fixtures.h"
#include "owners.h"
#include "scratch.h"

namespace {

const double kPi = 3.14159265358979323846;

// Hexagonal patch of the unit triangular lattice: the points i a1 + j a2,
// a1 = (1, 0), a2 = (1/2, sqrt(3)/2), with |i|, |j|, |i + j| <= R, and every
// up (i,j), (i+1,j), (i,j+1) and down (i+1,j), (i+1,j+1), (i,j+1) triangle
// of them (counter-clockwise).  1 + 3R(R+1) points; the interior ones form
// the same hexagon of radius R - 1.  Positions go through the affine map
// t -> A t + b.
tdvt::tri_list hex_patch(int R, const double A[4], const double b[2]) {
  tdvt::tri_list t;
  std::vector<std::vector<tdv_idx>> id(2 * R + 2, std::vector<tdv_idx>(2 * R + 2, TDV_NONE));
  auto in = [R](int i, int j) { return std::abs(i) <= R && std::abs(j) <= R && std::abs(i + j) <= R; };
  for (int j = -R; j <= R; j++)
    for (int i = -R; i <= R; i++)
      if (in(i, j)) {
        const double x = i + 0.5 * j, y = j * std::sqrt(3.0) / 2;
        id[i + R][j + R] = t.nv();
        t.xy.push_back(A[0] * x + A[1] * y + b[0]);
        t.xy.push_back(A[2] * x + A[3] * y + b[1]);
      }
  auto at = [&](int i, int j) { return in(i, j) ? id[i + R][j + R] : TDV_NONE; };
  for (int j = -R; j <= R; j++)
    for (int i = -R; i <= R; i++) {
      const tdv_idx p = at(i, j), q = at(i + 1, j), r = at(i, j + 1), s = at(i + 1, j + 1);
      if (p != TDV_NONE && q != TDV_NONE && r != TDV_NONE) t.tri.insert(t.tri.end(), {p, q, r});
      if (q != TDV_NONE && s != TDV_NONE && r != TDV_NONE) t.tri.insert(t.tri.end(), {q, s, r});
    }
  return t;
}

const double kIdentity[4] = {1, 0, 0, 1}, kNoShift[2] = {0, 0};

// Measure the patch mapped by A (after the unmapped patch as the reference
// frame), with the exact geometry table.
tdv_measure measure_mapped(int R, const double A[4], const double b[2]) {
  tdv_geom geo = tdvt::exact_geom();
  tdvt::mesh_ptr m0 = tdvt::build(hex_patch(R, kIdentity, kNoShift));
  tdvt::mesh_ptr m1 = tdvt::build(hex_patch(R, A, b));
  REQUIRE(m0);
  REQUIRE(m1);
  tdv_err err{};
  tdv_measure_ws *ws = tdv_measure_ws_alloc(m0->nv, m0->ne, m0->nf, &err);
  REQUIRE(ws);
  std::vector<double> cc(2 * (size_t)m0->nf);
  tdv_measure out0{}, out1{};
  REQUIRE(tdv_voronoi_vertices(m0.get(), &geo, cc.data(), &err) == TDV_OK);
  REQUIRE(tdv_measure_take(ws, m0.get(), &geo, cc.data(), 1, &out0, &err) == TDV_OK);
  REQUIRE(tdv_voronoi_vertices(m1.get(), &geo, cc.data(), &err) == TDV_OK);
  REQUIRE(tdv_measure_take(ws, m1.get(), &geo, cc.data(), 0, &out1, &err) == TDV_OK);
  tdv_measure_ws_free(ws);
  // The reference frame measures itself as undeformed, equilateral.
  CHECK(out0.elongation == Approx(1.0).epsilon(1e-13));
  CHECK(out0.aspect_ratio == Approx(1.0).epsilon(1e-13));
  CHECK(out0.q == Approx(0.0).margin(1e-12));
  CHECK(out0.cells == 1 + 3 * (R - 1) * R);
  CHECK(out1.cells == out0.cells);
  return out1;
}

// Axis of the major eigenvector of the symmetric S = A A^T, in [0, pi).
double major_axis(const double A[4]) {
  const double sxx = A[0] * A[0] + A[1] * A[1], sxy = A[0] * A[2] + A[1] * A[3],
               syy = A[2] * A[2] + A[3] * A[3];
  double th = 0.5 * std::atan2(2 * sxy, sxx - syy);
  return th < 0 ? th + kPi : th;
}

} // namespace

// Derivation.  Let the tension triangulation be an affine image t -> A t + b
// of the unit triangular lattice.
//  * Cells.  Every up triangle is a translate of one triangle, every down
//    triangle its point reflection, so the circumcentre sits at the same
//    offset d from the centroid of every up triangle and at -d in every
//    down one.  An interior vertex v has three of each around it, and the
//    six centroids average to v (each neighbour is in two of the triangles,
//    and the neighbours are symmetric about v), so the vertex mean of its
//    cell polygon is v itself: the cell centroids are the lattice points
//    under the same map, c_i = A p_i + b.
//  * aspect_ratio.  Their second moment is M = A M0 A^T.  The interior
//    points form a hexagon with the 6-fold symmetry of the lattice, and a
//    symmetric 2-tensor invariant under a rotation by 60 degrees is a
//    multiple of I: M0 = m I.  Then M0^{-1/2} M M0^{-1/2} = A A^T, whose
//    eigenvalues are the squared singular values s1 >= s2 of A, so
//    aspect_ratio = s1 / s2.  With k = |A|_F^2 / |det A| = s1/s2 + s2/s1,
//    s1 / s2 = (k + sqrt(k^2 - 4)) / 2; for A = R(alpha) diag(l, 1/l) it
//    is l^2.
//  * elongation.  For A = diag(a, b), a, b > 0, every cell x-coordinate is
//    scaled by a (and shifted), so every order statistic and its linear
//    interpolation scale alike: dx = a dx0, dy = b dy0, and
//    elongation = sqrt((dx / dy) / (dx0 / dy0)) = sqrt(a / b).
//  * theta.  The three edge vectors of every triangle are +-A e_k, e_k at
//    120 degrees to each other with sum_k e_k e_k^T = (3/2) I, so the edge
//    tensor of every face is (3/2) A A^T: phi is the major axis of A A^T in
//    every face, N = 1 exactly aligned, and theta is that axis.
TEST_CASE("measure: an affine map of a lattice has the closed-form shape and axis",
          "[unit][measure]") {
  const int R = 6;
  SECTION("rotated stretch R(alpha) diag(l, 1/l): aspect l^2, theta alpha") {
    const double l = 1.25, alpha = 0.4, c = std::cos(alpha), s = std::sin(alpha);
    const double A[4] = {c * l, -s / l, s * l, c / l}, b[2] = {3.5, -1.25};
    tdv_measure m = measure_mapped(R, A, b);
    CHECK(m.aspect_ratio == Approx(l * l).epsilon(1e-12));
    CHECK(m.theta == Approx(alpha).epsilon(1e-12));
    CHECK(m.N == Approx(1.0).epsilon(1e-12));
  }
  SECTION("diagonal diag(a, b): elongation sqrt(a/b), aspect a/b, theta 0") {
    const double a = 1.5, d = 0.8;
    const double A[4] = {a, 0, 0, d}, b[2] = {-2, 7};
    tdv_measure m = measure_mapped(R, A, b);
    CHECK(m.elongation == Approx(std::sqrt(a / d)).epsilon(1e-12));
    CHECK(m.aspect_ratio == Approx(a / d).epsilon(1e-12));
    CHECK(m.theta == Approx(0.0).margin(1e-12));
    CHECK(m.N == Approx(1.0).epsilon(1e-12));
  }
  SECTION("a general map: aspect (k + sqrt(k^2 - 4)) / 2, theta the axis of A A^T") {
    const double A[4] = {1.3, 0.4, 0.1, 0.9}, b[2] = {0, 0};
    const double det = A[0] * A[3] - A[1] * A[2];
    const double k = (A[0] * A[0] + A[1] * A[1] + A[2] * A[2] + A[3] * A[3]) / std::fabs(det);
    tdv_measure m = measure_mapped(R, A, b);
    CHECK(m.aspect_ratio == Approx((k + std::sqrt(k * k - 4)) / 2).epsilon(1e-12));
    CHECK(m.theta == Approx(major_axis(A)).epsilon(1e-12));
    CHECK(m.N == Approx(1.0).epsilon(1e-12));
  }
}

// A hexagonal patch with k interior edges flipped to the long diagonal of
// their rhombus (opposite angles 120 + 120 > 180 degrees: illegal), the kites
// vertex-disjoint, written as a mesh file with geometric tensions.  A run
// from it with a tiny dt barely moves anything in the feedback and
// flattening stages, so its first T1 stage flips exactly those k edges back,
// and no later stage flips (the repaired lattice is Delaunay, every kite
// 60 + 60 degrees).  The T1 rate of a row is flips / (cells x interval).
TEST_CASE("measure: a known sequence of flips has the known t1_rate", "[unit][measure]") {
  const int R = 4, k = 3;
  const double dt = 1e-6;
  tdv_geom geo = tdvt::exact_geom();
  tdvt::mesh_ptr m = tdvt::build(hex_patch(R, kIdentity, kNoShift));
  REQUIRE(m);
  std::set<tdv_idx> used;
  int flipped = 0;
  for (tdv_idx e = 0; e < m->ne && flipped < k; e++) {
    tdv_idx q[4];
    if (!tdv_mesh_edge_interior(m.get(), e)) continue;
    REQUIRE(tdv_mesh_kite(m.get(), e, q, nullptr) == TDV_OK);
    bool ok = true;
    for (tdv_idx v : q) ok = ok && !tdv_mesh_vertex_boundary(m.get(), v) && !used.count(v);
    if (!ok) continue;
    REQUIRE(tdv_mesh_flip(m.get(), e, &geo, nullptr) == TDV_OK);
    used.insert(q, q + 4);
    flipped++;
  }
  REQUIRE(flipped == k);
  tdvt::fields_ptr f(tdv_fields_alloc(2 * m->ne, nullptr));
  REQUIRE(f);
  tdv_fields_set_geometric(f.get(), m.get());
  std::vector<double> cc(2 * (size_t)m->nf);
  std::vector<unsigned char> ring = tdvt::ring_of(m.get());
  tdv_err err{};
  REQUIRE(tdv_voronoi_vertices(m.get(), &geo, cc.data(), &err) == TDV_OK);
  const std::string path = tdvt::scratch("flips.mesh");
  REQUIRE(tdv_mesh_io_write_path(path.c_str(), m.get(), f.get(), cc.data(), ring.data(), "test",
                                 &err) == TDV_OK);

  tdv_scene sc = tdv_scene_default();
  sc.seed = 1;
  sc.initial_kind = TDV_INITIAL_FILE;
  std::snprintf(sc.file, sizeof sc.file, "%s", path.c_str());
  sc.dt = dt;
  sc.duration = 10 * dt;
  REQUIRE(tdv_scene_finish(&sc, &err) == TDV_OK);
  const int cells = 1 + 3 * (R - 1) * R; // the interior hexagon: 37
  for (int every : {1, 3}) {
    INFO("a row every " << every << " steps");
    tdvt::sim_ptr sim(tdv_sim_alloc(&sc, &geo, &err));
    REQUIRE(sim);
    tdv_sim_row row;
    REQUIRE(tdv_sim_measure(sim.get(), &row, &err) == TDV_OK);
    CHECK(row.t1_rate == 0);
    CHECK(row.cells == cells);
    for (int r = 1; r <= 3; r++) {
      for (int s = 0; s < every; s++) REQUIRE(tdv_sim_step(sim.get(), &err) == TDV_OK);
      REQUIRE(tdv_sim_measure(sim.get(), &row, &err) == TDV_OK);
      const int flips = r == 1 ? k : 0;
      CHECK(row.t1_total == k);
      CHECK(row.t1_rate == Approx(flips / (cells * every * dt)).epsilon(1e-12));
    }
  }
}

// ---- the tension patch and its ring (tdv_measure_patch) ----

namespace {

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
  CHECK(p.isoperimetric == Approx(4 * kPi * A / (P * P)).epsilon(1e-14));
  const double faces = 2.0 * (nx - 1) * (ny - 1), inner = 2.0 * (nx - 3) * (ny - 3);
  CHECK(p.ring_fraction == Approx((faces - inner) / faces).epsilon(1e-15));
  CHECK(p.boundary_active == 0.0);  // the ring is exactly the faces at the boundary
  CHECK(p.boundary_obtuse == 0.0);  // every angle is 60 degrees
  CHECK(p.boundary_angle == Approx(kPi / 3).epsilon(1e-15));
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
    CHECK(p.isoperimetric == Approx(4 * kPi * A / (P * P)).epsilon(1e-13));
    const double obtuse = a * a * a * a > 3 ? 2.0 * (nx - 1) / nb : 0.0;
    CHECK(p.boundary_obtuse == Approx(obtuse).epsilon(1e-15));
    CHECK(p.boundary_angle == Approx(kPi / 3).epsilon(1e-15));  // topological
  }
}

TEST_CASE("pentagon fan: five corners short of the lattice's mean angle", "[unit][measure]") {
  // A centre joined to the 5 corners of a regular pentagon: 5 boundary
  // vertices holding 2 corners each, so the corners there average
  // pi (5 - 2) / 10 = 0.3 pi (the pentagon's 108-degree angles halved).
  tdvt::tri_list t;
  t.xy = {0.0, 0.0};
  for (int k = 0; k < 5; k++) {
    t.xy.push_back(std::cos(2 * kPi * k / 5));
    t.xy.push_back(std::sin(2 * kPi * k / 5));
  }
  for (tdv_idx k = 1; k <= 5; k++) t.tri.insert(t.tri.end(), {0, k, k % 5 + 1});
  tdvt::mesh_ptr m = tdvt::build(t);
  REQUIRE(m);
  const std::vector<unsigned char> ring = tdvt::ring_of(m.get());
  tdv_patch_shape p{};
  REQUIRE(tdv_measure_patch(m.get(), ring.data(), &p, nullptr) == TDV_OK);
  CHECK(p.boundary_angle == Approx(0.3 * kPi).epsilon(1e-15));
  CHECK(p.perimeter == Approx(10 * std::sin(kPi / 5)).epsilon(1e-14));  // 5 chords 2 sin(pi/5)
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
