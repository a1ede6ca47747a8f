/*
 * cmd_bench.c -- `tdv bench [--quick] [--allow-dirty] [--out DIR]`: the
 * speed/accuracy benchmarks.  Writes DIR/predicates.csv, constructions.csv,
 * degeneracy.csv (bench_predicates.c), steps.csv and divergence.csv
 * (bench_steps.c), meanfield.csv (bench_meanfield.c) and, for a full run,
 * DIR/RESULTS.md with the tables and degeneracy.png (bench_report.c).  DIR
 * defaults to bench.  --quick runs smaller sizes and fewer repeats and
 * writes no RESULTS.md.  A full run records the revision it ran on and
 * refuses to start from a build of uncommitted sources (a "-dirty" or
 * unknown revision: bench/ must be reproducible from a commit) unless
 * --allow-dirty, which marks RESULTS.md as not reproducible.
 * `tdv bench --trade [--quick] [--scene FILE] --out DIR` runs only the
 * speed/accuracy trade of a scene (default cases/default.ini;
 * bench_trade.c): DIR/trade.csv, trade_order.csv, trade.png, trade.md.
 * `--solvers` runs only the solver comparison (bench_solvers.c):
 * DIR/solvers.csv, which a full run also writes; `--elastic` only the
 * elastic model's steps (bench_steps.c): DIR/elastic.csv, which a full
 * run also writes.
 */
#include <stdio.h>
#include <string.h>

#include "app.h"
#include "bench_meanfield.h"
#include "bench_predicates.h"
#include "bench_report.h"
#include "bench_solvers.h"
#include "bench_steps.h"
#include "bench_trade.h"
#include "tdv/tdv_version.h"

int tdv_cmd_bench(int argc, char **argv) {
  const char *out = "bench", *scene = NULL;
  tdv_err err = {0};
  int i, quick = 0, allow_dirty = 0, trade = 0, solvers = 0, elastic = 0, rc;
  for (i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--quick")) {
      quick = 1;
    } else if (!strcmp(argv[i], "--solvers")) {
      solvers = 1;
    } else if (!strcmp(argv[i], "--elastic")) {
      elastic = 1;
    } else if (!strcmp(argv[i], "--trade")) {
      trade = 1;
    } else if (!strcmp(argv[i], "--scene") && i + 1 < argc) {
      scene = argv[++i];
    } else if (!strcmp(argv[i], "--allow-dirty")) {
      allow_dirty = 1;
    } else if (!strcmp(argv[i], "--out") && i + 1 < argc) {
      out = argv[++i];
    } else {
      char what[128];
      snprintf(what, sizeof what, "unknown argument '%.60s'", argv[i]);
      return tdv_app_usage("bench", what);
    }
  }
  if (scene && !trade) return tdv_app_usage("bench", "--scene needs --trade");
  if (!quick && !allow_dirty && !tdv_bench_revision_committed(tdv_revision())) {
    fprintf(stderr,
            "tdv bench: this build is of revision '%s', not of a commit: results must be "
            "reproducible from a committed revision (commit, rebuild, run again), or pass "
            "--allow-dirty to write RESULTS.md marked as not reproducible\n",
            tdv_revision());
    return TDV_EXIT_USAGE;
  }
  if (tdv_app_mkdir(out, &err) != TDV_OK) {
    tdv_app_report("bench", TDV_EIO, &err);
    return TDV_EXIT_FAILED;
  }
  if (solvers) {
    rc = tdv_bench_solvers(out, quick);
    if (rc) return TDV_EXIT_FAILED;
    fprintf(stderr, "tdv bench: wrote %s/solvers.csv\n", out);
    return TDV_EXIT_OK;
  }
  if (elastic) {
    rc = tdv_bench_elastic(out, quick);
    if (rc) return TDV_EXIT_FAILED;
    fprintf(stderr, "tdv bench: wrote %s/elastic.csv\n", out);
    return TDV_EXIT_OK;
  }
  if (trade) {
    rc = tdv_bench_trade(out, scene, quick);
    if (rc) return rc == 2 ? TDV_EXIT_USAGE : TDV_EXIT_FAILED;
    fprintf(stderr, "tdv bench: wrote %s/trade.csv, trade_order.csv, trade.png, trade.md\n", out);
    return TDV_EXIT_OK;
  }
  fprintf(stderr, "tdv bench: predicates and constructions\n");
  rc = tdv_bench_predicates(out, quick);
  if (!rc) {
    fprintf(stderr, "tdv bench: mean-field model\n");
    rc = tdv_bench_meanfield(out, quick);
  }
  if (!rc) rc = tdv_bench_steps(out, quick);
  if (!rc) rc = tdv_bench_elastic(out, quick);
  if (!rc) {
    fprintf(stderr, "tdv bench: the flattening's solver against the libraries'\n");
    rc = tdv_bench_solvers(out, quick);
  }
  if (!rc && !quick) rc = tdv_bench_report(out, tdv_revision());
  if (rc) return TDV_EXIT_FAILED;
  fprintf(stderr, "tdv bench: wrote %s/\n", out);
  return TDV_EXIT_OK;
}
