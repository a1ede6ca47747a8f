/*
 * mesh_io.c -- the final.mesh snapshot: write a mesh with its cells and
 * tensions, read it back strictly.  The format and its conventions are
 * documented in tdv_mesh_io.h.
 *
 * Writing checks every double before the first byte goes out, so a file
 * never holds "nan".  Reading is line based: each record is one line, so
 * a record's line number is its section's line plus its id plus one, and
 * every message names path:line.
 */
#define _POSIX_C_SOURCE 200809L /* fileno */

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "internal.h"
#include "tdv/tdv_file.h"
#include "tdv/tdv_ini.h"
#include "tdv/tdv_mesh_io.h"
#include "tdv/tdv_voronoi.h"

/* Longest line the reader accepts: a half-edge record is under 100
 * characters, so 4095 leaves room for long comments only. */
#define MESH_IO_LINE 4096

/* Most fields a record has (a face record has 7). */
#define MESH_IO_MAX_FIELDS 8

static const char *const kSections[3] = {"vertices", "faces", "half-edges"};

/* ---- writing ------------------------------------------------------------ */

/* First non-finite value of the mesh, fields, cell vertices or cell
 * centroids, named by its record. */
static tdv_status check_finite(const tdv_mesh *m, const tdv_fields *f,
                               const double *cc, const double *cx,
                               const double *cy, tdv_err *err) {
  tdv_idx i;
  for (i = 0; i < m->nv; ++i)
    if (!isfinite(m->x[i]) || !isfinite(m->y[i]) || !isfinite(cx[i]) ||
        !isfinite(cy[i]))
      return TDV_FAIL(err, TDV_ERANGE, "mesh_io: vertex %d not finite", (int)i);
  for (i = 0; i < m->nf; ++i)
    if (!isfinite(cc[2 * i]) || !isfinite(cc[2 * i + 1]))
      return TDV_FAIL(err, TDV_ERANGE, "mesh_io: cell vertex of face %d not finite",
                      (int)i);
  for (i = 0; i < f->nhe; ++i)
    if (!isfinite(f->T[i]) || !isfinite(f->Tp[i]))
      return TDV_FAIL(err, TDV_ERANGE, "mesh_io: tension of half-edge %d not finite",
                      (int)i);
  return TDV_OK;
}

/* The records; returns 0 when a write failed.  Free slots (tdv_mesh.h)
 * are left out and the live faces and half-edges numbered in id order
 * (newf[nf] is scratch), so the file is a mesh of the format as it is. */
static int write_body(FILE *fp, const tdv_mesh *m, const tdv_fields *f,
                      const double *cc, const unsigned char *ring, const double *cx,
                      const double *cy, const unsigned char *is_cell,
                      const char *revision, tdv_idx *newf) {
  int ok = 1;
  tdv_idx i, ne, nf, k = 0;
  tdv_mesh_live_counts(m, &ne, &nf);
  for (i = 0; i < m->nf; ++i) newf[i] = tdv_mesh_face_live(m, i) ? k++ : TDV_NONE;
  ok &= fprintf(fp,
                "# tdv mesh %d\n"
                "# revision %s\n"
                "# tension space: x y = vertex t_i of each cell, dimensionless "
                "(mean tension about 1)\n"
                "# cell space: cx cy = area centroid of the Voronoi cell "
                "(cell 1), or x y for a boundary vertex (cell 0)\n"
                "# faces counter-clockwise from v0 = origin of face_he; ccx ccy "
                "= cell vertex (the circumcentre in the Voronoi model); ring 1 = "
                "homeostatic boundary ring\n"
                "# half-edges 2e, 2e+1 are twins; face -1 on the boundary; T "
                "total intrinsic tension, Tp passive, active = T - Tp\n"
                "# numbers %%.17g, C locale; reading rebuilds edge ids "
                "canonically and matches tensions by (orig, dest)\n",
                TDV_MESH_IO_VERSION, revision) > 0;
  ok &= fprintf(fp, "vertices %d\n", (int)m->nv) > 0;
  for (i = 0; i < m->nv && ok; ++i)
    ok &= fprintf(fp, "%d %.17g %.17g %.17g %.17g %d\n", (int)i, m->x[i],
                  m->y[i], cx[i], cy[i], is_cell[i] ? 1 : 0) > 0;
  ok &= fprintf(fp, "faces %d\n", (int)nf) > 0;
  for (i = 0; i < m->nf && ok; ++i) {
    const tdv_idx h = m->face_he[i], g = h == TDV_NONE ? h : m->he_next[h];
    if (newf[i] == TDV_NONE) continue;
    ok &= fprintf(fp, "%d %d %d %d %.17g %.17g %d\n", (int)newf[i], (int)m->he_orig[h],
                  (int)m->he_orig[g], (int)m->he_orig[m->he_next[g]],
                  cc[2 * i], cc[2 * i + 1], ring && ring[i] ? 1 : 0) > 0;
  }
  ok &= fprintf(fp, "half-edges %d\n", (int)(2 * ne)) > 0;
  for (i = 0, k = 0; i < 2 * m->ne && ok; ++i) {
    const tdv_idx face = m->he_face[i];
    if (!tdv_mesh_edge_live(m, tdv_he_edge(i))) continue;
    ok &= fprintf(fp, "%d %d %d %d %.17g %.17g\n", (int)k++, (int)m->he_orig[i],
                  (int)tdv_mesh_he_dest(m, i), (int)(face == TDV_NONE ? face : newf[face]),
                  f->T[i], f->Tp[i]) > 0;
  }
  return ok && fflush(fp) == 0 && !ferror(fp);
}

