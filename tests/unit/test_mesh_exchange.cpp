// test_mesh_exchange.cpp -- boundary exchanges of the mesh (tdv_mesh_exit,
// tdv_mesh_enter, free slots) and the exchange stage's criteria
// (tdv_exchange.h), on hand-built patches where the answer is known.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

extern "C" {
#include "tdv/tdv_exchange.h"
#include "tdv/tdv_fields.h"
#include "tdv/tdv_gauge.h"
}
#include "mesh_fixtures.h"

namespace {

using tdvt::mesh_ptr;

// A square of four boundary vertices around vertex 0 at (0, 0.2):
//
//     4 (-1, 2) ------- 3 (1, 2)
//        |  \         /  |
//        |    \     /    |
//        |      0        |        face (1, 2, 0): angle at 0 between
//        |   /     \     |        (-1, -0.2) and (1, -0.2), dot -0.96:
//     1 (-1, 0) ------- 2 (1, 0)   obtuse; the other three are acute.
//
// Faces 0 = (1, 2, 0), 1 = (2, 3, 0), 2 = (3, 4, 0), 3 = (4, 1, 0).
tdvt::tri_list square_with_low_centre() {
  tdvt::tri_list t;
  t.xy = {0, 0.2, -1, 0, 1, 0, 1, 2, -1, 2};
  t.tri = {1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1, 0};
  return t;
}

// Boundary vertex 0 at the origin with six neighbours k = 1..6 at angles
// 60 (k - 1) degrees, radius 1, and the five faces (0, k, k + 1): a
// hexagon with the face (0, 6, 1) missing.  The corner at 0 spans 300
// degrees; the missing face is acute (60 degrees) at 0.
tdvt::tri_list hexagon_less_one() {
  tdvt::tri_list t = tdvt::hexagon(1.0);
  t.tri.resize(3 * 5);
  return t;
}

// The edge joining u and w, or TDV_NONE.
tdv_idx edge_of(const tdv_mesh *m, tdv_idx u, tdv_idx w) {
  for (tdv_idx e = 0; e < m->ne; e++) {
    if (!tdv_mesh_edge_live(m, e)) continue;
    const tdv_idx a = m->he_orig[2 * e], b = m->he_orig[2 * e + 1];
    if ((a == u && b == w) || (a == w && b == u)) return e;
  }
  return TDV_NONE;
}

tdv_idx euler(const tdv_mesh *m) {
  tdv_idx ne, nf;
  tdv_mesh_live_counts(m, &ne, &nf);
  return m->nv - ne + nf;
}

std::vector<tdv_idx> canonical(const tdv_mesh *m, tdv_idx *n) {
  std::vector<tdv_idx> t(3 * (size_t)m->nf);
  *n = tdv_mesh_canonical_triangles(m, t.data());
  t.resize(3 * (size_t)*n);
  return t;
}

// Boundary vertices in the order of the boundary loop from vertex v.
std::vector<tdv_idx> boundary_loop(const tdv_mesh *m, tdv_idx v) {
  std::vector<tdv_idx> loop;
  tdv_idx h = m->vert_he[v];
  do {
    loop.push_back(m->he_orig[h]);
    h = m->he_next[h];
  } while (h != m->vert_he[v] && loop.size() <= (size_t)m->nv);
  return loop;
}

double area(const tdv_mesh *m) { return tdv_gauge_total_area(m, m->x, m->y); }

} // namespace

