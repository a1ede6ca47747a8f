/*
 * tdv_cycles.h -- the T1 cycles of the tension triangles and the smallest
 * anisotropy each reaches: the run's estimate of the mean-field reset value
 * q0.  PAPER: sec:mean_field ("q0 ... can be estimated from the minimum of q
 * after T1s in the full triangle dynamics"), app:passive_tension (the
 * minimum comes a time ~tau_v after the T1, when the viscous tension of the
 * new edge has relaxed); docs/meanfield.md §7.
 *
 * A cycle of face f opens at the end of a step whose flips recreated f (a
 * flip keeps both face ids and gives each a new vertex triple; a face whose
 * vertex set differs at the end of a step from its start was recreated) and
 * closes at the end of the next step that recreates it.  Its minimum is the
 * smallest q of f at the ends of the steps of the cycle, the first included.
 * Faces that no flip has recreated yet (those of t = 0) have no open cycle;
 * a cycle still open when the run ends is not counted.  q is the LTC
 * anisotropy of the geometric triangle (tdv_ltc.h), as in series.csv.
 * Deterministic: faces in id order, the mean summed in order of completion.
 */
#ifndef TDV_CYCLES_H
#define TDV_CYCLES_H

#include <stddef.h>
#include <stdint.h>

#include "tdv_mesh.h"

typedef struct tdv_cycles tdv_cycles;

/** Tracker for meshes of nf faces; no cycle open.  NULL on failure
 *  (TDV_EINVAL for nf < 1, TDV_ENOMEM). */
tdv_cycles *tdv_cycles_alloc(tdv_idx nf, tdv_err *err);

/** Free; NULL is a no-op. */
void tdv_cycles_free(tdv_cycles *c);

/** Account for one step that took the mesh from before to after (the same
 *  sizes; after's faces strictly counter-clockwise).  Computes the q of every
 *  face of after (geo: the LTC's orientation test), closes the open cycles
 *  of the recreated faces, opens theirs, and lowers every open minimum to the
 *  current q.  Errors: TDV_EINVAL (sizes differ from the tracker's, NULL
 *  argument), the LTC's TDV_EDEGEN naming a face; the tracker is unchanged
 *  on failure.  O(nf). */
tdv_status tdv_cycles_step(tdv_cycles *c, const tdv_mesh *before, const tdv_mesh *after,
                           const tdv_geom *geo, tdv_err *err);

/** Cycles completed so far, and the mean of their minima (0 when none). */
void tdv_cycles_result(const tdv_cycles *c, int64_t *completed, double *mean_min);

/** The minimum so far of face f's open cycle, or -1 when f has none (the
 *  T1 event log reports it when f flips, tdv_events.h).  f in [0, nf). */
double tdv_cycles_open_min(const tdv_cycles *c, tdv_idx f);

/** What later steps depend on, as memory a checkpoint saves and restores:
 *  the open minima low[nf] (-1: no open cycle) and the totals of the
 *  closed cycles (one tdv_cycles_totals). */
typedef struct tdv_cycles_totals {
  int64_t closed; /* completed cycles */
  double sum;     /* sum of their minima, in order of completion */
} tdv_cycles_totals;
double *tdv_cycles_minima(tdv_cycles *c, size_t *count);
tdv_cycles_totals *tdv_cycles_totals_of(tdv_cycles *c);

#endif /* TDV_CYCLES_H */
