// `tdv report` on tiny synthetic sweeps: sweep.ini, summary.csv and
// hand-written series.csv files whose tables, correlation, slopes and
// fits are known in closed form (derived below, beside each check); runs
// that failed or do not fit are left out and counted; bad folders exit 2.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

extern "C" {
#include "tdv/tdv_meanfield.h"
}
#include "program.h"
#include "scratch.h"

namespace {

namespace fs = std::filesystem;
using tdvt::slurp;

std::string fresh(const std::string &name) {
  const std::string dir = tdvt::scratch(name);
  fs::remove_all(dir);
  fs::create_directories(dir + "/runs");
  return dir;
}

// A run scene of 9 lines (the sweep and report sections follow it).
const std::string kScene = "[run]\nseed = 1\nduration = 0.4\noutput_every = 10\n[initial]\n"
                           "nx = 8\nny = 6\n[output]\npictures = 0\n";

void write_summary(const std::string &dir, const std::vector<std::pair<std::string, int>> &runs) {
  std::ofstream f(dir + "/summary.csv");
  f << "point,replicate,seed,status,message\n";
  for (const auto &r : runs) {
    const auto cut = r.first.find("_r");
    f << r.first.substr(0, cut) << "," << r.first.substr(cut + 2) << ",1," << r.second
      << ",\"a, \"\"message\"\"\"\n";
  }
}

// The rows of a CSV file as maps from column name to text.
std::vector<std::map<std::string, std::string>> table_of(const std::string &path) {
  std::vector<std::map<std::string, std::string>> rows;
  std::istringstream in(slurp(path));
  std::string line;
  std::vector<std::string> names;
  auto split = [](const std::string &l) {
    std::vector<std::string> f;
    std::stringstream ss(l);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    return f;
  };
  if (std::getline(in, line)) names = split(line);
  while (std::getline(in, line)) {
    const auto f = split(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < names.size() && i < f.size(); i++) row[names[i]] = f[i];
    rows.push_back(row);
  }
  return rows;
}

double num(const std::map<std::string, std::string> &row, const std::string &key) {
  const auto it = row.find(key);
  REQUIRE(it != row.end());
  return std::stod(it->second);
}

// eq:total-CE with the paper's fit h = 3/2 - N/2, so H(N) = 3/2 - N/4, and
// sigma_phi = pi/5: a = 3^{N H(N) / (2 sigma^2)} (docs/meanfield.md §3.3, §3.7).
double total_ce_fit(double N) {
  const double sigma = M_PI / 5;
  return std::pow(3.0, N * (1.5 - N / 4) / (2 * sigma * sigma));
}


// The series of a total-strain run: rows at t = 0, 0.1, .., 0.4; the
// window 0.2-0.3 holds a + 0.01 and a - 0.01 (mean a), the peak a + 0.01,
// the last row 1; elongation 1.2 throughout.
void strain_series(const std::string &dir, const std::string &run, double q0, double N0, double a) {
  fs::create_directories(dir + "/runs/" + run);
  std::ofstream f(dir + "/runs/" + run + "/series.csv");
  f.precision(17);
  const double ar[5] = {1, 1.05, a + 0.01, a - 0.01, 1};
  f << "step,t,q,N,aspect_ratio,elongation\n";
  for (int k = 0; k < 5; k++)
    f << 10 * k << "," << 0.1 * k << "," << q0 + 0.01 * k << "," << N0 * (1 - 0.2 * k) << ","
      << ar[k] << ",1.2\n";
}

} // namespace

