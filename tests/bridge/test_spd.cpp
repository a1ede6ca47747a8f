// test_spd.cpp -- the cached multigrid-preconditioned CG of the bridge
// (tdvcg_spd_*): agreement with the Cholesky least squares, iteration
// counts independent of the mesh size, the initial guess, reuse of the
// hierarchy (same solution as a fresh handle, bit-identical repeats), each
// rebuild rule, and every status.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "tdvcg/tdvcg.h"
extern "C" {
#include "tdv/tdv_geom.h"
}

namespace {
double wobble(int k) {  // deterministic numbers in [-1, 1]
  double v = k * 0.6180339887498949;
  return 2.0 * (v - std::floor(v)) - 1.0;
}

struct spd_free {
  void operator()(tdvcg_spd *s) const { tdvcg_spd_free(s); }
};
using spd_ptr = std::unique_ptr<tdvcg_spd, spd_free>;

// A spring network on a k x k triangular lattice with perturbed points:
// one least-squares row per edge (i, j), u . (t_i - t_j) with u the unit
// edge vector (the Jacobian of edge lengths, as the flattening builds it),
// b random; and the normal matrix K = J^T J + damping I assembled directly
// in block CSR from the same edges (edge (i, j) adds u u^T to blocks (i, i)
// and (j, j), -u u^T to (i, j) and (j, i)), with its right-hand side J^T b.
struct network {
  int np = 0, m = 0;
  std::vector<double> xy, vals, b;
  std::vector<int32_t> rows, cols;
  std::vector<int32_t> ptr, bcol;  // block CSR of K
  std::vector<double> bval, rhs;
  std::vector<std::pair<int, int>> edges;
  explicit network(int k, double damping = 1e-6) {
    np = k * k;
    for (int j = 0; j < k; j++)
      for (int i = 0; i < k; i++) {
        xy.push_back(i + 0.5 * (j % 2) + 0.2 * wobble(2 * (j * k + i)));
        xy.push_back(j * std::sqrt(3.0) / 2 + 0.2 * wobble(2 * (j * k + i) + 1));
      }
    for (int j = 0; j < k; j++)
      for (int i = 0; i < k; i++) {
        int v = j * k + i;
        if (i + 1 < k) edges.push_back({v, v + 1});
        if (j + 1 < k) edges.push_back({v, v + k});
        int diag = j % 2 == 0 ? v + k + 1 : v + k - 1;
        if (j + 1 < k && (j % 2 == 0 ? i + 1 < k : i > 0)) edges.push_back({v, diag});
      }
    for (auto [a, c] : edges) {
      double ux, uy;
      unit(a, c, ux, uy);
      const int32_t cs[4] = {2 * a, 2 * a + 1, 2 * c, 2 * c + 1};
      const double vs[4] = {ux, uy, -ux, -uy};
      for (int q = 0; q < 4; q++) {
        rows.push_back(m);
        cols.push_back(cs[q]);
        vals.push_back(vs[q]);
      }
      b.push_back(0.01 * wobble(m + 7));
      m++;
    }
    assemble(damping);
  }
  void unit(int a, int c, double &ux, double &uy) const {
    double dx = xy[2 * a] - xy[2 * c], dy = xy[2 * a + 1] - xy[2 * c + 1];
    double l = std::hypot(dx, dy);
    ux = dx / l;
    uy = dy / l;
  }
  // Block CSR of J^T J + damping I: rows hold the vertex and its
  // neighbours in ascending order.
  void assemble(double damping) {
    std::vector<std::vector<int>> nb(np);
    for (int v = 0; v < np; v++) nb[v].push_back(v);
    for (auto [a, c] : edges) {
      nb[a].push_back(c);
      nb[c].push_back(a);
    }
    ptr.assign(1, 0);
    bcol.clear();
    for (int v = 0; v < np; v++) {
      std::sort(nb[v].begin(), nb[v].end());
      for (int u : nb[v]) bcol.push_back(u);
      ptr.push_back((int32_t)bcol.size());
    }
    bval.assign(4 * bcol.size(), 0.0);
    auto add = [&](int i, int j, double s, double ux, double uy) {
      auto at = std::lower_bound(bcol.begin() + ptr[i], bcol.begin() + ptr[i + 1], j);
      double *p = &bval[4 * (at - bcol.begin())];
      p[0] += s * (ux * ux);
      p[1] += s * (ux * uy);
      p[2] += s * (ux * uy);
      p[3] += s * (uy * uy);
    };
    for (auto [a, c] : edges) {
      double ux, uy;
      unit(a, c, ux, uy);
      add(a, a, 1, ux, uy);
      add(c, c, 1, ux, uy);
      add(a, c, -1, ux, uy);
      add(c, a, -1, ux, uy);
    }
    for (int v = 0; v < np; v++) {
      auto at = std::lower_bound(bcol.begin() + ptr[v], bcol.begin() + ptr[v + 1], v);
      bval[4 * (at - bcol.begin())] += damping;
      bval[4 * (at - bcol.begin()) + 3] += damping;
    }
    rhs.assign(2 * np, 0.0);
    for (size_t k = 0; k < vals.size(); k++) rhs[cols[k]] += vals[k] * b[rows[k]];
  }
  tdvcg_status solve(tdvcg_spd *s, double rtol, int32_t max_iter, double *x,
                     int32_t *it, tdvcg_error *err) const {
    return tdvcg_spd_solve(s, np, ptr.data(), bcol.data(), bval.data(), xy.data(),
                           rhs.data(), x, rtol, max_iter, it, err);
  }
  // The diagonal block of row v (for tests that alter it).
  double *diag(int v) {
    auto at = std::lower_bound(bcol.begin() + ptr[v], bcol.begin() + ptr[v + 1], v);
    return &bval[4 * (at - bcol.begin())];
  }
};

// The network after time step t of a slow drift (1 % of a spacing), as the
// flattening's matrices change from step to step.
void drift(network &net, int t) {
  for (int v = 0; v < net.np; v++) {
    net.xy[2 * v] += 0.01 * wobble(3 * v + t);
    net.xy[2 * v + 1] += 0.01 * wobble(3 * v + t + 1);
  }
  for (size_t k = 0; k < net.vals.size(); k += 4) {
    double ux, uy;
    net.unit(net.cols[k] / 2, net.cols[k + 2] / 2, ux, uy);
    net.vals[k] = ux;
    net.vals[k + 1] = uy;
    net.vals[k + 2] = -ux;
    net.vals[k + 3] = -uy;
  }
  net.assemble(1e-6);
}

double max_abs(const std::vector<double> &v) {
  double s = 0;
  for (double x : v) s = std::fmax(s, std::fabs(x));
  return s;
}
} // namespace

