/*
 * kite.c -- one hand-built kite (tdv_kite.h): the kite file's schema, its
 * validation with file:line and key, its evaluation through the T1 module
 * on a 4-vertex mesh, and the expected.txt comparator that `tdv kite DIR`
 * and the case tests share (its line syntax is expected.c's, shared with
 * the mesh-level cases).  PAPER: eq:Delaunay, app:passive_tension.
 * Prints nothing: `tdv kite` (app/cmd_kite.c) formats the result.
 */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "expected.h"
#include "internal.h"
#include "tdv/tdv_ini.h"
#include "tdv/tdv_kite.h"
#include "tdv/tdv_voronoi.h"

/* ---- the file schema ---------------------------------------------------- */

static const tdv_ini_section kite_sections[] = {
    {"kite", TDV_INI_ALWAYS,
     "shared edge a b; apex c left of a->b, apex d right (tension space)"},
    {"tension", offsetof(tdv_kite, has_tension),
     "intrinsic tensions per edge: total passive (both half-edges)"},
};

/* Any finite number is in range: the limits that depend on the context
 * (orientation, sign of a total) are checked by validate() below. */
#define POINT_KEY(sec, field, flags, doc)                                   \
  {sec, #field, TDV_INI_POINT, offsetof(tdv_kite, field), -DBL_MAX, DBL_MAX, \
   NULL, flags, doc}

static const tdv_ini_key kite_keys[] = {
    POINT_KEY("kite", a, TDV_INI_REQUIRED, "start of the shared edge"),
    POINT_KEY("kite", b, TDV_INI_REQUIRED, "end of the shared edge"),
    POINT_KEY("kite", c, TDV_INI_REQUIRED, "apex left of a->b"),
    POINT_KEY("kite", d, TDV_INI_REQUIRED, "apex right of a->b"),
    POINT_KEY("tension", ab, 0, "total passive of ab (default: length 0)"),
    POINT_KEY("tension", bc, 0, "total passive of bc (default: length 0)"),
    POINT_KEY("tension", ca, 0, "total passive of ca (default: length 0)"),
    POINT_KEY("tension", ad, 0, "total passive of ad (default: length 0)"),
    POINT_KEY("tension", db, 0, "total passive of db (default: length 0)"),
};

enum { KEY_A, KEY_B, KEY_C, KEY_D, KEY_AB, NKEYS = KEY_AB + 5 };

static const tdv_ini_schema kite_schema = {
    kite_sections, sizeof kite_sections / sizeof kite_sections[0], kite_keys,
    sizeof kite_keys / sizeof kite_keys[0]};

/* The five edges in the order of the keys ab bc ca ad db, as pairs of the
 * mesh vertices a = 0, b = 1, c = 2, d = 3. */
static const int edge_ends[5][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {3, 1}};

/* A point of the kite (key KEY_A..KEY_D) or an edge's (total, passive)
 * (KEY_AB..), found through the schema's offsets. */
static const double *field(const tdv_kite *k, int key) {
  return (const double *)((const char *)k + kite_keys[key].offset);
}

static const double *vertex(const tdv_kite *k, int v) {
  return field(k, KEY_A + v);
}

void tdv_kite_default_tensions(tdv_kite *k, const int *given) {
  for (int i = 0; i < 5; i++) {
    const double *p = vertex(k, edge_ends[i][0]), *q = vertex(k, edge_ends[i][1]);
    double *t = (double *)((char *)k + kite_keys[KEY_AB + i].offset);
    if (given && given[i]) continue;
    /* The same expression as tdv_mesh_edge_length. */
    t[0] = hypot(q[0] - p[0], q[1] - p[1]);
    t[1] = 0.0;
  }
}

/* ---- validation --------------------------------------------------------- */

/* Where a kite came from: a file (path and per-key lines) or code. */
typedef struct origin {
  const char *path; /* NULL: built in code */
  const int *lines; /* [NKEYS] */
} origin;

/* From a file every content error is TDV_EPARSE at the key's line; from
 * code it keeps its own code. */
