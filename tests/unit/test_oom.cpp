// Out-of-memory paths: every allocation of the core that can fail is made to
// fail in turn (tdv_test_fail_alloc); each call must then report TDV_ENOMEM,
// return nothing and free what it had (the sanitizer build's leak checker
// sees a leak as a failure), and succeed once the failure comes too late.
#include <catch2/catch.hpp>

#include <functional>
#include <string>

extern "C" {
#include "tdv/tdv_flatten.h"
#include "tdv/tdv_measure.h"
#include "tdv/tdv_scene.h"
#include "tdv/tdv_sim.h"
#include "tdv/tdv_status.h"
}
#include "mesh_fixtures.h"

namespace {

// Calls make(err) with the n-th allocation failing, n = 1, 2, ... until it
// succeeds; returns how many allocations it makes.
int exhaust(const std::function<bool(tdv_err *)> &make) {
  for (int n = 1; n < 1000; n++) {
    tdv_err err{};
    tdv_test_fail_alloc(n);
    bool ok = make(&err);
    tdv_test_fail_alloc(0);
    if (ok) return n - 1;
    INFO("allocation " << n << ": " << err.msg);
    REQUIRE(err.code == TDV_ENOMEM);
    REQUIRE(std::string(err.msg).find("out of memory") != std::string::npos);
  }
  FAIL("never succeeded");
  return -1;
}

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

  // A whole simulation: initial condition, tensions, every workspace.
  tdv_geom geo = tdvt::exact_geom();
  tdv_scene sc = tdv_scene_default();
  sc.seed = 1;
  sc.nx = 8;
  sc.ny = 6;
  tdv_err ferr{};
  REQUIRE(tdv_scene_finish(&sc, &ferr) == TDV_OK);
  CHECK(exhaust([&](tdv_err *err) {
          tdv_sim *s = tdv_sim_alloc(&sc, &geo, err);
          tdv_sim_free(s);
          return s != nullptr;
        }) >= 20);
}
