/*
 * ltc.c -- local tension configuration (LTC) of tension triangles: the
 * anisotropy q, shape phase psi, orientation phi and largest angle
 * (tdv_ltc.h) and nematic averages.  The T1 thresholds of LTC space are
 * ltc_threshold.c.  PAPER: sec:LTC, eq:Tfrak-def, eq:LTC_definition.
 *
 * Measures only: allocates nothing, keeps no state, changes no tension and
 * decides no flip (t1.c does).  Conventions are DESIGN.md §4; the longer
 * derivations (threshold locus, psi, the small-shear law) are docs/ltc.md.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "internal.h"
#include "tdv/tdv_ltc.h"

static const double LTC_PI = 3.14159265358979323846;

/* q below this is round-off, not shape.  The entries of the hexanematic
 * matrix carry relative errors of an ulp or two, so q is known only to a few
 * eps in absolute terms (at most 2 eps = 4.4e-16 against exact rationals
 * over 1e5 random triangles).  A q under 16 eps cannot be told from an equilateral triangle;
 * it is reported as the equilateral triangle, q = 0 exactly with
 * psi = phi = 0, so no direction made of noise is reported. */
static const double LTC_Q_ROUNDOFF = 16.0 * DBL_EPSILON;

/* A nematic resultant |sum_i w_i e^{2i phi_i}| (weights w_i in [0, 1]) below
 * n * this is round-off: each unit vector e^{2i phi} is rounded, and phi
 * itself is a rounded angle (2 phi = pi in double gives sin = 1.2e-16).  Such
 * a sum has no direction; it is reported as exactly zero, with theta = 0. */
static const double LTC_RESULTANT_ROUNDOFF = 8.0 * DBL_EPSILON;

/* Reduce an angle to [0, pi) (nematic), never returning -0 or pi: a value a
 * rounding step below 0 maps to 0, the same axis. */
static double reduce_half_turn(double x) {
  x = fmod(x, LTC_PI);
  if (x < 0.0) x += LTC_PI;
  if (x >= LTC_PI) x -= LTC_PI;
  return x + 0.0;
}

/* Edge vectors in loop order, d[k] = p[k+1] - p[k], so d[0]+d[1]+d[2] = 0:
 *
 *              c = p[2]
 *             /  ^
 *       d[2] /    \ d[1]        d[2] runs c -> a, d[1] runs b -> c
 *           v      \
 *   a = p[0] --d[0]--> b = p[1]
 *
 * Corners beyond 2^1023 are halved first so that differences stay finite
 * (halving is exact for all but subnormal coordinates, whose lost last bit
 * is 2^-2000 below such a triangle's size).  A difference of two distinct
 * doubles is never 0 (gradual underflow), so no edge of distinct corners
 * vanishes here. */
static void edge_differences(const double *p[3], double d[3][2]) {
  double big = 0.0, pre;
  for (int k = 0; k < 3; k++)
    for (int i = 0; i < 2; i++) big = fmax(big, fabs(p[k][i]));
  pre = big >= 0x1p1023 ? 0.5 : 1.0;
  for (int k = 0; k < 3; k++)
    for (int i = 0; i < 2; i++) d[k][i] = pre * p[(k + 1) % 3][i] - pre * p[k][i];
}

/* The power of two 2^k that brings big into [1, 2) (k = 0 for big = 0:
 * ilogb(0) is no exponent), and s = 2^k when that is a normal double, else
 * 0.  A product by a normal power of two rounds once, as ldexp does, also
 * where the product is subnormal, so x s is ldexp(x, k) bit for bit and
 * costs a multiplication instead of a call. */
static double unit_scale(double big, int *k) {
  *k = big == 0.0 ? 0 : -ilogb(big);
  return *k >= DBL_MIN_EXP - 1 && *k <= DBL_MAX_EXP - 1 ? ldexp(1.0, *k) : 0.0;
}

static double scaled(double x, int k, double s) { return s != 0.0 ? x * s : ldexp(x, k); }

/* v multiplied by the one power of two that brings its largest component
 * big into [1, 2): exact, and no square or product of such vectors
 * overflows or (for the largest component) underflows.  A zero v stays 0. */
static void scale_to_unit(const double v[2], double big, double out[2]) {
  int k;
  const double s = unit_scale(big, &k);
  out[0] = scaled(v[0], k, s);
  out[1] = scaled(v[1], k, s);
}

/* The edges d[3] scaled by one common power of two (the largest component
 * into [1, 2)), so a triangle and its 2^k multiple give bitwise identical
 * q, psi, phi; only an edge 2^-500 times shorter than the longest can
 * underflow in its square, where it no longer changes q, psi or phi (the
 * needle's limits q = 1, psi = 0 are reached in double long before). */
