/*
 * fields.c -- per-half-edge tensions T (total) and Tp (passive), keyed by
 * the stable half-edge ids of tdv_mesh.h.  Allocation and the geometric
 * initial state only; the dynamics live in tension.c and t1.c.
 */
#include <stdlib.h>

#include "internal.h"
#include "tdv/tdv_fields.h"

tdv_fields *tdv_fields_alloc(tdv_idx nhe, tdv_err *err) {
  tdv_fields *f;
  if (nhe < 0) {
    TDV_FAIL(err, TDV_EINVAL, "fields: negative half-edge count %d", (int)nhe);
    return NULL;
  }
  f = tdvi_calloc(1, sizeof *f, "fields", err);
  if (!f) return NULL;
  f->nhe = nhe;
  f->T = tdvi_calloc((size_t)nhe, sizeof *f->T, "fields T", err);
  f->Tp = f->T ? tdvi_calloc((size_t)nhe, sizeof *f->Tp, "fields Tp", err) : NULL;
  f->next = f->Tp ? tdvi_calloc(2 * (size_t)nhe, sizeof *f->next, "fields next", err) : NULL;
  if (!f->next) {
    tdv_fields_free(f);
    return NULL;
  }
  return f;
}

void tdv_fields_free(tdv_fields *f) {
  if (!f) return;
  free(f->T);
  free(f->Tp);
  free(f->next);
  free(f);
}

/* Both half-edges of an edge get its length: the state of a tissue whose
 * tensions are exactly compatible with the triangulation. */
void tdv_fields_set_geometric(tdv_fields *f, const tdv_mesh *m) {
  for (tdv_idx h = 0; h < f->nhe && h < 2 * m->ne; h++) {
    if (!tdv_mesh_edge_live(m, tdv_he_edge(h))) continue;
    f->T[h] = tdv_mesh_edge_length(m, tdv_he_edge(h));
    f->Tp[h] = 0.0;
  }
}