TEST_CASE("spd agrees with the Cholesky solve: iterations do not grow with size",
          "[bridge][spd]") {
  int32_t its[2] = {0, 0};
  const int sizes[2] = {24, 48};  // 1152 and 4608 unknowns
  for (int s = 0; s < 2; s++) {
    network net(sizes[s]);
    const int n = 2 * net.np;
    std::vector<double> xd(n), xc(n, 0.0);
    tdvcg_error err{};
    // damping 1e-6 regularises the rigid motions, as the flattening does.
    REQUIRE(tdvcg_lsq_solve(net.m, n, net.vals.size(), net.rows.data(), net.cols.data(),
                            net.vals.data(), net.b.data(), 1e-6, xd.data(), &err) ==
            TDVCG_OK);
    spd_ptr h(tdvcg_spd_alloc(&err));
    REQUIRE(h);
    REQUIRE(net.solve(h.get(), 1e-12, 500, xc.data(), &its[s], &err) == TDVCG_OK);
    const double scale = max_abs(xd);
    for (int j = 0; j < n; j++) CHECK(xc[j] == Approx(xd[j]).margin(1e-6 * scale));
    CHECK(tdvcg_spd_setups(h.get()) == 1);
  }
  // A multigrid-preconditioned CG needs about as many iterations on four
  // times the unknowns (plain CG would need about twice as many).
  CHECK(its[0] > 1);
  CHECK(its[1] <= its[0] + 6);
}

TEST_CASE("spd starts from the guess: the solution costs no iteration",
          "[bridge][spd]") {
  network net(24);
  spd_ptr h(tdvcg_spd_alloc(nullptr));
  std::vector<double> x(2 * net.np, 0.0);
  int32_t it = -1;
  REQUIRE(net.solve(h.get(), 1e-10, 500, x.data(), &it, nullptr) == TDVCG_OK);
  CHECK(it > 0);
  std::vector<double> x0 = x;
  REQUIRE(net.solve(h.get(), 1e-8, 500, x.data(), &it, nullptr) == TDVCG_OK);
  CHECK(it == 0);
  for (int j = 0; j < 2 * net.np; j++) CHECK(x[j] == x0[j]);
}

TEST_CASE("spd reuses its hierarchy: the same solution as a fresh handle",
          "[bridge][spd]") {
  // A sequence of nearby matrices, as the time steps of the flattening give
  // (the points moved by 1 % of a spacing each time): the reused hierarchy
  // solves each to the same tolerance as a fresh one and as Cholesky, and
  // is built once.
  network net(40);
  const int n = 2 * net.np;
  spd_ptr kept(tdvcg_spd_alloc(nullptr));
  for (int t = 0; t < 6; t++) {
    drift(net, t);
    std::vector<double> xd(n), xk(n, 0.0), xf(n, 0.0);
    REQUIRE(tdvcg_lsq_solve(net.m, n, net.vals.size(), net.rows.data(), net.cols.data(),
                            net.vals.data(), net.b.data(), 1e-6, xd.data(), nullptr) ==
            TDVCG_OK);
    spd_ptr fresh(tdvcg_spd_alloc(nullptr));
    int32_t ik = 0, ifr = 0;
    REQUIRE(net.solve(kept.get(), 1e-10, 500, xk.data(), &ik, nullptr) == TDVCG_OK);
    REQUIRE(net.solve(fresh.get(), 1e-10, 500, xf.data(), &ifr, nullptr) == TDVCG_OK);
    const double scale = max_abs(xd);
    for (int j = 0; j < n; j++) {
      CHECK(xk[j] == Approx(xd[j]).margin(1e-7 * scale));
      CHECK(xk[j] == Approx(xf[j]).margin(1e-7 * scale));
    }
    CHECK(ik <= ifr + 3);  // a stale hierarchy costs few iterations
  }
  CHECK(tdvcg_spd_setups(kept.get()) == 1);
}

