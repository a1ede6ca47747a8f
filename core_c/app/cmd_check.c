/*
 * cmd_check.c -- `tdv check SCENE [--set S.K=V]...`: validate a run scene
 * and print it resolved (every key, defaults included) on stdout.
 */
#include <stdio.h>

#include "app.h"
#include "tdv/tdv_scene.h"

int tdv_cmd_check(int argc, char **argv) {
  tdv_app_args a;
  tdv_scene sc = tdv_scene_default();
  tdv_err err = {0};
  tdv_status s;
  int i, rc = tdv_app_parse_args(argc, argv, 0, &a);
  if (rc) return rc;
  if (a.out) return tdv_app_usage("check", "--out is not an option here");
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
