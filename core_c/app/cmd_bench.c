/*
 * cmd_bench.c -- `tdv bench [--quick] [--out DIR]`: the speed/accuracy
 * benchmarks.  Writes DIR/predicates.csv, constructions.csv, degeneracy.csv
 * (bench_predicates.c), steps.csv and divergence.csv (bench_steps.c),
 * meanfield.csv (bench_meanfield.c) and, for a full run, DIR/RESULTS.md
 * with the tables and degeneracy.png (bench_report.c).  DIR defaults to
 * bench.  --quick finishes in under two minutes.
 */
#include <stdio.h>
#include <string.h>

#include "app.h"
#include "bench_meanfield.h"
#include "bench_predicates.h"
#include "bench_report.h"
#include "bench_steps.h"

int tdv_cmd_bench(int argc, char **argv) {
  const char *out = "bench";
  tdv_err err = {0};
  int i, quick = 0, rc;
  for (i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--quick")) {
      quick = 1;
    } else if (!strcmp(argv[i], "--out") && i + 1 < argc) {
      out = argv[++i];
    } else {
      char what[128];
      snprintf(what, sizeof what, "unknown argument '%.60s'", argv[i]);
      return tdv_app_usage("bench", what);
    }
  }
  if (tdv_app_mkdir(out, &err) != TDV_OK) {
    tdv_app_report("bench", TDV_EIO, &err);
    return TDV_EXIT_FAILED;
  }
  fprintf(stderr, "tdv bench: predicates and constructions\n");
  rc = tdv_bench_predicates(out, quick);
  if (!rc) {
    fprintf(stderr, "tdv bench: mean-field model\n");
    rc = tdv_bench_meanfield(out, quick);
  }
  if (!rc) rc = tdv_bench_steps(out, quick);
  if (!rc && !quick) rc = tdv_bench_report(out);
  if (rc) return TDV_EXIT_FAILED;
  fprintf(stderr, "tdv bench: wrote %s/\n", out);
  return TDV_EXIT_OK;
}
