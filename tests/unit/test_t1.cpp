// test_t1.cpp -- the T1 module: in-circle sign of a kite, the flip decision
// (threshold 0 and 0.06), the tension handover and its application, and the
// T1 stage (order, refractory edges, refusals, the flip cap).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "mesh_fixtures.h"

extern "C" {
#include "tdv/tdv_t1.h"
}

namespace {

using tdvt::mesh_ptr;

using tdvt::fields_ptr;

fields_ptr geometric_fields(const tdv_mesh *m) {
  fields_ptr f(tdv_fields_alloc(2 * m->ne, nullptr));
  REQUIRE(f);
  tdv_fields_set_geometric(f.get(), m);
  return f;
}

// Byte equality of two meshes of the same counts.
using tdvt::same_mesh;

std::vector<double> values(const tdv_fields *f) {
  std::vector<double> v(f->T, f->T + f->nhe);
  v.insert(v.end(), f->Tp, f->Tp + f->nhe);
  return v;
}

// The rhombus a = (0,0), b = (2,0), c = (1,u), d = (1,-u); edge 0 = ab.
// Its signed interface length: the apex angle at c is 2 theta with
// tan theta = 1/u, so cot(alpha) = cot(2 theta) = (u^2 - 1) / (2u), and
// l = (|ab|/2)(cot alpha + cot alpha') = (u^2 - 1) / u.  u < 1: l < 0,
// alpha + alpha' > pi, the kite flips; u = 1: the square, co-circular.
tdvt::tri_list rhombus(double u) {
  const double a[2] = {0.0, 0.0}, b[2] = {2.0, 0.0}, c[2] = {1.0, u},
               d[2] = {1.0, -u};
  return tdvt::kite(a, b, c, d);
}

// Two rhombi ab (u1) and a'b' (u2) side by side, joined through apices
// (3, 2) and (3, -2); their shared edges 0-1 and 4-5 are the only interior
// edges with l < 0 (the others have l > 0.9).
//
//        2              8              6
//       / \ .       .  / \ .       .  / \ .
//      0---1----------4---5
//       \ / .       .  \ / .       .  \ /
//        3              9              7
tdvt::tri_list two_rhombi(double u1, double u2) {
  tdvt::tri_list t;
  t.xy = {0, 0, 2, 0, 1, u1, 1, -u1, 4, 0, 6, 0, 5, u2, 5, -u2, 3, 2, 3, -2};
  t.tri = {0, 1, 2, 1, 0, 3, 4, 5, 6, 5, 4, 7, 1, 4, 8,
           1, 8, 2, 4, 6, 8, 1, 3, 9, 1, 9, 4, 4, 9, 7};
  return t;
}

// Edge id joining u and v (canonical ids).
tdv_idx edge_of(const tdv_mesh *m, tdv_idx u, tdv_idx v) {
  for (tdv_idx e = 0; e < m->ne; e++) {
    tdv_idx p = m->he_orig[2 * e], q = m->he_orig[2 * e + 1];
    if ((p == u && q == v) || (p == v && q == u)) return e;
  }
  return TDV_NONE;
}

// A triangle with one interior vertex 3 of valence 3: every interior edge's
// kite has apices already joined by an edge, so every flip is refused.
tdvt::tri_list triangle_with_centre() {
  tdvt::tri_list t;
  t.xy = {0, 0, 4, 0, 2, 3, 2, 1};
  t.tri = {0, 1, 3, 1, 2, 3, 2, 0, 3};
  return t;
}

// A rhombus so large that b - a = 3e308 overflows: |ab| and with it l are
// infinite, while the exact in-circle sign (+1, u = 0.93) is still defined.
tdvt::tri_list huge_rhombus() {
  const double a[2] = {-1.5e308, 0}, b[2] = {1.5e308, 0}, c[2] = {0, 1.4e308},
               d[2] = {0, -1.4e308};
  return tdvt::kite(a, b, c, d);
}

// A kite with a reflex corner at a (orient2d(d, c, a) < 0): faces are
// counter-clockwise but the flip is refused.
tdvt::tri_list reflex_kite() {
  const double a[2] = {0, 0}, b[2] = {4, 0}, c[2] = {0.5, 1}, d[2] = {-2, -0.5};
  return tdvt::kite(a, b, c, d);
}

tdv_t1_opts opts(double threshold, int refractory = 0, tdv_idx cap = 0) {
  tdv_t1_opts o = tdv_t1_opts_default();
  o.threshold = threshold;
  o.refractory = refractory;
  o.max_flips = cap;
  return o;
}

} // namespace

