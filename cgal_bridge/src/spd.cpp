/*
 * spd.cpp -- the cached solver of sparse symmetric positive definite
 * systems with 2x2 blocks (tdvcg_spd): conjugate gradients preconditioned
 * by a geometric multigrid V-cycle whose hierarchy lives in the caller's
 * handle.
 *
 * Block i belongs to point i of the plane, as the (x, y) unknowns of a
 * vertex do.  The coarse spaces are regular grids over the points' bounding
 * box, of spacing 3h, 6h, 12h, ... (h the mean point spacing), with bilinear
 * interpolation onto the next finer level, so they hold every smooth (in
 * particular every affine) displacement field, the modes a local smoother
 * cannot reach.  Coarse operators are Galerkin products P^T K P; the
 * coarsest is factorised (LDLT).  Once built, the hierarchy only
 * preconditions: CG and the finest smoother use the matrix of each call,
 * so reuse changes the iteration count, not the answer.  Linear algebra
 * only: the caller builds K and b and says where the points are (STYLE §7).
 */
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <new>
#include <vector>

#include "guard.hpp"

namespace {

using Sp = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Vec = Eigen::VectorXd;

/* At or below this many points the coarsest level is factorised: the LDLT
 * of a few hundred unknowns of a planar stencil has a few thousand
 * nonzeros, fewer than one fine-level sweep of a 10^4-point mesh touches. */
constexpr int32_t kCoarsestPoints = 200;

/* Spacing of the first coarse grid in mean point spacings.  2 needs fewer
 * iterations but a denser coarse level, 4 the reverse; 3 was the fastest
 * of the three on the flattening (docs/solver.md). */
constexpr double kFirstSpacing = 3.0;

/* Coarsening stops after this many levels whatever the size (2^30 h spans
 * any bounding box of doubles that the points can fill). */
constexpr int kMaxLevels = 30;

/* A grid node is kept only when the interpolation weights it receives sum
 * to at least this, one point's worth.  Every point's weights sum to 1, so
 * any set S of kept nodes reaches at least |S| points, and P has full
 * column rank for points in general position (Hall's condition).  Without
 * the rule, two nodes near an empty corner of the bounding box (a sheared
 * patch) that only one point reaches make P rank-deficient and the coarsest
 * operator exactly singular.  The points' weights are renormalised over
 * their kept nodes, so P still reproduces constants. */
constexpr double kMinNodeWeight = 1.0;

/* A kept hierarchy is rebuilt after this many solves.  The flattening's
 * matrix drifts by ~1e-3 relative per time step (3 solves), and T1 flips
 * change a few of its rows in most steps; the iterations a solve needs
 * barely feel it (docs/solver.md), while a build costs about ten
 * iterations, so every 32 solves (~10 steps) keeps the builds a few per
 * cent of the iterations. */
constexpr int64_t kRefreshSolves = 32;

/* A solve marks the hierarchy as stale when its residual fell by less than
 * this factor per iteration and by less than the square root of the factor
 * of the first solve after the build (twice the iterations per decade).
 * A fresh hierarchy contracts by ~0.2-0.4 per iteration on the
 * flattening's matrices (0.5 is then the bound), by ~0.7 on a bare spring
 * network (where the square root is). */
constexpr double kSlowRate = 0.5;

/* A square matrix of 2x2 blocks in block CSR: block k of block row i has
 * block column col[k] and entries val[4k..4k+3] = (xx, xy, yx, yy); the
 * columns of a row ascend and dpos[i] is the diagonal block; dinv[4i..]
 * is the inverse of the diagonal block. */
struct bview {
  int32_t n;
  const int32_t *ptr, *col, *dpos;
  const double *val, *dinv;
};

struct bsr {
  int32_t n = 0;
  std::vector<int32_t> ptr, col, dpos;
  std::vector<double> val, dinv;
  bview view() const {
    return {n, ptr.data(), col.data(), dpos.data(), val.data(), dinv.data()};
  }
};

/* A scalar CSR matrix (the interpolation weights, shared by x and y). */
struct csr {
  int32_t n = 0;
  std::vector<int32_t> ptr, col;
  std::vector<double> val;
};

/* Inverse of the 2x2 block a[4] into d[4]; false unless a, taken as
 * symmetric, is positive definite (a_xx > 0, det > 0). */
bool invert(const double *a, double *d) {
  const double det = a[0] * a[3] - a[1] * a[2];
  if (!(a[0] > 0 && det > 0 && std::isfinite(det))) return false;
  d[0] = a[3] / det;
  d[1] = -a[1] / det;
  d[2] = -a[2] / det;
  d[3] = a[0] / det;
  return true;
}

/* y = A x. */
void spmv(const bview &A, const double *x, double *y) {
  for (int32_t i = 0; i < A.n; i++) {
    double sx = 0, sy = 0;
    for (int32_t k = A.ptr[i]; k < A.ptr[i + 1]; k++) {
      const double *a = A.val + 4 * k, *xj = x + 2 * A.col[k];
      sx += a[0] * xj[0] + a[1] * xj[1];
      sy += a[2] * xj[0] + a[3] * xj[1];
    }
    y[2 * i] = sx;
    y[2 * i + 1] = sy;
  }
}

/* Forward block Gauss-Seidel sweep on A x = b from x = 0, and the residual
 * r = b - A x it leaves, in one pass over the lower triangle.  From x = 0
 * row i only needs the blocks left of the diagonal; after the sweep
 * b_i - sum_{j<=i} A_ij x_j = 0, so r_i = -sum_{j>i} A_ij x_j, which each
 * x_i contributes to the rows j < i through A_ji = A_ij^T while the blocks
 * are at hand. */
void forward_from_zero(const bview &A, const double *b, double *x, double *r) {
  std::memset(r, 0, 2 * (size_t)A.n * sizeof *r);
  for (int32_t i = 0; i < A.n; i++) {
    double sx = b[2 * i], sy = b[2 * i + 1];
    const int32_t d = A.dpos[i];
    for (int32_t k = A.ptr[i]; k < d; k++) {
      const double *a = A.val + 4 * k, *xj = x + 2 * A.col[k];
      sx -= a[0] * xj[0] + a[1] * xj[1];
      sy -= a[2] * xj[0] + a[3] * xj[1];
    }
    const double *di = A.dinv + 4 * i;
    const double xi = di[0] * sx + di[1] * sy, yi = di[2] * sx + di[3] * sy;
    x[2 * i] = xi;
    x[2 * i + 1] = yi;
    for (int32_t k = A.ptr[i]; k < d; k++) {
      const double *a = A.val + 4 * k;
      double *rj = r + 2 * A.col[k];
      rj[0] -= a[0] * xi + a[2] * yi;
      rj[1] -= a[1] * xi + a[3] * yi;
    }
  }
}

/* Backward block Gauss-Seidel sweep on A x = b (the adjoint of the forward
 * sweep, which keeps the V-cycle symmetric for CG). */
void backward(const bview &A, const double *b, double *x) {
  for (int32_t i = A.n; i-- > 0;) {
    double sx = b[2 * i], sy = b[2 * i + 1];
    for (int32_t k = A.ptr[i]; k < A.ptr[i + 1]; k++) {
      const double *a = A.val + 4 * k, *xj = x + 2 * A.col[k];
      sx -= a[0] * xj[0] + a[1] * xj[1];
      sy -= a[2] * xj[0] + a[3] * xj[1];
    }
    const double *di = A.dinv + 4 * i;
    x[2 * i] += di[0] * sx + di[1] * sy;
    x[2 * i + 1] += di[2] * sx + di[3] * sy;
  }
}

/* y (+)= W x for scalar weights W applied to both coordinates.  The
 * restriction's rows are long (~36 entries), so each row is summed in two
 * interleaved partial sums, combined at the end: a fixed order, so the
 * result is as deterministic as a sequential sum, without its chain of
 * dependent additions. */
void interpolate(const csr &W, const double *x, double *y, bool add) {
  for (int32_t i = 0; i < W.n; i++) {
    double sx[2] = {0, 0}, sy[2] = {0, 0};
    int32_t k = W.ptr[i];
    for (; k + 1 < W.ptr[i + 1]; k += 2)
      for (int q = 0; q < 2; q++) {
        sx[q] += W.val[k + q] * x[2 * W.col[k + q]];
        sy[q] += W.val[k + q] * x[2 * W.col[k + q] + 1];
      }
    if (k < W.ptr[i + 1]) {
      sx[0] += W.val[k] * x[2 * W.col[k]];
      sy[0] += W.val[k] * x[2 * W.col[k] + 1];
    }
    y[2 * i] = (add ? y[2 * i] : 0.0) + (sx[0] + sx[1]);
    y[2 * i + 1] = (add ? y[2 * i + 1] : 0.0) + (sy[0] + sy[1]);
  }
}

/* Bilinear prolongation P (fine points x coarse nodes) from a regular grid
 * of spacing H over the bounding box of pts[2 np], with the kMinNodeWeight
 * rule; nodes numbered row by row.  R = P^T.  coarse gets the coordinates
 * of the kept nodes. */
void prolongation(const std::vector<double> &pts, double H, csr &P, csr &R,
                  std::vector<double> &coarse) {
  const size_t np = pts.size() / 2;
  double x0 = pts[0], y0 = pts[1], x1 = pts[0], y1 = pts[1];
  for (size_t i = 0; i < np; i++) {
    x0 = std::min(x0, pts[2 * i]);
    x1 = std::max(x1, pts[2 * i]);
    y0 = std::min(y0, pts[2 * i + 1]);
    y1 = std::max(y1, pts[2 * i + 1]);
  }
  const long nx = (long)std::floor((x1 - x0) / H) + 2;
  const long ny = (long)std::floor((y1 - y0) / H) + 2;
  std::vector<long> node(np * 4);
  std::vector<double> w(np * 4), W((size_t)(nx * ny), 0.0);
  for (size_t i = 0; i < np; i++) {
    const double gx = (pts[2 * i] - x0) / H, gy = (pts[2 * i + 1] - y0) / H;
    const long ix = std::min((long)gx, nx - 2), iy = std::min((long)gy, ny - 2);
    const double u = gx - (double)ix, v = gy - (double)iy;
    const long c[4] = {iy * nx + ix, iy * nx + ix + 1, (iy + 1) * nx + ix,
                       (iy + 1) * nx + ix + 1};
    const double wc[4] = {(1 - u) * (1 - v), u * (1 - v), (1 - u) * v, u * v};
    for (int k = 0; k < 4; k++) {
      node[4 * i + k] = c[k];
      w[4 * i + k] = wc[k] > 0 ? wc[k] : 0.0;
      W[(size_t)c[k]] += w[4 * i + k];
    }
  }
  std::vector<int32_t> id((size_t)(nx * ny), -1);
  int32_t nc = 0;
  coarse.clear();
  for (long k = 0; k < nx * ny; k++)
    if (W[(size_t)k] >= kMinNodeWeight) {
      id[(size_t)k] = nc++;
      coarse.push_back(x0 + H * (double)(k % nx));
      coarse.push_back(y0 + H * (double)(k / nx));
    }
  P = csr();
  P.n = (int32_t)np;
  P.ptr.assign(np + 1, 0);
  for (size_t i = 0; i < np; i++) {
    double s = 0;
    for (int k = 0; k < 4; k++)
      if (w[4 * i + k] > 0 && id[(size_t)node[4 * i + k]] >= 0) s += w[4 * i + k];
    for (int k = 0; k < 4; k++)
      if (w[4 * i + k] > 0 && id[(size_t)node[4 * i + k]] >= 0) {
        P.col.push_back(id[(size_t)node[4 * i + k]]);
        P.val.push_back(w[4 * i + k] / s);
      }
    P.ptr[i + 1] = (int32_t)P.col.size();
  }
  /* R = P^T by counting sort: rows of R in node order, entries in point
   * order. */
  R = csr();
  R.n = nc;
  R.ptr.assign((size_t)nc + 1, 0);
  for (int32_t c : P.col) R.ptr[(size_t)c + 1]++;
  for (int32_t c = 0; c < nc; c++) R.ptr[(size_t)c + 1] += R.ptr[(size_t)c];
  R.col.resize(P.col.size());
  R.val.resize(P.col.size());
  std::vector<int32_t> fill(R.ptr.begin(), R.ptr.end() - 1);
  for (int32_t i = 0; i < P.n; i++)
    for (int32_t k = P.ptr[i]; k < P.ptr[i + 1]; k++) {
      const int32_t at = fill[(size_t)P.col[k]]++;
      R.col[(size_t)at] = i;
      R.val[(size_t)at] = P.val[k];
    }
}

/* One row of a product of sparse block matrices, accumulated: where[J]
 * is the position of block column J in the row being built (-1 when
 * absent), reset when the row is done. */
struct row_acc {
  std::vector<int32_t> where;
  void add(bsr &M, int32_t start, int32_t J, double w, const double *a) {
    int32_t at = where[(size_t)J];
    if (at < 0) {
      at = where[(size_t)J] = (int32_t)M.col.size() - start;
      M.col.push_back(J);
      M.val.insert(M.val.end(), 4, 0.0);
    }
    double *t = M.val.data() + 4 * ((size_t)start + (size_t)at);
    for (int q = 0; q < 4; q++) t[q] += w * a[q];
  }
  /* Close row i begun at start: sort its blocks by column (insertion sort:
   * rows hold ~10-30 blocks) and reset the positions. */
  void close(bsr &M, int32_t i, int32_t start) {
    const int32_t end = (int32_t)M.col.size();
    for (int32_t k = start; k < end; k++) where[(size_t)M.col[(size_t)k]] = -1;
    for (int32_t k = start + 1; k < end; k++)
      for (int32_t j = k; j > start && M.col[(size_t)j - 1] > M.col[(size_t)j]; j--) {
        std::swap(M.col[(size_t)j - 1], M.col[(size_t)j]);
        for (int q = 0; q < 4; q++)
          std::swap(M.val[4 * ((size_t)j - 1) + q], M.val[4 * (size_t)j + q]);
      }
    M.ptr[(size_t)i + 1] = end;
  }
};

/* Galerkin product Ac = R (A P), R = P^T, in two sparse products with row
 * accumulators; the columns of each row ascend.  Rounding leaves Ac
 * symmetric only to ~1e-16, so each block pair is then averaged with its
 * mirror: the smoothers read A_ji as A_ij^T (forward_from_zero), and an
 * exactly symmetric Ac keeps the V-cycle exactly symmetric.  false when a
 * diagonal block of Ac is not positive definite. */
bool galerkin(const bview &A, const csr &P, const csr &R, bsr &Ac) {
  const int32_t nc = R.n;
  row_acc acc;
  acc.where.assign((size_t)nc, -1);
  bsr AP; /* fine rows, coarse block columns */
  AP.n = A.n;
  AP.ptr.assign((size_t)A.n + 1, 0);
  AP.col.reserve(16 * (size_t)A.n);
  AP.val.reserve(64 * (size_t)A.n);
  for (int32_t i = 0; i < A.n; i++) {
    const int32_t start = (int32_t)AP.col.size();
    for (int32_t k = A.ptr[i]; k < A.ptr[i + 1]; k++) {
      const int32_t j = A.col[k];
      for (int32_t b = P.ptr[j]; b < P.ptr[j + 1]; b++)
        acc.add(AP, start, P.col[b], P.val[b], A.val + 4 * k);
    }
    acc.close(AP, i, start);
  }
  Ac = bsr();
  Ac.n = nc;
  Ac.ptr.assign((size_t)nc + 1, 0);
  Ac.col.reserve(16 * (size_t)nc);
  Ac.val.reserve(64 * (size_t)nc);
  for (int32_t I = 0; I < nc; I++) {
    const int32_t start = (int32_t)Ac.col.size();
    for (int32_t a = R.ptr[I]; a < R.ptr[I + 1]; a++) {
      const int32_t i = R.col[a];
      for (int32_t k = AP.ptr[i]; k < AP.ptr[i + 1]; k++)
        acc.add(Ac, start, AP.col[k], R.val[a], AP.val.data() + 4 * k);
    }
    acc.close(Ac, I, start);
  }
  Ac.dpos.assign((size_t)nc, -1);
  Ac.dinv.assign(4 * (size_t)nc, 0.0);
  for (int32_t I = 0; I < nc; I++)
    for (int32_t k = Ac.ptr[I]; k < Ac.ptr[I + 1]; k++) {
      const int32_t J = Ac.col[(size_t)k];
      double *a = &Ac.val[4 * (size_t)k];
      if (J == I) {
        Ac.dpos[(size_t)I] = k;
        a[1] = a[2] = 0.5 * (a[1] + a[2]);
      } else if (J > I) { /* the pattern of R A P is symmetric */
        const auto end = Ac.col.begin() + Ac.ptr[(size_t)J + 1];
        const auto t = std::lower_bound(Ac.col.begin() + Ac.ptr[(size_t)J], end, I);
        if (t == end || *t != I) return false;
        double *b = &Ac.val[4 * (size_t)(t - Ac.col.begin())];
        const double m[4] = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[2]),
                             0.5 * (a[2] + b[1]), 0.5 * (a[3] + b[3])};
        a[0] = b[0] = m[0];
        a[1] = b[2] = m[1];
        a[2] = b[1] = m[2];
        a[3] = b[3] = m[3];
      }
    }
  for (int32_t I = 0; I < nc; I++) {
    if (Ac.dpos[(size_t)I] < 0 ||
        !invert(&Ac.val[4 * (size_t)Ac.dpos[(size_t)I]], &Ac.dinv[4 * (size_t)I]))
      return false;
  }
  return true;
}

