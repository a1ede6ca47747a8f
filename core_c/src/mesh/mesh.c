/*
 * mesh.c -- the half-edge tension triangulation: build from a triangle list,
 * clone, free, the edge flip, kites, edge lengths and canonical triangles.
 *
 * With mesh_exchange.c the only writer of topology (tdv_mesh.h).  Invariants are checked by
 * mesh_check.c; this file keeps them.  Does not decide flips (t1.c) and does
 * not touch positions after the build.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "mesh_internal.h"
#include "tdv/tdv_mesh.h"

/* ---- allocation --------------------------------------------------------- */

/* Allocate the struct and every array for the given counts (all zero).
 * NULL with err filled on failure, nothing leaked. */
tdv_mesh *tdvi_mesh_new(tdv_idx nv, tdv_idx ne, tdv_idx nf, tdv_err *err) {
  tdv_mesh *m = tdvi_calloc(1, sizeof *m, "mesh", err);
  size_t nhe = 2 * (size_t)ne;
  if (!m) return NULL;
  m->nv = nv;
  m->ne = ne;
  m->nf = nf;
  if (!(m->x = tdvi_calloc((size_t)nv, sizeof(double), "mesh x", err)) ||
      !(m->y = tdvi_calloc((size_t)nv, sizeof(double), "mesh y", err)) ||
      !(m->vert_he = tdvi_calloc((size_t)nv, sizeof(tdv_idx), "mesh vert_he", err)) ||
      !(m->he_next = tdvi_calloc(nhe, sizeof(tdv_idx), "mesh he_next", err)) ||
      !(m->he_prev = tdvi_calloc(nhe, sizeof(tdv_idx), "mesh he_prev", err)) ||
      !(m->he_orig = tdvi_calloc(nhe, sizeof(tdv_idx), "mesh he_orig", err)) ||
      !(m->he_face = tdvi_calloc(nhe, sizeof(tdv_idx), "mesh he_face", err)) ||
      !(m->face_he = tdvi_calloc((size_t)nf, sizeof(tdv_idx), "mesh face_he", err))) {
    tdv_mesh_free(m);
    return NULL;
  }
  return m;
}

tdv_mesh *tdv_mesh_alloc_empty(tdv_idx nv, tdv_idx ne, tdv_idx nf, tdv_err *err) {
  if (nv < 3 || ne < 3 || nf < 1) {
    TDV_FAIL(err, TDV_EINVAL, "mesh: empty mesh of %d vertices, %d edges, %d faces", (int)nv,
             (int)ne, (int)nf);
    return NULL;
  }
  return tdvi_mesh_new(nv, ne, nf, err);
}

void tdv_mesh_free(tdv_mesh *m) {
  if (!m) return;
  free(m->x);
  free(m->y);
  free(m->vert_he);
  free(m->he_next);
  free(m->he_prev);
  free(m->he_orig);
  free(m->he_face);
  free(m->face_he);
  free(m);
}

tdv_mesh *tdv_mesh_clone(const tdv_mesh *m, tdv_err *err) {
  if (!m) {
    TDV_FAIL(err, TDV_EINVAL, "mesh: clone of NULL");
    return NULL;
  }
  return tdv_mesh_reserve(m, 0, 0, err); /* the same arrays, no free slot added */
}

/* ---- build from triangles ---------------------------------------------- */

/* One directed side u -> v of an input triangle, at slot 3f + k. */
typedef struct side {
  tdv_idx lo, hi; /* min(u, v), max(u, v): the undirected edge */
  tdv_idx up;     /* 1 when u < v: the side runs along half-edge 2e */
  tdv_idx slot;   /* 3f + k */
} side;

/* Total order (lo, hi, up, slot): equal undirected edges become adjacent and
 * a repeated directed edge is a neighbour of its first use. */
static int side_cmp(const void *pa, const void *pb) {
  const side *a = pa, *b = pb;
  if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
  if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
  if (a->up != b->up) return a->up < b->up ? -1 : 1;
  return (a->slot > b->slot) - (a->slot < b->slot);
}

