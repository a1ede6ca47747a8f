/*
 * cmd_sweep.c -- `tdv sweep SWEEP --out DIR [--engine local|slurm] [--jobs
 * N] [--no-wait]`: every run of a sweep file (tdv_sweep.h) into
 * DIR/runs/<run>/, then DIR/summary.csv, one row per run, and DIR/sweep.ini,
 * the sweep file as given (what `tdv report DIR` reads its [report] from).
 *
 * Each run's folder says where it is: DIR/runs/<run>/status (written by
 * `tdv run`) reads "0 ..." for a finished run, "3 ..." for a stopped one
 * (resumable from its checkpoint), anything else for a failed or killed
 * one.  So a sweep run again skips what finished, resumes what stopped
 * and redoes what failed, on either engine, and a killed sweep loses
 * nothing that had finished.  A folder whose scene is not the point's
 * (another sweep file into the same DIR) is refused, exit 2.
 *
 * Exit status: 0 every run finished; 1 a run failed or a point's scene is
 * invalid (summary.csv names it; the other runs went on); 2 bad usage or
 * a bad sweep file (file:line and key); 3 runs stopped or still queued
 * (run tdv sweep again).  --no-wait (slurm) returns 0 after submitting.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "app.h"
#include "sweep_engine.h"
#include "tdv/tdv_file.h"
#include "tdv/tdv_sweep.h"
#include "tdv/tdv_version.h"

typedef struct sweep_args {
  const char *file, *out;
  int slurm, jobs, no_wait;
} sweep_args;

static int parse_args(int argc, char **argv, sweep_args *a) {
  memset(a, 0, sizeof a[0]);
  a->jobs = (int)sysconf(_SC_NPROCESSORS_ONLN);
  if (a->jobs < 1) a->jobs = 1;
  for (int i = 1; i < argc; i++) {
    const char *arg = argv[i];
    int has_value = i + 1 < argc;
    if (!strcmp(arg, "--out") && has_value) {
      a->out = argv[++i];
    } else if (!strcmp(arg, "--engine") && has_value) {
      const char *e = argv[++i];
      if (strcmp(e, "local") && strcmp(e, "slurm"))
        return tdv_app_usage("sweep", "--engine is local or slurm");
      a->slurm = !strcmp(e, "slurm");
    } else if (!strcmp(arg, "--jobs") && has_value) {
      char *end;
      long n = strtol(argv[++i], &end, 10);
      if (*end || n < 1 || n > 4096) return tdv_app_usage("sweep", "--jobs needs 1..4096");
      a->jobs = (int)n;
    } else if (!strcmp(arg, "--no-wait")) {
      a->no_wait = 1;
    } else if (arg[0] == '-') {
      char what[128];
      snprintf(what, sizeof what, "unknown option or missing value: '%.60s'", arg);
      return tdv_app_usage("sweep", what);
    } else if (!a->file) {
      a->file = arg;
    } else {
      return tdv_app_usage("sweep", "one SWEEP file only");
    }
  }
  if (!a->file) return tdv_app_usage("sweep", "missing SWEEP");
  if (!a->out) return tdv_app_usage("sweep", "missing --out DIR");
  if (a->no_wait && !a->slurm) return tdv_app_usage("sweep", "--no-wait needs --engine slurm");
  return 0;
}

/* What a run's folder says. */
typedef enum run_state { ST_NEW, ST_FINISHED, ST_STOPPED, ST_FAILED, ST_INVALID } run_state;

/* The first line of path into line[cap] ("" when unreadable). */
static void first_line(const char *path, char *line, size_t cap) {
  FILE *f = fopen(path, "r");
  line[0] = '\0';
  if (f) {
    if (!fgets(line, (int)cap, f)) line[0] = '\0';
    fclose(f);
  }
  line[strcspn(line, "\n")] = '\0';
}

/* The state and message of run dir: its status file ("<code> <message>");
 * a run still "running" with a checkpoint was killed while resuming, and
 * resumes again from that checkpoint. */
