/*
 * bench_solvers.c -- `tdv bench`, the flattening's linear solver: every
 * system a run's flattening solves, solved also by the libraries'
 * methods (tdvcg_spd_lib: Eigen ICCG, Eigen SimplicialLDLT, CHOLMOD), each
 * timed in CPU time (CLOCK_PROCESS_CPUTIME_ID, which counts the threads a
 * library may start) and checked by its residual.  The systems are caught
 * by a probe put in the geometry table in place of the multigrid solver:
 * the probe solves each system with every method and hands the run the
 * multigrid's solution, so the run is the run the program makes.  The probe
 * reaches the library solvers through the bridge's header, as the geometry
 * table does for the core: it benchmarks the bridge.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_solvers.h"
#include "tdv/tdv_scene.h"
#include "tdv/tdv_sim.h"
#include "tdvcg/tdvcg.h"

enum { M_MULTIGRID, M_ICCG, M_LDLT, M_CHOLMOD, NMETHODS };
static const char *const method_name[NMETHODS] = {"multigrid_cg", "eigen_iccg", "eigen_ldlt",
                                                  "cholmod"};
static const tdvcg_spd_lib_method lib_method[NMETHODS] = {
    TDVCG_SPD_LIB_ICCG /* unused */, TDVCG_SPD_LIB_ICCG, TDVCG_SPD_LIB_LDLT, TDVCG_SPD_LIB_CHOLMOD};

typedef struct method_stats {
  long solves, failures, kept; /* kept: solves that reused the analysis */
  double seconds, kept_seconds, iterations, max_residual;
} method_stats;

typedef struct probe {
  tdv_geom base;  /* the table the run would use */
  tdv_spd *inner; /* its multigrid handle */
  tdvcg_spd_lib *lib[NMETHODS];
  int measuring; /* 0: warm-up, the multigrid alone */
  double *x;     /* [cap]: the libraries' iterate */
  size_t cap;
  method_stats st[NMETHODS];
} probe;

/* The probe of the run in progress: the geometry table's solver functions
   take no context of their own. */
static probe *current;

static double cpu_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* |b - K x| / |b| for K in block CSR. */
static double rel_residual(int32_t np, const int32_t *ptr, const int32_t *col, const double *val,
                           const double *b, const double *x) {
  double rr = 0, bb = 0;
  int32_t i, k;
  for (i = 0; i < np; i++) {
    double rx = b[2 * i], ry = b[2 * i + 1];
    for (k = ptr[i]; k < ptr[i + 1]; k++) {
      const double *a = val + 4 * k, *xj = x + 2 * col[k];
      rx -= a[0] * xj[0] + a[1] * xj[1];
      ry -= a[2] * xj[0] + a[3] * xj[1];
    }
    rr += rx * rx + ry * ry;
    bb += b[2 * i] * b[2 * i] + b[2 * i + 1] * b[2 * i + 1];
  }
  return bb > 0 ? sqrt(rr / bb) : sqrt(rr);
}

static void record(method_stats *s, double seconds, int kept, int ok, int32_t it, double res) {
  s->solves++;
  s->seconds += seconds;
  s->kept += kept;
  if (kept) s->kept_seconds += seconds;
  s->iterations += it;
  if (!ok) s->failures++;
  if (ok && res > s->max_residual) s->max_residual = res;
}

static tdv_spd *probe_alloc(tdv_err *err) {
  current->inner = current->base.spd_alloc(err);
  return current->inner ? (tdv_spd *)(void *)current : NULL;
}

static void probe_free(tdv_spd *s) {
  probe *p = (probe *)(void *)s;
  if (p) p->base.spd_free(p->inner);
}

static tdv_status probe_solve(tdv_spd *s, int32_t np, const int32_t *row_ptr, const int32_t *cols,
                              const double *vals, const double *xy, const double *b, double *x,
                              double rtol, int32_t max_iter, int32_t *iterations, tdv_err *err) {
  probe *p = (probe *)(void *)s;
  const size_t n = 2 * (size_t)np;
  double t0;
  tdv_status st;
  int m;
  if (p->measuring && n > p->cap) {
    double *nx = realloc(p->x, n * sizeof *nx);
    if (!nx) return TDV_ENOMEM;
    p->x = nx;
    p->cap = n;
  }
  for (m = M_ICCG; m < NMETHODS && p->measuring; m++) {
    tdvcg_error be = {TDVCG_OK, {0}};
    int32_t it = 0;
    const int64_t analyses = tdvcg_spd_lib_analyses(p->lib[m]);
    tdvcg_status bs;
    memcpy(p->x, x, n * sizeof *x);
    t0 = cpu_seconds();
    bs = tdvcg_spd_lib_solve(p->lib[m], np, row_ptr, cols, vals, b, p->x, rtol, max_iter, &it, &be);
    record(&p->st[m], cpu_seconds() - t0, tdvcg_spd_lib_analyses(p->lib[m]) == analyses,
           bs == TDVCG_OK, it, bs == TDVCG_OK ? rel_residual(np, row_ptr, cols, vals, b, p->x) : 0);
    if (bs != TDVCG_OK && p->st[m].failures == 1)
      fprintf(stderr, "tdv bench: solvers: %s failed: %s\n", method_name[m], be.msg);
  }
  t0 = cpu_seconds();
  st = p->base.spd_solve(p->inner, np, row_ptr, cols, vals, xy, b, x, rtol, max_iter, iterations,
                         err);
  if (p->measuring)
    record(&p->st[M_MULTIGRID], cpu_seconds() - t0, 1, st == TDV_OK, iterations ? *iterations : 0,
           st == TDV_OK ? rel_residual(np, row_ptr, cols, vals, b, x) : 0);
  return st;
}

