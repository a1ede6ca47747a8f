/*
 * tdv_t1.h -- T1 transitions: the flip decision for one kite, the tension
 * handover onto the new edge, and (tdv_t1_stage) the T1 stage of a step.
 * PAPER: eq:Delaunay, app:passive_tension.
 *
 * Criterion.  threshold = 0 (default): the kite of edge e flips iff the
 * exact in-circle sign of its far apex against the circle through the near
 * triangle is strictly positive (alpha + alpha' > pi strictly), so an exactly
 * co-circular (four-fold) kite never flips.  threshold > 0 (the reference
 * code's 0.06): flips iff the signed interface length l <= threshold.
 *
 * Handover (reference_code.md §4.3).  With Ta = T - Tp per half-edge:
 *   Ta(new) = 2 <Ta of the four outer kite half-edges inside the kite>
 *             - Ta(old, mean of its two half-edges),
 *   T(new)  = geometric length |t_c - t_d| of the new diagonal,
 *   Tp(new) = T(new) - Ta(new), the same on both half-edges.
 * For a point-symmetric kite of two (T1, T2, T3) triangles at the threshold
 * this is the paper's Ta = T2 + T3 - T1, Tp = 2 T1 - T2 - T3.
 */
#ifndef TDV_T1_H
#define TDV_T1_H

#include <stdint.h>

#include "tdv_fields.h"
#include "tdv_mesh.h"

typedef struct tdv_handover {
  double T_total;   /* total tension of the new edge */
  double T_active;  /* active part */
  double T_passive; /* passive part = total - active */
} tdv_handover;

/** Exact (geo) in-circle sign of apex d of edge e's kite against the circle
 *  through the counter-clockwise face (a, b, c) of half-edge 2e: +1 d inside
 *  (Delaunay violated), 0 co-circular, -1 outside.  Precondition: e
 *  interior (checked: TDV_EINVAL; also for NULL arguments).  O(1). */
tdv_status tdv_t1_incircle(const tdv_mesh *m, tdv_idx e, const tdv_geom *geo,
                           int *sign, tdv_err *err);

/** Does the kite of interior edge e flip under the criterion?  threshold as
 *  above (>= 0, finite).  *flips = 1 or 0.  Boundary edge, bad threshold,
 *  NULL argument: TDV_EINVAL.  TDV_EDEGEN (naming e, *flips untouched) when
 *  a face of the kite is flat or clockwise by geo->orient2d: it has no
 *  circumcircle, so the kite is not judged.  TDV_ERANGE when the signed
 *  length needed (always for threshold > 0; for threshold 0 only when the
 *  sign is +1) is not finite.  O(1). */
tdv_status tdv_t1_decide(const tdv_mesh *m, tdv_idx e, const tdv_geom *geo,
                         double threshold, int *flips, tdv_err *err);

/** Handover tensions the new edge would get if e were flipped now (the mesh
 *  is not changed).  TDV_EINVAL for a boundary edge, NULL arguments or
 *  fields not sized 2 * ne; TDV_ERANGE (naming e) when a result is not
 *  finite.  O(1). */
tdv_status tdv_t1_handover(const tdv_mesh *m, const tdv_fields *f, tdv_idx e,
                           tdv_handover *out, tdv_err *err);

/** Flip e (tdv_mesh_flip) and write the handover tensions onto both of its
 *  half-edges; the four outer half-edges keep their values.  Returns the
 *  codes of tdv_t1_handover and tdv_mesh_flip (TDV_ETOPO, TDV_EDEGEN for a
 *  refused flip).  On failure mesh and fields are unchanged.  O(valence). */
tdv_status tdv_t1_apply(tdv_mesh *m, tdv_fields *f, tdv_idx e,
                        const tdv_geom *geo, tdv_err *err);

/** Called by tdv_t1_stage around each flip it makes: with before = 1 on
 *  the state before the flip of edge e, and, when the mesh accepted it,
 *  with before = 0 on the state after the flip and the handover (a refused
 *  flip has no second call).  A status other than TDV_OK ends the stage
 *  with it.  Lets a run log its T1s (tdv_events.h). */
typedef tdv_status (*tdv_t1_observer)(void *ctx, const tdv_mesh *m, const tdv_fields *f,
                                      tdv_idx e, int before, tdv_err *err);

