/*
 * report_source.c -- [report] kind = source (fig:tension-source B, C) and
 * kind = isogonal (fig:6 F, G): the steady nematic order N* and the
 * steady strain rate of each point against the axis [report] x (the
 * source strength, or the isogonal bias), with the mean field beside them.
 *
 * Measured, per run: N* and q* the means of N and q over the window
 * (sec:ext-fields: q* does not depend on the source); the strain rate
 * the least-squares slope of ln aspect_ratio over the fit window (the
 * paper's t = 0.5-1.5), which is 2 |dL/dt| of the mean field's log-strain
 * L; the axis of the order, theta over the window (circular mean of
 * 2 theta); and the sign of the slope of ln elongation (the box measure:
 * > 0 the patch extends along x, < 0 along y), the strain's orientation.
 * Per point: mean and sample sd over its runs (axes: the circular mean and
 * the spread sqrt(-2 ln R) / 2 of their doubled angles).
 *
 * Mean field, from the point's mean q(0), N(0) and q0 the mean q_reset of
 * its runs' last rows (as kind = traces):
 *   source: [source] strength = x in the run's convention (the
 *     coefficient of eq:tension-dyn-source, `convention = tension`: the
 *     N_S of eq:n_dot_biased is 2x, docs/meanfield.md §3.6), angle the
 *     scene's; the ODE over the run's own times, measured the same way
 *     (window mean of N, fit of ln a), its long-time steady state (40 tau)
 *     and the weak-source formula N* = N_S / (4 sigma^2 qbar* tau gamma*);
 *   isogonal: the steady state of app:isogonal_fokker_planck, Fokker-Planck
 *     and renewal, at U the runs' measured isogonal strain over the window
 *     (the elastic model's `iso_strain` column), or, for a series without
 *     it, at U = |x| (app:simulation_methods: the relative anisotropy of
 *     U_iso is about that of S0, diag(1 - x, 1 + x): |x|).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "report_internal.h"
#include "tdv/tdv_meanfield.h"
#include "tdv/tdv_plot.h"

/* Long enough for the ODE to settle (the slowest rate, 2 sigma^2 gamma*,
   is ~2 per tau). */
#define STEADY_DURATION 40.0

enum { R_X, R_NSTAR, R_RATE, R_THETA, R_ELONG, R_QSTAR, R_QI, R_NI, R_QRESET, R_CYC, R_U, R_UANGLE,
       R_COUNT };

typedef struct point_stat {
  int point, runs;
  double x, U; /* the axis value; the U_iso the model is evaluated at */
  double mean[R_COUNT], sd[R_COUNT];
  double q0;                       /* used for the mean field */
  double mf_N, mf_rate;            /* over the runs' window and fit */
  double mf_N_steady, mf_rate_steady, mf_weak;
  double mf_renewal_N, mf_renewal_rate, mf_theta;
  char no_model[256];              /* why the model has no value here, or "" */
} point_stat;

/* The circular mean of the axes a[n] (mod pi) over the rows in [lo, hi]. */
static double mean_axis(const double *t, const double *a, int n, double lo, double hi) {
  double cs = 0, sn = 0;
  for (int i = 0; i < n; i++)
    if (t[i] >= lo - 1e-9 && t[i] <= hi + 1e-9) cs += cos(2 * a[i]), sn += sin(2 * a[i]);
  return fmod(0.5 * atan2(sn, cs) + 3.14159265358979323846, 3.14159265358979323846);
}

/* Axes a[n] (mod pi) of the runs: their circular mean and spread
   sqrt(-2 ln R) / 2, R = |<e^{2ia}>| (0 when they agree; an arithmetic mean
   of axes near 0 and near pi would be pi/2). */
static void axis_mean_spread(const double *a, int n, double *mean, double *spread) {
  double cs = 0, sn = 0, R;
  for (int i = 0; i < n; i++) cs += cos(2 * a[i]) / n, sn += sin(2 * a[i]) / n;
  R = sqrt(cs * cs + sn * sn);
  *mean = n ? fmod(0.5 * atan2(sn, cs) + 3.14159265358979323846, 3.14159265358979323846) : NAN;
  *spread = n && R > 0 ? 0.5 * sqrt(fmax(0.0, -2 * log(fmin(R, 1.0)))) : NAN;
}

