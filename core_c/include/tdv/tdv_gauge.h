/*
 * tdv_gauge.h -- gauge fixing of the tension triangulation after each step
 * (reference_code.md §3.4): remove the drift, rotation and scale change that
 * flattening and T1s leave, so that plots and measurements see one frame.
 *
 * The tension vertices (only they) are mapped by
 *     x  ->  R^T (s (x - c2)) + c1,
 * c2 the vertex mean of the current positions, c1 that of the previous
 * step's, s = sqrt(A_prev / A_cur) so the total signed triangle area equals
 * the previous one, and R^T the rotation that best matches the centred,
 * scaled current positions to the centred previous ones (orthogonal
 * Procrustes restricted to rotations: a 2x2 closed form via atan2).  The
 * previous positions are the caller's copy of x, y after the previous
 * gauge.  Intrinsic tensions are not rescaled; the next flattening undoes a
 * small scale change.  Does not touch cell vertices.
 */
#ifndef TDV_GAUGE_H
#define TDV_GAUGE_H

#include "tdv_mesh.h"

/** The similarity x -> R(angle) (scale (x - from)) + to, R(a) the
 *  counter-clockwise rotation by a. */
typedef struct tdv_gauge_map {
  double scale;   /* s > 0 */
  double angle;   /* rotation applied (R^T of the reference), radians, (-pi, pi] */
  double from[2]; /* c2: vertex mean of the positions being mapped */
  double to[2];   /* c1: vertex mean of the previous positions */
} tdv_gauge_map;

/** Total signed area (counter-clockwise positive) of the faces of m with
 *  vertex positions x[nv], y[nv] (not necessarily the mesh's own), summed
 *  in face order.  Interior flips do not change it: it is the area of the
 *  boundary polygon.  O(nf). */
double tdv_gauge_total_area(const tdv_mesh *m, const double *x, const double *y);

/** The gauge map taking the positions of m onto xprev[nv], yprev[nv]:
 *  scale from the two total areas (tdv_gauge_total_area with m's faces),
 *  means in index order, angle = atan2(sum a_i x b_i, sum a_i . b_i) over
 *  a_i = current centred, b_i = previous centred (the maximiser of
 *  sum b_i . R a_i over rotations).  Tie-break: all sums zero gives angle 0.
 *  Errors: TDV_EINVAL (NULL, a non-finite position), TDV_EDEGEN (a total
 *  area <= 0: a mirrored, inverted or collapsed patch; a reflection is
 *  refused, never applied), TDV_ERANGE (scale not finite).  *map untouched
 *  on failure.  O(nv + nf). */
tdv_status tdv_gauge_solve(const tdv_mesh *m, const double *xprev,
                           const double *yprev, tdv_gauge_map *map,
                           tdv_err *err);

/** tdv_gauge_solve, then map every vertex of m.  map (may be NULL) gets the
 *  map applied.  Errors as tdv_gauge_solve, plus TDV_ERANGE naming a vertex
 *  whose image is not finite.  m unchanged on failure.  O(nv + nf). */
tdv_status tdv_gauge_apply(tdv_mesh *m, const double *xprev,
                           const double *yprev, tdv_gauge_map *map,
                           tdv_err *err);

/** Map n points xy[2n] (x0 y0 x1 y1 ...) by map in place: the elastic
 *  model's cell vertices follow their tension vertices.  O(n). */
void tdv_gauge_map_points(const tdv_gauge_map *map, double *xy, tdv_idx n);

#endif /* TDV_GAUGE_H */
