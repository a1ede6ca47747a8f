// `tdv run` end to end: reproducibility, the exact Delaunay criterion after
// every T1 stage, the unperturbed fixed point, the self-limiting flow of a
// sheared lattice, failures that keep the last good state, and bad input.
// The binary is the one built with the tests (TDV_BINARY).
#include <catch2/catch.hpp>

#include <array>
#include <filesystem>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

extern "C" {
#include "tdv/tdv_flatten.h"
#include "tdv/tdv_ltc.h"
#include "tdv/tdv_mesh_io.h"
#include "tdv/tdv_scene.h"
#include "tdv/tdv_sim.h"
}
#include "mesh_fixtures.h"
#include "program.h"
#include "scratch.h"

namespace {

using tdvt::scratch;

// A small scene written to a file; extra lines are appended (later keys of
// a section must not repeat: callers only add new sections).
std::string write_scene(const std::string &name, const std::string &run_extra,
                        const std::string &initial, const std::string &extra = "") {
  std::string path = scratch(name + ".ini");
  std::ofstream f(path);
  f << "[run]\nseed = 3\ndt = 0.005\n" << run_extra << "\n[initial]\n" << initial
    << "\n[output]\npictures = 0\n"
    << extra;
  return path;
}

using tdvt::run_result;
using tdvt::slurp;

run_result run_tdv(const std::string &args, const std::string &tag) {
  return tdvt::run_tdv(args, scratch(tag + "_io"));
}

// series.csv as columns by name.
std::map<std::string, std::vector<double>> read_series(const std::string &path) {
  std::ifstream in(path);
  std::string line, cell;
  std::vector<std::string> names;
  std::map<std::string, std::vector<double>> cols;
  std::getline(in, line);
  std::stringstream hs(line);
  while (std::getline(hs, cell, ',')) names.push_back(cell);
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    for (size_t k = 0; std::getline(ls, cell, ','); k++) cols[names.at(k)].push_back(std::stod(cell));
  }
  return cols;
}

using tdvt::sim_ptr;

tdv_scene small_scene(int kind) { return tdvt::patch_scene(kind, 16, 12, 0.3, 5); }

} // namespace

TEST_CASE("same scene and seed give byte-identical outputs: another seed does not", "[regress][run]") {
  std::string scene = write_scene("repro", "duration = 0.25\noutput_every = 5",
                                  "kind = lattice\nnx = 14\nny = 10\nshear = 0.3");
  for (const char *tag : {"a", "b"}) {
    run_result r = run_tdv("run " + scene + " --out " + scratch(std::string("repro_") + tag), tag);
    REQUIRE(r.status == 0);
  }
  run_result r = run_tdv("run " + scene + " --set run.seed=4 --out " + scratch("repro_c"), "c");
  REQUIRE(r.status == 0);
  for (const char *file : {"/series.csv", "/final.mesh"}) {
    std::string a = slurp(scratch("repro_a") + file), b = slurp(scratch("repro_b") + file),
                c = slurp(scratch("repro_c") + file);
    REQUIRE(a.size() > 1000);
    CHECK(a == b);
    CHECK(a != c);
  }
}

TEST_CASE("with threshold 0 no interior edge violates Delaunay after any T1 stage", "[regress][run]") {
  // bowties counts strictly positive exact in-circle signs (tdv_measure.h):
  // after each stage with the exact criterion every violation has flipped,
  // unless the mesh refused it (none do on these patches: t1_refused = 0).
  tdv_geom geo = tdvt::exact_geom();
  for (int kind : {TDV_INITIAL_LATTICE, TDV_INITIAL_HARD_DISKS}) {
    tdv_scene sc = small_scene(kind);
    tdv_err err{};
    sim_ptr sim(tdv_sim_alloc(&sc, &geo, &err));
    REQUIRE(sim);
    tdv_sim_row row;
    REQUIRE(tdv_sim_measure(sim.get(), &row, &err) == TDV_OK);
    long flips = 0;
    for (int k = 0; k < 150; k++) {
      REQUIRE(tdv_sim_step(sim.get(), &err) == TDV_OK);
      REQUIRE(tdv_sim_measure(sim.get(), &row, &err) == TDV_OK);
      REQUIRE(row.bowties == 0);
      REQUIRE(row.t1_refused == 0);
      flips = row.t1_total;
    }
    CHECK(flips > 20); // the check is not vacuous: T1s happened
  }
}

