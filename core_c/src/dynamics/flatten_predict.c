/*
 * flatten_predict.c -- the flattening's predictor: each solve starts from
 * the positions moved by the previous solve's displacement, when the
 * energy is lower there, and that displacement is a checkpoint item so
 * resumed runs stay bit for bit.  PAPER: alg:tissue-sim; docs/solver.md.
 */
#include <math.h>
#include <string.h>

#include "flatten_internal.h"
#include "internal.h"

/* Between time steps the targets move by about what they moved in the
 * step before, so the minimiser does too: on the default scene the start's
 * max |grad| falls from ~0.1 Lbar (most of it the gauge's rescaling, which
 * every flattening undoes) to ~1e-2 Lbar, one Newton solve of 3-4 fewer
 * (docs/solver.md).  Higher-order extrapolation does not help: at the
 * reference's relaxation (e^-2 per step) the motion's step-to-step change
 * is not smooth. */
void tdvi_flatten_predicted_start(const tdv_mesh *m, const double *lbar,
                                  const tdv_flatten_opts *o, tdv_flatten_ws *ws,
                                  tdv_idx *bad, double *E) {
  double Et;
  for (tdv_idx v = 0; v < ws->nv; v++) {
    ws->tx[v] = ws->x[v] + ws->motion[2 * v];
    ws->ty[v] = ws->y[v] + ws->motion[2 * v + 1];
  }
  if (tdvi_flatten_evaluate(m, ws->tx, ws->ty, lbar, o, ws, ws->rt, ws->gt, &Et) !=
          TDV_NONE ||
      !isfinite(Et) || (*bad == TDV_NONE && !(Et < *E)))
    return;
  tdvi_flatten_take_trial(ws);
  *E = Et;
  *bad = TDV_NONE;
}

void tdvi_flatten_predictor_record(tdv_flatten_ws *ws, const tdv_mesh *m) {
  for (tdv_idx v = 0; v < m->nv; v++) {
    ws->motion[2 * v] = ws->x[v] - m->x[v];
    ws->motion[2 * v + 1] = ws->y[v] - m->y[v];
  }
  ws->moved = 1;
}

void tdvi_flatten_predictor_save(const tdv_flatten_ws *ws, double *dst) {
  memcpy(dst, ws->motion, 2 * (size_t)ws->nv * sizeof *dst);
  dst[2 * ws->nv] = ws->moved;
}

tdv_status tdvi_flatten_predictor_restore(tdv_flatten_ws *ws, const double *src,
                                          tdv_err *err) {
  if (!(src[2 * ws->nv] == 0 || src[2 * ws->nv] == 1))
    return TDV_FAIL(err, TDV_EINVAL, "flatten: saved predictor flag %g is not 0 or 1",
                    src[2 * ws->nv]);
  memcpy(ws->motion, src, 2 * (size_t)ws->nv * sizeof *src);
  ws->moved = src[2 * ws->nv] == 1;
  return TDV_OK;
}
