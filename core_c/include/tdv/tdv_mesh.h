/*
 * tdv_mesh.h -- the half-edge tension triangulation (struct of arrays).
 *
 * One vertex per cell (tension-space position t_i = (x[i], y[i])), one edge
 * per cell-cell interface, one face per tension triangle (= tri-cellular
 * vertex).  Half-edges come in twin pairs: twin(h) = h ^ 1, edge(h) = h >> 1,
 * so no twin array is stored.  Faces are counter-clockwise; a boundary
 * half-edge has face TDV_NONE and its next/prev run along the boundary loop.
 *
 * Ownership: only mesh.c (build, flips) and mesh_exchange.c (boundary
 * exchanges) write topology; positions are written by flatten, init and
 * gauge code.  Readers take const tdv_mesh *.  The arrays never grow or
 * move: a flip reuses its edge id and both face ids, so per-edge and
 * per-face fields never need re-indexing.
 *
 * Free slots.  A boundary that exchanges faces with the outside
 * ([passive] boundary = exchange, tdv_exchange.h) needs ids for faces that
 * come and go without moving the others: the arrays then hold free slots
 * (tdv_mesh_reserve), a free edge slot e with he_orig = TDV_NONE on both
 * half-edges, he_next = he_prev = itself and no face; a free face slot
 * with face_he = TDV_NONE.  Every loop over edge or face ids skips them
 * (tdv_mesh_edge_live, tdv_mesh_face_live); a mesh built from triangles
 * has none.  Does NOT hold tensions (tdv_fields.h) or cell vertices
 * (tdv_voronoi.h).
 */
#ifndef TDV_MESH_H
#define TDV_MESH_H

#include "tdv_geom.h"
#include "tdv_status.h"
#include "tdv_types.h"

typedef struct tdv_mesh {
  tdv_idx nv; /* vertices (cells) */
  tdv_idx ne; /* edges; half-edges are 2*ne */
  tdv_idx nf; /* faces (tension triangles) */

  double *x, *y;    /* [nv] tension-space positions */
  tdv_idx *vert_he; /* [nv] an outgoing half-edge; for a boundary vertex the
                       outgoing boundary half-edge (face TDV_NONE) */
  tdv_idx *he_next; /* [2ne] next half-edge around its face / boundary loop */
  tdv_idx *he_prev; /* [2ne] previous half-edge */
  tdv_idx *he_orig; /* [2ne] origin vertex */
  tdv_idx *he_face; /* [2ne] face on the left, TDV_NONE on the boundary */
  tdv_idx *face_he; /* [nf] one half-edge of the face */
} tdv_mesh;

static inline tdv_idx tdv_he_twin(tdv_idx h) { return h ^ 1; }
static inline tdv_idx tdv_he_edge(tdv_idx h) { return h >> 1; }
static inline tdv_idx tdv_mesh_he_dest(const tdv_mesh *m, tdv_idx h) {
  return m->he_orig[h ^ 1];
}
/** 1 when edge slot e holds an edge, 0 for a free slot. */
static inline int tdv_mesh_edge_live(const tdv_mesh *m, tdv_idx e) {
  return m->he_orig[2 * e] != TDV_NONE;
}
/** 1 when face slot f holds a face, 0 for a free slot. */
static inline int tdv_mesh_face_live(const tdv_mesh *m, tdv_idx f) {
  return m->face_he[f] != TDV_NONE;
}
/** 1 when both sides of edge e have a face (0 for a free slot). */
static inline int tdv_mesh_edge_interior(const tdv_mesh *m, tdv_idx e) {
  return m->he_face[2 * e] != TDV_NONE && m->he_face[2 * e + 1] != TDV_NONE;
}
/** 1 when vertex v lies on the boundary (by the vert_he invariant). */
static inline int tdv_mesh_vertex_boundary(const tdv_mesh *m, tdv_idx v) {
  return m->he_face[m->vert_he[v]] == TDV_NONE;
}

