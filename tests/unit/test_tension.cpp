// test_tension.cpp -- the per-triangle feedback (tdv_tension.h): options,
// the right-hand side against closed forms, the homeostatic boundary ring,
// the source term, the Euler step's conservation, fixed point and
// all-or-nothing failure, and every error code.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "mesh_fixtures.h"
extern "C" {
#include "tdv/tdv_fields.h"
#include "tdv/tdv_tension.h"
}

namespace {
using tdvt::fields_ptr;

// Deterministic pseudo-random numbers in [-1, 1] (a fixed sequence of the
// Weyl generator frac(k * golden ratio)), so tests need no RNG state.
double wobble(int k) {
  const double g = 0.6180339887498949;
  double v = k * g;
  return 2.0 * (v - std::floor(v)) - 1.0;
}

// Sum of the T of face f's three half-edges.
double perimeter(const tdv_mesh *m, const tdv_fields *f, tdv_idx face) {
  tdv_idx h = m->face_he[face];
  double s = 0;
  for (int k = 0; k < 3; k++, h = m->he_next[h]) s += f->T[h];
  return s;
}
} // namespace

TEST_CASE("tension defaults are the reference values: check names bad fields",
          "[unit][tension]") {
  tdv_tension_opts o = tdv_tension_opts_default();
  CHECK(o.law == TDV_LAW_POWER_CUTOFF);
  CHECK(o.n == 4.0);
  CHECK(o.cutoff == 0.3);
  CHECK(o.rate == 6.0);
  CHECK(o.ring_rate == 6.0);
  CHECK(o.source_strength == 0.0);
  CHECK(o.dt == 0.005);
  tdv_err err{};
  CHECK(tdv_tension_opts_check(&o, &err) == TDV_OK);
  CHECK(tdv_tension_opts_check(nullptr, &err) == TDV_EINVAL);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct bad {
    void (*set)(tdv_tension_opts *, double);
    double v;
    const char *name;
  } cases[] = {
      {[](tdv_tension_opts *p, double v) { p->n = v; }, 0.5, "n"},
      {[](tdv_tension_opts *p, double v) { p->cutoff = v; }, -0.1, "cutoff"},
      {[](tdv_tension_opts *p, double v) { p->rate = v; }, nan, "rate"},
      {[](tdv_tension_opts *p, double v) { p->ring_rate = v; }, nan, "ring_rate"},
      {[](tdv_tension_opts *p, double v) { p->source_strength = v; }, -1, "source_strength"},
      {[](tdv_tension_opts *p, double v) { p->source_angle = v; }, nan, "source_angle"},
      {[](tdv_tension_opts *p, double v) { p->dt = v; }, 0.0, "dt"},
      {[](tdv_tension_opts *p, double v) { p->law = (tdv_tension_law)(int)v; }, 7, "law"},
  };
  for (const bad &c : cases) {
    tdv_tension_opts b = tdv_tension_opts_default();
    c.set(&b, c.v);
    CHECK(tdv_tension_opts_check(&b, &err) == TDV_EINVAL);
    CHECK(std::string(err.msg).find(c.name) != std::string::npos);
  }
}

