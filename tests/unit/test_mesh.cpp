// test_mesh.cpp -- the half-edge mesh: build, invariants, check, clone, kite,
// flip and its refusals, canonical triangles.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "mesh_fixtures.h"

namespace {

using tdvt::mesh_ptr;

// Field-by-field, byte-by-byte equality of two meshes (counts and arrays).
using tdvt::same_mesh;

// The vertex cycle of face f starting at face_he[f].
std::vector<tdv_idx> face_cycle(const tdv_mesh *m, tdv_idx f) {
  std::vector<tdv_idx> v;
  tdv_idx h = m->face_he[f];
  for (int k = 0; k < 3; k++, h = m->he_next[h]) v.push_back(m->he_orig[h]);
  return v;
}

std::vector<tdv_idx> canonical(const tdv_mesh *m) {
  std::vector<tdv_idx> t(3 * (size_t)m->nf);
  tdv_mesh_canonical_triangles(m, t.data());
  return t;
}

// alloc must refuse t with code and a message containing what.
void expect_refused(const tdvt::tri_list &t, tdv_status code, const char *what) {
  tdv_err err{};
  mesh_ptr m = tdvt::build(t, &err);
  CHECK(m == nullptr);
  CHECK(err.code == code);
  CHECK(std::string(err.msg).find(what) != std::string::npos);
}

const double ka[2] = {0.0, 0.0}, kb[2] = {1.0, 0.0}, kc[2] = {0.5, 0.8},
             kd[2] = {0.5, -0.7};

} // namespace

TEST_CASE("lattice patch builds with canonical ids and passes check", "[unit][mesh]") {
  const int nx = 6, ny = 5;
  tdvt::tri_list t = tdvt::lattice(nx, ny, 1.0);
  tdv_err err{};
  mesh_ptr m = tdvt::build(t, &err);
  REQUIRE(m);
  tdv_geom g = tdvt::exact_geom();
  REQUIRE(tdv_mesh_check(m.get(), &g, &err) == TDV_OK);
  // A disk: V - E + F = 1 gives E = V + F - 1 = 30 + 40 - 1.
  CHECK(m->nv == nx * ny);
  CHECK(m->nf == 2 * (nx - 1) * (ny - 1));
  CHECK(m->ne == m->nv + m->nf - 1);
  // Canonical edges: (min, max) strictly increasing, 2e leaves the smaller id.
  for (tdv_idx e = 0; e < m->ne; e++) {
    CHECK(m->he_orig[2 * e] < m->he_orig[2 * e + 1]);
    if (e > 0) {
      auto key = [&](tdv_idx k) {
        return std::make_pair(m->he_orig[2 * k], m->he_orig[2 * k + 1]);
      };
      CHECK(key(e - 1) < key(e));
    }
  }
  // Face f is input triangle f, face_he[f] its side tri[3f] -> tri[3f+1].
  for (tdv_idx f = 0; f < m->nf; f++) {
    std::vector<tdv_idx> c = face_cycle(m.get(), f);
    CHECK(c == std::vector<tdv_idx>(t.tri.begin() + 3 * f, t.tri.begin() + 3 * f + 3));
  }
  // Boundary: 2 (nx - 1) + 2 (ny - 1) = 18 faceless half-edges, each linked
  // to the one leaving its destination; the loop encloses negative area
  // (clockwise), 2 x signed area = sum of cross products of its edges.
  int nb = 0;
  double twice_area = 0.0;
  for (tdv_idx h = 0; h < 2 * m->ne; h++) {
    if (m->he_face[h] != TDV_NONE) continue;
    nb++;
    tdv_idx u = m->he_orig[h], v = tdv_mesh_he_dest(m.get(), h);
    CHECK(m->he_orig[m->he_next[h]] == v);
    twice_area += m->x[u] * m->y[v] - m->x[v] * m->y[u];
  }
  CHECK(nb == 2 * (nx - 1) + 2 * (ny - 1));
  // The patch is a parallelogram-like strip of 40 unit triangles, each of
  // area sqrt(3)/4; the boundary loop runs around it clockwise.
  CHECK(twice_area == Approx(-2.0 * 40 * std::sqrt(3.0) / 4.0).epsilon(1e-12));
  // vert_he: the boundary half-edge of a boundary vertex, else the lowest
  // outgoing id.
  for (tdv_idx v = 0; v < m->nv; v++) {
    int i = v % nx, j = v / nx;
    bool boundary = i == 0 || i == nx - 1 || j == 0 || j == ny - 1;
    CHECK(tdv_mesh_vertex_boundary(m.get(), v) == (int)boundary);
    if (!boundary) {
      tdv_idx lowest = -1;
      for (tdv_idx h = 0; h < 2 * m->ne && lowest < 0; h++)
        if (m->he_orig[h] == v) lowest = h;
      CHECK(m->vert_he[v] == lowest);
    }
  }
}

