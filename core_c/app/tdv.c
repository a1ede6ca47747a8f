/*
 * tdv.c -- the tdv command-line program: dispatch to the subcommands, the
 * usage text (the README's command table, line for line; a test compares
 * them), --help and --version.  The only place that calls exit() (through
 * main's return) and the one place that switches GSL's abort-on-error
 * handler off.
 */
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "app.h"
#include "tdv/tdv_version.h"

/* One subcommand: its entry point and its lines of the usage text. */
typedef struct command {
  const char *name;
  int (*fn)(int, char **);
  const char *usage;
} command;

static const command commands[] = {
    {"run", tdv_cmd_run,
     "tdv run SCENE [--out DIR] [--set SECTION.KEY=VALUE]... [--stop-after STEP]\n"
     "                                                         simulate; writes DIR (default "
     "runs/<scene>)\n"
     "tdv run --resume DIR [--stop-after STEP]                 continue a stopped run from "
     "DIR/checkpoint\n"},
    {"sweep", tdv_cmd_sweep,
     "tdv sweep SWEEP --out DIR [--engine local|slurm] [--jobs N] [--no-wait]\n"
     "                                                         every run of a sweep file; "
     "DIR/summary.csv\n"},
    {"report", tdv_cmd_report,
     "tdv report SWEEPDIR --out DIR                            the figure a sweep declares: "
     "CSV, PNG, report.md\n"},
    {"meanfield", tdv_cmd_meanfield,
     "tdv meanfield SCENE [--out DIR] [--set ...] [--from-run RUNDIR]\n"
     "                                                         mean-field model; writes DIR\n"},
    {"check", tdv_cmd_check,
     "tdv check SCENE [--set ...] | SWEEP                      validate; print the resolved "
     "scene, or a sweep's runs\n"},
    {"kite", tdv_cmd_kite,
     "tdv kite CASE | DIR                                      one hand-built kite (JSON), or a "
     "table of a folder of cases\n"},
    {"ltc", tdv_cmd_ltc,
     "tdv ltc X1 Y1 X2 Y2 X3 Y3                                one tension triangle, JSON on "
     "stdout\n"},
    {"case", tdv_cmd_case,
     "tdv case DIR                                             mesh-level regression cases (one "
     "T1 stage each), a table\n"},
    {"bench", tdv_cmd_bench,
     "tdv bench [--quick] [--allow-dirty] [--out DIR]          speed/accuracy benchmarks "
     "(default DIR bench)\n"
     "tdv bench --solvers [--quick] [--out DIR]                the flattening's solver against "
     "library solvers\n"
     "tdv bench --elastic [--quick] [--out DIR]                the elastic model's steps "
     "(elastic.csv)\n"
     "tdv bench --trade [--quick] [--scene FILE] [--out DIR]   the speed/accuracy trade of a "
     "scene (default cases/default.ini)\n"},
};
#define NCOMMANDS (sizeof commands / sizeof commands[0])

static const char help_line[] =
    "tdv --help | COMMAND --help | --version                  this text, one command's, the "
    "version and revision\n";
static const char exit_line[] =
    "exit status: 0 success, 1 the run failed, 2 bad usage or bad input, 3 stopped (resumable)\n";

/* Each line of text indented by two blanks. */
static void put_indented(FILE *out, const char *text) {
  while (*text) {
    const char *end = strchr(text, '\n');
    size_t n = end ? (size_t)(end - text + 1) : strlen(text);
    fprintf(out, "  %.*s", (int)n, text);
    text += n;
  }
}

static void put_usage(FILE *out) {
  size_t i;
  fputs("usage:\n", out);
  for (i = 0; i < NCOMMANDS; i++) put_indented(out, commands[i].usage);
  put_indented(out, help_line);
  fputs(exit_line, out);
}

int tdv_app_usage(const char *cmd, const char *what) {
  fprintf(stderr, "tdv %s: %s\n", cmd, what);
  put_usage(stderr);
  return TDV_EXIT_USAGE;
}

static int is_help(const char *arg) { return !strcmp(arg, "--help") || !strcmp(arg, "-h"); }

int main(int argc, char **argv) {
  size_t i;
  int k;

  /* Library code reports GSL failures as TDV_EGSL; never abort. */
  gsl_set_error_handler_off();

  if (argc < 2) {
    put_usage(stderr);
    return TDV_EXIT_USAGE;
  }
  if (is_help(argv[1]) || !strcmp(argv[1], "help")) {
    put_usage(stdout);
    return TDV_EXIT_OK;
  }
  if (!strcmp(argv[1], "--version")) {
    printf("tdv %s (revision %s)\n", tdv_version(), tdv_revision());
    return TDV_EXIT_OK;
  }
  for (i = 0; i < NCOMMANDS; i++) {
    if (strcmp(argv[1], commands[i].name)) continue;
    for (k = 2; k < argc; k++)
      if (is_help(argv[k])) {
        fputs("usage:\n", stdout);
        put_indented(stdout, commands[i].usage);
        fputs(exit_line, stdout);
        return TDV_EXIT_OK;
      }
    return commands[i].fn(argc - 1, argv + 1);
  }
  fprintf(stderr, "tdv: unknown command '%s'\n", argv[1]);
  put_usage(stderr);
  return TDV_EXIT_USAGE;
}