TEST_CASE("an obtuse boundary face leaves: its apex joins the boundary, ids stay",
          "[unit][mesh][exchange]") {
  tdv_err err{};
  tdv_geom g = tdvt::exact_geom();
  mesh_ptr m = tdvt::build(square_with_low_centre(), &err);
  REQUIRE(m);
  const tdv_idx e12 = edge_of(m.get(), 1, 2), e20 = edge_of(m.get(), 2, 0);
  REQUIRE(e12 != TDV_NONE);
  // The criterion: only the rim edge 1-2 has an obtuse apex.
  for (tdv_idx e = 0; e < m->ne; e++)
    CHECK(tdv_exchange_exit_wanted(m.get(), e, &g) == (e == e12 ? 1 : 0));
  const double before = area(m.get());
  std::vector<tdv_idx> face_he(m->face_he, m->face_he + m->nf);
  tdv_idx f = TDV_NONE;
  REQUIRE(tdv_mesh_exit(m.get(), e12, &f, &err) == TDV_OK);
  CHECK(f == 0);
  REQUIRE(tdv_mesh_check(m.get(), &g, &err) == TDV_OK);
  CHECK(euler(m.get()) == 1);
  CHECK_FALSE(tdv_mesh_face_live(m.get(), 0));
  CHECK_FALSE(tdv_mesh_edge_live(m.get(), e12));
  for (tdv_idx k = 1; k < 4; k++) CHECK(m->face_he[k] == face_he[k]); // the others keep ids
  CHECK(tdv_mesh_vertex_boundary(m.get(), 0));
  CHECK(edge_of(m.get(), 2, 0) == e20);
  CHECK_FALSE(tdv_mesh_edge_interior(m.get(), e20));
  // The outline now passes through 0 between 2 and 1: 1 -> 4 -> 3 -> 2 ->
  // 0 (the boundary loop runs clockwise).
  CHECK(boundary_loop(m.get(), 1) == std::vector<tdv_idx>{1, 4, 3, 2, 0});
  // The patch lost exactly the face's area: (1/2) 2 x 0.2.
  CHECK(area(m.get()) == Approx(before - 0.2).epsilon(1e-14));
  // The corner at 0 is now 2 pi minus the obtuse angle: reflex but below
  // 3 pi / 2, so no entry undoes the exit; nothing else wants to leave
  // (the faces at 0 have their apex on the boundary now).
  for (tdv_idx v = 0; v < m->nv; v++) CHECK(tdv_exchange_entry_wanted(m.get(), v, &g) == 0);
  for (tdv_idx e = 0; e < m->ne; e++) CHECK(tdv_exchange_exit_wanted(m.get(), e, &g) == 0);
  // A second exit across 2-3 would pinch the patch at 0.
  const tdv_idx e23 = edge_of(m.get(), 2, 3);
  CHECK(tdv_mesh_exit(m.get(), e23, nullptr, &err) == TDV_ETOPO);
  CHECK(std::string(err.msg).find("pinch") != std::string::npos);
  CHECK(tdv_mesh_exit(m.get(), e20 == 0 ? 1 : 0, nullptr, &err) != TDV_OK);
  REQUIRE(tdv_mesh_check(m.get(), &g, &err) == TDV_OK);
}

TEST_CASE("an entry at the reflex corner takes the freed slots and restores the triangles",
          "[unit][mesh][exchange]") {
  tdv_err err{};
  tdv_geom g = tdvt::exact_geom();
  mesh_ptr m = tdvt::build(square_with_low_centre(), &err);
  REQUIRE(m);
  tdv_idx n0 = 0, n1 = 0;
  const std::vector<tdv_idx> tri0 = canonical(m.get(), &n0);
  const tdv_idx e12 = edge_of(m.get(), 1, 2);
  const double before = area(m.get());
  REQUIRE(tdv_mesh_exit(m.get(), e12, nullptr, &err) == TDV_OK);
  // The mesh takes any strictly reflex corner (the stage asks for more).
  tdv_idx f = TDV_NONE, e = TDV_NONE;
  REQUIRE(tdv_mesh_enter(m.get(), 0, &g, &f, &e, &err) == TDV_OK);
  CHECK(f == 0);   // the lowest free face slot: the one that left
  CHECK(e == e12); // and the lowest free edge slot
  REQUIRE(tdv_mesh_check(m.get(), &g, &err) == TDV_OK);
  CHECK(euler(m.get()) == 1);
  CHECK(canonical(m.get(), &n1) == tri0);
  CHECK(n1 == n0);
  CHECK_FALSE(tdv_mesh_vertex_boundary(m.get(), 0));
  CHECK(area(m.get()) == Approx(before).epsilon(1e-14));
  // 2e of the new edge runs c -> a inside the face, 2e + 1 on the boundary.
  CHECK(m->he_face[2 * e] == f);
  CHECK(m->he_face[2 * e + 1] == TDV_NONE);
}

