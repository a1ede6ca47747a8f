/*
 * cmd_check.c -- `tdv check SCENE [--set S.K=V]...`: validate a run scene
 * and print it resolved (every key, defaults included) on stdout; and
 * `tdv check SWEEP`: validate a sweep file (a scene with a [sweep]
 * section, tdv_sweep.h) and print its runs, one line each.  Exit 2 for a
 * bad file, or a sweep with a point whose scene is invalid.
 */
#include <stdio.h>

#include "app.h"
#include "tdv/tdv_scene.h"
#include "tdv/tdv_sweep.h"

/* The runs of a sweep: name, point, replicate, seed, the axis values, and
   whether the point's scene is valid. */
static int check_sweep(const char *path) {
  tdv_err err = {0};
  tdv_sweep *sw = tdv_sweep_load(path, &err);
  int invalid = 0;
  if (!sw) {
    tdv_app_report("check", err.code, &err);
    return tdv_app_exit_code(err.code, 1);
  }
  printf("# sweep %s: %d points x %d replicates = %d runs (seed = [run] seed + replicate)\n",
         path, tdv_sweep_points(sw), tdv_sweep_replicates(sw), tdv_sweep_runs(sw));
  printf("run point replicate seed");
  for (int a = 0; a < tdv_sweep_axes(sw); a++) printf(" %s", tdv_sweep_axis_key(sw, a));
  printf(" scene\n");
  for (int i = 0; i < tdv_sweep_runs(sw); i++) {
    tdv_sweep_run run;
    tdv_sweep_run_at(sw, i, &run, NULL);
    printf("%s %s %d %d", run.name, run.point_name, run.replicate, run.seed);
    for (int a = 0; a < tdv_sweep_axes(sw); a++) printf(" %s", run.values[a]);
    printf(" %s%s\n", run.ok ? "ok" : "invalid: ", run.ok ? "" : run.why);
    invalid += !run.ok;
  }
  tdv_sweep_free(sw);
  return invalid ? TDV_EXIT_USAGE : TDV_EXIT_OK;
}

int tdv_cmd_check(int argc, char **argv) {
  tdv_app_args a;
  tdv_scene sc = tdv_scene_default();
  tdv_err err = {0};
  tdv_status s;
  int i, rc = tdv_app_parse_args(argc, argv, 0, &a);
  if (rc) return rc;
  if (a.out) return tdv_app_usage("check", "--out is not an option here");
  if (tdv_sweep_is_sweep_file(a.scene)) {
    if (a.nsets) return tdv_app_usage("check", "--set is not an option for a sweep file");
    return check_sweep(a.scene);
  }
  s = tdv_scene_load(a.scene, &sc, &err);
  for (i = 0; s == TDV_OK && i < a.nsets; i++) s = tdv_scene_set(&sc, a.sets[i], &err);
  if (s == TDV_OK) s = tdv_scene_finish(&sc, &err);
  if (s == TDV_OK) s = tdv_scene_write(stdout, &sc, &err);
  if (s != TDV_OK) {
    tdv_app_report("check", s, &err);
    return tdv_app_exit_code(s, 1);
  }
  return TDV_EXIT_OK;
}
