/*
 * lsq_cg.cpp -- damped sparse least squares by conjugate gradients on the
 * normal equations, preconditioned by a geometric multigrid V-cycle.
 *
 * The columns come in pairs (2i, 2i+1) owned by point i of the plane, as the
 * (x, y) unknowns of a vertex do.  The coarse spaces are regular grids over
 * the points' bounding box, of spacing 3h, 6h, 12h, ... (h the mean point
 * spacing), with bilinear interpolation onto the next finer level, so they
 * hold every smooth (in particular every affine) displacement field, the
 * modes a local smoother cannot reach.  Coarse operators are Galerkin
 * products P^T N P; the coarsest is factorised (LDLT).  The cost of one
 * call is O(n) per iteration plus the setup, against O(n^1.5) for the
 * sparse Cholesky of lsq.cpp on planar meshes.  Linear algebra only: the
 * caller builds A and b and says which points own which columns (STYLE §7).
 */
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "guard.hpp"

namespace {

/* Column-major throughout: Eigen multiplies column-major operands without
 * converting them, and for the symmetric operators a column is a row. */
using Sp = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Vec = Eigen::VectorXd;

/* At or below this many unknowns the coarsest level is factorised: the
 * LDLT of a few hundred unknowns of a planar stencil costs less than one
 * fine-level sweep of a 10^4-point mesh. */
constexpr int kCoarsestUnknowns = 400;

/* Spacing of the first coarse grid in mean point spacings.  2 gives 2-3
 * points per coarse node in each direction but a wide Galerkin stencil (~44
 * entries a row); 3 cuts the setup by a quarter for ~20 % more iterations,
 * the better trade on 10^3..10^5-point meshes (measured). */
constexpr double kFirstSpacing = 3.0;

/* Coarsening stops after this many levels whatever the size (2^30 h spans
 * any bounding box of doubles that the points can fill). */
constexpr int kMaxLevels = 30;

/* One multigrid level: its operator, the prolongation from the next coarser
 * level onto it, the coordinates of its points, and work vectors. */
struct level {
  Sp N;
  Sp P, Pt; /* onto this level from the next; empty on the coarsest */
  std::vector<double> pts; /* [2 * points] */
  Vec x, b, r;
};

/* Gauss-Seidel sweep on N x = b, forward or backward (the pair is a
 * symmetric smoother, which keeps the V-cycle symmetric for CG).  N is
 * symmetric, so its column i is its row i. */
void sweep(const Sp &N, const Vec &b, Vec &x, bool forward) {
  const int n = (int)N.rows();
  for (int t = 0; t < n; t++) {
    const int i = forward ? t : n - 1 - t;
    double s = b[i], d = 0;
    for (Sp::InnerIterator it(N, i); it; ++it) {
      if (it.index() == i) d = it.value();
      else s -= it.value() * x[it.index()];
    }
    x[i] = s / d;
  }
}

/* Bilinear prolongation from a regular grid of spacing H over the bounding
 * box of pts onto pts (two unknowns per point, interpolated alike).  Grid
 * nodes that no point uses are dropped; the rest are numbered row by row.
 * coarse gets the coordinates of the kept nodes. */
Sp prolongation(const std::vector<double> &pts, double H,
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
  std::vector<double> w(np * 4);
  std::vector<int> id((size_t)(nx * ny), -1);
  for (size_t i = 0; i < np; i++) {
    const double gx = (pts[2 * i] - x0) / H, gy = (pts[2 * i + 1] - y0) / H;
    const long ix = std::min((long)gx, nx - 2), iy = std::min((long)gy, ny - 2);
    const double u = gx - ix, v = gy - iy;
    const long c[4] = {iy * nx + ix, iy * nx + ix + 1, (iy + 1) * nx + ix,
                       (iy + 1) * nx + ix + 1};
    const double wc[4] = {(1 - u) * (1 - v), u * (1 - v), (1 - u) * v, u * v};
    for (int k = 0; k < 4; k++) {
      node[4 * i + k] = c[k];
      w[4 * i + k] = wc[k];
      if (wc[k] > 0) id[(size_t)c[k]] = 0;
    }
  }
  int nc = 0;
  coarse.clear();
  for (long k = 0; k < nx * ny; k++)
    if (id[(size_t)k] == 0) {
      id[(size_t)k] = nc++;
      coarse.push_back(x0 + H * (double)(k % nx));
      coarse.push_back(y0 + H * (double)(k / nx));
    }
  std::vector<Eigen::Triplet<double, int>> trip;
  trip.reserve(np * 8);
  for (size_t i = 0; i < np; i++)
    for (int k = 0; k < 4; k++)
      if (w[4 * i + k] > 0) {
        const int c = id[(size_t)node[4 * i + k]];
        trip.emplace_back((int)(2 * i), 2 * c, w[4 * i + k]);
        trip.emplace_back((int)(2 * i + 1), 2 * c + 1, w[4 * i + k]);
      }
  Sp P((Eigen::Index)(2 * np), 2 * nc);
  P.setFromTriplets(trip.begin(), trip.end());
  return P;
}

struct multigrid {
  std::vector<level> lv;
  Eigen::SimplicialLDLT<Sp> coarsest;

