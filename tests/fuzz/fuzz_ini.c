/*
 * fuzz_ini.c -- libFuzzer target for the input parsers: the strict INI
 * loader (src/ini.c) with a schema of every key type and with the scene
 * schema of `tdv run`, kite files as `tdv kite` reads and validates
 * them (src/kite.c), and sweep files (src/io/sweep.c).
 *
 * Each input, as a NUL-terminated string, is loaded against every schema of
 * the table below, its first line is applied as a --set assignment, and it
 * is parsed as a kite file and as a sweep file.
 * Beyond "no crash, no sanitizer report" it checks the loader's contract:
 * the status is TDV_OK or TDV_EPARSE (TDV_ENOMEM tolerated) with a message,
 * recorded lines lie in the text, and an accepted struct written by
 * tdv_ini_write loads back to identical bytes.  A broken property aborts,
 * which libFuzzer reports as a crash with the input saved.
 * To fuzz another parser's schema, add a row to targets[].
 */
#define _POSIX_C_SOURCE 200809L /* open_memstream */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tdv/tdv_ini.h"
#include "tdv/tdv_kite.h"
#include "tdv/tdv_scene.h"
#include "tdv/tdv_sweep.h"

/* ---- a schema with every key type, flag and kind of section ---- */

typedef struct every {
  double dt;       /* [run] double in [0, 1] */
  int seed;        /* [run] int, required */
  int steps;       /* [run] int in [-5, 1000000] */
  int has_tension; /* presence of [tension] */
  double tau;      /* [tension] double in [1e-3, 1e3] */
  double cutoff;   /* [tension] double in [0, inf], inf allowed */
  int law;         /* [tension] choice */
  int has_kite;    /* presence of [kite] */
  double a[2];     /* [kite] point in [-10, 10], required */
  double b[2];     /* [kite] point, any value, inf allowed */
} every;

static const char *const every_laws[] = {"power", "power_cutoff", "linear", NULL};

static const tdv_ini_section every_sections[] = {
    {"run", TDV_INI_ALWAYS, "time stepping"},
    {"tension", offsetof(every, has_tension), "tension dynamics"},
    {"kite", offsetof(every, has_kite), "one kite"},
};

static const tdv_ini_key every_keys[] = {
    {"run", "dt", TDV_INI_DOUBLE, offsetof(every, dt), 0, 1, NULL, 0, "step"},
    {"run", "seed", TDV_INI_INT, offsetof(every, seed), 0, 1e9, NULL, TDV_INI_REQUIRED,
     "seed"},
    {"run", "steps", TDV_INI_INT, offsetof(every, steps), -5, 1e6, NULL, 0, "steps"},
    {"tension", "tau", TDV_INI_DOUBLE, offsetof(every, tau), 1e-3, 1e3, NULL, 0, "tau"},
    {"tension", "cutoff", TDV_INI_DOUBLE, offsetof(every, cutoff), 0, INFINITY, NULL,
     TDV_INI_ALLOW_INF, "cutoff"},
    {"tension", "law", TDV_INI_CHOICE, offsetof(every, law), 0, 0, every_laws, 0, "law"},
    {"kite", "a", TDV_INI_POINT, offsetof(every, a), -10, 10, NULL, TDV_INI_REQUIRED, "a"},
    {"kite", "b", TDV_INI_POINT, offsetof(every, b), -INFINITY, INFINITY, NULL,
     TDV_INI_ALLOW_INF, "b"},
};

static const tdv_ini_schema every_schema = {
    every_sections, sizeof every_sections / sizeof every_sections[0], every_keys,
    sizeof every_keys / sizeof every_keys[0]};

static void every_defaults(void *p) {
  every *s = p;
  s->dt = 0.01;
  s->seed = 1;
  s->steps = 10;
  s->tau = 1.0;
  s->cutoff = INFINITY;
  s->a[0] = 0.5;
  s->b[1] = -1.0;
}

/* ---- the table: one row per schema fuzzed ---- */

typedef struct fuzz_target {
  const tdv_ini_schema *schema;
  size_t size;               /* bytes of the target struct */
  void (*defaults)(void *);  /* valid defaults over a zeroed struct */
} fuzz_target;

/* The scene of `tdv run`, with its defaults that depend on other keys
   resolved (the unresolved sentinels are deliberately outside the keys'
   ranges). */
static void scene_defaults(void *p) {
  tdv_scene *sc = p;
  *sc = tdv_scene_default();
  sc->noise = 0.1;
  sc->ring_rate = sc->passive_rate;
  sc->t1_threshold = 0;
  sc->t1_refractory = 0;
}

