// test_meanfield_kite.cpp -- the kite-averaging factor h(N) of
// eq:kite_averaging: the exact value against a brute-force Gaussian
// integral over the two kite orientations, the paper's linear fit against
// its closed form, H(N) and the total strain of eq:total-CE.
#include "meanfield_testing.h"

using mft::kPi;

namespace {

// eq:kite_averaging from its definition: alpha = 2 phi, beta = 2 phi' are
// independent Normal(0, s^2) with s^2 = -2 ln N (the wrapped normal with
// <e^{2i phi}> = N, app:phi_averaging; wrapping does not change the
// integrand); the kite's unit nematic is e^{i arg(e^{i alpha} + e^{i beta})}
// and h = |<it>| / N.  The imaginary part vanishes by alpha, beta -> -alpha,
// -beta.  The integrand jumps where e^{i alpha} + e^{i beta} = 0, at
// beta = alpha + pi (2k + 1): breakpoints of the inner integral.
double h_brute_force(double N) {
  const double s = std::sqrt(-2.0 * std::log(N)), L = 12.0 * s;
  auto g = [&](double x) { return std::exp(-0.5 * x * x / (s * s)) / (s * std::sqrt(2.0 * kPi)); };
  const double num = mft::quad(
      [&](double a) {
        std::vector<double> br;
        for (int k = -40; k <= 40; k++) br.push_back(a + kPi * (2 * k + 1));
        return g(a) * mft::quad(
                          [&](double b) {
                            const double arg =
                                std::atan2(std::sin(a) + std::sin(b), std::cos(a) + std::cos(b));
                            return g(b) * std::cos(arg);
                          },
                          -L, L, br);
      },
      -L, L);
  return num / N;
}

}  // namespace

using mft::H_series;

TEST_CASE("meanfield: exact h(N) equals the Gaussian integral over two kite orientations",
          "[analytic]") {
  for (double N : {0.05, 0.2, 0.45, 0.5, 0.55, 0.8, 0.95}) {
    INFO("N = " << N);
    CHECK(tdv_meanfield_kite_h(TDV_MF_KITE_EXACT, N) == Approx(h_brute_force(N)).epsilon(1e-9));
  }
  // limits: h(0) = 4/pi (independent axes: <sign cos((alpha - beta)/2)> ~ (4/pi) sqrt N),
  // h(1) = 1 (both triangles share the axis)
  CHECK(tdv_meanfield_kite_h(TDV_MF_KITE_EXACT, 0.0) == Approx(4.0 / kPi).epsilon(1e-15));
  CHECK(tdv_meanfield_kite_h(TDV_MF_KITE_EXACT, 1.0) == 1.0);
  CHECK(tdv_meanfield_kite_h(TDV_MF_KITE_EXACT, 1.0 - 1e-12) == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("meanfield: the linear h fit is good near N = 1 and 18% high near N = 0", "[analytic]") {
  // fit 3/2 - N/2 (eq:kite_averaging)
  for (double N : {0.0, 0.3, 0.7, 1.0})
    CHECK(tdv_meanfield_kite_h(TDV_MF_KITE_FIT, N) == Approx(1.5 - 0.5 * N).epsilon(1e-15));
  // the worst error is at N = 0: 3/2 - 4/pi = 0.2268 (18% of the exact 1.2732);
  // for N >= 0.5 the fit is within 0.025 of the exact value (worst near N = 0.7)
  double worst = 0.0, worst_at = -1.0, worst_upper = 0.0;
  for (int i = 0; i <= 1000; i++) {
    const double N = i / 1000.0;
    const double d =
        tdv_meanfield_kite_h(TDV_MF_KITE_FIT, N) - tdv_meanfield_kite_h(TDV_MF_KITE_EXACT, N);
    if (std::fabs(d) > worst) worst = std::fabs(d), worst_at = N;
    if (N >= 0.5) worst_upper = std::fmax(worst_upper, std::fabs(d));
  }
  CHECK(worst_at == 0.0);
  CHECK(worst == Approx(1.5 - 4.0 / kPi).epsilon(1e-14));
  CHECK(worst_upper < 0.026);
}

TEST_CASE("meanfield: H(N) and the total strain of eq:total-CE", "[analytic]") {
  tdv_err err = {};
  double H;
  for (double N : {0.0, 0.1, 0.5, 0.9}) {
    REQUIRE(tdv_meanfield_kite_H(TDV_MF_KITE_FIT, N, &H, &err) == TDV_OK);
    CHECK(H == Approx(1.5 - 0.25 * N).epsilon(1e-15));  // N^-1 int_0^N (3/2 - n/2) dn
    REQUIRE(tdv_meanfield_kite_H(TDV_MF_KITE_EXACT, N, &H, &err) == TDV_OK);
    CHECK(H == Approx(H_series(N)).epsilon(1e-12));
  }
  // eq:total-CE: aspect ratio exp(2 L), L = (ln 3 / (4 sigma^2)) N0 H(N0)
  tdv_meanfield_scene s = mft::scene();
  double a;
  REQUIRE(tdv_meanfield_total_aspect(&s, 0.6, &a, &err) == TDV_OK);
  const double s2 = s.sigma_phi * s.sigma_phi;
  CHECK(a == Approx(std::exp(2.0 * mft::kLn3 / (4.0 * s2) * 0.6 * (1.5 - 0.15))).epsilon(1e-14));
  s.kite_factor = TDV_MF_KITE_EXACT;
  REQUIRE(tdv_meanfield_total_aspect(&s, 0.6, &a, &err) == TDV_OK);
  CHECK(a == Approx(std::exp(mft::kLn3 / (2.0 * s2) * 0.6 * H_series(0.6))).epsilon(1e-12));
  // n_decay = jump: k = 1 - e^{-2 sigma^2} in place of 2 sigma^2
  s.n_decay = TDV_MF_DECAY_JUMP;
  REQUIRE(tdv_meanfield_total_aspect(&s, 0.6, &a, &err) == TDV_OK);
  CHECK(a == Approx(std::exp(mft::kLn3 / (1.0 - std::exp(-2.0 * s2)) * 0.6 * H_series(0.6)))
                 .epsilon(1e-12));
  // errors
  CHECK(tdv_meanfield_kite_H(TDV_MF_KITE_EXACT, 1.5, &H, &err) == TDV_EINVAL);
  CHECK(tdv_meanfield_total_aspect(&s, 1.0, &a, &err) == TDV_EINVAL);
  s.sigma_phi = 1e-3;  // 3^{0.76 / 2e-6}: no finite total strain
  CHECK(tdv_meanfield_total_aspect(&s, 0.6, &a, &err) == TDV_ERANGE);
}