TEST_CASE("rhs of power_cutoff: closed form, passive decay inside the bracket",
          "[unit][tension]") {
  tdv_tension_opts o = tdv_tension_opts_default();
  double dT[3], dTp[3];
  SECTION("feedback") {
    // g_i = T_i^4 - 0.3 T_i^5 (Tp = 0); dT_i = g_i - (g_0 + g_1 + g_2)/3.
    const double T[3] = {1.0, 1.1, 0.9}, Tp[3] = {0, 0, 0};
    REQUIRE(tdv_tension_rhs(&o, 0, T, Tp, nullptr, dT, dTp, nullptr) == TDV_OK);
    double g[3];
    for (int i = 0; i < 3; i++) g[i] = std::pow(T[i], 4) - 0.3 * std::pow(T[i], 5);
    const double gbar = (g[0] + g[1] + g[2]) / 3;
    for (int i = 0; i < 3; i++) {
      CHECK(dT[i] == Approx(g[i] - gbar).epsilon(1e-14));
      CHECK(dTp[i] == 0.0);
    }
    CHECK(std::fabs(dT[0] + dT[1] + dT[2]) < 1e-16);
  }
  SECTION("passive tension") {
    // T = 1 everywhere, Tp = (0.3, 0, 0): g = 0.7 - 6 Tp = (-1.1, 0.7, 0.7),
    // mean 0.1, so dT = (-1.2, 0.6, 0.6) = -6 Tp_0 (2/3, -1/3, -1/3): the
    // passive tension lost on edge 0 is spread over all three edges and the
    // perimeter is kept; dTp = -6 Tp = (-1.8, 0, 0).
    const double T[3] = {1, 1, 1}, Tp[3] = {0.3, 0, 0};
    REQUIRE(tdv_tension_rhs(&o, 0, T, Tp, nullptr, dT, dTp, nullptr) == TDV_OK);
    CHECK(dT[0] == Approx(-1.2).epsilon(1e-15));
    CHECK(dT[1] == Approx(0.6).epsilon(1e-15));
    CHECK(dT[2] == Approx(0.6).epsilon(1e-15));
    CHECK(dTp[0] == Approx(-1.8).epsilon(1e-15));
    CHECK(dTp[1] == 0.0);
    CHECK(dTp[2] == 0.0);
  }
  SECTION("equal tensions give exactly zero") {
    const double T[3] = {1.3, 1.3, 1.3}, Tp[3] = {0.2, 0.2, 0.2};
    REQUIRE(tdv_tension_rhs(&o, 0, T, Tp, nullptr, dT, dTp, nullptr) == TDV_OK);
    for (int i = 0; i < 3; i++) CHECK(dT[i] == 0.0);
  }
}

TEST_CASE("rhs of power: scale-free Tbar (T/Tbar)^n", "[unit][tension]") {
  tdv_tension_opts o = tdv_tension_opts_default();
  o.law = TDV_LAW_POWER;
  const double T[3] = {2.0, 3.0, 4.0}, Tp[3] = {0, 0, 0};
  double dT[3], dTp[3], dT2[3];
  REQUIRE(tdv_tension_rhs(&o, 0, T, Tp, nullptr, dT, dTp, nullptr) == TDV_OK);
  // Tbar = 3: f = 3 (T/3)^4 = T^4 / 27 = (16, 81, 256)/27, mean 353/81.
  const double f[3] = {16.0 / 27, 81.0 / 27, 256.0 / 27}, fbar = 353.0 / 81;
  for (int i = 0; i < 3; i++) CHECK(dT[i] == Approx(f[i] - fbar).epsilon(1e-14));
  // Homogeneous of degree 1: T -> 10 T gives 10 times the rates.
  const double T10[3] = {20.0, 30.0, 40.0};
  REQUIRE(tdv_tension_rhs(&o, 0, T10, Tp, nullptr, dT2, dTp, nullptr) == TDV_OK);
  for (int i = 0; i < 3; i++) CHECK(dT2[i] == Approx(10 * dT[i]).epsilon(1e-13));
  // A non-integral exponent goes through pow: n = 2.5, T = (1, 4, 4),
  // Tbar = 3, f = 3 (T/3)^2.5.
  o.n = 2.5;
  const double Tb[3] = {1.0, 4.0, 4.0};
  REQUIRE(tdv_tension_rhs(&o, 0, Tb, Tp, nullptr, dT, dTp, nullptr) == TDV_OK);
  double fb[3];
  for (int i = 0; i < 3; i++) fb[i] = 3 * std::pow(Tb[i] / 3, 2.5);
  const double fbb = (fb[0] + fb[1] + fb[2]) / 3;
  for (int i = 0; i < 3; i++) CHECK(dT[i] == Approx(fb[i] - fbb).epsilon(1e-14));
}

