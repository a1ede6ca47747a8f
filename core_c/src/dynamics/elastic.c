/*
 * elastic.c -- the elastic model's cell vertices (tdv_elastic.h): the
 * energy as residuals with their analytic Jacobian, assembled directly
 * into the gradient and a Hessian (the Newton Hessian or its positive
 * semidefinite model) in block CSR, and the damped Newton
 * (Levenberg-Marquardt) solve.  PAPER: sec:TDV-model; reference_code.md
 * §5.2.  The linear algebra is the bridge's (geo->ldlt_solve); the
 * cell-level measures built on the same cell lists (centroids, pins,
 * isogonal strain, interfaces) are in elastic_cells.c.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "elastic_internal.h"
#include "internal.h"

/* Levenberg-Marquardt damping d, relative to the largest diagonal entry of
   the model (the stiffest unknown): it starts as an almost undamped
   Newton step, a rejected step raises it tenfold and an accepted one
   lowers it tenfold.  Its floor keeps the model's exact null modes (a
   common translation of a free patch) an eigenvalue d well above the
   bridge's test for a numerically singular matrix (pivot ratio about
   1e-13); past LM_DAMPING_MAX no descent is left to find in double
   arithmetic. */
#define LM_DAMPING_START 1e-8
#define LM_DAMPING_MIN 1e-11
#define LM_DAMPING_MAX 1e8

/* The energy is stationary to round-off when a step changes it by at most
   LM_FLAT relative (a few hundred ulps of a sum of some 10^4 terms) and
   moves no vertex more than LM_FLAT_STEPS x tol: near a soft mode the
   step can stay just above tol while the energy no longer changes. */
#define LM_FLAT 1e-13

/* The Newton Hessian where the factorisation finds it positive definite:
   near the minimum it converges quadratically, the clipped model only
   linearly (the step falling about fivefold an iteration, measured on the
   bench's lattice).  Where it is indefinite (mostly in the first
   iteration after flips) the model takes over until a step is ten times
   shorter than the smaller of the last step and NEWTON_RETRY (tension
   units): 20 % fewer factorisations than the model alone on the bench.
   The model takes over once a solve: found indefinite again, the Newton
   Hessian is damped until K + dI is positive definite.  Falling back each
   time made the threshold a tenth of the last step again and again, and a
   pinned 912-cell solve whose minimum lies along a direction of negative
   curvature then crept along it in model steps of 5e-6 for 1000
   iterations (bench/pinned_walls.sh, seed 1, step 152); the damped Newton
   step follows that direction and converges. */
#define NEWTON_RETRY 1e-1
#define LM_FLAT_STEPS 100

tdv_elastic_opts tdv_elastic_opts_default(void) {
  tdv_elastic_opts o;
  o.mu = 1.0;
  o.lambda = 1.0;
  o.iso = 0.0;
  o.iso_angle = 0.0;
  o.angle_penalty = 1000.0;
  o.eps_shape = 1e-3;
  o.eps_angle = 1e-3;
  o.ring_modulus = 0.2;
  o.boundary_modulus = 2.0;
  o.walls = TDV_WALLS_NONE;
  o.wall_position = 0.0;
  o.wall_weight = 5000.0;
  o.tol = 1e-6;
  o.max_iter = 1000;
  return o;
}

static int nonneg(double v) { return isfinite(v) && v >= 0.0; }

tdv_status tdv_elastic_opts_check(const tdv_elastic_opts *o, tdv_err *err) {
  if (!o) return TDV_FAIL(err, TDV_EINVAL, "elastic: NULL options");
  if (!nonneg(o->mu) || !nonneg(o->lambda) || !nonneg(o->angle_penalty) ||
      !nonneg(o->ring_modulus) || !nonneg(o->boundary_modulus) || !nonneg(o->wall_weight) ||
      !nonneg(o->wall_position))
    return TDV_FAIL(err, TDV_EINVAL,
                    "elastic: moduli, penalties and wall position must be finite and >= 0");
  if (!(fabs(o->iso) < 1.0) || !isfinite(o->iso_angle))
    return TDV_FAIL(err, TDV_EINVAL, "elastic: iso %g not in (-1, 1) or angle not finite",
                    o->iso);
  if (!(o->eps_shape > 0) || !(o->eps_angle > 0) || !isfinite(o->eps_shape) ||
      !isfinite(o->eps_angle))
    return TDV_FAIL(err, TDV_EINVAL, "elastic: mollifiers must be finite and > 0");
  if (o->walls < TDV_WALLS_NONE || o->walls > TDV_WALLS_PINNED)
    return TDV_FAIL(err, TDV_EINVAL, "elastic: walls %d", o->walls);
  if (!(o->tol > 0) || !isfinite(o->tol) || o->max_iter < 1)
    return TDV_FAIL(err, TDV_EINVAL, "elastic: tol %g, max_iter %d", o->tol, o->max_iter);
  return TDV_OK;
}

/* Room for the model's blocks and a cell's local Jacobian, from the mesh
   sizes alone (a workspace may be made before its mesh holds a topology:
   a resumed run).  A cell of n faces couples n^2 pairs, and the sum of
   n^2 over the cells is at most the sum of the squared valences, which is
   2 ne times the valence-weighted mean valence: about 6.2 in a tissue,
   room up to 8 with BLOCKS_PER_EDGE.  The local Jacobian: LOCAL_FACES
   faces (a cell of a disordered tissue has 3 to about 12).  Reallocated,
   with a quarter to spare, only when a topology needs more. */
#define BLOCKS_PER_EDGE 16
#define LOCAL_FACES 32

