// test_exchange_run.cpp -- runs with [passive] boundary = exchange: the mesh
// stays a disk after every step, the gauge holds the area of the patch the
// exchanges leave, reruns and stopped-and-resumed runs are byte-identical,
// the final.mesh of such a run starts another, and the elastic model
// refuses the key.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern "C" {
#include "tdv/tdv_gauge.h"
#include "tdv/tdv_scene.h"
#include "tdv/tdv_sim.h"
}
#include "mesh_fixtures.h"
#include "owners.h"
#include "program.h"
#include "scratch.h"

namespace {

using tdvt::run_result;
using tdvt::scratch;
using tdvt::slurp;

// 20 x 14 cells sheared by 0.3: the first faces leave near step 120
// (t = 0.6 tau), five by step 300.
std::string scene_file(const std::string &name, const std::string &ring,
                       const std::string &initial = "kind = lattice\nnx = 20\nny = 14\nshear = 0.3",
                       const std::string &duration = "1.5") {
  const std::string path = scratch(name + ".ini");
  std::ofstream(path) << "[run]\nseed = 1\nduration = " << duration
                      << "\noutput_every = 10\n[initial]\n"
                      << initial << "\n[passive]\nring = " << ring
                      << "\nboundary = exchange\n[output]\npictures = 0\n";
  return path;
}

run_result tdv(const std::string &args, const std::string &tag) {
  return tdvt::run_tdv(args, scratch(tag + "_io"));
}

// A column's value in the first (first = true) or last row of series.csv.
double value(const std::string &series, const std::string &column, bool first = false) {
  std::istringstream in(slurp(series));
  std::string header, line, last;
  std::getline(in, header);
  while (std::getline(in, line) && !(first && !last.empty())) last = line;
  std::vector<std::string> names, values;
  std::string cell;
  for (std::istringstream h(header); std::getline(h, cell, ',');) names.push_back(cell);
  for (std::istringstream v(last); std::getline(v, cell, ',');) values.push_back(cell);
  for (size_t i = 0; i < names.size() && i < values.size(); i++)
    if (names[i] == column) return std::stod(values[i]);
  FAIL("no column " << column);
  return NAN;
}

} // namespace

TEST_CASE("exchange: every step leaves a disk whose area the gauge keeps", "[regress][exchange]") {
  tdv_scene sc = tdvt::patch_scene(TDV_INITIAL_LATTICE, 20, 14, 0.3, 1);
  sc.boundary = TDV_BOUNDARY_EXCHANGE;
  sc.ring = TDV_RING_DYNAMIC;
  tdv_geom g = tdvt::exact_geom();
  tdv_err err{};
  tdvt::sim_ptr sim(tdv_sim_alloc(&sc, &g, &err));
  REQUIRE(sim);
  const tdv_mesh *m = tdv_sim_mesh(sim.get());
  std::vector<double> x0, y0;
  tdv_idx ne0, nf0, ne, nf;
  tdv_mesh_live_counts(m, &ne0, &nf0);
  // Free slots for as many faces and edges as the outline has edges.
  CHECK(m->nf - nf0 == m->ne - ne0);
  CHECK(m->nf - nf0 == 2 * (20 - 1) + 2 * (14 - 1));
  long changes = 0;
  for (int k = 0; k < 300; k++) {
    x0.assign(m->x, m->x + m->nv);
    y0.assign(m->y, m->y + m->nv);
    tdv_idx nf_before;
    tdv_mesh_live_counts(m, &ne, &nf_before);
    REQUIRE(tdv_sim_step(sim.get(), &err) == TDV_OK);
    REQUIRE(tdv_mesh_check(m, &g, &err) == TDV_OK); // one boundary loop, V - E + F = 1
    tdv_mesh_live_counts(m, &ne, &nf);
    changes += nf != nf_before;
    // The gauge restores the previous step's area of the patch as the
    // exchanges left it: the new topology at the old positions.
    const double now = tdv_gauge_total_area(m, m->x, m->y);
    const double then = tdv_gauge_total_area(m, x0.data(), y0.data());
    CHECK(std::fabs(now - then) <= 1e-12 * then);
  }
  tdv_sim_row row;
  REQUIRE(tdv_sim_measure(sim.get(), &row, &err) == TDV_OK);
  REQUIRE(row.exchange == 1);
  CHECK(row.exits > 0);
  CHECK(changes > 0);
  // Every exchange changed the live face count by one, and the counters
  // say how many: F(end) = F(0) - exits + entries.
  CHECK(nf == nf0 - row.exits + row.entries);
}

TEST_CASE("exchange: reruns, stops and resumes across exchanges are byte-identical",
          "[regress][exchange]") {
  for (const char *ring : {"static", "dynamic"}) {
    INFO(ring);
    const std::string scene = scene_file(std::string("ex_") + ring, ring);
    const std::string a = scratch(std::string("ex_a_") + ring),
                      b = scratch(std::string("ex_b_") + ring),
                      part = scratch(std::string("ex_part_") + ring);
    REQUIRE(tdv("run " + scene + " --out " + a, ring).status == 0);
    REQUIRE(tdv("run " + scene + " --out " + b, ring).status == 0);
    // stopped after faces left (step 150) and again at 250
    REQUIRE(tdv("run " + scene + " --out " + part + " --stop-after 150", ring).status == 3);
    REQUIRE(tdv("run --resume " + part + " --stop-after 250", ring).status == 3);
    REQUIRE(tdv("run --resume " + part, ring).status == 0);
    CHECK(value(a + "/series.csv", "boundary_exits") > 0);
    for (const char *f : {"/series.csv", "/final.mesh"}) {
      INFO(f);
      const std::string x = slurp(a + f);
      REQUIRE(x.size() > 100);
      CHECK(x == slurp(b + f));
      CHECK(x == slurp(part + f));
    }
  }
  // The final.mesh of an exchange run (free slots left out) starts a run.
  const std::string from = scene_file(
      "ex_file", "dynamic", "kind = file\nfile = " + scratch("ex_a_dynamic") + "/final.mesh",
      "0.1");
  const std::string out = scratch("ex_from_file");
  run_result r = tdv("run " + from + " --out " + out, "file");
  INFO(r.err);
  REQUIRE(r.status == 0);
  // its first row measures the mesh the first run ended with
  for (const char *c : {"cells", "perimeter", "ring_fraction", "boundary_obtuse"}) {
    INFO(c);
    CHECK(value(out + "/series.csv", c, true) ==
          Approx(value(scratch("ex_a_dynamic") + "/series.csv", c)).epsilon(1e-12));
  }
}

TEST_CASE("exchange: the elastic model refuses it, exit 2", "[regress][exchange]") {
  const std::string path = scratch("ex_elastic.ini");
  std::ofstream(path) << "[run]\nseed = 1\n[passive]\nboundary = exchange\n[cells]\nmodel = elastic\n";
  run_result r = tdv("check " + path, "elastic");
  CHECK(r.status == 2);
  CHECK(r.err.find("boundary = exchange needs [cells] model = voronoi") != std::string::npos);
}
