// test_meanfield_ensemble.cpp -- the stochastic single-triangle model
// (meanfield_ensemble.c): its stationary anisotropy and T1 rate against the
// renewal-theory values, the decay of its nematic order against the
// renewal equation, its initial law, and byte-identical reruns.
#include "meanfield_testing.h"

#include <gsl/gsl_roots.h>

#include <cstring>

using mft::kPi;

namespace {

// Threshold written out independently of the library (sec:mean_field fit).
double b_fit(double psi) {
  const double v = 1.0 - psi / kPi;
  return 0.5 * (1.0 + v * v * v);
}

tdv_meanfield_scene ensemble_scene(int M, double duration, double dt) {
  tdv_meanfield_scene s = mft::scene();
  s.has_ensemble = 1;
  s.triangles = M;
  s.duration = duration;
  s.output_dt = dt;
  return s;
}

// Mean and standard error of x over rows [from, end) by batch means
// (batches much longer than the correlation time tau~ log(q_T1/q0) < tau~).
void batch_mean(const std::vector<double> &x, size_t from, int batches, double *mean, double *se) {
  const size_t len = (x.size() - from) / batches;
  double s = 0.0, s2 = 0.0;
  for (int b = 0; b < batches; b++) {
    double m = 0.0;
    for (size_t i = 0; i < len; i++) m += x[from + b * len + i];
    m /= len;
    s += m;
    s2 += m * m;
  }
  *mean = s / batches;
  *se = std::sqrt((s2 / batches - *mean * *mean) / (batches - 1));
}

}  // namespace

TEST_CASE("meanfield: ensemble's stationary qbar and gamma equal renewal theory", "[analytic]") {
  // Renewal-reward: a cycle starts at q0 with psi ~ U(0, pi) and lasts
  // tau~ ln(b/q0) (eq:tau_T1); int q dt over it is tau~ (b - q0).  So the
  // stationary qbar = (5/8 - q0) / <ln(b/q0)>, gamma = 1 / (tau~ <ln(b/q0)>),
  // with <ln b> = ln 2 - 3 + pi/sqrt 3 for the fit (test_meanfield_rate).
  const double q0 = 0.3, tau_t = 1.0 / 2.2;
  const double L = std::log(2.0) - 3.0 + kPi / std::sqrt(3.0) - std::log(q0);
  const double q_ren = (0.625 - q0) / L, g_ren = 1.0 / (tau_t * L);
  const double q_paper = (0.625 - q0) / std::log(0.625 / q0);  // app:steady_state
  tdv_meanfield_scene s = ensemble_scene(40000, 35.0 * tau_t, 0.05);
  const auto rows = mft::solve(s);
  std::vector<double> q, g;
  for (const auto &r : rows) q.push_back(r.q), g.push_back(r.gamma);
  const size_t from = (size_t)(5.0 * tau_t / s.output_dt);  // burn-in of 5 tau~
  double qm, qse, gm, gse;
  batch_mean(q, from, 10, &qm, &qse);
  batch_mean(g, from, 10, &gm, &gse);
  INFO("qbar " << qm << " +- " << qse << " (renewal " << q_ren << ", paper " << q_paper
               << "); gamma " << gm << " +- " << gse << " (renewal " << g_ren << ")");
  CHECK(std::fabs(qm - q_ren) < 4.0 * qse);
  CHECK(std::fabs(gm - g_ren) < 4.0 * gse);
  // the test resolves the difference to the paper's formula (0.4428)
  CHECK(qse < 1e-3);
  CHECK(std::fabs(q_paper - q_ren) > 10.0 * qse);
}

