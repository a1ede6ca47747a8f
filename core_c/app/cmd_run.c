/*
 * cmd_run.c -- `tdv run SCENE [--out DIR] [--set S.K=V]... [--stop-after
 * STEP]` and `tdv run --resume DIR [--stop-after STEP]`: simulate a scene
 * and write DIR/scene.ini (resolved), DIR/series.csv (one row per output
 * step), DIR/final.mesh, DIR/status, DIR/events.csv when [output] events =
 * 1 and, unless [output] pictures = 0, DIR/first.png, DIR/final.png and
 * DIR/series.png (the order parameters against t).  [output] frames = K
 * adds DIR/frames/frame_<i>.png, a picture every K output rows (i = step /
 * (K output_every), so a resumed run numbers on), and DIR/movie.mp4 made
 * of them by ffmpeg where it is installed.  Progress goes to stderr when
 * it is a terminal.
 *
 * SIGINT and SIGTERM (a Slurm time limit) stop the run after the step in
 * progress: series.csv ends with a whole row, final.mesh holds the state
 * and DIR/checkpoint every piece of it; the exit status is 3, and `tdv run
 * --resume DIR` continues to the bytes an uninterrupted run writes.  A
 * failed run writes its last good state to DIR/final.mesh (says so only
 * when it did, and how to make it a `tdv case`) and exits 1; bad input (the
 * scene, an unreadable initial mesh file or checkpoint) exits 2.
 * DIR/status says which, in one line.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "app.h"
#include "tdv/tdv_file.h"
#include "tdv/tdv_mesh_io.h"
#include "tdv/tdv_plot.h"
#include "tdv/tdv_render.h"
#include "tdv/tdv_scene.h"
#include "tdv/tdv_sim.h"
#include "tdv/tdv_version.h"

#define PATH_CAP 1200

/* A row of series.csv or events.csv is a few hundred bytes; flushed after
 * every row from an empty buffer this large, each row reaches the file in
 * one write(2), so no kill leaves a partial row. */
#define ROW_BUFFER (1 << 16)

typedef struct run_files {
  char dir[1024];
  FILE *series, *events;
  char series_buf[ROW_BUFFER], events_buf[ROW_BUFFER];
} run_files;

/* What a checkpoint keeps for this program besides the run's state: where
 * the two CSV files ended, and the last row (progress and picture title). */
typedef struct run_mark {
  int64_t series_bytes, events_bytes;
  tdv_sim_row row;
} run_mark;

static void path_in(const run_files *rf, const char *name, char *buf) {
  snprintf(buf, PATH_CAP, "%s/%s", rf->dir, name);
}

static tdv_status write_scene(const run_files *rf, const tdv_scene *sc, tdv_err *err) {
  char path[PATH_CAP];
  tdv_file_atomic af;
  tdv_status s;
  path_in(rf, "scene.ini", path);
  if ((s = tdv_file_atomic_open(&af, path, err)) != TDV_OK) return s;
  fprintf(af.fp, "; resolved scene of `tdv run %s`, tdv %s\n; units: time tau, tensions "
                 "dimensionless (mean edge 1 at t = 0), angles radians\n",
          sc->path, tdv_revision());
  s = tdv_scene_write(af.fp, sc, err);
  if (s != TDV_OK) {
    tdv_file_atomic_discard(&af);
    return s;
  }
  return tdv_file_atomic_commit(&af, err);
}

