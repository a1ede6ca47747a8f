/*
 * cmd_case.c -- `tdv case DIR`: mesh-level regression cases of the T1
 * stage (tdv_case.h).  DIR is one case folder (it holds final.mesh) or a
 * folder of case folders, run in sorted name order.  Prints a table, one
 * row a case: the flips and refusals of its one T1 stage, the first flips
 * (edge a-b turned into c-d), and the check against its expected.txt; for
 * one case folder also every flip with its handover, in the syntax of
 * expected.txt.  Loading, the stage and the comparison are tdv_case.h's,
 * the code the case tests run.
 * Exit: 0 every case as expected (or without expected.txt); 1 a case
 * differs from its expected.txt or its stage failed; 2 bad input or usage
 * (the message names file:line).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "tdv/tdv_case.h"

/* Flips shown in a row of the table; the rest are counted. */
#define ROW_FLIPS 3

typedef struct tally {
  int ok, failed, unchecked, errors, exit_code;
} tally;

static void raise_exit(tally *t, int code) {
  if (code > t->exit_code) t->exit_code = code;
}

static void print_flips(const tdv_case_result *r) {
  for (tdv_idx k = 0; k < r->flips && k < ROW_FLIPS; k++)
    printf("%s%d-%d>%d-%d", k ? "," : "", (int)r->flip[k].a, (int)r->flip[k].b,
           (int)r->flip[k].c, (int)r->flip[k].d);
  if (r->flips > ROW_FLIPS) printf(",...");
  if (r->flips == 0) printf("-");
}

/* The outcome in the syntax of expected.txt, for writing one. */
static void print_outcome(const char *dir, const tdv_case_result *r) {
  printf("# outcome of one T1 stage on %s/final.mesh (expected.txt syntax)\n", dir);
  printf("flips %d 0\nrefused %d 0\n", (int)r->flips, (int)r->refused);
  for (tdv_idx k = 0; k < r->flips; k++) {
    const tdv_case_flip *f = &r->flip[k];
    printf("flip %d %d %d %d %d\n", (int)k + 1, (int)f->a, (int)f->b, (int)f->c, (int)f->d);
    printf("handover %d T_total %.17g 0\n", (int)k + 1, f->handover.T_total);
    printf("handover %d T_active %.17g 0\n", (int)k + 1, f->handover.T_active);
    printf("handover %d T_passive %.17g 0\n", (int)k + 1, f->handover.T_passive);
  }
}

/* One case folder: its row of the table; the outcome when detail is set. */
static void run_one(const char *dir, const char *name, int width, int detail, tally *t) {
  char exp[TDV_APP_PATH_CHARS];
  tdv_case c;
  tdv_case_result r = {0, 0, NULL};
  tdv_kite_check chk;
  tdv_err err = {TDV_OK, NULL, 0, ""};
  tdv_geom geo;
  int have_exp = tdv_app_join(exp, dir, "expected.txt") && tdv_app_is_file(exp), ran = 0;
  tdv_status st = tdv_case_load(dir, &c, &err);
  if (st == TDV_OK) {
    tdv_geom_cgal(&geo, c.predicates, TDV_CONSTRUCTIONS_DOUBLE);
    st = tdv_case_run(&c, &geo, &r, &err);
    ran = 1;
  }
  if (st == TDV_OK && have_exp) st = tdv_case_check_expected(exp, &r, &chk, &err);
  if (st != TDV_OK) {
    /* Bad input (the files) is exit 2; a stage that fails is a failed case. */
    const int code = ran && st != TDV_EPARSE && st != TDV_EIO ? TDV_EXIT_FAILED
                                                             : tdv_app_exit_code(st, 1);
    printf("%-*s  error (see below)\n", width, name);
    tdv_app_report("case", st, &err);
    t->errors++;
    raise_exit(t, code);
  } else {
    printf("%-*s  %5d %7d  ", width, name, (int)r.flips, (int)r.refused);
    print_flips(&r);
    if (!have_exp) {
      printf("  none\n");
      t->unchecked++;
    } else if (chk.failed == 0) {
      printf("  ok (%d)\n", chk.checked);
      t->ok++;
    } else {
      printf("  FAILED %d of %d\n%*s  %s\n", chk.failed, chk.checked, width, "", chk.detail);
      t->failed++;
      raise_exit(t, TDV_EXIT_FAILED);
    }
    if (detail) print_outcome(dir, &r);
  }
  tdv_case_result_free(&r);
  tdv_case_free(&c);
}

static void print_header(int width) {
  printf("%-*s  %5s %7s  %s  %s\n", width, "case", "flips", "refused", "flips (a-b>c-d)",
         "expected");
}

int tdv_cmd_case(int argc, char **argv) {
  char mesh[TDV_APP_PATH_CHARS], sub[TDV_APP_PATH_CHARS];
  char **names;
  tally t = {0, 0, 0, 0, TDV_EXIT_OK};
  int n, width = 4;
  if (argc != 2) return tdv_app_usage("case", "expected one DIR: a case folder or a folder of them");
  if (argv[1][0] == '-' && argv[1][1] == '-') {
    char what[128];
    snprintf(what, sizeof what, "unknown option '%.60s'", argv[1]);
    return tdv_app_usage("case", what);
  }
  if (!tdv_app_is_dir(argv[1])) {
    fprintf(stderr, "tdv case: %s: not a folder\n", argv[1]);
    return TDV_EXIT_USAGE;
  }
  if (tdv_app_join(mesh, argv[1], "final.mesh") && tdv_app_is_file(mesh)) {
    print_header((int)strlen(argv[1]));
    run_one(argv[1], argv[1], (int)strlen(argv[1]), 1, &t);
    return t.exit_code;
  }
  n = tdv_app_list_dirs(argv[1], &names);
  if (n <= 0) {
    tdv_app_free_names(names, n);
    fprintf(stderr, "tdv case: %s: %s\n", argv[1],
            n < 0 ? "cannot list the folder" : "no final.mesh and no case folders");
    return TDV_EXIT_USAGE;
  }
  for (int i = 0; i < n; i++)
    if ((int)strlen(names[i]) > width) width = (int)strlen(names[i]);
  print_header(width);
  for (int i = 0; i < n; i++) {
    if (tdv_app_join(sub, argv[1], names[i])) {
      run_one(sub, names[i], width, 0, &t);
    } else {
      fprintf(stderr, "tdv case: %s/%s: path too long\n", argv[1], names[i]);
      raise_exit(&t, TDV_EXIT_USAGE);
    }
  }
  printf("%d cases: %d ok, %d failed, %d without expected.txt, %d errors\n", n, t.ok, t.failed,
         t.unchecked, t.errors);
  tdv_app_free_names(names, n);
  return t.exit_code;
}