TEST_CASE("t1 options default to the exact criterion", "[unit][t1]") {
  tdv_t1_opts o = tdv_t1_opts_default();
  CHECK(o.threshold == 0.0);
  CHECK(o.refractory == 0);
  CHECK(o.max_flips == 0);
}

TEST_CASE("t1 in-circle sign of a kite and its argument checks", "[unit][t1]") {
  tdv_geom geo = tdvt::exact_geom();
  int sign = 7;
  // u < 1: d = (1, -u) inside the circle through (0,0), (2,0), (1,u),
  // whose lowest point is (1, -1/u) < -u; u = 1: on it; u > 1: outside.
  const double us[3] = {0.99, 1.0, 1.01};
  const int want[3] = {1, 0, -1};
  for (int i = 0; i < 3; i++) {
    mesh_ptr m = tdvt::build(rhombus(us[i]));
    REQUIRE(m);
    REQUIRE(tdv_t1_incircle(m.get(), 0, &geo, &sign, nullptr) == TDV_OK);
    CHECK(sign == want[i]);
  }
  mesh_ptr m = tdvt::build(rhombus(0.99));
  tdv_err err{};
  CHECK(tdv_t1_incircle(m.get(), 1, &geo, &sign, &err) == TDV_EINVAL);
  CHECK(std::string(err.msg).find("boundary") != std::string::npos);
  CHECK(tdv_t1_incircle(m.get(), m->ne, &geo, &sign, &err) == TDV_EINVAL);
  CHECK(tdv_t1_incircle(m.get(), -1, &geo, &sign, &err) == TDV_EINVAL);
  CHECK(tdv_t1_incircle(m.get(), 0, nullptr, &sign, &err) == TDV_EINVAL);
  CHECK(tdv_t1_incircle(m.get(), 0, &geo, nullptr, &err) == TDV_EINVAL);
}

TEST_CASE("t1 handover closed form on point-symmetric kites", "[unit][t1]") {
  tdv_geom geo = tdvt::exact_geom();
  SECTION("two 3-4-5 triangles at the threshold") {
    // a = (0,0), b = (3,4), c = (0,4), d = (3,0): the rectangle [0,3]x[0,4]
    // with ab as diagonal, two copies of the right triangle (T1, T2, T3) =
    // (5, 3, 4).  Geometric fields: Ta = T everywhere.  Outer mean
    // (3 + 4 + 3 + 4)/4 = (T2 + T3)/2, so Ta(new) = T2 + T3 - T1 = 2, and
    // T(new) = |cd| = 5 = T1 (rectangle), Tp(new) = 2 T1 - T2 - T3 = 3.
    // Integers and hypot(3, 4) = 5 are exact: equality.
    const double a[2] = {0, 0}, b[2] = {3, 4}, c[2] = {0, 4}, d[2] = {3, 0};
    mesh_ptr m = tdvt::build(tdvt::kite(a, b, c, d));
    REQUIRE(m);
    fields_ptr f = geometric_fields(m.get());
    tdv_handover h;
    REQUIRE(tdv_t1_handover(m.get(), f.get(), 0, &h, nullptr) == TDV_OK);
    CHECK(h.T_total == 5.0);
    CHECK(h.T_active == 2.0);
    CHECK(h.T_passive == 3.0);
    int sign;
    REQUIRE(tdv_t1_incircle(m.get(), 0, &geo, &sign, nullptr) == TDV_OK);
    CHECK(sign == 0); // axis-aligned rectangle: exactly co-circular
  }
  SECTION("a point-symmetric kite off the threshold") {
    // a = (0,0), b = (4,0), c = (1,1), d = a + b - c = (3,-1): T1 = |ab| =
    // 4, T2 = |bc| = sqrt 10, T3 = |ca| = sqrt 2 and the same on the other
    // side, so Ta(new) = sqrt 10 + sqrt 2 - 4; T(new) = |cd| = |(-2, 2)| =
    // 2 sqrt 2; Tp = 2 sqrt 2 - Ta = sqrt 2 - sqrt 10 + 4.
    const double a[2] = {0, 0}, b[2] = {4, 0}, c[2] = {1, 1}, d[2] = {3, -1};
    mesh_ptr m = tdvt::build(tdvt::kite(a, b, c, d));
    fields_ptr f = geometric_fields(m.get());
    tdv_handover h;
    REQUIRE(tdv_t1_handover(m.get(), f.get(), 0, &h, nullptr) == TDV_OK);
    CHECK(h.T_total == Approx(2.0 * std::sqrt(2.0)).epsilon(1e-15));
    CHECK(h.T_active == Approx(std::sqrt(10.0) + std::sqrt(2.0) - 4.0).epsilon(1e-14));
    CHECK(h.T_passive == Approx(std::sqrt(2.0) - std::sqrt(10.0) + 4.0).epsilon(1e-14));
    CHECK(h.T_passive == h.T_total - h.T_active);
  }
}

