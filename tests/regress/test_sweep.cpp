// `tdv sweep` on the local engine, end to end: the same summary.csv with 1
// and 2 jobs; a second sweep runs nothing; failed and invalid points are
// rows and do not stop the others; a killed sweep resumes to the bytes of
// one never killed; bad sweep files exit 2 naming file:line and key;
// `tdv check SWEEP` lists the runs.  The Slurm engine: test_slurm.cpp.
#include <catch2/catch.hpp>

#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "program.h"
#include "sweep_testing.h"

namespace {

using tdvt::run_result;
using tdvt::slurp;
using tdvt::sweep::dir_of;
using tdvt::sweep::rows_of;
using tdvt::sweep::write_sweep;

run_result tdv(const std::string &args, const std::string &tag) {
  return tdvt::run_tdv(args, dir_of(tag + "_io"));
}

} // namespace

TEST_CASE("sweep: 2 x 2 points x 2 replicates give one summary.csv with 1 and 2 jobs",
          "[regress][sweep]") {
  const std::string file = write_sweep("grid", tdvt::sweep::kGrid);
  const std::string one = dir_of("grid_j1"), two = dir_of("grid_j2");
  std::filesystem::remove_all(one);
  std::filesystem::remove_all(two);
  run_result r = tdv("sweep " + file + " --out " + one + " --jobs 1", "grid1");
  REQUIRE(r.status == 0);
  CHECK(r.err.find("8 of 8 runs to do (0 resumed)") != std::string::npos);
  REQUIRE(tdv("sweep " + file + " --out " + two + " --jobs 2", "grid2").status == 0);
  const std::string summary = slurp(one + "/summary.csv");
  CHECK(summary == slurp(two + "/summary.csv"));
  const auto rows = rows_of(summary);
  REQUIRE(rows.size() == 9);
  CHECK(rows[0] == tdvt::sweep::kGridHeader);
  for (size_t i = 1; i < rows.size(); i++) {
    INFO(rows[i]);
    tdvt::sweep::check_finished_row(rows[i], one);
  }
  // Every run folder is the same on both, byte for byte (but the logs, and
  // the first line of scene.ini, which names the folder).
  for (const auto &e : std::filesystem::directory_iterator(one + "/runs")) {
    const std::string name = e.path().filename().string();
    for (const char *f : {"/series.csv", "/final.mesh", "/status"})
      CHECK(slurp(one + "/runs/" + name + f) == slurp(two + "/runs/" + name + f));
    const std::string a = slurp(one + "/runs/" + name + "/scene.ini"),
                      b = slurp(two + "/runs/" + name + "/scene.ini");
    CHECK(a.substr(a.find('\n')) == b.substr(b.find('\n')));
  }
  // Run again: nothing to do, nothing rewritten.
  const auto stamp = std::filesystem::last_write_time(one + "/runs/p0_r0/series.csv");
  r = tdv("sweep " + file + " --out " + one + " --jobs 2", "grid3");
  CHECK(r.status == 0);
  CHECK(r.err.find("0 of 8 runs to do") != std::string::npos);
  CHECK(std::filesystem::last_write_time(one + "/runs/p0_r0/series.csv") == stamp);
  CHECK(slurp(one + "/summary.csv") == summary);
  // The runs are those tdv check lists.
  r = tdv("check " + file, "grid_check");
  CHECK(r.status == 0);
  CHECK(r.out.find("4 points x 2 replicates = 8 runs") != std::string::npos);
  CHECK(r.out.find("p3_r1 p3 1 8 0.3 0.1 ok") != std::string::npos);
}

TEST_CASE("sweep: failed and invalid points are rows with status and message and the others finish",
          "[regress][sweep]") {
  // Point p1 cannot converge (one Newton solve of a sheared patch does not
  // reach gtol: exit 1 in step 1), p2's dt exceeds its duration (an invalid scene: status 2,
  // never run); p0 and p3 finish.
  const std::string file = write_sweep(
      "fail", tdvt::sweep::base(0.1) +
                  "[sweep]\nflatten.max_iter = 50, 1, 50, 50\nrun.dt = 0.005, 0.005, 0.2, 0.01\n"
                  "zip = flatten.max_iter, run.dt\n");
  const std::string out = dir_of("fail");
  std::filesystem::remove_all(out);
  run_result r = tdv("sweep " + file + " --out " + out + " --jobs 2", "fail");
  CHECK(r.status == 1);
  CHECK(r.err.find("4 runs, 2 failed") != std::string::npos);
  const auto rows = rows_of(slurp(out + "/summary.csv"));
  REQUIRE(rows.size() == 5);
  CHECK(rows[1].rfind("p0,0,5,0,\"finished after 20 steps\",50,0.005,", 0) == 0);
  CHECK(rows[2].rfind("p1,0,5,1,\"step 1 flatten: ", 0) == 0);
  CHECK(rows[2].substr(rows[2].size() - 12) == ",,,,,,,,,,,,"); // no statistics
  CHECK(rows[3].rfind("p2,0,5,2,\"invalid scene: scene " + file + ": [run] dt = 0.2 exceeds "
                      "duration = 0.1\",50,0.2,,", 0) == 0);
  CHECK(rows[4].rfind("p3,0,5,0,\"finished after 10 steps\",50,0.01,", 0) == 0);
  CHECK(!std::filesystem::exists(out + "/runs/p2_r0")); // never run
  // Run again: the failed run is redone (and fails again), the rest stays.
  r = tdv("sweep " + file + " --out " + out, "fail2");
  CHECK(r.status == 1);
  CHECK(r.err.find("1 of 4 runs to do (0 resumed)") != std::string::npos);
  // tdv check reports the invalid point: exit 2.
  r = tdv("check " + file, "fail_check");
  CHECK(r.status == 2);
  CHECK(r.out.find("p2_r0 p2 0 5 50 0.2 invalid: ") != std::string::npos);
}