static run_state state_of(const char *dir, int *code, char *msg, size_t cap) {
  char path[SWEEP_PATH_MAX + 32], line[512];
  char *end;
  long c;
  snprintf(path, sizeof path, "%s/status", dir);
  first_line(path, line, sizeof line);
  *code = -1;
  snprintf(msg, cap, "not run yet");
  if (!line[0]) return ST_NEW;
  c = strtol(line, &end, 10);
  snprintf(path, sizeof path, "%s/checkpoint", dir);
  if (end == line) {
    int resumable = access(path, R_OK) == 0;
    snprintf(msg, cap, "no exit status: the run was killed (%s)",
             resumable ? "resumable from its checkpoint" : "it starts again");
    return resumable ? ST_STOPPED : ST_FAILED;
  }
  *code = (int)c;
  snprintf(msg, cap, "%s", *end == ' ' ? end + 1 : end);
  return c == TDV_EXIT_OK ? ST_FINISHED : c == TDV_EXIT_STOPPED ? ST_STOPPED : ST_FAILED;
}

/* The resolved text of a scene (tdv_scene_write) into a new buffer. */
static char *scene_text(const tdv_scene *sc) {
  char *text = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&text, &len);
  if (!f) return NULL;
  tdv_status s = tdv_scene_write(f, sc, NULL);
  fclose(f);
  if (s != TDV_OK) {
    free(text);
    return NULL;
  }
  return text;
}

/* 1 when dir/scene.ini exists and resolves to another scene than run's. */
static int other_scene(const char *dir, const tdv_sweep_run *run) {
  char path[SWEEP_PATH_MAX + 32];
  tdv_scene sc = tdv_scene_default();
  char *a, *b;
  int differ;
  snprintf(path, sizeof path, "%s/scene.ini", dir);
  if (access(path, F_OK) != 0) return 0;
  if (tdv_scene_load(path, &sc, NULL) != TDV_OK || tdv_scene_finish(&sc, NULL) != TDV_OK)
    return 1;
  a = scene_text(&sc);
  b = scene_text(&run->scene);
  differ = !a || !b || strcmp(a, b) != 0;
  free(a);
  free(b);
  return differ;
}

/* The point's scene into dir/scene.ini, for a fresh start. */
static tdv_status write_point_scene(const char *dir, const tdv_sweep *sw,
                                    const tdv_sweep_run *run, tdv_err *err) {
  char path[SWEEP_PATH_MAX + 32];
  tdv_file_atomic af;
  tdv_status s = tdv_app_mkdir(dir, err);
  snprintf(path, sizeof path, "%s/scene.ini", dir);
  if (s == TDV_OK) s = tdv_file_atomic_open(&af, path, err);
  if (s != TDV_OK) return s;
  fprintf(af.fp, "; run %s (point %s, replicate %d, seed %d) of sweep %s, tdv %s\n",
          run->name, run->point_name, run->replicate, run->seed, tdv_sweep_path(sw),
          tdv_revision());
  s = tdv_scene_write(af.fp, &run->scene, err);
  if (s != TDV_OK) {
    tdv_file_atomic_discard(&af);
    return s;
  }
  return tdv_file_atomic_commit(&af, err);
}

/* The tasks of the runs that need work; *n their count.  Returns 0, or
 * the exit code 2 (a folder of another sweep) or 1. */
static int plan(const tdv_sweep *sw, const char *out, sweep_task *tasks, int *n) {
  tdv_err err = {0};
  *n = 0;
  for (int i = 0; i < tdv_sweep_runs(sw); i++) {
    tdv_sweep_run run;
    sweep_task *t = &tasks[*n];
    char msg[512];
    int code;
    run_state st;
    tdv_sweep_run_at(sw, i, &run, NULL);
    if (!run.ok) continue;
    snprintf(t->dir, sizeof t->dir, "%s/runs/%s", out, run.name);
    snprintf(t->name, sizeof t->name, "%s", run.name);
    if (other_scene(t->dir, &run)) {
      fprintf(stderr, "tdv sweep: %s/scene.ini is not the scene of run %s of %s; use another "
                      "--out or remove the folder\n", t->dir, run.name, tdv_sweep_path(sw));
      return TDV_EXIT_USAGE;
    }
    st = state_of(t->dir, &code, msg, sizeof msg);
    if (st == ST_FINISHED) continue;
    t->resume = st == ST_STOPPED;
    if (!t->resume && write_point_scene(t->dir, sw, &run, &err) != TDV_OK) {
      tdv_app_report("sweep", err.code, &err);
      return TDV_EXIT_FAILED;
    }
    (*n)++;
  }
  return 0;
}