static tdv_status check_triangles(tdv_idx nv, tdv_idx nf, const tdv_idx *tri,
                                  tdv_err *err) {
  for (tdv_idx f = 0; f < nf; f++) {
    const tdv_idx *t = tri + 3 * (size_t)f;
    for (int k = 0; k < 3; k++)
      if (t[k] < 0 || t[k] >= nv)
        return TDV_FAIL(err, TDV_ETOPO,
                        "mesh: triangle %d has vertex id %d outside [0, %d)",
                        (int)f, (int)t[k], (int)nv);
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0])
      return TDV_FAIL(err, TDV_ETOPO,
                      "mesh: triangle %d (%d %d %d) repeats a vertex", (int)f,
                      (int)t[0], (int)t[1], (int)t[2]);
  }
  return TDV_OK;
}

/* Sort the 3nf sides and count undirected edges; a directed edge used twice
 * (a duplicated or mis-oriented triangle) is TDV_ETOPO. */
static tdv_status sort_sides(side *s, tdv_idx nf, const tdv_idx *tri,
                             tdv_idx *ne, tdv_err *err) {
  size_t ns = 3 * (size_t)nf;
  tdv_idx count = 0;
  for (size_t i = 0; i < ns; i++) {
    tdv_idx u = tri[i], v = tri[i - i % 3 + (i % 3 + 1) % 3];
    s[i].lo = u < v ? u : v;
    s[i].hi = u < v ? v : u;
    s[i].up = u < v;
    s[i].slot = (tdv_idx)i;
  }
  qsort(s, ns, sizeof *s, side_cmp);
  for (size_t i = 0; i < ns; i++) {
    if (i > 0 && s[i].lo == s[i - 1].lo && s[i].hi == s[i - 1].hi) {
      if (s[i].up == s[i - 1].up) {
        tdv_idx u = s[i].up ? s[i].lo : s[i].hi, v = s[i].up ? s[i].hi : s[i].lo;
        return TDV_FAIL(err, TDV_ETOPO,
                        "mesh: directed edge %d->%d used by triangles %d and %d "
                        "(duplicated or mis-oriented triangle)",
                        (int)u, (int)v, (int)(s[i - 1].slot / 3),
                        (int)(s[i].slot / 3));
      }
      continue;
    }
    count++;
  }
  *ne = count;
  return TDV_OK;
}

/* Fill origins, faces and the face cycles from the sorted sides.  Half-edges
 * that no triangle uses keep face TDV_NONE: they are the boundary. */
static void fill_faces(tdv_mesh *m, const side *s, tdv_idx *he_of_slot) {
  size_t ns = 3 * (size_t)m->nf;
  tdv_idx e = -1;
  for (tdv_idx h = 0; h < 2 * m->ne; h++) m->he_face[h] = TDV_NONE;
  for (size_t i = 0; i < ns; i++) {
    if (i == 0 || s[i].lo != s[i - 1].lo || s[i].hi != s[i - 1].hi) {
      e++;
      m->he_orig[2 * e] = s[i].lo;
      m->he_orig[2 * e + 1] = s[i].hi;
    }
    he_of_slot[s[i].slot] = 2 * e + (s[i].up ? 0 : 1);
  }
  for (tdv_idx f = 0; f < m->nf; f++) {
    for (int k = 0; k < 3; k++) {
      tdv_idx h = he_of_slot[3 * f + k], hn = he_of_slot[3 * f + (k + 1) % 3];
      m->he_face[h] = f;
      m->he_next[h] = hn;
      m->he_prev[hn] = h;
    }
    m->face_he[f] = he_of_slot[3 * f];
  }
}

/* Link the boundary loop and set vert_he; check that every vertex is used
 * and has at most one boundary gap.  bout[nv] is scratch.
 *
 *   boundary half-edge h = u -> v (face NONE, exterior on its left):
 *   next(h) = the boundary half-edge leaving v, so the loop runs clockwise
 *   around the patch. */
