/*
 * meanfield_rate.c -- the T1 thresholds and the maximum-entropy T1 rate.
 * PAPER: sec:T1-rate, app:max_ent, eq:max_ent_P, eq:gamma_flux_integral,
 * app:steady_state.
 *
 * Owns the psi-quadrature of one closure (Gauss-Legendre nodes with the
 * threshold at each node).  The q-integrals at each node are closed forms;
 * nothing here integrates in time or draws random numbers.
 *
 * Measure.  P is a density for q dq dpsi (q, psi are polar coordinates of
 * the LTC plane); its psi-marginal is 1/pi, so at fixed psi the density of
 * q is  q e^{lambda q} / int_{q0}^{b} q' e^{lambda q'} dq',  b = q_T1(psi).
 * Flux.  With qdot = q / tau~ and psidot = 0 (eq:q-dyn), the number of
 * triangles crossing q = b(psi) per unit time in dpsi is (q P)(b) qdot dpsi:
 *   tau~ gamma = int_0^pi b(psi)^2 P(b(psi), psi) dpsi
 * (docs/meanfield.md §3.1 derives that the arc length and the unit normal cancel
 * the paper's 1/sqrt(1 + b'^2); TDV_MF_FLUX_PAPER keeps that factor).
 */
#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_sf_exp.h>

#include "internal.h"
#include "meanfield_internal.h"
#include "tdv/tdv_ltc_threshold.h"

/* Gauss-Legendre nodes in psi.  Every integrand is analytic on [0, pi]
   (nearest singularity of the exact threshold at psi = -pi/2); qbar and
   dqbar/dlambda vary on the scale of the threshold for every lambda, and
   the flux does so down to lambda ~ -400, where tau~ gamma ~ 1e-30 and the
   flux becomes a boundary layer at psi = pi.  32 nodes agree with 256 to
   1e-12 (q, flux) for lambda >= -400 (docs/meanfield.md §5). */
#define RATE_NODES 32

/* Below this x = |lambda| (q_T1 - q0) the moments come from the positive
   exprel series and a downward recurrence; above it the upward recurrence
   from expm1 loses less than a factor n/x per step. */
#define MOMENT_SERIES_MAX 4.0

/* Root finding on lambda: relative and absolute width of the final
   bracket.  A width of 1e-14 |lambda| moves qbar by ~1e-14 / |lambda|. */
#define LAMBDA_EPSREL 1e-14
#define LAMBDA_EPSABS 1e-13
#define ROOT_MAX_ITER 200

struct tdv_meanfield_rate {
  double q0;
  int threshold, flux;
  double psi[RATE_NODES], w[RATE_NODES]; /* nodes and weights on [0, pi] */
  double b[RATE_NODES];                  /* q_T1 at the nodes */
  double normal[RATE_NODES];             /* 1, or the paper's 1/sqrt(1 + b'^2) */
  double qbar_t1;                        /* (1/pi) sum w b */
};

double tdv_meanfield_q_t1(int threshold, double psi) {
  return threshold == TDV_MF_THRESHOLD_EXACT ? tdv_ltc_q_t1_exact(psi) : tdv_ltc_q_t1_fit(psi);
}

/* d q_T1 / d psi, only for the paper's normal factor.
 *   fit:   q = (1 + (1 - psi/pi)^3) / 2       -> -(3 / (2 pi)) (1 - psi/pi)^2
 *   exact: q = sec(u) / 2, u = (pi - psi) / 3 -> -(1/6) sec(u) tan(u)      */
static double q_t1_slope(int threshold, double psi) {
  if (threshold == TDV_MF_THRESHOLD_EXACT) {
    const double u = (M_PI - psi) / 3.0;
    return -tan(u) / (6.0 * cos(u));
  }
  const double v = 1.0 - psi / M_PI;
  return -1.5 / M_PI * v * v;
}

