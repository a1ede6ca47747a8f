/*
 * run_series.c -- RUNDIR/series.csv of `tdv run` read for `tdv meanfield
 * --from-run` (run_series.h): strictly, every line checked where it
 * enters, numbers by the rule of every tdv text file (tdv_ini_decimal).
 * Its own file so that the fuzz harness (tests/fuzz) reads it as the
 * program does.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>

#include "run_series.h"
#include "tdv/tdv_ini.h"

#define LINE_CAP 65536 /* longest line accepted in a run's series.csv */

/* Measured columns taken from a run, by header name; the first three are
   required.  The T1 cycles give q0 and are not echoed in series.csv. */
const char *const tdv_run_series_names[RUN_COLS] = {"t",       "q",     "N",         "aspect_ratio",
                                                "t1_rate", "theta", "t1_cycles", "q_reset"};

void tdv_run_series_free(run_series *r) {
  int j;
  for (j = 0; j < RUN_COLS; j++) free(r->v[j]);
}

/* The header: comma-separated names; find the measured columns. */
static tdv_status parse_header(run_series *r, char *line, int lineno, tdv_err *err) {
  char *tok = line;
  int j, k = 0;
  for (j = 0; j < RUN_COLS; j++) r->col[j] = -1;
  while (tok) {
    char *next = strchr(tok, ','), *end;
    if (next) *next++ = '\0';
    while (*tok == ' ') tok++;
    for (end = tok + strlen(tok); end > tok && end[-1] == ' '; end--) end[-1] = '\0';
    for (j = 0; j < RUN_COLS; j++)
      if (r->col[j] < 0 && !strcmp(tok, tdv_run_series_names[j])) r->col[j] = k;
    tok = next;
    k++;
  }
  r->ncols = k;
  for (j = 0; j < RUN_ASPECT; j++)
    if (r->col[j] < 0) {
      snprintf(err->msg, sizeof err->msg, "%.200s:%d: no column '%s' in the header", r->path,
               lineno, tdv_run_series_names[j]);
      return TDV_EPARSE;
    }
  return TDV_OK;
}

static tdv_status push_value(run_series *r, int j, double x, tdv_err *err) {
  if (r->n == r->cap) {
    int m;
    tdv_idx cap = r->cap ? 2 * r->cap : 256;
    for (m = 0; m < RUN_COLS; m++) {
      double *p = realloc(r->v[m], (size_t)cap * sizeof *p);
      if (!p) {
        snprintf(err->msg, sizeof err->msg, "out of memory reading %.200s", r->path);
        return TDV_ENOMEM;
      }
      r->v[m] = p;
    }
    r->cap = cap;
  }
  r->v[j][r->n] = x;
  return TDV_OK;
}

/* One data row: as many fields as the header, the measured columns finite
   numbers by the rule of every tdv text file (tdv_ini_decimal), t
   increasing. */
static tdv_status parse_row(run_series *r, char *line, int lineno, tdv_err *err) {
  char *tok = line;
  int j, k = 0;
  tdv_status s = TDV_OK;
  for (const char *p = line; *p; p++) k += *p == ',';
  if (k + 1 != r->ncols) {
    snprintf(err->msg, sizeof err->msg, "%.200s:%d: row of %d fields, the header has %d",
             r->path, lineno, k + 1, r->ncols);
    return TDV_EPARSE;
  }
  for (k = 0; tok && s == TDV_OK; k++) {
    char *next = strchr(tok, ',');
    size_t n;
    if (next) *next++ = '\0';
    while (*tok == ' ') tok++;
    for (n = strlen(tok); n > 0 && tok[n - 1] == ' '; n--) tok[n - 1] = '\0';
    for (j = 0; j < RUN_COLS && s == TDV_OK; j++) {
      double x = 0.0;
      if (r->col[j] != k) continue;
      if (tdv_ini_decimal(tok, n, &x) != TDV_OK || !isfinite(x)) {
        snprintf(err->msg, sizeof err->msg, "%.120s:%d: column '%s': '%.40s' is not a finite decimal number",
                 r->path, lineno, tdv_run_series_names[j], tok);
        return TDV_EPARSE;
      }
      s = push_value(r, j, x, err);
    }
    tok = next;
  }
  if (s == TDV_OK && r->n > 0 && !(r->v[RUN_T][r->n] > r->v[RUN_T][r->n - 1])) {
    snprintf(err->msg, sizeof err->msg, "%.200s:%d: t = %g does not increase", r->path, lineno,
             r->v[RUN_T][r->n]);
    return TDV_EPARSE;
  }
  if (s == TDV_OK) r->n++;
  return s;
}

/* One line of text (its end, '\n' or "\r\n", removed) checked for what a
   series.csv of tdv run never holds: a NUL byte, more than LINE_CAP
   bytes, and a last line without its '\n' (a file cut in the middle of a
   row: "1.00852" read as 1.00852 although it went on). */
static tdv_status check_line(const run_series *r, char *line, ssize_t len, int lineno,
                             tdv_err *err) {
  const char *why = NULL;
  if (memchr(line, '\0', (size_t)len))
    why = "holds a NUL byte (not a text file)";
  else if (len > LINE_CAP)
    why = "is longer than 65536 bytes";
  else if (line[len - 1] != '\n')
    why = "has no line end: the file is cut in the middle of a row";
  if (why) {
    snprintf(err->msg, sizeof err->msg, "%.180s:%d: line %s", r->path, lineno, why);
    return TDV_EPARSE;
  }
  line[--len] = '\0';
  if (len > 0 && line[len - 1] == '\r') line[len - 1] = '\0';
  return TDV_OK;
}

/* RUNDIR/series.csv: lines starting with '#' and blank lines are skipped. */
tdv_status tdv_run_series_read(const char *rundir, run_series *r, tdv_err *err) {
  char *line = NULL;
  size_t cap = 0;
  ssize_t len;
  FILE *f;
  int lineno = 0, have_header = 0;
  tdv_status s = TDV_OK;
  struct stat sb;
  snprintf(r->path, sizeof r->path, "%s/series.csv", rundir);
  if (stat(r->path, &sb) == 0 && S_ISDIR(sb.st_mode)) {
    snprintf(err->msg, sizeof err->msg, "%.200s: a folder, not a series.csv file", r->path);
    return TDV_EPARSE;
  }
  f = fopen(r->path, "r");
  if (!f) {
    snprintf(err->msg, sizeof err->msg, "%.200s: cannot open: %s", r->path, strerror(errno));
    return TDV_EIO;
  }
  while (s == TDV_OK && (len = getline(&line, &cap, f)) > 0) {
    lineno++;
    s = check_line(r, line, len, lineno, err);
    if (s != TDV_OK || line[0] == '#' || line[strspn(line, " ")] == '\0') continue;
    if (!have_header) {
      s = parse_header(r, line, lineno, err);
      r->header_line = lineno;
      have_header = 1;
    } else {
      if (r->n == 0) r->first_line = lineno;
      r->last_line = lineno;
      s = parse_row(r, line, lineno, err);
    }
  }
  if (s == TDV_OK && ferror(f)) {
    snprintf(err->msg, sizeof err->msg, "%.200s: read error: %s", r->path, strerror(errno));
    s = TDV_EIO;
  }
  fclose(f);
  free(line);
  if (s == TDV_OK && r->n < 2) {
    snprintf(err->msg, sizeof err->msg, "%.200s: %s", r->path,
             have_header ? "fewer than 2 data rows" : "empty: no header line");
    s = TDV_EPARSE;
  }
  return s;
}

