/*
 * tdv_meanfield.h -- the mean-field model of active plastic flow: order-
 * parameter ODEs for qbar, the nematic tensor Nbar and the T1 strain U, the
 * maximum-entropy T1 rate, the kite-averaging factor, the isogonal steady
 * state, and the stochastic single-triangle ensemble they coarse-grain.
 * PAPER: sec:mean_field, sec:coarse_graining, sec:T1-rate, sec:ext-fields,
 * app:stochastic_model, app:coarse_graining, app:max_ent,
 * app:strain_rate_feedback, app:isogonal_fokker_planck.
 *
 * Units: time in tau (the tension time scale), rates in 1/tau, angles in
 * radians; tau~ = tau / c_q.  Tensors (Nbar, N_S, the log-strain L) are
 * traceless symmetric 2x2 matrices [[x, y], [y, -x]], stored as (x, y):
 * magnitude sqrt(x^2 + y^2), axis atan2(y, x) / 2.  U = exp(L), and the
 * aspect ratio (eigenvalue ratio of U) is exp(2 |L|).
 * Every choice where the paper is loose is derived in docs/meanfield.md.
 */
#ifndef TDV_MEANFIELD_H
#define TDV_MEANFIELD_H

#include <stdio.h>

#include "tdv_ini.h"
#include "tdv_status.h"
#include "tdv_types.h"

/* ---- choices (values of the scene's choice keys, in schema order) ---- */

/** T1 threshold q_T1(psi): the paper's cubic fit or the right-triangle locus. */
enum { TDV_MF_THRESHOLD_FIT = 0, TDV_MF_THRESHOLD_EXACT = 1 };
/** Kite-averaging factor h(N): the paper's linear fit or the exact integral. */
enum { TDV_MF_KITE_FIT = 0, TDV_MF_KITE_EXACT = 1 };
/** Flux across the threshold: probability-conserving (no normal factor) or
 *  the paper's printed 1/sqrt(1 + (dq_T1/dpsi)^2). */
enum { TDV_MF_FLUX_CONSERVING = 0, TDV_MF_FLUX_PAPER = 1 };
/** Nbar decay per T1: 2 sigma^2 (paper, small kicks) or 1 - exp(-2 sigma^2). */
enum { TDV_MF_DECAY_DIFFUSION = 0, TDV_MF_DECAY_JUMP = 1 };
/** Meaning of [source] strength: N_S of eq:n_dot_biased (triangle shear rate
 *  N_S / (2 tau)) or the coefficient of eq:tension-dyn-source (rate N_S / tau). */
enum { TDV_MF_SOURCE_MEANFIELD = 0, TDV_MF_SOURCE_TENSION = 1 };
/** Source term: exact under the wrapped-normal closure, or the paper's
 *  (1 - N^4) N_S (equal when Nbar is aligned with the source). */
enum { TDV_MF_CLOSURE_FULL = 0, TDV_MF_CLOSURE_ALIGNED = 1 };
/** Isogonal steady state: the paper's Fokker-Planck (small kicks), or the
 *  exact stationary law of the ensemble's renewal process (finite kicks). */
enum { TDV_MF_ISO_FOKKER_PLANCK = 0, TDV_MF_ISO_RENEWAL = 1 };

/* ---- the scene ---- */

#define TDV_MF_SCENE_NKEYS 32 /* keys of the scene schema (sections run, meanfield, source,
                                 strain_feedback, isogonal, ensemble) */