tdv_status tdv_mesh_io_write(FILE *fp, const tdv_mesh *m, const tdv_fields *f,
                             const double *cc, const unsigned char *ring,
                             const char *revision, tdv_err *err) {
  double *cx, *cy;
  unsigned char *is_cell;
  tdv_idx *newf;
  tdv_status st;
  if (!fp || !m || !f || !cc || !revision)
    return TDV_FAIL(err, TDV_EINVAL, "mesh_io: NULL argument");
  if (f->nhe != 2 * m->ne)
    return TDV_FAIL(err, TDV_EINVAL, "mesh_io: %d tensions for %d half-edges",
                    (int)f->nhe, (int)(2 * m->ne));
  if (strchr(revision, '\n') || strchr(revision, '\r'))
    return TDV_FAIL(err, TDV_EINVAL, "mesh_io: revision holds a line break");
  cx = tdvi_calloc((size_t)m->nv, sizeof *cx, "mesh_io centroids", err);
  cy = tdvi_calloc((size_t)m->nv, sizeof *cy, "mesh_io centroids", err);
  is_cell = tdvi_calloc((size_t)m->nv, 1, "mesh_io cell flags", err);
  newf = tdvi_calloc((size_t)m->nf, sizeof *newf, "mesh_io face ids", err);
  if (!cx || !cy || !is_cell || !newf) {
    st = TDV_ENOMEM;
  } else {
    tdv_voronoi_cells(m, cc, NULL, cx, cy, NULL, NULL, is_cell);
    st = check_finite(m, f, cc, cx, cy, err);
    errno = 0;
    if (st == TDV_OK && !write_body(fp, m, f, cc, ring, cx, cy, is_cell, revision, newf))
      st = TDV_FAIL(err, TDV_EIO, "mesh_io: write failed: %s",
                    errno ? strerror(errno) : "stream error");
  }
  free(cx);
  free(cy);
  free(is_cell);
  free(newf);
  return st;
}

tdv_status tdv_mesh_io_write_path(const char *path, const tdv_mesh *m,
                                  const tdv_fields *f, const double *cc,
                                  const unsigned char *ring,
                                  const char *revision, tdv_err *err) {
  tdv_file_atomic af;
  tdv_status st;
  if (!path) return TDV_FAIL(err, TDV_EINVAL, "mesh_io: NULL path");
  st = tdv_file_atomic_open(&af, path, err);
  if (st != TDV_OK) return st;
  st = tdv_mesh_io_write(af.fp, m, f, cc, ring, revision, err);
  if (st != TDV_OK) {
    if (st == TDV_EIO && err) { /* name the file the writing was for */
      char why[sizeof err->msg];
      snprintf(why, sizeof why, "%s", err->msg);
      snprintf(err->msg, sizeof err->msg, "%.120s: %.120s", path, why);
    }
    tdv_file_atomic_discard(&af);
    return st;
  }
  return tdv_file_atomic_commit(&af, err);
}