TEST_CASE("the static boundary ring keeps its t = 0 faces, the dynamic one follows the topology",
          "[regress][run]") {
  // [passive] ring = static fixes the homeostatic faces at t = 0 by face id
  // (face ids survive flips; reference §6.3); dynamic recomputes "faces
  // touching a boundary vertex" after every step's T1s.  On a sheared
  // lattice, flips next to the boundary change which faces touch it, so the
  // two rules part: the static ring must still be the t = 0 set while the
  // topology's own ring differs from it.
  tdv_geom geo = tdvt::exact_geom();
  for (int mode : {TDV_RING_STATIC, TDV_RING_DYNAMIC}) {
    tdv_scene sc = small_scene(TDV_INITIAL_LATTICE);
    sc.ring = mode;
    tdv_err err{};
    sim_ptr sim(tdv_sim_alloc(&sc, &geo, &err));
    REQUIRE(sim);
    const tdv_mesh *m = tdv_sim_mesh(sim.get());
    const std::vector<unsigned char> ring0 = tdvt::ring_of(m);
    CHECK(std::equal(ring0.begin(), ring0.end(), tdv_sim_ring(sim.get())));
    for (int k = 0; k < 200; k++) REQUIRE(tdv_sim_step(sim.get(), &err) == TDV_OK);
    const std::vector<unsigned char> now = tdvt::ring_of(m);
    REQUIRE(now != ring0);  // flips touched the ring: the test can tell the modes apart
    const unsigned char *used = tdv_sim_ring(sim.get());
    const std::vector<unsigned char> ring(used, used + m->nf);
    if (mode == TDV_RING_STATIC) CHECK(ring == ring0);
    // The dynamic ring is retaken at the end of every step: the rule
    // applied to the current topology, which the next step uses.
    if (mode == TDV_RING_DYNAMIC) CHECK(ring == now);
  }
}

TEST_CASE("passive ring_rate is the passive rate unless given, the new flatten keys default to the "
          "reference", "[regress][run]") {
  tdv_scene sc = tdv_scene_default();
  sc.seed = 1;
  sc.passive_rate = 4;
  tdv_err err{};
  REQUIRE(tdv_scene_finish(&sc, &err) == TDV_OK);
  CHECK(sc.ring_rate == 4.0);  // the reference's one k (reference §2.6)
  CHECK(sc.mu_collapse == 1.0);  // its 100 mu_A
  CHECK(sc.boundary_target == TDV_BOUNDARY_TARGET_MEAN);
  CHECK(sc.area_pull == TDV_AREA_PULL_ABSOLUTE);
  tdv_scene given = tdv_scene_default();
  given.seed = 1;
  REQUIRE(tdv_scene_set(&given, "passive.ring_rate=24", &err) == TDV_OK);
  REQUIRE(tdv_scene_set(&given, "flatten.boundary_target=face", &err) == TDV_OK);
  REQUIRE(tdv_scene_finish(&given, &err) == TDV_OK);
  CHECK(given.ring_rate == 24.0);
  CHECK(given.passive_rate == 6.0);
  CHECK(given.boundary_target == TDV_BOUNDARY_TARGET_FACE);
  CHECK(tdv_scene_set(&given, "flatten.boundary_target=outer", &err) == TDV_EPARSE);
  REQUIRE(tdv_scene_set(&given, "flatten.area_pull=ring_mean", &err) == TDV_OK);
  CHECK(given.area_pull == TDV_AREA_PULL_RING_MEAN);
  CHECK(tdv_scene_set(&given, "flatten.area_pull=relative", &err) == TDV_EPARSE);
  // relax = inf, the paper's exact reset, is accepted (its range ends at inf)
  REQUIRE(tdv_scene_set(&given, "flatten.relax=inf", &err) == TDV_OK);
  CHECK(std::isinf(given.relax));
}

