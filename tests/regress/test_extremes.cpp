// test_extremes.cpp -- stability at the extremes: geometric decisions under
// scaling by 2^k up to the ends of the double range, needles and degenerate
// triangles, an exactly co-circular lattice, a flip cycle stopped by the cap,
// and a long run of a small patch.  The -O0 / -O2 identity of series.csv is
// the ctest test of o0_o2.cmake next to this file.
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

namespace fs = std::filesystem;

namespace {

using tdvt::mesh_ptr;
using tdvt::ring_of;

// ---- small owners and tables --------------------------------------------

struct fields_free {
  void operator()(tdv_fields *f) const { tdv_fields_free(f); }
};
using fields_ptr = std::unique_ptr<tdv_fields, fields_free>;
struct ws_free {
  void operator()(tdv_flatten_ws *w) const { tdv_flatten_ws_free(w); }
};
struct sim_free {
  void operator()(tdv_sim *s) const { tdv_sim_free(s); }
};
struct rng_free {
  void operator()(gsl_rng *r) const { gsl_rng_free(r); }
};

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
const tables &geo() {
  static const tables g;
  return g;
}

mesh_ptr clone(const tdv_mesh *m) { return mesh_ptr(tdv_mesh_clone(m, nullptr)); }

fields_ptr clone_fields(const tdv_fields *f) {
  fields_ptr g(tdv_fields_alloc(f->nhe, nullptr));
  std::copy(f->T, f->T + f->nhe, g->T);
  std::copy(f->Tp, f->Tp + f->nhe, g->Tp);
  return g;
}

// m with every position multiplied by 2^k.
mesh_ptr scaled(const tdv_mesh *m, int k) {
  mesh_ptr s = clone(m);
  for (tdv_idx v = 0; v < m->nv; v++) {
    s->x[v] = std::ldexp(m->x[v], k);
    s->y[v] = std::ldexp(m->y[v], k);
  }
  return s;
}

void corners(const tdv_mesh *m, tdv_idx f, double p[3][2]) {
  tdv_idx h = m->face_he[f];
  for (int i = 0; i < 3; i++, h = m->he_next[h]) {
    p[i][0] = m->x[m->he_orig[h]];
    p[i][1] = m->y[m->he_orig[h]];
  }
}

// 2^k x is exact: it reads back to x and is finite.
bool ldexp_exact(double x, int k) {
  double s = std::ldexp(x, k);
  return std::isfinite(s) && std::ldexp(s, -k) == x;
}

// The range of k for which scaling m by 2^k is exact (every coordinate
// reads back, none is lost to the subnormal range) and keeps every
// coordinate below 2^1022 in magnitude, so that differences of two
// coordinates stay finite.  Exactness is monotone in k below the overflow.
void exact_range(const tdv_mesh *m, int *k_lo, int *k_hi) {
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

// A fresh scratch directory of this file's tests (one per test case, so
// ctest -j runs them side by side).
std::string scratch(const std::string &name) {
  fs::path p = fs::temp_directory_path() / ("tdv_test_extremes_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

using tdvt::run_result;
using tdvt::run_tdv;
using tdvt::slurp;

// Write mesh m with tensions f as a final.mesh (exact circumcentres).
void write_mesh(const std::string &path, const tdv_mesh *m, const tdv_fields *f) {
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
  std::unique_ptr<tdv_flatten_ws, ws_free> ws;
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
    tdv_status st = tdv_flatten_targets(m.get(), f.get(), lbar.data(), err);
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

tdv_scene lattice_scene(int nx, int ny, double shear, int seed) {
  tdv_scene sc = tdv_scene_default();
  sc.seed = seed;
  sc.initial_kind = TDV_INITIAL_LATTICE;
  sc.nx = nx;
  sc.ny = ny;
  sc.shear = shear;
  sc.pictures = 0;
  tdv_err err{};
  REQUIRE(tdv_scene_finish(&sc, &err) == TDV_OK);
  return sc;
}

// The initial mesh and tensions of scene sc, as tdv_sim builds them.
std::unique_ptr<tdv_sim, sim_free> make_sim(const tdv_scene &sc, const tdv_geom *g) {
  tdv_err err{};
  std::unique_ptr<tdv_sim, sim_free> s(tdv_sim_alloc(&sc, g, &err));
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
tdvt::tri_list square_lattice(int nx, int ny, double a) {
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
bool is_diagonal(const tdv_mesh *m, tdv_idx e, int nx) {
  tdv_idx a = m->he_orig[2 * e], b = m->he_orig[2 * e + 1];
  return std::abs(a - b) == nx + 1;
}

int count_candidates(const tdv_mesh *m, const tdv_geom *g) {
  int n = 0;
  for (tdv_idx e = 0; e < m->ne; e++) {
    int s = 0;
    if (!tdv_mesh_edge_interior(m, e)) continue;
    tdv_t1_incircle(m, e, g, &s, nullptr);
    n += s > 0;
  }
  return n;
}

std::vector<tdv_idx> canonical(const tdv_mesh *m) {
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

decisions decide(const tdv_mesh *m) {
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

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Per state: the decisions at 2^k equal those at 2^0, for k over the whole
// exact range.  Returns how many k were checked.
int check_scaling(const tdv_mesh *m0, const char *label) {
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

} // namespace

// ===========================================================================

TEST_CASE("the stage loop of these tests is tdv_sim's step, bit for bit", "[regress][extremes]") {
  // The long run and the pre-T1 states below drive the stages one by one;
  // that is only a test of `tdv run` if it is the same computation.
  tdv_scene sc = lattice_scene(10, 8, 0.3, 3);
  auto sim = make_sim(sc, &geo().dbl);
  stepper st(tdv_sim_mesh(sim.get()), tdv_sim_fields(sim.get()), sc, &geo().dbl);
  tdv_err err{};
  for (int k = 0; k < 60; k++) {
    REQUIRE(tdv_sim_step(sim.get(), &err) == TDV_OK);
    REQUIRE(st.full_step(&err) == TDV_OK);
  }
  const tdv_mesh *a = tdv_sim_mesh(sim.get()), *b = st.m.get();
  const tdv_fields *fa = tdv_sim_fields(sim.get()), *fb = st.f.get();
  REQUIRE(st.flips > 0); // T1s happened on the way
  CHECK(std::equal(a->x, a->x + a->nv, b->x));
  CHECK(std::equal(a->y, a->y + a->nv, b->y));
  CHECK(std::equal(a->he_next, a->he_next + 2 * a->ne, b->he_next));
  CHECK(std::equal(a->he_orig, a->he_orig + 2 * a->ne, b->he_orig));
  CHECK(std::equal(fa->T, fa->T + fa->nhe, fb->T));
  CHECK(std::equal(fa->Tp, fa->Tp + fa->nhe, fb->Tp));
}

TEST_CASE("scaling a state by 2^k changes no geometric decision, up to the ends of the double range",
          "[regress][extremes]") {
  // 2^k x is exact while it stays normal and finite, so every exact sign is
  // the same; the question is whether the code gets it (filters abstain on
  // under- and overflow, CGAL decides), and whether the inexact parts a
  // decision leans on (the signed interface length that orders the T1
  // worklist, the LTC) survive.  States:
  //   A: the initial lattice with shear 1 (aspect ratio 2): every kite
  //      across a horizontal lattice edge has apex angles near 98 degrees
  //      and is past Delaunay, so the Lawson pass has many flips to order;
  //   B: a run's state just before its T1 stage (tension feedback and
  //      flattening done), the first step from step 20 on with at least one
  //      candidate;
  //   C: the co-circular square lattice (integer coordinates, so it scales
  //      exactly down to 2^-1074, the smallest subnormal): sign 0 on every
  //      diagonal at every scale, no flip.
  // The naive predicates are NOT invariant: see the next test.
  const tdv_geom *g = &geo().dbl;
  SECTION("A: sheared initial lattice") {
    tdv_init_opts o = tdv_init_opts_default();
    o.nx = 12;
    o.ny = 10;
    o.shear = 1.0;
    std::unique_ptr<gsl_rng, rng_free> rng(gsl_rng_alloc(gsl_rng_mt19937));
    gsl_rng_set(rng.get(), 7);
    tdv_err err{};
    mesh_ptr m(tdv_init_build(&o, g, rng.get(), &err));
    INFO(err.msg);
    REQUIRE(m);
    REQUIRE(count_candidates(m.get(), g) >= 50);
    CHECK(check_scaling(m.get(), "A") > 400);
  }
  SECTION("B: a run just before its T1 stage") {
    tdv_scene sc = lattice_scene(12, 10, 0.3, 11);
    auto sim = make_sim(sc, g);
    stepper st(tdv_sim_mesh(sim.get()), tdv_sim_fields(sim.get()), sc, g);
    tdv_err err{};
    int found = 0;
    for (int k = 0; k < 300 && !found; k++) {
      REQUIRE(st.feedback(&err) == TDV_OK);
      REQUIRE(st.flatten_relax(&err) == TDV_OK);
      if (k >= 20 && count_candidates(st.m.get(), g) > 0)
        found = 1;
      else
        REQUIRE(st.t1_gauge(&err) == TDV_OK);
    }
    REQUIRE(found);
    CHECK(check_scaling(st.m.get(), "B") > 400);
  }
  SECTION("C: co-circular square lattice") {
    mesh_ptr m = tdvt::build(square_lattice(7, 6, 1.0));
    REQUIRE(m);
    int k_lo, k_hi;
    exact_range(m.get(), &k_lo, &k_hi);
    CHECK(k_lo == -1074); // the integer 1 becomes the least subnormal
    decisions d = decide(m.get());
    for (tdv_idx e = 0; e < m->ne; e++)
      if (tdv_mesh_edge_interior(m.get(), e)) CHECK(d.incircle[e] == (is_diagonal(m.get(), e, 7) ? 0 : -1));
    CHECK(d.flipped.empty());
    CHECK(check_scaling(m.get(), "C") > 400);
  }
}

namespace {

// Largest |coordinate difference| between two corners of one interior kite.
double kite_span(const tdv_mesh *m) {
  double d = 0.0;
  for (tdv_idx e = 0; e < m->ne; e++) {
    tdv_idx k[4];
    if (!tdv_mesh_edge_interior(m, e)) continue;
    tdv_mesh_kite(m, e, k, nullptr);
    for (int i = 0; i < 4; i++)
      for (int j = 0; j < 4; j++)
        d = std::max({d, std::fabs(m->x[k[i]] - m->x[k[j]]), std::fabs(m->y[k[i]] - m->y[k[j]])});
  }
  return d;
}

// How many interior kites / faces the naive table gets wrong at 2^k, and
// how many of them it calls 0.
struct naive_count {
  int incircle_wrong = 0, incircle_zero = 0, orient_wrong = 0, orient_zero = 0;
};

naive_count count_naive(const tdv_mesh *m0, int k) {
  mesh_ptr m = scaled(m0, k);
  naive_count c;
  for (tdv_idx e = 0; e < m->ne; e++) {
    int se = 0, sn = 0;
    if (!tdv_mesh_edge_interior(m.get(), e)) continue;
    tdv_t1_incircle(m.get(), e, &geo().exact, &se, nullptr);
    tdv_t1_incircle(m.get(), e, &geo().naive, &sn, nullptr);
    c.incircle_wrong += sn != se;
    c.incircle_zero += sn == 0;
  }
  for (tdv_idx f = 0; f < m->nf; f++) {
    double p[3][2];
    corners(m.get(), f, p);
    int sn = geo().naive.orient2d(p[0], p[1], p[2]);
    c.orient_wrong += sn != geo().exact.orient2d(p[0], p[1], p[2]);
    c.orient_zero += sn == 0;
  }
  return c;
}

} // namespace

TEST_CASE("the plain-double predicates break where their products under- or overflow",
          "[regress][extremes]") {
  // Shewchuk's incirclefast and orient2dfast on the sheared lattice of the
  // test above.  Scaling by 2^k scales every rounded operation exactly as
  // long as no intermediate leaves the normal range, so for moderate k the
  // naive signs are those at 2^0 (which are right here, REQUIREd).  The
  // in-circle determinant is a sum of products of four coordinate
  // differences, the orientation of two; with D = 2^k times the largest
  // difference inside a kite (`span`):
  //   * every in-circle product is below 4 D^4 (a squared length <= 2 D^2
  //     times a 2x2 minor <= 2 D^2); once 8 D^4 <= 2^-1075 (half the least
  //     subnormal) each rounds to 0 and the naive sign is 0 on EVERY kite,
  //     k <= k_in = floor(-1078/4 - log2 span) (about -270 here);
  //   * every orientation product is below D^2: 2 D^2 <= 2^-1075 gives 0
  //     on every face, k <= k_or = floor(-1076/2 - log2 span) (about -539);
  //   * at the top the squared lengths overflow (from k ~ 256 for the
  //     in-circle, ~ 512 for the orientation): inf - inf = NaN, sign 0, or
  //     the sign of whichever term overflowed.
  // Measured on this state (span 2.39, k_in = -271, k_or = -540; scan in
  // steps of 1): the naive in-circle first differs from the exact sign at
  // k = -267 and k = +256, the orientation at k = -537 and k = +514; the
  // exact table is right at every k (test above).
  tdv_init_opts o = tdv_init_opts_default();
  o.nx = 12;
  o.ny = 10;
  o.shear = 1.0;
  std::unique_ptr<gsl_rng, rng_free> rng(gsl_rng_alloc(gsl_rng_mt19937));
  gsl_rng_set(rng.get(), 7);
  mesh_ptr m(tdv_init_build(&o, &geo().dbl, rng.get(), nullptr));
  REQUIRE(m);
  int n_kites = 0;
  for (tdv_idx e = 0; e < m->ne; e++) n_kites += tdv_mesh_edge_interior(m.get(), e);
  const double span = kite_span(m.get());
  const int k_in = (int)std::floor(-1078.0 / 4 - std::log2(span));
  const int k_or = (int)std::floor(-1076.0 / 2 - std::log2(span));
  int k_lo, k_hi;
  exact_range(m.get(), &k_lo, &k_hi);
  naive_count c0 = count_naive(m.get(), 0);
  REQUIRE(c0.incircle_wrong == 0);
  REQUIRE(c0.orient_wrong == 0);
  REQUIRE(c0.incircle_zero == 0); // no co-circular kite: every exact sign is +-1

  int first_in_lo = 0, first_in_hi = 0, first_or_lo = 0, first_or_hi = 0;
  for (int k = 0; k >= k_lo && (!first_in_lo || !first_or_lo); k--) {
    naive_count c = count_naive(m.get(), k);
    if (!first_in_lo && c.incircle_wrong) first_in_lo = k;
    if (!first_or_lo && c.orient_wrong) first_or_lo = k;
  }
  for (int k = 0; k <= k_hi && (!first_in_hi || !first_or_hi); k++) {
    naive_count c = count_naive(m.get(), k);
    if (!first_in_hi && c.incircle_wrong) first_in_hi = k;
    if (!first_or_hi && c.orient_wrong) first_or_hi = k;
  }
  INFO("span " << span << ", k_in " << k_in << ", k_or " << k_or << "; first wrong in-circle at "
               << first_in_lo << " / " << first_in_hi << ", orientation at " << first_or_lo << " / "
               << first_or_hi);
  // Invariant over the middle of the range ...
  CHECK(first_in_lo < -250);
  CHECK(first_in_hi > 250);
  CHECK(first_or_lo < -500);
  CHECK(first_or_hi > 500);
  // ... broken no later than the full underflow predicts ...
  CHECK(first_in_lo >= k_in);
  CHECK(first_or_lo >= k_or);
  // ... where it is 0 on everything, while the exact signs are +-1 ...
  naive_count c_in = count_naive(m.get(), k_in);
  CHECK(c_in.incircle_zero == n_kites);
  CHECK(c_in.incircle_wrong == n_kites);
  naive_count c_or = count_naive(m.get(), k_or);
  CHECK(c_or.orient_zero == m->nf);
  CHECK(c_or.orient_wrong == m->nf);
  // ... and broken at the top, where the exact table still is right.
  naive_count c_hi = count_naive(m.get(), k_hi);
  CHECK(c_hi.incircle_wrong > 0);
  CHECK(c_hi.orient_wrong > 0);
}

namespace {

const fs::path kites_dir = fs::path(TDV_SOURCE_DIR) / "cases" / "kites";

std::vector<std::string> kite_cases() {
  std::vector<std::string> names;
  for (const auto &ent : fs::directory_iterator(kites_dir))
    if (fs::exists(ent.path() / "kite.ini")) names.push_back(ent.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Every number of a kite: 4 points and 5 (total, passive) pairs.
std::vector<double *> kite_numbers(tdv_kite &k) {
  std::vector<double *> v;
  for (double *p : {k.a, k.b, k.c, k.d, k.ab, k.bc, k.ca, k.ad, k.db}) v.insert(v.end(), {p, p + 1});
  return v;
}

} // namespace

TEST_CASE("every hand-built kite scaled by 2^k keeps its T1 decision: `tdv kite` at 2^-1068 and 2^1018",
          "[regress][extremes][kite]") {
  // The code of `tdv kite` (tdv_kite_eval) on every case of cases/kites,
  // with positions and tensions multiplied by 2^k for every k at which that
  // is exact and leaves every number below 2^1020 (so that the sums in the
  // handover, 2 <Ta> - Ta, stay finite).  The exact in-circle sign and the
  // flip decision never change.  The signed interface length and the
  // handover tensions are the base values times 2^k, bit for bit, wherever
  // those and the inputs are normal numbers: cotangents are scale-free
  // (voronoi.c normalises the side vectors), hypot and the handover's sums
  // and halvings scale exactly.
  const tdv_geom *ex = &geo().dbl, *nv = &geo().naive;
  int evaluated = 0;
  for (const std::string &name : kite_cases()) {
    tdv_kite k0;
    tdv_kite_result r0;
    tdv_err err{};
    std::string ini = (kites_dir / name / "kite.ini").string();
    REQUIRE(tdv_kite_load(ini.c_str(), ex, &k0, &err) == TDV_OK);
    REQUIRE(tdv_kite_eval(&k0, ex, nv, &r0, &err) == TDV_OK);
    const double outs0[4] = {r0.interface_length, r0.handover.T_total, r0.handover.T_active,
                             r0.handover.T_passive};
    for (int k = -1074; k <= 1023; k++) {
      tdv_kite ks = k0;
      bool exact = true, normal = true;
      std::vector<double *> in0 = kite_numbers(k0), in = kite_numbers(ks);
      for (size_t i = 0; i < in.size(); i++) {
        exact = exact && ldexp_exact(*in0[i], k) && std::fabs(std::ldexp(*in0[i], k)) < 0x1p1020;
        normal = normal && (*in0[i] == 0 || std::fabs(std::ldexp(*in0[i], k)) >= DBL_MIN);
        *in[i] = std::ldexp(*in0[i], k);
      }
      if (!exact) continue;
      INFO(name << " at 2^" << k);
      tdv_kite_result r;
      tdv_status st = tdv_kite_eval(&ks, ex, nv, &r, &err);
      INFO(err.msg);
      REQUIRE(st == TDV_OK);
      CHECK(r.incircle == r0.incircle);
      CHECK(r.flips == r0.flips);
      const double outs[4] = {r.interface_length, r.handover.T_total, r.handover.T_active,
                              r.handover.T_passive};
      for (int i = 0; i < 4; i++)
        if (normal && (outs0[i] == 0 || std::fabs(std::ldexp(outs0[i], k)) >= DBL_MIN))
          CHECK(outs[i] == std::ldexp(outs0[i], k));
      for (double v : outs) CHECK(std::isfinite(v));
      evaluated++;
    }
  }
  CHECK(evaluated > 10 * 1500);

  // The program itself on passive_flip (README of cases/kites: l = -2,
  // flips) at the two ends: everything it reads is a small dyadic number
  // times 2^k, exact down to 2^-1068 (0.25 * 2^-1068 = 2^-1070).
  std::string dir = scratch("kite_cli");
  for (int k : {-1068, 1018}) {
    INFO("k = " << k);
    char buf[2048];
    auto s = [&](double v) { return std::ldexp(v, k); };
    std::snprintf(buf, sizeof buf,
                  "[kite]\na = 0 0\nb = %.17g 0\nc = %.17g %.17g\nd = %.17g %.17g\n"
                  "[tension]\nab = %.17g %.17g\nbc = %.17g %.17g\nca = %.17g 0\n"
                  "ad = %.17g %.17g\ndb = %.17g %.17g\n",
                  s(4), s(1), s(1), s(3), s(-1), s(4), s(0.5), s(3.25), s(0.25), s(1.5), s(3),
                  s(0.5), s(2), s(0.5));
    std::string path = dir + "/k" + std::to_string(k) + ".ini";
    std::ofstream(path) << buf;
    run_result rr = run_tdv("kite '" + path + "'", dir);
    INFO(rr.err);
    REQUIRE(rr.status == 0);
    CHECK(rr.out.find("\"incircle\": 1,") != std::string::npos);
    CHECK(rr.out.find("\"flips\": true") != std::string::npos);
    size_t at = rr.out.find("\"interface_length\": ");
    REQUIRE(at != std::string::npos);
    CHECK(std::strtod(rr.out.c_str() + at + 20, nullptr) == std::ldexp(-2.0, k));
  }
}

TEST_CASE("needles: q -> 1 without NaN up to the least subnormal: collinear or coincident corners are TDV_EDEGEN",
          "[regress][extremes][ltc]") {
  const double pi = std::acos(-1.0), eps = DBL_EPSILON;
  const double a[2] = {0, 0}, b[2] = {1, 0};
  SECTION("isosceles needle (0,0), (1,0), (1/2, h): the odd edge is the longest") {
    // Edges in loop order T = (1, 0), (-1/2, h), (-1/2, -h); the two short
    // ones tie (sorted T1, T2, the base T3).  With eq:Tfrak-def,
    //   |det tf| = (sqrt 3 / 2) |cross(T1 - T2, T3)| = 2 sqrt(3) A = sqrt(3) h
    //   (A = h/2 the area), |tf|_F^2 = |T1 - T2|^2 / 2 + 3 |T3|^2 / 2
    //   = 2 h^2 + 3/2, and l1 l2 = |det|, l1^2 + l2^2 = |tf|_F^2 give
    //   q = sqrt(|tf|^4 - 4 det^2) / |tf|^2 = (3 - 4 h^2) / (3 + 4 h^2)
    // for h^2 < 3/4 (q = 0 at the equilateral h = sqrt(3)/2): 1 - q ~ 8h^2/3.
    // psi = pi (odd edge longest, DESIGN §4), phi = 0 (the base's axis), the
    // largest angle, at the apex, pi - 2 atan(2h).  h = 2^-j down to 2^-1074:
    // the exact orientation is +1 throughout (the apex is off the line by a
    // subnormal at worst), so no corner is refused and no NaN appears.
    for (int j = 1; j <= 1074; j++) {
      const double h = std::ldexp(1.0, -j), c[2] = {0.5, h};
      INFO("h = 2^-" << j);
      for (const tdv_geom *g : {&geo().exact, (const tdv_geom *)nullptr}) {
        tdv_ltc l;
        tdv_err err{};
        REQUIRE(tdv_ltc_triangle(a, b, c, g, &l, &err) == TDV_OK);
        CHECK(std::fabs(l.q - (3 - 4 * h * h) / (3 + 4 * h * h)) <= 2 * eps); // measured <= 1.5 eps
        CHECK(l.q <= 1.0);
        CHECK(l.psi == pi);
        CHECK(l.phi == 0.0);
        CHECK(std::fabs(l.max_angle - (pi - 2 * std::atan(2 * h))) <= 2 * eps);
      }
    }
  }
  SECTION("right-angled needle (0,0), (1,0), (1, h): on the T1 locus all the way") {
    // Squared sides s = 1 + h^2, 1, h^2; with z = s0 + s1 w + s2 w^2
    // (w = e^{2 pi i/3}, ltc.c) |z|^2 = 1 - h^2 + h^4 and q = 2|z| / sum s
    // = sqrt(1 - h^2 + h^4) / (1 + h^2) -> 1 - 3h^2/2.  A right triangle
    // lies on the T1 locus, q = q_T1(psi) (tdv_ltc_q_t1_exact), and its
    // largest angle is pi/2 (psi -> 0, the needle end of the locus).
    for (int j = 0; j <= 1074; j++) {
      const double h = std::ldexp(1.0, -j), c[2] = {1, h};
      INFO("h = 2^-" << j);
      tdv_ltc l;
      tdv_err err{};
      REQUIRE(tdv_ltc_triangle(a, b, c, &geo().exact, &l, &err) == TDV_OK);
      CHECK(std::fabs(l.q - std::sqrt(1 - h * h + h * h * h * h) / (1 + h * h)) <= 2 * eps);
      CHECK(std::fabs(tdv_ltc_q_t1_exact(l.psi) - l.q) <= 4 * eps);
      CHECK(std::fabs(l.max_angle - pi / 2) <= 2 * eps);
      CHECK((l.psi >= 0 && l.psi <= pi && l.phi >= 0 && l.phi < pi));
    }
  }
  SECTION("exactly collinear, coincident, non-finite") {
    const double mid[2] = {0.5, 0}, far[2] = {3, 0}, nan2[2] = {0.5, NAN};
    for (const tdv_geom *g : {&geo().exact, (const tdv_geom *)nullptr}) {
      tdv_ltc l{-1, -1, -1, -1};
      tdv_err err{};
      CHECK(tdv_ltc_triangle(a, b, mid, g, &l, &err) == TDV_EDEGEN);
      CHECK(std::string(err.msg).find("collinear") != std::string::npos);
      CHECK(tdv_ltc_triangle(a, far, b, g, &l, &err) == TDV_EDEGEN);
      CHECK(tdv_ltc_triangle(a, b, b, g, &l, &err) == TDV_EDEGEN);
      CHECK(std::string(err.msg).find("coincide") != std::string::npos);
      CHECK(tdv_ltc_triangle(a, b, nan2, g, &l, &err) == TDV_EINVAL);
      CHECK(l.q == -1); // untouched on failure
    }
  }
}

TEST_CASE("circumcentres of near-collinear triangles: huge but finite and correctly rounded, or TDV_EDEGEN",
          "[regress][extremes][voronoi]") {
  // (0,0), (1,0), (1/2, h): the centre is (1/2, y), y = h/2 - 1/(8h) (equal
  // distances to (0,0) and (1/2, h)).  For h = 2^-j, y = 2^-(j+1) - 2^(j-3):
  // a double for j <= 27 (2j - 1 significant bits); from j = 28 on the
  // 2^-(j+1) is at most half an ulp of 2^(j-3) (a tie at 28, to even), so
  // the rounded centre is -2^(j-3); from j = 1027 on it exceeds DBL_MAX.
  // Exact constructions round once; the double formula (a as origin,
  // u = (|b|^2 perp c - |c|^2 perp b) / (2 cross)) happens to be exact here
  // too (measured: every j); both refuse the unrepresentable centre, and an
  // exactly collinear triangle, with TDV_EDEGEN.  Through
  // tdv_voronoi_vertices the same refusal names the face.
  const double a[2] = {0, 0}, b[2] = {1, 0};
  for (int j = 1; j <= 1074; j++) {
    const double h = std::ldexp(1.0, -j), c[2] = {0.5, h};
    const double y = j <= 27 ? std::ldexp(1.0, -j - 1) - std::ldexp(1.0, j - 3) : -std::ldexp(1.0, j - 3);
    INFO("h = 2^-" << j);
    for (const tdv_geom *g : {&geo().exact, &geo().dbl}) {
      double cc[2] = {7, 7};
      tdv_err err{};
      tdv_status st = g->circumcenter(a, b, c, cc, &err);
      if (j <= 1026) {
        REQUIRE(st == TDV_OK);
        CHECK(cc[0] == 0.5);
        CHECK(cc[1] == y);
      } else {
        CHECK(st == TDV_EDEGEN);
        CHECK((cc[0] == 7 && cc[1] == 7)); // untouched
      }
    }
  }
  const double mid[2] = {0.5, 0};
  for (const tdv_geom *g : {&geo().exact, &geo().dbl}) {
    double cc[2];
    CHECK(g->circumcenter(a, b, mid, cc, nullptr) == TDV_EDEGEN);
  }
  // A kite whose face 0 is the needle h = 2^-1030.
  const double c[2] = {0.5, std::ldexp(1.0, -1030)}, d[2] = {0.5, -1};
  mesh_ptr m = tdvt::build(tdvt::kite(a, b, c, d));
  REQUIRE(m);
  std::vector<double> cc(4);
  tdv_err err{};
  CHECK(tdv_voronoi_vertices(m.get(), &geo().exact, cc.data(), &err) == TDV_EDEGEN);
  CHECK(std::string(err.msg).find("face 0") != std::string::npos);
}

TEST_CASE("flat and inverted faces: an error naming the face, or an orientation-free documented value",
          "[regress][extremes][voronoi]") {
  // Kite a b c / b a d with c ON the segment ab (face 0 flat) and with c
  // below ab (face 0 clockwise).  tdv_mesh_alloc checks topology only, so
  // both meshes build; the functions that meet the bad face say so.
  const double a[2] = {0, 0}, b[2] = {2, 0}, d[2] = {1, -1};
  const double flat_c[2] = {1, 0}, inv_c[2] = {1, -0.5}, good_c[2] = {1, 0.5};
  tdv_err err{};
  SECTION("flat face") {
    mesh_ptr m = tdvt::build(tdvt::kite(a, b, flat_c, d));
    REQUIRE(m);
    std::vector<double> ell((size_t)m->ne), cc(4);
    std::vector<tdv_ltc> l(2);
    CHECK(tdv_voronoi_interface_lengths(m.get(), ell.data(), &err) == TDV_EDEGEN);
    CHECK(std::string(err.msg).find("face 0") != std::string::npos);
    CHECK(tdv_voronoi_vertices(m.get(), &geo().exact, cc.data(), &err) == TDV_EDEGEN);
    CHECK(std::string(err.msg).find("face 0") != std::string::npos);
    CHECK(tdv_ltc_faces(m.get(), &geo().exact, l.data(), &err) == TDV_EDEGEN);
    CHECK(std::string(err.msg).find("face 0") != std::string::npos);
    CHECK(tdv_mesh_check(m.get(), &geo().exact, &err) == TDV_EDEGEN);
  }
  SECTION("inverted face") {
    mesh_ptr m = tdvt::build(tdvt::kite(a, b, inv_c, d));
    REQUIRE(m);
    CHECK(tdv_mesh_check(m.get(), &geo().exact, &err) == TDV_EDEGEN);
    // The LTC and the interface length take unsigned angles (tdv_ltc.h:
    // "either orientation"; tdv_voronoi_cot: |cross|): face 0 measures as
    // its mirror image, c reflected across ab.
    mesh_ptr mirror = tdvt::build(tdvt::kite(a, b, good_c, d));
    std::vector<tdv_ltc> l(2), lm(2);
    REQUIRE(tdv_ltc_faces(m.get(), &geo().exact, l.data(), &err) == TDV_OK);
    REQUIRE(tdv_ltc_faces(mirror.get(), &geo().exact, lm.data(), &err) == TDV_OK);
    CHECK(l[0].q == lm[0].q);
    CHECK(l[0].psi == lm[0].psi);
    CHECK(l[0].max_angle == lm[0].max_angle);
    std::vector<double> ell((size_t)m->ne), ellm((size_t)m->ne);
    REQUIRE(tdv_voronoi_interface_lengths(m.get(), ell.data(), &err) == TDV_OK);
    REQUIRE(tdv_voronoi_interface_lengths(mirror.get(), ellm.data(), &err) == TDV_OK);
    CHECK(ell == ellm);
  }
}

namespace {

// A run scene over a mesh file; extra is appended (new sections only).
std::string file_scene(const std::string &dir, const std::string &mesh, const std::string &run,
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
void write_mesh_with_targets(const std::string &path, const tdvt::tri_list &t,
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

} // namespace

TEST_CASE("`tdv run`: a flattening that inverts a triangle exits 1 naming step, stage and face",
          "[regress][extremes][run]") {
  // The 5 x 5 triangular lattice (spacing 1) with its tensions taken from a
  // second embedding of the same mesh in which interior vertex 12 (at
  // (2, sqrt 3)) sits 1 lower, at (2, sqrt(3) - 1): below its neighbours 6
  // and 7 (y = sqrt(3)/2), so the face (12, 6, 7) is clockwise there.  Those
  // tensions are exactly the lengths of that embedding, so the flattening's
  // edge fit (residual 0 there; six lengths pin vertex 12) pulls the vertex
  // across the edge 6-7 against the area terms, and the orientation check
  // after the flattening (sim.c) stops the run in step 1.  The last good
  // state -- the initial one -- is written to final.mesh.
  std::string dir = scratch("invert");
  tdvt::tri_list t = tdvt::lattice(5, 5, 1.0);
  std::vector<double> target = t.xy;
  target[2 * 12 + 1] -= 1.0;
  mesh_ptr mt = tdvt::build(t);
  REQUIRE(mt);
  std::set<tdv_idx> inverted;
  for (tdv_idx f = 0; f < mt->nf; f++) {
    tdv_idx h = mt->face_he[f], v[3];
    double p[3][2];
    for (int i = 0; i < 3; i++, h = mt->he_next[h]) {
      v[i] = mt->he_orig[h];
      p[i][0] = target[2 * v[i]];
      p[i][1] = target[2 * v[i] + 1];
    }
    if (tdv_oracle_orient2d(p[0], p[1], p[2]) != 1) inverted.insert(f);
  }
  REQUIRE(inverted.size() == 1);
  const tdv_idx bad = *inverted.begin();
  std::string mesh = dir + "/start.mesh";
  write_mesh_with_targets(mesh, t, target);
  std::string scene = file_scene(dir, mesh, "duration = 0.05");
  run_result r = run_tdv("run '" + scene + "' --out '" + dir + "/out'", dir);
  INFO(r.err);
  CHECK(r.status == 1);
  CHECK(r.err.find("step 1 flatten: face " + std::to_string(bad) + " ") != std::string::npos);
  CHECK(r.err.find("inverted or flat") != std::string::npos);
  CHECK(r.err.find("last good state (step 0) written") != std::string::npos);
  // The last good state is the start, bit for bit (positions, tensions).
  tdv_mesh *m0 = nullptr, *m1 = nullptr;
  tdv_fields *f0 = nullptr, *f1 = nullptr;
  REQUIRE(tdv_mesh_io_read(mesh.c_str(), &m0, &f0, nullptr, nullptr) == TDV_OK);
  REQUIRE(tdv_mesh_io_read((dir + "/out/final.mesh").c_str(), &m1, &f1, nullptr, nullptr) ==
          TDV_OK);
  mesh_ptr g0(m0), g1(m1);
  fields_ptr h0(f0), h1(f1);
  CHECK(std::equal(m0->x, m0->x + m0->nv, m1->x));
  CHECK(std::equal(m0->y, m0->y + m0->nv, m1->y));
  CHECK(std::equal(f0->T, f0->T + f0->nhe, f1->T));
  CHECK(std::equal(f0->Tp, f0->Tp + f0->nhe, f1->Tp));
  // series.csv holds the row of t = 0 only.
  std::string series = slurp(dir + "/out/series.csv");
  CHECK(std::count(series.begin(), series.end(), '\n') == 2);
}

TEST_CASE("`tdv run`: a non-finite number in a mesh file exits 2 naming file and line",
          "[regress][extremes][run]") {
  // A valid final.mesh of the 5 x 4 lattice, then one number replaced on a
  // vertex line, a face line and a half-edge line: inf, nan and a decimal
  // that overflows (1e999) are all refused by the reader (mesh_io.c) before
  // any step, as bad input.
  std::string dir = scratch("nonfinite");
  tdvt::tri_list t = tdvt::lattice(5, 4, 1.0);
  std::string good = dir + "/good.mesh";
  write_mesh_with_targets(good, t, t.xy);
  std::vector<std::string> lines;
  {
    std::ifstream in(good);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  auto line_of = [&](const std::string &section, int record) {
    for (size_t i = 0; i < lines.size(); i++)
      if (lines[i].rfind(section + " ", 0) == 0) return (int)i + 1 + record + 1;
    return -1;
  };
  struct edit {
    const char *section;
    int record, field;
    const char *value;
  } edits[] = {{"vertices", 5, 1, "inf"}, {"faces", 3, 4, "nan"}, {"half-edges", 7, 4, "1e999"}};
  for (const edit &e : edits) {
    const int line = line_of(e.section, e.record);
    REQUIRE(line > 0);
    std::vector<std::string> words;
    std::stringstream ws(lines[(size_t)line - 1]);
    for (std::string w; ws >> w;) words.push_back(w);
    REQUIRE(words.size() > (size_t)e.field);
    words[(size_t)e.field] = e.value;
    std::string bad = dir + "/bad_" + e.section + ".mesh";
    std::ofstream out(bad);
    for (size_t i = 0; i < lines.size(); i++) {
      if ((int)i + 1 != line) {
        out << lines[i] << "\n";
        continue;
      }
      for (size_t w = 0; w < words.size(); w++) out << (w ? " " : "") << words[w];
      out << "\n";
    }
    out.close();
    std::string scene = file_scene(dir, bad, "duration = 0.05");
    run_result r = run_tdv("run '" + scene + "' --out '" + dir + "/out'", dir);
    INFO(e.section << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(bad + ":" + std::to_string(line) + ":") != std::string::npos);
    CHECK(r.err.find("is not a finite number") != std::string::npos);
  }
  // The unedited file runs.
  run_result r = run_tdv("run '" + file_scene(dir, good, "duration = 0.05") + "' --out '" + dir + "/ok'", dir);
  CHECK(r.status == 0);
}

namespace {

// The ids listed after "last edges flipped:" in a flip-cycle message.
std::vector<tdv_idx> cycle_edges(const std::string &msg) {
  std::vector<tdv_idx> ids;
  size_t at = msg.find("last edges flipped:");
  if (at == std::string::npos) return ids;
  std::stringstream ss(msg.substr(at + 19));
  for (int id; ss >> id;) ids.push_back(id);
  return ids;
}

// Interior edges whose kite the naive table calls illegal both ways, in the
// four evaluations a flip sequence meets (test_lawson.cpp): (a, b, c; d),
// then the new diagonal (d, c, a; b), ab again as (b, a, d; c), cd as
// (c, d, b; a).
std::set<tdv_idx> naive_cycling(const tdv_mesh *m) {
  std::set<tdv_idx> s;
  const tdv_geom &nv = geo().naive;
  for (tdv_idx e = 0; e < m->ne; e++) {
    tdv_idx k[4];
    double p[4][2];
    if (!tdv_mesh_edge_interior(m, e)) continue;
    tdv_mesh_kite(m, e, k, nullptr);
    for (int i = 0; i < 4; i++) {
      p[i][0] = m->x[k[i]];
      p[i][1] = m->y[k[i]];
    }
    if (nv.incircle(p[0], p[1], p[2], p[3]) > 0 && nv.incircle(p[3], p[2], p[0], p[1]) > 0 &&
        nv.incircle(p[1], p[0], p[3], p[2]) > 0 && nv.incircle(p[2], p[3], p[1], p[0]) > 0)
      s.insert(e);
  }
  return s;
}

} // namespace

TEST_CASE("an exactly co-circular lattice: no flip with exact predicates, a capped cycle with plain doubles",
          "[regress][extremes][t1]") {
  // square_lattice: every diagonal's kite is a rectangle, in-circle sign 0
  // (GMP confirms), so the exact criterion (only a strict violation flips,
  // tdv_t1.h) flips nothing, whether the spacing is a dyadic 7/8 or the
  // rounded 0.3.  With spacing 0.3 the coordinates 0.3 i are rounded, the
  // plain-double determinant of a rectangle is round-off of either sign,
  // and 8 of the 42 squares of the 8 x 7 lattice come out "illegal" in all
  // four evaluations of a flip and its flip back (measured; nothing special
  // about 0.3 but that it rounds): the stage flips one of them back and
  // forth until max_flips, returns TDV_ENOCONV naming the edges it was
  // flipping, and leaves a valid mesh.
  for (double a : {0.875, 0.3}) {
    INFO("spacing " << a);
    mesh_ptr m = tdvt::build(square_lattice(8, 7, a));
    REQUIRE(m);
    int zero = 0;
    for (tdv_idx e = 0; e < m->ne; e++) {
      tdv_idx k[4];
      double p[4][2];
      if (!tdv_mesh_edge_interior(m.get(), e)) continue;
      tdv_mesh_kite(m.get(), e, k, nullptr);
      for (int i = 0; i < 4; i++) {
        p[i][0] = m->x[k[i]];
        p[i][1] = m->y[k[i]];
      }
      zero += is_diagonal(m.get(), e, 8) && tdv_oracle_incircle(p[0], p[1], p[2], p[3]) == 0;
    }
    CHECK(zero == 7 * 6);
    mesh_ptr l = clone(m.get());
    tdv_t1_opts o = tdv_t1_opts_default();
    tdv_t1_report rep{-1, -1};
    tdv_err err{};
    CHECK(tdv_t1_stage(l.get(), nullptr, &geo().exact, &o, 0, nullptr, nullptr, 0, NULL, &rep, &err) == TDV_OK);
    CHECK(rep.flips == 0);
    CHECK(canonical(l.get()) == canonical(m.get()));

    std::set<tdv_idx> cyc = naive_cycling(m.get());
    if (a == 0.875) {
      // Small multiples of 1/8: every naive product is exact, sign 0.
      CHECK(cyc.empty());
      continue;
    }
    CHECK(cyc.size() == 8);
    o.max_flips = 25;
    CHECK(tdv_t1_stage(l.get(), nullptr, &geo().naive, &o, 0, nullptr, nullptr, 0, NULL, &rep, &err) ==
          TDV_ENOCONV);
    std::string msg(err.msg);
    INFO(msg);
    CHECK(rep.flips == 25);
    CHECK(msg.find("more than 25 flips in one stage (a flip cycle)") != std::string::npos);
    std::vector<tdv_idx> ids = cycle_edges(msg);
    CHECK(ids.size() == 8);
    for (tdv_idx e : ids) CHECK(cyc.count(e) == 1);
    CHECK(tdv_mesh_check(l.get(), &geo().exact, nullptr) == TDV_OK);
  }
}

TEST_CASE("`tdv run` on the exactly co-circular lattice: deterministic, and the same with plain doubles",
          "[regress][extremes][run]") {
  // The 8 x 7 square lattice at spacing 7/8 (mean edge 0.98) written as a
  // final.mesh with tensions = lengths, run for 2 tau (400 steps).  At t = 0
  // every diagonal is exactly four-fold and none flips; the feedback makes
  // the diagonals' tensions differ from their legs', the flattening moves
  // the vertices (the homeostatic boundary ring differs from the interior),
  // the kites leave co-circularity and T1s follow (measured: 20 in the
  // first 20 steps, 57 by t = 2).  Two runs give the same bytes.
  //   With [geometry] predicates = naive the run is byte-identical too
  // (measured): at t = 0 the naive determinants of these small multiples
  // of 1/8 are exact (sign 0, as above), and afterwards no kite the run
  // tests comes close enough to co-circular for plain doubles to get the
  // sign wrong.  Had one, the outputs would differ, or a cycle would end
  // the run with exit 1 and the flip cap's message naming the edges.
  std::string dir = scratch("cocircular_run");
  mesh_ptr m = tdvt::build(square_lattice(8, 7, 0.875));
  REQUIRE(m);
  fields_ptr f(tdv_fields_alloc(2 * m->ne, nullptr));
  tdv_fields_set_geometric(f.get(), m.get());
  std::string mesh = dir + "/square.mesh";
  write_mesh(mesh, m.get(), f.get());
  std::string scene = file_scene(dir, mesh, "duration = 2\noutput_every = 20");
  for (const char *tag : {"a", "b"}) {
    run_result r = run_tdv("run '" + scene + "' --out '" + dir + "/" + tag + "'", dir);
    INFO(r.err);
    REQUIRE(r.status == 0);
  }
  run_result r = run_tdv("run '" + scene + "' --set geometry.predicates=naive --out '" + dir + "/n'", dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  for (const char *file : {"/series.csv", "/final.mesh"}) {
    std::string a = slurp(dir + "/a" + file), b = slurp(dir + "/b" + file), n = slurp(dir + "/n" + file);
    REQUIRE(a.size() > 1000);
    CHECK(a == b);
    CHECK(a == n);
  }
  // The T1s happened: t1_total of the last row.
  std::string series = slurp(dir + "/a/series.csv");
  std::string last = series.substr(series.rfind('\n', series.size() - 2) + 1);
  std::vector<std::string> cols;
  std::stringstream ls(last);
  for (std::string c; std::getline(ls, c, ',');) cols.push_back(c);
  REQUIRE(cols.size() > 4);
  CHECK(cols[0] == "400");
  CHECK(std::stol(cols[3]) > 20);
}

TEST_CASE("10^5 steps of a small patch: the feedback keeps every triangle's perimeter, nothing turns non-finite",
          "[regress][extremes][long]") {
  // What is conserved.  The feedback step (eq:tension-dyn) updates the
  // three half-edge tensions T_i that a face owns by dT_i/dt = g_i - <g>
  // (active faces; the boundary ring relaxes to its own mean, -rate (T_i -
  // Tbar)), so sum_i T_i -- the triangle's perimeter in tension space, as
  // the face sees it -- does not change in that step, up to round-off.  The
  // flattening then moves the vertices, the relaxation pulls each T toward
  // the new geometric length and a T1 hands tensions over: those change the
  // perimeters on purpose.  So "keeps every triangle's perimeter" is
  // checked across each tension step: sum of the face's three T after
  // tdv_tension_step equals the sum before, to 1e-12 relative, on every
  // face of every step.  (Round-off: three sums of O(dt) increments whose
  // exact sum is 0, a few ulps of the perimeter, ~1e-15 relative.)
  //   The patch: the 6 x 5 lattice (30 cells, shear 0.3, seed 2) of the
  // run's default scene, dt = 0.005, 10^5 steps = 500 tau, through the
  // stage loop that the first test holds to tdv_sim.  At the end every
  // position and tension is finite and the mesh passes tdv_mesh_check with
  // exact orientations.  Measured: worst relative change 3.2e-16, 2262 T1s
  // on the way, 5 to 10 s (Release).
  tdv_scene sc = lattice_scene(6, 5, 0.3, 2);
  const tdv_geom *g = &geo().dbl;
  auto sim = make_sim(sc, g);
  stepper st(tdv_sim_mesh(sim.get()), tdv_sim_fields(sim.get()), sc, g);
  sim.reset();
  const tdv_mesh *m = st.m.get();
  const tdv_fields *f = st.f.get();
  std::vector<double> before((size_t)m->nf);
  auto perimeter = [&](tdv_idx fc) {
    tdv_idx h = m->face_he[fc];
    return f->T[h] + f->T[m->he_next[h]] + f->T[m->he_prev[h]];
  };
  // Under AddressSanitizer (Debug, about 25 times slower) 2 10^4 steps:
  // enough for the sanitizers to see every code path of the loop.
#if defined(__SANITIZE_ADDRESS__)
  const long steps = 20000;
#else
  const long steps = 100000;
#endif
  double worst = 0.0;
  long bad = 0;
  tdv_err err{};
  for (long k = 0; k < steps; k++) {
    for (tdv_idx fc = 0; fc < m->nf; fc++) before[(size_t)fc] = perimeter(fc);
    tdv_status s = st.feedback(&err);
    if (s == TDV_OK)
      for (tdv_idx fc = 0; fc < m->nf; fc++) {
        double rel = std::fabs(perimeter(fc) - before[(size_t)fc]) / before[(size_t)fc];
        worst = std::max(worst, rel);
        bad += !(rel <= 1e-12);
      }
    if (s == TDV_OK) s = st.flatten_relax(&err);
    if (s == TDV_OK) s = st.t1_gauge(&err);
    INFO("step " << k + 1 << ": " << err.msg);
    REQUIRE(s == TDV_OK);
  }
  INFO("worst relative perimeter change " << worst << ", T1s " << st.flips);
  CHECK(bad == 0);
  CHECK(worst <= 1e-12);
  CHECK(st.flips > 0);
  bool finite = true;
  for (tdv_idx v = 0; v < m->nv; v++) finite = finite && std::isfinite(m->x[v]) && std::isfinite(m->y[v]);
  for (tdv_idx h = 0; h < f->nhe; h++) finite = finite && std::isfinite(f->T[h]) && std::isfinite(f->Tp[h]);
  CHECK(finite);
  CHECK(tdv_mesh_check(m, &geo().exact, &err) == TDV_OK);
  std::vector<tdv_ltc> l((size_t)m->nf);
  CHECK(tdv_ltc_faces(m, &geo().exact, l.data(), &err) == TDV_OK);
}
