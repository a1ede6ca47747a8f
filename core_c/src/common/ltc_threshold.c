/*
 * ltc_threshold.c -- the T1 threshold of LTC shape space, exact and the
 * paper's cubic fit (tdv_ltc_threshold.h).  Pure functions of psi, shared by
 * the tension-triangulation core (ltc.c: past_t1) and the mean-field model
 * (its T1 boundary).  PAPER: sec:mean_field.
 */
#include <math.h>

#include "tdv/tdv_ltc_threshold.h"

static const double LTC_PI = 3.14159265358979323846;

/* PAPER: sec:mean_field.  On average a triangle undergoes a T1 when its
 * largest angle reaches pi/2; the locus of right triangles in (q, psi):
 *
 * Let s_k be the squared edge lengths in loop order, labelled so that s_0
 * is the longest, and z = s_0 + s_1 w + s_2 w^2 with w = e^{2 pi i/3}.  Then
 *   Re z = s_0 - (s_1 + s_2)/2,   Im z = (sqrt 3 / 2)(s_1 - s_2),
 * q = 2|z| / S with S = s_0 + s_1 + s_2 (docs/ltc.md), and s_0 longest means
 * |Im z| <= sqrt(3) Re z, i.e. theta = |arg z| in [0, pi/3]; so arg z^3 =
 * +-3 theta and psi = pi - 3 theta, theta = (pi - psi)/3.
 * The right angle is opposite the longest edge: s_0 = s_1 + s_2 (Pythagoras),
 * so S = 2 s_0 and Re z = s_0 / 2, i.e. Re z / S = 1/4: a straight line in
 * the z-plane.  With Re z = |z| cos theta = (q S / 2) cos theta this reads
 *   q cos theta = 1/2,   q_T1(psi) = 1 / (2 cos((pi - psi)/3)),
 * from 1/2 (right isosceles, psi = pi) to 1 (psi = 0: the needle limit,
 * s_2 -> 0 with s_0 = s_1).
 * Obtuse triangles, s_0 > s_1 + s_2, have Re z / S > 1/4, i.e. q > q_T1(psi):
 * past the threshold is the same as max_angle > pi/2. */
double tdv_ltc_q_t1_exact(double psi) {
  return 0.5 / cos((LTC_PI - psi) / 3.0);
}

/* PAPER: sec:mean_field.  The cubic fit matches the exact threshold at both
 * ends (1 at psi = 0, 1/2 at psi = pi); docs/ltc.md gives its largest
 * deviation and the two means over psi (5/8 fitted, (3/2pi) ln(2 + sqrt 3)
 * exact). */
double tdv_ltc_q_t1_fit(double psi) {
  const double u = 1.0 - psi / LTC_PI;
  return 0.5 * (1.0 + u * u * u);
}
