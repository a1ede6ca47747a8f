// test_feedback_rate.cpp -- single-triangle tension dynamics against their
// linearised closed forms: the small-q growth rate of the feedback laws, the
// exponential decay of passive tension, and the source term's selection of
// the edge along its axis.  PAPER: eq:tension-dyn, eq:q-dyn,
// eq:tension-dyn-source, app:passive_tension.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>

extern "C" {
#include "tdv/tdv_tension.h"
}

namespace {
// The triangle with side lengths T[3], edge 0 along the direction a:
// corners A = 0, B = T0 (cos a, sin a), C by the law of cosines; edge
// vectors z0 = B - A, z1 = C - B, z2 = A - C as complex numbers.
void edges(const double T[3], double a, std::complex<double> z[3]) {
  const double cx = (T[0] * T[0] + T[2] * T[2] - T[1] * T[1]) / (2 * T[0]);
  const double cy = std::sqrt(T[2] * T[2] - cx * cx);
  const std::complex<double> rot = std::polar(1.0, a);
  const std::complex<double> B = rot * T[0], C = rot * std::complex<double>(cx, cy);
  z[0] = B;
  z[1] = C - B;
  z[2] = -C;
}

// q = |sum z_k^2| / sum |z_k|^2 from the complex edge vectors (the
// edge-tensor form of eq:LTC_definition): 0 for the equilateral triangle,
// whose z_k^2 are the three cube roots of unity times a constant.
double q_of(const double T[3]) {
  std::complex<double> z[3], s2 = 0;
  double n2 = 0;
  edges(T, 0.0, z);
  for (int k = 0; k < 3; k++) {
    s2 += z[k] * z[k];
    n2 += std::norm(z[k]);
  }
  return std::abs(s2) / n2;
}

// n_steps explicit Euler steps of one active triangle (tensions T, passive
// Tp) with the rates of tdv_tension_rhs; with a source the edge vectors
// are rebuilt from T each step, edge 0 held along the source axis.
void integrate(const tdv_tension_opts &o, double T[3], double Tp[3], int n_steps) {
  for (int s = 0; s < n_steps; s++) {
    double dT[3], dTp[3], e[6];
    std::complex<double> z[3];
    edges(T, o.source_angle, z);
    for (int k = 0; k < 3; k++) {
      e[2 * k] = z[k].real();
      e[2 * k + 1] = z[k].imag();
    }
    REQUIRE(tdv_tension_rhs(&o, 0, T, Tp, e, dT, dTp, nullptr) == TDV_OK);
    for (int k = 0; k < 3; k++) {
      T[k] += o.dt * dT[k];
      Tp[k] += o.dt * dTp[k];
    }
  }
}

// Measured growth rate d ln q / dt of a triangle that starts at
// Tbar (1 + eps_k), eps = amp (1, -0.3, -0.7) (sum 0), over time t.
double q_rate(const tdv_tension_opts &o, double Tbar, double amp, double t) {
  const double eps[3] = {1.0, -0.3, -0.7};
  double T[3], Tp[3] = {0, 0, 0};
  for (int k = 0; k < 3; k++) T[k] = Tbar * (1 + amp * eps[k]);
  const double q0 = q_of(T);
  const int n = (int)std::lround(t / o.dt);
  integrate(o, T, Tp, n);
  return std::log(q_of(T) / q0) / (n * o.dt);
}
} // namespace

TEST_CASE("q is linear in a small tension deviation", "[analytic][tension]") {
  // Near the equilateral triangle q is linear in eps: doubling the
  // deviation doubles q to O(eps) (here 1e-6 relative).
  const double Ta[3] = {1 + 1e-6, 1 - 0.3e-6, 1 - 0.7e-6};
  const double Tb[3] = {1 + 2e-6, 1 - 0.6e-6, 1 - 1.4e-6};
  CHECK(q_of(Tb) / q_of(Ta) == Approx(2.0).epsilon(1e-5));
  const double Te[3] = {1, 1, 1};
  CHECK(q_of(Te) < 1e-15);
}

TEST_CASE("law power: small-q growth rate of q is n, at any tension scale",
          "[analytic][tension]") {
  // T_i = Tbar (1 + eps_i), sum eps = 0, Tbar fixed by the conserved
  // perimeter.  f(T_i) = Tbar (1 + eps_i)^n = Tbar (1 + n eps_i + O(eps^2)),
  // and the mean of f is Tbar (1 + O(eps^2)), so
  //   Tbar d eps_i / dt = Tbar n eps_i   =>   eps_i ~ e^{n t},
  // the deviation pattern keeps its shape, and q (linear in eps) grows at
  // rate n (eq:q-dyn, c_q = n at small q).  Explicit Euler multiplies eps by
  // (1 + n dt) per step: the measured rate is ln(1 + n dt) / dt, within
  // n^2 dt / 2 of n; the O(eps) nonlinearity adds ~1e-5 relative.
  tdv_tension_opts o = tdv_tension_opts_default();
  o.law = TDV_LAW_POWER;
  o.dt = 1e-4;
  for (double n : {2.0, 4.0, 6.0}) {
    o.n = n;
    for (double Tbar : {1.0, 3.0}) {
      const double rate = q_rate(o, Tbar, 1e-6, 0.5);
      CHECK(rate == Approx(std::log1p(n * o.dt) / o.dt).epsilon(1e-4));
      CHECK(std::fabs(rate - n) <= n * n * o.dt);
    }
  }
}