TEST_CASE("alloc refuses bad input, naming the ids", "[unit][mesh]") {
  tdvt::tri_list k = tdvt::kite(ka, kb, kc, kd);
  SECTION("id out of range") {
    tdvt::tri_list t = k;
    t.tri[4] = 4;
    expect_refused(t, TDV_ETOPO, "triangle 1 has vertex id 4");
    t.tri[4] = -1;
    expect_refused(t, TDV_ETOPO, "vertex id -1");
  }
  SECTION("repeated vertex") {
    tdvt::tri_list t = k;
    t.tri[5] = 1;
    expect_refused(t, TDV_ETOPO, "triangle 1 (1 0 1) repeats a vertex");
  }
  SECTION("duplicated triangle") {
    tdvt::tri_list t = k;
    t.tri = {0, 1, 2, 1, 2, 0};  // the same face, rotated
    t.xy.resize(6);
    expect_refused(t, TDV_ETOPO, "directed edge 0->1 used by triangles 0 and 1");
  }
  SECTION("mis-oriented triangle") {
    tdvt::tri_list t = k;
    t.tri = {0, 1, 2, 0, 1, 3};  // (a, b, d) runs a->b like face 0
    expect_refused(t, TDV_ETOPO, "directed edge 0->1 used by triangles 0 and 1");
  }
  SECTION("unused vertex") {
    tdvt::tri_list t = k;
    t.xy.insert(t.xy.end(), {5.0, 5.0});
    expect_refused(t, TDV_ETOPO, "vertex 4 is used by no triangle");
  }
  SECTION("pinched vertex: two triangles sharing only a vertex") {
    tdvt::tri_list t;
    t.xy = {0, 0, 1, 0, 0, 1, -1, 0, 0, -1};
    t.tri = {0, 1, 2, 0, 3, 4};
    expect_refused(t, TDV_ETOPO, "vertex 0 is pinched");
  }
  SECTION("two closed fans at one vertex") {
    // Vertex 0 is the centre of triangle 1 2 3 and of triangle 4 5 6: no
    // boundary gap at 0, but two fans.
    tdvt::tri_list t;
    t.xy = {0, 0, 1, 0, 0, 1, -1, -1, 2, 0, 0, 2, -2, -2};
    t.tri = {0, 1, 2, 0, 2, 3, 0, 3, 1, 0, 4, 5, 0, 5, 6, 0, 6, 4};
    expect_refused(t, TDV_ETOPO, "vertex 0 is non-manifold");
  }
  SECTION("bad arguments") {
    tdv_err err{};
    CHECK(tdv_mesh_alloc(2, k.xy.data(), 2, k.tri.data(), &err) == nullptr);
    CHECK(err.code == TDV_EINVAL);
    CHECK(tdv_mesh_alloc(4, k.xy.data(), 0, k.tri.data(), &err) == nullptr);
    CHECK(err.code == TDV_EINVAL);
    CHECK(tdv_mesh_alloc(4, nullptr, 2, k.tri.data(), &err) == nullptr);
    CHECK(err.code == TDV_EINVAL);
  }
  SECTION("non-finite position") {
    tdvt::tri_list t = k;
    t.xy[5] = std::nan("");
    expect_refused(t, TDV_ERANGE, "vertex 2 not finite");
  }
}