TEST_CASE("t1 handover reads the outer half-edges inside the kite",
          "[unit][t1]") {
  const double a[2] = {0, 0}, b[2] = {4, 0}, c[2] = {1, 1}, d[2] = {3, -1};
  mesh_ptr m = tdvt::build(tdvt::kite(a, b, c, d));
  fields_ptr f(tdv_fields_alloc(2 * m->ne, nullptr));
  // Outer half-edges inside the kite get Ta = 1, 2, 3, 4 (mean 2.5); their
  // twins outside the kite (faceless) get 100, which must not matter.  ab:
  // T = 6, Tp = 1 on 2e and T = 4, Tp = 0 on 2e+1: Ta(old) = (5 + 4)/2 =
  // 4.5.  Ta(new) = 2 * 2.5 - 4.5 = 0.5; T(new) = 2 sqrt 2; Tp = T - 0.5.
  const tdv_idx inside[4] = {m->he_next[0], m->he_prev[0], m->he_next[1],
                             m->he_prev[1]};
  for (tdv_idx h = 0; h < f->nhe; h++) f->T[h] = 100.0, f->Tp[h] = 0.0;
  for (int i = 0; i < 4; i++) {
    f->T[inside[i]] = 2.0 * (i + 1);
    f->Tp[inside[i]] = i + 1.0; // Ta = T - Tp = i + 1
  }
  f->T[0] = 6.0, f->Tp[0] = 1.0;
  f->T[1] = 4.0, f->Tp[1] = 0.0;
  tdv_handover h;
  REQUIRE(tdv_t1_handover(m.get(), f.get(), 0, &h, nullptr) == TDV_OK);
  CHECK(h.T_active == 0.5);
  CHECK(h.T_total == 2.0 * std::sqrt(2.0));
  CHECK(h.T_passive == h.T_total - 0.5);

  SECTION("tdv_t1_apply writes it on both twins, outer values unchanged") {
    tdv_geom geo = tdvt::exact_geom();
    std::vector<double> before = values(f.get());
    REQUIRE(tdv_t1_apply(m.get(), f.get(), 0, &geo, nullptr) == TDV_OK);
    CHECK(m->he_orig[0] == 3); // 2e now runs d -> c
    CHECK(m->he_orig[1] == 2);
    for (tdv_idx he = 0; he < 2; he++) {
      CHECK(f->T[he] == h.T_total);
      CHECK(f->Tp[he] == h.T_passive);
    }
    for (tdv_idx he = 2; he < f->nhe; he++) {
      CHECK(f->T[he] == before[(size_t)he]);
      CHECK(f->Tp[he] == before[(size_t)(f->nhe + he)]);
    }
    CHECK(tdv_mesh_check(m.get(), &geo, nullptr) == TDV_OK);
  }
}

