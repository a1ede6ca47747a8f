/*
 * delaunay.cpp -- Delaunay triangulation of a point set, as a canonical list
 * of id triples (initial meshes and the oracle tests).
 *
 * CGAL's Delaunay_triangulation_2 over Epick with the input index as vertex
 * info (cellGPU's trick: ids travel through CGAL).  Canonical order: each
 * triangle counter-clockwise, rotated so its smallest id is first, the list
 * sorted lexicographically, so CGAL's internal order never leaks (STYLE §6).
 */
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "guard.hpp"

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::int32_t, K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb>;
using Dt = CGAL::Delaunay_triangulation_2<K, Tds>;
using Tri = std::array<std::int32_t, 3>;

/* Name two coincident input points, if any: sort indices by (x, y) and look
 * at neighbours.  The lowest pair in that order is reported. */
tdvcg_status check_distinct(size_t n, const double *xy, tdvcg_error *err) {
  std::vector<std::int32_t> idx(n);
  for (size_t i = 0; i < n; ++i) idx[i] = static_cast<std::int32_t>(i);
  auto key = [xy](std::int32_t i) {
    return std::make_pair(xy[2 * i], xy[2 * i + 1]);
  };
  std::sort(idx.begin(), idx.end(), [&](std::int32_t p, std::int32_t q) {
    return key(p) < key(q) || (key(p) == key(q) && p < q);
  });
  for (size_t k = 1; k < n; ++k)
    if (key(idx[k - 1]) == key(idx[k]))
      return tdvcg_fail(err, TDVCG_EDEGENERATE,
                        "delaunay: points %d and %d coincide", idx[k - 1],
                        idx[k]);
  return TDVCG_OK;
}

/* Rotate (a, b, c), already counter-clockwise, so the smallest id leads. */
Tri canonical(std::int32_t a, std::int32_t b, std::int32_t c) {
  if (b < a && b < c) return {b, c, a};
  if (c < a && c < b) return {c, a, b};
  return {a, b, c};
}

tdvcg_status triangulate(size_t n, const double *xy, int32_t *tri,
                         size_t tri_cap, size_t *n_tri, tdvcg_error *err) {
  const tdvcg_status st = check_distinct(n, xy, err);
  if (st != TDVCG_OK) return st;
  std::vector<std::pair<K::Point_2, std::int32_t>> pts;
  pts.reserve(n);
  for (size_t i = 0; i < n; ++i)
    pts.emplace_back(K::Point_2(xy[2 * i], xy[2 * i + 1]),
                     static_cast<std::int32_t>(i));
  Dt dt;
  dt.insert(pts.begin(), pts.end()); /* spatially sorted; info = index */
  if (dt.dimension() < 2)
    return tdvcg_fail(err, TDVCG_EDEGENERATE,
                      "delaunay: all %zu points collinear", n);
  std::vector<Tri> out;
  out.reserve(dt.number_of_faces());
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f)
    out.push_back(canonical(f->vertex(0)->info(), f->vertex(1)->info(),
                            f->vertex(2)->info()));
  std::sort(out.begin(), out.end());
  *n_tri = out.size();
  if (out.size() > tri_cap)
    return tdvcg_fail(err, TDVCG_ECAPACITY,
                      "delaunay: %zu triangles do not fit in %zu",
                      out.size(), tri_cap);
  for (size_t k = 0; k < out.size(); ++k)
    std::copy(out[k].begin(), out[k].end(), tri + 3 * k);
  return TDVCG_OK;
}

}  // namespace

tdvcg_status tdvcg_delaunay(size_t n, const double *xy, int32_t *tri,
                            size_t tri_cap, size_t *n_tri,
                            tdvcg_error *err) noexcept {
  if (!n_tri || (n > 0 && !xy) || (tri_cap > 0 && !tri))
    return tdvcg_fail(err, TDVCG_EINVAL, "delaunay: NULL argument");
  if (n > static_cast<size_t>(INT32_MAX))
    return tdvcg_fail(err, TDVCG_EINVAL, "delaunay: %zu points exceed int32 ids",
                      n);
  for (size_t i = 0; i < 2 * n; ++i)
    if (!std::isfinite(xy[i]))
      return tdvcg_fail(err, TDVCG_EINVAL,
                        "delaunay: coordinate %zu of point %zu not finite",
                        i % 2, i / 2);
  if (n < 3)
    return tdvcg_fail(err, TDVCG_EDEGENERATE,
                      "delaunay: %zu points, need at least 3", n);
  return tdvcg_guarded(err, [&]() {
    return triangulate(n, xy, tri, tri_cap, n_tri, err);
  });
}
