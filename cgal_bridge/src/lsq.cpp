/*
 * lsq.cpp -- damped sparse linear least squares on triplets (Eigen).
 *
 * x = argmin |A x - b|^2 + damping |x|^2 through the normal equations
 * (A^T A + damping I) x = A^T b, factorised by SimplicialLDLT with AMD
 * ordering.  Called in every time step (flattening, 10^3..10^5 unknowns):
 * b is mapped, not copied; A^T A is formed once; x is written only after
 * the solution has been checked finite.  Linear algebra only: the caller
 * builds A and b (STYLE §7).
 */
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <vector>

#include "guard.hpp"

namespace {

using SpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Vec = Eigen::VectorXd;

/* Check sizes, indices and values, then gather the triplets. */
tdvcg_status gather(int32_t m, int32_t n, size_t nnz, const int32_t *rows,
                    const int32_t *cols, const double *vals,
                    std::vector<Eigen::Triplet<double, int>> &trip,
                    tdvcg_error *err) {
  trip.reserve(nnz);
  for (size_t k = 0; k < nnz; ++k) {
    if (rows[k] < 0 || rows[k] >= m || cols[k] < 0 || cols[k] >= n)
      return tdvcg_fail(err, TDVCG_EINVAL,
                        "lsq: triplet %zu at (%d, %d) outside %d x %d", k,
                        rows[k], cols[k], m, n);
    if (!std::isfinite(vals[k]))
      return tdvcg_fail(err, TDVCG_EINVAL, "lsq: triplet %zu not finite", k);
    trip.emplace_back(rows[k], cols[k], vals[k]);
  }
  return TDVCG_OK;
}

/* Pivots of an SPD matrix lie in [lambda_min, lambda_max], so
 * min|D| / max|D| < tol proves cond(N) > 1/tol.  A rank-deficient A (a
 * gauge left free) rarely gives an exactly zero pivot: round-off leaves
 * one of relative size ~1e-16..1e-13 (measured on n = 25..2e5 grids), and
 * the "solution" then drifts arbitrarily along the null space.  With
 * tol = n eps those are caught, while an anchored grid Laplacian (ratio
 * ~0.02..0.1 at the same sizes) is far from it. */
const double kPivotRatioPerUnknown = DBL_EPSILON;

tdvcg_status check_pivots(const Vec &D, tdvcg_error *err) {
  if (!D.allFinite())
    return tdvcg_fail(err, TDVCG_ENOCONV,
                      "lsq: normal matrix not finite (A^T A overflows)");
  const double dmax = D.cwiseAbs().maxCoeff(), dmin = D.cwiseAbs().minCoeff();
  const double tol = kPivotRatioPerUnknown * static_cast<double>(D.size());
  if (dmin <= tol * dmax)
    return tdvcg_fail(err, TDVCG_ENOCONV,
                      "lsq: normal matrix numerically singular (pivot ratio "
                      "%.3g <= %.3g; add damping?)", dmin / dmax, tol);
  return TDVCG_OK;
}

tdvcg_status solve(int32_t m, int32_t n, size_t nnz, const int32_t *rows,
                   const int32_t *cols, const double *vals, const double *b,
                   double damping, double *x, tdvcg_error *err) {
  std::vector<Eigen::Triplet<double, int>> trip;
  tdvcg_status st = gather(m, n, nnz, rows, cols, vals, trip, err);
  if (st != TDVCG_OK) return st;
  SpMat A(m, n);
  A.setFromTriplets(trip.begin(), trip.end()); /* duplicates summed */
  trip = {};
  SpMat N = SpMat(A.transpose()) * A;
  if (damping > 0) {
    /* Empty columns of A have no structural diagonal in N: add I as a
     * matrix rather than through coeffRef insertions. */
    SpMat I(n, n);
    I.setIdentity();
    N += damping * I;
  }
  Vec rhs = Vec::Zero(n);
  if (m > 0) rhs = A.transpose() * Eigen::Map<const Vec>(b, m);
  Eigen::SimplicialLDLT<SpMat, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt(N);
  if (ldlt.info() != Eigen::Success)
    return tdvcg_fail(err, TDVCG_ENOCONV,
                      "lsq: LDLT factorisation of %d x %d normal matrix failed "
                      "(zero pivot: singular; add damping?)", n, n);
  st = check_pivots(ldlt.vectorD(), err);
  if (st != TDVCG_OK) return st;
  const Vec sol = ldlt.solve(rhs); /* cannot fail once factorised */
  for (int32_t j = 0; j < n; ++j)
    if (!std::isfinite(sol[j]))
      return tdvcg_fail(err, TDVCG_ENOCONV, "lsq: x[%d] not finite", j);
  Eigen::Map<Vec>(x, n) = sol;
  return TDVCG_OK;
}

}  // namespace

tdvcg_status tdvcg_lsq_solve(int32_t m, int32_t n, size_t nnz,
                             const int32_t *rows, const int32_t *cols,
                             const double *vals, const double *b,
                             double damping, double *x,
                             tdvcg_error *err) noexcept {
  if (m < 0 || n <= 0)
    return tdvcg_fail(err, TDVCG_EINVAL, "lsq: bad size %d x %d", m, n);
  if (!x || (m > 0 && !b) || (nnz > 0 && (!rows || !cols || !vals)))
    return tdvcg_fail(err, TDVCG_EINVAL, "lsq: NULL argument");
  if (!std::isfinite(damping) || damping < 0)
    return tdvcg_fail(err, TDVCG_EINVAL, "lsq: damping %g not finite and >= 0",
                      damping);
  for (int32_t i = 0; i < m; ++i)
    if (!std::isfinite(b[i]))
      return tdvcg_fail(err, TDVCG_EINVAL, "lsq: b[%d] not finite", i);
  return tdvcg_guarded(err, [&]() {
    return solve(m, n, nnz, rows, cols, vals, b, damping, x, err);
  });
}
