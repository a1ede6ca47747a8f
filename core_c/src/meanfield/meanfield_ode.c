/*
 * meanfield_ode.c -- the order-parameter ODEs on gsl_odeiv2, and the
 * nematic source they (and the ensemble) are driven by.
 * PAPER: eq:q_dot, eq:N_dot, eq:U_dot, eq:n_dot_biased, eq:phi_dot_biased,
 * app:phi_averaging, app:strain_rate_feedback.
 *
 * State y = (lambda, Nx, Ny, Lx, Ly): the max-ent multiplier stands for
 * qbar (qbar(lambda) is monotone, so d lambda/dt = qbar_dot / qbar'(lambda)
 * and no root is solved inside the right-hand side), Nbar and the
 * log-strain L as tensors (x, y).  Does not sample, does not write files.
 *
 * Below the legal region (q_init <= q0) the closure has no law; there the
 * T1 rate is 0 (docs/meanfield.md §3.12).  Just above q0 the max-ent flux
 * is exponentially small and the multiplier huge, a stiff start, so every
 * qbar below q_entry = qbar(lambda_entry) is integrated directly: y[0] is
 * qbar, growing at c_q / tau with gamma = 0, until it reaches q_entry, where
 * the state switches to lambda_entry and the closure takes over.
 *
 * The closure functions qbar(lambda), tau~ gamma(lambda), qbar'(lambda) are
 * replaced during the integration by Chebyshev series (gsl_cheb) over the
 * lambda-range the trajectory can visit: lambda(t) moves monotonically
 * from lambda(q_init) to the fixed point, because eq:q_dot is autonomous
 * and one-dimensional.  The series are accepted only when they agree with
 * the direct closure to CHEB_TOL in max-norm at test points between the
 * nodes; outside the range, or when no order up to CHEB_MAX_ORDER passes,
 * the direct closure is evaluated.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_chebyshev.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_odeiv2.h>

#include "internal.h"
#include "meanfield_internal.h"

/* Integrator tolerances (absolute and relative, per component): far below
   the 1e-6 to which eq:total-CE is tested, at a few hundred steps. */
#define ODE_EPS 1e-11
#define ODE_H0 1e-6
#define ODE_MAX_STEPS 1000000

/* Where a start below the legal region enters the closure: lambda_entry =
   -ODE_ENTRY_EFOLDS / (1/2 - q0), 1/2 the lowest threshold (psi = pi, both
   threshold choices).  The T1 term of eq:q_dot there, gamma (qT - q0), is
   at most 4e-18 of the growth term qbar / tau~ (measured for q0 from 0.001
   to 0.4999, both thresholds and both fluxes; 8e-21 at q0 = 0.3), below
   the integrator's tolerance and the resolution of qbar, so leaving it out
   below q_entry changes no digit. */
#define ODE_ENTRY_EFOLDS 50.0

/* Chebyshev surrogate of the closure: orders tried (doubling), acceptance
   in max-norm relative to the largest value on the range, test points, and
   the margin added to the range for integrator stages that overshoot. */
#define CHEB_MIN_ORDER 8
#define CHEB_MAX_ORDER 512
#define CHEB_TOL 1e-12
#define CHEB_CHECKS 9
#define CHEB_MARGIN 0.05

/* ---- the source: [source] plus strain-rate feedback ---- */

static int feedback_on(const tdv_meanfield_scene *s, double t) {
  return s->has_feedback && t >= s->fb_t_on && t < s->fb_t_off;
}

/* Feedback shear rate S(t): rate e^{-(t - t_on)/decay} on [t_on, t_off),
   switched on or off as at t_side. */
static double feedback_rate(const tdv_meanfield_scene *s, double t, double t_side) {
  if (!feedback_on(s, t_side)) return 0.0;
  if (isinf(s->fb_decay)) return s->fb_rate;
  return s->fb_rate * exp(-(t - s->fb_t_on) / s->fb_decay);
}

