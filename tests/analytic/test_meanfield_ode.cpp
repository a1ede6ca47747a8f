// test_meanfield_ode.cpp -- the order-parameter ODEs (meanfield_ode.c):
// the total strain of eq:total-CE, its invariant along the trajectory, the
// decay law of eq:N_dot, the weak-source steady state of eq:n_dot_biased,
// the equivalences between the source options, and strain-rate feedback.
#include "meanfield_testing.h"

using mft::kLn3;
using mft::kPi;

namespace {

tdv_meanfield_steady steady(const tdv_meanfield_scene &s) {
  tdv_err err = {};
  tdv_meanfield_rate *r = tdv_meanfield_rate_alloc(s.q0, s.threshold, s.flux, &err);
  REQUIRE(r != nullptr);
  tdv_meanfield_steady st;
  REQUIRE(tdv_meanfield_rate_steady(r, &st, &err) == TDV_OK);
  tdv_meanfield_rate_free(r);
  return st;
}

// H of either kite variant, independently of the library.
double H_of(int kite, double N) {
  return kite == TDV_MF_KITE_EXACT ? mft::H_series(N) : 1.5 - 0.25 * N;
}

}  // namespace

TEST_CASE("meanfield: ODE final aspect ratio equals eq:total-CE to 1e-6", "[analytic]") {
  // dNbar = -k gamma Nbar dt (eq:N_dot) and dL = gamma (ln3/2) h Nbar dt (eq:U_dot)
  // give dL = -(ln 3 / (2k)) h dN along a fixed axis, so
  //   L(t) + (ln 3 / (2k)) N(t) H(N(t)) = (ln 3 / (2k)) N0 H(N0)   at every t,
  // and the aspect ratio exp(2 L) tends to exp((ln 3 / k) N0 H(N0)), which for
  // k = 2 sigma^2 is eq:total-CE.  After 12 tau, N ~ 1e-13 N0.
  for (int kite : {TDV_MF_KITE_FIT, TDV_MF_KITE_EXACT})
    for (int decay : {TDV_MF_DECAY_DIFFUSION, TDV_MF_DECAY_JUMP})
      for (double N0 : {0.3, 0.8}) {
        tdv_meanfield_scene s = mft::scene();
        s.kite_factor = kite;
        s.n_decay = decay;
        s.N_init = N0;
        s.N_angle = 0.4;
        s.duration = 12.0;
        s.output_dt = 0.05;
        const double s2 = s.sigma_phi * s.sigma_phi;
        const double k = decay == TDV_MF_DECAY_JUMP ? 1.0 - std::exp(-2.0 * s2) : 2.0 * s2;
        const auto rows = mft::solve(s);
        INFO("kite " << kite << " decay " << decay << " N0 " << N0);
        CHECK(rows.back().aspect_ratio ==
              Approx(std::exp(kLn3 / k * N0 * H_of(kite, N0))).epsilon(1e-6));
        for (const auto &r : rows) {
          CHECK(r.strain + kLn3 / (2.0 * k) * r.N * H_of(kite, r.N) ==
                Approx(kLn3 / (2.0 * k) * N0 * H_of(kite, N0)).epsilon(1e-9));
          if (r.N > 1e-6) CHECK(r.theta == Approx(0.4).epsilon(1e-9));
          if (r.strain > 1e-6) CHECK(r.strain_angle == Approx(0.4).epsilon(1e-9));
        }
      }
}

