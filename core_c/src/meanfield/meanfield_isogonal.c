/*
 * meanfield_isogonal.c -- the steady orientation distribution under a
 * persistent isogonal strain.  PAPER: app:isogonal_fokker_planck,
 * eq:q_T1_isogonal, eq:fokker_planck_isogonal, eq:isogonal_angle_dist.
 *
 * With u = phi - phi_iso, c = cos 2u and the kick width
 * sigma(u) = sigma_phi + sigma_1 U c (sign: docs/meanfield.md §3.10):
 *
 * fokker_planck (the paper's small-kick limit):
 *   q_T1(u) = q_t1_0 + q_t1_1 U c,  tau_T1(u) = tau~ log(q_T1(u) / q0),
 *   P(u) ~ sigma(u)^-2 tau_T1(u),  T1s at rate P / tau_T1 ~ sigma^-2,
 *   strain rate (ln 3 / 2) gamma h(N_t1) N_t1 (eq:U_dot).
 * renewal (the stochastic model of meanfield_ensemble.c, exactly): a cycle
 *   at orientation u lasts tau~ <log((q_T1(psi) + q_t1_1 U c) / q0)>_psi and
 *   ends with a kick of width sigma(u).  The orientations at T1s form a
 *   Markov chain with stationary law pi; with p_m = <e^{2imu}>_pi,
 *     p_m = <e^{2imu} e^{-2 m^2 sigma(u)^2}>_pi = sum_k G_{m,k} p_{m+k},
 *   G_{m,k} the Fourier coefficients of e^{-2 m^2 sigma^2}: a linear system
 *   in p_1..p_M (p_0 = 1, p_{-m} = p_m, p_{|m|>M} = 0), solved by LU.  The
 *   time-stationary P weights pi by the cycle length; gamma = 1/<tau>_pi;
 *   the kite pairs a T1 triangle (pi) with a partner from P, whose mean
 *   unit nematic is, from sign cos x = (4/pi) sum (-1)^k cos((2k+1)x)/(2k+1),
 *     (2/pi) sum_k (-1)^k / (2k+1) (p_{k+1} P_k + p_k P_{k+1}),
 *   which is N h(N) of meanfield_kite.c when pi = P is wrapped normal.
 * Integrates and solves; does not evolve anything in time.
 */
#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_integration.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_math.h>

#include "internal.h"
#include "meanfield_internal.h"

/* Gauss-Legendre nodes over one period of u and over psi: the integrands
   are analytic and periodic with O(1) variation for every legal U. */
#define ISO_NODES 128
#define ISO_PSI_NODES 32

/* Harmonics kept in the renewal chain.  sigma >= sigma_phi - |sigma_1| U
   damps harmonic m by e^{-2 m^2 sigma^2} per T1, and U couples neighbours
   weakly: p_m falls faster than geometrically, far below 1e-16 at m = 24
   for the paper's constants. */
#define ISO_MODES 24

typedef struct iso_grid {
  double u[ISO_NODES], w[ISO_NODES]; /* nodes and weights on [0, pi) */
} iso_grid;

static tdv_status grid_make(iso_grid *g, tdv_err *err) {
  gsl_integration_glfixed_table *tab =
      tdvi_alloc_fault() ? NULL : gsl_integration_glfixed_table_alloc(ISO_NODES);
  size_t i;
  if (!tab) return TDV_FAIL(err, TDV_ENOMEM, "meanfield: isogonal: out of memory for a quadrature table");
  for (i = 0; i < ISO_NODES; i++)
    gsl_integration_glfixed_point(0.0, M_PI, i, &g->u[i], &g->w[i], tab);
  gsl_integration_glfixed_table_free(tab);
  return TDV_OK;
}

static double sigma_of(const tdv_meanfield_scene *s, double U, double u) {
  return s->sigma_phi + s->iso_sigma_1 * U * cos(2.0 * u);
}

/* Write a signed order along phi_iso as (magnitude, axis). */
static void axis_out(const tdv_meanfield_scene *s, double signed_order, double *mag, double *axis) {
  *mag = fabs(signed_order);
  *axis = fmod(s->iso_angle + (signed_order < 0.0 ? M_PI_2 : 0.0) + 4.0 * M_PI, M_PI);
}

