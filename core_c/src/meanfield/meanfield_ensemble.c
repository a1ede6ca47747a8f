/*
 * meanfield_ensemble.c -- the stochastic single-triangle model, simulated
 * exactly event by event.  PAPER: sec:mean_field, eq:q-dyn, eq:resetting,
 * eq:U_T1_kite, eq:phi_dot_biased, app:isogonal_fokker_planck.
 *
 * Between T1s a triangle's q grows as q_r e^{(t - t_r)/tau~} and psi is
 * fixed, so the next T1 time is known in closed form:
 *     t_next = t_r + tau~ log(q_T1 / q_r)
 *     q ^                 reset: q -> q0, psi ~ U(0, pi), phi += N(0, s^2)
 *  q_T1 |- - - - - -/|- - - - - - - - -/|
 *       |         /  |              /   |
 *    q0 |______.-'   |________..--'     |___
 *       +------------+------------------+----> t
 * With a source, phi turns by eq:phi_dot_biased at the triangle's own q,
 * also in closed form.  No time step, hence no step error.
 * Owns its arrays and its one gsl_rng (mt19937, seeded by [run] seed);
 * draws happen in ascending triangle index within each output interval.
 *
 * Kite partners.  eq:U_T1_kite pairs the flipping triangle with a partner
 * drawn from P(phi).  Partners come from a pool of KITE_POOL orientations
 * sampled uniformly (with replacement) at the start of each output interval
 * -- the whole ensemble when it is smaller -- so that a look-up hits cache
 * instead of a random address among M; a pool entry of the flipping
 * triangle itself is redrawn.
 */
#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_math.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "internal.h"
#include "meanfield_internal.h"

/* Size of the partner pool: 24 bytes each (96 KB), resident in L2. */
#define KITE_POOL 4096

typedef struct kite_partner {
  double c2, s2; /* cos 2 phi, sin 2 phi at the start of the interval */
  tdv_idx idx;   /* the triangle it was taken from */
} kite_partner;

typedef struct ensemble {
  const tdv_meanfield_scene *s;
  tdv_idx M;
  double tau_t;         /* tau~ = tau / c_q */
  double *q_r;          /* [M] q at the last reset (or at t0) */
  double *t_r;          /* [M] time of the last reset */
  double *t_next;       /* [M] time of the next T1 */
  double *t_phi;        /* [M] time up to which phi has been turned by the source */
  double *psi;          /* [M] shape phase */
  double *phi;          /* [M] orientation in [0, pi) */
  double *c2, *s2;      /* [M] cos 2 phi, sin 2 phi */
  double L[2];          /* accumulated log-strain tensor */
  long t1s;             /* T1s in the current output interval */
  double S_mag, S_axis; /* source of the current interval (magnitude, axis) */
  kite_partner *pool;   /* [npool] */
  tdv_idx npool;        /* min(M, KITE_POOL) */
  gsl_rng *rng;
} ensemble;

static double reduce_pi(double a) {
  a = fmod(a, M_PI);
  return a < 0.0 ? a + M_PI : a;
}

static void set_phi(ensemble *e, tdv_idx i, double phi) {
  e->phi[i] = reduce_pi(phi);
  e->c2[i] = cos(2.0 * e->phi[i]);
  e->s2[i] = sin(2.0 * e->phi[i]);
}

/* The isogonal modulation cos 2(phi - phi_iso) U (0 without [isogonal]). */
static double iso_mod(const ensemble *e, double phi) {
  if (!e->s->has_isogonal) return 0.0;
  return e->s->iso_U * cos(2.0 * (phi - e->s->iso_angle));
}

/* Threshold of triangle i (eq:q_T1_isogonal as an additive shift of the
   psi-resolved threshold, at the orientation the cycle starts with). */
static double threshold(const ensemble *e, tdv_idx i) {
  return tdv_meanfield_q_t1(e->s->threshold, e->psi[i]) + e->s->iso_q_t1_1 * iso_mod(e, e->phi[i]);
}

static void schedule(ensemble *e, tdv_idx i) {
  const double thr = threshold(e, i);
  e->t_next[i] = e->q_r[i] >= thr ? e->t_r[i] : e->t_r[i] + e->tau_t * log(thr / e->q_r[i]);
}

/* Turn phi_i from t_phi[i] to t by eq:phi_dot_biased with the interval's
 * source: tau dphi/dt = (S / 2q) sin 2(phi_S - phi) gives
 * d ln tan(phi - phi_S) / dt = -S / (tau q), and with int dt / q =
 * tau~ (1/q(t1) - 1/q(t2)) the tangent shrinks by exp(-S tau~ (...) / tau). */
