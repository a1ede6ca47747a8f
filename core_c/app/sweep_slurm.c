/*
 * sweep_slurm.c -- the Slurm engine of `tdv sweep`: the runs that need
 * work as one sbatch job array (DIR/slurm/sweep.sbatch, one array task a
 * run, each task exec'ing `tdv run` so that the time limit's SIGTERM
 * reaches it and it stops resumably), submitted with sbatch and waited
 * for with squeue (sweep_engine.h).  The job id is kept in DIR/slurm/job,
 * so a later `tdv sweep` waits for a job still queued before it plans.
 */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "app.h"
#include "sweep_engine.h"
#include "tdv/tdv_file.h"
#include "tdv/tdv_version.h"

/* How often squeue is asked while waiting. */
#define WAIT_POLL_S 1

/* text as one single-quoted shell word ('\'' for a quote). */
static void put_word(FILE *f, const char *text) {
  fputc('\'', f);
  for (const char *p = text; *p; p++)
    if (*p == '\'') fputs("'\\''", f);
    else fputc(*p, f);
  fputc('\'', f);
}

/* The extra options, one #SBATCH line from each token that starts with
   '-' up to the next ("-p debug" stays one line). */
static void put_options(FILE *f, const char *options) {
  const char *p = options;
  int open = 0;
  while (*p) {
    size_t n;
    while (*p == ' ' || *p == '\t') p++;
    if (!*p) break;
    n = strcspn(p, " \t");
    if (*p == '-' || !open) fputs(open ? "\n#SBATCH " : "#SBATCH ", f);
    else fputc(' ', f);
    fwrite(p, 1, n, f);
    open = 1;
    p += n;
  }
  if (open) fputc('\n', f);
}

static int write_script(const char *path, const sweep_task *tasks, int n, const tdv_sweep *sw,
                        const char *out, const char *exe) {
  const tdv_sweep_slurm *o = tdv_sweep_slurm_opts(sw);
  char cwd[SWEEP_PATH_MAX], scene[SWEEP_FILE_PATH_MAX], *argv[6];
  tdv_file_atomic af;
  tdv_err err = {0};
  if (!getcwd(cwd, sizeof cwd) || tdv_file_atomic_open(&af, path, &err) != TDV_OK) {
    fprintf(stderr, "tdv sweep: cannot write %s\n", path);
    return 1;
  }
  fprintf(af.fp, "#!/bin/sh\n# The runs of `tdv sweep %s --out %s` that need work, one array "
                 "task a run (tdv %s).\n",
          tdv_sweep_path(sw), out, tdv_revision());
  fprintf(af.fp, "#SBATCH --job-name=tdv-sweep\n#SBATCH --array=0-%d\n#SBATCH --chdir=%s\n"
                 "#SBATCH --output=%s/slurm/task-%%a.out\n#SBATCH --time=%s\n#SBATCH --mem=%s\n"
                 "#SBATCH --cpus-per-task=%d\n",
          n - 1, cwd, out, o->time, o->mem, o->cpus_per_task);
  put_options(af.fp, o->options);
  fputs("case \"$SLURM_ARRAY_TASK_ID\" in\n", af.fp);
  for (int i = 0; i < n; i++) {
    char log[SWEEP_FILE_PATH_MAX];
    sweep_task_argv(&tasks[i], exe, scene, argv);
    fprintf(af.fp, "%d) exec", i);
    for (int k = 0; argv[k]; k++) {
      fputc(' ', af.fp);
      put_word(af.fp, argv[k]);
    }
    snprintf(log, sizeof log, "%s/run.log", tasks[i].dir);
    fputs(" >>", af.fp);
    put_word(af.fp, log);
    fputs(" 2>&1 ;;\n", af.fp);
  }
  fputs("esac\necho \"tdv sweep: no run for array task $SLURM_ARRAY_TASK_ID\" >&2\nexit 2\n",
        af.fp);
  if (tdv_file_atomic_commit(&af, &err) != TDV_OK) {
    fprintf(stderr, "tdv sweep: %s\n", err.msg);
    return 1;
  }
  return 0;
}