TEST_CASE("report total_strain: tables, correlation, slopes, q-dependence; a failed point left out",
          "[regress][report]") {
  const std::string dir = fresh("strain");
  std::ofstream(dir + "/sweep.ini") << kScene << "[sweep]\ninitial.rho = 0.5, 0.6, 0.7, 0.8, 0.9\n"
                                    << "replicates = 2\n[report]\nkind = total_strain\n"
                                    << "window_start = 0.2\nwindow_end = 0.3\n";
  // Points 0-3: N(0), q(0) not collinear; ln a = 0.1 + N + 0.5 q exactly,
  // so the least squares of the q-dependence is cN = 1, cq = 0.5.  The
  // two replicates' windows are a + d and a - d: their mean is a.
  const double N0[4] = {0.2, 0.4, 0.6, 0.8}, q0[4] = {0.30, 0.25, 0.40, 0.35};
  double a[4];
  for (int p = 0; p < 4; p++) {
    a[p] = std::exp(0.1 + N0[p] + 0.5 * q0[p]);
    const std::string name = "p" + std::to_string(p);
    strain_series(dir, name + "_r0", q0[p], N0[p], a[p] + 0.003 * (p + 1));
    strain_series(dir, name + "_r1", q0[p], N0[p], a[p] - 0.003 * (p + 1));
  }
  // Point 4: one run failed, the other never ran (no series).
  strain_series(dir, "p4_r0", 0.3, 0.5, 2.0);
  write_summary(dir, {{"p0_r0", 0}, {"p0_r1", 0}, {"p1_r0", 0}, {"p1_r1", 0}, {"p2_r0", 0},
                      {"p2_r1", 0}, {"p3_r0", 0}, {"p3_r1", 0}, {"p4_r0", 1}, {"p4_r1", -1}});
  const tdvt::run_result r = tdvt::run_tdv("report " + dir + " --out " + dir + "/out", dir + "/io");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("total_strain: 8 of 10 runs used, 2 left out") != std::string::npos);
  const std::string md = slurp(dir + "/out/report.md");
  CHECK(md.find("Runs used: 8 of 10; left out: 2.") != std::string::npos);
  CHECK(md.find("`p4_r0`: exit status 1") != std::string::npos);
  CHECK(md.find("`p4_r1`: not run") != std::string::npos);
  CHECK(md.find("cN = 1.000 +- 0.000, cq = 0.500 +- 0.000") != std::string::npos);
  // One point a bin of N(0): its own a, prediction and log ratio.
  for (int p = 0; p < 4; p++) {
    char row[160];
    std::snprintf(row, sizeof row, "| %.1f-%.1f | 1 | %.3f | %.3f | %.3f |", 0.2 * (p + 1), 0.2 * (p + 2),
                  std::exp(0.1 + N0[p] + 0.5 * q0[p]), total_ce_fit(N0[p]),
                  (0.1 + N0[p] + 0.5 * q0[p]) / std::log(total_ce_fit(N0[p])));
    CHECK(md.find(row) != std::string::npos);
  }

  const auto points = table_of(dir + "/out/total_strain_points.csv");
  REQUIRE(points.size() == 4);
  for (int p = 0; p < 4; p++) {
    INFO("point " << p);
    CHECK(points[p].at("point") == "p" + std::to_string(p));
    CHECK(num(points[p], "a_window") == Approx(a[p]).epsilon(1e-13));
    CHECK(num(points[p], "a_peak") == Approx(a[p] + 0.01).epsilon(1e-13));
    CHECK(num(points[p], "a_final") == 1.0);
    CHECK(num(points[p], "elongation2_window") == Approx(1.44).epsilon(1e-14));
    CHECK(num(points[p], "q_init") == q0[p]);
    CHECK(num(points[p], "N_init") == N0[p]);
    CHECK(num(points[p], "a_pred_fit") == Approx(total_ce_fit(N0[p])).epsilon(1e-9));
  }
  CHECK(table_of(dir + "/out/total_strain_runs.csv").size() == 8);

  // Pearson r, least squares y = c + b x, the slope of ln y on ln x through
  // the origin and the mean ratio, from their definitions.
  double x[4], mx = 0, my = 0, sxy = 0, sxx = 0, syy = 0, lxy = 0, lxx = 0, ratio = 0;
  for (int p = 0; p < 4; p++) x[p] = total_ce_fit(N0[p]), mx += x[p] / 4, my += a[p] / 4;
  for (int p = 0; p < 4; p++) {
    sxy += (x[p] - mx) * (a[p] - my);
    sxx += (x[p] - mx) * (x[p] - mx);
    syy += (a[p] - my) * (a[p] - my);
    lxy += std::log(x[p]) * std::log(a[p]);
    lxx += std::log(x[p]) * std::log(x[p]);
    ratio += a[p] / x[p] / 4;
  }
  const auto stats = table_of(dir + "/out/total_strain_stats.csv");
  REQUIRE(stats.size() == 8);
  const auto &w = stats[0];
  CHECK(w.at("measure") == "a_window");
  CHECK(w.at("prediction") == "fit");
  CHECK(num(w, "points") == 4);
  CHECK(num(w, "pearson_r") == Approx(sxy / std::sqrt(sxx * syy)).epsilon(1e-9));
  CHECK(num(w, "slope") == Approx(sxy / sxx).epsilon(1e-9));
  CHECK(num(w, "intercept") == Approx(my - sxy / sxx * mx).epsilon(1e-9));
  CHECK(num(w, "log_slope0") == Approx(lxy / lxx).epsilon(1e-9));
  CHECK(num(w, "mean_ratio") == Approx(ratio).epsilon(1e-9));
  CHECK(fs::file_size(dir + "/out/total_strain.png") > 10000);
}