void sweep_task_argv(const sweep_task *t, const char *exe, char *scene, char *argv[6]) {
  argv[0] = (char *)exe;
  argv[1] = "run";
  if (t->resume) {
    argv[2] = "--resume";
    argv[3] = (char *)t->dir;
    argv[4] = NULL;
  } else {
    snprintf(scene, SWEEP_FILE_PATH_MAX, "%s/scene.ini", t->dir);
    argv[2] = scene;
    argv[3] = "--out";
    argv[4] = (char *)t->dir;
  }
  argv[5] = NULL;
}

/* The sweep file, byte for byte, into DIR/sweep.ini. */
static int copy_sweep_file(const char *file, const char *out) {
  char path[SWEEP_PATH_MAX + 32], buf[4096];
  tdv_file_atomic af;
  tdv_err err = {0};
  size_t n;
  int ok = 1;
  FILE *in = fopen(file, "rb");
  if (!in) {
    fprintf(stderr, "tdv sweep: cannot open %s: %s\n", file, strerror(errno));
    return TDV_EXIT_FAILED;
  }
  snprintf(path, sizeof path, "%s/sweep.ini", out);
  if (tdv_file_atomic_open(&af, path, &err) != TDV_OK) {
    fclose(in);
    tdv_app_report("sweep", err.code, &err);
    return TDV_EXIT_FAILED;
  }
  while (ok && (n = fread(buf, 1, sizeof buf, in)) > 0) ok = fwrite(buf, 1, n, af.fp) == n;
  ok = ok && !ferror(in);
  fclose(in);
  if (!ok) {
    tdv_file_atomic_discard(&af);
    fprintf(stderr, "tdv sweep: cannot copy %s to %s\n", file, path);
    return TDV_EXIT_FAILED;
  }
  if (tdv_file_atomic_commit(&af, &err) != TDV_OK) {
    tdv_app_report("sweep", err.code, &err);
    return TDV_EXIT_FAILED;
  }
  return 0;
}

/* Failed runs named on stderr, at most. */
#define SWEEP_LISTED 20

/* DIR/summary.csv from every run's folder; counts of failed (or invalid,
 * the first SWEEP_LISTED named on stderr) and of unfinished runs. */
static int write_summary(const tdv_sweep *sw, const char *out, int *failed, int *unfinished) {
  char path[SWEEP_PATH_MAX + 32];
  tdv_file_atomic af;
  tdv_err err = {0};
  tdv_status s;
  *failed = *unfinished = 0;
  snprintf(path, sizeof path, "%s/summary.csv", out);
  s = tdv_file_atomic_open(&af, path, &err);
  if (s == TDV_OK) s = tdv_sweep_summary_header(af.fp, sw, &err);
  for (int i = 0; s == TDV_OK && i < tdv_sweep_runs(sw); i++) {
    tdv_sweep_run run;
    tdv_sweep_stats stats;
    char dir[SWEEP_PATH_MAX], msg[512], series[SWEEP_PATH_MAX + 32];
    int code = TDV_EXIT_USAGE;
    run_state st = ST_INVALID;
    tdv_sweep_run_at(sw, i, &run, NULL);
    snprintf(dir, sizeof dir, "%s/runs/%s", out, run.name);
    if (run.ok) st = state_of(dir, &code, msg, sizeof msg);
    else snprintf(msg, sizeof msg, "invalid scene: %s", run.why);
    if (st == ST_FINISHED) {
      tdv_err serr = {0};
      snprintf(series, sizeof series, "%s/series.csv", dir);
      if (tdv_sweep_series_stats(series, tdv_sweep_late(sw), &stats, &serr) != TDV_OK) {
        st = ST_FAILED;
        code = TDV_EXIT_FAILED;
        snprintf(msg, sizeof msg, "%s", serr.msg);
      }
    }
    if ((st == ST_FAILED || st == ST_INVALID) && (*failed)++ < SWEEP_LISTED)
      fprintf(stderr, "tdv sweep: run %s failed (status %d): %s\n", run.name, code, msg);
    *unfinished += st == ST_NEW || st == ST_STOPPED;
    s = tdv_sweep_summary_row(af.fp, sw, &run, code, msg, st == ST_FINISHED ? &stats : NULL,
                              &err);
  }
  if (s == TDV_OK) s = tdv_file_atomic_commit(&af, &err);
  else tdv_file_atomic_discard(&af);
  if (s != TDV_OK) {
    tdv_app_report("sweep", s, &err);
    return TDV_EXIT_FAILED;
  }
  return 0;
}