TEST_CASE("meanfield: ODE relaxes to the closure's fixed point and N decays at k gamma",
          "[analytic]") {
  for (int th : {TDV_MF_THRESHOLD_FIT, TDV_MF_THRESHOLD_EXACT})
    for (int flux : {TDV_MF_FLUX_CONSERVING, TDV_MF_FLUX_PAPER}) {
      tdv_meanfield_scene s = mft::scene();
      s.threshold = th;
      s.flux = flux;
      s.q_init = 0.33;
      s.duration = 8.0;
      s.output_dt = 0.0025;
      const auto rows = mft::solve(s);
      const tdv_meanfield_steady st = steady(s);
      INFO("threshold " << th << " flux " << flux);
      CHECK(rows.front().q == Approx(0.33).epsilon(1e-12));
      CHECK(rows.back().q == Approx(st.fixed.qbar).epsilon(1e-10));
      CHECK(rows.back().gamma == Approx(st.fixed.gamma * s.c_q / s.tau).epsilon(1e-9));
      // rows report the closure at their lambda (the Chebyshev surrogate used
      // inside the integration is accurate to 1e-12 in max-norm)
      tdv_err err = {};
      tdv_meanfield_rate *r = tdv_meanfield_rate_alloc(s.q0, th, flux, &err);
      for (size_t i = 0; i < rows.size(); i += 97) {
        tdv_meanfield_maxent me;
        REQUIRE(tdv_meanfield_rate_at_lambda(r, rows[i].lambda, &me, &err) == TDV_OK);
        CHECK(rows[i].q == Approx(me.qbar).epsilon(1e-12));
        CHECK(rows[i].gamma == Approx(me.gamma * s.c_q).epsilon(1e-10));
      }
      tdv_meanfield_rate_free(r);
      // eq:N_dot: ln N(t) = ln N0 - 2 sigma^2 int_0^t gamma; the integral by
      // composite Simpson over the rows (error ~ dt^4 t max|gamma''''| / 180)
      const double k = 2.0 * s.sigma_phi * s.sigma_phi, dt = s.output_dt;
      double integral = 0.0;
      for (size_t m = 2; m < rows.size() && m <= 2400; m += 2) {
        integral += dt / 3.0 * (rows[m - 2].gamma + 4.0 * rows[m - 1].gamma + rows[m].gamma);
        if (m % 400 == 0)
          CHECK(std::log(rows[m].N / rows[0].N) == Approx(-k * integral).epsilon(1e-7));
      }
    }
}

TEST_CASE("meanfield: weak-source steady state equals N_S / (4 sigma^2 q* tau gamma*)",
          "[analytic]") {
  // eq:n_dot_biased at steady state: 2 sigma^2 gamma N = N_S (1 - N^4) / (2 qbar tau),
  // with qbar, gamma at the fixed point of eq:q_dot (the source does not
  // enter eq:q_dot); to leading order N* = N_S / (4 sigma^2 qbar* tau gamma*)
  // (sec:ext-fields), relative error O(N*^4) ~ 1e-20 for N_S = 1e-3.
  tdv_meanfield_scene s = mft::scene();
  s.has_source = 1;
  s.source_strength = 1e-3;
  s.source_angle = 1.1;
  s.N_init = 0.0;
  s.duration = 15.0;
  s.output_dt = 0.1;
  const tdv_meanfield_steady st = steady(s);
  const double gamma = st.fixed.gamma * s.c_q / s.tau, s2 = s.sigma_phi * s.sigma_phi;
  const double paper = s.source_strength / (4.0 * s2 * st.fixed.qbar * s.tau * gamma);
  auto rows = mft::solve(s);
  CHECK(rows.back().N == Approx(paper).epsilon(1e-6));
  CHECK(rows.back().theta == Approx(1.1).epsilon(1e-9));
  double lib;
  tdv_err err = {};
  REQUIRE(tdv_meanfield_weak_source(&s, &lib, &err) == TDV_OK);
  CHECK(lib == Approx(paper).epsilon(1e-12));
  // a strong source: the exact balance, not its leading order, holds
  s.source_strength = 0.5;
  rows = mft::solve(s);
  const double N = rows.back().N;
  CHECK(2.0 * s2 * gamma * N ==
        Approx(s.source_strength * (1.0 - std::pow(N, 4)) / (2.0 * st.fixed.qbar * s.tau))
            .epsilon(1e-8));
  CHECK(N < paper * 500.0);  // saturation: 500 x the weak-source slope would give 0.248
  // the strain grows at the steady rate gamma (ln 3 / 2) h(N) N (eq:U_dot)
  const auto &a = rows[rows.size() - 11], &b = rows.back();
  CHECK((b.strain - a.strain) / (b.t - a.t) ==
        Approx(gamma * 0.5 * kLn3 * (1.5 - 0.5 * N) * N).epsilon(1e-8));
}

