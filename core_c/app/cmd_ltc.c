/*
 * cmd_ltc.c -- `tdv ltc X1 Y1 X2 Y2 X3 Y3`: the local tension configuration
 * of one tension triangle, as one JSON object on stdout (DESIGN §3).
 *
 * Everything comes from tdv_ltc with the exact geometry table.  The verdict
 * past_t1 (largest angle > pi/2) is its exact angle class, not the rounded
 * angle: the triangle is obtuse iff the two edges leaving some corner have
 * a negative dot product, whose sign the bridge decides exactly for every
 * finite input.  A right triangle (a zero dot product) is not past: only a
 * strict violation flips.
 * Exit status: 0 success, 2 bad usage or bad input (message names the
 * argument, or says the corners are degenerate).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "app.h"
#include "tdv/tdv_ltc.h"

static const char *const arg_names[6] = {"X1", "Y1", "X2", "Y2", "X3", "Y3"};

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
  int rc;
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
  printf("{\n  \"corners\": [[%.17g, %.17g], [%.17g, %.17g], [%.17g, %.17g]],\n",
         xy[0], xy[1], xy[2], xy[3], xy[4], xy[5]);
  printf("  \"q\": %.17g,\n  \"psi\": %.17g,\n  \"phi\": %.17g,\n", l.q, l.psi,
         l.phi);
  printf("  \"max_angle\": %.17g,\n  \"q_t1\": %.17g,\n  \"q_t1_fit\": %.17g,\n",
         l.max_angle, tdv_ltc_q_t1_exact(l.psi), tdv_ltc_q_t1_fit(l.psi));
  printf("  \"angle_class\": \"%s\",\n  \"past_t1\": %s\n}\n", class_names[l.angle_class + 1],
         l.angle_class > 0 ? "true" : "false");
  return TDV_EXIT_OK;
}
