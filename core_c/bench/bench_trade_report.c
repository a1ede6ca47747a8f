/*
 * bench_trade_report.c -- what `tdv bench --trade` makes of its runs: the
 * fit of the convergence order in dt, the Pareto front of error against
 * cost, trade.png and trade.md (the tables and what they say: the
 * cheapest settings within 1 % and 0.1 % in aspect_ratio, and what the
 * scene's own setting costs and buys).  The plot is a tdv_plot (its stroke
 * font loads no system font) of log10 cost and log10 error.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_report.h"
#include "bench_trade.h"
#include "bench_trade_internal.h"
#include "tdv/tdv_plot.h"
#include "tdv/tdv_version.h"

int tdv_bench_trade_fit(int n, const double *h, const double *err, double h_ref, double *p,
                        double *c, double *rms) {
  double best = INFINITY;
  int i, k, m = 0;
  *p = *c = *rms = NAN;
  for (i = 0; i < n; i++) m += h[i] > h_ref && err[i] > 0 && isfinite(err[i]);
  if (m < 2) return m;
  for (k = (int)lround(TRADE_FIT_P_MIN * 1e3); k <= 4000; k++) {
    const double pp = 1e-3 * k;
    double logc = 0, ss = 0;
    for (i = 0; i < n; i++)
      if (h[i] > h_ref && err[i] > 0 && isfinite(err[i]))
        logc += (log(err[i]) - log(pow(h[i], pp) - pow(h_ref, pp))) / m;
    for (i = 0; i < n; i++)
      if (h[i] > h_ref && err[i] > 0 && isfinite(err[i])) {
        double r = log(err[i]) - logc - log(pow(h[i], pp) - pow(h_ref, pp));
        ss += r * r;
      }
    if (ss < best) {
      best = ss;
      *p = pp;
      *c = exp(logc);
    }
  }
  *rms = sqrt(best / m);
  return m;
}

int tdv_bench_trade_pareto(int n, const double *cost, const double *err, int *front) {
  int i, j, m = 0, nf = 0;
  double best = INFINITY;
  /* insertion sort of the points with err > 0 by (cost, err, index) */
  for (i = 0; i < n; i++) {
    if (!(err[i] > 0)) continue;
    for (j = m; j > 0; j--) {
      int o = front[j - 1];
      if (cost[o] < cost[i] || (cost[o] == cost[i] && err[o] <= err[i])) break;
      front[j] = o;
    }
    front[j] = i;
    m++;
  }
  /* a point stays when it beats the error of every cheaper (or equally
     cheap and earlier) point */
  for (i = 0; i < m; i++)
    if (err[front[i]] < best) {
      best = err[front[i]];
      front[nf++] = front[i];
    }
  return nf;
}

/* ---- trade.png ---- */

/* log10 of the points of group g (all groups: g < 0) with err and cost > 0
   into x, y; their count. */
static int log_points(int n, const double *cost, const double *err, const int *group, int g,
                      double *x, double *y) {
  int i, m = 0;
  for (i = 0; i < n; i++)
    if (err[i] > 0 && cost[i] > 0 && (g < 0 || group[i] == g)) {
      x[m] = log10(cost[i]);
      y[m++] = log10(err[i]);
    }
  return m;
}

