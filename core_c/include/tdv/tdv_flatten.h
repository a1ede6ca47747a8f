/*
 * tdv_flatten.h -- flattening: move the tension vertices so that edge
 * lengths fit the intrinsic tensions in least squares, then relax the
 * intrinsic tensions toward the new lengths.  PAPER: alg:tissue-sim (steps
 * 2 and 3); reference_code.md §2.3, §3.1-§3.3.
 *
 * Objective over all positions t_i (reference §3.1):
 *   E = 1/2 sum_e (|t_a - t_b| - lbar_e)^2
 *     + (mu_C/2) sum_f relu(c A0 - A_f)^2 + (mu_A/2) sum_f (A_f - A0_f)^2,
 * lbar_e the target of edge e (tdv_flatten_targets), A0_f = A0 or, with
 * opts.area_target, that face's target (tdv_flatten_area_targets), A_f the signed
 * (counter-clockwise positive) area of face f, mu_C = mu_collapse (1, the
 * reference's 100 mu_A) and c = relu_frac (1/4).  The area pull fixes the
 * global scale and the relu keeps triangles from collapsing or inverting;
 * E is invariant under rigid motions, which nothing pins (the gauge stage,
 * tdv_gauge.h, removes drift).  With the residual vector r = (edge
 * residuals, sqrt(mu_A)(A_f - A0_f), sqrt(mu_C) relu(c A0 - A_f)),
 * E = |r|^2 / 2, minimised by damped (Levenberg-Marquardt) iterations
 * whose linear steps the bridge solves: Newton steps on the exact Hessian
 * H by multigrid-preconditioned CG, through a solver handle that the
 * workspace keeps across calls (geo->spd_*, default), or Gauss-Newton
 * steps on the sparse Jacobian J by sparse Cholesky (geo->lsq_solve, on
 * request, the oracle); the damping also removes the rigid-motion null
 * space.  Builds H or J and r; the bridge solves.
 */
#ifndef TDV_FLATTEN_H
#define TDV_FLATTEN_H

#include "tdv_fields.h"
#include "tdv_geom.h"
#include "tdv_mesh.h"

/** How each linear step is solved. */
typedef enum tdv_flatten_solver {
  /* Newton steps by geo->spd_solve: conjugate gradients preconditioned by
   * geometric multigrid, to an adaptive relative residual <= `forcing`;
   * O(n) per iteration; the hierarchy is cached in the workspace
   * (default). */
  TDV_FLATTEN_MULTIGRID = 0,
  /* Gauss-Newton steps by geo->lsq_solve: sparse Cholesky of J^T J, exact;
   * O(n^1.5) on planar meshes. */
  TDV_FLATTEN_CHOLESKY = 1
} tdv_flatten_solver;

/** Options of the flattening; plain values, tdv_flatten_opts_default(). */
typedef struct tdv_flatten_opts {
  double mu_A;        /* modulus of the area pull, >= 0; default 0.01
                         (reference) */
  double A0;          /* reference triangle area, > 0; default sqrt(3)/4 */
  double mu_collapse; /* modulus of the anti-collapse term, >= 0; default 1
                         (the reference's 100 mu_A, reference §3.1) */
  double relu_frac;   /* its threshold c A0 as a fraction c of A0, >= 0; 1/4 */
  double gtol;        /* stop when max |dE/dx| <= gtol * Lbar, Lbar the mean
                         target; > 0; default 1e-10 (see flatten.c) */
  double xtol;        /* or when an accepted step moves no coordinate by
                         more than xtol * (Lbar + max |x|); >= 0; 1e-14 */
  double damping;     /* smallest Levenberg-Marquardt damping lambda, added
                         as lambda |dx|^2 (units of J^T J, i.e. 1), > 0;
                         default 1e-9 */
  int max_iter;       /* linear solves allowed, >= 1; default 50 */
  tdv_flatten_solver solver; /* default TDV_FLATTEN_MULTIGRID */
  double forcing;     /* multigrid: largest relative residual of a linear
                         solve and that of the first, in (0, 1); later ones
                         follow the convergence (flatten.c); default 1e-2 */
  int cg_max_iter;    /* multigrid: CG iterations per solve, >= 1; 200 */
  const double *area_target; /* [nf] or NULL: the area each face's pull aims
                         at (tdv_flatten_area_targets); NULL, the default:
                         A0 for every face.  The anti-collapse threshold
                         stays relu_frac A0 */
  int predict;        /* 1: start from the positions moved by the
                         displacement of ws's last successful solve when
                         that lowers E (a predictor from the previous
                         step's motion, tdv_flatten_solve); 0: from the
                         positions; default 1 */
} tdv_flatten_opts;

/** The defaults listed above. */
tdv_flatten_opts tdv_flatten_opts_default(void);

/** Validate opt against the ranges above; TDV_EINVAL naming the field. */
tdv_status tdv_flatten_opts_check(const tdv_flatten_opts *opt, tdv_err *err);

/** What one solve did, measured at the positions it returns (or, on
 *  failure, at the best positions it reached, which are not committed). */