/* The elastic model's measured isogonal strain (iso_strain, iso_angle):
   its mean and axis over the window. */
static tdv_status iso_window(const rp_sweep *rs, const rp_run *r, const double *t, int n, double *U,
                             double *angle, tdv_err *err) {
  double *u = NULL, *a = NULL;
  int m = 0;
  tdv_status st = rp_column(r, "iso_strain", &u, &m, err);
  if (st == TDV_OK) st = rp_column(r, "iso_angle", &a, &m, err);
  if (st == TDV_OK) {
    rp_window_mean(t, u, n, rs->opts->window_start, rs->opts->window_end, U);
    *angle = mean_axis(t, a, n, rs->opts->window_start, rs->opts->window_end);
  }
  free(u);
  free(a);
  return st;
}

/* The measurements of run r into v[R_COUNT] (r left out when it lacks a
   column or a row in a window). */
static tdv_status measure_run(const rp_sweep *rs, rp_run *r, int xaxis, double *v, tdv_err *err) {
  static const char *const cols[6] = {"t", "N", "aspect_ratio", "theta", "elongation", "q"};
  double *c[8] = {0};
  int n = 0;
  tdv_status st = rp_axis_number(rs, r, xaxis, &v[R_X], err);
  for (int k = 0; k < 6 && st == TDV_OK; k++) st = rp_column(r, cols[k], &c[k], &n, err);
  if (st == TDV_OK) st = rp_column(r, "q_reset", &c[6], &n, err);
  if (st == TDV_OK) st = rp_column(r, "t1_cycles", &c[7], &n, err);
  if (st == TDV_EPARSE && c[0]) {
    rp_leave_out(r, "%s", err ? err->msg : "a column is missing");
    st = TDV_OK;
  } else if (st == TDV_OK) {
    const tdv_sweep_report *o = rs->opts;
    int k = rp_window_mean(c[0], c[1], n, o->window_start, o->window_end, &v[R_NSTAR]);
    for (int i = 0; i < n; i++) {
      c[2][i] = log(c[2][i]);
      c[4][i] = log(c[4][i]);
    }
    v[R_RATE] = rp_window_slope(c[0], c[2], n, o->fit_start, o->fit_end);
    v[R_ELONG] = rp_window_slope(c[0], c[4], n, o->fit_start, o->fit_end);
    v[R_THETA] = mean_axis(c[0], c[3], n, o->window_start, o->window_end);
    rp_window_mean(c[0], c[5], n, o->window_start, o->window_end, &v[R_QSTAR]);
    v[R_QI] = c[5][0];
    v[R_NI] = c[1][0];
    v[R_QRESET] = c[6][n - 1];
    v[R_CYC] = c[7][n - 1];
    v[R_U] = v[R_UANGLE] = NAN;
    if (tdv_table_col(r->series, "iso_strain") >= 0 && tdv_table_col(r->series, "iso_angle") >= 0)
      st = iso_window(rs, r, c[0], n, &v[R_U], &v[R_UANGLE], err);
    if (k == 0 || !isfinite(v[R_RATE]))
      rp_leave_out(r, "no rows in the window %g-%g or the fit %g-%g tau", o->window_start,
                   o->window_end, o->fit_start, o->fit_end);
  }
  for (int k = 0; k < 8; k++) free(c[k]);
  return st;
}

/* The mean-field scene of point p: the defaults, the start and q0. */
static void mf_scene(const rp_sweep *rs, const point_stat *p, tdv_meanfield_scene *mf) {
  tdv_meanfield_scene_default(mf);
  mf->path = rs->sweep_path;
  mf->q0 = p->q0;
  mf->q_init = p->mean[R_QI];
  mf->N_init = p->mean[R_NI];
}

/* Source: the ODE over the run's times (window and fit as measured), the
   long-time state, the weak-source formula. */
