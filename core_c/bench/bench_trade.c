/*
 * bench_trade.c -- `tdv bench --trade`: one scene run at every setting of
 * the knobs that decide a run's cost and accuracy, one knob at a time from
 * the scene's own setting and on a grid of the two that move aspect_ratio
 * most, each against a reference run at the finest setting; the same
 * scene at other seeds for the run-to-run spread.  Writes trade.csv and
 * trade_order.csv here, trade.png and trade.md through bench_trade_report.c.
 * Costs are CPU times of this process (getrusage: user + system), which
 * other load on a shared machine does not inflate; a run's cost covers
 * building its initial condition, its steps and the measurements `tdv run`
 * makes (every output_every steps).
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "bench_trade.h"
#include "bench_trade_internal.h"
#include "tdv/tdv_scene.h"
#include "tdv/tdv_sim.h"

/* Runs are compared every 0.1 tau: a whole number of steps at every dt of
   the sweep (10 to 80 steps), so every run is sampled at the same times. */
#define SAMPLE_TAU 0.1
/* --quick: the scene's first half tau (five sample times) is enough to
   write every file with every column, in seconds for the default scene. */
#define QUICK_DURATION 0.5
#define SEEDS_FULL 5
#define SEEDS_QUICK 3

/* The values of each knob (ascending accuracy). */
static const double dt_values[] = {0.01, 0.005, 0.0025, 0.00125};
static const double gtol_values[] = {1e-4, 1e-6, 1e-8, 1e-10};
enum { K_DT, K_GTOL, K_GEOMETRY, K_RELAX, NKNOBS = TRADE_NKNOBS };
const char *const tdv_bench_trade_knob[TRADE_NKNOBS] = {"run.dt", "flatten.gtol", "geometry",
                                                        "flatten.relax"};
static const int knob_nvalues[NKNOBS] = {4, 4, 4, 2};
#define NDT ((int)(sizeof dt_values / sizeof dt_values[0]))
_Static_assert(NDT == TRADE_NDT, "the dt sweep has TRADE_NDT values");

const char *const tdv_bench_trade_quantity[TRADE_NQ] = {"q", "N", "aspect_ratio", "elongation",
                                                        "t1_total"};

/* A failure of the core, as `tdv bench: message` (this library links
   without the program's usage text, so not through tdv_app_report). */
static void report(const tdv_err *err) {
  fprintf(stderr, "tdv bench: %s\n", err->msg[0] ? err->msg : tdv_strerror(err->code));
}

