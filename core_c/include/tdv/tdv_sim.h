/*
 * tdv_sim.h -- one simulation of the tension-driven Voronoi model: the
 * opaque state of a run and its time step.  PAPER: alg:tissue-sim.
 *
 * A tdv_sim owns the mesh, the per-half-edge tensions, the run's one
 * gsl_rng (mt19937, seeded from [run] seed), the workspaces of every stage
 * and a copy of the last good state.  One step is, in this order (written
 * once, in sim.c): tension feedback -> flattening -> relaxation of the
 * intrinsic tensions -> T1 stage -> boundary exchange ([passive] boundary =
 * exchange only, tdv_exchange.h) -> gauge.  Cell vertices (the Voronoi dual)
 * are a function of the tension triangulation alone and are built when a
 * step is measured or written.  A failed step restores the state before it,
 * which the caller may then measure and write (the `tdv run` program does,
 * as its last good state).  tdv_sim_alloc allocates every workspace of the
 * core: steps and measurements allocate nothing in the core (but the T1
 * event log, which grows when a stage flips more edges than the mesh has);
 * tdv_sim_checkpoint and tdv_sim_resume allocate what they read and write.
 * The bridge's
 * multigrid solver, which the flattening reaches through the geometry
 * table, allocates its handle at the first step and its hierarchy when it
 * builds one (tdvcg.h).  Not thread-safe; no printing.
 */
#ifndef TDV_SIM_H
#define TDV_SIM_H

#include <stdint.h>
#include <stdio.h>

#include "tdv_checkpoint.h"
#include "tdv_events.h"
#include "tdv_fields.h"
#include "tdv_ltc.h"
#include "tdv_mesh.h"
#include "tdv_scene.h"

typedef struct tdv_sim tdv_sim;

/** One row of series.csv (DESIGN §6; the columns are a contract). */
typedef struct tdv_sim_row {
  int64_t step;
  double t;                /* tau */
  tdv_idx cells;           /* interior vertices */
  int64_t t1_total;        /* flips since t = 0 */
  double t1_rate;          /* flips per cell per tau since the previous row */
  double q, N, Q;          /* triangle order parameters (tdv_measure.h) */
  double theta;            /* axis of the mean nematic, [0, pi) */
  double elongation;       /* sqrt(a_t / a_0), 80/20 percentile box */
  double aspect_ratio;     /* second-moment aspect ratio relative to t = 0 */
  tdv_idx bowties;         /* interior edges violating Delaunay after the step */
  double flatten_residual; /* RMS edge residual of the last flattening */
  int flatten_iterations;  /* its Newton solves */
  tdv_idx t1_refused;      /* flips the mesh refused since the previous row */
  /* the tension patch (tdv_measure_patch, docs/free_patch.md) */
  double perimeter;        /* boundary perimeter, tension space */
  double isoperimetric;    /* 4 pi A / perimeter^2 */
  double ring_fraction;    /* faces in the homeostatic ring */
  double boundary_active;  /* faces at the boundary outside the ring */
  double boundary_obtuse;  /* boundary edges with their cell vertex outside */
  double boundary_angle;   /* mean corner angle at the boundary vertices */
  /* T1 cycles (tdv_cycles.h, docs/meanfield.md §7) */
  int64_t t1_cycles;       /* completed since t = 0 */
  double q_reset;          /* mean of their minimum q (0 while none) */
  /* axes of the flipped edges since the previous row (before the flip,
     tension space): <cos 2 theta>, <sin 2 theta>; 0 without flips */
  double t1_Nx, t1_Ny;
  /* the elastic model only ([cells] model = elastic; the columns exist
     only then): the mean isogonal strain (tdv_elastic_iso_strain) and the
     last cell-shape solve (tdv_elastic_report) */
  int elastic;             /* 1: the row has the columns below */
  double iso_strain, iso_angle;
  double elastic_energy, elastic_residual;
  int elastic_iterations;
  /* the boundary exchange only ([passive] boundary = exchange; the columns
     exist only then, never with the elastic model): faces that left and
     entered since t = 0, entries the mesh refused (tdv_exchange.h) */
  int exchange;            /* 1: the row has the columns below */
  int64_t exits, entries, entries_refused;
} tdv_sim_row;