/* Mean point spacing: sqrt(bounding-box area / points), or the longer side
 * over the count for collinear points. */
double spacing(const double *xy, int32_t np) {
  double x0 = xy[0], x1 = xy[0], y0 = xy[1], y1 = xy[1];
  for (int32_t i = 1; i < np; i++) {
    x0 = std::min(x0, xy[2 * i]);
    x1 = std::max(x1, xy[2 * i]);
    y0 = std::min(y0, xy[2 * i + 1]);
    y1 = std::max(y1, xy[2 * i + 1]);
  }
  const double area = (x1 - x0) * (y1 - y0);
  const double h = area > 0 ? std::sqrt(area / np) : std::max(x1 - x0, y1 - y0) / np;
  return h > 0 ? h : 1.0;
}

/* A level that smooths: its operator, right-hand side and solution (none
 * on level 0: the call's matrix and CG's vectors), the interpolation from
 * the next coarser level, and its residual [2 points]. */
struct level {
  bsr A;
  csr P, R;
  std::vector<double> x, b, r;
};

}  // namespace

struct tdvcg_spd {
  /* The hierarchy: levels that smooth, then the coarsest, factorised. */
  int32_t np = 0; /* points of the hierarchy; 0 = none */
  std::vector<level> lv;
  Eigen::SimplicialLDLT<Sp> coarsest;
  Vec cb, cx;
  int64_t setups = 0, solves_since_setup = 0;
  double fresh_rate = -1; /* of the first solve after the build; -1: none */
  bool stale = true;      /* rebuild at the next call */
  /* The matrix and points of the build, kept so that tdvcg_spd_restore can
   * rebuild the same hierarchy in another handle (tdvcg_spd_save). */
  std::vector<int32_t> src_ptr, src_col;
  std::vector<double> src_val, src_xy;
  /* The pattern of the last call that passed the checks, for each block
   * the position of its transpose (the symmetry check), and the diagonal
   * blocks; the next pattern's while checked. */
  std::vector<int32_t> ptr, col, tpos, tpos_new, dpos, dpos_new;
  /* The fine diagonal's inverse blocks; CG vectors. */
  std::vector<double> dinv, u, r, z, p, q;
};