TEST_CASE("spd is deterministic: the same calls give the same bits",
          "[bridge][spd]") {
  network net(30), other(31);
  spd_ptr a(tdvcg_spd_alloc(nullptr)), b(tdvcg_spd_alloc(nullptr));
  std::vector<double> xa, xb;
  for (tdvcg_spd *h : {a.get(), b.get()}) {
    std::vector<double> x(2 * net.np, 0.0), y(2 * other.np, 0.0);
    for (int t = 0; t < 3; t++) {
      std::fill(x.begin(), x.end(), 0.0);
      REQUIRE(net.solve(h, 1e-9, 500, x.data(), nullptr, nullptr) == TDVCG_OK);
    }
    REQUIRE(other.solve(h, 1e-9, 500, y.data(), nullptr, nullptr) == TDVCG_OK);
    std::fill(x.begin(), x.end(), 0.0);
    REQUIRE(net.solve(h, 1e-9, 500, x.data(), nullptr, nullptr) == TDVCG_OK);
    (h == a.get() ? xa : xb) = x;
  }
  CHECK(tdvcg_spd_setups(a.get()) == 3);  // np changed twice
  CHECK(xa == xb);
}

TEST_CASE("spd rebuild rules", "[bridge][spd]") {
  network net(24);
  const int n = 2 * net.np;
  spd_ptr h(tdvcg_spd_alloc(nullptr));
  std::vector<double> x(n, 0.0);
  auto solve = [&](network &w, double rtol, int32_t max_iter, int32_t *it = nullptr,
                   tdvcg_error *err = nullptr) {
    std::fill(x.begin(), x.end(), 0.0);
    x.resize(2 * w.np, 0.0);
    return w.solve(h.get(), rtol, max_iter, x.data(), it, err);
  };
  CHECK(tdvcg_spd_setups(nullptr) == 0);
  CHECK(tdvcg_spd_setups(h.get()) == 0);
  REQUIRE(solve(net, 1e-8, 500) == TDVCG_OK);
  CHECK(tdvcg_spd_setups(h.get()) == 1);
  SECTION("every 32 solves") {
    for (int t = 1; t < 32; t++) REQUIRE(solve(net, 1e-8, 500) == TDVCG_OK);
    CHECK(tdvcg_spd_setups(h.get()) == 1);
    REQUIRE(solve(net, 1e-8, 500) == TDVCG_OK);  // the 33rd
    CHECK(tdvcg_spd_setups(h.get()) == 2);
  }
  SECTION("a new size") {
    network big(25);
    REQUIRE(solve(big, 1e-8, 500) == TDVCG_OK);
    CHECK(tdvcg_spd_setups(h.get()) == 2);
    REQUIRE(solve(net, 1e-8, 500) == TDVCG_OK);
    CHECK(tdvcg_spd_setups(h.get()) == 3);
  }
  SECTION("a changed pattern alone keeps the hierarchy, and solves exactly") {
    // Flip the diagonal of one lattice rhombus, as a T1 does: drop edge
    // (v, v+k+1) of an even row, add (v+1, v+k) (the other diagonal).
    network flipped = net;
    const int v = 2 * 24 + 5, k = 24;
    auto it = std::find(flipped.edges.begin(), flipped.edges.end(),
                        std::make_pair(v, v + k + 1));
    REQUIRE(it != flipped.edges.end());
    *it = {v + 1, v + k};
    flipped.assemble(1e-6);
    REQUIRE(flipped.bcol != net.bcol);
    int32_t its = 0;
    REQUIRE(solve(flipped, 1e-8, 500, &its) == TDVCG_OK);
    CHECK(tdvcg_spd_setups(h.get()) == 1);
    // The residual of the returned x against the flipped matrix.
    std::vector<double> r = flipped.rhs;
    for (int i = 0; i < flipped.np; i++)
      for (int32_t q = flipped.ptr[i]; q < flipped.ptr[i + 1]; q++) {
        const double *a = &flipped.bval[4 * q];
        const int j = flipped.bcol[q];
        r[2 * i] -= a[0] * x[2 * j] + a[1] * x[2 * j + 1];
        r[2 * i + 1] -= a[2] * x[2 * j] + a[3] * x[2 * j + 1];
      }
    double rn = 0, bn = 0;
    for (int i = 0; i < n; i++) {
      rn += r[i] * r[i];
      bn += flipped.rhs[i] * flipped.rhs[i];
    }
    // CG tracks its residual by recurrence; the true one agrees to ~1e-10.
    CHECK(std::sqrt(rn) <= 1.05e-8 * std::sqrt(bn));
  }
  SECTION("after a failed solve") {
    tdvcg_error err{};
    CHECK(solve(net, 1e-12, 1, nullptr, &err) == TDVCG_ENOCONV);
    CHECK(tdvcg_spd_setups(h.get()) == 1);
    REQUIRE(solve(net, 1e-8, 500) == TDVCG_OK);
    CHECK(tdvcg_spd_setups(h.get()) == 2);
  }
  SECTION("after a slow solve") {
    // A hierarchy built on K + 10 I (fast: the shift dominates its coarse
    // operators) preconditions K itself badly, so the solve of K marks it
    // stale and the next call rebuilds it, on K, and is faster.
    network shifted = net;
    for (int v = 0; v < shifted.np; v++) {
      shifted.diag(v)[0] += 10;
      shifted.diag(v)[3] += 10;
    }
    spd_ptr fresh(tdvcg_spd_alloc(nullptr));
    h = std::move(fresh);
    REQUIRE(solve(shifted, 1e-8, 500) == TDVCG_OK);
    CHECK(tdvcg_spd_setups(h.get()) == 1);
    int32_t slow = 0, fast = 0;
    REQUIRE(solve(net, 1e-8, 500, &slow) == TDVCG_OK);
    CHECK(tdvcg_spd_setups(h.get()) == 1);
    REQUIRE(solve(net, 1e-8, 500, &fast) == TDVCG_OK);
    CHECK(tdvcg_spd_setups(h.get()) == 2);
    CHECK(fast < slow);
  }
}