TEST_CASE("flatten.area_pull: a bad value exits 2 naming file, line and key; each mode runs",
          "[regress][run]") {
  const std::string bad = write_scene("area_pull_bad", "duration = 0.01", "kind = lattice",
                                      "[flatten]\narea_pull = relative\n");
  run_result r = run_tdv("run " + bad + " --out " + scratch("area_pull_bad_out"), "area_pull_bad");
  CHECK(r.status == 2);
  CHECK(r.err.find("area_pull_bad.ini:10: [flatten] area_pull: 'relative' is not one of: "
                   "absolute, mean, ring_free, ring_mean") != std::string::npos);
  INFO(r.err);
  for (const char *mode : {"mean", "ring_free", "ring_mean"}) {
    INFO(mode);
    const std::string scene =
        write_scene(std::string("area_pull_") + mode, "duration = 0.05\noutput_every = 5",
                    "kind = lattice\nnx = 10\nny = 8\nshear = 0.2",
                    std::string("[flatten]\narea_pull = ") + mode + "\n");
    const std::string out = scratch(std::string("area_pull_out_") + mode);
    REQUIRE(run_tdv("run " + scene + " --out " + out, mode).status == 0);
    CHECK(slurp(out + "/scene.ini").find(std::string("area_pull = ") + mode) != std::string::npos);
  }
}

TEST_CASE("flatten.predict: fewer Newton solves, the same run to within the tolerance",
          "[regress][run]") {
  // The same sheared patch, one row a step, with and without the predictor.
  // Both flatten every step to max |grad| <= gtol Lbar, so positions differ
  // by about gtol / (the smallest stiffness ~ 1/N) ~ 1e-8 relative: far
  // below what moves a T1 decision here, so the T1 counts agree row by row
  // and the measured fields agree to 1e-6.  The predicted starts are closer,
  // so the run makes fewer Newton solves (flatten_iterations summed).
  std::map<std::string, std::vector<double>> s[2];
  for (int p = 0; p < 2; p++) {
    const std::string scene = write_scene("predict" + std::to_string(p),
                                          "duration = 0.5\noutput_every = 1",
                                          "kind = lattice\nnx = 16\nny = 12\nshear = 0.2",
                                          "[flatten]\npredict = " + std::to_string(p) + "\n");
    const std::string out = scratch("predict_out" + std::to_string(p));
    REQUIRE(run_tdv("run " + scene + " --out " + out, "predict" + std::to_string(p)).status == 0);
    s[p] = read_series(out + "/series.csv");
  }
  REQUIRE(s[0]["step"].size() == 101);
  REQUIRE(s[1]["step"].size() == 101);
  double solves[2] = {0, 0};
  for (size_t i = 0; i < s[0]["step"].size(); i++) {
    INFO("row " << i);
    CHECK(s[0]["t1_total"][i] == s[1]["t1_total"][i]);
    for (const char *q : {"q", "aspect_ratio", "elongation"})
      CHECK(s[1][q][i] == Approx(s[0][q][i]).epsilon(1e-6));
    for (int p = 0; p < 2; p++) solves[p] += s[p]["flatten_iterations"][i];
  }
  CHECK(s[1]["t1_total"].back() > 0);
  CHECK(solves[1] < solves[0]);
}

