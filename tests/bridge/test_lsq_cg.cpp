// test_lsq_cg.cpp -- the multigrid-preconditioned CG least squares of the
// bridge (tdvcg_lsq_cg): agreement with the Cholesky solve, iteration
// counts independent of the mesh size, the initial guess, every status.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "tdvcg/tdvcg.h"

namespace {
double wobble(int k) {  // deterministic numbers in [-1, 1]
  double v = k * 0.6180339887498949;
  return 2.0 * (v - std::floor(v)) - 1.0;
}

// A spring network on a k x k triangular lattice with perturbed points:
// one row per edge (i, j), u . (t_i - t_j) with u the unit edge vector (the
// Jacobian of edge lengths, as the flattening builds it), b random.
struct network {
  int np = 0, m = 0;
  std::vector<double> xy, vals, b;
  std::vector<int32_t> rows, cols;
  explicit network(int k) {
    np = k * k;
    for (int j = 0; j < k; j++)
      for (int i = 0; i < k; i++) {
        xy.push_back(i + 0.5 * (j % 2) + 0.2 * wobble(2 * (j * k + i)));
        xy.push_back(j * std::sqrt(3.0) / 2 + 0.2 * wobble(2 * (j * k + i) + 1));
      }
    auto edge = [&](int a, int c) {
      double dx = xy[2 * a] - xy[2 * c], dy = xy[2 * a + 1] - xy[2 * c + 1];
      double l = std::hypot(dx, dy);
      const int32_t cs[4] = {2 * a, 2 * a + 1, 2 * c, 2 * c + 1};
      const double vs[4] = {dx / l, dy / l, -dx / l, -dy / l};
      for (int q = 0; q < 4; q++) {
        rows.push_back(m);
        cols.push_back(cs[q]);
        vals.push_back(vs[q]);
      }
      b.push_back(0.01 * wobble(m + 7));
      m++;
    };
    for (int j = 0; j < k; j++)
      for (int i = 0; i < k; i++) {
        int v = j * k + i;
        if (i + 1 < k) edge(v, v + 1);
        if (j + 1 < k) edge(v, v + k);
        int diag = j % 2 == 0 ? v + k + 1 : v + k - 1;
        if (j + 1 < k && (j % 2 == 0 ? i + 1 < k : i > 0)) edge(v, diag);
      }
  }
  tdvcg_status cg(double damping, double rtol, int32_t max_iter, double *x,
                  int32_t *it, tdvcg_error *err) const {
    return tdvcg_lsq_cg(m, np, xy.data(), vals.size(), rows.data(), cols.data(),
                        vals.data(), b.data(), damping, rtol, max_iter, x, it, err);
  }
};
} // namespace

TEST_CASE("lsq_cg agrees with the Cholesky solve; iterations do not grow with size",
          "[bridge][lsq_cg]") {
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
    REQUIRE(net.cg(1e-6, 1e-12, 500, xc.data(), &its[s], &err) == TDVCG_OK);
    double scale = 0;
    for (double v : xd) scale = std::fmax(scale, std::fabs(v));
    for (int j = 0; j < n; j++) CHECK(xc[j] == Approx(xd[j]).margin(1e-6 * scale));
  }
  // A multigrid-preconditioned CG needs about as many iterations on four
  // times the unknowns (plain CG would need about twice as many).
  CHECK(its[0] > 1);
  CHECK(its[1] <= its[0] + 6);
}

TEST_CASE("lsq_cg starts from the guess: the solution costs no iteration",
          "[bridge][lsq_cg]") {
  network net(24);
  const int n = 2 * net.np;
  std::vector<double> x(n, 0.0);
  int32_t it = -1;
  REQUIRE(net.cg(1e-6, 1e-10, 500, x.data(), &it, nullptr) == TDVCG_OK);
  std::vector<double> x0 = x;
  REQUIRE(net.cg(1e-6, 1e-8, 500, x.data(), &it, nullptr) == TDVCG_OK);
  CHECK(it == 0);
  for (int j = 0; j < n; j++) CHECK(x[j] == x0[j]);
}

TEST_CASE("lsq_cg: every status", "[bridge][lsq_cg]") {
  network net(24);
  const int n = 2 * net.np;
  std::vector<double> x(n, 0.0);
  tdvcg_error err{};
  SECTION("TDVCG_ENOCONV: too few iterations, x untouched") {
    CHECK(net.cg(1e-6, 1e-12, 1, x.data(), nullptr, &err) == TDVCG_ENOCONV);
    CHECK(std::string(err.msg).find("lsq_cg: residual") == 0);
    for (double v : x) CHECK(v == 0.0);
  }
  SECTION("TDVCG_EINVAL") {
    CHECK(net.cg(0.0, 1e-6, 10, x.data(), nullptr, &err) == TDVCG_EINVAL);
    CHECK(net.cg(1e-6, 1.0, 10, x.data(), nullptr, &err) == TDVCG_EINVAL);
    CHECK(net.cg(1e-6, 1e-6, -1, x.data(), nullptr, &err) == TDVCG_EINVAL);
    CHECK(net.cg(1e-6, 1e-6, 10, nullptr, nullptr, &err) == TDVCG_EINVAL);
    CHECK(tdvcg_lsq_cg(net.m, 0, net.xy.data(), 0, nullptr, nullptr, nullptr,
                       net.b.data(), 1e-6, 1e-6, 10, x.data(), nullptr, &err) ==
          TDVCG_EINVAL);
    network bad = net;
    bad.cols[5] = n;  // outside the matrix
    CHECK(bad.cg(1e-6, 1e-6, 10, x.data(), nullptr, &err) == TDVCG_EINVAL);
    CHECK(std::string(err.msg).find("outside") != std::string::npos);
    bad = net;
    bad.xy[3] = NAN;
    CHECK(bad.cg(1e-6, 1e-6, 10, x.data(), nullptr, &err) == TDVCG_EINVAL);
    bad = net;
    bad.b[2] = INFINITY;
    CHECK(bad.cg(1e-6, 1e-6, 10, x.data(), nullptr, &err) == TDVCG_EINVAL);
    bad = net;
    bad.vals[9] = NAN;
    CHECK(bad.cg(1e-6, 1e-6, 10, x.data(), nullptr, &err) == TDVCG_EINVAL);
    x[0] = NAN;
    CHECK(net.cg(1e-6, 1e-6, 10, x.data(), nullptr, &err) == TDVCG_EINVAL);
  }
}