namespace {
// A saved handle: its state and build inputs.
struct saved_spd {
  tdvcg_spd_state st{};
  std::vector<int32_t> ptr, cols;
  std::vector<double> vals, xy;
};

saved_spd save(const tdvcg_spd *h) {
  saved_spd s;
  REQUIRE(tdvcg_spd_save(h, &s.st, nullptr, nullptr, nullptr, nullptr, nullptr) == TDVCG_OK);
  s.ptr.resize((size_t)s.st.np + 1);
  s.cols.resize((size_t)s.st.nnz);
  s.vals.resize(4 * (size_t)s.st.nnz);
  s.xy.resize(2 * (size_t)s.st.np);
  REQUIRE(tdvcg_spd_save(h, &s.st, s.ptr.data(), s.cols.data(), s.vals.data(), s.xy.data(),
                         nullptr) == TDVCG_OK);
  return s;
}
} // namespace

TEST_CASE("spd save and restore: the restored handle gives the same bits from there on",
          "[bridge][spd]") {
  // One handle solves 70 drifting systems (builds at solves 1, 33 and 65 by
  // the every-32 rule).  Saved after solve j and restored into a new
  // handle, the copy must give the bits of the original at every later
  // solve: after no solve (j = 0, nothing built), just after a build (1,
  // 33), just before one (32), between (47).  A new handle without the
  // restore gives other bits (the hierarchy changes CG's iterates at
  // round-off), so the comparison can fail.
  const int total = 70;
  std::vector<std::vector<double>> reference;
  network base(20);
  {
    network net = base;
    spd_ptr h(tdvcg_spd_alloc(nullptr));
    for (int t = 0; t < total; t++) {
      drift(net, t);
      std::vector<double> x(2 * net.np, 0.0);
      REQUIRE(net.solve(h.get(), 1e-6, 500, x.data(), nullptr, nullptr) == TDVCG_OK);
      reference.push_back(x);
    }
    CHECK(tdvcg_spd_setups(h.get()) == 3);
  }
  for (int j : {0, 1, 32, 33, 47}) {
    network net = base;
    spd_ptr h(tdvcg_spd_alloc(nullptr));
    for (int t = 0; t < j; t++) {
      drift(net, t);
      std::vector<double> x(2 * net.np, 0.0);
      REQUIRE(net.solve(h.get(), 1e-6, 500, x.data(), nullptr, nullptr) == TDVCG_OK);
    }
    const saved_spd s = save(h.get());
    CHECK(s.st.np == (j == 0 ? 0 : net.np));
    CHECK(s.st.setups == (j == 0 ? 0 : j <= 32 ? 1 : 2));
    CHECK(s.st.solves_since_setup == (j == 0 ? 0 : j <= 32 ? j : j - 32));
    spd_ptr copy(tdvcg_spd_alloc(nullptr)), bare(tdvcg_spd_alloc(nullptr));
    tdvcg_error err{};
    REQUIRE(tdvcg_spd_restore(copy.get(), &s.st, s.ptr.data(), s.cols.data(), s.vals.data(),
                              s.xy.data(), &err) == TDVCG_OK);
    CHECK(tdvcg_spd_setups(copy.get()) == s.st.setups);
    int differ = 0;
    for (int t = j; t < total; t++) {
      drift(net, t);
      std::vector<double> x(2 * net.np, 0.0), y(2 * net.np, 0.0);
      REQUIRE(net.solve(copy.get(), 1e-6, 500, x.data(), nullptr, nullptr) == TDVCG_OK);
      REQUIRE(net.solve(bare.get(), 1e-6, 500, y.data(), nullptr, nullptr) == TDVCG_OK);
      CHECK(x == reference[t]);
      differ += y != reference[t];
    }
    CHECK(tdvcg_spd_setups(copy.get()) == 3);
    if (j == 33 || j == 47) CHECK(differ > 0);
  }
}

