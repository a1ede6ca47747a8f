/*
 * report_traces.c -- [report] kind = traces (fig:4 B/C): for each point,
 * the mean and spread over its realizations of q(t), N(t), aspect_ratio(t)
 * and the T1 rate, against the mean-field ODEs (eq:q_dot, eq:N_dot,
 * eq:U_dot) started from the realizations' mean q(0), N(0), with q0 the
 * mean of their last rows' q_reset (the mean minimum q of the faces' T1
 * cycles, docs/meanfield.md §7, as `tdv meanfield --from-run`) and the
 * paper's other constants (tdv_meanfield_scene_default).  The model is
 * evaluated at exactly the runs' output times.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "report_internal.h"
#include "tdv/tdv_meanfield.h"
#include "tdv/tdv_plot.h"

/* Two runs of a point share their output times to this (tau). */
#define SAME_TIME 1e-9

enum { C_T, C_Q, C_N, C_ASPECT, C_RATE, C_QRESET, C_CYCLES, C_COUNT };
static const char *const kCols[C_COUNT] = {"t", "q", "N", "aspect_ratio", "t1_rate", "q_reset",
                                           "t1_cycles"};
/* The measured quantities averaged (mean, sd), C_Q .. C_RATE. */
#define NQ 4

typedef struct point_traces {
  int point, runs, n;           /* rows n: the shortest run's */
  double *t;                    /* [n] */
  double *mean[NQ], *sd[NQ];    /* [n] each */
  double *mf_q, *mf_N, *mf_a, *mf_gamma;
  double q0, q_init, N_init;
} point_traces;

static void traces_free(point_traces *p) {
  free(p->t);
  for (int k = 0; k < NQ; k++) free(p->mean[k]), free(p->sd[k]);
  free(p->mf_q), free(p->mf_N), free(p->mf_a), free(p->mf_gamma);
}

/* The columns of the runs of point into c[run][C_COUNT] (rows n[run]);
   a run missing a column, or with other times than the first, is left
   out. */
static tdv_status read_point(rp_sweep *rs, int point, double *(*c)[C_COUNT], int *n, int *nr,
                             tdv_err *err) {
  tdv_status st = TDV_OK;
  *nr = 0;
  for (int i = 0; st == TDV_OK && i < rs->nruns; i++) {
    rp_run *r = &rs->runs[i];
    double **cc = c[*nr];
    if (r->info.point != point || !r->series) continue;
    for (int k = 0; k < C_COUNT && st == TDV_OK; k++) st = rp_column(r, kCols[k], &cc[k], &n[*nr], err);
    if (st == TDV_EPARSE) {
      rp_leave_out(r, "%s", err ? err->msg : "a column is missing");
      st = TDV_OK;
    } else if (st == TDV_OK && *nr > 0) {
      const int m = n[*nr] < n[0] ? n[*nr] : n[0];
      for (int j = 0; j < m && r->series; j++)
        if (fabs(cc[C_T][j] - c[0][C_T][j]) > SAME_TIME)
          rp_leave_out(r, "row %d at t = %.17g, the point's first run at %.17g", j + 1,
                       cc[C_T][j], c[0][C_T][j]);
    }
    if (st == TDV_OK && r->series) {
      (*nr)++;
    } else {
      for (int k = 0; k < C_COUNT; k++) free(cc[k]), cc[k] = NULL;
    }
  }
  return st;
}

