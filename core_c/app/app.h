/*
 * app.h -- what the subcommands of the tdv program share: their entry
 * points, the mapping of status codes to exit codes, error reporting, and
 * the geometry table a scene selects.
 *
 * Exit status (DESIGN §3): 0 success; 1 the run failed (the message names
 * the step and the id); 2 bad usage or bad input (file:line and key).
 */
#ifndef TDV_APP_H
#define TDV_APP_H

#include "tdv/tdv_geom.h"
#include "tdv/tdv_status.h"

enum { TDV_EXIT_OK = 0, TDV_EXIT_FAILED = 1, TDV_EXIT_USAGE = 2 };

/* Each subcommand gets argv after the subcommand name (argv[0] = "run"...). */
int tdv_cmd_run(int argc, char **argv);
int tdv_cmd_meanfield(int argc, char **argv);
int tdv_cmd_check(int argc, char **argv);
int tdv_cmd_kite(int argc, char **argv);
int tdv_cmd_ltc(int argc, char **argv);
int tdv_cmd_bench(int argc, char **argv);

/** Exit code for a status: input errors (EPARSE, EINVAL, EIO while reading
 *  input) are 2, everything else that failed is 1.  reading_input says
 *  whether the failure happened while reading the user's input. */
int tdv_app_exit_code(tdv_status s, int reading_input);

/** Print "tdv CMD: message" (or the status name when the message is empty)
 *  to stderr. */
void tdv_app_report(const char *cmd, tdv_status s, const tdv_err *err);

/** Print a usage error "tdv CMD: what\nusage: ..." and return 2. */
int tdv_app_usage(const char *cmd, const char *what);

#endif /* TDV_APP_H */