static double cpu_seconds(void) {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
         (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

/* Value j of knob k applied to s.  geometry: j = 2 predicates + constructions
   (exact/double, exact/exact, naive/double, naive/exact); relax: the scene's
   finite rate, then inf (the paper's exact reset). */
static trade_setting with_knob(trade_setting s, int k, int j, double finite_relax) {
  switch (k) {
    case K_DT:
      s.dt = dt_values[j];
      break;
    case K_GTOL:
      s.gtol = gtol_values[j];
      break;
    case K_GEOMETRY:
      s.predicates = j < 2 ? TDV_PREDICATES_EXACT : TDV_PREDICATES_NAIVE;
      s.constructions = j % 2 ? TDV_CONSTRUCTIONS_EXACT : TDV_CONSTRUCTIONS_DOUBLE;
      break;
    default:
      s.relax = j == 0 ? finite_relax : INFINITY;
      break;
  }
  return s;
}

static void knob_value(int k, const trade_setting *s, char *buf, size_t cap) {
  switch (k) {
    case K_DT:
      snprintf(buf, cap, "%.15g", s->dt);
      break;
    case K_GTOL:
      snprintf(buf, cap, "%.15g", s->gtol);
      break;
    case K_GEOMETRY:
      snprintf(buf, cap, "%s/%s", s->predicates == TDV_PREDICATES_EXACT ? "exact" : "naive",
               s->constructions == TDV_CONSTRUCTIONS_EXACT ? "exact" : "double");
      break;
    default:
      snprintf(buf, cap, "%.15g", s->relax);
      break; /* "inf" for an exact reset */
  }
}

static int same_setting(const trade_setting *a, const trade_setting *b) {
  return a->dt == b->dt && a->gtol == b->gtol && a->relax == b->relax &&
         a->predicates == b->predicates && a->constructions == b->constructions;
}

/* Steps between samples at dt, or 0 when dt does not divide SAMPLE_TAU. */
static long sample_every(double dt) {
  long n = lround(SAMPLE_TAU / dt);
  return n >= 1 && fabs((double)n * dt - SAMPLE_TAU) <= 1e-9 * SAMPLE_TAU ? n : 0;
}

static int add_flip(trade_run *r, long step, tdv_idx edge) {
  if (r->nflips == r->cap) {
    size_t cap = r->cap ? 2 * r->cap : 1024;
    trade_flip *f = realloc(r->flips, cap * sizeof *f);
    if (!f) return 1;
    r->flips = f;
    r->cap = cap;
  }
  r->flips[r->nflips].step = step;
  r->flips[r->nflips++].edge = edge;
  return 0;
}

static void sample(double *x, const tdv_sim_row *row) {
  x[TRADE_Q] = row->q;
  x[TRADE_N] = row->N;
  x[TRADE_ASPECT] = row->aspect_ratio;
  x[TRADE_ELONGATION] = row->elongation;
  x[TRADE_T1] = (double)row->t1_total;
}

/* Run scene base at setting r->s and seed r->seed: samples at the fixed
   times, the flip sequence, the CPU time.  0, or 1 after printing. */
static int run_setting(const tdv_scene *base, int nsamples, trade_run *r) {
  tdv_scene sc = *base;
  tdv_err err = {0};
  tdv_geom geo;
  tdv_sim *sim = NULL;
  tdv_sim_row row;
  long k, steps, every;
  double t0 = cpu_seconds();
  sc.dt = r->s.dt;
  sc.gtol = r->s.gtol;
  sc.relax = r->s.relax;
  sc.predicates = r->s.predicates;
  sc.constructions = r->s.constructions;
  sc.seed = r->seed;
  if (tdv_scene_finish(&sc, &err) != TDV_OK) goto fail;
  steps = tdv_scene_steps(&sc);
  every = sample_every(sc.dt);
  r->x = calloc((size_t)nsamples * TRADE_NQ, sizeof *r->x);
  if (!r->x) goto oom;
  tdv_geom_cgal(&geo, (tdv_predicates)sc.predicates, (tdv_constructions)sc.constructions);
  sim = tdv_sim_alloc(&sc, &geo, &err);
  if (!sim || tdv_sim_measure(sim, &row, &err) != TDV_OK) goto fail;
  for (k = 1; k <= steps; k++) {
    tdv_idx n, i;
    const tdv_idx *f;
    if (tdv_sim_step(sim, &err) != TDV_OK) goto fail;
    f = tdv_sim_last_flips(sim, &n);
    for (i = 0; i < n; i++)
      if (add_flip(r, k, f[i])) goto oom;
    if (k % sc.output_every == 0 || k % every == 0 || k == steps)
      if (tdv_sim_measure(sim, &row, &err) != TDV_OK) goto fail;
    if (k % every == 0 && k / every <= nsamples) sample(r->x + (k / every - 1) * TRADE_NQ, &row);
  }
  r->cpu_s = cpu_seconds() - t0;
  tdv_sim_free(sim);
  return 0;
oom:
  fprintf(stderr, "tdv bench: out of memory in the trade\n");
  tdv_sim_free(sim);
  return 1;
fail:
  report(&err);
  tdv_sim_free(sim);
  return 1;
}

/* The step of run r in which time t falls (steps cover (t - dt, t]). */
static long step_at(const trade_run *r, double t) { return (long)ceil(t / r->s.dt - 1e-9); }

/* First step of r at which its T1 sequence departs from ref's, or 0 when it
   never does.  Flip i agrees when it flips the same edge (ids are stable
   across flips) within the same step of the coarser of the two runs:
   |t_i - t_ref,i| < max(dt, dt_ref), which for equal dt means the same
   step.  A departure dates from the earlier of the two flips. */
static long divergent_step(const trade_run *r, const trade_run *ref) {
  const double tol = fmax(r->s.dt, ref->s.dt) * (1 - 1e-9);
  const size_t n = r->nflips < ref->nflips ? r->nflips : ref->nflips;
  size_t i;
  for (i = 0; i < n; i++) {
    double t = (double)r->flips[i].step * r->s.dt, tr = (double)ref->flips[i].step * ref->s.dt;
    if (r->flips[i].edge != ref->flips[i].edge || fabs(t - tr) >= tol)
      return step_at(r, fmin(t, tr));
  }
  if (r->nflips > n) return r->flips[n].step;
  if (ref->nflips > n) return step_at(r, (double)ref->flips[n].step * ref->s.dt);
  return 0;
}

/* Errors of r against ref (tdv_bench_trade's definition). */
static void run_errors(trade_run *r, const trade_run *ref, int nsamples) {
  int q, k;
  for (q = 0; q < TRADE_NQ; q++) {
    double e = 0;
    for (k = 0; k < nsamples; k++) {
      double xr = ref->x[k * TRADE_NQ + q], x = r->x[k * TRADE_NQ + q];
      if (xr != 0) e = fmax(e, fabs(x - xr) / fabs(xr));
    }
    r->err[q] = e;
  }
  r->divergent_step = divergent_step(r, ref);
}

/* The run of setting s at the scene's seed, run now unless one exists
   (fresh: always a new run); its index, or -1 after printing. */
static int get_run(trade_state *st, const trade_setting *s, int seed, int group, int fresh) {
  trade_run *r;
  int i;
  if (!fresh)
    for (i = 0; i < st->nruns; i++)
      if (st->runs[i].seed == seed && same_setting(&st->runs[i].s, s)) return i;
  if (st->nruns == TRADE_MAX_RUNS) {
    fprintf(stderr, "tdv bench: more than %d runs in the trade\n", TRADE_MAX_RUNS);
    return -1;
  }
  r = &st->runs[st->nruns];
  memset(r, 0, sizeof *r);
  r->s = *s;
  r->seed = seed;
  r->group = group;
  fprintf(stderr, "tdv bench: trade run %d: dt %g, gtol %g, relax %g, %s/%s, seed %d\n",
          st->nruns + 1, s->dt, s->gtol, s->relax,
          s->predicates == TDV_PREDICATES_EXACT ? "exact" : "naive",
          s->constructions == TDV_CONSTRUCTIONS_EXACT ? "exact" : "double", seed);
  if (run_setting(&st->scene, st->nsamples, r)) return -1;
  if (st->nruns > 0) run_errors(r, &st->runs[0], st->nsamples);
  return st->nruns++;
}

static int add_row(trade_state *st, const char *knob, const char *value, int run) {
  if (run < 0) return 1;
  if (st->nrows == TRADE_MAX_ROWS) {
    fprintf(stderr, "tdv bench: more than %d rows in the trade\n", TRADE_MAX_ROWS);
    return 1;
  }
  snprintf(st->rows[st->nrows].knob, sizeof st->rows[0].knob, "%s", knob);
  snprintf(st->rows[st->nrows].value, sizeof st->rows[0].value, "%s", value);
  st->rows[st->nrows++].run = run;
  return 0;
}

/* The largest aspect_ratio error over knob k's values. */
static double knob_reach(const trade_state *st, int k) {
  double e = 0;
  int i;
  for (i = 0; i < st->nrows; i++)
    if (!strcmp(st->rows[i].knob, tdv_bench_trade_knob[k]))
      e = fmax(e, st->runs[st->rows[i].run].err[TRADE_ASPECT]);
  return e;
}

/* One knob at a time from the scene's setting, then the grid of the two
   knobs that reach the largest aspect_ratio errors (ties: the earlier). */
static int sweep(trade_state *st) {
  int k, j, i, a = -1, b = -1;
  char value[128];
  for (k = 0; k < NKNOBS; k++)
    for (j = 0; j < knob_nvalues[k]; j++) {
      trade_setting s = with_knob(st->base, k, j, st->finite_relax);
      knob_value(k, &s, value, sizeof value);
      int run = get_run(st, &s, st->scene.seed, 2 + k, 0);
      if (add_row(st, tdv_bench_trade_knob[k], value, run)) return 1;
    }
  for (k = 0; k < NKNOBS; k++) {
    double e = knob_reach(st, k);
    if (a < 0 || e > knob_reach(st, a)) {
      b = a;
      a = k;
    } else if (b < 0 || e > knob_reach(st, b)) {
      b = k;
    }
  }
  if (a > b) {
    k = a;
    a = b;
    b = k;
  }
  st->grid[0] = a;
  st->grid[1] = b;
  for (i = 0; i < knob_nvalues[a]; i++)
    for (j = 0; j < knob_nvalues[b]; j++) {
      trade_setting s =
          with_knob(with_knob(st->base, a, i, st->finite_relax), b, j, st->finite_relax);
      char va[48], vb[48];
      knob_value(a, &s, va, sizeof va);
      knob_value(b, &s, vb, sizeof vb);
      snprintf(value, sizeof value, "%s=%s %s=%s", tdv_bench_trade_knob[a], va,
               tdv_bench_trade_knob[b], vb);
      if (add_row(st, "grid", value, get_run(st, &s, st->scene.seed, TRADE_GROUP_GRID, 0)))
        return 1;
    }
  return 0;
}

/* err_i = C (h_i^p - h_ref^p) on the dt sweep, and the spread between
   seeds at the scene's setting: the largest over the sample times of the
   sample standard deviation over the mean's magnitude. */
static int order_and_spread(trade_state *st) {
  const int nseeds = st->quick ? SEEDS_QUICK : SEEDS_FULL;
  int q, i, k, idx[SEEDS_FULL];
  idx[0] = st->base_run;
  for (i = 1; i < nseeds; i++) {
    idx[i] = get_run(st, &st->base, st->scene.seed + i, TRADE_GROUP_SEEDS, 0);
    if (idx[i] < 0) return 1;
  }
  for (q = 0; q < TRADE_NQ; q++) {
    double h[NDT], e[NDT], spread = 0;
    int n = 0;
    for (i = 0; i < st->nrows; i++)
      if (!strcmp(st->rows[i].knob, tdv_bench_trade_knob[K_DT])) {
        h[n] = st->runs[st->rows[i].run].s.dt;
        e[n++] = st->runs[st->rows[i].run].err[q];
      }
    st->order[q].points = tdv_bench_trade_fit(n, h, e, st->runs[0].s.dt, &st->order[q].p,
                                              &st->order[q].c, &st->order[q].rms);
    for (k = 0; k < st->nsamples; k++) {
      double mean = 0, var = 0;
      for (i = 0; i < nseeds; i++) mean += st->runs[idx[i]].x[k * TRADE_NQ + q] / nseeds;
      for (i = 0; i < nseeds; i++) {
        double d = st->runs[idx[i]].x[k * TRADE_NQ + q] - mean;
        var += d * d / (nseeds - 1);
      }
      if (mean != 0) spread = fmax(spread, sqrt(var) / fabs(mean));
    }
    st->order[q].spread = spread;
    st->order[q].err_scene_dt = st->runs[st->base_run].err[q];
  }
  st->nseeds = nseeds;
  return 0;
}

/* The seeds' runs at every dt of the sweep (the scene's other keys), and
   the dt error of their mean (trade_seed_error). */
static int seeds_per_dt(trade_state *st) {
  int j, i, q, k, idx[TRADE_NDT][SEEDS_FULL];
  const int n = st->nseeds, ref = NDT - 1;
  for (j = 0; j < NDT; j++)
    for (i = 0; i < n; i++) {
      trade_setting s = with_knob(st->base, K_DT, j, st->finite_relax);
      idx[j][i] = get_run(st, &s, st->scene.seed + i, TRADE_GROUP_SEEDS, 0);
      if (idx[j][i] < 0) return 1;
    }
  for (q = 0; q < TRADE_NQ; q++)
    for (j = 0; j < NDT; j++) {
      trade_seed_error *e = &st->seed_error[q][j];
      int found = 0;
      memset(e, 0, sizeof *e);
      e->dt = dt_values[j];
      for (k = 0; k < st->nsamples; k++) {
        double mref = 0, md = 0, mad = 0, var = 0;
        for (i = 0; i < n; i++) {
          const double xr = st->runs[idx[ref][i]].x[k * TRADE_NQ + q];
          const double d = st->runs[idx[j][i]].x[k * TRADE_NQ + q] - xr;
          mref += xr / n;
          md += d / n;
          mad += fabs(d) / n;
        }
        if (mref == 0) continue;
        for (i = 0; i < n; i++) {
          const double d = st->runs[idx[j][i]].x[k * TRADE_NQ + q] -
                           st->runs[idx[ref][i]].x[k * TRADE_NQ + q] - md;
          var += d * d / (n - 1);
        }
        e->err_single = fmax(e->err_single, mad / fabs(mref));
        if (!found || fabs(md) / fabs(mref) > e->err_of_mean) {
          found = 1;
          e->t_worst = (k + 1) * SAMPLE_TAU;
          e->err_of_mean = fabs(md) / fabs(mref);
          e->standard_error = sqrt(var / n) / fabs(mref);
        }
      }
    }
  for (q = 0; q < TRADE_NQ; q++) {
    trade_order *o = &st->order[q];
    double e[TRADE_NDT];
    for (j = 0; j < NDT; j++) e[j] = st->seed_error[q][j].err_of_mean;
    o->points_mean = tdv_bench_trade_fit(NDT, dt_values, e, dt_values[ref], &o->p_mean,
                                         &o->c_mean, &o->rms_mean);
  }
  return 0;
}

static void write_keys(FILE *f, const trade_setting *s) {
  fprintf(f, ",%.15g,%.15g,%s,%s,%.15g\n", s->dt, s->gtol,
          s->predicates == TDV_PREDICATES_EXACT ? "exact" : "naive",
          s->constructions == TDV_CONSTRUCTIONS_EXACT ? "exact" : "double", s->relax);
}

static int write_csvs(const trade_state *st, const char *outdir) {
  char path[1200];
  FILE *f;
  int i, q;
  snprintf(path, sizeof path, "%s/trade.csv", outdir);
  if (!(f = fopen(path, "w"))) goto fail;
  fprintf(f,
          "knob,value,cpu_s,err_q,err_N,err_aspect_ratio,err_elongation,err_t1_total,"
          "first_divergent_step,run.dt,flatten.gtol,geometry.predicates,"
          "geometry.constructions,flatten.relax\n");
  for (i = 0; i < st->nrows; i++) {
    const trade_run *r = &st->runs[st->rows[i].run];
    fprintf(f, "%s,%s,%.6g", st->rows[i].knob, st->rows[i].value, r->cpu_s);
    for (q = 0; q < TRADE_NQ; q++) fprintf(f, ",%.6g", r->err[q]);
    fprintf(f, ",%ld", r->divergent_step);
    write_keys(f, &r->s);
  }
  if (fclose(f) != 0) goto fail;
  snprintf(path, sizeof path, "%s/trade_order.csv", outdir);
  if (!(f = fopen(path, "w"))) goto fail;
  fprintf(f,
          "quantity,order,coefficient,rms_log_residual,points,err_at_scene_dt,"
          "seed_spread,err_over_spread,order_of_mean,rms_log_residual_of_mean\n");
  for (q = 0; q < TRADE_NQ; q++) {
    const trade_order *o = &st->order[q];
    fprintf(f, "%s,%.4g,%.4g,%.3g,%d,%.4g,%.4g,%.3g,%.4g,%.3g\n", tdv_bench_trade_quantity[q],
            o->p, o->c, o->rms, o->points, o->err_scene_dt, o->spread,
            o->err_scene_dt / o->spread, o->p_mean, o->rms_mean);
  }
  if (fclose(f) != 0) goto fail;
  snprintf(path, sizeof path, "%s/trade_seeds.csv", outdir);
  if (!(f = fopen(path, "w"))) goto fail;
  fprintf(f,
          "quantity,run.dt,seeds,t_worst,err_of_mean,standard_error,err_over_standard_error,"
          "err_single\n");
  for (q = 0; q < TRADE_NQ; q++)
    for (i = 0; i < NDT; i++) {
      const trade_seed_error *e = &st->seed_error[q][i];
      fprintf(f, "%s,%.15g,%d,%.3g,%.4g,%.4g,%.3g,%.4g\n", tdv_bench_trade_quantity[q], e->dt,
              st->nseeds, e->t_worst, e->err_of_mean, e->standard_error,
              e->err_of_mean > 0 ? e->err_of_mean / e->standard_error : 0.0, e->err_single);
    }
  if (fclose(f) != 0) goto fail;
  return 0;
fail:
  fprintf(stderr, "tdv bench: cannot write %s\n", path);
  return 1;
}

static int load_scene(trade_state *st, const char *path) {
  tdv_err err = {0};
  st->scene = tdv_scene_default();
  if (tdv_scene_load(path, &st->scene, &err) != TDV_OK) goto bad;
  if (st->quick && st->scene.duration > QUICK_DURATION) st->scene.duration = QUICK_DURATION;
  st->scene.pictures = 0;
  st->scene.events = 0;
  if (tdv_scene_finish(&st->scene, &err) != TDV_OK) goto bad;
  st->nsamples = (int)floor(st->scene.duration / SAMPLE_TAU + 1e-9);
  if (st->nsamples < 1 || !sample_every(st->scene.dt)) {
    fprintf(stderr,
            "tdv bench: %s: the trade samples every %g tau: [run] duration must be at least "
            "that and [run] dt must divide it\n",
            path, SAMPLE_TAU);
    return 2;
  }
  return 0;
bad:
  report(&err);
  return 2;
}

int tdv_bench_trade(const char *outdir, const char *scene_path, int quick) {
  trade_state *st = calloc(1, sizeof *st);
  trade_setting ref;
  int rc, i;
  if (!st) return 1;
  st->quick = quick;
  st->scene_path = scene_path ? scene_path : "cases/default.ini";
  rc = load_scene(st, st->scene_path);
  if (rc) goto done;
  st->base.dt = st->scene.dt;
  st->base.gtol = st->scene.gtol;
  st->base.relax = st->scene.relax;
  st->base.predicates = st->scene.predicates;
  st->base.constructions = st->scene.constructions;
  st->finite_relax = isfinite(st->scene.relax) ? st->scene.relax : tdv_scene_default().relax;
  /* The finest setting: the least dt and gtol of the sweep (or the scene's
     when finer), exact predicates and constructions, the scene's model. */
  ref = st->base;
  ref.dt = fmin(dt_values[NDT - 1], st->base.dt);
  ref.gtol = fmin(gtol_values[3], st->base.gtol);
  ref.predicates = TDV_PREDICATES_EXACT;
  ref.constructions = TDV_CONSTRUCTIONS_EXACT;
  rc = 1;
  if (get_run(st, &ref, st->scene.seed, TRADE_GROUP_REFERENCE, 0) != 0) goto done;
  st->base_run = get_run(st, &st->base, st->scene.seed, TRADE_GROUP_SCENE, 0);
  if (st->base_run < 0) goto done;
  if (add_row(st, "reference", "finest",
              get_run(st, &ref, st->scene.seed, TRADE_GROUP_REFERENCE, 1)))
    goto done;
  if (sweep(st) || order_and_spread(st) || seeds_per_dt(st) || write_csvs(st, outdir)) goto done;
  rc = tdv_bench_trade_report(st, outdir);
done:
  for (i = 0; i < st->nruns; i++) {
    free(st->runs[i].x);
    free(st->runs[i].flips);
  }
  free(st);
  return rc;
}