TEST_CASE("t1 refused or failed flips leave mesh and fields unchanged",
          "[unit][t1]") {
  tdv_geom geo = tdvt::exact_geom();
  auto unchanged_after = [&](const tdvt::tri_list &t, tdv_idx e, tdv_status want,
                             void (*spoil)(tdv_fields *)) {
    mesh_ptr m = tdvt::build(t);
    REQUIRE(m);
    fields_ptr f = geometric_fields(m.get());
    if (spoil) spoil(f.get());
    mesh_ptr copy(tdv_mesh_clone(m.get(), nullptr));
    std::vector<double> before = values(f.get());
    tdv_err err{};
    CHECK(tdv_t1_apply(m.get(), f.get(), e, &geo, &err) == want);
    CHECK(err.code == want);
    CHECK(same_mesh(m.get(), copy.get()));
    CHECK(values(f.get()) == before);
  };
  SECTION("apices already joined: TDV_ETOPO") {
    unchanged_after(triangle_with_centre(), 2 /* edge 0-3 */, TDV_ETOPO, nullptr);
  }
  SECTION("reflex kite: TDV_EDEGEN") {
    unchanged_after(reflex_kite(), 0, TDV_EDEGEN, nullptr);
  }
  SECTION("boundary edge: TDV_EINVAL") {
    unchanged_after(rhombus(0.9), 1, TDV_EINVAL, nullptr);
  }
  SECTION("a non-finite handover: TDV_ERANGE") {
    unchanged_after(rhombus(0.9), 0, TDV_ERANGE,
                    [](tdv_fields *f) { f->T[3] = INFINITY; });
  }
  SECTION("fields of another mesh: TDV_EINVAL") {
    mesh_ptr m = tdvt::build(rhombus(0.9));
    fields_ptr f(tdv_fields_alloc(2, nullptr));
    tdv_handover h;
    CHECK(tdv_t1_handover(m.get(), f.get(), 0, &h, nullptr) == TDV_EINVAL);
    CHECK(tdv_t1_apply(m.get(), f.get(), 0, &geo, nullptr) == TDV_EINVAL);
    CHECK(tdv_t1_handover(m.get(), nullptr, 0, &h, nullptr) == TDV_EINVAL);
  }
}

TEST_CASE("t1 decide: exact criterion versus threshold 0.06", "[unit][t1]") {
  tdv_geom geo = tdvt::exact_geom();
  // l = (u^2 - 1)/u (see rhombus): u = 0.99: l = -0.0201..; u = 1: 0;
  // u = 1.01: l = 0.0201/1.01 = 0.0199 (in (0, 0.06]); u = 1.1: l =
  // 0.21/1.1 = 0.19.  Threshold 0 flips only the strict violation u < 1;
  // 0.06 also flips the co-circular square and the legal u = 1.01.
  const double us[4] = {0.99, 1.0, 1.01, 1.1};
  const int exact[4] = {1, 0, 0, 0}, at006[4] = {1, 1, 1, 0};
  for (int i = 0; i < 4; i++) {
    mesh_ptr m = tdvt::build(rhombus(us[i]));
    int flips = -1;
    REQUIRE(tdv_t1_decide(m.get(), 0, &geo, 0.0, &flips, nullptr) == TDV_OK);
    CHECK(flips == exact[i]);
    REQUIRE(tdv_t1_decide(m.get(), 0, &geo, 0.06, &flips, nullptr) == TDV_OK);
    CHECK(flips == at006[i]);
  }
  mesh_ptr m = tdvt::build(rhombus(0.99));
  int flips;
  tdv_err err{};
  CHECK(tdv_t1_decide(m.get(), 0, &geo, -0.1, &flips, &err) == TDV_EINVAL);
  CHECK(tdv_t1_decide(m.get(), 0, &geo, NAN, &flips, &err) == TDV_EINVAL);
  CHECK(tdv_t1_decide(m.get(), 0, &geo, INFINITY, &flips, &err) == TDV_EINVAL);
  CHECK(tdv_t1_decide(m.get(), 2, &geo, 0.0, &flips, &err) == TDV_EINVAL);
  CHECK(tdv_t1_decide(m.get(), 0, &geo, 0.0, nullptr, &err) == TDV_EINVAL);
  SECTION("a length that overflows is TDV_ERANGE") {
    mesh_ptr big = tdvt::build(huge_rhombus());
    CHECK(tdv_t1_decide(big.get(), 0, &geo, 0.0, &flips, &err) == TDV_ERANGE);
    CHECK(std::string(err.msg).find("edge 0") != std::string::npos);
    CHECK(tdv_t1_decide(big.get(), 0, &geo, 0.06, &flips, &err) == TDV_ERANGE);
  }
}

