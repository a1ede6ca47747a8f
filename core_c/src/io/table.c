/*
 * table.c -- CSV files read whole, by column name (tdv_table.h).  The
 * file's bytes are kept in one buffer; fields are cut in place (quotes
 * removed, "" folded) and indexed, so a field is a pointer into it.
 */
#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "tdv/tdv_table.h"

/* Biggest file read: a sweep of 10^5 runs has a summary of ~50 MB, a
   10^6-step run with a row every step a series of ~500 MB. */
#define TABLE_BYTES_MAX ((size_t)1 << 30)

struct tdv_table {
  char path[512];
  char *text;        /* the file, cut into NUL-terminated fields */
  char **field;      /* [(rows + 1) * cols]: the header first */
  int *line;         /* [rows + 1]: the line of each row in the file */
  tdv_idx rows;
  int cols;
};

static tdv_status read_all(const char *path, char **text, size_t *n, tdv_err *err) {
  FILE *f = fopen(path, "rb");
  size_t cap = 1 << 16;
  *n = 0;
  if (!f) return TDV_FAIL(err, TDV_EIO, "table %s: cannot open: %s", path, strerror(errno));
  *text = tdvi_calloc(cap + 1, 1, "table text", err);
  while (*text) {
    *n += fread(*text + *n, 1, cap - *n, f);
    if (*n < cap) break;
    if (cap >= TABLE_BYTES_MAX) {
      fclose(f);
      return TDV_FAIL(err, TDV_EPARSE, "table %s: larger than %zu bytes", path, TABLE_BYTES_MAX);
    }
    {
      char *grown = tdvi_alloc_fault() ? NULL : realloc(*text, 2 * cap + 1);
      if (!grown) {
        fclose(f);
        return TDV_FAIL(err, TDV_ENOMEM, "table %s: out of memory", path);
      }
      *text = grown;
      cap *= 2;
    }
  }
  if (!*text) {
    fclose(f);
    return TDV_ENOMEM;
  }
  (*text)[*n] = '\0';
  if (ferror(f)) {
    fclose(f);
    return TDV_FAIL(err, TDV_EIO, "table %s: cannot read: %s", path, strerror(errno));
  }
  fclose(f);
  return TDV_OK;
}

/* Cut the line starting at *p into fields (in place), storing up to cap
   field pointers in out (NULL: count only); *p moves past the line.  The
   number of fields, or -1 for an unclosed quote. */
static int cut_line(char **p, char **out, int cap) {
  char *r = *p, *w = *p;
  int n = 0;
  for (;;) {
    char *start = w;
    if (*r == '"') {
      r++;
      for (;;) {
        if (!*r) return -1;
        if (*r == '"' && r[1] == '"') *w++ = '"', r += 2;
        else if (*r == '"') {
          r++;
          break;
        } else *w++ = *r++;
      }
    }
    while (*r && *r != ',' && *r != '\n' && *r != '\r') *w++ = *r++;
    if (out && n < cap) out[n] = start;
    n++;
    if (*r == ',') {
      *w++ = '\0', r++;
      continue;
    }
    if (*r == '\r') r++;
    if (*r == '\n') r++;
    *w = '\0';
    *p = r;
    return n;
  }
}

void tdv_table_free(tdv_table *t) {
  if (!t) return;
  free(t->text);
  free(t->field);
  free(t->line);
  free(t);
}