TEST_CASE("spd restore keeps a stale mark, and refuses bad input", "[bridge][spd]") {
  // After a slow solve the saved state says stale: the restored handle
  // rebuilds at its next call, as the original does, and they agree.
  network net(24), shifted(24);
  for (int v = 0; v < shifted.np; v++) {
    shifted.diag(v)[0] += 10;
    shifted.diag(v)[3] += 10;
  }
  spd_ptr h(tdvcg_spd_alloc(nullptr)), copy(tdvcg_spd_alloc(nullptr));
  std::vector<double> x(2 * net.np, 0.0), y(2 * net.np, 0.0);
  REQUIRE(shifted.solve(h.get(), 1e-8, 500, x.data(), nullptr, nullptr) == TDVCG_OK);
  std::fill(x.begin(), x.end(), 0.0);
  REQUIRE(net.solve(h.get(), 1e-8, 500, x.data(), nullptr, nullptr) == TDVCG_OK);
  saved_spd s = save(h.get());
  CHECK(s.st.stale == 1);
  tdvcg_error err{};
  REQUIRE(tdvcg_spd_restore(copy.get(), &s.st, s.ptr.data(), s.cols.data(), s.vals.data(),
                            s.xy.data(), &err) == TDVCG_OK);
  std::fill(x.begin(), x.end(), 0.0);
  REQUIRE(net.solve(h.get(), 1e-8, 500, x.data(), nullptr, nullptr) == TDVCG_OK);
  REQUIRE(net.solve(copy.get(), 1e-8, 500, y.data(), nullptr, nullptr) == TDVCG_OK);
  CHECK(x == y);
  CHECK(tdvcg_spd_setups(h.get()) == 2);
  CHECK(tdvcg_spd_setups(copy.get()) == 2);
  // Bad input: the codes, and a handle that still solves afterwards.
  CHECK(tdvcg_spd_save(nullptr, &s.st, nullptr, nullptr, nullptr, nullptr, &err) == TDVCG_EINVAL);
  CHECK(tdvcg_spd_restore(copy.get(), nullptr, nullptr, nullptr, nullptr, nullptr, &err) ==
        TDVCG_EINVAL);
  CHECK(tdvcg_spd_restore(copy.get(), &s.st, nullptr, nullptr, nullptr, nullptr, &err) ==
        TDVCG_EINVAL);
  saved_spd bad = s;
  bad.st.nnz += 1;
  CHECK(tdvcg_spd_restore(copy.get(), &bad.st, bad.ptr.data(), bad.cols.data(),
                          bad.vals.data(), bad.xy.data(), &err) == TDVCG_EINVAL);
  bad = s;
  bad.vals[4 * 1 + 1] += 1e-9; // block (0, 1) no longer the transpose of (1, 0)
  CHECK(tdvcg_spd_restore(copy.get(), &bad.st, bad.ptr.data(), bad.cols.data(),
                          bad.vals.data(), bad.xy.data(), &err) == TDVCG_EINVAL);
  CHECK(std::string(err.msg).find("not symmetric") != std::string::npos);
  bad = s;
  bad.xy[5] = NAN;
  CHECK(tdvcg_spd_restore(copy.get(), &bad.st, bad.ptr.data(), bad.cols.data(),
                          bad.vals.data(), bad.xy.data(), &err) == TDVCG_EINVAL);
  std::fill(y.begin(), y.end(), 0.0);
  CHECK(net.solve(copy.get(), 1e-8, 500, y.data(), nullptr, nullptr) == TDVCG_OK);
}