/* [source] in the convention of eq:n_dot_biased.  eq:tension-dyn-source
 * grows edge i by (e_i^T N_S e_i) T_i dt / tau: a shear of rate N_S / tau,
 * twice the N_S / (2 tau) that eq:phi_dot_biased assumes, hence the factor
 * 2 for convention = tension (docs/meanfield.md §3.6). */
static void source_constant(const tdv_meanfield_scene *s, double out[2]) {
  const double f = s->source_convention == TDV_MF_SOURCE_TENSION ? 2.0 : 1.0;
  out[0] = out[1] = 0.0;
  if (!s->has_source) return;
  out[0] = f * s->source_strength * cos(2.0 * s->source_angle);
  out[1] = f * s->source_strength * sin(2.0 * s->source_angle);
}

/* Strain-rate feedback: shearing the tissue at rate S along fb_angle
 * shears the tension triangulation by alpha R(pi/2) S R(pi/2)^T, i.e. along
 * fb_angle + pi/2, so the source tensor is 2 alpha S N(fb_angle + pi/2) =
 * -2 alpha S N(fb_angle) (app:strain_rate_feedback, N_S = 2 alpha S). */
static void feedback_axis(const tdv_meanfield_scene *s, double out[2]) {
  out[0] = -2.0 * s->fb_alpha * cos(2.0 * s->fb_angle);
  out[1] = -2.0 * s->fb_alpha * sin(2.0 * s->fb_angle);
}

void tdvi_mf_source(const tdv_meanfield_scene *s, double t, double t_side, double out[2]) {
  double fb[2];
  const double S = feedback_rate(s, t, t_side);
  source_constant(s, out);
  if (S == 0.0) return;
  feedback_axis(s, fb);
  out[0] += S * fb[0];
  out[1] += S * fb[1];
}

void tdvi_mf_source_mean(const tdv_meanfield_scene *s, double t1, double t2, double out[2]) {
  double fb[2], a, b, integral = 0.0;
  source_constant(s, out);
  if (!s->has_feedback) return;
  a = fmax(t1, s->fb_t_on);
  b = fmin(t2, s->fb_t_off);
  if (!(b > a)) return;
  if (isinf(s->fb_decay))
    integral = s->fb_rate * (b - a);
  else /* int_a^b rate e^{-(t - t_on)/d} dt */
    integral = s->fb_rate * s->fb_decay * exp(-(a - s->fb_t_on) / s->fb_decay) *
               -expm1(-(b - a) / s->fb_decay);
  feedback_axis(s, fb);
  out[0] += integral / (t2 - t1) * fb[0];
  out[1] += integral / (t2 - t1) * fb[1];
}

int tdvi_mf_source_breaks(const tdv_meanfield_scene *s, double t1, double t2, double out[2]) {
  int n = 0;
  if (!s->has_feedback) return 0;
  if (s->fb_t_on > t1 && s->fb_t_on < t2) out[n++] = s->fb_t_on;
  if (s->fb_t_off > t1 && s->fb_t_off < t2) out[n++] = s->fb_t_off;
  return n;
}

/* ---- the right-hand side ---- */

/* The three closure functions, indexed as in closure_fit.cs[]. */
enum { FN_QBAR = 0, FN_GAMMA = 1, FN_DQBAR = 2, FN_COUNT = 3 };

typedef struct closure_fit {
  gsl_cheb_series *cs[FN_COUNT]; /* NULL: evaluate the closure directly */
  size_t used[FN_COUNT];         /* terms evaluated (the tail below CHEB_TOL dropped) */
  double a, b;                   /* lambda-range of the series */
  /* exact values at the nodes, shared by the three gsl_cheb_init calls */
  double *lam, *val[FN_COUNT];
  size_t nval, cap;
} closure_fit;