TEST_CASE("rhs of the homeostatic ring: -rate (T - Tbar), Tp frozen, no source",
          "[unit][tension]") {
  tdv_tension_opts o = tdv_tension_opts_default();
  o.source_strength = 5.0;
  const double T[3] = {1.0, 1.5, 2.0}, Tp[3] = {0.4, 0.1, 0.0};
  const double edge[6] = {1, 0, -0.5, 0.8, -0.5, -0.8};
  double dT[3], dTp[3];
  REQUIRE(tdv_tension_rhs(&o, 1, T, Tp, edge, dT, dTp, nullptr) == TDV_OK);
  // Tbar = 1.5: dT = -6 (-0.5, 0, 0.5) = (3, 0, -3), whatever the source.
  CHECK(dT[0] == Approx(3.0).epsilon(1e-15));
  CHECK(std::fabs(dT[1]) < 1e-15);
  CHECK(dT[2] == Approx(-3.0).epsilon(1e-15));
  for (int i = 0; i < 3; i++) CHECK(dTp[i] == 0.0);
  // Edges are not needed there even with a source.
  CHECK(tdv_tension_rhs(&o, 1, T, Tp, nullptr, dT, dTp, nullptr) == TDV_OK);
}

TEST_CASE("the ring relaxes at ring_rate, the passive tension decays at rate", "[unit][tension]") {
  // ring_rate and rate are independent: the homeostatic bracket is
  // -ring_rate (T - Tbar), the active face's passive decay -rate Tp.
  tdv_tension_opts o = tdv_tension_opts_default();
  o.ring_rate = 24.0;
  o.rate = 2.0;
  const double T[3] = {1.0, 1.5, 2.0}, Tp[3] = {0.4, 0.1, 0.0};
  double dT[3], dTp[3];
  REQUIRE(tdv_tension_rhs(&o, 1, T, Tp, nullptr, dT, dTp, nullptr) == TDV_OK);
  CHECK(dT[0] == Approx(12.0).epsilon(1e-15));  // -24 (1 - 1.5)
  CHECK(dT[2] == Approx(-12.0).epsilon(1e-15));
  REQUIRE(tdv_tension_rhs(&o, 0, T, Tp, nullptr, dT, dTp, nullptr) == TDV_OK);
  CHECK(dTp[0] == Approx(-0.8).epsilon(1e-15));  // -2 * 0.4
}

TEST_CASE("rhs source term: strength cos 2(theta - angle) T inside the bracket",
          "[unit][tension]") {
  // Equilateral triangle of unit tensions, law power: f equal on all three
  // edges, so only the source acts.  Edge 0 along the source axis (angle a)
  // has gain s cos 0 = s, edges 1, 2 at a +- 120 deg have s cos(+-240 deg)
  // = -s/2; the mean is 0, so dT = s (1, -1/2, -1/2).
  tdv_tension_opts o = tdv_tension_opts_default();
  o.law = TDV_LAW_POWER;
  o.source_strength = 0.2;
  o.source_angle = 0.3;
  const double a = o.source_angle, pi = std::acos(-1.0);
  double edge[6];
  for (int i = 0; i < 3; i++) {
    edge[2 * i] = std::cos(a + 2 * pi * i / 3);
    edge[2 * i + 1] = std::sin(a + 2 * pi * i / 3);
  }
  const double T[3] = {1, 1, 1}, Tp[3] = {0, 0, 0};
  double dT[3], dTp[3];
  REQUIRE(tdv_tension_rhs(&o, 0, T, Tp, edge, dT, dTp, nullptr) == TDV_OK);
  CHECK(dT[0] == Approx(0.2).epsilon(1e-14));
  CHECK(dT[1] == Approx(-0.1).epsilon(1e-14));
  CHECK(dT[2] == Approx(-0.1).epsilon(1e-14));
  // e_i enters only through e e^T: reversing and rescaling an edge vector
  // changes nothing.
  double dT2[3];
  edge[0] *= -3.0;
  edge[1] *= -3.0;
  REQUIRE(tdv_tension_rhs(&o, 0, T, Tp, edge, dT2, dTp, nullptr) == TDV_OK);
  for (int i = 0; i < 3; i++) CHECK(dT2[i] == Approx(dT[i]).epsilon(1e-14));
}

