/*
 * report_strain.c -- [report] kind = total_strain (fig:3): each run's
 * total aspect-ratio change against eq:total-CE from its own N(0), on the
 * phase diagram (q(0), N(0)) and as a scatter with the identity line; the
 * correlation, slopes and mean ratio; the dependence on q(0) at fixed N(0).
 *
 * Measured aspect ratio (the `aspect_ratio` column, the eigenvalue ratio
 * eq:total-CE predicts): the mean over the window [report] window_start
 * .. window_end (the reference's frames 45-49, docs/free_patch.md), and
 * beside it the peak, the last row and the reference's own measure, the
 * square of the mean `elongation` over the window.  Statistics are over
 * points (each the mean of its finished replicates, as the reference's
 * heat map), with the runs in their own table.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_multifit.h>

#include "internal.h"
#include "report_internal.h"
#include "tdv/tdv_meanfield.h"
#include "tdv/tdv_plot.h"

/* What is measured of a run, and predicted. */
enum { M_WINDOW, M_PEAK, M_FINAL, M_ELONG2, M_COUNT };
enum { V_Q0 = M_COUNT, V_N0, V_FIT, V_EXACT, V_COUNT };
static const char *const kNames[V_COUNT] = {"a_window", "a_peak", "a_final", "elongation2_window",
                                            "q_init", "N_init", "a_pred_fit", "a_pred_exact"};
static const char *const kMeasure[M_COUNT] = {
    "window mean", "peak", "last row", "elongation^2, window mean"};

static tdv_status predicted(int kite, double N0, double *a, tdv_err *err) {
  tdv_meanfield_scene mf;
  tdv_meanfield_scene_default(&mf);
  mf.kite_factor = kite;
  return tdv_meanfield_total_aspect(&mf, N0, a, err);
}

/* The values of run r into v[V_COUNT]; a run without a row in the window
   is left out (returns TDV_OK, r->series NULL). */
static tdv_status measure_run(const rp_sweep *rs, rp_run *r, double *v, tdv_err *err) {
  const char *cols[4] = {"t", "q", "N", "aspect_ratio"};
  double *c[5] = {0};
  int n = 0;
  tdv_status st = TDV_OK;
  for (int k = 0; k < 4 && st == TDV_OK; k++) st = rp_column(r, cols[k], &c[k], &n, err);
  if (st == TDV_OK) st = rp_column(r, "elongation", &c[4], &n, err);
  if (st == TDV_EPARSE) {
    rp_leave_out(r, "%s", err ? err->msg : "a column is missing");
    st = TDV_OK;
  } else if (st == TDV_OK) {
    double e;
    const int k = rp_window_mean(c[0], c[3], n, rs->opts->window_start, rs->opts->window_end,
                                 &v[M_WINDOW]);
    rp_window_mean(c[0], c[4], n, rs->opts->window_start, rs->opts->window_end, &e);
    if (k == 0) {
      rp_leave_out(r, "no row in the window %g-%g tau (ends at %g)", rs->opts->window_start,
                   rs->opts->window_end, c[0][n - 1]);
    } else {
      v[M_ELONG2] = e * e;
      v[M_PEAK] = -INFINITY;
      for (int i = 0; i < n; i++) v[M_PEAK] = fmax(v[M_PEAK], c[3][i]);
      v[M_FINAL] = c[3][n - 1];
      v[V_Q0] = c[1][0];
      v[V_N0] = c[2][0];
      st = predicted(TDV_MF_KITE_FIT, v[V_N0], &v[V_FIT], err);
      if (st == TDV_OK) st = predicted(TDV_MF_KITE_EXACT, v[V_N0], &v[V_EXACT], err);
    }
  }
  for (int k = 0; k < 5; k++) free(c[k]);
  return st;
}

/* ln a = c0 + cN N0 + cq q0 over the points: coefficients and standard
   errors (NAN when fewer than 4 points or a singular design).
   TDV_ENOMEM when GSL's objects cannot be allocated. */