static tdv_status fokker_planck(const tdv_meanfield_scene *s, double U, const iso_grid *g,
                                tdv_meanfield_isogonal *out) {
  const double tau_t = s->tau / s->c_q;
  double z = 0.0, px = 0.0, g0 = 0.0, gx = 0.0, h;
  size_t i;
  for (i = 0; i < ISO_NODES; i++) {
    const double c = cos(2.0 * g->u[i]), sig = sigma_of(s, U, g->u[i]);
    const double tau1 = tau_t * log((s->iso_q_t1_0 + s->iso_q_t1_1 * U * c) / s->q0);
    z += g->w[i] * tau1 / (sig * sig); /* unnormalised P */
    px += g->w[i] * tau1 / (sig * sig) * c;
    g0 += g->w[i] / (sig * sig); /* unnormalised P / tau_T1 */
    gx += g->w[i] / (sig * sig) * c;
  }
  axis_out(s, px / z, &out->N, &out->theta);
  out->gamma = g0 / z; /* int P / tau_T1 with int P = 1 */
  axis_out(s, gx / g0, &out->N_t1, &out->strain_angle);
  h = tdv_meanfield_kite_h(s->kite_factor, fmin(out->N_t1, 1.0));
  out->strain_rate = 0.5 * TDVI_MF_LN3 * out->gamma * h * out->N_t1;
  return TDV_OK;
}

/* Cosine coefficients F_k = (1/pi) int f(u) cos 2ku du, k = 0..kmax, of f
   sampled at the grid nodes. */
static void cosine_coeffs(const iso_grid *g, const double *f, int kmax, double *F) {
  int k;
  size_t i;
  for (k = 0; k <= kmax; k++) {
    double acc = 0.0;
    for (i = 0; i < ISO_NODES; i++) acc += g->w[i] * f[i] * cos(2.0 * k * g->u[i]);
    F[k] = acc / M_PI;
  }
}

/* Coefficient of index j of an even series truncated at M: p_{|j|}, 0 beyond. */
static double even_at(const double *p, int j) {
  j = abs(j);
  return j <= ISO_MODES ? p[j] : 0.0;
}

/* Solve p_m = sum_k G_{m,k} p_{m+k} for p_1..p_M (p_0 = 1).  G[m][k] holds
   the cosine coefficients of e^{-2 m^2 sigma^2}, k = 0..2M. */
static tdv_status chain_solve(double G[ISO_MODES + 1][2 * ISO_MODES + 1], double *p, tdv_err *err) {
  gsl_matrix *A = tdvi_alloc_fault() ? NULL : gsl_matrix_calloc(ISO_MODES, ISO_MODES);
  gsl_vector *b = tdvi_alloc_fault() ? NULL : gsl_vector_calloc(ISO_MODES);
  gsl_vector *x = tdvi_alloc_fault() ? NULL : gsl_vector_alloc(ISO_MODES);
  gsl_permutation *perm = tdvi_alloc_fault() ? NULL : gsl_permutation_alloc(ISO_MODES);
  int m, k, signum, gs = GSL_ENOMEM;
  if (A && b && x && perm) {
    for (m = 1; m <= ISO_MODES; m++) {
      gsl_matrix_set(A, m - 1, m - 1, 1.0);
      for (k = -2 * ISO_MODES; k <= 2 * ISO_MODES; k++) {
        const int j = abs(m + k);
        const double gk = G[m][abs(k)];
        if (j == 0)
          gsl_vector_set(b, m - 1, gsl_vector_get(b, m - 1) + gk);
        else if (j <= ISO_MODES)
          gsl_matrix_set(A, m - 1, j - 1, gsl_matrix_get(A, m - 1, j - 1) - gk);
      }
    }
    gs = gsl_linalg_LU_decomp(A, perm, &signum);
    if (gs == GSL_SUCCESS) gs = gsl_linalg_LU_solve(A, perm, b, x);
  }
  if (gs == GSL_SUCCESS) {
    p[0] = 1.0;
    for (m = 1; m <= ISO_MODES; m++) p[m] = gsl_vector_get(x, m - 1);
  }
  gsl_matrix_free(A);
  gsl_vector_free(b);
  gsl_vector_free(x);
  gsl_permutation_free(perm);
  if (gs != GSL_SUCCESS)
    return TDV_FAIL(err, gs == GSL_ENOMEM ? TDV_ENOMEM : TDV_EGSL,
                    "meanfield: isogonal: renewal chain: %s", gs == GSL_ENOMEM ? "out of memory" : gsl_strerror(gs));
  return TDV_OK;
}

