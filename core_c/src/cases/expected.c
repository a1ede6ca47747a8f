/*
 * expected.c -- reading a case's expected.txt (expected.h): the line and
 * number syntax and the failure list, the same for kite and mesh cases.
 */
#include <math.h>
#include <stdlib.h>
#include <errno.h>
#include <string.h>

#include "expected.h"
#include "internal.h"

/* Split s in place into at most max blank-separated tokens; a '#' ends the
 * line.  Returns the count, max + 1 when there are more. */
static int split(char *s, char *tok[], int max) {
  int n = 0;
  for (;;) {
    while (*s == ' ' || *s == '\t' || *s == '\r' || *s == '\n') s++;
    if (!*s || *s == '#') return n;
    if (n == max) return max + 1;
    tok[n++] = s;
    while (*s && *s != ' ' && *s != '\t' && *s != '\r' && *s != '\n' && *s != '#') s++;
    if (*s == '#') {
      *s = '\0';
      return n;
    }
    if (*s) *s++ = '\0';
  }
}

tdv_status tdvi_expected_next(tdvi_expected *x, char *tok[TDVI_EXPECTED_MAX_TOKENS], int *ntok,
                              tdv_err *err) {
  *ntok = 0;
  while (fgets(x->buf, sizeof x->buf, x->in)) {
    const size_t n = strlen(x->buf);
    x->line++;
    if (n == TDVI_EXPECTED_LINE_CHARS && x->buf[n - 1] != '\n')
      return TDV_FAIL(err, TDV_EPARSE, "%s:%d: line longer than %d characters", x->path, x->line,
                      TDVI_EXPECTED_LINE_CHARS - 1);
    *ntok = split(x->buf, tok, TDVI_EXPECTED_MAX_TOKENS);
    if (*ntok > TDVI_EXPECTED_MAX_TOKENS)
      return TDV_FAIL(err, TDV_EPARSE, "%s:%d: more than %d fields", x->path, x->line,
                      TDVI_EXPECTED_MAX_TOKENS);
    if (*ntok > 0) return TDV_OK;
  }
  *ntok = 0;
  if (ferror(x->in)) return TDV_FAIL(err, TDV_EIO, "%s: read error: %s", x->path, strerror(errno));
  return TDV_OK;
}

int tdvi_expected_number(const char *s, int words, double *v) {
  char *end;
  if (words && !strcmp(s, "true")) return *v = 1.0, 1;
  if (words && !strcmp(s, "false")) return *v = 0.0, 1;
  *v = strtod(s, &end);
  return end != s && *end == '\0' && isfinite(*v);
}

tdv_status tdvi_expected_value(const tdvi_expected *x, const char *key, const char *value,
                               const char *tolerance, double *want, double *tol, tdv_err *err) {
  if (!tdvi_expected_number(value, 1, want))
    return TDV_FAIL(err, TDV_EPARSE,
                    "%s:%d: %s: '%.40s' is not a finite number, true or false", x->path, x->line,
                    key, value);
  if (!tdvi_expected_number(tolerance, 0, tol) || *tol < 0.0)
    return TDV_FAIL(err, TDV_EPARSE, "%s:%d: %s: tolerance '%.40s' is not a finite number >= 0",
                    x->path, x->line, key, tolerance);
  return TDV_OK;
}

void tdvi_expected_note(tdv_kite_check *out, const char *text) {
  const size_t used = strlen(out->detail);
  if (used + 1 < sizeof out->detail)
    snprintf(out->detail + used, sizeof out->detail - used, "%s%s", used ? "; " : "", text);
}

void tdvi_expected_compare(tdv_kite_check *out, const char *key, double got, double want,
                           double tol) {
  char text[160];
  out->checked++;
  if (fabs(got - want) <= tol) return;
  out->failed++;
  snprintf(text, sizeof text, "%.60s got %.17g want %.17g tol %.3g", key, got, want, tol);
  tdvi_expected_note(out, text);
}
