/*
 * init_disks.c -- the hard-disk initial condition (reference_code.md
 * §6.1): a crystal in a periodic unit-area box, mixed by event-chain
 * Monte Carlo with straight chains (Bernard, Krauth & Wilson 2009), then
 * triangulated, perturbed, sheared and cleaned.  PAPER:
 * app:simulation_methods.
 *
 * The ECMC keeps the disks in cell lists (cells of side >= 2 radius, so a
 * disk can only touch disks of its own and the neighbouring cell rows) and
 * scans the cells ahead of the moving disk until no cell can hold an
 * earlier collision.  All randomness is two draws per chain from the
 * caller's gsl_rng.
 */
#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_randist.h>

#include "init_internal.h"
#include "internal.h"
#include "tdv/tdv_init.h"

/* Slack, in box units, of the early stop of the cell scan: it covers the
 * round-off of floor(p / w) in the cell assignment, so no disk within
 * round-off of the best event is skipped. */
#define ECMC_SCAN_SLACK 1e-12

tdv_status tdv_init_disks_crystal(tdv_idx nx, tdv_idx ny, double rho,
                                  double *xy, double box[2], double *radius,
                                  tdv_err *err) {
  const double pi = 2.0 * asin(1.0);
  double aspect, r, dx, dy;
  tdv_idx i, j;
  if (nx < 1 || ny < 1 || !xy || !box || !(rho > 0.0 && rho <= 1.0))
    return TDV_FAIL(err, TDV_EINVAL, "init: crystal %d x %d at rho %g",
                    (int)nx, (int)ny, rho);
  aspect = sqrt(3.0) / 2.0 * ny / nx;
  box[0] = 1.0 / sqrt(aspect);
  box[1] = sqrt(aspect);
  r = sqrt(rho / ((double)nx * ny * pi));
  dx = box[0] / nx;
  dy = box[1] / ny;
  /* Neighbours in a row are dx apart, in adjacent rows (offset dx/2)
   * sqrt(dx^2/4 + dy^2) = dx; with odd ny two unshifted rows meet across
   * the periodic seam, dy apart. */
  if (dx < 2.0 * r || (ny % 2 == 1 && ny > 1 && dy < 2.0 * r))
    return TDV_FAIL(err, TDV_EINVAL,
                    "init: %d x %d disks of radius %g overlap in the crystal",
                    (int)nx, (int)ny, r);
  for (j = 0; j < ny; ++j)
    for (i = 0; i < nx; ++i) {
      double *p = xy + 2 * ((size_t)j * nx + i);
      p[0] = (i + (j % 2 ? 0.5 : 0.0)) * dx;
      p[1] = j * dy;
    }
  if (radius) *radius = r;
  return TDV_OK;
}

/* ---- event-chain Monte Carlo ------------------------------------------------ */

typedef struct ecmc_cells {
  tdv_idx nc[2];  /* cells along x and y */
  double w[2];    /* cell widths, >= 2 radius */
  tdv_idx *head;  /* [nc0 nc1] first disk of a cell, TDV_NONE when empty */
  tdv_idx *next;  /* [n] doubly linked lists of the disks of a cell */
  tdv_idx *prev;  /* [n] */
  tdv_idx *cell;  /* [n] cell of each disk */
} ecmc_cells;

static tdv_idx cell_coord(const ecmc_cells *c, double p, int axis) {
  tdv_idx k = (tdv_idx)(p / c->w[axis]);
  return k < c->nc[axis] ? k : c->nc[axis] - 1;
}

static void cell_insert(ecmc_cells *c, tdv_idx i, tdv_idx cell) {
  c->cell[i] = cell;
  c->prev[i] = TDV_NONE;
  c->next[i] = c->head[cell];
  if (c->head[cell] != TDV_NONE) c->prev[c->head[cell]] = i;
  c->head[cell] = i;
}

static void cell_remove(ecmc_cells *c, tdv_idx i) {
  if (c->prev[i] != TDV_NONE) c->next[c->prev[i]] = c->next[i];
  else c->head[c->cell[i]] = c->next[i];
  if (c->next[i] != TDV_NONE) c->prev[c->next[i]] = c->prev[i];
}

static void cells_free(ecmc_cells *c) {
  free(c->head);
  free(c->next);
  free(c->prev);
  free(c->cell);
}