static tdv_status reject(const origin *o, int key, tdv_status code,
                         const char *what, tdv_err *err) {
  const tdv_ini_key *kk = &kite_keys[key];
  if (!o->path)
    return TDV_FAIL(err, code, "kite: %s: %s", kk->name, what);
  if (o->lines[key] == 0) /* a tension left out: its default, derived from the corners */
    return TDV_FAIL(err, TDV_EPARSE, "%s: [%s] %s (not given: the default from the corners): %s",
                    o->path, kk->section, kk->name, what);
  return TDV_FAIL(err, TDV_EPARSE, "%s:%d: [%s] %s: %s", o->path,
                  o->lines[key], kk->section, kk->name, what);
}

static tdv_status validate_values(const tdv_kite *k, const origin *o,
                                  tdv_err *err) {
  for (int v = 0; v < 4; v++)
    if (!isfinite(vertex(k, v)[0]) || !isfinite(vertex(k, v)[1]))
      return reject(o, KEY_A + v, TDV_ERANGE, "not finite", err);
  for (int i = 0; i < 5; i++) {
    const double *t = field(k, KEY_AB + i);
    if (!isfinite(t[0]) || !isfinite(t[1]))
      return reject(o, KEY_AB + i, TDV_ERANGE, "not finite", err);
    /* A passive part above the total is legal (negative active tension);
     * a negative total tension is not a tension. */
    if (t[0] < 0.0)
      return reject(o, KEY_AB + i, TDV_EINVAL, "negative total tension", err);
  }
  return TDV_OK;
}

/*
 *            c           c strictly left of a->b  (orient a b c = +1)
 *           / \          d strictly right of a->b (orient b a d = +1)
 *          a---b         strictly convex: a and b on opposite sides of cd
 *           \ /          (orient d c a = +1, orient c d b = +1), exactly
 *            d           what tdv_mesh_flip demands before it flips ab.
 */
static tdv_status validate_shape(const tdv_kite *k, const tdv_geom *geo,
                                 const origin *o, tdv_err *err) {
  int s = geo->orient2d(k->a, k->b, k->c);
  if (s == 0)
    return reject(o, KEY_C, TDV_EDEGEN, "triangle a b c is collinear", err);
  if (s < 0)
    return reject(o, KEY_C, TDV_EDEGEN,
                  "not left of a->b (triangle a b c must be counter-clockwise)",
                  err);
  s = geo->orient2d(k->b, k->a, k->d);
  if (s == 0)
    return reject(o, KEY_D, TDV_EDEGEN, "triangle b a d is collinear", err);
  if (s < 0)
    return reject(o, KEY_D, TDV_EDEGEN,
                  "not right of a->b (triangle b a d must be counter-clockwise)",
                  err);
  if (geo->orient2d(k->d, k->c, k->a) != 1)
    return reject(o, KEY_A, TDV_EDEGEN,
                  "the kite is not strictly convex at a (the flip of ab "
                  "would be refused)",
                  err);
  if (geo->orient2d(k->c, k->d, k->b) != 1)
    return reject(o, KEY_B, TDV_EDEGEN,
                  "the kite is not strictly convex at b (the flip of ab "
                  "would be refused)",
                  err);
  return TDV_OK;
}

static tdv_status validate(const tdv_kite *k, const tdv_geom *geo,
                           const origin *o, tdv_err *err) {
  tdv_status st = validate_values(k, o, err);
  return st != TDV_OK ? st : validate_shape(k, geo, o, err);
}

/* The shared tail of loading: defaults for the tensions not given, then
 * the checks that name name:line. */
static tdv_status load_with(tdv_status st, const char *name, const tdv_geom *geo, tdv_kite *k,
                            int *lines, tdv_err *err) {
  int given[5];
  origin o;
  if (st != TDV_OK) return st;
  for (int i = 0; i < 5; i++) given[i] = lines[KEY_AB + i] != 0;
  tdv_kite_default_tensions(k, given);
  o.path = name;
  o.lines = lines;
  return validate(k, geo, &o, err);
}

