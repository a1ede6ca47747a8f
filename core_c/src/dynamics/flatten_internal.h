/*
 * flatten_internal.h -- the flattening's workspace and what flatten.c
 * shares with the predictor (flatten_predict.c).  Not installed.
 */
#ifndef TDV_FLATTEN_INTERNAL_H
#define TDV_FLATTEN_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "tdv/tdv_flatten.h"

struct tdv_flatten_ws {
  tdv_idx nv, ne, nf;
  int32_t nrow, ncol; /* ne + 2 nf residuals, 2 nv unknowns */
  double *r, *rt;     /* residuals [nrow] at the iterate and the trial */
  double *g, *gt;     /* gradients [ncol] at the iterate and the trial */
  double *rhs, *dx;   /* -g and the step [ncol] */
  double *x, *y;      /* iterate [nv] */
  double *tx, *ty;    /* trial point [nv] */
  double *xy;         /* iterate interleaved [ncol], for the multigrid */
  /* The predictor: the displacement [ncol] (interleaved) of the last
   * successful solve, valid when moved. */
  double *motion;
  int moved;
  /* The Hessian in block CSR (2x2 blocks): block row v holds v and its
   * neighbours in ascending order, blocks blk[v] .. blk[v+1]-1. */
  tdv_idx *blk;       /* [nv + 1] */
  tdv_idx *nbr, *tag; /* [nv + 2ne] column vertex of each block, and the
                         half-edge that made it (TDV_NONE: the diagonal) */
  tdv_idx *slot;      /* [2ne] the block (an index into nbr) of half-edge h
                         in the row of its origin */
  tdv_idx *dslot;     /* [nv] the diagonal block of each row, likewise */
  double *vals;       /* [4 (nv + 2ne)] blocks (xx, xy, yx, yy), the
                         damping included */
  /* The Jacobian as triplets for the Cholesky path, allocated at its first
   * use: 4 per edge row, 6 per area and anti-collapse row. */
  size_t tnnz;
  int32_t *trows, *tcols;
  double *tvals, *tb;
  /* The cached solver, allocated at the first multigrid solve through the
   * table it came from, and freed through the same table. */
  tdv_spd *spd;
  tdv_spd *(*spd_alloc)(tdv_err *err);
  void (*spd_free)(tdv_spd *s);
  /* The saved state (tdv_flatten_ws_save), allocated at the first save:
   * tdv_spd_state, vals[4 nb], xy[2 nv], motion[2 nv], moved (one double),
   * row_ptr[nv + 1], cols[nb], nb = nv + 2 ne (the blocks of every Hessian
   * of the mesh). */
  unsigned char *saved;
};

/** r, g and E = |r|^2 / 2 at positions (x, y) (flatten.c).  Returns the
 *  id of a zero-length edge (nothing else valid then), or TDV_NONE. */
tdv_idx tdvi_flatten_evaluate(const tdv_mesh *m, const double *x, const double *y,
                              const double *lbar, const tdv_flatten_opts *o,
                              tdv_flatten_ws *ws, double *r, double *g, double *E);

/** The trial point (tx, ty, rt, gt) becomes the iterate (x, y, r, g), and
 *  the iterate's arrays the next trial's. */
static inline void tdvi_flatten_take_trial(tdv_flatten_ws *ws) {
  double *t;
  t = ws->x, ws->x = ws->tx, ws->tx = t;
  t = ws->y, ws->y = ws->ty, ws->ty = t;
  t = ws->r, ws->r = ws->rt, ws->rt = t;
  t = ws->g, ws->g = ws->gt, ws->gt = t;
}

/* ---- the predictor (flatten_predict.c) ---------------------------------- */

/** The predicted start: the iterate (ws->x, y; r, g, *E, *bad from
 *  tdvi_flatten_evaluate) moves to the positions plus the last solve's
 *  displacement when E is finite and lower there (or the iterate has a
 *  zero-length edge).  Needs ws->moved. */
void tdvi_flatten_predicted_start(const tdv_mesh *m, const double *lbar,
                                  const tdv_flatten_opts *o, tdv_flatten_ws *ws,
                                  tdv_idx *bad, double *E);

/** Keep the displacement of a successful solve, the iterate ws->x, y
 *  less the mesh's positions (not yet overwritten), for the next start. */
void tdvi_flatten_predictor_record(tdv_flatten_ws *ws, const tdv_mesh *m);

/** The predictor's checkpoint item: the displacement and the flag moved
 *  (as one double, 0 or 1), 2 nv + 1 doubles at dst. */
void tdvi_flatten_predictor_save(const tdv_flatten_ws *ws, double *dst);

/** The predictor from its checkpoint item at src (tdvi_flatten_predictor_save).
 *  Errors: TDV_EINVAL (a flag not 0 or 1; ws unchanged). */
tdv_status tdvi_flatten_predictor_restore(tdv_flatten_ws *ws, const double *src,
                                          tdv_err *err);

#endif /* TDV_FLATTEN_INTERNAL_H */
