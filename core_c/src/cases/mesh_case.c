/*
 * mesh_case.c -- mesh-level regression cases (tdv_case.h): loading a case
 * folder (final.mesh, the T1 options of case.ini), one T1 stage on it, and
 * the comparison with its expected.txt (line syntax of expected.c, shared
 * with the kite cases).  PAPER: eq:Delaunay, app:passive_tension.  Prints
 * nothing: `tdv case` (app/cmd_case.c) formats the result.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "expected.h"
#include "internal.h"
#include "tdv/tdv_case.h"
#include "tdv/tdv_ini.h"
#include "tdv/tdv_mesh_io.h"
#include "tdv/tdv_scene.h"

/* Room for a path made of a case folder and a file name. */
#define CASE_PATH_CHARS 4096

/* Value lines of one expected.txt that can be told apart. */
#define CASE_MAX_LINES 4096

/* ---- loading ------------------------------------------------------------ */

/* The scene's sections whose keys case.ini takes: the T1 stage reads [t1]
 * threshold, refractory and [geometry] predicates (constructions are not
 * used by the stage but may be given).  Every other section of a scene is
 * accepted and ignored, so a run's scene.ini can serve as case.ini. */
static int case_section(const char *name) {
  return !strcmp(name, "t1") || !strcmp(name, "geometry");
}

/* case.ini over the scene's defaults, with the scene's own key table (the
 * same ranges and meanings as in a run). */
static tdv_status load_options(const char *path, tdv_scene *sc, tdv_err *err) {
  const tdv_ini_schema *scene = tdv_scene_schema();
  tdv_ini_key keys[64];
  tdv_ini_schema schema = {scene->sections, scene->nsections, keys, 0};
  size_t i;
  for (i = 0; i < scene->nkeys; i++) {
    if (schema.nkeys == sizeof keys / sizeof keys[0])
      return TDV_FAIL(err, TDV_EINTERNAL, "case: the scene has more than %zu keys",
                      sizeof keys / sizeof keys[0]);
    keys[schema.nkeys] = scene->keys[i];
    /* Keys of other sections are read but not required. */
    if (!case_section(keys[schema.nkeys].section)) keys[schema.nkeys].flags &= ~TDV_INI_REQUIRED;
    schema.nkeys++;
  }
  return tdv_ini_load_file(path, &schema, sc, NULL, err);
}

/* dir/name into buf; TDV_EINVAL when it does not fit. */
static tdv_status join(char *buf, const char *dir, const char *name, tdv_err *err) {
  const int n = snprintf(buf, CASE_PATH_CHARS, "%s/%s", dir, name);
  if (n <= 0 || n >= CASE_PATH_CHARS)
    return TDV_FAIL(err, TDV_EINVAL, "case: path '%.200s/%s' too long", dir, name);
  return TDV_OK;
}

void tdv_case_free(tdv_case *c) {
  if (!c) return;
  tdv_mesh_free(c->mesh);
  tdv_fields_free(c->fields);
  c->mesh = NULL;
  c->fields = NULL;
}

tdv_status tdv_case_load(const char *dir, tdv_case *c, tdv_err *err) {
  char path[CASE_PATH_CHARS];
  tdv_scene sc = tdv_scene_default();
  tdv_status st;
  FILE *probe;
  if (!dir || !c) return TDV_FAIL(err, TDV_EINVAL, "case: NULL folder or case");
  memset(c, 0, sizeof *c);
  if ((st = join(path, dir, "final.mesh", err)) != TDV_OK) return st;
  if ((st = tdv_mesh_io_read(path, NULL, &c->mesh, &c->fields, NULL, err)) != TDV_OK) return st;
  if ((st = join(path, dir, "case.ini", err)) != TDV_OK) {
    tdv_case_free(c);
    return st;
  }
  /* case.ini is optional: absent means the scene's defaults. */
  probe = fopen(path, "r");
  if (probe) {
    fclose(probe);
    st = load_options(path, &sc, err);
  }
  if (st == TDV_OK) st = tdv_scene_finish(&sc, err);
  if (st != TDV_OK) {
    tdv_case_free(c);
    return st;
  }
  c->t1 = tdv_t1_opts_default();
  c->t1.threshold = sc.t1_threshold;
  c->t1.refractory = sc.t1_refractory;
  c->predicates = (tdv_predicates)sc.predicates;
  return TDV_OK;
}

/* ---- the stage ---------------------------------------------------------- */

void tdv_case_result_free(tdv_case_result *r) {
  if (!r) return;
  free(r->flip);
  memset(r, 0, sizeof *r);
}

/* The vertices of edge e, the smaller first. */
static void ends(const tdv_mesh *m, tdv_idx e, tdv_idx *lo, tdv_idx *hi) {
  const tdv_idx u = m->he_orig[2 * e], v = m->he_orig[2 * e + 1];
  *lo = u < v ? u : v;
  *hi = u < v ? v : u;
}

