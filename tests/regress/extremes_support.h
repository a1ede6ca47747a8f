// extremes_support.h -- what the test_extremes_*.cpp files share: the
// geometry tables, scaled copies of meshes, scratch folders and mesh files,
// the stage loop of tdv_sim's step (stepper), the co-circular square
// lattice, and the scaling check of every geometric decision.  Test code of
// tests/regress only.
#ifndef TDVT_EXTREMES_SUPPORT_H
#define TDVT_EXTREMES_SUPPORT_H

#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gsl/gsl_rng.h>

extern "C" {
#include "oracle_gmp.h"
#include "tdv/tdv_flatten.h"
#include "tdv/tdv_gauge.h"
#include "tdv/tdv_init.h"
#include "tdv/tdv_kite.h"
#include "tdv/tdv_ltc.h"
#include "tdv/tdv_mesh_io.h"
#include "tdv/tdv_scene.h"
#include "tdv/tdv_sim.h"
#include "tdv/tdv_t1.h"
#include "tdv/tdv_tension.h"
#include "tdv/tdv_voronoi.h"
}
#include "mesh_fixtures.h"
#include "program.h"
#include "scratch.h"

namespace tdvx {

namespace fs = std::filesystem;

using tdvt::mesh_ptr;
using tdvt::ring_of;

// ---- owners (tests/support/owners.h) and tables ----------------------------

using tdvt::fields_ptr;
using tdvt::rng_ptr;
using tdvt::sim_ptr;

// exact: exact predicates and exact constructions (rounded once); dbl: exact
// predicates, double constructions (a run's default); naive: plain doubles.
struct tables {
  tdv_geom exact, dbl, naive;
  tables() {
    tdv_geom_cgal(&exact, TDV_PREDICATES_EXACT, TDV_CONSTRUCTIONS_EXACT);
    tdv_geom_cgal(&dbl, TDV_PREDICATES_EXACT, TDV_CONSTRUCTIONS_DOUBLE);
    tdv_geom_cgal(&naive, TDV_PREDICATES_NAIVE, TDV_CONSTRUCTIONS_DOUBLE);
  }
};
inline const tables &geo() {
  static const tables g;
  return g;
}

inline mesh_ptr clone(const tdv_mesh *m) { return mesh_ptr(tdv_mesh_clone(m, nullptr)); }

inline fields_ptr clone_fields(const tdv_fields *f) {
  fields_ptr g(tdv_fields_alloc(f->nhe, nullptr));
  std::copy(f->T, f->T + f->nhe, g->T);
  std::copy(f->Tp, f->Tp + f->nhe, g->Tp);
  return g;
}

// m with every position multiplied by 2^k.
inline mesh_ptr scaled(const tdv_mesh *m, int k) {
  mesh_ptr s = clone(m);
  for (tdv_idx v = 0; v < m->nv; v++) {
    s->x[v] = std::ldexp(m->x[v], k);
    s->y[v] = std::ldexp(m->y[v], k);
  }
  return s;
}

inline void corners(const tdv_mesh *m, tdv_idx f, double p[3][2]) {
  tdv_idx h = m->face_he[f];
  for (int i = 0; i < 3; i++, h = m->he_next[h]) {
    p[i][0] = m->x[m->he_orig[h]];
    p[i][1] = m->y[m->he_orig[h]];
  }
}

// 2^k x is exact: it reads back to x and is finite.
inline bool ldexp_exact(double x, int k) {
  double s = std::ldexp(x, k);
  return std::isfinite(s) && std::ldexp(s, -k) == x;
}

// The range of k for which scaling m by 2^k is exact (every coordinate
// reads back, none is lost to the subnormal range) and keeps every
// coordinate below 2^1022 in magnitude, so that differences of two
// coordinates stay finite.  Exactness is monotone in k below the overflow.
inline void exact_range(const tdv_mesh *m, int *k_lo, int *k_hi) {
  double big = 0.0;
  for (tdv_idx v = 0; v < m->nv; v++) big = std::max({big, std::fabs(m->x[v]), std::fabs(m->y[v])});
  *k_hi = 1021 - std::ilogb(big);
  auto exact = [&](int k) {
    for (tdv_idx v = 0; v < m->nv; v++)
      if (!ldexp_exact(m->x[v], k) || !ldexp_exact(m->y[v], k)) return false;
    return true;
  };
  int k = 0;
  while (k > -1100 && exact(k - 1)) k--;
  *k_lo = k;
}

// ---- files and the program -----------------------------------------------

using tdvt::run_result;
using tdvt::run_tdv;
using tdvt::slurp;

// Write mesh m with tensions f as a final.mesh (exact circumcentres).
inline void write_mesh(const std::string &path, const tdv_mesh *m, const tdv_fields *f) {
  std::vector<double> cc(2 * (size_t)m->nf);
  tdv_err err{};
  tdv_status st = tdv_voronoi_vertices(m, &geo().exact, cc.data(), &err);
  if (st == TDV_OK)
    st = tdv_mesh_io_write_path(path.c_str(), m, f, cc.data(), ring_of(m).data(), "test", &err);
  INFO(err.msg);
  REQUIRE(st == TDV_OK);
}

// ---- the step of tdv_sim, stage by stage ---------------------------------

// The order of work of sim.c (PAPER: alg:tissue-sim) through the public
// stage functions, so that a test can look between the stages: feedback()
// is step 1, flatten_relax() steps 2-3 (with sim.c's orientation check),
// t1_gauge() steps 5-6.  The test "the stage loop is tdv_sim's step" holds
// it to tdv_sim bit for bit.
struct stepper {
  mesh_ptr m;
  fields_ptr f;
  const tdv_geom *g;
  tdv_tension_opts tension;
  tdv_flatten_opts flatten;
  tdv_t1_opts t1;
  double relax;
  tdvt::flatten_ws_ptr ws;
  std::vector<double> lbar, xprev, yprev;
  std::vector<int64_t> last_flip;
  std::vector<unsigned char> ring;  // static: fixed at construction, as sim.c
  int64_t step = 0, flips = 0;

