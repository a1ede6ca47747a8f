/*
 * tdv_events.h -- the T1 event log of a run ([output] events = 1 writes it
 * to events.csv): one record per flip, with the kite before and after it,
 * so that the paper's claims about T1s can be checked from the file.
 * PAPER: sec:mean_field (both opposite angles the largest; q0 from the
 * minimum of q after T1s), eq:N_dot, eq:U_dot, SI-fig:assumptions_check.
 *
 * Labels are those of tdv_mesh_flip: the old diagonal a->b (half-edge 2e)
 * between faces (a, b, c) and (b, a, d) becomes the new diagonal c-d
 * between faces (d, c, a) and (c, d, b); the face ids are kept (face0, the
 * face of 2e, is abc before and dca after; face1 is bad, then cdb).
 * Angles in radians, positions and tensions in tension space.
 *
 * The minimum of q after T1s (PAPER: sec:mean_field, the estimate of q0):
 * when a face flips, its record gives the smallest q the face reached in
 * its open T1 cycle (tdv_cycles.h: since the step whose flips last
 * recreated it, at the ends of steps; after a flip earlier in the same T1
 * stage, its q after that flip): qmin_abc, qmin_bad, none for a face no
 * flip has recreated since t = 0.
 * Observes the T1 stage (tdv_t1_observer); computes, does not decide.
 */
#ifndef TDV_EVENTS_H
#define TDV_EVENTS_H

#include <stdint.h>
#include <stdio.h>

#include "tdv_cycles.h"
#include "tdv_t1.h"

/** One flip; the columns of events.csv in this order. */
typedef struct tdv_event {
  int64_t step;                /* the step whose T1 stage flipped */
  double t;                    /* its time, tau */
  tdv_idx edge;                /* the edge id (kept by the flip) */
  tdv_idx a, b, c, d;          /* old diagonal a-b, new diagonal c-d */
  tdv_idx face0, face1;        /* the faces of 2e and 2e+1 (ids kept) */
  double length;               /* signed interface length of a-b before */
  double alpha, alpha_prime;   /* angles at c in abc and at d in bad */
  int alpha_largest;           /* 1: alpha >= the other two angles of abc */
  int alpha_prime_largest;     /* 1: alpha' >= the other two of bad */
  double q_abc, psi_abc, q_bad, psi_bad; /* LTC of the faces before */
  double qmin_abc, qmin_bad;   /* least q of each face in its open T1 cycle;
                                  -1: none (written as an empty field) */
  double q_dca, psi_dca, q_cdb, psi_cdb; /* LTC of the new faces after */
  double angle;                /* orientation of c - d in [0, pi) */
  double Ta_before, Tp_before; /* active and passive tension of a-b (mean
                                  of its half-edges) before the handover */
  double Ta_after, Tp_after;   /* those of c-d after it */
} tdv_event;

/** The events of one T1 stage. */
typedef struct tdv_events tdv_events;

/** A log for stages of up to cap flips before it grows (it doubles when a
 *  stage flips more); geo decides the LTCs' degeneracy, cycles (the run's
 *  T1 cycles, or NULL: no minima) gives qmin; both kept by pointer.  NULL
 *  on failure (TDV_EINVAL for cap < 1 or NULL geo, TDV_ENOMEM). */
tdv_events *tdv_events_alloc(tdv_idx cap, const tdv_cycles *cycles, const tdv_geom *geo,
                             tdv_err *err);

/** The elastic model: the length column is the signed elastic interface
 *  of the cell vertices cells[2nf] (kept by pointer;
 *  tdv_elastic_interface_length) instead of the Voronoi one.  NULL: the
 *  Voronoi interface (the default). */
void tdv_events_use_cells(tdv_events *ev, const double *cells);

/** Free; NULL is a no-op. */
void tdv_events_free(tdv_events *ev);

/** Empty the log before the T1 stage of step `step` at time t. */
void tdv_events_start(tdv_events *ev, int64_t step, double t);

/** A tdv_t1_observer (ctx = the log): records the kite before a flip and
 *  completes the record after it.  Errors: TDV_EINVAL (NULL fields),
 *  TDV_EDEGEN from the LTC of a flat face, TDV_ENOMEM when the log cannot
 *  grow. */
tdv_status tdv_events_observe(void *ctx, const tdv_mesh *m, const tdv_fields *f, tdv_idx e,
                              int before, tdv_err *err);

/** The events since tdv_events_start, in flip order; *n their count. */
const tdv_event *tdv_events_list(const tdv_events *ev, tdv_idx *n);

/** The column names of events.csv, comma-separated, no newline. */
const char *tdv_events_header(void);

/** One record as a CSV line ('\n'-terminated, %.17g, C locale) into
 *  buf[cap]; returns its length, or 0 when it does not fit. */
size_t tdv_events_format(const tdv_event *e, char *buf, size_t cap);

#endif /* TDV_EVENTS_H */