namespace {
// The ids a corruption acts on: an interior vertex, a face, a boundary
// half-edge and a face half-edge.
struct target {
  tdv_idx v, f, hb, hi;
};

// Break one invariant of c (case k, 0 <= k < n_corruptions); its name.
const int n_corruptions = 15;
const char *corrupt(tdv_mesh *c, int k, target t) {
  tdv_idx n = c->he_next[t.hi], p = c->he_prev[t.hi];
  switch (k) {
  case 0: c->vert_he[t.v] = 2 * c->ne; return "vert_he out of range";
  case 1: c->vert_he[t.v] = tdv_he_twin(c->vert_he[t.v]); return "vert_he not leaving its vertex";
  case 2: /* next(twin(hb)) leaves orig(hb) inside a face */
    c->vert_he[c->he_orig[t.hb]] = c->he_next[tdv_he_twin(t.hb)];
    return "boundary vertex with an interior vert_he";
  case 3: c->he_next[t.hi] = -2; return "next out of range";
  case 4: c->he_prev[t.hi] = t.hi; return "prev not the inverse of next";
  case 5: /* the face cycle reversed: origins no longer chain */
    c->he_next[t.hi] = p, c->he_next[p] = n, c->he_next[n] = t.hi;
    c->he_prev[p] = t.hi, c->he_prev[n] = p, c->he_prev[t.hi] = n;
    return "face cycle reversed";
  case 6: c->he_orig[t.hi] = (c->he_orig[t.hi] + 1) % c->nv; return "origin off the chain";
  case 7: c->he_orig[t.hi] = c->nv; return "origin out of range";
  case 8: c->he_face[t.hi] = c->nf; return "face id out of range";
  case 9: c->he_face[t.hi] = (t.f + 1) % c->nf; return "face id differing along next";
  case 10: c->he_face[t.hi] = TDV_NONE; return "face half-edge made faceless";
  case 11: c->he_face[t.hb] = t.f; return "boundary half-edge given a face";
  case 12: c->face_he[t.f] = c->face_he[(t.f + 1) % c->nf]; return "face_he in another face";
  case 13: c->face_he[t.f] = -1; return "face_he out of range";
  default: c->nf = -1; return "negative count";
  }
}
} // namespace

TEST_CASE("check reports each corrupted invariant", "[unit][mesh]") {
  mesh_ptr m = tdvt::build(tdvt::lattice(5, 4, 1.0));
  REQUIRE(m);
  tdv_geom g = tdvt::exact_geom();
  REQUIRE(tdv_mesh_check(m.get(), &g, nullptr) == TDV_OK);
  target t{6, 3, -1, -1};  // vertex 6 (i = 1, j = 1) is interior
  REQUIRE(!tdv_mesh_vertex_boundary(m.get(), t.v));
  for (tdv_idx h = 0; h < 2 * m->ne && t.hb < 0; h++)
    if (m->he_face[h] == TDV_NONE) t.hb = h;
  REQUIRE(t.hb >= 0);
  t.hi = m->face_he[t.f];
  for (int k = 0; k < n_corruptions; k++) {
    tdv_err err{};
    mesh_ptr c(tdv_mesh_clone(m.get(), &err));
    REQUIRE(c);
    INFO(corrupt(c.get(), k, t));
    CHECK(tdv_mesh_check(c.get(), nullptr, &err) == TDV_ETOPO);
    CHECK(std::string(err.msg).rfind("mesh check:", 0) == 0);
  }
  CHECK(tdv_mesh_check(nullptr, nullptr, nullptr) == TDV_ETOPO);
}

