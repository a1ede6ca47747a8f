// Sweep files (tdv_sweep.h): the grid of points and runs (order, names,
// zip, ranges, seeds), the [slurm] section, every way a file is bad
// (file:line and key), invalid points, and the summary statistics of a
// series.csv with values known by construction.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <memory>
#include <string>

extern "C" {
#include "tdv/tdv_sweep.h"
}
#include "owners.h"
#include "scratch.h"

namespace {

// The file's path: kept for the whole test run, as a sweep keeps a pointer
// to the path it was loaded from (tdv_sweep.h).
const std::string &write(const std::string &name, const std::string &text) {
  static std::deque<std::string> kept; // push_back keeps references valid
  kept.push_back(tdvt::scratch(name));
  std::ofstream(kept.back()) << text;
  return kept.back();
}

const std::string kScene =
    "[run]\nseed = 10\nduration = 0.5\n[initial]\nnx = 8\nny = 6\n[output]\npictures = 0\n";

using tdvt::sweep_ptr;

sweep_ptr load(const std::string &path, tdv_err *err) {
  return sweep_ptr(tdv_sweep_load(path.c_str(), err));
}

tdv_sweep_run run_at(const tdv_sweep *sw, int i) {
  tdv_sweep_run r;
  tdv_err err{};
  REQUIRE(tdv_sweep_run_at(sw, i, &r, &err) == TDV_OK);
  return r;
}

} // namespace

TEST_CASE("sweep: the grid in file order, the first axis slowest, with names, seeds, values",
          "[unit][sweep]") {
  const std::string path =
      write("grid.ini", kScene + "[sweep]\ninitial.shear = 0.1, 0.3  ; two values\n"
                                 "initial.noise = 0:0.1:3\nreplicates = 2\n");
  tdv_err err{};
  sweep_ptr sw = load(path, &err);
  REQUIRE(sw);
  CHECK(tdv_sweep_is_sweep_file(path.c_str()) == 1);
  CHECK(tdv_sweep_points(sw.get()) == 6);
  CHECK(tdv_sweep_replicates(sw.get()) == 2);
  CHECK(tdv_sweep_runs(sw.get()) == 12);
  REQUIRE(tdv_sweep_axes(sw.get()) == 2);
  CHECK(std::string(tdv_sweep_axis_key(sw.get(), 0)) == "initial.shear");
  CHECK(tdv_sweep_late(sw.get()) == 0.1);
  // Run 7 = point 3 (7 / 2), replicate 1: shear index 3 / 3 = 1, noise index
  // 3 % 3 = 0; the range 0:0.1:3 is 0, 0.05, 0.1.
  tdv_sweep_run r = run_at(sw.get(), 7);
  CHECK(std::string(r.name) == "p3_r1");
  CHECK(std::string(r.point_name) == "p3");
  CHECK(r.point == 3);
  CHECK(r.replicate == 1);
  CHECK(r.seed == 11); // [run] seed + replicate
  CHECK(r.scene.seed == 11);
  CHECK(std::string(r.values[0]) == "0.3");
  CHECK(std::string(r.values[1]) == "0");
  CHECK(r.scene.shear == 0.3);
  CHECK(r.scene.noise == 0.0); // given (0), not the kind's default
  CHECK(r.ok == 1);
  r = run_at(sw.get(), 4); // point 2: shear 0.1, noise 0.1
  CHECK(std::string(r.values[1]) == "0.1");
  CHECK(r.scene.noise == 0.1);
  r = run_at(sw.get(), 2); // point 1: the range's middle, printed shortest
  CHECK(std::string(r.values[1]) == "0.05");
  CHECK(r.scene.nx == 8); // the base scene is kept
  tdv_sweep_run bad;
  CHECK(tdv_sweep_run_at(sw.get(), 12, &bad, &err) == TDV_EINVAL);
  // A plain scene is not a sweep file.
  CHECK(tdv_sweep_is_sweep_file(write("plain.ini", kScene).c_str()) == 0);
  CHECK(tdv_sweep_is_sweep_file(tdvt::scratch("none.ini").c_str()) == 0);
}

TEST_CASE("sweep: zip moves axes together at the place of its first axis, names padded",
          "[unit][sweep]") {
  const std::string path = write(
      "zip.ini", kScene + "[sweep]\ninitial.rho = 0.5, 0.6, 0.7\ninitial.nx = 8, 10\n"
                          "initial.shear = 0.1, 0.2, 0.3\nzip = initial.rho, initial.shear\n"
                          "initial.ny = 6, 7\n");
  tdv_err err{};
  sweep_ptr sw = load(path, &err);
  REQUIRE(sw);
  CHECK(tdv_sweep_points(sw.get()) == 12); // 3 (zip) x 2 x 2
  // Point 7 = zip index 7 / 4 = 1, nx index (7 / 2) % 2 = 1, ny index 1.
  tdv_sweep_run r = run_at(sw.get(), 7);
  CHECK(std::string(r.name) == "p07_r0");
  CHECK(r.scene.rho == 0.6);
  CHECK(r.scene.shear == 0.2);
  CHECK(r.scene.nx == 10);
  CHECK(r.scene.ny == 7);
  r = run_at(sw.get(), 11);
  CHECK(std::string(r.point_name) == "p11");
  CHECK(r.scene.rho == 0.7);
  CHECK(r.scene.shear == 0.3);
}