TEST_CASE("an unperturbed, unsheared lattice is a fixed point", "[regress][run]") {
  // All tensions equal: every g_i is equal, the mean-subtracted increment is
  // exactly 0, targets stay compatible and the flattening has nothing to do;
  // every triangle stays equilateral (q = 0) and no kite is past Delaunay.
  tdv_geom geo = tdvt::exact_geom();
  tdv_scene sc = small_scene(TDV_INITIAL_LATTICE);
  sc.noise = 0;
  sc.shear = 0;
  tdv_err err{};
  sim_ptr sim(tdv_sim_alloc(&sc, &geo, &err));
  REQUIRE(sim);
  tdv_sim_row row;
  for (int k = 0; k < 200; k++) REQUIRE(tdv_sim_step(sim.get(), &err) == TDV_OK);
  REQUIRE(tdv_sim_measure(sim.get(), &row, &err) == TDV_OK);
  CHECK(row.t1_total == 0);
  CHECK(row.q < 1e-12);
  const tdv_mesh *m = tdv_sim_mesh(sim.get());
  const tdv_ltc *ltc = tdv_sim_ltc(sim.get());
  double qmax = 0;
  for (tdv_idx f = 0; f < m->nf; f++) qmax = std::max(qmax, ltc[f].q);
  CHECK(qmax < 1e-12);
}

TEST_CASE("a sheared lattice flows by T1s until its nematic order is spent", "[regress][run]") {
  // The paper's self-limiting active plastic flow (sec:coarse_graining,
  // eq:N_dot, eq:total-CE): T1s degrade N, the strain they make is
  // proportional to N, so elongation grows while N is large and stops.
  // Margins from runs of this scene (seeds 1, 2): N(1 tau)/N(0) = 0.13, 0.08;
  // elongation(1 tau) = 1.40, 1.38; after 1.25 tau the elongation never
  // exceeds its value at 1.25 tau by more than 0.002 (it slowly relaxes).
  for (int seed : {1, 2}) {
    std::string scene = write_scene("flow", "duration = 2.5\noutput_every = 50",
                                    "kind = lattice\nnx = 30\nny = 20\nshear = 0.3");
    std::string out = scratch("flow_" + std::to_string(seed));
    REQUIRE(run_tdv("run " + scene + " --set run.seed=" + std::to_string(seed) + " --out " + out,
                    "flow").status == 0);
    auto s = read_series(out + "/series.csv");
    const auto &t = s.at("t"), &N = s.at("N"), &el = s.at("elongation"), &t1 = s.at("t1_total");
    REQUIRE(t.size() == 11); // t = 0, 0.25, ..., 2.5
    CHECK(N[4] < 0.25 * N[0]);          // t = 1: nematic order mostly spent
    CHECK(t1[4] > 300);                 // by T1s
    CHECK(el[4] > 1.25);                // which elongated the patch
    double late_max = 0;
    for (size_t k = 5; k < t.size(); k++) late_max = std::max(late_max, el[k]);
    CHECK(late_max < el[5] + 0.03);     // and then the flow stalls
    // The first T1s flip edges along the stretch axis x (their axes'
    // <cos 2 theta> near 1), and the flips spend the order: by 2.5 tau
    // their axes are spread (measured: 0.951, 0.952 in the first row,
    // |t1_Ny| <= 0.02 there; 0.067, -0.038 in the last).
    const auto &tx = s.at("t1_Nx"), &ty = s.at("t1_Ny");
    CHECK(tx[0] == 0.0);                // no flip before row 0
    CHECK(tx[1] > 0.9);
    CHECK(std::fabs(ty[1]) < 0.1);
    CHECK(std::fabs(tx[10]) < 0.25);
    // The patch at t = 0: a lattice's corners are 60 degrees; every face at
    // the boundary is in the (static) ring; no T1 cycle has ended yet.
    CHECK(s.at("boundary_angle")[0] == Approx(M_PI / 3).epsilon(1e-15));
    CHECK(s.at("boundary_active")[0] == 0.0);
    CHECK(s.at("t1_cycles")[0] == 0.0);
    CHECK(s.at("q_reset")[0] == 0.0);
    // The static ring keeps its share; cycles end, and their minima lie
    // below the mean q (they are each cycle's lowest value).
    CHECK(s.at("ring_fraction")[10] == s.at("ring_fraction")[0]);
    CHECK(s.at("t1_cycles")[10] > 500);  // measured 2441, 2453
    CHECK(s.at("q_reset")[10] > 0.0);
    CHECK(s.at("q_reset")[10] < s.at("q")[10]);  // 0.342 < 0.402, 0.355 < 0.417
  }
}

