// test_meanfield_isogonal.cpp -- the steady orientation distribution under
// isogonal strain (meanfield_isogonal.c, eq:isogonal_angle_dist): its
// small-U slope in closed form, an independent quadrature at finite U, the
// sign of sigma_1, and the paper's N* ~ 1.5 U.
#include "meanfield_testing.h"

using mft::kLn3;
using mft::kPi;

namespace {

tdv_meanfield_isogonal steady(const tdv_meanfield_scene &s, double U) {
  tdv_meanfield_isogonal iso;
  tdv_err err = {};
  INFO(err.msg);
  REQUIRE(tdv_meanfield_isogonal_steady(&s, U, &iso, &err) == TDV_OK);
  return iso;
}

tdv_meanfield_scene iso_scene() {
  tdv_meanfield_scene s = mft::scene();
  s.has_isogonal = 1;
  s.iso_angle = 0.25;
  return s;
}

}  // namespace

TEST_CASE("meanfield: isogonal order grows as U (q1 / (q0T ln(q0T/q0)) - 2 s1/s0) / 2",
          "[analytic]") {
  // With c = cos 2(phi - phi_iso): sigma^-2 ~ s0^-2 (1 - 2 (s1/s0) U c) and
  // tau_T1 ~ ln(q0T/q0) + (q1/q0T) U c, so P ~ 1 + beta U c with
  // beta = q1 / (q0T ln(q0T/q0)) - 2 s1/s0, and <e^{2i(phi - phi_iso)}> = beta U / 2.
  // Paper constants q0T = q1 = 0.6, s0 = pi/5, s1 = -0.18 pi, q0 = 0.3:
  // beta / 2 = (1/ln 2 + 1.8) / 2 = 1.6213.  The T1s, weighted by sigma^-2,
  // have order -(s1/s0) U = 0.9 U.
  tdv_meanfield_scene s = iso_scene();
  const double U = 1e-5, s0 = s.sigma_phi, s1 = s.iso_sigma_1;
  const double beta = s.iso_q_t1_1 / (s.iso_q_t1_0 * std::log(s.iso_q_t1_0 / s.q0)) - 2.0 * s1 / s0;
  const tdv_meanfield_isogonal iso = steady(s, U);
  CHECK(iso.N / U == Approx(beta / 2.0).epsilon(1e-4));
  CHECK(iso.N / U == Approx((1.0 / std::log(2.0) + 1.8) / 2.0).epsilon(1e-4));
  CHECK(iso.theta == Approx(0.25).epsilon(1e-9));
  CHECK(iso.N_t1 / U == Approx(-s1 / s0).epsilon(1e-4));
  // gamma = int P / tau_T1 -> 1 / tau_T1(0) = c_q / (tau ln(q0T / q0))
  CHECK(iso.gamma == Approx(s.c_q / std::log(2.0)).epsilon(1e-8));
  // strain rate of eq:U_dot with the T1s' order: (ln 3 / 2) gamma h(N_t1) N_t1
  CHECK(iso.strain_rate / U ==
        Approx(0.5 * kLn3 * s.c_q / std::log(2.0) * 1.5 * (-s1 / s0)).epsilon(1e-4));
  CHECK(iso.strain_angle == Approx(0.25).epsilon(1e-9));
  // U = 0: no order, the unbiased rate
  const tdv_meanfield_isogonal zero = steady(s, 0.0);
  CHECK(zero.N < 1e-15);
  CHECK(zero.gamma == Approx(s.c_q / std::log(2.0)).epsilon(1e-13));
}

TEST_CASE("meanfield: isogonal steady state equals adaptive quadrature at finite U", "[analytic]") {
  tdv_meanfield_scene s = iso_scene();
  s.kite_factor = TDV_MF_KITE_EXACT;
  const double U = 0.15, tau_t = s.tau / s.c_q;
  auto sig = [&](double u) { return s.sigma_phi + s.iso_sigma_1 * U * std::cos(2 * u); };
  auto tau1 = [&](double u) {
    return tau_t * std::log((s.iso_q_t1_0 + s.iso_q_t1_1 * U * std::cos(2 * u)) / s.q0);
  };
  const double Z = mft::quad([&](double u) { return tau1(u) / (sig(u) * sig(u)); }, 0, kPi);
  const double Nc =
      mft::quad([&](double u) { return std::cos(2 * u) * tau1(u) / (sig(u) * sig(u)); }, 0, kPi);
  const double G = mft::quad([&](double u) { return 1.0 / (sig(u) * sig(u)); }, 0, kPi);
  const double Gc =
      mft::quad([&](double u) { return std::cos(2 * u) / (sig(u) * sig(u)); }, 0, kPi);
  const tdv_meanfield_isogonal iso = steady(s, U);
  CHECK(iso.N == Approx(Nc / Z).epsilon(1e-12));
  CHECK(iso.gamma == Approx(G / Z).epsilon(1e-12));
  CHECK(iso.N_t1 == Approx(Gc / G).epsilon(1e-12));
  CHECK(iso.strain_rate ==
        Approx(0.5 * kLn3 * (G / Z) * tdv_meanfield_kite_h(TDV_MF_KITE_EXACT, Gc / G) * Gc / G)
            .epsilon(1e-12));
}

