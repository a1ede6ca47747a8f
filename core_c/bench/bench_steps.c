/*
 * bench_steps.c -- whole time steps of `tdv run`: throughput in cell-steps
 * per second at several patch sizes with the time of each stage, and the
 * same scene run with naive and exact geometry (cost, and where the runs
 * part).  Times are process CPU times (CLOCK_PROCESS_CPUTIME_ID: the runs
 * are single-threaded, and CPU time is robust to other load on the
 * machine), read here in app code through the sim's stage hook.
 */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "app.h"
#include "bench_steps.h"
#include "tdv/tdv_scene.h"
#include "tdv/tdv_sim.h"

static double cpu_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Stage clock: time accumulates into the stage that is running. */
typedef struct stage_clock {
  double acc[TDV_STAGE_COUNT];
  double since;
  int running; /* stage index, or -1 */
} stage_clock;

static void on_stage(void *ctx, tdv_sim_stage st) {
  stage_clock *c = ctx;
  double now = cpu_seconds();
  if (c->running >= 0) c->acc[c->running] += now - c->since;
  c->since = now;
  c->running = st == TDV_STAGE_DONE ? -1 : (int)st;
}

/* The default scene (cases/default.ini) at another size and geometry;
   elastic: with [cells] model = elastic (its defaults). */
static tdv_scene bench_scene(int nx, int ny, tdv_predicates pred, int elastic) {
  tdv_scene sc = tdv_scene_default();
  tdv_err err = {0};
  sc.seed = 1;
  sc.nx = nx;
  sc.ny = ny;
  sc.output_every = 5;
  sc.pictures = 0;
  sc.predicates = pred;
  sc.path = "(bench)";
  sc.has_cells = elastic;
  sc.cells_model = elastic ? TDV_CELLS_ELASTIC : TDV_CELLS_VORONOI;
  tdv_scene_finish(&sc, &err);
  return sc;
}

/* One measured run: steps steps, measuring every output_every steps as
   `tdv run` does.  Per-step flip lists go to flips (may be NULL):
   flips[k] is a malloc'd array of nflips[k] edge ids. */
typedef struct run_stats {
  tdv_idx cells;
  long steps;
  double seconds, measure_seconds;
  stage_clock clock;
  tdv_sim_row last;
  long solver_iterations; /* elastic: the last solve's iterations, summed over rows */
  long rows;
} run_stats;

static int bench_run(const tdv_scene *sc, long steps, tdv_idx **flips, tdv_idx *nflips,
                     run_stats *rs) {
  tdv_geom geo;
  tdv_err err = {0};
  tdv_sim *sim;
  double t0, m0;
  long k;
  memset(rs, 0, sizeof *rs);
  rs->clock.running = -1;
  tdv_geom_cgal(&geo, (tdv_predicates)sc->predicates, (tdv_constructions)sc->constructions);
  sim = tdv_sim_alloc(sc, &geo, &err);
  if (!sim) {
    tdv_app_report("bench", err.code, &err);
    return 1;
  }
  tdv_sim_set_hook(sim, on_stage, &rs->clock);
  t0 = cpu_seconds();
  if (tdv_sim_measure(sim, &rs->last, &err) != TDV_OK) goto fail;
  for (k = 1; k <= steps; k++) {
    if (tdv_sim_step(sim, &err) != TDV_OK) goto fail;
    if (flips) {
      tdv_idx n;
      const tdv_idx *f = tdv_sim_last_flips(sim, &n);
      flips[k - 1] = malloc((size_t)(n > 0 ? n : 1) * sizeof **flips);
      if (!flips[k - 1]) goto fail;
      memcpy(flips[k - 1], f, (size_t)n * sizeof *f);
      nflips[k - 1] = n;
    }
    if (k % sc->output_every == 0 || k == steps) {
      m0 = cpu_seconds();
      if (tdv_sim_measure(sim, &rs->last, &err) != TDV_OK) goto fail;
      rs->measure_seconds += cpu_seconds() - m0;
      rs->solver_iterations += rs->last.elastic_iterations;
      rs->rows++;
    }
  }
  rs->seconds = cpu_seconds() - t0;
  rs->cells = rs->last.cells;
  rs->steps = steps;
  tdv_sim_free(sim);
  return 0;
fail:
  tdv_app_report("bench", err.code, &err);
  tdv_sim_free(sim);
  return 1;
}