typedef struct ode_ctx {
  const tdv_meanfield_scene *s;
  tdv_meanfield_rate *rate;
  closure_fit fit;
  double rate_scale; /* c_q / tau: tau~ gamma -> gamma in 1/tau */
  double drive;      /* mean q_T1 - q0: the anisotropy a T1 removes (eq:q_dot) */
  double decay;      /* tdvi_mf_decay */
  double t_side;     /* inside the current piece between feedback switches */
  int below;         /* qbar < q_entry so far: y[0] is qbar, no T1s */
  double t_entry;    /* when qbar reaches q_entry */
  double lambda_entry; /* the multiplier there */
  tdv_status st;     /* first failure inside the right-hand side */
  tdv_err *err;
} ode_ctx;

/* ---- the closure, direct or through its Chebyshev series ---- */

static tdv_status closure_direct(ode_ctx *c, double lambda, double v[FN_COUNT]) {
  tdv_meanfield_maxent me;
  tdv_status st = tdv_meanfield_rate_at_lambda(c->rate, lambda, &me, c->err);
  if (st != TDV_OK) return st;
  v[FN_QBAR] = me.qbar;
  v[FN_GAMMA] = me.gamma;
  v[FN_DQBAR] = me.dqbar;
  return TDV_OK;
}

static tdv_status closure_eval(ode_ctx *c, double lambda, double v[FN_COUNT]) {
  int j;
  if (!c->fit.cs[0] || lambda < c->fit.a || lambda > c->fit.b) return closure_direct(c, lambda, v);
  for (j = 0; j < FN_COUNT; j++) v[j] = gsl_cheb_eval_n(c->fit.cs[j], c->fit.used[j], lambda);
  return TDV_OK;
}

/* gsl_cheb_init evaluates at the same nodes for each function: the first
   call computes all three values and caches them by lambda. */
typedef struct cheb_arg {
  ode_ctx *c;
  int fn;
} cheb_arg;

static double cheb_fn(double lambda, void *varg) {
  cheb_arg *arg = varg;
  closure_fit *f = &arg->c->fit;
  double v[FN_COUNT];
  size_t k;
  int j;
  for (k = 0; k < f->nval; k++)
    if (f->lam[k] == lambda) return f->val[arg->fn][k];
  if (closure_direct(arg->c, lambda, v) != TDV_OK) return GSL_NAN;
  if (f->nval < f->cap) {
    f->lam[f->nval] = lambda;
    for (j = 0; j < FN_COUNT; j++) f->val[j][f->nval] = v[j];
    f->nval++;
  }
  return v[arg->fn];
}

static void fit_release(closure_fit *f) {
  int j;
  for (j = 0; j < FN_COUNT; j++) {
    gsl_cheb_free(f->cs[j]);
    f->cs[j] = NULL;
    free(f->val[j]);
    f->val[j] = NULL;
  }
  free(f->lam);
  f->lam = NULL;
}

/* Series of one order: *passed = 1 when all three pass the max-norm
 * check, 0 when not (or on a GSL failure: the direct closure is then
 * used).  A failed allocation or a failure of the direct closure itself is
 * returned (c->err holds why). */