TEST_CASE("rhs errors: bad input, missing or zero edges, overflow",
          "[unit][tension]") {
  tdv_tension_opts o = tdv_tension_opts_default();
  tdv_err err{};
  double dT[3] = {7, 7, 7}, dTp[3] = {7, 7, 7};
  const double ok[3] = {1, 1, 1}, zero[3] = {0, 0, 0};
  const double nonpos[3] = {1, 0.0, 1}, nan3[3] = {0, NAN, 0};
  CHECK(tdv_tension_rhs(&o, 0, nonpos, zero, nullptr, dT, dTp, &err) == TDV_EINVAL);
  CHECK(std::string(err.msg).find("T[1]") != std::string::npos);
  CHECK(tdv_tension_rhs(&o, 0, ok, nan3, nullptr, dT, dTp, &err) == TDV_EINVAL);
  CHECK(tdv_tension_rhs(nullptr, 0, ok, zero, nullptr, dT, dTp, &err) == TDV_EINVAL);
  o.source_strength = 1.0;
  CHECK(tdv_tension_rhs(&o, 0, ok, zero, nullptr, dT, dTp, &err) == TDV_EINVAL);
  const double edge[6] = {1, 0, 0, 0, -1, 0};
  CHECK(tdv_tension_rhs(&o, 0, ok, zero, edge, dT, dTp, &err) == TDV_EDEGEN);
  o.source_strength = 0.0;
  const double huge[3] = {1e100, 1, 1};  // 1e100^4 overflows
  CHECK(tdv_tension_rhs(&o, 0, huge, zero, nullptr, dT, dTp, &err) == TDV_ERANGE);
  for (int i = 0; i < 3; i++) CHECK((dT[i] == 7 && dTp[i] == 7));  // untouched
}

TEST_CASE("homeostatic ring = faces touching a boundary vertex", "[unit][tension]") {
  // Lattice 5 x 5: interior vertices i, j in 1..3; a face is active iff its
  // three vertices are interior.
  tdvt::mesh_ptr m = tdvt::build(tdvt::lattice(5, 5, 1.0));
  REQUIRE(m);
  int active = 0;
  for (tdv_idx f = 0; f < m->nf; f++) {
    tdv_idx h = m->face_he[f];
    int interior = 1;
    for (int k = 0; k < 3; k++, h = m->he_next[h]) {
      tdv_idx v = m->he_orig[h];
      int i = v % 5, j = v / 5;
      interior &= i > 0 && i < 4 && j > 0 && j < 4;
    }
    CHECK(tdv_tension_face_homeostatic(m.get(), f) == !interior);
    active += interior;
  }
  // The 3 x 3 interior points span 2 (3-1)(3-1) = 8 triangles.
  CHECK(active == 8);
}