/* ---- reading ------------------------------------------------------------ */

/* Fewest bytes of a record line ("0 0 0 0 0 0\n"): a count above the file
 * size over this cannot be met, so it is refused before any allocation. */
#define MESH_IO_MIN_RECORD 12

typedef struct reader {
  FILE *fp;
  const char *path;
  long size;  /* bytes in the file */
  int line;   /* number of the line in buf (of the last line at the end) */
  char buf[MESH_IO_LINE];
  char *tok[MESH_IO_MAX_FIELDS];
  int ntok;   /* fields on the line (may exceed MESH_IO_MAX_FIELDS) */
  tdv_err *err;
} reader;

#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static tdv_status perr(const reader *r, int line, const char *fmt, ...) {
  char what[200];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(what, sizeof what, fmt, ap);
  va_end(ap);
  return TDV_FAIL(r->err, TDV_EPARSE, "mesh_io %s:%d: %s", r->path, line, what);
}

/* Split buf at blanks and tabs into tok[] / ntok. */
static void split(reader *r) {
  char *p = r->buf;
  r->ntok = 0;
  for (;;) {
    while (*p == ' ' || *p == '\t') *p++ = '\0';
    if (!*p) return;
    if (r->ntok < MESH_IO_MAX_FIELDS) r->tok[r->ntok] = p;
    ++r->ntok;
    while (*p && *p != ' ' && *p != '\t') ++p;
  }
}

/* Read the next line into buf, split; *got = 0 at the end of the file. */
static tdv_status next_line(reader *r, int *got) {
  size_t len;
  const long before = ftell(r->fp);
  long after;
  *got = 0;
  errno = 0;
  if (!fgets(r->buf, sizeof r->buf, r->fp)) {
    if (ferror(r->fp))
      return TDV_FAIL(r->err, TDV_EIO, "mesh_io %s: read failed: %s", r->path,
                      strerror(errno));
    return TDV_OK;
  }
  ++r->line;
  len = strlen(r->buf);
  /* More bytes read than the string holds: a NUL byte (where ftell works). */
  after = ftell(r->fp);
  if (before >= 0 && after >= 0 && (size_t)(after - before) != len)
    return perr(r, r->line, "NUL byte in the line (not a text file)");
  if (len > 0 && r->buf[len - 1] == '\n') r->buf[--len] = '\0';
  else if (!feof(r->fp))
    return perr(r, r->line, "line longer than %d characters", MESH_IO_LINE - 1);
  if (len > 0 && r->buf[len - 1] == '\r') r->buf[--len] = '\0'; /* a CR LF line end */
  split(r);
  *got = 1;
  return TDV_OK;
}

static tdv_status parse_idx(const reader *r, const char *tok, long lo, long hi,
                            const char *what, tdv_idx *out) {
  char *end;
  long v;
  errno = 0;
  v = strtol(tok, &end, 10);
  if (end == tok || *end || errno == ERANGE || v < lo || v > hi)
    return perr(r, r->line, "%s '%s' is not an integer in [%ld, %ld]", what, tok,
                lo, hi);
  *out = (tdv_idx)v;
  return TDV_OK;
}

/* A number by the rule of every tdv text file (tdv_ini_decimal: decimal,
 * C locale, no hex, no inf or nan). */
static tdv_status parse_num(const reader *r, const char *tok, const char *what,
                            double *out) {
  if (tdv_ini_decimal(tok, strlen(tok), out) != TDV_OK)
    return perr(r, r->line, "%s '%.40s' is not a finite decimal number", what, tok);
  return TDV_OK;
}

static int section_index(const char *name) {
  int k;
  for (k = 0; k < 3; ++k)
    if (strcmp(name, kSections[k]) == 0) return k;
  return -1;
}

/* The header "name N" of section `which`, on the line in buf.  A count
 * is at most the file size over MESH_IO_MIN_RECORD. */