TEST_CASE("a failing step exits 1 naming the step and keeps the last good state", "[regress][run]") {
  // One Gauss-Newton iteration cannot reach gtol = 1e-15 on a sheared patch.
  std::string scene = write_scene("fail", "duration = 0.05", "kind = lattice\nnx = 10\nny = 8",
                                  "[flatten]\nmax_iter = 1\ngtol = 1e-15\n");
  std::string out = scratch("fail_out");
  std::remove((out + "/final.mesh").c_str());
  run_result r = run_tdv("run " + scene + " --out " + out, "fail");
  CHECK(r.status == 1);
  CHECK(r.err.find("step 1 flatten") != std::string::npos);
  CHECK(r.err.find("last good state (step 0) written to " + out + "/final.mesh") !=
        std::string::npos);
  // ... and how to keep it as a mesh-level regression case.
  CHECK(r.err.find("cp " + out + "/final.mesh CASE/ && tdv case CASE") != std::string::npos);
  std::string mesh = slurp(out + "/final.mesh");
  REQUIRE(mesh.rfind("# tdv mesh", 0) == 0);

  // The last good state is a valid start: kind = file continues from it,
  // and a step failing there is a failed run too (exit 1, not bad input).
  std::string cont = write_scene("cont", "duration = 0.05",
                                 "kind = file\nfile = " + out + "/final.mesh");
  r = run_tdv("run " + cont + " --out " + scratch("cont_out"), "cont");
  CHECK(r.status == 0);
  r = run_tdv("run " + cont + " --set flatten.max_iter=1 --set flatten.gtol=1e-15 --out " +
                  scratch("cont_fail"),
              "cont_fail");
  CHECK(r.status == 1);
  CHECK(r.err.find("step 1 flatten") != std::string::npos);
  CHECK(r.err.find("last good state (step 0) written") != std::string::npos);
}

namespace {

// The state a run holds: positions, per-half-edge tensions by directed
// edge (orig, dest), faces as vertex triples from their first half-edge,
// and the ring flags by face id.  That is what final.mesh keeps: edge ids
// are not kept (a file's edges are renumbered canonically on reading).
struct run_state {
  std::vector<double> x, y;
  std::map<std::pair<tdv_idx, tdv_idx>, std::pair<double, double>> tension;
  std::vector<std::array<tdv_idx, 3>> faces;
  std::vector<unsigned char> ring;
  bool operator==(const run_state &o) const {
    return x == o.x && y == o.y && tension == o.tension && faces == o.faces && ring == o.ring;
  }
};

run_state state_of(const tdv_mesh *m, const tdv_fields *f, const unsigned char *ring) {
  run_state st;
  st.x.assign(m->x, m->x + m->nv);
  st.y.assign(m->y, m->y + m->nv);
  for (tdv_idx h = 0; h < 2 * m->ne; h++)
    st.tension[{m->he_orig[h], tdv_mesh_he_dest(m, h)}] = {f->T[h], f->Tp[h]};
  for (tdv_idx k = 0; k < m->nf; k++) {
    const tdv_idx h = m->face_he[k];
    st.faces.push_back({m->he_orig[h], m->he_orig[m->he_next[h]], m->he_orig[m->he_prev[h]]});
  }
  st.ring.assign(ring, ring + m->nf);
  return st;
}

run_state state_of(const tdv_sim *sim) {
  return state_of(tdv_sim_mesh(sim), tdv_sim_fields(sim), tdv_sim_ring(sim));
}

} // namespace