/** Build the initial condition of scene sc (already finished) with the
 *  geometry table geo (kept by pointer: it must outlive the sim), its
 *  tensions, its ring and every workspace.  NULL on failure, with err
 *  filled: the codes of the initial condition as they come (tdv_init_build:
 *  TDV_EINVAL, TDV_EDEGEN, TDV_ERANGE, TDV_EBRIDGE; tdv_mesh_io_read for
 *  kind = file: TDV_EIO, TDV_EPARSE), TDV_EINVAL (options the stages
 *  refuse), TDV_ENOMEM. */
tdv_sim *tdv_sim_alloc(const tdv_scene *sc, const tdv_geom *geo, tdv_err *err);

/** Free; NULL is a no-op. */
void tdv_sim_free(tdv_sim *s);

/** Advance one step of dt.  On failure the message names the stage
 *  ("step 123 flatten: ...") and the ids, and the state (positions,
 *  tensions, topology, ring) is restored to the one before the step.
 *  Codes, by stage: tension TDV_ERANGE (a non-finite rate or tension),
 *  TDV_EDEGEN (a source on a degenerate edge); flatten
 *  TDV_ENOCONV (no convergence), TDV_EDEGEN (a zero-length edge, a system
 *  not positive definite, or a face inverted or flat after it, named),
 *  TDV_EBRIDGE, TDV_ENOMEM (the bridge's solver); relax TDV_ERANGE; t1
 *  TDV_ENOCONV (a flip cycle), TDV_EDEGEN (a flat kite face), TDV_ERANGE;
 *  exchange TDV_EINTERNAL (a mesh check after a change failed, with
 *  TDV_MESH_CHECK); gauge TDV_EDEGEN, TDV_ERANGE; TDV_EINVAL for inconsistent inputs in any
 *  stage. */
tdv_status tdv_sim_step(tdv_sim *s, tdv_err *err);

/** Measure the current state into *row (the first call also fixes the
 *  reference frame of elongation and aspect_ratio).  Resets the per-row
 *  counters (t1_rate, t1_refused).  Errors: those of tdv_voronoi_vertices
 *  (TDV_EDEGEN, TDV_EINVAL, naming the face) and tdv_measure_take
 *  (TDV_EDEGEN, TDV_ERANGE); the counters are then not reset. */
tdv_status tdv_sim_measure(tdv_sim *s, tdv_sim_row *row, tdv_err *err);

/** The stages of a step, in their order (PAPER: alg:tissue-sim). */
typedef enum tdv_sim_stage {
  TDV_STAGE_TENSION = 0,
  TDV_STAGE_FLATTEN = 1,
  TDV_STAGE_RELAX = 2,
  TDV_STAGE_T1 = 3,
  TDV_STAGE_GAUGE = 4,
  TDV_STAGE_DONE = 5, /* the step is over (also after a failed stage) */
  TDV_STAGE_CELLS = 6, /* the elastic cell vertices (after relax, before t1) */
  TDV_STAGE_COUNT = 7
} tdv_sim_stage;

/** Called at the start of every stage and once at the end of the step: lets
 *  a benchmark time the stages without the library reading a clock. */
typedef void (*tdv_sim_hook)(void *ctx, tdv_sim_stage stage);

/** Install (or, with fn NULL, remove) the stage hook. */
void tdv_sim_set_hook(tdv_sim *s, tdv_sim_hook fn, void *ctx);

/** Edges flipped by the last step's T1 stage, in flip order: *n gets the
 *  count.  Valid until the next step. */
const tdv_idx *tdv_sim_last_flips(const tdv_sim *s, tdv_idx *n);