/** A mean-field scene: every key of the schema, plus where each was given. */
typedef struct tdv_meanfield_scene {
  int seed;                                  /* [run] seed (required) */
  double duration;                           /* [run] tau */
  double output_dt;                          /* [run] tau between rows */
  double q_init, N_init;                     /* [meanfield] qbar(0); |Nbar(0)| in [0, 1) */
  double N_angle;                            /* [meanfield] axis of Nbar(0), rad */
  double q0;                                 /* [meanfield] reset anisotropy, (0, 1/2) */
  double sigma_phi;                          /* [meanfield] std of the reset kick, rad */
  double c_q;                                /* [meanfield] tau~ = tau / c_q */
  double tau;                                /* [meanfield] tension time scale, tau */
  int threshold, kite_factor, flux, n_decay; /* [meanfield] choices above */
  int has_source;                            /* [source] present */
  double source_strength;                    /* N_S >= 0 */
  double source_angle;                       /* phi_S, rad */
  int source_convention, source_closure;
  int has_feedback;                   /* [strain_feedback] present (app:strain_rate_feedback) */
  double fb_alpha;                    /* alpha of eq:strain_rate_feedback */
  double fb_rate;                     /* tissue shear rate S(t_on), 1/tau */
  double fb_angle;                    /* stretching axis of S, rad */
  double fb_t_on, fb_t_off, fb_decay; /* S(t) = rate e^{-(t-t_on)/decay} on [t_on, t_off) */
  int has_isogonal;                   /* [isogonal] present */
  double iso_U, iso_angle;            /* U_iso magnitude and axis phi_iso */
  double iso_q_t1_0, iso_q_t1_1;      /* eq:q_T1_isogonal constants */
  double iso_sigma_1;           /* sigma_phi(phi) = sigma_phi + sigma_1 U cos 2(phi - phi_iso) */
  int iso_model;                /* TDV_MF_ISO_* */
  int iso_sweep;                /* rows of isogonal.csv (U from 0 to iso_U) */
  int has_ensemble;             /* [ensemble] present: replaces the ODE */
  int triangles;                /* [ensemble] triangles */
  const char *path;             /* file the scene came from (messages); not owned */
  const char *run_path;         /* series.csv values were adopted from, or NULL; not owned */
  int line[TDV_MF_SCENE_NKEYS]; /* where each key was given: > 0 its line in path, 0 not
                                   given, TDV_MF_GIVEN_BY_SET, -1 - L from line L of
                                   run_path */
} tdv_meanfield_scene;

/** line[] entry of a key given by --set. */
#define TDV_MF_GIVEN_BY_SET (-1)

/** Most rows of a series (duration / output_dt + 1): the rows and their
 *  times are held in memory, about 100 bytes a row.  More is refused by
 *  tdv_meanfield_scene_check naming [run] duration and output_dt. */
#define TDV_MF_MAX_ROWS 10000000

/** Defaults (docs/meanfield.md): seed 0 (still required in files),
 *  duration 5, output_dt 0.01, q_init 0.4, N_init 0.5, N_angle 0, q0 0.3,
 *  sigma_phi pi/5, c_q 2.2, tau 1, every choice 0 (the paper's, or the
 *  derived one where the paper is loose); feedback alpha 1, t_off and
 *  decay inf; isogonal q_t1_0 = q_t1_1 = 0.6, sigma_1 = -0.18 pi, sweep 41;
 *  10^5 triangles; every optional component absent. */
void tdv_meanfield_scene_default(tdv_meanfield_scene *s);

/** Defaults, then the file at path (each key's range checked, not the
 *  combinations: call tdv_meanfield_scene_check once after the last
 *  override, so the result does not depend on their order).  TDV_EIO
 *  (unreadable) or TDV_EPARSE ("path:line: [section] key: ...").  path
 *  must outlive s (kept for messages). */
tdv_status tdv_meanfield_scene_read(const char *path, tdv_meanfield_scene *s, tdv_err *err);

/** tdv_meanfield_scene_read, then tdv_meanfield_scene_check. */
tdv_status tdv_meanfield_scene_load(const char *path, tdv_meanfield_scene *s, tdv_err *err);

/** One "section.key=value" override (tdv_ini_set: the key's range), marked
 *  as given by --set; no combination check.  TDV_EPARSE naming "--set" on
 *  error; s unchanged then. */
tdv_status tdv_meanfield_scene_set(tdv_meanfield_scene *s, const char *assignment, tdv_err *err);

/** Set the double [section] key to value taken from line `line` of the
 *  run's series.csv at path (kept in s for messages: must outlive it),
 *  with the key's range checked as for a file.  TDV_EPARSE
 *  "path:line: [section] key = v from this run is outside [lo, hi]";
 *  TDV_EINVAL for a key the schema lacks or that is not a double, or
 *  line < 1.  s unchanged on failure. */