TEST_CASE("law power_cutoff: small-q growth rate n - (n+1) cutoff = 2.5 at T = 1",
          "[analytic][tension]") {
  // g(T) = T^n - c T^{n+1}, g(1 + eps) = g(1) + g'(1) eps + O(eps^2) with
  // g'(1) = n - (n + 1) c = 4 - 5 (0.3) = 2.5 (reference_code.md A3); the
  // mean subtraction removes g(1), so eps_i ~ e^{2.5 t} as above.
  tdv_tension_opts o = tdv_tension_opts_default();
  o.dt = 1e-4;
  const double rate = q_rate(o, 1.0, 1e-6, 0.5);
  CHECK(rate == Approx(std::log1p(2.5 * o.dt) / o.dt).epsilon(1e-4));
  CHECK(std::fabs(rate - 2.5) <= 2.5 * 2.5 * o.dt);
  // At T = 2 the slope is g'(2) = 4 (8) - 5 (0.3)(16) = 8, the law not
  // being scale-free: g'(T) = n T^{n-1} - (n+1) c T^n.
  const double r2 = q_rate(o, 2.0, 1e-6, 0.1);
  CHECK(r2 == Approx(std::log1p(8.0 * o.dt) / o.dt).epsilon(1e-4));
}

TEST_CASE("passive tension decays exponentially, to O(dt)", "[analytic][tension]") {
  // dTp/dt = -k Tp: Euler gives Tp_0 (1 - k dt)^N exactly, and
  // (1 - k dt)^{t/dt} = e^{-k t} (1 - k^2 t dt / 2 + O(dt^2)), so the
  // relative error against the exponential is k^2 t dt / 2 and halves with dt.
  tdv_tension_opts o = tdv_tension_opts_default();
  const double t = 0.5, k = o.rate, Tp0 = 0.2;
  double err_prev = 0;
  for (double dt : {1e-3, 5e-4, 2.5e-4}) {
    o.dt = dt;
    double T[3] = {1, 1, 1}, Tp[3] = {Tp0, 0.1, 0};
    const int n = (int)std::lround(t / dt);
    integrate(o, T, Tp, n);
    CHECK(Tp[0] == Approx(Tp0 * std::pow(1 - k * dt, n)).epsilon(1e-12));
    CHECK(Tp[2] == 0.0);
    const double rel = std::fabs(Tp[0] / (Tp0 * std::exp(-k * t)) - 1);
    CHECK(rel == Approx(k * k * t * dt / 2).epsilon(0.05));
    if (err_prev > 0) CHECK(err_prev / rel == Approx(2.0).epsilon(0.05));
    err_prev = rel;
    // The perimeter of the total tension is kept while Tp decays.
    CHECK(T[0] + T[1] + T[2] == Approx(3.0).epsilon(1e-14));
  }
}

TEST_CASE("source: the edge along the source axis grows relative to the others",
          "[analytic][tension]") {
  // Equilateral unit triangle, law power (no feedback at equal T), source
  // N_S = s N(a) with edge 0 along a: dT = s (1, -1/2, -1/2) at t = 0
  // (tdv_tension_rhs unit test), so T0 - T1 = (3/2) s t + O(t^2) early on,
  // after which feedback amplifies the deviation (rate n = 4) while edges 1
  // and 2 stay equal by symmetry.
  tdv_tension_opts o = tdv_tension_opts_default();
  o.law = TDV_LAW_POWER;
  o.source_strength = 0.1;
  o.source_angle = 0.7;
  o.dt = 1e-4;
  double T[3] = {1, 1, 1}, Tp[3] = {0, 0, 0};
  integrate(o, T, Tp, 10);  // t = 1e-3
  CHECK((T[0] - T[1]) == Approx(1.5 * 0.1 * 1e-3).epsilon(1e-2));
  integrate(o, T, Tp, 4990);  // t = 0.5
  CHECK(T[0] > T[1]);
  CHECK(T[1] == Approx(T[2]).epsilon(1e-12));
  // Faster than the source alone: feedback amplifies.
  CHECK(T[0] - T[1] > 1.5 * 0.1 * 0.5);
  CHECK(T[0] + T[1] + T[2] == Approx(3.0).epsilon(1e-14));
  // Without the source nothing happens.
  tdv_tension_opts o0 = o;
  o0.source_strength = 0;
  double U[3] = {1, 1, 1}, Up[3] = {0, 0, 0};
  integrate(o0, U, Up, 100);
  CHECK((U[0] == 1.0 && U[1] == 1.0 && U[2] == 1.0));
}