  // The options exactly as sim.c's configure() derives them from sc.
  stepper(const tdv_mesh *m0, const tdv_fields *f0, const tdv_scene &sc, const tdv_geom *geo_)
      : m(clone(m0)), f(clone_fields(f0)), g(geo_), relax(sc.relax), ring(ring_of(m0)) {
    tension = tdv_tension_opts_default();
    tension.law = sc.law == TDV_SCENE_LAW_POWER ? TDV_LAW_POWER : TDV_LAW_POWER_CUTOFF;
    tension.n = sc.n;
    tension.cutoff = sc.cutoff;
    tension.rate = sc.passive_rate;
    tension.dt = sc.dt;
    flatten = tdv_flatten_opts_default();
    flatten.mu_A = sc.mu_area;
    flatten.gtol = sc.gtol;
    flatten.max_iter = sc.max_iter;
    flatten.predict = sc.predict;
    t1 = tdv_t1_opts_default();
    t1.threshold = sc.t1_threshold;
    t1.refractory = sc.t1_refractory;
    ws.reset(tdv_flatten_ws_alloc(m->nv, m->ne, m->nf, nullptr));
    lbar.resize((size_t)m->ne);
    last_flip.assign((size_t)m->ne, INT64_MIN);
  }
  tdv_status feedback(tdv_err *err) {
    xprev.assign(m->x, m->x + m->nv);
    yprev.assign(m->y, m->y + m->nv);
    return tdv_tension_step(m.get(), f.get(), ring.data(), &tension, err);
  }
  tdv_status flatten_relax(tdv_err *err) {
    tdv_flatten_report rep;
    tdv_status st = tdv_flatten_targets(m.get(), f.get(), TDV_BOUNDARY_TARGET_MEAN, lbar.data(), err);
    if (st == TDV_OK) st = tdv_flatten_solve(m.get(), lbar.data(), g, &flatten, ws.get(), &rep, err);
    for (tdv_idx fc = 0; st == TDV_OK && fc < m->nf; fc++) {
      double p[3][2];
      corners(m.get(), fc, p);
      if (g->orient2d(p[0], p[1], p[2]) != 1) {
        st = TDV_EDEGEN;
        if (err) std::snprintf(err->msg, sizeof err->msg, "face %d inverted or flat", (int)fc);
      }
    }
    if (st == TDV_OK) st = tdv_flatten_relax(m.get(), f.get(), relax, tension.dt, err);
    return st;
  }
  tdv_status t1_gauge(tdv_err *err) {
    tdv_t1_report rep{0, 0};
    tdv_status st = tdv_t1_stage(m.get(), f.get(), g, &t1, step + 1, last_flip.data(), nullptr, 0, NULL,
                                 &rep, err);
    if (st == TDV_OK) st = tdv_gauge_apply(m.get(), xprev.data(), yprev.data(), nullptr, err);
    if (st == TDV_OK) {
      step++;
      flips += rep.flips;
    }
    return st;
  }
  tdv_status full_step(tdv_err *err) {
    tdv_status st = feedback(err);
    if (st == TDV_OK) st = flatten_relax(err);
    if (st == TDV_OK) st = t1_gauge(err);
    return st;
  }
};

inline tdv_scene lattice_scene(int nx, int ny, double shear, int seed) {
  return tdvt::patch_scene(TDV_INITIAL_LATTICE, nx, ny, shear, seed);
}

// The initial mesh and tensions of scene sc, as tdv_sim builds them.
inline tdvt::sim_ptr make_sim(const tdv_scene &sc, const tdv_geom *g) {
  tdv_err err{};
  tdvt::sim_ptr s(tdv_sim_alloc(&sc, g, &err));
  INFO(err.msg);
  REQUIRE(s);
  return s;
}

// ---- meshes ---------------------------------------------------------------

// Square lattice of nx by ny points at spacing a, vertex j nx + i at
// (a i, a j), each square cut by its diagonal (i, j)-(i+1, j+1).  Every
// square is an axis-aligned rectangle whatever the rounding of a i and a j
// (its four corners share two x and two y values), so the kite of every
// diagonal is exactly co-circular: the four-fold vertex of the Voronoi
// tiling, in-circle sign 0.  The kites of the lattice edges join two right
// isosceles triangles at their 45-degree corners (opposite angles 45 + 45
// degrees), far from co-circular.
inline tdvt::tri_list square_lattice(int nx, int ny, double a) {
  tdvt::tri_list t;
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      t.xy.push_back(a * i);
      t.xy.push_back(a * j);
    }
  for (int j = 0; j + 1 < ny; j++)
    for (int i = 0; i + 1 < nx; i++) {
      tdv_idx v00 = j * nx + i, v10 = v00 + 1, v01 = v00 + nx, v11 = v01 + 1;
      t.tri.insert(t.tri.end(), {v00, v10, v11, v00, v11, v01});
    }
  return t;
}

