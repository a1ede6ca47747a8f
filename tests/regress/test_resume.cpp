// Runs that survive being stopped: a run stopped at any step (SIGTERM or
// SIGINT from outside, --stop-after at an exact step, tdv_sim_checkpoint
// in the library) and resumed writes series.csv, events.csv and final.mesh
// byte-identical to a run never stopped; series.csv never holds a partial
// row; a resume refuses a checkpoint of another scene or a damaged one.
#include <catch2/catch.hpp>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

extern "C" {
#include "tdv/tdv_checkpoint.h"
#include "tdv/tdv_scene.h"
#include "tdv/tdv_sim.h"
}
#include "mesh_fixtures.h"
#include "owners.h"
#include "program.h"
#include "scratch.h"

namespace {

using tdvt::scratch;

using tdvt::run_result;
using tdvt::slurp;

run_result tdv(const std::string &args, const std::string &tag) {
  return tdvt::run_tdv(args, scratch(tag + "_io"));
}

std::string write_file(const std::string &name, const std::string &text) {
  std::string path = scratch(name);
  std::ofstream(path) << text;
  return path;
}

using tdvt::sim_ptr;

// The rows a run measures every `every` steps (and at step 0), as text.
struct recorder {
  std::string text;
  void row(tdv_sim *sim, tdv_err *err) {
    tdv_sim_row r;
    REQUIRE(tdv_sim_measure(sim, &r, err) == TDV_OK);
    char *buf = nullptr;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    REQUIRE(tdv_sim_row_write(f, &r, err) == TDV_OK);
    fclose(f);
    text += std::string(buf, len);
    free(buf);
  }
};

// The state arrays of a sim, as bytes (positions, topology, tensions).
std::string state_bytes(const tdv_sim *sim) {
  const tdv_mesh *m = tdv_sim_mesh(sim);
  const tdv_fields *f = tdv_sim_fields(sim);
  std::string s;
  auto add = [&](const void *p, size_t n) { s.append((const char *)p, n); };
  add(m->x, m->nv * sizeof(double));
  add(m->y, m->nv * sizeof(double));
  add(m->he_next, 2 * m->ne * sizeof(tdv_idx));
  add(m->he_orig, 2 * m->ne * sizeof(tdv_idx));
  add(m->face_he, m->nf * sizeof(tdv_idx));
  add(f->T, f->nhe * sizeof(double));
  add(f->Tp, f->nhe * sizeof(double));
  return s;
}

// The flattening solver's schedule as saved in a checkpoint.
tdv_spd_state solver_state(const std::string &path) {
  tdv_err err{};
  tdv_checkpoint *c = tdv_checkpoint_open(path.c_str(), &err);
  REQUIRE(c);
  size_t bytes = 0;
  const void *p = tdv_checkpoint_find(c, "flatten.solver", &bytes);
  REQUIRE(p);
  REQUIRE(bytes >= sizeof(tdv_spd_state));
  tdv_spd_state st;
  std::memcpy(&st, p, sizeof st);
  tdv_checkpoint_close(c);
  return st;
}

tdv_scene library_scene() {
  tdv_scene sc = tdvt::patch_scene(TDV_INITIAL_LATTICE, 12, 10, 0.3, 7);
  sc.duration = 0.5; // 100 steps
  sc.output_every = 5;
  sc.events = 1;
  return sc;
}

const int kEvery = 5;

// Step sim from its step count to `to`, recording a row every kEvery steps.
void advance(tdv_sim *sim, long to, recorder &rec, long *events) {
  tdv_err err{};
  for (long k = (long)tdv_sim_step_count(sim) + 1; k <= to; k++) {
    REQUIRE(tdv_sim_step(sim, &err) == TDV_OK);
    tdv_idx n = 0;
    (void)tdv_sim_last_events(sim, &n);
    *events += n;
    if (k % kEvery == 0) rec.row(sim, &err);
  }
}

// Lines of text, each checked to have as many fields as the first.
void check_whole_rows(const std::string &path) {
  const std::string text = slurp(path);
  REQUIRE(!text.empty());
  CHECK(text.back() == '\n');
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  const long fields = std::count(line.begin(), line.end(), ',');
  while (std::getline(in, line)) CHECK(std::count(line.begin(), line.end(), ',') == fields);
}

} // namespace

