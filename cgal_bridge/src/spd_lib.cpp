/*
 * spd_lib.cpp -- the flattening's systems (tdvcg_spd_solve's block CSR, SPD)
 * solved by well-kept libraries, for `tdv bench` to weigh against spd.cpp's
 * multigrid-preconditioned CG (tdvcg_spd_lib, contract in tdvcg.h):
 * Eigen's ConjugateGradient with an IncompleteCholesky preconditioner,
 * Eigen's SimplicialLDLT and SuiteSparse CHOLMOD's supernodal LLT through
 * Eigen's CholmodSupport; the LDLT is also the elastic model's solver
 * (through the core's geometry table).  Each handle keeps its symbolic analysis (the
 * fill-reducing ordering and the structure of the factor) and redoes it
 * only when the sparsity pattern changes (the flattening's T1 flips change
 * a few rows in most time steps); the numeric factorisation is redone at
 * every call.  The CG starts from the caller's guess, as spd.cpp's does; a
 * factorisation needs none.  Linear algebra only (STYLE §7).
 */
#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "guard.hpp"

namespace {

using Sp = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Vec = Eigen::VectorXd;
using Iccg = Eigen::ConjugateGradient<
    Sp, Eigen::Lower | Eigen::Upper,
    Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>>>;
using Ldlt = Eigen::SimplicialLDLT<Sp, Eigen::Lower, Eigen::AMDOrdering<int>>;
using Cholmod = Eigen::CholmodSupernodalLLT<Sp, Eigen::Lower>;

}  // namespace

struct tdvcg_spd_lib {
  tdvcg_spd_lib_method method;
  Sp K;                          /* the last call's matrix (the CG keeps a reference) */
  std::vector<int32_t> ptr, col; /* its block pattern */
  int64_t analyses = 0;
  std::unique_ptr<Iccg> iccg;
  std::unique_ptr<Ldlt> ldlt;
  std::unique_ptr<Cholmod> cholmod;
};

namespace {

/* K of np 2x2 blocks in block CSR (both triangles, tdvcg_spd_solve's form)
 * into the scalar matrix A (2np x 2np).  K is symmetric, so block row i
 * read as columns 2i and 2i+1 is A's columns: column 2i holds (xx, xy) of
 * each block (i, j) at rows 2j, 2j+1, column 2i+1 holds (yx, yy), rows
 * ascending because the block columns do.  The pattern is kept when only
 * the values changed. */
void fill(Sp &A, int32_t np, const int32_t *ptr, const int32_t *col, const double *val,
          bool same_pattern) {
  const int32_t nb = ptr[np];
  if (!same_pattern) {
    A.resize(2 * np, 2 * np);
    A.resizeNonZeros(4 * static_cast<Eigen::Index>(nb));
    int *outer = A.outerIndexPtr(), *inner = A.innerIndexPtr();
    for (int32_t i = 0; i < np; i++) {
      const int32_t n = ptr[i + 1] - ptr[i];
      outer[2 * i] = 4 * ptr[i];
      outer[2 * i + 1] = 4 * ptr[i] + 2 * n;
      for (int32_t k = ptr[i]; k < ptr[i + 1]; k++) {
        const int32_t at = 4 * ptr[i] + 2 * (k - ptr[i]);
        inner[at] = inner[at + 2 * n] = 2 * col[k];
        inner[at + 1] = inner[at + 2 * n + 1] = 2 * col[k] + 1;
      }
    }
    outer[2 * np] = 4 * nb;
  }
  double *v = A.valuePtr();
  for (int32_t i = 0; i < np; i++) {
    const int32_t n = ptr[i + 1] - ptr[i];
    for (int32_t k = ptr[i]; k < ptr[i + 1]; k++) {
      const int32_t at = 4 * ptr[i] + 2 * (k - ptr[i]);
      v[at] = val[4 * k];
      v[at + 1] = val[4 * k + 1];
      v[at + 2 * n] = val[4 * k + 2];
      v[at + 2 * n + 1] = val[4 * k + 3];
    }
  }
}

template <class Solver>
tdvcg_status factorise(Solver &s, const Sp &K, bool analyse, tdvcg_error *err) {
  if (analyse) s.analyzePattern(K);
  s.factorize(K);
  if (s.info() != Eigen::Success)
    return tdvcg_fail(err, TDVCG_EDEGENERATE, "spd_lib: factorisation failed (not SPD?)");
  return TDVCG_OK;
}

tdvcg_status check(int32_t np, const int32_t *ptr, const int32_t *col, const double *val,
                   const double *b, const double *x, double rtol, int32_t max_iter,
                   tdvcg_error *err) {
  if (np < 1 || !ptr || !col || !val || !b || !x || !(rtol > 0 && rtol < 1) || max_iter < 0)
    return tdvcg_fail(err, TDVCG_EINVAL, "spd_lib: bad arguments");
  if (ptr[0] != 0) return tdvcg_fail(err, TDVCG_EINVAL, "spd_lib: row_ptr[0] != 0");
  for (int32_t i = 0; i < np; i++) {
    if (ptr[i + 1] < ptr[i]) return tdvcg_fail(err, TDVCG_EINVAL, "spd_lib: row_ptr falls");
    for (int32_t k = ptr[i]; k < ptr[i + 1]; k++)
      if (col[k] < 0 || col[k] >= np || (k > ptr[i] && col[k] <= col[k - 1]))
        return tdvcg_fail(err, TDVCG_EINVAL, "spd_lib: block row %d malformed", i);
  }
  for (int64_t k = 0; k < 4 * static_cast<int64_t>(ptr[np]); k++)
    if (!std::isfinite(val[k])) return tdvcg_fail(err, TDVCG_EINVAL, "spd_lib: K not finite");
  return TDVCG_OK;
}

}  // namespace