static tdv_status source_model(const rp_sweep *rs, const rp_run *run, point_stat *p,
                               tdv_err *err) {
  tdv_meanfield_scene mf;
  tdv_meanfield_row *rows = NULL;
  double *t = NULL, *N = NULL, *la = NULL;
  const tdv_sweep_report *o = rs->opts;
  int n = 0;
  tdv_status st = rp_column(run, "t", &t, &n, err);
  mf_scene(rs, p, &mf);
  mf.has_source = 1;
  mf.source_convention = TDV_MF_SOURCE_TENSION;
  mf.source_strength = p->x;
  mf.source_angle = run->info.scene.source_angle;
  mf.N_angle = run->info.scene.source_angle;
  if (st == TDV_OK) {
    rows = tdvi_calloc((size_t)n, sizeof *rows, "report source", err);
    N = tdvi_calloc((size_t)n, sizeof *N, "report source", err);
    la = tdvi_calloc((size_t)n, sizeof *la, "report source", err);
    if (!rows || !N || !la) st = TDV_ENOMEM;
  }
  if (st == TDV_OK) {
    mf.duration = t[n - 1];
    mf.output_dt = t[1] - t[0];
    st = tdv_meanfield_ode(&mf, t, n, rows, err);
  }
  if (st == TDV_OK) {
    for (int i = 0; i < n; i++) N[i] = rows[i].N, la[i] = log(rows[i].aspect_ratio);
    rp_window_mean(t, N, n, o->window_start, o->window_end, &p->mf_N);
    p->mf_rate = rp_window_slope(t, la, n, o->fit_start, o->fit_end);
    /* Long-time state: the last of two rows 0.01 tau apart. */
    double tt[3] = {0, STEADY_DURATION - 0.01, STEADY_DURATION};
    tdv_meanfield_row r3[3];
    mf.duration = STEADY_DURATION;
    mf.output_dt = 0.01;
    st = tdv_meanfield_ode(&mf, tt, 3, r3, err);
    if (st == TDV_OK) {
      p->mf_N_steady = r3[2].N;
      p->mf_rate_steady = (log(r3[2].aspect_ratio) - log(r3[1].aspect_ratio)) / 0.01;
      st = tdv_meanfield_weak_source(&mf, &p->mf_weak, err);
    }
  }
  free(rows);
  free(t);
  free(N);
  free(la);
  return st;
}

/* Isogonal: the steady states of both models at U, the runs' measured
   isogonal strain where the series has it, else |x|.  A U past the
   closure's legal range (a threshold at or below q0, or a kick width <= 0:
   TDV_EINVAL) leaves the point's model NAN and says why in p->no_model;
   any other failure is the report's. */
static tdv_status isogonal_model(const rp_sweep *rs, point_stat *p, tdv_err *err) {
  tdv_meanfield_scene mf;
  tdv_meanfield_isogonal fp, rn;
  tdv_err e = {0};
  tdv_status st;
  p->mf_N = p->mf_rate = p->mf_theta = p->mf_renewal_N = p->mf_renewal_rate = NAN;
  p->U = isfinite(p->mean[R_U]) ? p->mean[R_U] : fabs(p->x);
  mf_scene(rs, p, &mf);
  mf.has_isogonal = 1;
  mf.iso_U = p->U;
  mf.iso_model = TDV_MF_ISO_FOKKER_PLANCK;
  st = tdv_meanfield_isogonal_steady(&mf, p->U, &fp, &e);
  mf.iso_model = TDV_MF_ISO_RENEWAL;
  if (st == TDV_OK) st = tdv_meanfield_isogonal_steady(&mf, p->U, &rn, &e);
  if (st == TDV_EINVAL) {
    snprintf(p->no_model, sizeof p->no_model, "%.200s (q0 = %.3f)", e.msg, p->q0);
    return TDV_OK;
  }
  if (st != TDV_OK) {
    if (err) *err = e;
    return st;
  }
  p->mf_N = fp.N;
  p->mf_rate = 2 * fp.strain_rate; /* d ln a/dt = 2 |dL/dt| */
  p->mf_theta = fp.theta;
  p->mf_renewal_N = rn.N;
  p->mf_renewal_rate = 2 * rn.strain_rate;
  return TDV_OK;
}

