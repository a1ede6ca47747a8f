// test_voronoi.cpp -- circumcentres, cotangents, signed interface lengths
// and cell polygons of the Voronoi dual.  PAPER: eq:Delaunay.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "mesh_fixtures.h"
extern "C" {
#include "tdv/tdv_voronoi.h"
}

namespace {
const double kA[2] = {-1.0, 0.0}, kB[2] = {1.0, 0.0};

// Symmetric-axis kite a = (-1, 0), b = (1, 0), c = (0, hc), d = (0, -hd).
tdvt::tri_list axis_kite(double hc, double hd) {
  const double c[2] = {0.0, hc}, d[2] = {0.0, -hd};
  return tdvt::kite(kA, kB, c, d);
}

// cot of the apex angle of (a, b, (0, h)): the half-angle at the apex has
// tan = 1/h, so cot(alpha) = cot(2 theta) = (cot^2 theta - 1)/(2 cot theta)
// = (h^2 - 1)/(2h).
double apex_cot(double h) { return (h * h - 1.0) / (2.0 * h); }
} // namespace

TEST_CASE("cot on a 3-4-5 triangle", "[unit][voronoi]") {
  // Right angle at B = (4, 0); at A = (0, 0) adjacent 4, opposite 3, so
  // cot = 4/3; at C = (4, 3) adjacent 3, opposite 4, so cot = 3/4.
  const double A[2] = {0, 0}, B[2] = {4, 0}, C[2] = {4, 3};
  CHECK(tdv_voronoi_cot(C, B, A) == 0.0);
  CHECK(tdv_voronoi_cot(B, A, C) == 4.0 / 3.0);  // 16 / 12, one rounding
  CHECK(tdv_voronoi_cot(A, C, B) == 0.75);
  // The angle is unsigned: either order of the outer points.
  CHECK(tdv_voronoi_cot(C, A, B) == 4.0 / 3.0);
  CHECK(tdv_voronoi_cot(B, C, A) == 0.75);
  // Obtuse angle: at (0,0) between (1,0) and (-1,1), 135 deg, cot = -1.
  const double O[2] = {0, 0}, P[2] = {1, 0}, R[2] = {-1, 1};
  CHECK(tdv_voronoi_cot(P, O, R) == -1.0);
}

TEST_CASE("circumcentres of a kite's faces", "[unit][voronoi]") {
  tdv_geom g = tdvt::exact_geom();
  tdv_err err{};
  // Face (a, b, c) with c = (0, 2): centre on the axis at (0, apex_cot(2))
  // = (0, 3/4) (equidistant: 1 + 9/16 = (2 - 3/4)^2 = 25/16); face (b, a, d)
  // with d = (0, -0.5): (0, -apex_cot(0.5)) = (0, 0.75).
  tdvt::mesh_ptr m = tdvt::build(axis_kite(2.0, 0.5));
  REQUIRE(m);
  std::vector<double> cc(2 * (size_t)m->nf);
  REQUIRE(tdv_voronoi_vertices(m.get(), &g, cc.data(), &err) == TDV_OK);
  CHECK(cc[0] == Approx(0.0).margin(1e-15));
  CHECK(cc[1] == Approx(0.75).epsilon(1e-15));
  CHECK(cc[2] == Approx(0.0).margin(1e-15));
  CHECK(cc[3] == Approx(0.75).epsilon(1e-15));
}

