/*
 * meanfield_kite.c -- the kite-averaging factor h(N) and the total strain
 * it implies.  PAPER: eq:kite_averaging, eq:U_T1_kite, eq:total-CE,
 * app:phi_averaging.
 *
 * Exact h.  The two triangles of a kite have orientations phi, phi' drawn
 * independently from the wrapped normal with <e^{2i phi}> = N, i.e. alpha =
 * 2 phi ~ Normal(0, s^2), s^2 = -2 ln N (app:phi_averaging: sigma^2 =
 * -(1/2) ln N for phi).  The kite axis is half the argument of
 * e^{i alpha} + e^{i beta} = 2 cos(d/2) e^{i S/2}, S = alpha + beta,
 * d = alpha - beta, so the unit nematic of the kite is
 * sign(cos(d/2)) e^{i S/2}.  S and d are independent Normal(0, 2 s^2), hence
 *   <N[kite]> = <sign cos X> <e^{i S/2}> = E(v) sqrt(N),  X = d/2 ~ N(0, v),
 *   v = s^2 / 2 = -ln N,  and  h = E(v) / sqrt(N).
 * E(v) has two rapidly converging forms (docs/meanfield.md §3.3):
 *   Fourier (sign cos x = (4/pi) sum (-1)^k cos((2k+1)x) / (2k+1)):
 *     h = (4/pi) sum_k (-1)^k N^{2k(k+1)} / (2k+1);
 *   intervals (cos X < 0 on (pi/2, 3pi/2) + 2 pi j):
 *     E = 1 - 2 sum_m (-1)^m erfc((2m+1) c),  c = pi / (2 sqrt(2 v)).
 */
#include <math.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_sf_erf.h>

#include "internal.h"
#include "meanfield_internal.h"

/* The Fourier form is used for N up to this value (its terms fall as
   N^{2k(k+1)}: 5 terms at 1/2); above, the erfc form (c >= 1.33: 3 terms). */
#define KITE_FOURIER_MAX 0.5

/* Series terms below this size relative to the leading term are dropped:
   past double resolution. */
#define KITE_SERIES_TOL 1e-18

/* Quadrature of H = N^{-1} int_0^N h: h is smooth on [0, 1]. */
#define KITE_H_EPSREL 1e-13
#define KITE_H_LIMIT 64

static double h_exact(double N) {
  double sum = 0.0;
  int k;
  if (N <= KITE_FOURIER_MAX) {
    /* N^{2k(k+1)}: each power is the previous one times N^{4(k+1)} */
    const double N4 = N * N * N * N;
    double pw = 1.0, step = N4;
    for (k = 0; k < 64; k++, pw *= step, step *= N4) {
      const double term = pw / (2 * k + 1);
      sum += (k % 2 ? -term : term);
      if (term < KITE_SERIES_TOL) break;
    }
    return 4.0 / M_PI * sum;
  }
  if (N >= 1.0) return 1.0; /* v = 0: both kite triangles share the axis */
  {
    const double c = M_PI / (2.0 * sqrt(-2.0 * log(N)));
    for (k = 0; k < 64; k++) {
      const double term = gsl_sf_erfc((2 * k + 1) * c);
      sum += (k % 2 ? -term : term);
      if (term < KITE_SERIES_TOL) break;
    }
    return (1.0 - 2.0 * sum) / sqrt(N);
  }
}

double tdv_meanfield_kite_h(int kite, double N) {
  if (kite == TDV_MF_KITE_EXACT) return h_exact(N);
  return 1.5 - 0.5 * N; /* the paper's fit, eq:kite_averaging */
}

static double h_exact_fn(double N, void *unused) {
  (void)unused;
  return h_exact(N);
}

tdv_status tdv_meanfield_kite_H(int kite, double N, double *H, tdv_err *err) {
  gsl_integration_workspace *w;
  gsl_function F;
  double val, abserr;
  int gs;
  if (!(N >= 0.0 && N <= 1.0))
    return TDV_FAIL(err, TDV_EINVAL, "meanfield: H(N) needs N in [0, 1], got %g", N);
  if (kite != TDV_MF_KITE_EXACT) {
    *H = 1.5 - 0.25 * N; /* N^{-1} int_0^N (3/2 - n/2) dn */
    return TDV_OK;
  }
  if (N == 0.0) {
    *H = h_exact(0.0);
    return TDV_OK;
  }
  w = tdvi_alloc_fault() ? NULL : gsl_integration_workspace_alloc(KITE_H_LIMIT);
  if (!w) return TDV_FAIL(err, TDV_ENOMEM, "meanfield: out of memory for a quadrature workspace");
  F.function = h_exact_fn;
  F.params = NULL;
  gs = gsl_integration_qag(&F, 0.0, N, 0.0, KITE_H_EPSREL, KITE_H_LIMIT, GSL_INTEG_GAUSS21, w, &val,
                           &abserr);
  gsl_integration_workspace_free(w);
  if (gs != GSL_SUCCESS)
    return TDV_FAIL(err, TDV_EGSL, "meanfield: H(%g) quadrature: %s", N, gsl_strerror(gs));
  if (!isfinite(val)) return TDV_FAIL(err, TDV_ERANGE, "meanfield: H(%g) not finite", N);
  *H = val / N;
  return TDV_OK;
}

double tdvi_mf_decay(const tdv_meanfield_scene *s) {
  const double two_s2 = 2.0 * s->sigma_phi * s->sigma_phi;
  return s->n_decay == TDV_MF_DECAY_JUMP ? -expm1(-two_s2) : two_s2;
}

/* With dNbar = -k gamma Nbar dt and dL = gamma (ln 3 / 2) h Nbar dt, the
 * axis is fixed and dL = -(ln 3 / (2 k)) h dN: L(inf) = (ln 3 / (2 k))
 * N0 H(N0), and the aspect ratio is exp(2 L) = exp(ln 3 N0 H / k).  For
 * k = 2 sigma^2 this is eq:total-CE. */
tdv_status tdv_meanfield_total_aspect(const tdv_meanfield_scene *s, double N0, double *aspect,
                                      tdv_err *err) {
  double H;
  tdv_status st;
  if (!(N0 >= 0.0 && N0 < 1.0))
    return TDV_FAIL(err, TDV_EINVAL, "meanfield: total strain needs N0 in [0, 1), got %g", N0);
  st = tdv_meanfield_kite_H(s->kite_factor, N0, &H, err);
  if (st != TDV_OK) return st;
  *aspect = exp(TDVI_MF_LN3 * N0 * H / tdvi_mf_decay(s));
  if (!isfinite(*aspect)) /* kicks so small that the flow never stops */
    return TDV_FAIL(err, TDV_ERANGE, "meanfield: total aspect ratio overflows (sigma_phi = %g)",
                    s->sigma_phi);
  return TDV_OK;
}
