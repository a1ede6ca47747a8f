/*
 * tdv_elastic.h -- cell shapes of the elastic model: one cell vertex per
 * tension triangle, placed by minimising a shape energy, an angle penalty
 * and an optional wall penalty with the tension vertices held fixed.
 * PAPER: sec:TDV-model (the elastic energy), sec:isogonal;
 * reference_code.md §1.3, §5.2.
 *
 * Energy (means, as the reference: over the complete cells and the
 * interior edges, so its value and its tolerances do not grow with the
 * patch):
 *   E = mean_cells w_c [ mu sum_ab (S - S0)_ab^2 + lambda (tr(S - S0))^2 ]
 *     + mean_interfaces Lambda (1 - e.t)
 *     + wall_weight mean_cells P_c
 * S = sum over the cell's polygon edges l of l l^T / sqrt(|l|^2 + eps0^2),
 * S0 = sqrt(3) R(iso_angle) diag(1 - iso, 1 + iso) R(iso_angle)^T
 * (sqrt(3) I: the regular hexagon of unit tension edges).  For interior
 * edge e, half-edge 2e runs a -> b with face f on its left and f' on its
 * right: e = u / sqrt(|u|^2 + eps1^2) with u = r_f' - r_f, t = (b - a)
 * rotated by -90 degrees and normalised; 1 - e.t is 0 only for an
 * interface perpendicular to its tension edge and pointing along t (force
 * balance and no bowtie).  w_c: ring_modulus for a cell with a face of the
 * homeostatic ring, then times boundary_modulus for a cell with a boundary
 * face (a face with a boundary vertex).  P_c: slip_y walls,
 * (|y_c| - wall_position)^2 beyond the wall; pinned walls,
 * |c - c_pin|^2 for the pinned cells; c the vertex mean of the polygon.
 *
 * As a sum of squares.  Nc E = sum_k rho_k^2 with, per cell, the residuals
 * sqrt(w mu) (S-S0)_xx, sqrt(w mu) (S-S0)_yy, sqrt(2 w mu) (S-S0)_xy,
 * sqrt(w lambda) tr(S-S0); per edge, with a = (Nc / Ne) Lambda / 2,
 * sqrt(a) (e - t) and sqrt(a) eps1 / sqrt(|u|^2 + eps1^2) (their squares
 * sum to 2 a (1 - e.t) because |e|^2 + eps1^2 / (|u|^2 + eps1^2) = 1); per
 * walled cell, sqrt(wall_weight) times the wall's distance.  The Hessian
 * model is the Gauss-Newton 2 J^T J plus the second-order part
 * 2 sum_k rho_k d^2 rho_k with the negative eigenvalues of each of its
 * 2 x 2 blocks dropped (positive semidefinite), J the analytic Jacobian of
 * the residuals (tdv_elastic_hessian_apply).
 *
 * Unknowns.  The cell vertex of every face with an interior vertex (it
 * belongs to a complete cell).  A face of three boundary vertices belongs
 * to no cell; its cell vertex is its circumcentre (held fixed).  The edges
 * of the angle penalty are the interfaces of cells: interior edges with an
 * interior endpoint (one joining two boundary vertices separates two
 * non-cells).  The free vertices then meet no fixed one, and their energy
 * is exactly invariant under a common translation (without walls).
 */
#ifndef TDV_ELASTIC_H
#define TDV_ELASTIC_H

#include <stddef.h>

#include "tdv_geom.h"
#include "tdv_mesh.h"
#include "tdv_status.h"

typedef enum tdv_walls {
  TDV_WALLS_NONE = 0,   /* free patch */
  TDV_WALLS_SLIP_Y = 1, /* penalty on centroids beyond y = +-wall_position */
  TDV_WALLS_PINNED = 2  /* the boundary cells' centroids held at c_pin */
} tdv_walls;

/** Parameters; defaults the reference's (reference_code.md §2.6, §5.2). */
typedef struct tdv_elastic_opts {
  double mu, lambda;         /* shape shear and bulk moduli (1, 1) */
  double iso, iso_angle;     /* anisotropy of S0 in (-1, 1) and its axis, radians */
  double angle_penalty;      /* Lambda (1000) */
  double eps_shape;          /* eps0 (1e-3) */
  double eps_angle;          /* eps1 (1e-3) */
  double ring_modulus;       /* moduli factor of ring cells (0.2) */
  double boundary_modulus;   /* then of cells with a boundary face (2) */
  int walls;                 /* tdv_walls */
  double wall_position;      /* slip_y: |y| of the walls, tension units */
  double wall_weight;        /* penalty weight of the walls */
  double tol;                /* converged when no cell vertex moves more than
                                tol (tension units) in an accepted step */
  int max_iter;              /* damped Newton iterations before TDV_ENOCONV */
} tdv_elastic_opts;

