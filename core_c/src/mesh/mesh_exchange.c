/*
 * mesh_exchange.c -- boundary exchanges of the half-edge mesh: free slots,
 * a boundary face leaving, a reflex corner taking a face in (tdv_mesh.h).
 *
 * With mesh.c the only writer of topology.  Ids of everything that stays
 * never change, so per-edge and per-face fields keep their indexing; a
 * face or edge that leaves frees its slot, one that comes takes the lowest
 * free slot.  Does not decide which exchanges happen (exchange.c does).
 */
#include <string.h>

#include "internal.h"
#include "mesh_internal.h"
#include "tdv/tdv_mesh.h"

void tdv_mesh_live_counts(const tdv_mesh *m, tdv_idx *ne, tdv_idx *nf) {
  tdv_idx a = 0, b = 0;
  for (tdv_idx e = 0; e < m->ne; e++) a += tdv_mesh_edge_live(m, e);
  for (tdv_idx f = 0; f < m->nf; f++) b += tdv_mesh_face_live(m, f);
  *ne = a;
  *nf = b;
}

/* Half-edge b follows a (along a face or the boundary loop). */
static void link(tdv_mesh *m, tdv_idx a, tdv_idx b) {
  m->he_next[a] = b;
  m->he_prev[b] = a;
}

/* Edge slot e free: no origin, no face, next and prev itself. */
static void free_edge(tdv_mesh *m, tdv_idx e) {
  for (tdv_idx h = 2 * e; h <= 2 * e + 1; h++) {
    m->he_orig[h] = m->he_face[h] = TDV_NONE;
    m->he_next[h] = m->he_prev[h] = h;
  }
}

tdv_mesh *tdv_mesh_reserve(const tdv_mesh *m, tdv_idx extra_edges, tdv_idx extra_faces,
                           tdv_err *err) {
  tdv_mesh *c;
  size_t nhe;
  if (!m || extra_edges < 0 || extra_faces < 0 ||
      (size_t)m->ne + (size_t)extra_edges > (size_t)INT32_MAX / 2 ||
      (size_t)m->nf + (size_t)extra_faces > (size_t)INT32_MAX / 6) {
    TDV_FAIL(err, TDV_EINVAL, "mesh: cannot reserve %d edges and %d faces", (int)extra_edges,
             (int)extra_faces);
    return NULL;
  }
  c = tdvi_mesh_new(m->nv, m->ne + extra_edges, m->nf + extra_faces, err);
  if (!c) return NULL;
  nhe = 2 * (size_t)m->ne;
  memcpy(c->x, m->x, (size_t)m->nv * sizeof *c->x);
  memcpy(c->y, m->y, (size_t)m->nv * sizeof *c->y);
  memcpy(c->vert_he, m->vert_he, (size_t)m->nv * sizeof *c->vert_he);
  memcpy(c->he_next, m->he_next, nhe * sizeof *c->he_next);
  memcpy(c->he_prev, m->he_prev, nhe * sizeof *c->he_prev);
  memcpy(c->he_orig, m->he_orig, nhe * sizeof *c->he_orig);
  memcpy(c->he_face, m->he_face, nhe * sizeof *c->he_face);
  memcpy(c->face_he, m->face_he, (size_t)m->nf * sizeof *c->face_he);
  for (tdv_idx e = m->ne; e < c->ne; e++) free_edge(c, e);
  for (tdv_idx f = m->nf; f < c->nf; f++) c->face_he[f] = TDV_NONE;
  return c;
}

/*
 *   before:  p_b -> h_out -> n_b along the boundary (h_out = w -> u),
 *            face f = (h_in, hn, hp) = (u -> w, w -> c, c -> u);
 *   after:   p_b -> hn -> hp -> n_b, edge e and face f free.
 */
tdv_status tdv_mesh_exit(tdv_mesh *m, tdv_idx e, tdv_idx *face, tdv_err *err) {
  tdv_idx h_in, h_out, hn, hp, p_b, n_b, w, c, f;
  if (e < 0 || e >= m->ne || !tdv_mesh_edge_live(m, e) || tdv_mesh_edge_interior(m, e))
    return TDV_FAIL(err, TDV_EINVAL, "mesh: exit across edge %d: not a boundary edge", (int)e);
  h_in = m->he_face[2 * e] != TDV_NONE ? 2 * e : 2 * e + 1;
  h_out = tdv_he_twin(h_in);
  hn = m->he_next[h_in];
  hp = m->he_prev[h_in];
  w = m->he_orig[hn];
  c = m->he_orig[hp];
  f = m->he_face[h_in];
  if (tdv_mesh_vertex_boundary(m, c))
    return TDV_FAIL(err, TDV_ETOPO,
                    "mesh: exit of face %d across edge %d refused: its apex %d is on the "
                    "boundary (the patch would pinch)",
                    (int)f, (int)e, (int)c);
  p_b = m->he_prev[h_out];
  n_b = m->he_next[h_out];
  link(m, p_b, hn);
  link(m, hn, hp);
  link(m, hp, n_b);
  m->he_face[hn] = m->he_face[hp] = TDV_NONE;
  m->vert_he[w] = hn;
  m->vert_he[c] = hp;
  free_edge(m, e);
  m->face_he[f] = TDV_NONE;
  if (face) *face = f;
  return tdvi_mesh_changed(m, "the exit across edge", e, err);
}