TEST_CASE("a corner past 3 pi / 2 takes a face in; a convex corner or a joined pair refuses",
          "[unit][mesh][exchange]") {
  tdv_err err{};
  tdv_geom g = tdvt::exact_geom();
  mesh_ptr built = tdvt::build(hexagon_less_one(), &err);
  REQUIRE(built);
  // No free slot yet.
  CHECK(tdv_exchange_entry_wanted(built.get(), 0, &g) == 1);
  CHECK(tdv_mesh_enter(built.get(), 0, &g, nullptr, nullptr, &err) == TDV_ETOPO);
  CHECK(std::string(err.msg).find("no free") != std::string::npos);
  mesh_ptr m(tdv_mesh_reserve(built.get(), 2, 3, &err));
  REQUIRE(m);
  REQUIRE(tdv_mesh_check(m.get(), &g, &err) == TDV_OK);
  CHECK(m->ne == built->ne + 2);
  CHECK(m->nf == built->nf + 3);
  CHECK(euler(m.get()) == 1);
  // Only vertex 0 wants a face: the rim corners are convex.
  for (tdv_idx v = 0; v < m->nv; v++)
    CHECK(tdv_exchange_entry_wanted(m.get(), v, &g) == (v == 0 ? 1 : 0));
  CHECK(tdv_mesh_enter(m.get(), 3, &g, nullptr, nullptr, &err) == TDV_EDEGEN);
  const double before = area(m.get());
  tdv_idx f = TDV_NONE, e = TDV_NONE;
  REQUIRE(tdv_mesh_enter(m.get(), 0, &g, &f, &e, &err) == TDV_OK);
  CHECK(f == built->nf); // the first reserved slots
  CHECK(e == built->ne);
  REQUIRE(tdv_mesh_check(m.get(), &g, &err) == TDV_OK);
  CHECK(euler(m.get()) == 1);
  CHECK_FALSE(tdv_mesh_vertex_boundary(m.get(), 0));
  CHECK(edge_of(m.get(), 1, 6) == e);
  // The regular hexagon: the new face is equilateral of side 1.
  CHECK(area(m.get()) == Approx(before + std::sqrt(3.0) / 4).epsilon(1e-14));
  CHECK(tdv_mesh_edge_length(m.get(), e) == Approx(1.0).epsilon(1e-15));
  for (tdv_idx v = 0; v < m->nv; v++) CHECK(tdv_exchange_entry_wanted(m.get(), v, &g) == 0);
  // A lone triangle: its two other corners are already joined.
  tdvt::tri_list one;
  one.xy = {0, 0, 1, 0, 0, 1};
  one.tri = {0, 1, 2};
  mesh_ptr t1 = tdvt::build(one, &err);
  REQUIRE(t1);
  mesh_ptr t(tdv_mesh_reserve(t1.get(), 1, 1, &err));
  REQUIRE(t);
  CHECK(tdv_mesh_enter(t.get(), 0, &g, nullptr, nullptr, &err) == TDV_ETOPO);
  CHECK(std::string(err.msg).find("already joined") != std::string::npos);
}

TEST_CASE("an entry whose face would cover another part of the outline is refused",
          "[unit][mesh][exchange]") {
  // The hexagon less one face, and an arm that leaves the fan along its rim
  // edge 1-2, runs round to the right and below, and pokes its tip 11 into
  // the missing triangle (0, 1, 6):
  //   7 = (2, 0), 8 = (1, -0.6), 9 = (2, -1.2), 10 = (0.9, -0.9),
  //   11 = (0.6, -0.35); faces (1, 7, 2), (1, 8, 7), (8, 9, 7), (8, 10, 9),
  //   (10, 8, 11).
  // Vertex 0's corner is still 300 degrees and its face acute, so the
  // local criterion wants the entry; the face would cover vertex 11.
  tdvt::tri_list t = hexagon_less_one();
  t.xy.insert(t.xy.end(), {2, 0, 1, -0.6, 2, -1.2, 0.9, -0.9, 0.6, -0.35});
  t.tri.insert(t.tri.end(), {1, 7, 2, 1, 8, 7, 8, 9, 7, 8, 10, 9, 10, 8, 11});
  tdv_err err{};
  tdv_geom g = tdvt::exact_geom();
  mesh_ptr built = tdvt::build(t, &err);
  REQUIRE(built);
  REQUIRE(tdv_mesh_check(built.get(), &g, &err) == TDV_OK);
  mesh_ptr m(tdv_mesh_reserve(built.get(), 1, 1, &err));
  REQUIRE(m);
  CHECK(tdv_exchange_entry_wanted(m.get(), 0, &g) == 1);
  CHECK(tdv_mesh_enter(m.get(), 0, &g, nullptr, nullptr, &err) == TDV_EDEGEN);
  CHECK(std::string(err.msg).find("overlapping") != std::string::npos);
  // The arm's inner corner at 8 (four faces, 302 degrees) is the other
  // vertex that wants a face, the face of 1, 8 and 11 (58 degrees at 8),
  // which covers nothing: the stage refuses 0 and lets 8 in.
  for (tdv_idx v = 1; v < m->nv; v++)
    CHECK(tdv_exchange_entry_wanted(m.get(), v, &g) == (v == 8 ? 1 : 0));
  tdvt::fields_ptr f(tdv_fields_alloc(2 * m->ne, &err));
  REQUIRE(f);
  std::vector<unsigned char> ring(m->nf, 0);
  std::vector<int64_t> last(m->ne, 0);
  tdv_exchange_report rep{};
  REQUIRE(tdv_exchange_stage(m.get(), f.get(), ring.data(), last.data(), &g, &rep, &err) ==
          TDV_OK);
  CHECK(rep.refused == 1);
  CHECK(rep.entries == 1);
  REQUIRE(tdv_mesh_check(m.get(), &g, &err) == TDV_OK);
  CHECK(tdv_mesh_vertex_boundary(m.get(), 0));
  CHECK_FALSE(tdv_mesh_vertex_boundary(m.get(), 8));
}

