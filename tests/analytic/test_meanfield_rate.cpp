// test_meanfield_rate.cpp -- the T1 thresholds and the maximum-entropy T1
// rate (meanfield_rate.c) against closed forms and against an independent
// adaptive quadrature of the definitions (app:max_ent,
// eq:gamma_flux_integral).
#include "meanfield_testing.h"

#include <gsl/gsl_sf_clausen.h>

using mft::kPi;

namespace {

// Threshold and its psi-derivative, written out here independently of the
// library: fit (1 + (1 - psi/pi)^3) / 2, exact 1 / (2 cos((pi - psi)/3)).
double b_of(int th, double psi) {
  if (th == TDV_MF_THRESHOLD_EXACT) return 1.0 / (2.0 * std::cos((kPi - psi) / 3.0));
  const double v = 1.0 - psi / kPi;
  return 0.5 * (1.0 + v * v * v);
}
double db_of(int th, double psi) {
  if (th == TDV_MF_THRESHOLD_EXACT) {
    const double u = (kPi - psi) / 3.0;
    return -std::sin(u) / (6.0 * std::cos(u) * std::cos(u));
  }
  const double v = 1.0 - psi / kPi;
  return -1.5 / kPi * v * v;
}

struct reference {
  double qbar, dqbar, gamma;
};

// The closure from its definition, by nested adaptive quadrature: at each
// psi the density of q is q e^{lambda q} / int q e^{lambda q} on [q0, b]
// (the measure q dq dpsi, psi-marginal 1/pi); qbar = (1/pi) int <q>,
// dqbar/dlambda = (1/pi) int Var(q), tau~ gamma = int b^2 P(b) (times the
// paper's normal factor 1/sqrt(1 + b'^2) when paper_flux).  Moments are
// taken about the end r the weight grows toward, W_k = int (q - r)^k q
// e^{lambda (q - r)} dq, so nothing overflows and Var = W2/W0 - (W1/W0)^2
// does not cancel.
reference closure_by_quadrature(double q0, int th, double lambda, bool paper_flux) {
  auto moments = [&](double psi, double W[3], double *ref) {
    const double b = b_of(th, psi);
    *ref = lambda > 0 ? b : q0;
    for (int k = 0; k < 3; k++)
      W[k] = mft::quad(
          [&](double q) { return std::pow(q - *ref, k) * q * std::exp(lambda * (q - *ref)); }, q0,
          b, {}, 2e-14);
  };
  reference r;
  r.qbar = mft::quad(
               [&](double psi) {
                 double W[3], ref;
                 moments(psi, W, &ref);
                 return ref + W[1] / W[0];
               },
               0.0, kPi) /
           kPi;
  r.dqbar = mft::quad(
                [&](double psi) {
                  double W[3], ref;
                  moments(psi, W, &ref);
                  return W[2] / W[0] - (W[1] / W[0]) * (W[1] / W[0]);
                },
                0.0, kPi) /
            kPi;
  r.gamma = mft::quad(
      [&](double psi) {
        double W[3], ref;
        moments(psi, W, &ref);
        const double b = b_of(th, psi), d = db_of(th, psi);
        const double Pb = std::exp(lambda * (b - ref)) / (kPi * W[0]);
        return b * b * Pb / (paper_flux ? std::sqrt(1.0 + d * d) : 1.0);
      },
      0.0, kPi);
  return r;
}

tdv_meanfield_rate *alloc(int th, int flux, double q0 = 0.3) {
  tdv_err err = {};
  tdv_meanfield_rate *r = tdv_meanfield_rate_alloc(q0, th, flux, &err);
  INFO(err.msg);
  REQUIRE(r != nullptr);
  return r;
}

tdv_meanfield_maxent at(const tdv_meanfield_rate *r, double lambda) {
  tdv_meanfield_maxent me;
  tdv_err err = {};
  REQUIRE(tdv_meanfield_rate_at_lambda(r, lambda, &me, &err) == TDV_OK);
  return me;
}

}  // namespace