TEST_CASE("the last good state written after a failed step is the state before that step",
          "[regress][run]") {
  // Three Newton solves a step to a tenth of the default tolerance are too
  // few on this sheared patch at some later step (step 92; at the default
  // tolerance the predictor makes three enough): it fails.  The library
  // runs the same scene and seed (the same numbers: determinism), keeping
  // a copy of the
  // state before each step; the program's final.mesh must be the copy of
  // the step that failed, bit for bit (%.17g), in positions, tensions,
  // topology and ring, and the library's sim must be restored to it.
  const std::string scene = write_scene("late_fail", "duration = 2",
                                        "kind = lattice\nnx = 16\nny = 12\nshear = 0.3",
                                        "[flatten]\nmax_iter = 3\ngtol = 1e-11\n");
  const std::string out = scratch("late_fail_out");
  std::remove((out + "/final.mesh").c_str());
  run_result r = run_tdv("run " + scene + " --out " + out, "late_fail");
  REQUIRE(r.status == 1);

  tdv_scene sc = tdv_scene_default();
  tdv_err err{};
  REQUIRE(tdv_scene_load(scene.c_str(), &sc, &err) == TDV_OK);
  REQUIRE(tdv_scene_finish(&sc, &err) == TDV_OK);
  tdv_geom geo;
  tdv_geom_cgal(&geo, TDV_PREDICATES_EXACT, TDV_CONSTRUCTIONS_DOUBLE); // the scene's table
  sim_ptr sim(tdv_sim_alloc(&sc, &geo, &err));
  REQUIRE(sim);
  run_state before;
  long step = 0, flips = 0;
  tdv_status st = TDV_OK;
  while (st == TDV_OK && step < tdv_scene_steps(&sc)) {
    before = state_of(sim.get());
    st = tdv_sim_step(sim.get(), &err);
    if (st == TDV_OK) {
      tdv_idx n = 0;
      (void)tdv_sim_last_flips(sim.get(), &n);
      flips += n;
      step++;
    }
  }
  REQUIRE(st == TDV_ENOCONV);
  INFO("step " << step + 1 << " failed after " << flips << " flips");
  CHECK(step > 10);  // not the first step: flips changed the topology first
  CHECK(flips > 0);
  CHECK(r.err.find("step " + std::to_string(step + 1) + " flatten") != std::string::npos);
  CHECK(r.err.find("last good state (step " + std::to_string(step) + ") written") !=
        std::string::npos);
  CHECK(state_of(sim.get()) == before); // the failed step was undone

  tdv_mesh *m = nullptr;
  tdv_fields *f = nullptr;
  tdv_mesh_io_faces faces{};
  REQUIRE(tdv_mesh_io_read((out + "/final.mesh").c_str(), nullptr, &m, &f, &faces, &err) == TDV_OK);
  tdvt::mesh_ptr mp(m);
  tdvt::fields_ptr fp(f);
  const run_state written = state_of(m, f, faces.ring);
  tdv_mesh_io_faces_free(&faces);
  CHECK(written.x == before.x);
  CHECK(written.y == before.y);
  CHECK(written.tension == before.tension);
  CHECK(written.faces == before.faces);
  CHECK(written.ring == before.ring);
}

