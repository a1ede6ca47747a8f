// test_voronoi_lattice.cpp -- the Voronoi dual of the equilateral
// triangular lattice in closed form: hexagonal cells of area
// (sqrt(3)/2) a^2, interfaces of length a/sqrt(3), centres at the vertices.
// PAPER: eq:Delaunay (the cot form of the interface length).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "mesh_fixtures.h"
extern "C" {
#include "tdv/tdv_voronoi.h"
}

TEST_CASE("equilateral lattice: hexagonal cells and equal interfaces", "[analytic][voronoi]") {
  tdv_geom g = tdvt::exact_geom();
  for (double a : {1.0, 0.37, 2.5}) {
    INFO("spacing a = " << a);
    const int nx = 7, ny = 6;
    tdvt::mesh_ptr m = tdvt::build(tdvt::lattice(nx, ny, a));
    REQUIRE(m);
    tdv_err err{};
    REQUIRE(tdv_mesh_check(m.get(), &g, &err) == TDV_OK);
    const size_t nv = (size_t)m->nv;
    std::vector<double> cc(2 * (size_t)m->nf), ell(m->ne), area(nv), cx(nv), cy(nv),
        mx(nv), my(nv);
    std::vector<unsigned char> is_cell(nv);
    REQUIRE(tdv_voronoi_vertices(m.get(), &g, cc.data(), &err) == TDV_OK);
    REQUIRE(tdv_voronoi_interface_lengths(m.get(), ell.data(), &err) == TDV_OK);
    tdv_voronoi_cells(m.get(), cc.data(), area.data(), cx.data(), cy.data(), mx.data(),
                      my.data(), is_cell.data());

    // In an equilateral triangle of side a the circumcentre is the centroid
    // (the mean of the three corners), at circumradius R = a/sqrt(3).
    for (tdv_idx f = 0; f < m->nf; f++) {
      double gx = 0, gy = 0;
      tdv_idx h = m->face_he[f];
      for (int k = 0; k < 3; k++, h = m->he_next[h])
        gx += m->x[m->he_orig[h]] / 3.0, gy += m->y[m->he_orig[h]] / 3.0;
      CHECK(cc[2 * f] == Approx(gx).margin(1e-14 * a * nx));
      CHECK(cc[2 * f + 1] == Approx(gy).margin(1e-14 * a * ny));
    }

    // Interface of an interior edge: both opposite angles are pi/3, so
    // l = (a/2)(cot pi/3 + cot pi/3) = (a/2)(2/sqrt(3)) = a/sqrt(3); the
    // same as twice the inradius a/(2 sqrt(3)), the distance of each centre
    // from the edge.  A boundary edge has one side: a/(2 sqrt(3)).
    for (tdv_idx e = 0; e < m->ne; e++) {
      double expect = tdv_mesh_edge_interior(m.get(), e) ? a / std::sqrt(3.0)
                                                         : a / (2.0 * std::sqrt(3.0));
      CHECK(ell[e] == Approx(expect).epsilon(1e-12));
    }

    // Interior cell: a regular hexagon of side a/sqrt(3) (the interface
    // length above) and apothem a/2 (each interface is the perpendicular
    // bisector of an edge of length a).  Six triangles of base a/sqrt(3) and
    // height a/2: area 6 (1/2)(a/sqrt(3))(a/2) = (sqrt(3)/2) a^2, the area
    // per vertex of the lattice (two triangles of (sqrt(3)/4) a^2).  By
    // symmetry its area centroid and corner mean are the vertex itself.
    int cells = 0;
    for (tdv_idx v = 0; v < m->nv; v++) {
      int i = v % nx, j = v / nx;
      bool interior = i > 0 && i < nx - 1 && j > 0 && j < ny - 1;
      CHECK(is_cell[v] == (unsigned char)interior);
      if (!interior) {
        CHECK(area[v] == 0.0);
        continue;
      }
      cells++;
      CHECK(area[v] == Approx(std::sqrt(3.0) / 2.0 * a * a).epsilon(1e-12));
      CHECK(cx[v] == Approx(m->x[v]).margin(1e-13 * a));
      CHECK(cy[v] == Approx(m->y[v]).margin(1e-13 * a));
      CHECK(mx[v] == Approx(m->x[v]).margin(1e-13 * a));
      CHECK(my[v] == Approx(m->y[v]).margin(1e-13 * a));
    }
    CHECK(cells == (nx - 2) * (ny - 2));
  }
}

TEST_CASE("lattice: cell corners at the circumradius, areas add up", "[analytic][voronoi]") {
  // Walking the faces around each interior vertex, every cell corner lies at
  // the circumradius R = a/sqrt(3) from its vertex, and the cells' areas add
  // up to (number of cells) x (sqrt(3)/2) a^2; boundary vertices add 0.
  const double a = 1.0;
  const int nx = 9, ny = 8;
  tdvt::mesh_ptr m = tdvt::build(tdvt::lattice(nx, ny, a));
  REQUIRE(m);
  tdv_geom g = tdvt::exact_geom();
  std::vector<double> cc(2 * (size_t)m->nf), area(m->nv);
  REQUIRE(tdv_voronoi_vertices(m.get(), &g, cc.data(), nullptr) == TDV_OK);
  tdv_voronoi_cells(m.get(), cc.data(), area.data(), nullptr, nullptr, nullptr, nullptr,
                    nullptr);
  double total = 0.0;
  for (tdv_idx v = 0; v < m->nv; v++) {
    total += area[v];
    if (tdv_mesh_vertex_boundary(m.get(), v)) continue;
    tdv_idx h = m->vert_he[v];
    do {
      const double *p = &cc[2 * (size_t)m->he_face[h]];
      CHECK(std::hypot(p[0] - m->x[v], p[1] - m->y[v]) ==
            Approx(a / std::sqrt(3.0)).epsilon(1e-12));
      h = m->he_next[tdv_he_twin(h)];
    } while (h != m->vert_he[v]);
  }
  CHECK(total == Approx((nx - 2) * (ny - 2) * std::sqrt(3.0) / 2.0 * a * a).epsilon(1e-12));
}