TEST_CASE("meanfield: the sign of sigma_1 decides the axis: the default gives N* ~ 1.5 U",
          "[analytic]") {
  tdv_meanfield_scene s = iso_scene();
  // default (sigma shrinks along phi_iso, where triangles reach higher q):
  // both effects align Nbar with phi_iso, slope 1.62 (app:isogonal_fokker_planck: 1.5)
  CHECK(steady(s, 0.05).N / 0.05 == Approx(1.5).epsilon(0.1));
  // the printed sign +0.18 pi: the kick effect wins, slope (1/ln 2 - 1.8)/2 = -0.179,
  // i.e. order 0.18 U perpendicular to phi_iso
  s.iso_sigma_1 = 0.18 * kPi;
  const tdv_meanfield_isogonal iso = steady(s, 1e-5);
  CHECK(iso.N / 1e-5 == Approx(-(1.0 / std::log(2.0) - 1.8) / 2.0).epsilon(1e-4));
  CHECK(iso.theta == Approx(0.25 + kPi / 2).epsilon(1e-9));
}

TEST_CASE("meanfield: renewal isogonal state: finite-kick slope in closed form", "[analytic]") {
  // The T1 orientations form a Markov chain; to first order in U its
  // stationary first moment obeys p1 = e^{-2 s0^2} (p1 - 4 s0 s1 U <c e^{2iu}>),
  // <c e^{2iu}> = 1/2, so p1 = -2 s0 s1 U / (e^{2 s0^2} - 1) (0.5909 U; the
  // small-kick limit is -(s1/s0) U = 0.9 U).  Weighting by the cycle length
  // tau~ <ln((b + q1 U c)/q0)> adds q1 U <1/b> / (2 <ln(b/q0)>) (0.7053 U for
  // the fit threshold, <1/b>, <ln b> as in test_meanfield_rate).  The kite
  // mean nematic of a T1 triangle and a partner from P is (2/pi)(p1 + P1) at
  // first order, and gamma -> 1 / (tau~ <ln(b/q0)>).
  tdv_meanfield_scene s = iso_scene();
  s.iso_model = TDV_MF_ISO_RENEWAL;
  const double s0 = s.sigma_phi, s1 = s.iso_sigma_1, q1 = s.iso_q_t1_1, q0 = s.q0;
  const double inv_b = 2.0 * (std::log(2.0) / 3.0 + kPi / (3.0 * std::sqrt(3.0)));
  const double L = std::log(2.0) - 3.0 + kPi / std::sqrt(3.0) - std::log(q0);
  const double p1 = -2.0 * s0 * s1 / (std::exp(2.0 * s0 * s0) - 1.0), wt = q1 * inv_b / (2.0 * L);
  const double U = 1e-5;
  const tdv_meanfield_isogonal iso = steady(s, U);
  CHECK(iso.N / U == Approx(p1 + wt).epsilon(1e-4));
  CHECK(iso.N / U == Approx(1.2962).epsilon(1e-4));
  CHECK(iso.N_t1 / U == Approx(p1).epsilon(1e-4));
  CHECK(iso.theta == Approx(0.25).epsilon(1e-9));
  CHECK(iso.gamma == Approx(s.c_q / (s.tau * L)).epsilon(1e-8));
  CHECK(iso.strain_rate / U ==
        Approx(0.5 * kLn3 * iso.gamma * 2.0 / kPi * (p1 + p1 + wt)).epsilon(1e-4));
  CHECK(steady(s, 0.0).N < 1e-15);
}

TEST_CASE("meanfield: renewal strain rate stays at its first-order kite form at U = 0.15",
          "[analytic]") {
  // The kite series (2/pi) sum (-1)^k (p_{k+1} P_k + p_k P_{k+1}) / (2k+1) is
  // (2/pi)(p_1 + P_1) plus terms of order p_1^2 P_1 ~ U^3: at U = 0.15 (N ~ 0.2)
  // the difference is below 2 %.  (Its value at finite U is checked against
  // the ensemble in test_meanfield_ensemble.)
  tdv_meanfield_scene s = iso_scene();
  s.iso_model = TDV_MF_ISO_RENEWAL;
  const tdv_meanfield_isogonal iso = steady(s, 0.15);
  const double lin = 0.5 * kLn3 * iso.gamma * 2.0 / kPi * (iso.N + iso.N_t1);
  CHECK(iso.strain_rate == Approx(lin).epsilon(0.02));
  CHECK(iso.strain_angle == Approx(0.25).epsilon(1e-9));
}

TEST_CASE("meanfield: isogonal error codes", "[analytic]") {
  tdv_meanfield_scene s = iso_scene();
  tdv_meanfield_isogonal iso;
  tdv_err err = {};
  CHECK(tdv_meanfield_isogonal_steady(&s, 0.6, &iso, &err) == TDV_EINVAL);  // q_T1 below q0
  CHECK(tdv_meanfield_isogonal_steady(&s, -0.1, &iso, &err) == TDV_EINVAL);
}