TEST_CASE("t1 stage: refractory edges wait", "[unit][t1]") {
  tdv_geom geo = tdvt::exact_geom();
  const int64_t step = 40;
  struct trial {
    int64_t step, last;
    int refractory;
    tdv_idx flips;
  };
  // step - last <= refractory holds the edge back.
  const trial trials[] = {
      {step, step - 1, 1, 0},         // flipped last step, refractory 1
      {step, step - 2, 1, 1},         // two steps ago
      {step, step - 1, 0, 1},         // refractory 0: next step is free
      {step, INT64_MIN, 20, 1},       // never flipped
      {INT64_MAX, -5, INT32_MAX, 1},  // the difference overflows int64
  };
  for (const trial &t : trials) {
    mesh_ptr m = tdvt::build(rhombus(0.99));
    fields_ptr f = geometric_fields(m.get());
    std::vector<int64_t> last((size_t)m->ne, INT64_MIN);
    last[0] = t.last;
    tdv_t1_opts o = opts(0.0, t.refractory);
    tdv_t1_report rep{-1, -1};
    REQUIRE(tdv_t1_stage(m.get(), f.get(), &geo, &o, t.step, last.data(),
                         nullptr, 0, NULL, &rep, nullptr) == TDV_OK);
    CHECK(rep.flips == t.flips);
    CHECK(rep.refused == 0);
    CHECK(last[0] == (t.flips ? t.step : t.last));
  }
}

TEST_CASE("t1 stage: most negative length first, ties to the lower id",
          "[unit][t1]") {
  tdv_geom geo = tdvt::exact_geom();
  SECTION("the higher id is more negative and goes first") {
    // l(0-1) = (0.95^2 - 1)/0.95 = -0.1026, l(4-5) = (0.81 - 1)/0.9 = -0.2111.
    mesh_ptr m = tdvt::build(two_rhombi(0.95, 0.9));
    REQUIRE(m);
    fields_ptr f = geometric_fields(m.get());
    tdv_idx e01 = edge_of(m.get(), 0, 1), e45 = edge_of(m.get(), 4, 5);
    REQUIRE(e01 < e45);
    tdv_idx flipped[4] = {-1, -1, -1, -1};
    tdv_t1_opts o = opts(0.0);
    tdv_t1_report rep;
    REQUIRE(tdv_t1_stage(m.get(), f.get(), &geo, &o, 0, nullptr, flipped, 4, NULL,
                         &rep, nullptr) == TDV_OK);
    CHECK(rep.flips == 2);
    CHECK(flipped[0] == e45);
    CHECK(flipped[1] == e01);
    CHECK(flipped[2] == -1);
    CHECK(tdv_mesh_check(m.get(), &geo, nullptr) == TDV_OK);
    // Both new edges cd carry the handover; geometric fields, rhombus u:
    // Ta = 2 sqrt(1 + u^2) - 2, T = 2u.
    CHECK(f->T[2 * e45] == Approx(1.8).epsilon(1e-15));
    CHECK(f->T[2 * e45] - f->Tp[2 * e45] ==
          Approx(2.0 * std::sqrt(1.81) - 2.0).epsilon(1e-14));
  }
  SECTION("equal lengths: the lower id first, and a short buffer") {
    // Congruent kites translated by 4 (exact): bitwise equal lengths.
    mesh_ptr m = tdvt::build(two_rhombi(0.9, 0.9));
    tdv_idx flipped[1] = {-1};
    tdv_t1_opts o = opts(0.0);
    tdv_t1_report rep;
    REQUIRE(tdv_t1_stage(m.get(), nullptr, &geo, &o, 0, nullptr, flipped, 1, NULL,
                         &rep, nullptr) == TDV_OK);
    CHECK(rep.flips == 2);
    CHECK(flipped[0] == edge_of(m.get(), 2, 3)); // was 0-1, now c-d
  }
}

TEST_CASE("t1 stage: refused candidates are skipped and counted", "[unit][t1]") {
  tdv_geom geo = tdvt::exact_geom();
  // Threshold 20 makes every interior edge a candidate: the reflex kite's
  // l = 2 (cot c + cot d) = 2 (-0.75/4 + 12.25/2) = 11.875 is the largest.
  struct trial {
    tdvt::tri_list t;
    tdv_idx refused;
  };
  const trial trials[] = {{triangle_with_centre(), 3}, {reflex_kite(), 1}};
  for (const trial &t : trials) {
    mesh_ptr m = tdvt::build(t.t);
    fields_ptr f = geometric_fields(m.get());
    mesh_ptr copy(tdv_mesh_clone(m.get(), nullptr));
    std::vector<double> before = values(f.get());
    tdv_t1_opts o = opts(20.0);
    tdv_t1_report rep;
    REQUIRE(tdv_t1_stage(m.get(), f.get(), &geo, &o, 0, nullptr, nullptr, 0, NULL,
                         &rep, nullptr) == TDV_OK);
    CHECK(rep.flips == 0);
    CHECK(rep.refused == t.refused);
    CHECK(same_mesh(m.get(), copy.get()));
    CHECK(values(f.get()) == before);
  }
}

