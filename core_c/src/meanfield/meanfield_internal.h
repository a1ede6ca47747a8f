/*
 * meanfield_internal.h -- what the meanfield_*.c files share and nothing
 * else sees: the source tensor of a scene, the Nbar decay coefficient, the
 * tensor-to-row conversions and the named tolerances of the model.
 */
#ifndef TDV_MEANFIELD_INTERNAL_H
#define TDV_MEANFIELD_INTERNAL_H

#include "tdv/tdv_meanfield.h"

/* |lambda| beyond which the closure is not evaluated: qbar is then within
   about 1e-15 of an end of the legal region, below double resolution. */
#define TDVI_MF_LAMBDA_MAX 1e15

/* ln 3: a T1 maps the quartet by diag(sqrt 3, 1/sqrt 3), log-strain
   (ln 3 / 2) N(axis) (eq:U_T1_kite). */
#define TDVI_MF_LN3 1.09861228866810969139524523692

/** The total nematic source at time t as a tensor (x, y) in the convention
 *  of eq:n_dot_biased (triangle shear rate |N_S| / (2 tau)): [source]
 *  (doubled for convention = tension) plus the strain-rate feedback
 *  2 alpha S(t) along fb_angle + pi/2 (app:strain_rate_feedback), switched
 *  on or off as at t_side (= t, or a time inside the piece being
 *  integrated, so that a stage on a switching time sees its own side).
 *  Zero when neither component is present. */
void tdvi_mf_source(const tdv_meanfield_scene *s, double t, double t_side, double out[2]);

/** The mean of tdvi_mf_source over [t1, t2] (t1 < t2), in closed form. */
void tdvi_mf_source_mean(const tdv_meanfield_scene *s, double t1, double t2, double out[2]);

/** The times in (t1, t2) where tdvi_mf_source jumps (t_on, t_off), in
 *  increasing order; returns how many (0..2) were written to out[2]. */
int tdvi_mf_source_breaks(const tdv_meanfield_scene *s, double t1, double t2, double out[2]);

/** Relative loss of nematic order per T1: 2 sigma^2 or 1 - e^{-2 sigma^2}. */
double tdvi_mf_decay(const tdv_meanfield_scene *s);

/** Axis in [0, pi) of the tensor (x, y); 0 for the zero tensor. */
double tdvi_mf_axis(double x, double y);

/** Fill the N, theta, strain, strain_angle and aspect_ratio of a row from
 *  the tensors Nbar = (nx, ny) and L = (lx, ly). */
void tdvi_mf_row_tensors(tdv_meanfield_row *row, double nx, double ny, double lx, double ly);

/** TDV_ERANGE naming the row's time when any of its doubles is not finite. */
tdv_status tdvi_mf_row_check(const tdv_meanfield_row *row, const char *who, tdv_err *err);

/** TDV_EINVAL unless t[n] is finite and strictly increasing with n >= 1. */
tdv_status tdvi_mf_times_check(const double *t, tdv_idx n, const char *who, tdv_err *err);

#endif /* TDV_MEANFIELD_INTERNAL_H */
