/*
 * tdv_mesh_io.h -- the final.mesh snapshot: a plain-text file holding the
 * tension triangulation, its cell tiling and the per-half-edge tensions,
 * which `[initial] kind = file` loads back (DESIGN §6).
 *
 * Format version 2 (one record per line, fields separated by one blank,
 * every double printed %.17g so it reads back to the same bits; the C
 * locale, which the tdv program never changes):
 *
 *   # tdv mesh 2                           first line: the format version
 *   # revision <git revision>              further '#' lines: comments on
 *   # ...                                  units and conventions (below)
 *   vertices NV
 *   <id> <x> <y> <cx> <cy> <cell>          NV lines, id = 0 .. NV-1
 *   faces NF
 *   <id> <v0> <v1> <v2> <ccx> <ccy> <ring> NF lines, id = 0 .. NF-1
 *   half-edges NHE
 *   <id> <orig> <dest> <face> <T> <Tp>     NHE = 2 NE lines, id = 0 .. NHE-1
 *
 * Conventions.  (x, y) is the tension-space position t_i of the cell's
 * vertex, dimensionless (tensions have mean about 1).  cell = 1 for an
 * interior vertex, whose (cx, cy) is the area centroid of its Voronoi cell;
 * cell = 0 for a boundary vertex, which is not a cell, with (cx, cy) =
 * (x, y).  Faces are counter-clockwise, v0 the origin of the face's first
 * half-edge (face_he); (ccx, ccy) is the cell vertex of the face (the
 * circumcentre of its tension triangle in the Voronoi model), in the same
 * units; ring = 1 for a face of the homeostatic boundary ring, else 0.  Half-edges 2e
 * and 2e+1 are twins; face is -1 on the boundary; T is the total intrinsic
 * tension the face wants for the edge, Tp the passive part (active =
 * T - Tp).
 *
 * Reading rebuilds the mesh from the faces in id order with
 * tdv_mesh_alloc, so vertex and face ids (and each face's first
 * half-edge) are those of the file, while edge ids become canonical
 * (sorted by vertex pair, tdv_mesh.h).  The tensions are therefore
 * matched by their (orig, dest) pair, not by id: a mesh whose edges were
 * flipped reads back with other half-edge ids and the same tension on
 * every directed edge, and from then on writes the same bytes.  The cell
 * flags of the vertices and their centroids are checked (finite, flags
 * matching the boundary) but not kept: they follow from the positions and
 * the cell vertices (tdv_voronoi.h).  The cell vertices and ring flags of
 * the faces are state (a run's cells need not be the circumcentres, and
 * the static ring is fixed at t = 0) and are returned.
 */
#ifndef TDV_MESH_IO_H
#define TDV_MESH_IO_H

#include <stdio.h>

#include "tdv_fields.h"
#include "tdv_mesh.h"
#include "tdv_status.h"

/** The version this build writes and reads ("# tdv mesh 1"). */
#define TDV_MESH_IO_VERSION 2

/** The per-face state a mesh file holds besides the triangulation: cell
 *  vertices [2 nf] and homeostatic-ring flags [nf] (0 or 1). */
typedef struct tdv_mesh_io_faces {
  double *cell_vertices;
  unsigned char *ring;
} tdv_mesh_io_faces;

/** Free the arrays of *faces and set them NULL; NULL is a no-op. */
void tdv_mesh_io_faces_free(tdv_mesh_io_faces *faces);

/** Write m, its tensions f, cell vertices cc[2 nf] (tdv_voronoi_vertices
 *  in the Voronoi model) and ring flags ring[nf] (NULL: no face is in the
 *  ring) to fp in the format above, with revision (one line, no newline in
 *  it) in the header; cell centroids come from tdv_voronoi_cells.  Errors: TDV_EINVAL (NULL, f->nhe != 2 ne, a newline
 *  in revision), TDV_ERANGE naming the first non-finite value (nothing
 *  written then), TDV_ENOMEM, TDV_EIO (a write failed; fp holds a partial
 *  file).  O(nv + ne). */
tdv_status tdv_mesh_io_write(FILE *fp, const tdv_mesh *m, const tdv_fields *f,
                             const double *cc /* [2nf] */,
                             const unsigned char *ring /* [nf] or NULL */,
                             const char *revision, tdv_err *err);

/** tdv_mesh_io_write to the file at path, replaced atomically
 *  (tdv_file.h): a kill or a failure leaves the old file whole.  Its codes;
 *  TDV_EINVAL for a NULL path, TDV_EIO when the file cannot be written; on
 *  failure path keeps its old contents. */
tdv_status tdv_mesh_io_write_path(const char *path, const tdv_mesh *m,
                                  const tdv_fields *f,
                                  const double *cc /* [2nf] */,
                                  const unsigned char *ring /* [nf] or NULL */,
                                  const char *revision, tdv_err *err);

/** Read the file at path into a new mesh *m and new tensions *f (free with
 *  tdv_mesh_free and tdv_fields_free) and, when faces is non-NULL, the
 *  cell vertices and ring flags of the faces into new arrays of *faces
 *  (tdv_mesh_io_faces_free).  Strict: the first line must name
 *  version 2; '#' lines only before the first section; the sections in
 *  the order above with exactly the announced number of records and
 *  nothing after them; ids in order; every number a finite decimal
 *  (tdv_ini_decimal: the scene reader's rule, no hex); lines end in LF or
 *  CR LF and hold no NUL byte; the faces must form one disk (one
 *  component, one boundary loop, V - E + F = 1, manifold: tdv_mesh_check);
 *  with geo (may be NULL: topology only) every face strictly
 *  counter-clockwise by geo->orient2d and, when geo->circumcenter is set,
 *  with a representable circumcentre, each refused at its own line; every
 *  half-edge of the rebuilt mesh given once by (orig, dest), with its
 *  face; cell flags matching the boundary; ring flags 0 or 1.  Errors:
 *  TDV_EINVAL (NULL), TDV_EIO (cannot open or read, or a folder, with the
 *  system's error), TDV_EPARSE with the message "mesh_io <path>:<line>:
 *  what is wrong", TDV_ENOMEM.  On failure *m and *f are NULL and *faces
 *  holds NULL arrays.
 *  O(nv + ne log ne). */
tdv_status tdv_mesh_io_read(const char *path, const tdv_geom *geo, tdv_mesh **m, tdv_fields **f,
                            tdv_mesh_io_faces *faces, tdv_err *err);

#endif /* TDV_MESH_IO_H */