TEST_CASE("sweep: the slurm section and its defaults", "[unit][sweep]") {
  tdv_err err{};
  sweep_ptr sw = load(write("noslurm.ini", kScene + "[sweep]\nreplicates = 3\n"), &err);
  REQUIRE(sw);
  CHECK(tdv_sweep_points(sw.get()) == 1); // no axis: one point
  CHECK(tdv_sweep_runs(sw.get()) == 3);
  const tdv_sweep_slurm *o = tdv_sweep_slurm_opts(sw.get());
  CHECK(std::string(o->time) == "01:00:00");
  CHECK(std::string(o->mem) == "1G");
  CHECK(o->cpus_per_task == 1);
  CHECK(std::string(o->options).empty());
  sw = load(write("slurm.ini", "[slurm]\ntime = 00:05:00\ncpus_per_task = 2\n" + kScene +
                                   "[sweep]\nlate = 0.25\n[slurm]\n"),
            &err);
  CHECK(!sw); // [slurm] twice
  CHECK(std::string(err.msg).find(":14: section [slurm] given twice") != std::string::npos);
  sw = load(write("slurm2.ini", "[slurm]\ntime = 00:05:00\ncpus_per_task = 2\n"
                                "options = --partition=debug --qos=low\n" +
                                    kScene + "[sweep]\nlate = 0.25\n"),
            &err);
  REQUIRE(sw);
  o = tdv_sweep_slurm_opts(sw.get());
  CHECK(std::string(o->time) == "00:05:00");
  CHECK(o->cpus_per_task == 2);
  CHECK(std::string(o->options) == "--partition=debug --qos=low");
  CHECK(tdv_sweep_late(sw.get()) == 0.25);
  sw = load(write("slurm3.ini", kScene + "[slurm]\ncpus = 2\n[sweep]\n"), &err);
  CHECK(!sw);
  CHECK(std::string(err.msg).find(":10: unknown key 'cpus' in [slurm]") != std::string::npos);
}

TEST_CASE("sweep: bad files are TDV_EPARSE naming file:line and key", "[unit][sweep]") {
  struct bad_case {
    const char *name, *sweep, *where, *what;
  } cases[] = {
      {"unknown_key", "initial.rhoo = 0.5", ":10: [sweep] initial.rhoo", "not a key of the run scene"},
      {"unknown_section", "nosuch.key = 1", ":10: [sweep] nosuch.key", "not a key"},
      {"plain_key", "seeds = 3", ":10: [sweep] seeds", "unknown key"},
      {"empty_axis", "initial.shear =", ":10: [sweep] initial.shear", "empty axis"},
      {"empty_value", "initial.shear = 0.1,,0.2", ":10: [sweep] initial.shear", "value 2 of the axis is empty"},
      {"zip_lengths", "initial.rho = 0.5, 0.6\ninitial.shear = 0.1, 0.2, 0.3\nzip = initial.rho, initial.shear",
       ":12: [sweep] zip", "different lengths: initial.rho has 2 values, initial.shear 3"},
      {"zip_unknown", "initial.rho = 0.5, 0.6\nzip = initial.rho, initial.nx", ":11: [sweep] zip",
       "'initial.nx' is not an axis"},
      {"zip_one", "initial.rho = 0.5, 0.6\nzip = initial.rho", ":11: [sweep] zip", "two or more"},
      {"replicates_zero", "replicates = 0", ":10: [sweep] replicates", "not an integer in [1,"},
      {"replicates_negative", "replicates = -2", ":10: [sweep] replicates", "not an integer in [1,"},
      {"out_of_range", "initial.rho = 0.5, 5", ":10: [sweep] initial.rho", "value 2: '5' is outside [0.01, 0.9]"},
      {"bad_choice", "initial.kind = lattice, hexagons", ":10: [sweep] initial.kind", "value 2: 'hexagons' is not one of"},
      {"bad_range", "initial.shear = 0:1:0", ":10: [sweep] initial.shear", "start:stop:count"},
      {"twice", "initial.shear = 0.1\ninitial.shear = 0.2", ":11: [sweep] initial.shear", "given twice"},
      {"no_equals", "initial.shear 0.1", ":10: [sweep]", "expected 'key = value'"},
      {"late", "late = 2", ":10: [sweep] late", "(0, 1]"},
  };
  for (const bad_case &c : cases) {
    INFO(c.name);
    const std::string path = write(std::string("bad_") + c.name + ".ini",
                                   kScene + "[sweep]\n" + c.sweep + "\n");
    tdv_err err{};
    sweep_ptr sw = load(path, &err);
    CHECK(!sw);
    CHECK(err.code == TDV_EPARSE);
    const std::string msg = err.msg;
    CHECK(msg.find(path + std::string(c.where)) != std::string::npos);
    CHECK(msg.find(c.what) != std::string::npos);
  }
  // The scene part is read by the scene's own rules, lines kept.
  tdv_err err{};
  sweep_ptr sw = load(write("bad_scene.ini", "[sweep]\nreplicates = 2\n[run]\nseed = 1\ntau = 3\n"),
                      &err);
  CHECK(!sw);
  CHECK(std::string(err.msg).find("bad_scene.ini:5: unknown key 'tau' in [run]") !=
        std::string::npos);
  sw = load(write("no_seed.ini", "[run]\nduration = 1\n[sweep]\n"), &err);
  CHECK(!sw);
  CHECK(std::string(err.msg).find("[run] seed is required") != std::string::npos);
  sw = load(tdvt::scratch("missing.ini"), &err);
  CHECK(!sw);
  CHECK(err.code == TDV_EIO);
}