/** The defaults above; walls none, wall_position 0, wall_weight 5000,
 *  tol 1e-6 (a millionth of a unit tension edge: the energy is then
 *  converged to about 1e-14 relative), max_iter 1000. */
tdv_elastic_opts tdv_elastic_opts_default(void);

/** TDV_EINVAL naming the first parameter out of its domain: a negative or
 *  non-finite modulus, |iso| >= 1, eps <= 0, walls not a tdv_walls,
 *  tol <= 0, max_iter < 1. */
tdv_status tdv_elastic_opts_check(const tdv_elastic_opts *o, tdv_err *err);

/** What the last solve did. */
typedef struct tdv_elastic_report {
  double energy;   /* E at the solution (means, above) */
  double residual; /* largest cell-vertex move of the last step */
  int iterations;  /* damped Newton iterations (rejected steps included) */
} tdv_elastic_report;

/** Scratch memory (cell lists, residuals, the Hessian model's blocks,
 *  unknowns) for meshes of m's sizes (its topology is not read), the
 *  blocks with room for 16 ne (the sum over the cells of their face count
 *  squared, about 12.5 ne in a tissue): the functions below allocate
 *  again (through the core's allocator; TDV_ENOMEM) only for a topology
 *  whose cells need more, or a cell of more than 32 faces, and
 *  tdv_elastic_solve's first call makes the bridge's factorisation
 *  handle (geo->ldlt_alloc; the bridge's own memory then).  NULL on
 *  failure: TDV_EINVAL (NULL m), TDV_ENOMEM. */
typedef struct tdv_elastic_ws tdv_elastic_ws;
tdv_elastic_ws *tdv_elastic_ws_alloc(const tdv_mesh *m, tdv_err *err);

/** Free; NULL is a no-op. */
void tdv_elastic_ws_free(tdv_elastic_ws *ws);

/** The problem a solve works on: mesh (tension vertices fixed), the ring
 *  flags ring[nf] (NULL: no ring) and, for pinned walls, c_pin as
 *  pins[2 nv] (NaN for a cell that is not pinned; NULL without pinned
 *  walls). */
typedef struct tdv_elastic_problem {
  const tdv_mesh *m;
  const unsigned char *ring;
  const double *pins;
  const tdv_elastic_opts *opt;
} tdv_elastic_problem;

/** E at cell vertices r[2 nf] and, when grad is non-NULL, dE/dr into
 *  grad[2 nf] (0 for the fixed faces).  Faces of three boundary vertices
 *  enter with their r as given.  Errors: TDV_EINVAL (NULL, bad options,
 *  ws of another size), TDV_EDEGEN (no complete cell or no interior edge),
 *  TDV_ERANGE (a non-finite value, naming the face), TDV_ENOMEM (a
 *  topology needing more blocks: tdv_elastic_ws_alloc).  O(nf). */
tdv_status tdv_elastic_energy(tdv_elastic_ws *ws, const tdv_elastic_problem *p,
                              const double *r, double *E, double *grad,
                              tdv_err *err);

/** The residuals rho of the sum form (above; Nc E = sum rho_k^2) at r
 *  into res[cap], in a fixed order (cells in vertex order, then interior
 *  edges in id order; a cell's wall residuals follow its shape residuals,
 *  and slip walls add one only for a centroid beyond a wall); *n gets
 *  their count.  *ncell gets Nc.  Errors as tdv_elastic_energy, and
 *  TDV_ERANGE when cap is too small (*n then the count needed).  O(nf). */
tdv_status tdv_elastic_residuals(tdv_elastic_ws *ws, const tdv_elastic_problem *p,
                                 const double *r, double *res, size_t cap, size_t *n,
                                 tdv_idx *ncell, tdv_err *err);

/** A Hessian of E at r applied to v[2 nf], the fixed faces' entries of v
 *  ignored and of Hv zero.  exact = 1: the Newton Hessian
 *  2 (J^T J + sum_k rho_k d^2 rho_k) / Nc, indefinite in general; exact =
 *  0: the model of tdv_elastic_solve, in which each 2 x 2 block of the
 *  second-order part (one per polygon edge, one per interface) has its
 *  negative eigenvalues dropped, so the model is positive semidefinite and
 *  equals the Newton Hessian where every block is.  Errors as
 *  tdv_elastic_energy.  O(nf). */
tdv_status tdv_elastic_hessian_apply(tdv_elastic_ws *ws, const tdv_elastic_problem *p,
                                     const double *r, int exact, const double *v, double *Hv,
                                     tdv_err *err);