  /* Build the hierarchy on N (points pts, mean spacing h).  false when the
   * coarsest factorisation fails. */
  bool build(Sp N, std::vector<double> pts, double h) {
    double H = kFirstSpacing * h;
    lv.emplace_back();
    lv.back().N = std::move(N);
    lv.back().pts = std::move(pts);
    while (lv.back().N.rows() > kCoarsestUnknowns && (int)lv.size() < kMaxLevels) {
      std::vector<double> coarse;
      Sp P = prolongation(lv.back().pts, H, coarse);
      if (P.cols() >= lv.back().N.rows()) break; /* no reduction left */
      Sp Pt = P.transpose();
      Sp Nc = Pt * (lv.back().N * P);
      lv.back().P = std::move(P);
      lv.back().Pt = std::move(Pt);
      lv.emplace_back();
      lv.back().N = std::move(Nc);
      lv.back().pts = std::move(coarse);
      H *= 2;
    }
    for (level &l : lv) {
      l.x = Vec::Zero(l.N.rows());
      l.b = Vec::Zero(l.N.rows());
      l.r = Vec::Zero(l.N.rows());
    }
    coarsest.compute(lv.back().N);
    return coarsest.info() == Eigen::Success;
  }

  /* z = V-cycle applied to r: one symmetric Gauss-Seidel sweep before and
   * after the coarse correction on every level, exact on the coarsest. */
  void apply(const Vec &r, Vec &z) {
    lv[0].b = r;
    for (size_t k = 0; k + 1 < lv.size(); k++) {
      level &l = lv[k];
      l.x.setZero();
      sweep(l.N, l.b, l.x, true);
      l.r = l.b - l.N * l.x;
      lv[k + 1].b = l.Pt * l.r;
    }
    lv.back().x = coarsest.solve(lv.back().b);
    for (size_t k = lv.size() - 1; k-- > 0;) {
      level &l = lv[k];
      l.x += l.P * lv[k + 1].x;
      sweep(l.N, l.b, l.x, false);
    }
    z = lv[0].x;
  }
};

/* Check the arguments that are not sizes; gather the triplets. */
tdvcg_status gather(int32_t m, int32_t n, size_t nnz, const int32_t *rows,
                    const int32_t *cols, const double *vals, const double *b,
                    const double *xy, const double *x,
                    std::vector<Eigen::Triplet<double, int>> &trip,
                    tdvcg_error *err) {
  for (int32_t i = 0; i < m; i++)
    if (!std::isfinite(b[i]))
      return tdvcg_fail(err, TDVCG_EINVAL, "lsq_cg: b[%d] not finite", i);
  for (int32_t j = 0; j < n; j++)
    if (!std::isfinite(xy[j]) || !std::isfinite(x[j]))
      return tdvcg_fail(err, TDVCG_EINVAL, "lsq_cg: xy[%d] or x[%d] not finite",
                        j, j);
  trip.reserve(nnz);
  for (size_t k = 0; k < nnz; ++k) {
    if (rows[k] < 0 || rows[k] >= m || cols[k] < 0 || cols[k] >= n)
      return tdvcg_fail(err, TDVCG_EINVAL,
                        "lsq_cg: triplet %zu at (%d, %d) outside %d x %d", k,
                        rows[k], cols[k], m, n);
    if (!std::isfinite(vals[k]))
      return tdvcg_fail(err, TDVCG_EINVAL, "lsq_cg: triplet %zu not finite", k);
    trip.emplace_back(rows[k], cols[k], vals[k]);
  }
  return TDVCG_OK;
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

tdvcg_status solve(int32_t m, int32_t np, const double *xy, size_t nnz,
                   const int32_t *rows, const int32_t *cols, const double *vals,
                   const double *b, double damping, double rtol,
                   int32_t max_iter, double *x, int32_t *iterations,
                   tdvcg_error *err) {
  const int32_t n = 2 * np;
  std::vector<Eigen::Triplet<double, int>> trip;
  tdvcg_status st = gather(m, n, nnz, rows, cols, vals, b, xy, x, trip, err);
  if (st != TDVCG_OK) return st;
  Sp A(m, n);
  A.setFromTriplets(trip.begin(), trip.end());
  trip = {};
  const Sp At = A.transpose();
  Sp N = At * A;
  Sp I(n, n);
  I.setIdentity();
  N += damping * I;
  const Vec rhs = At * Eigen::Map<const Vec>(b, m);
  Vec u = Eigen::Map<const Vec>(x, n);
  Vec r = rhs - N * u, z(n), q(n), p(n);
  const double tol = rtol * rhs.norm();
  int32_t it = 0;
  if (r.norm() > tol) {
    multigrid mg;
    if (!mg.build(N, std::vector<double>(xy, xy + n), spacing(xy, np)))
      return tdvcg_fail(err, TDVCG_ENOCONV, "lsq_cg: coarsest factorisation failed");
    mg.apply(r, z);
    p = z;
    double rz = r.dot(z);
    while (r.norm() > tol) {
      if (it == max_iter)
        return tdvcg_fail(err, TDVCG_ENOCONV,
                          "lsq_cg: residual %.3g > %.3g after %d iterations",
                          r.norm(), tol, it);
      q = N * p;
      const double alpha = rz / p.dot(q);
      u += alpha * p;
      r -= alpha * q;
      it++;
      mg.apply(r, z);
      const double rz1 = r.dot(z);
      p = z + (rz1 / rz) * p;
      rz = rz1;
    }
  }
  for (int32_t j = 0; j < n; j++)
    if (!std::isfinite(u[j]))
      return tdvcg_fail(err, TDVCG_ENOCONV, "lsq_cg: x[%d] not finite", j);
  Eigen::Map<Vec>(x, n) = u;
  if (iterations) *iterations = it;
  return TDVCG_OK;
}

}  // namespace

tdvcg_status tdvcg_lsq_cg(int32_t m, int32_t np, const double *xy, size_t nnz,
                          const int32_t *rows, const int32_t *cols,
                          const double *vals, const double *b, double damping,
                          double rtol, int32_t max_iter, double *x,
                          int32_t *iterations, tdvcg_error *err) noexcept {
  if (m < 0 || np <= 0 || np > INT32_MAX / 2 || max_iter < 0)
    return tdvcg_fail(err, TDVCG_EINVAL, "lsq_cg: bad size %d x 2*%d or max_iter %d",
                      m, np, max_iter);
  if (!x || !xy || (m > 0 && !b) || (nnz > 0 && (!rows || !cols || !vals)))
    return tdvcg_fail(err, TDVCG_EINVAL, "lsq_cg: NULL argument");
  if (!(std::isfinite(damping) && damping > 0) || !(rtol > 0 && rtol < 1))
    return tdvcg_fail(err, TDVCG_EINVAL,
                      "lsq_cg: damping %g (> 0) or rtol %g (in (0, 1)) out of range",
                      damping, rtol);
  return tdvcg_guarded(err, [&]() {
    return solve(m, np, xy, nnz, rows, cols, vals, b, damping, rtol, max_iter, x,
                 iterations, err);
  });
}