static tdv_status fit_try(ode_ctx *c, size_t order, int *passed) {
  closure_fit *f = &c->fit;
  double err[FN_COUNT] = {0}, top[FN_COUNT] = {0};
  cheb_arg args[FN_COUNT];
  gsl_function F;
  size_t k;
  int j;
  *passed = 0;
  f->cap = order + 1 + CHEB_CHECKS;
  f->nval = 0;
  if (!(f->lam = tdvi_calloc(f->cap, sizeof *f->lam, "meanfield: closure fit", c->err)))
    return TDV_ENOMEM;
  for (j = 0; j < FN_COUNT; j++) {
    if (!(f->val[j] = tdvi_calloc(f->cap, sizeof(double), "meanfield: closure fit", c->err)))
      return TDV_ENOMEM;
    if (!(f->cs[j] = tdvi_alloc_fault() ? NULL : gsl_cheb_alloc(order)))
      return TDV_FAIL(c->err, TDV_ENOMEM,
                      "meanfield: out of memory for a Chebyshev series of order %zu", order);
  }
  F.function = cheb_fn;
  for (j = 0; j < FN_COUNT; j++) {
    args[j].c = c;
    args[j].fn = j;
    F.params = &args[j];
    if (gsl_cheb_init(f->cs[j], &F, f->a, f->b) != GSL_SUCCESS || c->st != TDV_OK) return TDV_OK;
  }
  for (k = 0; k < f->nval; k++)
    for (j = 0; j < FN_COUNT; j++) top[j] = fmax(top[j], fabs(f->val[j][k]));
  for (k = 0; k < CHEB_CHECKS; k++) {
    double v[FN_COUNT];
    /* between Chebyshev nodes: irrational fractions of the range */
    const double x = f->a + (f->b - f->a) * fmod((k + 0.5) * M_SQRT2 / CHEB_CHECKS, 1.0);
    tdv_status st = closure_direct(c, x, v);
    if (st != TDV_OK) return st;
    for (j = 0; j < FN_COUNT; j++) {
      err[j] = fmax(err[j], fabs(gsl_cheb_eval(f->cs[j], x) - v[j]));
      top[j] = fmax(top[j], fabs(v[j]));
    }
  }
  for (j = 0; j < FN_COUNT; j++) {
    /* drop the tail whose coefficients sum below a tenth of the budget
       left by the measured error: |T_k| <= 1 on the range */
    double tail = 0.0, budget = CHEB_TOL * top[j] - err[j];
    if (!(budget > 0.0)) return TDV_OK;
    for (k = order; k > 0 && tail + fabs(f->cs[j]->c[k]) <= 0.1 * budget; k--)
      tail += fabs(f->cs[j]->c[k]);
    f->used[j] = k;
  }
  *passed = 1;
  return TDV_OK;
}

/* Fit the series over [min, max] of lambda0 and the fixed point, widened
   by CHEB_MARGIN; leave them NULL when no order passes. */
static tdv_status fit_build(ode_ctx *c, double lambda0) {
  tdv_meanfield_steady ss;
  closure_fit *f = &c->fit;
  size_t order;
  double lo, hi, pad;
  tdv_status st = tdv_meanfield_rate_steady(c->rate, &ss, c->err);
  if (st != TDV_OK) return st;
  lo = fmin(lambda0, ss.fixed.lambda);
  hi = fmax(lambda0, ss.fixed.lambda);
  pad = CHEB_MARGIN * (hi - lo) + 1e-3 * (1.0 + fabs(ss.fixed.lambda));
  f->a = fmax(lo - pad, -TDVI_MF_LAMBDA_MAX);
  f->b = fmin(hi + pad, TDVI_MF_LAMBDA_MAX);
  for (order = CHEB_MIN_ORDER; order <= CHEB_MAX_ORDER; order *= 2) {
    int passed;
    st = fit_try(c, order, &passed);
    if (st != TDV_OK) {
      fit_release(f);
      return st;
    }
    free(f->lam);
    f->lam = NULL;
    if (passed) return TDV_OK;
    fit_release(f);
  }
  return TDV_OK;
}

/* d Nbar / dt from the source, eq:n_dot_biased.  With tau phi_dot =
 * Im(S e^{-2i phi}) / (2q) (eq:phi_dot_biased for the tensor S = N_S
 * e^{2i phi_S}) and q -> qbar (app:phi_averaging):
 *   tau dNc/dt = (S - conj(S) <e^{4i phi}>) / (2 qbar),
 * and the wrapped normal gives <e^{4i phi}> = |N|^2 Nc^2 (full); the paper
 * replaces it by |N|^4 S / conj(S), exact when Nbar is aligned with S. */