TEST_CASE("circumcentre failures name the face", "[unit][voronoi]") {
  tdv_geom g = tdvt::exact_geom();
  tdv_err err{};
  std::vector<double> cc(4);
  SECTION("collinear face: TDV_EDEGEN") {
    const double c_on[2] = {0.5, 0.0}, d[2] = {0.0, -1.0};
    tdvt::mesh_ptr m = tdvt::build(tdvt::kite(kA, kB, c_on, d));
    REQUIRE(m);
    CHECK(tdv_voronoi_vertices(m.get(), &g, cc.data(), &err) == TDV_EDEGEN);
    CHECK(std::string(err.msg).find("face 0") != std::string::npos);
  }
  SECTION("non-finite position: the construction's TDV_EINVAL") {
    tdvt::mesh_ptr m = tdvt::build(axis_kite(1.0, 1.0));
    REQUIRE(m);
    m->x[3] = std::numeric_limits<double>::infinity();
    CHECK(tdv_voronoi_vertices(m.get(), &g, cc.data(), &err) == TDV_EINVAL);
    CHECK(std::string(err.msg).find("face 1") != std::string::npos);
  }
  SECTION("no geometry: TDV_EINVAL") {
    tdvt::mesh_ptr m = tdvt::build(axis_kite(1.0, 1.0));
    REQUIRE(m);
    CHECK(tdv_voronoi_vertices(m.get(), nullptr, cc.data(), &err) == TDV_EINVAL);
  }
}

TEST_CASE("signed interface length changes sign at alpha + alpha' = pi", "[unit][voronoi]") {
  tdv_geom g = tdvt::exact_geom();
  SECTION("co-circular square kite: exactly zero") {
    // c = (0, 1), d = (0, -1): both apex angles are right angles, the dot
    // products (-1,-1).(1,-1) = 0 exactly, so l = 0 exactly.
    tdvt::mesh_ptr m = tdvt::build(axis_kite(1.0, 1.0));
    REQUIRE(m);
    CHECK(tdv_voronoi_interface_length(m.get(), 0) == 0.0);
  }
  // |e| = 2, l = (2/2)(cot alpha + cot alpha') = apex_cot(hc) + apex_cot(hd).
  // alpha + alpha' > pi  <=>  l < 0  <=>  d inside circle(a, b, c).
  const double eps = 1e-3;
  const struct {
    double hc, hd;
  } kites[] = {{1.0 + eps, 1.0}, {1.0 - eps, 1.0}, {1.3, 1.0 / 1.3 + eps},
               {1.3, 1.0 / 1.3 - eps}, {0.4, 3.0}, {2.0, 0.45}};
  for (const auto &k : kites) {
    INFO("hc " << k.hc << " hd " << k.hd);
    tdvt::mesh_ptr m = tdvt::build(axis_kite(k.hc, k.hd));
    REQUIRE(m);
    double l = tdv_voronoi_interface_length(m.get(), 0);
    CHECK(l == Approx(apex_cot(k.hc) + apex_cot(k.hd)).epsilon(1e-12));
    // The angle sum, independently: apex angle = 2 atan(1/h).
    double sum = 2.0 * std::atan(1.0 / k.hc) + 2.0 * std::atan(1.0 / k.hd);
    CHECK((l < 0.0) == (sum > std::acos(-1.0)));
    const double a[2] = {-1, 0}, b[2] = {1, 0}, c[2] = {0, k.hc}, d[2] = {0, -k.hd};
    CHECK((l < 0.0) == (g.incircle(a, b, c, d) == 1));
  }
}