tdv_meanfield_rate *tdv_meanfield_rate_alloc(double q0, int threshold, int flux, tdv_err *err) {
  tdv_meanfield_rate *r;
  gsl_integration_glfixed_table *tab;
  double sum = 0.0;
  int i;
  if (!(q0 > 0.0 && q0 < 0.5)) {
    TDV_FAIL(err, TDV_EINVAL, "meanfield: q0 = %g outside (0, 1/2)", q0);
    return NULL;
  }
  if ((threshold != TDV_MF_THRESHOLD_FIT && threshold != TDV_MF_THRESHOLD_EXACT) ||
      (flux != TDV_MF_FLUX_CONSERVING && flux != TDV_MF_FLUX_PAPER)) {
    TDV_FAIL(err, TDV_EINVAL, "meanfield: threshold %d or flux %d unknown", threshold, flux);
    return NULL;
  }
  r = tdvi_calloc(1, sizeof *r, "meanfield rate", err);
  if (!r) return NULL;
  tab = tdvi_alloc_fault() ? NULL : gsl_integration_glfixed_table_alloc(RATE_NODES);
  if (!tab) {
    free(r);
    TDV_FAIL(err, TDV_ENOMEM, "meanfield: out of memory for a Gauss-Legendre table of %d nodes",
             RATE_NODES);
    return NULL;
  }
  r->q0 = q0;
  r->threshold = threshold;
  r->flux = flux;
  for (i = 0; i < RATE_NODES; i++) {
    gsl_integration_glfixed_point(0.0, M_PI, (size_t)i, &r->psi[i], &r->w[i], tab);
    r->b[i] = tdv_meanfield_q_t1(threshold, r->psi[i]);
    r->normal[i] = 1.0;
    if (flux == TDV_MF_FLUX_PAPER) {
      const double d = q_t1_slope(threshold, r->psi[i]);
      r->normal[i] = 1.0 / sqrt(1.0 + d * d);
    }
    sum += r->w[i] * r->b[i];
  }
  gsl_integration_glfixed_table_free(tab);
  r->qbar_t1 = sum / M_PI;
  return r;
}

void tdv_meanfield_rate_free(tdv_meanfield_rate *r) { free(r); }

double tdv_meanfield_rate_qbar_t1(const tdv_meanfield_rate *r) { return r->qbar_t1; }

/* J_n(x) = int_0^1 t^n e^{-x t} dt for n = 0..3, x >= 0, without
 * cancellation.  Small x: J_3 = e^{-x} exprel_4(x) / 4 (a series of
 * positive terms), then J_{n-1} = (x J_n + e^{-x}) / n.  Large x:
 * J_0 = -expm1(-x) / x, then J_n = (n J_{n-1} - e^{-x}) / x. */
static tdv_status moments_unit(double x, double J[4], tdv_err *err) {
  const double ex = exp(-x);
  int n;
  if (x <= MOMENT_SERIES_MAX) {
    gsl_sf_result res;
    int gs = gsl_sf_exprel_n_e(4, x, &res);
    if (gs != GSL_SUCCESS)
      return TDV_FAIL(err, TDV_EGSL, "meanfield: exprel_4(%g): %s", x, gsl_strerror(gs));
    J[3] = ex * res.val / 4.0;
    for (n = 3; n > 0; n--) J[n - 1] = (x * J[n] + ex) / n;
  } else {
    J[0] = -expm1(-x) / x;
    for (n = 1; n < 4; n++) J[n] = (n * J[n - 1] - ex) / x;
  }
  return TDV_OK;
}

/* The conditional law of q at one psi, density ~ q e^{lambda q} on [a, b].
 * Write q = p + sgn y, y in [0, c], c = b - a, with the end p toward which
 * the weight grows (p = a, sgn = +1 for lambda <= 0; p = b, sgn = -1
 * otherwise), so that e^{lambda q} = e^{lambda p} e^{-kappa y}, kappa =
 * |lambda| >= 0, and no exponential overflows:
 *
 *      lambda <= 0:  a=p |-- y -->        b        weight (a + y) e^{-kappa y}
 *      lambda  > 0:  a        <-- y --| p=b        weight (b - y) e^{-kappa y}
 *
 * With I_n = int_0^c y^n e^{-kappa y} dy = c^{n+1} J_n(kappa c):
 *   W_k = p I_k + sgn I_{k+1}   (the weight's y-moments),
 *   <y> = W_1 / W_0,  <y^2> = W_2 / W_0,  mean = p + sgn <y>,
 *   var = <y^2> - <y>^2,  density at q = b: e^{lambda (b - p)} / (pi W_0). */
typedef struct node_law {
  double mean, var, density_b;
} node_law;