static tdv_status section(reader *r, int which, tdv_idx *count) {
  const long most = r->size / MESH_IO_MIN_RECORD;
  int k;
  char *end;
  if (r->ntok == 0) return perr(r, r->line, "empty line");
  k = section_index(r->tok[0]);
  if (k < 0) {
    (void)strtol(r->tok[0], &end, 10);
    if (which > 0 && end != r->tok[0] && *end == '\0')
      return perr(r, r->line, "more %s records than announced", kSections[which - 1]);
    return perr(r, r->line, "unknown section '%s' (expected '%s')", r->tok[0],
                kSections[which]);
  }
  if (k != which)
    return perr(r, r->line, "section '%s' where '%s' belongs", r->tok[0],
                kSections[which]);
  if (r->ntok != 2)
    return perr(r, r->line, "section header '%s N' has %d fields", r->tok[0], r->ntok);
  return parse_idx(r, r->tok[1], 0, most < INT32_MAX / 8 ? most : INT32_MAX / 8,
                   "record count", count);
}

/* Record `id` of `n` in section `which`, with nfields fields, into
 * tok[]. */
static tdv_status record(reader *r, int which, tdv_idx id, tdv_idx n,
                         int nfields) {
  int got;
  tdv_idx read_id = 0;
  tdv_status st = next_line(r, &got);
  if (st != TDV_OK) return st;
  if (!got)
    return perr(r, r->line, "file ends after %d of %d %s records", (int)id,
                (int)n, kSections[which]);
  if (r->ntok == 0) return perr(r, r->line, "empty line");
  if (r->tok[0][0] == '#') return perr(r, r->line, "comment inside a section");
  if (section_index(r->tok[0]) >= 0)
    return perr(r, r->line, "section '%s' after %d of %d %s records", r->tok[0],
                (int)id, (int)n, kSections[which]);
  if (r->ntok != nfields)
    return perr(r, r->line, "%s record has %d fields, expected %d",
                kSections[which], r->ntok, nfields);
  st = parse_idx(r, r->tok[0], 0, INT32_MAX, "id", &read_id);
  if (st == TDV_OK && read_id != id)
    st = perr(r, r->line, "id %d, expected %d", (int)read_id, (int)id);
  return st;
}

/* First line "# tdv mesh 2", then '#' comment lines; leaves the first
 * other line in buf. */
static tdv_status header(reader *r) {
  int got;
  tdv_idx version = 0;
  tdv_status st = next_line(r, &got);
  if (st != TDV_OK) return st;
  if (!got || r->ntok != 4 || strcmp(r->tok[0], "#") || strcmp(r->tok[1], "tdv") ||
      strcmp(r->tok[2], "mesh"))
    return perr(r, 1, "not a tdv mesh file (the first line must be '# tdv mesh %d')",
                TDV_MESH_IO_VERSION);
  if ((st = parse_idx(r, r->tok[3], 0, INT32_MAX, "format version", &version)))
    return st;
  if (version != TDV_MESH_IO_VERSION)
    return perr(r, 1, "format version %d; this build reads version %d",
                (int)version, TDV_MESH_IO_VERSION);
  do {
    if ((st = next_line(r, &got))) return st;
  } while (got && r->ntok > 0 && r->tok[0][0] == '#');
  if (!got) return perr(r, r->line, "file ends before section 'vertices'");
  return TDV_OK;
}

/* What the vertex and face sections hold. */
typedef struct mesh_text {
  tdv_idx nv, nf;
  double *xy;          /* [2 nv] */
  unsigned char *cell; /* [nv] the cell flags */
  tdv_idx *tri;        /* [3 nf] */
  double *cc;          /* [2 nf] the cell vertices */
  unsigned char *ring; /* [nf] the ring flags */
  int vline, fline;    /* lines of the two section headers */
} mesh_text;