static tdv_status link_boundary(tdv_mesh *m, tdv_idx *bout, tdv_err *err) {
  tdv_idx nhe = 2 * m->ne;
  for (tdv_idx v = 0; v < m->nv; v++) bout[v] = m->vert_he[v] = TDV_NONE;
  for (tdv_idx h = 0; h < nhe; h++) {
    tdv_idx v = m->he_orig[h];
    if (m->vert_he[v] == TDV_NONE) m->vert_he[v] = h; /* lowest outgoing id */
    if (m->he_face[h] != TDV_NONE) continue;
    if (bout[v] != TDV_NONE)
      return TDV_FAIL(err, TDV_ETOPO,
                      "mesh: vertex %d is pinched (non-manifold): boundary "
                      "half-edges %d and %d both leave it",
                      (int)v, (int)bout[v], (int)h);
    bout[v] = h;
  }
  for (tdv_idx v = 0; v < m->nv; v++) {
    if (m->vert_he[v] == TDV_NONE)
      return TDV_FAIL(err, TDV_ETOPO, "mesh: vertex %d is used by no triangle",
                      (int)v);
    if (bout[v] != TDV_NONE) m->vert_he[v] = bout[v];
  }
  /* At every vertex as many boundary half-edges enter as leave (each face
   * at v has one side leaving and one entering v, and so does each edge), so
   * bout[dest(h)] exists and the links are a permutation. */
  for (tdv_idx h = 0; h < nhe; h++) {
    if (m->he_face[h] != TDV_NONE) continue;
    m->he_next[h] = bout[tdv_mesh_he_dest(m, h)];
    m->he_prev[m->he_next[h]] = h;
  }
  return TDV_OK;
}

/* Every vertex's outgoing half-edges must form one rotation cycle
 * h -> next(twin(h)) (clockwise), i.e. one fan: a disk or a half-disk.  A
 * shorter orbit than the vertex's degree means a second fan at the vertex.
 * deg[nv] is scratch. */
static tdv_status check_fans(const tdv_mesh *m, tdv_idx *deg, tdv_err *err) {
  tdv_idx nhe = 2 * m->ne;
  for (tdv_idx v = 0; v < m->nv; v++) deg[v] = 0;
  for (tdv_idx h = 0; h < nhe; h++) deg[m->he_orig[h]]++;
  for (tdv_idx v = 0; v < m->nv; v++) {
    tdv_idx h = m->vert_he[v], len = 0;
    do {
      h = m->he_next[tdv_he_twin(h)];
      len++;
    } while (h != m->vert_he[v] && len <= nhe);
    if (len != deg[v])
      return TDV_FAIL(err, TDV_ETOPO,
                      "mesh: vertex %d is non-manifold: its %d outgoing "
                      "half-edges form more than one fan",
                      (int)v, (int)deg[v]);
  }
  return TDV_OK;
}

static tdv_status check_build_args(tdv_idx nv, const double *xy, tdv_idx nf,
                                   const tdv_idx *tri, tdv_err *err) {
  if (nv < 3 || nf < 1 || !xy || !tri)
    return TDV_FAIL(err, TDV_EINVAL,
                    "mesh: need nv >= 3, nf >= 1 and arrays (nv %d, nf %d)",
                    (int)nv, (int)nf);
  if ((size_t)nf > (size_t)INT32_MAX / 6)
    return TDV_FAIL(err, TDV_EINVAL, "mesh: %d triangles overflow the ids",
                    (int)nf);
  for (tdv_idx v = 0; v < nv; v++)
    if (!isfinite(xy[2 * v]) || !isfinite(xy[2 * v + 1]))
      return TDV_FAIL(err, TDV_ERANGE, "mesh: position of vertex %d not finite",
                      (int)v);
  return TDV_OK;
}

