/*
 * cycles.c -- T1 cycles of the tension triangles and the smallest q each
 * reaches between the flips that recreate it (tdv_cycles.h).
 * PAPER: sec:mean_field, app:passive_tension.
 *
 * Owns the per-face minimum of the open cycle and the running sum of the
 * closed ones; decides nothing and changes no state of the run.
 */
#include <stdlib.h>

#include "internal.h"
#include "tdv/tdv_cycles.h"
#include "tdv/tdv_ltc.h"

/* low[f] of a face with no open cycle: below every q in [0, 1]. */
#define NO_CYCLE -1.0

struct tdv_cycles {
  tdv_idx nf;
  tdv_ltc *ltc;   /* [nf] LTC of the faces at the end of the step */
  double *low;    /* [nf] minimum q of the open cycle, or NO_CYCLE */
  tdv_cycles_totals totals;
};

tdv_cycles *tdv_cycles_alloc(tdv_idx nf, tdv_err *err) {
  tdv_cycles *c;
  if (nf < 1) {
    TDV_FAIL(err, TDV_EINVAL, "cycles: %d faces", (int)nf);
    return NULL;
  }
  c = tdvi_calloc(1, sizeof *c, "cycles", err);
  if (!c) return NULL;
  c->nf = nf;
  c->ltc = tdvi_calloc((size_t)nf, sizeof *c->ltc, "cycles ltc", err);
  c->low = tdvi_calloc((size_t)nf, sizeof *c->low, "cycles minima", err);
  if (!c->ltc || !c->low) {
    tdv_cycles_free(c);
    return NULL;
  }
  for (tdv_idx f = 0; f < nf; f++) c->low[f] = NO_CYCLE;
  return c;
}

void tdv_cycles_free(tdv_cycles *c) {
  if (!c) return;
  free(c->ltc);
  free(c->low);
  free(c);
}

/* The vertices of face f in ascending order. */
static void face_set(const tdv_mesh *m, tdv_idx f, tdv_idx v[3]) {
  const tdv_idx h = m->face_he[f];
  v[0] = m->he_orig[h];
  v[1] = m->he_orig[m->he_next[h]];
  v[2] = m->he_orig[m->he_prev[h]];
  for (int i = 1; i < 3; i++)
    for (int j = i; j > 0 && v[j] < v[j - 1]; j--) {
      const tdv_idx t = v[j];
      v[j] = v[j - 1];
      v[j - 1] = t;
    }
}

static int recreated(const tdv_mesh *before, const tdv_mesh *after, tdv_idx f) {
  tdv_idx a[3], b[3];
  face_set(before, f, a);
  face_set(after, f, b);
  return a[0] != b[0] || a[1] != b[1] || a[2] != b[2];
}

tdv_status tdv_cycles_step(tdv_cycles *c, const tdv_mesh *before, const tdv_mesh *after,
                           const tdv_geom *geo, tdv_err *err) {
  tdv_status st;
  if (!c || !before || !after) return TDV_FAIL(err, TDV_EINVAL, "cycles: NULL argument");
  if (before->nf != c->nf || after->nf != c->nf)
    return TDV_FAIL(err, TDV_EINVAL, "cycles: meshes of %d and %d faces, tracker of %d",
                    (int)before->nf, (int)after->nf, (int)c->nf);
  st = tdv_ltc_faces_q(after, geo, c->ltc, err);
  if (st != TDV_OK) return st;
  for (tdv_idx f = 0; f < c->nf; f++) {
    const double q = c->ltc[f].q;
    /* A face that left at the boundary ends its cycle unfinished; one that
       entered there has no T1 behind it yet, as the faces of t = 0. */
    if (!tdv_mesh_face_live(after, f) || !tdv_mesh_face_live(before, f)) {
      c->low[f] = NO_CYCLE;
      continue;
    }
    if (recreated(before, after, f)) {
      if (c->low[f] != NO_CYCLE) {
        c->totals.sum += c->low[f];
        c->totals.closed++;
      }
      c->low[f] = q;
    } else if (c->low[f] != NO_CYCLE && q < c->low[f]) {
      c->low[f] = q;
    }
  }
  return TDV_OK;
}

void tdv_cycles_result(const tdv_cycles *c, int64_t *completed, double *mean_min) {
  *completed = c->totals.closed;
  *mean_min = c->totals.closed > 0 ? c->totals.sum / (double)c->totals.closed : 0.0;
}

double tdv_cycles_open_min(const tdv_cycles *c, tdv_idx f) { return c->low[f]; }

double *tdv_cycles_minima(tdv_cycles *c, size_t *count) {
  *count = (size_t)c->nf;
  return c->low;
}

tdv_cycles_totals *tdv_cycles_totals_of(tdv_cycles *c) { return &c->totals; }