namespace {

/* The V-cycle z = B r: a forward sweep before and a backward sweep after
 * the coarse correction on every level, exact on the coarsest.  Level 0 is
 * the call's matrix K, with r and z as its right-hand side and solution. */
void vcycle(tdvcg_spd &s, const bview &K, const double *r, double *z) {
  const size_t m = s.lv.size();
  if (m == 0) { /* K itself is the coarsest level */
    const size_t n = 2 * (size_t)K.n;
    s.cb = Eigen::Map<const Vec>(r, (Eigen::Index)n);
    s.cx = s.coarsest.solve(s.cb);
    std::memcpy(z, s.cx.data(), n * sizeof *z);
    return;
  }
  for (size_t k = 0; k < m; k++) {
    level &l = s.lv[k];
    double *next = k + 1 < m ? s.lv[k + 1].b.data() : s.cb.data();
    if (k == 0) forward_from_zero(K, r, z, l.r.data());
    else forward_from_zero(l.A.view(), l.b.data(), l.x.data(), l.r.data());
    interpolate(l.R, l.r.data(), next, false);
  }
  s.cx = s.coarsest.solve(s.cb);
  for (size_t k = m; k-- > 0;) {
    level &l = s.lv[k];
    const double *coarse = k + 1 < m ? s.lv[k + 1].x.data() : s.cx.data();
    if (k == 0) {
      interpolate(l.P, coarse, z, true);
      backward(K, r, z);
    } else {
      interpolate(l.P, coarse, l.x.data(), true);
      backward(l.A.view(), l.b.data(), l.x.data());
    }
  }
}

/* The block matrix A as a scalar Eigen matrix. */
Sp scalar(const bview &A) {
  std::vector<Eigen::Triplet<double, int>> t;
  t.reserve(4 * (size_t)A.ptr[A.n]);
  for (int32_t i = 0; i < A.n; i++)
    for (int32_t k = A.ptr[i]; k < A.ptr[i + 1]; k++)
      for (int q = 0; q < 4; q++)
        t.emplace_back(2 * i + q / 2, 2 * A.col[k] + q % 2, A.val[4 * k + q]);
  Sp M(2 * A.n, 2 * A.n);
  M.setFromTriplets(t.begin(), t.end());
  return M;
}

/* Build the hierarchy on K (points xy): levels coarsen until at most
 * kCoarsestPoints remain, with Galerkin operators; the coarsest (K itself
 * when small) is factorised.  false (with err) when an operator is found
 * not positive definite or the factorisation fails. */
tdvcg_status build(tdvcg_spd &s, const bview &K, const double *xy, tdvcg_error *err) {
  std::vector<double> pts(xy, xy + 2 * (size_t)K.n);
  double H = kFirstSpacing * spacing(xy, K.n);
  bsr cur; /* the operator of the coarsest level so far (unused for K) */
  s.lv.clear();
  s.np = 0;
  while ((s.lv.empty() ? K.n : cur.n) > kCoarsestPoints &&
         (int)s.lv.size() + 1 < kMaxLevels) {
    const bview A = s.lv.empty() ? K : cur.view();
    level l;
    std::vector<double> coarse;
    prolongation(pts, H, l.P, l.R, coarse);
    if (l.R.n >= A.n || l.R.n == 0) break; /* no reduction left */
    bsr next;
    if (!galerkin(A, l.P, l.R, next))
      return tdvcg_fail(err, TDVCG_EDEGENERATE,
                        "spd: coarse operator not positive definite");
    if (!s.lv.empty()) { /* level 0 solves into the caller's vectors */
      l.A = std::move(cur);
      l.x.assign(2 * (size_t)A.n, 0.0);
      l.b.assign(2 * (size_t)A.n, 0.0);
    }
    l.r.assign(2 * (size_t)A.n, 0.0);
    s.lv.push_back(std::move(l));
    cur = std::move(next);
    pts = std::move(coarse);
    H *= 2;
  }
  const Sp C = scalar(s.lv.empty() ? K : cur.view());
  s.cb = Vec::Zero(C.rows());
  s.cx = Vec::Zero(C.rows());
  s.coarsest.compute(C);
  if (s.coarsest.info() != Eigen::Success ||
      !(s.coarsest.vectorD().minCoeff() > 0))
    return tdvcg_fail(err, TDVCG_EDEGENERATE,
                      "spd: coarsest operator not positive definite");
  s.np = K.n;
  s.setups++;
  s.solves_since_setup = 0;
  s.fresh_rate = -1;
  const size_t nnz = (size_t)K.ptr[K.n];
  s.src_ptr.assign(K.ptr, K.ptr + K.n + 1);
  s.src_col.assign(K.col, K.col + nnz);
  s.src_val.assign(K.val, K.val + 4 * nnz);
  s.src_xy.assign(xy, xy + 2 * (size_t)K.n);
  return TDVCG_OK;
}

/* The structure of a pattern other than the remembered one: row_ptr
 * ascending, the columns of each row strictly increasing and in range, a
 * diagonal block in every row (into s.dpos_new), the pattern symmetric
 * (the transpose positions into s.tpos_new). */
tdvcg_status check_pattern(tdvcg_spd &s, int32_t np, const int32_t *ptr,
                           const int32_t *col, tdvcg_error *err) {
  s.dpos_new.assign((size_t)np, -1);
  for (int32_t i = 0; i < np; i++) {
    if (ptr[i + 1] < ptr[i])
      return tdvcg_fail(err, TDVCG_EINVAL, "spd: row_ptr decreases at row %d", i);
    for (int32_t k = ptr[i]; k < ptr[i + 1]; k++) {
      if (col[k] < 0 || col[k] >= np || (k > ptr[i] && col[k] <= col[k - 1]))
        return tdvcg_fail(err, TDVCG_EINVAL,
                          "spd: row %d: column %d out of range or out of order",
                          i, col[k]);
      if (col[k] == i) s.dpos_new[(size_t)i] = k;
    }
    if (s.dpos_new[(size_t)i] < 0)
      return tdvcg_fail(err, TDVCG_EINVAL, "spd: row %d has no diagonal block", i);
  }
  /* Block (i, j) at k: its transpose is block (j, i), found by a binary
   * search of row j (columns ascend). */
  s.tpos_new.resize((size_t)ptr[np]);
  for (int32_t i = 0; i < np; i++)
    for (int32_t k = ptr[i]; k < ptr[i + 1]; k++) {
      const int32_t j = col[k];
      const int32_t *hit = std::lower_bound(col + ptr[j], col + ptr[j + 1], i);
      if (hit == col + ptr[j + 1] || *hit != i)
        return tdvcg_fail(err, TDVCG_EINVAL,
                          "spd: pattern not symmetric at block (%d, %d)", i, j);
      s.tpos_new[(size_t)k] = (int32_t)(hit - col);
    }
  return TDVCG_OK;
}

/* Structure, symmetry and positive diagonal blocks of K; the fine dpos and
 * dinv.  The structure is checked only when the pattern differs from the
 * remembered one, the last that passed every check (the flattening's
 * pattern is the same for every solve of a time step); the values always. */
tdvcg_status check_matrix(tdvcg_spd &s, int32_t np, const int32_t *ptr,
                          const int32_t *col, const double *val, tdvcg_error *err) {
  if (ptr[0] != 0)
    return tdvcg_fail(err, TDVCG_EINVAL, "spd: row_ptr[0] = %d, not 0", ptr[0]);
  const bool changed =
      s.ptr.size() != (size_t)np + 1 ||
      std::memcmp(s.ptr.data(), ptr, ((size_t)np + 1) * sizeof *ptr) != 0 ||
      std::memcmp(s.col.data(), col, (size_t)ptr[np] * sizeof *col) != 0;
  if (changed) {
    const tdvcg_status st = check_pattern(s, np, ptr, col, err);
    if (st != TDVCG_OK) return st;
  }
  /* Each block on or right of the diagonal finite and the exact transpose
   * of its mirror (a diagonal block its own), which makes every block
   * finite: the pattern is symmetric, so each block left of the diagonal
   * is the mirror of one right of it. */
  const int32_t *dpos = changed ? s.dpos_new.data() : s.dpos.data();
  const int32_t *tpos = changed ? s.tpos_new.data() : s.tpos.data();
  for (int32_t i = 0; i < np; i++)
    for (int32_t k = dpos[i]; k < ptr[i + 1]; k++) {
      const double *a = val + 4 * k, *t = val + 4 * (size_t)tpos[k];
      if (!(std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]) &&
            std::isfinite(a[3])) ||
          a[0] != t[0] || a[1] != t[2] || a[2] != t[1] || a[3] != t[3])
        return tdvcg_fail(err, TDVCG_EINVAL,
                          "spd: block (%d, %d) not finite or not symmetric", i,
                          col[k]);
    }
  s.dinv.resize(4 * (size_t)np);
  for (int32_t i = 0; i < np; i++)
    if (!invert(val + 4 * (size_t)dpos[i], &s.dinv[4 * (size_t)i]))
      return tdvcg_fail(err, TDVCG_EDEGENERATE,
                        "spd: diagonal block %d not positive definite", i);
  if (changed) {
    s.ptr.assign(ptr, ptr + np + 1);
    s.col.assign(col, col + ptr[np]);
    s.tpos.swap(s.tpos_new);
    s.dpos.swap(s.dpos_new);
  }
  return TDVCG_OK;
}