TEST_CASE("spd: every status", "[bridge][spd]") {
  network net(24);
  const int n = 2 * net.np;
  spd_ptr h(tdvcg_spd_alloc(nullptr));
  std::vector<double> x(n, 0.0);
  tdvcg_error err{};
  SECTION("TDVCG_ENOCONV: too few iterations, x untouched") {
    CHECK(net.solve(h.get(), 1e-12, 1, x.data(), nullptr, &err) == TDVCG_ENOCONV);
    CHECK(err.code == TDVCG_ENOCONV);
    CHECK(std::string(err.msg).find("spd: residual") == 0);
    for (double v : x) CHECK(v == 0.0);
  }
  SECTION("TDVCG_EDEGENERATE: not positive definite") {
    network bad = net;
    bad.diag(7)[0] = -1.0;  // a diagonal block that is not positive definite
    CHECK(bad.solve(h.get(), 1e-6, 100, x.data(), nullptr, &err) == TDVCG_EDEGENERATE);
    CHECK(std::string(err.msg).find("diagonal block 7") != std::string::npos);
    // Positive diagonal blocks but an indefinite matrix: K - 0.5 I has the
    // rigid motions at eigenvalue -0.5.
    bad = net;
    for (int v = 0; v < bad.np; v++) {
      bad.diag(v)[0] -= 0.5;
      bad.diag(v)[3] -= 0.5;
    }
    CHECK(bad.solve(h.get(), 1e-6, 100, x.data(), nullptr, &err) == TDVCG_EDEGENERATE);
    CHECK(std::string(err.msg).find("not positive definite") != std::string::npos);
    for (double v : x) CHECK(v == 0.0);
    // The handle still works.
    REQUIRE(net.solve(h.get(), 1e-8, 500, x.data(), nullptr, &err) == TDVCG_OK);
  }
  SECTION("TDVCG_EINVAL, the handle unchanged") {
    REQUIRE(net.solve(h.get(), 1e-8, 500, x.data(), nullptr, &err) == TDVCG_OK);
    const int64_t setups = tdvcg_spd_setups(h.get());
    std::fill(x.begin(), x.end(), 0.0);
    CHECK(tdvcg_spd_solve(nullptr, net.np, net.ptr.data(), net.bcol.data(),
                          net.bval.data(), net.xy.data(), net.rhs.data(), x.data(),
                          1e-6, 10, nullptr, &err) == TDVCG_EINVAL);
    CHECK(tdvcg_spd_solve(h.get(), 0, net.ptr.data(), net.bcol.data(), net.bval.data(),
                          net.xy.data(), net.rhs.data(), x.data(), 1e-6, 10, nullptr,
                          &err) == TDVCG_EINVAL);
    CHECK(tdvcg_spd_solve(h.get(), net.np, net.ptr.data(), nullptr, net.bval.data(),
                          net.xy.data(), net.rhs.data(), x.data(), 1e-6, 10, nullptr,
                          &err) == TDVCG_EINVAL);
    CHECK(net.solve(h.get(), 1.0, 10, x.data(), nullptr, &err) == TDVCG_EINVAL);
    CHECK(net.solve(h.get(), 0.0, 10, x.data(), nullptr, &err) == TDVCG_EINVAL);
    CHECK(net.solve(h.get(), 1e-6, -1, x.data(), nullptr, &err) == TDVCG_EINVAL);
    CHECK(net.solve(h.get(), 1e-6, 10, nullptr, nullptr, &err) == TDVCG_EINVAL);
    network bad = net;
    bad.ptr[0] = 1;
    CHECK(bad.solve(h.get(), 1e-6, 10, x.data(), nullptr, &err) == TDVCG_EINVAL);
    bad = net;
    std::swap(bad.ptr[3], bad.ptr[4]);  // decreasing row_ptr
    CHECK(bad.solve(h.get(), 1e-6, 10, x.data(), nullptr, &err) == TDVCG_EINVAL);
    bad = net;
    bad.bcol[5] = net.np;  // outside the matrix
    CHECK(bad.solve(h.get(), 1e-6, 10, x.data(), nullptr, &err) == TDVCG_EINVAL);
    CHECK(std::string(err.msg).find("out of range or out of order") != std::string::npos);
    bad = net;
    std::swap(bad.bcol[net.ptr[9]], bad.bcol[net.ptr[9] + 1]);  // out of order
    CHECK(bad.solve(h.get(), 1e-6, 10, x.data(), nullptr, &err) == TDVCG_EINVAL);
    bad = net;  // row 5 without its diagonal block (its own mirror)
    {
      auto at = std::lower_bound(bad.bcol.begin() + bad.ptr[5],
                                 bad.bcol.begin() + bad.ptr[6], 5);
      const auto q = at - bad.bcol.begin();
      bad.bcol.erase(at);
      bad.bval.erase(bad.bval.begin() + 4 * q, bad.bval.begin() + 4 * q + 4);
      for (int i = 6; i <= bad.np; i++) bad.ptr[i]--;
    }
    CHECK(bad.solve(h.get(), 1e-6, 10, x.data(), nullptr, &err) == TDVCG_EINVAL);
    CHECK(std::string(err.msg).find("row 5 has no diagonal") != std::string::npos);
    bad = net;  // a block without its mirror: row 0 = (0, 1, 24, 25) gets
    REQUIRE(bad.bcol[1] == 1);  // (0, 2, 24, 25), still sorted
    REQUIRE(bad.bcol[2] > 2);
    bad.bcol[1] = 2;
    CHECK(bad.solve(h.get(), 1e-6, 10, x.data(), nullptr, &err) == TDVCG_EINVAL);
    CHECK(std::string(err.msg).find("not symmetric") != std::string::npos);
    bad = net;
    bad.bval[4 * 1 + 1] += 1e-12;  // block (0, 1) no longer the transpose of (1, 0)
    CHECK(bad.solve(h.get(), 1e-6, 10, x.data(), nullptr, &err) == TDVCG_EINVAL);
    CHECK(std::string(err.msg).find("not symmetric") != std::string::npos);
    bad = net;
    bad.bval[9] = NAN;
    CHECK(bad.solve(h.get(), 1e-6, 10, x.data(), nullptr, &err) == TDVCG_EINVAL);
    bad = net;
    bad.xy[3] = NAN;
    CHECK(bad.solve(h.get(), 1e-6, 10, x.data(), nullptr, &err) == TDVCG_EINVAL);
    bad = net;
    bad.rhs[2] = INFINITY;
    CHECK(bad.solve(h.get(), 1e-6, 10, x.data(), nullptr, &err) == TDVCG_EINVAL);
    x[0] = NAN;
    CHECK(net.solve(h.get(), 1e-6, 10, x.data(), nullptr, &err) == TDVCG_EINVAL);
    CHECK(err.code == TDVCG_EINVAL);
    // None of these touched the hierarchy: the next call reuses it and
    // gives the bits of a handle that never saw them.
    CHECK(tdvcg_spd_setups(h.get()) == setups);
    spd_ptr twin(tdvcg_spd_alloc(nullptr));
    std::vector<double> xt(n, 0.0);
    REQUIRE(net.solve(twin.get(), 1e-8, 500, xt.data(), nullptr, &err) == TDVCG_OK);
    std::fill(xt.begin(), xt.end(), 0.0);
    REQUIRE(net.solve(twin.get(), 1e-9, 500, xt.data(), nullptr, &err) == TDVCG_OK);
    std::fill(x.begin(), x.end(), 0.0);
    REQUIRE(net.solve(h.get(), 1e-9, 500, x.data(), nullptr, &err) == TDVCG_OK);
    CHECK(x == xt);
    CHECK(tdvcg_spd_setups(h.get()) == setups);
  }
  tdvcg_spd_free(nullptr);
}