TEST_CASE("t1 stage: a flip cycle hits the cap with TDV_ENOCONV", "[unit][t1]") {
  tdv_geom geo = tdvt::exact_geom();
  // u = 1.01: l(ab) = 0.0199 <= 0.06 flips ab; the new edge cd is the long
  // diagonal of the same rhombus, l(cd) = (1 - u^2)/1 = -0.0201 <= 0.06, and
  // it flips back: without a flip history nothing stops the cycle.
  mesh_ptr m = tdvt::build(rhombus(1.01));
  fields_ptr f = geometric_fields(m.get());
  tdv_t1_opts o = opts(0.06, 0, 5);
  tdv_t1_report rep;
  tdv_idx flipped[8];
  tdv_err err{};
  CHECK(tdv_t1_stage(m.get(), f.get(), &geo, &o, 0, nullptr, flipped, 8, NULL, &rep,
                     &err) == TDV_ENOCONV);
  CHECK(rep.flips == 5);
  for (int i = 0; i < 5; i++) CHECK(flipped[i] == 0);
  std::string msg(err.msg);
  CHECK(msg.find("flip cycle") != std::string::npos);
  CHECK(msg.find("flipped: 0 0 0 0 0") != std::string::npos);
  CHECK(tdv_mesh_check(m.get(), &geo, nullptr) == TDV_OK);

  SECTION("with the flip history the edge waits for the next step") {
    mesh_ptr m2 = tdvt::build(rhombus(1.01));
    std::vector<int64_t> last((size_t)m2->ne, INT64_MIN);
    tdv_t1_opts o2 = opts(0.06, 0, 5);
    REQUIRE(tdv_t1_stage(m2.get(), nullptr, &geo, &o2, 3, last.data(), nullptr,
                         0, NULL, &rep, nullptr) == TDV_OK);
    CHECK(rep.flips == 1);
    CHECK(last[0] == 3);
  }
  SECTION("the exact criterion does not flip this legal kite") {
    mesh_ptr m3 = tdvt::build(rhombus(1.01));
    tdv_t1_opts o3 = opts(0.0, 0, 5);
    REQUIRE(tdv_t1_stage(m3.get(), nullptr, &geo, &o3, 0, nullptr, nullptr, 0, NULL,
                         &rep, nullptr) == TDV_OK);
    CHECK(rep.flips == 0);
  }
}

TEST_CASE("t1 stage: argument checks", "[unit][t1]") {
  tdv_geom geo = tdvt::exact_geom();
  mesh_ptr m = tdvt::build(rhombus(0.9));
  fields_ptr small(tdv_fields_alloc(2, nullptr));
  tdv_idx buf[1];
  auto status = [&](tdv_t1_opts o, tdv_fields *f, tdv_idx *fl, tdv_idx cap) {
    return tdv_t1_stage(m.get(), f, &geo, &o, 0, nullptr, fl, cap, NULL, nullptr,
                        nullptr);
  };
  CHECK(status(opts(-1.0), nullptr, nullptr, 0) == TDV_EINVAL);
  CHECK(status(opts(0.0, -1), nullptr, nullptr, 0) == TDV_EINVAL);
  CHECK(status(opts(0.0, 0, -1), nullptr, nullptr, 0) == TDV_EINVAL);
  CHECK(status(opts(0.0, 3), nullptr, nullptr, 0) == TDV_EINVAL); // no history
  CHECK(status(opts(0.0), small.get(), nullptr, 0) == TDV_EINVAL);
  CHECK(status(opts(0.0), nullptr, nullptr, 1) == TDV_EINVAL);
  CHECK(status(opts(0.0), nullptr, buf, -1) == TDV_EINVAL);
  tdv_t1_opts o = opts(0.0);
  CHECK(tdv_t1_stage(m.get(), nullptr, nullptr, &o, 0, nullptr, nullptr, 0, NULL,
                     nullptr, nullptr) == TDV_EINVAL);
  CHECK(tdv_t1_stage(m.get(), nullptr, &geo, nullptr, 0, nullptr, nullptr, 0, NULL,
                     nullptr, nullptr) == TDV_EINVAL);
  SECTION("a non-finite handover stops the stage, mesh unchanged") {
    fields_ptr f = geometric_fields(m.get());
    f->T[3] = INFINITY;
    mesh_ptr copy(tdv_mesh_clone(m.get(), nullptr));
    tdv_err err{};
    CHECK(tdv_t1_stage(m.get(), f.get(), &geo, &o, 0, nullptr, nullptr, 0, NULL,
                       nullptr, &err) == TDV_ERANGE);
    CHECK(std::string(err.msg).find("handover of edge 0") != std::string::npos);
    CHECK(same_mesh(m.get(), copy.get()));
  }
  SECTION("a non-finite length in the scan stops the stage: TDV_ERANGE") {
    mesh_ptr big = tdvt::build(huge_rhombus());
    tdv_err err{};
    CHECK(tdv_t1_stage(big.get(), nullptr, &geo, &o, 0, nullptr, nullptr, 0, NULL,
                       nullptr, &err) == TDV_ERANGE);
  }
}

