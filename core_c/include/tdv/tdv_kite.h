/*
 * tdv_kite.h -- one hand-built kite: the file format of `tdv kite`, its
 * validation, the T1 rule evaluated on it, and the comparator of a case's
 * expected.txt.  PAPER: eq:Delaunay, app:passive_tension.
 *
 * A kite file (DESIGN §3) is INI:
 *     [kite]          a, b: ends of the shared edge; c left of a->b, d right
 *     a = 0 0         (required, tension space, two finite numbers each)
 *     b = 1 0
 *     c = 0.5 0.8
 *     d = 0.5 -0.7
 *     [tension]       optional; "total passive" per edge, both half-edges
 *     ab = 1 0        keys ab bc ca ad db; default total = length, passive 0
 * The kite becomes the 4-vertex, 2-face mesh a = 0, b = 1, c = 2, d = 3,
 * faces (a, b, c) and (b, a, d), so ab is its one interior edge, and it is
 * evaluated by the same functions as a run (tdv_t1.h).  This is the code of
 * `tdv kite` and of the kite case tests.
 */
#ifndef TDV_KITE_H
#define TDV_KITE_H

#include "tdv_t1.h"

/** A kite and its intrinsic tensions; every value finite. */
typedef struct tdv_kite {
  double a[2], b[2], c[2], d[2]; /* tension-space positions */
  /* (total T, passive Tp) of each edge, on both of its half-edges.  Tp > T
   * is legal: the active part Ta = T - Tp is then negative.  T >= 0. */
  double ab[2], bc[2], ca[2], ad[2], db[2];
  int has_tension; /* the file had a [tension] section */
} tdv_kite;

/** Load and validate the kite file at path.  Tensions not given get total
 *  = the edge length (as tdv_mesh_edge_length computes it) and passive 0.
 *  Checks, by geo->orient2d (pass the exact table), with "<path>:<line>:
 *  [section] key: ..." naming the offending key:
 *    c strictly left of a->b and d strictly right (a mis-oriented or
 *    collinear triangle names c or d), the kite strictly convex as
 *    tdv_mesh_flip requires (names the reflex vertex a or b), total
 *    tensions >= 0; plus everything tdv_ini_load_file rejects (unknown
 *    keys, text that is not two numbers, non-finite numbers, missing a-d).
 *  Returns TDV_OK, TDV_EIO (unreadable file), TDV_EPARSE (any content
 *  error), TDV_EINVAL (NULL argument), TDV_ENOMEM.  *k is undefined after
 *  a failure.  O(file size). */
tdv_status tdv_kite_load(const char *path, const tdv_geom *geo, tdv_kite *k,
                         tdv_err *err);

/** The same from the NUL-terminated text of a kite file; name labels the
 *  messages ("name:line: ...").  Used by the fuzz harness. */
tdv_status tdv_kite_parse(const char *text, const char *name, const tdv_geom *geo,
                          tdv_kite *k, tdv_err *err);

/** Set the tensions of *k not given in a file to their defaults (total =
 *  length, passive 0): for kites built in code.  given[5] says, per edge in
 *  the order ab bc ca ad db, whether the tension was set; NULL: none was. */
void tdv_kite_default_tensions(tdv_kite *k, const int *given /* [5] or NULL */);

/** What the T1 rule makes of a kite (the keys of `tdv kite`'s JSON). */
typedef struct tdv_kite_result {
  int incircle;       /* exact sign of d against circle(a, b, c): +1 inside,
                         0 on, -1 outside (tdv_t1_incircle, exact table) */
  int incircle_naive; /* the same with the plain-double table */
  int incircle_naive_flipped; /* plain-double sign of b against circle(d, c,
                                 a): the new edge cd's test after the flip */
  double interface_length; /* signed (|ab|/2)(cot alpha + cot alpha'), < 0
                              when the Delaunay criterion is violated */
  int flips;               /* default criterion (threshold 0): incircle > 0 */
  int both_illegal_naive;  /* incircle_naive > 0 and incircle_naive_flipped
                              > 0: plain doubles call both diagonals
                              illegal, flipping ab to cd and cd back */
  tdv_handover handover;   /* of the new edge cd if ab were flipped */
} tdv_kite_result;

/** Evaluate kite k.  exact and naive are the exact and plain-double tables.
 *  Validates k as tdv_kite_load does, without line numbers: TDV_EDEGEN
 *  (mis-oriented, collinear, non-convex), TDV_ERANGE (a non-finite value),
 *  TDV_EINVAL (NULL argument, negative total tension); TDV_ENOMEM.  *r is
 *  undefined after a failure.  O(1). */
tdv_status tdv_kite_eval(const tdv_kite *k, const tdv_geom *exact,
                         const tdv_geom *naive, tdv_kite_result *r,
                         tdv_err *err);

/** Outcome of comparing a result with an expected.txt. */
typedef struct tdv_kite_check {
  int checked;      /* value lines compared */
  int failed;       /* lines whose value is off by more than the tolerance */
  char detail[512]; /* "key got G want W tol T; ..." of the failures
                       (truncated to fit), "" when none failed */
} tdv_kite_check;

/** Compare r with the expected values at path.  Each non-blank line not
 *  starting with '#' is "key value tolerance": key one of incircle,
 *  incircle_naive, incircle_naive_flipped, interface_length, flips,
 *  both_illegal_naive, handover.T_total, handover.T_active,
 *  handover.T_passive; value a decimal number, or true / false (1 / 0);
 *  tolerance a number >= 0.  A line holds when |got - value| <= tolerance.
 *  Returns TDV_OK (whether or not lines failed: see out), TDV_EIO
 *  (unreadable), TDV_EPARSE ("<path>:<line>: ..." for an unknown or
 *  repeated key, a malformed line, a negative or non-finite number; also a
 *  file with no value line), TDV_EINVAL (NULL argument).  O(file size). */
tdv_status tdv_kite_check_expected(const char *path, const tdv_kite_result *r,
                                   tdv_kite_check *out, tdv_err *err);

#endif /* TDV_KITE_H */
