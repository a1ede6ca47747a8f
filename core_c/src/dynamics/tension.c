/*
 * tension.c -- the per-triangle tension feedback and its explicit Euler
 * step.  PAPER: eq:tension-dyn, eq:tension-dyn-source,
 * app:passive_tension; reference_code.md §2.1-§2.4.
 *
 * Owns the right-hand side of one triangle and the step over all faces.
 * Each face writes only its own three half-edges, so the step is a pure
 * function of the old fields whatever the face order; faces still go in id
 * order.  Does not touch positions, and does not clamp: a tension that
 * would leave (0, inf) is an error naming it.
 */
#include <math.h>
#include <stdio.h>

#include <gsl/gsl_pow_int.h>

#include "defaults.h"
#include "internal.h"
#include "tdv/tdv_tension.h"

/* Integral exponents up to this value go through gsl_pow_int (repeated
 * squaring, a fixed short sequence of multiplications) rather than pow():
 * the default n = 4 costs two multiplications instead of a libm call, with
 * the same value to within an ulp or two. */
#define TENSION_INT_POW_MAX 64.0

tdv_tension_opts tdv_tension_opts_default(void) {
  tdv_tension_opts o;
  o.law = TDV_LAW_POWER_CUTOFF;
  o.n = TDV_DEFAULT_N;
  o.cutoff = TDV_DEFAULT_CUTOFF;
  o.rate = TDV_DEFAULT_PASSIVE_RATE;
  o.ring_rate = TDV_DEFAULT_PASSIVE_RATE; /* the reference's one k */
  o.source_strength = 0.0;
  o.source_angle = 0.0;
  o.dt = TDV_DEFAULT_DT;
  return o;
}

tdv_status tdv_tension_opts_check(const tdv_tension_opts *o, tdv_err *err) {
  if (!o) return TDV_FAIL(err, TDV_EINVAL, "tension: NULL options");
  if (o->law != TDV_LAW_POWER_CUTOFF && o->law != TDV_LAW_POWER)
    return TDV_FAIL(err, TDV_EINVAL, "tension: unknown law %d", (int)o->law);
  if (!(isfinite(o->n) && o->n >= 1.0))
    return TDV_FAIL(err, TDV_EINVAL, "tension: n = %g not finite and >= 1", o->n);
  if (!(isfinite(o->cutoff) && o->cutoff >= 0.0))
    return TDV_FAIL(err, TDV_EINVAL, "tension: cutoff = %g not finite and >= 0",
                    o->cutoff);
  if (!(isfinite(o->rate) && o->rate >= 0.0))
    return TDV_FAIL(err, TDV_EINVAL, "tension: rate = %g not finite and >= 0",
                    o->rate);
  if (!(isfinite(o->ring_rate) && o->ring_rate >= 0.0))
    return TDV_FAIL(err, TDV_EINVAL, "tension: ring_rate = %g not finite and >= 0",
                    o->ring_rate);
  if (!(isfinite(o->source_strength) && o->source_strength >= 0.0))
    return TDV_FAIL(err, TDV_EINVAL,
                    "tension: source_strength = %g not finite and >= 0",
                    o->source_strength);
  if (!isfinite(o->source_angle))
    return TDV_FAIL(err, TDV_EINVAL, "tension: source_angle not finite");
  if (!(isfinite(o->dt) && o->dt > 0.0))
    return TDV_FAIL(err, TDV_EINVAL, "tension: dt = %g not finite and > 0", o->dt);
  return TDV_OK;
}

int tdv_tension_face_homeostatic(const tdv_mesh *m, tdv_idx f) {
  tdv_idx h = m->face_he[f];
  for (int k = 0; k < 3; k++, h = m->he_next[h])
    if (tdv_mesh_vertex_boundary(m, m->he_orig[h])) return 1;
  return 0;
}

void tdv_tension_ring(const tdv_mesh *m, unsigned char *ring) {
  for (tdv_idx f = 0; f < m->nf; f++)
    ring[f] = (unsigned char)(tdv_mesh_face_live(m, f) && tdv_tension_face_homeostatic(m, f));
}

/* ---- one triangle -------------------------------------------------------- */

static double power(double x, double n) {
  if (n <= TENSION_INT_POW_MAX && n == floor(n)) return gsl_pow_int(x, (int)n);
  return pow(x, n);
}

/* The feedback f(T) of the active faces.  Tbar is the face's mean tension,
 * used by the scale-free law only.  PAPER: eq:tension-dyn (f = Tbar
 * (T/Tbar)^n); reference §2.1 (T^n - cutoff T^(n+1)). */
static double feedback(const tdv_tension_opts *o, double T, double Tbar) {
  double Tn;
  if (o->law == TDV_LAW_POWER) return Tbar * power(T / Tbar, o->n);
  Tn = power(T, o->n);
  return Tn - o->cutoff * Tn * T;
}

