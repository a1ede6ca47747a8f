// Out-of-memory paths: every allocation of the core that can fail is made to
// fail in turn (tdv_test_fail_alloc); each call must then report TDV_ENOMEM,
// return nothing and free what it had (the sanitizer build's leak checker
// sees a leak as a failure), and succeed once the failure comes too late.
// The allocations a call makes are counted first (tdv_test_fault_pending),
// so every one of them is failed once: none is absorbed or bypasses the
// fault point.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

extern "C" {
#include <gsl/gsl_errno.h>

#include "tdv/tdv_elastic.h"
#include "tdv/tdv_flatten.h"
#include "tdv/tdv_kite.h"
#include "tdv/tdv_meanfield.h"
#include "tdv/tdv_measure.h"
#include "tdv/tdv_mesh_io.h"
#include "tdv/tdv_plot.h"
#include "tdv/tdv_scene.h"
#include "tdv/tdv_sim.h"
#include "tdv/tdv_status.h"
#include "tdv/tdv_sweep.h"
#include "tdv/tdv_t1.h"
#include "tdv/tdv_table.h"
}
#include "mesh_fixtures.h"
#include "owners.h"
#include "scratch.h"

namespace {

// More fault points than any call here passes.
const long kUnarmed = 1000000000L;

// The allocations make(err) makes when none fails (it must succeed).
int count_allocations(const std::function<bool(tdv_err *)> &make) {
  tdv_err err{};
  tdv_test_fail_alloc(kUnarmed);
  const bool ok = make(&err);
  const long left = tdv_test_fault_pending(TDV_ENOMEM);
  tdv_test_fail_alloc(0);
  INFO(err.msg);
  REQUIRE(ok);
  return static_cast<int>(kUnarmed - left);
}

// Calls make(err) with the n-th allocation failing, for every allocation
// it makes, then with none failing; returns how many allocations it makes.
int exhaust(const std::function<bool(tdv_err *)> &make) {
  const int count = count_allocations(make);
  for (int n = 1; n <= count; n++) {
    tdv_err err{};
    tdv_test_fail_alloc(n);
    const bool ok = make(&err);
    tdv_test_fail_alloc(0);
    INFO("allocation " << n << " of " << count << ": " << err.msg);
    REQUIRE_FALSE(ok);
    REQUIRE(err.code == TDV_ENOMEM);
    REQUIRE(std::string(err.msg).find("out of memory") != std::string::npos);
  }
  tdv_err err{};
  INFO(err.msg);
  REQUIRE(make(&err)); // the same call succeeds again
  return count;
}

// exhaust() on tdv_sim_alloc of scene sc: the allocations a whole
// simulation makes.
int exhaust_sim_alloc(const tdv_scene &sc, tdv_geom *geo) {
  return exhaust([&](tdv_err *err) {
    tdv_sim *sim = tdv_sim_alloc(&sc, geo, err);
    tdv_sim_free(sim);
    return sim != nullptr;
  });
}

// Checks that 60 steps of a simulation of scene sc, each with its row
// measured, pass no allocation of the core, while T1s happen.
void check_steps_allocate_nothing(const tdv_scene &sc, tdv_geom *geo) {
  tdv_err err{};
  tdvt::sim_ptr sim(tdv_sim_alloc(&sc, geo, &err));
  REQUIRE(sim);
  int64_t flips = 0;
  CHECK(count_allocations([&](tdv_err *e) {
          tdv_sim_row row;
          for (int k = 0; k < 60; k++) {
            if (tdv_sim_step(sim.get(), e) != TDV_OK) return false;
            if (tdv_sim_measure(sim.get(), &row, e) != TDV_OK) return false;
          }
          flips = row.t1_total;
          return true;
        }) == 0);
  CHECK(flips > 0); // T1 stages did work
}

tdv_scene small_scene(int kind) { return tdvt::patch_scene(kind, 8, 6, 0.2, 1); }

} // namespace

