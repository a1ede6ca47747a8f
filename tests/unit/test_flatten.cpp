// test_flatten.cpp -- least-squares flattening and relaxation
// (tdv_flatten.h): closed-form minimisers, compatible targets as a no-op,
// the gradient against finite differences, convergence after a feedback
// step, all-or-nothing failures, and the exact relaxation.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "mesh_fixtures.h"
extern "C" {
#include "tdv/tdv_fields.h"
#include "tdv/tdv_flatten.h"
#include "tdv/tdv_tension.h"
}

namespace {
using ws_ptr = tdvt::flatten_ws_ptr;
using tdvt::fields_ptr;

const double A0 = std::sqrt(3.0) / 4;

double wobble(int k) {  // deterministic numbers in [-1, 1]
  double v = k * 0.6180339887498949;
  return 2.0 * (v - std::floor(v)) - 1.0;
}

ws_ptr make_ws(const tdv_mesh *m) {
  return ws_ptr(tdv_flatten_ws_alloc(m->nv, m->ne, m->nf, nullptr));
}

// Lattice with interior points moved by up to `noise` lattice spacings.
tdvt::mesh_ptr noisy_lattice(int nx, int ny, double a, double noise) {
  tdvt::tri_list t = tdvt::lattice(nx, ny, a);
  for (int j = 1; j + 1 < ny; j++)
    for (int i = 1; i + 1 < nx; i++) {
      int v = j * nx + i;
      t.xy[2 * v] += a * noise * wobble(2 * v);
      t.xy[2 * v + 1] += a * noise * wobble(2 * v + 1);
    }
  return tdvt::build(t);
}

std::vector<double> lengths(const tdv_mesh *m) {
  std::vector<double> l(m->ne);
  for (tdv_idx e = 0; e < m->ne; e++) l[e] = tdv_mesh_edge_length(m, e);
  return l;
}

bool same_positions(const tdv_mesh *m, const std::vector<double> &x,
                    const std::vector<double> &y) {
  for (tdv_idx v = 0; v < m->nv; v++)
    if (m->x[v] != x[v] || m->y[v] != y[v]) return false;
  return true;
}

tdv_status fail_bridge(tdv_err *err) {
  if (err) {
    err->code = TDV_EBRIDGE;
    snprintf(err->msg, sizeof err->msg, "geom: test failure");
  }
  return TDV_EBRIDGE;
}
tdv_status failing_solve(int32_t, int32_t, size_t, const int32_t *, const int32_t *,
                         const double *, const double *, double, double *,
                         tdv_err *err) {
  return fail_bridge(err);
}
tdv_status failing_spd(tdv_spd *, int32_t, const int32_t *, const int32_t *,
                       const double *, const double *, const double *, double *, double,
                       int32_t, int32_t *, tdv_err *err) {
  return fail_bridge(err);
}

// Wrappers of the bridge's cached solver for the tests below: which table
// allocated and freed handles, and a solve that reports negative curvature
// (TDV_EDEGEN) on its first `degen_left` calls.
struct spd_counts {
  int alloc_a = 0, free_a = 0, alloc_b = 0, free_b = 0, degen_left = 0, solves = 0;
} counts;
tdv_geom real_geom() {
  tdv_geom g;
  tdv_geom_cgal(&g, TDV_PREDICATES_EXACT, TDV_CONSTRUCTIONS_EXACT);
  return g;
}
tdv_spd *alloc_a(tdv_err *err) {
  counts.alloc_a++;
  return real_geom().spd_alloc(err);
}
void free_a(tdv_spd *h) {
  counts.free_a += h != nullptr;
  real_geom().spd_free(h);
}
tdv_spd *alloc_b(tdv_err *err) {
  counts.alloc_b++;
  return real_geom().spd_alloc(err);
}
void free_b(tdv_spd *h) {
  counts.free_b += h != nullptr;
  real_geom().spd_free(h);
}
tdv_spd *alloc_none(tdv_err *err) {
  if (err) {
    err->code = TDV_ENOMEM;
    snprintf(err->msg, sizeof err->msg, "geom: out of memory");
  }
  return nullptr;
}
tdv_status degen_spd(tdv_spd *h, int32_t np, const int32_t *rp, const int32_t *c,
                     const double *v, const double *xy, const double *b, double *x,
                     double rtol, int32_t mi, int32_t *it, tdv_err *err) {
  counts.solves++;
  if (counts.degen_left > 0) {
    counts.degen_left--;
    if (err) {
      err->code = TDV_EDEGEN;
      snprintf(err->msg, sizeof err->msg, "geom: spd: matrix not positive definite");
    }
    return TDV_EDEGEN;
  }
  return real_geom().spd_solve(h, np, rp, c, v, xy, b, x, rtol, mi, it, err);
}

const tdv_flatten_solver solvers[2] = {TDV_FLATTEN_MULTIGRID, TDV_FLATTEN_CHOLESKY};
const char *solver_name(tdv_flatten_solver s) {
  return s == TDV_FLATTEN_MULTIGRID ? "multigrid" : "cholesky";
}
} // namespace

TEST_CASE("flatten defaults and option checks", "[unit][flatten]") {
  tdv_flatten_opts o = tdv_flatten_opts_default();
  CHECK(o.mu_A == 0.01);
  CHECK(o.A0 == A0);
  CHECK(o.mu_collapse == 1.0);
  CHECK(o.relu_frac == 0.25);
  CHECK(o.gtol == 1e-8);
  CHECK(o.solver == TDV_FLATTEN_MULTIGRID);
  CHECK(o.forcing == 1e-2);
  tdv_err err{};
  CHECK(tdv_flatten_opts_check(&o, &err) == TDV_OK);
  CHECK(tdv_flatten_opts_check(nullptr, &err) == TDV_EINVAL);
  tdv_flatten_opts b = o;
  b.A0 = 0;
  CHECK(tdv_flatten_opts_check(&b, &err) == TDV_EINVAL);
  CHECK(std::string(err.msg).find("A0") != std::string::npos);
  b = o;
  b.gtol = std::numeric_limits<double>::quiet_NaN();
  CHECK(tdv_flatten_opts_check(&b, &err) == TDV_EINVAL);
  b = o;
  b.max_iter = 0;
  CHECK(tdv_flatten_opts_check(&b, &err) == TDV_EINVAL);
  CHECK(std::string(err.msg).find("max_iter") != std::string::npos);
  b = o;
  b.mu_A = -1;
  CHECK(tdv_flatten_opts_check(&b, &err) == TDV_EINVAL);
  b = o;
  b.forcing = 1.0;
  CHECK(tdv_flatten_opts_check(&b, &err) == TDV_EINVAL);
  b = o;
  b.solver = (tdv_flatten_solver)5;
  CHECK(tdv_flatten_opts_check(&b, &err) == TDV_EINVAL);
  b = o;
  b.cg_max_iter = 0;
  CHECK(tdv_flatten_opts_check(&b, &err) == TDV_EINVAL);
  CHECK(o.predict == 1);
  b = o;
  b.predict = 2;
  CHECK(tdv_flatten_opts_check(&b, &err) == TDV_EINVAL);
  CHECK(std::string(err.msg).find("predict") != std::string::npos);
  CHECK(tdv_flatten_ws_alloc(0, 1, 1, &err) == nullptr);
  CHECK(err.code == TDV_EINVAL);
  tdv_flatten_ws_free(nullptr);
}