TEST_CASE("library: a run checkpointed at any step resumes with the uninterrupted run's bits",
          "[regress][resume]") {
  // The flattening's multigrid hierarchy is rebuilt every 32 solves or
  // after a slow solve and changes CG's iterates at round-off, so the
  // stops include the step just after a rebuild, the one just before, a
  // step that leaves the hierarchy marked stale (if the run has one), step
  // 0 and steps between rows.  The probe run finds those steps from its
  // own checkpoints.
  tdv_geom geo = tdvt::exact_geom();
  const tdv_scene sc = library_scene();
  const long steps = tdv_scene_steps(&sc);
  tdv_err err{};
  const std::string ck = scratch("lib.checkpoint");

  recorder ref;
  long ref_events = 0;
  std::vector<long> rebuilt, stale;
  sim_ptr a(tdv_sim_alloc(&sc, &geo, &err));
  REQUIRE(a);
  ref.row(a.get(), &err);
  int64_t setups = 0;
  for (long k = 1; k <= steps; k++) {
    advance(a.get(), k, ref, &ref_events);
    REQUIRE(tdv_sim_checkpoint(a.get(), ck.c_str(), nullptr, 0, &err) == TDV_OK);
    const tdv_spd_state st = solver_state(ck);
    if (st.setups > setups) rebuilt.push_back(k);
    if (st.stale) stale.push_back(k);
    setups = st.setups;
  }
  const std::string ref_state = state_bytes(a.get());
  REQUIRE(rebuilt.size() >= 3); // the first solve, then every ~10 steps
  std::vector<long> stops = {0, 1, rebuilt[1], rebuilt[1] - 1, rebuilt[2], 13, steps - 1};
  if (!stale.empty()) stops.push_back(stale[0]);
  INFO("rebuilt in steps " << rebuilt[0] << ", " << rebuilt[1] << ", " << rebuilt[2]
                           << "; stale after " << (stale.empty() ? -1 : stale[0]));

  for (long stop : stops) {
    INFO("stopped after step " << stop);
    recorder rec;
    long events = 0;
    sim_ptr b(tdv_sim_alloc(&sc, &geo, &err));
    REQUIRE(b);
    rec.row(b.get(), &err);
    advance(b.get(), stop, rec, &events);
    REQUIRE(tdv_sim_checkpoint(b.get(), ck.c_str(), nullptr, 0, &err) == TDV_OK);
    b.reset();
    sim_ptr c(tdv_sim_resume(&sc, &geo, ck.c_str(), nullptr, 0, &err));
    REQUIRE(c);
    CHECK(tdv_sim_step_count(c.get()) == stop);
    advance(c.get(), steps, rec, &events);
    CHECK(rec.text == ref.text);
    CHECK(state_bytes(c.get()) == ref_state);
    CHECK(events == ref_events);
  }
}

TEST_CASE("library: resume refuses another scene, a damaged file, another mesh",
          "[regress][resume]") {
  tdv_geom geo = tdvt::exact_geom();
  tdv_scene sc = library_scene();
  tdv_err err{};
  const std::string ck = scratch("refuse.checkpoint");
  sim_ptr a(tdv_sim_alloc(&sc, &geo, &err));
  REQUIRE(a);
  for (int k = 0; k < 3; k++) REQUIRE(tdv_sim_step(a.get(), &err) == TDV_OK);
  int64_t mark = 42;
  tdv_checkpoint_item extra[1] = {{"test.mark", &mark, sizeof mark}};
  REQUIRE(tdv_sim_checkpoint(a.get(), ck.c_str(), extra, 1, &err) == TDV_OK);
  SECTION("the caller's own blocks come back") {
    int64_t back = 0;
    tdv_checkpoint_item in[1] = {{"test.mark", &back, sizeof back}};
    sim_ptr c(tdv_sim_resume(&sc, &geo, ck.c_str(), in, 1, &err));
    REQUIRE(c);
    CHECK(back == 42);
    // Without the block the file holds one the caller did not ask for.
    sim_ptr d(tdv_sim_resume(&sc, &geo, ck.c_str(), nullptr, 0, &err));
    CHECK(!d);
    CHECK(err.code == TDV_EPARSE);
    CHECK(std::string(err.msg).find("test.mark") != std::string::npos);
  }
  SECTION("another scene: the message names the line of the resolved scene") {
    tdv_scene other = sc;
    other.passive_rate = 5;
    sim_ptr c(tdv_sim_resume(&other, &geo, ck.c_str(), extra, 1, &err));
    CHECK(!c);
    CHECK(err.code == TDV_EPARSE);
    CHECK(std::string(err.msg).find("differs") != std::string::npos);
  }
  SECTION("a truncated or corrupted file") {
    std::string text = slurp(ck);
    std::ofstream(ck, std::ios::binary) << text.substr(0, text.size() / 2);
    sim_ptr c(tdv_sim_resume(&sc, &geo, ck.c_str(), extra, 1, &err));
    CHECK(!c);
    CHECK(err.code == TDV_EPARSE);
    CHECK(std::string(err.msg).find("truncated") != std::string::npos);
    text[text.size() / 2] ^= 1;
    std::ofstream(ck, std::ios::binary) << text;
    c.reset(tdv_sim_resume(&sc, &geo, ck.c_str(), extra, 1, &err));
    CHECK(!c);
    CHECK(std::string(err.msg).find("checksum") != std::string::npos);
  }
  SECTION("no file") {
    sim_ptr c(tdv_sim_resume(&sc, &geo, scratch("none.checkpoint").c_str(), extra, 1, &err));
    CHECK(!c);
    CHECK(err.code == TDV_EIO);
  }
}