TEST_CASE("geom table: the cached solver through the core's table", "[bridge][spd]") {
  tdv_geom g;
  tdv_geom_cgal(&g, TDV_PREDICATES_EXACT, TDV_CONSTRUCTIONS_DOUBLE);
  REQUIRE(g.spd_alloc != nullptr);
  REQUIRE(g.spd_free != nullptr);
  REQUIRE(g.spd_solve != nullptr);
  network net(24);
  tdv_err err{};
  tdv_spd *s = g.spd_alloc(&err);
  REQUIRE(s);
  std::vector<double> x(2 * net.np, 0.0);
  int32_t it = 0;
  CHECK(g.spd_solve(s, net.np, net.ptr.data(), net.bcol.data(), net.bval.data(),
                    net.xy.data(), net.rhs.data(), x.data(), 1e-8, 500, &it, &err) ==
        TDV_OK);
  CHECK(it > 0);
  // The bridge's codes arrive as the core's, the message kept.
  CHECK(g.spd_solve(s, net.np, net.ptr.data(), net.bcol.data(), net.bval.data(),
                    net.xy.data(), net.rhs.data(), x.data(), 1e-14, 1, &it, &err) ==
        TDV_ENOCONV);
  CHECK(std::string(err.msg).find("spd: residual") != std::string::npos);
  network bad = net;
  bad.diag(3)[3] = 0.0;
  CHECK(g.spd_solve(s, bad.np, bad.ptr.data(), bad.bcol.data(), bad.bval.data(),
                    bad.xy.data(), bad.rhs.data(), x.data(), 1e-8, 500, &it, &err) ==
        TDV_EDEGEN);
  CHECK(g.spd_solve(s, 0, net.ptr.data(), net.bcol.data(), net.bval.data(),
                    net.xy.data(), net.rhs.data(), x.data(), 1e-8, 500, &it, &err) ==
        TDV_EINVAL);
  // Save and restore through the table: the copy solves to the same bits.
  std::fill(x.begin(), x.end(), 0.0);
  REQUIRE(g.spd_solve(s, net.np, net.ptr.data(), net.bcol.data(), net.bval.data(),
                      net.xy.data(), net.rhs.data(), x.data(), 1e-8, 500, &it, &err) == TDV_OK);
  tdv_spd_state st{};
  REQUIRE(g.spd_save(s, &st, nullptr, nullptr, nullptr, nullptr, &err) == TDV_OK);
  CHECK(st.np == net.np);
  CHECK(st.setups == 2); // rebuilt after the failed solve above
  std::vector<int32_t> ptr((size_t)st.np + 1), cols((size_t)st.nnz);
  std::vector<double> vals(4 * (size_t)st.nnz), xy(2 * (size_t)st.np);
  REQUIRE(g.spd_save(s, &st, ptr.data(), cols.data(), vals.data(), xy.data(), &err) == TDV_OK);
  tdv_spd *copy = g.spd_alloc(&err);
  REQUIRE(g.spd_restore(copy, &st, ptr.data(), cols.data(), vals.data(), xy.data(), &err) ==
          TDV_OK);
  std::vector<double> y(2 * net.np, 0.0);
  std::fill(x.begin(), x.end(), 0.0);
  REQUIRE(g.spd_solve(s, net.np, net.ptr.data(), net.bcol.data(), net.bval.data(),
                      net.xy.data(), net.rhs.data(), x.data(), 1e-9, 500, &it, &err) == TDV_OK);
  REQUIRE(g.spd_solve(copy, net.np, net.ptr.data(), net.bcol.data(), net.bval.data(),
                      net.xy.data(), net.rhs.data(), y.data(), 1e-9, 500, &it, &err) == TDV_OK);
  CHECK(x == y);
  st.np = -1;
  CHECK(g.spd_restore(copy, &st, ptr.data(), cols.data(), vals.data(), xy.data(), &err) ==
        TDV_EINVAL);
  g.spd_free(copy);
  g.spd_free(s);
  g.spd_free(nullptr);
}

