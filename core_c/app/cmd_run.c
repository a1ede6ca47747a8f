/*
 * cmd_run.c -- `tdv run SCENE [--out DIR] [--set S.K=V]...`: simulate a
 * scene and write DIR/scene.ini (resolved), DIR/series.csv (one row per
 * output step), DIR/final.mesh and, unless [output] pictures = 0,
 * DIR/first.png and DIR/final.png.  Progress goes to stderr when it is a
 * terminal.  A failing step writes the last good state to DIR/final.mesh
 * and exits 1; bad input exits 2.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "app.h"
#include "tdv/tdv_mesh_io.h"
#include "tdv/tdv_render.h"
#include "tdv/tdv_scene.h"
#include "tdv/tdv_sim.h"
#include "tdv/tdv_version.h"

#define PATH_CAP 1200

typedef struct run_files {
  char dir[1024];
  FILE *series;
} run_files;

static void path_in(const run_files *rf, const char *name, char *buf) {
  snprintf(buf, PATH_CAP, "%s/%s", rf->dir, name);
}

static tdv_status write_scene(const run_files *rf, const tdv_scene *sc, tdv_err *err) {
  char path[PATH_CAP];
  FILE *f;
  tdv_status s;
  path_in(rf, "scene.ini", path);
  f = fopen(path, "w");
  if (!f) {
    snprintf(err->msg, sizeof err->msg, "cannot write %.200s", path);
    return TDV_EIO;
  }
  fprintf(f, "; resolved scene of `tdv run %s`, tdv %s\n; units: time tau, tensions "
             "dimensionless (mean edge 1 at t = 0), angles radians\n",
          sc->path, tdv_revision());
  s = tdv_scene_write(f, sc, err);
  if (fclose(f) != 0 && s == TDV_OK) {
    snprintf(err->msg, sizeof err->msg, "cannot write %.200s", path);
    s = TDV_EIO;
  }
  return s;
}

/* The cell tiling coloured by the q of the faces at the last measurement. */
static tdv_status write_picture(const run_files *rf, const tdv_sim *sim, const char *name,
                                const char *title, tdv_err *err) {
  char path[PATH_CAP];
  tdv_render_opts o = tdv_render_opts_default();
  const tdv_mesh *m = tdv_sim_mesh(sim);
  const tdv_ltc *ltc = tdv_sim_ltc(sim);
  double *face_q = malloc((size_t)m->nf * sizeof *face_q);
  tdv_status s;
  tdv_idx f;
  if (!face_q) {
    snprintf(err->msg, sizeof err->msg, "out of memory for %s", name);
    return TDV_ENOMEM;
  }
  for (f = 0; f < m->nf; f++) face_q[f] = ltc[f].q;
  path_in(rf, name, path);
  o.title = title;
  s = tdv_render_cells_png(path, m, tdv_sim_cell_vertices(sim), face_q, &o, err);
  free(face_q);
  return s;
}

static tdv_status measure_row(tdv_sim *sim, run_files *rf, tdv_sim_row *row, tdv_err *err) {
  tdv_status s = tdv_sim_measure(sim, row, err);
  if (s == TDV_OK) s = tdv_sim_row_write(rf->series, row, err);
  return s;
}

static void progress(long step, long steps, const tdv_sim_row *row) {
  fprintf(stderr, "\rtdv run: step %ld/%ld  t = %.3f  q = %.4f  N = %.4f  T1s = %lld   ", step,
          steps, row->t, row->q, row->N, (long long)row->t1_total);
}

