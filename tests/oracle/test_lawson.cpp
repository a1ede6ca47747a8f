// test_lawson.cpp -- oracle tests of the T1 stage as a Lawson pass (f =
// NULL, threshold 0): displaced Delaunay triangulations are repaired to
// exactly CGAL's Delaunay triangulation of the displaced points, and a
// rounded co-circular lattice terminates with exact predicates but cycles
// until the flip cap with plain doubles.
#include <catch2/catch.hpp>

#include <gsl/gsl_rng.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mesh_fixtures.h"

extern "C" {
#include "oracle_gmp.h"
#include "tdv/tdv_t1.h"
}

namespace {

using tdvt::mesh_ptr;

using tdvt::rng_ptr;

std::vector<tdv_idx> delaunay(const tdv_geom &g, const std::vector<double> &xy) {
  size_t n = xy.size() / 2, cap = 2 * n, nt = 0;
  std::vector<tdv_idx> tri(3 * cap);
  tdv_err err{};
  tdv_status st = g.delaunay(n, xy.data(), tri.data(), cap, &nt, &err);
  INFO(err.msg);
  REQUIRE(st == TDV_OK);
  tri.resize(3 * nt);
  return tri;
}

std::vector<tdv_idx> canonical(const tdv_mesh *m) {
  std::vector<tdv_idx> t(3 * (size_t)m->nf);
  tdv_mesh_canonical_triangles(m, t.data());
  return t;
}

void point(const tdv_mesh *m, tdv_idx v, double p[2]) {
  p[0] = m->x[v];
  p[1] = m->y[v];
}

// Mark the vertices of every face that is not strictly counter-clockwise
// by the exact GMP orientation; returns the number of such faces.
int mark_inverted(const tdv_mesh *m, std::vector<char> &mark) {
  int n = 0;
  for (tdv_idx f = 0; f < m->nf; f++) {
    tdv_idx h = m->face_he[f], v[3];
    double p[3][2];
    for (int k = 0; k < 3; k++, h = m->he_next[h]) {
      v[k] = m->he_orig[h];
      point(m, v[k], p[k]);
    }
    if (tdv_oracle_orient2d(p[0], p[1], p[2]) == 1) continue;
    n++;
    for (tdv_idx w : v) mark[(size_t)w] = 1;
  }
  return n;
}

// Hull vertices stay; interior vertex v moves from xy[v] by amp[v] dir[v],
// amp starting at the mean spacing 1/sqrt(n).  While a face is inverted or
// flat, the moves of its vertices are halved (a zero move restores the valid
// Delaunay mesh, so this ends): the mesh stays a valid triangulation of the
// same convex hull with most points moved far.  Returns the rounds needed.
int displace(tdv_mesh *m, const std::vector<double> &xy,
             const std::vector<double> &dir) {
  const size_t n = (size_t)m->nv;
  std::vector<double> amp(n, 1.0 / std::sqrt((double)n));
  std::vector<char> mark(n);
  for (int rounds = 0;; rounds++) {
    for (size_t v = 0; v < n; v++) {
      double s = tdv_mesh_vertex_boundary(m, (tdv_idx)v) ? 0.0 : amp[v];
      m->x[v] = xy[2 * v] + s * dir[2 * v];
      m->y[v] = xy[2 * v + 1] + s * dir[2 * v + 1];
    }
    std::fill(mark.begin(), mark.end(), 0);
    if (mark_inverted(m, mark) == 0) return rounds;
    for (size_t v = 0; v < n; v++)
      if (mark[v]) amp[v] *= 0.5;
  }
}

// Interior edges whose kite is strictly non-Delaunay by GMP signs.
int illegal_edges(const tdv_mesh *m) {
  int n = 0;
  for (tdv_idx e = 0; e < m->ne; e++) {
    tdv_idx k[4];
    double p[4][2];
    if (!tdv_mesh_edge_interior(m, e)) continue;
    tdv_mesh_kite(m, e, k, nullptr);
    for (int i = 0; i < 4; i++) point(m, k[i], p[i]);
    n += tdv_oracle_incircle(p[0], p[1], p[2], p[3]) > 0;
  }
  return n;
}

tdv_t1_opts lawson_opts(tdv_idx cap) {
  tdv_t1_opts o = tdv_t1_opts_default(); // threshold 0: exact criterion
  o.max_flips = cap;
  return o;
}

} // namespace

