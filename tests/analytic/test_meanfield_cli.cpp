// test_meanfield_cli.cpp -- `tdv meanfield` run as a program: its files and
// their columns, exit status 2 naming file:line on bad input, --from-run
// against a run's series.csv, byte-identical ensemble output (DESIGN §3, §6).
#include "meanfield_testing.h"
#include "program.h"

#include <sys/wait.h>

#include <fstream>
#include <sstream>

namespace {

struct result {
  int status;       // exit status, -1 when the program did not exit normally
  std::string err;  // its stderr
};

// Run `tdv meanfield ARGS`, collecting stderr (or, with out, stdout).
result meanfield(const std::string &args, bool out = false) {
  result r{-1, ""};
  const std::string cmd =
      std::string(TDV_BINARY) + " meanfield " + args + (out ? " 2>/dev/null" : " 2>&1 >/dev/null");
  FILE *f = popen(cmd.c_str(), "r");
  REQUIRE(f != nullptr);
  char buf[512];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) r.err.append(buf, n);
  const int st = pclose(f);
  if (st != -1 && WIFEXITED(st)) r.status = WEXITSTATUS(st);
  return r;
}

using tdvt::slurp;

std::vector<std::string> lines(const std::string &text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) out.push_back(line);
  return out;
}

std::vector<double> fields(const std::string &line) {
  std::vector<double> out;
  std::stringstream ss(line);
  std::string tok;
  while (std::getline(ss, tok, ',')) out.push_back(std::strtod(tok.c_str(), nullptr));
  return out;
}

const std::string kCases = std::string(TDV_SOURCE_DIR) + "/cases/meanfield/";
std::string outdir(const std::string &name) {
  return tdvt::scratch(name);
}

}  // namespace