TEST_CASE("meanfield: thresholds and their psi-averages in closed form", "[analytic]") {
  // q_T1(pi) = 1/2 (right isosceles, obtuse apex), q_T1(0) = 1: both variants.
  for (int th : {TDV_MF_THRESHOLD_FIT, TDV_MF_THRESHOLD_EXACT}) {
    CHECK(tdv_meanfield_q_t1(th, kPi) == Approx(0.5).epsilon(1e-15));
    CHECK(tdv_meanfield_q_t1(th, 0.0) == Approx(1.0).epsilon(1e-15));
    for (double psi = 0.1; psi < kPi; psi += 0.37)
      CHECK(tdv_meanfield_q_t1(th, psi) == Approx(b_of(th, psi)).epsilon(1e-14));
  }
  // fit: (1/pi) int (1 + (1 - psi/pi)^3)/2 = (1 + 1/4)/2 = 5/8 (sec:coarse_graining).
  // exact: (1/pi) int dpsi / (2 cos((pi - psi)/3)) = (3/(2 pi)) int_0^{pi/3} sec u du
  //        = 3 ln(sec(pi/3) + tan(pi/3)) / (2 pi) = 3 ln(2 + sqrt 3) / (2 pi).
  tdv_meanfield_rate *fit = alloc(TDV_MF_THRESHOLD_FIT, TDV_MF_FLUX_CONSERVING);
  tdv_meanfield_rate *ex = alloc(TDV_MF_THRESHOLD_EXACT, TDV_MF_FLUX_CONSERVING);
  CHECK(tdv_meanfield_rate_qbar_t1(fit) == Approx(0.625).epsilon(1e-14));
  CHECK(tdv_meanfield_rate_qbar_t1(ex) ==
        Approx(3.0 * std::log(2.0 + std::sqrt(3.0)) / (2.0 * kPi)).epsilon(1e-14));
  tdv_meanfield_rate_free(fit);
  tdv_meanfield_rate_free(ex);
}

TEST_CASE("meanfield: the paper's Z is the normalisation in the measure q dq dpsi", "[analytic]") {
  // app:max_ent: Z = pi [e^{lb}(lb - 1) - e^{la}(la - 1)] / l^2 equals
  // pi int_a^b q e^{l q} dq, so P = e^{l q}/Z has int P q dq = 1/pi: the
  // psi-marginal is uniform only with the polar measure q dq dpsi.
  for (double l : {-7.0, -0.5, 2.0, 11.0}) {
    const double a = 0.3, b = 0.8;
    const double Z =
        kPi * (std::exp(l * b) * (l * b - 1) - std::exp(l * a) * (l * a - 1)) / (l * l);
    CHECK(Z == Approx(kPi * mft::quad([&](double q) { return q * std::exp(l * q); }, a, b))
                   .epsilon(1e-12));
  }
}

TEST_CASE("meanfield: max-ent closure equals adaptive quadrature of its definition", "[analytic]") {
  // 32 Gauss-Legendre nodes in psi with closed-form q-moments against
  // nested qags; lambda from the boundary layer at -400 (tau~ gamma ~ 1e-34)
  // to the divergence side.
  for (int th : {TDV_MF_THRESHOLD_FIT, TDV_MF_THRESHOLD_EXACT})
    for (int flux : {TDV_MF_FLUX_CONSERVING, TDV_MF_FLUX_PAPER}) {
      tdv_meanfield_rate *r = alloc(th, flux);
      for (double lambda : {-400.0, -60.0, -5.0, 0.0, 0.7, 30.0, 300.0}) {
        INFO("threshold " << th << " flux " << flux << " lambda " << lambda);
        const tdv_meanfield_maxent me = at(r, lambda);
        const reference ref = closure_by_quadrature(0.3, th, lambda, flux == TDV_MF_FLUX_PAPER);
        CHECK(me.qbar == Approx(ref.qbar).epsilon(1e-12));
        CHECK(me.dqbar == Approx(ref.dqbar).epsilon(1e-9));
        CHECK(me.gamma == Approx(ref.gamma).epsilon(1e-9));
      }
      tdv_meanfield_rate_free(r);
    }
}

TEST_CASE("meanfield: lambda(qbar) inverts qbar(lambda) across the legal region", "[analytic]") {
  tdv_meanfield_rate *r = alloc(TDV_MF_THRESHOLD_EXACT, TDV_MF_FLUX_CONSERVING);
  const double top = tdv_meanfield_rate_qbar_t1(r);
  for (double q : {0.3 + 1e-6, 0.31, 0.4, 0.45, 0.6, top - 1e-9}) {
    tdv_meanfield_maxent me;
    tdv_err err = {};
    REQUIRE(tdv_meanfield_rate_at_q(r, q, &me, &err) == TDV_OK);
    CHECK(me.qbar == Approx(q).epsilon(1e-13));
    CHECK(at(r, me.lambda).qbar == Approx(q).epsilon(1e-13));
  }
  tdv_meanfield_rate_free(r);
}

