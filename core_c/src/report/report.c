/*
 * report.c -- `tdv report` (tdv_report.h): the sweep read back from its
 * folder, what every kind shares (columns, windows, fits), report.md's
 * head, and the dispatch to the kind of [report].
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_fit.h>
#include <gsl/gsl_statistics_double.h>

#include "internal.h"
#include "report_internal.h"
#include "tdv/tdv_report.h"
#include "tdv/tdv_version.h"

/* Output times are written in %.17g from k dt sums: a window end given in
   decimal may miss the row on it by a few ulps. */
#define WINDOW_SLACK 1e-9

/* Runs named in report.md as left out, at most. */
#define LISTED_MAX 40

void rp_leave_out(rp_run *r, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(r->why, sizeof r->why, fmt, ap);
  va_end(ap);
  tdv_table_free(r->series);
  r->series = NULL;
}

void rp_path(const rp_sweep *rs, const char *name, char *buf) {
  snprintf(buf, TDV_FILE_PATH_MAX, "%s/%s", rs->out, name);
}

tdv_status rp_open(const rp_sweep *rs, const char *name, tdv_file_atomic *af, tdv_err *err) {
  char path[TDV_FILE_PATH_MAX];
  rp_path(rs, name, path);
  return tdv_file_atomic_open(af, path, err);
}

/* The exit status of run name in summary.csv (-1 when it has no row or an
   empty status). */
static int status_of(const tdv_table *summary, const char *name) {
  const int cp = tdv_table_col(summary, "point"), cr = tdv_table_col(summary, "replicate");
  const int cs = tdv_table_col(summary, "status");
  for (tdv_idx i = 0; i < tdv_table_rows(summary); i++) {
    char run[64];
    snprintf(run, sizeof run, "%s_r%s", tdv_table_text(summary, i, cp),
             tdv_table_text(summary, i, cr));
    if (!strcmp(run, name)) {
      double v;
      return tdv_table_num(summary, i, cs, &v, NULL) == TDV_OK ? (int)v : -1;
    }
  }
  return -1;
}

tdv_status rp_load(rp_sweep *rs, const char *dir, const char *out, tdv_err *err) {
  char path[TDV_FILE_PATH_MAX + 64];
  tdv_table *summary;
  memset(rs, 0, sizeof *rs);
  rs->dir = dir;
  rs->out = out;
  snprintf(rs->sweep_path, sizeof rs->sweep_path, "%s/sweep.ini", dir);
  if (!(rs->sw = tdv_sweep_load(rs->sweep_path, err))) return err ? err->code : TDV_EPARSE;
  rs->opts = tdv_sweep_report_opts(rs->sw);
  if (!rs->opts->present)
    return TDV_FAIL(err, TDV_EPARSE, "report %s: no [report] section (kind = total_strain | "
                    "traces | source | isogonal)", rs->sweep_path);
  snprintf(path, sizeof path, "%s/summary.csv", dir);
  if (!(summary = tdv_table_load(path, err))) return err ? err->code : TDV_EIO;
  if (tdv_table_col(summary, "point") < 0 || tdv_table_col(summary, "replicate") < 0 ||
      tdv_table_col(summary, "status") < 0) {
    tdv_table_free(summary);
    return TDV_FAIL(err, TDV_EPARSE, "report %s: not a summary.csv of tdv sweep", path);
  }
  rs->nruns = tdv_sweep_runs(rs->sw);
  if (!(rs->runs = tdvi_calloc((size_t)rs->nruns, sizeof *rs->runs, "report runs", err))) {
    tdv_table_free(summary);
    return TDV_ENOMEM;
  }
  for (int i = 0; i < rs->nruns; i++) {
    rp_run *r = &rs->runs[i];
    tdv_err e = {0};
    int status;
    tdv_sweep_run_at(rs->sw, i, &r->info, NULL);
    status = status_of(summary, r->info.name);
    if (status != 0) {
      rp_leave_out(r, status < 0 ? "not run (no status in summary.csv)" : "exit status %d",
                   status);
      continue;
    }
    snprintf(path, sizeof path, "%s/runs/%s/series.csv", dir, r->info.name);
    if (!(r->series = tdv_table_load(path, &e))) {
      if (e.code == TDV_ENOMEM) {
        tdv_table_free(summary);
        return TDV_FAIL(err, TDV_ENOMEM, "report: %s", e.msg);
      }
      rp_leave_out(r, "%s", e.msg);
    } else if (tdv_table_rows(r->series) < 2) {
      rp_leave_out(r, "%s: fewer than 2 rows", path);
    }
  }
  tdv_table_free(summary);
  return TDV_OK;
}

void rp_free(rp_sweep *rs) {
  for (int i = 0; rs->runs && i < rs->nruns; i++) tdv_table_free(rs->runs[i].series);
  free(rs->runs);
  tdv_sweep_free(rs->sw);
  memset(rs, 0, sizeof *rs);
}

tdv_status rp_column(const rp_run *r, const char *name, double **v, int *n, tdv_err *err) {
  tdv_status st;
  *n = (int)tdv_table_rows(r->series);
  if (!(*v = tdvi_calloc((size_t)(*n > 0 ? *n : 1), sizeof **v, "report column", err)))
    return TDV_ENOMEM;
  st = tdv_table_column(r->series, name, *v, err);
  if (st != TDV_OK) {
    free(*v);
    *v = NULL;
  }
  return st;
}

int rp_window_mean(const double *t, const double *v, int n, double lo, double hi, double *mean) {
  double sum = 0;
  int k = 0;
  for (int i = 0; i < n; i++)
    if (t[i] >= lo - WINDOW_SLACK && t[i] <= hi + WINDOW_SLACK) sum += v[i], k++;
  *mean = k ? sum / k : NAN;
  return k;
}