TEST_CASE("targets: the mean of the two half-edges, a boundary edge's as boundary_target says",
          "[unit][flatten]") {
  tdvt::mesh_ptr m = tdvt::build(tdvt::lattice(4, 3, 1.0));
  REQUIRE(m);
  fields_ptr f(tdv_fields_alloc(2 * m->ne, nullptr));
  for (tdv_idx h = 0; h < f->nhe; h++) f->T[h] = 1.0 + 0.25 * (h % 3);
  std::vector<double> lbar(m->ne), face(m->ne);
  REQUIRE(tdv_flatten_targets(m.get(), f.get(), TDV_BOUNDARY_TARGET_MEAN, lbar.data(), nullptr) == TDV_OK);
  REQUIRE(tdv_flatten_targets(m.get(), f.get(), TDV_BOUNDARY_TARGET_FACE, face.data(), nullptr) ==
          TDV_OK);
  int boundary = 0;
  for (tdv_idx e = 0; e < m->ne; e++) {
    CHECK(lbar[e] == 0.5 * (f->T[2 * e] + f->T[2 * e + 1]));  // mean: every edge
    if (tdv_mesh_edge_interior(m.get(), e)) {
      CHECK(face[e] == lbar[e]);
    } else {  // face: the half-edge with the face, here different from the mean
      const tdv_idx inner = m->he_face[2 * e] != TDV_NONE ? 2 * e : 2 * e + 1;
      CHECK(face[e] == f->T[inner]);
      CHECK(face[e] != lbar[e]);
      boundary++;
    }
  }
  CHECK(boundary == 2 * (4 - 1) + 2 * (3 - 1));  // the outline of the 4 x 3 patch
  tdv_err err{};
  CHECK(tdv_flatten_targets(m.get(), f.get(), (tdv_boundary_target)2, lbar.data(), &err) ==
        TDV_EINVAL);
  f->T[5] = -f->T[4] - 1.0;  // a negative mean on edge 2
  CHECK(tdv_flatten_targets(m.get(), f.get(), TDV_BOUNDARY_TARGET_MEAN, lbar.data(), &err) == TDV_EINVAL);
  CHECK(std::string(err.msg).find("edge 2") != std::string::npos);
  fields_ptr small(tdv_fields_alloc(2, nullptr));
  CHECK(tdv_flatten_targets(m.get(), small.get(), TDV_BOUNDARY_TARGET_MEAN, lbar.data(), &err) == TDV_EINVAL);
}

TEST_CASE("compatible targets make flattening a no-op", "[unit][flatten]") {
  tdv_geom geo = tdvt::exact_geom();
  tdv_flatten_opts o = tdv_flatten_opts_default();
  tdv_flatten_report rep{};
  SECTION("unit equilateral lattice: lengths 1, areas A0, gradient 0") {
    tdvt::mesh_ptr m = tdvt::build(tdvt::lattice(9, 8, 1.0));
    REQUIRE(m);
    ws_ptr ws = make_ws(m.get());
    std::vector<double> x(m->x, m->x + m->nv), y(m->y, m->y + m->nv);
    std::vector<double> lbar(m->ne, 1.0);
    REQUIRE(tdv_flatten_solve(m.get(), lbar.data(), &geo, &o, ws.get(), &rep,
                              nullptr) == TDV_OK);
    CHECK(rep.iterations == 0);
    CHECK(rep.max_grad < 1e-14);
    CHECK(rep.rms_edge < 1e-15);
    CHECK(same_positions(m.get(), x, y));
  }
  SECTION("perturbed lattice, no area terms: targets = current lengths") {
    tdvt::mesh_ptr m = noisy_lattice(9, 8, 1.0, 0.1);
    REQUIRE(m);
    ws_ptr ws = make_ws(m.get());
    std::vector<double> x(m->x, m->x + m->nv), y(m->y, m->y + m->nv);
    std::vector<double> lbar = lengths(m.get());
    o.mu_A = 0;
    REQUIRE(tdv_flatten_solve(m.get(), lbar.data(), &geo, &o, ws.get(), &rep,
                              nullptr) == TDV_OK);
    CHECK(rep.iterations == 0);
    CHECK(same_positions(m.get(), x, y));
  }
}