static tdv_status read_vertices(reader *r, mesh_text *t) {
  tdv_status st = section(r, 0, &t->nv);
  tdv_idx v, flag = 0;
  double c;
  if (st != TDV_OK) return st;
  t->vline = r->line;
  t->xy = tdvi_calloc(2 * (size_t)t->nv, sizeof *t->xy, "mesh_io vertices", r->err);
  t->cell = tdvi_calloc((size_t)t->nv, 1, "mesh_io cell flags", r->err);
  if (!t->xy || !t->cell) return TDV_ENOMEM;
  for (v = 0; v < t->nv && st == TDV_OK; ++v) {
    if ((st = record(r, 0, v, t->nv, 6)) ||
        (st = parse_num(r, r->tok[1], "x", &t->xy[2 * v])) ||
        (st = parse_num(r, r->tok[2], "y", &t->xy[2 * v + 1])) ||
        (st = parse_num(r, r->tok[3], "cx", &c)) ||
        (st = parse_num(r, r->tok[4], "cy", &c)) ||
        (st = parse_idx(r, r->tok[5], 0, 1, "cell", &flag)))
      break;
    t->cell[v] = (unsigned char)flag;
  }
  return st;
}

static tdv_status read_faces(reader *r, mesh_text *t) {
  int got, k;
  tdv_idx f, ring = 0;
  tdv_status st = next_line(r, &got);
  if (st != TDV_OK) return st;
  if (!got) return perr(r, r->line, "file ends before section 'faces'");
  if ((st = section(r, 1, &t->nf))) return st;
  t->fline = r->line;
  t->tri = tdvi_calloc(3 * (size_t)t->nf, sizeof *t->tri, "mesh_io faces", r->err);
  t->cc = tdvi_calloc(2 * (size_t)t->nf, sizeof *t->cc, "mesh_io cell vertices", r->err);
  t->ring = tdvi_calloc((size_t)t->nf, 1, "mesh_io ring flags", r->err);
  if (!t->tri || !t->cc || !t->ring) return TDV_ENOMEM;
  for (f = 0; f < t->nf && st == TDV_OK; ++f) {
    if ((st = record(r, 1, f, t->nf, 7))) break;
    for (k = 0; k < 3 && st == TDV_OK; ++k)
      st = parse_idx(r, r->tok[1 + k], 0, (long)t->nv - 1, "vertex", &t->tri[3 * f + k]);
    if (st == TDV_OK) st = parse_num(r, r->tok[4], "ccx", &t->cc[2 * f]);
    if (st == TDV_OK) st = parse_num(r, r->tok[5], "ccy", &t->cc[2 * f + 1]);
    if (st == TDV_OK) st = parse_idx(r, r->tok[6], 0, 1, "ring", &ring);
    t->ring[f] = (unsigned char)ring;
  }
  return st;
}

/* The half-edge a -> b of m, or TDV_NONE: a walk around a. */
static tdv_idx find_he(const tdv_mesh *m, tdv_idx a, tdv_idx b) {
  const tdv_idx first = m->vert_he[a];
  tdv_idx h = first;
  do {
    if (tdv_mesh_he_dest(m, h) == b) return h;
    h = tdv_he_twin(m->he_prev[h]);
  } while (h != first);
  return TDV_NONE;
}

/* The half-edge section, matched to m by (orig, dest), into f. */
static tdv_status read_half_edges(reader *r, const tdv_mesh *m, tdv_fields *f) {
  unsigned char *seen;
  tdv_idx nhe, i, ends[3], h;
  int got, k;
  tdv_status st = next_line(r, &got);
  if (st != TDV_OK) return st;
  if (!got) return perr(r, r->line, "file ends before section 'half-edges'");
  if ((st = section(r, 2, &nhe))) return st;
  if (nhe != 2 * m->ne)
    return perr(r, r->line, "%d half-edges, the faces have %d", (int)nhe,
                (int)(2 * m->ne));
  if (!(seen = tdvi_calloc((size_t)nhe, 1, "mesh_io half-edges", r->err)))
    return TDV_ENOMEM;
  for (i = 0; i < nhe && st == TDV_OK; ++i) {
    static const char *const what[3] = {"orig", "dest", "face"};
    if ((st = record(r, 2, i, nhe, 6))) break;
    for (k = 0; k < 3 && st == TDV_OK; ++k)
      st = parse_idx(r, r->tok[1 + k], k == 2 ? -1 : 0,
                     (long)(k == 2 ? m->nf : m->nv) - 1, what[k], &ends[k]);
    if (st != TDV_OK) break;
    h = find_he(m, ends[0], ends[1]);
    if (h == TDV_NONE)
      st = perr(r, r->line, "no edge %d -> %d in the mesh of the faces",
                (int)ends[0], (int)ends[1]);
    else if (seen[h])
      st = perr(r, r->line, "half-edge %d -> %d given twice", (int)ends[0], (int)ends[1]);
    else if (m->he_face[h] != ends[2])
      st = perr(r, r->line, "face %d, but %d -> %d borders face %d", (int)ends[2],
                (int)ends[0], (int)ends[1], (int)m->he_face[h]);
    else if (!(st = parse_num(r, r->tok[4], "T", &f->T[h])))
      st = parse_num(r, r->tok[5], "Tp", &f->Tp[h]);
    if (st == TDV_OK) seen[h] = 1;
  }
  free(seen);
  return st;
}

