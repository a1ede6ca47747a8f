/*
 * t1.c -- T1 transitions: the flip decision for one kite, the tension
 * handover onto the new edge, and the T1 stage of a step.
 * PAPER: eq:Delaunay, app:passive_tension; reference_code.md §4.
 *
 * Owns the order in which kites flip (an indexed binary heap keyed by the
 * signed interface length, sized once with the workspace) and the handover
 * rule.  Does NOT perform the flip
 * (tdv_mesh_flip does, and refuses what it cannot do), relax the new edge
 * (tension.c), or compute circumcentres (voronoi.c).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "defaults.h"
#include "internal.h"
#include "tdv/tdv_elastic.h"
#include "tdv/tdv_t1.h"
#include "tdv/tdv_voronoi.h"

/* Edges named in the message of a flip cycle (TDV_ENOCONV): enough to see
 * a period-2 or period-3 cycle, short enough for one line. */
#define T1_RECENT 8

/* Default cap on flips per stage, per edge of the mesh (tdv_t1.h).  A Lawson
 * pass from a triangulation with n vertices needs O(n^2) flips in the worst
 * case but a few per edge in practice; the cap only has to stop a cycle. */
#define T1_DEFAULT_FLIPS_PER_EDGE 10

/* ---- one kite ----------------------------------------------------------- */

/* Positions p[0..3] = a, b, c, d of the kite of e (labels of
 * tdv_mesh_flip), after checking that e is an interior edge. */
static tdv_status kite_points(const tdv_mesh *m, tdv_idx e, tdv_idx k[4],
                              double p[4][2], tdv_err *err) {
  if (e < 0 || e >= m->ne)
    return TDV_FAIL(err, TDV_EINVAL, "t1: edge %d outside [0, %d)", (int)e,
                    (int)m->ne);
  if (!tdv_mesh_edge_interior(m, e))
    return TDV_FAIL(err, TDV_EINVAL, "t1: edge %d is on the boundary", (int)e);
  tdv_mesh_kite(m, e, k, NULL);
  for (int i = 0; i < 4; i++) {
    p[i][0] = m->x[k[i]];
    p[i][1] = m->y[k[i]];
  }
  return TDV_OK;
}

tdv_status tdv_t1_incircle(const tdv_mesh *m, tdv_idx e, const tdv_geom *geo,
                           int *sign, tdv_err *err) {
  tdv_idx k[4];
  double p[4][2];
  tdv_status st;
  if (!m || !geo || !geo->incircle || !sign)
    return TDV_FAIL(err, TDV_EINVAL, "t1: NULL mesh, geometry or sign");
  st = kite_points(m, e, k, p, err);
  if (st != TDV_OK) return st;
  *sign = geo->incircle(p[0], p[1], p[2], p[3]);
  return TDV_OK;
}

/* Signed interface length of interior edge e; TDV_ERANGE when it is not
 * finite (a face of the kite degenerate to a segment). */
static tdv_status signed_length(const tdv_mesh *m, tdv_idx e, double *ell,
                                tdv_err *err) {
  *ell = tdv_voronoi_interface_length(m, e);
  if (!isfinite(*ell))
    return TDV_FAIL(err, TDV_ERANGE,
                    "t1: interface length of edge %d is not finite (a face "
                    "of its kite is degenerate)",
                    (int)e);
  return TDV_OK;
}

/* The criterion of tdv_t1.h on interior edge e.  *ell gets the signed
 * length when e flips (the stage orders by it), and is left alone
 * otherwise.  PAPER: eq:Delaunay: with threshold 0 only a strict violation
 * (in-circle +1, alpha + alpha' > pi) flips, so a co-circular kite stays. */
static tdv_status judge(const tdv_mesh *m, tdv_idx e, const tdv_geom *geo,
                        double threshold, int *flips, double *ell,
                        tdv_err *err) {
  tdv_idx k[4];
  double p[4][2];
  tdv_status st = kite_points(m, e, k, p, err);
  if (st != TDV_OK) return st;
  /* Both triangles strictly counter-clockwise (exactly): a flat face has
     no circumcircle, so neither criterion means anything there. */
  if (geo->orient2d(p[0], p[1], p[2]) <= 0 || geo->orient2d(p[1], p[0], p[3]) <= 0)
    return TDV_FAIL(err, TDV_EDEGEN, "t1: the kite of edge %d has a flat or inverted face",
                    (int)e);
  if (threshold == 0.0) {
    int sign = 0;
    st = tdv_t1_incircle(m, e, geo, &sign, err);
    *flips = st == TDV_OK && sign > 0;
    if (st != TDV_OK || !*flips) return st;
    return signed_length(m, e, ell, err);
  }
  st = signed_length(m, e, ell, err);
  *flips = st == TDV_OK && *ell <= threshold;
  return st;
}