tdv_status tdv_meanfield_scene_adopt(tdv_meanfield_scene *s, const char *section, const char *key,
                                     double value, const char *path, int line, tdv_err *err);

/** Checks that need more than one key: q0 < 1/2; q_init in (0, mean q_T1)
 *  (at or below q0 the model starts without T1s, docs/meanfield.md §3.12);
 *  N_init < 1; output_dt <= duration; duration / output_dt below
 *  TDV_MF_MAX_ROWS; t_on < t_off; U_iso small enough that every threshold
 *  stays above q0 and sigma_phi(phi) > 0.  TDV_EPARSE naming where the
 *  offending key came from: the scene's path:line, "--set", or the run's
 *  series.csv:line. */
tdv_status tdv_meanfield_scene_check(const tdv_meanfield_scene *s, tdv_err *err);

/** 1 when [section] key was given, in the file or by --set; 0 when it has
 *  its default (or the schema has no such key). */
int tdv_meanfield_scene_given(const tdv_meanfield_scene *s, const char *section, const char *key);

/** Write the resolved scene (tdv_ini_write): loads back to the same values. */
tdv_status tdv_meanfield_scene_write(FILE *out, const tdv_meanfield_scene *s, tdv_err *err);

/* ---- T1 threshold and the maximum-entropy T1 rate (meanfield_rate.c) ---- */

/** q_T1(psi), psi in [0, pi], for TDV_MF_THRESHOLD_*: tdv_ltc_q_t1_fit or
 *  tdv_ltc_q_t1_exact.  Never fails. */
double tdv_meanfield_q_t1(int threshold, double psi);

/** Quadrature rule and thresholds of one closure; opaque. */
typedef struct tdv_meanfield_rate tdv_meanfield_rate;

/** Closure for reset value q0 in (0, 1/2), threshold and flux choices.
 *  TDV_EINVAL on a bad argument, TDV_ENOMEM.  NULL on failure. */
tdv_meanfield_rate *tdv_meanfield_rate_alloc(double q0, int threshold, int flux, tdv_err *err);

/** Free; NULL is a no-op. */
void tdv_meanfield_rate_free(tdv_meanfield_rate *r);

/** The psi-averaged threshold (1/pi) int q_T1 dpsi: 5/8 (fit),
 *  3 ln(2 + sqrt 3) / (2 pi) (exact); the upper end of the legal region. */
double tdv_meanfield_rate_qbar_t1(const tdv_meanfield_rate *r);

/** The maximum-entropy distribution P = e^{lambda q} / Z(lambda, psi) on
 *  q0 <= q <= q_T1(psi) (eq:max_ent_P) and what follows from it. */
typedef struct tdv_meanfield_maxent {
  double lambda; /* Lagrange multiplier */
  double qbar;   /* mean anisotropy */
  double dqbar;  /* d qbar / d lambda > 0 */
  double gamma;  /* tau~ gamma: T1 flux per triangle (eq:gamma_flux_integral) */
} tdv_meanfield_maxent;

/** The closure at multiplier lambda (|lambda| <= 1e15).  O(quadrature
 *  nodes).  TDV_EINVAL out of range; TDV_EGSL, TDV_ERANGE (non-finite). */
tdv_status tdv_meanfield_rate_at_lambda(const tdv_meanfield_rate *r, double lambda,
                                        tdv_meanfield_maxent *out, tdv_err *err);

/** The closure with mean qbar (Brent on lambda).  TDV_ERANGE when qbar is
 *  not strictly inside (q0, mean q_T1), or so close to an end that
 *  |lambda| > 1e15; TDV_ENOCONV, TDV_EGSL.  *out untouched on failure. */
tdv_status tdv_meanfield_rate_at_q(const tdv_meanfield_rate *r, double qbar,
                                   tdv_meanfield_maxent *out, tdv_err *err);

/** Steady states of the anisotropy (docs/meanfield.md §3.4). */
typedef struct tdv_meanfield_steady {
  tdv_meanfield_maxent fixed; /* fixed point of eq:q_dot with the closure */
  double q_paper;             /* app:steady_state: (mean q_T1 - q0) / log(mean q_T1 / q0) */
  double q_renewal;           /* exact stationary ensemble: (mean q_T1 - q0) / <log(q_T1/q0)> */
  double gamma_renewal;       /* its tau~ gamma: 1 / <log(q_T1/q0)> */
} tdv_meanfield_steady;