static void source_term(const ode_ctx *c, double t, double qbar, const double *y, double out[2]) {
  double S[2], k;
  tdvi_mf_source(c->s, t, c->t_side, S);
  out[0] = out[1] = 0.0;
  if (S[0] == 0.0 && S[1] == 0.0) return;
  k = 1.0 / (2.0 * qbar * c->s->tau);
  if (c->s->source_closure == TDV_MF_CLOSURE_ALIGNED) {
    const double n2 = y[1] * y[1] + y[2] * y[2];
    out[0] = k * (1.0 - n2 * n2) * S[0];
    out[1] = k * (1.0 - n2 * n2) * S[1];
  } else {
    const double n2 = y[1] * y[1] + y[2] * y[2];
    const double a = n2 * (y[1] * y[1] - y[2] * y[2]), b = n2 * 2.0 * y[1] * y[2];
    out[0] = k * (S[0] - (S[0] * a + S[1] * b));
    out[1] = k * (S[1] - (S[0] * b - S[1] * a));
  }
}

static int ode_rhs(double t, const double y[], double dydt[], void *vctx) {
  ode_ctx *c = vctx;
  double v[FN_COUNT], gamma, qdot, N, h, src[2];
  tdv_status st;
  if (c->below) { /* eq:q_dot with gamma = 0; Nbar moved by the source alone */
    dydt[0] = y[0] * c->rate_scale;
    source_term(c, t, y[0], y, src);
    dydt[1] = src[0];
    dydt[2] = src[1];
    dydt[3] = dydt[4] = 0.0;
    return GSL_SUCCESS;
  }
  st = closure_eval(c, y[0], v);
  if (st != TDV_OK) {
    if (c->st == TDV_OK) c->st = st;
    return GSL_EBADFUNC;
  }
  gamma = v[FN_GAMMA] * c->rate_scale;
  qdot = v[FN_QBAR] * c->rate_scale - gamma * c->drive; /* eq:q_dot */
  dydt[0] = qdot / v[FN_DQBAR];
  source_term(c, t, v[FN_QBAR], y, src);
  dydt[1] = -c->decay * gamma * y[1] + src[0]; /* eq:N_dot, eq:n_dot_biased */
  dydt[2] = -c->decay * gamma * y[2] + src[1];
  /* Trial stages of the integrator may overshoot |N| = 1 (the closure's
     edge, a fixed point of the source term) by round-off; h is continuous
     there, so it is taken at min(|N|, 1). */
  N = fmin(hypot(y[1], y[2]), 1.0);
  h = tdv_meanfield_kite_h(c->s->kite_factor, N);
  dydt[3] = gamma * 0.5 * TDVI_MF_LN3 * h * y[1]; /* eq:U_dot */
  dydt[4] = gamma * 0.5 * TDVI_MF_LN3 * h * y[2];
  return GSL_SUCCESS;
}

/* ---- integration ---- */

static tdv_status fill_row(ode_ctx *c, double t, const double *y, tdv_meanfield_row *row) {
  double v[FN_COUNT], lambda = y[0];
  tdv_status st = TDV_OK;
  if (!c->below) {
    st = closure_eval(c, y[0], v);
  } else if (y[0] > c->s->q0) { /* the law of this mean, its flux below 1e-19 */
    tdv_meanfield_maxent me;
    st = tdv_meanfield_rate_at_q(c->rate, y[0], &me, c->err);
    v[FN_QBAR] = y[0];
    v[FN_GAMMA] = me.gamma;
    lambda = me.lambda;
  } else { /* no max-ent law: the multiplier's limit -inf, capped */
    v[FN_QBAR] = y[0];
    v[FN_GAMMA] = 0.0;
    lambda = -TDVI_MF_LAMBDA_MAX;
  }
  if (st != TDV_OK) return st;
  row->t = t;
  row->q = v[FN_QBAR];
  row->gamma = v[FN_GAMMA] * c->rate_scale;
  row->lambda = lambda;
  tdvi_mf_row_tensors(row, y[1], y[2], y[3], y[4]);
  return tdvi_mf_row_check(row, "meanfield: ode", c->err);
}