TEST_CASE("every allocation failure is TDV_ENOMEM and leaks nothing", "[unit][oom]") {
  tdvt::tri_list lat = tdvt::lattice(6, 5, 1.0);
  CHECK(exhaust([&](tdv_err *err) {
          tdv_mesh *m = tdv_mesh_alloc(lat.nv(), lat.xy.data(), lat.nf(), lat.tri.data(), err);
          tdv_mesh_free(m);
          return m != nullptr;
        }) >= 8); // the eight arrays of the mesh, at least
  CHECK(exhaust([&](tdv_err *err) {
          tdv_measure_ws *ws = tdv_measure_ws_alloc(30, 69, 40, err);
          tdv_measure_ws_free(ws);
          return ws != nullptr;
        }) >= 5);
  CHECK(exhaust([&](tdv_err *err) {
          tdv_flatten_ws *ws = tdv_flatten_ws_alloc(30, 69, 40, err);
          tdv_flatten_ws_free(ws);
          return ws != nullptr;
        }) >= 1);
  CHECK(exhaust([&](tdv_err *err) {
          tdv_t1_ws *ws = tdv_t1_ws_alloc(69, err);
          tdv_t1_ws_free(ws);
          return ws != nullptr;
        }) == 4); // the workspace, its flags, the heap and its slots

  // A whole simulation: initial condition, tensions, every workspace, the
  // random number generator (GSL's own allocation).
  tdv_geom geo = tdvt::exact_geom();
  for (int kind : {TDV_INITIAL_LATTICE, TDV_INITIAL_HARD_DISKS}) {
    CHECK(exhaust_sim_alloc(small_scene(kind), &geo) >= 20);
  }
}

TEST_CASE("oom: a T1 stage without a workspace allocates one, with one it allocates nothing",
          "[unit][oom]") {
  // A lattice with one edge flipped to the long diagonal of its rhombus
  // (opposite angles 120 + 120 > 180 degrees): the stage flips it back, and
  // the test flips it again for the next call (flips allocate nothing).
  tdv_geom geo = tdvt::exact_geom();
  tdvt::mesh_ptr m = tdvt::build(tdvt::lattice(5, 5, 1.0));
  REQUIRE(m);
  tdv_idx e = 0;
  while (!tdv_mesh_edge_interior(m.get(), e)) e++;
  REQUIRE(tdv_mesh_flip(m.get(), e, &geo, nullptr) == TDV_OK);
  const tdv_t1_opts opt = tdv_t1_opts_default();
  auto stage = [&](tdv_t1_ws *ws, tdv_err *err) {
    tdv_t1_report rep{};
    const bool ok = tdv_t1_stage(m.get(), nullptr, &geo, &opt, 1, nullptr, nullptr, 0, ws, &rep,
                                 err) == TDV_OK;
    if (ok) {
      CHECK(rep.flips == 1);
      REQUIRE(tdv_mesh_flip(m.get(), e, &geo, nullptr) == TDV_OK);
    }
    return ok;
  };
  CHECK(exhaust([&](tdv_err *err) { return stage(nullptr, err); }) == 4);
  tdv_err err{};
  tdv_t1_ws *ws = tdv_t1_ws_alloc(m->ne, &err);
  REQUIRE(ws);
  CHECK(count_allocations([&](tdv_err *x) { return stage(ws, x); }) == 0);
  tdv_t1_ws_free(ws);
}

TEST_CASE("oom: the steps of a run allocate nothing in the core", "[unit][oom]") {
  // tdv_sim_alloc makes every workspace; the steps and the measurements of
  // rows pass no allocation of the core (the bridge's multigrid handle is
  // the bridge's: tdvcg.h says when it allocates).
  tdv_geom geo = tdvt::exact_geom();
  check_steps_allocate_nothing(small_scene(TDV_INITIAL_LATTICE), &geo);
}

