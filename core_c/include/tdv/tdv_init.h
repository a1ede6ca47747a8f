/*
 * tdv_init.h -- initial tension triangulations for `tdv run`: a perturbed
 * triangular lattice, or the Delaunay triangulation of a hard-disk packing
 * mixed by event-chain Monte Carlo (ECMC).  PAPER: app:simulation_methods
 * ("Initial conditions for tissue scale simulations").
 *
 * Both builders return a new tdv_mesh that is a topological disk with
 * counter-clockwise faces, centred on the origin and scaled to mean edge
 * length 1 (the feedback laws with a cutoff are not scale-free, DESIGN §4).
 * The caller then sets the tensions to the geometric lengths
 * (tdv_fields_set_geometric).  All randomness comes from the caller's
 * gsl_rng (mt19937, owned by the run), drawn at fixed points in ascending
 * id order, so the same seed gives the same mesh bit for bit.
 *
 * Shear convention (reference_code.md §6.4): the map is the area-preserving
 *     t -> diag(sqrt(1+s), 1/sqrt(1+s)) t,
 * which stretches x and changes the aspect ratio by 1+s.  The paper writes
 * Diag(1+s/2, 1-s/2); both are 1 + diag(s/2, -s/2) + O(s^2), so they agree
 * to first order in s.
 */
#ifndef TDV_INIT_H
#define TDV_INIT_H

#include <gsl/gsl_rng.h>

#include "tdv_geom.h"
#include "tdv_mesh.h"
#include "tdv_status.h"
#include "tdv_types.h"

typedef enum tdv_init_kind {
  TDV_INIT_LATTICE = 0,   /* perturbed triangular lattice (reference §6.2) */
  TDV_INIT_HARD_DISKS = 1 /* ECMC hard-disk packing (reference §6.1) */
} tdv_init_kind;

/** Options of the initial condition; tdv_init_opts_default() gives the
 *  reference code's values. */
typedef struct tdv_init_opts {
  tdv_init_kind kind;
  tdv_idx nx, ny;       /* lattice: points per row, rows; disks: disks per
                           crystal row, crystal rows.  Default 26 x 42 (the
                           reference's "bridge" packing, 1092 disks). */
  double shear;         /* s > -1 of the shear above; default 0.2 (the
                           reference's lattices and germ band) */
  double lattice_noise; /* lattice: Gaussian sigma per coordinate of the
                           interior points, lattice spacings; default 0.1 */
  double rho;           /* disks: packing fraction in (0, pi/(2 sqrt 3)];
                           default 0.7 (the reference scans 0.45..0.9) */
  tdv_idx n_chains;     /* disks: number of event chains; default 300 */
  double chain_length;  /* disks: displacement budget of one chain, in units
                           of the unit-area ECMC box (sides of order 1, not
                           disk radii); default 200.  A disk moves about
                           n_chains chain_length / (nx ny) box lengths in
                           all: 150 for 400 disks at the defaults. */
  double disk_noise;    /* disks: Gaussian sigma per coordinate after the
                           rescale to mean edge 1; default 0.075 */
  double strip;         /* disks: faces whose centroid lies within this
                           distance (mean-edge units) of the bounding box of
                           the face centroids are removed; default 0.75 */
} tdv_init_opts;

/** Largest nx or ny accepted (the scene's range too): 2^15 x 2^15 points
 *  still fit the int32 ids of vertices and of the 6 n half-edges. */
#define TDV_INIT_MAX_SIDE 32768

/** The reference code's values (above). */
tdv_init_opts tdv_init_opts_default(void);

/** The reference's chain schedule for packing fraction rho: 300 chains of
 *  length 200 for rho < 0.9, 50 chains of length 20 from 0.9 on ("otherwise
 *  it never finishes").  Either output pointer may be NULL. */
void tdv_init_disks_reference_chains(double rho, tdv_idx *n_chains,
                                     double *chain_length);

/** Check every option of o for its kind: TDV_EINVAL naming the field (sizes
 *  below 2 or above 2^15, non-finite numbers, s <= -1, negative noise,
 *  rho outside (0, pi/(2 sqrt 3)], negative chains or chain length,
 *  negative strip, unknown kind). */
tdv_status tdv_init_opts_check(const tdv_init_opts *o, tdv_err *err);

/** Build the initial triangulation of kind o->kind (tdv_init_lattice or
 *  tdv_init_hard_disks).  NULL on failure with err filled; rng advanced. */
tdv_mesh *tdv_init_build(const tdv_init_opts *o, const tdv_geom *geo,
                         gsl_rng *rng, tdv_err *err);

/** Perturbed triangular lattice (reference §6.2), in this order:
 *   1. nx x ny patch of the unit lattice: point j*nx + i at
 *      (i + (j odd ? 1/2 : 0), j sqrt(3)/2);
 *   2. Gaussian noise lattice_noise on interior points only, ascending id,
 *      x then y; points of the outer rectangle (first/last row, first/last
 *      point of a row) are not moved and draw nothing;
 *   3. Delaunay triangulation by geo->delaunay;
 *   4. drop the triangles with two vertices on the leftmost column (first
 *      points of the even rows) or on the rightmost column (last points of
 *      the odd rows): those are the 120-degree slivers that fill the
 *      zig-zag side of the patch up to its convex hull;
 *   5. the clean-up of tdv_init_hard_disks step 6 (without the strip),
 *      which changes nothing unless the noise is of the order of the
 *      spacing;
 *   6. shear, centre (mean vertex at the origin), rescale to mean edge 1.
 *  Vertex ids are the lattice ids (unless the clean-up dropped a vertex);
 *  faces follow the canonical Delaunay order.  Noiseless: nx*ny vertices
 *  and 2 (nx-1)(ny-1) equilateral faces before the shear.  The reference
 *  sets the cell vertices before the shear (cells start as regular
 *  hexagons); in the TDV model they are the circumcentres of the sheared
 *  triangulation, as the reference's first step recomputes them.
 *  Errors: TDV_EINVAL (options, NULL), TDV_ENOMEM, codes of geo->delaunay,
 *  those of tdv_mesh_alloc, TDV_EDEGEN (nothing left), TDV_ERANGE (a
 *  non-finite position).  NULL on failure.  O(n log n), n = nx ny. */
