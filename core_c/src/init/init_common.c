/*
 * init_common.c -- what the lattice and the hard-disk builders share:
 * Delaunay into an owned triangle list, mean edge length, the shear, the
 * clean-up of a face set to one manifold disk, and the final compaction,
 * centring and rescale.  Shear convention: reference_code.md §6.4.
 *
 * The clean-up works on a face mask over a complete Delaunay mesh, so
 * "the face across an edge" and "the faces around a vertex" come from the
 * half-edge structure; nothing is rebuilt until the mask is final.
 */
#include <math.h>
#include <stdlib.h>

#include "init_internal.h"
#include "internal.h"

double *tdvi_init_points(const tdv_init_opts *o, const tdv_geom *geo, const gsl_rng *rng,
                         const char *what, tdv_err *err) {
  if (!geo || !rng) {
    TDV_FAIL(err, TDV_EINVAL, "init: NULL geometry or rng");
    return NULL;
  }
  if (tdv_init_opts_check(o, err) != TDV_OK) return NULL;
  return tdvi_calloc(2 * (size_t)o->nx * (size_t)o->ny, sizeof(double), what, err);
}

tdv_status tdvi_init_delaunay(const tdv_geom *geo, tdv_idx n, const double *xy,
                              tdv_idx **tri, tdv_idx *nf, tdv_err *err) {
  /* A planar triangulation of n points has at most 2n - 5 triangles. */
  const size_t cap = 2 * (size_t)n;
  size_t got = 0;
  tdv_status st;
  *tri = tdvi_calloc(3 * cap, sizeof(tdv_idx), "init triangles", err);
  if (!*tri) return TDV_ENOMEM;
  st = geo->delaunay((size_t)n, xy, *tri, cap, &got, err);
  if (st != TDV_OK) {
    free(*tri);
    *tri = NULL;
    return st;
  }
  *nf = (tdv_idx)got;
  return TDV_OK;
}

double tdvi_init_mean_edge(const tdv_mesh *m) {
  double sum = 0.0;
  tdv_idx e;
  if (m->ne == 0) return 0.0;
  for (e = 0; e < m->ne; ++e) sum += tdv_mesh_edge_length(m, e);
  return sum / m->ne;
}

void tdvi_init_shear(tdv_mesh *m, double s) {
  /* Area-preserving: det = sqrt(1+s) / sqrt(1+s) = 1, so orientation and
   * the counter-clockwise faces survive. */
  const double a = sqrt(1.0 + s);
  tdv_idx v;
  for (v = 0; v < m->nv; ++v) {
    m->x[v] *= a;
    m->y[v] /= a;
  }
}

/* ---- clean-up of a face mask --------------------------------------------- */

static int kept(const unsigned char *keep, tdv_idx f) {
  return f != TDV_NONE && keep[f];
}

/* The next outgoing half-edge counter-clockwise around orig(h). */
static tdv_idx rot_ccw(const tdv_mesh *m, tdv_idx h) {
  return tdv_he_twin(m->he_prev[h]);
}

/* Label the edge-connected regions of faces with keep[f] == want into
 * label[nf] (-1 for the others), regions numbered in order of their
 * smallest face id.  stack[nf] is workspace.  Returns the region count. */
static tdv_idx label_regions(const tdv_mesh *m, const unsigned char *keep,
                             int want, tdv_idx *label, tdv_idx *stack) {
  tdv_idx f, nreg = 0;
  for (f = 0; f < m->nf; ++f) label[f] = -1;
  for (f = 0; f < m->nf; ++f) {
    tdv_idx top = 0;
    if ((keep[f] != 0) != want || label[f] >= 0) continue;
    label[f] = nreg;
    stack[top++] = f;
    while (top > 0) {
      const tdv_idx g = stack[--top];
      tdv_idx h = m->face_he[g], k;
      for (k = 0; k < 3; ++k, h = m->he_next[h]) {
        const tdv_idx o = m->he_face[tdv_he_twin(h)];
        if (o != TDV_NONE && (keep[o] != 0) == want && label[o] < 0) {
          label[o] = nreg;
          stack[top++] = o;
        }
      }
    }
    ++nreg;
  }
  return nreg;
}

/* Re-add every region of removed faces that has no edge on the boundary of
 * m: it is a hole enclosed by kept faces.  Returns the faces re-added. */
