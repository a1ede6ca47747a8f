/*
 * init_lattice.c -- the perturbed triangular lattice initial condition
 * (reference_code.md §6.2), the options of every initial condition, and
 * the dispatch on their kind.  PAPER: app:simulation_methods.
 *
 * The hard-disk builder is init_disks.c; the clean-up, shear and rescale
 * they share are init_common.c.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_randist.h>

#include "init_internal.h"
#include "defaults.h"
#include "internal.h"
#include "tdv/tdv_init.h"


tdv_init_opts tdv_init_opts_default(void) {
  tdv_init_opts o;
  o.kind = TDV_INIT_LATTICE;
  o.nx = TDV_DEFAULT_NX;
  o.ny = TDV_DEFAULT_NY;
  o.shear = TDV_DEFAULT_SHEAR;
  o.lattice_noise = TDV_DEFAULT_LATTICE_NOISE;
  o.rho = TDV_DEFAULT_RHO;
  tdv_init_disks_reference_chains(o.rho, &o.n_chains, &o.chain_length);
  o.disk_noise = TDV_DEFAULT_DISK_NOISE;
  o.strip = 0.75;
  return o;
}

void tdv_init_disks_reference_chains(double rho, tdv_idx *n_chains,
                                     double *chain_length) {
  const int dense = rho >= 0.9;
  if (n_chains) *n_chains = dense ? 50 : 300;
  if (chain_length) *chain_length = dense ? 20.0 : 200.0;
}

/* A finite double >= lo (or > lo with open_lo) and <= hi. */
static int in_range(double v, double lo, double hi, int open_lo) {
  return isfinite(v) && (open_lo ? v > lo : v >= lo) && v <= hi;
}

tdv_status tdv_init_opts_check(const tdv_init_opts *o, tdv_err *err) {
  /* Hexagonal close packing pi / (2 sqrt 3): the densest disk crystal. */
  const double rho_max = 2.0 * asin(1.0) / (2.0 * sqrt(3.0));
  if (!o) return TDV_FAIL(err, TDV_EINVAL, "init: NULL options");
  if (o->kind != TDV_INIT_LATTICE && o->kind != TDV_INIT_HARD_DISKS)
    return TDV_FAIL(err, TDV_EINVAL, "init: unknown kind %d", (int)o->kind);
  if (o->nx < 2 || o->nx > TDV_INIT_MAX_SIDE || o->ny < 2 || o->ny > TDV_INIT_MAX_SIDE)
    return TDV_FAIL(err, TDV_EINVAL, "init: nx = %d, ny = %d not in [2, %d]",
                    (int)o->nx, (int)o->ny, TDV_INIT_MAX_SIDE);
  if (!in_range(o->shear, -1.0, DBL_MAX, 1))
    return TDV_FAIL(err, TDV_EINVAL, "init: shear %g not > -1", o->shear);
  if (!in_range(o->lattice_noise, 0.0, DBL_MAX, 0))
    return TDV_FAIL(err, TDV_EINVAL, "init: lattice_noise %g", o->lattice_noise);
  if (o->kind == TDV_INIT_LATTICE) return TDV_OK;
  if (!in_range(o->rho, 0.0, rho_max, 1))
    return TDV_FAIL(err, TDV_EINVAL, "init: rho %g not in (0, %.6f]", o->rho,
                    rho_max);
  if (o->n_chains < 0 || !in_range(o->chain_length, 0.0, DBL_MAX, 0))
    return TDV_FAIL(err, TDV_EINVAL, "init: n_chains %d, chain_length %g",
                    (int)o->n_chains, o->chain_length);
  if (!in_range(o->disk_noise, 0.0, DBL_MAX, 0))
    return TDV_FAIL(err, TDV_EINVAL, "init: disk_noise %g", o->disk_noise);
  if (!in_range(o->strip, 0.0, DBL_MAX, 0))
    return TDV_FAIL(err, TDV_EINVAL, "init: strip %g", o->strip);
  return TDV_OK;
}