TEST_CASE("oom: reading and writing files, kites", "[unit][oom]") {
  tdv_geom geo = tdvt::exact_geom();
  CHECK(exhaust([&](tdv_err *err) {
          tdv_scene sc = tdv_scene_default();
          return tdv_scene_load(TDV_SOURCE_DIR "/cases/default.ini", &sc, err) == TDV_OK;
        }) >= 3);

  // final.mesh: written from a run's state, read back.
  const tdv_scene sc = small_scene(TDV_INITIAL_LATTICE);
  tdv_err err{};
  tdvt::sim_ptr sim(tdv_sim_alloc(&sc, &geo, &err));
  REQUIRE(sim);
  tdv_sim_row row;
  REQUIRE(tdv_sim_measure(sim.get(), &row, &err) == TDV_OK);
  const std::string path = tdvt::scratch("oom.mesh");
  CHECK(exhaust([&](tdv_err *e) {
          return tdv_mesh_io_write_path(path.c_str(), tdv_sim_mesh(sim.get()),
                                        tdv_sim_fields(sim.get()),
                                        tdv_sim_cell_vertices(sim.get()), tdv_sim_ring(sim.get()),
                                        "test", e) == TDV_OK;
        }) >= 1);
  CHECK(exhaust([&](tdv_err *e) {
          tdv_mesh *m = nullptr;
          tdv_fields *f = nullptr;
          tdv_mesh_io_faces faces{};
          const bool ok = tdv_mesh_io_read(path.c_str(), nullptr, &m, &f, &faces, e) == TDV_OK;
          tdv_mesh_free(m);
          tdv_fields_free(f);
          tdv_mesh_io_faces_free(&faces);
          return ok;
        }) >= 10);

  // A series.csv of a run: the table, the summary's statistics, series.png.
  const std::string csv = tdvt::scratch("series.csv"), png = tdvt::scratch("series.png");
  {
    std::ofstream f(csv);
    f << "step,t,cells,t1_total,t1_rate,q,N,aspect_ratio,elongation\n";
    for (int k = 0; k <= 20; k++)
      f << k << "," << 0.05 * k << ",50," << k << ",1," << 0.3 + 0.005 * k << "," << 0.5 - 0.02 * k
        << "," << 1 + 0.03 * k << "," << 1 + 0.015 * k << "\n";
  }
  CHECK(exhaust([&](tdv_err *e) {
          tdv_table *t = tdv_table_load(csv.c_str(), e);
          tdv_table_free(t);
          return t != nullptr;
        }) >= 3);
  CHECK(exhaust([&](tdv_err *e) {
          tdv_sweep_stats st;
          return tdv_sweep_series_stats(csv.c_str(), 0.1, &st, e) == TDV_OK;
        }) >= 5);
  CHECK(exhaust([&](tdv_err *e) {
          return tdv_plot_series_png(csv.c_str(), png.c_str(), "oom", e) == TDV_OK;
        }) >= 10);

  const tdv_geom naive = tdvt::naive_geom();
  CHECK(exhaust([&](tdv_err *e) {
          tdv_kite k;
          tdv_kite_result r;
          return tdv_kite_load(TDV_SOURCE_DIR "/cases/kites/passive_flip/kite.ini", &geo, &k,
                               e) == TDV_OK &&
                 tdv_kite_eval(&k, &geo, &naive, &r, e) == TDV_OK;
        }) >= 10);
}