TEST_CASE("a mesh file too small to measure is bad input refused before the output folder is touched",
          "[regress][run]") {
  // A kite (four vertices, no interior one) is a valid mesh file, but a
  // patch without two cells cannot be measured: the first row fails
  // (TDV_EDEGEN).  That is checked with the rest of the input, before
  // anything in --out changes (issue 13): exit 2 naming the file, and an
  // old run's files in the folder stay as they were.
  const double a[2] = {0, 0}, b[2] = {1, 0}, c[2] = {0.5, 0.8}, d[2] = {0.5, -0.7};
  tdvt::mesh_ptr m = tdvt::build(tdvt::kite(a, b, c, d));
  REQUIRE(m);
  tdvt::fields_ptr f(tdv_fields_alloc(2 * m->ne, nullptr));
  REQUIRE(f);
  tdv_fields_set_geometric(f.get(), m.get());
  const double cc[4] = {0.5, 0.1, 0.5, -0.1};
  const std::string file = scratch("kite.mesh");
  tdv_err err{};
  REQUIRE(tdv_mesh_io_write_path(file.c_str(), m.get(), f.get(), cc, nullptr, "test", &err) ==
          TDV_OK);
  const std::string scene = write_scene("kite_file", "duration = 0.05", "kind = file\nfile = " + file);
  const std::string out = scratch("kite_file_out");
  std::filesystem::create_directories(out);
  for (const char *name : {"scene.ini", "series.csv", "final.mesh", "status"})
    std::ofstream(out + "/" + name) << "old " << name << "\n";
  run_result r = run_tdv("run " + scene + " --out " + out, "kite_file");
  CHECK(r.status == 2);
  CHECK(r.err.find("measure: 0 cells") != std::string::npos);
  for (const char *name : {"scene.ini", "series.csv", "final.mesh", "status"})
    CHECK(slurp(out + "/" + name) == std::string("old ") + name + "\n");

  // An unreadable mesh file stays bad input.
  r = run_tdv("run " + write_scene("no_file", "duration = 0.05", "kind = file\nfile = " +
                                   scratch("missing.mesh")) +
                  " --out " + scratch("no_file_out"),
              "no_file");
  CHECK(r.status == 2);
}

TEST_CASE("bad scene input exits 2 naming file, line and key", "[regress][run]") {
  std::string scene = write_scene("bad", "duration = 0.05\ntau_T = 3", "kind = lattice");
  run_result r = run_tdv("run " + scene + " --out " + scratch("bad_out"), "bad");
  CHECK(r.status == 2);
  CHECK(r.err.find(scene + ":5:") != std::string::npos);
  CHECK(r.err.find("tau_T") != std::string::npos);
  r = run_tdv("run " + scene + " --set run.dt=nan", "bad2");
  CHECK(r.status == 2);
  r = run_tdv("check " + write_scene("noseed_ok", "duration = 1", "kind = hard_disks"), "check");
  CHECK(r.status == 0);
  CHECK(r.out.find("kind = hard_disks") != std::string::npos);
  CHECK(r.out.find("noise = 0.074999999999999997") != std::string::npos); // the kind's default
}

TEST_CASE("tdv bench --quick writes its tables with the contracted columns", "[regress][bench]") {
  // Values are timings and are not asserted; the columns are a contract and
  // the exact predicates must have made no wrong decision.
  std::string out = scratch("bench_quick");
  run_result r = run_tdv("bench --quick --out " + out, "bench");
  REQUIRE(r.status == 0);
  std::string steps = slurp(out + "/steps.csv");
  CHECK(steps.rfind("mode,cells,steps,cell_steps_per_s,", 0) == 0);
  CHECK(steps.find("\nnaive,") != std::string::npos);
  CHECK(slurp(out + "/predicates.csv").rfind("predicate,mode,inputs,calls,ns_per_call,wrong\n", 0) == 0);
  CHECK(slurp(out + "/divergence.csv").find(",first_divergent_step,") != std::string::npos);
  std::ifstream pred(out + "/predicates.csv");
  std::string line;
  std::getline(pred, line);
  int exact_rows = 0;
  while (std::getline(pred, line))
    if (line.find(",exact,") != std::string::npos) {
      exact_rows++;
      CHECK(line.substr(line.rfind(',') + 1) == "0");
    }
  CHECK(exact_rows == 6);
}
