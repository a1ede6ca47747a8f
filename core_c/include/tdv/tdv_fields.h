/*
 * tdv_fields.h -- per-half-edge tensions, keyed by stable half-edge ids.
 *
 * As in the reference code (reference_code.md §1.2) every half-edge carries
 * its own intrinsic tension: T, the total (active + passive) that the face
 * owning it wants for the edge, and Tp, the passive (viscous) part.  The
 * active tension is implied: Ta = T - Tp.  Tensions are dimensionless with
 * mean about 1.  Ids survive flips (tdv_mesh.h), so these arrays never move.
 */
#ifndef TDV_FIELDS_H
#define TDV_FIELDS_H

#include "tdv_mesh.h"

typedef struct tdv_fields {
  tdv_idx nhe; /* = 2 * ne of the mesh */
  double *T;   /* [nhe] total intrinsic tension */
  double *Tp;  /* [nhe] passive tension */
  double *next; /* [2 nhe] room for the new T and Tp of a step, written
                   before any is taken (tdv_tension_step); not state */
} tdv_fields;

/** Allocate for nhe half-edges, all zero.  NULL on failure: TDV_EINVAL
 *  (nhe < 0), TDV_ENOMEM. */
tdv_fields *tdv_fields_alloc(tdv_idx nhe, tdv_err *err);

/** Free; NULL is a no-op. */
void tdv_fields_free(tdv_fields *f);

/** T = geometric edge length, Tp = 0 on every half-edge of m. */
void tdv_fields_set_geometric(tdv_fields *f, const tdv_mesh *m);

/** Active tension Ta = T - Tp of half-edge h. */
static inline double tdv_fields_active(const tdv_fields *f, tdv_idx h) {
  return f->T[h] - f->Tp[h];
}

#endif /* TDV_FIELDS_H */