TEST_CASE("meanfield: gamma vanishes as exp(-(1/2 - q0) / (qbar - q0)) at the reset value",
          "[analytic]") {
  // lambda -> -inf (qbar - q0 ~ 1/kappa, kappa = -lambda): P(b) ~ kappa
  // e^{-kappa (b - q0)} / (pi q0), and Laplace's method at the lowest
  // threshold b(pi) = 1/2, where b - 1/2 ~ s^p (s = pi - psi; p = 2 exact,
  // p = 3 fit), gives  tau~ gamma ~ C kappa^{1 - 1/p} e^{-kappa (1/2 - q0)}.
  // Hence d ln gamma / d kappa = -(1/2 - q0) + (1 - 1/p)/kappa + O(kappa^{-1-1/p});
  // the finite difference between kappa = 200 and 400 is
  // -(1/2 - q0) + (1 - 1/p) ln 2 / 200 up to ~ 1e-4.
  for (int th : {TDV_MF_THRESHOLD_FIT, TDV_MF_THRESHOLD_EXACT}) {
    tdv_meanfield_rate *r = alloc(th, TDV_MF_FLUX_CONSERVING);
    const double p = th == TDV_MF_THRESHOLD_EXACT ? 2.0 : 3.0;
    const double g200 = at(r, -200.0).gamma, g400 = at(r, -400.0).gamma;
    const double slope = (std::log(g400) - std::log(g200)) / 200.0;
    INFO("threshold " << th);
    CHECK(slope == Approx(-0.2 + (1.0 - 1.0 / p) * std::log(2.0) / 200.0).margin(3e-4));
    // and gamma falls monotonically to 0 with qbar -> q0
    double last = at(r, 0.0).gamma;
    for (double lambda : {-1.0, -10.0, -100.0, -1000.0, -1e5}) {
      const tdv_meanfield_maxent me = at(r, lambda);
      CHECK(me.gamma < last);
      // qbar - q0 = 1/kappa + 1/(q0 kappa^2) + ...: the exponential tail at q0
      if (lambda <= -100.0) CHECK((me.qbar - 0.3) * -lambda == Approx(1.0).epsilon(0.04));
      last = me.gamma;
    }
    CHECK(last == 0.0);  // e^{-2e4}: exactly 0 in doubles
    tdv_meanfield_rate_free(r);
  }
}

TEST_CASE("meanfield: gamma diverges as 1 / (1 - qbar / mean q_T1) (app:max_ent)", "[analytic]") {
  // lambda -> +inf: at fixed psi, y = b - q has density ~ (b - y) e^{-lambda y},
  // so <q> = b - 1/lambda + 1/(lambda^2 b) + ..., and P(b) = lambda^2 / (pi
  // (lambda b - 1)) up to e^{-lambda (b - q0)}.  With the conserving flux
  //   tau~ gamma = int b^2 P(b) dpsi = (1/pi) int b^2 lambda^2 / (lambda b - 1) dpsi
  //              = lambda qT + 1 + <1/b>/lambda + ...,
  //   eps = 1 - qbar/qT = (1/lambda - <1/b>/lambda^2) / qT      (qT = mean q_T1),
  // so tau~ gamma eps = 1 + c1 eps + O(eps^2), c1 = 1 - qT <1/b>, where
  //   fit:   <1/b> = 2 int_0^1 du / (1 + u^3) = 2 (ln 2 / 3 + pi / (3 sqrt 3)),
  //   exact: <1/b> = (6/pi) int_0^{pi/3} cos u du = 3 sqrt 3 / pi.
  const double inv_b[2] = {2.0 * (std::log(2.0) / 3.0 + kPi / (3.0 * std::sqrt(3.0))),
                           3.0 * std::sqrt(3.0) / kPi};
  for (int th : {TDV_MF_THRESHOLD_FIT, TDV_MF_THRESHOLD_EXACT}) {
    tdv_meanfield_rate *r = alloc(th, TDV_MF_FLUX_CONSERVING);
    const double qT = tdv_meanfield_rate_qbar_t1(r), c1 = 1.0 - qT * inv_b[th];
    for (double lambda : {1e3, 1e4, 1e5}) {
      const tdv_meanfield_maxent me = at(r, lambda);
      const double eps = 1.0 - me.qbar / qT;
      INFO("threshold " << th << " lambda " << lambda << " eps " << eps);
      CHECK(std::fabs(me.gamma * eps - 1.0 - c1 * eps) < 3.0 * eps * eps);
    }
    tdv_meanfield_rate_free(r);
  }
  // The paper's printed normal factor breaks the coefficient 1 of app:max_ent:
  // tau~ gamma eps -> (1/pi) int b / sqrt(1 + b'^2) dpsi / qT < 1 (0.973 for
  // the fit).  This is why the conserving flux is the default.
  tdv_meanfield_rate *r = alloc(TDV_MF_THRESHOLD_FIT, TDV_MF_FLUX_PAPER);
  const double limit = mft::quad(
                           [](double psi) {
                             const double d = db_of(TDV_MF_THRESHOLD_FIT, psi);
                             return b_of(TDV_MF_THRESHOLD_FIT, psi) / std::sqrt(1.0 + d * d);
                           },
                           0.0, kPi) /
                       kPi / 0.625;
  const tdv_meanfield_maxent me = at(r, 1e6);
  CHECK(me.gamma * (1.0 - me.qbar / 0.625) == Approx(limit).epsilon(1e-5));
  CHECK(limit < 0.98);
  tdv_meanfield_rate_free(r);
}