/* The run proper; returns the status of the first failure. */
static tdv_status run(const tdv_scene *sc, run_files *rf, int *failed_in_step, tdv_err *err) {
  tdv_geom geo;
  tdv_sim *sim;
  tdv_sim_row row;
  tdv_status s;
  char path[PATH_CAP], title[128];
  long k, steps = tdv_scene_steps(sc);
  int tty = isatty(STDERR_FILENO);

  tdv_geom_cgal(&geo, (tdv_predicates)sc->predicates, (tdv_constructions)sc->constructions);
  sim = tdv_sim_alloc(sc, &geo, err);
  if (!sim) return err->code != TDV_OK ? err->code : TDV_EINTERNAL;
  path_in(rf, "series.csv", path);
  rf->series = fopen(path, "w");
  if (!rf->series) {
    snprintf(err->msg, sizeof err->msg, "cannot write %.200s", path);
    tdv_sim_free(sim);
    return TDV_EIO;
  }
  fprintf(rf->series, "%s\n", tdv_sim_row_header());
  s = measure_row(sim, rf, &row, err);
  if (s == TDV_OK && sc->pictures) {
    snprintf(title, sizeof title, "t = 0 tau, mean q = %.3f, N = %.3f", row.q, row.N);
    s = write_picture(rf, sim, "first.png", title, err);
  }
  for (k = 1; s == TDV_OK && k <= steps; k++) {
    s = tdv_sim_step(sim, err);
    if (s != TDV_OK) {
      *failed_in_step = 1;
      break;
    }
    if (k % sc->output_every == 0 || k == steps) s = measure_row(sim, rf, &row, err);
    if (tty && (k % 10 == 0 || k == steps)) progress(k, steps, &row);
  }
  if (tty) fputc('\n', stderr);
  /* The final (or last good) state, even after a failed step.  After a
     good run the last row already measured it (cell vertices included). */
  {
    tdv_err werr = {0};
    tdv_sim_row last = row;
    tdv_status w = s == TDV_OK ? TDV_OK : tdv_sim_measure(sim, &last, &werr);
    path_in(rf, "final.mesh", path);
    if (w == TDV_OK)
      w = tdv_mesh_io_write_path(path, tdv_sim_mesh(sim), tdv_sim_fields(sim),
                                 tdv_sim_cell_vertices(sim), tdv_sim_ring(sim),
                                 tdv_revision(), &werr);
    if (w == TDV_OK && sc->pictures) {
      snprintf(title, sizeof title, "t = %.3g tau, mean q = %.3f, N = %.3f", last.t, last.q,
               last.N);
      w = write_picture(rf, sim, "final.png", title, &werr);
    }
    if (s == TDV_OK && w != TDV_OK) {
      *err = werr;
      s = w;
    }
  }
  if (fclose(rf->series) != 0 && s == TDV_OK) {
    snprintf(err->msg, sizeof err->msg, "cannot write %.200s/series.csv", rf->dir);
    s = TDV_EIO;
  }
  tdv_sim_free(sim);
  return s;
}

int tdv_cmd_run(int argc, char **argv) {
  tdv_app_args a;
  tdv_scene sc = tdv_scene_default();
  tdv_err err = {0};
  run_files rf;
  tdv_status s;
  int i, failed_in_step = 0, rc = tdv_app_parse_args(argc, argv, 0, &a);
  if (rc) return rc;
  s = tdv_scene_load(a.scene, &sc, &err);
  for (i = 0; s == TDV_OK && i < a.nsets; i++) s = tdv_scene_set(&sc, a.sets[i], &err);
  if (s == TDV_OK) s = tdv_scene_finish(&sc, &err);
  if (s != TDV_OK) {
    tdv_app_report("run", s, &err);
    return tdv_app_exit_code(s, 1);
  }
  memset(&rf, 0, sizeof rf);
  if (a.out)
    snprintf(rf.dir, sizeof rf.dir, "%s", a.out);
  else
    tdv_app_default_out(a.scene, rf.dir, sizeof rf.dir);
  s = tdv_app_mkdir(rf.dir, &err);
  if (s == TDV_OK) s = write_scene(&rf, &sc, &err);
  if (s != TDV_OK) {
    tdv_app_report("run", s, &err);
    return TDV_EXIT_FAILED;
  }
  s = run(&sc, &rf, &failed_in_step, &err);
  if (s != TDV_OK) {
    tdv_app_report("run", s, &err);
    if (failed_in_step) fprintf(stderr, "tdv run: last good state written to %s/final.mesh\n", rf.dir);
    /* An unreadable initial mesh file is bad input; a failing step is not. */
    return failed_in_step ? TDV_EXIT_FAILED : tdv_app_exit_code(s, sc.initial_kind == 2);
  }
  fprintf(stderr, "tdv run: wrote %s/{scene.ini,series.csv,final.mesh%s}\n", rf.dir,
          sc.pictures ? ",first.png,final.png" : "");
  return TDV_EXIT_OK;
}
