/*
 * mesh_check.c -- tdv_mesh_check: every invariant of the half-edge mesh
 * (tdv_mesh.h), in an order where each test only reads ids that an earlier
 * test has shown to be in range.  Reads only; allocates nothing.
 */
#include "internal.h"
#include "tdv/tdv_mesh.h"

static int in_range(tdv_idx i, tdv_idx n) { return i >= 0 && i < n; }

/* Counts, pointers, and every stored id inside its array's range. */
static tdv_status check_ranges(const tdv_mesh *m, tdv_err *err) {
  tdv_idx nhe;
  if (m->nv < 0 || m->ne < 0 || m->nf < 0 || m->ne > INT32_MAX / 2)
    return TDV_FAIL(err, TDV_ETOPO, "mesh check: bad counts nv %d ne %d nf %d",
                    (int)m->nv, (int)m->ne, (int)m->nf);
  if (!m->x || !m->y || !m->vert_he || !m->he_next || !m->he_prev ||
      !m->he_orig || !m->he_face || !m->face_he)
    return TDV_FAIL(err, TDV_ETOPO, "mesh check: missing array");
  nhe = 2 * m->ne;
  for (tdv_idx v = 0; v < m->nv; v++)
    if (!in_range(m->vert_he[v], nhe))
      return TDV_FAIL(err, TDV_ETOPO, "mesh check: vert_he[%d] = %d out of range",
                      (int)v, (int)m->vert_he[v]);
  for (tdv_idx h = 0; h < nhe; h++) {
    if (!in_range(m->he_next[h], nhe) || !in_range(m->he_prev[h], nhe))
      return TDV_FAIL(err, TDV_ETOPO,
                      "mesh check: half-edge %d: next %d / prev %d out of range",
                      (int)h, (int)m->he_next[h], (int)m->he_prev[h]);
    if (m->he_orig[h] == TDV_NONE) { /* a free edge slot, in its form */
      if (m->he_orig[tdv_he_twin(h)] != TDV_NONE || m->he_next[h] != h ||
          m->he_prev[h] != h || m->he_face[h] != TDV_NONE)
        return TDV_FAIL(err, TDV_ETOPO, "mesh check: free edge slot %d not in its form",
                        (int)tdv_he_edge(h));
      continue;
    }
    if (!in_range(m->he_orig[h], m->nv))
      return TDV_FAIL(err, TDV_ETOPO,
                      "mesh check: half-edge %d: origin %d out of range", (int)h,
                      (int)m->he_orig[h]);
    if (m->he_face[h] != TDV_NONE && !in_range(m->he_face[h], m->nf))
      return TDV_FAIL(err, TDV_ETOPO,
                      "mesh check: half-edge %d: face %d out of range", (int)h,
                      (int)m->he_face[h]);
  }
  for (tdv_idx f = 0; f < m->nf; f++)
    if (tdv_mesh_face_live(m, f) && !in_range(m->face_he[f], nhe))
      return TDV_FAIL(err, TDV_ETOPO, "mesh check: face_he[%d] = %d out of range",
                      (int)f, (int)m->face_he[f]);
  return TDV_OK;
}

/* Per half-edge of a live edge: twins join two distinct vertices and at
 * least one side has a live face; next/prev are inverse and live; origins agree along next; faces are
 * 3-cycles holding face_he of their face; faceless half-edges continue into
 * faceless ones; a vertex with a boundary half-edge has it as vert_he. */