/* One size: warm-up steps with the multigrid alone, then measured steps. */
static int run_size(FILE *f, int nx, int ny, long warmup, long steps) {
  tdv_scene sc = tdv_scene_default();
  tdv_err err = {0};
  tdv_geom geo;
  tdv_sim *sim = NULL;
  probe p;
  long k;
  int m, rc = 1;
  memset(&p, 0, sizeof p);
  sc.seed = 1;
  sc.nx = nx;
  sc.ny = ny;
  sc.pictures = 0;
  sc.path = "(bench)";
  if (tdv_scene_finish(&sc, &err) != TDV_OK) goto done;
  tdv_geom_cgal(&p.base, (tdv_predicates)sc.predicates, (tdv_constructions)sc.constructions);
  geo = p.base;
  geo.spd_alloc = probe_alloc;
  geo.spd_free = probe_free;
  geo.spd_solve = probe_solve;
  for (m = M_ICCG; m < NMETHODS; m++) {
    tdvcg_error be = {TDVCG_OK, {0}};
    if (!(p.lib[m] = tdvcg_spd_lib_alloc(lib_method[m], &be))) {
      fprintf(stderr, "tdv bench: solvers: %s\n", be.msg);
      goto done;
    }
  }
  current = &p;
  if (!(sim = tdv_sim_alloc(&sc, &geo, &err))) goto done;
  for (k = 1; k <= warmup + steps; k++) {
    p.measuring = k > warmup;
    if (tdv_sim_step(sim, &err) != TDV_OK) goto done;
  }
  for (m = 0; m < NMETHODS; m++) {
    const method_stats *s = &p.st[m];
    const double ms = 1e3 * s->seconds / (double)s->solves;
    fprintf(f, "%d,%s,%ld,%lld,%ld,%.6g,%.6g,%.4g,%.3g,%.4g\n", tdv_sim_mesh(sim)->nv,
            method_name[m], s->solves, m == M_MULTIGRID ? 0LL : (long long)(s->solves - s->kept),
            s->failures, ms, s->kept ? 1e3 * s->kept_seconds / (double)s->kept : NAN,
            s->iterations / (double)s->solves, s->max_residual,
            s->seconds / p.st[M_MULTIGRID].seconds);
  }
  rc = 0;
done:
  if (rc && err.msg[0]) fprintf(stderr, "tdv bench: solvers: %s\n", err.msg);
  tdv_sim_free(sim);
  for (m = M_ICCG; m < NMETHODS; m++) tdvcg_spd_lib_free(p.lib[m]);
  free(p.x);
  current = NULL;
  return rc;
}

int tdv_bench_solvers(const char *outdir, int quick) {
  /* Lattices of about 10^3, 10^4 and 10^5 points (the default scene's
     40 x 26 and the step benchmark's larger two), warm-up and measured
     steps (about three solves a step). */
  static const struct {
    int nx, ny;
    long warmup, steps, quick_steps;
  } sizes[] = {{40, 26, 20, 30, 5}, {125, 84, 5, 6, 1}, {400, 260, 2, 2, 0}};
  char path[1200];
  FILE *f;
  size_t i;
  int rc = 0;
  snprintf(path, sizeof path, "%s/solvers.csv", outdir);
  if (!(f = fopen(path, "w"))) {
    fprintf(stderr, "tdv bench: cannot write %s\n", path);
    return 1;
  }
  fprintf(f,
          "points,method,solves,analyses,failures,ms_per_solve,ms_per_solve_kept_analysis,"
          "iterations_per_solve,max_rel_residual,time_vs_multigrid\n");
  for (i = 0; i < sizeof sizes / sizeof sizes[0] && !rc; i++) {
    const long steps = quick ? sizes[i].quick_steps : sizes[i].steps;
    if (steps == 0) continue;
    fprintf(stderr, "tdv bench: solvers at %dx%d lattice, %ld steps\n", sizes[i].nx, sizes[i].ny,
            steps);
    rc = run_size(f, sizes[i].nx, sizes[i].ny, quick ? 1 : sizes[i].warmup, steps);
  }
  if (fclose(f) != 0) rc = 1;
  return rc;
}
