/*
 * sweep_summary.c -- summary.csv of a sweep (tdv_sweep.h): one row per
 * run with its status, its axis values and what its series.csv says about
 * the patch's shape change, next to the mean-field prediction
 * eq:total-CE from the run's own N(0).  PAPER: fig:3, eq:total-CE.
 */
#include <math.h>
#include <stdlib.h>
#include <errno.h>
#include <string.h>

#include "internal.h"
#include "tdv/tdv_meanfield.h"
#include "tdv/tdv_sweep.h"
#include "tdv/tdv_table.h"

/* The series.csv columns the summary reads, by name. */
enum { C_STEP, C_T, C_CELLS, C_Q, C_N, C_ASPECT, C_ELONGATION, C_T1, C_COUNT };
static const char *const kColumns[C_COUNT] = {"step", "t", "cells", "q", "N",
                                             "aspect_ratio", "elongation", "t1_total"};

/* The rows of the file as an array of C_COUNT values each (row-major). */
static tdv_status read_series(const char *path, double **rows, size_t *n, tdv_err *err) {
  tdv_table *t = tdv_table_load(path, err);
  double *col = NULL;
  tdv_status st = t ? TDV_OK : err ? err->code : TDV_EIO;
  *rows = NULL;
  *n = t ? (size_t)tdv_table_rows(t) : 0;
  if (st == TDV_OK && *n == 0) st = TDV_FAIL(err, TDV_EPARSE, "sweep %s: no rows", path);
  if (st == TDV_OK) {
    *rows = tdvi_calloc(*n * C_COUNT, sizeof **rows, "sweep series rows", err);
    col = tdvi_calloc(*n, sizeof *col, "sweep series column", err);
    if (!*rows || !col) st = TDV_ENOMEM;
  }
  for (int c = 0; st == TDV_OK && c < C_COUNT; c++) {
    st = tdv_table_column(t, kColumns[c], col, err);
    for (size_t i = 0; st == TDV_OK && i < *n; i++) (*rows)[i * C_COUNT + (size_t)c] = col[i];
  }
  free(col);
  tdv_table_free(t);
  return st;
}

/* eq:total-CE with the mean-field defaults and the kite factor kite. */
static tdv_status predicted(int kite, double N0, double *a, tdv_err *err) {
  tdv_meanfield_scene mf;
  tdv_meanfield_scene_default(&mf);
  mf.kite_factor = kite;
  return tdv_meanfield_total_aspect(&mf, N0, a, err);
}

tdv_status tdv_sweep_series_stats(const char *path, double late, tdv_sweep_stats *st,
                                  tdv_err *err) {
  double *rows = NULL, t_from, sum_a = 0, sum_e = 0;
  size_t n = 0, nlate = 0;
  tdv_status s;
  if (!(late > 0 && late <= 1))
    return TDV_FAIL(err, TDV_EINVAL, "sweep: late window %g not in (0, 1]", late);
  if ((s = read_series(path, &rows, &n, err)) != TDV_OK) {
    free(rows);
    return s;
  }
  {
    const double *first = rows, *last = rows + (n - 1) * C_COUNT;
    memset(st, 0, sizeof *st);
    st->cells = first[C_CELLS];
    st->q_init = first[C_Q];
    st->N_init = first[C_N];
    st->aspect_ratio_final = last[C_ASPECT];
    st->elongation_final = last[C_ELONGATION];
    st->t1_total = last[C_T1];
    st->aspect_ratio_peak = -INFINITY;
    st->elongation_peak = -INFINITY;
    /* The late window: rows at t >= (1 - late) t_end, in row order. */
    t_from = (1 - late) * last[C_T];
    for (size_t i = 0; i < n; i++) {
      const double *r = rows + i * C_COUNT;
      st->aspect_ratio_peak = fmax(st->aspect_ratio_peak, r[C_ASPECT]);
      st->elongation_peak = fmax(st->elongation_peak, r[C_ELONGATION]);
      if (r[C_T] >= t_from) {
        sum_a += r[C_ASPECT];
        sum_e += r[C_ELONGATION];
        nlate++;
      }
    }
    st->aspect_ratio_late = sum_a / (double)nlate; /* the last row is always in */
    st->elongation_late = sum_e / (double)nlate;
  }
  free(rows);
  s = predicted(TDV_MF_KITE_FIT, st->N_init, &st->a_pred_fit, err);
  if (s == TDV_OK) s = predicted(TDV_MF_KITE_EXACT, st->N_init, &st->a_pred_exact, err);
  return s;
}

static const char *const kStats[] = {
    "cells", "q_init", "N_init", "aspect_ratio_final", "aspect_ratio_peak",
    "aspect_ratio_late", "elongation_final", "elongation_peak", "elongation_late",
    "t1_total", "a_pred_fit", "a_pred_exact"};
#define NSTATS (sizeof kStats / sizeof kStats[0])

tdv_status tdv_sweep_summary_header(FILE *out, const tdv_sweep *sw, tdv_err *err) {
  int ok = fputs("point,replicate,seed,status,message", out) >= 0;
  for (int a = 0; a < tdv_sweep_axes(sw); a++)
    ok &= fprintf(out, ",%s", tdv_sweep_axis_key(sw, a)) > 0;
  for (size_t i = 0; i < NSTATS; i++) ok &= fprintf(out, ",%s", kStats[i]) > 0;
  ok &= fputc('\n', out) != EOF;
  return ok ? TDV_OK : TDV_FAIL(err, TDV_EIO, "sweep: cannot write summary.csv: %s", strerror(errno));
}

/* text as one CSV field, quoted, inner quotes doubled (RFC 4180). */
static int put_quoted(FILE *out, const char *text) {
  int ok = fputc('"', out) != EOF;
  for (const char *p = text; *p && ok; p++) {
    if (*p == '\n' || *p == '\r') continue;
    if (*p == '"') ok = fputc('"', out) != EOF;
    ok = ok && fputc(*p, out) != EOF;
  }
  return ok && fputc('"', out) != EOF;
}

tdv_status tdv_sweep_summary_row(FILE *out, const tdv_sweep *sw, const tdv_sweep_run *run,
                                 int status, const char *message, const tdv_sweep_stats *st,
                                 tdv_err *err) {
  const double v[NSTATS] = {
      st ? st->cells : 0, st ? st->q_init : 0, st ? st->N_init : 0,
      st ? st->aspect_ratio_final : 0, st ? st->aspect_ratio_peak : 0,
      st ? st->aspect_ratio_late : 0, st ? st->elongation_final : 0,
      st ? st->elongation_peak : 0, st ? st->elongation_late : 0, st ? st->t1_total : 0,
      st ? st->a_pred_fit : 0, st ? st->a_pred_exact : 0};
  int ok = fprintf(out, "%s,%d,%d,%d,", run->point_name, run->replicate, run->seed, status) > 0;
  ok = ok && put_quoted(out, message ? message : "");
  for (int a = 0; a < tdv_sweep_axes(sw) && ok; a++) ok = fprintf(out, ",%s", run->values[a]) > 0;
  for (size_t i = 0; i < NSTATS && ok; i++)
    ok = st ? fprintf(out, ",%.17g", v[i]) > 0 : fputc(',', out) != EOF;
  ok = ok && fputc('\n', out) != EOF;
  return ok ? TDV_OK : TDV_FAIL(err, TDV_EIO, "sweep: cannot write summary.csv: %s", strerror(errno));
}
