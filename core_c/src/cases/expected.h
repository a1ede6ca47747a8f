/*
 * expected.h -- reading a case's expected.txt, shared by the kite cases
 * (kite.c) and the mesh-level cases (mesh_case.c): lines of blank-separated
 * tokens, '#' comments, numbers, and the failure list of a comparison.
 * Internal to src/cases.
 */
#ifndef TDV_CASES_EXPECTED_H
#define TDV_CASES_EXPECTED_H

#include <stdio.h>

#include "tdv/tdv_kite.h"

/* Longest line of an expected.txt, newline included. */
#define TDVI_EXPECTED_LINE_CHARS 256

/* Most tokens on one line. */
#define TDVI_EXPECTED_MAX_TOKENS 8

/* An expected.txt being read: the file, its path and the current line. */
typedef struct tdvi_expected {
  FILE *in;
  const char *path;
  int line;
  char buf[TDVI_EXPECTED_LINE_CHARS + 1];
} tdvi_expected;

/* The next line holding tokens into tok[] (at most TDVI_EXPECTED_MAX_TOKENS;
 * blanks separate them, '#' starts a comment): *ntok gets their count, or
 * 0 at the end of the file.  TDV_EPARSE "<path>:<line>: ..." for a line too
 * long or with too many tokens, TDV_EIO for a read error. */
tdv_status tdvi_expected_next(tdvi_expected *x, char *tok[TDVI_EXPECTED_MAX_TOKENS], int *ntok,
                              tdv_err *err);

/* A whole token as a finite number (C locale decimal, as strtod reads it),
 * or true / false (1 / 0) when words is set: 1, or 0 when it is not one. */
int tdvi_expected_number(const char *s, int words, double *v);

/* The value and tolerance tokens of a "key value tolerance" line into *want
 * and *tol: TDV_EPARSE naming the line and key when the value is not a
 * finite number (or true / false) or the tolerance not a finite number
 * >= 0. */
tdv_status tdvi_expected_value(const tdvi_expected *x, const char *key, const char *value,
                               const char *tolerance, double *want, double *tol, tdv_err *err);

/* Compare got with want within tol, counting into out (and appending
 * "key got G want W tol T" to its detail when it fails). */
void tdvi_expected_compare(tdv_kite_check *out, const char *key, double got, double want,
                           double tol);

/* Append text to out->detail ("; "-separated, truncated to fit). */
void tdvi_expected_note(tdv_kite_check *out, const char *text);

#endif /* TDV_CASES_EXPECTED_H */