/* Vertices reached from vertex 0 along edges: nv for one component.  -1
 * when the work array cannot be allocated. */
static tdv_idx reached_from_0(const tdv_mesh *m, tdv_err *err) {
  tdv_idx *stack = tdvi_calloc((size_t)m->nv, sizeof *stack, "mesh_io components", err);
  unsigned char *seen = tdvi_calloc((size_t)m->nv, 1, "mesh_io components", err);
  tdv_idx top = 0, count = 0;
  if (!stack || !seen) {
    free(stack);
    free(seen);
    return -1;
  }
  stack[top++] = 0;
  seen[0] = 1;
  while (top > 0) {
    const tdv_idx v = stack[--top], h0 = m->vert_he[v];
    tdv_idx h = h0;
    count++;
    do { /* the fan of v: every neighbour, the fans being whole (tdv_mesh_check) */
      const tdv_idx w = tdv_mesh_he_dest(m, h);
      if (!seen[w]) {
        seen[w] = 1;
        stack[top++] = w;
      }
      h = m->he_next[tdv_he_twin(h)];
    } while (h != h0);
  }
  free(stack);
  free(seen);
  return count;
}

/* The faces must form one oriented disk: tdv_mesh_check's topology (one
 * boundary loop, V - E + F = 1, manifold fans), one component (a disk
 * beside a closed surface also has one loop and V - E + F = 1), and with
 * geo every face strictly counter-clockwise, refused at its own line. */
static tdv_status check_disk(reader *r, const mesh_text *t, const tdv_mesh *m,
                             const tdv_geom *geo) {
  tdv_err local = {TDV_OK, NULL, 0, ""};
  tdv_idx f, reached;
  if (tdv_mesh_check(m, NULL, &local) != TDV_OK)
    return perr(r, t->fline, "the faces do not form a disk: %s", local.msg);
  reached = reached_from_0(m, r->err);
  if (reached < 0) return TDV_ENOMEM;
  if (reached != m->nv)
    return perr(r, t->fline,
                "the faces do not form a disk: %d of %d vertices connected to vertex 0 "
                "(more than one component)",
                (int)reached, (int)m->nv);
  for (f = 0; geo && f < t->nf; f++) {
    const tdv_idx *v = t->tri + 3 * f;
    const int o = geo->orient2d(t->xy + 2 * v[0], t->xy + 2 * v[1], t->xy + 2 * v[2]);
    double cc[2];
    if (o != 1)
      return perr(r, t->fline + 1 + f, "face %d (%d %d %d) is %s", (int)f, (int)v[0],
                  (int)v[1], (int)v[2],
                  o < 0 ? "clockwise: an inverted face (faces run counter-clockwise)"
                        : "degenerate: its corners are collinear");
    /* A cell vertex the geometry cannot construct (a face so flat that its
     * circumcentre overflows) would fail the first measurement, far from
     * this line. */
    if (geo->circumcenter &&
        geo->circumcenter(t->xy + 2 * v[0], t->xy + 2 * v[1], t->xy + 2 * v[2], cc, &local) !=
            TDV_OK)
      return local.code == TDV_ENOMEM
                 ? TDV_FAIL(r->err, TDV_ENOMEM, "%s", local.msg)
                 : perr(r, t->fline + 1 + f, "face %d (%d %d %d): no cell vertex: %.120s",
                        (int)f, (int)v[0], (int)v[1], (int)v[2], local.msg);
  }
  return TDV_OK;
}

