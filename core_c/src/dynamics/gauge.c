/*
 * gauge.c -- the similarity that maps the tension vertices back onto the
 * previous step's frame: equal total area, equal vertex mean, best rotation
 * (reference_code.md §3.4).
 *
 * Owns only that map; never touches tensions or cell vertices.  The rotation
 * is the closed-form optimum over SO(2), so no reflection can come out of
 * it; a mirrored patch shows as a total area of the wrong sign and is
 * refused.
 */
#include <math.h>

#include "internal.h"
#include "tdv/tdv_gauge.h"

double tdv_gauge_total_area(const tdv_mesh *m, const double *x, const double *y) {
  double s = 0;
  for (tdv_idx f = 0; f < m->nf; f++) {
    tdv_idx h, a, b, c;
    if (!tdv_mesh_face_live(m, f)) continue;
    h = m->face_he[f];
    a = m->he_orig[h];
    b = m->he_orig[m->he_next[h]];
    c = m->he_orig[m->he_prev[h]];
    s += 0.5 * ((x[b] - x[a]) * (y[c] - y[a]) - (x[c] - x[a]) * (y[b] - y[a]));
  }
  return s;
}

static void mean(const double *v, tdv_idx n, double *out) {
  double s = 0;
  for (tdv_idx i = 0; i < n; i++) s += v[i];
  *out = s / n;
}

static tdv_status check_finite(const double *x, const double *y, tdv_idx n,
                               const char *which, tdv_err *err) {
  for (tdv_idx v = 0; v < n; v++)
    if (!isfinite(x[v]) || !isfinite(y[v]))
      return TDV_FAIL(err, TDV_EINVAL, "gauge: %s position of vertex %d not "
                      "finite", which, (int)v);
  return TDV_OK;
}

/* Rotation.  With a_i = s (x_i - c2) and b_i = p_i - c1, the rotation Q by
 * angle t gives
 *     sum_i b_i . Q a_i = cos t sum_i a_i . b_i + sin t sum_i a_i x b_i
 *                       = D cos t + C sin t,
 * largest at t = atan2(C, D); s > 0 only scales C and D, so it is left out.
 * (Over O(2) a reflection would win iff det sum_i b_i a_i^T < 0; a rotation
 * is taken regardless, and mirrored patches are refused by the area sign.) */
static double best_angle(const tdv_mesh *m, const double *xp, const double *yp,
                         const double c2[2], const double c1[2]) {
  double C = 0, D = 0;
  for (tdv_idx v = 0; v < m->nv; v++) {
    const double ax = m->x[v] - c2[0], ay = m->y[v] - c2[1];
    const double bx = xp[v] - c1[0], by = yp[v] - c1[1];
    D += ax * bx + ay * by;
    C += ax * by - ay * bx;
  }
  return C == 0 && D == 0 ? 0.0 : atan2(C, D);
}

tdv_status tdv_gauge_solve(const tdv_mesh *m, const double *xprev,
                           const double *yprev, tdv_gauge_map *map,
                           tdv_err *err) {
  double A_cur, A_prev, s;
  tdv_gauge_map g;
  tdv_status st;
  if (!m || !xprev || !yprev || !map)
    return TDV_FAIL(err, TDV_EINVAL, "gauge: NULL argument");
  if ((st = check_finite(m->x, m->y, m->nv, "current", err)) != TDV_OK ||
      (st = check_finite(xprev, yprev, m->nv, "previous", err)) != TDV_OK)
    return st;
  A_cur = tdv_gauge_total_area(m, m->x, m->y);
  A_prev = tdv_gauge_total_area(m, xprev, yprev);
  if (!(A_cur > 0) || !(A_prev > 0))
    return TDV_FAIL(err, TDV_EDEGEN, "gauge: total area %g (current), %g "
                    "(previous) not > 0: mirrored or collapsed patch refused",
                    A_cur, A_prev);
  s = sqrt(A_prev / A_cur);
  if (!isfinite(s))
    return TDV_FAIL(err, TDV_ERANGE, "gauge: scale sqrt(%g / %g) not finite",
                    A_prev, A_cur);
  g.scale = s;
  mean(m->x, m->nv, &g.from[0]);
  mean(m->y, m->nv, &g.from[1]);
  mean(xprev, m->nv, &g.to[0]);
  mean(yprev, m->nv, &g.to[1]);
  g.angle = best_angle(m, xprev, yprev, g.from, g.to);
  *map = g;
  return TDV_OK;
}

/* Image of vertex v under g into out[2]. */
static void image(const tdv_gauge_map *g, double c, double sn, double x, double y,
                  double out[2]) {
  const double ax = g->scale * (x - g->from[0]), ay = g->scale * (y - g->from[1]);
  out[0] = c * ax - sn * ay + g->to[0];
  out[1] = sn * ax + c * ay + g->to[1];
}

tdv_status tdv_gauge_apply(tdv_mesh *m, const double *xprev,
                           const double *yprev, tdv_gauge_map *map,
                           tdv_err *err) {
  tdv_gauge_map g;
  double c, sn, p[2];
  tdv_status st = tdv_gauge_solve(m, xprev, yprev, &g, err);
  if (st != TDV_OK) return st;
  c = cos(g.angle);
  sn = sin(g.angle);
  /* Check every image first, then write: m is untouched on failure. */
  for (tdv_idx v = 0; v < m->nv; v++) {
    image(&g, c, sn, m->x[v], m->y[v], p);
    if (!isfinite(p[0]) || !isfinite(p[1]))
      return TDV_FAIL(err, TDV_ERANGE, "gauge: image of vertex %d not finite",
                      (int)v);
  }
  for (tdv_idx v = 0; v < m->nv; v++) {
    image(&g, c, sn, m->x[v], m->y[v], p);
    m->x[v] = p[0];
    m->y[v] = p[1];
  }
  if (map) *map = g;
  return TDV_OK;
}

void tdv_gauge_map_points(const tdv_gauge_map *map, double *xy, tdv_idx n) {
  const double c = cos(map->angle), sn = sin(map->angle);
  for (tdv_idx i = 0; i < n; i++) image(map, c, sn, xy[2 * i], xy[2 * i + 1], xy + 2 * i);
}
