/*
 * events.c -- the T1 event log (tdv_events.h): the kite of each flip
 * before and after it, recorded from the T1 stage's observer calls.
 * PAPER: sec:mean_field, eq:N_dot, eq:U_dot.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "tdv/tdv_events.h"
#include "tdv/tdv_ltc.h"
#include "tdv/tdv_elastic.h"
#include "tdv/tdv_voronoi.h"

/* pi, which C11's math.h does not name. */
static const double EVENTS_PI = 3.14159265358979323846;

struct tdv_events {
  const tdv_geom *geo;
  int64_t step;
  double t;
  tdv_event *list;
  tdv_idx n, cap;
  const tdv_cycles *cycles; /* or NULL */
  const double *cells;      /* elastic cell vertices [2nf], or NULL: Voronoi */
};

tdv_events *tdv_events_alloc(tdv_idx cap, const tdv_cycles *cycles, const tdv_geom *geo,
                             tdv_err *err) {
  tdv_events *ev;
  if (cap < 1 || !geo) {
    TDV_FAIL(err, TDV_EINVAL, "events: capacity %d or NULL geometry", (int)cap);
    return NULL;
  }
  if (!(ev = tdvi_calloc(1, sizeof *ev, "event log", err))) return NULL;
  if (!(ev->list = tdvi_calloc((size_t)cap, sizeof *ev->list, "event log", err))) {
    free(ev);
    return NULL;
  }
  ev->geo = geo;
  ev->cap = cap;
  ev->cycles = cycles;
  return ev;
}

void tdv_events_free(tdv_events *ev) {
  if (!ev) return;
  free(ev->list);
  free(ev);
}

/* The least q of face f in its open T1 cycle: after a flip earlier in this
   stage, its q after that flip (the cycles take a step's flips at its
   end); else the cycle's minimum so far (-1: none). */
static double qmin_of(const tdv_events *ev, tdv_idx f) {
  for (tdv_idx i = ev->n; i-- > 0;) {
    const tdv_event *r = &ev->list[i];
    if (r->face0 == f) return r->q_dca;
    if (r->face1 == f) return r->q_cdb;
  }
  return ev->cycles ? tdv_cycles_open_min(ev->cycles, f) : -1;
}

void tdv_events_start(tdv_events *ev, int64_t step, double t) {
  ev->step = step;
  ev->t = t;
  ev->n = 0;
}

const tdv_event *tdv_events_list(const tdv_events *ev, tdv_idx *n) {
  *n = ev->n;
  return ev->list;
}

static void point(const tdv_mesh *m, tdv_idx v, double p[2]) {
  p[0] = m->x[v];
  p[1] = m->y[v];
}

/* Interior angle at p between q and r, by atan2 of cross and dot (accurate
 * near 0 and pi, where acos is not). */
static double angle_at(const double p[2], const double q[2], const double r[2]) {
  const double ux = q[0] - p[0], uy = q[1] - p[1], vx = r[0] - p[0], vy = r[1] - p[1];
  return atan2(fabs(ux * vy - uy * vx), ux * vx + uy * vy);
}

/* The angle at apex c of triangle (a, b, c), and whether it is the largest
 * of the three (ties count as largest). */
static double apex_angle(const double a[2], const double b[2], const double c[2],
                         int *largest) {
  const double at_c = angle_at(c, a, b), at_a = angle_at(a, b, c), at_b = angle_at(b, c, a);
  *largest = at_c >= at_a && at_c >= at_b;
  return at_c;
}

static tdv_status shape(const tdv_events *ev, const double p[2], const double q[2],
                        const double r[2], double *lq, double *lpsi, tdv_err *err) {
  tdv_ltc l;
  tdv_status st = tdv_ltc_triangle(p, q, r, ev->geo, &l, err);
  if (st != TDV_OK) return st;
  *lq = l.q;
  *lpsi = l.psi;
  return TDV_OK;
}

/* The record opened before the flip of e (tdv_mesh_kite labels). */
static tdv_status before_flip(tdv_events *ev, const tdv_mesh *m, const tdv_fields *f,
                              tdv_idx e, tdv_err *err) {
  tdv_event *r;
  tdv_idx k[4];
  double a[2], b[2], c[2], d[2];
  tdv_status st;
  if (ev->n == ev->cap) { /* a stage with more flips than any before */
    tdv_idx cap = 2 * ev->cap;
    tdv_event *grown = tdvi_alloc_fault() ? NULL : realloc(ev->list, (size_t)cap * sizeof *grown);
    if (!grown) return TDV_FAIL(err, TDV_ENOMEM, "events: log of %d flips", (int)cap);
    ev->list = grown;
    ev->cap = cap;
  }
  if ((st = tdv_mesh_kite(m, e, k, err)) != TDV_OK) return st;
  r = &ev->list[ev->n];
  memset(r, 0, sizeof *r);
  r->step = ev->step;
  r->t = ev->t;
  r->edge = e;
  r->a = k[0];
  r->b = k[1];
  r->c = k[2];
  r->d = k[3];
  r->face0 = m->he_face[2 * e];
  r->face1 = m->he_face[2 * e + 1];
  r->qmin_abc = qmin_of(ev, r->face0);
  r->qmin_bad = qmin_of(ev, r->face1);
  point(m, k[0], a);
  point(m, k[1], b);
  point(m, k[2], c);
  point(m, k[3], d);
  r->length = ev->cells ? tdv_elastic_interface_length(m, ev->cells, e, ev->geo)
                        : tdv_voronoi_interface_length(m, e);
  r->alpha = apex_angle(a, b, c, &r->alpha_largest);
  r->alpha_prime = apex_angle(b, a, d, &r->alpha_prime_largest);
  r->Ta_before = 0.5 * (tdv_fields_active(f, 2 * e) + tdv_fields_active(f, 2 * e + 1));
  r->Tp_before = 0.5 * (f->Tp[2 * e] + f->Tp[2 * e + 1]);
  if ((st = shape(ev, a, b, c, &r->q_abc, &r->psi_abc, err)) != TDV_OK) return st;
  return shape(ev, b, a, d, &r->q_bad, &r->psi_bad, err);
}