// 1 when edge e is a square's diagonal in square_lattice(nx, .): its two
// ends differ by (1, 1) lattice steps.
inline bool is_diagonal(const tdv_mesh *m, tdv_idx e, int nx) {
  tdv_idx a = m->he_orig[2 * e], b = m->he_orig[2 * e + 1];
  return std::abs(a - b) == nx + 1;
}

inline int count_candidates(const tdv_mesh *m, const tdv_geom *g) {
  int n = 0;
  for (tdv_idx e = 0; e < m->ne; e++) {
    int s = 0;
    if (!tdv_mesh_edge_interior(m, e)) continue;
    tdv_t1_incircle(m, e, g, &s, nullptr);
    n += s > 0;
  }
  return n;
}

inline std::vector<tdv_idx> canonical(const tdv_mesh *m) {
  std::vector<tdv_idx> t(3 * (size_t)m->nf);
  tdv_mesh_canonical_triangles(m, t.data());
  return t;
}

// ---- what the scaling test compares --------------------------------------

// Every geometric result of one state that the scaling test compares.
struct decisions {
  std::vector<int> orient, incircle, flips; // [nf], [ne] (0 on the boundary), [ne]
  tdv_status lawson = TDV_OK;
  std::vector<tdv_idx> flipped, after; // Lawson pass: flip sequence, result
  std::vector<tdv_ltc> ltc;
};

