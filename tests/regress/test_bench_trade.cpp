// The speed/accuracy trade of `tdv bench --trade` (core_c/bench/bench_trade.c):
// the order fit and the Pareto front on inputs with known answers, then one
// quick trade of a small lattice: trade.csv has exactly its columns, the
// finest setting's error against itself is 0, the errors fall with dt at
// the order fitted to them, and trade_seeds.csv compares the seeds' means.  Nothing about time is asserted beyond "a
// positive finite CPU time was written".
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

extern "C" {
#include "bench_trade.h"
}
#include "program.h"

namespace {

double number(const std::string &s) { return tdvt::cell_number(s); }

}  // namespace

TEST_CASE("trade fit: err = C (h^p - h_ref^p) gives back p and C", "[regress][bench]") {
  const double h[] = {0.01, 0.005, 0.0025, 0.00125}, h_ref = 0.00125;
  for (double p_true : {0.5, 1.0, 2.0}) {
    double err[4], p, c, rms;
    for (int i = 0; i < 4; i++) err[i] = 3.0 * (std::pow(h[i], p_true) - std::pow(h_ref, p_true));
    INFO("p = " << p_true);
    // the point at h_ref (error 0) is not used
    CHECK(tdv_bench_trade_fit(4, h, err, h_ref, &p, &c, &rms) == 3);
    // p lies on the scan's grid of 0.001, so the fit is exact to round-off
    CHECK(p == Approx(p_true).margin(1e-9));
    CHECK(c == Approx(3.0).epsilon(1e-9));
    CHECK(rms < 1e-9);
  }
  double err[2] = {1e-3, 0}, p, c, rms;
  CHECK(tdv_bench_trade_fit(2, h, err, h_ref, &p, &c, &rms) == 1);
  CHECK(std::isnan(p));
  CHECK(std::isnan(c));
}

TEST_CASE("trade Pareto front: the points nothing beats in cost and error", "[regress][bench]") {
  //            0    1    2    3    4    5 (err 0: left out)  6 (= 1, later)
  const double cost[] = {1.0, 2.0, 3.0, 2.5, 4.0, 0.5, 2.0};
  const double err[] = {0.5, 0.1, 0.2, 0.05, 0.05, 0.0, 0.1};
  int front[7];
  const int n = tdv_bench_trade_pareto(7, cost, err, front);
  // 2 is beaten by 1 (cheaper, smaller error), 4 by 3 (cheaper, same
  // error), 6 ties 1 and comes later.
  REQUIRE(n == 3);
  CHECK(front[0] == 0);
  CHECK(front[1] == 1);
  CHECK(front[2] == 3);
}

