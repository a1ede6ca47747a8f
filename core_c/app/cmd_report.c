/*
 * cmd_report.c -- `tdv report SWEEPDIR --out DIR`: the figure a finished
 * sweep declares in its [report] section (tdv_report.h), as CSV tables,
 * PNG plots and DIR/report.md.  Prints on stdout what it used.  Exit 2
 * for bad input (no sweep folder, no [report], a bad file), 1 when the
 * report cannot be made (too few finished runs, a write error).
 */
#include <stdio.h>
#include <string.h>

#include "app.h"
#include "tdv/tdv_report.h"
#include "tdv/tdv_sweep.h"

int tdv_cmd_report(int argc, char **argv) {
  static const char *const kinds[] = {"total_strain", "traces", "source", "isogonal"};
  const char *dir = NULL, *out = NULL;
  tdv_report_counts counts;
  tdv_err err = {0};
  tdv_status s;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--out") && i + 1 < argc) {
      out = argv[++i];
    } else if (argv[i][0] == '-') {
      char what[128];
      snprintf(what, sizeof what, "unknown option or missing value: '%.60s'", argv[i]);
      return tdv_app_usage("report", what);
    } else if (!dir) {
      dir = argv[i];
    } else {
      return tdv_app_usage("report", "one SWEEPDIR only");
    }
  }
  if (!dir) return tdv_app_usage("report", "missing SWEEPDIR");
  if (!out) return tdv_app_usage("report", "missing --out DIR");
  if (!tdv_app_is_dir(dir)) {
    fprintf(stderr, "tdv report: %s is not a folder (the --out of tdv sweep)\n", dir);
    return TDV_EXIT_USAGE;
  }
  if (tdv_app_mkdir(out, &err) != TDV_OK) {
    tdv_app_report("report", err.code, &err);
    return TDV_EXIT_FAILED;
  }
  s = tdv_report_write(dir, out, &counts, &err);
  if (s != TDV_OK) {
    tdv_app_report("report", s, &err);
    return s == TDV_EPARSE || s == TDV_EIO ? TDV_EXIT_USAGE : TDV_EXIT_FAILED;
  }
  printf("%s: %d of %d runs used, %d left out; wrote %s/report.md\n", kinds[counts.kind],
         counts.used, counts.runs, counts.left_out, out);
  return TDV_EXIT_OK;
}