/* Mean and sd over the runs, the mean field from their mean start. */
static tdv_status aggregate(const rp_sweep *rs, double *(*c)[C_COUNT], const int *n, int nr,
                            point_traces *p, tdv_err *err) {
  tdv_meanfield_scene mf;
  tdv_meanfield_row *rows;
  double *buf = tdvi_calloc((size_t)nr + 1, sizeof *buf, "report traces", err);
  tdv_status st = buf ? TDV_OK : TDV_ENOMEM;
  int cycles = 0;
  p->runs = nr;
  p->n = n[0];
  for (int r = 1; r < nr; r++) p->n = n[r] < p->n ? n[r] : p->n;
  p->t = tdvi_calloc((size_t)p->n, sizeof *p->t, "report traces", err);
  for (int k = 0; k < NQ; k++) {
    p->mean[k] = tdvi_calloc((size_t)p->n, sizeof *p->mean[k], "report traces", err);
    p->sd[k] = tdvi_calloc((size_t)p->n, sizeof *p->sd[k], "report traces", err);
    if (!p->mean[k] || !p->sd[k]) st = TDV_ENOMEM;
  }
  p->mf_q = tdvi_calloc((size_t)p->n, sizeof *p->mf_q, "report traces", err);
  p->mf_N = tdvi_calloc((size_t)p->n, sizeof *p->mf_N, "report traces", err);
  p->mf_a = tdvi_calloc((size_t)p->n, sizeof *p->mf_a, "report traces", err);
  p->mf_gamma = tdvi_calloc((size_t)p->n, sizeof *p->mf_gamma, "report traces", err);
  rows = tdvi_calloc((size_t)p->n, sizeof *rows, "report traces", err);
  if (!p->t || !p->mf_q || !p->mf_N || !p->mf_a || !p->mf_gamma || !rows) st = TDV_ENOMEM;
  for (int j = 0; st == TDV_OK && j < p->n; j++) {
    p->t[j] = c[0][C_T][j];
    for (int k = 0; k < NQ; k++) {
      for (int r = 0; r < nr; r++) buf[r] = c[r][C_Q + k][j];
      rp_mean_sd(buf, nr, &p->mean[k][j], &p->sd[k][j]);
    }
  }
  /* q0: the mean of the runs' q_reset over those that completed a cycle. */
  p->q0 = 0;
  for (int r = 0; st == TDV_OK && r < nr; r++)
    if (c[r][C_CYCLES][n[r] - 1] > 0) p->q0 += c[r][C_QRESET][n[r] - 1], cycles++;
  tdv_meanfield_scene_default(&mf);
  mf.path = rs->sweep_path;
  if (cycles) mf.q0 = p->q0 / cycles;
  p->q0 = mf.q0;
  if (st == TDV_OK) {
    p->q_init = mf.q_init = p->mean[0][0];
    p->N_init = mf.N_init = p->mean[1][0];
    mf.duration = p->t[p->n - 1];
    mf.output_dt = p->t[1] - p->t[0];
    st = tdv_meanfield_ode(&mf, p->t, p->n, rows, err);
  }
  for (int j = 0; st == TDV_OK && j < p->n; j++) {
    p->mf_q[j] = rows[j].q;
    p->mf_N[j] = rows[j].N;
    p->mf_a[j] = rows[j].aspect_ratio;
    p->mf_gamma[j] = rows[j].gamma;
  }
  free(rows);
  free(buf);
  return st;
}

static tdv_status write_csv(const rp_sweep *rs, const point_traces *p, int np, tdv_err *err) {
  tdv_file_atomic af;
  tdv_status st = rp_open(rs, "traces.csv", &af, err);
  if (st != TDV_OK) return st;
  fputs("point,runs,t,q_mean,q_sd,N_mean,N_sd,aspect_ratio_mean,aspect_ratio_sd,t1_rate_mean,"
        "t1_rate_sd,q_mf,N_mf,aspect_ratio_mf,gamma_mf,q0\n", af.fp);
  for (int i = 0; i < np; i++)
    for (int j = 0; j < p[i].n; j++) {
      fprintf(af.fp, "%d,%d,%.17g", p[i].point, p[i].runs, p[i].t[j]);
      for (int k = 0; k < NQ; k++) fprintf(af.fp, ",%.17g,%.17g", p[i].mean[k][j], p[i].sd[k][j]);
      fprintf(af.fp, ",%.17g,%.17g,%.17g,%.17g,%.17g\n", p[i].mf_q[j], p[i].mf_N[j], p[i].mf_a[j],
              p[i].mf_gamma[j], p[i].q0);
    }
  return tdv_file_atomic_commit(&af, err);
}

static tdv_status plot(const rp_sweep *rs, const point_traces *p, int np, tdv_err *err) {
  static const char *const ylab[NQ] = {"q", "N", "aspect ratio", "T1 rate per cell per tau"};
  char path[TDV_FILE_PATH_MAX];
  tdv_plot *pl = tdv_plot_alloc(2, 2, "realizations (mean, band +- sd) and the mean field (dashed)", err);
  tdv_status st = pl ? TDV_OK : TDV_ENOMEM;
  double *lo = NULL, *hi = NULL;
  int nmax = 0;
  for (int i = 0; i < np; i++) nmax = p[i].n > nmax ? p[i].n : nmax;
  lo = tdvi_calloc((size_t)nmax + 1, sizeof *lo, "report plot", err);
  hi = tdvi_calloc((size_t)nmax + 1, sizeof *hi, "report plot", err);
  if (!lo || !hi) st = TDV_ENOMEM;
  for (int k = 0; st == TDV_OK && k < NQ; k++) {
    st = tdv_plot_labels(pl, k, "t / tau", ylab[k], ylab[k], err);
    for (int i = 0; st == TDV_OK && i < np && i < TDV_PLOT_MAX_SERIES / 3; i++) {
      const double *mfk[NQ] = {p[i].mf_q, p[i].mf_N, p[i].mf_a, p[i].mf_gamma};
      char label[64];
      for (int j = 0; j < p[i].n; j++)
        lo[j] = p[i].mean[k][j] - p[i].sd[k][j], hi[j] = p[i].mean[k][j] + p[i].sd[k][j];
      snprintf(label, sizeof label, "q(0) %.2f N(0) %.2f", p[i].q_init, p[i].N_init);
      st = tdv_plot_add(pl, k, TDV_PLOT_BAND, i, NULL, p[i].t, lo, hi, p[i].n, err);
      if (st == TDV_OK)
        st = tdv_plot_add(pl, k, TDV_PLOT_LINE, i, k == 0 ? label : NULL, p[i].t, p[i].mean[k], NULL, p[i].n, err);
      if (st == TDV_OK) st = tdv_plot_add(pl, k, TDV_PLOT_DASHED, i, NULL, p[i].t, mfk[k], NULL, p[i].n, err);
    }
  }
  rp_path(rs, "traces.png", path);
  if (st == TDV_OK) st = tdv_plot_write_png(pl, path, err);
  free(lo);
  free(hi);
  tdv_plot_free(pl);
  return st;
}

