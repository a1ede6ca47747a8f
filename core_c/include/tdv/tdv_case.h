/*
 * tdv_case.h -- mesh-level regression cases of the T1 stage: any mesh (a
 * final.mesh, e.g. the last good state a failed run wrote), the T1
 * options, one T1 stage run on it, and the comparison of what it did with
 * an expected.txt.  PAPER: eq:Delaunay, app:passive_tension.  The code of
 * `tdv case` and of the case tests.
 *
 * A case is a folder:
 *   final.mesh    the mesh, format version 2 (tdv_mesh_io.h); required
 *   case.ini      optional: the keys of the run scene that the T1 stage
 *                 reads, [t1] threshold, refractory and [geometry]
 *                 predicates, with the scene's ranges and defaults (a run's
 *                 scene.ini may be copied in whole: its other sections are
 *                 ignored)
 *   expected.txt  optional: what the stage must do (tdv_case_check_expected)
 *
 * The stage is the one a run's step makes (tdv_t1_stage with handover, a
 * fresh refractory clock: no edge flipped before; step 1), on the mesh and
 * tensions as read.  Edges are named by their vertex ids, which a mesh
 * file keeps (its edge ids are renumbered on reading, tdv_mesh_io.h): a
 * flip turns the edge a-b into c-d.  Within one stage an edge flips at most
 * once (a flipped edge is refractory until the next stage), so the
 * tensions an edge holds after the stage are its handover.
 */
#ifndef TDV_CASE_H
#define TDV_CASE_H

#include "tdv_geom.h"
#include "tdv_kite.h"
#include "tdv_t1.h"

/** A loaded case: the mesh, its tensions and the stage's options. */
typedef struct tdv_case {
  tdv_mesh *mesh;
  tdv_fields *fields;
  tdv_t1_opts t1;            /* threshold and refractory of case.ini */
  tdv_predicates predicates; /* [geometry] predicates of case.ini */
} tdv_case;

/** Load the case in folder dir: dir/final.mesh and, when present,
 *  dir/case.ini.  Errors: TDV_EINVAL (NULL), TDV_EIO (no readable
 *  final.mesh, an unreadable case.ini), TDV_EPARSE ("<file>:<line>: ..."
 *  for either file), TDV_ENOMEM.  On failure *c holds nothing (free it or
 *  not).  O(mesh). */
tdv_status tdv_case_load(const char *dir, tdv_case *c, tdv_err *err);

/** Free what *c holds and set it empty; NULL is a no-op. */
void tdv_case_free(tdv_case *c);

/** One flip of the stage, in the order of the stage. */
typedef struct tdv_case_flip {
  tdv_idx a, b;          /* the edge before the flip, a < b */
  tdv_idx c, d;          /* the edge after it, c < d */
  tdv_handover handover; /* its tensions after the flip: total, active
                            (total - passive) and passive */
} tdv_case_flip;

/** What the stage did. */
typedef struct tdv_case_result {
  tdv_idx flips;        /* flips performed */
  tdv_idx refused;      /* candidates the mesh refused */
  tdv_case_flip *flip;  /* [flips], owned (tdv_case_result_free) */
} tdv_case_result;

/** Run one T1 stage on c (its mesh and tensions are those after the stage
 *  on return) with the geometry table geo (the one of c->predicates: the
 *  caller fills it, tdv_geom_cgal), and record it in *r.  Errors: those of
 *  tdv_t1_stage (TDV_ENOCONV for a flip cycle, TDV_EDEGEN, TDV_ERANGE,
 *  TDV_EINVAL, with their messages), TDV_ENOMEM, TDV_EINTERNAL (more
 *  flips than edges: a stage that broke its own rule); *r holds nothing
 *  then.
 *  O(ne) plus the stage. */
tdv_status tdv_case_run(tdv_case *c, const tdv_geom *geo, tdv_case_result *r, tdv_err *err);

/** Free r->flip and set *r empty; NULL is a no-op. */
void tdv_case_result_free(tdv_case_result *r);

/** Compare r with the expected values at path.  Lines (the syntax of
 *  kite cases: blank-separated fields, '#' comments, numbers in the C
 *  locale):
 *      flips N TOL                  the number of flips
 *      refused N TOL                the candidates the mesh refused
 *      flip K A B C D               the K-th flip (K >= 1) turns edge A-B
 *                                   into C-D (vertex ids, either order)
 *      handover K KEY VALUE TOL     KEY T_total, T_active or T_passive of
 *                                   the K-th flip's new edge
 *  A value line holds when |got - VALUE| <= TOL; a flip line when the K-th
 *  flip exists and joins the same vertices.  `flips` is required.  Returns
 *  TDV_OK (whether or not lines failed: see out, whose detail names each
 *  failure), TDV_EIO (unreadable), TDV_EPARSE ("<path>:<line>: ..." for an
 *  unknown key, a malformed line, a repeated line, K < 1, a negative or
 *  non-finite number, no flips line), TDV_EINVAL (NULL), TDV_ENOMEM.
 *  O(file size). */
tdv_status tdv_case_check_expected(const char *path, const tdv_case_result *r,
                                   tdv_kite_check *out, tdv_err *err);

#endif /* TDV_CASE_H */