static int threshold_ok(double t) { return isfinite(t) && t >= 0.0; }

tdv_status tdv_t1_decide(const tdv_mesh *m, tdv_idx e, const tdv_geom *geo,
                         double threshold, int *flips, tdv_err *err) {
  double ell;
  if (!m || !geo || !geo->incircle || !geo->orient2d || !flips)
    return TDV_FAIL(err, TDV_EINVAL, "t1: NULL mesh, geometry or output");
  if (!threshold_ok(threshold))
    return TDV_FAIL(err, TDV_EINVAL,
                    "t1: threshold %g is not a finite number >= 0", threshold);
  return judge(m, e, geo, threshold, flips, &ell, err);
}

/*
 * Handover (reference_code.md §4.3, PAPER: app:passive_tension).  The four
 * outer half-edges are read on the side INSIDE the kite: next and prev of
 * 2e (in face f0) and of 2e+1 (in face f1).  They keep their ids and values
 * across the flip, so the result is the same before and after it.
 *
 *            c                     Ta(new) = 2 <Ta(n0 p0 n1 p1)>
 *        p0 / \ n0                          - (Ta(2e) + Ta(2e+1)) / 2
 *          / f0\                   T(new)  = |t_c - t_d|
 *         a-2e->b                  Tp(new) = T(new) - Ta(new)
 *          \ f1/
 *        n1 \ / p1
 *            d
 */
tdv_status tdv_t1_handover(const tdv_mesh *m, const tdv_fields *f, tdv_idx e,
                           tdv_handover *out, tdv_err *err) {
  tdv_idx k[4], h0 = 2 * e, h1 = 2 * e + 1, outer[4];
  double p[4][2], sum = 0.0, ta_out, ta_old, ta, total;
  tdv_status st;
  if (!m || !f || !out)
    return TDV_FAIL(err, TDV_EINVAL, "t1: NULL mesh, fields or output");
  if (f->nhe != 2 * m->ne)
    return TDV_FAIL(err, TDV_EINVAL,
                    "t1: fields hold %d half-edges, the mesh has %d",
                    (int)f->nhe, (int)(2 * m->ne));
  st = kite_points(m, e, k, p, err);
  if (st != TDV_OK) return st;
  outer[0] = m->he_next[h0];
  outer[1] = m->he_prev[h0];
  outer[2] = m->he_next[h1];
  outer[3] = m->he_prev[h1];
  for (int i = 0; i < 4; i++) sum += tdv_fields_active(f, outer[i]);
  ta_out = 0.25 * sum;
  ta_old = 0.5 * (tdv_fields_active(f, h0) + tdv_fields_active(f, h1));
  ta = 2.0 * ta_out - ta_old;
  total = hypot(p[2][0] - p[3][0], p[2][1] - p[3][1]);
  if (!isfinite(ta) || !isfinite(total) || !isfinite(total - ta)) /* no nan in messages */
    return TDV_FAIL(err, TDV_ERANGE, "t1: handover of edge %d overflows: %s", (int)e,
                    !isfinite(total) ? "the new edge's length |t_c - t_d|"
                    : !isfinite(ta)  ? "the active tensions of the kite's edges"
                                     : "its passive part T - Ta");
  out->T_total = total;
  out->T_active = ta;
  out->T_passive = total - ta;
  return TDV_OK;
}

tdv_status tdv_t1_apply(tdv_mesh *m, tdv_fields *f, tdv_idx e,
                        const tdv_geom *geo, tdv_err *err) {
  tdv_handover ho;
  /* The new diagonal's length |t_c - t_d| does not depend on the topology,
   * so computing first lets a failure leave everything untouched. */
  tdv_status st = tdv_t1_handover(m, f, e, &ho, err);
  if (st != TDV_OK) return st;
  st = tdv_mesh_flip(m, e, geo, err);
  if (st != TDV_OK) return st;
  f->T[2 * e] = f->T[2 * e + 1] = ho.T_total;
  f->Tp[2 * e] = f->Tp[2 * e + 1] = ho.T_passive;
  return TDV_OK;
}

