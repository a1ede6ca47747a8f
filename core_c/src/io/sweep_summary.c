/*
 * sweep_summary.c -- summary.csv of a sweep (tdv_sweep.h): one row per
 * run with its status, its axis values and what its series.csv says about
 * the patch's shape change, next to the mean-field prediction
 * eq:total-CE from the run's own N(0).  PAPER: fig:3, eq:total-CE.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "tdv/tdv_meanfield.h"
#include "tdv/tdv_sweep.h"

/* The series.csv columns the summary reads, by name. */
enum { C_STEP, C_T, C_CELLS, C_Q, C_N, C_ASPECT, C_ELONGATION, C_T1, C_COUNT };
static const char *const kColumns[C_COUNT] = {"step", "t", "cells", "q", "N",
                                             "aspect_ratio", "elongation", "t1_total"};

/* A header line of series.csv has a few hundred characters, a row about as
   many: lines longer than this are not a series. */
#define LINE_MAX_CHARS 8192

/* Where each needed column is in the header line (its field index). */
static tdv_status find_columns(char *header, const char *path, int *at, tdv_err *err) {
  int field = 0;
  header[strcspn(header, "\r\n")] = '\0';
  for (int c = 0; c < C_COUNT; c++) at[c] = -1;
  for (char *tok = header; tok; field++) {
    char *comma = strchr(tok, ',');
    if (comma) *comma = '\0';
    for (int c = 0; c < C_COUNT; c++)
      if (!strcmp(tok, kColumns[c])) at[c] = field;
    tok = comma ? comma + 1 : NULL;
  }
  for (int c = 0; c < C_COUNT; c++)
    if (at[c] < 0)
      return TDV_FAIL(err, TDV_EPARSE, "sweep %s: no column '%s'", path, kColumns[c]);
  return TDV_OK;
}

/* The needed fields of one row into v[C_COUNT]. */
static tdv_status read_row(char *line, const int *at, const char *path, int lineno, double *v,
                           tdv_err *err) {
  int field = 0;
  char *p = line;
  for (int c = 0; c < C_COUNT; c++) v[c] = NAN;
  while (p) {
    char *comma = strchr(p, ','), *end;
    if (comma) *comma = '\0';
    for (int c = 0; c < C_COUNT; c++)
      if (at[c] == field) {
        errno = 0;
        v[c] = strtod(p, &end);
        if (end == p || (*end && *end != '\n') || !isfinite(v[c]))
          return TDV_FAIL(err, TDV_EPARSE, "sweep %s:%d: '%s' is not a number", path, lineno, p);
      }
    p = comma ? comma + 1 : NULL;
    field++;
  }
  for (int c = 0; c < C_COUNT; c++)
    if (isnan(v[c])) return TDV_FAIL(err, TDV_EPARSE, "sweep %s:%d: short row", path, lineno);
  return TDV_OK;
}

/* The rows of the file as a growing array of C_COUNT values each. */
static tdv_status read_series(const char *path, double **rows, size_t *n, tdv_err *err) {
  FILE *f = fopen(path, "r");
  char line[LINE_MAX_CHARS];
  int at[C_COUNT], lineno = 1;
  size_t cap = 0;
  tdv_status st;
  *rows = NULL;
  *n = 0;
  if (!f) return TDV_FAIL(err, TDV_EIO, "sweep %s: cannot open: %s", path, strerror(errno));
  st = fgets(line, sizeof line, f) ? find_columns(line, path, at, err)
                                   : TDV_FAIL(err, TDV_EPARSE, "sweep %s: empty", path);
  while (st == TDV_OK && fgets(line, sizeof line, f)) {
    lineno++;
    if (*n == cap) {
      double *grown = tdvi_alloc_fault()
                          ? NULL
                          : realloc(*rows, (cap = cap ? 2 * cap : 64) * C_COUNT * sizeof **rows);
      if (!grown) {
        st = TDV_FAIL(err, TDV_ENOMEM, "sweep: rows of %s", path);
        break;
      }
      *rows = grown;
    }
    st = read_row(line, at, path, lineno, *rows + *n * C_COUNT, err);
    if (st == TDV_OK) (*n)++;
  }
  fclose(f);
  if (st == TDV_OK && *n == 0) st = TDV_FAIL(err, TDV_EPARSE, "sweep %s: no rows", path);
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
  return ok ? TDV_OK : TDV_FAIL(err, TDV_EIO, "sweep: cannot write summary.csv");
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
  return ok ? TDV_OK : TDV_FAIL(err, TDV_EIO, "sweep: cannot write summary.csv");
}