/** All three steady states.  TDV_ENOCONV, TDV_EGSL, TDV_ERANGE. */
tdv_status tdv_meanfield_rate_steady(const tdv_meanfield_rate *r, tdv_meanfield_steady *out,
                                     tdv_err *err);

/* ---- kite-averaging factor (meanfield_kite.c) ---- */

/** h(N) of eq:kite_averaging for N in [0, 1] (precondition, not checked):
 *  fit 3/2 - N/2, or exact (4/pi) sum_k (-1)^k N^{2k(k+1)} / (2k + 1)
 *  (h(0) = 4/pi, h(1) = 1).  Never fails. */
double tdv_meanfield_kite_h(int kite, double N);

/** H(N) = N^{-1} int_0^N h: fit 3/2 - N/4, exact by quadrature (H(0) =
 *  h(0)).  N in [0, 1].  TDV_EINVAL, TDV_EGSL, TDV_ENOMEM. */
tdv_status tdv_meanfield_kite_H(int kite, double N, double *H, tdv_err *err);

/** eq:total-CE: the final aspect ratio 3^{N0 H(N0) / k} of a scene without
 *  source or feedback, k = 2 sigma_phi^2 (diffusion) or 1 - e^{-2 sigma^2}
 *  (jump).  N0 in [0, 1).  TDV_EINVAL, TDV_EGSL, TDV_ERANGE (overflow for
 *  tiny sigma_phi). */
tdv_status tdv_meanfield_total_aspect(const tdv_meanfield_scene *s, double N0, double *aspect,
                                      tdv_err *err);

/* ---- time series: the ODE and the ensemble ---- */

/** One output row. */
typedef struct tdv_meanfield_row {
  double t;            /* tau */
  double q;            /* qbar */
  double N, theta;     /* |Nbar| and its axis in [0, pi) */
  double aspect_ratio; /* eigenvalue ratio of U = exp(2 |L|) */
  double gamma;        /* T1 rate per triangle, 1/tau (ensemble: over the
                          preceding interval; row 0: closure at t0) */
  double strain;       /* |L|, log-strain magnitude */
  double strain_angle; /* axis of L in [0, pi) */
  double lambda;       /* max-ent multiplier (ODE); 0 in the ensemble */
} tdv_meanfield_row;

/** Number of output times of a scene: t_k = k output_dt, the last one
 *  clipped to duration.  At least 2. */
tdv_idx tdv_meanfield_time_count(const tdv_meanfield_scene *s);

/** Fill t[n] (n = tdv_meanfield_time_count) with the output times. */
void tdv_meanfield_times(const tdv_meanfield_scene *s, double *t /* [n] */, tdv_idx n);

/** Integrate the ODEs (eq:q_dot, eq:N_dot or eq:n_dot_biased with the
 *  feedback source, eq:U_dot) from (q_init, N_init, N_angle) at t[0] and
 *  write rows[k] at t[k] (n >= 1, strictly increasing, finite).  A q_init
 *  at or below q0 has no max-ent law: gamma = 0 and qbar grows at c_q / tau
 *  until it reaches q0 (docs/meanfield.md §3.12); rows there have lambda =
 *  -1e15, the multiplier's limit -inf capped.  GSL
 *  rk8pd, relative and absolute tolerance 1e-11; the strain-feedback
 *  switching times are integrated up to exactly.  [isogonal] does not enter
 *  (its steady state: tdv_meanfield_isogonal_steady).  TDV_EINVAL (times),
 *  TDV_EPARSE (the scene fails tdv_meanfield_scene_check), TDV_ERANGE,
 *  TDV_EGSL, TDV_ENOCONV (more than 10^6 steps), TDV_ENOMEM.  rows[] up to
 *  the failure are valid.  O(rows + steps). */
tdv_status tdv_meanfield_ode(const tdv_meanfield_scene *s, const double *t, tdv_idx n,
                             tdv_meanfield_row *rows /* [n] */, tdv_err *err);

