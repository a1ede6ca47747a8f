/*
 * tdv_exchange.h -- boundary exchanges ("boundary T1s"): the outline of a
 * free patch trades faces with the outside ([passive] boundary = exchange;
 * docs/free_patch.md).
 *
 * The rule is one statement about the cell vertices: a face belongs to the
 * tissue while its cell vertex (the circumcentre) lies on the tissue's side
 * of its boundary edge.  So
 *   exit:  a boundary face (u, w, c) on boundary edge u-w whose angle at
 *          its apex c is obtuse (circumcentre beyond u-w) leaves, and c
 *          becomes a boundary vertex; a right angle stays;
 *   entry: a boundary vertex v between its boundary neighbours a and c
 *          takes in the face (a, v, c) when that face is counter-clockwise
 *          (the corner at v is reflex) and acute at v (its circumcentre on
 *          the tissue's side of the new boundary edge a-c): the corner's
 *          interior angle exceeds 3 pi / 2.
 * Both are exact signs (geo->dot_sign, geo->orient2d).  The two rules
 * cannot undo each other at once: after an exit the corner at c is
 * 2 pi minus an obtuse angle, below 3 pi / 2; after an entry the new face
 * is acute at v.
 *
 * The reference never exchanges (its outline keeps its vertices for the
 * whole run), nor does boundary = fixed, the default.
 */
#ifndef TDV_EXCHANGE_H
#define TDV_EXCHANGE_H

#include <stdint.h>

#include "tdv_fields.h"
#include "tdv_mesh.h"

/** What one stage did. */
typedef struct tdv_exchange_report {
  tdv_idx exits;   /* faces that left */
  tdv_idx entries; /* faces that entered */
  tdv_idx refused; /* entries the criterion wanted and the mesh refused (no
                      free slot, a neighbour pair already joined, or a face
                      that would overlap the patch: tdv_mesh_enter) */
} tdv_exchange_report;

/** 1 when edge e is a live boundary edge whose face wants to leave: its
 *  apex is interior and its angle there obtuse (exact).  O(1). */
int tdv_exchange_exit_wanted(const tdv_mesh *m, tdv_idx e, const tdv_geom *geo);

/** 1 when boundary vertex v wants to take in the face of its two boundary
 *  neighbours: counter-clockwise and acute at v (exact).  O(1). */
int tdv_exchange_entry_wanted(const tdv_mesh *m, tdv_idx v, const tdv_geom *geo);

/** One exchange stage: first every edge in id order whose face wants to
 *  leave leaves (tdv_mesh_exit), then every vertex in id order that wants
 *  a face takes it in (tdv_mesh_enter), each decided on the mesh as the
 *  earlier ones left it.  A face that enters gets its ring flag set
 *  (ring[f] = 1: it touches the boundary), its new edge T = its length on
 *  both half-edges, and its three half-edges Tp = 0 (the two it takes from
 *  the boundary keep their T, which the relaxation keeps near their
 *  lengths); last_flip of the new edge is INT64_MIN (never flipped).  A
 *  face that leaves keeps its slot's fields (no live id reads them).
 *  rep (may be NULL) gets the counts.  Errors: TDV_EINVAL (NULL mesh,
 *  fields, ring, last_flip or geo; geo without orient2d or dot_sign;
 *  f->nhe != 2 m->ne), TDV_EINTERNAL (a mesh check after a change failed:
 *  a bug).  On an error the mesh holds the exchanges before it (the step
 *  restores its backup).  Deterministic: id order, exact signs.
 *  O(ne + nv + entries x (boundary length + ne + nf)). */
tdv_status tdv_exchange_stage(tdv_mesh *m, tdv_fields *f, unsigned char *ring /* [nf] */,
                              int64_t *last_flip /* [ne] */, const tdv_geom *geo,
                              tdv_exchange_report *rep, tdv_err *err);

#endif /* TDV_EXCHANGE_H */