/* Cells of side max(2 radius, 1 / (2 sqrt n)): at least the contact
 * distance, and no more than about 4n cells at low density. */
static tdv_status cells_init(ecmc_cells *c, tdv_idx n, const double *xy,
                             const double box[2], double radius,
                             tdv_err *err) {
  const double side = fmax(2.0 * radius, 0.5 / sqrt((double)n));
  size_t ncell;
  tdv_idx i, a;
  for (a = 0; a < 2; ++a) {
    c->nc[a] = (tdv_idx)fmax(1.0, floor(box[a] / side));
    c->w[a] = box[a] / c->nc[a];
  }
  ncell = (size_t)c->nc[0] * (size_t)c->nc[1];
  c->head = tdvi_calloc(ncell, sizeof(tdv_idx), "ecmc cells", err);
  c->next = tdvi_calloc((size_t)n, sizeof(tdv_idx), "ecmc next", err);
  c->prev = tdvi_calloc((size_t)n, sizeof(tdv_idx), "ecmc prev", err);
  c->cell = tdvi_calloc((size_t)n, sizeof(tdv_idx), "ecmc cell", err);
  if (!c->head || !c->next || !c->prev || !c->cell) {
    cells_free(c);
    return TDV_ENOMEM;
  }
  for (i = 0; i < (tdv_idx)ncell; ++i) c->head[i] = TDV_NONE;
  for (i = 0; i < n; ++i)
    cell_insert(c, i, cell_coord(c, xy[2 * i], 0) +
                          c->nc[0] * cell_coord(c, xy[2 * i + 1], 1));
  return TDV_OK;
}

/* Distance disk i can move along axis a before it touches another disk,
 * and that disk in *target (TDV_NONE and INFINITY when no disk lies in its
 * lane).  For a disk j with perpendicular gap db < 2r and gap da ahead,
 *
 *      lane   .----------------.
 *             |  (i) ---> (j)  |   event distance = da - sqrt(4r^2 - db^2)
 *             '----------------'
 *
 * Ties go to the lower id.  `behind` is the disk that just handed the
 * budget to i: in exact arithmetic it lies behind i (gap La - delta), so a
 * round-off that puts it a hair ahead is read as behind. */
static double next_event(const ecmc_cells *c, const double *xy,
                         const double box[2], double radius, tdv_idx i,
                         tdv_idx behind, int a, tdv_idx *target) {
  const int b = 1 - a;
  const double pa = xy[2 * i + a], pb = xy[2 * i + b], d2 = 4.0 * radius * radius;
  const tdv_idx ca = a == 0 ? c->cell[i] % c->nc[0] : c->cell[i] / c->nc[0];
  const tdv_idx cb = a == 0 ? c->cell[i] / c->nc[0] : c->cell[i] % c->nc[0];
  tdv_idx rows[3], nrow = 0, r, k;
  double best = INFINITY;
  *target = TDV_NONE;
  for (r = -1; r <= 1; ++r) { /* the neighbouring rows, each once */
    const tdv_idx row = (cb + r + c->nc[b]) % c->nc[b];
    if (nrow == 0 || (row != rows[0] && (nrow == 1 || row != rows[1])))
      rows[nrow++] = row;
  }
  for (k = 0; k < c->nc[a]; ++k) {
    const tdv_idx col = (ca + k) % c->nc[a];
    /* Disks of column ca + k start (ca + k) w - pa ahead, unwrapped. */
    if (k > 0 &&
        (ca + k) * c->w[a] - pa - 2.0 * radius - ECMC_SCAN_SLACK > best)
      break;
    for (r = 0; r < nrow; ++r) {
      tdv_idx j = c->head[a == 0 ? col + c->nc[0] * rows[r]
                                 : rows[r] + c->nc[0] * col];
      for (; j != TDV_NONE; j = c->next[j]) {
        double da, db, t;
        if (j == i) continue;
        db = fabs(xy[2 * j + b] - pb);
        if (db > box[b] - db) db = box[b] - db;
        if (db * db >= d2) continue;
        da = xy[2 * j + a] - pa;
        if (da <= 0.0 || (j == behind && da < 0.5 * box[a])) da += box[a];
        t = da - sqrt(d2 - db * db);
        if (t < best || (t == best && j < *target)) {
          best = t;
          *target = j;
        }
      }
    }
  }
  return best;
}