/* This program's own path, for the children and the job script. */
static int self_path(char *exe, size_t cap) {
  ssize_t n = readlink("/proc/self/exe", exe, cap - 1);
  if (n <= 0) return 0;
  exe[n] = '\0';
  return 1;
}

/* What the engine made of the planned tasks. */
typedef enum outcome {
  DONE,          /* every task ran (each run's status says how) */
  STOPPED,       /* a signal ended the sweep, or the wait, early */
  SUBMITTED,     /* --no-wait: the job is queued */
  ENGINE_FAILED  /* sbatch refused the job (said on stderr) */
} outcome;

static outcome execute(const sweep_args *a, const tdv_sweep *sw, const sweep_task *tasks, int n,
                       const char *exe, int tty) {
  char jobid[64];
  if (n == 0) return DONE;
  if (!a->slurm) return sweep_local_run(tasks, n, a->jobs, exe, tty) ? STOPPED : DONE;
  if (sweep_slurm_submit(tasks, n, sw, a->out, exe, jobid)) return ENGINE_FAILED;
  fprintf(stderr, "tdv sweep: submitted %d runs as Slurm job %s\n", n, jobid);
  if (a->no_wait) return SUBMITTED;
  return sweep_slurm_wait(jobid, tty) ? STOPPED : DONE;
}

int tdv_cmd_sweep(int argc, char **argv) {
  sweep_args a;
  tdv_sweep *sw;
  tdv_err err = {0};
  sweep_task *tasks;
  char exe[SWEEP_PATH_MAX], runs[SWEEP_PATH_MAX + 8], jobid[64];
  int rc = parse_args(argc, argv, &a), n = 0, failed = 0, unfinished = 0, total;
  int tty = isatty(STDERR_FILENO);
  outcome out = DONE;
  if (rc) return rc;
  if (!(sw = tdv_sweep_load(a.file, &err))) {
    tdv_app_report("sweep", err.code, &err);
    return tdv_app_exit_code(err.code, 1);
  }
  snprintf(runs, sizeof runs, "%s/runs", a.out);
  if (!self_path(exe, sizeof exe) || tdv_app_mkdir(runs, &err) != TDV_OK ||
      !(tasks = calloc((size_t)tdv_sweep_runs(sw), sizeof *tasks))) {
    if (err.msg[0]) tdv_app_report("sweep", TDV_EIO, &err);
    tdv_sweep_free(sw);
    return TDV_EXIT_FAILED;
  }
  tdv_app_catch_stop();
  /* A job of an earlier invocation still queued: wait for it first. */
  if (a.slurm && sweep_slurm_pending(a.out, jobid)) {
    fprintf(stderr, "tdv sweep: Slurm job %s of %s is still queued\n", jobid, a.out);
    out = a.no_wait ? SUBMITTED : sweep_slurm_wait(jobid, tty) ? STOPPED : DONE;
  }
  if (out == DONE) rc = plan(sw, a.out, tasks, &n);
  if (out == DONE && rc == 0) rc = copy_sweep_file(a.file, a.out);
  if (out == DONE && rc == 0) {
    int resumed = 0;
    for (int i = 0; i < n; i++) resumed += tasks[i].resume;
    fprintf(stderr, "tdv sweep: %d of %d runs to do (%d resumed)\n", n, tdv_sweep_runs(sw),
            resumed);
    out = execute(&a, sw, tasks, n, exe, tty);
  }
  free(tasks);
  if (rc == 0 && out != ENGINE_FAILED) rc = write_summary(sw, a.out, &failed, &unfinished);
  total = tdv_sweep_runs(sw);
  tdv_sweep_free(sw);
  if (rc) return rc;
  if (out == ENGINE_FAILED) return TDV_EXIT_FAILED;
  if (out == SUBMITTED) return TDV_EXIT_OK;
  fprintf(stderr, "tdv sweep: %d runs, %d failed, %d unfinished; wrote %s/summary.csv\n",
          total, failed, unfinished, a.out);
  if (failed) return TDV_EXIT_FAILED;
  return unfinished || out == STOPPED ? TDV_EXIT_STOPPED : TDV_EXIT_OK;
}