tdv_t1_opts tdv_t1_opts_default(void) {
  tdv_t1_opts o;
  o.threshold = TDV_DEFAULT_T1_THRESHOLD;
  o.refractory = TDV_DEFAULT_T1_REFRACTORY;
  o.max_flips = 0;
  o.observe = NULL;
  o.observe_ctx = NULL;
  o.cells = NULL;
  return o;
}

/* ---- the stage: an indexed min-heap of candidates ----------------------- */

typedef struct cand {
  double ell; /* signed interface length */
  tdv_idx e;
} cand;

/* Most negative first; ties: lower edge id (tdv_t1.h). */
static int cand_before(cand x, cand y) {
  return x.ell < y.ell || (x.ell == y.ell && x.e < y.e);
}

/* Each edge is in the heap at most once, with its current key (pos[e] its
 * slot, TDV_NONE when absent), so ne slots always suffice: the heap is
 * sized once, with the workspace, and a stage never allocates. */
typedef struct heap {
  cand *a;      /* [ne]; a[0] the first candidate */
  tdv_idx *pos; /* [ne] */
  tdv_idx n;
} heap;

static void heap_place(heap *h, tdv_idx i, cand c) {
  h->a[i] = c;
  h->pos[c.e] = i;
}

/* Move the entry c, destined for slot i, up or down to its place. */
static void heap_sift(heap *h, tdv_idx i, cand c) {
  while (i > 0 && cand_before(c, h->a[(i - 1) / 2])) {
    heap_place(h, i, h->a[(i - 1) / 2]);
    i = (i - 1) / 2;
  }
  for (;;) {
    tdv_idx k = 2 * i + 1;
    if (k >= h->n) break;
    if (k + 1 < h->n && cand_before(h->a[k + 1], h->a[k])) k++;
    if (!cand_before(h->a[k], c)) break;
    heap_place(h, i, h->a[k]);
    i = k;
  }
  heap_place(h, i, c);
}

/* Insert e with key ell, or give it the new key. */
static void heap_set(heap *h, tdv_idx e, double ell) {
  const cand c = {ell, e};
  if (h->pos[e] == TDV_NONE) {
    h->pos[e] = h->n;
    h->a[h->n++] = c;
  }
  heap_sift(h, h->pos[e], c);
}

static void heap_remove(heap *h, tdv_idx e) {
  const tdv_idx i = h->pos[e];
  cand last;
  if (i == TDV_NONE) return;
  h->pos[e] = TDV_NONE;
  last = h->a[--h->n];
  if (i < h->n) heap_sift(h, i, last);
}

static cand heap_pop(heap *h) {
  const cand top = h->a[0];
  heap_remove(h, top.e);
  return top;
}

struct tdv_t1_ws {
  tdv_idx ne;
  unsigned char *refused; /* [ne]: refused by the mesh in this stage */
  heap h;
};

tdv_t1_ws *tdv_t1_ws_alloc(tdv_idx ne, tdv_err *err) {
  tdv_t1_ws *ws;
  if (ne < 1) {
    TDV_FAIL(err, TDV_EINVAL, "t1: workspace for %d edges", (int)ne);
    return NULL;
  }
  ws = tdvi_calloc(1, sizeof *ws, "t1: workspace", err);
  if (!ws) return NULL;
  ws->ne = ne;
  ws->refused = tdvi_calloc((size_t)ne, 1, "t1: refused flags", err);
  ws->h.a = ws->refused ? tdvi_calloc((size_t)ne, sizeof *ws->h.a, "t1: candidate heap", err)
                        : NULL;
  ws->h.pos = ws->h.a ? tdvi_calloc((size_t)ne, sizeof *ws->h.pos, "t1: heap slots", err)
                      : NULL;
  if (!ws->h.pos) {
    tdv_t1_ws_free(ws);
    return NULL;
  }
  for (tdv_idx e = 0; e < ne; e++) ws->h.pos[e] = TDV_NONE;
  return ws;
}

void tdv_t1_ws_free(tdv_t1_ws *ws) {
  if (!ws) return;
  free(ws->refused);
  free(ws->h.a);
  free(ws->h.pos);
  free(ws);
}