static tdv_idx fill_holes(const tdv_mesh *m, unsigned char *keep,
                          tdv_idx *label, tdv_idx *stack,
                          unsigned char *open) {
  const tdv_idx nreg = label_regions(m, keep, 0, label, stack);
  tdv_idx f, r, added = 0;
  for (r = 0; r < nreg; ++r) open[r] = 0;
  for (f = 0; f < m->nf; ++f) {
    tdv_idx h = m->face_he[f], k;
    if (label[f] < 0) continue;
    for (k = 0; k < 3; ++k, h = m->he_next[h])
      if (m->he_face[tdv_he_twin(h)] == TDV_NONE) open[label[f]] = 1;
  }
  for (f = 0; f < m->nf; ++f)
    if (label[f] >= 0 && !open[label[f]]) {
      keep[f] = 1;
      ++added;
    }
  return added;
}

/* Remove kept faces none of whose three neighbours is kept (the
 * reference's dangling triangles, joined to the rest by vertices only).
 * Independent of the order: such a face is nobody's kept neighbour. */
static tdv_idx remove_dangling(const tdv_mesh *m, unsigned char *keep) {
  tdv_idx f, removed = 0;
  for (f = 0; f < m->nf; ++f) {
    tdv_idx h = m->face_he[f], k, nkept = 0;
    if (!keep[f]) continue;
    for (k = 0; k < 3; ++k, h = m->he_next[h])
      nkept += kept(keep, m->he_face[tdv_he_twin(h)]);
    if (nkept == 0) {
      keep[f] = 0;
      ++removed;
    }
  }
  return removed;
}

/* Runs of kept faces around a vertex, counter-clockwise from the outgoing
 * half-edge h0, whose face is a gap (removed, or the outside), so that no
 * run wraps past h0.  With spare < 0: return the number of runs and put in
 * *best the index of the largest (ties: the run holding the smaller face
 * id).  With spare >= 0: remove the faces of every run but run `spare` and
 * return how many were removed. */
static tdv_idx ring_runs(const tdv_mesh *m, unsigned char *keep, tdv_idx h0,
                         tdv_idx spare, tdv_idx *best) {
  tdv_idx h = h0, nrun = 0, run_n = 0, run_min = 0, best_n = 0, best_min = 0;
  tdv_idx removed = 0;
  do {
    const tdv_idx f = m->he_face[h];
    if (kept(keep, f)) {
      if (run_n == 0 || f < run_min) run_min = f;
      ++run_n;
      if (spare >= 0 && nrun != spare) {
        keep[f] = 0; /* f occurs once around the vertex: never read again */
        ++removed;
      }
    }
    h = rot_ccw(m, h);
    if (run_n > 0 && !kept(keep, m->he_face[h])) { /* the run ends here */
      if (spare < 0 &&
          (run_n > best_n || (run_n == best_n && run_min < best_min))) {
        *best = nrun;
        best_n = run_n;
        best_min = run_min;
      }
      ++nrun;
      run_n = 0;
    }
  } while (h != h0);
  return spare < 0 ? nrun : removed;
}

/* At a pinched vertex the kept faces form two or more fans separated by
 * gaps (removed faces or the outside):
 *
 *      \  fan 0  /
 *       \       /      gap
 *  gap   \     /
 *          (v)         a disk allows one fan at most
 *        /  fan 1  \  gap
 *
 * Keep the fan with the most faces (ties: the fan holding the smaller face
 * id), remove the others.  Vertices in ascending id.  Returns the faces
 * removed. */
static tdv_idx resolve_pinches(const tdv_mesh *m, unsigned char *keep) {
  tdv_idx v, removed = 0;
  for (v = 0; v < m->nv; ++v) {
    tdv_idx h = m->vert_he[v], h0 = TDV_NONE, best = 0;
    do { /* find a gap to start from; none: all faces kept, interior */
      if (!kept(keep, m->he_face[h])) h0 = h;
      h = rot_ccw(m, h);
    } while (h != m->vert_he[v] && h0 == TDV_NONE);
    if (h0 != TDV_NONE && ring_runs(m, keep, h0, -1, &best) >= 2)
      removed += ring_runs(m, keep, h0, best, &best);
  }
  return removed;
}

/* Keep only the largest edge-connected region of kept faces (ties: the
 * region holding the smallest face id, i.e. the lowest label). */
static tdv_idx keep_largest(const tdv_mesh *m, unsigned char *keep,
                            tdv_idx *label, tdv_idx *stack, tdv_idx *count) {
  const tdv_idx nreg = label_regions(m, keep, 1, label, stack);
  tdv_idx f, r, best = 0, removed = 0;
  if (nreg < 2) return 0;
  for (r = 0; r < nreg; ++r) count[r] = 0;
  for (f = 0; f < m->nf; ++f)
    if (label[f] >= 0) ++count[label[f]];
  for (r = 1; r < nreg; ++r)
    if (count[r] > count[best]) best = r;
  for (f = 0; f < m->nf; ++f)
    if (label[f] >= 0 && label[f] != best) {
      keep[f] = 0;
      ++removed;
    }
  return removed;
}