TEST_CASE("sweep: a killed sweep loses nothing: its stopped runs resume to the same bytes",
          "[regress][sweep]") {
  // SIGTERM reaches the sweep while its first two runs (--jobs 2 starts
  // p0_r0 and p0_r1) are both under way (their series.csv has rows, so
  // neither is still starting on a loaded machine); the running children
  // get SIGTERM, stop and checkpoint; the sweep exits 3.  Run again, the sweep resumes them, and
  // every output equals that of a sweep never killed.
  const std::string file = write_sweep("kill", tdvt::sweep::base(3.0, 12, 10, 50) +
                                                   "[sweep]\ninitial.shear = 0.1, 0.3\n"
                                                   "replicates = 2\n");
  const std::string whole = dir_of("kill_whole"), part = dir_of("kill_part");
  std::filesystem::remove_all(whole);
  std::filesystem::remove_all(part);
  REQUIRE(tdv("sweep " + file + " --out " + whole + " --jobs 2", "kill_whole").status == 0);
  const int pid = tdvt::start_tdv({"sweep", file, "--out", part, "--jobs", "2"}, part + "_io");
  REQUIRE(pid > 0);
  for (const char *run : {"p0_r0", "p0_r1"})
    while (tdvt::count_lines(part + "/runs/" + run + "/series.csv") < 3) usleep(1000);
  REQUIRE(kill(pid, SIGTERM) == 0);
  CHECK(tdvt::wait_exit(pid) == 3);
  const std::string status = slurp(part + "/runs/p0_r0/status");
  CHECK(status.rfind("3 stopped by signal 15", 0) == 0);
  CHECK(slurp(part + "/summary.csv").find(",3,\"stopped by signal 15") != std::string::npos);
  run_result r = tdv("sweep " + file + " --out " + part + " --jobs 2", "kill_again");
  REQUIRE(r.status == 0);
  CHECK(r.err.find("runs to do (2 resumed)") != std::string::npos);
  CHECK(slurp(part + "/summary.csv") == slurp(whole + "/summary.csv"));
  for (const char *run : {"p0_r0", "p0_r1", "p1_r0", "p1_r1"})
    for (const char *f : {"/series.csv", "/final.mesh"})
      CHECK(slurp(part + "/runs/" + run + f) == slurp(whole + "/runs/" + run + f));
}

TEST_CASE("sweep: bad sweep files and bad usage exit 2, and another sweep's folder is refused",
          "[regress][sweep]") {
  const std::string base = tdvt::sweep::base(0.05);
  struct bad_case {
    std::string name, sweep, expect;
  } cases[] = {
      {"unknown", "[sweep]\ninitial.rhoo = 0.5\n", ":11: [sweep] initial.rhoo: not a key"},
      {"empty", "[sweep]\ninitial.shear =\n", ":11: [sweep] initial.shear: empty axis"},
      {"zip", "[sweep]\ninitial.nx = 8, 9\ninitial.ny = 6\nzip = initial.nx, initial.ny\n",
       ":13: [sweep] zip: zip axes of different lengths"},
      {"replicates", "[sweep]\nreplicates = 0\n", ":11: [sweep] replicates: "},
  };
  for (const bad_case &c : cases) {
    INFO(c.name);
    const std::string file = write_sweep("bad_" + c.name, base + c.sweep);
    run_result r = tdv("sweep " + file + " --out " + dir_of("bad_out"), "bad");
    CHECK(r.status == 2);
    CHECK(r.err.find(file + c.expect) != std::string::npos);
    r = tdv("check " + file, "bad_check");
    CHECK(r.status == 2);
    CHECK(r.err.find(file + c.expect) != std::string::npos);
  }
  const std::string file = write_sweep("usage", base + "[sweep]\ninitial.shear = 0.1, 0.2\n");
  CHECK(tdv("sweep " + file, "usage").status == 2); // no --out
  CHECK(tdv("sweep " + file + " --out x --engine cloud", "usage").status == 2);
  CHECK(tdv("sweep " + file + " --out x --jobs 0", "usage").status == 2);
  CHECK(tdv("sweep " + file + " --out x --no-wait", "usage").status == 2);
  // A folder written by another sweep (another duration) is not mixed in.
  const std::string out = dir_of("other");
  std::filesystem::remove_all(out);
  REQUIRE(tdv("sweep " + file + " --out " + out, "other1").status == 0);
  const std::string longer = write_sweep("usage", tdvt::sweep::base(0.1) +
                                                      "[sweep]\ninitial.shear = 0.1, 0.2\n");
  run_result r = tdv("sweep " + longer + " --out " + out, "other2");
  CHECK(r.status == 2);
  CHECK(r.err.find("is not the scene of run p0_r0") != std::string::npos);
}