static tdv_status write_csv(const rp_sweep *rs, const char *name, const point_stat *p, int np,
                            int iso, tdv_err *err) {
  static const char *const nm[R_COUNT] = {
      "x", "N_star", "strain_rate", "theta", "elongation_rate", "q_star", "q_init", "N_init",
      "q_reset", "t1_cycles", "iso_strain", "iso_angle"};
  tdv_file_atomic af;
  tdv_status st = rp_open(rs, name, &af, err);
  if (st != TDV_OK) return st;
  fprintf(af.fp, "point,runs,%s", rs->opts->x);
  for (int k = 1; k < R_COUNT; k++)
    fprintf(af.fp, ",%s_mean,%s_sd", nm[k], nm[k]);
  fputs(iso ? ",q0,U,N_mf,strain_rate_mf,theta_mf,N_mf_renewal,strain_rate_mf_renewal\n"
            : ",q0,N_mf_window,strain_rate_mf_fit,N_mf_steady,strain_rate_mf_steady,N_weak_source\n",
        af.fp);
  for (int i = 0; i < np; i++) {
    fprintf(af.fp, "%d,%d,%.17g", p[i].point, p[i].runs, p[i].x);
    for (int k = 1; k < R_COUNT; k++)
      fprintf(af.fp, ",%.17g,%.17g", p[i].mean[k], p[i].sd[k]);
    if (iso)
      fprintf(af.fp, ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", p[i].q0, p[i].U, p[i].mf_N,
              p[i].mf_rate, p[i].mf_theta, p[i].mf_renewal_N, p[i].mf_renewal_rate);
    else
      fprintf(af.fp, ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", p[i].q0, p[i].mf_N, p[i].mf_rate,
              p[i].mf_N_steady, p[i].mf_rate_steady, p[i].mf_weak);
  }
  return tdv_file_atomic_commit(&af, err);
}

static tdv_status plot(const rp_sweep *rs, const point_stat *p, int np, int iso, tdv_err *err) {
  char path[TDV_FILE_PATH_MAX];
  tdv_plot *pl = tdv_plot_alloc(1, 2, iso ? "isogonal strain: simulations and the mean field"
                                          : "nematic source: simulations and the mean field", err);
  double *col[8];
  tdv_status st = pl ? TDV_OK : TDV_ENOMEM;
  for (int k = 0; k < 8; k++) {
    col[k] = tdvi_calloc((size_t)np + 1, sizeof **col, "report plot", err);
    if (!col[k]) st = TDV_ENOMEM;
  }
  for (int i = 0; st == TDV_OK && i < np; i++) {
    col[0][i] = iso ? p[i].U : p[i].x;
    col[1][i] = p[i].mean[R_NSTAR];
    col[2][i] = p[i].mean[R_RATE];
    col[3][i] = p[i].mf_N;
    col[4][i] = p[i].mf_rate;
    col[5][i] = iso ? p[i].mf_renewal_N : p[i].mf_N_steady;
    col[6][i] = iso ? p[i].mf_renewal_rate : p[i].mf_rate_steady;
    col[7][i] = p[i].mf_weak;
  }
  const char *xl = iso ? "U_iso" : rs->opts->x;
  if (st == TDV_OK) st = tdv_plot_labels(pl, 0, xl, "N*", "steady nematic order", err);
  if (st == TDV_OK) st = tdv_plot_labels(pl, 1, xl, "d ln a / dt", "strain rate", err);
  if (st == TDV_OK) st = tdv_plot_add(pl, 0, TDV_PLOT_POINTS, 0, "simulations", col[0], col[1], NULL, np, err);
  if (st == TDV_OK) st = tdv_plot_add(pl, 1, TDV_PLOT_POINTS, 0, "simulations", col[0], col[2], NULL, np, err);
  if (st == TDV_OK)
    st = tdv_plot_add(pl, 0, TDV_PLOT_LINE, 1, iso ? "Fokker-Planck" : "ODE, same window", col[0], col[3], NULL, np, err);
  if (st == TDV_OK)
    st = tdv_plot_add(pl, 1, TDV_PLOT_LINE, 1, iso ? "Fokker-Planck" : "ODE, same fit", col[0], col[4], NULL, np, err);
  if (st == TDV_OK)
    st = tdv_plot_add(pl, 0, TDV_PLOT_DASHED, 2, iso ? "renewal" : "ODE, steady", col[0], col[5], NULL, np, err);
  if (st == TDV_OK)
    st = tdv_plot_add(pl, 1, TDV_PLOT_DASHED, 2, iso ? "renewal" : "ODE, steady", col[0], col[6], NULL, np, err);
  if (st == TDV_OK && !iso)
    st = tdv_plot_add(pl, 0, TDV_PLOT_DASHED, 3, "weak source", col[0], col[7], NULL, np, err);
  rp_path(rs, iso ? "isogonal.png" : "source.png", path);
  if (st == TDV_OK) st = tdv_plot_write_png(pl, path, err);
  for (int k = 0; k < 8; k++) free(col[k]);
  tdv_plot_free(pl);
  return st;
}