TEST_CASE("meanfield: source options: closure, convention, strain-rate feedback", "[analytic]") {
  tdv_meanfield_scene base = mft::scene();
  base.has_source = 1;
  base.source_strength = 0.2;
  base.source_angle = 0.3;
  base.N_init = 0.4;
  base.N_angle = 0.3;
  base.duration = 3.0;
  base.output_dt = 0.05;
  // closure full vs aligned: identical while Nbar is along the source
  // (conj(S) |N|^2 Nc^2 = |N|^4 S when arg Nc = arg S)
  tdv_meanfield_scene al = base;
  al.source_closure = TDV_MF_CLOSURE_ALIGNED;
  auto r1 = mft::solve(base), r2 = mft::solve(al);
  for (size_t i = 0; i < r1.size(); i++) CHECK(r1[i].N == Approx(r2[i].N).epsilon(1e-10));
  // ... and different when it starts at 45 degrees: there conj(S) |N|^2 Nc^2
  // = -|N|^4 S, so the full term is (1 + N^4) S against the paper's
  // (1 - N^4) S; S is then perpendicular to Nc in tensor space, and the
  // difference turns Nbar toward the source faster
  tdv_meanfield_scene obl = base, obl_al = al;
  obl.N_angle = obl_al.N_angle = 0.3 + kPi / 4;
  obl.N_init = obl_al.N_init = 0.8;
  r1 = mft::solve(obl);
  r2 = mft::solve(obl_al);
  CHECK(r2[2].theta - r1[2].theta > 1e-3);
  // convention = tension: strength N_S acts as 2 N_S of the meanfield convention
  tdv_meanfield_scene ten = base, dbl = base;
  ten.source_convention = TDV_MF_SOURCE_TENSION;
  dbl.source_strength = 0.4;
  r1 = mft::solve(ten);
  r2 = mft::solve(dbl);
  for (size_t i = 0; i < r1.size(); i++) CHECK(r1[i].N == Approx(r2[i].N).epsilon(1e-12));
  // constant strain-rate feedback (S on for all t) == a source 2 alpha S along angle + pi/2
  tdv_meanfield_scene fb = base;
  fb.has_source = 0;
  fb.has_feedback = 1;
  fb.fb_alpha = 0.5;
  fb.fb_rate = 0.2;
  fb.fb_angle = 0.3 - kPi / 2;
  fb.fb_t_on = -1.0;
  r1 = mft::solve(fb);
  r2 = mft::solve(base);
  for (size_t i = 0; i < r1.size(); i++) {
    CHECK(r1[i].N == Approx(r2[i].N).epsilon(1e-10));
    CHECK(r1[i].aspect_ratio == Approx(r2[i].aspect_ratio).epsilon(1e-10));
  }
}

TEST_CASE("meanfield: time-dependent strain-rate feedback S(t) = S0 e^{-(t - t_on)/d}",
          "[analytic]") {
  // Start at the fixed point (qbar*, gamma* constant) with N = 0.  For a weak
  // source, dNc/dt = -k gamma Nc + S(t) / (2 qbar tau) (terms O(N^2) dropped),
  // with S = 2 alpha S0 e^{-(t - t_on)/d} on [t_on, t_off).  So N = 0 before
  // t_on and, with a = 1/d, b = k gamma, u = t - t_on < t_off - t_on,
  //   N(t) = (alpha S0 / (qbar tau)) (e^{-a u} - e^{-b u}) / (b - a);
  // after t_off, N decays as e^{-b (t - t_off)}.
  tdv_meanfield_scene s = mft::scene();
  const tdv_meanfield_steady st = steady(s);
  s.q_init = st.fixed.qbar;
  s.N_init = 0.0;
  s.has_feedback = 1;
  s.fb_alpha = 0.7;
  s.fb_rate = 1e-4;
  s.fb_angle = 0.2;
  s.fb_t_on = 0.5;
  s.fb_t_off = 2.0;
  s.fb_decay = 0.8;
  s.duration = 3.0;
  s.output_dt = 0.05;
  const auto rows = mft::solve(s);
  const double gamma = st.fixed.gamma * s.c_q, a = 1.0 / s.fb_decay;
  const double b = 2.0 * s.sigma_phi * s.sigma_phi * gamma;
  const double amp = s.fb_alpha * s.fb_rate / (st.fixed.qbar * s.tau);
  for (const auto &r : rows) {
    INFO("t = " << r.t);
    if (r.t < s.fb_t_on) {
      CHECK(r.N == 0.0);
    } else if (r.t <= s.fb_t_off) {
      const double u = r.t - s.fb_t_on;
      CHECK(r.N == Approx(amp * (std::exp(-a * u) - std::exp(-b * u)) / (b - a))
                       .epsilon(1e-7)
                       .margin(1e-15));
      if (r.N > 0) CHECK(r.theta == Approx(0.2 + kPi / 2).epsilon(1e-9));
    } else {
      const double u = s.fb_t_off - s.fb_t_on;
      const double Noff = amp * (std::exp(-a * u) - std::exp(-b * u)) / (b - a);
      CHECK(r.N == Approx(Noff * std::exp(-b * (r.t - s.fb_t_off))).epsilon(1e-7));
    }
  }
}