TEST_CASE("Euler step: perimeter of every face conserved over 1000 steps",
          "[unit][tension]") {
  tdvt::mesh_ptr m = tdvt::build(tdvt::lattice(8, 8, 1.0));
  REQUIRE(m);
  fields_ptr f(tdv_fields_alloc(2 * m->ne, nullptr));
  REQUIRE(f);
  for (tdv_idx h = 0; h < f->nhe; h++) {
    f->T[h] = 1.0 + 0.05 * wobble(h);
    f->Tp[h] = 0.1 * (1.0 + wobble(h + 1000));
  }
  tdv_tension_opts o = tdv_tension_opts_default();
  o.dt = 2e-4;  // 1000 steps = 0.2 tau: deviations grow by e^0.5 at most
  o.source_strength = 0.5;
  std::vector<double> P(m->nf);
  double worst = 0;
  for (int s = 0; s < 1000; s++) {
    for (tdv_idx fc = 0; fc < m->nf; fc++) P[fc] = perimeter(m.get(), f.get(), fc);
    REQUIRE(tdv_tension_step(m.get(), f.get(), tdvt::ring_of(m.get()).data(), &o, nullptr) == TDV_OK);
    for (tdv_idx fc = 0; fc < m->nf; fc++)
      worst = std::fmax(worst, std::fabs(perimeter(m.get(), f.get(), fc) - P[fc]) / P[fc]);
  }
  CHECK(worst <= 1e-14);
  // Boundary half-edges (no face) are never written.
  for (tdv_idx h = 0; h < f->nhe; h++)
    if (m->he_face[h] == TDV_NONE) CHECK(f->T[h] == 1.0 + 0.05 * wobble(h));
}

TEST_CASE("Euler step: equal tensions on the equilateral lattice are a fixed point",
          "[unit][tension]") {
  tdvt::mesh_ptr m = tdvt::build(tdvt::lattice(7, 6, 1.0));
  REQUIRE(m);
  fields_ptr f(tdv_fields_alloc(2 * m->ne, nullptr));
  REQUIRE(f);
  // All T equal (exactly 1; the geometric lengths of the lattice differ
  // from 1 by an ulp): every face has equal g, so the increment is exactly 0.
  for (tdv_idx h = 0; h < f->nhe; h++) f->T[h] = 1.0;
  for (tdv_tension_law law : {TDV_LAW_POWER_CUTOFF, TDV_LAW_POWER}) {
    tdv_tension_opts o = tdv_tension_opts_default();
    o.law = law;
    for (int s = 0; s < 10; s++)
      REQUIRE(tdv_tension_step(m.get(), f.get(), tdvt::ring_of(m.get()).data(), &o, nullptr) == TDV_OK);
    for (tdv_idx h = 0; h < f->nhe; h++) {
      CHECK(f->T[h] == 1.0);
      CHECK(f->Tp[h] == 0.0);
    }
  }
}

TEST_CASE("Euler step: one step is T + dt * rhs, face by face", "[unit][tension]") {
  tdvt::mesh_ptr m = tdvt::build(tdvt::lattice(5, 4, 1.0));
  REQUIRE(m);
  fields_ptr f(tdv_fields_alloc(2 * m->ne, nullptr));
  REQUIRE(f);
  for (tdv_idx h = 0; h < f->nhe; h++) {
    f->T[h] = 1.0 + 0.1 * wobble(h);
    f->Tp[h] = 0.05 * wobble(h + 77);
  }
  std::vector<double> T0(f->T, f->T + f->nhe), Tp0(f->Tp, f->Tp + f->nhe);
  tdv_tension_opts o = tdv_tension_opts_default();
  o.source_strength = 0.3;
  o.source_angle = 1.0;
  REQUIRE(tdv_tension_step(m.get(), f.get(), tdvt::ring_of(m.get()).data(), &o, nullptr) == TDV_OK);
  for (tdv_idx fc = 0; fc < m->nf; fc++) {
    tdv_idx h[3] = {m->face_he[fc], 0, 0};
    h[1] = m->he_next[h[0]];
    h[2] = m->he_next[h[1]];
    double T[3], Tp[3], e[6], dT[3], dTp[3];
    for (int i = 0; i < 3; i++) {
      T[i] = T0[h[i]];
      Tp[i] = Tp0[h[i]];
      tdv_idx a = m->he_orig[h[i]], b = tdv_mesh_he_dest(m.get(), h[i]);
      e[2 * i] = m->x[b] - m->x[a];
      e[2 * i + 1] = m->y[b] - m->y[a];
    }
    const int homeo = tdv_tension_face_homeostatic(m.get(), fc);
    REQUIRE(tdv_tension_rhs(&o, homeo, T, Tp, e, dT, dTp, nullptr) == TDV_OK);
    for (int i = 0; i < 3; i++) {
      CHECK(f->T[h[i]] == T[i] + o.dt * dT[i]);
      CHECK(f->Tp[h[i]] == Tp[i] + o.dt * dTp[i]);
      if (homeo) CHECK(f->Tp[h[i]] == Tp[i]);
    }
  }
}

