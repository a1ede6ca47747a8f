/*
 * tdv_voronoi.h -- the cell tiling as the Voronoi dual of the tension
 * triangulation.
 *
 * Cell vertices are the circumcentres of the tension triangles, built by
 * geo->circumcenter (exact-then-rounded or double, design §2); cell i is the
 * polygon of the circumcentres of the faces around vertex i.  Boundary
 * vertices have no complete polygon and are not cells: they get area 0 and
 * are flagged.  The signed interface length of an edge is
 *     l = (|e| / 2) (cot alpha + cot alpha'),
 * alpha, alpha' the angles opposite the edge in its two triangles; l < 0
 * exactly when alpha + alpha' > pi, i.e. the Delaunay criterion is violated
 * (a "bowtie").  PAPER: eq:Delaunay.  Does NOT decide flips (tdv_t1.h).
 */
#ifndef TDV_VORONOI_H
#define TDV_VORONOI_H

#include "tdv_mesh.h"

/** Circumcentres of all faces into cc[2*nf] (x0 y0 x1 y1 ...).  Fails with
 *  the construction's code naming the face (TDV_EDEGEN when collinear or
 *  not representable, TDV_EINVAL for non-finite input), TDV_EINVAL for a
 *  NULL geo; cc is then partly written.  O(nf). */
tdv_status tdv_voronoi_vertices(const tdv_mesh *m, const tdv_geom *geo,
                                double *cc /* [2nf] */, tdv_err *err);

/** cot of the angle at vertex o of triangle (p, o, r): dot / |cross| of
 *  (p - o, r - o), the same for either order of p and r.  The sides are
 *  scaled by a power of two first, so the value is exact-scaled from
 *  2^-1074 to 2^1023.  The caller guarantees a non-degenerate triangle. */
double tdv_voronoi_cot(const double p[2], const double o[2], const double r[2]);

/** Signed interface length of edge e, (|e|/2)(cot alpha + cot alpha').  For
 *  a boundary edge, the one-sided value (|e|/2) cot alpha: the signed
 *  distance from the edge midpoint to the circumcentre of its one face.
 *  Precondition: the faces of e are not degenerate (no NaN check here; see
 *  tdv_voronoi_interface_lengths). */
double tdv_voronoi_interface_length(const tdv_mesh *m, tdv_idx e);

/** Signed interface lengths of all edges into ell[ne]; TDV_EDEGEN naming the
 *  face when one is degenerate (cross product exactly 0), TDV_ERANGE naming
 *  the edge when a value is not finite.  O(ne). */
tdv_status tdv_voronoi_interface_lengths(const tdv_mesh *m,
                                         double *ell /* [ne] */, tdv_err *err);

/** Cell polygons: for every vertex v, area[v] (signed shoelace area of the
 *  polygon of circumcentres cc around v, counter-clockwise positive),
 *  centroid cx[v], cy[v] (area centroid), mx[v], my[v] (plain mean of the
 *  polygon's vertices, as the reference measures elongation), and
 *  is_cell[v] = 1 for interior vertices.  Boundary vertices: area 0,
 *  centroids = the vertex position, is_cell 0.  Any output pointer may be
 *  NULL.  A cell of zero area gets its vertex mean as area centroid.  O(ne). */
void tdv_voronoi_cells(const tdv_mesh *m, const double *cc /* [2nf] */,
                       double *area, double *cx, double *cy, double *mx,
                       double *my, unsigned char *is_cell /* all [nv] */);

#endif /* TDV_VORONOI_H */