typedef struct stage {
  tdv_mesh *m;
  tdv_fields *f;
  const tdv_geom *geo;
  double threshold;
  int refractory;
  int64_t step;
  int64_t *last_flip;      /* [ne] or NULL */
  double *cells;           /* [2nf] elastic cell vertices, or NULL */
  tdv_t1_observer observe; /* or NULL */
  void *observe_ctx;
  unsigned char *refused;  /* [ne]: refused by the mesh in this stage */
  heap *h;                 /* the workspace's candidate heap */
  tdv_idx recent[T1_RECENT]; /* ring of the last flipped edges */
} stage;

/* step - last_flip[e] <= refractory, in unsigned arithmetic so that no
 * difference of two int64 overflows. */
static int is_refractory(const stage *s, tdv_idx e) {
  int64_t last;
  if (!s->last_flip) return 0;
  last = s->last_flip[e];
  if (last == INT64_MIN) return 0;
  if (last >= s->step) return 1;
  return (uint64_t)s->step - (uint64_t)last <= (uint64_t)s->refractory;
}

/* Test edge e: in the heap with its current key when it is a candidate
 * now, out of it otherwise. */
static tdv_status consider(stage *s, tdv_idx e, tdv_err *err) {
  int flips;
  double ell = 0.0;
  tdv_status st;
  if (!tdv_mesh_edge_interior(s->m, e) || s->refused[e] || is_refractory(s, e)) {
    heap_remove(s->h, e);
    return TDV_OK;
  }
  if (s->cells) {
    /* The elastic interface: an in-circle test says nothing of it. */
    ell = tdv_elastic_interface_length(s->m, s->cells, e, s->geo);
    if (!isfinite(ell))
      return TDV_FAIL(err, TDV_ERANGE, "t1: elastic interface of edge %d is not finite", (int)e);
    flips = ell <= s->threshold;
  } else if ((st = judge(s->m, e, s->geo, s->threshold, &flips, &ell, err)) != TDV_OK) {
    return st;
  }
  if (flips)
    heap_set(s->h, e, ell);
  else
    heap_remove(s->h, e);
  return TDV_OK;
}

/* After the flip of e only the faces of e changed, so only e and the four
 * outer kite edges (now next/prev of 2e and 2e+1) have new lengths. */
static tdv_status reconsider(stage *s, tdv_idx e, tdv_err *err) {
  const tdv_idx he[4] = {s->m->he_next[2 * e], s->m->he_prev[2 * e],
                         s->m->he_next[2 * e + 1], s->m->he_prev[2 * e + 1]};
  tdv_status st = consider(s, e, err);
  for (int i = 0; i < 4 && st == TDV_OK; i++)
    st = consider(s, tdv_he_edge(he[i]), err);
  return st;
}

static tdv_status cycle_error(const stage *s, tdv_idx cap, tdv_idx done,
                              tdv_err *err) {
  char list[T1_RECENT * 12] = "";
  size_t used = 0;
  tdv_idx n = done < T1_RECENT ? done : T1_RECENT;
  for (tdv_idx i = done - n; i < done; i++)
    used += (size_t)snprintf(list + used, sizeof list - used, " %d",
                             (int)s->recent[i % T1_RECENT]);
  return TDV_FAIL(err, TDV_ENOCONV,
                  "t1: more than %d flips in one stage (a flip cycle); last "
                  "edges flipped:%s",
                  (int)cap, list);
}

static tdv_status check_stage_args(const tdv_mesh *m, const tdv_fields *f,
                                   const tdv_geom *geo, const tdv_t1_opts *opt,
                                   const int64_t *last_flip,
                                   const tdv_idx *flipped,
                                   tdv_idx flipped_cap, tdv_err *err) {
  if (!m || !geo || !geo->incircle || !geo->orient2d || !opt)
    return TDV_FAIL(err, TDV_EINVAL, "t1: NULL mesh, geometry or options");
  if (opt->cells && !geo->cross_sign)
    return TDV_FAIL(err, TDV_EINVAL, "t1: the elastic criterion needs geo->cross_sign");
  if (!threshold_ok(opt->threshold) || opt->refractory < 0 ||
      opt->max_flips < 0)
    return TDV_FAIL(err, TDV_EINVAL,
                    "t1: bad options (threshold %g, refractory %d, max_flips "
                    "%d)",
                    opt->threshold, opt->refractory, (int)opt->max_flips);
  if (opt->refractory > 0 && !last_flip)
    return TDV_FAIL(err, TDV_EINVAL,
                    "t1: refractory %d needs the last_flip array",
                    opt->refractory);
  if (f && f->nhe != 2 * m->ne)
    return TDV_FAIL(err, TDV_EINVAL,
                    "t1: fields hold %d half-edges, the mesh has %d",
                    (int)f->nhe, (int)(2 * m->ne));
  if (flipped_cap < 0 || (flipped_cap > 0 && !flipped))
    return TDV_FAIL(err, TDV_EINVAL, "t1: bad flipped buffer (cap %d)",
                    (int)flipped_cap);
  return TDV_OK;
}

