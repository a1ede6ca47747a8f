/*
 * tdv.c -- the tdv command-line program: dispatch to the subcommands.
 * The only place that calls exit() (through main's return) and the one
 * place that switches GSL's abort-on-error handler off.
 */
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "app.h"

static const char usage_text[] =
    "usage:\n"
    "  tdv run SCENE [--out DIR] [--set SECTION.KEY=VALUE]...   simulate; writes DIR\n"
    "  tdv meanfield SCENE [--out DIR] [--set ...] [--from-run RUNDIR]\n"
    "                                                           mean-field model; writes DIR\n"
    "  tdv check SCENE                                          validate; print resolved scene\n"
    "  tdv kite CASE                                            one hand-built kite, JSON on stdout\n"
    "  tdv ltc X1 Y1 X2 Y2 X3 Y3                                one tension triangle, JSON on stdout\n"
    "  tdv bench [--quick] [--out DIR]                          speed/accuracy benchmarks\n"
    "exit status: 0 success, 1 the run failed, 2 bad usage or bad input\n";

int tdv_app_usage(const char *cmd, const char *what) {
  fprintf(stderr, "tdv %s: %s\n%s", cmd, what, usage_text);
  return TDV_EXIT_USAGE;
}

int main(int argc, char **argv) {
  static const struct {
    const char *name;
    int (*fn)(int, char **);
  } commands[] = {
      {"run", tdv_cmd_run},     {"meanfield", tdv_cmd_meanfield},
      {"check", tdv_cmd_check}, {"kite", tdv_cmd_kite},
      {"ltc", tdv_cmd_ltc},     {"bench", tdv_cmd_bench},
  };
  size_t i;

  /* Library code reports GSL failures as TDV_EGSL; never abort. */
  gsl_set_error_handler_off();

  if (argc < 2) {
    fputs(usage_text, stderr);
    return TDV_EXIT_USAGE;
  }
  if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
    fputs(usage_text, stdout);
    return TDV_EXIT_OK;
  }
  for (i = 0; i < sizeof commands / sizeof commands[0]; i++)
    if (!strcmp(argv[1], commands[i].name)) return commands[i].fn(argc - 1, argv + 1);
  fprintf(stderr, "tdv: unknown command '%s'\n%s", argv[1], usage_text);
  return TDV_EXIT_USAGE;
}