TEST_CASE("check rejects meshes alloc accepts but that are no disk", "[unit][mesh]") {
  tdv_err err{};
  SECTION("annulus: two boundary loops") {
    // Inner square 0..3 (the hole), outer square 4..7; side k is the quad
    // (o_k, o_k+1, i_k+1, i_k), cut into two counter-clockwise triangles.
    tdvt::tri_list t;
    t.xy = {-1, -1, 1, -1, 1, 1, -1, 1, -2, -2, 2, -2, 2, 2, -2, 2};
    for (tdv_idx k = 0; k < 4; k++) {
      tdv_idx i0 = k, i1 = (k + 1) % 4, o0 = 4 + k, o1 = 4 + (k + 1) % 4;
      t.tri.insert(t.tri.end(), {o0, o1, i1, o0, i1, i0});
    }
    mesh_ptr m = tdvt::build(t, &err);
    REQUIRE(m);
    CHECK(tdv_mesh_check(m.get(), nullptr, &err) == TDV_ETOPO);
    CHECK(std::string(err.msg).find("more than one loop") != std::string::npos);
  }
  // A closed tetrahedron surface on 4 vertices: each directed edge once.
  const std::vector<tdv_idx> tet = {0, 1, 2, 0, 2, 3, 0, 3, 1, 1, 3, 2};
  SECTION("closed surface: no boundary") {
    tdvt::tri_list t;
    t.xy = {0, 0, 1, 0, 0, 1, 1, 1};
    t.tri = tet;
    mesh_ptr m = tdvt::build(t, &err);
    REQUIRE(m);
    CHECK(tdv_mesh_check(m.get(), nullptr, &err) == TDV_ETOPO);
    CHECK(std::string(err.msg).find("no boundary") != std::string::npos);
  }
  SECTION("disk plus a closed surface: Euler characteristic 3") {
    // V - E + F = (4 - 5 + 2) + (4 - 6 + 4) = 3 with a single boundary loop.
    tdvt::tri_list t = tdvt::kite(ka, kb, kc, kd);
    t.xy.insert(t.xy.end(), {5, 5, 6, 5, 5, 6, 6, 6});
    for (tdv_idx i : tet) t.tri.push_back(i + 4);
    mesh_ptr m = tdvt::build(t, &err);
    REQUIRE(m);
    CHECK(tdv_mesh_check(m.get(), nullptr, &err) == TDV_ETOPO);
    CHECK(std::string(err.msg).find("V - E + F = 8 - 11 + 6") != std::string::npos);
  }
  SECTION("clockwise face: TDV_EDEGEN by the predicate only") {
    const double c_below[2] = {0.5, -0.3};  // face (a, b, c) clockwise
    mesh_ptr m = tdvt::build(tdvt::kite(ka, kb, c_below, kd), &err);
    REQUIRE(m);
    tdv_geom g = tdvt::exact_geom();
    CHECK(tdv_mesh_check(m.get(), nullptr, &err) == TDV_OK);
    CHECK(tdv_mesh_check(m.get(), &g, &err) == TDV_EDEGEN);
    CHECK(std::string(err.msg).find("face 0 (0 1 2)") != std::string::npos);
  }
  SECTION("collinear face: TDV_EDEGEN") {
    const double c_on[2] = {0.5, 0.0};
    mesh_ptr m = tdvt::build(tdvt::kite(ka, kb, c_on, kd), &err);
    REQUIRE(m);
    tdv_geom g = tdvt::exact_geom();
    CHECK(tdv_mesh_check(m.get(), &g, &err) == TDV_EDEGEN);
  }
}

TEST_CASE("a flip that leaves a failing mesh check is an internal error and not a refusal (issue 13)",
          "[unit][mesh]") {
  // Two kites, two components: tdv_mesh_alloc builds it (the mesh reader
  // now refuses such files), its check fails before and after a flip.  In
  // the build that checks the mesh after every flip (TDV_MESH_CHECK) the
  // flip of a kite's diagonal is TDV_EINTERNAL naming the edge; without it
  // the flip is done.  A T1 stage passes the error on instead of counting a
  // refusal.
  tdvt::tri_list t = tdvt::kite(ka, kb, kc, kd);
  const size_t nv = t.xy.size() / 2;
  for (size_t i = 0; i < 2 * nv; i++) t.xy.push_back(t.xy[i] + (i % 2 == 0 ? 5.0 : 0.0));
  const size_t ntri = t.tri.size();
  for (size_t i = 0; i < ntri; i++) t.tri.push_back(t.tri[i] + (tdv_idx)nv);
  tdv_err err{};
  mesh_ptr m = tdvt::build(t, &err);
  REQUIRE(m);
  tdv_geom g = tdvt::exact_geom();
  tdv_idx e = TDV_NONE;
  for (tdv_idx k = 0; k < m->ne && e == TDV_NONE; k++)
    if (tdv_mesh_edge_interior(m.get(), k)) e = k;
  REQUIRE(e != TDV_NONE);
  const tdv_status st = tdv_mesh_flip(m.get(), e, &g, &err);
#ifdef TDV_MESH_CHECK
  CHECK(st == TDV_EINTERNAL);
  CHECK(std::string(err.msg).find("mesh: the flip of edge " + std::to_string(e) +
                                  " broke the mesh: mesh check: boundary loop") == 0);
#else
  CHECK(st == TDV_OK);
#endif
}