static tdv_status node_eval(double lambda, double a, double b, node_law *out, tdv_err *err) {
  const double c = b - a, kappa = fabs(lambda);
  const double p = lambda <= 0.0 ? a : b, sgn = lambda <= 0.0 ? 1.0 : -1.0;
  double J[4], I[4], W0, W1, W2, y1, cn = c;
  int n;
  tdv_status st = moments_unit(kappa * c, J, err);
  if (st != TDV_OK) return st;
  for (n = 0; n < 4; n++, cn *= c) I[n] = cn * J[n];
  W0 = p * I[0] + sgn * I[1];
  W1 = p * I[1] + sgn * I[2];
  W2 = p * I[2] + sgn * I[3];
  y1 = W1 / W0;
  out->mean = p + sgn * y1;
  out->var = W2 / W0 - y1 * y1;
  out->density_b = (lambda <= 0.0 ? exp(-kappa * c) : 1.0) / (M_PI * W0);
  return TDV_OK;
}

tdv_status tdv_meanfield_rate_at_lambda(const tdv_meanfield_rate *r, double lambda,
                                        tdv_meanfield_maxent *out, tdv_err *err) {
  double sq = 0.0, sv = 0.0, sg = 0.0;
  int i;
  if (!(fabs(lambda) <= TDVI_MF_LAMBDA_MAX))
    return TDV_FAIL(err, TDV_EINVAL, "meanfield: lambda = %g outside [-%g, %g]", lambda,
                    TDVI_MF_LAMBDA_MAX, TDVI_MF_LAMBDA_MAX);
  for (i = 0; i < RATE_NODES; i++) {
    node_law law;
    tdv_status st = node_eval(lambda, r->q0, r->b[i], &law, err);
    if (st != TDV_OK) return st;
    sq += r->w[i] * law.mean;
    sv += r->w[i] * law.var;
    sg += r->w[i] * r->b[i] * r->b[i] * law.density_b * r->normal[i];
  }
  out->lambda = lambda;
  out->qbar = sq / M_PI;
  out->dqbar = sv / M_PI;
  out->gamma = sg;
  if (!(isfinite(out->qbar) && isfinite(out->dqbar) && isfinite(out->gamma)))
    return TDV_FAIL(err, TDV_ERANGE, "meanfield: closure not finite at lambda = %g", lambda);
  return TDV_OK;
}

/* ---- one-dimensional roots in lambda (GSL Brent) ---- */

typedef struct root_ctx {
  const tdv_meanfield_rate *r;
  double target; /* qbar sought (mode 0) */
  int mode;      /* 0: qbar(lambda) - target; 1: fixed point of eq:q_dot */
  tdv_status st; /* first failure inside the function */
  tdv_err *err;
} root_ctx;

/* Mode 1: tau~ qdot = qbar - tau~ gamma (mean q_T1 - q0), eq:q_dot times tau~. */
static double root_fn(double lambda, void *vctx) {
  root_ctx *ctx = vctx;
  tdv_meanfield_maxent me;
  tdv_status st = tdv_meanfield_rate_at_lambda(ctx->r, lambda, &me, ctx->err);
  if (st != TDV_OK) {
    if (ctx->st == TDV_OK) ctx->st = st;
    return GSL_NAN;
  }
  if (ctx->mode == 0) return me.qbar - ctx->target;
  return me.qbar - me.gamma * (ctx->r->qbar_t1 - ctx->r->q0);
}

/* Both functions decrease from +(something) at lambda -> -inf to below zero
 * at +inf (mode 0 after a sign flip): widen [lo, hi] by factors 4 until it
 * brackets, then Brent. */
