/*
 * elastic_internal.h -- the elastic model's workspace and the cell-list
 * helpers elastic.c and elastic_cells.c share.  Not installed.
 */
#ifndef TDV_ELASTIC_INTERNAL_H
#define TDV_ELASTIC_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "tdv/tdv_elastic.h"

struct tdv_elastic_ws {
  tdv_idx nv, ne, nf;
  tdv_idx ncell;          /* complete cells (interior vertices) */
  tdv_idx *cell_start;    /* [nv+1] cell i's faces: cell_faces[cell_start[i] ..] */
  tdv_idx *cell_faces;    /* [3nf] counter-clockwise around the cell */
  tdv_idx *cell_vertex;   /* [nv] the vertex of cell i */
  tdv_idx *cell_of;       /* [nv] the cell of a vertex; TDV_NONE: boundary */
  double *cell_weight;    /* [nv] w_c of cell i */
  tdv_idx *unknown;       /* [nf] unknown index of a face, TDV_NONE: fixed */
  tdv_idx nunknown;
  tdv_idx ninterior;      /* interior edges */
  size_t cap_res, nres;
  double *res;            /* [cap_res] residuals */
  /* The model K = J^T J + B (B the curvature blocks, clipped or not) and
     g = J^T rho of the sum form, over the unknowns: K in block CSR (both
     triangles, 2 x 2 blocks xx, xy, yx, yy), its pattern the pairs of
     faces of a common cell, fixed between flips. */
  size_t cap_blk;         /* room of the block arrays: >= sum of n^2 over cells */
  int32_t *blk_ptr;       /* [nf+1] block row u: blk_col[blk_ptr[u] ..] */
  int32_t *blk_col;       /* [cap_blk] ascending within a row */
  int32_t *diag_pos;      /* [nf] the block (u, u) */
  int32_t *cell_pos;      /* [cap_blk] per cell (in order) the blocks of its
                             faces' pairs, n x n row-major in cell order */
  int32_t *edge_pos;      /* [4ne] interface e: blocks (f,f), (f,g), (g,f),
                             (g,g), f = he_face[2e], g = he_face[2e+1] */
  double *K, *Kd;         /* [4 cap_blk] the model; its damped copy */
  double *grad;           /* [2nf] g, unknown-indexed */
  size_t cap_local;       /* faces room of local */
  double *local;          /* [8 cap_local] a cell's Jacobian: 4 rows x n x 2 */
  double *trial;          /* [2nf] */
  double *dx;             /* [2nf] a step, unknown-indexed */
  double *rhs;            /* [2nf] -g */
  tdv_ldlt *ldlt;         /* the bridge's factorisation (its analysis cached) */
  tdv_ldlt *(*ldlt_alloc)(tdv_err *err); /* of the table that made it */
  void (*ldlt_free)(tdv_ldlt *s);
};

/** The faces around interior vertex v, counter-clockwise, into faces[]
 *  (at most its valence); returns their count.  Precondition: v interior. */
tdv_idx tdvi_elastic_cell_faces(const tdv_mesh *m, tdv_idx v, tdv_idx *faces);

/** 1 when edge e is an interface of a cell: interior, with an interior
 *  endpoint.  An interior edge joining two boundary vertices separates
 *  two non-cells: it has no angle term, and the faces with three boundary
 *  vertices, which only such edges join to the rest, keep their
 *  circumcentres.  So the free cell vertices never meet a fixed one, and
 *  the energy of the free ones is exactly invariant under a common
 *  translation (an isogonal mode), which no fixed vertex weakly pins. */
static inline int tdvi_elastic_cell_interface(const tdv_mesh *m, tdv_idx e) {
  return tdv_mesh_edge_interior(m, e) &&
         (!tdv_mesh_vertex_boundary(m, m->he_orig[2 * e]) ||
          !tdv_mesh_vertex_boundary(m, m->he_orig[2 * e + 1]));
}

/** Unknown-indexed u[2 nunknown] to face-indexed out[2nf] (free faces). */
void tdvi_elastic_scatter(const tdv_elastic_ws *ws, const tdv_mesh *m, const double *u,
                          double *out);

/** Face-indexed v[2nf] to unknown-indexed out[2 nunknown]. */
void tdvi_elastic_gather(const tdv_elastic_ws *ws, const tdv_mesh *m, const double *v,
                         double *out);

/** r[2nf] += the unknown-indexed step dx. */
void tdvi_elastic_add_step(const tdv_elastic_ws *ws, const tdv_mesh *m, const double *dx,
                           double *r);

#endif /* TDV_ELASTIC_INTERNAL_H */
