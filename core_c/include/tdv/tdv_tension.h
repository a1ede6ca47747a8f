/*
 * tdv_tension.h -- local tension dynamics: one explicit Euler step of the
 * per-triangle feedback on the half-edge tensions.  PAPER: eq:tension-dyn,
 * eq:tension-dyn-source, app:passive_tension; reference_code.md §2.
 *
 * Every face owns its three half-edges (tdv_fields.h) and updates only them
 * (reference §1.2, §2.2).  For an active face with totals T_i and passive
 * parts Tp_i, time in units of tau:
 *     dT_i/dt  = g_i - (1/3) sum_j g_j,       dTp_i/dt = -rate Tp_i,
 *     g_i      = f(T_i) - rate Tp_i + (e_i^T N_S e_i) T_i,
 * with f(T) = T^n - cutoff T^(n+1) (law power_cutoff, the reference code) or
 * f(T) = Tbar (T/Tbar)^n with Tbar the face's own mean tension (law power,
 * the paper).  The passive decay sits inside the mean-subtracted bracket,
 * so the face's perimeter sum_i T_i is conserved: lost passive tension is
 * spread over the three edges.  Faces of the boundary ring (any vertex on
 * the boundary, reference §6.3) are homeostatic instead:
 *     dT_i/dt = -rate (T_i - Tbar),           dTp_i/dt = 0.
 * Does NOT flatten (tdv_flatten.h) and does not hand tensions over at flips
 * (tdv_t1.h).
 */
#ifndef TDV_TENSION_H
#define TDV_TENSION_H

#include "tdv_fields.h"
#include "tdv_mesh.h"

/** The feedback law f(T) of the active faces. */
typedef enum tdv_tension_law {
  /* f = T^n - cutoff T^(n+1): the reference code's law (reference §2.1).
   * Not scale-free: tensions must stay near 1.  Linear growth rate of a
   * deviation at T = 1: n - (n + 1) cutoff (2.5 for the defaults). */
  TDV_LAW_POWER_CUTOFF = 0,
  /* f = Tbar (T/Tbar)^n, Tbar = the face's mean tension (sum_i T_i / 3).
   * The paper's law; with Tbar local it is homogeneous of degree 1, so the
   * dynamics are scale-free and a small deviation grows at rate n. */
  TDV_LAW_POWER = 1
} tdv_tension_law;

/** Options of the tension step; plain values, defaults from
 *  tdv_tension_opts_default(), validated by tdv_tension_opts_check(). */
typedef struct tdv_tension_opts {
  tdv_tension_law law;    /* default TDV_LAW_POWER_CUTOFF */
  double n;               /* feedback exponent, >= 1; default 4 */
  double cutoff;          /* saturation of power_cutoff, >= 0; default 0.3 */
  double rate;            /* passive decay rate 1/tau_v, per tau, >= 0; 6 */
  double ring_rate;       /* homeostasis rate of the boundary ring, per tau,
                             >= 0; default 6 (the reference's: = rate) */
  double source_strength; /* |N_S| per tau, >= 0; 0 (default) = no source */
  double source_angle;    /* axis of N_S, radians, finite; default 0 */
  double dt;              /* time step, tau, > 0; default 0.005 */
} tdv_tension_opts;

/** The reference code's values (reference §2.6): power_cutoff, n = 4,
 *  cutoff = 0.3, rate = ring_rate = 6, no source, dt = 0.005. */
tdv_tension_opts tdv_tension_opts_default(void);

/** Validate opt: law one of the enum, every number finite, n >= 1,
 *  cutoff >= 0, rate >= 0, ring_rate >= 0, source_strength >= 0, dt > 0.
 *  TDV_EINVAL naming the first bad field. */
tdv_status tdv_tension_opts_check(const tdv_tension_opts *opt, tdv_err *err);

/** 1 when face f belongs to the homeostatic boundary ring by the
 *  reference's rule: one of its three vertices lies on the boundary
 *  (reference §1.1, Face.is_bdry; §6.3 passive_faces).  O(1). */
int tdv_tension_face_homeostatic(const tdv_mesh *m, tdv_idx f);

/** ring[f] = tdv_tension_face_homeostatic(m, f) for every face: the ring
 *  of the current topology.  A run fixes it once at t = 0 by face id (face
 *  ids survive flips; [passive] ring = static, the reference's) or
 *  recomputes it every step (ring = dynamic).  O(nf). */
void tdv_tension_ring(const tdv_mesh *m, unsigned char *ring /* [nf] */);

/** Right-hand side of one triangle: the rates dT[3] and dTp[3] (per tau) of
 *  the tensions T[3] (> 0) and Tp[3] of its three edges, by the law of opt
 *  (homeostatic = 0) or the boundary-ring homeostasis (homeostatic != 0).
 *  edge[6] = the three tension-space edge vectors (x0 y0 x1 y1 x2 y2, any
 *  length > 0, either sign) give e_i of the source term
 *      e_i^T N_S e_i = strength cos 2(theta_i - angle),
 *  theta_i the direction of edge i; edge may be NULL when source_strength
 *  is 0.  The source acts on active faces only.  opt must pass
 *  tdv_tension_opts_check (not re-checked).  sum_i dT[i] = 0 up to
 *  round-off.  PAPER: eq:tension-dyn, eq:tension-dyn-source.
 *  Errors: TDV_EINVAL (T not finite and > 0, Tp not finite, edge NULL with
 *  a source), TDV_EDEGEN (a zero edge vector with a source), TDV_ERANGE (a
 *  rate overflowed).  dT, dTp untouched on failure.  O(1). */
tdv_status tdv_tension_rhs(const tdv_tension_opts *opt, int homeostatic,
                           const double T[3], const double Tp[3],
                           const double *edge /* [6] or NULL */, double dT[3],
                           double dTp[3], tdv_err *err);

/** One explicit Euler step of length opt->dt: every face, in id order,
 *  writes T_i += dt dT_i and Tp_i += dt dTp_i onto its own three half-edges
 *  (face_he[f], its next, its next's next), with the rates of
 *  tdv_tension_rhs (edge vectors from the mesh positions; face f
 *  homeostatic when ring[f] != 0; ring NULL: no face is).  Boundary half-edges (no face) are not
 *  written.  Each face's sum of its three T is conserved to round-off.
 *  Errors: TDV_EINVAL (bad opt, f->nhe != 2 m->ne, or a bad input tension
 *  naming the half-edge), TDV_EDEGEN (zero-length edge with a source),
 *  TDV_ERANGE naming face and half-edge when a new value is not finite or
 *  a new T is <= 0 (no clamping).  All-or-nothing: every new value is
 *  computed and checked (into f->next) before any is written to T and Tp,
 *  so those are unchanged on failure.  Deterministic (each face reads only
 *  what it writes).  O(nf). */
tdv_status tdv_tension_step(const tdv_mesh *m, tdv_fields *f,
                            const unsigned char *ring /* [nf] or NULL */,
                            const tdv_tension_opts *opt, tdv_err *err);

#endif /* TDV_TENSION_H */
