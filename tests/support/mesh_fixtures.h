/*
 * mesh_fixtures.h -- small meshes for tests, built from coordinates: a
 * triangular lattice patch, a two-face kite, a regular hexagon fan.  Each
 * fixture is a plain triangle list (tdvt::tri_list) that a test may edit
 * (move a point, corrupt a triangle) before building it with tdvt::build.
 * C++ test code only; the meshes are those of tdv_mesh.h.
 */
#ifndef TDVT_MESH_FIXTURES_H
#define TDVT_MESH_FIXTURES_H

#include <vector>

extern "C" {
#include "tdv/tdv_geom.h"
#include "tdv/tdv_mesh.h"
#include "tdv/tdv_scene.h"
}
#include "owners.h"

namespace tdvt {

/** Points xy[2 nv] and counter-clockwise triangles tri[3 nf]. */
struct tri_list {
  std::vector<double> xy;
  std::vector<tdv_idx> tri;
  tdv_idx nv() const { return (tdv_idx)(xy.size() / 2); }
  tdv_idx nf() const { return (tdv_idx)(tri.size() / 3); }
};

/** Triangular lattice patch of nx by ny points, spacing a: vertex
 *  v = j nx + i at (a (i + (j mod 2) / 2), a j sqrt(3) / 2).  Every
 *  triangle is equilateral with side a; 2 (nx - 1)(ny - 1) faces.  Interior
 *  vertices (0 < i < nx - 1, 0 < j < ny - 1) have six neighbours.
 *  Precondition nx, ny >= 2. */
tri_list lattice(int nx, int ny, double a);

/** The kite of tdv_mesh_flip: vertices a = 0, b = 1, c = 2, d = 3 at the
 *  given points; faces 0 = (a, b, c) and 1 = (b, a, d), so edge 0 joins
 *  a and b (half-edge 0 runs a -> b in face 0). */
tri_list kite(const double a[2], const double b[2], const double c[2],
              const double d[2]);

/** Regular hexagon of circumradius r centred on the origin: vertex 0 the
 *  centre, vertices 1..6 at angles (k - 1) pi / 3; six faces (0, k, k+1). */
tri_list hexagon(double r);

/** tdv_mesh_alloc of the list; NULL (with err) when the build refuses it. */
mesh_ptr build(const tri_list &t, tdv_err *err = nullptr);

/** Sizes, positions and every topology array of a and b are identical. */
bool same_mesh(const tdv_mesh *a, const tdv_mesh *b);

/** The exact geometry table: exact predicates, exact constructions. */
tdv_geom exact_geom();

/** The plain-double table: naive predicates, double constructions. */
tdv_geom naive_geom();

/** A finished run scene of the defaults with these initial-condition keys
 *  and no pictures (REQUIREs that it finishes). */
tdv_scene patch_scene(int kind, int nx, int ny, double shear, int seed);

/** The homeostatic boundary ring of m's current topology
 *  (tdv_tension_ring): [nf], 1 for a face touching the boundary. */
std::vector<unsigned char> ring_of(const tdv_mesh *m);

} // namespace tdvt

#endif /* TDVT_MESH_FIXTURES_H */