TEST_CASE("oracle: Lawson flips repair displaced points to CGAL's Delaunay",
          "[oracle][t1]") {
  tdv_geom geo = tdvt::exact_geom();
  // Several seeds per size; one at the largest, whose cost grows as n^2 in
  // builds that check the whole mesh after every flip (TDV_MESH_CHECK).
  const struct {
    int n;
    unsigned long seed;
  } runs[] = {{30, 1},   {30, 2},   {30, 3},   {100, 1},  {100, 2},
              {100, 3},  {1000, 1}, {1000, 2}, {1000, 3}, {3000, 1}};
  for (const auto &run : runs) {
    const int n = run.n;
    const unsigned long seed = run.seed;
    INFO("n " << n << " seed " << seed);
    rng_ptr rng = tdvt::make_rng(seed);
    std::vector<double> xy(2 * (size_t)n), dir(2 * (size_t)n);
    for (double &v : xy) v = gsl_rng_uniform(rng.get());
    for (double &v : dir) v = 2.0 * gsl_rng_uniform(rng.get()) - 1.0;
    std::vector<tdv_idx> tri = delaunay(geo, xy);
    mesh_ptr m(tdv_mesh_alloc(n, xy.data(), (tdv_idx)(tri.size() / 3),
                              tri.data(), nullptr));
    REQUIRE(m);
    int rounds = displace(m.get(), xy, dir);
    std::vector<double> moved(2 * (size_t)n);
    for (tdv_idx v = 0; v < n; v++) {
      moved[2 * (size_t)v] = m->x[v];
      moved[2 * (size_t)v + 1] = m->y[v];
    }
    int before = illegal_edges(m.get());
    tdv_t1_opts o = lawson_opts(0);
    tdv_t1_report rep{-1, -1};
    tdv_err err{};
    tdv_status st = tdv_t1_stage(m.get(), nullptr, &geo, &o, 0, nullptr,
                                 nullptr, 0, NULL, &rep, &err);
    INFO(err.msg << "; rounds " << rounds << ", flips " << rep.flips
                 << ", illegal before " << before);
    REQUIRE(st == TDV_OK);
    // An exactly illegal edge always has a strictly convex kite, so an
    // exact Lawson pass never meets a refusal.
    CHECK(rep.refused == 0);
    CHECK(rep.flips >= before);
    CHECK(rep.flips >= n / 5); // the displacement forced real work
    CHECK(illegal_edges(m.get()) == 0);
    CHECK(tdv_mesh_check(m.get(), &geo, nullptr) == TDV_OK);
    CHECK(canonical(m.get()) == delaunay(geo, moved));
  }
}

