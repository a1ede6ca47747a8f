/*
 * bench_trade_report.c -- what `tdv bench --trade` makes of its runs: the
 * fit of the convergence order in dt, the Pareto front of error against
 * cost, trade.png (cairo) and trade.md (the tables and what they say: the
 * cheapest settings within 1 % and 0.1 % in aspect_ratio, and what the
 * scene's own setting costs and buys).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cairo.h>

#include "bench_report.h"
#include "bench_trade.h"
#include "bench_trade_internal.h"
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

typedef struct log_axes {
  double x0, x1, y0, y1; /* decades: log10 of the ends */
  double L, T, W, H;     /* the plot box in pixels */
} log_axes;

static double ax_x(const log_axes *a, double v) {
  return a->L + a->W * (log10(v) - a->x0) / (a->x1 - a->x0);
}
static double ax_y(const log_axes *a, double v) {
  return a->T + a->H * (1 - (log10(v) - a->y0) / (a->y1 - a->y0));
}

static void text_at(cairo_t *cr, double x, double y, const char *s) {
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, s);
}

static void draw_frame(cairo_t *cr, const log_axes *a) {
  int d;
  char lab[32];
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, a->L, a->T, a->W, a->H);
  cairo_stroke(cr);
  for (d = (int)a->x0; d <= (int)a->x1; d++) {
    snprintf(lab, sizeof lab, "%g", pow(10, d));
    text_at(cr, ax_x(a, pow(10, d)) - 10, a->T + a->H + 20, lab);
  }
  for (d = (int)a->y0; d <= (int)a->y1; d++) {
    snprintf(lab, sizeof lab, "%g", pow(10, d));
    text_at(cr, 8, ax_y(a, pow(10, d)) + 5, lab);
  }
  text_at(cr, a->L + a->W / 2 - 90, a->T + a->H + 45, "CPU time of the run, s");
  text_at(cr, a->L, a->T - 28, "largest relative error of aspect_ratio against the finest run");
}

int tdv_bench_trade_plot(const char *path, int n, const double *cost, const double *err,
                         const int *group, const char *const *names, int ngroups) {
  static const double colours[][3] = {{0, 0, 0},          {0.85, 0.37, 0.01}, {0.12, 0.47, 0.71},
                                      {0.2, 0.6, 0.2},    {0.58, 0.4, 0.74},  {0.55, 0.34, 0.29},
                                      {0.89, 0.47, 0.76}, {0.5, 0.5, 0.5}};
  const int ncol = (int)(sizeof colours / sizeof colours[0]);
  log_axes a = {INFINITY, -INFINITY, INFINITY, -INFINITY, 90, 70, 620, 460};
  int i, nf, omitted = 0, *front = malloc((size_t)(n > 0 ? n : 1) * sizeof *front);
  cairo_surface_t *surf;
  cairo_t *cr;
  int ok;
  if (!front) return 1;
  for (i = 0; i < n; i++) {
    if (!(err[i] > 0) || !(cost[i] > 0)) {
      omitted++;
      continue;
    }
    a.x0 = fmin(a.x0, log10(cost[i]));
    a.x1 = fmax(a.x1, log10(cost[i]));
    a.y0 = fmin(a.y0, log10(err[i]));
    a.y1 = fmax(a.y1, log10(err[i]));
  }
  if (!(a.x1 >= a.x0)) a.x0 = a.x1 = a.y0 = a.y1 = 0; /* nothing to draw: an empty frame */
  a.x0 = floor(a.x0);
  a.x1 = fmax(ceil(a.x1), a.x0 + 1);
  a.y0 = floor(a.y0);
  a.y1 = fmax(ceil(a.y1), a.y0 + 1);
  surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 960, 600);
  cr = cairo_create(surf);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 14);
  draw_frame(cr, &a);
  nf = tdv_bench_trade_pareto(n, cost, err, front);
  cairo_set_line_width(cr, 1.5);
  for (i = 0; i < nf; i++) {
    double x = ax_x(&a, cost[front[i]]), y = ax_y(&a, err[front[i]]);
    if (i == 0)
      cairo_move_to(cr, x, y);
    else
      cairo_line_to(cr, x, y);
  }
  cairo_stroke(cr);
  for (i = 0; i < n; i++) {
    const double *c = colours[group[i] % ncol];
    if (!(err[i] > 0) || !(cost[i] > 0)) continue;
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_arc(cr, ax_x(&a, cost[i]), ax_y(&a, err[i]), 5, 0, 6.283185307179586);
    cairo_fill(cr);
  }
  /* the scene's own setting on top, as a ring: others may share its point */
  cairo_set_line_width(cr, 2.5);
  for (i = 0; i < n; i++)
    if (group[i] == TRADE_GROUP_SCENE && err[i] > 0 && cost[i] > 0) {
      const double *c = colours[TRADE_GROUP_SCENE];
      cairo_set_source_rgb(cr, c[0], c[1], c[2]);
      cairo_new_sub_path(cr);
      cairo_arc(cr, ax_x(&a, cost[i]), ax_y(&a, err[i]), 9, 0, 6.283185307179586);
      cairo_stroke(cr);
    }
  for (i = 0; i < ngroups; i++) {
    const double *c = colours[i % ncol];
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_arc(cr, a.L + a.W + 30, a.T + 20 + 24 * i, 5, 0, 6.283185307179586);
    cairo_fill(cr);
    text_at(cr, a.L + a.W + 42, a.T + 25 + 24 * i, names[i]);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  text_at(cr, a.L + a.W + 20, a.T + 30 + 24 * ngroups, "line: Pareto front");
  if (omitted) {
    char lab[64];
    snprintf(lab, sizeof lab, "%d run(s) of error 0 not drawn", omitted);
    text_at(cr, a.L + a.W + 20, a.T + 54 + 24 * ngroups, lab);
  }
  cairo_destroy(cr);
  ok = cairo_surface_write_to_png(surf, path) == CAIRO_STATUS_SUCCESS;
  cairo_surface_destroy(surf);
  free(front);
  if (!ok) fprintf(stderr, "tdv bench: cannot write %s\n", path);
  return !ok;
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
          "over %d seeds divided by the mean, at the scene's setting.\n",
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
  fprintf(out, "\n![error against cost](trade.png)\n");
  if (fclose(out) != 0) {
    fprintf(stderr, "tdv bench: cannot write %s\n", path);
    return 1;
  }
  return 0;
}

int tdv_bench_trade_report(const trade_state *st, const char *outdir) {
  static const char *const names[TRADE_NGROUPS_PLOTTED] = {
      "reference (finest)", "the scene's setting", "run.dt", "flatten.gtol",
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