tdv_status tdv_kite_load(const char *path, const tdv_geom *geo, tdv_kite *k,
                         tdv_err *err) {
  int lines[NKEYS];
  if (!path || !geo || !geo->orient2d || !k)
    return TDV_FAIL(err, TDV_EINVAL, "kite: NULL path, geometry or kite");
  memset(k, 0, sizeof *k);
  return load_with(tdv_ini_load_file(path, &kite_schema, k, lines, err), path, geo, k, lines,
                   err);
}

tdv_status tdv_kite_parse(const char *text, const char *name, const tdv_geom *geo,
                          tdv_kite *k, tdv_err *err) {
  int lines[NKEYS];
  if (!text || !name || !geo || !geo->orient2d || !k)
    return TDV_FAIL(err, TDV_EINVAL, "kite: NULL text, name, geometry or kite");
  memset(k, 0, sizeof *k);
  return load_with(tdv_ini_load_string(text, name, &kite_schema, k, lines, err), name, geo, k,
                   lines, err);
}

/* ---- evaluation --------------------------------------------------------- */

/* Index (ab bc ca ad db) of the kite edge joining mesh vertices u and v. */
static int edge_index(tdv_idx u, tdv_idx v) {
  for (int i = 0; i < 5; i++)
    if ((edge_ends[i][0] == u && edge_ends[i][1] == v) ||
        (edge_ends[i][0] == v && edge_ends[i][1] == u))
      return i;
  return -1;
}

/* The mesh's one interior edge: ab, by construction. */
static tdv_idx interior_edge(const tdv_mesh *m) {
  for (tdv_idx e = 0; e < m->ne; e++)
    if (tdv_mesh_edge_interior(m, e)) return e;
  return TDV_NONE;
}

/* Everything but the allocation: m and f built from k, e = ab. */
static tdv_status evaluate(tdv_mesh *m, tdv_fields *f, const tdv_geom *exact,
                           const tdv_geom *naive, tdv_kite_result *r,
                           tdv_err *err) {
  tdv_idx e = interior_edge(m);
  tdv_status st;
  if (e == TDV_NONE || m->he_orig[2 * e] != 0 || m->he_orig[2 * e + 1] != 1)
    return TDV_FAIL(err, TDV_EINTERNAL, "kite: the mesh has no edge a->b");
  if ((st = tdv_t1_incircle(m, e, exact, &r->incircle, err)) != TDV_OK ||
      (st = tdv_t1_incircle(m, e, naive, &r->incircle_naive, err)) != TDV_OK ||
      (st = tdv_t1_decide(m, e, exact, 0.0, &r->flips, err)) != TDV_OK ||
      (st = tdv_t1_handover(m, f, e, &r->handover, err)) != TDV_OK)
    return st;
  r->interface_length = tdv_voronoi_interface_length(m, e);
  if (!isfinite(r->interface_length))
    return TDV_FAIL(err, TDV_ERANGE, "kite: the interface length of ab overflows");
  /* After the flip edge e is cd, with half-edge 2e running d -> c inside
   * (d, c, a): its in-circle test is that of b against circle(d, c, a). */
  if ((st = tdv_mesh_flip(m, e, exact, err)) != TDV_OK ||
      (st = tdv_t1_incircle(m, e, naive, &r->incircle_naive_flipped, err)) !=
          TDV_OK)
    return st;
  r->both_illegal_naive = r->incircle_naive > 0 && r->incircle_naive_flipped > 0;
  return TDV_OK;
}

