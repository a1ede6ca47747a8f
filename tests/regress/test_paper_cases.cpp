// The reduced variants of the paper's sweeps (cases/paper/reduced/) run end
// to end: tdv sweep on the local engine, then tdv report on its folder,
// within the test budget for the TDV model (a few seconds each); the
// elastic model's take minutes and are a hidden test, run by hand.  The
// full sweeps and their reports are in docs/paper_checks.md.  Also the pictures of one run:
// series.png and [output] frames (numbered PNGs; movie.mp4 where ffmpeg is
// installed).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "program.h"
#include "scratch.h"

namespace fs = std::filesystem;

namespace {

struct figure {
  const char *file, *kind, *png;
};

// tdv sweep, then tdv report, on cases/paper/reduced/<file>.ini.
void sweep_and_report(const figure &f) {
  const std::string cases = std::string(TDV_SOURCE_DIR) + "/cases/paper/reduced";
  INFO(f.file);
  const std::string out = tdvt::scratch(f.file);
  const std::string file = cases + "/" + f.file + ".ini";
  fs::remove_all(out);
  tdvt::run_result r = tdvt::run_tdv("sweep " + file + " --out " + out + " --jobs 2", out + "_io");
  INFO(r.err);
  REQUIRE(r.status == 0);
  // The sweep keeps its file, which is what the report reads.
  CHECK(tdvt::slurp(out + "/sweep.ini") == tdvt::slurp(file));
  r = tdvt::run_tdv("report " + out + " --out " + out + "/report", out + "_io");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find(std::string(f.kind) + ": ") == 0);
  CHECK(r.out.find(" 0 left out") != std::string::npos);
  const std::string md = tdvt::slurp(out + "/report/report.md");
  CHECK(md.find("Runs used: ") != std::string::npos);
  CHECK(md.find("nan") == std::string::npos);
  CHECK(fs::file_size(out + "/report/" + f.png) > 10000);
}

} // namespace

TEST_CASE("paper cases: every reduced sweep of the TDV model runs and reports",
          "[regress][paper]") {
  for (const figure &f : {figure{"fig3_tdv_static", "total_strain", "total_strain.png"},
                          figure{"fig3_tdv_dynamic", "total_strain", "total_strain.png"},
                          figure{"fig4_traces", "traces", "traces.png"},
                          figure{"fig5_source", "source", "source.png"}})
    sweep_and_report(f);
}

// The elastic model's reduced sweeps take minutes: hidden from the default
// run ("[.]"), run by hand with
//   build/release/tests/tdv_test_regress "[paper-elastic]"
TEST_CASE("paper cases: the reduced sweeps of the elastic model run and report",
          "[.][paper-elastic]") {
  for (const figure &f : {figure{"fig3_elastic", "total_strain", "total_strain.png"},
                          figure{"fig6_isogonal", "isogonal", "isogonal.png"}})
    sweep_and_report(f);
}

TEST_CASE("a run writes series.png, and [output] frames a picture every K rows",
          "[regress][paper]") {
  const std::string dir = tdvt::scratch("frames"), scene = dir + ".ini";
  fs::remove_all(dir);
  std::ofstream(scene) << "[run]\nseed = 2\nduration = 0.5\noutput_every = 10\n[initial]\n"
                          "nx = 10\nny = 8\n[output]\nframes = 3\n";
  const tdvt::run_result r = tdvt::run_tdv("run " + scene + " --out " + dir, dir + "_io");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(fs::file_size(dir + "/series.png") > 10000);
  // 100 steps, a row every 10, a frame every 3 rows: steps 0, 30, 60, 90.
  int frames = 0;
  for (const auto &e : fs::directory_iterator(dir + "/frames")) frames += e.is_regular_file();
  CHECK(frames == 4);
  CHECK(fs::exists(dir + "/frames/frame_00000.png"));
  CHECK(fs::exists(dir + "/frames/frame_00003.png"));
  const bool have_ffmpeg = std::system("command -v ffmpeg > /dev/null 2>&1") == 0;
  if (have_ffmpeg) CHECK(fs::file_size(dir + "/movie.mp4") > 0);
  else CHECK(r.err.find("ffmpeg is not installed") != std::string::npos);
}