int tdv_bench_trade_plot(const char *path, int n, const double *cost, const double *err,
                         const int *group, const char *const *names, int ngroups) {
  const size_t cap = (size_t)(n > 0 ? n : 1);
  double *x = malloc(cap * sizeof *x), *y = malloc(cap * sizeof *y);
  int *front = malloc(cap * sizeof *front);
  int i, g, nf, m, omitted, rc = 1;
  char xlabel[96];
  tdv_err e = {0};
  tdv_plot *p = NULL;
  if (!x || !y || !front) goto done;
  omitted = n - log_points(n, cost, err, group, -1, x, y);
  snprintf(xlabel, sizeof xlabel, "log10 CPU s (%d of error 0 left out)", omitted);
  if (!(p = tdv_plot_alloc(1, 1, "aspect_ratio error against cost", &e))) goto done;
  if (tdv_plot_labels(p, 0, xlabel, "log10 error of aspect_ratio", NULL, &e) != TDV_OK)
    goto done;
  nf = tdv_bench_trade_pareto(n, cost, err, front);
  for (i = 0; i < nf; i++) {
    x[i] = log10(cost[front[i]]);
    y[i] = log10(err[front[i]]);
  }
  if (tdv_plot_add(p, 0, TDV_PLOT_LINE, 0, "Pareto front", x, y, NULL, nf, &e) != TDV_OK)
    goto done;
  /* one series a group, the scene's own setting last (on top: other
     settings may share its point) */
  for (i = 0; i < ngroups; i++) {
    g = i == ngroups - 1 ? TRADE_GROUP_SCENE : i + (i >= TRADE_GROUP_SCENE);
    m = log_points(n, cost, err, group, g, x, y);
    if (m > 0 && tdv_plot_add(p, 0, TDV_PLOT_POINTS, g + 1, names[g], x, y, NULL, m, &e) !=
                     TDV_OK)
      goto done;
  }
  rc = tdv_plot_write_png(p, path, &e) != TDV_OK;
done:
  if (rc) fprintf(stderr, "tdv bench: %s\n", e.msg[0] ? e.msg : "trade.png: out of memory");
  tdv_plot_free(p);
  free(x);
  free(y);
  free(front);
  return rc;
}

/* ---- trade.md ---- */

static void describe(FILE *out, const trade_run *r) {
  fprintf(out, "dt = %g, gtol = %g, predicates = %s, constructions = %s, relax = %g", r->s.dt,
          r->s.gtol, r->s.predicates == TDV_PREDICATES_EXACT ? "exact" : "naive",
          r->s.constructions == TDV_CONSTRUCTIONS_EXACT ? "exact" : "double", r->s.relax);
}

/* The cheapest run at the scene's seed within tolerance tol in aspect_ratio
   (the reference, of error 0, always is); ties: the earlier run. */
static int cheapest_within(const trade_state *st, double tol) {
  int i, best = 0;
  for (i = 1; i < st->nruns; i++)
    if (st->runs[i].group != TRADE_GROUP_SEEDS && st->runs[i].err[TRADE_ASPECT] <= tol &&
        st->runs[i].cpu_s < st->runs[best].cpu_s)
      best = i;
  return best;
}