TEST_CASE("targets scaled by 1.01 without area terms give the scaled lattice",
          "[unit][flatten]") {
  // With mu_A = 0, E = 1/2 sum (l_e - 1.01)^2 >= 0, and the lattice scaled by
  // 1.01 (about any point, in any rotation) has E = 0: it is the minimiser,
  // and a triangulated disk with all its edge lengths fixed is rigid, so the
  // result is that lattice up to a rigid motion.  Check: every length 1.01,
  // every face counter-clockwise, and pairwise distances of far-apart
  // vertices those of the scaled lattice.
  for (tdv_flatten_solver sv : solvers) {
  INFO("solver " << solver_name(sv));
  tdvt::mesh_ptr m = tdvt::build(tdvt::lattice(10, 9, 1.0));
  REQUIRE(m);
  tdvt::mesh_ptr ref = tdvt::build(tdvt::lattice(10, 9, 1.01));
  ws_ptr ws = make_ws(m.get());
  tdv_geom geo = tdvt::exact_geom();
  tdv_flatten_opts o = tdv_flatten_opts_default();
  o.mu_A = 0;
  // Closed-form precision needs a gradient tolerance below the default:
  // at max |grad| = 1e-10 the softest (long-wavelength) modes may still be
  // off by ~1e-10 / (their eigenvalue ~1/N).  1e-13 is ~100 x the round-off
  // floor of this small patch.
  o.gtol = 1e-13;
  o.solver = sv;
  std::vector<double> lbar(m->ne, 1.01);
  tdv_flatten_report rep{};
  REQUIRE(tdv_flatten_solve(m.get(), lbar.data(), &geo, &o, ws.get(), &rep,
                            nullptr) == TDV_OK);
  CHECK(rep.iterations >= 1);
  CHECK(rep.iterations <= 6);
  for (tdv_idx e = 0; e < m->ne; e++)
    CHECK(tdv_mesh_edge_length(m.get(), e) == Approx(1.01).epsilon(1e-12));
  CHECK(tdv_mesh_check(m.get(), &geo, nullptr) == TDV_OK);
  for (tdv_idx u : {0, 9, 45, 80, 89})
    for (tdv_idx v : {4, 37, 62, 85}) {
      double d = std::hypot(m->x[u] - m->x[v], m->y[u] - m->y[v]);
      double dr = std::hypot(ref->x[u] - ref->x[v], ref->y[u] - ref->y[v]);
      CHECK(d == Approx(dr).epsilon(1e-12));
    }
  }
}

TEST_CASE("single equilateral triangle against the area pull: closed form",
          "[unit][flatten]") {
  // Targets L on all three edges, the area pulled toward t (A0 by default,
  // or a per-face target).  By symmetry the equilateral triangle of side s
  // is a critical point: each vertex's gradient (edge part r (u1 + u2),
  // area part along the outward bisector) points along the bisector, so it
  // vanishes where the energy of the scaled family vanishes in s.  With
  // A(s) = A0 s^2 and the relu inactive (A >= A0/4):
  //   E(s) = 3/2 (s - L)^2 + mu/2 (A0 s^2 - t)^2,
  //   dE/ds = 3 (s - L) + 2 mu A0 s (A0 s^2 - t) = 0,
  // solved below by Newton's method on the scalar equation.  Both solvers,
  // so the Hessian and the Jacobian carry the target.
  struct pull {
    double L, mu, t;
    bool per_face;  // the target through opts.area_target, not opts.A0
  } cases[] = {{1.2, 0.01, A0, false}, {1.0, 0.5, 2.0 * A0, true}};
  for (const pull &c : cases)
    for (tdv_flatten_solver sv : solvers) {
      INFO("solver " << solver_name(sv) << ", target " << c.t << (c.per_face ? " per face" : ""));
      double s = c.L;
      for (int k = 0; k < 50; k++) {
        double F = 3 * (s - c.L) + 2 * c.mu * A0 * s * (A0 * s * s - c.t);
        double dF = 3 + 2 * c.mu * A0 * (3 * A0 * s * s - c.t);
        s -= F / dF;
      }
      tdvt::tri_list t;
      t.xy = {0, 0, 1.1, 0.05, 0.45, 0.9};  // a rough start
      t.tri = {0, 1, 2};
      tdvt::mesh_ptr m = tdvt::build(t);
      REQUIRE(m);
      ws_ptr ws = make_ws(m.get());
      tdv_geom geo = tdvt::exact_geom();
      tdv_flatten_opts o = tdv_flatten_opts_default();
      o.gtol = 1e-13;  // closed-form precision (see the scaled-lattice case)
      o.solver = sv;
      o.mu_A = c.mu;
      const double target[1] = {c.t};
      if (c.per_face) o.area_target = target;
      std::vector<double> lbar(3, c.L);
      tdv_flatten_report rep{};
      REQUIRE(tdv_flatten_solve(m.get(), lbar.data(), &geo, &o, ws.get(), &rep, nullptr) ==
              TDV_OK);
      // a target below A(L) = A0 L^2 shrinks the triangle, one above grows it
      CHECK((s < c.L) == (c.t < A0 * c.L * c.L));
      for (tdv_idx e = 0; e < 3; e++)
        CHECK(tdv_mesh_edge_length(m.get(), e) == Approx(s).epsilon(1e-12));
      CHECK(rep.rms_edge == Approx(std::fabs(c.L - s)).epsilon(1e-9));
      double E_closed = 1.5 * (s - c.L) * (s - c.L) + 0.5 * c.mu * std::pow(A0 * s * s - c.t, 2);
      CHECK(rep.energy == Approx(E_closed).epsilon(1e-9));
    }
}

namespace {
// The gradient of E at the positions of m against central finite
// differences of E (step 1e-6: truncation ~1e-12, round-off ~1e-10).
void check_gradient(tdv_mesh *m, const std::vector<double> &lbar, const tdv_flatten_opts &o,
                    tdv_flatten_ws *ws) {
  std::vector<double> g(2 * m->nv);
  double E;
  REQUIRE(tdv_flatten_energy(m, lbar.data(), &o, ws, &E, g.data(), nullptr) == TDV_OK);
  const double h = 1e-6;
  for (tdv_idx v = 0; v < m->nv; v++)
    for (int c = 0; c < 2; c++) {
      double *p = c == 0 ? &m->x[v] : &m->y[v];
      const double p0 = *p;
      double Ep, Em;
      *p = p0 + h;
      REQUIRE(tdv_flatten_energy(m, lbar.data(), &o, ws, &Ep, nullptr, nullptr) == TDV_OK);
      *p = p0 - h;
      REQUIRE(tdv_flatten_energy(m, lbar.data(), &o, ws, &Em, nullptr, nullptr) == TDV_OK);
      *p = p0;
      CHECK(g[2 * v + c] == Approx((Ep - Em) / (2 * h)).margin(1e-7));
    }
}
} // namespace