TEST_CASE("interface length equals the signed distance of the two centres", "[unit][voronoi]") {
  // A perturbed lattice (deterministic offsets of up to 0.2 a): for every
  // interior edge |l| = |cc_f0 - cc_f1| with cc from the exact construction,
  // the sign agrees with the exact in-circle test, and a boundary edge gives
  // the distance from its midpoint to its face's centre.
  tdvt::tri_list t = tdvt::lattice(6, 6, 1.0);
  for (size_t i = 0; i < t.xy.size(); i++) t.xy[i] += 0.2 * std::sin(1.7 * (double)i * i);
  tdvt::mesh_ptr m = tdvt::build(t);
  REQUIRE(m);
  tdv_geom g = tdvt::exact_geom();
  tdv_err err{};
  REQUIRE(tdv_mesh_check(m.get(), &g, &err) == TDV_OK);
  std::vector<double> cc(2 * (size_t)m->nf), ell(m->ne);
  REQUIRE(tdv_voronoi_vertices(m.get(), &g, cc.data(), &err) == TDV_OK);
  REQUIRE(tdv_voronoi_interface_lengths(m.get(), ell.data(), &err) == TDV_OK);
  int negative = 0;
  for (tdv_idx e = 0; e < m->ne; e++) {
    CHECK(ell[e] == tdv_voronoi_interface_length(m.get(), e));
    tdv_idx f0 = m->he_face[2 * e], f1 = m->he_face[2 * e + 1];
    tdv_idx a = m->he_orig[2 * e], b = m->he_orig[2 * e + 1];
    double mx = 0.5 * (m->x[a] + m->x[b]), my = 0.5 * (m->y[a] + m->y[b]);
    double px = f0 != TDV_NONE ? cc[2 * f0] : mx, py = f0 != TDV_NONE ? cc[2 * f0 + 1] : my;
    double qx = f1 != TDV_NONE ? cc[2 * f1] : mx, qy = f1 != TDV_NONE ? cc[2 * f1 + 1] : my;
    CHECK(std::fabs(ell[e]) == Approx(std::hypot(px - qx, py - qy)).epsilon(1e-9).margin(1e-12));
    negative += ell[e] < 0.0;
    if (f0 == TDV_NONE || f1 == TDV_NONE) continue;
    // Sign: l < 0 exactly when the far apex is inside the near circle.
    tdv_idx k[4];
    REQUIRE(tdv_mesh_kite(m.get(), e, k, &err) == TDV_OK);
    double p[4][2];
    for (int i = 0; i < 4; i++) p[i][0] = m->x[k[i]], p[i][1] = m->y[k[i]];
    CHECK((ell[e] < 0.0) == (g.incircle(p[0], p[1], p[2], p[3]) == 1));
  }
  // The perturbation makes some kites non-Delaunay, so both signs occur.
  CHECK(negative > 0);
}

TEST_CASE("one-sided length of a boundary edge", "[unit][voronoi]") {
  // Single triangle (a, b, (0, h)): edge a-b is on the boundary; its
  // circumcentre is (0, apex_cot(h)), at signed distance apex_cot(h) from
  // the midpoint (0, 0) toward the apex (negative for an obtuse apex).
  for (double h : {0.5, 1.0, 2.0}) {
    tdvt::tri_list t;
    t.xy = {-1, 0, 1, 0, 0, h};
    t.tri = {0, 1, 2};
    tdvt::mesh_ptr m = tdvt::build(t);
    REQUIRE(m);
    CHECK(tdv_voronoi_interface_length(m.get(), 0) == Approx(apex_cot(h)).margin(1e-15));
  }
}

TEST_CASE("interface_lengths reports degenerate faces and non-finite values", "[unit][voronoi]") {
  tdv_err err{};
  std::vector<double> ell(5);
  SECTION("collinear face: TDV_EDEGEN naming the face") {
    const double d_on[2] = {0.3, 0.0}, c[2] = {0.0, 1.0};
    tdvt::mesh_ptr m = tdvt::build(tdvt::kite(kA, kB, c, d_on));
    REQUIRE(m);
    CHECK(tdv_voronoi_interface_lengths(m.get(), ell.data(), &err) == TDV_EDEGEN);
    CHECK(std::string(err.msg).find("face 1 of edge 0") != std::string::npos);
  }
  SECTION("overflowing lengths: TDV_ERANGE naming the edge") {
    // |e| = 2L = 2e300 is finite, but the flat kite with apices at height
    // h = +-1 has cot = (h^2 - L^2) / (2 L h) at each apex, so
    // l = (|e| / 2)(cot + cot') = h - L^2 / h = -1e600: -inf.  (The
    // cotangents themselves are scale-free, voronoi.c, and finite here.)
    const double a[2] = {-1e300, 0}, b[2] = {1e300, 0}, c[2] = {0, 1},
                 d[2] = {0, -1};
    tdvt::mesh_ptr m = tdvt::build(tdvt::kite(a, b, c, d));
    REQUIRE(m);
    CHECK(tdv_voronoi_interface_lengths(m.get(), ell.data(), &err) == TDV_ERANGE);
    CHECK(std::string(err.msg).find("edge 0") != std::string::npos);
  }
}