TEST_CASE("meanfield: ensemble's nematic order decays at the renewal-equation rate", "[analytic]") {
  // Each T1 multiplies e^{2i phi} by e^{2i dphi}, <e^{2i dphi}> = e^{-2 sigma^2}.
  // Counting T1s by a renewal process with cycle times tau~ ln(b(psi)/q0),
  // <e^{2i phi}>(t) ~ e^{-r t} with r the root of
  //   e^{-2 sigma^2} <e^{r tau~ ln(b/q0)}>_psi = e^{-2 sigma^2} <(b/q0)^{r tau~}> = 1.
  // It lies close to the paper's 2 sigma^2 gamma (nearly regular cycles),
  // far from the Poisson value (1 - e^{-2 sigma^2}) gamma (n_decay = jump).
  const double q0 = 0.3, tau_t = 1.0 / 2.2, sigma = kPi / 5;
  auto F = [&](double rt) {
    return mft::quad([&](double psi) { return std::pow(b_fit(psi) / q0, rt); }, 0.0, kPi) / kPi -
           std::exp(2.0 * sigma * sigma);
  };
  gsl_set_error_handler_off();
  gsl_root_fsolver *so = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_function G;
  G.function = [](double x, void *p) { return (*static_cast<decltype(F) *>(p))(x); };
  G.params = &F;
  gsl_root_fsolver_set(so, &G, 0.1, 5.0);
  for (int i = 0; i < 100; i++) gsl_root_fsolver_iterate(so);
  const double r_ren = gsl_root_fsolver_root(so) / tau_t;
  gsl_root_fsolver_free(so);
  const double L = std::log(2.0) - 3.0 + kPi / std::sqrt(3.0) - std::log(q0);
  const double g_ren = 1.0 / (tau_t * L);
  // least-squares slope of ln N over 2..5 tau~ (N from ~0.1 to ~4e-3, above
  // the 1/sqrt(M) noise floor of ~1e-3)
  tdv_meanfield_scene s = ensemble_scene(400000, 5.0 * tau_t, 0.02);
  s.N_init = 0.9;
  const auto rows = mft::solve(s);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const auto &r : rows)
    if (r.t >= 2.0 * tau_t) {
      sx += r.t, sy += std::log(r.N), sxx += r.t * r.t, sxy += r.t * std::log(r.N);
      n++;
    }
  const double rate = -(n * sxy - sx * sy) / (n * sxx - sx * sx);
  INFO("decay " << rate << " renewal " << r_ren << " paper " << 2 * sigma * sigma * g_ren
                << " jump " << (1 - std::exp(-2 * sigma * sigma)) * g_ren);
  CHECK(rate == Approx(r_ren).epsilon(0.05));
  CHECK(rate > 1.25 * (1.0 - std::exp(-2.0 * sigma * sigma)) * g_ren);
}

TEST_CASE("meanfield: ensemble starts from the max-ent law of the ODE", "[analytic]") {
  // q ~ q e^{lambda q} on [q0, q_T1(psi)] with mean q_init, phi wrapped normal
  // with <e^{2i phi}> = N_init along N_angle; the row-0 rate is the closure's.
  tdv_meanfield_scene s = ensemble_scene(200000, 0.1, 0.05);
  s.q_init = 0.45;
  s.N_init = 0.6;
  s.N_angle = 2.0;
  const auto rows = mft::solve(s);
  // sd(q) < 0.1: 5 sd / sqrt(M) ~ 1.1e-3; N: sd of cos 2(phi - mu) < 1
  CHECK(rows[0].q == Approx(0.45).margin(1.2e-3));
  CHECK(rows[0].N == Approx(0.6).margin(5.0 / std::sqrt(2e5)));
  CHECK(rows[0].theta == Approx(2.0).margin(0.01));
  tdv_meanfield_scene ode = s;
  ode.has_ensemble = 0;
  CHECK(rows[0].gamma == Approx(mft::solve(ode)[0].gamma).epsilon(1e-14));
  CHECK(rows[0].aspect_ratio == 1.0);
  // the first T1s stretch along the initial axis
  CHECK(rows[2].strain > 0.0);
  CHECK(rows[2].strain_angle == Approx(2.0).margin(0.02));
}

TEST_CASE("meanfield: an ensemble below q0 starts every triangle at q_init", "[analytic]") {
  // docs/meanfield.md §3.12: the delta law at q_init, the law the ODE's
  // start below q0 continues into.  No triangle reaches a threshold (>= 1/2)
  // before t = tau~ ln(1/2 / q_init) = 0.416 tau for q_init = 0.2, so until
  // then q = q_init e^{t / tau~} exactly, N and U stay, and no T1 happens.
  tdv_meanfield_scene s = ensemble_scene(20000, 0.6, 0.05);
  s.q_init = 0.2;
  s.N_init = 0.5;
  const double tau_t = s.tau / s.c_q, t_first = tau_t * std::log(0.5 / s.q_init);
  const auto rows = mft::solve(s);
  CHECK(rows[0].gamma == 0.0);
  for (const auto &r : rows) {
    if (r.t >= t_first) break;
    CHECK(r.q == Approx(0.2 * std::exp(r.t / tau_t)).epsilon(1e-11));  // a sum of 2e4 terms
    CHECK(r.N == rows[0].N);
    CHECK(r.aspect_ratio == 1.0);
    CHECK(r.gamma == 0.0);
  }
  CHECK(rows.back().gamma > 0.0);  // and then the T1s begin
}