static tdv_status root_lambda(root_ctx *ctx, double *root) {
  const double sgn = ctx->mode == 0 ? -1.0 : 1.0; /* makes both decreasing */
  double lo = -1.0, hi = 1.0, flo, fhi, x = 0.0;
  gsl_function F;
  gsl_root_fsolver *s;
  int it, gs = GSL_CONTINUE;
  ctx->st = TDV_OK;
  flo = sgn * root_fn(lo, ctx);
  while (ctx->st == TDV_OK && flo < 0.0 && lo > -TDVI_MF_LAMBDA_MAX) {
    lo = fmax(4.0 * lo, -TDVI_MF_LAMBDA_MAX);
    flo = sgn * root_fn(lo, ctx);
  }
  fhi = sgn * root_fn(hi, ctx);
  while (ctx->st == TDV_OK && fhi > 0.0 && hi < TDVI_MF_LAMBDA_MAX) {
    hi = fmin(4.0 * hi, TDVI_MF_LAMBDA_MAX);
    fhi = sgn * root_fn(hi, ctx);
  }
  if (ctx->st != TDV_OK) return ctx->st;
  if (!(flo >= 0.0 && fhi <= 0.0))
    return TDV_FAIL(ctx->err, TDV_ERANGE,
                    "meanfield: no max-ent multiplier within |lambda| <= %g%s", TDVI_MF_LAMBDA_MAX,
                    ctx->mode == 0 ? " (qbar too close to an end of the legal region)" : "");
  if (flo == 0.0 || fhi == 0.0) {
    *root = flo == 0.0 ? lo : hi;
    return TDV_OK;
  }
  s = tdvi_alloc_fault() ? NULL : gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!s) return TDV_FAIL(ctx->err, TDV_ENOMEM, "meanfield: out of memory for the Brent solver");
  F.function = root_fn;
  F.params = ctx;
  gs = gsl_root_fsolver_set(s, &F, lo, hi);
  for (it = 0; gs == GSL_SUCCESS && it < ROOT_MAX_ITER; it++) {
    gs = gsl_root_fsolver_iterate(s);
    if (gs != GSL_SUCCESS) break;
    x = gsl_root_fsolver_root(s);
    gs = gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s),
                                LAMBDA_EPSABS, LAMBDA_EPSREL);
    if (gs == GSL_SUCCESS) break;
    gs = GSL_SUCCESS;
  }
  gsl_root_fsolver_free(s);
  if (ctx->st != TDV_OK) return ctx->st;
  if (gs != GSL_SUCCESS)
    return TDV_FAIL(ctx->err, TDV_EGSL, "meanfield: Brent on lambda: %s", gsl_strerror(gs));
  if (it == ROOT_MAX_ITER)
    return TDV_FAIL(ctx->err, TDV_ENOCONV, "meanfield: Brent on lambda: %d iterations",
                    ROOT_MAX_ITER);
  *root = x;
  return TDV_OK;
}

tdv_status tdv_meanfield_rate_at_q(const tdv_meanfield_rate *r, double qbar,
                                   tdv_meanfield_maxent *out, tdv_err *err) {
  root_ctx ctx = {r, qbar, 0, TDV_OK, err};
  double lambda;
  tdv_status st;
  if (!(qbar > r->q0 && qbar < r->qbar_t1))
    return TDV_FAIL(err, TDV_ERANGE,
                    "meanfield: qbar = %.17g outside the legal region (q0, mean q_T1) = "
                    "(%g, %.6g)",
                    qbar, r->q0, r->qbar_t1);
  st = root_lambda(&ctx, &lambda);
  if (st != TDV_OK) return st;
  return tdv_meanfield_rate_at_lambda(r, lambda, out, err);
}

tdv_status tdv_meanfield_rate_steady(const tdv_meanfield_rate *r, tdv_meanfield_steady *out,
                                     tdv_err *err) {
  root_ctx ctx = {r, 0.0, 1, TDV_OK, err};
  double lambda, mean_log = 0.0;
  int i;
  tdv_status st = root_lambda(&ctx, &lambda);
  if (st != TDV_OK) return st;
  st = tdv_meanfield_rate_at_lambda(r, lambda, &out->fixed, err);
  if (st != TDV_OK) return st;
  /* Renewal: a triangle reset at q0 with phase psi lives tau~ log(b/q0) and
     spends q-time int q dt = tau~ (b - q0); the stationary mean is the ratio
     of the psi-averages (docs/meanfield.md §3.4). */
  for (i = 0; i < RATE_NODES; i++) mean_log += r->w[i] * log(r->b[i] / r->q0);
  mean_log /= M_PI;
  out->q_paper = (r->qbar_t1 - r->q0) / log(r->qbar_t1 / r->q0);
  out->q_renewal = (r->qbar_t1 - r->q0) / mean_log;
  out->gamma_renewal = 1.0 / mean_log;
  return TDV_OK;
}
