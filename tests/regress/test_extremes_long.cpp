// test_extremes_long.cpp -- a long run of a small patch: 10^5 steps keep
// every triangle's perimeter across the feedback step, nothing turns
// non-finite.  The -O0 / -O2 identity of series.csv is the ctest test of
// o0_o2.cmake next to this file.
#include "extremes_support.h"

using namespace tdvx;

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
  // on the way.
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
  // Under AddressSanitizer (a Debug build) 2 10^4 steps:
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