tdvcg_spd_lib *tdvcg_spd_lib_alloc(tdvcg_spd_lib_method method, tdvcg_error *err) noexcept {
  tdvcg_spd_lib *s = nullptr;
  const tdvcg_status st = tdvcg_guarded(err, [&]() {
    if (method != TDVCG_SPD_LIB_ICCG && method != TDVCG_SPD_LIB_LDLT &&
        method != TDVCG_SPD_LIB_CHOLMOD)
      return tdvcg_fail(err, TDVCG_EINVAL, "spd_lib: unknown method %d", (int)method);
    std::unique_ptr<tdvcg_spd_lib> h(new tdvcg_spd_lib);
    h->method = method;
    s = h.release();
    return TDVCG_OK;
  });
  return st == TDVCG_OK ? s : nullptr;
}

void tdvcg_spd_lib_free(tdvcg_spd_lib *s) noexcept { delete s; }

int64_t tdvcg_spd_lib_analyses(const tdvcg_spd_lib *s) noexcept { return s ? s->analyses : 0; }

tdvcg_status tdvcg_spd_lib_solve(tdvcg_spd_lib *s, int32_t np, const int32_t *row_ptr,
                                 const int32_t *cols, const double *vals, const double *b,
                                 double *x, double rtol, int32_t max_iter, int32_t *iterations,
                                 tdvcg_error *err) noexcept {
  if (!s) return tdvcg_fail(err, TDVCG_EINVAL, "spd_lib: NULL handle");
  return tdvcg_guarded(err, [&]() {
    tdvcg_status st = check(np, row_ptr, cols, vals, b, x, rtol, max_iter, err);
    if (st != TDVCG_OK) return st;
    const int32_t nb = row_ptr[np];
    const bool same = static_cast<int32_t>(s->ptr.size()) == np + 1 &&
                      std::equal(row_ptr, row_ptr + np + 1, s->ptr.begin()) &&
                      std::equal(cols, cols + nb, s->col.begin());
    if (!same) {
      s->ptr.assign(row_ptr, row_ptr + np + 1);
      s->col.assign(cols, cols + nb);
      s->analyses++;
    }
    fill(s->K, np, row_ptr, cols, vals, same);
    const Eigen::Map<const Vec> bv(b, 2 * static_cast<Eigen::Index>(np));
    Vec out;
    int32_t it = 0;
    switch (s->method) {
      case TDVCG_SPD_LIB_ICCG: {
        if (!s->iccg) s->iccg.reset(new Iccg);
        st = factorise(*s->iccg, s->K, !same, err);
        if (st != TDVCG_OK) return st;
        s->iccg->setTolerance(rtol);
        s->iccg->setMaxIterations(max_iter);
        const Eigen::Map<const Vec> guess(x, 2 * static_cast<Eigen::Index>(np));
        out = s->iccg->solveWithGuess(bv, guess);
        it = static_cast<int32_t>(s->iccg->iterations());
        if (s->iccg->info() != Eigen::Success)
          return tdvcg_fail(err, TDVCG_ENOCONV, "spd_lib: CG did not reach %g in %d iterations",
                            rtol, max_iter);
        break;
      }
      case TDVCG_SPD_LIB_LDLT:
        if (!s->ldlt) s->ldlt.reset(new Ldlt);
        st = factorise(*s->ldlt, s->K, !same, err);
        if (st != TDVCG_OK) return st;
        /* LDLT factorises an indefinite K too: a pivot <= 0 says it is not
           positive definite */
        if (!(s->ldlt->vectorD().array() > 0).all())
          return tdvcg_fail(err, TDVCG_EDEGENERATE, "spd_lib: LDLT pivot <= 0 (not SPD)");
        out = s->ldlt->solve(bv);
        break;
      default:
        if (!s->cholmod) {
          s->cholmod.reset(new Cholmod);
          /* AMD alone: CHOLMOD's default also tries METIS and nested
             dissection at every analysis, which the flattening's changing
             patterns would pay for again and again */
          s->cholmod->cholmod().nmethods = 1;
          s->cholmod->cholmod().method[0].ordering = CHOLMOD_AMD;
        }
        st = factorise(*s->cholmod, s->K, !same, err);
        if (st != TDVCG_OK) return st;
        out = s->cholmod->solve(bv);
        break;
    }
    if (!out.allFinite()) return tdvcg_fail(err, TDVCG_ENOCONV, "spd_lib: solution not finite");
    std::copy(out.data(), out.data() + out.size(), x);
    if (iterations) *iterations = it;
    return TDVCG_OK;
  });
}
