/*
 * tdv_measure.h -- what a run measures at an output step: the order
 * parameters of the tension triangles and the shape of the cell patch.
 * PAPER: eq:LTC_definition, sec:coarse_graining; reference_code.md §7.
 *
 *  q, N, Q      mean anisotropy, unweighted nematic order |<e^{2i phi}>| and
 *               weighted |<q e^{2i phi}>| over ALL faces, boundary ring
 *               included, as the reference measures them;
 *  elongation   sqrt(a_t / a_0), a = dx / dy with dx, dy the 80th-minus-20th
 *               percentile spreads (linear interpolation between order
 *               statistics) of the vertex-mean centroids of the cells
 *               (interior vertices), a_0 of the reference frame (t = 0);
 *  aspect_ratio sqrt(m1 / m2), m1 >= m2 the eigenvalues of
 *               M0^{-1/2} M M0^{-1/2}, M the second-moment tensor of the same
 *               centroids about their mean and M0 that of the reference
 *               frame: the aspect-ratio change of the linear map that best
 *               carries the reference patch onto the current one (1 at t = 0,
 *               comparable with the eigenvalue ratio of the mean-field U);
 *  bowties      interior edges with negative signed interface length,
 *               decided exactly: strictly positive in-circle sign (geo);
 *  and, of the tension patch itself (tdv_measure_patch, docs/free_patch.md),
 *  its boundary perimeter, isoperimetric ratio, the share of its faces in
 *  the homeostatic ring, the active faces at its boundary, the boundary
 *  edges whose cell vertex lies outside the patch and the mean corner angle
 *  at the boundary vertices.
 * Does not decide anything; does not print.
 */
#ifndef TDV_MEASURE_H
#define TDV_MEASURE_H

#include "tdv_ltc.h"
#include "tdv_mesh.h"

typedef struct tdv_measure {
  tdv_idx cells;        /* interior vertices */
  double q, N, Q;       /* triangle order parameters */
  double theta;         /* axis of the mean nematic, [0, pi) */
  double elongation;    /* sqrt(a_t / a_0) */
  double aspect_ratio;  /* see above */
  tdv_idx bowties;      /* interior edges with l < 0 */
} tdv_measure;

typedef struct tdv_measure_ws tdv_measure_ws;

/** What a measurement keeps from an earlier frame: the reference frame of
 *  elongation and aspect_ratio.  Plain data, so that a checkpoint saves it
 *  and a resumed run measures as the uninterrupted one; a new value kept
 *  across frames belongs here. */
typedef struct tdv_measure_reference {
  int has_reference;  /* 0 until the first tdv_measure_take */
  double dx0, dy0;    /* the reference frame's percentile spreads */
  double m0_isqrt[3]; /* M0^{-1/2} as (xx, xy, yy) */
} tdv_measure_reference;

/** Workspace for meshes of nv vertices, ne edges, nf faces (sizes never
 *  change: flips keep them).  NULL on failure: TDV_EINVAL (a count < 1),
 *  TDV_ENOMEM. */
tdv_measure_ws *tdv_measure_ws_alloc(tdv_idx nv, tdv_idx ne, tdv_idx nf, tdv_err *err);

/** Free; NULL is a no-op. */
void tdv_measure_ws_free(tdv_measure_ws *ws);

/** Measure m with cell vertices cc[2nf] (tdv_voronoi_vertices).  The first
 *  call, or any call with set_reference = 1, makes this frame the reference
 *  of elongation and aspect_ratio.  Errors: TDV_EINVAL (ws sized for
 *  another mesh; a non-finite position, from tdv_ltc_faces), TDV_EDEGEN (a
 *  degenerate face, named), TDV_EDEGEN when fewer than 2 cells, the patch
 *  has zero spread or the reference second moment is singular, TDV_ERANGE
 *  for a non-finite value.  O(nf + nv log nv). */
tdv_status tdv_measure_take(tdv_measure_ws *ws, const tdv_mesh *m, const tdv_geom *geo,
                            const double *cc /* [2nf] */, int set_reference,
                            tdv_measure *out, tdv_err *err);

/** The shape of the tension patch and of its homeostatic ring. */
typedef struct tdv_patch_shape {
  double perimeter;       /* sum of the boundary edge lengths, tension space */
  double isoperimetric;   /* 4 pi A / perimeter^2, A the total face area: 1 for
                             a disk, pi / 4 for a square */
  double ring_fraction;   /* faces with ring[f] = 1, over all faces */
  double boundary_active; /* faces with a boundary vertex and ring[f] = 0, over
                             the faces with a boundary vertex */
  double boundary_obtuse; /* boundary edges whose face has an angle > pi/2
                             opposite them (the face's circumcentre, a cell
                             vertex, lies beyond the edge: one-sided interface
                             length < 0, tdv_voronoi_interface_length), over
                             all boundary edges */
  double boundary_angle;  /* mean angle of the triangle corners at the boundary
                             vertices, pi (nb - 2) / corners: the outline's
                             interior angles sum to pi (nb - 2) for nb boundary
                             vertices, so this is topological; pi / 3 on every
                             lattice patch, below it when the boundary vertices
                             hold more corners than equilateral triangles fit */
} tdv_patch_shape;

/** The patch shape of m with the ring flags ring[nf] (1 = homeostatic).
 *  Sums in index order (faces, then edges).  Errors: TDV_EINVAL (NULL
 *  argument), TDV_EDEGEN (no boundary edge, or a total area <= 0),
 *  TDV_ERANGE (a non-finite value).  *out untouched on failure.  O(nv + ne). */
tdv_status tdv_measure_patch(const tdv_mesh *m, const unsigned char *ring /* [nf] */,
                             tdv_patch_shape *out, tdv_err *err);

/** The LTC of every face from the last tdv_measure_take (length nf), e.g.
 *  for colouring pictures. */
const tdv_ltc *tdv_measure_ltc(const tdv_measure_ws *ws);

/** The reference of ws, to read or to overwrite (restoring a run). */
tdv_measure_reference *tdv_measure_reference_of(tdv_measure_ws *ws);

#endif /* TDV_MEASURE_H */