TEST_CASE("oom: the mean-field model, GSL's objects included", "[unit][oom]") {
  gsl_set_error_handler_off();
  tdv_meanfield_scene s;
  tdv_meanfield_scene_default(&s);
  s.seed = 1;
  s.duration = 0.5;
  s.output_dt = 0.1;
  const tdv_idx n = tdv_meanfield_time_count(&s);
  std::vector<double> t(n);
  tdv_meanfield_times(&s, t.data(), n);
  std::vector<tdv_meanfield_row> rows(n);
  // The rate's table and Brent solver, the Chebyshev fit of the closure
  // (three arrays and three series an order), the ODE driver.
  CHECK(exhaust([&](tdv_err *err) {
          return tdv_meanfield_ode(&s, t.data(), n, rows.data(), err) == TDV_OK;
        }) >= 10);

  tdv_meanfield_scene e;
  tdv_err err{};
  tdv_meanfield_scene_default(&e);
  REQUIRE(tdv_meanfield_scene_load(TDV_SOURCE_DIR "/cases/meanfield/ensemble.ini", &e, &err) ==
          TDV_OK);
  REQUIRE(tdv_meanfield_scene_set(&e, "ensemble.triangles=200", &err) == TDV_OK);
  REQUIRE(tdv_meanfield_scene_set(&e, "run.duration=0.2", &err) == TDV_OK);
  REQUIRE(tdv_meanfield_scene_set(&e, "run.output_dt=0.1", &err) == TDV_OK);
  REQUIRE(tdv_meanfield_scene_check(&e, &err) == TDV_OK);
  const tdv_idx ne = tdv_meanfield_time_count(&e);
  std::vector<double> te(ne);
  tdv_meanfield_times(&e, te.data(), ne);
  std::vector<tdv_meanfield_row> erows(ne);
  CHECK(exhaust([&](tdv_err *x) {
          return tdv_meanfield_ensemble(&e, te.data(), ne, erows.data(), x) == TDV_OK;
        }) >= 3); // its arrays, the kite pool, the gsl_rng

  tdv_meanfield_scene iso;
  tdv_meanfield_scene_default(&iso);
  REQUIRE(tdv_meanfield_scene_load(TDV_SOURCE_DIR "/cases/meanfield/isogonal.ini", &iso, &err) ==
          TDV_OK);
  for (const char *model : {"fokker_planck", "renewal"}) {
    REQUIRE(tdv_meanfield_scene_set(&iso, (std::string("isogonal.model=") + model).c_str(),
                                    &err) == TDV_OK);
    REQUIRE(tdv_meanfield_scene_check(&iso, &err) == TDV_OK);
    CHECK(exhaust([&](tdv_err *x) {
            tdv_meanfield_isogonal out;
            return tdv_meanfield_isogonal_steady(&iso, 0.1, &out, x) == TDV_OK;
          }) >= 1);
  }

  CHECK(exhaust([&](tdv_err *x) {
          double H = 0;
          return tdv_meanfield_kite_H(1, 0.5, &H, x) == TDV_OK;
        }) == 1); // the quadrature workspace
}

namespace {

// An elastic scene: the small patch with [cells] model = elastic and the
// given extra assignments ([walls] ...).
tdv_scene elastic_scene(int kind, const std::vector<std::string> &set) {
  tdv_scene sc = tdv_scene_default();
  sc.seed = 1;
  sc.initial_kind = kind;
  sc.nx = 8;
  sc.ny = 6;
  sc.shear = 0.2;
  sc.pictures = 0;
  tdv_err err{};
  REQUIRE(tdv_scene_set(&sc, "cells.model=elastic", &err) == TDV_OK);
  for (const std::string &s : set) REQUIRE(tdv_scene_set(&sc, s.c_str(), &err) == TDV_OK);
  INFO(err.msg);
  REQUIRE(tdv_scene_finish(&sc, &err) == TDV_OK);
  return sc;
}

} // namespace

TEST_CASE("oom: the elastic model's allocations, each failed in turn", "[unit][oom][elastic]") {
  tdv_geom geo = tdvt::exact_geom();
  tdvt::mesh_ptr lat = tdvt::build(tdvt::lattice(7, 6, 1.0));
  REQUIRE(lat);
  // the workspace: its struct, cell lists, residuals, the model's pattern,
  // blocks and local Jacobian, the step vectors
  CHECK(exhaust([&](tdv_err *err) {
          tdv_elastic_ws *ws = tdv_elastic_ws_alloc(lat.get(), err);
          tdv_elastic_ws_free(ws);
          return ws != nullptr;
        }) >= 15);
  // Whole elastic simulations (the first cell-shape solve is part of
  // tdv_sim_alloc): free, pinned and slip walls (the initial condition's
  // own allocations are the first test case's).
  const std::vector<std::pair<int, std::vector<std::string>>> scenes = {
      {TDV_INITIAL_LATTICE, {}},
      {TDV_INITIAL_LATTICE, {"walls.kind=pinned"}},
      {TDV_INITIAL_LATTICE, {"walls.kind=slip_y", "walls.position=2"}}};
  for (const auto &s : scenes) {
    const tdv_scene sc = elastic_scene(s.first, s.second);
    INFO("scene " << s.first << " " << (s.second.empty() ? "" : s.second[0]));
    CHECK(exhaust_sim_alloc(sc, &geo) >= 35);
  }
}