tdv_status tdvi_init_cleanup(const tdv_mesh *m, unsigned char *keep,
                             tdv_err *err) {
  tdv_idx *label = tdvi_calloc((size_t)m->nf, sizeof *label, "init labels", err);
  tdv_idx *stack = tdvi_calloc((size_t)m->nf, sizeof *stack, "init stack", err);
  tdv_idx *count = tdvi_calloc((size_t)m->nf, sizeof *count, "init counts", err);
  unsigned char *open = tdvi_calloc((size_t)m->nf, 1, "init regions", err);
  tdv_status st = TDV_OK;
  tdv_idx changed, f, nkept = 0;
  if (!label || !stack || !count || !open) {
    st = TDV_ENOMEM;
    goto done;
  }
  /* Holes can only be re-added on the first pass: every later removal
   * borders a removed region that already reaches the outside. */
  do {
    changed = fill_holes(m, keep, label, stack, open);
    changed += remove_dangling(m, keep);
    changed += resolve_pinches(m, keep);
    changed += keep_largest(m, keep, label, stack, count);
  } while (changed > 0);
  for (f = 0; f < m->nf; ++f) nkept += keep[f] != 0;
  if (nkept == 0)
    st = TDV_FAIL(err, TDV_EDEGEN, "init: clean-up left no face of %d",
                  (int)m->nf);
done:
  free(label);
  free(stack);
  free(count);
  free(open);
  return st;
}

/* ---- compaction, centring, rescale ---------------------------------------- */

/* Centre the mean vertex on the origin and scale to mean edge 1; every
 * position checked finite. */
static tdv_status centre_and_rescale(tdv_mesh *m, tdv_err *err) {
  double sx = 0.0, sy = 0.0, mean, scale;
  tdv_idx v;
  for (v = 0; v < m->nv; ++v) {
    sx += m->x[v];
    sy += m->y[v];
  }
  sx /= m->nv;
  sy /= m->nv;
  for (v = 0; v < m->nv; ++v) {
    m->x[v] -= sx;
    m->y[v] -= sy;
  }
  mean = tdvi_init_mean_edge(m);
  if (!(mean > 0.0) || !isfinite(mean))
    return TDV_FAIL(err, TDV_ERANGE, "init: mean edge length %g", mean);
  scale = 1.0 / mean;
  for (v = 0; v < m->nv; ++v) {
    m->x[v] *= scale;
    m->y[v] *= scale;
    if (!isfinite(m->x[v]) || !isfinite(m->y[v]))
      return TDV_FAIL(err, TDV_ERANGE, "init: vertex %d not finite", (int)v);
  }
  return TDV_OK;
}

tdv_mesh *tdvi_init_finish(const tdv_mesh *m, const unsigned char *keep,
                           tdv_err *err) {
  tdv_idx *newid = tdvi_calloc((size_t)m->nv, sizeof *newid, "init ids", err);
  tdv_idx *tri = tdvi_calloc(3 * (size_t)m->nf, sizeof *tri, "init faces", err);
  double *xy = tdvi_calloc(2 * (size_t)m->nv, sizeof *xy, "init points", err);
  tdv_mesh *out = NULL;
  tdv_idx f, v, nv = 0, nf = 0;
  if (!newid || !tri || !xy) goto done;
  for (v = 0; v < m->nv; ++v) newid[v] = TDV_NONE;
  for (f = 0; f < m->nf; ++f) {
    tdv_idx h = m->face_he[f], k;
    if (keep && !keep[f]) continue;
    for (k = 0; k < 3; ++k, h = m->he_next[h]) {
      tri[3 * nf + k] = m->he_orig[h];
      newid[m->he_orig[h]] = 0; /* used; numbered below */
    }
    ++nf;
  }
  for (v = 0; v < m->nv; ++v) /* ascending renumbering of the used ones */
    if (newid[v] != TDV_NONE) {
      newid[v] = nv;
      xy[2 * nv] = m->x[v];
      xy[2 * nv + 1] = m->y[v];
      ++nv;
    }
  for (f = 0; f < 3 * nf; ++f) tri[f] = newid[tri[f]];
  out = tdv_mesh_alloc(nv, xy, nf, tri, err);
  if (out && centre_and_rescale(out, err) != TDV_OK) {
    tdv_mesh_free(out);
    out = NULL;
  }
done:
  free(newid);
  free(tri);
  free(xy);
  return out;
}