TEST_CASE("report traces: mean and spread of the realizations, the mean field from their start",
          "[regress][report]") {
  const std::string dir = fresh("traces");
  std::ofstream(dir + "/sweep.ini") << kScene << "[sweep]\nreplicates = 3\n[report]\n"
                                    << "kind = traces\nwindow_start = 0.2\nwindow_end = 0.4\n";
  // Two realizations of q = 0.3 and 0.5, T1 rate 1 and 3 (means 0.4 and 2,
  // sample sd 0.1 sqrt 2 and sqrt 2), N = 0.5, q_reset 0.35 and 0.37 (q0 =
  // 0.36); a third at other times, left out.
  for (int r = 0; r < 3; r++) {
    const std::string run = dir + "/runs/p0_r" + std::to_string(r);
    fs::create_directories(run);
    std::ofstream f(run + "/series.csv");
    f.precision(17);
    f << "step,t,q,N,aspect_ratio,t1_rate,t1_cycles,q_reset\n";
    for (int k = 0; k <= 8; k++)
      f << k << "," << (r == 2 ? 0.06 : 0.05) * k << "," << (r ? 0.5 : 0.3) << ",0.5,1,"
        << (r ? 3 : 1) << ",10," << (r ? 0.37 : 0.35) << "\n";
  }
  write_summary(dir, {{"p0_r0", 0}, {"p0_r1", 0}, {"p0_r2", 0}});
  const tdvt::run_result r = tdvt::run_tdv("report " + dir + " --out " + dir + "/out", dir + "/io");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("traces: 2 of 3 runs used, 1 left out") != std::string::npos);
  CHECK(slurp(dir + "/out/report.md").find("`p0_r2`: row 2 at t = 0.059999999999999998") !=
        std::string::npos);
  const auto rows = table_of(dir + "/out/traces.csv");
  REQUIRE(rows.size() == 9);
  // The mean field from q(0) = 0.4, N(0) = 0.5, q0 = 0.36, at the same times.
  tdv_meanfield_scene mf;
  tdv_meanfield_scene_default(&mf);
  mf.q_init = 0.4;
  mf.N_init = 0.5;
  mf.q0 = 0.36;
  mf.duration = 0.4;
  mf.output_dt = 0.05;
  std::vector<double> t(9);
  std::vector<tdv_meanfield_row> model(9);
  for (int k = 0; k < 9; k++) t[k] = std::stod(rows[k].at("t"));
  REQUIRE(tdv_meanfield_ode(&mf, t.data(), 9, model.data(), nullptr) == TDV_OK);
  for (int k = 0; k < 9; k++) {
    INFO("row " << k);
    CHECK(num(rows[k], "runs") == 2);
    CHECK(num(rows[k], "q_mean") == Approx(0.4).epsilon(1e-15));
    CHECK(num(rows[k], "q_sd") == Approx(0.1 * std::sqrt(2.0)).epsilon(1e-14));
    CHECK(num(rows[k], "N_sd") == 0.0);
    CHECK(num(rows[k], "t1_rate_mean") == 2.0);
    CHECK(num(rows[k], "t1_rate_sd") == Approx(std::sqrt(2.0)).epsilon(1e-15));
    CHECK(num(rows[k], "q0") == Approx(0.36).epsilon(1e-15));
    CHECK(num(rows[k], "q_mf") == model[k].q);
    CHECK(num(rows[k], "N_mf") == model[k].N);
    CHECK(num(rows[k], "aspect_ratio_mf") == model[k].aspect_ratio);
  }
  CHECK(fs::file_size(dir + "/out/traces.png") > 10000);
}