namespace {

// A scene file for the program; `more` adds sections.
std::string cli_scene(const std::string &name, const std::string &run, const std::string &initial,
                      const std::string &more = "") {
  return write_file(name + ".ini", "[run]\nseed = 4\n" + run + "\n[initial]\n" + initial +
                                       "\n[output]\npictures = 0\nevents = 1\n" + more);
}

void check_same_outputs(const std::string &a, const std::string &b) {
  for (const char *f : {"/series.csv", "/events.csv", "/final.mesh"}) {
    INFO(f);
    const std::string x = slurp(a + f), y = slurp(b + f);
    REQUIRE(x.size() > 100);
    CHECK(x == y);
  }
}

} // namespace

TEST_CASE("tdv run --stop-after and --resume: byte-identical outputs, whatever the scene",
          "[regress][resume]") {
  // The stops chain (stopped, resumed, stopped again, resumed to the end).
  // The scenes cover the state a checkpoint must carry: the static ring and
  // the dynamic one, the code's threshold criterion with its refractory
  // clocks, hard disks, the elastic model (free and pinned), and a start
  // from a mesh file (whose edge ids are canonical at t = 0 but not after
  // flips).
  const std::string lattice = "kind = lattice\nnx = 12\nny = 10\nshear = 0.3";
  struct variant {
    std::string name, run, initial, more;
  } variants[] = {
      {"static", "duration = 0.6\noutput_every = 7", lattice, ""},
      {"code_rule", "duration = 0.6\noutput_every = 10", lattice,
       "[t1]\nthreshold = 0.06\nrefractory = 20\n[passive]\nring = dynamic\n"},
      {"disks", "duration = 0.4\noutput_every = 10", "kind = hard_disks\nnx = 10\nny = 8", ""},
      // the elastic model: its cell vertices, pins and last solve report
      // are run state (the warm start of every solve)
      {"elastic", "duration = 0.4\noutput_every = 10", lattice,
       "[cells]\nmodel = elastic\niso = 0.2\n"},
      {"elastic_pinned", "duration = 0.4\noutput_every = 10", lattice,
       "[cells]\nmodel = elastic\n[walls]\nkind = pinned\n"},
  };
  for (const variant &v : variants) {
    INFO(v.name);
    const std::string scene = cli_scene(v.name, v.run, v.initial, v.more);
    const std::string whole = scratch(v.name + "_whole"), part = scratch(v.name + "_part");
    REQUIRE(tdv("run " + scene + " --out " + whole, v.name).status == 0);
    run_result r = tdv("run " + scene + " --out " + part + " --stop-after 23", v.name);
    REQUIRE(r.status == 3);
    CHECK(r.err.find("stopped by signal 15 after step 23") != std::string::npos);
    CHECK(slurp(part + "/status").rfind("3 stopped by signal 15 after step 23", 0) == 0);
    check_whole_rows(part + "/series.csv");
    check_whole_rows(part + "/events.csv");
    REQUIRE(tdv("run --resume " + part + " --stop-after 61", v.name).status == 3);
    r = tdv("run --resume " + part, v.name);
    REQUIRE(r.status == 0);
    CHECK(slurp(part + "/status").rfind("0 finished", 0) == 0);
    CHECK(access((part + "/checkpoint").c_str(), F_OK) != 0); // a finished run keeps none
    check_same_outputs(whole, part);
  }
  // A start from a mesh file: the final.mesh of a run whose flips moved
  // its edge ids away from the canonical order.
  const std::string first = scratch("static_whole");
  const std::string scene = cli_scene("from_file", "duration = 0.3\noutput_every = 5",
                                      "kind = file\nfile = " + first + "/final.mesh");
  const std::string whole = scratch("file_whole"), part = scratch("file_part");
  REQUIRE(tdv("run " + scene + " --out " + whole, "file").status == 0);
  REQUIRE(tdv("run " + scene + " --out " + part + " --stop-after 11", "file").status == 3);
  REQUIRE(tdv("run --resume " + part, "file").status == 0);
  check_same_outputs(whole, part);
}