/* Move disk i by step >= 0 along axis a, wrapping into [0, L). */
static void move_disk(ecmc_cells *c, double *xy, const double box[2],
                      tdv_idx i, int a, double step) {
  double *p = xy + 2 * i + a;
  tdv_idx cell;
  *p += step;
  if (*p >= box[a]) *p = fmod(*p, box[a]);
  cell = cell_coord(c, xy[2 * i], 0) + c->nc[0] * cell_coord(c, xy[2 * i + 1], 1);
  if (cell != c->cell[i]) {
    cell_remove(c, i);
    cell_insert(c, i, cell);
  }
}

/* One chain: disk i moves along a with displacement budget `budget`. */
static tdv_status run_chain(ecmc_cells *c, tdv_idx n, double *xy,
                            const double box[2], double radius, tdv_idx i,
                            int a, double budget, tdv_err *err) {
  tdv_idx behind = TDV_NONE, still = 0, j;
  while (budget > 0.0) {
    const double t = next_event(c, xy, box, radius, i, behind, a, &j);
    double step;
    if (j == TDV_NONE || t >= budget) {
      move_disk(c, xy, box, i, a, budget);
      return TDV_OK;
    }
    step = t > 0.0 ? t : 0.0; /* a round-off overlap moves by 0 */
    move_disk(c, xy, box, i, a, step);
    budget -= step;
    if (step > 0.0) still = 0;
    else if (++still > n)
      return TDV_FAIL(err, TDV_ENOCONV,
                      "init: ecmc chain stuck at disk %d (%d events without "
                      "motion)", (int)i, (int)still);
    behind = i;
    i = j;
  }
  return TDV_OK;
}

tdv_status tdv_init_disks_ecmc(tdv_idx n, double *xy, const double box[2],
                               double radius, tdv_idx n_chains,
                               double chain_length, gsl_rng *rng,
                               tdv_err *err) {
  ecmc_cells c;
  tdv_status st = TDV_OK;
  tdv_idx k;
  /* 4 radius < box: a disk in contact behind lies more than half a box
   * behind, which next_event relies on to read round-off. */
  if (n < 1 || !xy || !box || !rng || !(box[0] > 0.0) || !(box[1] > 0.0) ||
      !isfinite(box[0]) || !isfinite(box[1]) || !(radius > 0.0) ||
      !(4.0 * radius < fmin(box[0], box[1])) || n_chains < 0 ||
      !(chain_length >= 0.0) || !isfinite(chain_length))
    return TDV_FAIL(err, TDV_EINVAL,
                    "init: ecmc of %d disks, radius %g, box %g x %g, %d chains "
                    "of %g", (int)n, radius, box ? box[0] : 0.0,
                    box ? box[1] : 0.0, (int)n_chains, chain_length);
  if (cells_init(&c, n, xy, box, radius, err) != TDV_OK) return TDV_ENOMEM;
  for (k = 0; k < n_chains && st == TDV_OK; ++k) {
    /* Direction first, then the disk: fixed order of the two draws. */
    const int a = (int)gsl_rng_uniform_int(rng, 2);
    const tdv_idx i = (tdv_idx)gsl_rng_uniform_int(rng, (unsigned long)n);
    st = run_chain(&c, n, xy, box, radius, i, a, chain_length, err);
  }
  cells_free(&c);
  return st;
}

tdv_status tdv_init_disks_min_distance(tdv_idx n, const double *xy,
                                       const double box[2], double *dmin,
                                       tdv_err *err) {
  double best = INFINITY;
  tdv_idx i, j;
  if (n < 2 || !xy || !box || !dmin || !(box[0] > 0.0) || !(box[1] > 0.0))
    return TDV_FAIL(err, TDV_EINVAL, "init: min distance of %d points", (int)n);
  for (i = 0; i < n; ++i)
    for (j = i + 1; j < n; ++j) {
      double dx = fabs(xy[2 * i] - xy[2 * j]), dy = fabs(xy[2 * i + 1] - xy[2 * j + 1]);
      dx = fmin(dx, box[0] - dx); /* minimum image */
      dy = fmin(dy, box[1] - dy);
      best = fmin(best, dx * dx + dy * dy);
    }
  *dmin = sqrt(best);
  return TDV_OK;
}

/* ---- from disks to a cleaned triangulation ---------------------------------- */