/* Mean cycle length at each node: tau~ <log((q_T1(psi) + q_t1_1 U c) / q0)>_psi. */
static tdv_status cycle_lengths(const tdv_meanfield_scene *s, double U, const iso_grid *g,
                                double *tau_c, tdv_err *err) {
  gsl_integration_glfixed_table *tab =
      tdvi_alloc_fault() ? NULL : gsl_integration_glfixed_table_alloc(ISO_PSI_NODES);
  double b[ISO_PSI_NODES], w[ISO_PSI_NODES];
  size_t i, j;
  if (!tab) return TDV_FAIL(err, TDV_ENOMEM, "meanfield: isogonal: out of memory for a quadrature table");
  for (j = 0; j < ISO_PSI_NODES; j++) {
    double psi;
    gsl_integration_glfixed_point(0.0, M_PI, j, &psi, &w[j], tab);
    b[j] = tdv_meanfield_q_t1(s->threshold, psi);
  }
  gsl_integration_glfixed_table_free(tab);
  for (i = 0; i < ISO_NODES; i++) {
    const double shift = s->iso_q_t1_1 * U * cos(2.0 * g->u[i]);
    double acc = 0.0;
    for (j = 0; j < ISO_PSI_NODES; j++) acc += w[j] * log((b[j] + shift) / s->q0);
    tau_c[i] = s->tau / s->c_q * acc / M_PI;
  }
  return TDV_OK;
}

static tdv_status renewal(const tdv_meanfield_scene *s, double U, const iso_grid *g,
                          tdv_meanfield_isogonal *out, tdv_err *err) {
  double G[ISO_MODES + 1][2 * ISO_MODES + 1], f[ISO_NODES], tau_c[ISO_NODES];
  double T[2 * ISO_MODES + 1], p[ISO_MODES + 1], P[ISO_MODES + 1], mean_tau = 0.0, kite = 0.0;
  int m, k;
  size_t i;
  tdv_status st;
  for (m = 1; m <= ISO_MODES; m++) {
    for (i = 0; i < ISO_NODES; i++) {
      const double sig = sigma_of(s, U, g->u[i]);
      f[i] = exp(-2.0 * m * m * sig * sig);
    }
    cosine_coeffs(g, f, 2 * ISO_MODES, G[m]);
  }
  st = chain_solve(G, p, err);
  if (st == TDV_OK) st = cycle_lengths(s, U, g, tau_c, err);
  if (st != TDV_OK) return st;
  cosine_coeffs(g, tau_c, 2 * ISO_MODES, T);
  for (k = -2 * ISO_MODES; k <= 2 * ISO_MODES; k++) mean_tau += T[abs(k)] * even_at(p, k);
  /* P_n = <tau e^{2inu}>_pi / <tau>_pi */
  for (m = 0; m <= ISO_MODES; m++) {
    double acc = 0.0;
    for (k = -2 * ISO_MODES; k <= 2 * ISO_MODES; k++) acc += T[abs(k)] * even_at(p, m + k);
    P[m] = acc / mean_tau;
  }
  for (k = 0; k < ISO_MODES; k++)
    kite += (k % 2 ? -1.0 : 1.0) / (2 * k + 1) * (p[k + 1] * P[k] + p[k] * P[k + 1]);
  kite *= 2.0 / M_PI;
  axis_out(s, P[1], &out->N, &out->theta);
  axis_out(s, p[1], &out->N_t1, &out->strain_angle);
  out->gamma = 1.0 / mean_tau;
  out->strain_rate = 0.5 * TDVI_MF_LN3 * out->gamma * fabs(kite);
  if (kite * p[1] < 0.0) out->strain_angle = fmod(out->strain_angle + M_PI_2, M_PI);
  return TDV_OK;
}

tdv_status tdv_meanfield_isogonal_steady(const tdv_meanfield_scene *s, double U,
                                         tdv_meanfield_isogonal *out, tdv_err *err) {
  const double shift = fabs(s->iso_q_t1_1) * U;
  iso_grid g;
  tdv_status st;
  if (!(U >= 0.0 && s->iso_q_t1_0 - shift > s->q0 && 0.5 - shift > s->q0 &&
        s->sigma_phi - fabs(s->iso_sigma_1) * U > 0.0))
    return TDV_FAIL(err, TDV_EINVAL,
                    "meanfield: isogonal: U = %g leaves q_T1(phi) > q0 or sigma_phi(phi) > 0", U);
  st = grid_make(&g, err);
  if (st != TDV_OK) return st;
  out->U = U;
  st = s->iso_model == TDV_MF_ISO_RENEWAL ? renewal(s, U, &g, out, err)
                                          : fokker_planck(s, U, &g, out);
  if (st == TDV_OK && !(isfinite(out->N) && isfinite(out->gamma) && isfinite(out->strain_rate)))
    return TDV_FAIL(err, TDV_ERANGE, "meanfield: isogonal: non-finite steady state at U = %g", U);
  return st;
}
