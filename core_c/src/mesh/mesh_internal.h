/*
 * mesh_internal.h -- what the two writers of topology share (mesh.c: build
 * and flips; mesh_exchange.c: boundary exchanges).  Not part of the API.
 */
#ifndef TDV_MESH_INTERNAL_H
#define TDV_MESH_INTERNAL_H

#include "tdv/tdv_mesh.h"

/* The struct and every array for the given counts, all zero.  NULL with
   err filled on failure, nothing leaked. */
tdv_mesh *tdvi_mesh_new(tdv_idx nv, tdv_idx ne, tdv_idx nf, tdv_err *err);

/* 1 when an edge joins u and w: walk the outgoing half-edges of u. */
int tdvi_mesh_joined(const tdv_mesh *m, tdv_idx u, tdv_idx w);

/* Rewire one new face: the cycle h -> p -> q -> h, all on face f. */
void tdvi_mesh_set_face(tdv_mesh *m, tdv_idx f, tdv_idx h, tdv_idx p, tdv_idx q);

/* After a change of topology ("<what> <id>"): built with TDV_MESH_CHECK,
   the whole mesh is checked, and a failure is TDV_EINTERNAL naming the
   change (a bug, never a refusal; the mesh is left changed); otherwise
   TDV_OK. */
tdv_status tdvi_mesh_changed(const tdv_mesh *m, const char *what, tdv_idx id, tdv_err *err);

#endif /* TDV_MESH_INTERNAL_H */