static const fuzz_target targets[] = {
    {&every_schema, sizeof(every), every_defaults},
    {NULL, sizeof(tdv_scene), scene_defaults}, /* schema filled in below */
};

/* ---- properties ---- */

static void require(int ok, const char *what, const tdv_err *err) {
  if (!ok) {
    fprintf(stderr, "fuzz_ini: %s (%s: %s)\n", what, tdv_strerror(err->code), err->msg);
    abort();
  }
}

static void *fresh(const fuzz_target *t) {
  void *p = calloc(1, t->size);
  if (!p) abort();
  t->defaults(p);
  return p;
}

/* Accepted values must write and load back to the same bytes. */
static void check_round_trip(const fuzz_target *t, const void *s) {
  char *text = NULL;
  size_t n = 0;
  FILE *f = open_memstream(&text, &n);
  tdv_err err = {0};
  void *back = fresh(t);
  if (!f) abort();
  require(tdv_ini_write(f, t->schema, s, &err) == TDV_OK, "write of accepted values", &err);
  fclose(f);
  require(tdv_ini_load_string(text, "written", t->schema, back, NULL, &err) == TDV_OK,
          "load of written text", &err);
  require(memcmp(s, back, t->size) == 0, "round trip changed the values", &err);
  free(back);
  free(text);
}

static void check_status(tdv_status st, const tdv_err *err) {
  require(st == TDV_OK || st == TDV_EPARSE || st == TDV_ENOMEM, "unexpected status", err);
  require(st == TDV_OK || (err->msg[0] && memchr(err->msg, '\0', sizeof err->msg)),
          "failure without a message", err);
}

static void fuzz_one(const fuzz_target *t, const char *text, int nlines) {
  int lines[64];
  tdv_err err = {0};
  void *s = fresh(t);
  tdv_status st;
  if (t->schema->nkeys > sizeof lines / sizeof lines[0]) abort();
  st = tdv_ini_load_string(text, "fuzz", t->schema, s, lines, &err);
  check_status(st, &err);
  if (st == TDV_OK) {
    for (size_t i = 0; i < t->schema->nkeys; i++)
      require(lines[i] >= 0 && lines[i] <= nlines, "line outside the text", &err);
    check_round_trip(t, s);
  }
  free(s);
}

static void fuzz_set(const fuzz_target *t, const char *text) {
  size_t n = strcspn(text, "\n");
  char *line = malloc(n + 1);
  tdv_err err = {0};
  void *s = fresh(t);
  tdv_status st;
  if (!line) abort();
  memcpy(line, text, n);
  line[n] = '\0';
  st = tdv_ini_set(line, t->schema, s, &err);
  check_status(st, &err);
  if (st == TDV_OK) check_round_trip(t, s);
  free(s);
  free(line);
}

/* ---- kite files: parsed and validated as `tdv kite` does ---- */

/* Plain-double orientation for the kite checks: the fuzzer exercises the
   parser and the validation paths, not the exactness of the sign. */
static int orient_double(const double a[2], const double b[2], const double c[2]) {
  double det = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  return (det > 0) - (det < 0);
}

static void fuzz_kite(const char *text) {
  tdv_geom geo;
  tdv_kite k;
  tdv_err err = {0};
  memset(&geo, 0, sizeof geo);
  geo.orient2d = orient_double;
  check_status(tdv_kite_parse(text, "fuzz", &geo, &k, &err), &err);
}

/* ---- sweep files: a scene with [sweep] and [slurm] sections ---- */

static void fuzz_sweep(const char *text) {
  tdv_err err = {0};
  tdv_sweep *sw = tdv_sweep_parse(text, "fuzz", &err);
  check_status(sw ? TDV_OK : err.code, &err);
  for (int i = 0; sw && i < tdv_sweep_runs(sw) && i < 64; i++) {
    tdv_sweep_run run;
    if (tdv_sweep_run_at(sw, i, &run, &err) != TDV_OK || (!run.ok && !run.why[0])) abort();
  }
  tdv_sweep_free(sw);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *text = malloc(size + 1);
  int nlines = 1;
  if (!text) abort();
  memcpy(text, data, size);
  text[size] = '\0';
  for (size_t i = 0; i < size && text[i]; i++) nlines += text[i] == '\n';
  for (size_t i = 0; i < sizeof targets / sizeof targets[0]; i++) {
    fuzz_target t = targets[i];
    if (!t.schema) t.schema = tdv_scene_schema();
    fuzz_one(&t, text, nlines);
    fuzz_set(&t, text);
  }
  fuzz_kite(text);
  fuzz_sweep(text);
  free(text);
  return 0;
}