static tdv_status advance(ode_ctx *c, gsl_odeiv2_driver *d, double *t, double t_to, double *y) {
  int gs = gsl_odeiv2_driver_apply(d, t, t_to, y);
  if (gs == GSL_SUCCESS && tdvi_fault(TDV_EGSL)) gs = GSL_EFAILED; /* tdv_test_fail */
  if (gs == GSL_SUCCESS) return TDV_OK;
  if (c->st != TDV_OK) return c->st;
  if (gs == GSL_EMAXITER)
    return TDV_FAIL(c->err, TDV_ENOCONV, "meanfield: ode: more than %d steps before t = %g",
                    ODE_MAX_STEPS, t_to);
  return TDV_FAIL(c->err, TDV_EGSL, "meanfield: ode: gsl_odeiv2_driver_apply at t = %g: %s", *t,
                  gsl_strerror(gs));
}

static tdv_status reset_driver(ode_ctx *c, gsl_odeiv2_driver *d) {
  if (gsl_odeiv2_driver_reset(d) != GSL_SUCCESS)
    return TDV_FAIL(c->err, TDV_EGSL, "meanfield: ode: driver reset");
  return TDV_OK;
}

/* The ends of the pieces of (tc, tk]: the feedback's switching times, the
 * entry into the closure of a start below it, then tk; ascending. */
static int piece_ends(const ode_ctx *c, double tc, double tk, double ends[4]) {
  int n = tdvi_mf_source_breaks(c->s, tc, tk, ends), i;
  if (c->below && c->t_entry > tc && c->t_entry < tk) {
    for (i = n; i > 0 && ends[i - 1] > c->t_entry; i--) ends[i] = ends[i - 1];
    ends[i] = c->t_entry;
    n++;
  }
  ends[n++] = tk;
  return n;
}

/* Integrate output interval by interval, each cut into pieces at the
 * feedback's switching times and at the entry into the closure.  Within a
 * piece the switch state is that of its midpoint, also for the integrator
 * stages that land on its ends, so no step straddles a jump; where the
 * state changes, the driver restarts its step control.  At the entry the
 * state qbar = q_entry becomes its multiplier. */
static tdv_status integrate(ode_ctx *c, gsl_odeiv2_driver *d, const double *t, tdv_idx n, double *y,
                            tdv_meanfield_row *rows) {
  double tc = t[0];
  int on = feedback_on(c->s, t[0]);
  tdv_idx k;
  tdv_status st = fill_row(c, tc, y, &rows[0]);
  for (k = 1; st == TDV_OK && k < n; k++) {
    double ends[4];
    int ne = piece_ends(c, tc, t[k], ends), j;
    for (j = 0; st == TDV_OK && j < ne; j++) {
      c->t_side = 0.5 * (tc + ends[j]);
      if (feedback_on(c->s, c->t_side) != on) {
        on = !on;
        st = reset_driver(c, d);
      }
      if (st == TDV_OK) st = advance(c, d, &tc, ends[j], y);
      if (st == TDV_OK && c->below && tc >= c->t_entry) {
        /* lambda moves at ~lambda^2 qbar c_q / tau there: restart from the
           initial step, not the long steps of the smooth growth before */
        c->below = 0;
        y[0] = c->lambda_entry;
        if (gsl_odeiv2_driver_reset_hstart(d, ODE_H0) != GSL_SUCCESS)
          st = TDV_FAIL(c->err, TDV_EGSL, "meanfield: ode: driver reset");
      }
    }
    if (st == TDV_OK) st = fill_row(c, t[k], y, &rows[k]);
  }
  return st;
}