TEST_CASE("SIGTERM and SIGINT from outside stop a run between steps and it resumes exactly",
          "[regress][resume]") {
  // The signal is sent when series.csv has reached k rows, so the stop
  // falls at a step the test does not choose: whichever it is, the files
  // are whole and the resumed run ends with the uninterrupted bytes.  The
  // run is long (1000 steps of a 12 x 10 patch, ~0.3 s) so that the signal
  // arrives well before its end (at step 60 or 120).
  const std::string scene = cli_scene("signal", "duration = 5\noutput_every = 20",
                                      "kind = lattice\nnx = 12\nny = 10\nshear = 0.3");
  const std::string whole = scratch("signal_whole");
  REQUIRE(tdv("run " + scene + " --out " + whole, "signal").status == 0);
  struct stop {
    int sig;
    long rows;
  } stops[] = {{SIGTERM, 3}, {SIGINT, 6}};
  for (const stop &s : stops) {
    INFO("signal " << s.sig << " at " << s.rows << " rows");
    const std::string part = scratch("signal_part_" + std::to_string(s.sig));
    std::remove((part + "/series.csv").c_str());
    const int pid = tdvt::start_tdv({"run", scene, "--out", part}, part + "_io");
    REQUIRE(pid > 0);
    while (tdvt::count_lines(part + "/series.csv") < s.rows + 1) usleep(1000);
    REQUIRE(kill(pid, s.sig) == 0);
    REQUIRE(tdvt::wait_exit(pid) == 3);
    const std::string status = slurp(part + "/status");
    CHECK(status.rfind("3 stopped by signal " + std::to_string(s.sig), 0) == 0);
    check_whole_rows(part + "/series.csv");
    CHECK(tdvt::count_lines(part + "/series.csv") < 52); // stopped before the end
    REQUIRE(tdv("run --resume " + part, "signal").status == 0);
    check_same_outputs(whole, part);
  }
}

TEST_CASE("tdv run --resume refuses what it cannot continue, exit 2", "[regress][resume]") {
  const std::string scene = cli_scene("refuse", "duration = 0.2\noutput_every = 5",
                                      "kind = lattice\nnx = 8\nny = 6");
  const std::string dir = scratch("refuse_dir");
  REQUIRE(tdv("run " + scene + " --out " + dir, "refuse").status == 0);
  run_result r = tdv("run --resume " + dir, "refuse");
  CHECK(r.status == 2); // finished: nothing to resume, status kept
  CHECK(r.err.find("no checkpoint") != std::string::npos);
  CHECK(slurp(dir + "/status").rfind("0 finished", 0) == 0);
  REQUIRE(tdv("run " + scene + " --out " + dir + " --stop-after 9", "refuse").status == 3);
  // The scene of the run dir edited after the stop.
  std::string text = slurp(dir + "/scene.ini");
  const std::string ini = dir + "/scene.ini";
  std::ofstream(ini) << text + "\n[source]\nstrength = 1\n";
  r = tdv("run --resume " + dir, "refuse");
  CHECK(r.status == 2);
  CHECK(r.err.find("differs from the one checkpoint") != std::string::npos);
  std::ofstream(ini) << text;
  // A damaged checkpoint.
  const std::string ck = slurp(dir + "/checkpoint");
  std::ofstream(dir + "/checkpoint", std::ios::binary) << ck.substr(0, ck.size() - 40);
  r = tdv("run --resume " + dir, "refuse");
  CHECK(r.status == 2);
  CHECK(r.err.find("truncated") != std::string::npos);
  std::ofstream(dir + "/checkpoint", std::ios::binary) << ck;
  CHECK(tdv("run --resume " + dir, "refuse").status == 0);
  CHECK(tdv("run --resume " + dir + " --out x", "refuse").status == 2);
  CHECK(tdv("run " + scene + " --stop-after -1", "refuse").status == 2);
}