/** The T1 events of the last step ([output] events = 1; tdv_events.h), in
 *  flip order: *n gets the count (0 without the log or after a failed
 *  step).  Valid until the next step. */
const tdv_event *tdv_sim_last_events(const tdv_sim *s, tdv_idx *n);

/** Build the cell vertices of the current state (tdv_sim_cell_vertices)
 *  without measuring it: the per-row counters are left alone, as a stopped
 *  run needs before it writes final.mesh.  Errors of tdv_voronoi_vertices. */
tdv_status tdv_sim_update_cells(tdv_sim *s, tdv_err *err);

/** Write every piece of state the run continues from (step and time,
 *  mesh with its ids, tensions, boundary ring, refractory clocks, per-row
 *  counters, random-number state, measurement reference, last flattening
 *  report, the flattening solver's hierarchy; sim.c lists them) to the
 *  checkpoint file at path (tdv_checkpoint.h, replaced atomically), after
 *  the resolved scene, followed by the caller's blocks extra[nextra] (may
 *  be 0).  Errors: TDV_EIO, TDV_ENOMEM, TDV_EINVAL, those of saving the
 *  solver.  The run is unchanged and may go on. */
tdv_status tdv_sim_checkpoint(tdv_sim *s, const char *path, const tdv_checkpoint_item *extra,
                              size_t nextra, tdv_err *err);

/** A run continued from the checkpoint at path: the state of tdv_sim_checkpoint
 *  restored bit for bit (the solver's hierarchy rebuilt from its saved
 *  matrix), so that stepping on gives the bits the uninterrupted run gives;
 *  extra[nextra] are filled with the caller's blocks (same names and sizes
 *  as written).  sc must resolve to the scene the checkpoint was written
 *  with, and this build must be the one that wrote it.  The initial
 *  condition is not rebuilt.  NULL on failure: TDV_EIO (cannot read),
 *  TDV_EPARSE ("sim: ..." / "checkpoint ...": not a checkpoint, truncated
 *  or corrupted, written by another build, for another scene (naming the
 *  first differing line of the resolved scene), or with other blocks),
 *  TDV_ETOPO or TDV_EDEGEN (a restored mesh that fails tdv_mesh_check),
 *  TDV_ENOMEM, and the errors of restoring the solver. */
tdv_sim *tdv_sim_resume(const tdv_scene *sc, const tdv_geom *geo, const char *path,
                        const tdv_checkpoint_item *extra, size_t nextra, tdv_err *err);

/** Current state, read-only; the steps made since t = 0 (a resumed run
 *  continues from its checkpoint's). */
const tdv_mesh *tdv_sim_mesh(const tdv_sim *s);
const tdv_fields *tdv_sim_fields(const tdv_sim *s);
int64_t tdv_sim_step_count(const tdv_sim *s);

/** The homeostatic boundary ring ([nf], 1 = in the ring) that the next
 *  step uses: fixed at t = 0 ([passive] ring = static) or the faces
 *  touching the boundary of the current topology (dynamic). */
const unsigned char *tdv_sim_ring(const tdv_sim *s);

/** Cell vertices (circumcentres, [2nf]) and face LTCs ([nf]) of the state
 *  at the last tdv_sim_measure. */
const double *tdv_sim_cell_vertices(const tdv_sim *s);
const tdv_ltc *tdv_sim_ltc(const tdv_sim *s);

/** The column names of series.csv of s's model, comma-separated, no
 *  newline: the elastic model adds iso_strain, iso_angle, elastic_energy,
 *  elastic_residual, elastic_iterations at the end. */
const char *tdv_sim_row_header(const tdv_sim *s);

/** Write one row as CSV (%.17g, C locale, '\n'-terminated).  TDV_EIO. */
tdv_status tdv_sim_row_write(FILE *out, const tdv_sim_row *row, tdv_err *err);

#endif /* TDV_SIM_H */