static void scaled_edges(double d[3][2], double e[3][2]) {
  double big = 0.0;
  int p;
  double s;
  for (int k = 0; k < 3; k++) big = fmax(big, fmax(fabs(d[k][0]), fabs(d[k][1])));
  s = unit_scale(big, &p);
  for (int k = 0; k < 3; k++)
    for (int i = 0; i < 2; i++) e[k][i] = scaled(d[k][i], p, s);
}

/* The edges at corner k, u = d[k] leaving it and v = -d[k-1] leaving it
 * too, each scaled by its own power of two so that neither underflows
 * however the edge lengths mix. */
static void corner_edges(double d[3][2], int k, double u[2], double v[2]) {
  const double *u0 = d[k], *v0 = d[(k + 2) % 3];
  const double w[2] = {-v0[0], -v0[1]};
  scale_to_unit(u0, fmax(fabs(u0[0]), fabs(u0[1])), u);
  scale_to_unit(w, fmax(fabs(w[0]), fabs(w[1])), v);
}

/* The interior angle at corner k: atan2(|cross|, dot) of its scaled edges
 * stays accurate near 0 and pi, where acos does not. */
static double corner_angle(double d[3][2], int k) {
  double u[2], v[2];
  corner_edges(d, k, u, v);
  return atan2(fabs(u[0] * v[1] - u[1] * v[0]), u[0] * v[0] + u[1] * v[1]);
}

/* -1 acute, 0 right, +1 obtuse, decided at each corner o with the edges to
 * p and r by the sign of (p - o) . (r - o): exactly through the geometry
 * table, else from the scaled double edges (a caller without a table). */
static int angle_class_of(const double *p[3], double d[3][2], const tdv_geom *geo) {
  int worst = -1;
  for (int k = 0; k < 3; k++) {
    int s;
    if (geo) {
      s = geo->dot_sign(p[k], p[(k + 1) % 3], p[k], p[(k + 2) % 3]);
    } else {
      double u[2], v[2], dot;
      corner_edges(d, k, u, v);
      dot = u[0] * v[0] + u[1] * v[1];
      s = (dot > 0.0) - (dot < 0.0);
    }
    if (-s > worst) worst = -s;
  }
  return worst;
}

/* PAPER: eq:Tfrak-def.  Edges sorted by increasing length, ties to the lower
 * local index (edge k starts at corner k), then
 *   tf = (1/sqrt 2) [ T1 - T2 ; sqrt(3) T3 ]   (rows).
 * The order only relabels the reference triangle: q, psi and phi do not
 * depend on it (docs/ltc.md), so a near-tie sorted by rounded lengths is
 * harmless.  sorted[0..2] receives the edge indices, shortest first. */
static void hexanematic(double e[3][2], double tf[2][2], int sorted[3]) {
  double len2[3];
  for (int k = 0; k < 3; k++) {
    len2[k] = e[k][0] * e[k][0] + e[k][1] * e[k][1];
    sorted[k] = k;
  }
  for (int i = 1; i < 3; i++) /* insertion sort: stable, so ties keep index order */
    for (int j = i; j > 0 && len2[sorted[j]] < len2[sorted[j - 1]]; j--) {
      int t = sorted[j];
      sorted[j] = sorted[j - 1];
      sorted[j - 1] = t;
    }
  {
    const double *T1 = e[sorted[0]], *T2 = e[sorted[1]], *T3 = e[sorted[2]];
    const double r2 = sqrt(0.5), r32 = sqrt(1.5);
    tf[0][0] = r2 * (T1[0] - T2[0]);
    tf[0][1] = r2 * (T1[1] - T2[1]);
    tf[1][0] = r32 * T3[0];
    tf[1][1] = r32 * T3[1];
  }
}

/* q, psi, phi from the hexanematic matrix, by its closed-form 2x2 SVD.
 *
 * tf^T maps the reference equilateral triangle (edges u1, u2, u3 of length
 * sqrt(2/3) at -30, -150 and 90 degrees) onto the sorted edges: T_j = tf^T
 * u_j.  As a real-linear map of the complex plane, tf^T u = A u + B conj(u)
 * with
 *   A = ((tf00 + tf11) + i (tf01 - tf10)) / 2,
 *   B = ((tf00 - tf11) + i (tf01 + tf10)) / 2,
 * whose singular values are l2 = |A| + |B| and l1 = ||A| - |B||, so
 * (eq:LTC_definition)
 *   q = (l2^2 - l1^2) / (l2^2 + l1^2) = 2|A||B| / (|A|^2 + |B|^2).
 * Since sum_j u_j^2 = 0 and sum_j |u_j|^2 = 2, sum_j T_j^2 = 4 A B (edges as
 * complex numbers): the major axis of sum_j T_j T_j^T is phi = arg(A B)/2.
 * The squared lengths give z = sum_j |T_j|^2 w^(j-1) = 3 conj(A) B (2/3)
 * e^{i pi/3} (w = e^{2 pi i/3}), and relabelling multiplies z by a power of
 * w or conjugates it; psi = pi - |arg z^3| = pi - |arg(-(A conj B)^3)| is the
 * label-free shape phase: pi for the isosceles triangle whose odd edge is
 * longest, 0 when it is shortest (DESIGN §4, reference §7).  The edge
 * scaling keeps |A|, |B| < 4, so the cube neither overflows nor, for q
 * above LTC_Q_ROUNDOFF, underflows. */