static tdv_status q_dependence(const double *pt, int np, double coef[3], double se[3],
                               tdv_err *err) {
  gsl_matrix *X = NULL, *cov = NULL;
  gsl_vector *y = NULL, *c = NULL;
  gsl_multifit_linear_workspace *w = NULL;
  double chisq;
  tdv_status st = TDV_OK;
  for (int k = 0; k < 3; k++) coef[k] = se[k] = NAN;
  if (np < 4) return TDV_OK;
  if (!tdvi_alloc_fault()) {
    X = gsl_matrix_alloc((size_t)np, 3);
    cov = gsl_matrix_alloc(3, 3);
    y = gsl_vector_alloc((size_t)np);
    c = gsl_vector_alloc(3);
    w = gsl_multifit_linear_alloc((size_t)np, 3);
  }
  if (!(X && cov && y && c && w)) {
    st = TDV_FAIL(err, TDV_ENOMEM, "report: out of memory for the q-dependence fit");
  } else {
    for (int i = 0; i < np; i++) {
      const double *v = pt + (size_t)i * V_COUNT;
      gsl_matrix_set(X, (size_t)i, 0, 1.0);
      gsl_matrix_set(X, (size_t)i, 1, v[V_N0]);
      gsl_matrix_set(X, (size_t)i, 2, v[V_Q0]);
      gsl_vector_set(y, (size_t)i, log(v[M_WINDOW]));
    }
    if (!gsl_multifit_linear(X, y, c, cov, &chisq, w))
      for (int k = 0; k < 3; k++) {
        coef[k] = gsl_vector_get(c, (size_t)k);
        se[k] = sqrt(gsl_matrix_get(cov, (size_t)k, (size_t)k));
      }
  }
  gsl_matrix_free(X);
  gsl_matrix_free(cov);
  gsl_vector_free(y);
  gsl_vector_free(c);
  gsl_multifit_linear_free(w);
  return st;
}

static tdv_status write_table(const rp_sweep *rs, const char *name, const double *v, int n,
                              const int *point, const int *replicate, tdv_err *err) {
  tdv_file_atomic af;
  tdv_status st = rp_open(rs, name, &af, err);
  if (st != TDV_OK) return st;
  fputs(replicate ? "run,point" : "point", af.fp);
  for (int a = 0; a < tdv_sweep_axes(rs->sw); a++) fprintf(af.fp, ",%s", tdv_sweep_axis_key(rs->sw, a));
  for (int k = 0; k < V_COUNT; k++) fprintf(af.fp, ",%s", kNames[k]);
  fputc('\n', af.fp);
  for (int i = 0; i < n; i++) {
    const rp_run *first = NULL;
    for (int j = 0; j < rs->nruns && !first; j++)
      if (rs->runs[j].info.point == point[i] &&
          (!replicate || rs->runs[j].info.replicate == replicate[i]))
        first = &rs->runs[j];
    if (replicate) fprintf(af.fp, "%s,%s", first->info.name, first->info.point_name);
    else fprintf(af.fp, "%s", first->info.point_name);
    for (int a = 0; a < tdv_sweep_axes(rs->sw); a++) fprintf(af.fp, ",%s", first->info.values[a]);
    for (int k = 0; k < V_COUNT; k++) fprintf(af.fp, ",%.17g", v[(size_t)i * V_COUNT + k]);
    fputc('\n', af.fp);
  }
  return tdv_file_atomic_commit(&af, err);
}

/* The coordinate grid of the phase diagram: a line through the points of
   each value of axis `along` held fixed, in point order. */
static tdv_status grid_lines(const rp_sweep *rs, tdv_plot *pl, const double *pt, const int *point,
                             int np, int axis, tdv_plot_kind kind, tdv_err *err) {
  double *x = tdvi_calloc((size_t)np + 1, sizeof *x, "report grid", err);
  double *y = tdvi_calloc((size_t)np + 1, sizeof *y, "report grid", err);
  tdv_status st = x && y ? TDV_OK : TDV_ENOMEM;
  char *done = tdvi_calloc((size_t)np + 1, 1, "report grid", err);
  if (!done) st = TDV_ENOMEM;
  for (int i = 0; st == TDV_OK && i < np; i++) {
    const char *val = NULL;
    int k = 0;
    if (done[i]) continue;
    for (int j = 0; j < rs->nruns; j++)
      if (rs->runs[j].info.point == point[i]) val = rs->runs[j].info.values[axis];
    for (int m = i; m < np; m++) {
      const char *other = NULL;
      for (int j = 0; j < rs->nruns && !other; j++)
        if (rs->runs[j].info.point == point[m]) other = rs->runs[j].info.values[axis];
      if (other && val && !strcmp(other, val)) {
        done[m] = 1;
        x[k] = pt[(size_t)m * V_COUNT + V_Q0];
        y[k++] = pt[(size_t)m * V_COUNT + V_N0];
      }
    }
    if (k >= 2) st = tdv_plot_add(pl, 0, kind, 7, NULL, x, y, NULL, k, err);
  }
  free(x);
  free(y);
  free(done);
  return st;
}