TEST_CASE("oracle: a rounded co-circular lattice cycles with plain doubles only",
          "[oracle][t1]") {
  // The 6 x 6 square lattice p(i, j) = (c i - s j, s i + c j) with the
  // inexact rotation c = 0.8499.., s = 0.5269.. (cos, sin of 0.555 printed
  // with 17 digits), vertex 6 j + i, each square cut by its diagonal
  // (i, j)-(i+1, j+1).  Before rounding every square is co-circular; after
  // it some are strictly non-Delaunay (those flip once with exact signs)
  // and the rest legal.  The squares' kites are independent: a flip changes
  // only the two triangles of its own square, and the lattice edges stay
  // far from co-circular (opposite angles 45 + 45 degrees).
  //   With plain doubles a square cycles forever when all four evaluations
  // the flip sequence meets are positive: edge ab tested as (a, b, c; d),
  // then the new cd as (d, c, a; b), ab again as (b, a, d; c) (half-edge 2e
  // reversed) and cd as (c, d, b; a).  The construction was found once,
  // offline, by a deterministic scan: rotation angles 0.037 t, t = 1..39,
  // scales 1, 0.3, 0.7 and offsets (0, 0), (0.1, 0.2), evaluating these
  // signs with Python floats (IEEE doubles, the operation order of
  // incirclefast) and exact ones with Python fractions; this choice (t =
  // 15, scale 1, no offset) had the most cycling squares (5).  The test
  // re-derives its premises below with GMP and the bridge's naive table.
  const int k = 6;
  const double c = 0.8499004402698316, s = 0.5269433002033013;
  std::vector<double> xy;
  for (int j = 0; j < k; j++)
    for (int i = 0; i < k; i++) {
      xy.push_back(c * i - s * j);
      xy.push_back(s * i + c * j);
    }
  std::vector<tdv_idx> tri;
  for (int j = 0; j + 1 < k; j++)
    for (int i = 0; i + 1 < k; i++) {
      tdv_idx v00 = j * k + i, v10 = v00 + 1, v01 = v00 + k, v11 = v01 + 1;
      tri.insert(tri.end(), {v00, v10, v11, v00, v11, v01});
    }
  tdv_geom exact = tdvt::exact_geom(), naive;
  tdv_geom_cgal(&naive, TDV_PREDICATES_NAIVE, TDV_CONSTRUCTIONS_DOUBLE);
  auto P = [&](tdv_idx v) { return &xy[2 * (size_t)v]; };
  int exact_flips = 0, cycling = 0;
  for (int j = 0; j + 1 < k; j++)
    for (int i = 0; i + 1 < k; i++) {
      const double *a = P(j * k + i), *b = P((j + 1) * k + i + 1),
                   *cc = P((j + 1) * k + i), *d = P(j * k + i + 1);
      exact_flips += tdv_oracle_incircle(a, b, cc, d) > 0;
      cycling += naive.incircle(a, b, cc, d) > 0 && naive.incircle(d, cc, a, b) > 0 &&
                 naive.incircle(b, a, d, cc) > 0 && naive.incircle(cc, d, b, a) > 0;
    }
  REQUIRE(exact_flips > 0);
  REQUIRE(cycling > 0);

  const tdv_idx nv = k * k, nf = (tdv_idx)(tri.size() / 3);
  SECTION("exact predicates: each non-Delaunay square flips once, then stop") {
    mesh_ptr m(tdv_mesh_alloc(nv, xy.data(), nf, tri.data(), nullptr));
    tdv_t1_opts o = lawson_opts(1000);
    tdv_t1_report rep;
    REQUIRE(tdv_t1_stage(m.get(), nullptr, &exact, &o, 0, nullptr, nullptr, 0, NULL,
                         &rep, nullptr) == TDV_OK);
    CHECK(rep.flips == exact_flips);
    CHECK(rep.refused == 0);
    CHECK(illegal_edges(m.get()) == 0);
    CHECK(tdv_mesh_check(m.get(), &exact, nullptr) == TDV_OK);
  }
  SECTION("plain doubles: the flip cap is reached, the mesh stays valid") {
    mesh_ptr m(tdv_mesh_alloc(nv, xy.data(), nf, tri.data(), nullptr));
    tdv_t1_opts o = lawson_opts(1000);
    tdv_t1_report rep;
    tdv_err err{};
    CHECK(tdv_t1_stage(m.get(), nullptr, &naive, &o, 0, nullptr, nullptr, 0, NULL,
                       &rep, &err) == TDV_ENOCONV);
    CHECK(rep.flips == 1000);
    CHECK(std::string(err.msg).find("flip cycle") != std::string::npos);
    CHECK(tdv_mesh_check(m.get(), &exact, nullptr) == TDV_OK);
  }
}
