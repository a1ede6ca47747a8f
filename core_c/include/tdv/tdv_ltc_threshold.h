/*
 * tdv_ltc_threshold.h -- the T1 threshold q_T1(psi) of LTC shape space: the
 * locus of right triangles (exact) and the paper's cubic fit.  A tension
 * triangle with q > q_T1(psi) has an obtuse largest angle.  Pure functions,
 * used by the LTC of a triangle (tdv_ltc.h) and by the mean-field model
 * (tdv_meanfield.h), which does not link the tension-triangulation core.
 * PAPER: sec:mean_field.
 */
#ifndef TDV_LTC_THRESHOLD_H
#define TDV_LTC_THRESHOLD_H

/** Exact T1 threshold: the q of the right triangle with shape phase psi,
 *  q_T1(psi) = 1 / (2 cos((pi - psi) / 3)); 1/2 at psi = pi, 1 at psi = 0.
 *  Derivation in ltc_threshold.c. */
double tdv_ltc_q_t1_exact(double psi);

/** The paper's cubic fit of the threshold, q_T1(psi) = (1 + (1 - psi/pi)^3)/2
 *  (sec:mean_field). */
double tdv_ltc_q_t1_fit(double psi);

#endif /* TDV_LTC_THRESHOLD_H */
