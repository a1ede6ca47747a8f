/*
 * owners.h -- RAII owners of the core's objects for tests: each deleter
 * calls the matching tdv_*_free (NULL-safe), so a failing REQUIRE leaks
 * nothing under the sanitizers.  Defined once here for every test folder.
 * C++ test code only.
 */
#ifndef TDVT_OWNERS_H
#define TDVT_OWNERS_H

#include <memory>

extern "C" {
#include <gsl/gsl_rng.h>

#include "tdv/tdv_fields.h"
#include "tdv/tdv_flatten.h"
#include "tdv/tdv_mesh.h"
#include "tdv/tdv_sim.h"
#include "tdv/tdv_sweep.h"
}

namespace tdvt {

struct mesh_free {
  void operator()(tdv_mesh *m) const { tdv_mesh_free(m); }
};
using mesh_ptr = std::unique_ptr<tdv_mesh, mesh_free>;

struct fields_free {
  void operator()(tdv_fields *f) const { tdv_fields_free(f); }
};
using fields_ptr = std::unique_ptr<tdv_fields, fields_free>;

struct flatten_ws_free {
  void operator()(tdv_flatten_ws *w) const { tdv_flatten_ws_free(w); }
};
using flatten_ws_ptr = std::unique_ptr<tdv_flatten_ws, flatten_ws_free>;

struct sim_free {
  void operator()(tdv_sim *s) const { tdv_sim_free(s); }
};
using sim_ptr = std::unique_ptr<tdv_sim, sim_free>;

struct sweep_free {
  void operator()(tdv_sweep *s) const { tdv_sweep_free(s); }
};
using sweep_ptr = std::unique_ptr<tdv_sweep, sweep_free>;

struct rng_free {
  void operator()(gsl_rng *r) const { gsl_rng_free(r); }
};
using rng_ptr = std::unique_ptr<gsl_rng, rng_free>;

/** A new mt19937 (the run's generator) seeded with seed. */
inline rng_ptr make_rng(unsigned long seed) {
  rng_ptr r(gsl_rng_alloc(gsl_rng_mt19937));
  if (r) gsl_rng_set(r.get(), seed);
  return r;
}

} // namespace tdvt

#endif /* TDVT_OWNERS_H */
