// Runs of the elastic model ([cells] model = elastic): no bowtie after any
// cell-shape solve (lattice and hard disks), byte-identical reruns, the
// series columns of the model, a restart from final.mesh with the same
// cell vertices, pinned walls, and bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern "C" {
#include "tdv/tdv_elastic.h"
#include "tdv/tdv_mesh_io.h"
#include "tdv/tdv_scene.h"
#include "tdv/tdv_sim.h"
}
#include "mesh_fixtures.h"
#include "owners.h"
#include "program.h"
#include "scratch.h"

namespace {

using tdvt::scratch;

std::string write_file(const std::string &name, const std::string &text) {
  const std::string path = scratch(name);
  std::ofstream(path) << text;
  return path;
}

tdvt::run_result tdv(const std::string &args, const std::string &tag) {
  return tdvt::run_tdv(args, scratch(tag + "_io"));
}

// The columns of a series.csv: the header's names and every row's values.
struct series {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  double at(size_t row, const std::string &name) const {
    for (size_t i = 0; i < names.size(); i++)
      if (names[i] == name) return rows.at(row).at(i);
    FAIL("no column " << name);
    return 0;
  }
};

series read_series(const std::string &path) {
  series s;
  std::istringstream in(tdvt::slurp(path));
  std::string line, cell;
  std::getline(in, line);
  std::istringstream head(line);
  while (std::getline(head, cell, ',')) s.names.push_back(cell);
  while (std::getline(in, line)) {
    std::istringstream r(line);
    std::vector<double> v;
    while (std::getline(r, cell, ',')) v.push_back(std::stod(cell));
    REQUIRE(v.size() == s.names.size());
    s.rows.push_back(v);
  }
  return s;
}

// Counts the bowties of the cell vertices as the T1 stage starts, i.e.
// right after each step's solve.
struct bowtie_probe {
  tdv_sim *sim = nullptr;
  const tdv_geom *geo = nullptr;
  long solves = 0, bowties = 0;
};

void probe_hook(void *ctx, tdv_sim_stage st) {
  bowtie_probe *p = static_cast<bowtie_probe *>(ctx);
  if (st != TDV_STAGE_T1) return;
  p->solves++;
  p->bowties += tdv_elastic_bowties(tdv_sim_mesh(p->sim), tdv_sim_cell_vertices(p->sim), p->geo);
}

tdv_scene elastic_scene(int kind, int nx, int ny, double duration) {
  tdv_scene sc = tdv_scene_default();
  sc.seed = 5;
  sc.initial_kind = kind;
  sc.nx = nx;
  sc.ny = ny;
  sc.duration = duration;
  sc.pictures = 0;
  sc.has_cells = 1;
  sc.cells_model = TDV_CELLS_ELASTIC;
  tdv_err err{};
  REQUIRE(tdv_scene_finish(&sc, &err) == TDV_OK);
  return sc;
}

} // namespace

TEST_CASE("elastic: no interface is a bowtie after any solve, lattice and hard disks",
          "[regress][elastic]") {
  // The angle penalty 1 - e.t is 2 for a reversed interface: a bowtie
  // costs Lambda / Ne, far above any shape gain, so the minimum has none;
  // the T1 stage's rotated warm starts may leave some, which the next
  // solve must remove.
  tdv_geom geo = tdvt::exact_geom();
  for (int kind : {TDV_INITIAL_LATTICE, TDV_INITIAL_HARD_DISKS}) {
    INFO("initial kind " << kind);
    const bool disks = kind == TDV_INITIAL_HARD_DISKS;
    const tdv_scene sc = elastic_scene(kind, disks ? 10 : 12, disks ? 8 : 11, 0.4);
    CHECK(sc.t1_threshold == 0.06); // the elastic defaults (reference §4.1)
    CHECK(sc.t1_refractory == 20);
    tdv_err err{};
    tdvt::sim_ptr sim(tdv_sim_alloc(&sc, &geo, &err));
    INFO(err.msg);
    REQUIRE(sim);
    CHECK(tdv_elastic_bowties(tdv_sim_mesh(sim.get()), tdv_sim_cell_vertices(sim.get()), &geo) == 0);
    bowtie_probe p;
    p.sim = sim.get();
    p.geo = &geo;
    tdv_sim_set_hook(sim.get(), probe_hook, &p);
    int64_t flips = 0;
    for (long k = 0; k < tdv_scene_steps(&sc); k++) REQUIRE(tdv_sim_step(sim.get(), &err) == TDV_OK);
    tdv_sim_row row;
    REQUIRE(tdv_sim_measure(sim.get(), &row, &err) == TDV_OK);
    flips = row.t1_total;
    CHECK(p.solves == tdv_scene_steps(&sc));
    CHECK(p.bowties == 0);
    CHECK(flips > 0); // the criterion is exercised
  }
}

