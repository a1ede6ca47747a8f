/*
 * cmd_kite.c -- `tdv kite CASE`: the T1 rule on hand-built kites.
 *
 * CASE a kite file, or a case directory holding kite.ini: one JSON object
 * on stdout (keys of tdv_kite_result, numbers %.17g).  CASE a directory of
 * case directories (cases/kites): every case in sorted name order, one row
 * each, checked against its expected.txt.  Loading, evaluation and the
 * comparison are tdv_kite.h's, the code the case tests run.
 * Exit: 0 all good; 1 an expected value does not hold; 2 bad input or
 * usage (the message names file:line and key).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "tdv/tdv_kite.h"

typedef struct tables {
  tdv_geom exact, naive;
} tables;

static tdv_status run_case(const char *ini, const tables *g, tdv_kite_result *r,
                           tdv_err *err) {
  tdv_kite k;
  tdv_status st = tdv_kite_load(ini, &g->exact, &k, err);
  if (st == TDV_OK) st = tdv_kite_eval(&k, &g->exact, &g->naive, r, err);
  if (st == TDV_ERANGE) { /* a derived quantity of this file's values overflows */
    char why[sizeof err->msg];
    snprintf(why, sizeof why, "%s", err->msg);
    snprintf(err->msg, sizeof err->msg, "%.120s: %.120s", ini, why);
  }
  return st;
}

/* ---- one case: JSON ----------------------------------------------------- */

static void json_string(const char *s) {
  putchar('"');
  for (; *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\')
      printf("\\%c", c);
    else if (c < 0x20)
      printf("\\u%04x", c);
    else
      putchar(c);
  }
  putchar('"');
}

static void print_json(const char *ini, const tdv_kite_result *r) {
  printf("{\n  \"kite\": ");
  json_string(ini);
  printf(",\n  \"incircle\": %d,\n  \"incircle_naive\": %d,\n"
         "  \"incircle_naive_flipped\": %d,\n  \"interface_length\": %.17g,\n"
         "  \"flips\": %s,\n  \"both_illegal_naive\": %s,\n",
         r->incircle, r->incircle_naive, r->incircle_naive_flipped,
         r->interface_length, r->flips ? "true" : "false",
         r->both_illegal_naive ? "true" : "false");
  printf("  \"handover\": {\"T_total\": %.17g, \"T_active\": %.17g, "
         "\"T_passive\": %.17g}\n}\n",
         r->handover.T_total, r->handover.T_active, r->handover.T_passive);
}

static int one_case(const char *ini, const tables *g) {
  tdv_kite_result r;
  tdv_err err = {TDV_OK, NULL, 0, ""};
  tdv_status st = run_case(ini, g, &r, &err);
  if (st != TDV_OK) {
    tdv_app_report("kite", st, &err);
    return tdv_app_exit_code(st, 1);
  }
  print_json(ini, &r);
  return TDV_EXIT_OK;
}

/* ---- a directory of cases: table ---------------------------------------- */

typedef struct tally {
  int ok, failed, unchecked, errors;
  int exit_code;
} tally;

static void print_header(int width) {
  printf("%-*s  %8s %6s  %-24s %-5s %-12s  %-24s %-24s %-24s %s\n", width,
         "case", "incircle", "naive", "interface_length", "flips",
         "both_illegal", "T_total", "T_active", "T_passive", "expected");
}

/* One row; the check against expected.txt when the case has one. */
static void table_row(const char *dir, const char *name, int width,
                      const tables *g, tally *t) {
  char ini[TDV_APP_PATH_CHARS], exp[TDV_APP_PATH_CHARS], sub[TDV_APP_PATH_CHARS];
  tdv_kite_result r;
  tdv_kite_check chk;
  tdv_err err = {TDV_OK, NULL, 0, ""};
  tdv_status st = TDV_EINVAL;
  int have_exp;
  if (tdv_app_join(sub, dir, name) && tdv_app_join(ini, sub, "kite.ini") &&
      tdv_app_join(exp, sub, "expected.txt"))
    st = run_case(ini, g, &r, &err);
  have_exp = st == TDV_OK && tdv_app_is_file(exp);
  if (have_exp) st = tdv_kite_check_expected(exp, &r, &chk, &err);
  if (st != TDV_OK) {
    printf("%-*s  error (see below)\n", width, name);
    tdv_app_report("kite", st, &err);
    t->errors++;
    if (tdv_app_exit_code(st, 1) > t->exit_code) t->exit_code = tdv_app_exit_code(st, 1);
    return;
  }
  printf("%-*s  %8d %6d  %-24.17g %-5s %-12s  %-24.17g %-24.17g %-24.17g ",
         width, name, r.incircle, r.incircle_naive, r.interface_length,
         r.flips ? "yes" : "no", r.both_illegal_naive ? "yes" : "no",
         r.handover.T_total, r.handover.T_active, r.handover.T_passive);
  if (!have_exp) {
    printf("none\n");
    t->unchecked++;
  } else if (chk.failed == 0) {
    printf("ok (%d)\n", chk.checked);
    t->ok++;
  } else {
    printf("FAILED %d of %d\n%*s  %s\n", chk.failed, chk.checked, width, "",
           chk.detail);
    t->failed++;
    if (t->exit_code < TDV_EXIT_FAILED) t->exit_code = TDV_EXIT_FAILED;
  }
}

static int case_table(const char *dir, const tables *g) {
  char **names;
  int n = tdv_app_list_dirs(dir, &names), width = 4;
  tally t = {0, 0, 0, 0, TDV_EXIT_OK};
  if (n <= 0) {
    free(names);
    fprintf(stderr, "tdv kite: %s: %s\n", dir,
            n < 0 ? "cannot list the directory"
                  : "no kite.ini and no case directories");
    return TDV_EXIT_USAGE;
  }
  for (int i = 0; i < n; i++)
    if ((int)strlen(names[i]) > width) width = (int)strlen(names[i]);
  print_header(width);
  for (int i = 0; i < n; i++) table_row(dir, names[i], width, g, &t);
  printf("%d cases: %d ok, %d failed, %d without expected.txt, %d errors\n", n,
         t.ok, t.failed, t.unchecked, t.errors);
  tdv_app_free_names(names, n);
  return t.exit_code;
}

int tdv_cmd_kite(int argc, char **argv) {
  char ini[TDV_APP_PATH_CHARS];
  tables g;
  if (argc != 2)
    return tdv_app_usage("kite", "expected one CASE: a kite file, a case "
                                 "directory, or a directory of cases");
  if (argv[1][0] == '-' && argv[1][1] == '-') {
    char what[128];
    snprintf(what, sizeof what, "unknown option '%.60s'", argv[1]);
    return tdv_app_usage("kite", what);
  }
  tdv_geom_cgal(&g.exact, TDV_PREDICATES_EXACT, TDV_CONSTRUCTIONS_DOUBLE);
  tdv_geom_cgal(&g.naive, TDV_PREDICATES_NAIVE, TDV_CONSTRUCTIONS_DOUBLE);
  if (!tdv_app_is_dir(argv[1])) return one_case(argv[1], &g);
  if (tdv_app_join(ini, argv[1], "kite.ini") && tdv_app_is_file(ini)) return one_case(ini, &g);
  return case_table(argv[1], &g);
}