typedef struct tdv_flatten_report {
  int iterations;   /* linear solves performed (0: already converged) */
  long linear_iterations; /* CG iterations over all solves (0: Cholesky) */
  double rms_edge;  /* sqrt(mean_e r_e^2), r_e = |t_a - t_b| - lbar_e */
  double max_grad;  /* max_i |dE/dx_i| */
  double energy;    /* E */
} tdv_flatten_report;

/** Workspace for meshes of nv vertices, ne edges and nf faces: residuals,
 *  gradients, trial positions and the Hessian's blocks, allocated once; the
 *  Jacobian's triplets at the first Cholesky solve; and the bridge's solver
 *  handle at the first multigrid solve, through that call's geo->spd_alloc
 *  (a later call with a table of another spd_alloc frees it and allocates
 *  anew).  The handle keeps the multigrid hierarchy from call to call, and
 *  ws keeps the displacement of its last successful solve (the predictor,
 *  tdv_flatten_opts predict), so a solve depends on the sequence of solves
 *  done with ws before it (within its tolerances; the same sequence gives
 *  the same bits).  Opaque. */
typedef struct tdv_flatten_ws tdv_flatten_ws;

/** Allocate; NULL with err filled (TDV_EINVAL for counts < 1 or too large
 *  for int32 indices, TDV_ENOMEM).  O(nv + ne + nf) memory. */
tdv_flatten_ws *tdv_flatten_ws_alloc(tdv_idx nv, tdv_idx ne, tdv_idx nf,
                                     tdv_err *err);

/** Free, the solver handle included (through the table that allocated it,
 *  which must still be valid); NULL is a no-op. */
void tdv_flatten_ws_free(tdv_flatten_ws *ws);

/** Save the state of ws's solver handle (its schedule and the matrix and
 *  points of its last build; tdv_geom spd_save) and the displacement of its
 *  last solve (the predictor's) into one block of memory
 *  that ws owns, *state, of *bytes bytes (fixed for ws's sizes; valid
 *  until the next save or restore, or tdv_flatten_ws_free).  A workspace
 *  that never solved by multigrid saves "no handle".  Errors: TDV_EINVAL
 *  (NULL, a table without spd_save), TDV_ENOMEM (the block, allocated at
 *  the first call), TDV_EINTERNAL (a handle of other sizes), and those of
 *  spd_save.  O(nv + ne). */
tdv_status tdv_flatten_ws_save(tdv_flatten_ws *ws, const tdv_geom *geo, void **state,
                               size_t *bytes, tdv_err *err);

/** Make ws's solver and predictor give the results of the saved ones from the contents
 *  of the block of tdv_flatten_ws_save (which the caller may overwrite
 *  with the block of another workspace of the same sizes, e.g. from a
 *  checkpoint): allocates the handle through geo and rebuilds the saved
 *  hierarchy (tdv_geom spd_restore), so a resumed run flattens to the same
 *  bits.  Errors: TDV_EINVAL (no block, sizes not ws's, a predictor flag
 *  not 0 or 1, a table without spd_restore), TDV_ENOMEM and those of spd_restore.  Cost: one build. */
tdv_status tdv_flatten_ws_restore(tdv_flatten_ws *ws, const tdv_geom *geo, tdv_err *err);

/** The target of a boundary edge, which has one face. */
typedef enum tdv_boundary_target {
  /* the mean of its two half-edges, as for every edge (the reference's):
   * the faceless half-edge follows the geometry only through the
   * relaxation, so the target moves at half its face's rate (reference
   * §2.2) */
  TDV_BOUNDARY_TARGET_MEAN = 0,
  /* its face's half-edge alone: the edge moves at its one triangle's rate,
   * as eq:tension-dyn gives it */
  TDV_BOUNDARY_TARGET_FACE = 1
} tdv_boundary_target;

/** Targets of the flattening: lbar[e] = (T[2e] + T[2e+1]) / 2 for every
 *  interior edge; for a boundary edge as `boundary` says.  TDV_EINVAL when
 *  f->nhe != 2 m->ne, `boundary` is not one of the enum, or a target is not
 *  finite and > 0 (naming the edge); lbar then partly written.  O(ne). */
tdv_status tdv_flatten_targets(const tdv_mesh *m, const tdv_fields *f,
                               tdv_boundary_target boundary, double *lbar /* [ne] */,
                               tdv_err *err);

/** What each face's area pull aims at. */
typedef enum tdv_area_pull {
  /* A0 for every face (the reference's) */
  TDV_AREA_PULL_ABSOLUTE = 0,
  /* for every face the mean area of the faces at the step's start */
  TDV_AREA_PULL_MEAN = 1,
  /* A0 for the active faces; for a ring face its own area at the step's
   * start: no pull that outlasts the step */
  TDV_AREA_PULL_RING_FREE = 2,
  /* A0 for the active faces; for a ring face its own area at the step's
   * start plus A0 less the ring's mean area then: the ring's faces share
   * one pull on their mean area, and none acts on how it is shared */
  TDV_AREA_PULL_RING_MEAN = 3
} tdv_area_pull;