tdv_status tdv_case_run(tdv_case *c, const tdv_geom *geo, tdv_case_result *r, tdv_err *err) {
  const tdv_mesh *m;
  tdv_idx *old_lo = NULL, *old_hi = NULL, *flipped = NULL, k;
  int64_t *last_flip = NULL;
  tdv_t1_report rep = {0, 0};
  tdv_status st = TDV_ENOMEM;
  if (!c || !c->mesh || !c->fields || !geo || !r)
    return TDV_FAIL(err, TDV_EINVAL, "case: NULL case, mesh, geometry or result");
  memset(r, 0, sizeof *r);
  m = c->mesh;
  /* The vertices of every edge before the stage, the refractory clock of a
     run's first step, and room for every edge's one flip. */
  if ((old_lo = tdvi_calloc((size_t)m->ne, sizeof *old_lo, "case: edge ends", err)) &&
      (old_hi = tdvi_calloc((size_t)m->ne, sizeof *old_hi, "case: edge ends", err)) &&
      (last_flip = tdvi_calloc((size_t)m->ne, sizeof *last_flip, "case: flip clock", err)) &&
      (flipped = tdvi_calloc((size_t)m->ne, sizeof *flipped, "case: flips", err))) {
    for (k = 0; k < m->ne; k++) {
      ends(m, k, &old_lo[k], &old_hi[k]);
      last_flip[k] = INT64_MIN;
    }
    st = tdv_t1_stage(c->mesh, c->fields, geo, &c->t1, 1, last_flip, flipped, m->ne, NULL, &rep,
                      err);
  }
  if (st == TDV_OK && rep.flips > m->ne)
    st = TDV_FAIL(err, TDV_EINTERNAL, "case: %d flips of %d edges in one stage", (int)rep.flips,
                  (int)m->ne);
  if (st == TDV_OK && rep.flips > 0 &&
      !(r->flip = tdvi_calloc((size_t)rep.flips, sizeof *r->flip, "case: flips", err)))
    st = TDV_ENOMEM;
  if (st == TDV_OK) {
    r->flips = rep.flips;
    r->refused = rep.refused;
    for (k = 0; k < rep.flips; k++) {
      tdv_case_flip *fl = &r->flip[k];
      const tdv_idx e = flipped[k];
      fl->a = old_lo[e];
      fl->b = old_hi[e];
      ends(m, e, &fl->c, &fl->d);
      fl->handover.T_total = c->fields->T[2 * e];
      fl->handover.T_passive = c->fields->Tp[2 * e];
      fl->handover.T_active = tdv_fields_active(c->fields, 2 * e);
    }
  }
  free(old_lo);
  free(old_hi);
  free(last_flip);
  free(flipped);
  return st;
}

/* ---- expected.txt ------------------------------------------------------- */

enum { LINE_FLIPS, LINE_REFUSED, LINE_FLIP, LINE_T_TOTAL, LINE_T_ACTIVE, LINE_T_PASSIVE, NLINE };
static const char *const handover_keys[] = {"T_total", "T_active", "T_passive"};

/* The lines seen so far, as kind + NLINE * K, to refuse repeats. */
typedef struct seen_lines {
  long code[CASE_MAX_LINES];
  int n;
} seen_lines;

static tdv_status mark_seen(seen_lines *seen, const tdvi_expected *x, long code, tdv_err *err) {
  for (int i = 0; i < seen->n; i++)
    if (seen->code[i] == code)
      return TDV_FAIL(err, TDV_EPARSE, "%s:%d: the same line given twice", x->path, x->line);
  if (seen->n == CASE_MAX_LINES)
    return TDV_FAIL(err, TDV_EPARSE, "%s:%d: more than %d lines", x->path, x->line,
                    CASE_MAX_LINES);
  seen->code[seen->n++] = code;
  return TDV_OK;
}

/* A whole token as an integer in [lo, INT32_MAX]: 1, or 0 when not. */
static int parse_index(const char *s, long lo, long *v) {
  char *end;
  *v = strtol(s, &end, 10);
  return end != s && *end == '\0' && *v >= lo && *v <= INT32_MAX;
}

static tdv_status bad_line(const tdvi_expected *x, const char *what, tdv_err *err) {
  return TDV_FAIL(err, TDV_EPARSE, "%s:%d: %s", x->path, x->line, what);
}

/* flip K A B C D: the K-th flip joins the same vertices. */
static tdv_status check_flip(char *tok[], const tdvi_expected *x, const tdv_case_result *r,
                             seen_lines *seen, tdv_kite_check *out, tdv_err *err) {
  long k, v[4];
  char text[160];
  tdv_status st;
  if (!parse_index(tok[1], 1, &k))
    return bad_line(x, "flip: K must be an integer >= 1", err);
  for (int i = 0; i < 4; i++)
    if (!parse_index(tok[2 + i], 0, &v[i]))
      return bad_line(x, "flip: vertex ids must be integers >= 0", err);
  if ((st = mark_seen(seen, x, LINE_FLIP + NLINE * k, err)) != TDV_OK) return st;
  out->checked++;
  if (k <= r->flips) {
    const tdv_case_flip *f = &r->flip[k - 1];
    const long a = v[0] < v[1] ? v[0] : v[1], b = v[0] < v[1] ? v[1] : v[0];
    const long c = v[2] < v[3] ? v[2] : v[3], d = v[2] < v[3] ? v[3] : v[2];
    if (f->a == a && f->b == b && f->c == c && f->d == d) return TDV_OK;
    snprintf(text, sizeof text, "flip %ld got %d-%d -> %d-%d want %ld-%ld -> %ld-%ld", k,
             (int)f->a, (int)f->b, (int)f->c, (int)f->d, a, b, c, d);
  } else {
    snprintf(text, sizeof text, "flip %ld got none (%d flips)", k, (int)r->flips);
  }
  out->failed++;
  tdvi_expected_note(out, text);
  return TDV_OK;
}