inline decisions decide(const tdv_mesh *m) {
  const tdv_geom *g = &geo().exact;
  decisions d;
  tdv_err err{};
  for (tdv_idx f = 0; f < m->nf; f++) {
    double p[3][2];
    corners(m, f, p);
    d.orient.push_back(g->orient2d(p[0], p[1], p[2]));
  }
  for (tdv_idx e = 0; e < m->ne; e++) {
    int s = 0, fl = 0;
    if (tdv_mesh_edge_interior(m, e)) {
      REQUIRE(tdv_t1_incircle(m, e, g, &s, &err) == TDV_OK);
      tdv_status st = tdv_t1_decide(m, e, g, 0.0, &fl, &err);
      INFO("edge " << e << ": " << err.msg);
      REQUIRE(st == TDV_OK);
    }
    d.incircle.push_back(s);
    d.flips.push_back(fl);
  }
  // The topology-only Lawson pass (f = NULL, threshold 0), as the oracle
  // test runs it; the flip order comes from the signed interface lengths.
  mesh_ptr l = clone(m);
  tdv_t1_opts o = tdv_t1_opts_default();
  tdv_t1_report rep{0, 0};
  d.flipped.assign(4 * (size_t)m->ne, TDV_NONE);
  d.lawson = tdv_t1_stage(l.get(), nullptr, g, &o, 0, nullptr, d.flipped.data(),
                          (tdv_idx)d.flipped.size(), NULL, &rep, &err);
  d.flipped.resize((size_t)std::min<tdv_idx>(rep.flips, (tdv_idx)d.flipped.size()));
  d.after = canonical(l.get());
  d.ltc.resize((size_t)m->nf);
  REQUIRE(tdv_ltc_faces(m, g, d.ltc.data(), &err) == TDV_OK);
  return d;
}

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Per state: the decisions at 2^k equal those at 2^0, for k over the whole
// exact range.  Returns how many k were checked.
inline int check_scaling(const tdv_mesh *m0, const char *label) {
  int k_lo, k_hi;
  exact_range(m0, &k_lo, &k_hi);
  const decisions base = decide(m0);
  REQUIRE(base.lawson == TDV_OK);
  for (int s : base.orient) REQUIRE(s == 1); // a valid state
  // The interface lengths and cell vertices of the base state: the
  // constructions scale by 2^k (bit for bit away from the subnormal range).
  std::vector<double> ell0((size_t)m0->ne), cc0(2 * (size_t)m0->nf), ccd0(cc0.size());
  REQUIRE(tdv_voronoi_interface_lengths(m0, ell0.data(), nullptr) == TDV_OK);
  REQUIRE(tdv_voronoi_vertices(m0, &geo().exact, cc0.data(), nullptr) == TDV_OK);
  REQUIRE(tdv_voronoi_vertices(m0, &geo().dbl, ccd0.data(), nullptr) == TDV_OK);
  // Every k at both ends, every 5th in between, and the bands where the
  // plain-double determinants under- and overflow (|k| near 256 and 512).
  std::set<int> ks;
  for (int k = k_lo; k <= k_hi; k += 5) ks.insert(k);
  for (int k = 0; k < 4; k++) ks.insert({k_lo + k, k_hi - k});
  for (int c : {-537, -512, -268, -256, 256, 268, 512, 537})
    for (int k = c - 3; k <= c + 3; k++) ks.insert(k);
  int checked = 0;
  for (int k : ks) {
    if (k < k_lo || k > k_hi) continue;
    INFO(label << ": k = " << k << " (exact range " << k_lo << ".." << k_hi << ")");
    mesh_ptr m = scaled(m0, k);
    decisions d = decide(m.get());
    CHECK(d.orient == base.orient);
    CHECK(d.incircle == base.incircle);
    CHECK(d.flips == base.flips);
    CHECK(d.lawson == TDV_OK);
    CHECK(d.flipped == base.flipped);
    CHECK(d.after == base.after);
    // LTC: ltc.c scales the edge vectors by a power of two before any
    // product, so q, psi, phi and the largest angle are the same bits.
    bool ltc_same = true;
    for (size_t f = 0; f < d.ltc.size(); f++)
      ltc_same = ltc_same && same_bits(d.ltc[f].q, base.ltc[f].q) &&
                 same_bits(d.ltc[f].psi, base.ltc[f].psi) &&
                 same_bits(d.ltc[f].phi, base.ltc[f].phi) &&
                 same_bits(d.ltc[f].max_angle, base.ltc[f].max_angle);
    CHECK(ltc_same);
    // Signed interface lengths l = (|e|/2)(cot + cot'): the cotangents are
    // scale-free bit for bit (voronoi.c normalises the side vectors), |e|
    // (hypot) and the halving scale exactly while normal: l(2^k) = 2^k l.
    std::vector<double> ell((size_t)m->ne);
    tdv_err err{};
    CHECK(tdv_voronoi_interface_lengths(m.get(), ell.data(), &err) == TDV_OK);
    bool ell_scaled = true;
    for (size_t e = 0; e < ell.size(); e++)
      if (ldexp_exact(ell0[e], k) && std::fabs(std::ldexp(ell0[e], k)) >= DBL_MIN)
        ell_scaled = ell_scaled && ell[e] == std::ldexp(ell0[e], k);
    CHECK(ell_scaled);
    // Cell vertices, exact constructions rounded once: round(2^k c) =
    // 2^k round(c) while normal.  Double constructions multiply a squared
    // side by a side (cubic in the scale; sides here below 2^4): for |k| <=
    // 330 no product leaves the normal range (3 (330 + 4) < 1022) and they
    // scale bit for bit; beyond (measured: from |k| ~ 340 on for these
    // states) they fail with TDV_EDEGEN ("cross product 0" below, "not
    // finite" above), never with a non-finite success.
    std::vector<double> cc(cc0.size()), ccd(cc0.size());
    CHECK(tdv_voronoi_vertices(m.get(), &geo().exact, cc.data(), &err) == TDV_OK);
    bool cc_scaled = true;
    for (size_t i = 0; i < cc.size(); i++)
      if (ldexp_exact(cc0[i], k) && (cc0[i] == 0 || std::fabs(std::ldexp(cc0[i], k)) >= DBL_MIN))
        cc_scaled = cc_scaled && cc[i] == std::ldexp(cc0[i], k);
    CHECK(cc_scaled);
    tdv_status std_ = tdv_voronoi_vertices(m.get(), &geo().dbl, ccd.data(), &err);
    if (std::abs(k) <= 330) {
      CHECK(std_ == TDV_OK);
      bool ccd_scaled = true;
      for (size_t i = 0; i < ccd.size(); i++) ccd_scaled = ccd_scaled && ccd[i] == std::ldexp(ccd0[i], k);
      CHECK(ccd_scaled);
    } else {
      CHECK((std_ == TDV_OK || std_ == TDV_EDEGEN));
      if (std_ == TDV_OK)
        for (double v : ccd) CHECK(std::isfinite(v));
    }
    checked++;
  }
  return checked;
}


