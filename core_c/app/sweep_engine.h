/*
 * sweep_engine.h -- what cmd_sweep.c hands its engines: the runs that need
 * work, each as the `tdv run` command that does it, and how the engines
 * report back (each run's own DIR/status file, read afterwards).
 *   sweep_local.c   N child processes of this program at once
 *   sweep_slurm.c   one sbatch job array, waited for with squeue
 */
#ifndef TDV_SWEEP_ENGINE_H
#define TDV_SWEEP_ENGINE_H

#include "tdv/tdv_sweep.h"

#define SWEEP_PATH_MAX 1200
#define SWEEP_FILE_PATH_MAX (SWEEP_PATH_MAX + 32) /* a file in a run folder */

/** One run to do: `tdv run --resume DIR` or `tdv run DIR/scene.ini --out
 *  DIR` (its scene.ini already written). */
typedef struct sweep_task {
  char name[48];            /* the run's name, "p03_r1" */
  char dir[SWEEP_PATH_MAX]; /* DIR/runs/<name> */
  int resume;
} sweep_task;

/** The argument vector of task t for the program at exe: {exe, "run", ...,
 *  NULL} into argv[6], pointing into t and scene[SWEEP_FILE_PATH_MAX]. */
void sweep_task_argv(const sweep_task *t, const char *exe, char *scene, char *argv[6]);

/** Run the n tasks, at most jobs at once, each as a child process of exe
 *  with its stdout and stderr in DIR/run.log; progress on stderr when tty.
 *  SIGINT or SIGTERM stop the sweep: the running children get SIGTERM
 *  (and stop resumably), no new one starts.  Returns 1 when stopped so,
 *  else 0 (the children's outcomes are in their status files). */
int sweep_local_run(const sweep_task *tasks, int n, int jobs, const char *exe, int tty);

/** The Slurm engine.  Submit the n tasks as one job array (script
 *  out/slurm/sweep.sbatch, job id written to out/slurm/job and into
 *  jobid[64]); 0, or the exit code 1 with a message on stderr. */
int sweep_slurm_submit(const sweep_task *tasks, int n, const tdv_sweep *sw, const char *out,
                       const char *exe, char *jobid);

/** The job id of out/slurm/job when that job still has tasks in the
 *  queue (into jobid[64]): 1; else 0. */
int sweep_slurm_pending(const char *out, char *jobid);

/** Wait until job jobid has left the queue (squeue every second),
 *  progress on stderr when tty.  1 when SIGINT or SIGTERM ended the wait
 *  early (the job goes on), else 0. */
int sweep_slurm_wait(const char *jobid, int tty);

#endif /* TDV_SWEEP_ENGINE_H */