static tdv_status check_half_edges(const tdv_mesh *m, tdv_err *err) {
  for (tdv_idx h = 0; h < 2 * m->ne; h++) {
    tdv_idx t = tdv_he_twin(h), n = m->he_next[h], f = m->he_face[h];
    if (!tdv_mesh_edge_live(m, tdv_he_edge(h))) continue;
    if (!tdv_mesh_edge_live(m, tdv_he_edge(n)) || !tdv_mesh_edge_live(m, tdv_he_edge(m->he_prev[h])))
      return TDV_FAIL(err, TDV_ETOPO, "mesh check: half-edge %d links to a free edge slot",
                      (int)h);
    if (f != TDV_NONE && !tdv_mesh_face_live(m, f))
      return TDV_FAIL(err, TDV_ETOPO, "mesh check: half-edge %d lies in free face slot %d",
                      (int)h, (int)f);
    if (m->he_orig[h] == m->he_orig[t])
      return TDV_FAIL(err, TDV_ETOPO, "mesh check: edge %d is a loop at vertex %d",
                      (int)tdv_he_edge(h), (int)m->he_orig[h]);
    if (f == TDV_NONE && m->he_face[t] == TDV_NONE)
      return TDV_FAIL(err, TDV_ETOPO, "mesh check: edge %d has no face",
                      (int)tdv_he_edge(h));
    if (m->he_prev[n] != h || m->he_next[m->he_prev[h]] != h)
      return TDV_FAIL(err, TDV_ETOPO,
                      "mesh check: half-edge %d: next and prev not inverse",
                      (int)h);
    if (m->he_orig[n] != m->he_orig[t])
      return TDV_FAIL(err, TDV_ETOPO,
                      "mesh check: half-edge %d ends at %d but next %d starts at %d",
                      (int)h, (int)m->he_orig[t], (int)n, (int)m->he_orig[n]);
    if (m->he_face[n] != f)
      return TDV_FAIL(err, TDV_ETOPO,
                      "mesh check: half-edge %d (face %d) and next %d (face %d) differ",
                      (int)h, (int)f, (int)n, (int)m->he_face[n]);
    if (f == TDV_NONE) {
      if (m->he_face[m->vert_he[m->he_orig[h]]] != TDV_NONE)
        return TDV_FAIL(err, TDV_ETOPO,
                        "mesh check: boundary vertex %d: vert_he %d is not on the "
                        "boundary",
                        (int)m->he_orig[h], (int)m->vert_he[m->he_orig[h]]);
      continue;
    }
    if (n == h || m->he_next[n] == h || m->he_next[m->he_next[n]] != h)
      return TDV_FAIL(err, TDV_ETOPO,
                      "mesh check: face %d: half-edge %d not on a 3-cycle", (int)f,
                      (int)h);
    if (m->face_he[f] != h && m->face_he[f] != n && m->face_he[f] != m->he_next[n])
      return TDV_FAIL(err, TDV_ETOPO,
                      "mesh check: face %d: face_he %d not on the cycle of its "
                      "half-edge %d",
                      (int)f, (int)m->face_he[f], (int)h);
  }
  for (tdv_idx f = 0; f < m->nf; f++)
    if (tdv_mesh_face_live(m, f) && m->he_face[m->face_he[f]] != f)
      return TDV_FAIL(err, TDV_ETOPO, "mesh check: face_he[%d] = %d lies in face %d",
                      (int)f, (int)m->face_he[f], (int)m->he_face[m->face_he[f]]);
  return TDV_OK;
}

/* Per vertex: vert_he leaves it; its outgoing half-edges form one rotation
 * cycle h -> next(twin(h)) holding at most one boundary half-edge (a disk or
 * half-disk fan); no neighbour appears twice (no double edge).  The orbits
 * of all vertices are disjoint, so they cover every half-edge exactly when
 * their lengths sum to 2 ne.  The double-edge test is quadratic in the
 * valence, O(ne) for the bounded valences of tissue meshes. */