/* a . b in four interleaved partial sums combined in a fixed order (see
 * interpolate). */
double dot(const double *a, const double *b, size_t n) {
  double t[4] = {0, 0, 0, 0};
  size_t i = 0;
  for (; i + 3 < n; i += 4)
    for (int q = 0; q < 4; q++) t[q] += a[i + q] * b[i + q];
  for (; i < n; i++) t[0] += a[i] * b[i];
  return (t[0] + t[1]) + (t[2] + t[3]);
}

/* Preconditioned CG from s.u; *rate = the residual's mean contraction per
 * iteration. */
tdvcg_status cg(tdvcg_spd &s, const bview &K, const double *b, double rtol,
                int32_t max_iter, int32_t *iterations, double *rate,
                tdvcg_error *err) {
  const size_t n = 2 * (size_t)K.n;
  double *u = s.u.data(), *r = s.r.data(), *z = s.z.data(), *p = s.p.data(),
         *q = s.q.data();
  spmv(K, u, q);
  for (size_t i = 0; i < n; i++) r[i] = b[i] - q[i];
  double rr = dot(r, r, n);
  const double bb = dot(b, b, n);
  const double tol2 = rtol * rtol * bb, rr0 = rr;
  int32_t it = 0;
  *rate = 0;
  *iterations = 0;
  if (rr <= tol2) return TDVCG_OK;
  vcycle(s, K, r, z);
  double rz = dot(r, z, n);
  std::memcpy(p, z, n * sizeof *p);
  for (;;) {
    if (it == max_iter)
      return tdvcg_fail(err, TDVCG_ENOCONV,
                        "spd: residual %.3g > %.3g after %d iterations",
                        std::sqrt(rr), std::sqrt(tol2), it);
    if (!(rz > 0))
      return tdvcg_fail(err, TDVCG_EDEGENERATE,
                        "spd: preconditioner not positive definite");
    spmv(K, p, q);
    const double pq = dot(p, q, n);
    if (!(pq > 0))
      return tdvcg_fail(err, TDVCG_EDEGENERATE,
                        "spd: matrix not positive definite (p'Kp = %.3g)", pq);
    const double alpha = rz / pq;
    for (size_t i = 0; i < n; i++) {
      u[i] += alpha * p[i];
      r[i] -= alpha * q[i];
    }
    rr = dot(r, r, n);
    it++;
    if (rr <= tol2) break;
    vcycle(s, K, r, z);
    const double rz1 = dot(r, z, n);
    const double beta = rz1 / rz;
    for (size_t i = 0; i < n; i++) p[i] = z[i] + beta * p[i];
    rz = rz1;
  }
  *iterations = it;
  *rate = std::pow(std::sqrt(rr / rr0), 1.0 / it);
  return TDVCG_OK;
}

