/*
 * app.h -- what the subcommands of the tdv program share: their entry
 * points, the mapping of status codes to exit codes, error reporting, and
 * the geometry table a scene selects.
 *
 * Exit status (DESIGN §3): 0 success; 1 the run failed (the message names
 * the step and the id); 2 bad usage or bad input (file:line and key); 3
 * stopped by SIGINT or SIGTERM, resumable (tdv run --resume, tdv sweep).
 */
#ifndef TDV_APP_H
#define TDV_APP_H

#include <stddef.h>

#include "tdv/tdv_geom.h"
#include "tdv/tdv_status.h"

enum { TDV_EXIT_OK = 0, TDV_EXIT_FAILED = 1, TDV_EXIT_USAGE = 2, TDV_EXIT_STOPPED = 3 };

/* Each subcommand gets argv after the subcommand name (argv[0] = "run"...). */
int tdv_cmd_run(int argc, char **argv);
int tdv_cmd_meanfield(int argc, char **argv);
int tdv_cmd_check(int argc, char **argv);
int tdv_cmd_kite(int argc, char **argv);
int tdv_cmd_ltc(int argc, char **argv);
int tdv_cmd_case(int argc, char **argv);
int tdv_cmd_bench(int argc, char **argv);
int tdv_cmd_sweep(int argc, char **argv);
int tdv_cmd_report(int argc, char **argv);

/** Exit code for a status: input errors (EPARSE, EINVAL, EIO while reading
 *  input) are 2, everything else that failed is 1.  reading_input says
 *  whether the failure happened while reading the user's input. */
int tdv_app_exit_code(tdv_status s, int reading_input);

/** Print "tdv CMD: message" (or the status name when the message is empty)
 *  to stderr. */
void tdv_app_report(const char *cmd, tdv_status s, const tdv_err *err);

/** Print a usage error "tdv CMD: what\nusage: ..." and return 2. */
int tdv_app_usage(const char *cmd, const char *what);

/** Catch SIGINT and SIGTERM: each sets the stop signal (async-signal-safe,
 *  a sig_atomic_t); a second one changes nothing (a stop takes a step and
 *  a few writes; SIGKILL still ends the process at once). */
void tdv_app_catch_stop(void);

/** The signal caught since tdv_app_catch_stop, or 0. */
int tdv_app_stop_signal(void);

#define TDV_APP_MAX_SETS 64

/** The arguments of the scene commands: SCENE [--out DIR] [--set S.K=V]...
 *  [--from-run RUNDIR] (the last only where from_run_allowed). */
typedef struct tdv_app_args {
  const char *scene;
  const char *out; /* NULL: runs/<scene basename without .ini> */
  const char *sets[TDV_APP_MAX_SETS];
  int nsets;
  const char *from_run;
} tdv_app_args;

/** Parse argv (argv[0] = the subcommand) into *a.  Returns 0, or the exit
 *  code 2 after printing a usage error. */
int tdv_app_parse_args(int argc, char **argv, int from_run_allowed, tdv_app_args *a);

/** The default output folder for a scene path: "runs/<basename>" with a
 *  trailing ".ini" removed, into buf[cap].  0, or -1 when it does not fit
 *  buf or TDV_APP_OUT_CHARS (buf then holds a cut name: do not use it). */
int tdv_app_default_out(const char *scene, char *buf, size_t cap);

/** Create folder path (and its parents); TDV_EIO with the path on failure. */
tdv_status tdv_app_mkdir(const char *path, tdv_err *err);

/** Longest output folder name (--out, --resume DIR): every file name a
 *  run writes in it then fits the path buffers.  Longer is refused, never
 *  cut. */
#define TDV_APP_OUT_CHARS 1000

/** Create output folder dir (and its parents) and take an exclusive lock
 *  on dir/.lock (flock), held until the process exits, so that two runs
 *  never write into one folder.  Call it only after the whole input is
 *  validated: nothing in dir changes before.  TDV_EPARSE (exit 2) when
 *  another process holds the lock or dir is longer than
 *  TDV_APP_OUT_CHARS; TDV_EIO naming the path and the system error when
 *  the folder or the lock file cannot be made. */
tdv_status tdv_app_claim_out(const char *dir, tdv_err *err);

/* ---- folders of cases (tdv kite DIR, tdv case DIR) ---- */

/** Room for a path made of a user-given folder and a case name. */
#define TDV_APP_PATH_CHARS 4096

/** 1 when path is a folder (a regular file), else 0. */
int tdv_app_is_dir(const char *path);
int tdv_app_is_file(const char *path);

/** dir/name into buf[TDV_APP_PATH_CHARS]; 0 when it does not fit. */
int tdv_app_join(char *buf, const char *dir, const char *name);

/** The names of the subfolders of dir not starting with '.', sorted by
 *  strcmp (the order of a table of cases), into *names (free with
 *  tdv_app_free_names); the count, or -1 when dir cannot be read or memory
 *  runs out (*names NULL then). */
int tdv_app_list_dirs(const char *dir, char ***names);

/** Free what tdv_app_list_dirs returned; NULL is a no-op. */
void tdv_app_free_names(char **names, int n);

#endif /* TDV_APP_H */
