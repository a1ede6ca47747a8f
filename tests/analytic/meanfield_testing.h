// meanfield_testing.h -- what the test_meanfield_*.cpp files share: the C
// headers, adaptive quadrature of a lambda (GSL qags, the independent
// reference the library's fixed rules are checked against), output times
// and rows, and scratch files.
#ifndef TDV_MEANFIELD_TESTING_H
#define TDV_MEANFIELD_TESTING_H

#include <catch2/catch.hpp>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

extern "C" {
#include "tdv/tdv_meanfield.h"
}

#include "scratch.h"

namespace mft {

const double kPi = 3.14159265358979323846;
const double kLn3 = 1.09861228866810969139524523692;

// int_a^b f by GSL adaptive quadrature (qag, 61-point Gauss-Kronrod, then
// qags if that fails; qagp with the given interior breakpoints), to
// relative epsrel; fails the test when GSL does.
inline double quad(const std::function<double(double)> &f, double a, double b,
                   std::vector<double> breaks = {}, double epsrel = 1e-12) {
  gsl_set_error_handler_off();
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(2000);
  gsl_function F;
  F.function = [](double x, void *p) {
    return (*static_cast<std::function<double(double)> *>(p))(x);
  };
  F.params = const_cast<std::function<double(double)> *>(&f);
  double val = 0.0, abserr = 0.0;
  int st;
  if (breaks.empty()) {
    st = gsl_integration_qag(&F, a, b, 0.0, epsrel, 2000, GSL_INTEG_GAUSS61, w, &val, &abserr);
    // boundary layers (lambda -> -inf) need qags' extrapolation
    if (st != GSL_SUCCESS) st = gsl_integration_qags(&F, a, b, 0.0, epsrel, 2000, w, &val, &abserr);
  } else {
    std::vector<double> pts{a};
    for (double x : breaks)
      if (x > a && x < b) pts.push_back(x);
    pts.push_back(b);
    st = gsl_integration_qagp(&F, pts.data(), pts.size(), 0.0, epsrel, 2000, w, &val, &abserr);
  }
  gsl_integration_workspace_free(w);
  // roundoff-limited results are still accurate to far better than tested
  if (st != GSL_SUCCESS && st != GSL_EROUND) FAIL("qags: " << gsl_strerror(st));
  return val;
}

// H(N) = N^{-1} int_0^N h for the exact h, from its Fourier form
// (4/pi) sum (-1)^k N^{2k(k+1)} / (2k+1) integrated term by term:
// (4/pi) sum (-1)^k N^{2k(k+1)} / ((2k+1)(2k(k+1)+1)); converges for N <= 0.9.
inline double H_series(double N) {
  double sum = 0.0;
  for (int k = 0; k < 200; k++) {
    const double e = 2.0 * k * (k + 1);
    sum += (k % 2 ? -1.0 : 1.0) * std::pow(N, e) / ((2 * k + 1) * (e + 1));
  }
  return 4.0 / kPi * sum;
}

// A default scene (every key at its documented default, seed 1).
inline tdv_meanfield_scene scene() {
  tdv_meanfield_scene s;
  tdv_meanfield_scene_default(&s);
  s.seed = 1;
  return s;
}

// Rows of a scene at its own output times (tdv_meanfield_run).
inline std::vector<tdv_meanfield_row> solve(const tdv_meanfield_scene &s) {
  const tdv_idx n = tdv_meanfield_time_count(&s);
  std::vector<double> t(n);
  std::vector<tdv_meanfield_row> rows(n);
  tdv_meanfield_times(&s, t.data(), n);
  tdv_err err = {};
  const tdv_status st = tdv_meanfield_run(&s, t.data(), n, rows.data(), &err);
  INFO(err.msg);
  REQUIRE(st == TDV_OK);
  return rows;
}

// A scratch file (tdvt::scratch) holding text.
inline std::string scratch(const std::string &name, const std::string &text) {
  const std::string path = tdvt::scratch(name);
  FILE *f = std::fopen(path.c_str(), "w");
  REQUIRE(f != nullptr);
  std::fputs(text.c_str(), f);
  std::fclose(f);
  return path;
}

}  // namespace mft

#endif