/** Options of the T1 stage. */
typedef struct tdv_t1_opts {
  double threshold;  /* 0: exact in-circle criterion; > 0: l <= threshold */
  int refractory;    /* steps after a flip before the same edge may flip again */
  tdv_idx max_flips; /* cap on flips in one stage; reaching it is TDV_ENOCONV */
  tdv_t1_observer observe; /* NULL: none */
  void *observe_ctx;
  double *cells;     /* NULL: the Voronoi criterion above.  Non-NULL: the
                        elastic model's cell vertices [2nf]; a kite flips
                        iff its signed elastic interface length
                        (tdv_elastic_interface_length) <= threshold, and
                        after each flip its two cell vertices get the warm
                        start of tdv_elastic_after_flip */
} tdv_t1_opts;

/** Defaults: threshold 0, refractory 0, max_flips 10 * ne at run time when
 *  left 0, no observer, the Voronoi criterion (cells NULL). */
tdv_t1_opts tdv_t1_opts_default(void);

/** What one stage did. */
typedef struct tdv_t1_report {
  tdv_idx flips;   /* flips performed */
  tdv_idx refused; /* candidates the mesh refused (non-convex, apices joined) */
} tdv_t1_report;

/** Scratch memory of tdv_t1_stage for meshes of ne edges (per-edge flags
 *  and the candidate heap, which holds each edge at most once and so is
 *  sized here for all ne), allocated once: a stage given a workspace never
 *  allocates.  NULL on failure: TDV_EINVAL (ne < 1), TDV_ENOMEM. */
typedef struct tdv_t1_ws tdv_t1_ws;
tdv_t1_ws *tdv_t1_ws_alloc(tdv_idx ne, tdv_err *err);

/** Free; NULL is a no-op. */
void tdv_t1_ws_free(tdv_t1_ws *ws);

/** The T1 stage of one step.  Repeatedly: among interior edges that flip by
 *  the criterion and are not refractory (step - last_flip[e] <= refractory),
 *  flip the one with the most negative signed interface length (ties: lower
 *  edge id) with handover (when f is non-NULL; f = NULL flips topology only,
 *  a Lawson pass), update the lengths of the five edges the flip changed,
 *  and repeat until none is left.  A refused candidate is skipped for the
 *  rest of this stage.  last_flip[ne] holds the step of each edge's last
 *  flip (INT64_MIN: never) and is updated; it may be NULL when refractory is
 *  0.  flipped[cap] (may be NULL) receives the flipped edge ids in order.
 *  More than max_flips flips: TDV_ENOCONV naming the last edges flipped (a
 *  flip cycle), with the mesh valid but the stage unfinished.
 *  With last_flip, an edge flipped in this stage (last_flip[e] = step)
 *  waits at least until the next stage.  Without it no edge is refractory,
 *  not even one flipped in this stage: with threshold > 0 a legal kite with 0 < l <= threshold then
 *  flips back and forth until the cap.  flipped receives the first
 *  flipped_cap ids (rep->flips counts all); rep may be NULL.  Other codes:
 *  TDV_EINVAL (bad options, NULL mesh/geometry/options, refractory > 0
 *  without last_flip, fields not sized 2 * ne, flipped NULL with cap > 0),
 *  TDV_EDEGEN (a kite with a flat or clockwise face met while judging,
 *  tdv_t1_decide), TDV_ERANGE (a non-finite length or handover, naming the
 *  edge), TDV_ENOMEM (only when ws is NULL); the mesh is valid after every
 *  failure, with the flips done so far applied (a flip the mesh refuses,
 *  TDV_ETOPO or TDV_EDEGEN from tdv_mesh_flip, is not a failure: it is
 *  counted in rep->refused).  ws: a workspace for m->ne edges (TDV_EINVAL
 *  when sized for another mesh), or NULL to allocate one for this call.  Cost: one
 *  O(ne) scan, then O(log k + valence) per flip for k pending candidates. */
tdv_status tdv_t1_stage(tdv_mesh *m, tdv_fields *f, const tdv_geom *geo,
                        const tdv_t1_opts *opt, int64_t step,
                        int64_t *last_flip /* [ne] */, tdv_idx *flipped,
                        tdv_idx flipped_cap, tdv_t1_ws *ws, tdv_t1_report *rep,
                        tdv_err *err);

#endif /* TDV_T1_H */