/* The mesh of the faces into *out, checked to be an oriented disk, with
 * the cell flags checked against it. */
static tdv_status rebuild(reader *r, const mesh_text *t, const tdv_geom *geo, tdv_mesh **out) {
  tdv_err local;
  tdv_idx v;
  tdv_status st;
  tdv_mesh *m = tdv_mesh_alloc(t->nv, t->xy, t->nf, t->tri, &local);
  if (!m)
    return local.code == TDV_ENOMEM
               ? TDV_FAIL(r->err, TDV_ENOMEM, "%s", local.msg)
               : perr(r, t->fline, "the faces do not form a disk: %s", local.msg);
  if ((st = check_disk(r, t, m, geo)) != TDV_OK) {
    tdv_mesh_free(m);
    return st;
  }
  for (v = 0; v < t->nv; ++v)
    if (t->cell[v] != !tdv_mesh_vertex_boundary(m, v)) {
      tdv_mesh_free(m);
      return perr(r, t->vline + 1 + v, "vertex %d: cell %d, but it is %s vertex",
                  (int)v, t->cell[v], t->cell[v] ? "a boundary" : "an interior");
    }
  *out = m;
  return TDV_OK;
}

void tdv_mesh_io_faces_free(tdv_mesh_io_faces *faces) {
  if (!faces) return;
  free(faces->cell_vertices);
  free(faces->ring);
  faces->cell_vertices = NULL;
  faces->ring = NULL;
}

tdv_status tdv_mesh_io_read(const char *path, const tdv_geom *geo, tdv_mesh **m, tdv_fields **f,
                            tdv_mesh_io_faces *faces, tdv_err *err) {
  reader *r;
  mesh_text t = {0, 0, NULL, NULL, NULL, NULL, NULL, 0, 0};
  tdv_status st;
  int got;
  if (!path || !m || !f) return TDV_FAIL(err, TDV_EINVAL, "mesh_io: NULL argument");
  *m = NULL;
  *f = NULL;
  if (faces) {
    faces->cell_vertices = NULL;
    faces->ring = NULL;
  }
  if (!(r = tdvi_calloc(1, sizeof *r, "mesh_io reader", err))) return TDV_ENOMEM;
  r->path = path;
  r->err = err;
  if (!(r->fp = fopen(path, "r"))) {
    st = TDV_FAIL(err, TDV_EIO, "mesh_io %s: cannot open: %s", path, strerror(errno));
    free(r);
    return st;
  }
  {
    struct stat sb;
    if (fstat(fileno(r->fp), &sb) == 0 && S_ISDIR(sb.st_mode)) {
      st = TDV_FAIL(err, TDV_EIO, "mesh_io %s: a folder, not a mesh file", path);
      fclose(r->fp);
      free(r);
      return st;
    }
  }
  r->size = fseek(r->fp, 0, SEEK_END) == 0 ? ftell(r->fp) : -1;
  if (r->size < 0 || fseek(r->fp, 0, SEEK_SET) != 0) r->size = LONG_MAX;
  st = header(r);
  if (st == TDV_OK) st = read_vertices(r, &t);
  if (st == TDV_OK) st = read_faces(r, &t);
  if (st == TDV_OK) st = rebuild(r, &t, geo, m);
  if (st == TDV_OK && !(*f = tdv_fields_alloc(2 * (*m)->ne, err))) st = TDV_ENOMEM;
  if (st == TDV_OK) st = read_half_edges(r, *m, *f);
  if (st == TDV_OK) st = next_line(r, &got);
  if (st == TDV_OK && got)
    st = perr(r, r->line, "content after the last half-edge record");
  if (st != TDV_OK) {
    tdv_mesh_free(*m);
    tdv_fields_free(*f);
    *m = NULL;
    *f = NULL;
  }
  if (st == TDV_OK && faces) {
    faces->cell_vertices = t.cc;
    faces->ring = t.ring;
    t.cc = NULL;
    t.ring = NULL;
  }
  fclose(r->fp);
  free(t.xy);
  free(t.cell);
  free(t.tri);
  free(t.cc);
  free(t.ring);
  free(r);
  return st;
}
