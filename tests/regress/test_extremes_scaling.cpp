// test_extremes_scaling.cpp -- geometric decisions under scaling by 2^k up
// to the ends of the double range: the stage loop that these tests use is
// tdv_sim's step, every decision and construction of a state scales, the
// plain-double predicates break where their products under- or overflow,
// and every hand-built kite keeps its T1 decision at 2^-1068 and 2^1018.
#include "extremes_support.h"

using namespace tdvx;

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
    rng_ptr rng(gsl_rng_alloc(gsl_rng_mt19937));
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
  rng_ptr rng(gsl_rng_alloc(gsl_rng_mt19937));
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
  std::string dir = tdvt::scratch_dir("kite_cli");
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