tdv_mesh *tdv_init_lattice(const tdv_init_opts *o, const tdv_geom *geo,
                           gsl_rng *rng, tdv_err *err);

/** Hard-disk initial condition (reference §6.1), in this order:
 *   1. crystal of nx*ny disks (tdv_init_disks_crystal);
 *   2. ECMC with n_chains chains of length chain_length
 *      (tdv_init_disks_ecmc);
 *   3. centre the disk centres (no periodic wrap), Delaunay, rescale to
 *      mean edge 1 of that triangulation;
 *   4. Gaussian noise disk_noise per coordinate, ascending id, x then y;
 *   5. Delaunay again, then the shear;
 *   6. remove the faces whose centroid lies within `strip` of the bounding
 *      box of the face centroids, then repeat until nothing changes:
 *      re-add enclosed holes, remove dangling triangles (no neighbouring
 *      face left), resolve pinched vertices (keep the largest fan of
 *      faces around the vertex, ties to the fan holding the smaller face
 *      id), keep the largest edge-connected piece (ties to the piece
 *      holding the smaller face id);
 *   7. drop unused vertices (ids renumbered in ascending order), centre,
 *      rescale to mean edge 1.
 *  Errors as tdv_init_lattice, plus those of the ECMC; TDV_EDEGEN when the
 *  clean-up leaves no face.  NULL on failure.  O(n log n + ECMC). */
tdv_mesh *tdv_init_hard_disks(const tdv_init_opts *o, const tdv_geom *geo,
                              gsl_rng *rng, tdv_err *err);

/** Crystal start of the ECMC: n = nx*ny disks of radius
 *  sqrt(rho / (n pi)) in the periodic box of unit area and aspect
 *  a = (sqrt(3)/2)(ny/nx), sides box = (1/sqrt(a), sqrt(a)); row j at
 *  y = j box[1]/ny, disk i of the row at x = (i + (j odd ? 1/2 : 0))
 *  box[0]/nx.  The rows form a triangular crystal.
 *  [out] xy[2 nx ny] positions in [0, box[0]) x [0, box[1]); box[2];
 *  radius (may be NULL).
 *  Errors: TDV_EINVAL (nx or ny < 1, NULL, rho not in (0, 1], or disks
 *  that overlap in the crystal: spacing box[0]/nx < 2 radius, or for odd ny
 *  the row spacing across the periodic seam below 2 radius).  O(n). */
tdv_status tdv_init_disks_crystal(tdv_idx nx, tdv_idx ny, double rho,
                                  double *xy, double box[2], double *radius,
                                  tdv_err *err);

/** Event-chain Monte Carlo with straight chains (Bernard, Krauth & Wilson,
 *  Phys. Rev. E 80, 056704 (2009)) on n disks of the given radius in the
 *  periodic box.  Each chain draws its direction (+x or +y,
 *  gsl_rng_uniform_int(rng, 2)) and then its first disk
 *  (gsl_rng_uniform_int(rng, n)); the moving disk advances until it
 *  touches another, which takes over the rest of the displacement budget
 *  chain_length (box units).  Tie-breaks: of two disks hit at the same
 *  distance the lower id; the disk that just passed the budget on lies
 *  behind the new moving disk in exact arithmetic, and is read so when
 *  round-off puts it a hair ahead; an event distance below 0 from
 *  round-off moves by 0.  Cell lists with
 *  cells of side >= 2 radius keep an event O(1) at fixed density.
 *  [in,out] xy[2n] positions, non-overlapping on input (not checked), in
 *  [0, box[0]) x [0, box[1]) on output.
 *  Errors: TDV_EINVAL (n < 1, NULL, non-positive or non-finite box or
 *  radius, 4 radius >= box in an axis, negative chains or chain length),
 *  TDV_ENOMEM, TDV_ENOCONV (a chain made more than n events in a row
 *  without moving: a jammed line of touching disks; xy stays valid).
 *  O(n + events). */
tdv_status tdv_init_disks_ecmc(tdv_idx n, double *xy, const double box[2],
                               double radius, tdv_idx n_chains,
                               double chain_length, gsl_rng *rng,
                               tdv_err *err);

/** Smallest periodic distance between two of the n points xy[2n] in the
 *  box (minimum image in each axis) into *dmin.  Independent of the cell
 *  lists of the ECMC, so it checks them.  Errors: TDV_EINVAL (n < 2, NULL,
 *  non-positive box).  O(n^2). */
tdv_status tdv_init_disks_min_distance(tdv_idx n, const double *xy,
                                       const double box[2], double *dmin,
                                       tdv_err *err);

#endif /* TDV_INIT_H */
