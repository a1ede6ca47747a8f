/*
 * exchange.c -- the boundary exchange stage: which boundary faces leave
 * and which reflex corners take a face in (tdv_exchange.h), and the
 * tensions of the faces that come.  The topology changes are the mesh's
 * (mesh_exchange.c).
 */
#include "internal.h"
#include "tdv/tdv_exchange.h"

static void position(const tdv_mesh *m, tdv_idx v, double p[2]) {
  p[0] = m->x[v];
  p[1] = m->y[v];
}

int tdv_exchange_exit_wanted(const tdv_mesh *m, tdv_idx e, const tdv_geom *geo) {
  tdv_idx h, u, w, c;
  double pu[2], pw[2], pc[2];
  if (!tdv_mesh_edge_live(m, e) || tdv_mesh_edge_interior(m, e)) return 0;
  h = m->he_face[2 * e] != TDV_NONE ? 2 * e : 2 * e + 1;
  u = m->he_orig[h];
  w = tdv_mesh_he_dest(m, h);
  c = m->he_orig[m->he_prev[h]];
  if (tdv_mesh_vertex_boundary(m, c)) return 0;
  position(m, u, pu);
  position(m, w, pw);
  position(m, c, pc);
  return geo->dot_sign(pc, pu, pc, pw) < 0;
}

int tdv_exchange_entry_wanted(const tdv_mesh *m, tdv_idx v, const tdv_geom *geo) {
  tdv_idx hb, a, c;
  double pa[2], pv[2], pc[2];
  if (!tdv_mesh_vertex_boundary(m, v)) return 0;
  hb = m->vert_he[v];
  a = m->he_orig[m->he_prev[hb]];
  c = tdv_mesh_he_dest(m, hb);
  position(m, a, pa);
  position(m, v, pv);
  position(m, c, pc);
  return geo->orient2d(pa, pv, pc) == 1 && geo->dot_sign(pv, pa, pv, pc) > 0;
}

/* The fields of the face that entered: its new edge at its length, no
   passive tension on its three half-edges, in the ring, never flipped. */
static void welcome(const tdv_mesh *m, tdv_fields *f, unsigned char *ring, int64_t *last_flip,
                    tdv_idx face, tdv_idx edge) {
  const double l = tdv_mesh_edge_length(m, edge);
  tdv_idx h = m->face_he[face];
  f->T[2 * edge] = f->T[2 * edge + 1] = l;
  f->Tp[2 * edge + 1] = 0.0;
  for (int k = 0; k < 3; k++, h = m->he_next[h]) f->Tp[h] = 0.0;
  ring[face] = 1;
  last_flip[edge] = INT64_MIN;
}

tdv_status tdv_exchange_stage(tdv_mesh *m, tdv_fields *f, unsigned char *ring,
                              int64_t *last_flip, const tdv_geom *geo, tdv_exchange_report *rep,
                              tdv_err *err) {
  tdv_exchange_report r = {0, 0, 0};
  tdv_status st;
  if (!m || !f || !ring || !last_flip || !geo || !geo->orient2d || !geo->dot_sign)
    return TDV_FAIL(err, TDV_EINVAL, "exchange: NULL argument or geometry without predicates");
  if (f->nhe != 2 * m->ne)
    return TDV_FAIL(err, TDV_EINVAL, "exchange: fields hold %d half-edges, mesh %d",
                    (int)f->nhe, (int)(2 * m->ne));
  for (tdv_idx e = 0; e < m->ne; e++) {
    if (!tdv_exchange_exit_wanted(m, e, geo)) continue;
    if ((st = tdv_mesh_exit(m, e, NULL, err)) != TDV_OK) return st;
    r.exits++;
  }
  for (tdv_idx v = 0; v < m->nv; v++) {
    tdv_idx face, edge;
    tdv_err refusal;
    if (!tdv_exchange_entry_wanted(m, v, geo)) continue;
    st = tdv_mesh_enter(m, v, geo, &face, &edge, &refusal);
    if (st == TDV_ETOPO || st == TDV_EDEGEN) {
      r.refused++;
      continue;
    }
    if (st != TDV_OK) {
      if (err) *err = refusal;
      return st;
    }
    welcome(m, f, ring, last_flip, face, edge);
    r.entries++;
  }
  if (rep) *rep = r;
  return TDV_OK;
}