/* Root mean square of a - b over n. */
static double rms(const double *a, const double *b, int n) {
  double s = 0;
  for (int j = 0; j < n; j++) s += (a[j] - b[j]) * (a[j] - b[j]);
  return n ? sqrt(s / n) : NAN;
}

static void headline(const rp_sweep *rs, FILE *md, const point_traces *p, int np) {
  fprintf(md, "Each point: the mean over its realizations against the mean-field ODEs from "
              "their mean q(0), N(0), q0 the mean q_reset of their last rows, the paper's "
              "sigma_phi = pi/5, c_q = 2.2, fitted threshold and kite factor.  Window for the "
              "aspect ratio, q and the T1 rate: %g <= t <= %g tau; rms over all rows.\n\n", rs->opts->window_start, rs->opts->window_end);
  fputs("| point | runs | q(0) | N(0) | q0 | a window, measured | a window, mean field | "
        "q window, measured | q window, mean field | "
        "T1 rate window, measured | gamma window, mean field | rms q | rms N |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n", md);
  for (int i = 0; i < np; i++) {
    const point_traces *q = &p[i];
    const double lo = rs->opts->window_start, hi = rs->opts->window_end;
    double am, af, qm, qf, gm, gf;
    rp_window_mean(q->t, q->mean[2], q->n, lo, hi, &am);
    rp_window_mean(q->t, q->mf_a, q->n, lo, hi, &af);
    rp_window_mean(q->t, q->mean[0], q->n, lo, hi, &qm);
    rp_window_mean(q->t, q->mf_q, q->n, lo, hi, &qf);
    rp_window_mean(q->t, q->mean[3], q->n, lo, hi, &gm);
    rp_window_mean(q->t, q->mf_gamma, q->n, lo, hi, &gf);
    fprintf(md, "| %d | %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f |\n",
            q->point, q->runs, q->q_init, q->N_init, q->q0, am, af, qm, qf, gm, gf,
            rms(q->mean[0], q->mf_q, q->n), rms(q->mean[1], q->mf_N, q->n));
  }
  fputs("\nThe paper (fig:4): \"good qualitative agreement\" between the mean field (B) and "
        "the simulations (C), \"a single set of effective parameters (q0, sigma_phi)\" for "
        "every initial condition.  The T1 rate is flips per cell per tau (about T1s per "
        "triangle per tau, docs/meanfield.md §6).\n\nFiles: traces.csv, traces.png.\n", md);
}

tdv_status rp_traces(rp_sweep *rs, FILE *md, tdv_err *err) {
  const int npoints = tdv_sweep_points(rs->sw), reps = tdv_sweep_replicates(rs->sw);
  point_traces *p = tdvi_calloc((size_t)npoints, sizeof *p, "report traces", err);
  double *(*c)[C_COUNT] = tdvi_calloc((size_t)reps, sizeof *c, "report traces", err);
  int *n = tdvi_calloc((size_t)reps, sizeof *n, "report traces", err), np = 0;
  tdv_status st = p && c && n ? TDV_OK : TDV_ENOMEM;
  for (int pt = 0; st == TDV_OK && pt < npoints; pt++) {
    int nr = 0;
    st = read_point(rs, pt, c, n, &nr, err);
    if (st == TDV_OK && nr > 0) {
      p[np].point = pt;
      st = aggregate(rs, c, n, nr, &p[np++], err);
    }
    for (int r = 0; r < nr; r++)
      for (int k = 0; k < C_COUNT; k++) free(c[r][k]), c[r][k] = NULL;
  }
  if (st == TDV_OK && np == 0)
    st = TDV_FAIL(err, TDV_EDEGEN, "report %s: no point with a finished run", rs->sweep_path);
  if (st == TDV_OK) st = write_csv(rs, p, np, err);
  if (st == TDV_OK) st = plot(rs, p, np, err);
  if (st == TDV_OK) headline(rs, md, p, np);
  for (int i = 0; p && i < npoints; i++) traces_free(&p[i]);
  free(p);
  free(c);
  free(n);
  return st;
}