TEST_CASE("elastic: byte-identical reruns, the model's columns, a restart from final.mesh",
          "[regress][elastic]") {
  const std::string scene = write_file(
      "rerun.ini", "[run]\nseed = 3\nduration = 0.3\noutput_every = 10\n[initial]\nnx = 12\n"
                   "ny = 10\n[cells]\nmodel = elastic\niso = 0.2\n[output]\npictures = 0\n");
  const std::string a = scratch("rerun_a"), b = scratch("rerun_b");
  REQUIRE(tdv("run " + scene + " --out " + a, "a").status == 0);
  REQUIRE(tdv("run " + scene + " --out " + b, "b").status == 0);
  for (const char *f : {"/series.csv", "/final.mesh"}) CHECK(tdvt::slurp(a + f) == tdvt::slurp(b + f));
  const series s = read_series(a + "/series.csv");
  const std::vector<std::string> tail = {"iso_strain", "iso_angle", "elastic_energy",
                                         "elastic_residual", "elastic_iterations"};
  REQUIRE(s.names.size() > tail.size());
  for (size_t i = 0; i < tail.size(); i++) CHECK(s.names[s.names.size() - tail.size() + i] == tail[i]);
  for (size_t r = 0; r < s.rows.size(); r++) {
    CHECK(s.at(r, "elastic_residual") <= 1e-4); // [cells] tol, or 100 tol when stationary
    CHECK(s.at(r, "elastic_iterations") >= 1);
    CHECK(s.at(r, "elastic_energy") > 0);
  }
  // iso = 0.2 elongates the cells along y (S0's 1 + iso axis): the strain
  // axis is near pi/2 from the start.
  CHECK(std::fabs(s.at(0, "iso_angle") - std::acos(0.0)) < 0.3);
  CHECK(s.at(0, "iso_strain") > 0.1);

  // A start from that final.mesh keeps its cell vertices, bit for bit.
  tdv_scene sc = tdv_scene_default();
  sc.seed = 3;
  sc.initial_kind = TDV_INITIAL_FILE;
  std::snprintf(sc.file, sizeof sc.file, "%s/final.mesh", a.c_str());
  sc.has_cells = 1;
  sc.cells_model = TDV_CELLS_ELASTIC;
  sc.pictures = 0;
  tdv_err err{};
  REQUIRE(tdv_scene_finish(&sc, &err) == TDV_OK);
  tdv_geom geo = tdvt::exact_geom();
  tdvt::sim_ptr sim(tdv_sim_alloc(&sc, &geo, &err));
  REQUIRE(sim);
  tdv_mesh *m = nullptr;
  tdv_fields *f = nullptr;
  tdv_mesh_io_faces faces{};
  REQUIRE(tdv_mesh_io_read(sc.file, nullptr, &m, &f, &faces, &err) == TDV_OK);
  const tdv_idx nf = m->nf;
  const std::vector<double> file(faces.cell_vertices, faces.cell_vertices + 2 * nf);
  tdv_mesh_io_faces_free(&faces);
  tdv_mesh_free(m);
  tdv_fields_free(f);
  const double *cc = tdv_sim_cell_vertices(sim.get());
  CHECK(std::vector<double>(cc, cc + 2 * nf) == file);
  REQUIRE(tdv_sim_step(sim.get(), &err) == TDV_OK);
}