// A run scene over a mesh file; extra is appended (new sections only).
inline std::string file_scene(const std::string &dir, const std::string &mesh, const std::string &run,
                       const std::string &extra = "") {
  std::string path = dir + "/scene.ini";
  std::ofstream(path) << "[run]\nseed = 1\ndt = 0.005\n"
                      << run << "\n[initial]\nkind = file\nfile = " << mesh
                      << "\n[output]\npictures = 0\n"
                      << extra;
  return path;
}

// The mesh of t written to path, with tensions T = the edge lengths at the
// positions xy_T (same vertex ids, possibly another embedding) and Tp = 0.
inline void write_mesh_with_targets(const std::string &path, const tdvt::tri_list &t,
                             const std::vector<double> &xy_T) {
  mesh_ptr m = tdvt::build(t);
  REQUIRE(m);
  fields_ptr f(tdv_fields_alloc(2 * m->ne, nullptr));
  for (tdv_idx h = 0; h < 2 * m->ne; h++) {
    tdv_idx u = m->he_orig[h], v = m->he_orig[h ^ 1];
    f->T[h] = std::hypot(xy_T[2 * u] - xy_T[2 * v], xy_T[2 * u + 1] - xy_T[2 * v + 1]);
    f->Tp[h] = 0.0;
  }
  write_mesh(path, m.get(), f.get());
}


} // namespace tdvx

#endif /* TDVT_EXTREMES_SUPPORT_H */