/** Build a mesh from nf triangles tri[3*nf] over nv vertices with positions
 *  xy[2*nv].  Triangle f becomes face f, with face_he[f] the half-edge
 *  tri[3f] -> tri[3f+1].  Edge ids are canonical: undirected edges sorted by
 *  (min id, max id); half-edge 2e starts at the smaller id.
 *  Checks: ids in range, no repeated vertex in a triangle, no directed edge
 *  used twice (a mis-oriented or duplicated triangle), every vertex used,
 *  and a manifold disk neighbourhood at every vertex (one boundary gap at
 *  most): TDV_ETOPO naming the ids; TDV_EINVAL for nv < 3, nf < 1 or NULL
 *  arrays; TDV_ERANGE for a non-finite position.  Orientation of positions
 *  is checked by tdv_mesh_check, not here.  vert_he of an interior vertex is
 *  its lowest-id outgoing half-edge (after a build; flips move it only off
 *  a flipped edge).  Returns NULL on failure with err filled.
 *  O(nf log nf). */
tdv_mesh *tdv_mesh_alloc(tdv_idx nv, const double *xy /* [2nv] */, tdv_idx nf,
                         const tdv_idx *tri /* [3nf] */, tdv_err *err);

/** A mesh of nv vertices, ne edges and nf faces with every array zero, for
 *  a caller that then writes every array (a resumed run restoring its
 *  checkpoint) and must check the result with tdv_mesh_check.  NULL on
 *  failure: TDV_EINVAL for nv < 3, ne < 3 or nf < 1, TDV_ENOMEM. */
tdv_mesh *tdv_mesh_alloc_empty(tdv_idx nv, tdv_idx ne, tdv_idx nf, tdv_err *err);

/** Deep copy (free slots included; tdv_mesh_reserve with none added);
 *  NULL on failure: TDV_EINVAL (NULL m), TDV_ENOMEM. */
tdv_mesh *tdv_mesh_clone(const tdv_mesh *m, tdv_err *err);

/** Free; NULL is a no-op. */
void tdv_mesh_free(tdv_mesh *m);

/** Check every invariant: free slots in their form (see above; no live
 *  half-edge names a free face), array ranges, twin pairing, next/prev inverse,
 *  next cycles of length 3 on faces and consistent face ids, boundary loops
 *  of faceless half-edges, origins consistent along next, vert_he outgoing
 *  (boundary vertices: their boundary half-edge), no two edges joining the
 *  same pair of vertices, and a topological disk: exactly one boundary loop
 *  and V - E + F = 1 over the live edges and faces.  With geo non-NULL, also that
 *  every face is strictly counter-clockwise by geo->orient2d (TDV_EDEGEN).
 *  Returns TDV_OK, or TDV_ETOPO / TDV_EDEGEN naming the first failing id.
 *  O(nv + ne). */
tdv_status tdv_mesh_check(const tdv_mesh *m, const tdv_geom *geo,
                          tdv_err *err);

/** Flip interior edge e to the other diagonal of its kite.
 *
 *          c                      c
 *         / \                    /|\
 *        /f0 \                  / | \
 *       a-----b      -->       a f0|f1 b
 *        \f1 /                  \ | /
 *         \ /                    \|/
 *          d                      d
 *
 *  Before: half-edge 2e runs a->b inside face f0 = (a, b, c) (the face of
 *  2e), 2e+1 runs b->a inside f1 = (b, a, d).  After: 2e runs d->c inside
 *  f0 = (d, c, a), 2e+1 runs c->d inside f1 = (c, d, b).  Edge id e and both
 *  face ids are kept; the four outer half-edges keep their ids and change
 *  only next/prev/face; face_he[f0] = 2e, face_he[f1] = 2e+1.  vert_he of a
 *  and b is moved off e when it pointed at it (to the outer kite half-edge
 *  leaving that vertex).  Built with TDV_MESH_CHECK, the topology is checked
 *  after every flip, and a failed check is TDV_EINTERNAL naming the edge
 *  (a bug, never a refusal; the mesh is left flipped).
 *  Refuses, leaving m untouched: boundary edge, edge id out of range or
 *  NULL geo (TDV_EINVAL); c and d already
 *  joined by an edge (TDV_ETOPO); kite not strictly convex, i.e.
 *  orient2d(c, d, b) or orient2d(d, c, a) not +1 by geo (TDV_EDEGEN).
 *  O(valence of c). */