namespace {
// Vertex 0 at the centre of triangle 1 2 3: three faces, every interior
// edge's kite has apices joined by a boundary edge.
tdvt::tri_list valence3() {
  tdvt::tri_list t;
  t.xy = {0, 0, 1, 0, -0.5, 0.8, -0.5, -0.8};
  t.tri = {0, 1, 2, 0, 2, 3, 0, 3, 1};
  return t;
}
} // namespace

TEST_CASE("check catches a doubled edge", "[unit][mesh]") {
  // Rewire edge 0 (0-1) of the valence-3 fan as a flip would, without the
  // refusal: the new diagonal 3-2 doubles the boundary edge 2-3.
  mesh_ptr m = tdvt::build(valence3());
  REQUIRE(m);
  tdv_idx h0 = 0, h1 = 1, n0 = m->he_next[h0], p0 = m->he_prev[h0];
  tdv_idx n1 = m->he_next[h1], p1 = m->he_prev[h1];
  tdv_idx f0 = m->he_face[h0], f1 = m->he_face[h1];
  tdv_idx c = m->he_orig[p0], d = m->he_orig[p1];
  auto cyc = [&](tdv_idx f, tdv_idx a, tdv_idx b, tdv_idx e) {
    m->he_next[a] = b, m->he_next[b] = e, m->he_next[e] = a;
    m->he_prev[b] = a, m->he_prev[e] = b, m->he_prev[a] = e;
    m->he_face[a] = m->he_face[b] = m->he_face[e] = f;
    m->face_he[f] = a;
  };
  m->he_orig[h0] = d;
  m->he_orig[h1] = c;
  cyc(f0, h0, p0, n1);
  cyc(f1, h1, p1, n0);
  if (m->vert_he[0] == h0) m->vert_he[0] = n1;
  tdv_err err{};
  CHECK(tdv_mesh_check(m.get(), nullptr, &err) == TDV_ETOPO);
  CHECK(std::string(err.msg).find("joined by edges") != std::string::npos);
}

TEST_CASE("flip of a kite gives the documented faces and ids", "[unit][mesh]") {
  tdvt::tri_list t = tdvt::kite(ka, kb, kc, kd);
  mesh_ptr m = tdvt::build(t);
  REQUIRE(m);
  tdv_geom g = tdvt::exact_geom();
  tdv_err err{};
  // Edges sorted by (min, max): 0-1, 0-2, 0-3, 1-2, 1-3.
  REQUIRE(m->ne == 5);
  tdv_idx k[4];
  REQUIRE(tdv_mesh_kite(m.get(), 0, k, &err) == TDV_OK);
  CHECK(std::vector<tdv_idx>(k, k + 4) == std::vector<tdv_idx>{0, 1, 2, 3});
  CHECK(tdv_mesh_kite(m.get(), 1, k, &err) == TDV_EINVAL);
  CHECK(tdv_mesh_kite(m.get(), 5, k, &err) == TDV_EINVAL);
  const std::vector<tdv_idx> before = canonical(m.get());
  std::vector<tdv_idx> orig_outer;
  for (tdv_idx h = 2; h < 10; h++) orig_outer.push_back(m->he_orig[h]);

  REQUIRE(tdv_mesh_flip(m.get(), 0, &g, &err) == TDV_OK);
  REQUIRE(tdv_mesh_check(m.get(), &g, &err) == TDV_OK);
  // 2e runs d -> c in f0 = (d, c, a); 2e+1 runs c -> d in f1 = (c, d, b).
  CHECK(m->he_orig[0] == 3);
  CHECK(m->he_orig[1] == 2);
  CHECK(m->he_face[0] == 0);
  CHECK(m->he_face[1] == 1);
  CHECK(face_cycle(m.get(), 0) == std::vector<tdv_idx>{3, 2, 0});
  CHECK(face_cycle(m.get(), 1) == std::vector<tdv_idx>{2, 3, 1});
  for (tdv_idx h = 2; h < 10; h++) CHECK(m->he_orig[h] == orig_outer[h - 2]);
  CHECK(canonical(m.get()) == std::vector<tdv_idx>{0, 3, 2, 1, 2, 3});
  CHECK(tdv_mesh_edge_length(m.get(), 0) == Approx(1.5).epsilon(1e-15));

  // The second flip runs on kite (d, c, a, b) and restores the triangles
  // (with the two face ids swapped: f0 now holds (b, a, d)).
  REQUIRE(tdv_mesh_kite(m.get(), 0, k, &err) == TDV_OK);
  CHECK(std::vector<tdv_idx>(k, k + 4) == std::vector<tdv_idx>{3, 2, 0, 1});
  REQUIRE(tdv_mesh_flip(m.get(), 0, &g, &err) == TDV_OK);
  REQUIRE(tdv_mesh_check(m.get(), &g, &err) == TDV_OK);
  CHECK(canonical(m.get()) == before);
  CHECK(face_cycle(m.get(), 0) == std::vector<tdv_idx>{1, 0, 3});
}