tdv_status tdv_kite_eval(const tdv_kite *k, const tdv_geom *exact,
                         const tdv_geom *naive, tdv_kite_result *r,
                         tdv_err *err) {
  static const tdv_idx tri[6] = {0, 1, 2, 1, 0, 3};
  const origin o = {NULL, NULL};
  double xy[8];
  tdv_mesh *m;
  tdv_fields *f = NULL;
  tdv_status st;
  if (!k || !exact || !exact->orient2d || !exact->incircle || !naive ||
      !naive->incircle || !r)
    return TDV_FAIL(err, TDV_EINVAL, "kite: NULL kite, geometry or result");
  if ((st = validate(k, exact, &o, err)) != TDV_OK) return st;
  for (int v = 0; v < 4; v++) {
    xy[2 * v] = vertex(k, v)[0];
    xy[2 * v + 1] = vertex(k, v)[1];
  }
  /* Fixed, valid triangles over four used vertices: only an allocation can
   * fail here. */
  m = tdv_mesh_alloc(4, xy, 2, tri, err);
  if (m) f = tdv_fields_alloc(2 * m->ne, err);
  if (!f) {
    tdv_mesh_free(m);
    return TDV_ENOMEM;
  }
  for (tdv_idx h = 0; h < f->nhe; h++) {
    const double *t =
        field(k, KEY_AB + edge_index(m->he_orig[h], tdv_mesh_he_dest(m, h)));
    f->T[h] = t[0];
    f->Tp[h] = t[1];
  }
  st = evaluate(m, f, exact, naive, r, err);
  tdv_fields_free(f);
  tdv_mesh_free(m);
  return st;
}

/* ---- expected.txt (the line syntax is expected.c's) --------------------- */

static const char *const result_keys[] = {
    "incircle",         "incircle_naive",     "incircle_naive_flipped",
    "interface_length", "flips",              "both_illegal_naive",
    "handover.T_total", "handover.T_active",  "handover.T_passive"};
#define NRESULT (sizeof result_keys / sizeof result_keys[0])

static double result_value(const tdv_kite_result *r, size_t i) {
  const double v[NRESULT] = {r->incircle,
                             r->incircle_naive,
                             r->incircle_naive_flipped,
                             r->interface_length,
                             r->flips,
                             r->both_illegal_naive,
                             r->handover.T_total,
                             r->handover.T_active,
                             r->handover.T_passive};
  return v[i];
}

/* One value line: tokens key value tolerance. */
static tdv_status check_line(char *tok[3], const tdvi_expected *x, const tdv_kite_result *r,
                             unsigned *seen, tdv_kite_check *out, tdv_err *err) {
  size_t i = 0;
  double want, tol;
  tdv_status st;
  while (i < NRESULT && strcmp(tok[0], result_keys[i])) i++;
  if (i == NRESULT)
    return TDV_FAIL(err, TDV_EPARSE, "%s:%d: unknown key '%.60s'", x->path, x->line, tok[0]);
  if (*seen & (1u << i))
    return TDV_FAIL(err, TDV_EPARSE, "%s:%d: %s given twice", x->path, x->line, tok[0]);
  *seen |= 1u << i;
  if ((st = tdvi_expected_value(x, tok[0], tok[1], tok[2], &want, &tol, err)) != TDV_OK)
    return st;
  tdvi_expected_compare(out, tok[0], result_value(r, i), want, tol);
  return TDV_OK;
}

static tdv_status check_stream(tdvi_expected *x, const tdv_kite_result *r, tdv_kite_check *out,
                               tdv_err *err) {
  char *tok[TDVI_EXPECTED_MAX_TOKENS];
  unsigned seen = 0;
  int ntok;
  tdv_status st;
  while ((st = tdvi_expected_next(x, tok, &ntok, err)) == TDV_OK && ntok > 0) {
    if (ntok != 3)
      return TDV_FAIL(err, TDV_EPARSE, "%s:%d: expected 'key value tolerance'", x->path,
                      x->line);
    if ((st = check_line(tok, x, r, &seen, out, err)) != TDV_OK) return st;
  }
  if (st != TDV_OK) return st;
  if (out->checked == 0) return TDV_FAIL(err, TDV_EPARSE, "%s: no expected values", x->path);
  return TDV_OK;
}

tdv_status tdv_kite_check_expected(const char *path, const tdv_kite_result *r,
                                   tdv_kite_check *out, tdv_err *err) {
  tdvi_expected x;
  tdv_status st;
  if (!path || !r || !out)
    return TDV_FAIL(err, TDV_EINVAL, "kite: NULL path, result or check");
  memset(out, 0, sizeof *out);
  x.path = path;
  x.line = 0;
  x.in = fopen(path, "r");
  if (!x.in) return TDV_FAIL(err, TDV_EIO, "%s: cannot open", path);
  st = check_stream(&x, r, out, err);
  fclose(x.in);
  return st;
}