tdv_status tdv_meanfield_ode(const tdv_meanfield_scene *s, const double *t, tdv_idx n,
                             tdv_meanfield_row *rows, tdv_err *err) {
  ode_ctx c;
  tdv_meanfield_maxent me;
  gsl_odeiv2_system sys;
  gsl_odeiv2_driver *d;
  double y[5];
  tdv_status st = tdvi_mf_times_check(t, n, "meanfield: ode", err);
  if (st != TDV_OK) return st;
  st = tdv_meanfield_scene_check(s, err);
  if (st != TDV_OK) return st;
  memset(&c, 0, sizeof c);
  c.s = s;
  c.rate = tdv_meanfield_rate_alloc(s->q0, s->threshold, s->flux, err);
  if (!c.rate) return err ? err->code : TDV_ENOMEM;
  c.rate_scale = s->c_q / s->tau;
  c.drive = tdv_meanfield_rate_qbar_t1(c.rate) - s->q0;
  c.decay = tdvi_mf_decay(s);
  c.st = TDV_OK;
  c.err = err;
  st = tdv_meanfield_rate_at_lambda(c.rate, -ODE_ENTRY_EFOLDS / (0.5 - s->q0), &me, err);
  c.below = st == TDV_OK && s->q_init < me.qbar;
  if (c.below) { /* qbar = q_init e^{(t - t0) c_q / tau} reaches q_entry at t_entry */
    c.t_entry = t[0] + log(me.qbar / s->q_init) / c.rate_scale;
  } else if (st == TDV_OK) {
    st = tdv_meanfield_rate_at_q(c.rate, s->q_init, &me, err);
  }
  if (st != TDV_OK) {
    tdv_meanfield_rate_free(c.rate);
    return st;
  }
  st = fit_build(&c, me.lambda);
  if (st != TDV_OK) {
    tdv_meanfield_rate_free(c.rate);
    return st;
  }
  c.lambda_entry = me.lambda;
  y[0] = c.below ? s->q_init : me.lambda;
  y[1] = s->N_init * cos(2.0 * s->N_angle);
  y[2] = s->N_init * sin(2.0 * s->N_angle);
  y[3] = y[4] = 0.0;
  sys.function = ode_rhs;
  sys.jacobian = NULL;
  sys.dimension = 5;
  sys.params = &c;
  d = tdvi_alloc_fault()
          ? NULL
          : gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, ODE_H0, ODE_EPS, ODE_EPS);
  if (!d) {
    fit_release(&c.fit);
    tdv_meanfield_rate_free(c.rate);
    return TDV_FAIL(err, TDV_ENOMEM, "meanfield: out of memory for the ode driver");
  }
  gsl_odeiv2_driver_set_nmax(d, ODE_MAX_STEPS);
  st = integrate(&c, d, t, n, y, rows);
  gsl_odeiv2_driver_free(d);
  fit_release(&c.fit);
  tdv_meanfield_rate_free(c.rate);
  return st;
}

tdv_status tdv_meanfield_weak_source(const tdv_meanfield_scene *s, double *N_star, tdv_err *err) {
  tdv_meanfield_steady ss;
  double S[2];
  tdv_status st;
  tdv_meanfield_rate *rate = tdv_meanfield_rate_alloc(s->q0, s->threshold, s->flux, err);
  if (!rate) return err ? err->code : TDV_ENOMEM;
  st = tdv_meanfield_rate_steady(rate, &ss, err);
  tdv_meanfield_rate_free(rate);
  if (st != TDV_OK) return st;
  source_constant(s, S);
  /* 0 = -k gamma N + N_S (1 - N^4) / (2 qbar tau): N = N_S / (2 k qbar tau gamma) + O(N_S^5) */
  *N_star = hypot(S[0], S[1]) /
            (2.0 * tdvi_mf_decay(s) * ss.fixed.qbar * s->tau * ss.fixed.gamma * s->c_q / s->tau);
  if (!isfinite(*N_star)) return TDV_FAIL(err, TDV_ERANGE, "meanfield: weak-source N* not finite");
  return TDV_OK;
}