tdv_mesh *tdv_mesh_alloc(tdv_idx nv, const double *xy, tdv_idx nf,
                         const tdv_idx *tri, tdv_err *err) {
  tdv_mesh *m = NULL;
  side *s = NULL;
  tdv_idx *scratch = NULL, ne = 0;
  tdv_status st = check_build_args(nv, xy, nf, tri, err);
  if (st == TDV_OK) st = check_triangles(nv, nf, tri, err);
  if (st != TDV_OK) return NULL;
  s = tdvi_calloc(3 * (size_t)nf, sizeof *s, "mesh sides", err);
  /* scratch holds the half-edge of each slot, then the boundary links. */
  scratch = tdvi_calloc(3 * (size_t)nf + (size_t)nv, sizeof *scratch,
                        "mesh scratch", err);
  if (!s || !scratch) goto done;
  if (sort_sides(s, nf, tri, &ne, err) != TDV_OK) goto done;
  m = tdvi_mesh_new(nv, ne, nf, err);
  if (!m) goto done;
  for (tdv_idx v = 0; v < nv; v++) {
    m->x[v] = xy[2 * v];
    m->y[v] = xy[2 * v + 1];
  }
  fill_faces(m, s, scratch);
  if (link_boundary(m, scratch, err) != TDV_OK || check_fans(m, scratch, err) != TDV_OK) {
    tdv_mesh_free(m);
    m = NULL;
  }
done:
  free(s);
  free(scratch);
  return m;
}

/* ---- kites and flips --------------------------------------------------- */

tdv_status tdv_mesh_kite(const tdv_mesh *m, tdv_idx e, tdv_idx k[4],
                         tdv_err *err) {
  tdv_idx h0 = 2 * e, h1 = 2 * e + 1;
  if (e < 0 || e >= m->ne)
    return TDV_FAIL(err, TDV_EINVAL, "mesh: edge %d outside [0, %d)", (int)e,
                    (int)m->ne);
  if (!tdv_mesh_edge_interior(m, e))
    return TDV_FAIL(err, TDV_EINVAL, "mesh: edge %d is on the boundary",
                    (int)e);
  k[0] = m->he_orig[h0];
  k[1] = m->he_orig[h1];
  k[2] = m->he_orig[m->he_prev[h0]];
  k[3] = m->he_orig[m->he_prev[h1]];
  return TDV_OK;
}

int tdvi_mesh_joined(const tdv_mesh *m, tdv_idx u, tdv_idx w) {
  tdv_idx h = m->vert_he[u];
  do {
    if (tdv_mesh_he_dest(m, h) == w) return 1;
    h = m->he_next[tdv_he_twin(h)];
  } while (h != m->vert_he[u]);
  return 0;
}

static void position(const tdv_mesh *m, tdv_idx v, double p[2]) {
  p[0] = m->x[v];
  p[1] = m->y[v];
}

void tdvi_mesh_set_face(tdv_mesh *m, tdv_idx f, tdv_idx h, tdv_idx p, tdv_idx q) {
  m->he_next[h] = p;
  m->he_next[p] = q;
  m->he_next[q] = h;
  m->he_prev[p] = h;
  m->he_prev[q] = p;
  m->he_prev[h] = q;
  m->he_face[h] = m->he_face[p] = m->he_face[q] = f;
  m->face_he[f] = h;
}

/*
 *          c                      c
 *     p0  / \  n0                /|\
 *        /f0 \                  / | \
 *       a--h0-b      -->       a f0|f1 b     h0 = d->c, h1 = c->d
 *        \f1 /                  \ | /
 *     n1  \ /  p1                \|/
 *          d                      d
 *
 * f0 becomes (h0, p0, n1) = (d, c, a); f1 becomes (h1, p1, n0) = (c, d, b).
 * All validation happens before the first write, so a refusal leaves m
 * untouched.
 */
