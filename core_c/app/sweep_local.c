/*
 * sweep_local.c -- the local engine of `tdv sweep`: the runs as child
 * processes of this same program, at most N at once, each writing its own
 * folder (sweep_engine.h).  A stop (SIGINT, SIGTERM) reaches the running
 * children as SIGTERM, so they checkpoint; the next sweep resumes them.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "app.h"
#include "sweep_engine.h"

/* How often the engine looks for finished children and for a stop: the
 * next run starts half of it late on average, so it is short; 200
 * wake-ups a second cost no measurable time. */
#define POLL_NS 5000000L

/* Start task t as a child of exe, its output in DIR/run.log (appended: a
 * resumed run adds to the log of its first part).  -1 on failure. */
static pid_t start(const sweep_task *t, const char *exe) {
  char scene[SWEEP_FILE_PATH_MAX], log[SWEEP_FILE_PATH_MAX], *argv[6];
  pid_t pid;
  sweep_task_argv(t, exe, scene, argv);
  snprintf(log, sizeof log, "%s/run.log", t->dir);
  pid = fork();
  if (pid == 0) {
    int fd = open(log, O_WRONLY | O_CREAT | O_APPEND, 0666), null = open("/dev/null", O_RDONLY);
    if (fd < 0 || null < 0 || dup2(null, 0) < 0 || dup2(fd, 1) < 0 || dup2(fd, 2) < 0)
      _exit(127);
    execv(exe, argv);
    _exit(127);
  }
  return pid;
}

static void progress(int done, int n, int running) {
  fprintf(stderr, "\rtdv sweep: %d/%d runs done, %d running   ", done, n, running);
}

int sweep_local_run(const sweep_task *tasks, int n, int jobs, const char *exe, int tty) {
  pid_t *pids = calloc((size_t)n, sizeof *pids);
  int next = 0, running = 0, done = 0, forwarded = 0;
  const struct timespec poll = {0, POLL_NS};
  if (!pids) return 0;
  while (next < n || running > 0) {
    pid_t pid;
    int status;
    while (!tdv_app_stop_signal() && running < jobs && next < n) {
      pids[next] = start(&tasks[next], exe);
      if (pids[next] < 0) fprintf(stderr, "tdv sweep: cannot start run %s\n", tasks[next].name);
      else running++;
      next++;
    }
    if (tdv_app_stop_signal() && !forwarded) {
      for (int i = 0; i < next; i++)
        if (pids[i] > 0) kill(pids[i], SIGTERM);
      forwarded = 1;
    }
    pid = waitpid(-1, &status, WNOHANG);
    if (pid < 0 && errno != EINTR) break;
    if (pid <= 0) {
      nanosleep(&poll, NULL);
      continue;
    }
    for (int i = 0; i < next; i++)
      if (pids[i] == pid) pids[i] = 0;
    running--;
    done++;
    if (tty) progress(done, n, running);
  }
  if (tty) fputc('\n', stderr);
  free(pids);
  return tdv_app_stop_signal() != 0;
}