static void shape_from_matrix(double tf[2][2], int q_only, tdv_ltc *out) {
  const double Ar = 0.5 * (tf[0][0] + tf[1][1]), Ai = 0.5 * (tf[0][1] - tf[1][0]);
  const double Br = 0.5 * (tf[0][0] - tf[1][1]), Bi = 0.5 * (tf[0][1] + tf[1][0]);
  const double a = hypot(Ar, Ai), b = hypot(Br, Bi);
  /* 2ab <= a^2 + b^2 holds exactly; fmin removes a last-ulp excess. */
  const double q = fmin(1.0, 2.0 * a * b / (a * a + b * b));
  double pr, pim, cr, ci;
  out->q = out->psi = out->phi = 0.0;
  if (q <= LTC_Q_ROUNDOFF) return;
  out->q = q;
  if (q_only) return;
  out->phi = reduce_half_turn(0.5 * atan2(Ar * Bi + Ai * Br, Ar * Br - Ai * Bi));
  pr = Ar * Br + Ai * Bi; /* A conj(B) */
  pim = Ai * Br - Ar * Bi;
  cr = pr * (pr * pr - 3.0 * pim * pim); /* (A conj B)^3 */
  ci = pim * (3.0 * pr * pr - pim * pim);
  out->psi = LTC_PI - fabs(atan2(-ci, -cr));
}

/* "ltc: face F: what" or "ltc: what" for a lone triangle (f = TDV_NONE). */
static tdv_status fail_at(tdv_err *err, tdv_status code, tdv_idx f,
                          const char *what) {
  if (f == TDV_NONE) return TDV_FAIL(err, code, "ltc: %s", what);
  return TDV_FAIL(err, code, "ltc: face %d: %s", (int)f, what);
}

static int same_point(const double *u, const double *v) {
  return u[0] == v[0] && u[1] == v[1];
}

/* The LTC of corners p[3]; f names the face in messages.  Validation first,
 * so *out is written only on success.  With q_only, psi, phi, max_angle
 * and angle_class are left 0 (q is the same, bit for bit). */
static tdv_status ltc_of(const double *p[3], const tdv_geom *geo, tdv_idx f,
                         int q_only, tdv_ltc *out, tdv_err *err) {
  static const int pairs[3][2] = {{0, 1}, {1, 2}, {0, 2}};
  double d[3][2], e[3][2], tf[2][2], cross;
  int s[3];
  tdv_ltc r;
  for (int k = 0; k < 3; k++)
    if (!isfinite(p[k][0]) || !isfinite(p[k][1]))
      return fail_at(err, TDV_EINVAL, f, "non-finite corner coordinate");
  for (int k = 0; k < 3; k++)
    if (same_point(p[pairs[k][0]], p[pairs[k][1]])) {
      char what[48];
      snprintf(what, sizeof what, "corners %d and %d coincide", pairs[k][0],
               pairs[k][1]);
      return fail_at(err, TDV_EDEGEN, f, what);
    }
  edge_differences(p, d);
  scaled_edges(d, e);
  cross = e[0][0] * e[1][1] - e[0][1] * e[1][0];
  if (geo ? geo->orient2d(p[0], p[1], p[2]) == 0 : cross == 0.0)
    return fail_at(err, TDV_EDEGEN, f,
                   geo ? "corners collinear (exact orientation 0)"
                       : "corners collinear (double cross product 0)");
  hexanematic(e, tf, s);
  shape_from_matrix(tf, q_only, &r);
  r.max_angle = 0.0;
  r.angle_class = 0;
  if (q_only) {
    *out = r;
    return TDV_OK;
  }
  /* The largest of the three angles rather than the one where the two
   * shorter edges meet: which edges are shorter is a rounded decision that
   * a mixed-scale triangle (lengths 1e300 and 1e300 - 1e-300) gets wrong. */
  for (int k = 0; k < 3; k++) r.max_angle = fmax(r.max_angle, corner_angle(d, k));
  r.angle_class = angle_class_of(p, d, geo);
  /* A right triangle's largest angle is pi/2 exactly; print its nearest
   * double rather than a rounding of it the exact class contradicts. */
  if (r.angle_class == 0) r.max_angle = 0.5 * LTC_PI;
  /* No NaN travels: a non-finite result here would be a bug (the scaling
   * bounds every intermediate), not a property of the input. */
  if (!isfinite(r.q) || !isfinite(r.psi) || !isfinite(r.phi) ||
      !isfinite(r.max_angle) || tdvi_fault(TDV_EINTERNAL))
    return fail_at(err, TDV_EINTERNAL, f, "non-finite LTC");
  *out = r;
  return TDV_OK;
}