/* e^T N_S e / |e|^2 for N_S = strength [[cos 2a, sin 2a], [sin 2a, -cos 2a]]:
 * with e = |e| (cos th, sin th) this is
 *   strength (cos 2a (cos^2 th - sin^2 th) + 2 sin 2a cos th sin th)
 *   = strength cos 2(th - a),
 * written through the components so that no angle of e is taken. */
static double source_gain(const tdv_tension_opts *o, double ex, double ey) {
  const double e2 = ex * ex + ey * ey;
  const double c = cos(2.0 * o->source_angle), s = sin(2.0 * o->source_angle);
  return o->source_strength * (c * (ex * ex - ey * ey) + s * 2.0 * ex * ey) / e2;
}

/* Why a triangle's rates could not be formed; *bad is the local edge. */
typedef enum rates_fail {
  RATES_OK = 0,
  RATES_BAD_T,     /* T[i] not finite and > 0 */
  RATES_BAD_TP,    /* Tp[i] not finite */
  RATES_NO_EDGE,   /* a source but no edge vectors */
  RATES_ZERO_EDGE, /* a source and a zero edge vector */
  RATES_OVERFLOW   /* a rate is not finite */
} rates_fail;

/* The rates of one triangle (tdv_tension_rhs without messages).
 * PAPER: eq:tension-dyn (mean-subtracted bracket), eq:tension-dyn-source
 * (the source gain times T_i inside the bracket); reference §2.1 for the
 * passive decay inside the bracket and the homeostatic boundary ring, whose
 * -ring_rate (T_i - Tbar) is the same bracket with g_i = -ring_rate T_i.
 * The mean is subtracted as dT_i = ((g_i - g_j) + (g_i - g_k)) / 3 rather
 * than g_i - (g_0 + g_1 + g_2) / 3: equal g give exactly zero (a lattice of
 * equal tensions is an exact fixed point), and equal pairs stay equal. */
static rates_fail rates(const tdv_tension_opts *o, int homeostatic,
                        const double T[3], const double Tp[3],
                        const double *edge, double dT[3], double dTp[3],
                        int *bad) {
  const int src = !homeostatic && o->source_strength > 0.0;
  double g[3], Tbar, d[3], p[3];
  for (int i = 0; i < 3; i++) {
    *bad = i;
    if (!(isfinite(T[i]) && T[i] > 0.0)) return RATES_BAD_T;
    if (!isfinite(Tp[i])) return RATES_BAD_TP;
    if (src && !edge) return RATES_NO_EDGE;
    if (src && edge[2 * i] == 0.0 && edge[2 * i + 1] == 0.0)
      return RATES_ZERO_EDGE;
  }
  Tbar = (T[0] + T[1] + T[2]) / 3.0;
  for (int i = 0; i < 3; i++) {
    if (homeostatic) {
      g[i] = -o->ring_rate * T[i];
    } else {
      g[i] = feedback(o, T[i], Tbar) - o->rate * Tp[i];
      if (src) g[i] += source_gain(o, edge[2 * i], edge[2 * i + 1]) * T[i];
    }
  }
  for (int i = 0; i < 3; i++) {
    *bad = i;
    d[i] = ((g[i] - g[(i + 1) % 3]) + (g[i] - g[(i + 2) % 3])) / 3.0;
    p[i] = homeostatic ? 0.0 : -o->rate * Tp[i];
    if (!isfinite(d[i]) || !isfinite(p[i])) return RATES_OVERFLOW;
  }
  for (int i = 0; i < 3; i++) {
    dT[i] = d[i];
    dTp[i] = p[i];
  }
  return RATES_OK;
}

/* The message for a failed rates() call; where names the triangle. */
static tdv_status rates_error(rates_fail why, int i, const char *where,
                              const double T[3], const double Tp[3],
                              tdv_err *err) {
  switch (why) {
    case RATES_BAD_T:
      return TDV_FAIL(err, TDV_EINVAL, "tension: %sT[%d] = %g not finite and > 0",
                      where, i, T[i]);
    case RATES_BAD_TP:
      return TDV_FAIL(err, TDV_EINVAL, "tension: %sTp[%d] not finite", where, i);
    case RATES_NO_EDGE:
      return TDV_FAIL(err, TDV_EINVAL, "tension: %sa source needs edge vectors",
                      where);
    case RATES_ZERO_EDGE:
      return TDV_FAIL(err, TDV_EDEGEN,
                      "tension: %sedge %d has zero length (no source direction)",
                      where, i);
    default:
      return TDV_FAIL(err, TDV_ERANGE, "tension: %srate of edge %d not finite "
                      "(T = %g, Tp = %g)", where, i, T[i], Tp[i]);
  }
}