static void position(const tdv_mesh *m, tdv_idx v, double p[2]) {
  p[0] = m->x[v];
  p[1] = m->y[v];
}

/* 1 when a boundary vertex other than a, v, c lies inside or on the
 * closed triangle (a, v, c) (counter-clockwise).  A boundary edge that
 * crosses the triangle has an end inside it (a straight segment cannot
 * cross in and out through the side a-c alone, and a-v, v-c are boundary
 * edges of the same simple loop), and an interior vertex inside it needs
 * such an edge around it; so the boundary vertices decide. */
static int overlaps(const tdv_mesh *m, const tdv_geom *geo, tdv_idx a, tdv_idx v, tdv_idx c) {
  double pa[2], pv[2], pc[2], p[2];
  const tdv_idx start = m->vert_he[c];
  position(m, a, pa);
  position(m, v, pv);
  position(m, c, pc);
  for (tdv_idx h = m->he_next[start]; h != m->he_prev[m->he_prev[start]]; h = m->he_next[h]) {
    position(m, m->he_orig[h], p);
    if (geo->orient2d(pa, pv, p) >= 0 && geo->orient2d(pv, pc, p) >= 0 &&
        geo->orient2d(pc, pa, p) >= 0)
      return 1;
  }
  return 0;
}

static tdv_idx lowest_free_edge(const tdv_mesh *m) {
  for (tdv_idx e = 0; e < m->ne; e++)
    if (!tdv_mesh_edge_live(m, e)) return e;
  return TDV_NONE;
}

static tdv_idx lowest_free_face(const tdv_mesh *m) {
  for (tdv_idx f = 0; f < m->nf; f++)
    if (!tdv_mesh_face_live(m, f)) return f;
  return TDV_NONE;
}

/*
 *   before:  p -> ha -> hb -> n along the boundary (ha = a -> v,
 *            hb = v -> c);
 *   after:   p -> (a -> c) -> n, face (ha, hb, c -> a).
 */
tdv_status tdv_mesh_enter(tdv_mesh *m, tdv_idx v, const tdv_geom *geo, tdv_idx *face,
                          tdv_idx *edge, tdv_err *err) {
  tdv_idx ha, hb, p, n, a, c, e, f, hin, hout;
  double pa[2], pv[2], pc[2];
  if (!geo || !geo->orient2d || v < 0 || v >= m->nv || !tdv_mesh_vertex_boundary(m, v))
    return TDV_FAIL(err, TDV_EINVAL, "mesh: entry at vertex %d: not a boundary vertex or no "
                    "geometry", (int)v);
  hb = m->vert_he[v];
  ha = m->he_prev[hb];
  a = m->he_orig[ha];
  c = tdv_mesh_he_dest(m, hb);
  if (tdvi_mesh_joined(m, a, c))
    return TDV_FAIL(err, TDV_ETOPO,
                    "mesh: entry at vertex %d refused: its boundary neighbours %d and %d are "
                    "already joined",
                    (int)v, (int)a, (int)c);
  e = lowest_free_edge(m);
  f = lowest_free_face(m);
  if (e == TDV_NONE || f == TDV_NONE)
    return TDV_FAIL(err, TDV_ETOPO, "mesh: entry at vertex %d refused: no free %s slot",
                    (int)v, e == TDV_NONE ? "edge" : "face");
  position(m, a, pa);
  position(m, v, pv);
  position(m, c, pc);
  if (geo->orient2d(pa, pv, pc) != 1 || overlaps(m, geo, a, v, c))
    return TDV_FAIL(err, TDV_EDEGEN,
                    "mesh: entry at vertex %d refused: face %d %d %d not counter-clockwise "
                    "or overlapping the patch",
                    (int)v, (int)a, (int)v, (int)c);
  p = m->he_prev[ha];
  n = m->he_next[hb];
  hin = 2 * e;
  hout = 2 * e + 1;
  m->he_orig[hin] = c;
  m->he_orig[hout] = a;
  m->he_face[hout] = TDV_NONE;
  link(m, p, hout);
  link(m, hout, n);
  tdvi_mesh_set_face(m, f, ha, hb, hin);
  m->vert_he[a] = hout;
  if (face) *face = f;
  if (edge) *edge = e;
  return tdvi_mesh_changed(m, "the entry at vertex", v, err);
}