tdvcg_status solve(tdvcg_spd &s, int32_t np, const int32_t *ptr,
                   const int32_t *col, const double *val, const double *xy,
                   const double *b, double *x, double rtol, int32_t max_iter,
                   int32_t *iterations, tdvcg_error *err) {
  const size_t n = 2 * (size_t)np;
  for (size_t j = 0; j < n; j++)
    if (!std::isfinite(xy[j]) || !std::isfinite(b[j]) || !std::isfinite(x[j]))
      return tdvcg_fail(err, TDVCG_EINVAL, "spd: xy, b or x at %zu not finite", j);
  tdvcg_status st = check_matrix(s, np, ptr, col, val, err);
  if (st != TDVCG_OK) return st;
  const bview K = {np, ptr, col, s.dpos.data(), val, s.dinv.data()};
  /* The rebuild rules (tdvcg.h); each depends on the calls alone. */
  if (s.stale || s.np != np || s.solves_since_setup >= kRefreshSolves) {
    s.stale = true; /* until the build succeeds */
    if ((st = build(s, K, xy, err)) != TDVCG_OK) return st;
  }
  s.solves_since_setup++;
  s.u.assign(x, x + n);
  s.r.assign(n, 0.0);
  s.z.assign(n, 0.0);
  s.p.assign(n, 0.0);
  s.q.assign(n, 0.0);
  s.stale = true; /* a failed solve leaves the hierarchy to be rebuilt */
  int32_t it = 0;
  double rate = 0;
  if ((st = cg(s, K, b, rtol, max_iter, &it, &rate, err)) != TDVCG_OK) return st;
  for (size_t j = 0; j < n; j++)
    if (!std::isfinite(s.u[j]))
      return tdvcg_fail(err, TDVCG_ENOCONV, "spd: x[%zu] not finite", j);
  if (it > 0 && s.fresh_rate < 0) s.fresh_rate = rate;
  s.stale = it > 0 && rate > std::max(kSlowRate, std::sqrt(s.fresh_rate));
  std::memcpy(x, s.u.data(), n * sizeof *x);
  if (iterations) *iterations = it;
  return TDVCG_OK;
}

}  // namespace

