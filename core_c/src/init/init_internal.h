/*
 * init_internal.h -- helpers shared by the initial-condition builders
 * (init_lattice.c, init_disks.c), defined in init_common.c.  Not public.
 */
#ifndef TDV_INIT_INTERNAL_H
#define TDV_INIT_INTERNAL_H

#include "tdv/tdv_geom.h"
#include "tdv/tdv_init.h"
#include "tdv/tdv_mesh.h"

/** Delaunay triangulation of n points xy[2n] by geo->delaunay into a new
 *  array *tri[3 *nf] (canonical order), freed by the caller.  Errors of
 *  geo->delaunay, TDV_ENOMEM; *tri NULL then. */
/** The checks every kind starts with (geo and rng non-NULL, the options
 *  valid: TDV_EINVAL), then the nx * ny points xy[2 nx ny], zeroed (what
 *  names them in an allocation failure).  NULL with err filled. */
double *tdvi_init_points(const tdv_init_opts *o, const tdv_geom *geo, const gsl_rng *rng,
                         const char *what, tdv_err *err);

tdv_status tdvi_init_delaunay(const tdv_geom *geo, tdv_idx n, const double *xy,
                              tdv_idx **tri, tdv_idx *nf, tdv_err *err);

/** Mean length of the ne edges of m, summed in edge order; 0 for ne = 0. */
double tdvi_init_mean_edge(const tdv_mesh *m);

/** Apply t -> diag(sqrt(1+s), 1/sqrt(1+s)) t to every vertex of m. */
void tdvi_init_shear(tdv_mesh *m, double s);

/** Clean the face set keep[nf] (1 kept, 0 removed) of the disk m until the
 *  kept faces form one manifold disk: re-add enclosed holes, remove
 *  dangling triangles, resolve pinched vertices, keep the largest piece,
 *  repeated until nothing changes (tie-breaks in tdv_init.h).  TDV_EDEGEN
 *  when no face is left, TDV_ENOMEM. */
tdv_status tdvi_init_cleanup(const tdv_mesh *m, unsigned char *keep,
                             tdv_err *err);

/** New mesh of the kept faces of m (keep may be NULL: all), in face order,
 *  each face starting at the origin of its face_he, over the used vertices
 *  renumbered in ascending order; then centred (mean vertex at the origin)
 *  and scaled to mean edge 1, every position checked finite (TDV_ERANGE).
 *  Other errors those of tdv_mesh_alloc.  NULL on failure. */
tdv_mesh *tdvi_init_finish(const tdv_mesh *m, const unsigned char *keep,
                           tdv_err *err);

#endif /* TDV_INIT_INTERNAL_H */