TEST_CASE("flip moves vert_he off the flipped edge", "[unit][mesh]") {
  mesh_ptr m = tdvt::build(tdvt::lattice(5, 5, 1.0));
  REQUIRE(m);
  tdv_geom g = tdvt::exact_geom();
  tdv_err err{};
  int moved = 0;
  // Interior vertex b's vert_he is its lowest outgoing id, the 2e+1 of its
  // edge to its smallest neighbour; flipping that edge moves it to
  // next(2e) = b -> c.
  for (tdv_idx e = 0; e < m->ne && moved < 3; e++) {
    tdv_idx b = m->he_orig[2 * e + 1];
    if (!tdv_mesh_edge_interior(m.get(), e) || m->vert_he[b] != 2 * e + 1) continue;
    mesh_ptr c(tdv_mesh_clone(m.get(), &err));
    tdv_idx n0 = c->he_next[2 * e];  // b -> c, outer, leaving b
    REQUIRE(tdv_mesh_flip(c.get(), e, &g, &err) == TDV_OK);
    CHECK(c->vert_he[b] == n0);
    CHECK(tdv_mesh_check(c.get(), &g, &err) == TDV_OK);
    moved++;
  }
  CHECK(moved == 3);
  // The same at a: point vert_he of an interior vertex a at 2e (still a
  // valid choice), flip, and it moves to next(2e+1) = a -> d.
  tdv_idx e = 0;
  while (!tdv_mesh_edge_interior(m.get(), e) ||
         tdv_mesh_vertex_boundary(m.get(), m->he_orig[2 * e]))
    e++;
  tdv_idx a = m->he_orig[2 * e];
  m->vert_he[a] = 2 * e;
  REQUIRE(tdv_mesh_check(m.get(), &g, &err) == TDV_OK);
  tdv_idx n1 = m->he_next[2 * e + 1];
  REQUIRE(tdv_mesh_flip(m.get(), e, &g, &err) == TDV_OK);
  CHECK(m->vert_he[a] == n1);
  CHECK(tdv_mesh_check(m.get(), &g, &err) == TDV_OK);
}

TEST_CASE("refused flips leave the mesh untouched", "[unit][mesh]") {
  tdv_geom g = tdvt::exact_geom();
  tdv_err err{};
  auto refused = [&](const tdvt::tri_list &t, tdv_idx e, const tdv_geom *geo,
                     tdv_status code, const char *what) {
    mesh_ptr m = tdvt::build(t);
    REQUIRE(m);
    mesh_ptr c(tdv_mesh_clone(m.get(), &err));
    CHECK(tdv_mesh_flip(c.get(), e, geo, &err) == code);
    CHECK(std::string(err.msg).find(what) != std::string::npos);
    CHECK(same_mesh(m.get(), c.get()));
  };
  const tdvt::tri_list k = tdvt::kite(ka, kb, kc, kd);
  refused(k, 1, &g, TDV_EINVAL, "edge 1 is on the boundary");
  refused(k, -1, &g, TDV_EINVAL, "edge -1 outside");
  refused(k, 0, nullptr, TDV_EINVAL, "without geometry");
  refused(valence3(), 0, &g, TDV_ETOPO, "apices 2 and 3 are already joined");
  // Reflex at a: d left of the line c -> a extended, orient2d(d, c, a) < 0.
  const double d_reflex[2] = {-0.5, -0.1};
  refused(tdvt::kite(ka, kb, kc, d_reflex), 0, &g, TDV_EDEGEN, "not strictly convex");
  // a exactly on the segment c d: orient2d(d, c, a) = 0, strictly refused.
  const double c_diag[2] = {1.0, 1.0}, d_diag[2] = {-1.0, -1.0};
  refused(tdvt::kite(ka, kb, c_diag, d_diag), 0, &g, TDV_EDEGEN, "not strictly convex");
  // Same at b: b on the segment c d.
  const double c_b[2] = {0.0, 1.0}, d_b[2] = {2.0, -1.0};
  refused(tdvt::kite(ka, kb, c_b, d_b), 0, &g, TDV_EDEGEN, "kite 0 1 2 3");
}

