/*
 * report_internal.h -- what the kinds of `tdv report` share (report.c):
 * the sweep read back from its folder, one record a run, the series
 * columns by name, windows, fits and statistics, and the output files.
 * Internal to src/report.
 */
#ifndef TDV_REPORT_INTERNAL_H
#define TDV_REPORT_INTERNAL_H

#include <stdio.h>

#include "tdv/tdv_file.h"
#include "tdv/tdv_sweep.h"
#include "tdv/tdv_table.h"

/* One run of the sweep; series NULL when it is left out (why says why). */
typedef struct rp_run {
  tdv_sweep_run info; /* names, point, replicate, seed, axis values */
  tdv_table *series;
  char why[256];
} rp_run;

/* The sweep read back from its folder. */
typedef struct rp_sweep {
  const char *dir, *out;
  char sweep_path[TDV_FILE_PATH_MAX];
  tdv_sweep *sw;
  const tdv_sweep_report *opts;
  int nruns, used;
  rp_run *runs;
} rp_sweep;

/* Load DIR/sweep.ini, DIR/summary.csv and the series of every finished
   run; a run not finished or unreadable is left out (not an error). */
tdv_status rp_load(rp_sweep *rs, const char *dir, const char *out, tdv_err *err);
void rp_free(rp_sweep *rs);

/* Leave run r out from now on, saying why (printf-style). */
void rp_leave_out(rp_run *r, const char *fmt, ...);

/* The column name of run r's series into a new array (*v, rows *n):
   TDV_EPARSE (no such column, a bad number), TDV_ENOMEM. */
tdv_status rp_column(const rp_run *r, const char *name, double **v, int *n, tdv_err *err);

/* The mean of v over the rows with lo <= t <= hi (1e-9 tau slack for
   times written in %.17g); the row count, 0 when none (mean NAN). */
int rp_window_mean(const double *t, const double *v, int n, double lo, double hi, double *mean);

/* Least-squares slope of v against t over lo <= t <= hi (NAN with fewer
   than 2 rows). */
double rp_window_slope(const double *t, const double *v, int n, double lo, double hi);

/* Pearson correlation, least-squares line y = a + b x, the slope through
   the origin of y on x, over n pairs (NAN where undefined). */
typedef struct rp_fit {
  int n;
  double r, slope, intercept, slope0;
} rp_fit;
rp_fit rp_fit_xy(const double *x, const double *y, int n);

/* Mean and sample standard deviation of v[n] (sd 0 for n = 1; NAN for 0). */
void rp_mean_sd(const double *v, int n, double *mean, double *sd);

/* The axis value of a run as a number: TDV_EPARSE when it is not one. */
tdv_status rp_axis_number(const rp_sweep *rs, const rp_run *r, int axis, double *v,
                          tdv_err *err);

/* out/name opened for writing as an atomic file. */
tdv_status rp_open(const rp_sweep *rs, const char *name, tdv_file_atomic *af, tdv_err *err);

/* The path out/name into buf[TDV_FILE_PATH_MAX]. */
void rp_path(const rp_sweep *rs, const char *name, char *buf);

/* The first lines of report.md: the title, the sweep, the revision, the
   runs used and those left out (each named, at most 40). */
void rp_md_head(const rp_sweep *rs, FILE *md, const char *title);

/* The kinds: their CSV and PNG files and their part of report.md
   (report_strain.c, report_traces.c, report_source.c for both steady kinds). */
tdv_status rp_total_strain(rp_sweep *rs, FILE *md, tdv_err *err);
tdv_status rp_traces(rp_sweep *rs, FILE *md, tdv_err *err);
tdv_status rp_source(rp_sweep *rs, FILE *md, tdv_err *err);
tdv_status rp_isogonal(rp_sweep *rs, FILE *md, tdv_err *err);

#endif /* TDV_REPORT_INTERNAL_H */