tdv_mesh *tdv_init_build(const tdv_init_opts *o, const tdv_geom *geo,
                         gsl_rng *rng, tdv_err *err) {
  if (o && o->kind == TDV_INIT_HARD_DISKS)
    return tdv_init_hard_disks(o, geo, rng, err);
  return tdv_init_lattice(o, geo, rng, err);
}

/* ---- the lattice ----------------------------------------------------------- */

/* Unperturbed outer rectangle: first and last row, first and last point
 * of every row. */
static int on_outer_rectangle(tdv_idx i, tdv_idx j, tdv_idx nx, tdv_idx ny) {
  return i == 0 || i == nx - 1 || j == 0 || j == ny - 1;
}

/* The sides of the patch zig-zag: even rows start half a spacing left of
 * the odd ones, odd rows end half a spacing right of the even ones.  The
 * Delaunay triangulation fills the convex hull, so each side gets slivers:
 *
 *   (0, y2)  o             the hull edge (0, y0)-(0, y2) joins two first
 *            |\            points of even rows; the sliver (0, y0),
 *            | o (1/2, y1) (1/2, y1), (0, y2) has sides 1, 1, sqrt 3 and
 *            |/            a 120-degree angle.  The right side mirrors
 *   (0, y0)  o             it on the last points of the odd rows.
 *
 * A sliver is the one kind of triangle with two vertices on such a column:
 * the column's points are sqrt 3 apart, never joined by a lattice edge.
 * Dropping them leaves the lattice triangles only. */
static int is_sliver(const tdv_idx *t, tdv_idx nx) {
  int left = 0, right = 0, k;
  for (k = 0; k < 3; ++k) {
    const tdv_idx i = t[k] % nx, j = t[k] / nx;
    left += i == 0 && j % 2 == 0;
    right += i == nx - 1 && j % 2 == 1;
  }
  return left >= 2 || right >= 2;
}

/* Points of the patch with noise on the interior ones (ascending id, x
 * then y) into xy[2 nx ny]. */
static void lattice_points(const tdv_init_opts *o, gsl_rng *rng, double *xy) {
  const double row = sqrt(3.0) / 2.0; /* PAPER: app:simulation_methods */
  tdv_idx i, j;
  for (j = 0; j < o->ny; ++j)
    for (i = 0; i < o->nx; ++i) {
      double *p = xy + 2 * ((size_t)j * o->nx + i);
      p[0] = i + (j % 2 ? 0.5 : 0.0);
      p[1] = j * row;
      if (!on_outer_rectangle(i, j, o->nx, o->ny)) {
        p[0] += gsl_ran_gaussian(rng, o->lattice_noise);
        p[1] += gsl_ran_gaussian(rng, o->lattice_noise);
      }
    }
}

tdv_mesh *tdv_init_lattice(const tdv_init_opts *o, const tdv_geom *geo,
                           gsl_rng *rng, tdv_err *err) {
  double *xy = NULL;
  tdv_idx *tri = NULL, nf = 0, n, f;
  unsigned char *keep = NULL;
  tdv_mesh *full = NULL, *out = NULL;
  if (!(xy = tdvi_init_points(o, geo, rng, "init lattice", err))) return NULL;
  n = o->nx * o->ny;
  lattice_points(o, rng, xy);
  if (tdvi_init_delaunay(geo, n, xy, &tri, &nf, err) != TDV_OK) goto done;
  if (!(full = tdv_mesh_alloc(n, xy, nf, tri, err))) goto done;
  if (!(keep = tdvi_calloc((size_t)nf, 1, "init keep", err))) goto done;
  for (f = 0; f < nf; ++f) keep[f] = !is_sliver(tri + 3 * f, o->nx);
  if (tdvi_init_cleanup(full, keep, err) != TDV_OK) goto done;
  tdvi_init_shear(full, o->shear);
  out = tdvi_init_finish(full, keep, err);
done:
  free(xy);
  free(tri);
  free(keep);
  tdv_mesh_free(full);
  return out;
}