tdv_status tdv_mesh_flip(tdv_mesh *m, tdv_idx e, const tdv_geom *geo,
                         tdv_err *err) {
  tdv_idx k[4], h0 = 2 * e, h1 = 2 * e + 1, n0, p0, n1, p1, f0, f1;
  double pa[2], pb[2], pc[2], pd[2];
  tdv_status st;
  if (!geo || !geo->orient2d)
    return TDV_FAIL(err, TDV_EINVAL, "mesh: flip of edge %d without geometry",
                    (int)e);
  st = tdv_mesh_kite(m, e, k, err);
  if (st != TDV_OK) return st;
  if (tdvi_mesh_joined(m, k[2], k[3]))
    return TDV_FAIL(err, TDV_ETOPO,
                    "mesh: flip of edge %d refused: apices %d and %d are "
                    "already joined",
                    (int)e, (int)k[2], (int)k[3]);
  position(m, k[0], pa);
  position(m, k[1], pb);
  position(m, k[2], pc);
  position(m, k[3], pd);
  if (geo->orient2d(pc, pd, pb) != 1 || geo->orient2d(pd, pc, pa) != 1)
    return TDV_FAIL(err, TDV_EDEGEN,
                    "mesh: flip of edge %d refused: kite %d %d %d %d is not "
                    "strictly convex",
                    (int)e, (int)k[0], (int)k[1], (int)k[2], (int)k[3]);
  n0 = m->he_next[h0];
  p0 = m->he_prev[h0];
  n1 = m->he_next[h1];
  p1 = m->he_prev[h1];
  f0 = m->he_face[h0];
  f1 = m->he_face[h1];
  if (m->vert_he[k[0]] == h0) m->vert_he[k[0]] = n1;
  if (m->vert_he[k[1]] == h1) m->vert_he[k[1]] = n0;
  m->he_orig[h0] = k[3];
  m->he_orig[h1] = k[2];
  tdvi_mesh_set_face(m, f0, h0, p0, n1);
  tdvi_mesh_set_face(m, f1, h1, p1, n0);
  /* Topology only: the convexity test above already made both new faces
   * counter-clockwise, and no other face changed. */
  return tdvi_mesh_changed(m, "the flip of edge", e, err);
}

tdv_status tdvi_mesh_changed(const tdv_mesh *m, const char *what, tdv_idx id, tdv_err *err) {
#ifdef TDV_MESH_CHECK
  tdv_err local;
  if (tdv_mesh_check(m, NULL, &local) != TDV_OK)
    return TDV_FAIL(err, TDV_EINTERNAL, "mesh: %s %d broke the mesh: %.180s", what, (int)id,
                    local.msg);
#else
  (void)m;
  (void)what;
  (void)id;
  (void)err;
#endif
  return TDV_OK;
}

/* ---- measures and canonical form --------------------------------------- */

double tdv_mesh_edge_length(const tdv_mesh *m, tdv_idx e) {
  tdv_idx a = m->he_orig[2 * e], b = m->he_orig[2 * e + 1];
  return hypot(m->x[b] - m->x[a], m->y[b] - m->y[a]);
}

static int triple_cmp(const void *pa, const void *pb) {
  const tdv_idx *a = pa, *b = pb;
  for (int k = 0; k < 3; k++)
    if (a[k] != b[k]) return a[k] < b[k] ? -1 : 1;
  return 0;
}

tdv_idx tdv_mesh_canonical_triangles(const tdv_mesh *m, tdv_idx *tri) {
  tdv_idx n = 0;
  for (tdv_idx f = 0; f < m->nf; f++) {
    tdv_idx h = m->face_he[f], v[3], r = 0;
    if (!tdv_mesh_face_live(m, f)) continue;
    for (int k = 0; k < 3; k++) {
      v[k] = m->he_orig[h];
      h = m->he_next[h];
      if (v[k] < v[r]) r = k;
    }
    /* Rotating the cycle keeps it counter-clockwise. */
    for (int k = 0; k < 3; k++) tri[3 * n + k] = v[(r + k) % 3];
    n++;
  }
  qsort(tri, (size_t)n, 3 * sizeof *tri, triple_cmp);
  return n;
}