TEST_CASE("elastic: a scene without [cells] writes the Voronoi model's columns only",
          "[regress][elastic]") {
  const std::string scene = write_file(
      "voronoi.ini", "[run]\nseed = 3\nduration = 0.05\n[initial]\nnx = 8\nny = 8\n"
                     "[output]\npictures = 0\n");
  const std::string out = scratch("voronoi");
  REQUIRE(tdv("run " + scene + " --out " + out, "voronoi").status == 0);
  const std::string head = tdvt::slurp(out + "/series.csv").substr(0, 400);
  CHECK(head.find("iso_strain") == std::string::npos);
  CHECK(tdvt::slurp(out + "/scene.ini").find("[cells]") == std::string::npos);
}

TEST_CASE("elastic: pinned walls hold the patch while T1s continue and isogonal strain builds",
          "[regress][elastic]") {
  // Pinned walls hold the centroids of the cells with a boundary face
  // (weight 5000 against moduli of 1), so the cell patch keeps its shape:
  // its aspect ratio (second moments of all cell centroids, measured
  // against t = 0) may change only through the interior cells the pinned
  // ring encloses, which move with the tension triangulation's
  // rearrangements inside a fixed frame.  Margin 0.12: under half of the
  // free patch's change at the same time (0.29 at t = 0.4, 1 +- 0.065 seen
  // with pins; docs/elastic.md).  The tension triangulation still flows by
  // T1s, so the cells' map from tension space (the isogonal strain) grows.
  const std::string base =
      "[run]\nseed = 2\nduration = 0.4\noutput_every = 20\n[initial]\nnx = 16\nny = 14\n"
      "[cells]\nmodel = elastic\n[output]\npictures = 0\n";
  const std::string free_run = scratch("free"), pinned_run = scratch("pinned");
  REQUIRE(tdv("run " + write_file("free.ini", base) + " --out " + free_run, "free").status == 0);
  REQUIRE(tdv("run " + write_file("pinned.ini", base + "[walls]\nkind = pinned\n") + " --out " +
                  pinned_run,
              "pinned")
              .status == 0);
  const series fr = read_series(free_run + "/series.csv"), pn = read_series(pinned_run + "/series.csv");
  const size_t last = pn.rows.size() - 1;
  for (size_t r = 0; r <= last; r++) CHECK(std::fabs(pn.at(r, "aspect_ratio") - 1) < 0.12);
  CHECK(fr.at(last, "aspect_ratio") > 1.2);
  CHECK(pn.at(last, "t1_total") > 0);
  CHECK(pn.at(last, "iso_strain") > pn.at(0, "iso_strain") + 0.1);
  WARN("T1s by t = 0.4: pinned " << pn.at(last, "t1_total") << ", free " << fr.at(last, "t1_total"));
}

TEST_CASE("elastic: bad input exits 2 naming file, line and key", "[regress][elastic]") {
  struct bad {
    std::string name, text, expect;
  } cases[] = {
      {"voronoi_key", "[run]\nseed = 1\n[cells]\nmodel = voronoi\nmu = 2\n",
       "bad_voronoi_key.ini:5: [cells] mu needs [cells] model = elastic"},
      {"walls_only", "[run]\nseed = 1\n[walls]\nkind = pinned\n",
       "bad_walls_only.ini:4: [walls] kind needs [cells] model = elastic"},
      {"negative", "[run]\nseed = 1\n[cells]\nmodel = elastic\nmu = -1\n", "bad_negative.ini:5"},
      {"no_cell_inside",
       "[run]\nseed = 1\n[initial]\nnx = 8\nny = 8\n[cells]\nmodel = elastic\n[walls]\n"
       "kind = slip_y\nposition = 0\n",
       "bad_no_cell_inside.ini:10: [walls] position = 0 leaves no cell inside"},
  };
  for (const bad &c : cases) {
    INFO(c.name);
    const std::string path = write_file("bad_" + c.name + ".ini", c.text);
    tdvt::run_result r = tdv("run " + path + " --out " + scratch("bad_out"), c.name);
    CHECK(r.status == 2);
    CHECK(r.err.find(c.expect) != std::string::npos);
    INFO(r.err);
  }
  tdvt::run_result r =
      tdv("check " + write_file("set.ini", "[run]\nseed = 1\n") + " --set cells.iso=0.2", "set");
  CHECK(r.status == 2);
  CHECK(r.err.find("--set cells.iso needs [cells] model = elastic") != std::string::npos);
}