static void headline(const rp_sweep *rs, FILE *md, const point_stat *p, int np, int iso) {
  const tdv_sweep_report *o = rs->opts;
  fprintf(md, "x = `%s`.  N* the mean of N over %g <= t <= %g tau; strain rate the "
              "least-squares slope of ln aspect_ratio over %g <= t <= %g tau (= 2 |dL/dt|); "
              "theta the axis of the order over the window; elongation rate the slope of ln "
              "elongation over the fit (> 0: the patch extends along x).  Mean and sd over each "
              "point's runs.\n\n", o->x, o->window_start, o->window_end, o->fit_start, o->fit_end);
  if (iso)
    fputs("Mean field: the steady state at U of app:isogonal_fokker_planck (Fokker-Planck, "
          "the paper's) and of the exact renewal process (docs/meanfield.md §3.10), with q0 "
          "the runs' mean q_reset; U the runs' measured isogonal strain over the window "
          "(`iso_strain`: (u1 - u2)/(u1 + u2) of the kites' mean map from tension vertices to "
          "cell centroids) where the series has it, else |x|.  theta FP is measured from the "
          "axis of U_iso (`iso_angle`).\n\n"
          "| x | runs | U | U axis | N* | sd | N* FP | N* renewal | theta | theta FP | strain rate | "
          "sd | FP | renewal | elongation rate | q* |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n", md);
  else
    fputs("Source convention: [source] strength is the coefficient of eq:tension-dyn-source "
          "(tdv run's); the mean field runs with `convention = tension`, so the N_S of "
          "eq:n_dot_biased is twice x (docs/meanfield.md §3.6).  Mean field from each "
          "point's mean q(0), N(0), q0 the runs' mean q_reset: the ODE over the runs' own "
          "times measured the same way, its state at 40 tau, and the weak-source formula "
          "N* = N_S / (4 sigma^2 qbar* tau gamma*).\n\n"
          "| x | runs | N* | sd | N* ODE window | N* ODE 40 tau | N* weak source | theta | "
          "strain rate | sd | ODE fit | ODE 40 tau | elongation rate | q* |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n", md);
  for (int i = 0; i < np; i++) {
    const point_stat *q = &p[i];
    if (iso)
      fprintf(md, "| %g | %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f |\n",
              q->x, q->runs, q->U, q->mean[R_UANGLE], q->mean[R_NSTAR], q->sd[R_NSTAR], q->mf_N, q->mf_renewal_N,
              q->mean[R_THETA], q->mf_theta, q->mean[R_RATE], q->sd[R_RATE], q->mf_rate,
              q->mf_renewal_rate, q->mean[R_ELONG], q->mean[R_QSTAR]);
    else
      fprintf(md, "| %g | %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f |\n",
              q->x, q->runs, q->mean[R_NSTAR], q->sd[R_NSTAR], q->mf_N, q->mf_N_steady, q->mf_weak,
              q->mean[R_THETA], q->mean[R_RATE], q->sd[R_RATE], q->mf_rate, q->mf_rate_steady,
              q->mean[R_ELONG], q->mean[R_QSTAR]);
  }
  for (int i = 0; i < np; i++)
    if (p[i].no_model[0]) fprintf(md, "%sx = %g: no mean field: %s\n", i ? "" : "\n", p[i].x, p[i].no_model);
  fputs(iso ? "\nThe paper (fig:6 F, G): N* \"predicted quite precisely\", the strain rate "
              "underestimated by eq:U_dot; the flow perpendicular to the cell elongation.\n\n"
              "Files: isogonal.csv, isogonal.png.\n"
            : "\nThe paper (fig:tension-source B, C): N* and the strain rate in \"good "
              "agreement\" with the mean field across the source strengths.\n\n"
              "Files: source.csv, source.png.\n",
        md);
}