static tdv_status reserve(tdv_elastic_ws *ws, size_t blocks, size_t faces, tdv_err *err) {
  if (blocks > ws->cap_blk) {
    const size_t cap = blocks + blocks / 4;
    free(ws->blk_col);
    free(ws->cell_pos);
    free(ws->K);
    free(ws->Kd);
    ws->cap_blk = 0;
    ws->blk_col = tdvi_calloc(cap, sizeof *ws->blk_col, "elastic model", err);
    ws->cell_pos = ws->blk_col ? tdvi_calloc(cap, sizeof *ws->cell_pos, "elastic model", err) : NULL;
    ws->K = ws->cell_pos ? tdvi_calloc(4 * cap, sizeof *ws->K, "elastic model", err) : NULL;
    ws->Kd = ws->K ? tdvi_calloc(4 * cap, sizeof *ws->Kd, "elastic model", err) : NULL;
    if (!ws->Kd) return TDV_ENOMEM;
    ws->cap_blk = cap;
  }
  if (faces > ws->cap_local) {
    const size_t cap = faces + faces / 4;
    free(ws->local);
    ws->cap_local = 0;
    ws->local = tdvi_calloc(8 * cap, sizeof *ws->local, "elastic model", err);
    if (!ws->local) return TDV_ENOMEM;
    ws->cap_local = cap;
  }
  return TDV_OK;
}

/* The complete cells of m: their faces, vertices and the cell of each
   vertex; *blocks = sum of n^2, *most = the largest n. */
static void list_cells(tdv_elastic_ws *ws, const tdv_mesh *m, size_t *blocks, size_t *most) {
  tdv_idx k = 0, nc = 0;
  *blocks = *most = 0;
  for (tdv_idx v = 0; v < m->nv; v++) {
    tdv_idx n;
    ws->cell_of[v] = TDV_NONE;
    if (tdv_mesh_vertex_boundary(m, v)) continue;
    ws->cell_start[nc] = k;
    n = tdvi_elastic_cell_faces(m, v, ws->cell_faces + k);
    ws->cell_vertex[nc] = v;
    ws->cell_of[v] = nc;
    *blocks += (size_t)n * (size_t)n;
    if ((size_t)n > *most) *most = (size_t)n;
    k += n;
    nc++;
  }
  ws->cell_start[nc] = k;
  ws->ncell = nc;
}

tdv_elastic_ws *tdv_elastic_ws_alloc(const tdv_mesh *m, tdv_err *err) {
  tdv_elastic_ws *ws;
  size_t nv, ne, nf;
  if (!m) {
    TDV_FAIL(err, TDV_EINVAL, "elastic: NULL mesh");
    return NULL;
  }
  nv = (size_t)m->nv;
  ne = (size_t)m->ne;
  nf = (size_t)m->nf;
  ws = tdvi_calloc(1, sizeof *ws, "elastic workspace", err);
  if (!ws) return NULL;
  ws->nv = m->nv;
  ws->ne = m->ne;
  ws->nf = m->nf;
  /* A cell lists each of its faces once: at most 3 nf entries.
     Residuals: 4 per cell, 2 per walled cell, 3 per edge. */
  ws->cap_res = 6 * nv + 3 * ne;
  ws->cell_start = tdvi_calloc(nv + 1, sizeof *ws->cell_start, "elastic cells", err);
  ws->cell_faces = ws->cell_start ? tdvi_calloc(3 * nf, sizeof *ws->cell_faces, "elastic cells", err) : NULL;
  ws->cell_vertex = ws->cell_faces ? tdvi_calloc(nv, sizeof *ws->cell_vertex, "elastic cells", err) : NULL;
  ws->cell_of = ws->cell_vertex ? tdvi_calloc(nv, sizeof *ws->cell_of, "elastic cells", err) : NULL;
  ws->cell_weight = ws->cell_of ? tdvi_calloc(nv, sizeof *ws->cell_weight, "elastic cells", err) : NULL;
  ws->unknown = ws->cell_weight ? tdvi_calloc(nf, sizeof *ws->unknown, "elastic unknowns", err) : NULL;
  ws->res = ws->unknown ? tdvi_calloc(ws->cap_res, sizeof *ws->res, "elastic residuals", err) : NULL;
  ws->blk_ptr = ws->res ? tdvi_calloc(nf + 1, sizeof *ws->blk_ptr, "elastic model", err) : NULL;
  ws->diag_pos = ws->blk_ptr ? tdvi_calloc(nf, sizeof *ws->diag_pos, "elastic model", err) : NULL;
  ws->edge_pos = ws->diag_pos ? tdvi_calloc(4 * ne, sizeof *ws->edge_pos, "elastic model", err) : NULL;
  ws->grad = ws->edge_pos ? tdvi_calloc(2 * nf, sizeof *ws->grad, "elastic gradient", err) : NULL;
  ws->trial = ws->grad ? tdvi_calloc(2 * nf, sizeof *ws->trial, "elastic trial", err) : NULL;
  ws->dx = ws->trial ? tdvi_calloc(2 * nf, sizeof *ws->dx, "elastic step", err) : NULL;
  ws->rhs = ws->dx ? tdvi_calloc(2 * nf, sizeof *ws->rhs, "elastic rhs", err) : NULL;
  if (!ws->rhs || reserve(ws, BLOCKS_PER_EDGE * ne, LOCAL_FACES, err) != TDV_OK) {
    tdv_elastic_ws_free(ws);
    return NULL;
  }
  return ws;
}