static tdv_status plots(const rp_sweep *rs, const double *pt, const int *point, int np,
                        tdv_err *err) {
  char path[TDV_FILE_PATH_MAX];
  tdv_plot *pl = tdv_plot_alloc(1, 2, "total strain against eq:total-CE", err);
  double *col[V_COUNT], lo = INFINITY, hi = -INFINITY, clo = INFINITY, chi = -INFINITY, line[2];
  tdv_status st = pl ? TDV_OK : TDV_ENOMEM;
  for (int k = 0; k < V_COUNT; k++) col[k] = tdvi_calloc((size_t)np + 1, sizeof **col, "plot", err);
  for (int k = 0; k < V_COUNT; k++)
    if (!col[k]) st = TDV_ENOMEM;
  for (int i = 0; st == TDV_OK && i < np; i++)
    for (int k = 0; k < V_COUNT; k++) col[k][i] = pt[(size_t)i * V_COUNT + k];
  for (int i = 0; st == TDV_OK && i < np; i++) {
    lo = fmin(lo, fmin(col[M_WINDOW][i], fmin(col[V_FIT][i], col[V_EXACT][i])));
    hi = fmax(hi, fmax(col[M_WINDOW][i], fmax(col[V_FIT][i], col[V_EXACT][i])));
    clo = fmin(clo, col[M_WINDOW][i]);
    chi = fmax(chi, col[M_WINDOW][i]);
  }
  if (st == TDV_OK) st = tdv_plot_labels(pl, 0, "q(0)", "N(0)", "phase diagram: a, window mean", err);
  if (st == TDV_OK && tdv_sweep_axes(rs->sw) >= 2)
    st = grid_lines(rs, pl, pt, point, np, 0, TDV_PLOT_LINE, err);
  if (st == TDV_OK && tdv_sweep_axes(rs->sw) >= 2)
    st = grid_lines(rs, pl, pt, point, np, 1, TDV_PLOT_DASHED, err);
  if (st == TDV_OK)
    st = tdv_plot_colour_scale(pl, 0, clo < chi ? clo : clo - 1, clo < chi ? chi : clo + 1, "a", err);
  if (st == TDV_OK)
    st = tdv_plot_add(pl, 0, TDV_PLOT_VALUES, 0, NULL, col[V_Q0], col[V_N0], col[M_WINDOW], np, err);
  if (st == TDV_OK)
    st = tdv_plot_labels(pl, 1, "predicted a, eq:total-CE", "measured a", "measured against predicted", err);
  line[0] = lo, line[1] = hi;
  if (st == TDV_OK) st = tdv_plot_add(pl, 1, TDV_PLOT_LINE, 7, "identity", line, line, NULL, 2, err);
  if (st == TDV_OK)
    st = tdv_plot_add(pl, 1, TDV_PLOT_POINTS, 0, "window, h fit", col[V_FIT], col[M_WINDOW], NULL, np, err);
  if (st == TDV_OK)
    st = tdv_plot_add(pl, 1, TDV_PLOT_POINTS, 1, "window, h exact", col[V_EXACT], col[M_WINDOW], NULL, np, err);
  if (st == TDV_OK)
    st = tdv_plot_add(pl, 1, TDV_PLOT_POINTS, 2, "peak, h fit", col[V_FIT], col[M_PEAK], NULL, np, err);
  if (st == TDV_OK)
    st = tdv_plot_add(pl, 1, TDV_PLOT_POINTS, 3, "elongation^2, h fit", col[V_FIT], col[M_ELONG2], NULL, np, err);
  rp_path(rs, "total_strain.png", path);
  if (st == TDV_OK) st = tdv_plot_write_png(pl, path, err);
  for (int k = 0; k < V_COUNT; k++) free(col[k]);
  tdv_plot_free(pl);
  return st;
}