/** Minimise E over the free cell vertices from the warm start r[2 nf],
 *  which receives the solution (the fixed faces' circumcentres by
 *  geo->circumcenter).  Damped Newton (Levenberg-Marquardt): each
 *  iteration solves (K + d I) dx = -J^T rho in the sum form Nc E, whose
 *  curvature per unknown does not depend on the patch size, K assembled
 *  in block CSR and factorised by geo->ldlt_solve (the bridge's sparse
 *  LDLT, its analysis kept while the topology stays).  K is the Newton
 *  Hessian J^T J + sum_k rho_k d^2 rho_k (exact = 1 of
 *  tdv_elastic_hessian_apply) while the factorisation finds K + d I
 *  positive definite; where it does not, the iteration is spent and the
 *  model (exact = 0) takes over until a step is ten times shorter than
 *  the smaller of the last one and 0.1.  d is relative to K's largest
 *  diagonal entry, starts at 1e-8, and a step that lowers the energy is
 *  taken and d divided by 10 (not below 1e-11), one that does not is
 *  refused and d multiplied by 10 (so is a model found not positive
 *  definite by round-off).
 *  Converged when a step moves no vertex more than opt->tol (it is taken
 *  when it lowers the energy), or when one moving none more than
 *  100 opt->tol changes the energy by at most 1e-13 relative (stationary
 *  to round-off).  Errors: those of tdv_elastic_energy; TDV_ENOCONV after
 *  opt->max_iter iterations (r then holds the last accepted iterate) or
 *  when d exceeds 1e8 without a decrease; TDV_EINVAL for a table without
 *  the factorisation; TDV_ENOMEM (the blocks, above, or the handle); the
 *  other codes of geo->ldlt_solve and geo->circumcenter.  rep may be
 *  NULL.  Cost per iteration: one sparse factorisation of 2 x (free
 *  faces) unknowns. */
tdv_status tdv_elastic_solve(tdv_elastic_ws *ws, const tdv_elastic_problem *p,
                             const tdv_geom *geo, double *r, tdv_elastic_report *rep,
                             tdv_err *err);

/** Vertex-mean centroids of the complete cells (interior vertices) at cell
 *  vertices r[2 nf] into c[2 nv]; NaN for boundary vertices.  O(nf). */
void tdv_elastic_centroids(const tdv_mesh *m, const double *r, double *c);

/** The cells pinned walls hold: every complete cell with a boundary face
 *  gets pins[2v..2v+1] = its centroid at r, every other vertex NaN.
 *  *npinned gets the count.  O(nf). */
void tdv_elastic_pin(const tdv_mesh *m, const double *r, double *pins /* [2nv] */,
                     tdv_idx *npinned);

/** Complete cells whose centroid at r lies strictly inside the slip walls
 *  (|y_c| < position). */
tdv_idx tdv_elastic_cells_inside(const tdv_mesh *m, const double *r, double position);

/** Signed elastic interface length of interior edge e: |r_f' - r_f|,
 *  negative when u = r_f' - r_f points against t (u x (b - a) < 0 by the
 *  exact geo->cross_sign, so ties resolve alike on every machine; sign 0
 *  counts as positive).  Precondition: e interior (not checked). */
double tdv_elastic_interface_length(const tdv_mesh *m, const double *r, tdv_idx e,
                                    const tdv_geom *geo);

/** Interfaces of cells (interior edges with an interior endpoint) whose
 *  elastic interface points against t (strictly, by geo->cross_sign):
 *  bowties.  O(ne). */
tdv_idx tdv_elastic_bowties(const tdv_mesh *m, const double *r, const tdv_geom *geo);

/** After the flip of e (tdv_mesh_flip labels): the warm start of the two
 *  kite cell vertices, their interface rotated by 90 degrees about its
 *  midpoint, to the side along the new edge's t (reference §4.4; a
 *  rotation that leaves u . t = 0 goes counter-clockwise).  O(1). */
void tdv_elastic_after_flip(const tdv_mesh *m, tdv_idx e, double *r /* [2nf] */);

/** Mean isogonal strain: per interior edge whose kite's four vertices are
 *  complete cells, the least-squares linear map M from the kite's four
 *  centred tension vertices to their cells' four centred centroids
 *  (reference_code.md, isogonal strain); M averaged over those kites in
 *  edge order.  Its symmetric part U has eigenvalues u1 >= u2:
 *  *strain = (u1 - u2) / (u1 + u2) (the deviatoric part relative to the
 *  isotropic one, so a uniform dilation of the cells is no strain) and
 *  *angle in [0, pi) the axis of u1.  No such kite, or u1 + u2 <= 0:
 *  both 0.  O(ne). */
void tdv_elastic_iso_strain(const tdv_mesh *m, const double *r, double *centroids /* [2nv] */,
                            double *strain, double *angle);

#endif /* TDV_ELASTIC_H */