TEST_CASE("clone equals the original and is independent", "[unit][mesh]") {
  mesh_ptr m = tdvt::build(tdvt::lattice(4, 4, 2.0));
  REQUIRE(m);
  tdv_err err{};
  mesh_ptr c(tdv_mesh_clone(m.get(), &err));
  REQUIRE(c);
  CHECK(same_mesh(m.get(), c.get()));
  CHECK(c->x != m->x);
  c->x[0] += 1.0;
  CHECK(!same_mesh(m.get(), c.get()));
  CHECK(tdv_mesh_clone(nullptr, &err) == nullptr);
  CHECK(err.code == TDV_EINVAL);
  tdv_mesh_free(nullptr);
}

TEST_CASE("canonical triangles: smallest first, counter-clockwise, sorted", "[unit][mesh]") {
  mesh_ptr m = tdvt::build(tdvt::lattice(6, 6, 1.0));
  REQUIRE(m);
  tdv_geom g = tdvt::exact_geom();
  tdv_err err{};
  // Scramble the face storage by flipping every fourth interior edge that
  // the mesh accepts (equilateral rhombi are convex).
  for (tdv_idx e = 0; e < m->ne; e += 4)
    if (tdv_mesh_edge_interior(m.get(), e)) tdv_mesh_flip(m.get(), e, &g, &err);
  REQUIRE(tdv_mesh_check(m.get(), &g, &err) == TDV_OK);
  std::vector<tdv_idx> t = canonical(m.get());
  std::vector<std::vector<tdv_idx>> faces, rows;
  for (tdv_idx f = 0; f < m->nf; f++) {
    const tdv_idx *r = &t[3 * (size_t)f];
    CHECK(r[0] < r[1]);
    CHECK(r[0] < r[2]);
    double p[3][2];
    for (int i = 0; i < 3; i++) p[i][0] = m->x[r[i]], p[i][1] = m->y[r[i]];
    CHECK(g.orient2d(p[0], p[1], p[2]) == 1);
    rows.push_back({r[0], r[1], r[2]});
    // The same face from the mesh, rotated to its smallest id.
    std::vector<tdv_idx> c = face_cycle(m.get(), f);
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    faces.push_back(c);
  }
  CHECK(std::is_sorted(rows.begin(), rows.end()));
  CHECK(std::adjacent_find(rows.begin(), rows.end()) == rows.end());
  std::sort(faces.begin(), faces.end());
  CHECK(faces == rows);
}

TEST_CASE("edge length is the tension-space distance", "[unit][mesh]") {
  // 3-4-5 right triangle: |(3, 4) - (0, 0)| = 5 exactly in binary.
  tdvt::tri_list t;
  t.xy = {0, 0, 3, 4, -4, 3};
  t.tri = {0, 1, 2};
  mesh_ptr m = tdvt::build(t);
  REQUIRE(m);
  CHECK(tdv_mesh_edge_length(m.get(), 0) == 5.0);  // edge 0-1
  CHECK(tdv_mesh_edge_length(m.get(), 1) == 5.0);  // edge 0-2
  // edge 1-2: |(3, 4) - (-4, 3)| = |(7, 1)| = sqrt(50)
  CHECK(tdv_mesh_edge_length(m.get(), 2) == Approx(std::sqrt(50.0)).epsilon(1e-15));
}