/* handover K KEY VALUE TOL. */
static tdv_status check_handover(char *tok[], const tdvi_expected *x, const tdv_case_result *r,
                                 seen_lines *seen, tdv_kite_check *out, tdv_err *err) {
  long k;
  int key = 0;
  double want, tol, got;
  char name[64], text[96];
  tdv_status st;
  if (!parse_index(tok[1], 1, &k))
    return bad_line(x, "handover: K must be an integer >= 1", err);
  while (key < 3 && strcmp(tok[2], handover_keys[key])) key++;
  if (key == 3) return bad_line(x, "handover: KEY must be T_total, T_active or T_passive", err);
  snprintf(name, sizeof name, "handover %ld %s", k, handover_keys[key]);
  if ((st = tdvi_expected_value(x, name, tok[3], tok[4], &want, &tol, err)) != TDV_OK) return st;
  if ((st = mark_seen(seen, x, LINE_T_TOTAL + key + NLINE * k, err)) != TDV_OK) return st;
  if (k > r->flips) {
    out->checked++;
    out->failed++;
    snprintf(text, sizeof text, "%s got none (%d flips)", name, (int)r->flips);
    tdvi_expected_note(out, text);
    return TDV_OK;
  }
  got = key == 0   ? r->flip[k - 1].handover.T_total
        : key == 1 ? r->flip[k - 1].handover.T_active
                   : r->flip[k - 1].handover.T_passive;
  tdvi_expected_compare(out, name, got, want, tol);
  return TDV_OK;
}

/* flips N TOL, refused N TOL. */
static tdv_status check_count(char *tok[], int line, const tdvi_expected *x,
                              const tdv_case_result *r, seen_lines *seen, tdv_kite_check *out,
                              tdv_err *err) {
  double want, tol;
  tdv_status st = tdvi_expected_value(x, tok[0], tok[1], tok[2], &want, &tol, err);
  if (st == TDV_OK) st = mark_seen(seen, x, line, err);
  if (st == TDV_OK)
    tdvi_expected_compare(out, tok[0], line == LINE_FLIPS ? r->flips : r->refused, want, tol);
  return st;
}

static tdv_status check_line(char *tok[], int ntok, const tdvi_expected *x,
                             const tdv_case_result *r, seen_lines *seen, tdv_kite_check *out,
                             tdv_err *err) {
  if (!strcmp(tok[0], "flips") || !strcmp(tok[0], "refused")) {
    if (ntok != 3) return bad_line(x, "expected '<flips|refused> N TOL'", err);
    return check_count(tok, !strcmp(tok[0], "flips") ? LINE_FLIPS : LINE_REFUSED, x, r, seen,
                       out, err);
  }
  if (!strcmp(tok[0], "flip")) {
    if (ntok != 6) return bad_line(x, "expected 'flip K A B C D'", err);
    return check_flip(tok, x, r, seen, out, err);
  }
  if (!strcmp(tok[0], "handover")) {
    if (ntok != 5) return bad_line(x, "expected 'handover K KEY VALUE TOL'", err);
    return check_handover(tok, x, r, seen, out, err);
  }
  return TDV_FAIL(err, TDV_EPARSE, "%s:%d: unknown key '%.60s'", x->path, x->line, tok[0]);
}

tdv_status tdv_case_check_expected(const char *path, const tdv_case_result *r,
                                   tdv_kite_check *out, tdv_err *err) {
  tdvi_expected x;
  seen_lines *seen;
  char *tok[TDVI_EXPECTED_MAX_TOKENS];
  int ntok, have_flips = 0;
  tdv_status st;
  if (!path || !r || !out) return TDV_FAIL(err, TDV_EINVAL, "case: NULL path, result or check");
  memset(out, 0, sizeof *out);
  x.path = path;
  x.line = 0;
  x.in = fopen(path, "r");
  if (!x.in) return TDV_FAIL(err, TDV_EIO, "%s: cannot open", path);
  seen = tdvi_calloc(1, sizeof *seen, "case: expected lines", err);
  st = seen ? TDV_OK : TDV_ENOMEM;
  while (st == TDV_OK && (st = tdvi_expected_next(&x, tok, &ntok, err)) == TDV_OK && ntok > 0) {
    have_flips |= !strcmp(tok[0], "flips");
    st = check_line(tok, ntok, &x, r, seen, out, err);
  }
  if (st == TDV_OK && !have_flips)
    st = TDV_FAIL(err, TDV_EPARSE, "%s: no 'flips' line", path);
  free(seen);
  fclose(x.in);
  return st;
}