TEST_CASE("cells of a regular hexagon", "[unit][voronoi]") {
  // Six equilateral triangles of side r around the centre: each
  // circumcentre is the triangle's centroid, at r/sqrt(3) from the centre,
  // so the cell is a regular hexagon of circumradius R = r/sqrt(3) and area
  // (3 sqrt(3)/2) R^2 = (sqrt(3)/2) r^2, with centroid and vertex mean at the
  // centre by symmetry.  Shifted by (2, -3) to keep positions off zero.
  const double r = 1.7, sx = 2.0, sy = -3.0;
  tdvt::tri_list t = tdvt::hexagon(r);
  for (size_t i = 0; i < t.xy.size(); i += 2) t.xy[i] += sx, t.xy[i + 1] += sy;
  tdvt::mesh_ptr m = tdvt::build(t);
  REQUIRE(m);
  tdv_geom g = tdvt::exact_geom();
  tdv_err err{};
  std::vector<double> cc(2 * (size_t)m->nf), area(7), cx(7), cy(7), mx(7), my(7);
  std::vector<unsigned char> is_cell(7);
  REQUIRE(tdv_voronoi_vertices(m.get(), &g, cc.data(), &err) == TDV_OK);
  tdv_voronoi_cells(m.get(), cc.data(), area.data(), cx.data(), cy.data(), mx.data(),
                    my.data(), is_cell.data());
  CHECK(is_cell[0] == 1);
  CHECK(area[0] == Approx(std::sqrt(3.0) / 2.0 * r * r).epsilon(1e-14));
  CHECK(cx[0] == Approx(sx).epsilon(1e-14));
  CHECK(cy[0] == Approx(sy).epsilon(1e-14));
  CHECK(mx[0] == Approx(sx).epsilon(1e-14));
  CHECK(my[0] == Approx(sy).epsilon(1e-14));
  for (tdv_idx v = 1; v < 7; v++) {
    CHECK(is_cell[v] == 0);
    CHECK(area[v] == 0.0);
    CHECK(cx[v] == m->x[v]);
    CHECK(cy[v] == m->y[v]);
    CHECK(mx[v] == m->x[v]);
    CHECK(my[v] == m->y[v]);
  }
  // Every output is optional.
  tdv_voronoi_cells(m.get(), cc.data(), nullptr, nullptr, nullptr, nullptr, nullptr,
                    nullptr);
  std::vector<double> only(7);
  tdv_voronoi_cells(m.get(), cc.data(), only.data(), nullptr, nullptr, nullptr,
                    nullptr, nullptr);
  CHECK(only == area);
}

TEST_CASE("zero-area cell takes its vertex mean as centroid", "[unit][voronoi]") {
  // Corners alternating between p and q around the centre: the shoelace
  // terms p x q and q x p cancel exactly, area 0, mean (p + q)/2.
  tdvt::mesh_ptr m = tdvt::build(tdvt::hexagon(1.0));
  REQUIRE(m);
  std::vector<double> cc;
  for (int f = 0; f < 6; f++) {
    cc.push_back(f % 2 ? 0.25 : -0.5);
    cc.push_back(f % 2 ? 0.75 : 0.25);
  }
  std::vector<double> area(7), cx(7), cy(7), mx(7), my(7);
  tdv_voronoi_cells(m.get(), cc.data(), area.data(), cx.data(), cy.data(), mx.data(),
                    my.data(), nullptr);
  CHECK(area[0] == 0.0);
  CHECK(mx[0] == Approx(-0.125).epsilon(1e-15));
  CHECK(my[0] == Approx(0.5).epsilon(1e-15));
  CHECK(cx[0] == mx[0]);
  CHECK(cy[0] == my[0]);
}