void tdv_elastic_ws_free(tdv_elastic_ws *ws) {
  if (!ws) return;
  if (ws->ldlt) ws->ldlt_free(ws->ldlt);
  free(ws->cell_start);
  free(ws->cell_faces);
  free(ws->cell_vertex);
  free(ws->cell_of);
  free(ws->cell_weight);
  free(ws->unknown);
  free(ws->res);
  free(ws->blk_ptr);
  free(ws->blk_col);
  free(ws->diag_pos);
  free(ws->cell_pos);
  free(ws->edge_pos);
  free(ws->K);
  free(ws->Kd);
  free(ws->grad);
  free(ws->local);
  free(ws->trial);
  free(ws->dx);
  free(ws->rhs);
  free(ws);
}

/* ---- the cells of the current topology --------------------------------- */

/* The block (u, w) of the pattern: present by construction. */
static int32_t block(const tdv_elastic_ws *ws, int32_t u, int32_t w) {
  int32_t lo = ws->blk_ptr[u], hi = ws->blk_ptr[u + 1] - 1;
  while (lo < hi) {
    const int32_t mid = lo + (hi - lo) / 2;
    if (ws->blk_col[mid] < w)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

/* The model's pattern: block row u (face f) holds the unknowns of the
   faces of the cells of f's vertices, ascending; then the blocks of each
   cell's pairs and of each interface. */
static void pattern(tdv_elastic_ws *ws, const tdv_mesh *m) {
  int32_t nb = 0;
  size_t off = 0;
  for (tdv_idx f = 0; f < m->nf; f++) {
    const int32_t u = ws->unknown[f], start = nb;
    tdv_idx h = m->face_he[f];
    if (u == TDV_NONE) continue;
    ws->blk_ptr[u] = nb;
    for (int j = 0; j < 3; j++, h = m->he_next[h]) {
      const tdv_idx c = ws->cell_of[m->he_orig[h]];
      if (c == TDV_NONE) continue;
      for (tdv_idx k = ws->cell_start[c]; k < ws->cell_start[c + 1]; k++) {
        const int32_t w = ws->unknown[ws->cell_faces[k]];
        int32_t at = nb;
        while (at > start && ws->blk_col[at - 1] > w) at--;
        if (at > start && ws->blk_col[at - 1] == w) continue;
        memmove(ws->blk_col + at + 1, ws->blk_col + at, (size_t)(nb - at) * sizeof *ws->blk_col);
        ws->blk_col[at] = w;
        nb++;
      }
    }
  }
  ws->blk_ptr[ws->nunknown] = nb;
  for (int32_t u = 0; u < ws->nunknown; u++) ws->diag_pos[u] = block(ws, u, u);
  for (tdv_idx i = 0; i < ws->ncell; i++) {
    const tdv_idx *cf = ws->cell_faces + ws->cell_start[i];
    const tdv_idx n = ws->cell_start[i + 1] - ws->cell_start[i];
    for (tdv_idx a = 0; a < n; a++)
      for (tdv_idx b = 0; b < n; b++)
        ws->cell_pos[off + (size_t)(a * n + b)] = block(ws, ws->unknown[cf[a]], ws->unknown[cf[b]]);
    off += (size_t)n * (size_t)n;
  }
  for (tdv_idx e = 0; e < m->ne; e++)
    if (tdvi_elastic_cell_interface(m, e)) {
      const int32_t uf = ws->unknown[m->he_face[2 * e]], ug = ws->unknown[m->he_face[2 * e + 1]];
      ws->edge_pos[4 * e] = block(ws, uf, uf);
      ws->edge_pos[4 * e + 1] = block(ws, uf, ug);
      ws->edge_pos[4 * e + 2] = block(ws, ug, uf);
      ws->edge_pos[4 * e + 3] = block(ws, ug, ug);
    }
}

/* Cell lists, weights, the unknowns and the model's pattern of p's mesh
   (its topology may have changed since the last call: flips). */
static tdv_status setup(tdv_elastic_ws *ws, const tdv_elastic_problem *p, tdv_err *err) {
  const tdv_mesh *m = p->m;
  const tdv_elastic_opts *o = p->opt;
  size_t blocks, most;
  tdv_status st;
  if (!ws || !p || !m || !o) return TDV_FAIL(err, TDV_EINVAL, "elastic: NULL argument");
  if (m->nv != ws->nv || m->ne != ws->ne || m->nf != ws->nf)
    return TDV_FAIL(err, TDV_EINVAL, "elastic: workspace for another mesh size");
  if ((st = tdv_elastic_opts_check(o, err)) != TDV_OK) return st;
  list_cells(ws, m, &blocks, &most);
  for (tdv_idx f = 0; f < m->nf; f++) ws->unknown[f] = TDV_NONE;
  for (tdv_idx i = 0; i < ws->ncell; i++) {
    int ring = 0, boundary = 0;
    for (tdv_idx k = ws->cell_start[i]; k < ws->cell_start[i + 1]; k++) {
      tdv_idx fi = ws->cell_faces[k], h = m->face_he[fi];
      ring |= p->ring && p->ring[fi];
      for (int j = 0; j < 3; j++, h = m->he_next[h])
        boundary |= tdv_mesh_vertex_boundary(m, m->he_orig[h]);
      ws->unknown[fi] = 0;
    }
    ws->cell_weight[i] = (ring ? o->ring_modulus : 1.0) * (boundary ? o->boundary_modulus : 1.0);
  }
  ws->nunknown = 0;
  for (tdv_idx f = 0; f < m->nf; f++)
    if (ws->unknown[f] == 0) ws->unknown[f] = ws->nunknown++;
  ws->ninterior = 0;
  for (tdv_idx e = 0; e < m->ne; e++) ws->ninterior += tdvi_elastic_cell_interface(m, e);
  if (ws->ncell == 0 || ws->ninterior == 0)
    return TDV_FAIL(err, TDV_EDEGEN, "elastic: %d complete cells, %d interior edges",
                    (int)ws->ncell, (int)ws->ninterior);
  if ((st = reserve(ws, blocks, most, err)) != TDV_OK) return st;
  pattern(ws, m);
  return TDV_OK;
}

/* ---- residuals, gradient and Hessian model ------------------------------ */

enum {
  ASSEMBLE_RESIDUALS = 0, /* the residuals alone */
  ASSEMBLE_MODEL = 1,     /* also g and K, curvature blocks clipped (PSD) */
  ASSEMBLE_NEWTON = 2     /* also g and K, curvature blocks as they are */
};

typedef struct assembly {
  tdv_elastic_ws *ws;
  size_t nres;
  int mode; /* ASSEMBLE_* */
} assembly;

static size_t add_residual(assembly *a, double value) {
  a->ws->res[a->nres] = value;
  return a->nres++;
}

/* nrow residuals rho over n faces with their Jacobian J[nrow][n][2]: g +=
   J^T rho, K += J^T J into the blocks pos[n x n] of the faces' pairs.
   Block (a, b) and (b, a) sum the same products in the same order: K is
   exactly symmetric. */
static void add_rows(assembly *a, int nrow, tdv_idx n, const tdv_idx *faces, const int32_t *pos,
                     const double *J, const double *rho) {
  tdv_elastic_ws *ws = a->ws;
  for (tdv_idx i = 0; i < n; i++) {
    const int32_t u = ws->unknown[faces[i]];
    for (int q = 0; q < 2; q++) {
      double s = 0.0;
      for (int k = 0; k < nrow; k++) s += J[(k * n + i) * 2 + q] * rho[k];
      ws->grad[2 * u + q] += s;
    }
    for (tdv_idx j = 0; j < n; j++) {
      double *blk = ws->K + 4 * (size_t)pos[i * n + j];
      for (int q = 0; q < 2; q++)
        for (int t = 0; t < 2; t++) {
          double s = 0.0;
          for (int k = 0; k < nrow; k++) s += J[(k * n + i) * 2 + q] * J[(k * n + j) * 2 + t];
          blk[2 * q + t] += s;
        }
    }
  }
}

/* The second-order part of a block, sum_k rho_k d^2 rho_k / dl^2 = B
   (xx, xy, yy) for l = r_plus - r_minus, into the blocks (plus, plus),
   (plus, minus), (minus, plus), (minus, minus) at pp, pm, mp, mm: B as it
   is (ASSEMBLE_NEWTON: J^T J + B, the Newton Hessian), or with its
   negative eigenvalues dropped (ASSEMBLE_MODEL: a positive semidefinite
   Newton model; the gradient is unchanged). */
static void add_curvature(assembly *a, const double B[3], int32_t pp, int32_t pm, int32_t mp,
                          int32_t mm) {
  double C[3] = {B[0], B[1], B[2]};
  int32_t at[4] = {pp, pm, mp, mm};
  if (a->mode == ASSEMBLE_RESIDUALS) return;
  if (a->mode == ASSEMBLE_MODEL) {
    const double mean = 0.5 * (B[0] + B[2]), rad = hypot(0.5 * (B[0] - B[2]), B[1]);
    if (!(mean + rad > 0)) {
      C[0] = C[1] = C[2] = 0.0;
    } else if (mean - rad < 0) { /* one positive eigenvalue: lam v v^T */
      const double th = 0.5 * atan2(2 * B[1], B[0] - B[2]), c = cos(th), s = sin(th);
      const double lam = mean + rad;
      C[0] = lam * c * c;
      C[1] = lam * c * s;
      C[2] = lam * s * s;
    }
  }
  for (int k = 0; k < 4; k++) {
    double *blk = a->ws->K + 4 * (size_t)at[k];
    const double sign = k == 0 || k == 3 ? 1.0 : -1.0;
    blk[0] += sign * C[0];
    blk[1] += sign * C[1];
    blk[2] += sign * C[1];
    blk[3] += sign * C[2];
  }
}

/* S0 as (xx, xy, yy). */
static void rest_shape(const tdv_elastic_opts *o, double s0[3]) {
  const double c = cos(o->iso_angle), s = sin(o->iso_angle), lx = sqrt(3.0) * (1 - o->iso),
               ly = sqrt(3.0) * (1 + o->iso);
  s0[0] = c * c * lx + s * s * ly;
  s0[1] = c * s * (lx - ly);
  s0[2] = s * s * lx + c * c * ly;
}

/* Wall residuals of cell i's centroid c (the vertex mean of its n faces:
   dc/dr_f = 1/n), pos its blocks. */
static void wall_terms(assembly *a, const tdv_elastic_problem *p, tdv_idx i, const double c[2],
                       const int32_t *pos) {
  tdv_elastic_ws *ws = a->ws;
  const tdv_elastic_opts *o = p->opt;
  const tdv_idx *cf = ws->cell_faces + ws->cell_start[i];
  const tdv_idx n = ws->cell_start[i + 1] - ws->cell_start[i], v = ws->cell_vertex[i];
  const double sw = sqrt(o->wall_weight), dn = sw / (double)n;
  double *J = ws->local;
  size_t row;
  int nrow;
  if (o->walls == TDV_WALLS_SLIP_Y) {
    const double y = c[1], beyond = y > o->wall_position    ? y - o->wall_position
                                    : y < -o->wall_position ? y + o->wall_position
                                                            : 0.0;
    if (beyond == 0.0) return;
    row = add_residual(a, sw * beyond);
    nrow = 1;
    for (tdv_idx j = 0; j < n; j++) {
      J[2 * j] = 0.0;
      J[2 * j + 1] = dn;
    }
  } else if (o->walls == TDV_WALLS_PINNED && p->pins && isfinite(p->pins[2 * v])) {
    row = add_residual(a, sw * (c[0] - p->pins[2 * v]));
    add_residual(a, sw * (c[1] - p->pins[2 * v + 1]));
    nrow = 2;
    for (tdv_idx j = 0; j < n; j++) {
      J[2 * j] = dn;
      J[2 * j + 1] = 0.0;
      J[2 * (n + j)] = 0.0;
      J[2 * (n + j) + 1] = dn;
    }
  } else {
    return;
  }
  if (a->mode != ASSEMBLE_RESIDUALS) add_rows(a, nrow, n, cf, pos, J, ws->res + row);
}

/* Shape residuals of cell i (and the wall residuals of its centroid), pos
   its blocks. */
static void cell_terms(assembly *a, const tdv_elastic_problem *p, const double *r, tdv_idx i,
                       const double s0[3], const int32_t *pos) {
  tdv_elastic_ws *ws = a->ws;
  const tdv_elastic_opts *o = p->opt;
  const tdv_idx *cf = ws->cell_faces + ws->cell_start[i];
  const tdv_idx n = ws->cell_start[i + 1] - ws->cell_start[i];
  const double eps2 = o->eps_shape * o->eps_shape, w = ws->cell_weight[i];
  const double cxx = sqrt(w * o->mu), cxy = sqrt(2 * w * o->mu), cb = sqrt(w * o->lambda);
  double S[3] = {0, 0, 0}, c[2] = {0, 0};
  size_t row;
  for (tdv_idx j = 0; j < n; j++) {
    const tdv_idx f0 = cf[j], f1 = cf[(j + 1) % n];
    const double lx = r[2 * f1] - r[2 * f0], ly = r[2 * f1 + 1] - r[2 * f0 + 1];
    const double g = 1.0 / sqrt(lx * lx + ly * ly + eps2);
    S[0] += lx * lx * g;
    S[1] += lx * ly * g;
    S[2] += ly * ly * g;
    c[0] += r[2 * f0];
    c[1] += r[2 * f0 + 1];
  }
  row = add_residual(a, cxx * (S[0] - s0[0]));
  add_residual(a, cxx * (S[2] - s0[2]));
  add_residual(a, cxy * (S[1] - s0[1]));
  add_residual(a, cb * (S[0] + S[2] - s0[0] - s0[2]));
  if (a->mode != ASSEMBLE_RESIDUALS) {
    const double *rho = ws->res + row;
    /* sum_k rho_k d^2 rho_k = d^2 (g l^T W l) per polygon edge */
    const double Wxx = rho[0] * cxx + rho[3] * cb, Wyy = rho[1] * cxx + rho[3] * cb,
                 Wxy = 0.5 * rho[2] * cxy;
    double *J = ws->local; /* [4][n][2] */
    memset(J, 0, 8 * (size_t)n * sizeof *J);
    for (tdv_idx j = 0; j < n; j++) {
      const tdv_idx j1 = (j + 1) % n, f0 = cf[j], f1 = cf[j1];
      const double lx = r[2 * f1] - r[2 * f0], ly = r[2 * f1 + 1] - r[2 * f0 + 1];
      const double g = 1.0 / sqrt(lx * lx + ly * ly + eps2), g3 = g * g * g, g5 = g3 * g * g;
      const double Wl[2] = {Wxx * lx + Wxy * ly, Wxy * lx + Wyy * ly};
      const double q = lx * Wl[0] + ly * Wl[1];
      /* 2 W g - 2 g^3 (W l l^T + l l^T W) + q (-g^3 I + 3 g^5 l l^T) */
      const double B[3] = {2 * Wxx * g - 4 * g3 * Wl[0] * lx + q * (-g3 + 3 * g5 * lx * lx),
                           2 * Wxy * g - 2 * g3 * (Wl[0] * ly + Wl[1] * lx) + 3 * q * g5 * lx * ly,
                           2 * Wyy * g - 4 * g3 * Wl[1] * ly + q * (-g3 + 3 * g5 * ly * ly)};
      /* d(S_xx, S_yy, S_xy)/d(l_x, l_y) of l l^T g, g = (|l|^2 + eps^2)^(-1/2) */
      const double d[3][2] = {{2 * lx * g - lx * lx * lx * g3, -lx * lx * ly * g3},
                              {-lx * ly * ly * g3, 2 * ly * g - ly * ly * ly * g3},
                              {ly * g - lx * lx * ly * g3, lx * g - lx * ly * ly * g3}};
      add_curvature(a, B, pos[j1 * n + j1], pos[j1 * n + j], pos[j * n + j1], pos[j * n + j]);
      for (int t = 0; t < 2; t++) {
        const double dr[4] = {cxx * d[0][t], cxx * d[1][t], cxy * d[2][t],
                              cb * (d[0][t] + d[1][t])};
        for (int k = 0; k < 4; k++) {
          J[(k * n + j1) * 2 + t] += dr[k];
          J[(k * n + j) * 2 + t] -= dr[k];
        }
      }
    }
    add_rows(a, 4, n, cf, pos, J, rho);
  }
  if (o->walls == TDV_WALLS_NONE) return;
  c[0] /= (double)n;
  c[1] /= (double)n;
  wall_terms(a, p, i, c, pos);
}

/* Angle residuals of interior edge e. */
static void edge_terms(assembly *a, const tdv_elastic_problem *p, const double *r, tdv_idx e,
                       double coef) {
  const tdv_mesh *m = p->m;
  const tdv_idx f = m->he_face[2 * e], g = m->he_face[2 * e + 1];
  const tdv_idx va = m->he_orig[2 * e], vb = m->he_orig[2 * e + 1];
  const double dx = m->x[vb] - m->x[va], dy = m->y[vb] - m->y[va], L = hypot(dx, dy);
  const double tx = dy / L, ty = -dx / L;
  const double ux = r[2 * g] - r[2 * f], uy = r[2 * g + 1] - r[2 * f + 1];
  const double e1 = p->opt->eps_angle, h = 1.0 / sqrt(ux * ux + uy * uy + e1 * e1), h3 = h * h * h;
  const size_t row = add_residual(a, coef * (ux * h - tx));
  const int32_t *pos = a->ws->edge_pos + 4 * (size_t)e;
  add_residual(a, coef * (uy * h - ty));
  add_residual(a, coef * e1 * h);
  if (a->mode == ASSEMBLE_RESIDUALS) return;
  {
    /* sum_k rho_k d^2 rho_k / du^2 with v = e - t:
       coef^2 [-h^3 (v u^T + u v^T) + (v.u + eps1^2 h) (-h^3 I + 3 h^5 u u^T)] */
    const double vx = ux * h - tx, vy = uy * h - ty, c2 = coef * coef;
    const double s2 = vx * ux + vy * uy + e1 * e1 * h, h5 = h3 * h * h;
    const double B[3] = {c2 * (-2 * h3 * vx * ux + s2 * (-h3 + 3 * h5 * ux * ux)),
                         c2 * (-h3 * (vx * uy + ux * vy) + s2 * 3 * h5 * ux * uy),
                         c2 * (-2 * h3 * vy * uy + s2 * (-h3 + 3 * h5 * uy * uy))};
    add_curvature(a, B, pos[3], pos[2], pos[1], pos[0]);
  }
  {
    /* d(e_x, e_y, eps1 h)/d(u_x, u_y); u = r_g - r_f; J[3][f, g][2] */
    const double d[3][2] = {{h - ux * ux * h3, -ux * uy * h3},
                            {-ux * uy * h3, h - uy * uy * h3},
                            {-e1 * ux * h3, -e1 * uy * h3}};
    const tdv_idx faces[2] = {f, g};
    double J[12];
    for (int k = 0; k < 3; k++)
      for (int q = 0; q < 2; q++) {
        J[(k * 2) * 2 + q] = -coef * d[k][q];
        J[(k * 2 + 1) * 2 + q] = coef * d[k][q];
      }
    add_rows(a, 3, 2, faces, pos, J, a->ws->res + row);
  }
}

/* Residuals at r (and with a mode above ASSEMBLE_RESIDUALS g and K);
   *F = sum of squares. */
static tdv_status assemble(tdv_elastic_ws *ws, const tdv_elastic_problem *p, const double *r,
                           int mode, double *F, tdv_err *err) {
  assembly a = {ws, 0, mode};
  const double coef = sqrt(0.5 * p->opt->angle_penalty * (double)ws->ncell / (double)ws->ninterior);
  double s0[3], sum = 0.0;
  size_t off = 0;
  if (mode != ASSEMBLE_RESIDUALS) {
    memset(ws->K, 0, 4 * (size_t)ws->blk_ptr[ws->nunknown] * sizeof *ws->K);
    memset(ws->grad, 0, 2 * (size_t)ws->nunknown * sizeof *ws->grad);
  }
  rest_shape(p->opt, s0);
  for (tdv_idx i = 0; i < ws->ncell; i++) {
    const size_t n = (size_t)(ws->cell_start[i + 1] - ws->cell_start[i]);
    cell_terms(&a, p, r, i, s0, ws->cell_pos + off);
    off += n * n;
  }
  for (tdv_idx e = 0; e < p->m->ne; e++)
    if (tdvi_elastic_cell_interface(p->m, e)) edge_terms(&a, p, r, e, coef);
  for (size_t k = 0; k < a.nres; k++) sum += ws->res[k] * ws->res[k];
  if (!isfinite(sum)) {
    for (tdv_idx f = 0; f < p->m->nf; f++)
      if (!isfinite(r[2 * f]) || !isfinite(r[2 * f + 1]))
        return TDV_FAIL(err, TDV_ERANGE, "elastic: cell vertex of face %d is not finite", (int)f);
    return TDV_FAIL(err, TDV_ERANGE, "elastic: energy not finite (a collapsed tension edge)");
  }
  ws->nres = a.nres;
  *F = sum;
  return TDV_OK;
}

tdv_status tdv_elastic_energy(tdv_elastic_ws *ws, const tdv_elastic_problem *p, const double *r,
                              double *E, double *grad, tdv_err *err) {
  double F;
  tdv_status st = r && E ? setup(ws, p, err) : TDV_FAIL(err, TDV_EINVAL, "elastic: NULL argument");
  if (st == TDV_OK) st = assemble(ws, p, r, grad ? ASSEMBLE_MODEL : ASSEMBLE_RESIDUALS, &F, err);
  if (st != TDV_OK) return st;
  *E = F / (double)ws->ncell;
  if (grad) {
    /* dE/dr = 2 J^T rho / Nc */
    for (int32_t j = 0; j < 2 * ws->nunknown; j++)
      ws->dx[j] = 2.0 * ws->grad[j] / (double)ws->ncell;
    memset(grad, 0, 2 * (size_t)p->m->nf * sizeof *grad);
    tdvi_elastic_scatter(ws, p->m, ws->dx, grad);
  }
  return TDV_OK;
}

tdv_status tdv_elastic_residuals(tdv_elastic_ws *ws, const tdv_elastic_problem *p,
                                 const double *r, double *res, size_t cap, size_t *n,
                                 tdv_idx *ncell, tdv_err *err) {
  double F;
  tdv_status st = r && res && n && ncell ? setup(ws, p, err)
                                         : TDV_FAIL(err, TDV_EINVAL, "elastic: NULL argument");
  if (st == TDV_OK) st = assemble(ws, p, r, ASSEMBLE_RESIDUALS, &F, err);
  if (st != TDV_OK) return st;
  *n = ws->nres;
  *ncell = ws->ncell;
  if (ws->nres > cap)
    return TDV_FAIL(err, TDV_ERANGE, "elastic: %zu residuals, room for %zu", ws->nres, cap);
  memcpy(res, ws->res, ws->nres * sizeof *res);
  return TDV_OK;
}

tdv_status tdv_elastic_hessian_apply(tdv_elastic_ws *ws, const tdv_elastic_problem *p,
                                     const double *r, int exact, const double *v, double *Hv,
                                     tdv_err *err) {
  double F;
  tdv_status st = r && v && Hv ? setup(ws, p, err)
                               : TDV_FAIL(err, TDV_EINVAL, "elastic: NULL argument");
  if (st == TDV_OK) st = assemble(ws, p, r, exact ? ASSEMBLE_NEWTON : ASSEMBLE_MODEL, &F, err);
  if (st != TDV_OK) return st;
  /* 2 K v / Nc, K block row by block row */
  tdvi_elastic_gather(ws, p->m, v, ws->trial);
  for (int32_t u = 0; u < ws->nunknown; u++) {
    double y[2] = {0.0, 0.0};
    for (int32_t k = ws->blk_ptr[u]; k < ws->blk_ptr[u + 1]; k++) {
      const double *blk = ws->K + 4 * (size_t)k, *x = ws->trial + 2 * ws->blk_col[k];
      y[0] += blk[0] * x[0] + blk[1] * x[1];
      y[1] += blk[2] * x[0] + blk[3] * x[1];
    }
    ws->dx[2 * u] = 2.0 * y[0] / (double)ws->ncell;
    ws->dx[2 * u + 1] = 2.0 * y[1] / (double)ws->ncell;
  }
  memset(Hv, 0, 2 * (size_t)p->m->nf * sizeof *Hv);
  tdvi_elastic_scatter(ws, p->m, ws->dx, Hv);
  return TDV_OK;
}

/* ---- the solve ---------------------------------------------------------- */

/* The largest diagonal entry of K. */
static double largest_diagonal(const tdv_elastic_ws *ws) {
  double big = 0.0;
  for (int32_t u = 0; u < ws->nunknown; u++) {
    const double *blk = ws->K + 4 * (size_t)ws->diag_pos[u];
    big = fmax(big, fmax(blk[0], blk[3]));
  }
  return big > 0 ? big : 1.0;
}

/* dx = -(K + d I)^-1 g by the bridge's factorisation.  TDV_EDEGEN: the
   damped model was found not positive definite (round-off along a null
   mode at a small d). */
static tdv_status newton_step(tdv_elastic_ws *ws, const tdv_geom *geo, double d, tdv_err *err) {
  const size_t nb = (size_t)ws->blk_ptr[ws->nunknown];
  memcpy(ws->Kd, ws->K, 4 * nb * sizeof *ws->Kd);
  for (int32_t u = 0; u < ws->nunknown; u++) {
    double *blk = ws->Kd + 4 * (size_t)ws->diag_pos[u];
    blk[0] += d;
    blk[3] += d;
    ws->rhs[2 * u] = -ws->grad[2 * u];
    ws->rhs[2 * u + 1] = -ws->grad[2 * u + 1];
  }
  return geo->ldlt_solve(ws->ldlt, ws->nunknown, ws->blk_ptr, ws->blk_col, ws->Kd, ws->rhs, ws->dx,
                         err);
}

/* The bridge's factorisation handle, kept in ws across solves. */
static tdv_status prepare_ldlt(tdv_elastic_ws *ws, const tdv_geom *geo, tdv_err *err) {
  if (ws->ldlt && ws->ldlt_alloc != geo->ldlt_alloc) { /* another bridge */
    ws->ldlt_free(ws->ldlt);
    ws->ldlt = NULL;
  }
  if (!ws->ldlt) {
    if (!(ws->ldlt = geo->ldlt_alloc(err))) return TDV_ENOMEM;
    ws->ldlt_alloc = geo->ldlt_alloc;
    ws->ldlt_free = geo->ldlt_free;
  }
  return TDV_OK;
}

/* The fixed faces' cell vertices: their circumcentres. */
static tdv_status fixed_faces(const tdv_elastic_ws *ws, const tdv_mesh *m, const tdv_geom *geo,
                              double *r, tdv_err *err) {
  for (tdv_idx f = 0; f < m->nf; f++) {
    tdv_idx h = m->face_he[f];
    double pt[3][2];
    tdv_status st;
    if (ws->unknown[f] != TDV_NONE) continue;
    for (int k = 0; k < 3; k++, h = m->he_next[h]) {
      pt[k][0] = m->x[m->he_orig[h]];
      pt[k][1] = m->y[m->he_orig[h]];
    }
    st = geo->circumcenter(pt[0], pt[1], pt[2], r + 2 * f, err);
    if (st != TDV_OK) return st;
  }
  return TDV_OK;
}

/* The energy is exactly invariant under a common translation of the
   free cell vertices (without walls; along x with slip walls): a null
   mode the damped steps leave to round-off, and round-off along it grows
   with the distance gone, as the differences lose digits (a reduced
   Fig. 6 run had its cell vertices 10^12 away from its tension vertices
   after 450 steps, an ulp there above tol, and its solves stalled).  So
   each solution is centred: the free cell vertices' mean set to that of
   their faces' circumcentres along the free directions (the Voronoi
   tiling's gauge: in the Voronoi limit the circumcentres stay). */
static tdv_status centre(const tdv_elastic_ws *ws, const tdv_elastic_problem *p,
                         const tdv_geom *geo, double *r, tdv_err *err) {
  const tdv_mesh *m = p->m;
  double shift[2] = {0.0, 0.0};
  if (p->opt->walls == TDV_WALLS_PINNED) return TDV_OK;
  for (tdv_idx f = 0; f < m->nf; f++) {
    tdv_idx h = m->face_he[f];
    double pt[3][2], cc[2];
    tdv_status st;
    if (ws->unknown[f] == TDV_NONE) continue;
    for (int k = 0; k < 3; k++, h = m->he_next[h]) {
      pt[k][0] = m->x[m->he_orig[h]];
      pt[k][1] = m->y[m->he_orig[h]];
    }
    if ((st = geo->circumcenter(pt[0], pt[1], pt[2], cc, err)) != TDV_OK) return st;
    shift[0] += cc[0] - r[2 * f];
    shift[1] += cc[1] - r[2 * f + 1];
  }
  shift[0] /= (double)ws->nunknown;
  shift[1] = p->opt->walls == TDV_WALLS_NONE ? shift[1] / (double)ws->nunknown : 0.0;
  for (tdv_idx f = 0; f < m->nf; f++)
    if (ws->unknown[f] != TDV_NONE) {
      r[2 * f] += shift[0];
      r[2 * f + 1] += shift[1];
    }
  return TDV_OK;
}

tdv_status tdv_elastic_solve(tdv_elastic_ws *ws, const tdv_elastic_problem *p, const tdv_geom *geo,
                             double *r, tdv_elastic_report *rep, tdv_err *err) {
  double F = 0.0, damping = LM_DAMPING_START, step = INFINITY;
  int flat = 0; /* stationary to round-off */
  int it = 0, mode = ASSEMBLE_NEWTON;
  double newton_below = INFINITY; /* the model's steps until one is shorter */
  tdv_status st;
  if (!geo || !geo->ldlt_alloc || !geo->ldlt_free || !geo->ldlt_solve || !geo->circumcenter || !r)
    return TDV_FAIL(err, TDV_EINVAL, "elastic: NULL geometry or cell vertices");
  st = setup(ws, p, err);
  if (st == TDV_OK) st = prepare_ldlt(ws, geo, err);
  if (st == TDV_OK) st = fixed_faces(ws, p->m, geo, r, err);
  if (st == TDV_OK) st = assemble(ws, p, r, mode, &F, err);
  while (st == TDV_OK && step > p->opt->tol && !flat) {
    double Ft;
    const int32_t n = 2 * ws->nunknown;
    if (it == p->opt->max_iter)
      return TDV_FAIL(err, TDV_ENOCONV,
                      "elastic: not converged after %d iterations (last step %.3g > tol %.3g)",
                      it, step, p->opt->tol);
    if (damping > LM_DAMPING_MAX)
      return TDV_FAIL(err, TDV_ENOCONV,
                      "elastic: no descent at damping %.3g (energy %.17g, iteration %d)", damping,
                      F / (double)ws->ncell, it);
    it++;
    st = newton_step(ws, geo, damping * largest_diagonal(ws), err);
    if (st == TDV_EDEGEN && mode == ASSEMBLE_NEWTON && newton_below == INFINITY) {
      /* indefinite, the first time: the model */
      mode = ASSEMBLE_MODEL;
      newton_below = fmin(step, NEWTON_RETRY) / 10;
      st = assemble(ws, p, r, mode, &F, err);
      continue;
    }
    if (st == TDV_EDEGEN) { /* a refused step, or K + dI still indefinite */
      damping *= 10;
      st = TDV_OK;
      continue;
    }
    if (st != TDV_OK) return st;
    step = 0.0;
    for (int32_t j = 0; j < n; j++) step = fmax(step, fabs(ws->dx[j]));
    memcpy(ws->trial, r, 2 * (size_t)p->m->nf * sizeof *r);
    tdvi_elastic_add_step(ws, p->m, ws->dx, ws->trial);
    /* The trial's residuals overwrite those at r; g and K stay r's. */
    Ft = INFINITY;
    if (assemble(ws, p, ws->trial, ASSEMBLE_RESIDUALS, &Ft, NULL) == TDV_OK && Ft <= F) {
      /* Stationary to round-off: a short step that changes the energy
         by no more than its rounding has nothing left to gain. */
      if (F - Ft <= LM_FLAT * F && step <= LM_FLAT_STEPS * p->opt->tol) flat = 1;
      memcpy(r, ws->trial, 2 * (size_t)p->m->nf * sizeof *r);
      F = Ft;
      damping = fmax(damping / 10, LM_DAMPING_MIN);
      /* A step within tol ends the solve: at the minimum a Newton step
         is round-off. */
      if (step < newton_below) mode = ASSEMBLE_NEWTON;
      if (step > p->opt->tol && !flat) st = assemble(ws, p, r, mode, &F, err);
    } else if (step > p->opt->tol) {
      if (Ft - F <= LM_FLAT * F && step <= LM_FLAT_STEPS * p->opt->tol) flat = 1;
      damping *= 10;
    }
  }
  if (st == TDV_OK) st = centre(ws, p, geo, r, err);
  if (st != TDV_OK) return st;
  if (rep) {
    rep->energy = F / (double)ws->ncell;
    rep->residual = step;
    rep->iterations = it;
  }
  return TDV_OK;
}