/* The statistics of every measure against both predictions: the stats
   table and report.md's headline. */
static tdv_status statistics(const rp_sweep *rs, FILE *md, const double *pt, int np,
                             tdv_err *err) {
  tdv_file_atomic af;
  double *x = tdvi_calloc((size_t)np + 1, sizeof *x, "report stats", err);
  double *y = tdvi_calloc((size_t)np + 1, sizeof *y, "report stats", err);
  double *lx = tdvi_calloc((size_t)np + 1, sizeof *lx, "report stats", err);
  double *ly = tdvi_calloc((size_t)np + 1, sizeof *ly, "report stats", err);
  tdv_status st = x && y && lx && ly ? rp_open(rs, "total_strain_stats.csv", &af, err) : TDV_ENOMEM;
  if (st == TDV_OK) {
    fputs("measure,prediction,points,pearson_r,slope,intercept,log_slope0,mean_ratio\n", af.fp);
    fprintf(md, "Measured aspect ratio against eq:total-CE from each point's N(0) (mean-field "
                "defaults: sigma_phi = pi/5, the fitted or exact kite factor h), over %d points "
                "(each the mean of its replicates).  Window: rows at %g <= t <= %g tau.\n\n",
            np, rs->opts->window_start, rs->opts->window_end);
    fputs("| measure | h | Pearson r | OLS slope | intercept | ln a / ln a_pred | mean a / a_pred |\n"
          "|---|---|---|---|---|---|---|\n", md);
    for (int m = 0; m < M_COUNT; m++)
      for (int p = V_FIT; p <= V_EXACT; p++) {
        rp_fit f, lf;
        double ratio = 0;
        for (int i = 0; i < np; i++) {
          x[i] = pt[(size_t)i * V_COUNT + p];
          y[i] = pt[(size_t)i * V_COUNT + m];
          lx[i] = log(x[i]);
          ly[i] = log(y[i]);
          ratio += y[i] / x[i] / np;
        }
        f = rp_fit_xy(x, y, np);
        lf = rp_fit_xy(lx, ly, np);
        fprintf(af.fp, "%s,%s,%d,%.17g,%.17g,%.17g,%.17g,%.17g\n", kNames[m],
                p == V_FIT ? "fit" : "exact", np, f.r, f.slope, f.intercept, lf.slope0, ratio);
        fprintf(md, "| %s | %s | %.3f | %.3f | %.3f | %.3f | %.3f |\n", kMeasure[m],
                p == V_FIT ? "fit" : "exact", f.r, f.slope, f.intercept, lf.slope0, ratio);
      }
    st = tdv_file_atomic_commit(&af, err);
  }
  free(x);
  free(y);
  free(lx);
  free(ly);
  return st;
}

/* Where the measurement and eq:total-CE part: the points in bins of N(0)
   of width 0.2 (bin floor(5 N(0)), a value on an edge to the upper bin
   within 1e-12), each with its mean measured and predicted (fit) aspect
   ratio and the ratio of their mean log-strains. */
static void by_order(FILE *md, const double *pt, int np) {
  fputs("By initial order (window mean against the fitted h):\n\n"
        "| N(0) | points | a measured | a predicted | ln a / ln a_pred |\n"
        "|---|---|---|---|---|\n", md);
  for (int b = 0; b < 5; b++) {
    double am = 0, ap = 0, lm = 0, lp = 0;
    int k = 0;
    for (int i = 0; i < np; i++) {
      const double *v = pt + (size_t)i * V_COUNT;
      const int bin = (int)floor(5 * v[V_N0] + 1e-12);
      if ((bin < 4 ? bin : 4) != b) continue;
      am += v[M_WINDOW], ap += v[V_FIT], lm += log(v[M_WINDOW]), lp += log(v[V_FIT]), k++;
    }
    if (k) fprintf(md, "| %.1f-%.1f | %d | %.3f | %.3f | %.3f |\n", 0.2 * b, 0.2 * (b + 1), k,
                   am / k, ap / k, lm / lp);
  }
  fputc('\n', md);
}