/** The area targets target[nf] of `mode` (see tdv_area_pull) from the
 *  positions of m, ring[nf] the homeostatic ring (1) and A0 > 0; free face
 *  slots get A0 (never read).  TDV_EINVAL for a NULL argument, an unknown
 *  mode, A0 not finite and > 0, or a ring mode without ring faces.  O(nf). */
tdv_status tdv_flatten_area_targets(const tdv_mesh *m, const unsigned char *ring,
                                    tdv_area_pull mode, double A0,
                                    double *target /* [nf] */, tdv_err *err);

/** Energy E of the positions of m against the targets lbar[ne] (> 0), and,
 *  when grad is non-NULL, its gradient grad[2 nv] = J^T r, ordered
 *  (x0, y0, x1, y1, ...).  Errors: TDV_EINVAL (bad opt, sizes not those of
 *  ws, bad target), TDV_EDEGEN (an edge of zero length: no gradient).
 *  O(ne + nf). */
tdv_status tdv_flatten_energy(const tdv_mesh *m, const double *lbar,
                              const tdv_flatten_opts *opt, tdv_flatten_ws *ws,
                              double *E, double *grad /* [2nv] or NULL */,
                              tdv_err *err);

/** Minimise E over the positions of m, warm-started from them, and write
 *  the minimiser into m->x, m->y.  With opt->predict, and after a
 *  successful solve with ws, the start is instead the positions moved by
 *  that solve's displacement (its minimiser less its positions on entry),
 *  when E is lower there and the positions are not converged already: a
 *  time step moves the minimiser by about the last step's motion, so the
 *  first Newton step starts about ten times closer (docs/solver.md).  Each
 *  iteration solves, from dx = 0,
 *      (H + lambda I) dx = -g   (solver multigrid: geo->spd_solve, H the
 *                                Hessian, to the relative residual that the
 *                                convergence needs, at most opt->forcing),
 *      min |J dx + r|^2 + lambda |dx|^2   (solver cholesky: geo->lsq_solve).
 *  A step is accepted when E does not increase, or stays within its
 *  round-off band while max |grad| decreases; lambda then shrinks tenfold
 *  down to opt->damping, else grows tenfold.  Newton steps raise lambda
 *  above the rotation's curvature when it is negative, and fall back to
 *  J^T J at an iterate where the solver finds H not positive definite.
 *  Stops on max |grad| <= gtol Lbar (checked before the first solve, so
 *  compatible targets cost no solve) or on an accepted step below xtol.
 *  rep (may be NULL) gets the report.
 *  Errors: TDV_EINVAL (NULL, bad opt, geo without the chosen solver, sizes
 *  differ from ws, bad target), TDV_EDEGEN (a zero-length edge at the
 *  start, or a system that the solver finds not positive definite even in
 *  its Gauss-Newton form), TDV_ENOCONV (max_iter solves without
 *  convergence; the message names the count, max |grad| and the RMS edge
 *  residual; or a linear solve that did not converge), TDV_ENOMEM (the
 *  solver's handle or the triplets), and any other status of the solver.
 *  Positions are committed only on success: on failure m is unchanged
 *  (accepted iterates always have finite energy, hence finite positions:
 *  every vertex is in a face); ws stays usable.
 *  Cost: O(ne + nf) per iteration plus the linear solve (multigrid: O(n)
 *  per CG iteration, 2-4 solves after a time step, the hierarchy rebuilt
 *  every ~10 calls; Cholesky O(n^1.5)).  Deterministic: arithmetic in id
 *  order, no tie-breaks; a multigrid solve also depends on the solves that
 *  ws did before (see tdv_flatten_ws). */
tdv_status tdv_flatten_solve(tdv_mesh *m, const double *lbar /* [ne] */,
                             const tdv_geom *geo, const tdv_flatten_opts *opt,
                             tdv_flatten_ws *ws, tdv_flatten_report *rep,
                             tdv_err *err);

/** Relax every half-edge's intrinsic total tension toward the geometric
 *  length l of its edge (reference §2.3), integrated exactly over dt:
 *      T <- l + (T - l) exp(-relax dt);
 *  relax = +inf is the exact reset T = l (PAPER: alg:tissue-sim step 3).
 *  Tp is not touched.  relax in 1/tau (>= 0 or +inf; 400 = the reference's
 *  e^-2 per step at dt = 0.005), dt in tau (> 0, finite).
 *  Errors: TDV_EINVAL (bad relax or dt, f->nhe != 2 m->ne), TDV_ERANGE
 *  naming the half-edge when a new T is not finite and > 0 (a zero-length
 *  edge reset exactly).  All-or-nothing: f unchanged on failure.  O(ne). */
tdv_status tdv_flatten_relax(const tdv_mesh *m, tdv_fields *f, double relax,
                             double dt, tdv_err *err);

#endif /* TDV_FLATTEN_H */