TEST_CASE("meanfield: three steady states of qbar: ODE fixed point, paper, renewal", "[analytic]") {
  // Renewal theory of the ensemble: a triangle reset at q0 with phase psi
  // lives tau~ ln(b/q0) and accumulates int q dt = tau~ (b - q0), so the
  // stationary mean is (qT - q0) / <ln(b/q0)> and tau~ gamma = 1/<ln(b/q0)>.
  //   fit:   <ln b> = int_0^1 ln((1 + u^3)/2) du = ln 2 - 3 + pi / sqrt 3,
  //   exact: <ln b> = -(3/pi) int_0^{pi/3} ln(2 cos u) du = -(3 / (2 pi)) Cl2(pi/3),
  // using int_0^x ln(2 cos u) du = Cl2(pi - 2x) / 2.
  const double q0 = 0.3;
  const double mean_log_b[2] = {std::log(2.0) - 3.0 + kPi / std::sqrt(3.0),
                                -3.0 / (2.0 * kPi) * gsl_sf_clausen(kPi / 3.0)};
  for (int th : {TDV_MF_THRESHOLD_FIT, TDV_MF_THRESHOLD_EXACT}) {
    tdv_meanfield_rate *r = alloc(th, TDV_MF_FLUX_CONSERVING, q0);
    const double qT = tdv_meanfield_rate_qbar_t1(r), L = mean_log_b[th] - std::log(q0);
    tdv_meanfield_steady st;
    tdv_err err = {};
    REQUIRE(tdv_meanfield_rate_steady(r, &st, &err) == TDV_OK);
    INFO("threshold " << th);
    CHECK(st.q_renewal == Approx((qT - q0) / L).epsilon(1e-13));
    CHECK(st.gamma_renewal == Approx(1.0 / L).epsilon(1e-13));
    CHECK(st.q_paper == Approx((qT - q0) / std::log(qT / q0)).epsilon(1e-14));
    // the fixed point balances eq:q_dot: qbar / tau~ = gamma (qT - q0)
    CHECK(st.fixed.qbar == Approx(st.fixed.gamma * (qT - q0)).epsilon(1e-12));
    CHECK(at(r, st.fixed.lambda).qbar == Approx(st.fixed.qbar).epsilon(1e-14));
    // three different numbers: the closure is not the stationary law
    // (fit: 0.4341 fixed point, 0.4428 paper, 0.4572 renewal)
    CHECK(st.fixed.qbar < st.q_paper);
    CHECK(st.q_paper < st.q_renewal);
    tdv_meanfield_rate_free(r);
  }
}

TEST_CASE("meanfield: rate error codes", "[analytic]") {
  tdv_err err = {};
  CHECK(tdv_meanfield_rate_alloc(0.5, TDV_MF_THRESHOLD_FIT, 0, &err) == nullptr);
  CHECK(err.code == TDV_EINVAL);
  CHECK(tdv_meanfield_rate_alloc(0.3, 7, 0, &err) == nullptr);
  CHECK(err.code == TDV_EINVAL);
  tdv_meanfield_rate *r = alloc(TDV_MF_THRESHOLD_FIT, TDV_MF_FLUX_CONSERVING);
  tdv_meanfield_maxent me;
  CHECK(tdv_meanfield_rate_at_lambda(r, 2e15, &me, &err) == TDV_EINVAL);
  CHECK(tdv_meanfield_rate_at_lambda(r, NAN, &me, &err) == TDV_EINVAL);
  CHECK(tdv_meanfield_rate_at_q(r, 0.3, &me, &err) == TDV_ERANGE);    // = q0
  CHECK(tdv_meanfield_rate_at_q(r, 0.625, &me, &err) == TDV_ERANGE);  // = mean q_T1
  // inside, but closer to the top than lambda <= 1e15 can reach
  CHECK(tdv_meanfield_rate_at_q(r, tdv_meanfield_rate_qbar_t1(r) - 3e-16, &me, &err) == TDV_ERANGE);
  CHECK(std::string(err.msg).find("too close") != std::string::npos);
  tdv_meanfield_rate_free(r);
  tdv_meanfield_rate_free(nullptr);
}