TEST_CASE("report source: steady order, strain rate and the source convention",
          "[regress][report]") {
  const std::string dir = fresh("source");
  std::ofstream(dir + "/sweep.ini") << kScene << "[source]\nstrength = 0\n[sweep]\n"
                                    << "source.strength = 0, 0.2\nreplicates = 2\n[report]\nkind = source\n";
  // N = 0.1 and 0.3 over the default window (2.25-2.45); aspect_ratio =
  // e^{rate t} and elongation e^{rate t / 2}: the fitted slopes over
  // 0.5-1.5 are rate and rate / 2 exactly.  The two replicates' axes are
  // 0.1 + 0.14 and 0.1 - 0.14 + pi: as axes their mean is 0.1 (as numbers
  // it would be 0.1 + pi/2) and their spread sqrt(-2 ln cos 0.28) / 2.
  const double N[2] = {0.1, 0.3}, rate[2] = {0.05, 0.4};
  for (int p = 0; p < 2; p++)
    for (int rep = 0; rep < 2; rep++) {
      const std::string run = dir + "/runs/p" + std::to_string(p) + "_r" + std::to_string(rep);
      fs::create_directories(run);
      std::ofstream f(run + "/series.csv");
      f.precision(17);
      f << "step,t,q,N,theta,aspect_ratio,elongation,t1_cycles,q_reset\n";
      for (int k = 0; k <= 25; k++)
        f << 10 * k << "," << 0.1 * k << ",0.4," << N[p] << "," << (rep ? 0.1 - 0.14 + M_PI : 0.24)
          << "," << std::exp(rate[p] * 0.1 * k) << "," << std::exp(0.5 * rate[p] * 0.1 * k)
          << ",5,0.36\n";
    }
  write_summary(dir, {{"p0_r0", 0}, {"p0_r1", 0}, {"p1_r0", 0}, {"p1_r1", 0}});
  const tdvt::run_result r = tdvt::run_tdv("report " + dir + " --out " + dir + "/out", dir + "/io");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto rows = table_of(dir + "/out/source.csv");
  REQUIRE(rows.size() == 2);
  // The weak-source formula with [source] strength 0.2 in the run's
  // (tension) convention: the N_S of eq:n_dot_biased is 0.4.
  tdv_meanfield_scene mf;
  tdv_meanfield_scene_default(&mf);
  mf.q0 = 0.36;
  mf.has_source = 1;
  mf.source_strength = 0.4;
  double weak = 0;
  REQUIRE(tdv_meanfield_weak_source(&mf, &weak, nullptr) == TDV_OK);
  for (int p = 0; p < 2; p++) {
    INFO("point " << p);
    CHECK(num(rows[p], "source.strength") == (p ? 0.2 : 0.0));
    CHECK(num(rows[p], "N_star_mean") == Approx(N[p]).epsilon(1e-15));
    CHECK(num(rows[p], "strain_rate_mean") == Approx(rate[p]).epsilon(1e-9));
    CHECK(num(rows[p], "elongation_rate_mean") == Approx(rate[p] / 2).epsilon(1e-9));
    CHECK(num(rows[p], "theta_mean") == Approx(0.1).epsilon(1e-12));
    CHECK(num(rows[p], "theta_sd") == Approx(0.5 * std::sqrt(-2 * std::log(std::cos(0.28)))).epsilon(1e-9));
    CHECK(num(rows[p], "q_star_mean") == Approx(0.4).epsilon(1e-15));
    CHECK(num(rows[p], "q0") == Approx(0.36).epsilon(1e-15));
    CHECK(num(rows[p], "N_weak_source") == Approx(p ? weak : 0.0).epsilon(1e-12));
  }
  const std::string md = slurp(dir + "/out/report.md");
  CHECK(md.find("`convention = tension`") != std::string::npos);
  CHECK(fs::file_size(dir + "/out/source.png") > 10000);
}

