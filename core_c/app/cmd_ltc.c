/*
 * cmd_ltc.c -- `tdv ltc X1 Y1 X2 Y2 X3 Y3`: the local tension configuration
 * of one tension triangle, as one JSON object on stdout (DESIGN §3).
 *
 * The doubles (q, psi, phi, max_angle, thresholds) come from tdv_ltc with
 * the exact geometry table.  The verdict past_t1 (largest angle > pi/2) is
 * decided exactly instead of from the rounded angle: the triangle is obtuse
 * iff the two edges leaving some corner have a negative dot product, and
 * each dot product's sign is evaluated without rounding below.  A right
 * triangle (a zero dot product) is not past: only a strict violation flips.
 * Exit status: 0 success, 2 bad usage or bad input (message names the
 * argument, or says the corners are degenerate).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "app.h"
#include "tdv/tdv_ltc.h"

static const char *const arg_names[6] = {"X1", "Y1", "X2", "Y2", "X3", "Y3"};

/* Knuth's TwoSum: x = fl(a + b) and x + y = a + b exactly (barring
 * overflow). */
static void two_sum(double a, double b, double *x, double *y) {
  const double s = a + b, bv = s - a, av = s - bv;
  *x = s;
  *y = (a - av) + (b - bv);
}

/* x = fl(a b) and x + y = a b exactly: fma returns the rounding error,
 * exactly so unless |a b| < 2^-969 (underflow). */
static void two_prod(double a, double b, double *x, double *y) {
  *x = a * b;
  *y = fma(a, b, -*x);
}

/* Sign of the exact sum of t[0..n), n <= 16: Shewchuk's Grow-Expansion adds
 * each term to a nonoverlapping expansion of increasing magnitude, whose
 * largest nonzero component carries the sign of the whole sum. */
static int sum_sign(const double *t, int n) {
  double h[16];
  int len = 0;
  for (int i = 0; i < n; i++) {
    double q = t[i];
    for (int j = 0; j < len; j++) two_sum(q, h[j], &q, &h[j]);
    h[len++] = q;
  }
  for (int j = len - 1; j >= 0; j--)
    if (h[j] != 0.0) return h[j] > 0.0 ? 1 : -1;
  return 0;
}

/* Exact sign of (p - o) . (r - o).  Each difference is split exactly into
 * two doubles, each of the 8 products into two more; the 16 terms are summed
 * exactly.  The caller scales the corners by a common power of two (which
 * keeps the sign), bringing the largest coordinate to about 2^500, so no
 * term overflows and none underflows while the nonzero coordinates lie
 * within a factor 2^900 of the largest: then every nonzero low part is at
 * least 2^-452 and every product at least 2^-904 > 2^-969. */
static int dot_sign(const double o[2], const double p[2], const double r[2]) {
  double t[16];
  int n = 0;
  for (int i = 0; i < 2; i++) {
    double u[2], v[2];
    two_sum(p[i], -o[i], &u[0], &u[1]);
    two_sum(r[i], -o[i], &v[0], &v[1]);
    for (int j = 0; j < 2; j++)
      for (int k = 0; k < 2; k++, n += 2) two_prod(u[j], v[k], &t[n], &t[n + 1]);
  }
  return sum_sign(t, n);
}

/* -1 acute, 0 right, +1 obtuse, exactly (corners not collinear). */
static int angle_class(const double xy[6]) {
  double big = 0.0, p[3][2];
  int worst = -1;
  for (int i = 0; i < 6; i++) big = fmax(big, fabs(xy[i]));
  for (int k = 0; k < 3; k++)
    for (int i = 0; i < 2; i++) p[k][i] = ldexp(xy[2 * k + i], 500 - ilogb(big));
  for (int k = 0; k < 3; k++) {
    const int s = dot_sign(p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
    if (-s > worst) worst = -s;
  }
  return worst;
}

/* One finite number per argument, the whole argument consumed. */
static int parse_corners(char **argv, double xy[6]) {
  for (int i = 0; i < 6; i++) {
    const char *s = argv[i + 1];
    char *end, what[160];
    xy[i] = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(xy[i])) {
      snprintf(what, sizeof what, "argument %d (%s) '%.60s' is not a finite number",
               i + 1, arg_names[i], s);
      return tdv_app_usage("ltc", what);
    }
  }
  return TDV_EXIT_OK;
}

int tdv_cmd_ltc(int argc, char **argv) {
  static const char *const class_names[3] = {"acute", "right", "obtuse"};
  double xy[6];
  tdv_geom g;
  tdv_ltc l;
  tdv_err err = {TDV_OK, NULL, 0, ""};
  tdv_status st;
  int rc, cls;
  if (argc != 7) {
    char what[96];
    snprintf(what, sizeof what, "expected 6 numbers X1 Y1 X2 Y2 X3 Y3, got %d",
             argc - 1);
    return tdv_app_usage("ltc", what);
  }
  rc = parse_corners(argv, xy);
  if (rc != TDV_EXIT_OK) return rc;
  tdv_geom_cgal(&g, TDV_PREDICATES_EXACT, TDV_CONSTRUCTIONS_EXACT);
  st = tdv_ltc_triangle(xy, xy + 2, xy + 4, &g, &l, &err);
  if (st != TDV_OK) { /* the library names the corners 0, 1, 2 */
    fprintf(stderr, "tdv ltc: corners (X1, Y1), (X2, Y2), (X3, Y3): %s\n",
            err.msg[0] ? err.msg : tdv_strerror(st));
    return tdv_app_exit_code(st, 1);
  }
  cls = angle_class(xy);
  printf("{\n  \"corners\": [[%.17g, %.17g], [%.17g, %.17g], [%.17g, %.17g]],\n",
         xy[0], xy[1], xy[2], xy[3], xy[4], xy[5]);
  printf("  \"q\": %.17g,\n  \"psi\": %.17g,\n  \"phi\": %.17g,\n", l.q, l.psi,
         l.phi);
  printf("  \"max_angle\": %.17g,\n  \"q_t1\": %.17g,\n  \"q_t1_fit\": %.17g,\n",
         l.max_angle, tdv_ltc_q_t1_exact(l.psi), tdv_ltc_q_t1_fit(l.psi));
  printf("  \"angle_class\": \"%s\",\n  \"past_t1\": %s\n}\n", class_names[cls + 1],
         cls > 0 ? "true" : "false");
  return TDV_EXIT_OK;
}