/* DIR/status: "<exit status> <what happened>", or "running ...". */
static void write_status(const run_files *rf, const char *fmt, ...) {
  char path[PATH_CAP];
  tdv_file_atomic af;
  va_list ap;
  path_in(rf, "status", path);
  if (tdv_file_atomic_open(&af, path, NULL) != TDV_OK) return;
  va_start(ap, fmt);
  vfprintf(af.fp, fmt, ap);
  va_end(ap);
  fputc('\n', af.fp);
  {
    tdv_err werr = {TDV_OK, NULL, 0, ""};
    if (tdv_file_atomic_commit(&af, &werr) != TDV_OK) fprintf(stderr, "tdv run: %s\n", werr.msg);
  }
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

/* The frame of step k, when k is on the frames' cadence. */
static tdv_status write_frame(const run_files *rf, const tdv_scene *sc, const tdv_sim *sim,
                              long k, const tdv_sim_row *row, tdv_err *err) {
  const long every = (long)sc->frames * sc->output_every;
  char name[64], title[128];
  if (!sc->frames || k % every != 0) return TDV_OK;
  snprintf(name, sizeof name, "frames/frame_%05ld.png", k / every);
  snprintf(title, sizeof title, "t = %.3f tau, mean q = %.3f, N = %.3f", row->t, row->q, row->N);
  return write_picture(rf, sim, name, title, err);
}

/* DIR/movie.mp4 from the frames, 10 a second, by ffmpeg (its messages in
   DIR/ffmpeg.log).  Not an error when ffmpeg is missing: the frames stay. */
static void make_movie(const run_files *rf) {
  char pattern[PATH_CAP], movie[PATH_CAP], log[PATH_CAP];
  int status = 0;
  pid_t pid;
  path_in(rf, "frames/frame_%05d.png", pattern);
  path_in(rf, "movie.mp4", movie);
  path_in(rf, "ffmpeg.log", log);
  pid = fork();
  if (pid == 0) {
    char *argv[] = {"ffmpeg", "-y", "-loglevel", "error", "-framerate", "10", "-i", pattern,
                    "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p", movie, NULL};
    FILE *f = freopen(log, "w", stderr);
    (void)f;
    execvp("ffmpeg", argv);
    _exit(127);
  }
  if (pid < 0 || waitpid(pid, &status, 0) < 0) {
    fprintf(stderr, "tdv run: cannot start ffmpeg: %s\n", strerror(errno));
    return;
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
    fprintf(stderr, "tdv run: ffmpeg is not installed; the frames are in %s/frames\n", rf->dir);
  else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    fprintf(stderr, "tdv run: ffmpeg failed (see %s); the frames are in %s/frames\n", log,
            rf->dir);
}

static tdv_status flushed(FILE *f, const char *name, tdv_err *err) {
  if (fflush(f) != 0 || ferror(f)) {
    snprintf(err->msg, sizeof err->msg, "cannot write %s: %s", name,
             errno ? strerror(errno) : "stream error");
    return TDV_EIO;
  }
  return TDV_OK;
}

static tdv_status measure_row(tdv_sim *sim, run_files *rf, tdv_sim_row *row, tdv_err *err) {
  tdv_status s = tdv_sim_measure(sim, row, err);
  if (s == TDV_OK) s = tdv_sim_row_write(rf->series, row, err);
  return s == TDV_OK ? flushed(rf->series, "series.csv", err) : s;
}

/* The T1s of the last step, one flushed row each. */
static tdv_status write_events(const tdv_sim *sim, run_files *rf, tdv_err *err) {
  tdv_idx n, i;
  const tdv_event *ev = tdv_sim_last_events(sim, &n);
  char line[1024];
  for (i = 0; i < n; i++) {
    size_t len = tdv_events_format(&ev[i], line, sizeof line);
    tdv_status s;
    if (len == 0 || fwrite(line, 1, len, rf->events) != len) {
      snprintf(err->msg, sizeof err->msg, "cannot write %.200s/events.csv: %s", rf->dir,
               len == 0 ? "row too long" : strerror(errno));
      return TDV_EIO;
    }
    if ((s = flushed(rf->events, "events.csv", err)) != TDV_OK) return s;
  }
  return TDV_OK;
}

static void progress(long step, long steps, const tdv_sim_row *row) {
  fprintf(stderr, "\rtdv run: step %ld/%ld  t = %.3f  q = %.4f  N = %.4f  T1s = %lld   ", step,
          steps, row->t, row->q, row->N, (long long)row->t1_total);
}

/* Open DIR/name for a fresh run (truncated, header written), or, resuming,
 * cut back to the bytes the checkpoint recorded and positioned there. */
static FILE *open_csv(const run_files *rf, const char *name, const char *header, char *buf,
                      int64_t resume_at, tdv_err *err) {
  char path[PATH_CAP];
  FILE *f;
  path_in(rf, name, path);
  f = fopen(path, resume_at >= 0 ? "r+" : "w");
  if (f && resume_at >= 0 &&
      (ftruncate(fileno(f), (off_t)resume_at) != 0 || fseek(f, 0, SEEK_END) != 0)) {
    fclose(f);
    f = NULL;
  }
  if (!f) {
    snprintf(err->msg, sizeof err->msg, "cannot write %.200s: %s", path, strerror(errno));
    return NULL;
  }
  setvbuf(f, buf, _IOFBF, ROW_BUFFER);
  if (resume_at < 0) fprintf(f, "%s\n", header);
  return f;
}

static int64_t bytes_of(FILE *f) { return f ? (int64_t)ftell(f) : 0; }

/* A stopped run: the state in final.mesh and the checkpoint. */
static tdv_status write_stop(tdv_sim *sim, run_files *rf, const tdv_sim_row *row,
                             tdv_err *err) {
  char path[PATH_CAP];
  run_mark mark;
  tdv_checkpoint_item extra[1];
  tdv_status s = tdv_sim_update_cells(sim, err);
  path_in(rf, "final.mesh", path);
  if (s == TDV_OK)
    s = tdv_mesh_io_write_path(path, tdv_sim_mesh(sim), tdv_sim_fields(sim),
                               tdv_sim_cell_vertices(sim), tdv_sim_ring(sim), tdv_revision(),
                               err);
  memset(&mark, 0, sizeof mark);
  mark.series_bytes = bytes_of(rf->series);
  mark.events_bytes = bytes_of(rf->events);
  mark.row = *row;
  extra[0] = (tdv_checkpoint_item){"run.mark", &mark, sizeof mark};
  path_in(rf, "checkpoint", path);
  if (s == TDV_OK) s = tdv_sim_checkpoint(sim, path, extra, 1, err);
  return s;
}

/* How a run ended, for the report: whether it was stopped by a signal, the step that failed, and whether final.mesh holds the last good
   state (and, when not, why). */
typedef struct run_outcome {
  int have_state;   /* the initial (or resumed) state was built */
  int stopped;      /* SIGINT or SIGTERM: the state is in the checkpoint */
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

/* The state to start from: the scene's initial condition, or, resuming,
   DIR/checkpoint (with this program's block: the CSV lengths, the row). */
static tdv_sim *start(const tdv_scene *sc, const tdv_geom *geo, run_files *rf, int resume,
                      run_mark *mark, tdv_err *err) {
  char path[PATH_CAP];
  tdv_checkpoint_item extra[1] = {{"run.mark", mark, sizeof *mark}};
  memset(mark, 0, sizeof *mark);
  mark->series_bytes = mark->events_bytes = -1;
  if (!resume) return tdv_sim_alloc(sc, geo, err);
  path_in(rf, "checkpoint", path);
  return tdv_sim_resume(sc, geo, path, extra, 1, err);
}

/* The input of a run, checked whole before anything in DIR changes: the
   state to start from (the initial condition built, a mesh file or the
   checkpoint read) and, for a fresh run, its first row measured (a patch
   too small to measure is the scene's fault, not the run's).  NULL with
   err filled, the message naming the scene's keys. */
static tdv_sim *prepare(const tdv_scene *sc, const tdv_geom *geo, run_files *rf, int resume,
                        run_mark *mark, tdv_err *err) {
  tdv_sim *sim = start(sc, geo, rf, resume, mark, err);
  tdv_status s = sim ? TDV_OK : err->code != TDV_OK ? err->code : TDV_EINTERNAL;
  /* A mesh file's errors name its path:line already, and a scene error
     found only with the mesh built (TDV_EPARSE: walls with no cell between
     them) its keys; the other failures are those of the [initial] keys. */
  const int wrap = !resume && s != TDV_EPARSE && (sim || sc->initial_kind != TDV_INITIAL_FILE);
  if (s == TDV_OK && !resume) s = tdv_sim_measure(sim, &mark->row, err);
  if (s != TDV_OK && wrap) {
    char why[sizeof err->msg], what[160];
    snprintf(why, sizeof why, "%s", err->msg);
    if (sc->initial_kind == TDV_INITIAL_FILE)
      snprintf(what, sizeof what, "file = %.100s", sc->file);
    else
      snprintf(what, sizeof what, "kind = %s, nx = %d, ny = %d",
               sc->initial_kind == TDV_INITIAL_HARD_DISKS ? "hard_disks" : "lattice", sc->nx,
               sc->ny);
    snprintf(err->msg, sizeof err->msg, "scene %.40s: [initial] %.120s: no patch to run: %.50s",
             sc->path, what, why);
  }
  if (s != TDV_OK) {
    tdv_sim_free(sim);
    err->code = s;
    return NULL;
  }
  return sim;
}

/* The run proper, fresh (resume = 0) or from DIR/checkpoint, from the
   state prepare() made; frees sim; returns the status of the first
   failure. */
static tdv_status run(const tdv_scene *sc, run_files *rf, tdv_sim *sim, int resume,
                      const run_mark *mark, long stop_after, run_outcome *out, tdv_err *err) {
  tdv_sim_row row;
  tdv_status s = TDV_OK, w;
  tdv_err werr = {0};
  char path[PATH_CAP], title[128];
  long k, steps = tdv_scene_steps(sc);
  int tty = isatty(STDERR_FILENO), measured = 0;

  out->have_state = 1;
  row = mark->row;
  out->good_steps = (long)tdv_sim_step_count(sim);
  measured = 1; /* the checkpoint's row, or the first row prepare() measured */
  rf->series = open_csv(rf, "series.csv", tdv_sim_row_header(sim), rf->series_buf,
                        mark->series_bytes, err);
  if (rf->series && sc->events)
    rf->events = open_csv(rf, "events.csv", tdv_events_header(), rf->events_buf,
                          mark->events_bytes, err);
  if (!rf->series || (sc->events && !rf->events)) s = TDV_EIO;
  if (s == TDV_OK && !resume) {
    s = tdv_sim_row_write(rf->series, &row, err);
    if (s == TDV_OK) s = flushed(rf->series, "series.csv", err);
    if (s == TDV_OK && sc->events) s = flushed(rf->events, "events.csv", err);
    if (s == TDV_OK && sc->pictures) {
      snprintf(title, sizeof title, "t = 0 tau, mean q = %.3f, N = %.3f", row.q, row.N);
      s = write_picture(rf, sim, "first.png", title, err);
    }
  }
  if (s == TDV_OK && sc->frames) {
    path_in(rf, "frames", path);
    s = tdv_app_mkdir(path, err);
    if (s == TDV_OK && !resume) s = write_frame(rf, sc, sim, 0, &row, err);
  }
  for (k = out->good_steps + 1; s == TDV_OK && k <= steps; k++) {
    if (tdv_app_stop_signal()) {
      out->stopped = 1;
      break;
    }
    s = tdv_sim_step(sim, err);
    if (s != TDV_OK) {
      out->failed_step = k;
      break;
    }
    out->good_steps = k;
    if (sc->events) s = write_events(sim, rf, err);
    measured = k % sc->output_every == 0 || k == steps;
    if (s == TDV_OK && measured) s = measure_row(sim, rf, &row, err);
    if (s == TDV_OK && measured) s = write_frame(rf, sc, sim, k, &row, err);
    if (tty && (k % 10 == 0 || k == steps)) progress(k, steps, &row);
    /* The hook of --stop-after: the signal path itself, at an exact step. */
    if (k == stop_after) raise(SIGTERM);
  }
  if (tty) fputc('\n', stderr);
  if (out->stopped && s == TDV_OK) {
    s = write_stop(sim, rf, &row, err);
  } else if (rf->series) {
    w = write_final(sc, rf, sim, s == TDV_OK && measured, &row, out, &werr);
    if (s == TDV_OK && w != TDV_OK) {
      *err = werr;
      s = w;
    } else if (!out->state_written) {
      out->write_err = werr;
    }
    path_in(rf, "checkpoint", path); /* a finished or failed run has nothing to resume */
    remove(path);
  }
  if (rf->events && fclose(rf->events) != 0 && s == TDV_OK) {
    snprintf(err->msg, sizeof err->msg, "cannot write %.200s/events.csv: %s", rf->dir,
             strerror(errno));
    s = TDV_EIO;
  }
  if (rf->series && fclose(rf->series) != 0 && s == TDV_OK) {
    snprintf(err->msg, sizeof err->msg, "cannot write %.200s/series.csv: %s", rf->dir,
             strerror(errno));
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

/* The options of run besides those of tdv_app_parse_args: --resume DIR
 * (which replaces SCENE and --out) and --stop-after STEP.  The others are
 * copied to rest[*nrest] (rest[0] = argv[0]).  0 or the exit code 2. */
static int parse_run_options(int argc, char **argv, const char **resume, long *stop_after,
                             char **rest, int *nrest) {
  int i;
  *resume = NULL;
  *stop_after = -1;
  *nrest = 0;
  rest[(*nrest)++] = argv[0];
  for (i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--resume") || !strcmp(argv[i], "--stop-after")) {
      char *end;
      if (i + 1 >= argc) return tdv_app_usage("run", "--resume and --stop-after need a value");
      if (argv[i][2] == 'r') {
        *resume = argv[++i];
        continue;
      }
      errno = 0;
      *stop_after = strtol(argv[++i], &end, 10);
      if (*end || end == argv[i] || errno || *stop_after < 0)
        return tdv_app_usage("run", "--stop-after needs a step number >= 0");
    } else {
      rest[(*nrest)++] = argv[i];
    }
  }
  if (*resume && *nrest > 1)
    return tdv_app_usage("run", "--resume DIR takes no SCENE, --out or --set");
  return 0;
}

int tdv_cmd_run(int argc, char **argv) {
  tdv_app_args a;
  tdv_scene sc = tdv_scene_default();
  tdv_err err = {0};
  static run_files rf; /* the row buffers are large */
  run_outcome out;
  run_mark mark;
  tdv_geom geo;
  tdv_sim *sim;
  const char *resume;
  char **rest = calloc((size_t)argc + 1, sizeof *rest), scene_path[PATH_CAP];
  long stop_after;
  tdv_status s;
  int i, nrest = 0, rc;
  if (!rest) return TDV_EXIT_FAILED;
  rc = parse_run_options(argc, argv, &resume, &stop_after, rest, &nrest);
  memset(&a, 0, sizeof a);
  if (!rc && !resume) rc = tdv_app_parse_args(nrest, rest, 0, &a);
  free(rest);
  if (rc) return rc;
  memset(&rf, 0, sizeof rf);
  memset(&out, 0, sizeof out);
  if (resume ? strlen(resume) > TDV_APP_OUT_CHARS : 0) {
    fprintf(stderr, "tdv run: --resume: a folder name of %zu characters; at most %d\n",
            strlen(resume), TDV_APP_OUT_CHARS);
    return TDV_EXIT_USAGE;
  }
  if (resume) {
    snprintf(rf.dir, sizeof rf.dir, "%s", resume);
    snprintf(scene_path, sizeof scene_path, "%s/scene.ini", resume);
    a.scene = scene_path;
  } else if (a.out) {
    snprintf(rf.dir, sizeof rf.dir, "%s", a.out);
  } else if (tdv_app_default_out(a.scene, rf.dir, sizeof rf.dir) != 0) {
    fprintf(stderr, "tdv run: %s: the default output folder runs/NAME is too long; give --out\n",
            a.scene);
    return TDV_EXIT_USAGE;
  }
  s = tdv_scene_load(a.scene, &sc, &err);
  for (i = 0; s == TDV_OK && i < a.nsets; i++) s = tdv_scene_set(&sc, a.sets[i], &err);
  if (s == TDV_OK) s = tdv_scene_finish(&sc, &err);
  if (s != TDV_OK) {
    tdv_app_report("run", s, &err);
    return tdv_app_exit_code(s, 1);
  }
  if (resume) {
    char path[PATH_CAP];
    path_in(&rf, "checkpoint", path);
    if (access(path, R_OK) != 0) {
      fprintf(stderr, "tdv run: %s: no checkpoint to resume from (DIR/status says how the run "
                      "ended)\n", path);
      return TDV_EXIT_USAGE;
    }
  }
  /* A stop asked for from here on ends the run resumably, even one that
     arrives while the input is checked (a sweep stopped as it starts). */
  tdv_app_catch_stop();
  /* The whole input is checked before DIR is touched: a bad initial
     condition leaves an old run's files as they were. */
  tdv_geom_cgal(&geo, (tdv_predicates)sc.predicates, (tdv_constructions)sc.constructions);
  sim = prepare(&sc, &geo, &rf, resume != NULL, &mark, &err);
  if (!sim) {
    tdv_app_report("run", err.code, &err);
    return tdv_app_exit_code(err.code, 1);
  }
  s = tdv_app_claim_out(rf.dir, &err);
  if (s == TDV_OK && !resume) s = write_scene(&rf, &sc, &err);
  if (s != TDV_OK) {
    tdv_sim_free(sim);
    tdv_app_report("run", s, &err);
    return s == TDV_EPARSE ? TDV_EXIT_USAGE : TDV_EXIT_FAILED;
  }
  write_status(&rf, "running");
  s = run(&sc, &rf, sim, resume != NULL, &mark, stop_after, &out, &err);
  if (s != TDV_OK) {
    rc = TDV_EXIT_FAILED; /* the input was good: every failure now is the run's */
    tdv_app_report("run", s, &err);
    if (out.have_state) report_state(&rf, &out);
    write_status(&rf, "%d %s", rc, err.msg[0] ? err.msg : tdv_strerror(s));
    return rc;
  }
  if (out.stopped) {
    char what[256];
    snprintf(what, sizeof what, "stopped by signal %d after step %ld of %ld; resume with "
             "`tdv run --resume %.100s`", tdv_app_stop_signal(), out.good_steps,
             tdv_scene_steps(&sc), rf.dir);
    write_status(&rf, "%d %s", TDV_EXIT_STOPPED, what);
    fprintf(stderr, "tdv run: %s\n", what);
    return TDV_EXIT_STOPPED;
  }
  if (sc.pictures) {
    char csv[PATH_CAP], png[PATH_CAP], title[PATH_CAP + 64];
    path_in(&rf, "series.csv", csv);
    path_in(&rf, "series.png", png);
    snprintf(title, sizeof title, "%.200s: %ld steps", a.scene, out.good_steps);
    s = tdv_plot_series_png(csv, png, title, &err);
    if (s != TDV_OK) {
      tdv_app_report("run", s, &err);
      write_status(&rf, "%d %s", TDV_EXIT_FAILED, err.msg);
      return TDV_EXIT_FAILED;
    }
  }
  if (sc.frames) make_movie(&rf);
  write_status(&rf, "%d finished after %ld steps", TDV_EXIT_OK, out.good_steps);
  fprintf(stderr, "tdv run: wrote %s/{scene.ini,series.csv,final.mesh%s%s}\n", rf.dir,
          sc.events ? ",events.csv" : "", sc.pictures ? ",first.png,final.png,series.png" : "");
  return TDV_EXIT_OK;
}