/* Completes the open record after the flip: c, d are the new diagonal. */
static tdv_status after_flip(tdv_events *ev, const tdv_mesh *m, const tdv_fields *f,
                             tdv_idx e, tdv_err *err) {
  tdv_event *r = &ev->list[ev->n];
  double a[2], b[2], c[2], d[2], th;
  tdv_status st;
  if (r->edge != e) return TDV_FAIL(err, TDV_EINTERNAL, "events: flip of %d not opened", (int)e);
  point(m, r->a, a);
  point(m, r->b, b);
  point(m, r->c, c);
  point(m, r->d, d);
  if ((st = shape(ev, d, c, a, &r->q_dca, &r->psi_dca, err)) != TDV_OK) return st;
  if ((st = shape(ev, c, d, b, &r->q_cdb, &r->psi_cdb, err)) != TDV_OK) return st;
  th = atan2(c[1] - d[1], c[0] - d[0]);
  r->angle = th < 0 ? th + EVENTS_PI : th >= EVENTS_PI ? th - EVENTS_PI : th;
  r->Ta_after = 0.5 * (tdv_fields_active(f, 2 * e) + tdv_fields_active(f, 2 * e + 1));
  r->Tp_after = 0.5 * (f->Tp[2 * e] + f->Tp[2 * e + 1]);
  if (!isfinite(r->length) || !isfinite(r->Ta_before) || !isfinite(r->Ta_after))
    return TDV_FAIL(err, TDV_ERANGE, "events: flip of edge %d: non-finite length or tension",
                    (int)e);
  ev->n++;
  return TDV_OK;
}

tdv_status tdv_events_observe(void *ctx, const tdv_mesh *m, const tdv_fields *f, tdv_idx e,
                              int before, tdv_err *err) {
  tdv_events *ev = ctx;
  if (!ev || !m || !f) return TDV_FAIL(err, TDV_EINVAL, "events: NULL log, mesh or fields");
  return before ? before_flip(ev, m, f, e, err) : after_flip(ev, m, f, e, err);
}

/* x with %.17g, or nothing for a negative ("none"). */
static int put_optional(char *buf, size_t cap, double x) {
  return x < 0 ? snprintf(buf, cap, ",") : snprintf(buf, cap, ",%.17g", x);
}

const char *tdv_events_header(void) {
  return "step,t,edge,a,b,c,d,face0,face1,length,alpha,alpha_prime,alpha_largest,"
         "alpha_prime_largest,q_abc,psi_abc,q_bad,psi_bad,qmin_abc,qmin_bad,q_dca,psi_dca,"
         "q_cdb,psi_cdb,angle,Ta_before,Tp_before,Ta_after,Tp_after";
}

size_t tdv_events_format(const tdv_event *e, char *buf, size_t cap) {
  size_t n = 0;
  int k = snprintf(buf, cap, "%lld,%.17g,%d,%d,%d,%d,%d,%d,%d,%.17g,%.17g,%.17g,%d,%d,%.17g,%.17g,"
                   "%.17g,%.17g", (long long)e->step, e->t, (int)e->edge, (int)e->a, (int)e->b,
                   (int)e->c, (int)e->d, (int)e->face0, (int)e->face1, e->length, e->alpha,
                   e->alpha_prime, e->alpha_largest, e->alpha_prime_largest, e->q_abc,
                   e->psi_abc, e->q_bad, e->psi_bad);
  if (k < 0 || (size_t)k >= cap) return 0;
  n = (size_t)k;
  k = put_optional(buf + n, cap - n, e->qmin_abc);
  if (k < 0 || (size_t)k >= cap - n) return 0;
  n += (size_t)k;
  k = put_optional(buf + n, cap - n, e->qmin_bad);
  if (k < 0 || (size_t)k >= cap - n) return 0;
  n += (size_t)k;
  k = snprintf(buf + n, cap - n, ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
               e->q_dca, e->psi_dca, e->q_cdb, e->psi_cdb, e->angle, e->Ta_before,
               e->Tp_before, e->Ta_after, e->Tp_after);
  return k > 0 && (size_t)k < cap - n ? n + (size_t)k : 0;
}

void tdv_events_use_cells(tdv_events *ev, const double *cells) { ev->cells = cells; }
