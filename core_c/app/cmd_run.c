/*
 * cmd_run.c -- `tdv run SCENE [--out DIR] [--set S.K=V]...`: simulate a
 * scene and write DIR/scene.ini (resolved), DIR/series.csv (one row per
 * output step), DIR/final.mesh and, unless [output] pictures = 0,
 * DIR/first.png and DIR/final.png.  Progress goes to stderr when it is a
 * terminal.  A failed run writes its last good state to DIR/final.mesh
 * (says so only when it did, and how to make it a `tdv case`) and exits 1;
 * bad input (the scene, an unreadable initial mesh file) exits 2.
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

/* How a run ended, for the report: whether it failed reading its input
   (the initial mesh file), the step that failed, and whether final.mesh
   holds the last good state (and, when not, why). */
typedef struct run_outcome {
  int reading_input;
  int have_state;   /* the initial state was built */
  long failed_step; /* 0: no step failed */
  long good_steps;  /* steps of the state in final.mesh */
  int state_written;
  tdv_err write_err;
} run_outcome;

/* The final (or last good) state into final.mesh and final.png, even after
   a failure: a failed step restores the state before it.  After a good run
   the last row already measured it (cell vertices included).  The status
   of the writing; out->state_written says whether final.mesh was
   written. */
static tdv_status write_final(const tdv_scene *sc, run_files *rf, tdv_sim *sim, int measured,
                              tdv_sim_row *last, run_outcome *out, tdv_err *err) {
  char path[PATH_CAP], title[128];
  tdv_status w = measured ? TDV_OK : tdv_sim_measure(sim, last, err);
  path_in(rf, "final.mesh", path);
  if (w == TDV_OK)
    w = tdv_mesh_io_write_path(path, tdv_sim_mesh(sim), tdv_sim_fields(sim),
                               tdv_sim_cell_vertices(sim), tdv_sim_ring(sim), tdv_revision(),
                               err);
  out->state_written = w == TDV_OK;
  if (w == TDV_OK && sc->pictures) {
    snprintf(title, sizeof title, "t = %.3g tau, mean q = %.3f, N = %.3f", last->t, last->q,
             last->N);
    w = write_picture(rf, sim, "final.png", title, err);
  }
  return w;
}

/* The run proper; returns the status of the first failure. */
static tdv_status run(const tdv_scene *sc, run_files *rf, run_outcome *out, tdv_err *err) {
  tdv_geom geo;
  tdv_sim *sim;
  tdv_sim_row row;
  tdv_status s, w;
  tdv_err werr = {0};
  char path[PATH_CAP], title[128];
  long k, steps = tdv_scene_steps(sc);
  int tty = isatty(STDERR_FILENO), measured = 0;

  tdv_geom_cgal(&geo, (tdv_predicates)sc->predicates, (tdv_constructions)sc->constructions);
  sim = tdv_sim_alloc(sc, &geo, err);
  if (!sim) {
    out->reading_input = sc->initial_kind == TDV_INITIAL_FILE;
    return err->code != TDV_OK ? err->code : TDV_EINTERNAL;
  }
  out->have_state = 1;
  path_in(rf, "series.csv", path);
  rf->series = fopen(path, "w");
  if (!rf->series) {
    snprintf(err->msg, sizeof err->msg, "cannot write %.200s", path);
    tdv_sim_free(sim);
    return TDV_EIO;
  }
  fprintf(rf->series, "%s\n", tdv_sim_row_header());
  s = measure_row(sim, rf, &row, err);
  measured = s == TDV_OK;
  if (s == TDV_OK && sc->pictures) {
    snprintf(title, sizeof title, "t = 0 tau, mean q = %.3f, N = %.3f", row.q, row.N);
    s = write_picture(rf, sim, "first.png", title, err);
  }
  for (k = 1; s == TDV_OK && k <= steps; k++) {
    s = tdv_sim_step(sim, err);
    if (s != TDV_OK) {
      out->failed_step = k;
      break;
    }
    out->good_steps = k;
    measured = k % sc->output_every == 0 || k == steps;
    if (measured) s = measure_row(sim, rf, &row, err);
    if (tty && (k % 10 == 0 || k == steps)) progress(k, steps, &row);
  }
  if (tty) fputc('\n', stderr);
  w = write_final(sc, rf, sim, s == TDV_OK && measured, &row, out, &werr);
  if (s == TDV_OK && w != TDV_OK) {
    *err = werr;
    s = w;
  } else if (!out->state_written) {
    out->write_err = werr;
  }
  if (fclose(rf->series) != 0 && s == TDV_OK) {
    snprintf(err->msg, sizeof err->msg, "cannot write %.200s/series.csv", rf->dir);
    s = TDV_EIO;
  }
  tdv_sim_free(sim);
  return s;
}

/* After a failed run: where the last good state is, or why it is not, and
   how to keep it as a mesh-level regression case (tdv case). */
static void report_state(const run_files *rf, const run_outcome *out) {
  if (!out->state_written) {
    fprintf(stderr, "tdv run: the last good state was not written: %s\n",
            out->write_err.msg[0] ? out->write_err.msg : tdv_strerror(out->write_err.code));
    return;
  }
  fprintf(stderr,
          "tdv run: last good state (step %ld) written to %s/final.mesh\n"
          "tdv run: to keep it as a regression case of the T1 stage:\n"
          "  mkdir -p CASE && cp %s/final.mesh CASE/ && tdv case CASE\n"
          "  (prints what one T1 stage does on it; CASE/expected.txt then checks it: "
          "cases/t1/README.md)\n",
          out->good_steps, rf->dir, rf->dir);
}

int tdv_cmd_run(int argc, char **argv) {
  tdv_app_args a;
  tdv_scene sc = tdv_scene_default();
  tdv_err err = {0};
  run_files rf;
  run_outcome out;
  tdv_status s;
  int i, rc = tdv_app_parse_args(argc, argv, 0, &a);
  if (rc) return rc;
  s = tdv_scene_load(a.scene, &sc, &err);
  for (i = 0; s == TDV_OK && i < a.nsets; i++) s = tdv_scene_set(&sc, a.sets[i], &err);
  if (s == TDV_OK) s = tdv_scene_finish(&sc, &err);
  if (s != TDV_OK) {
    tdv_app_report("run", s, &err);
    return tdv_app_exit_code(s, 1);
  }
  memset(&rf, 0, sizeof rf);
  memset(&out, 0, sizeof out);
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
  s = run(&sc, &rf, &out, &err);
  if (s != TDV_OK) {
    tdv_app_report("run", s, &err);
    /* An unreadable initial mesh file is bad input; every failure once the
       run has its initial state is a failed run. */
    if (out.reading_input) return tdv_app_exit_code(s, 1);
    if (out.have_state) report_state(&rf, &out);
    return TDV_EXIT_FAILED;
  }
  fprintf(stderr, "tdv run: wrote %s/{scene.ini,series.csv,final.mesh%s}\n", rf.dir,
          sc.pictures ? ",first.png,final.png" : "");
  return TDV_EXIT_OK;
}