TEST_CASE("meanfield cli: the default case writes its files", "[analytic]") {
  const std::string dir = outdir("default");
  const result r = meanfield(kCases + "default.ini --out " + dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto csv = lines(slurp(dir + "/series.csv"));
  REQUIRE(csv.size() == 502);  // header + 501 rows (5 tau / 0.01)
  CHECK(csv[0] == "t,q,N,aspect_ratio,gamma,theta,strain,strain_angle,lambda");
  const auto first = fields(csv[1]), last = fields(csv.back());
  CHECK(first[0] == 0.0);
  CHECK(first[1] == Approx(0.4).epsilon(1e-12));
  CHECK(first[2] == 0.5);
  CHECK(last[0] == 5.0);
  // the resolved scene reloads, and the meta file documents the columns
  tdv_meanfield_scene s;
  tdv_err err = {};
  const std::string scene = dir + "/scene.ini";
  CHECK(tdv_meanfield_scene_load(scene.c_str(), &s, &err) == TDV_OK);
  const std::string meta = slurp(dir + "/series.meta");
  CHECK(meta.find("gamma = T1 rate per triangle, 1/tau") != std::string::npos);
  CHECK(meta.find("q_renewal = ") != std::string::npos);
  std::system(("rm -rf " + dir).c_str());
}

TEST_CASE("meanfield cli: bad input exits 2 naming file:line", "[analytic]") {
  const std::string bad =
      mft::scratch("cli_bad.ini", "[run]\nseed = 1\n[meanfield]\nq_init = 0.7\n");
  result r = meanfield(bad + " --out " + outdir("bad"));
  CHECK(r.status == 2);
  CHECK(r.err.find(bad + ":4: [meanfield] q_init") != std::string::npos);
  r = meanfield(kCases + "default.ini --set meanfield.N_init=1.5 --out " + outdir("bad"));
  CHECK(r.status == 2);
  CHECK(r.err.find("--set") != std::string::npos);
  r = meanfield("");
  CHECK(r.status == 2);
  r = meanfield(kCases + "default.ini --bogus");
  CHECK(r.status == 2);
  std::remove(bad.c_str());
}

TEST_CASE("meanfield cli: --from-run predicts beside the measured series", "[analytic]") {
  // a run's series.csv as `tdv run` writes it (columns found by name)
  const std::string run = outdir("run");
  std::system(("mkdir -p " + run).c_str());
  {
    std::ofstream f(run + "/series.csv");
    f << "step,t,cells,t1_total,t1_rate,q,N,Q,elongation,aspect_ratio,bowties\n";
    for (int k = 0; k <= 20; k++)
      f << 10 * k << "," << 0.05 * k << ",900," << 3 * k << "," << 2.5 + 0.01 * k << ","
        << 0.42 + 0.001 * k << "," << 0.6 - 0.02 * k << ",0.2,1.1," << 1.0 + 0.05 * k << ",0\n";
  }
  const std::string dir = outdir("pred");
  result r = meanfield(kCases + "default.ini --from-run " + run + " --out " + dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto csv = lines(slurp(dir + "/series.csv"));
  REQUIRE(csv.size() == 22);
  CHECK(csv[0] ==
        "t,q,N,aspect_ratio,gamma,theta,strain,strain_angle,lambda,q_measured,"
        "N_measured,aspect_ratio_measured,gamma_measured");
  for (int k = 0; k <= 20; k++) {
    const auto v = fields(csv[k + 1]);
    CHECK(v[0] == Approx(0.05 * k).margin(1e-15));           // the run's times
    CHECK(v[9] == Approx(0.42 + 0.001 * k).epsilon(1e-15));  // q_measured
    CHECK(v[10] == Approx(0.6 - 0.02 * k).epsilon(1e-15));   // N_measured
    CHECK(v[12] == Approx(2.5 + 0.01 * k).epsilon(1e-15));   // t1_rate as gamma
  }
  const auto v0 = fields(csv[1]);
  CHECK(v0[1] == Approx(0.42).epsilon(1e-12));  // starts from the run's first row
  CHECK(v0[2] == Approx(0.6).epsilon(1e-15));
  // the resolved scene records the state it started from
  CHECK(slurp(dir + "/scene.ini").find("q_init = 0.41999999999999998") != std::string::npos);
  // a run with the axis of its order: the model starts along it
  {
    std::ofstream f(run + "/series.csv");
    f << "t,q,N,theta\n0,0.45,0.5,1.25\n0.5,0.44,0.3,1.25\n";
  }
  r = meanfield(kCases + "default.ini --from-run " + run + " --out " + dir);
  REQUIRE(r.status == 0);
  const auto csv2 = lines(slurp(dir + "/series.csv"));
  CHECK(csv2[0] ==
        "t,q,N,aspect_ratio,gamma,theta,strain,strain_angle,lambda,q_measured,"
        "N_measured,theta_measured");
  CHECK(fields(csv2[1])[5] == Approx(1.25).epsilon(1e-15));
  CHECK(fields(csv2[2])[7] == Approx(1.25).epsilon(1e-12));  // strain along it
  // a run starting at or above the mean threshold is bad input at its first
  // data row (below q0 is a start without T1s: the next test)
  {
    std::ofstream f(run + "/series.csv");
    f << "# a comment line\nt,q,N\n0,0.7,0.5\n1,0.3,0.4\n";
  }
  r = meanfield(kCases + "default.ini --from-run " + run + " --out " + dir);
  CHECK(r.status == 2);
  CHECK(r.err.find(run + "/series.csv:3: [meanfield] q_init = 0.7 outside (0, mean q_T1)") !=
        std::string::npos);
  // a missing column and a broken number
  {
    std::ofstream f(run + "/series.csv");
    f << "t,q\n0,0.4\n1,0.41\n";
  }
  r = meanfield(kCases + "default.ini --from-run " + run + " --out " + dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("series.csv:1: no column 'N'") != std::string::npos);
  {
    std::ofstream f(run + "/series.csv");
    f << "t,q,N\n0,0.4,0.5\n1,0.41,x\n";
  }
  r = meanfield(kCases + "default.ini --from-run " + run + " --out " + dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("series.csv:3: column 'N'") != std::string::npos);
  r = meanfield(kCases + "default.ini --from-run /nonexistent --out " + dir);
  CHECK(r.status == 2);
  std::system(("rm -rf " + dir + " " + run).c_str());
}

TEST_CASE("meanfield cli: --from-run takes q0 from the run unless the scene sets it, and "
          "prints the aspect ratio at the peak and the end", "[analytic]") {
  // A run's series with the T1-cycle columns: q0 = the last row's q_reset
  // (0.35 here), q(0) = 0.2 below it, and a measured aspect ratio peaking
  // at t = 0.5 (row 10, value 1.5) and ending at 1.3.
  const std::string run = outdir("run_q0"), dir = outdir("pred_q0");
  std::system(("mkdir -p " + run).c_str());
  {
    std::ofstream f(run + "/series.csv");
    f << "t,q,N,aspect_ratio,t1_cycles,q_reset\n";
    for (int k = 0; k <= 20; k++)
      f << 0.05 * k << "," << 0.2 + 0.01 * k << ",0.5,"
        << (k <= 10 ? 1.0 + 0.05 * k : 1.5 - 0.02 * (k - 10)) << "," << 40 * k << ","
        << (k == 0 ? 0.0 : 0.35 + 0.1 / k) << "\n";
  }
  result r = meanfield(kCases + "from_run.ini --from-run " + run + " --out " + dir, true);
  REQUIRE(r.status == 0);
  const auto out = lines(r.err);
  REQUIRE(out.size() == 5);
  CHECK(out[0] == "q0 = 0.3550 from " + run + "/series.csv (the mean minimum q of 800 T1 cycles)");
  // qbar = 0.2 e^{2.2 t} reaches q0 = 0.355 at t = ln(1.775) / 2.2 = 0.26077
  CHECK(out[1] == "q_init = 0.2000 <= q0: no T1s until qbar reaches q0 at t = 0.2608 tau");
  CHECK(out[2] == "aspect ratio  t/tau   measured  predicted");
  // the predicted values are those of series.csv at the same rows
  const auto csv = lines(slurp(dir + "/series.csv"));
  char peak[96], end[96];
  std::snprintf(peak, sizeof peak, "peak          %6.3f  %8.4f  %9.4f", 0.5, 1.5,
                fields(csv[11])[3]);
  std::snprintf(end, sizeof end, "end           %6.3f  %8.4f  %9.4f", 1.0, 1.3,
                fields(csv[21])[3]);
  CHECK(out[3] == peak);
  CHECK(out[4] == end);
  CHECK(fields(csv[11])[3] > 1.0);  // the model has T1s by then
  CHECK(slurp(dir + "/scene.ini").find("q0 = 0.35499999999999998") != std::string::npos);
  CHECK(slurp(dir + "/series.meta").find("q0_from_run = 0.35499999999999998") != std::string::npos);
  // A scene that sets q0 keeps it.
  r = meanfield(kCases + "from_run.ini --set meanfield.q0=0.3 --from-run " + run + " --out " + dir,
                true);
  REQUIRE(r.status == 0);
  CHECK(lines(r.err)[0] == "q0 = 0.3000 from the scene");
  // No T1 cycle completed, or no cycle columns: q0 cannot come from the run.
  {
    std::ofstream f(run + "/series.csv");
    f << "t,q,N,t1_cycles,q_reset\n0,0.4,0.5,0,0\n1,0.41,0.4,0,0\n";
  }
  r = meanfield(kCases + "from_run.ini --from-run " + run + " --out " + dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("series.csv:3: t1_cycles = 0") != std::string::npos);
  {
    std::ofstream f(run + "/series.csv");
    f << "t,q,N\n0,0.4,0.5\n1,0.41,0.4\n";
  }
  r = meanfield(kCases + "from_run.ini --from-run " + run + " --out " + dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("series.csv:1: no columns 't1_cycles', 'q_reset'") != std::string::npos);
  std::system(("rm -rf " + dir + " " + run).c_str());
}

TEST_CASE("meanfield cli: ensemble output is byte-identical for the same seed", "[analytic]") {
  const std::string a = outdir("ens_a"), b = outdir("ens_b"), c = outdir("ens_c");
  const std::string args =
      kCases + "ensemble.ini --set ensemble.triangles=2000 --set run.duration=1";
  REQUIRE(meanfield(args + " --out " + a).status == 0);
  REQUIRE(meanfield(args + " --out " + b).status == 0);
  REQUIRE(meanfield(args + " --set run.seed=2 --out " + c).status == 0);
  const std::string sa = slurp(a + "/series.csv");
  CHECK(sa.size() > 1000);
  CHECK(sa == slurp(b + "/series.csv"));
  CHECK(sa != slurp(c + "/series.csv"));
  CHECK(lines(sa)[0] == "t,q,N,aspect_ratio,gamma,theta,strain,strain_angle");
  std::system(("rm -rf " + a + " " + b + " " + c).c_str());
}

TEST_CASE("meanfield cli: the isogonal case writes its sweep", "[analytic]") {
  const std::string dir = outdir("iso");
  REQUIRE(meanfield(kCases + "isogonal.ini --out " + dir).status == 0);
  const auto csv = lines(slurp(dir + "/isogonal.csv"));
  REQUIRE(csv.size() == 17);  // header + sweep = 16
  CHECK(csv[0] == "U,N,theta,gamma,N_t1,strain_rate,strain_angle");
  const auto last = fields(csv.back());
  CHECK(last[0] == Approx(0.15).epsilon(1e-15));
  CHECK(last[1] / 0.15 == Approx(1.5).epsilon(0.15));  // N* ~ 1.5 U
  std::system(("rm -rf " + dir).c_str());
}
