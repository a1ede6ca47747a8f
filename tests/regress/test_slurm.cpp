// `tdv sweep --engine slurm` on a real Slurm cluster (scripts/slurm-start
// starts one on this machine; scripts/test does before ctest): the same
// summary.csv as the local engine; a second sweep submits nothing; a task
// cancelled mid-run (scancel: SIGTERM) is resumed by the next submission
// and ends with the bytes of a run never cancelled.  Without a cluster
// these tests fail, saying so: they never pass silently.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "program.h"
#include "sweep_testing.h"

namespace {

using tdvt::run_result;
using tdvt::slurp;
using tdvt::sweep::dir_of;
using tdvt::sweep::write_sweep;

run_result tdv(const std::string &args, const std::string &tag) {
  return tdvt::run_tdv(args, dir_of(tag + "_io"));
}

// The first output line of a shell command, and its exit status.
int shell(const std::string &cmd, std::string *line = nullptr) {
  FILE *p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[512] = "";
  if (!fgets(buf, sizeof buf, p)) buf[0] = '\0';
  while (fgetc(p) != EOF) continue;
  const int rc = pclose(p);
  if (line) *line = std::string(buf).substr(0, std::string(buf).find('\n'));
  return rc;
}

// A cluster that takes jobs: sinfo answers and the node is up.
void require_slurm() {
  std::string state;
  const int rc = shell("sinfo -h -o %T", &state);
  if (rc != 0 || state.empty() || state.find("down") != std::string::npos ||
      state.find("drain") != std::string::npos)
    FAIL("no Slurm cluster to submit to (sinfo: '"
         << state << "'): start one with scripts/slurm-start (as root); "
         << "scripts/test does so before ctest");
}

} // namespace

TEST_CASE("slurm: the grid sweep gives the local engine's summary.csv and a second one submits "
          "nothing",
          "[regress][slurm]") {
  require_slurm();
  const std::string file = write_sweep("slurm_grid", tdvt::sweep::kGrid);
  const std::string local = dir_of("slurm_grid_local"), slurm = dir_of("slurm_grid_slurm");
  std::filesystem::remove_all(local);
  std::filesystem::remove_all(slurm);
  REQUIRE(tdv("sweep " + file + " --out " + local + " --jobs 1", "slurm_local").status == 0);
  run_result r = tdv("sweep " + file + " --out " + slurm + " --engine slurm", "slurm_grid");
  REQUIRE(r.status == 0);
  CHECK(r.err.find("submitted 8 runs as Slurm job") != std::string::npos);
  CHECK(slurp(slurm + "/summary.csv") == slurp(local + "/summary.csv"));
  const std::string script = slurp(slurm + "/slurm/sweep.sbatch");
  CHECK(script.find("#SBATCH --array=0-7\n") != std::string::npos);
  CHECK(script.find("#SBATCH --time=01:00:00\n") != std::string::npos);
  r = tdv("sweep " + file + " --out " + slurm + " --engine slurm", "slurm_grid2");
  CHECK(r.status == 0);
  CHECK(r.err.find("0 of 8 runs to do") != std::string::npos);
  CHECK(r.err.find("submitted") == std::string::npos);
}

TEST_CASE("slurm: a task cancelled mid-run stops resumably and the next submission resumes it",
          "[regress][slurm]") {
  // Two runs of ~1-3 s each (a 30 x 20 patch, 600 steps).  The sweep is
  // submitted without waiting; when run p0_r0 has written rows, its array
  // task is cancelled: Slurm sends SIGTERM, the run checkpoints and exits
  // 3.  The next `tdv sweep` waits for the job, resubmits p0_r0 as a
  // resume, and every output matches the local engine's.
  require_slurm();
  const std::string file =
      write_sweep("slurm_cancel", tdvt::sweep::base(3.0, 30, 20, 30) +
                                      "[slurm]\ntime = 00:10:00\nmem = 200M\n"
                                      "[sweep]\ninitial.shear = 0.2, 0.3\n");
  const std::string local = dir_of("slurm_cancel_local"), slurm = dir_of("slurm_cancel_slurm");
  std::filesystem::remove_all(local);
  std::filesystem::remove_all(slurm);
  REQUIRE(tdv("sweep " + file + " --out " + local + " --jobs 2", "cancel_local").status == 0);
  run_result r = tdv("sweep " + file + " --out " + slurm + " --engine slurm --no-wait",
                     "cancel_submit");
  REQUIRE(r.status == 0);
  const std::string tag = "as Slurm job ";
  const size_t at = r.err.find(tag);
  REQUIRE(at != std::string::npos);
  const std::string job = r.err.substr(at + tag.size(), r.err.find('\n', at) - at - tag.size());
  CHECK(slurp(slurm + "/slurm/sweep.sbatch").find("#SBATCH --mem=200M\n") != std::string::npos);
  for (int i = 0; i < 60000 && tdvt::count_lines(slurm + "/runs/p0_r0/series.csv") < 3; i++)
    usleep(1000);
  REQUIRE(tdvt::count_lines(slurm + "/runs/p0_r0/series.csv") >= 3);
  REQUIRE(shell("scancel " + job + "_0") == 0);
  // The next sweep waits for the job, then resumes the cancelled run.
  r = tdv("sweep " + file + " --out " + slurm + " --engine slurm", "cancel_again");
  REQUIRE(r.status == 0);
  CHECK(r.err.find("1 of 2 runs to do (1 resumed)") != std::string::npos);
  CHECK(slurp(slurm + "/runs/p0_r0/run.log").find("stopped by signal 15") != std::string::npos);
  CHECK(slurp(slurm + "/summary.csv") == slurp(local + "/summary.csv"));
  for (const char *run : {"p0_r0", "p1_r0"})
    for (const char *f : {"/series.csv", "/final.mesh"})
      CHECK(slurp(slurm + "/runs/" + run + f) == slurp(local + "/runs/" + run + f));
}