tdvcg_spd *tdvcg_spd_alloc(tdvcg_error *err) noexcept {
  tdvcg_spd *s = new (std::nothrow) tdvcg_spd;
  if (!s) tdvcg_fail(err, TDVCG_ENOMEM, "spd: out of memory");
  return s;
}

void tdvcg_spd_free(tdvcg_spd *s) noexcept { delete s; }

int64_t tdvcg_spd_setups(const tdvcg_spd *s) noexcept { return s ? s->setups : 0; }

tdvcg_status tdvcg_spd_save(const tdvcg_spd *s, tdvcg_spd_state *state, int32_t *row_ptr,
                            int32_t *cols, double *vals, double *xy,
                            tdvcg_error *err) noexcept {
  if (!s || !state) return tdvcg_fail(err, TDVCG_EINVAL, "spd: NULL handle or state");
  std::memset(state, 0, sizeof *state);
  state->np = s->np;
  state->nnz = s->np > 0 ? (int32_t)s->src_col.size() : 0;
  state->setups = s->setups;
  state->solves_since_setup = s->solves_since_setup;
  state->fresh_rate = s->fresh_rate;
  state->stale = s->stale ? 1 : 0;
  if (state->np == 0 || !row_ptr || !cols || !vals || !xy) return TDVCG_OK;
  std::memcpy(row_ptr, s->src_ptr.data(), s->src_ptr.size() * sizeof *row_ptr);
  std::memcpy(cols, s->src_col.data(), s->src_col.size() * sizeof *cols);
  std::memcpy(vals, s->src_val.data(), s->src_val.size() * sizeof *vals);
  std::memcpy(xy, s->src_xy.data(), s->src_xy.size() * sizeof *xy);
  return TDVCG_OK;
}