TEST_CASE("tdv bench --trade --quick: columns, zero self-error, errors fall with dt",
          "[regress][bench]") {
  char tmpl[] = "/tmp/tdv_test_bench_trade_XXXXXX";
  REQUIRE(mkdtemp(tmpl) != nullptr);
  const std::string dir = tmpl, scene = dir + "/small.ini";
  {  // about 100 cells, half a tau: the quick trade in seconds
    std::ofstream f(scene);
    f << "[run]\nseed = 1\nduration = 0.5\ndt = 0.005\noutput_every = 5\n"
         "[initial]\nkind = lattice\nnx = 14\nny = 10\n";
  }
  // One trade feeds every check below (no SECTIONs: Catch2 would rerun it).
  REQUIRE(tdv_bench_trade(dir.c_str(), scene.c_str(), 1) == 0);
  const tdvt::csv_text c = tdvt::read_csv_text(dir + "/trade.csv");
  CHECK(c.header ==
        "knob,value,cpu_s,err_q,err_N,err_aspect_ratio,err_elongation,err_t1_total,"
        "first_divergent_step,run.dt,flatten.gtol,geometry.predicates,"
        "geometry.constructions,flatten.relax");
  // reference, 4 dt, 4 gtol, 4 geometry, 2 relax, a 4 x 4 grid
  REQUIRE(c.rows.size() == 1 + 4 + 4 + 4 + 2 + 16);
  std::map<double, double> err_dt;  // dt -> err_aspect_ratio of the dt sweep
  for (const auto &r : c.rows) {
    REQUIRE(r.size() == 14);
    const double cpu = number(r[2]);
    CHECK(std::isfinite(cpu));
    CHECK(cpu > 0);
    for (int k = 3; k < 8; k++) CHECK(number(r[k]) >= 0);
    if (r[0] == "run.dt") err_dt[number(r[1])] = number(r[5]);
  }
  // The first row is the finest setting run again: the same bits, so every
  // error is exactly 0 and its T1 sequence never departs.
  const auto &ref = c.rows[0];
  CHECK(ref[0] == "reference");
  for (int k = 3; k < 9; k++) CHECK(number(ref[k]) == 0);
  CHECK(ref[9] == "0.00125");
  CHECK(ref[10] == "1e-10");
  CHECK(ref[11] == "exact");
  CHECK(ref[12] == "exact");

  // The dt sweep: errors fall monotonically as dt falls ...
  REQUIRE(err_dt.size() == 4);
  const double h[] = {0.01, 0.005, 0.0025};
  CHECK(err_dt[0.01] > err_dt[0.005]);
  CHECK(err_dt[0.005] > err_dt[0.0025]);
  CHECK(err_dt[0.0025] > 0);
  // ... as one power law, err = C (dt^p - dt_ref^p).  An explicit Euler step
  // with flips decided once a step is first order; on this scene the fit gives
  // p ~ 0.5 (the error is the largest over the sample times of a quantity
  // that discrete flips move), so the order is bounded loosely, [0.25, 2].
  // The margin: each point within a factor 1.25 of the fit.  For three
  // points equally spaced in log dt the least-squares residual of the middle
  // one is (ln 2 / 3) times the change of the local order between the two
  // halves of the sweep, so 1.25 fails as soon as that change reaches
  // 3 ln 1.25 / ln 2 = 0.97 (a first-order half beside a second-order or a
  // flat one); the fit's residuals on this scene are ~5 % (RMS log residual
  // 0.05), a quarter of the margin.
  const double e[] = {err_dt[0.01], err_dt[0.005], err_dt[0.0025]};
  double p, cc, rms;
  REQUIRE(tdv_bench_trade_fit(3, h, e, 0.00125, &p, &cc, &rms) == 3);
  CHECK(p >= 0.25);
  CHECK(p <= 2.0);
  for (int i = 0; i < 3; i++) {
    const double fit = cc * (std::pow(h[i], p) - std::pow(0.00125, p));
    INFO("dt = " << h[i] << " err " << e[i] << " fit " << fit);
    CHECK(std::fabs(std::log(e[i] / fit)) < std::log(1.25));
  }

  const tdvt::csv_text o = tdvt::read_csv_text(dir + "/trade_order.csv");
  CHECK(o.header ==
        "quantity,order,coefficient,rms_log_residual,points,err_at_scene_dt,"
        "seed_spread,err_over_spread,order_of_mean,rms_log_residual_of_mean");
  CHECK(o.rows.size() == 5);
  // The mean over the quick trade's 3 seeds at each dt against their mean
  // at the least dt: that dt's rows are exactly 0 (the same runs); every
  // error of the mean is at most a single trajectory's (|mean d| <=
  // mean |d| at every sample time, the same denominator), which rounding to
  // four digits keeps; the coarsest dt moves the mean aspect_ratio.
  const tdvt::csv_text sd = tdvt::read_csv_text(dir + "/trade_seeds.csv");
  CHECK(sd.header ==
        "quantity,run.dt,seeds,t_worst,err_of_mean,standard_error,err_over_standard_error,"
        "err_single");
  REQUIRE(sd.rows.size() == 5 * 4);
  for (const auto &r : sd.rows) {
    INFO(r[0] << " dt " << r[1]);
    REQUIRE(r.size() == 8);
    CHECK(number(r[2]) == 3);
    const double err = number(r[4]), se = number(r[5]), single = number(r[7]);
    CHECK(std::isfinite(se));
    CHECK(se >= 0);
    CHECK(err <= single);
    if (r[1] == "0.00125") {
      for (int k = 4; k < 8; k++) CHECK(number(r[k]) == 0);
    } else {
      CHECK(number(r[3]) > 0);
      CHECK(number(r[3]) <= 0.5 + 1e-12);
    }
    if (r[0] == "aspect_ratio" && r[1] == "0.01") CHECK(err > 0);
  }
  const std::string png = tdvt::slurp(dir + "/trade.png");
  REQUIRE(png.size() > 8);
  CHECK(png.substr(1, 3) == "PNG");
  CHECK(!tdvt::slurp(dir + "/trade.md").empty());
  std::filesystem::remove_all(dir);
}