tdv_status tdv_mesh_flip(tdv_mesh *m, tdv_idx e, const tdv_geom *geo,
                         tdv_err *err);

/** The four vertices of the kite of interior edge e, in the labels of
 *  tdv_mesh_flip: k[0] = a = orig(2e), k[1] = b, k[2] = c (apex of the face
 *  of 2e), k[3] = d (apex of the face of 2e+1).  TDV_EINVAL for a boundary
 *  edge. */
tdv_status tdv_mesh_kite(const tdv_mesh *m, tdv_idx e, tdv_idx k[4],
                         tdv_err *err);

/** Length |t_orig - t_dest| of edge e in tension space. */
double tdv_mesh_edge_length(const tdv_mesh *m, tdv_idx e);

/** Canonical triangle list of the mesh: each live face as (smallest id
 *  first, counter-clockwise), faces sorted lexicographically, into
 *  tri[3*nf]; returns the number of live faces (the rows written).  The
 *  same canonical form as tdv_geom.delaunay, so the two compare directly. */
tdv_idx tdv_mesh_canonical_triangles(const tdv_mesh *m, tdv_idx *tri /* [3nf] */);

/* ---- boundary exchanges (mesh_exchange.c) ------------------------------ */

/** Live edges and faces (slots that are not free). O(ne + nf). */
void tdv_mesh_live_counts(const tdv_mesh *m, tdv_idx *ne, tdv_idx *nf);

/** A copy of m with extra_edges free edge slots and extra_faces free face
 *  slots after its own (ids of m unchanged).  NULL on failure: TDV_EINVAL
 *  (NULL m, negative counts, ids that would overflow), TDV_ENOMEM. */
tdv_mesh *tdv_mesh_reserve(const tdv_mesh *m, tdv_idx extra_edges, tdv_idx extra_faces,
                           tdv_err *err);

/** The face of boundary edge e leaves the mesh:
 *
 *          c   (interior)             c   (now on the boundary)
 *         / \                        / \
 *        / f \          -->          /   \
 *       u--e--w                     u     w
 *      ~~~~~~~~~ outside
 *
 *  face f = (u, w, c) and edge e become free slots; the half-edges w->c
 *  and c->u keep their ids and become boundary half-edges; vert_he[w] and
 *  vert_he[c] move to the boundary half-edges leaving them.  *face (may
 *  be NULL) gets f.  Refuses, leaving m untouched: e out of range, free,
 *  or interior (TDV_EINVAL); c already on the boundary (TDV_ETOPO: the
 *  patch would pinch at c).  Built with TDV_MESH_CHECK the mesh is checked
 *  after the change (TDV_EINTERNAL on a failure: a bug).  O(1). */
tdv_status tdv_mesh_exit(tdv_mesh *m, tdv_idx e, tdv_idx *face, tdv_err *err);

/** Boundary vertex v, between its boundary neighbours a (before it along
 *  the boundary loop) and c (after it), takes in the face (a, v, c):
 *
 *       a     c                     a-----c   (new edge, on the boundary)
 *        \   /                       \ f /
 *         \ /          -->            \ /
 *          v  (reflex corner)          v  (now interior)
 *
 *  The face takes the lowest free face slot, the new edge a-c the lowest
 *  free edge slot, its half-edge 2e running c->a inside the face and 2e+1
 *  a->c on the boundary; the half-edges a->v and v->c keep their ids and
 *  join the face; vert_he[a] moves to a->c.  *face and *edge (may be
 *  NULL) get the ids.  Refuses, leaving m untouched: v out of range or not
 *  on the boundary, NULL geo (TDV_EINVAL); a and c already joined (among
 *  them a boundary of three edges), or no free slot (TDV_ETOPO); the face
 *  not strictly counter-clockwise by geo->orient2d, i.e. the corner at v
 *  not reflex, or a boundary vertex inside or on the new face (TDV_EDEGEN:
 *  the face would overlap the patch).  Checked like tdv_mesh_exit.
 *  O(boundary length + ne + nf). */
tdv_status tdv_mesh_enter(tdv_mesh *m, tdv_idx v, const tdv_geom *geo, tdv_idx *face,
                          tdv_idx *edge, tdv_err *err);

#endif /* TDV_MESH_H */