TEST_CASE("energy gradient matches central finite differences", "[unit][flatten]") {
  // Spacing 0.5 puts the lattice areas at A0/4, the relu threshold; the
  // perturbation puts some faces below it (relu active) and some above.
  tdvt::mesh_ptr m = noisy_lattice(5, 5, 0.5, 0.2);
  REQUIRE(m);
  ws_ptr ws = make_ws(m.get());
  tdv_flatten_opts o = tdv_flatten_opts_default();
  std::vector<double> lbar(m->ne);
  for (tdv_idx e = 0; e < m->ne; e++) lbar[e] = 0.6 + 0.1 * wobble(e + 300);
  check_gradient(m.get(), lbar, o, ws.get());
}

namespace {
// The signed area of face f, from its corners (counter-clockwise from
// face_he), computed here independently of the library.
double face_area_of(const tdv_mesh *m, tdv_idx f) {
  const tdv_idx h = m->face_he[f], g = m->he_next[h];
  const tdv_idx a = m->he_orig[h], b = m->he_orig[g], c = m->he_orig[m->he_next[g]];
  return 0.5 * ((m->x[b] - m->x[a]) * (m->y[c] - m->y[a]) -
                (m->x[c] - m->x[a]) * (m->y[b] - m->y[a]));
}
} // namespace

TEST_CASE("area targets of each area_pull mode", "[unit][flatten]") {
  tdvt::mesh_ptr m = noisy_lattice(7, 6, 1.0, 0.15);
  REQUIRE(m);
  std::vector<unsigned char> ring(m->nf);
  tdv_tension_ring(m.get(), ring.data());
  std::vector<double> t(m->nf);
  double all = 0, in_ring = 0;
  int n_ring = 0;
  for (tdv_idx f = 0; f < m->nf; f++) {
    all += face_area_of(m.get(), f);
    if (ring[f]) in_ring += face_area_of(m.get(), f), n_ring++;
  }
  REQUIRE(n_ring > 0);
  REQUIRE(n_ring < m->nf);
  const double A = 0.4;  // any positive reference area
  tdv_err err{};
  REQUIRE(tdv_flatten_area_targets(m.get(), ring.data(), TDV_AREA_PULL_ABSOLUTE, A, t.data(),
                                   &err) == TDV_OK);
  for (tdv_idx f = 0; f < m->nf; f++) CHECK(t[f] == A);
  REQUIRE(tdv_flatten_area_targets(m.get(), ring.data(), TDV_AREA_PULL_MEAN, A, t.data(), &err) ==
          TDV_OK);
  for (tdv_idx f = 0; f < m->nf; f++) CHECK(t[f] == Approx(all / m->nf).epsilon(1e-14));
  REQUIRE(tdv_flatten_area_targets(m.get(), ring.data(), TDV_AREA_PULL_RING_FREE, A, t.data(),
                                   &err) == TDV_OK);
  for (tdv_idx f = 0; f < m->nf; f++)
    CHECK(t[f] == Approx(ring[f] ? face_area_of(m.get(), f) : A).epsilon(1e-14));
  // ring_mean: each ring face keeps its own area shifted by one common
  // amount, A less the ring's mean area, so the ring's targets sum to
  // n_ring A whatever its areas are.
  REQUIRE(tdv_flatten_area_targets(m.get(), ring.data(), TDV_AREA_PULL_RING_MEAN, A, t.data(),
                                   &err) == TDV_OK);
  double sum = 0;
  for (tdv_idx f = 0; f < m->nf; f++) {
    if (!ring[f]) {
      CHECK(t[f] == A);
      continue;
    }
    sum += t[f];
    CHECK(t[f] - face_area_of(m.get(), f) == Approx(A - in_ring / n_ring).epsilon(1e-12));
  }
  CHECK(sum == Approx(n_ring * A).epsilon(1e-13));

  std::vector<unsigned char> none(m->nf, 0);
  CHECK(tdv_flatten_area_targets(m.get(), none.data(), TDV_AREA_PULL_RING_MEAN, A, t.data(),
                                 &err) == TDV_EINVAL);
  CHECK(std::string(err.msg).find("without ring faces") != std::string::npos);
  CHECK(tdv_flatten_area_targets(m.get(), ring.data(), (tdv_area_pull)4, A, t.data(), &err) ==
        TDV_EINVAL);
  CHECK(tdv_flatten_area_targets(m.get(), ring.data(), TDV_AREA_PULL_MEAN, 0.0, t.data(), &err) ==
        TDV_EINVAL);
  CHECK(tdv_flatten_area_targets(m.get(), ring.data(), TDV_AREA_PULL_MEAN,
                                 std::numeric_limits<double>::quiet_NaN(), t.data(), &err) ==
        TDV_EINVAL);
  CHECK(tdv_flatten_area_targets(m.get(), nullptr, TDV_AREA_PULL_MEAN, A, t.data(), &err) ==
        TDV_EINVAL);
}

TEST_CASE("per-face area targets: the energy's closed form, its gradient, A0 everywhere as NULL",
          "[unit][flatten]") {
  tdvt::mesh_ptr m = noisy_lattice(5, 5, 1.0, 0.2);
  REQUIRE(m);
  ws_ptr ws = make_ws(m.get());
  tdv_flatten_opts o = tdv_flatten_opts_default();
  std::vector<double> target(m->nf);
  for (tdv_idx f = 0; f < m->nf; f++) target[f] = A0 * (1.0 + 0.3 * wobble(f + 700));
  SECTION("targets equal to the lengths: E = mu_A/2 sum (A_f - target_f)^2 exactly") {
    // The edge residuals vanish and the lattice's areas (~A0, noise 0.2)
    // stay above the anti-collapse threshold A0/4, so only the pull is left.
    std::vector<double> lbar = lengths(m.get());
    double closed = 0, E;
    for (tdv_idx f = 0; f < m->nf; f++) {
      REQUIRE(face_area_of(m.get(), f) > A0 / 4);
      closed += std::pow(face_area_of(m.get(), f) - target[f], 2);
    }
    closed *= 0.5 * o.mu_A;
    o.area_target = target.data();
    REQUIRE(tdv_flatten_energy(m.get(), lbar.data(), &o, ws.get(), &E, nullptr, nullptr) ==
            TDV_OK);
    CHECK(E == Approx(closed).epsilon(1e-12));
  }
  SECTION("the gradient matches central finite differences") {
    std::vector<double> lbar(m->ne);
    for (tdv_idx e = 0; e < m->ne; e++) lbar[e] = 1.0 + 0.1 * wobble(e + 300);
    o.mu_A = 0.5;  // a pull strong enough to matter against the edges
    o.area_target = target.data();
    check_gradient(m.get(), lbar, o, ws.get());
  }
  SECTION("A0 in every face is bit for bit the default NULL") {
    std::vector<double> lbar(m->ne, 1.1), g0(2 * m->nv), g1(2 * m->nv), a0(m->nf, A0);
    double E0, E1;
    REQUIRE(tdv_flatten_energy(m.get(), lbar.data(), &o, ws.get(), &E0, g0.data(), nullptr) ==
            TDV_OK);
    o.area_target = a0.data();
    REQUIRE(tdv_flatten_energy(m.get(), lbar.data(), &o, ws.get(), &E1, g1.data(), nullptr) ==
            TDV_OK);
    CHECK(E0 == E1);
    CHECK(g0 == g1);
  }
}

