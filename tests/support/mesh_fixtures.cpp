/*
 * mesh_fixtures.cpp -- the fixtures of mesh_fixtures.h.
 */
#include "mesh_fixtures.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

extern "C" {
#include "tdv/tdv_tension.h"
}

namespace tdvt {

tri_list lattice(int nx, int ny, double a) {
  tri_list t;
  const double h = a * std::sqrt(3.0) / 2.0;
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      t.xy.push_back(a * (i + 0.5 * (j % 2)));
      t.xy.push_back(h * j);
    }
  /* Between rows j and j+1 the upper row is shifted right (j even) or left
   * (j odd) by a / 2 relative to the lower one:
   *
   *   j even:  u0 ---- u1          j odd:  u0 ---- u1
   *           /  \    /                      \    /  \
   *         l0 ---- l1                        l0 ---- l1      */
  for (int j = 0; j + 1 < ny; j++)
    for (int i = 0; i + 1 < nx; i++) {
      tdv_idx l0 = j * nx + i, l1 = l0 + 1, u0 = l0 + nx, u1 = u0 + 1;
      const tdv_idx even[6] = {l0, l1, u0, l1, u1, u0};
      const tdv_idx odd[6] = {l0, u1, u0, l0, l1, u1};
      const tdv_idx *q = j % 2 == 0 ? even : odd;
      t.tri.insert(t.tri.end(), q, q + 6);
    }
  return t;
}

tri_list kite(const double a[2], const double b[2], const double c[2],
              const double d[2]) {
  tri_list t;
  t.xy = {a[0], a[1], b[0], b[1], c[0], c[1], d[0], d[1]};
  t.tri = {0, 1, 2, 1, 0, 3};
  return t;
}

tri_list hexagon(double r) {
  tri_list t;
  t.xy = {0.0, 0.0};
  for (int k = 0; k < 6; k++) {
    double th = k * std::acos(-1.0) / 3.0;
    t.xy.push_back(r * std::cos(th));
    t.xy.push_back(r * std::sin(th));
  }
  for (tdv_idx k = 1; k <= 6; k++) t.tri.insert(t.tri.end(), {0, k, k % 6 + 1});
  return t;
}

mesh_ptr build(const tri_list &t, tdv_err *err) {
  return mesh_ptr(tdv_mesh_alloc(t.nv(), t.xy.data(), t.nf(), t.tri.data(), err));
}

tdv_geom exact_geom() {
  tdv_geom g;
  tdv_geom_cgal(&g, TDV_PREDICATES_EXACT, TDV_CONSTRUCTIONS_EXACT);
  return g;
}

tdv_geom naive_geom() {
  tdv_geom g;
  tdv_geom_cgal(&g, TDV_PREDICATES_NAIVE, TDV_CONSTRUCTIONS_DOUBLE);
  return g;
}

bool same_mesh(const tdv_mesh *a, const tdv_mesh *b) {
  size_t nv = (size_t)a->nv, nhe = 2 * (size_t)a->ne, nf = (size_t)a->nf;
  return a->nv == b->nv && a->ne == b->ne && a->nf == b->nf &&
         !std::memcmp(a->x, b->x, nv * sizeof(double)) &&
         !std::memcmp(a->y, b->y, nv * sizeof(double)) &&
         !std::memcmp(a->vert_he, b->vert_he, nv * sizeof(tdv_idx)) &&
         !std::memcmp(a->he_next, b->he_next, nhe * sizeof(tdv_idx)) &&
         !std::memcmp(a->he_prev, b->he_prev, nhe * sizeof(tdv_idx)) &&
         !std::memcmp(a->he_orig, b->he_orig, nhe * sizeof(tdv_idx)) &&
         !std::memcmp(a->he_face, b->he_face, nhe * sizeof(tdv_idx)) &&
         !std::memcmp(a->face_he, b->face_he, nf * sizeof(tdv_idx));
}

std::vector<unsigned char> ring_of(const tdv_mesh *m) {
  std::vector<unsigned char> ring((size_t)m->nf);
  tdv_tension_ring(m, ring.data());
  return ring;
}

tdv_scene patch_scene(int kind, int nx, int ny, double shear, int seed) {
  tdv_scene sc = tdv_scene_default();
  sc.seed = seed;
  sc.initial_kind = kind;
  sc.nx = nx;
  sc.ny = ny;
  sc.shear = shear;
  sc.pictures = 0;
  tdv_err err{};
  REQUIRE(tdv_scene_finish(&sc, &err) == TDV_OK);
  return sc;
}

} // namespace tdvt