TEST_CASE("a kite with a flat face is refused by the criterion, not judged", "[unit][t1]") {
  // c lies on the segment ab: triangle (a, b, c) has no circumcircle, so
  // neither the in-circle sign nor the interface length means anything.
  const double a[2] = {0, 0}, b[2] = {2, 0}, c[2] = {1, 0}, d[2] = {1, -1};
  tdvt::mesh_ptr m = tdvt::build(tdvt::kite(a, b, c, d));
  REQUIRE(m);
  tdv_geom geo = tdvt::exact_geom();
  for (double threshold : {0.0, 0.06}) {
    int flips = -1;
    tdv_err err{};
    CHECK(tdv_t1_decide(m.get(), 0, &geo, threshold, &flips, &err) == TDV_EDEGEN);
    CHECK(std::string(err.msg).find("edge 0") != std::string::npos);
    CHECK(flips == -1);
  }
}

TEST_CASE("the stage's workspace: reused across stages, refused for another mesh", "[unit][t1]") {
  // Two stages through one workspace flip exactly what two stages with a
  // fresh allocation each flip (the rhombus just past the threshold flips
  // once, then is Delaunay); a workspace sized for another mesh is refused.
  const double a[2] = {0, 0}, b[2] = {2, 0}, c[2] = {1, 0.9}, d[2] = {1, -0.9};
  tdv_geom geo = tdvt::exact_geom();
  tdv_t1_opts opt = tdv_t1_opts_default();
  tdv_err err{};
  tdvt::mesh_ptr m1 = tdvt::build(tdvt::kite(a, b, c, d)), m2 = tdvt::build(tdvt::kite(a, b, c, d));
  tdv_t1_ws *ws = tdv_t1_ws_alloc(m1->ne, &err);
  REQUIRE(ws);
  for (int stage = 0; stage < 2; stage++) {
    tdv_t1_report r1{}, r2{};
    REQUIRE(tdv_t1_stage(m1.get(), nullptr, &geo, &opt, stage, nullptr, nullptr, 0, ws, &r1, &err) == TDV_OK);
    REQUIRE(tdv_t1_stage(m2.get(), nullptr, &geo, &opt, stage, nullptr, nullptr, 0, nullptr, &r2, &err) == TDV_OK);
    CHECK(r1.flips == (stage == 0 ? 1 : 0));
    CHECK(r1.flips == r2.flips);
    CHECK(same_mesh(m1.get(), m2.get()));
  }
  tdv_t1_ws *small = tdv_t1_ws_alloc(m1->ne - 1, &err);
  REQUIRE(small);
  CHECK(tdv_t1_stage(m1.get(), nullptr, &geo, &opt, 3, nullptr, nullptr, 0, small, nullptr, &err) == TDV_EINVAL);
  CHECK(std::string(err.msg).find("workspace") != std::string::npos);
  CHECK(tdv_t1_ws_alloc(0, &err) == nullptr);
  tdv_t1_ws_free(small);
  tdv_t1_ws_free(ws);
  tdv_t1_ws_free(nullptr);
}