tdvcg_status tdvcg_spd_restore(tdvcg_spd *s, const tdvcg_spd_state *state,
                               const int32_t *row_ptr, const int32_t *cols,
                               const double *vals, const double *xy,
                               tdvcg_error *err) noexcept {
  if (!s || !state) return tdvcg_fail(err, TDVCG_EINVAL, "spd: NULL handle or state");
  if (state->np < 0 || state->np > INT32_MAX / 4 || state->solves_since_setup < 0 ||
      state->setups < 0 || (state->np > 0 && (!row_ptr || !cols || !vals || !xy)))
    return tdvcg_fail(err, TDVCG_EINVAL, "spd: bad saved state (np %d)", state->np);
  return tdvcg_guarded(err, [&]() {
    s->stale = true; /* until the build succeeds */
    if (state->np > 0) {
      const int32_t np = state->np;
      if (row_ptr[np] != state->nnz)
        return tdvcg_fail(err, TDVCG_EINVAL, "spd: saved matrix has %d blocks, not %d",
                          row_ptr[np], state->nnz);
      for (size_t j = 0; j < 2 * (size_t)np; j++)
        if (!std::isfinite(xy[j]))
          return tdvcg_fail(err, TDVCG_EINVAL, "spd: saved point %zu not finite", j);
      tdvcg_status st = check_matrix(*s, np, row_ptr, cols, vals, err);
      if (st != TDVCG_OK) return st;
      const bview K = {np, row_ptr, cols, s->dpos.data(), vals, s->dinv.data()};
      if ((st = build(*s, K, xy, err)) != TDVCG_OK) return st;
    } else {
      s->lv.clear();
      s->np = 0;
    }
    s->setups = state->setups;
    s->solves_since_setup = state->solves_since_setup;
    s->fresh_rate = state->fresh_rate;
    s->stale = state->np == 0 || state->stale != 0;
    return TDVCG_OK;
  });
}

tdvcg_status tdvcg_spd_solve(tdvcg_spd *s, int32_t np, const int32_t *row_ptr,
                             const int32_t *cols, const double *vals,
                             const double *xy, const double *b, double *x,
                             double rtol, int32_t max_iter, int32_t *iterations,
                             tdvcg_error *err) noexcept {
  if (np < 1 || np > INT32_MAX / 4 || max_iter < 0)
    return tdvcg_fail(err, TDVCG_EINVAL, "spd: bad size %d or max_iter %d", np,
                      max_iter);
  if (!s || !row_ptr || !cols || !vals || !xy || !b || !x)
    return tdvcg_fail(err, TDVCG_EINVAL, "spd: NULL argument");
  if (!(rtol > 0 && rtol < 1))
    return tdvcg_fail(err, TDVCG_EINVAL, "spd: rtol %g not in (0, 1)", rtol);
  return tdvcg_guarded(err, [&]() {
    return solve(*s, np, row_ptr, cols, vals, xy, b, x, rtol, max_iter,
                 iterations, err);
  });
}
