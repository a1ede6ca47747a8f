/*
 * bench_meanfield.c -- speed of the mean-field model: the closure, whole
 * ODE solutions and the stochastic ensemble.  Times are process CPU times
 * (CLOCK_PROCESS_CPUTIME_ID: everything here is single-threaded); each
 * case is repeated and the median and minimum are reported.
 */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "app.h"
#include "bench_meanfield.h"
#include "tdv/tdv_meanfield.h"

#define MAX_REPEATS 64

static double cpu_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* One timed solve of scene s at its own output times. */
static tdv_status solve_once(const tdv_meanfield_scene *s, double *seconds, tdv_err *err) {
  const tdv_idx n = tdv_meanfield_time_count(s);
  double *t = malloc((size_t)n * sizeof *t), t0;
  tdv_meanfield_row *rows = malloc((size_t)n * sizeof *rows);
  tdv_status st = TDV_ENOMEM;
  if (t && rows) {
    tdv_meanfield_times(s, t, n);
    t0 = cpu_seconds();
    st = tdv_meanfield_run(s, t, n, rows, err);
    *seconds = cpu_seconds() - t0;
  }
  free(t);
  free(rows);
  return st;
}

/* 10^4 closure evaluations at lambda spread over the ODE's usual range,
   timed as one repeat; seconds per evaluation. */
static tdv_status closure_once(double *seconds, tdv_err *err) {
  tdv_meanfield_rate *r =
      tdv_meanfield_rate_alloc(0.3, TDV_MF_THRESHOLD_FIT, TDV_MF_FLUX_CONSERVING, err);
  tdv_meanfield_maxent me;
  tdv_status st = TDV_OK;
  double t0;
  int i;
  if (!r) return err->code;
  t0 = cpu_seconds();
  for (i = 0; st == TDV_OK && i < 10000; i++)
    st = tdv_meanfield_rate_at_lambda(r, -10.0 + 1e-3 * i, &me, err);
  *seconds = (cpu_seconds() - t0) / 10000.0;
  tdv_meanfield_rate_free(r);
  return st;
}

static void report(FILE *f, const char *name, long size, double *sec, int repeats,
                   const char *unit) {
  qsort(sec, (size_t)repeats, sizeof *sec, cmp_double);
  fprintf(f, "%s,%ld,%d,%.6g,%.6g,%s\n", name, size, repeats, sec[repeats / 2], sec[0], unit);
}

static tdv_status bench_all(FILE *f, int quick, tdv_err *err) {
  tdv_meanfield_scene s;
  double sec[MAX_REPEATS];
  const int repeats = quick ? 5 : 21;
  tdv_status st = TDV_OK;
  int k, variant;
  for (k = 0; st == TDV_OK && k < repeats; k++) st = closure_once(&sec[k], err);
  if (st == TDV_OK) report(f, "closure_eval", 32, sec, repeats, "s per evaluation (32 psi nodes)");
  for (variant = 0; st == TDV_OK && variant < 2; variant++) {
    tdv_meanfield_scene_default(&s);
    s.seed = 1;
    s.path = "(bench)";
    s.threshold = variant ? TDV_MF_THRESHOLD_EXACT : TDV_MF_THRESHOLD_FIT;
    s.kite_factor = variant ? TDV_MF_KITE_EXACT : TDV_MF_KITE_FIT;
    for (k = 0; st == TDV_OK && k < repeats; k++) st = solve_once(&s, &sec[k], err);
    if (st == TDV_OK)
      report(f, variant ? "ode_default_exact" : "ode_default_fit",
             (long)tdv_meanfield_time_count(&s), sec, repeats, "s per solution (rows)");
  }
  tdv_meanfield_scene_default(&s);
  s.seed = 1;
  s.path = "(bench)";
  s.has_ensemble = 1;
  s.triangles = quick ? 100000 : 1000000;
  s.duration = 10.0 * s.tau / s.c_q; /* 10 tau~ */
  s.output_dt = 0.05;
  if (st == TDV_OK) st = solve_once(&s, &sec[0], err);
  if (st == TDV_OK)
    report(f, "ensemble_10_tau_tilde", s.triangles, sec, 1, "s per run (triangles)");
  return st;
}

int tdv_bench_meanfield(const char *outdir, int quick) {
  char path[1200];
  tdv_err err = {0};
  FILE *f;
  tdv_status st = tdv_app_mkdir(outdir, &err);
  if (st != TDV_OK) {
    tdv_app_report("bench", st, &err);
    return 1;
  }
  snprintf(path, sizeof path, "%s/meanfield.csv", outdir);
  f = fopen(path, "w");
  if (!f) {
    fprintf(stderr, "tdv bench: cannot write %s\n", path);
    return 1;
  }
  fputs("case,size,repeats,seconds_median,seconds_min,unit\n", f);
  st = bench_all(f, quick, &err);
  if (fclose(f) != 0 && st == TDV_OK) {
    fprintf(stderr, "tdv bench: cannot write %s\n", path);
    return 1;
  }
  if (st != TDV_OK) {
    tdv_app_report("bench", st, &err);
    return 1;
  }
  return 0;
}