static void write_row(FILE *f, const char *mode, const run_stats *r) {
  double ms = 1e3 / (double)r->steps;
  fprintf(f, "%s,%d,%ld,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%lld,%.17g,%.17g,%.17g\n", mode,
          r->cells, r->steps, (double)r->cells * (double)r->steps / r->seconds, r->seconds * ms,
          r->clock.acc[TDV_STAGE_TENSION] * ms, r->clock.acc[TDV_STAGE_FLATTEN] * ms,
          r->clock.acc[TDV_STAGE_RELAX] * ms, r->clock.acc[TDV_STAGE_T1] * ms,
          r->clock.acc[TDV_STAGE_GAUGE] * ms, r->measure_seconds * ms,
          (long long)r->last.t1_total, r->last.q, r->last.N, r->last.elongation);
}

/* First step (1-based) whose flip list differs between the two runs, or 0. */
static long first_divergence(long steps, tdv_idx **fa, const tdv_idx *na, tdv_idx **fb,
                             const tdv_idx *nb) {
  long k;
  for (k = 0; k < steps; k++)
    if (na[k] != nb[k] || memcmp(fa[k], fb[k], (size_t)na[k] * sizeof **fa) != 0) return k + 1;
  return 0;
}

static void free_flips(long steps, tdv_idx **f) {
  long k;
  for (k = 0; k < steps; k++) free(f[k]);
  free(f);
}

/* Naive against exact on the default scene: both rows in steps.csv, and
   where they part in divergence.csv. */
static int naive_vs_exact(FILE *steps_csv, const char *outdir, int quick) {
  long steps = quick ? 100 : 500;
  tdv_idx **f[2], *n[2];
  run_stats rs[2];
  const char *modes[2] = {"exact", "naive"};
  char path[1200];
  FILE *d;
  int i, rc = 0;
  long diverge;
  for (i = 0; i < 2; i++) {
    tdv_scene sc =
        bench_scene(40, 26, i == 0 ? TDV_PREDICATES_EXACT : TDV_PREDICATES_NAIVE, 0);
    f[i] = calloc((size_t)steps, sizeof *f[i]);
    n[i] = calloc((size_t)steps, sizeof *n[i]);
    if (!f[i] || !n[i]) return 1;
    rc |= bench_run(&sc, steps, f[i], n[i], &rs[i]);
    if (rc) return rc;
    write_row(steps_csv, modes[i], &rs[i]);
  }
  diverge = first_divergence(steps, f[0], n[0], f[1], n[1]);
  snprintf(path, sizeof path, "%s/divergence.csv", outdir);
  d = fopen(path, "w");
  if (!d) return 1;
  fprintf(d, "scene,steps,first_divergent_step,exact_t1_total,naive_t1_total,exact_q,naive_q,"
             "exact_N,naive_N,exact_elongation,naive_elongation\n");
  fprintf(d, "default_912_cells,%ld,%ld,%lld,%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", steps,
          diverge, (long long)rs[0].last.t1_total, (long long)rs[1].last.t1_total, rs[0].last.q,
          rs[1].last.q, rs[0].last.N, rs[1].last.N, rs[0].last.elongation,
          rs[1].last.elongation);
  for (i = 0; i < 2; i++) {
    free_flips(steps, f[i]);
    free(n[i]);
  }
  return fclose(d) != 0;
}

/* outdir/name opened for writing with its header line; NULL (said on
   stderr) when it cannot be. */
static FILE *open_table(const char *outdir, const char *name, const char *header) {
  char path[1200];
  FILE *f;
  snprintf(path, sizeof path, "%s/%s", outdir, name);
  if (!(f = fopen(path, "w"))) {
    fprintf(stderr, "tdv bench: cannot write %s\n", path);
    return NULL;
  }
  fprintf(f, "%s\n", header);
  return f;
}