tdv_status tdv_tension_rhs(const tdv_tension_opts *opt, int homeostatic,
                           const double T[3], const double Tp[3],
                           const double *edge, double dT[3], double dTp[3],
                           tdv_err *err) {
  int bad = 0;
  rates_fail why;
  if (!opt || !T || !Tp || !dT || !dTp)
    return TDV_FAIL(err, TDV_EINVAL, "tension: NULL argument");
  why = rates(opt, homeostatic, T, Tp, edge, dT, dTp, &bad);
  return why == RATES_OK ? TDV_OK : rates_error(why, bad, "", T, Tp, err);
}

/* ---- the step over all faces -------------------------------------------- */

/* New T and Tp of the three half-edges h[3] of face f after one step,
 * checked finite and (for T) positive; nothing written to the fields. */
static tdv_status face_new(const tdv_mesh *m, const tdv_fields *fl,
                           const unsigned char *ring, const tdv_tension_opts *o,
                           tdv_idx f, tdv_idx h[3],
                           double Tn[3], double Tpn[3], tdv_err *err) {
  double T[3], Tp[3], edge[6], dT[3], dTp[3];
  const int src = o->source_strength > 0.0; /* edge vectors only then */
  char where[96];
  int bad = 0;
  rates_fail why;
  h[0] = m->face_he[f];
  h[1] = m->he_next[h[0]];
  h[2] = m->he_next[h[1]];
  for (int i = 0; i < 3; i++) {
    const tdv_idx a = m->he_orig[h[i]], b = tdv_mesh_he_dest(m, h[i]);
    T[i] = fl->T[h[i]];
    Tp[i] = fl->Tp[h[i]];
    edge[2 * i] = src ? m->x[b] - m->x[a] : 0.0;
    edge[2 * i + 1] = src ? m->y[b] - m->y[a] : 0.0;
  }
  why = rates(o, ring && ring[f], T, Tp, src ? edge : NULL,
              dT, dTp, &bad);
  if (why != RATES_OK) {
    snprintf(where, sizeof where, "face %d half-edge %d: ", (int)f, (int)h[bad]);
    return rates_error(why, bad, where, T, Tp, err);
  }
  for (int i = 0; i < 3; i++) {
    Tn[i] = T[i] + o->dt * dT[i];
    Tpn[i] = Tp[i] + o->dt * dTp[i];
    if (!isfinite(Tn[i]) || !isfinite(Tpn[i]))
      return TDV_FAIL(err, TDV_ERANGE,
                      "tension: face %d half-edge %d: new T or Tp not finite",
                      (int)f, (int)h[i]);
    if (!(Tn[i] > 0.0))
      return TDV_FAIL(err, TDV_ERANGE,
                      "tension: face %d half-edge %d: T %.17g -> %.17g not > 0",
                      (int)f, (int)h[i], T[i], Tn[i]);
  }
  return TDV_OK;
}

tdv_status tdv_tension_step(const tdv_mesh *m, tdv_fields *f,
                            const unsigned char *ring,
                            const tdv_tension_opts *opt, tdv_err *err) {
  tdv_idx h[3];
  double Tn[3], Tpn[3];
  tdv_status st;
  if (!m || !f) return TDV_FAIL(err, TDV_EINVAL, "tension: NULL mesh or fields");
  if ((st = tdv_tension_opts_check(opt, err)) != TDV_OK) return st;
  if (f->nhe != 2 * m->ne)
    return TDV_FAIL(err, TDV_EINVAL, "tension: fields hold %d half-edges, mesh %d",
                    (int)f->nhe, (int)(2 * m->ne));
  /* Every face's new values go to f->next first (T at h, Tp at nhe + h),
   * then, all checked, into T and Tp: f is untouched unless all succeed.  A
   * face reads only its own half-edges, which no other face writes. */
  for (tdv_idx face = 0; face < m->nf; face++) {
    if (!tdv_mesh_face_live(m, face)) continue;
    if ((st = face_new(m, f, ring, opt, face, h, Tn, Tpn, err)) != TDV_OK) return st;
    for (int i = 0; i < 3; i++) {
      f->next[h[i]] = Tn[i];
      f->next[f->nhe + h[i]] = Tpn[i];
    }
  }
  for (tdv_idx face = 0; face < m->nf; face++) {
    tdv_idx hf = m->face_he[face];
    if (!tdv_mesh_face_live(m, face)) continue;
    for (int i = 0; i < 3; i++, hf = m->he_next[hf]) {
      f->T[hf] = f->next[hf];
      f->Tp[hf] = f->next[f->nhe + hf];
    }
  }
  return TDV_OK;
}