static void turn(ensemble *e, tdv_idx i, double t) {
  double th, r, q1, q2;
  if (e->S_mag == 0.0 || t <= e->t_phi[i]) return;
  q1 = e->q_r[i] * exp((e->t_phi[i] - e->t_r[i]) / e->tau_t);
  q2 = e->q_r[i] * exp((t - e->t_r[i]) / e->tau_t);
  r = exp(-e->S_mag / e->s->tau * e->tau_t * (1.0 / q1 - 1.0 / q2));
  th = e->phi[i] - e->S_axis;
  set_phi(e, i, e->S_axis + atan2(r * sin(th), cos(th)));
  e->t_phi[i] = t;
}

/* Refill the partner pool: the whole ensemble, or a uniform sample. */
static void pool_fill(ensemble *e) {
  tdv_idx k;
  for (k = 0; k < e->npool; k++) {
    const tdv_idx j =
        e->npool == e->M ? k : (tdv_idx)gsl_rng_uniform_int(e->rng, (unsigned long)e->M);
    e->pool[k].c2 = e->c2[j];
    e->pool[k].s2 = e->s2[j];
    e->pool[k].idx = j;
  }
}

/* One T1 of triangle i at time te: the kite strain (eq:U_T1_kite) with a
 * partner from the pool, then the resets of eq:resetting. */
static void t1_event(ensemble *e, tdv_idx i, double te) {
  const double w = 0.5 * TDVI_MF_LN3 / e->M;
  const kite_partner *p;
  double kx, ky, kn, sigma;
  do /* npool >= 2 distinct triangles when the pool is the ensemble */
    p = &e->pool[gsl_rng_uniform_int(e->rng, (unsigned long)e->npool)];
  while (p->idx == i);
  /* kite axis: half the argument of e^{2i phi} + e^{2i phi'} */
  kx = e->c2[i] + p->c2;
  ky = e->s2[i] + p->s2;
  kn = sqrt(kx * kx + ky * ky); /* |k| <= 2: no overflow */
  if (kn > 0.0) {
    e->L[0] += w * kx / kn;
    e->L[1] += w * ky / kn;
  }
  sigma = e->s->sigma_phi + e->s->iso_sigma_1 * iso_mod(e, e->phi[i]);
  set_phi(e, i, e->phi[i] + sigma * gsl_ran_gaussian_ziggurat(e->rng, 1.0));
  e->psi[i] = M_PI * gsl_rng_uniform(e->rng);
  e->q_r[i] = e->s->q0;
  e->t_r[i] = te;
  e->t_phi[i] = te;
  schedule(e, i);
  e->t1s++;
}

/* Draw q from the max-ent law ~ q e^{lambda q} on [q0, b]: propose from
 * the truncated exponential e^{lambda q} (inverse CDF from the end p the
 * weight grows toward, as in meanfield_rate.c), accept with q / b. */
static double draw_q(ensemble *e, double lambda, double b) {
  const double a = e->s->q0, c = b - a, kappa = fabs(lambda);
  const double p = lambda <= 0.0 ? a : b, sgn = lambda <= 0.0 ? 1.0 : -1.0;
  for (;;) {
    const double u = gsl_rng_uniform(e->rng);
    const double y = kappa > 0.0 ? -log1p(u * expm1(-kappa * c)) / kappa : u * c;
    const double q = p + sgn * y;
    if (gsl_rng_uniform(e->rng) * b < q) return q;
  }
}

static void init_triangles(ensemble *e, double lambda, double t0) {
  const tdv_meanfield_scene *s = e->s;
  const double sd = s->N_init > 0.0 ? sqrt(-0.5 * log(s->N_init)) : 0.0;
  tdv_idx i;
  for (i = 0; i < e->M; i++) {
    e->psi[i] = M_PI * gsl_rng_uniform(e->rng);
    /* at or below q0 every triangle starts at q_init (docs/meanfield.md §3.12) */
    e->q_r[i] = s->q_init <= s->q0
                    ? s->q_init
                    : draw_q(e, lambda, tdv_meanfield_q_t1(s->threshold, e->psi[i]));
    /* wrapped normal with <e^{2i phi}> = N_init (app:phi_averaging) */
    if (s->N_init > 0.0)
      set_phi(e, i, s->N_angle + sd * gsl_ran_gaussian_ziggurat(e->rng, 1.0));
    else
      set_phi(e, i, M_PI * gsl_rng_uniform(e->rng));
    e->t_r[i] = e->t_phi[i] = t0;
    schedule(e, i);
  }
}

static void measure(const ensemble *e, double t, tdv_meanfield_row *row) {
  double sq = 0.0, sc = 0.0, ss = 0.0;
  tdv_idx i;
  for (i = 0; i < e->M; i++) {
    sq += e->q_r[i] * exp((t - e->t_r[i]) / e->tau_t);
    sc += e->c2[i];
    ss += e->s2[i];
  }
  row->t = t;
  row->q = sq / e->M;
  row->lambda = 0.0;
  tdvi_mf_row_tensors(row, sc / e->M, ss / e->M, e->L[0], e->L[1]);
}