/* Both kinds: measure, group by point, model, write. */
static tdv_status steady_report(rp_sweep *rs, FILE *md, int iso, tdv_err *err) {
  const int npoints = tdv_sweep_points(rs->sw), xaxis = tdv_sweep_axis_of(rs->sw, rs->opts->x);
  point_stat *p = tdvi_calloc((size_t)npoints + 1, sizeof *p, "report points", err);
  double *v = tdvi_calloc((size_t)rs->nruns * R_COUNT + 1, sizeof *v, "report runs", err);
  double *buf = tdvi_calloc((size_t)rs->nruns + 1, sizeof *buf, "report runs", err);
  int np = 0;
  tdv_status st = p && v && buf ? TDV_OK : TDV_ENOMEM;
  for (int pt = 0; st == TDV_OK && pt < npoints; pt++) {
    const rp_run *first = NULL;
    int nr = 0, cycles = 0;
    for (int i = 0; st == TDV_OK && i < rs->nruns; i++) {
      rp_run *r = &rs->runs[i];
      if (r->info.point != pt || !r->series) continue;
      st = measure_run(rs, r, xaxis, v + (size_t)nr * R_COUNT, err);
      if (st == TDV_OK && r->series) {
        if (!first) first = r;
        nr++;
      }
    }
    if (st != TDV_OK || nr == 0) continue;
    point_stat *q = &p[np++];
    q->point = pt;
    q->runs = nr;
    for (int k = 0; k < R_COUNT; k++) {
      for (int r = 0; r < nr; r++) buf[r] = v[(size_t)r * R_COUNT + k];
      if (k == R_THETA || k == R_UANGLE) axis_mean_spread(buf, nr, &q->mean[k], &q->sd[k]);
      else rp_mean_sd(buf, nr, &q->mean[k], &q->sd[k]);
    }
    q->x = q->mean[R_X];
    q->q0 = 0;
    for (int r = 0; r < nr; r++)
      if (v[(size_t)r * R_COUNT + R_CYC] > 0) q->q0 += v[(size_t)r * R_COUNT + R_QRESET], cycles++;
    if (cycles) q->q0 /= cycles;
    else {
      tdv_meanfield_scene d;
      tdv_meanfield_scene_default(&d);
      q->q0 = d.q0;
    }
    st = iso ? isogonal_model(rs, q, err) : source_model(rs, first, q, err);
  }
  if (st == TDV_OK && np < 2)
    st = TDV_FAIL(err, TDV_EDEGEN, "report %s: %d point(s) with a finished run; a curve needs 2",
                  rs->sweep_path, np);
  if (st == TDV_OK) st = write_csv(rs, iso ? "isogonal.csv" : "source.csv", p, np, iso, err);
  if (st == TDV_OK) st = plot(rs, p, np, iso, err);
  if (st == TDV_OK) headline(rs, md, p, np, iso);
  free(p);
  free(v);
  free(buf);
  return st;
}

tdv_status rp_source(rp_sweep *rs, FILE *md, tdv_err *err) { return steady_report(rs, md, 0, err); }

tdv_status rp_isogonal(rp_sweep *rs, FILE *md, tdv_err *err) { return steady_report(rs, md, 1, err); }