TEST_CASE("after a feedback step the solve converges to gtol and reports truly",
          "[unit][flatten]") {
  std::vector<double> result[2];
  for (int k = 0; k < 2; k++) {
  const tdv_flatten_solver sv = solvers[k];
  INFO("solver " << solver_name(sv));
  tdvt::mesh_ptr m = noisy_lattice(12, 12, 1.0, 0.1);
  REQUIRE(m);
  fields_ptr f(tdv_fields_alloc(2 * m->ne, nullptr));
  tdv_fields_set_geometric(f.get(), m.get());
  tdv_tension_opts to = tdv_tension_opts_default();
  REQUIRE(tdv_tension_step(m.get(), f.get(), tdvt::ring_of(m.get()).data(), &to, nullptr) == TDV_OK);
  ws_ptr ws = make_ws(m.get());
  tdv_geom geo = tdvt::exact_geom();
  tdv_flatten_opts o = tdv_flatten_opts_default();
  o.solver = sv;
  std::vector<double> lbar(m->ne);
  REQUIRE(tdv_flatten_targets(m.get(), f.get(), TDV_BOUNDARY_TARGET_MEAN, lbar.data(), nullptr) == TDV_OK);
  double Lbar = 0;
  for (double l : lbar) Lbar += l / m->ne;
  tdv_flatten_report rep{};
  REQUIRE(tdv_flatten_solve(m.get(), lbar.data(), &geo, &o, ws.get(), &rep,
                            nullptr) == TDV_OK);
  CHECK(rep.iterations >= 1);
  CHECK(rep.iterations <= 8);
  if (sv == TDV_FLATTEN_MULTIGRID) {
    CHECK(rep.iterations <= 3);  // Newton: quadratic convergence
    CHECK(rep.linear_iterations >= rep.iterations);
  } else {
    CHECK(rep.linear_iterations == 0);
  }
  CHECK(rep.max_grad <= o.gtol * Lbar);
  // The report against values recomputed from the returned positions.
  std::vector<double> g(2 * m->nv);
  double E, s = 0, gmax = 0;
  REQUIRE(tdv_flatten_energy(m.get(), lbar.data(), &o, ws.get(), &E, g.data(),
                             nullptr) == TDV_OK);
  for (double gi : g) gmax = std::fmax(gmax, std::fabs(gi));
  for (tdv_idx e = 0; e < m->ne; e++)
    s += std::pow(tdv_mesh_edge_length(m.get(), e) - lbar[e], 2);
  CHECK(rep.energy == Approx(E).epsilon(1e-12));
  CHECK(rep.max_grad == Approx(gmax).margin(1e-15));
  CHECK(rep.rms_edge == Approx(std::sqrt(s / m->ne)).epsilon(1e-9));
  CHECK(rep.rms_edge > 0);  // per-triangle increments are not compatible
  CHECK(tdv_mesh_check(m.get(), &geo, nullptr) == TDV_OK);
  for (tdv_idx v = 0; v < m->nv; v++) {
    result[k].push_back(m->x[v]);
    result[k].push_back(m->y[v]);
  }
  }
  // Both solvers reach the same minimiser: the gradient tolerance bounds
  // the distance by ~gtol / (smallest eigenvalue ~1/N) ~ 1e-8 here.
  for (size_t i = 0; i < result[0].size(); i++)
    CHECK(result[0][i] == Approx(result[1][i]).margin(1e-8));
}