double rp_window_slope(const double *t, const double *v, int n, double lo, double hi) {
  int first = -1, k = 0;
  double c0, c1, c00, c01, c11, ss;
  for (int i = 0; i < n; i++)
    if (t[i] >= lo - WINDOW_SLACK && t[i] <= hi + WINDOW_SLACK) {
      if (first < 0) first = i;
      k++;
    }
  /* The rows of a window are consecutive (times increase). */
  if (k < 2 || gsl_fit_linear(t + first, 1, v + first, 1, (size_t)k, &c0, &c1, &c00, &c01,
                              &c11, &ss))
    return NAN;
  return c1;
}

rp_fit rp_fit_xy(const double *x, const double *y, int n) {
  rp_fit f = {n, NAN, NAN, NAN, NAN};
  double c00, c01, c11, ss, sxy = 0, sxx = 0;
  if (n >= 2) {
    f.r = gsl_stats_correlation(x, 1, y, 1, (size_t)n);
    if (gsl_fit_linear(x, 1, y, 1, (size_t)n, &f.intercept, &f.slope, &c00, &c01, &c11, &ss)) {
      f.intercept = f.slope = NAN;
    }
  }
  for (int i = 0; i < n; i++) sxy += x[i] * y[i], sxx += x[i] * x[i];
  if (n >= 1 && sxx > 0) f.slope0 = sxy / sxx;
  if (!isfinite(f.r)) f.r = NAN;
  return f;
}

void rp_mean_sd(const double *v, int n, double *mean, double *sd) {
  *mean = n ? gsl_stats_mean(v, 1, (size_t)n) : NAN;
  *sd = n > 1 ? gsl_stats_sd_m(v, 1, (size_t)n, *mean) : n == 1 ? 0.0 : NAN;
}

tdv_status rp_axis_number(const rp_sweep *rs, const rp_run *r, int axis, double *v,
                          tdv_err *err) {
  const char *s = r->info.values[axis];
  char *end;
  *v = strtod(s, &end);
  if (end == s || *end || !isfinite(*v))
    return TDV_FAIL(err, TDV_EPARSE, "report %s: axis %s: '%s' is not a number", rs->sweep_path,
                    tdv_sweep_axis_key(rs->sw, axis), s);
  return TDV_OK;
}

void rp_md_head(const rp_sweep *rs, FILE *md, const char *title) {
  int listed = 0;
  fprintf(md, "# %s\n\n", title);
  fprintf(md, "Sweep `%s` (%d points x %d replicates), reported by tdv %s.\n\n", rs->sweep_path,
          tdv_sweep_points(rs->sw), tdv_sweep_replicates(rs->sw), tdv_revision());
  fprintf(md, "Runs used: %d of %d; left out: %d.\n", rs->used, rs->nruns, rs->nruns - rs->used);
  for (int i = 0; i < rs->nruns; i++) {
    const rp_run *r = &rs->runs[i];
    if (r->series) continue;
    if (listed++ < LISTED_MAX) fprintf(md, "%s `%s`: %s\n", listed == 1 ? "\n" : "", r->info.name,
                                       r->why);
  }
  if (listed > LISTED_MAX) fprintf(md, "(and %d more)\n", listed - LISTED_MAX);
  fputc('\n', md);
}

tdv_status tdv_report_write(const char *sweep_dir, const char *out_dir, tdv_report_counts *counts,
                            tdv_err *err) {
  static const char *const titles[] = {
      "Total strain against eq:total-CE (fig:3)", "Time traces against the mean field (fig:4)",
      "Nematic source: steady order and strain rate (fig:tension-source)",
      "Isogonal strain: steady order and strain rate (fig:6)"};
  rp_sweep rs;
  tdv_file_atomic af;
  char *body = NULL;
  size_t len = 0;
  FILE *md;
  tdv_status st;
  if (!sweep_dir || !out_dir) return TDV_FAIL(err, TDV_EINVAL, "report: NULL folder");
  st = rp_load(&rs, sweep_dir, out_dir, err);
  if (st == TDV_OK && !(md = open_memstream(&body, &len)))
    st = TDV_FAIL(err, TDV_ENOMEM, "report: no memory for report.md");
  if (st == TDV_OK) {
    /* The kind writes its body first (it may leave more runs out); the
       head, which counts them, goes on top. */
    switch (rs.opts->kind) {
    case TDV_REPORT_TOTAL_STRAIN: st = rp_total_strain(&rs, md, err); break;
    case TDV_REPORT_TRACES: st = rp_traces(&rs, md, err); break;
    case TDV_REPORT_SOURCE: st = rp_source(&rs, md, err); break;
    default: st = rp_isogonal(&rs, md, err); break;
    }
    fclose(md);
  }
  if (st == TDV_OK) st = rp_open(&rs, "report.md", &af, err);
  if (st == TDV_OK) {
    rs.used = 0;
    for (int i = 0; i < rs.nruns; i++) rs.used += rs.runs[i].series != NULL;
    rp_md_head(&rs, af.fp, titles[rs.opts->kind]);
    fputs(body, af.fp);
    st = tdv_file_atomic_commit(&af, err);
  }
  if (counts && rs.sw) {
    counts->runs = rs.nruns;
    counts->used = 0;
    for (int i = 0; i < rs.nruns; i++) counts->used += rs.runs[i].series != NULL;
    counts->left_out = rs.nruns - counts->used;
    counts->kind = rs.opts->kind;
  }
  free(body);
  rp_free(&rs);
  return st;
}