tdv_status tdv_ltc_triangle(const double a[2], const double b[2],
                            const double c[2], const tdv_geom *geo,
                            tdv_ltc *out, tdv_err *err) {
  const double *p[3] = {a, b, c};
  if (!a || !b || !c || !out)
    return TDV_FAIL(err, TDV_EINVAL, "ltc: NULL corner or output");
  if (geo && (!geo->orient2d || !geo->dot_sign))
    return TDV_FAIL(err, TDV_EINVAL, "ltc: geometry table without orient2d or dot_sign");
  return ltc_of(p, geo, TDV_NONE, 0, out, err);
}

/* Corners of face f from face_he[f] on, so local edge k is the k-th
 * half-edge of the face: the tie order of DESIGN §6 rule 6.  On failure
 * out[0..f) hold the faces before the failing one. */
static tdv_status faces(const tdv_mesh *m, const tdv_geom *geo, int q_only, tdv_ltc *out,
                        tdv_err *err) {
  if (!m || !out) return TDV_FAIL(err, TDV_EINVAL, "ltc: NULL mesh or output");
  if (geo && (!geo->orient2d || !geo->dot_sign))
    return TDV_FAIL(err, TDV_EINVAL, "ltc: geometry table without orient2d or dot_sign");
  for (tdv_idx f = 0; f < m->nf; f++) {
    double xy[3][2];
    const double *p[3] = {xy[0], xy[1], xy[2]};
    tdv_idx h = m->face_he[f];
    tdv_status st;
    if (!tdv_mesh_face_live(m, f)) { /* a free slot: no triangle */
      memset(&out[f], 0, sizeof out[f]);
      continue;
    }
    for (int k = 0; k < 3; k++, h = m->he_next[h]) {
      xy[k][0] = m->x[m->he_orig[h]];
      xy[k][1] = m->y[m->he_orig[h]];
    }
    st = ltc_of(p, geo, f, q_only, &out[f], err);
    if (st != TDV_OK) return st;
  }
  return TDV_OK;
}

tdv_status tdv_ltc_faces(const tdv_mesh *m, const tdv_geom *geo, tdv_ltc *out, tdv_err *err) {
  return faces(m, geo, 0, out, err);
}

tdv_status tdv_ltc_faces_q(const tdv_mesh *m, const tdv_geom *geo, tdv_ltc *out, tdv_err *err) {
  return faces(m, geo, 1, out, err);
}

/* |sum| / n and its nematic angle arg(sum)/2 in [0, pi); a sum below the
 * round-off floor is zero with angle 0.  angle may be NULL. */
static void resultant(double sx, double sy, tdv_idx n, double *mag,
                      double *angle) {
  const double r = hypot(sx, sy);
  const int zero = r <= LTC_RESULTANT_ROUNDOFF * (double)n;
  if (mag) *mag = zero ? 0.0 : r / (double)n;
  if (angle) *angle = zero ? 0.0 : reduce_half_turn(0.5 * atan2(sy, sx));
}

/* Index-order sums (DESIGN §6 rule 4).  Output pointers may be NULL. */
tdv_idx tdv_ltc_average(const tdv_ltc *l, tdv_idx n, const unsigned char *mask,
                        double *qbar, double *N, double *Q, double *theta) {
  double sq = 0.0, nx = 0.0, ny = 0.0, qx = 0.0, qy = 0.0;
  tdv_idx used = 0;
  for (tdv_idx i = 0; l && i < n; i++) {
    double c, s;
    if (mask && !mask[i]) continue;
    c = cos(2.0 * l[i].phi);
    s = sin(2.0 * l[i].phi);
    sq += l[i].q;
    nx += c;
    ny += s;
    qx += l[i].q * c;
    qy += l[i].q * s;
    used++;
  }
  if (used == 0) {
    if (qbar) *qbar = 0.0;
    if (N) *N = 0.0;
    if (Q) *Q = 0.0;
    if (theta) *theta = 0.0;
    return 0;
  }
  if (qbar) *qbar = sq / (double)used;
  resultant(nx, ny, used, N, theta);
  resultant(qx, qy, used, Q, NULL);
  return used;
}