/* Run a command, its first output line into line[cap]; its exit status. */
static int command(const char *cmd, char *line, size_t cap) {
  FILE *p = popen(cmd, "r");
  int rc;
  line[0] = '\0';
  if (!p) return -1;
  if (!fgets(line, (int)cap, p)) line[0] = '\0';
  while (fgetc(p) != EOF) continue;
  rc = pclose(p);
  line[strcspn(line, "\n")] = '\0';
  return rc;
}

int sweep_slurm_submit(const sweep_task *tasks, int n, const tdv_sweep *sw, const char *out,
                       const char *exe, char *jobid) {
  char dir[SWEEP_PATH_MAX + 16], script[SWEEP_PATH_MAX + 32], cmd[2 * SWEEP_PATH_MAX],
      line[256];
  tdv_err err = {0};
  FILE *f;
  snprintf(dir, sizeof dir, "%s/slurm", out);
  snprintf(script, sizeof script, "%s/sweep.sbatch", dir);
  if (tdv_app_mkdir(dir, &err) != TDV_OK) {
    tdv_app_report("sweep", TDV_EIO, &err);
    return 1;
  }
  if (write_script(script, tasks, n, sw, out, exe)) return 1;
  snprintf(cmd, sizeof cmd, "sbatch --parsable '%s' 2>&1", script);
  if (command(cmd, line, sizeof line) != 0 || !line[0] || line[0] < '0' || line[0] > '9') {
    fprintf(stderr, "tdv sweep: sbatch failed: %s\n", line[0] ? line : "(no output; is Slurm "
                    "installed and running? scripts/slurm-start starts one on this machine)");
    return 1;
  }
  line[strcspn(line, ";")] = '\0'; /* "<job id>;<cluster>" */
  snprintf(jobid, 64, "%.63s", line);
  snprintf(cmd, sizeof cmd, "%s/job", dir);
  if ((f = fopen(cmd, "w"))) {
    fprintf(f, "%s\n", jobid);
    fclose(f);
  }
  return 0;
}

/* Tasks of job jobid still in the queue (-1 when squeue fails). */
static int queued(const char *jobid, int *running) {
  char cmd[128], line[256];
  FILE *p;
  int n = 0;
  *running = 0;
  snprintf(cmd, sizeof cmd, "squeue -h -j '%s' -o '%%T' 2>/dev/null", jobid);
  if (!(p = popen(cmd, "r"))) return -1;
  while (fgets(line, sizeof line, p)) {
    n++;
    *running += !strncmp(line, "RUNNING", 7) || !strncmp(line, "COMPLETING", 10);
  }
  /* squeue fails for a job it has forgotten (it left the queue). */
  return pclose(p) == 0 ? n : 0;
}

int sweep_slurm_pending(const char *out, char *jobid) {
  char path[SWEEP_PATH_MAX + 16];
  FILE *f;
  int running;
  snprintf(path, sizeof path, "%s/slurm/job", out);
  if (!(f = fopen(path, "r"))) return 0;
  if (!fgets(jobid, 64, f)) jobid[0] = '\0';
  fclose(f);
  jobid[strcspn(jobid, "\n")] = '\0';
  return jobid[0] && queued(jobid, &running) > 0;
}

int sweep_slurm_wait(const char *jobid, int tty) {
  const struct timespec poll = {WAIT_POLL_S, 0};
  int running, n;
  while ((n = queued(jobid, &running)) > 0) {
    if (tty) fprintf(stderr, "\rtdv sweep: Slurm job %s: %d tasks queued, %d running   ", jobid,
                     n, running);
    if (tdv_app_stop_signal()) {
      fprintf(stderr, "\ntdv sweep: not waiting; Slurm job %s goes on: run tdv sweep again to "
                      "collect it\n", jobid);
      return 1;
    }
    nanosleep(&poll, NULL);
  }
  if (tty) fputc('\n', stderr);
  return 0;
}