/* Advance every triangle from t1 to t2: events in time order per triangle,
   triangles in index order. */
static void advance(ensemble *e, double t1, double t2) {
  double S[2];
  tdv_idx i;
  tdvi_mf_source_mean(e->s, t1, t2, S);
  e->S_mag = hypot(S[0], S[1]);
  e->S_axis = tdvi_mf_axis(S[0], S[1]);
  e->t1s = 0;
  pool_fill(e);
  for (i = 0; i < e->M; i++) {
    while (e->t_next[i] <= t2) {
      const double te = e->t_next[i];
      turn(e, i, te);
      t1_event(e, i, te);
    }
    turn(e, i, t2);
  }
}

static void ensemble_free(ensemble *e) {
  double **arrays[] = {&e->q_r, &e->t_r, &e->t_next, &e->t_phi, &e->psi, &e->phi, &e->c2, &e->s2};
  size_t k;
  for (k = 0; k < sizeof arrays / sizeof arrays[0]; k++) free(*arrays[k]);
  free(e->pool);
  gsl_rng_free(e->rng);
}

static tdv_status ensemble_alloc(ensemble *e, const tdv_meanfield_scene *s, tdv_err *err) {
  double **arrays[] = {&e->q_r, &e->t_r, &e->t_next, &e->t_phi, &e->psi, &e->phi, &e->c2, &e->s2};
  size_t k;
  e->s = s;
  e->M = s->triangles;
  e->npool = e->M < KITE_POOL ? e->M : KITE_POOL;
  e->tau_t = s->tau / s->c_q;
  for (k = 0; k < sizeof arrays / sizeof arrays[0]; k++) {
    *arrays[k] = tdvi_calloc((size_t)e->M, sizeof(double), "meanfield ensemble", err);
    if (!*arrays[k]) {
      ensemble_free(e);
      return TDV_ENOMEM;
    }
  }
  e->pool = tdvi_calloc((size_t)e->npool, sizeof *e->pool, "meanfield kite pool", err);
  if (!e->pool) {
    ensemble_free(e);
    return TDV_ENOMEM;
  }
  e->rng = tdvi_alloc_fault() ? NULL : gsl_rng_alloc(gsl_rng_mt19937);
  if (!e->rng) {
    ensemble_free(e);
    return TDV_FAIL(err, TDV_ENOMEM, "meanfield: ensemble: out of memory for the gsl_rng");
  }
  gsl_rng_set(e->rng, (unsigned long)s->seed);
  return TDV_OK;
}

tdv_status tdv_meanfield_ensemble(const tdv_meanfield_scene *s, const double *t, tdv_idx n,
                                  tdv_meanfield_row *rows, tdv_err *err) {
  ensemble e = {0};
  tdv_meanfield_maxent me;
  tdv_meanfield_rate *rate;
  tdv_idx k;
  tdv_status st = tdvi_mf_times_check(t, n, "meanfield: ensemble", err);
  if (st != TDV_OK) return st;
  /* the check keeps every threshold above q0: each cycle has positive length */
  st = tdv_meanfield_scene_check(s, err);
  if (st != TDV_OK) return st;
  if (s->triangles < 2)
    return TDV_FAIL(err, TDV_EINVAL, "meanfield: ensemble: %d triangles, need >= 2", s->triangles);
  me.lambda = me.gamma = 0.0; /* a start at or below q0: a delta law, no flux */
  if (s->q_init > s->q0) {
    rate = tdv_meanfield_rate_alloc(s->q0, s->threshold, s->flux, err);
    if (!rate) return err ? err->code : TDV_ENOMEM;
    st = tdv_meanfield_rate_at_q(rate, s->q_init, &me, err);
    tdv_meanfield_rate_free(rate);
    if (st != TDV_OK) return st;
  }
  st = ensemble_alloc(&e, s, err);
  if (st != TDV_OK) return st;
  init_triangles(&e, me.lambda, t[0]);
  measure(&e, t[0], &rows[0]);
  rows[0].gamma = me.gamma * s->c_q / s->tau; /* the initial law's expected flux */
  st = tdvi_mf_row_check(&rows[0], "meanfield: ensemble", err);
  for (k = 1; st == TDV_OK && k < n; k++) {
    advance(&e, t[k - 1], t[k]);
    measure(&e, t[k], &rows[k]);
    rows[k].gamma = (double)e.t1s / ((double)e.M * (t[k] - t[k - 1]));
    st = tdvi_mf_row_check(&rows[k], "meanfield: ensemble", err);
  }
  ensemble_free(&e);
  return st;
}