TEST_CASE("meanfield: ODE error codes", "[analytic]") {
  tdv_meanfield_scene s = mft::scene();
  tdv_meanfield_row rows[3];
  tdv_err err = {};
  const double bad[3] = {0.0, 1.0, 1.0};
  CHECK(tdv_meanfield_ode(&s, bad, 3, rows, &err) == TDV_EINVAL);
  const double nan_t[2] = {0.0, NAN};
  CHECK(tdv_meanfield_ode(&s, nan_t, 2, rows, &err) == TDV_EINVAL);
  CHECK(tdv_meanfield_ode(&s, bad, 0, rows, &err) == TDV_EINVAL);
  const double good[2] = {0.0, 1.0};
  s.q_init = 0.63;  // above the mean threshold 5/8: no law of that mean
  CHECK(tdv_meanfield_ode(&s, good, 2, rows, &err) == TDV_EPARSE);
  CHECK(std::string(err.msg).find("q_init") != std::string::npos);
  s.q_init = 0.0;  // qbar would stay 0: no T1 ever
  CHECK(tdv_meanfield_ode(&s, good, 2, rows, &err) == TDV_EPARSE);
}

TEST_CASE("meanfield: a start below q0 grows without T1s, then follows the closure",
          "[analytic]") {
  // docs/meanfield.md §3.12: below the legal region gamma = 0, so eq:q_dot
  // is qbar' = qbar c_q / tau and eq:N_dot, eq:U_dot leave Nbar and U alone:
  // qbar = q_init e^{c_q t / tau} until it reaches q0 at
  // t* = (tau / c_q) ln(q0 / q_init).  From there the closure takes over;
  // the equations are autonomous, so the run from q_init is the run from its
  // own state at any later t1, with U composed: L adds along the common axis,
  // aspect(t) = aspect(t1) aspect_from_t1(t - t1).  And eq:total-CE does not
  // depend on qbar(0): the final aspect ratio is 3^{N0 H(N0) / (2 sigma^2)}.
  tdv_meanfield_scene s = mft::scene();
  s.q_init = 0.2;
  s.N_init = 0.5;
  s.N_angle = 0.3;
  s.duration = 12.0;
  s.output_dt = 0.01;
  const double t_star = s.tau / s.c_q * std::log(s.q0 / s.q_init);  // 0.1843
  const auto rows = mft::solve(s);
  int before = 0;
  for (const auto &r : rows) {
    if (r.t > t_star) break;
    before++;
    CHECK(r.q == Approx(s.q_init * std::exp(s.c_q * r.t / s.tau)).epsilon(1e-10));
    CHECK(r.gamma == 0.0);
    CHECK(r.N == Approx(0.5).epsilon(1e-15));
    CHECK(r.aspect_ratio == 1.0);
    CHECK(r.lambda == -1e15);
  }
  CHECK(before == 19);  // t = 0, 0.01, ..., 0.18
  // The same run restarted from its state at t1 = 1: a later piece of it.
  const size_t k1 = 100;
  REQUIRE(rows[k1].t == Approx(1.0).margin(1e-12));
  tdv_meanfield_scene later = s;
  later.q_init = rows[k1].q;
  later.N_init = rows[k1].N;
  later.N_angle = rows[k1].theta;
  later.duration = 2.0;
  const auto tail = mft::solve(later);
  for (size_t k = 0; k < tail.size(); k++) {
    CHECK(tail[k].q == Approx(rows[k1 + k].q).epsilon(1e-8));
    CHECK(tail[k].N == Approx(rows[k1 + k].N).epsilon(1e-8));
    CHECK(rows[k1].aspect_ratio * tail[k].aspect_ratio ==
          Approx(rows[k1 + k].aspect_ratio).epsilon(1e-8));
  }
  const double N0 = 0.5, k = 2.0 * s.sigma_phi * s.sigma_phi;
  CHECK(rows.back().aspect_ratio == Approx(std::exp(kLn3 / k * N0 * (1.5 - 0.25 * N0))).epsilon(1e-6));
  // q_init = q0 itself: the delta law of the closure's end, grown at once.
  s.q_init = s.q0;
  s.duration = 0.05;
  const auto at_q0 = mft::solve(s);
  CHECK(at_q0[1].q == Approx(s.q0 * std::exp(s.c_q * 0.01 / s.tau)).epsilon(1e-10));
}