TEST_CASE("meanfield: same seed, same bytes: another seed, other bytes", "[analytic]") {
  tdv_meanfield_scene s = ensemble_scene(3000, 2.0, 0.05);
  s.has_source = 1;  // exercise the orientation drift too
  s.source_strength = 0.05;
  const auto a = mft::solve(s), b = mft::solve(s);
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof a[0]) == 0);
  s.seed = 2;
  const auto c = mft::solve(s);
  CHECK(std::memcmp(a.data(), c.data(), a.size() * sizeof a[0]) != 0);
}

TEST_CASE("meanfield: a source orders the ensemble along its axis", "[analytic]") {
  // eq:phi_dot_biased turns every triangle toward phi_S; the steady order
  // sits between the ODE's (which replaces <1/q> by 1/qbar) and saturation.
  tdv_meanfield_scene s = ensemble_scene(20000, 6.0, 0.1);
  s.N_init = 0.0;
  s.has_source = 1;
  s.source_strength = 0.2;
  s.source_angle = 0.7;
  const auto rows = mft::solve(s);
  CHECK(rows.back().N > 0.05);
  CHECK(rows.back().theta == Approx(0.7).margin(0.1));
  CHECK(rows.back().strain_angle == Approx(0.7).margin(0.1));
}

TEST_CASE("meanfield: isogonal ensemble equals the exact renewal steady state", "[analytic]") {
  // [isogonal] in the ensemble: a cycle at orientation phi has threshold
  // b(psi) + q1 U cos 2(phi - phi_iso) and ends with a kick of width
  // sigma_phi + sigma_1 U cos 2(phi - phi_iso).  tdv_meanfield_isogonal_steady
  // with model = renewal solves that process's stationary law exactly
  // (test_meanfield_isogonal checks its small-U slope, 1.2962, in closed
  // form); the paper's Fokker-Planck limit gives 1.62 instead.
  const double U = 0.05, phi_iso = 0.3, tau_t = 1.0 / 2.2;
  tdv_meanfield_scene s = ensemble_scene(100000, 40.0 * tau_t, 0.05);
  s.N_init = 0.0;
  s.has_isogonal = 1;
  s.iso_U = U;
  s.iso_angle = phi_iso;
  s.iso_model = TDV_MF_ISO_RENEWAL;
  tdv_meanfield_isogonal exact, fp;
  tdv_err err = {};
  REQUIRE(tdv_meanfield_isogonal_steady(&s, U, &exact, &err) == TDV_OK);
  s.iso_model = TDV_MF_ISO_FOKKER_PLANCK;
  REQUIRE(tdv_meanfield_isogonal_steady(&s, U, &fp, &err) == TDV_OK);
  const auto rows = mft::solve(s);
  // projections on the phi_iso axis are unbiased by the 1/sqrt(M) noise
  std::vector<double> proj, gam;
  for (const auto &r : rows) {
    proj.push_back(r.N * std::cos(2.0 * (r.theta - phi_iso)));
    gam.push_back(r.gamma);
  }
  const size_t from = (size_t)(5.0 * tau_t / s.output_dt);
  double m, se, gm, gse;
  batch_mean(proj, from, 10, &m, &se);
  batch_mean(gam, from, 10, &gm, &gse);
  const auto &a = rows[from], &b = rows.back();
  const double rate = (b.strain * std::cos(2.0 * (b.strain_angle - phi_iso)) -
                       a.strain * std::cos(2.0 * (a.strain_angle - phi_iso))) /
                      (b.t - a.t);
  INFO("N " << m << " +- " << se << " (renewal " << exact.N << ", Fokker-Planck " << fp.N
            << "); gamma " << gm << " +- " << gse << " (" << exact.gamma << "); strain rate "
            << rate << " (" << exact.strain_rate << ")");
  CHECK(std::fabs(m - exact.N) < 4.0 * se);
  CHECK(std::fabs(gm - exact.gamma) < 4.0 * gse);
  CHECK(rate == Approx(exact.strain_rate).epsilon(0.1));  // a random walk of L on top
  CHECK(fp.N - m > 10.0 * se);
}

TEST_CASE("meanfield: ensemble error codes", "[analytic]") {
  tdv_meanfield_scene s = ensemble_scene(1, 1.0, 0.5);
  tdv_meanfield_row rows[2];
  const double t[2] = {0.0, 1.0};
  tdv_err err = {};
  CHECK(tdv_meanfield_ensemble(&s, t, 2, rows, &err) == TDV_EINVAL);
  s.triangles = 10;
  s.N_init = 1.0;  // the scene check refuses it
  CHECK(tdv_meanfield_ensemble(&s, t, 2, rows, &err) == TDV_EPARSE);
  s.N_init = 0.5;
  const double back[2] = {1.0, 0.0};
  CHECK(tdv_meanfield_ensemble(&s, back, 2, rows, &err) == TDV_EINVAL);
}