TEST_CASE("sweep: the report section, its defaults and its errors", "[unit][sweep]") {
  tdv_err err{};
  sweep_ptr sw = load(write("noreport.ini", kScene + "[sweep]\ninitial.shear = 0.1, 0.2\n"), &err);
  REQUIRE(sw);
  const tdv_sweep_report *r = tdv_sweep_report_opts(sw.get());
  CHECK(r->present == 0);
  CHECK(r->window_start == 2.25); // the reference's steps 450-490 at dt 0.005
  CHECK(r->window_end == 2.45);
  CHECK(r->fit_start == 0.5); // fig:tension-source C
  CHECK(r->fit_end == 1.5);
  sw = load(write("report.ini", kScene + "[report]\nkind = source\nwindow_start = 0.3\n"
                                "window_end = 0.5\n[sweep]\nsource.strength = 0, 0.1\n"),
            &err);
  REQUIRE(sw);
  r = tdv_sweep_report_opts(sw.get());
  CHECK(r->present == 1);
  CHECK(r->kind == TDV_REPORT_SOURCE);
  CHECK(std::string(r->x) == "source.strength"); // the source kind's default x
  CHECK(r->window_start == 0.3);
  CHECK(r->window_end == 0.5);
  CHECK(tdv_sweep_axis_of(sw.get(), "source.strength") == 0);
  CHECK(tdv_sweep_axis_of(sw.get(), "initial.rho") == -1);
  CHECK(tdv_sweep_points(sw.get()) == 2); // [report] lines are not scene or axis lines
  struct bad_case {
    const char *name, *report, *where, *what;
  } cases[] = {
      {"kind", "kind = phase", ":10: [report] kind", "'phase' is not one of"},
      {"no_kind", "window_start = 1", "[report] kind is required", ""},
      {"window", "kind = traces\nwindow_start = 2\nwindow_end = 1", ":12: [report] window_end",
       "is not after window_start 2"},
      {"fit", "kind = source\nfit_end = 0.1", ":11: [report] fit_end", "is not after fit_start 0.5"},
      {"x", "kind = isogonal", ":10: [report] x", "'(none)' is not an axis"},
      {"x_unknown", "kind = source\nx = initial.rho", ":11: [report] x",
       "'initial.rho' is not an axis"},
      {"unknown", "kind = traces\nwindow = 2", ":11: unknown key 'window' in [report]", ""},
  };
  for (const bad_case &c : cases) {
    INFO(c.name);
    const std::string path = write(std::string("bad_report_") + c.name + ".ini",
                                   kScene + "[report]\n" + c.report +
                                       "\n[sweep]\nsource.strength = 0, 0.1\n");
    sw = load(path, &err);
    CHECK(!sw);
    CHECK(err.code == TDV_EPARSE);
    CHECK(std::string(err.msg).find(c.where) != std::string::npos);
    CHECK(std::string(err.msg).find(c.what) != std::string::npos);
  }
}