TEST_CASE("flatten failures leave the positions untouched", "[unit][flatten]") {
  tdvt::mesh_ptr m = noisy_lattice(8, 8, 1.0, 0.1);
  REQUIRE(m);
  ws_ptr ws = make_ws(m.get());
  tdv_geom geo = tdvt::exact_geom();
  tdv_flatten_opts o = tdv_flatten_opts_default();
  std::vector<double> x(m->x, m->x + m->nv), y(m->y, m->y + m->nv);
  std::vector<double> lbar(m->ne);
  for (tdv_idx e = 0; e < m->ne; e++) lbar[e] = 1.0 + 0.3 * wobble(e);
  tdv_err err{};
  tdv_flatten_report rep{};
  SECTION("one iteration on a hard problem: TDV_ENOCONV") {
    o.max_iter = 1;
    CHECK(tdv_flatten_solve(m.get(), lbar.data(), &geo, &o, ws.get(), &rep, &err) ==
          TDV_ENOCONV);
    CHECK(std::string(err.msg).find("after 1 solves") != std::string::npos);
    CHECK(rep.iterations == 1);
    CHECK(rep.max_grad > o.gtol);
  }
  SECTION("the bridge fails: its status is passed on") {
    tdv_geom bad = geo;
    bad.lsq_solve = failing_solve;
    bad.spd_solve = failing_spd;
    for (tdv_flatten_solver sv : solvers) {
      o.solver = sv;
      CHECK(tdv_flatten_solve(m.get(), lbar.data(), &bad, &o, ws.get(), &rep, &err) ==
            TDV_EBRIDGE);
    }
  }
  SECTION("a linear solve that does not converge: TDV_ENOCONV from the bridge") {
    // 512 unknowns: above the size the multigrid factorises outright, so one
    // CG iteration cannot reach a relative residual of 1e-12.
    tdvt::mesh_ptr big = noisy_lattice(16, 16, 1.0, 0.1);
    ws_ptr bws = make_ws(big.get());
    std::vector<double> bx(big->x, big->x + big->nv), by(big->y, big->y + big->nv);
    std::vector<double> bl(big->ne);
    for (tdv_idx e = 0; e < big->ne; e++) bl[e] = 1.0 + 0.1 * wobble(e);
    o.cg_max_iter = 1;
    o.forcing = 1e-12;
    CHECK(tdv_flatten_solve(big.get(), bl.data(), &geo, &o, bws.get(), &rep, &err) ==
          TDV_ENOCONV);
    CHECK(std::string(err.msg).find("spd: residual") != std::string::npos);
    CHECK(same_positions(big.get(), bx, by));
  }
  SECTION("a zero-length edge: TDV_EDEGEN naming it") {
    const tdv_idx a = m->he_orig[6], b = m->he_orig[7];  // edge 3
    m->x[b] = m->x[a];
    m->y[b] = m->y[a];
    x[b] = x[a];
    y[b] = y[a];
    CHECK(tdv_flatten_solve(m.get(), lbar.data(), &geo, &o, ws.get(), &rep, &err) ==
          TDV_EDEGEN);
    CHECK(std::string(err.msg).find("edge 3") != std::string::npos);
    double E;
    CHECK(tdv_flatten_energy(m.get(), lbar.data(), &o, ws.get(), &E, nullptr, &err) ==
          TDV_EDEGEN);
  }
  SECTION("bad arguments: TDV_EINVAL") {
    tdv_geom none = geo;
    none.lsq_solve = nullptr;
    none.spd_solve = nullptr;
    for (tdv_flatten_solver sv : solvers) {
      o.solver = sv;
      CHECK(tdv_flatten_solve(m.get(), lbar.data(), &none, &o, ws.get(), &rep, &err) ==
            TDV_EINVAL);
    }
    CHECK(tdv_flatten_solve(m.get(), lbar.data(), nullptr, &o, ws.get(), &rep, &err) ==
          TDV_EINVAL);
    lbar[4] = 0.0;
    CHECK(tdv_flatten_solve(m.get(), lbar.data(), &geo, &o, ws.get(), &rep, &err) ==
          TDV_EINVAL);
    CHECK(std::string(err.msg).find("edge 4") != std::string::npos);
    lbar[4] = 1.0;
    m->y[3] = std::numeric_limits<double>::infinity();
    CHECK(tdv_flatten_solve(m.get(), lbar.data(), &geo, &o, ws.get(), &rep, &err) ==
          TDV_EINVAL);
    y[3] = m->y[3];
    tdvt::mesh_ptr other = tdvt::build(tdvt::lattice(3, 3, 1.0));
    CHECK(tdv_flatten_solve(other.get(), lbar.data(), &geo, &o, ws.get(), &rep,
                            &err) == TDV_EINVAL);
    o.damping = 0;
    CHECK(tdv_flatten_solve(m.get(), lbar.data(), &geo, &o, ws.get(), &rep, &err) ==
          TDV_EINVAL);
    double E;
    CHECK(tdv_flatten_energy(m.get(), lbar.data(), &o, ws.get(), &E, nullptr, &err) ==
          TDV_EINVAL);
  }
  CHECK(same_positions(m.get(), x, y));
}

TEST_CASE("the cached solver across time steps: as a fresh one and as Cholesky",
          "[unit][flatten]") {
  // Four feedback steps on a 16 x 16 patch (256 vertices: a multigrid of
  // two levels).  Each step's targets are flattened three times from the
  // same start: with the workspace that keeps its solver from step to step,
  // with a fresh workspace, and with Cholesky.  All reach the same
  // minimiser within the bound of the solver comparison above (~gtol /
  // (smallest eigenvalue ~1/N) ~ 1e-8), and the multigrid path keeps the
  // centroid of the warm start (its steps carry no translation).
  tdvt::mesh_ptr m = noisy_lattice(16, 16, 1.0, 0.1);
  REQUIRE(m);
  fields_ptr f(tdv_fields_alloc(2 * m->ne, nullptr));
  tdv_fields_set_geometric(f.get(), m.get());
  tdv_tension_opts to = tdv_tension_opts_default();
  tdv_geom geo = tdvt::exact_geom();
  tdv_flatten_opts o = tdv_flatten_opts_default(), oc = o;
  oc.solver = TDV_FLATTEN_CHOLESKY;
  ws_ptr kept = make_ws(m.get());
  std::vector<double> lbar(m->ne);
  for (int step = 0; step < 4; step++) {
    INFO("step " << step);
    REQUIRE(tdv_tension_step(m.get(), f.get(), tdvt::ring_of(m.get()).data(), &to, nullptr) == TDV_OK);
    REQUIRE(tdv_flatten_targets(m.get(), f.get(), TDV_BOUNDARY_TARGET_MEAN, lbar.data(), nullptr) == TDV_OK);
    const std::vector<double> x0(m->x, m->x + m->nv), y0(m->y, m->y + m->nv);
    std::vector<double> res[3][2];
    for (int k = 0; k < 3; k++) {
      std::copy(x0.begin(), x0.end(), m->x);
      std::copy(y0.begin(), y0.end(), m->y);
      ws_ptr fresh = make_ws(m.get());
      tdv_flatten_report rep{};
      REQUIRE(tdv_flatten_solve(m.get(), lbar.data(), &geo, k == 2 ? &oc : &o,
                                k == 0 ? kept.get() : fresh.get(), &rep,
                                nullptr) == TDV_OK);
      if (k < 2) CHECK(rep.iterations <= 4);
      res[k][0].assign(m->x, m->x + m->nv);
      res[k][1].assign(m->y, m->y + m->nv);
    }
    double cx0 = 0, cy0 = 0, cx = 0, cy = 0;
    for (tdv_idx v = 0; v < m->nv; v++) {
      for (int k = 1; k < 3; k++) {
        CHECK(res[0][0][v] == Approx(res[k][0][v]).margin(1e-8));
        CHECK(res[0][1][v] == Approx(res[k][1][v]).margin(1e-8));
      }
      cx0 += x0[v];
      cy0 += y0[v];
      cx += res[0][0][v];
      cy += res[0][1][v];
    }
    CHECK(cx / m->nv == Approx(cx0 / m->nv).margin(1e-13));
    CHECK(cy / m->nv == Approx(cy0 / m->nv).margin(1e-13));
    std::copy(res[0][0].begin(), res[0][0].end(), m->x);  // go on from the kept
    std::copy(res[0][1].begin(), res[0][1].end(), m->y);
    REQUIRE(tdv_flatten_relax(m.get(), f.get(), 400.0, to.dt, nullptr) == TDV_OK);
  }
}