TEST_CASE("report isogonal: the mean field at the runs' measured isogonal strain",
          "[regress][report]") {
  const std::string dir = fresh("isogonal");
  std::ofstream(dir + "/sweep.ini") << kScene << "[sweep]\ninitial.shear = 0.1, 0.2, 0.3\n[report]\n"
                                    << "kind = isogonal\nx = initial.shear\n";
  // iso_strain 0.04 and 0.08 over the window, its axis 1.5 (pi/2 - 0.07);
  // N 0.06 and 0.12 along theta 1.5.  A third point at U = 0.3 lowers the
  // threshold 0.6 - 0.6 U to 0.42 < q0 = 0.45 (its q_reset): past the
  // closure's range, so no mean field there, said in report.md.
  const double U[3] = {0.04, 0.08, 0.3};
  for (int p = 0; p < 3; p++) {
    const std::string run = dir + "/runs/p" + std::to_string(p) + "_r0";
    fs::create_directories(run);
    std::ofstream f(run + "/series.csv");
    f.precision(17);
    f << "step,t,q,N,theta,aspect_ratio,elongation,t1_cycles,q_reset,iso_strain,iso_angle\n";
    for (int k = 0; k <= 25; k++)
      f << 10 * k << "," << 0.1 * k << ",0.4," << 1.5 * U[p] << ",1.5," << std::exp(-0.1 * k)
        << "," << std::exp(-0.05 * k) << ",5," << (p == 2 ? 0.45 : 0.36) << "," << U[p] << ",1.5\n";
  }
  write_summary(dir, {{"p0_r0", 0}, {"p1_r0", 0}, {"p2_r0", 0}});
  const tdvt::run_result r = tdvt::run_tdv("report " + dir + " --out " + dir + "/out", dir + "/io");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto rows = table_of(dir + "/out/isogonal.csv");
  REQUIRE(rows.size() == 3);
  CHECK(rows[2].at("N_mf") == "nan");
  CHECK(num(rows[2], "N_star_mean") == Approx(0.45).epsilon(1e-14));
  CHECK(slurp(dir + "/out/report.md").find("x = 0.3: no mean field: meanfield: isogonal: U = 0.3") !=
        std::string::npos);
  for (int p = 0; p < 2; p++) {
    tdv_meanfield_scene mf;
    tdv_meanfield_scene_default(&mf);
    mf.q0 = 0.36;
    mf.has_isogonal = 1;
    mf.iso_U = U[p];
    tdv_meanfield_isogonal fp;
    REQUIRE(tdv_meanfield_isogonal_steady(&mf, U[p], &fp, nullptr) == TDV_OK);
    INFO("point " << p);
    CHECK(num(rows[p], "U") == Approx(U[p]).epsilon(1e-15));
    CHECK(num(rows[p], "iso_angle_mean") == Approx(1.5).epsilon(1e-14));
    CHECK(num(rows[p], "N_star_mean") == Approx(1.5 * U[p]).epsilon(1e-14));
    CHECK(num(rows[p], "strain_rate_mean") == Approx(-1.0).epsilon(1e-9));
    CHECK(num(rows[p], "N_mf") == Approx(fp.N).epsilon(1e-12));
    CHECK(num(rows[p], "strain_rate_mf") == Approx(2 * fp.strain_rate).epsilon(1e-12));
  }
  CHECK(fs::file_size(dir + "/out/isogonal.png") > 10000);
}

TEST_CASE("report: bad folders exit 2, too few runs exit 1", "[regress][report]") {
  const std::string dir = fresh("bad");
  tdvt::run_result r = tdvt::run_tdv("report " + dir + "/nope --out " + dir + "/out", dir + "/io");
  CHECK(r.status == 2);
  r = tdvt::run_tdv("report " + dir + " --out " + dir + "/out", dir + "/io");
  CHECK(r.status == 2); // no sweep.ini
  CHECK(r.err.find(dir + "/sweep.ini") != std::string::npos);
  std::ofstream(dir + "/sweep.ini") << kScene << "[sweep]\nreplicates = 2\n";
  r = tdvt::run_tdv("report " + dir + " --out " + dir + "/out", dir + "/io");
  CHECK(r.status == 2);
  CHECK(r.err.find("no [report] section") != std::string::npos);
  std::ofstream(dir + "/sweep.ini") << kScene << "[sweep]\nreplicates = 2\n[report]\nkind = traces\n";
  write_summary(dir, {{"p0_r0", 1}, {"p0_r1", 3}});
  r = tdvt::run_tdv("report " + dir + " --out " + dir + "/out", dir + "/io");
  CHECK(r.status == 1);
  CHECK(r.err.find("no point with a finished run") != std::string::npos);
  r = tdvt::run_tdv("report " + dir, dir + "/io");
  CHECK(r.status == 2);
  CHECK(r.err.find("missing --out") != std::string::npos);
}