/** The stochastic single-triangle model (eq:resetting) with [ensemble]
 *  triangles, exact event-driven: q = q_r e^{(t - t_r)/tau~}, a T1 when q
 *  reaches q_T1(psi) (+ q_t1_1 U cos 2(phi - phi_iso) with [isogonal]),
 *  reset q -> q0, psi uniform, phi += N(0, sigma^2) (sigma + sigma_1 U cos
 *  with [isogonal]); between T1s phi turns by eq:phi_dot_biased under a
 *  source.  The T1 strain is (ln 3 / 2) N(kite axis) / M with the kite's
 *  partner drawn from the population (a pool sampled each output interval,
 *  never the triangle itself).  Initial q from the max-ent law of mean
 *  q_init (every triangle at q_init when q_init <= q0), psi uniform, phi
 *  wrapped normal (N_init, N_angle).  One mt19937
 *  seeded with [run] seed; triangles in index order; same seed, same bytes.
 *  TDV_EINVAL (times, fewer than 2 triangles), TDV_EPARSE (scene check),
 *  TDV_ENOMEM, TDV_ERANGE.  O(M (rows + T1s per triangle)). */
tdv_status tdv_meanfield_ensemble(const tdv_meanfield_scene *s, const double *t, tdv_idx n,
                                  tdv_meanfield_row *rows /* [n] */, tdv_err *err);

/** The weak-source steady state of eq:n_dot_biased to leading order in
 *  N_S: Nbar* = N_S / (2 k qbar* tau gamma*), k as in
 *  tdv_meanfield_total_aspect (2 sigma^2: the paper's N_S / (4 sigma^2
 *  qbar* tau gamma*)), qbar*, gamma* the fixed point of eq:q_dot, N_S the
 *  [source] strength in the meanfield convention (0 without [source]).
 *  TDV_ENOCONV, TDV_EGSL, TDV_ENOMEM, TDV_ERANGE (N* not finite, e.g. a
 *  zero rate). */
tdv_status tdv_meanfield_weak_source(const tdv_meanfield_scene *s, double *N_star, tdv_err *err);

/** tdv_meanfield_ensemble when [ensemble] is present, else tdv_meanfield_ode. */
tdv_status tdv_meanfield_run(const tdv_meanfield_scene *s, const double *t, tdv_idx n,
                             tdv_meanfield_row *rows /* [n] */, tdv_err *err);

/* ---- isogonal steady state (meanfield_isogonal.c) ---- */

/** Steady orientation state at isogonal strain U (meanfield_isogonal.c). */
typedef struct tdv_meanfield_isogonal {
  double U;            /* the isogonal strain */
  double N, theta;     /* order |<e^{2i phi}>| of all triangles and its axis */
  double gamma;        /* T1 rate per triangle, 1/tau */
  double N_t1;         /* nematic order of the triangles at their T1 */
  double strain_rate;  /* |dL/dt| of eq:U_dot, 1/tau */
  double strain_angle; /* its axis, [0, pi) */
} tdv_meanfield_isogonal;

/** The steady state at isogonal strain U with the scene's [isogonal]
 *  constants and q0, sigma_phi, c_q, tau: iso_model = fokker_planck is
 *  eq:isogonal_angle_dist, P ~ sigma_phi(phi)^-2 tau_T1(phi), T1s weighted
 *  by sigma_phi^-2, strain (ln 3 / 2) gamma h(N_t1) N_t1 (kite_factor);
 *  renewal is the exact stationary law of tdv_meanfield_ensemble with
 *  [isogonal] (threshold, kicks and kite partners as there; kite_factor
 *  unused).  Any U in [0, iso_U] is legal for a checked scene.
 *  TDV_EINVAL (U out of the legal range), TDV_EGSL, TDV_ENOMEM,
 *  TDV_ERANGE (a non-finite steady state).
 *  O(quadrature + a 24 x 24 LU). */
tdv_status tdv_meanfield_isogonal_steady(const tdv_meanfield_scene *s, double U,
                                         tdv_meanfield_isogonal *out, tdv_err *err);

#endif /* TDV_MEANFIELD_H */