tdv_status rp_total_strain(rp_sweep *rs, FILE *md, tdv_err *err) {
  const int npoints = tdv_sweep_points(rs->sw);
  double *v = tdvi_calloc((size_t)rs->nruns * V_COUNT + 1, sizeof *v, "report runs", err);
  double *pt = tdvi_calloc((size_t)npoints * V_COUNT + 1, sizeof *pt, "report points", err);
  int *rpoint = tdvi_calloc((size_t)rs->nruns + 1, sizeof *rpoint, "report runs", err);
  int *rrep = tdvi_calloc((size_t)rs->nruns + 1, sizeof *rrep, "report runs", err);
  int *ppoint = tdvi_calloc((size_t)npoints + 1, sizeof *ppoint, "report points", err);
  int nr = 0, np = 0;
  tdv_status st = v && pt && rpoint && rrep && ppoint ? TDV_OK : TDV_ENOMEM;
  for (int i = 0; st == TDV_OK && i < rs->nruns; i++) {
    rp_run *r = &rs->runs[i];
    if (!r->series) continue;
    st = measure_run(rs, r, v + (size_t)nr * V_COUNT, err);
    if (st == TDV_OK && r->series) {
      rpoint[nr] = r->info.point;
      rrep[nr++] = r->info.replicate;
    }
  }
  /* Points: the mean of their runs (runs are in point order). */
  for (int i = 0; st == TDV_OK && i < nr;) {
    int j = i;
    while (j < nr && rpoint[j] == rpoint[i]) j++;
    for (int k = 0; k < V_COUNT; k++) {
      double s = 0;
      for (int m = i; m < j; m++) s += v[(size_t)m * V_COUNT + k];
      pt[(size_t)np * V_COUNT + k] = s / (j - i);
    }
    ppoint[np++] = rpoint[i];
    i = j;
  }
  if (st == TDV_OK && np < 2)
    st = TDV_FAIL(err, TDV_EDEGEN, "report %s: %d point(s) with a finished run; a correlation "
                  "needs 2", rs->sweep_path, np);
  if (st == TDV_OK) st = write_table(rs, "total_strain_runs.csv", v, nr, rpoint, rrep, err);
  if (st == TDV_OK) st = write_table(rs, "total_strain_points.csv", pt, np, ppoint, NULL, err);
  if (st == TDV_OK) st = statistics(rs, md, pt, np, err);
  double coef[3], se[3];
  if (st == TDV_OK) st = q_dependence(pt, np, coef, se, err);
  if (st == TDV_OK) {
    double qlo = INFINITY, qhi = -INFINITY, Nlo = INFINITY, Nhi = -INFINITY;
    for (int i = 0; i < np; i++) {
      qlo = fmin(qlo, pt[(size_t)i * V_COUNT + V_Q0]), qhi = fmax(qhi, pt[(size_t)i * V_COUNT + V_Q0]);
      Nlo = fmin(Nlo, pt[(size_t)i * V_COUNT + V_N0]), Nhi = fmax(Nhi, pt[(size_t)i * V_COUNT + V_N0]);
    }
    fprintf(md, "\nThe paper: \"Eq. (total-CE) has a 90%% correlation with the values found in "
                "the full simulations\" (fig:3B); the goal set for tdv is r >= 0.95.\n\n");
    fprintf(md, "Dependence on q(0) at fixed N(0) (the paper: \"very little\"): least squares "
                "ln a_window = c0 + cN N(0) + cq q(0) over the points gives cN = %.3f +- %.3f, "
                "cq = %.3f +- %.3f; over the sweep's ranges (q(0) %.3f-%.3f, N(0) %.3f-%.3f) "
                "q(0) moves ln a by %.3f, N(0) by %.3f.\n\n",
            coef[1], se[1], coef[2], se[2], qlo, qhi, Nlo, Nhi, coef[2] * (qhi - qlo),
            coef[1] * (Nhi - Nlo));
    by_order(md, pt, np);
    fputs("Files: total_strain_runs.csv (every run), total_strain_points.csv (the means), "
          "total_strain_stats.csv (the table above), total_strain.png (phase diagram and "
          "scatter).\n", md);
    st = plots(rs, pt, ppoint, np, err);
  }
  free(v);
  free(pt);
  free(rpoint);
  free(rrep);
  free(ppoint);
  return st;
}