TEST_CASE("the exchange stage: one exit, one entry, the new face's tensions and ring",
          "[unit][exchange]") {
  tdv_err err{};
  tdv_geom g = tdvt::exact_geom();
  // Exit: the square with the low centre.
  {
    mesh_ptr built = tdvt::build(square_with_low_centre(), &err);
    REQUIRE(built);
    mesh_ptr m(tdv_mesh_reserve(built.get(), 1, 1, &err));
    REQUIRE(m);
    tdvt::fields_ptr f(tdv_fields_alloc(2 * m->ne, &err));
    REQUIRE(f);
    tdv_fields_set_geometric(f.get(), m.get());
    std::vector<unsigned char> ring(m->nf, 0);
    std::vector<int64_t> last(m->ne, 7);
    tdv_exchange_report rep{};
    REQUIRE(tdv_exchange_stage(m.get(), f.get(), ring.data(), last.data(), &g, &rep, &err) ==
            TDV_OK);
    CHECK(rep.exits == 1);
    CHECK(rep.entries == 0);
    CHECK(rep.refused == 0);
    REQUIRE(tdv_mesh_check(m.get(), &g, &err) == TDV_OK);
    // A second stage finds nothing to do.
    REQUIRE(tdv_exchange_stage(m.get(), f.get(), ring.data(), last.data(), &g, &rep, &err) ==
            TDV_OK);
    CHECK(rep.exits + rep.entries + rep.refused == 0);
  }
  // Entry: the hexagon less one face, its tensions off their lengths.
  {
    mesh_ptr built = tdvt::build(hexagon_less_one(), &err);
    REQUIRE(built);
    mesh_ptr m(tdv_mesh_reserve(built.get(), 1, 1, &err));
    REQUIRE(m);
    tdvt::fields_ptr f(tdv_fields_alloc(2 * m->ne, &err));
    REQUIRE(f);
    for (tdv_idx h = 0; h < 2 * built->ne; h++) {
      f->T[h] = 1.25;
      f->Tp[h] = 0.5;
    }
    std::vector<unsigned char> ring(m->nf, 0);
    std::vector<int64_t> last(m->ne, 7);
    tdv_exchange_report rep{};
    REQUIRE(tdv_exchange_stage(m.get(), f.get(), ring.data(), last.data(), &g, &rep, &err) ==
            TDV_OK);
    CHECK(rep.exits == 0);
    CHECK(rep.entries == 1);
    const tdv_idx nf = built->nf, e = built->ne;
    REQUIRE(tdv_mesh_face_live(m.get(), nf));
    CHECK(ring[nf] == 1);
    CHECK(last[e] == INT64_MIN);
    CHECK(f->T[2 * e] == tdv_mesh_edge_length(m.get(), e));
    CHECK(f->T[2 * e + 1] == tdv_mesh_edge_length(m.get(), e));
    CHECK(f->Tp[2 * e + 1] == 0.0);
    tdv_idx h = m->face_he[nf];
    for (int k = 0; k < 3; k++, h = m->he_next[h]) {
      CHECK(f->Tp[h] == 0.0);
      if (tdv_he_edge(h) != e) CHECK(f->T[h] == 1.25); // taken from the boundary as it was
    }
  }
}

TEST_CASE("mesh check refuses a free slot out of its form", "[unit][mesh][exchange]") {
  tdv_err err{};
  tdv_geom g = tdvt::exact_geom();
  mesh_ptr built = tdvt::build(hexagon_less_one(), &err);
  REQUIRE(built);
  mesh_ptr m(tdv_mesh_reserve(built.get(), 1, 1, &err));
  REQUIRE(m);
  const tdv_idx e = built->ne;
  m->he_next[2 * e] = 0; // a free half-edge linked into the mesh
  CHECK(tdv_mesh_check(m.get(), &g, &err) == TDV_ETOPO);
  m->he_next[2 * e] = 2 * e;
  REQUIRE(tdv_mesh_check(m.get(), &g, &err) == TDV_OK);
  m->he_face[0] = built->nf; // a live half-edge naming the free face
  CHECK(tdv_mesh_check(m.get(), &g, &err) == TDV_ETOPO);
}