TEST_CASE("sweep: a point whose values pass their keys but not the scene is invalid, not bad",
          "[unit][sweep]") {
  tdv_err err{};
  sweep_ptr sw = load(write("invalid.ini", kScene + "[sweep]\nrun.dt = 0.005, 1\n"), &err);
  REQUIRE(sw); // every value is legal for [run] dt
  CHECK(run_at(sw.get(), 0).ok == 1);
  const tdv_sweep_run r = run_at(sw.get(), 1);
  CHECK(r.ok == 0); // dt = 1 > duration = 0.5
  CHECK(std::string(r.why).find("dt = 1 exceeds duration = 0.5") != std::string::npos);
  // A seed axis with replicates that would pass INT_MAX.
  sw = load(write("seed.ini", kScene + "[sweep]\nrun.seed = 1, 2147483647\nreplicates = 2\n"), &err);
  REQUIRE(sw);
  CHECK(run_at(sw.get(), 2).ok == 1);  // seed 2147483647, replicate 0
  CHECK(run_at(sw.get(), 3).ok == 0);  // replicate 1 would overflow
  CHECK(std::string(run_at(sw.get(), 3).why).find("exceeds") != std::string::npos);
}

TEST_CASE("sweep summary: the statistics of a series.csv built by hand", "[unit][sweep]") {
  // Rows at t = 0, 0.25, ..., 1 (5 rows; extra columns in between are
  // skipped by name).  late = 0.3: rows with t >= 0.7, i.e. t = 0.75, 1.
  const std::string path = write(
      "series.csv",
      "step,t,cells,t1_total,extra,q,N,aspect_ratio,elongation\n"
      "0,0,40,0,9,0.4,0.5,1,1\n"
      "50,0.25,40,3,9,0.35,0.4,1.2,1.1\n"
      "100,0.5,40,10,9,0.3,0.3,1.6,1.3\n"
      "150,0.75,40,12,9,0.3,0.2,1.5,1.25\n"
      "200,1,40,13,9,0.3,0.1,1.4,1.2\n");
  tdv_sweep_stats st;
  tdv_err err{};
  REQUIRE(tdv_sweep_series_stats(path.c_str(), 0.3, &st, &err) == TDV_OK);
  CHECK(st.cells == 40);
  CHECK(st.q_init == 0.4);
  CHECK(st.N_init == 0.5);
  CHECK(st.aspect_ratio_final == 1.4);
  CHECK(st.aspect_ratio_peak == 1.6);
  CHECK(st.aspect_ratio_late == Approx((1.5 + 1.4) / 2).epsilon(1e-15));
  CHECK(st.elongation_final == 1.2);
  CHECK(st.elongation_peak == 1.3);
  CHECK(st.elongation_late == Approx((1.25 + 1.2) / 2).epsilon(1e-15));
  CHECK(st.t1_total == 13);
  // eq:total-CE with the fitted h: a = 3^{N H(N) / (2 sigma^2)}, H(N) =
  // 3/2 - N/4, sigma = pi/5: at N = 0.5, N H = 0.6875, 2 sigma^2 = 0.78957,
  // a = 3^0.87073 = 2.6028 (the mean-field defaults, docs/meanfield.md).
  const double sigma = 3.14159265358979323846 / 5;
  CHECK(st.a_pred_fit == Approx(std::pow(3.0, 0.5 * (1.5 - 0.125) / (2 * sigma * sigma))));
  CHECK(st.a_pred_fit == Approx(2.6028).epsilon(1e-4));
  // The exact h (4/pi at N = 0, 1 at N = 1) is below the fit's 3/2 - N/2
  // at N = 0.5 (docs/meanfield.md), so the exact prediction is smaller.
  CHECK(st.a_pred_exact < st.a_pred_fit);
  CHECK(st.a_pred_exact > 1);
  // Late window 1: every row.
  REQUIRE(tdv_sweep_series_stats(path.c_str(), 1.0, &st, &err) == TDV_OK);
  CHECK(st.aspect_ratio_late == Approx((1 + 1.2 + 1.6 + 1.5 + 1.4) / 5).epsilon(1e-15));
  // Bad series.
  CHECK(tdv_sweep_series_stats(write("noq.csv", "step,t,cells,t1_total,N,aspect_ratio,elongation\n0,0,1,0,0,1,1\n").c_str(),
                               0.1, &st, &err) == TDV_EPARSE);
  CHECK(std::string(err.msg).find("no column 'q'") != std::string::npos);
  CHECK(tdv_sweep_series_stats(write("norows.csv", "step,t,cells,t1_total,q,N,aspect_ratio,elongation\n").c_str(),
                               0.1, &st, &err) == TDV_EPARSE);
  CHECK(tdv_sweep_series_stats(write("nan.csv", "step,t,cells,t1_total,q,N,aspect_ratio,elongation\n0,0,1,0,x,0,1,1\n").c_str(),
                               0.1, &st, &err) == TDV_EPARSE);
  CHECK(tdv_sweep_series_stats(tdvt::scratch("none.csv").c_str(), 0.1, &st, &err) == TDV_EIO);
  CHECK(tdv_sweep_series_stats(path.c_str(), 0, &st, &err) == TDV_EINVAL);
}