int tdv_bench_steps(const char *outdir, int quick) {
  /* Lattice sizes of about 10^3, 1.6 10^3, 10^4 and 10^5 cells. */
  static const struct {
    int nx, ny;
    long steps, quick_steps;
  } sizes[] = {{40, 26, 200, 40}, {50, 34, 200, 40}, {125, 84, 50, 10}, {400, 260, 10, 0}};
  FILE *f = open_table(outdir, "steps.csv",
                       "mode,cells,steps,cell_steps_per_s,ms_per_step,tension_ms,flatten_ms,"
                       "relax_ms,t1_ms,gauge_ms,measure_ms,t1_total,final_q,final_N,"
                       "final_elongation");
  size_t i;
  int rc = 0;
  if (!f) return 1;
  for (i = 0; i < sizeof sizes / sizeof sizes[0] && !rc; i++) {
    long steps = quick ? sizes[i].quick_steps : sizes[i].steps;
    tdv_scene sc = bench_scene(sizes[i].nx, sizes[i].ny, TDV_PREDICATES_EXACT, 0);
    run_stats rs;
    if (steps == 0) continue;
    fprintf(stderr, "tdv bench: steps at %dx%d lattice, %ld steps\n", sizes[i].nx, sizes[i].ny,
            steps);
    rc = bench_run(&sc, steps, NULL, NULL, &rs);
    if (!rc) write_row(f, "exact", &rs);
  }
  if (!rc) {
    fprintf(stderr, "tdv bench: naive against exact geometry on the default scene\n");
    rc = naive_vs_exact(f, outdir, quick);
  }
  if (fclose(f) != 0) rc = 1;
  return rc;
}

int tdv_bench_elastic(const char *outdir, int quick) {
  /* About 10^3 and 10^4 cells; the elastic cell vertices are a solve per
     step, so fewer steps than steps.csv. */
  static const struct {
    int nx, ny;
    long steps, quick_steps;
  } sizes[] = {{40, 26, 100, 10}, {125, 84, 10, 0}};
  FILE *f = open_table(outdir, "elastic.csv",
                       "mode,cells,steps,cell_steps_per_s,ms_per_step,tension_ms,flatten_ms,"
                       "relax_ms,cells_ms,t1_ms,gauge_ms,measure_ms,newton_iterations,t1_total,"
                       "final_iso_strain");
  size_t i;
  int rc = 0;
  if (!f) return 1;
  for (i = 0; i < sizeof sizes / sizeof sizes[0] && !rc; i++) {
    const long steps = quick ? sizes[i].quick_steps : sizes[i].steps;
    const tdv_scene sc = bench_scene(sizes[i].nx, sizes[i].ny, TDV_PREDICATES_EXACT, 1);
    run_stats r;
    double ms;
    if (steps == 0) continue;
    fprintf(stderr, "tdv bench: elastic steps at %dx%d lattice, %ld steps\n", sizes[i].nx,
            sizes[i].ny, steps);
    if ((rc = bench_run(&sc, steps, NULL, NULL, &r)) != 0) break;
    ms = 1e3 / (double)r.steps;
    /* newton_iterations: the mean over the measured rows of the solve of
       the row's step (one solve a step) */
    fprintf(f, "elastic,%d,%ld,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.4g,%lld,%.17g\n",
            r.cells, r.steps, (double)r.cells * (double)r.steps / r.seconds, r.seconds * ms,
            r.clock.acc[TDV_STAGE_TENSION] * ms, r.clock.acc[TDV_STAGE_FLATTEN] * ms,
            r.clock.acc[TDV_STAGE_RELAX] * ms, r.clock.acc[TDV_STAGE_CELLS] * ms,
            r.clock.acc[TDV_STAGE_T1] * ms, r.clock.acc[TDV_STAGE_GAUGE] * ms,
            r.measure_seconds * ms, r.rows ? (double)r.solver_iterations / (double)r.rows : 0.0,
            (long long)r.last.t1_total, r.last.iso_strain);
  }
  if (fclose(f) != 0) rc = 1;
  return rc;
}