/* Flip s's candidate c.e (topology only when f is NULL).  A refusal by the
 * mesh marks the edge and counts; anything else is returned. */
static tdv_status flip_one(stage *s, tdv_idx e, tdv_t1_report *rep,
                           tdv_idx *flipped, tdv_idx flipped_cap,
                           tdv_err *err) {
  tdv_err local;
  tdv_status st;
  if (s->observe && (st = s->observe(s->observe_ctx, s->m, s->f, e, 1, err)) != TDV_OK)
    return st;
  st = s->f ? tdv_t1_apply(s->m, s->f, e, s->geo, &local)
            : tdv_mesh_flip(s->m, e, s->geo, &local);
  if (st == TDV_ETOPO || st == TDV_EDEGEN) {
    s->refused[e] = 1;
    rep->refused++;
    return TDV_OK;
  }
  if (st != TDV_OK) {
    if (err) *err = local;
    return st;
  }
  if (rep->flips < flipped_cap) flipped[rep->flips] = e;
  s->recent[rep->flips % T1_RECENT] = e;
  rep->flips++;
  if (s->last_flip) s->last_flip[e] = s->step;
  if (s->cells) tdv_elastic_after_flip(s->m, e, s->cells);
  if (s->observe && (st = s->observe(s->observe_ctx, s->m, s->f, e, 0, err)) != TDV_OK)
    return st;
  return reconsider(s, e, err);
}

tdv_status tdv_t1_stage(tdv_mesh *m, tdv_fields *f, const tdv_geom *geo,
                        const tdv_t1_opts *opt, int64_t step,
                        int64_t *last_flip, tdv_idx *flipped,
                        tdv_idx flipped_cap, tdv_t1_ws *ws, tdv_t1_report *rep,
                        tdv_err *err) {
  tdv_t1_report r = {0, 0};
  tdv_t1_ws *own = NULL;
  stage s;
  tdv_idx cap;
  tdv_status st = check_stage_args(m, f, geo, opt, last_flip, flipped,
                                   flipped_cap, err);
  if (st != TDV_OK) return st;
  if (ws && ws->ne != m->ne)
    return TDV_FAIL(err, TDV_EINVAL, "t1: workspace for %d edges, the mesh has %d",
                    (int)ws->ne, (int)m->ne);
  if (!ws && !(ws = own = tdv_t1_ws_alloc(m->ne, err))) return TDV_ENOMEM;
  cap = opt->max_flips;
  if (cap == 0) {
    int64_t c = (int64_t)T1_DEFAULT_FLIPS_PER_EDGE * m->ne;
    cap = c > INT32_MAX ? INT32_MAX : (tdv_idx)c;
  }
  s.m = m;
  s.f = f;
  s.geo = geo;
  s.threshold = opt->threshold;
  s.refractory = opt->refractory;
  s.step = step;
  s.last_flip = last_flip;
  s.cells = opt->cells;
  s.observe = opt->observe;
  s.observe_ctx = opt->observe_ctx;
  s.h = &ws->h;
  /* A stage that failed may have left candidates behind. */
  while (s.h->n > 0) s.h->pos[s.h->a[--s.h->n].e] = TDV_NONE;
  s.refused = ws->refused;
  memset(s.refused, 0, (size_t)m->ne);
  /* One scan in ascending id seeds the heap; the heap fixes the order. */
  for (tdv_idx e = 0; e < m->ne && st == TDV_OK; e++) st = consider(&s, e, err);
  while (st == TDV_OK && s.h->n > 0) {
    const cand c = heap_pop(s.h);
    if (r.flips == cap) {
      st = cycle_error(&s, cap, r.flips, err);
      break;
    }
    st = flip_one(&s, c.e, &r, flipped, flipped_cap, err);
  }
  tdv_t1_ws_free(own);
  if (rep) *rep = r;
  return st;
}