/* Subtract the mean point (index order) from the n points xy[2n]. */
static void centre_points(tdv_idx n, double *xy) {
  double sx = 0.0, sy = 0.0;
  tdv_idx i;
  for (i = 0; i < n; ++i) {
    sx += xy[2 * i];
    sy += xy[2 * i + 1];
  }
  sx /= n;
  sy /= n;
  for (i = 0; i < n; ++i) {
    xy[2 * i] -= sx;
    xy[2 * i + 1] -= sy;
  }
}

/* Scale xy[2n] so that its Delaunay triangulation has mean edge 1. */
static tdv_status rescale_points(const tdv_geom *geo, tdv_idx n, double *xy,
                                 tdv_err *err) {
  tdv_idx *tri = NULL, nf = 0, i;
  tdv_err local;
  tdv_err *e = err ? err : &local; /* to return tdv_mesh_alloc's code */
  tdv_mesh *m;
  double mean;
  const tdv_status st = tdvi_init_delaunay(geo, n, xy, &tri, &nf, e);
  if (st != TDV_OK) return st;
  m = tdv_mesh_alloc(n, xy, nf, tri, e);
  free(tri);
  if (!m) return e->code;
  mean = tdvi_init_mean_edge(m);
  tdv_mesh_free(m);
  if (!(mean > 0.0) || !isfinite(mean))
    return TDV_FAIL(err, TDV_ERANGE, "init: mean Delaunay edge %g", mean);
  for (i = 0; i < 2 * n; ++i) xy[i] /= mean;
  return TDV_OK;
}

/* keep[f] = 0 for the faces whose centroid lies within `strip` of the
 * bounding box of all face centroids (the reference's
 * remove_box_boundary): the Delaunay triangulation of a point cloud is
 * full of slivers along its convex hull. */
static void strip_boundary(const tdv_mesh *m, double strip,
                           unsigned char *keep) {
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  tdv_idx f;
  int pass;
  for (pass = 0; pass < 2; ++pass)
    for (f = 0; f < m->nf; ++f) {
      const tdv_idx h = m->face_he[f], g = m->he_next[h], k = m->he_next[g];
      const double c[2] = {(m->x[m->he_orig[h]] + m->x[m->he_orig[g]] +
                            m->x[m->he_orig[k]]) / 3.0,
                           (m->y[m->he_orig[h]] + m->y[m->he_orig[g]] +
                            m->y[m->he_orig[k]]) / 3.0};
      int a;
      keep[f] = 1;
      for (a = 0; a < 2; ++a) {
        if (pass == 0) {
          lo[a] = fmin(lo[a], c[a]);
          hi[a] = fmax(hi[a], c[a]);
        } else if (c[a] < lo[a] + strip || c[a] > hi[a] - strip) {
          keep[f] = 0;
        }
      }
    }
}

tdv_mesh *tdv_init_hard_disks(const tdv_init_opts *o, const tdv_geom *geo,
                              gsl_rng *rng, tdv_err *err) {
  double *xy = NULL, box[2], radius;
  tdv_idx *tri = NULL, nf = 0, n, i;
  unsigned char *keep = NULL;
  tdv_mesh *full = NULL, *out = NULL;
  if (!(xy = tdvi_init_points(o, geo, rng, "init disks", err))) return NULL;
  n = o->nx * o->ny;
  if (tdv_init_disks_crystal(o->nx, o->ny, o->rho, xy, box, &radius, err) ||
      tdv_init_disks_ecmc(n, xy, box, radius, o->n_chains, o->chain_length,
                          rng, err))
    goto done;
  centre_points(n, xy);
  if (rescale_points(geo, n, xy, err) != TDV_OK) goto done;
  for (i = 0; i < 2 * n; ++i) /* ascending id, x then y */
    xy[i] += gsl_ran_gaussian(rng, o->disk_noise);
  if (tdvi_init_delaunay(geo, n, xy, &tri, &nf, err) != TDV_OK) goto done;
  if (!(full = tdv_mesh_alloc(n, xy, nf, tri, err))) goto done;
  tdvi_init_shear(full, o->shear);
  if (!(keep = tdvi_calloc((size_t)nf, 1, "init keep", err))) goto done;
  strip_boundary(full, o->strip, keep);
  if (tdvi_init_cleanup(full, keep, err) != TDV_OK) goto done;
  out = tdvi_init_finish(full, keep, err);
done:
  free(xy);
  free(tri);
  free(keep);
  tdv_mesh_free(full);
  return out;
}