TEST_CASE("oom: the steps of an elastic run allocate nothing in the core",
          "[unit][oom][elastic]") {
  // The workspace keeps a quarter more room for the model's blocks than
  // the first topology needs; the flips of a run stay within it.  (The
  // bridge's factorisation handle is the bridge's: tdvcg.h.)
  tdv_geom geo = tdvt::exact_geom();
  for (const char *walls : {"", "walls.kind=pinned"}) {
    INFO("walls " << walls);
    std::vector<std::string> set;
    if (*walls) set.push_back(walls);
    // T1s change the model's pattern.
    check_steps_allocate_nothing(elastic_scene(TDV_INITIAL_LATTICE, set), &geo);
  }
}

TEST_CASE("oom: an elastic topology that outgrows the workspace's blocks", "[unit][oom][elastic]") {
  // A wheel: vertex 0 at the centre of 48 faces (0, j, j + 1), the rim on
  // the unit circle; 49 vertices, 96 edges.  Its one cell couples
  // 48^2 = 2304 pairs of faces, more than the 16 ne = 1536 blocks a
  // workspace starts with, and has more than the 32 faces of its local
  // Jacobian's room: the first energy grows the four block arrays and the
  // local Jacobian (and fails cleanly when it cannot), the next allocates
  // nothing.
  const int k = 48;
  tdvt::tri_list wheel;
  wheel.xy = {0, 0};
  for (int j = 0; j < k; j++) {
    wheel.xy.push_back(std::cos(2 * M_PI * j / k));
    wheel.xy.push_back(std::sin(2 * M_PI * j / k));
  }
  for (int j = 1; j <= k; j++) wheel.tri.insert(wheel.tri.end(), {0, j, j % k + 1});
  tdvt::mesh_ptr b = tdvt::build(wheel);
  REQUIRE(b);
  REQUIRE(b->ne == 2 * k);
  // cell vertices: the face centroids
  std::vector<double> r(2 * b->nf);
  for (tdv_idx f = 0; f < b->nf; f++)
    for (int c = 0; c < 3; c++) {
      r[2 * f] += wheel.xy[2 * wheel.tri[3 * f + c]] / 3;
      r[2 * f + 1] += wheel.xy[2 * wheel.tri[3 * f + c] + 1] / 3;
    }
  const tdv_elastic_opts opt = tdv_elastic_opts_default();
  const tdv_elastic_problem p = {b.get(), nullptr, nullptr, &opt};
  std::vector<double> grad(2 * b->nf);
  double E = 0;
  auto energy = [&](tdv_err *e) {
    tdv_elastic_ws *ws = tdv_elastic_ws_alloc(b.get(), e);
    const bool ok = ws && tdv_elastic_energy(ws, &p, r.data(), &E, grad.data(), e) == TDV_OK &&
                    tdv_elastic_energy(ws, &p, r.data(), &E, grad.data(), e) == TDV_OK;
    tdv_elastic_ws_free(ws);
    return ok;
  };
  const int made = count_allocations([&](tdv_err *e) {
    tdv_elastic_ws *w = tdv_elastic_ws_alloc(b.get(), e);
    tdv_elastic_ws_free(w);
    return w != nullptr;
  });
  // the workspace, the growth (five arrays), nothing for the second call;
  // each failed in turn
  CHECK(exhaust(energy) == made + 5);
  CHECK(std::isfinite(E));
}
