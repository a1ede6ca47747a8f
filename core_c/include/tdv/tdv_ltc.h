/*
 * tdv_ltc.h -- local tension configuration (LTC) of tension triangles and
 * their averages.  PAPER: eq:Tfrak-def, eq:LTC_definition.
 *
 * For a triangle with edge vectors T_i (sorted by length, ties to the lower
 * local index), the hexanematic matrix 𝔗 (eq:Tfrak-def) has singular values
 * l1 <= l2 and
 *   q   = (l2^2 - l1^2) / (l2^2 + l1^2) in [0, 1]       (eq:LTC_definition)
 *   phi in [0, pi): major axis of the edge tensor sum_i T_i T_i^T (= 𝔗^T 𝔗)
 *   psi in [0, pi]: shape phase; pi for the isosceles triangle whose odd edge
 *       is longest (right isosceles: q = 1/2, psi = pi), 0 for the isosceles
 *       triangle whose odd edge is shortest.
 * Equilateral: q = 0 exactly (round-off clamped, never NaN), psi = phi = 0.
 * Conventions fixed by DESIGN.md §4; derivations in ltc.c.
 */
#ifndef TDV_LTC_H
#define TDV_LTC_H

#include "tdv_ltc_threshold.h"
#include "tdv_mesh.h"

typedef struct tdv_ltc {
  double q;         /* anisotropy magnitude, [0, 1] */
  double psi;       /* shape phase, [0, pi] */
  double phi;       /* orientation of the major axis, [0, pi) */
  double max_angle; /* largest interior angle, radians (pi/2 when right) */
  int angle_class;  /* -1 acute, 0 right, +1 obtuse (past the T1
                       threshold): exact signs of the corners' dot products
                       through the geometry table (tdv_geom dot_sign), from
                       doubles without one */
} tdv_ltc;

/** LTC of the triangle with corners a, b, c (either orientation), for
 *  every finite input however its magnitudes mix (each angle from edges
 *  scaled by their own powers of two).
 *  TDV_EDEGEN when two corners coincide or the three are collinear (by the
 *  exact orientation sign when geo is non-NULL, else by a zero double cross
 *  product); TDV_EINVAL on non-finite input, or a geo without orient2d or
 *  dot_sign.  *out untouched on failure. */
tdv_status tdv_ltc_triangle(const double a[2], const double b[2],
                            const double c[2], const tdv_geom *geo,
                            tdv_ltc *out, tdv_err *err);

/** LTC of every face of m into out[nf]; fails on the first degenerate face
 *  f with the codes of tdv_ltc_triangle (TDV_EDEGEN, TDV_EINVAL), naming
 *  it, with out[0..f) written.  TDV_EINVAL for a NULL mesh or output, or a
 *  geo without orient2d or dot_sign. */
tdv_status tdv_ltc_faces(const tdv_mesh *m, const tdv_geom *geo,
                         tdv_ltc *out /* [nf] */, tdv_err *err);

/** tdv_ltc_faces with only q computed (bit-identical to its q; psi, phi,
 *  max_angle and angle_class set to 0), for callers that need q every
 *  step: no atan2. */
tdv_status tdv_ltc_faces_q(const tdv_mesh *m, const tdv_geom *geo,
                           tdv_ltc *out /* [nf] */, tdv_err *err);

/** Averages over the n triangles of l[n] for which mask is NULL or
 *  mask[i] != 0: qbar = <q>, N = |<e^{2i phi}>| (unweighted nematic order),
 *  Q = |<q e^{2i phi}>| (weighted), theta = arg<e^{2i phi}> / 2 in [0, pi)
 *  (0 for a zero sum).  Index-order reductions.  No triangle selected: all
 *  outputs 0 and the count returned is 0 (also for n <= 0).  Output
 *  pointers may be NULL.  Returns the count used. */
tdv_idx tdv_ltc_average(const tdv_ltc *l, tdv_idx n, const unsigned char *mask,
                        double *qbar, double *N, double *Q, double *theta);

#endif /* TDV_LTC_H */