/* Count rows and columns on a scratch copy (cutting is destructive). */
static tdv_status shape(tdv_table *t, size_t n, tdv_err *err) {
  char *copy = tdvi_calloc(n + 1, 1, "table text", err), *p;
  int lineno = 1;
  tdv_status st = TDV_OK;
  if (!copy) return TDV_ENOMEM;
  memcpy(copy, t->text, n);
  t->cols = 0;
  t->rows = -1;
  for (p = copy; *p && st == TDV_OK; lineno++) {
    int k;
    if (*p == '#' || *p == '\n') {
      p += strcspn(p, "\n");
      if (*p) p++;
      continue;
    }
    k = cut_line(&p, NULL, 0);
    if (k < 0) st = TDV_FAIL(err, TDV_EPARSE, "table %s:%d: unclosed quote", t->path, lineno);
    else if (t->rows < 0) t->cols = k, t->rows = 0;
    else if (k != t->cols)
      st = TDV_FAIL(err, TDV_EPARSE, "table %s:%d: %d fields, the header has %d", t->path,
                    lineno, k, t->cols);
    else t->rows++;
  }
  free(copy);
  if (st == TDV_OK && t->rows < 0) st = TDV_FAIL(err, TDV_EPARSE, "table %s: no header", t->path);
  return st;
}

tdv_table *tdv_table_load(const char *path, tdv_err *err) {
  tdv_table *t;
  size_t n = 0;
  tdv_status st;
  if (!path) {
    TDV_FAIL(err, TDV_EINVAL, "table: NULL path");
    return NULL;
  }
  if (!(t = tdvi_calloc(1, sizeof *t, "table", err))) return NULL;
  snprintf(t->path, sizeof t->path, "%s", path);
  st = read_all(path, &t->text, &n, err);
  if (st == TDV_OK) st = shape(t, n, err);
  if (st == TDV_OK) {
    t->field = tdvi_calloc((size_t)(t->rows + 1) * (size_t)t->cols, sizeof *t->field,
                           "table fields", err);
    t->line = tdvi_calloc((size_t)t->rows + 1, sizeof *t->line, "table lines", err);
    if (!t->field || !t->line) st = TDV_ENOMEM;
  }
  if (st == TDV_OK) {
    char *p = t->text;
    tdv_idx r = 0;
    for (int lineno = 1; *p; lineno++) {
      if (*p == '#' || *p == '\n') {
        p += strcspn(p, "\n");
        if (*p) p++;
        continue;
      }
      t->line[r] = lineno;
      cut_line(&p, t->field + (size_t)r * (size_t)t->cols, t->cols);
      r++;
    }
  }
  if (st != TDV_OK) {
    tdv_table_free(t);
    return NULL;
  }
  return t;
}

tdv_idx tdv_table_rows(const tdv_table *t) { return t->rows; }
int tdv_table_cols(const tdv_table *t) { return t->cols; }

int tdv_table_col(const tdv_table *t, const char *name) {
  for (int c = 0; c < t->cols; c++)
    if (!strcmp(t->field[c], name)) return c;
  return -1;
}

const char *tdv_table_text(const tdv_table *t, tdv_idx row, int col) {
  assert(row >= 0 && row < t->rows && col >= 0 && col < t->cols);
  return t->field[(size_t)(row + 1) * (size_t)t->cols + (size_t)col];
}

tdv_status tdv_table_num(const tdv_table *t, tdv_idx row, int col, double *v, tdv_err *err) {
  const char *s;
  char *end;
  if (row < 0 || row >= t->rows || col < 0 || col >= t->cols)
    return TDV_FAIL(err, TDV_EINVAL, "table %s: no field (%d, %d)", t->path, (int)row, col);
  s = tdv_table_text(t, row, col);
  errno = 0;
  *v = strtod(s, &end);
  if (end == s || *end || !isfinite(*v))
    return TDV_FAIL(err, TDV_EPARSE, "table %s:%d: column '%s': '%.40s' is not a finite number",
                    t->path, t->line[row + 1], t->field[col], s);
  return TDV_OK;
}

tdv_status tdv_table_column(const tdv_table *t, const char *name, double *v, tdv_err *err) {
  const int c = tdv_table_col(t, name);
  if (c < 0) return TDV_FAIL(err, TDV_EPARSE, "table %s: no column '%s'", t->path, name);
  for (tdv_idx r = 0; r < t->rows; r++) {
    tdv_status st = tdv_table_num(t, r, c, &v[r], err);
    if (st != TDV_OK) return st;
  }
  return TDV_OK;
}