TEST_CASE("the predictor: the last displacement added when it lowers E, else the same bits",
          "[unit][flatten]") {
  // A solve from x0 to targets lbar ends at x1 and keeps d = x1 - x0.  The
  // same problem again from x0 starts at x0 + d = x1 (to rounding, ~1e-16),
  // whose gradient is below gtol: no solve at all, where the start x0
  // needs several.  A prediction that raises E -- back from x1 toward the
  // targets of x0 the predictor goes on to x1 + d, further off -- is not
  // taken: every bit as without the predictor.
  tdvt::mesh_ptr m = noisy_lattice(16, 16, 1.0, 0.1);
  REQUIRE(m);
  std::vector<double> lbar(m->ne);
  const std::vector<double> back = lengths(m.get());
  for (tdv_idx e = 0; e < m->ne; e++) lbar[e] = back[e] * (1.0 + 0.02 * wobble(e));
  const std::vector<double> x0(m->x, m->x + m->nv), y0(m->y, m->y + m->nv);
  tdv_geom geo = tdvt::exact_geom();
  tdv_flatten_opts on = tdv_flatten_opts_default(), off = on;
  off.predict = 0;
  tdv_flatten_report rep{};
  tdv_err err{};
  ws_ptr wp = make_ws(m.get()), wq = make_ws(m.get());
  REQUIRE(tdv_flatten_solve(m.get(), lbar.data(), &geo, &on, wp.get(), &rep, &err) == TDV_OK);
  const int from_x0 = rep.iterations;
  CHECK(from_x0 >= 2);
  const std::vector<double> x1(m->x, m->x + m->nv), y1(m->y, m->y + m->nv);
  std::copy(x0.begin(), x0.end(), m->x);
  std::copy(y0.begin(), y0.end(), m->y);
  REQUIRE(tdv_flatten_solve(m.get(), lbar.data(), &geo, &on, wp.get(), &rep, &err) == TDV_OK);
  CHECK(rep.iterations == 0);
  for (tdv_idx v = 0; v < m->nv; v++) {
    CHECK(m->x[v] == Approx(x1[v]).margin(1e-14));
    CHECK(m->y[v] == Approx(y1[v]).margin(1e-14));
  }
  // The same from x0 on wq, without the predictor, then both back to the
  // lengths of x0 from x1.
  std::copy(x0.begin(), x0.end(), m->x);
  std::copy(y0.begin(), y0.end(), m->y);
  REQUIRE(tdv_flatten_solve(m.get(), lbar.data(), &geo, &off, wq.get(), &rep, &err) == TDV_OK);
  CHECK(rep.iterations == from_x0);
  std::vector<double> res[2][2];
  for (int k = 0; k < 2; k++) {
    std::copy(x1.begin(), x1.end(), m->x);
    std::copy(y1.begin(), y1.end(), m->y);
    REQUIRE(tdv_flatten_solve(m.get(), back.data(), &geo, k ? &off : &on, k ? wq.get() : wp.get(),
                              &rep, &err) == TDV_OK);
    res[k][0].assign(m->x, m->x + m->nv);
    res[k][1].assign(m->y, m->y + m->nv);
  }
  CHECK(res[0][0] == res[1][0]);
  CHECK(res[0][1] == res[1][1]);
}

TEST_CASE("flatten: the solver's handle, its table, and negative curvature",
          "[unit][flatten]") {
  tdvt::mesh_ptr m = noisy_lattice(16, 16, 1.0, 0.1);
  REQUIRE(m);
  std::vector<double> lbar(m->ne);
  for (tdv_idx e = 0; e < m->ne; e++) lbar[e] = 1.0 + 0.02 * wobble(e);
  const std::vector<double> x0(m->x, m->x + m->nv), y0(m->y, m->y + m->nv);
  auto reset = [&]() {
    std::copy(x0.begin(), x0.end(), m->x);
    std::copy(y0.begin(), y0.end(), m->y);
  };
  tdv_flatten_opts o = tdv_flatten_opts_default();
  tdv_flatten_report rep{};
  tdv_err err{};
  counts = spd_counts();
  tdv_geom ga = tdvt::exact_geom(), gb = ga;
  ga.spd_alloc = alloc_a;
  ga.spd_free = free_a;
  gb.spd_alloc = alloc_b;
  gb.spd_free = free_b;
  SECTION("allocated once per table, freed through the table that allocated it") {
    ws_ptr ws = make_ws(m.get());
    REQUIRE(tdv_flatten_solve(m.get(), lbar.data(), &ga, &o, ws.get(), &rep, &err) ==
            TDV_OK);
    reset();
    REQUIRE(tdv_flatten_solve(m.get(), lbar.data(), &ga, &o, ws.get(), &rep, &err) ==
            TDV_OK);
    CHECK(counts.alloc_a == 1);
    reset();
    REQUIRE(tdv_flatten_solve(m.get(), lbar.data(), &gb, &o, ws.get(), &rep, &err) ==
            TDV_OK);
    CHECK(counts.free_a == 1);
    CHECK(counts.alloc_b == 1);
    ws.reset();
    CHECK(counts.free_b == 1);
  }
  SECTION("Cholesky needs no handle") {
    tdv_geom none = tdvt::exact_geom();
    none.spd_alloc = nullptr;
    none.spd_free = nullptr;
    none.spd_solve = nullptr;
    o.solver = TDV_FLATTEN_CHOLESKY;
    ws_ptr ws = make_ws(m.get());
    CHECK(tdv_flatten_solve(m.get(), lbar.data(), &none, &o, ws.get(), &rep, &err) ==
          TDV_OK);
    o.solver = TDV_FLATTEN_MULTIGRID;
    reset();
    CHECK(tdv_flatten_solve(m.get(), lbar.data(), &none, &o, ws.get(), &rep, &err) ==
          TDV_EINVAL);
    CHECK(std::string(err.msg).find("multigrid") != std::string::npos);
  }
  SECTION("no memory for the handle: TDV_ENOMEM, positions untouched") {
    tdv_geom g = tdvt::exact_geom();
    g.spd_alloc = alloc_none;
    ws_ptr ws = make_ws(m.get());
    CHECK(tdv_flatten_solve(m.get(), lbar.data(), &g, &o, ws.get(), &rep, &err) ==
          TDV_ENOMEM);
    CHECK(same_positions(m.get(), x0, y0));
  }
  SECTION("negative curvature: that iterate falls back to Gauss-Newton") {
    // The reference: the undisturbed Newton solve.
    ws_ptr ws = make_ws(m.get());
    tdv_geom g = tdvt::exact_geom();
    REQUIRE(tdv_flatten_solve(m.get(), lbar.data(), &g, &o, ws.get(), &rep, &err) ==
            TDV_OK);
    const int newton_its = rep.iterations;
    const std::vector<double> xr(m->x, m->x + m->nv), yr(m->y, m->y + m->nv);
    // The first solve reports TDV_EDEGEN: the same iterate is solved again
    // in its Gauss-Newton form, and the solve still converges to the same
    // minimiser.
    reset();
    g.spd_solve = degen_spd;
    counts.degen_left = 1;
    ws_ptr ws2 = make_ws(m.get());
    REQUIRE(tdv_flatten_solve(m.get(), lbar.data(), &g, &o, ws2.get(), &rep, &err) ==
            TDV_OK);
    CHECK(counts.solves == rep.iterations + 1);  // the refused solve is no iteration
    CHECK(rep.iterations >= newton_its);
    for (tdv_idx v = 0; v < m->nv; v++) {
      CHECK(m->x[v] == Approx(xr[v]).margin(1e-8));
      CHECK(m->y[v] == Approx(yr[v]).margin(1e-8));
    }
    // Gauss-Newton refused too: TDV_EDEGEN, positions untouched.  From x0
    // itself: the predictor would start at the minimiser ws2 just found.
    reset();
    counts.degen_left = 2;
    o.predict = 0;
    CHECK(tdv_flatten_solve(m.get(), lbar.data(), &g, &o, ws2.get(), &rep, &err) ==
          TDV_EDEGEN);
    CHECK(std::string(err.msg).find("not positive definite") != std::string::npos);
    CHECK(same_positions(m.get(), x0, y0));
  }
}