// The library solvers `tdv bench` weighs against the multigrid
// (tdvcg_spd_lib_*, spd_lib.cpp) on the same networks: each gives the
// Cholesky least squares' solution, the factorisations to round-off and
// the CG to its tolerance; the symbolic analysis is done once for a
// pattern and again only when the pattern changes.
TEST_CASE("spd_lib: ICCG, LDLT and CHOLMOD solve the network, analysing each pattern once",
          "[bridge][spd]") {
  network net(24);
  const int n = 2 * net.np;
  std::vector<double> xd(n);
  REQUIRE(tdvcg_lsq_solve(net.m, n, net.vals.size(), net.rows.data(), net.cols.data(),
                          net.vals.data(), net.b.data(), 1e-6, xd.data(), nullptr) == TDVCG_OK);
  const double scale = max_abs(xd);
  for (tdvcg_spd_lib_method m : {TDVCG_SPD_LIB_ICCG, TDVCG_SPD_LIB_LDLT, TDVCG_SPD_LIB_CHOLMOD}) {
    INFO("method " << (int)m);
    tdvcg_error err{};
    tdvcg_spd_lib *h = tdvcg_spd_lib_alloc(m, &err);
    REQUIRE(h);
    std::vector<double> x(n, 0.0);
    int32_t it = -1;
    auto solve = [&](network &nw) {
      return tdvcg_spd_lib_solve(h, nw.np, nw.ptr.data(), nw.bcol.data(), nw.bval.data(),
                                 nw.rhs.data(), x.data(), 1e-12, 5000, &it, &err);
    };
    REQUIRE(solve(net) == TDVCG_OK);
    for (int j = 0; j < n; j++) CHECK(x[j] == Approx(xd[j]).margin(1e-6 * scale));
    if (m == TDVCG_SPD_LIB_ICCG)
      CHECK(it > 0);
    else
      CHECK(it == 0);
    CHECK(tdvcg_spd_lib_analyses(h) == 1);
    // new values on the same pattern: refactorised, not analysed again
    network moved(24);
    drift(moved, 1);
    REQUIRE(solve(moved) == TDVCG_OK);
    CHECK(tdvcg_spd_lib_analyses(h) == 1);
    // another pattern (a smaller network): analysed again
    network small(12);
    x.assign(2 * small.np, 0.0);
    REQUIRE(solve(small) == TDVCG_OK);
    CHECK(tdvcg_spd_lib_analyses(h) == 2);
    // bad input leaves x alone
    std::vector<double> keep = x;
    CHECK(tdvcg_spd_lib_solve(h, small.np, small.ptr.data(), small.bcol.data(),
                              small.bval.data(), small.rhs.data(), x.data(), 1.5, 10, nullptr,
                              &err) == TDVCG_EINVAL);
    CHECK(x == keep);
    tdvcg_spd_lib_free(h);
  }
  tdvcg_error err{};
  // 3 lies within the enumeration's range of values (two bits) but is no method
  CHECK(tdvcg_spd_lib_alloc(static_cast<tdvcg_spd_lib_method>(3), &err) == nullptr);
  CHECK(err.code == TDVCG_EINVAL);
  tdvcg_spd_lib_free(nullptr);
  CHECK(tdvcg_spd_lib_analyses(nullptr) == 0);
}