static int write_md(const trade_state *st, const char *outdir) {
  static const double tols[] = {0.01, 0.001};
  const trade_run *b = &st->runs[st->base_run];
  char path[1200];
  FILE *out;
  size_t t;
  int q;
  snprintf(path, sizeof path, "%s/trade.md", outdir);
  if (!(out = fopen(path, "w"))) {
    fprintf(stderr, "tdv bench: cannot write %s\n", path);
    return 1;
  }
  fprintf(out, "# The speed/accuracy trade on %s\n\n", st->scene_path);
  fprintf(out, "Written by `tdv bench --trade%s --scene %s --out %s` (tdv %s, revision `%s`).\n",
          st->quick ? " --quick" : "", st->scene_path, outdir, tdv_version(), tdv_revision());
  fprintf(out,
          "Costs are CPU seconds of one core (getrusage) for a whole run of %g tau "
          "(initial condition, steps, the measurements of `tdv run`); errors are the "
          "largest over the times t = 0.1, 0.2, ... tau of |x - x_ref| / |x_ref| against "
          "the reference run at the finest setting (first row); first_divergent_step is "
          "the first step whose T1 flips differ from the reference's (0: never).\n\n",
          st->scene.duration);
  for (t = 0; t < sizeof tols / sizeof tols[0]; t++) {
    const trade_run *r = &st->runs[cheapest_within(st, tols[t])];
    fprintf(out, "- Cheapest within %g %% in aspect_ratio: ", 100 * tols[t]);
    describe(out, r);
    fprintf(out, ": %.3g s, error %.3g.\n", r->cpu_s, r->err[TRADE_ASPECT]);
  }
  fprintf(out, "- The scene's own setting (");
  describe(out, b);
  fprintf(out, "): %.3g s (the reference: %.3g s), errors", b->cpu_s, st->runs[0].cpu_s);
  for (q = 0; q < TRADE_NQ; q++)
    fprintf(out, "%s %s %.3g", q ? "," : "", tdv_bench_trade_quantity[q], b->err[q]);
  fprintf(out, "; its T1 sequence departs at step %ld.\n", b->divergent_step);
  fprintf(out,
          "- The grid crosses %s and %s, the two knobs whose values move aspect_ratio "
          "most.\n",
          tdv_bench_trade_knob[st->grid[0]], tdv_bench_trade_knob[st->grid[1]]);
  tdv_bench_md_table(out, outdir, "trade.csv", "Every setting");
  fprintf(out,
          "\nerr(dt) = coefficient (dt^order - dt_ref^order) fitted to the dt sweep; "
          "seed_spread is the largest over the sample times of the standard deviation "
          "over %d seeds divided by the mean, at the scene's setting; order_of_mean is the "
          "same fit to the errors of the mean over the seeds (err_of_mean below).\n",
          st->nseeds);
  tdv_bench_md_table(out, outdir, "trade_order.csv", "Convergence in dt and spread between seeds");
  fprintf(out, "\n");
  for (q = 0; q < TRADE_NQ; q++) {
    const trade_order *o = &st->order[q];
    fprintf(out, "- %s: ", tdv_bench_trade_quantity[q]);
    if (!(o->points >= 2))
      fprintf(out, "too few nonzero errors to fit an order");
    else if (o->p <= TRADE_FIT_P_MIN)
      fprintf(out, "the errors do not fall as a power of dt (the fit ends at the scan's least "
                   "order, %g)",
              TRADE_FIT_P_MIN);
    else
      fprintf(out, "order %.2g in dt (RMS log residual %.2g)", o->p, o->rms);
    fprintf(out, "; at the scene's dt the error is %.3g times the spread between seeds.\n",
            o->err_scene_dt / o->spread);
  }
  fprintf(out,
          "\nThe dt error of the mean over the same %d seeds (the scene's other keys), "
          "against their mean at dt = %g: err_of_mean at the sample time t_worst where it "
          "is largest, its standard error (paired seeds) there, and err_single, the "
          "largest over the times of the mean over seeds of |x - x_ref| / |mean x_ref|, "
          "a single trajectory's error.\n",
          st->nseeds, st->seed_error[0][TRADE_NDT - 1].dt);
  tdv_bench_md_table(out, outdir, "trade_seeds.csv", "The mean over seeds in dt");
  fprintf(out, "\n");
  for (q = 0; q < TRADE_NQ; q++) {
    int j;
    fprintf(out, "- %s: the mean's error", tdv_bench_trade_quantity[q]);
    for (j = 0; j < TRADE_NDT - 1; j++) {
      const trade_seed_error *e = &st->seed_error[q][j];
      fprintf(out, "%s at dt %g %.2g +- %.2g (%.2g standard errors; one trajectory %.2g)",
              j ? "," : "", e->dt, e->err_of_mean, e->standard_error,
              e->err_of_mean > 0 ? e->err_of_mean / e->standard_error : 0.0, e->err_single);
    }
    if (st->order[q].points_mean >= 2)
      fprintf(out, "; fitted as C (dt^p - dt_ref^p): p = %.2g, RMS log residual %.2g",
              st->order[q].p_mean, st->order[q].rms_mean);
    fprintf(out, ".\n");
  }
  fprintf(out, "\n![error against cost](trade.png)\n");
  if (fclose(out) != 0) {
    fprintf(stderr, "tdv bench: cannot write %s\n", path);
    return 1;
  }
  return 0;
}

int tdv_bench_trade_report(const trade_state *st, const char *outdir) {
  static const char *const names[TRADE_NGROUPS_PLOTTED] = {
      "reference (finest)", "scene setting", "run.dt", "flatten.gtol",
      "geometry",           "flatten.relax",       "grid"};
  double cost[TRADE_MAX_RUNS], err[TRADE_MAX_RUNS];
  int group[TRADE_MAX_RUNS], i, n = 0;
  char path[1200];
  for (i = 0; i < st->nruns; i++)
    if (st->runs[i].group != TRADE_GROUP_SEEDS) {
      cost[n] = st->runs[i].cpu_s;
      err[n] = st->runs[i].err[TRADE_ASPECT];
      group[n++] = st->runs[i].group;
    }
  snprintf(path, sizeof path, "%s/trade.png", outdir);
  if (tdv_bench_trade_plot(path, n, cost, err, group, names, TRADE_NGROUPS_PLOTTED)) return 1;
  return write_md(st, outdir);
}