TEST_CASE("relax: exact exponential, +inf the exact reset, Tp untouched",
          "[unit][flatten]") {
  tdvt::mesh_ptr m = noisy_lattice(5, 4, 1.0, 0.1);
  REQUIRE(m);
  fields_ptr f(tdv_fields_alloc(2 * m->ne, nullptr));
  for (tdv_idx h = 0; h < f->nhe; h++) {
    f->T[h] = 1.0 + 0.2 * wobble(h);
    f->Tp[h] = 0.1 * wobble(h + 50);
  }
  std::vector<double> T0(f->T, f->T + f->nhe), Tp0(f->Tp, f->Tp + f->nhe);
  SECTION("finite rate: T = l + (T0 - l) e^{-k dt} on every half-edge") {
    // k = 400 per tau, dt = 0.005: the reference's e^-2 per step.
    REQUIRE(tdv_flatten_relax(m.get(), f.get(), 400.0, 0.005, nullptr) == TDV_OK);
    for (tdv_idx h = 0; h < f->nhe; h++) {
      double l = tdv_mesh_edge_length(m.get(), tdv_he_edge(h));
      CHECK(f->T[h] == Approx(l + (T0[h] - l) * std::exp(-2.0)).epsilon(1e-15));
      CHECK(f->Tp[h] == Tp0[h]);
    }
    // Two steps of dt equal one of 2 dt (the flow is integrated exactly).
    fields_ptr g(tdv_fields_alloc(2 * m->ne, nullptr));
    for (tdv_idx h = 0; h < g->nhe; h++) g->T[h] = T0[h];
    REQUIRE(tdv_flatten_relax(m.get(), g.get(), 400.0, 0.01, nullptr) == TDV_OK);
    REQUIRE(tdv_flatten_relax(m.get(), f.get(), 400.0, 0.005, nullptr) == TDV_OK);
    for (tdv_idx h = 0; h < f->nhe; h++) CHECK(f->T[h] == Approx(g->T[h]).epsilon(1e-14));
  }
  SECTION("relax = inf: T = l exactly; relax = 0: nothing changes") {
    REQUIRE(tdv_flatten_relax(m.get(), f.get(), 0.0, 0.005, nullptr) == TDV_OK);
    for (tdv_idx h = 0; h < f->nhe; h++) CHECK(f->T[h] == T0[h]);
    REQUIRE(tdv_flatten_relax(m.get(), f.get(), INFINITY, 0.005, nullptr) == TDV_OK);
    for (tdv_idx h = 0; h < f->nhe; h++) {
      CHECK(f->T[h] == tdv_mesh_edge_length(m.get(), tdv_he_edge(h)));
      CHECK(f->Tp[h] == Tp0[h]);
    }
  }
  SECTION("errors leave T untouched") {
    tdv_err err{};
    CHECK(tdv_flatten_relax(m.get(), f.get(), -1.0, 0.005, &err) == TDV_EINVAL);
    CHECK(tdv_flatten_relax(m.get(), f.get(), NAN, 0.005, &err) == TDV_EINVAL);
    CHECK(tdv_flatten_relax(m.get(), f.get(), 400.0, 0.0, &err) == TDV_EINVAL);
    fields_ptr small(tdv_fields_alloc(2, nullptr));
    CHECK(tdv_flatten_relax(m.get(), small.get(), 400.0, 0.005, &err) == TDV_EINVAL);
    // A zero-length edge reset exactly would get T = 0.
    const tdv_idx a = m->he_orig[8], b = m->he_orig[9];  // edge 4
    m->x[b] = m->x[a];
    m->y[b] = m->y[a];
    CHECK(tdv_flatten_relax(m.get(), f.get(), INFINITY, 0.005, &err) == TDV_ERANGE);
    CHECK(std::string(err.msg).find("half-edge 8") != std::string::npos);
    for (tdv_idx h = 0; h < f->nhe; h++) CHECK(f->T[h] == T0[h]);
  }
}