static tdv_status check_vertices(const tdv_mesh *m, tdv_idx ne, tdv_err *err) {
  tdv_idx nhe = 2 * ne, total = 0;
  for (tdv_idx v = 0; v < m->nv; v++) {
    tdv_idx h0 = m->vert_he[v], h = h0, len = 0, nb = 0;
    if (m->he_orig[h0] != v)
      return TDV_FAIL(err, TDV_ETOPO, "mesh check: vert_he[%d] = %d leaves %d (or is free)",
                      (int)v, (int)h0, (int)m->he_orig[h0]);
    do {
      tdv_idx w = tdv_mesh_he_dest(m, h);
      for (tdv_idx g = h0; g != h; g = m->he_next[tdv_he_twin(g)])
        if (tdv_mesh_he_dest(m, g) == w)
          return TDV_FAIL(err, TDV_ETOPO,
                          "mesh check: vertices %d and %d joined by edges %d and %d",
                          (int)v, (int)w, (int)tdv_he_edge(g), (int)tdv_he_edge(h));
      nb += m->he_face[h] == TDV_NONE;
      h = m->he_next[tdv_he_twin(h)];
      len++;
    } while (h != h0 && len <= nhe);
    if (nb > 1)
      return TDV_FAIL(err, TDV_ETOPO,
                      "mesh check: vertex %d is pinched: %d boundary half-edges "
                      "leave it",
                      (int)v, (int)nb);
    total += len;
    if (total > nhe) break;
  }
  if (total != nhe)
    return TDV_FAIL(err, TDV_ETOPO,
                    "mesh check: vertex fans cover %d of %d half-edges "
                    "(a non-manifold vertex)",
                    (int)total, (int)nhe);
  return TDV_OK;
}

/* A topological disk: one boundary loop (the first faceless half-edge's loop
 * holds all of them) and Euler characteristic V - E + F = 1 over the live
 * edges and faces. */
static tdv_status check_disk(const tdv_mesh *m, tdv_idx ne, tdv_idx nf, tdv_err *err) {
  tdv_idx nhe = 2 * m->ne, first = TDV_NONE, nb = 0, len = 0;
  for (tdv_idx h = 0; h < nhe; h++)
    if (m->he_face[h] == TDV_NONE && tdv_mesh_edge_live(m, tdv_he_edge(h))) {
      if (first == TDV_NONE) first = h;
      nb++;
    }
  if (first == TDV_NONE)
    return TDV_FAIL(err, TDV_ETOPO, "mesh check: no boundary (closed surface)");
  for (tdv_idx h = first; len == 0 || h != first; h = m->he_next[h]) len++;
  if (len != nb)
    return TDV_FAIL(err, TDV_ETOPO,
                    "mesh check: boundary loop of half-edge %d has %d of %d "
                    "boundary half-edges (more than one loop)",
                    (int)first, (int)len, (int)nb);
  if (m->nv - ne + nf != 1)
    return TDV_FAIL(err, TDV_ETOPO,
                    "mesh check: V - E + F = %d - %d + %d != 1 (not a disk)",
                    (int)m->nv, (int)ne, (int)nf);
  return TDV_OK;
}

/* Every face strictly counter-clockwise by the given predicate. */
static tdv_status check_orientation(const tdv_mesh *m, const tdv_geom *geo,
                                    tdv_err *err) {
  for (tdv_idx f = 0; f < m->nf; f++) {
    tdv_idx h = m->face_he[f], v[3];
    double p[3][2];
    if (!tdv_mesh_face_live(m, f)) continue;
    for (int k = 0; k < 3; k++) {
      v[k] = m->he_orig[h];
      p[k][0] = m->x[v[k]];
      p[k][1] = m->y[v[k]];
      h = m->he_next[h];
    }
    if (geo->orient2d(p[0], p[1], p[2]) != 1)
      return TDV_FAIL(err, TDV_EDEGEN,
                      "mesh check: face %d (%d %d %d) is not counter-clockwise",
                      (int)f, (int)v[0], (int)v[1], (int)v[2]);
  }
  return TDV_OK;
}

tdv_status tdv_mesh_check(const tdv_mesh *m, const tdv_geom *geo,
                          tdv_err *err) {
  tdv_status st;
  tdv_idx ne, nf;
  if (!m) return TDV_FAIL(err, TDV_ETOPO, "mesh check: NULL mesh");
  if ((st = check_ranges(m, err)) != TDV_OK) return st;
  if ((st = check_half_edges(m, err)) != TDV_OK) return st;
  tdv_mesh_live_counts(m, &ne, &nf); /* ids in range: checked above */
  if ((st = check_vertices(m, ne, err)) != TDV_OK) return st;
  if ((st = check_disk(m, ne, nf, err)) != TDV_OK) return st;
  if (geo && geo->orient2d) return check_orientation(m, geo, err);
  return TDV_OK;
}