TEST_CASE("Euler step errors leave the fields unchanged", "[unit][tension]") {
  tdvt::mesh_ptr m = tdvt::build(tdvt::lattice(6, 6, 1.0));
  REQUIRE(m);
  fields_ptr f(tdv_fields_alloc(2 * m->ne, nullptr));
  REQUIRE(f);
  tdv_fields_set_geometric(f.get(), m.get());
  tdv_tension_opts o = tdv_tension_opts_default();
  tdv_err err{};
  // Find an active face and shrink one of its tensions: with T = (1, 1,
  // 0.01) the small edge has g ~ 1e-8 against 0.7 for the others, so
  // dT = -(2/3) 0.7 = -0.47 per tau; dt = 0.1 drives it to 0.01 - 0.047 < 0.
  tdv_idx face = 0;
  while (tdv_tension_face_homeostatic(m.get(), face)) face++;
  const tdv_idx hs = m->face_he[face];
  f->T[hs] = 0.01;
  std::vector<double> T0(f->T, f->T + f->nhe), Tp0(f->Tp, f->Tp + f->nhe);
  auto unchanged = [&]() {
    for (tdv_idx h = 0; h < f->nhe; h++)
      if (f->T[h] != T0[h] || f->Tp[h] != Tp0[h]) return false;
    return true;
  };
  o.dt = 0.1;
  CHECK(tdv_tension_step(m.get(), f.get(), tdvt::ring_of(m.get()).data(), &o, &err) == TDV_ERANGE);
  CHECK(std::string(err.msg).find("half-edge " + std::to_string(hs)) != std::string::npos);
  CHECK(unchanged());
  o.dt = 0.0;
  CHECK(tdv_tension_step(m.get(), f.get(), tdvt::ring_of(m.get()).data(), &o, &err) == TDV_EINVAL);
  o = tdv_tension_opts_default();
  f->T[hs] = -1.0;  // an input tension <= 0
  CHECK(tdv_tension_step(m.get(), f.get(), tdvt::ring_of(m.get()).data(), &o, &err) == TDV_EINVAL);
  CHECK(std::string(err.msg).find("half-edge " + std::to_string(hs)) != std::string::npos);
  f->T[hs] = 0.01;
  f->Tp[hs] = 1e308;  // -6 Tp overflows
  CHECK(tdv_tension_step(m.get(), f.get(), tdvt::ring_of(m.get()).data(), &o, &err) == TDV_ERANGE);
  f->Tp[hs] = 0.0;
  CHECK(unchanged());
  fields_ptr small(tdv_fields_alloc(4, nullptr));
  CHECK(tdv_tension_step(m.get(), small.get(), tdvt::ring_of(m.get()).data(), &o, &err) == TDV_EINVAL);
  CHECK(tdv_tension_step(nullptr, f.get(), nullptr, &o, &err) == TDV_EINVAL);
  // A source needs edge directions: two coincident vertices of an active
  // face give TDV_EDEGEN.
  o.source_strength = 1.0;
  const tdv_idx a = m->he_orig[hs], b = tdv_mesh_he_dest(m.get(), hs);
  m->x[b] = m->x[a];
  m->y[b] = m->y[a];
  CHECK(tdv_tension_step(m.get(), f.get(), tdvt::ring_of(m.get()).data(), &o, &err) == TDV_EDEGEN);
  CHECK(unchanged());
}
