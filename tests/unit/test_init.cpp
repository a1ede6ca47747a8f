// test_init.cpp -- initial conditions: the perturbed lattice, the hard-disk
// packing by event-chain Monte Carlo, and the clean-up to one disk.
// PAPER: app:simulation_methods.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "mesh_fixtures.h"
extern "C" {
#include <gsl/gsl_rng.h>

#include "tdv/tdv_init.h"
#include "../../core_c/src/init/init_internal.h"
}

namespace {

tdv_init_opts lattice_opts(int nx, int ny, double noise, double shear) {
  tdv_init_opts o = tdv_init_opts_default();
  o.kind = TDV_INIT_LATTICE;
  o.nx = nx;
  o.ny = ny;
  o.lattice_noise = noise;
  o.shear = shear;
  return o;
}

tdvt::mesh_ptr build(const tdv_init_opts &o, unsigned long seed,
                     tdv_err *err = nullptr) {
  const tdv_geom geo = tdvt::exact_geom();
  tdvt::rng_ptr rng = tdvt::make_rng(seed);
  return tdvt::mesh_ptr(tdv_init_build(&o, &geo, rng.get(), err));
}

double mean_edge(const tdv_mesh *m) {
  double s = 0.0;
  for (tdv_idx e = 0; e < m->ne; ++e) s += tdv_mesh_edge_length(m, e);
  return s / m->ne;
}

// Corners of face f, counter-clockwise from face_he[f].
void corners(const tdv_mesh *m, tdv_idx f, double p[3][2]) {
  tdv_idx h = m->face_he[f];
  for (int k = 0; k < 3; ++k, h = m->he_next[h]) {
    p[k][0] = m->x[m->he_orig[h]];
    p[k][1] = m->y[m->he_orig[h]];
  }
}

double max_angle(const double p[3][2]) {
  double worst = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double *o = p[k], *a = p[(k + 1) % 3], *b = p[(k + 2) % 3];
    const double ux = a[0] - o[0], uy = a[1] - o[1], vx = b[0] - o[0], vy = b[1] - o[1];
    worst = std::max(worst, std::atan2(std::fabs(ux * vy - uy * vx), ux * vx + uy * vy));
  }
  return worst;
}

bool same_positions(const tdv_mesh *a, const tdv_mesh *b) {
  return a->nv == b->nv && a->nf == b->nf &&
         std::memcmp(a->x, b->x, sizeof(double) * a->nv) == 0 &&
         std::memcmp(a->y, b->y, sizeof(double) * a->nv) == 0;
}

const double kPi = std::acos(-1.0);

} // namespace

TEST_CASE("noiseless lattice: counts, orientation, no slivers, unit edges",
          "[unit][init]") {
  const int nx = 6, ny = 5;
  tdv_err err{};
  auto m = build(lattice_opts(nx, ny, 0.0, 0.0), 1, &err);
  REQUIRE(m);
  const tdv_geom geo = tdvt::exact_geom();
  REQUIRE(tdv_mesh_check(m.get(), &geo, &err) == TDV_OK);  // CCW, one disk
  // Every point is used; each strip between two rows of nx points holds
  // nx + nx - 2 triangles, so 2 (nx - 1)(ny - 1) in all.
  CHECK(m->nv == nx * ny);
  CHECK(m->nf == 2 * (nx - 1) * (ny - 1));
  // Euler on a disk: V - E + F = 1.
  CHECK(m->nv - m->ne + m->nf == 1);
  // All faces equilateral: no 120-degree hull sliver survived.
  for (tdv_idx f = 0; f < m->nf; ++f) {
    double p[3][2];
    corners(m.get(), f, p);
    CHECK(max_angle(p) < 150.0 * kPi / 180.0);
    CHECK(max_angle(p) == Approx(kPi / 3.0).epsilon(1e-12));
  }
  for (tdv_idx e = 0; e < m->ne; ++e)
    CHECK(tdv_mesh_edge_length(m.get(), e) == Approx(1.0).epsilon(1e-12));
  CHECK(std::fabs(mean_edge(m.get()) - 1.0) < 1e-12);
  // Centred: the mean vertex is the origin.
  double sx = 0.0, sy = 0.0;
  for (tdv_idx v = 0; v < m->nv; ++v) sx += m->x[v], sy += m->y[v];
  CHECK(std::fabs(sx / m->nv) < 1e-12);
  CHECK(std::fabs(sy / m->nv) < 1e-12);
}

TEST_CASE("the dropped triangles are exactly the Delaunay hull slivers",
          "[unit][init]") {
  // Delaunay of the bare nx x ny patch: the lattice triangles plus one
  // sliver per pair of consecutive even rows on the left (floor((ny-1)/2))
  // and per pair of consecutive odd rows on the right (floor(ny/2) - 1).
  const int nx = 6, ny = 5;
  const tdv_geom geo = tdvt::exact_geom();
  const tdvt::tri_list lat = tdvt::lattice(nx, ny, 1.0);
  std::vector<int32_t> tri(6 * nx * ny);
  size_t nt = 0;
  REQUIRE(geo.delaunay(nx * ny, lat.xy.data(), tri.data(), 2 * nx * ny, &nt,
                       nullptr) == TDV_OK);
  const size_t slivers = (ny - 1) / 2 + (ny / 2 - 1);
  CHECK(nt == size_t(2 * (nx - 1) * (ny - 1)) + slivers);
  auto m = build(lattice_opts(nx, ny, 0.0, 0.0), 1);
  REQUIRE(m);
  CHECK(size_t(m->nf) == nt - slivers);
}

TEST_CASE("sheared lattice: q of every triangle has the closed form",
          "[unit][init][analytic]") {
  // The map is A = diag(a, 1/a) with a^2 = 1 + s (then a scalar rescale).
  // Every lattice triangle is A applied to an equilateral one with edges
  // E_i, and sum_i E_i E_i^T = (3/2) L^2 I for an equilateral triangle, so
  // the edge tensor S = sum_i T_i T_i^T = (3/2) L^2 A A^T, proportional to
  // diag(1 + s, 1 / (1 + s)).  The hexanematic matrix obeys
  // Tfrak^T Tfrak = c A A^T likewise, so (eq:LTC_definition)
  //   q = (mu_max - mu_min) / (mu_max + mu_min)
  //     = ((1+s) - 1/(1+s)) / ((1+s) + 1/(1+s)) = ((1+s)^2 - 1) / ((1+s)^2 + 1),
  // with the major axis along x (phi = 0).  The paper's Diag(1+s/2, 1-s/2)
  // gives s / (1 + s^2/4); both are s + O(s^2).
  auto q_closed = [](double s) {
    const double g = (1.0 + s) * (1.0 + s);
    return (g - 1.0) / (g + 1.0);
  };
  for (double s : {0.3, 1e-4}) {
    auto m = build(lattice_opts(7, 6, 0.0, s), 1);
    REQUIRE(m);
    for (tdv_idx f = 0; f < m->nf; ++f) {
      double p[3][2], sxx = 0, sxy = 0, syy = 0;
      int horizontal = 0;
      corners(m.get(), f, p);
      for (int k = 0; k < 3; ++k) {
        const double tx = p[(k + 1) % 3][0] - p[k][0], ty = p[(k + 1) % 3][1] - p[k][1];
        sxx += tx * tx, sxy += tx * ty, syy += ty * ty;
        horizontal += std::fabs(ty) < 1e-12;
      }
      CHECK(horizontal == 1);  // every lattice triangle has one x-edge
      const double q = std::sqrt((sxx - syy) * (sxx - syy) + 4 * sxy * sxy) / (sxx + syy);
      // Absolute: at s = 1e-4, S_xx - S_yy cancels to 4 digits.
      CHECK(std::fabs(q - q_closed(s)) < 1e-12);
      CHECK(std::fabs(sxy) < 1e-12);
      CHECK(sxx > syy);  // phi = 0: stretched along x
    }
    if (s < 1e-3) CHECK(std::fabs(q_closed(s) - s) < s * s);  // first order
  }
  // The aspect ratio of the patch changes by exactly 1 + s.
  auto aspect = [](const tdv_mesh *m) {
    const double w = *std::max_element(m->x, m->x + m->nv) - *std::min_element(m->x, m->x + m->nv);
    const double h = *std::max_element(m->y, m->y + m->nv) - *std::min_element(m->y, m->y + m->nv);
    return w / h;
  };
  auto m0 = build(lattice_opts(7, 6, 0.0, 0.0), 1);
  auto m1 = build(lattice_opts(7, 6, 0.0, 0.3), 1);
  CHECK(aspect(m1.get()) / aspect(m0.get()) == Approx(1.3).epsilon(1e-12));
  CHECK(std::fabs(mean_edge(m1.get()) - 1.0) < 1e-12);
}

TEST_CASE("lattice noise: seeded, interior points only", "[unit][init]") {
  const int nx = 9, ny = 8;
  const tdv_init_opts o = lattice_opts(nx, ny, 0.1, 0.0);
  auto a = build(o, 42), b = build(o, 42), c = build(o, 43);
  REQUIRE(a);
  REQUIRE(b);
  REQUIRE(c);
  CHECK(same_positions(a.get(), b.get()));
  CHECK_FALSE(same_positions(a.get(), c.get()));
  const tdv_geom geo = tdvt::exact_geom();
  CHECK(tdv_mesh_check(a.get(), &geo, nullptr) == TDV_OK);
  CHECK(a->nv == nx * ny);
  CHECK(std::fabs(mean_edge(a.get()) - 1.0) < 1e-12);
  // The final map is a translation and a scale, the same for every point,
  // so unperturbed points of one row keep bit-identical y, and the first
  // points of the even rows bit-identical x; interior points do not.
  const tdv_mesh *m = a.get();
  auto id = [&](int i, int j) { return j * nx + i; };
  for (int j = 0; j < ny; ++j) {
    CHECK(m->y[id(0, j)] == m->y[id(nx - 1, j)]);
    for (int i = 1; i < nx - 1; ++i) {
      if (j == 0 || j == ny - 1) CHECK(m->y[id(i, j)] == m->y[id(0, j)]);
      else CHECK(m->y[id(i, j)] != m->y[id(0, j)]);
    }
    if (j % 2 == 0) CHECK(m->x[id(0, j)] == m->x[id(0, 0)]);
  }
  // The bottom row keeps equal spacing.
  const double dx = m->x[id(1, 0)] - m->x[id(0, 0)];
  for (int i = 1; i < nx; ++i)
    CHECK(m->x[id(i, 0)] - m->x[id(i - 1, 0)] == Approx(dx).epsilon(1e-12));
}

TEST_CASE("hard disks reach the packing fraction without overlaps, reproducibly",
          "[unit][init]") {
  const int nx = 20, ny = 20, n = nx * ny;
  for (double rho : {0.45, 0.7}) {
    std::vector<double> crystal(2 * n);
    double box[2], r = 0.0;
    REQUIRE(tdv_init_disks_crystal(nx, ny, rho, crystal.data(), box, &r, nullptr) == TDV_OK);
    // n pi r^2 / (box area) with r = sqrt(rho / (n pi)) and a unit box.
    CHECK(n * kPi * r * r / (box[0] * box[1]) == Approx(rho).epsilon(1e-12));
    CHECK(box[0] * box[1] == Approx(1.0).epsilon(1e-14));
    CHECK(box[1] / box[0] == Approx(std::sqrt(3.0) / 2.0 * ny / nx).epsilon(1e-14));
    double d0 = 0.0;
    REQUIRE(tdv_init_disks_min_distance(n, crystal.data(), box, &d0, nullptr) == TDV_OK);
    CHECK(d0 == Approx(box[0] / nx).epsilon(1e-12));  // triangular crystal
    tdv_idx chains = 0;
    double length = 0.0;
    tdv_init_disks_reference_chains(rho, &chains, &length);
    REQUIRE(chains == 300);
    REQUIRE(length == 200.0);
    // A third of the reference schedule (still 50 box lengths per disk)
    // for the mixing checks; seeds compared on 40 chains.
    std::vector<double> full = crystal, a = crystal, b = crystal, c = crystal;
    {
      tdvt::rng_ptr r0 = tdvt::make_rng(7), r1 = tdvt::make_rng(7), r2 = tdvt::make_rng(7),
                    r3 = tdvt::make_rng(8);
      REQUIRE(tdv_init_disks_ecmc(n, full.data(), box, r, chains / 3, length, r0.get(), nullptr) ==
              TDV_OK);
      REQUIRE(tdv_init_disks_ecmc(n, a.data(), box, r, 40, length, r1.get(), nullptr) == TDV_OK);
      REQUIRE(tdv_init_disks_ecmc(n, b.data(), box, r, 40, length, r2.get(), nullptr) == TDV_OK);
      REQUIRE(tdv_init_disks_ecmc(n, c.data(), box, r, 40, length, r3.get(), nullptr) == TDV_OK);
    }
    CHECK(std::memcmp(a.data(), b.data(), sizeof(double) * 2 * n) == 0);
    CHECK(std::memcmp(a.data(), c.data(), sizeof(double) * 2 * n) != 0);
    for (const auto *p : {&full, &a, &c}) {
      double dmin = 0.0;
      REQUIRE(tdv_init_disks_min_distance(n, p->data(), box, &dmin, nullptr) == TDV_OK);
      CHECK(dmin >= 2.0 * r - 1e-12);
      for (int i = 0; i < n; ++i) {  // inside the periodic box
        CHECK((*p)[2 * i] >= 0.0);
        CHECK((*p)[2 * i] < box[0]);
        CHECK((*p)[2 * i + 1] >= 0.0);
        CHECK((*p)[2 * i + 1] < box[1]);
      }
    }
    // The disks moved: mean minimum-image displacement from the crystal
    // well above a radius (each disk travels about 100 * 200 / 400 = 50
    // box lengths in all).
    double disp = 0.0;
    for (int i = 0; i < n; ++i) {
      double dx = std::fabs(full[2 * i] - crystal[2 * i]);
      double dy = std::fabs(full[2 * i + 1] - crystal[2 * i + 1]);
      dx = std::min(dx, box[0] - dx);
      dy = std::min(dy, box[1] - dy);
      disp += std::hypot(dx, dy) / n;
    }
    CHECK(disp > 2.0 * r);
  }
}

TEST_CASE("hard-disk mesh: one disk after clean-up, unit mean edge, seeded",
          "[unit][init]") {
  tdv_init_opts o = tdv_init_opts_default();
  o.kind = TDV_INIT_HARD_DISKS;
  o.nx = 20;
  o.ny = 20;
  o.shear = 0.2;
  o.n_chains = 40;  // the reference's 300 are exercised above
  const tdv_geom geo = tdvt::exact_geom();
  for (double rho : {0.45, 0.7}) {
    o.rho = rho;
    tdv_err err{};
    auto a = build(o, 11, &err);
    INFO(err.msg);
    REQUIRE(a);
    auto b = build(o, 11);
    REQUIRE(b);
    CHECK(tdv_mesh_check(a.get(), &geo, &err) == TDV_OK);  // one loop, CCW
    CHECK(a->nv - a->ne + a->nf == 1);
    CHECK(std::fabs(mean_edge(a.get()) - 1.0) < 1e-12);
    CHECK(same_positions(a.get(), b.get()));
    // The strip of 0.75 mean edges around the patch costs a fraction of
    // the 400 points; most remain.
    CHECK(a->nv > 200);
    CHECK(a->nv < 400);
  }
  auto c = build(o, 11), d = build(o, 12);
  REQUIRE(c);
  REQUIRE(d);
  CHECK_FALSE(same_positions(c.get(), d.get()));
}

TEST_CASE("clean-up: holes filled, pinches and small pieces removed",
          "[unit][init]") {
  const int nx = 12, ny = 10;
  const tdvt::tri_list lat = tdvt::lattice(nx, ny, 1.0);
  auto m = tdvt::build(lat);
  REQUIRE(m);
  const tdv_idx nf = m->nf;
  std::vector<unsigned char> keep(nf);
  auto centroid = [&](tdv_idx f, double c[2]) {
    double p[3][2];
    corners(m.get(), f, p);
    c[0] = (p[0][0] + p[1][0] + p[2][0]) / 3.0;
    c[1] = (p[0][1] + p[1][1] + p[2][1]) / 3.0;
  };
  auto around = [&](tdv_idx v, tdv_idx f) {  // face f has corner v
    tdv_idx h = m->face_he[f];
    for (int k = 0; k < 3; ++k, h = m->he_next[h])
      if (m->he_orig[h] == v) return true;
    return false;
  };
  SECTION("an annulus gets its hole back") {
    const double cx = 5.5, cy = 4.5 * std::sqrt(3.0) / 2.0;
    for (tdv_idx f = 0; f < nf; ++f) {
      double c[2];
      centroid(f, c);
      keep[f] = std::hypot(c[0] - cx, c[1] - cy) > 1.6;
    }
    REQUIRE(std::count(keep.begin(), keep.end(), 0) > 6);
    REQUIRE(tdvi_init_cleanup(m.get(), keep.data(), nullptr) == TDV_OK);
    CHECK(std::count(keep.begin(), keep.end(), 1) == nf);
  }
  SECTION("two hexagons touching at one vertex, and a dangling triangle") {
    // Hexagon fans around A = (3, 4) and B = (5, 4) (row 4, points 3 and
    // 5) share only the vertex M = (4, 4) between them: a pinch.  Both
    // fans at M have 2 faces, so the tie goes to the fan holding the
    // smaller face id; B's hexagon then keeps 4 faces in one piece and
    // A's 6 (or the other way round), and the larger piece stays.
    const tdv_idx A = 4 * nx + 3, B = 4 * nx + 5, far = 8 * nx + 10;
    tdv_idx lone = TDV_NONE;
    for (tdv_idx f = 0; f < nf; ++f) {
      keep[f] = around(A, f) || around(B, f);
      if (lone == TDV_NONE && around(far, f)) lone = f;
    }
    keep[lone] = 1;
    REQUIRE(std::count(keep.begin(), keep.end(), 1) == 13);
    REQUIRE(tdvi_init_cleanup(m.get(), keep.data(), nullptr) == TDV_OK);
    CHECK(std::count(keep.begin(), keep.end(), 1) == 6);
    CHECK(keep[lone] == 0);
    tdv_err err{};
    tdvt::mesh_ptr out(tdvi_init_finish(m.get(), keep.data(), &err));
    REQUIRE(out);
    CHECK(out->nv == 7);
    CHECK(out->nf == 6);
    const tdv_geom geo = tdvt::exact_geom();
    CHECK(tdv_mesh_check(out.get(), &geo, nullptr) == TDV_OK);
  }
  SECTION("two equal pieces: the one with the smaller face id stays") {
    const tdv_idx A = 2 * nx + 2, B = 6 * nx + 8;
    tdv_idx minA = nf, minB = nf;
    for (tdv_idx f = 0; f < nf; ++f) {
      keep[f] = around(A, f) || around(B, f);
      if (around(A, f)) minA = std::min(minA, f);
      if (around(B, f)) minB = std::min(minB, f);
    }
    REQUIRE(tdvi_init_cleanup(m.get(), keep.data(), nullptr) == TDV_OK);
    const tdv_idx winner = minA < minB ? A : B;
    for (tdv_idx f = 0; f < nf; ++f) CHECK(bool(keep[f]) == around(winner, f));
  }
  SECTION("nothing kept: TDV_EDEGEN") {
    std::fill(keep.begin(), keep.end(), 0);
    tdv_err err{};
    CHECK(tdvi_init_cleanup(m.get(), keep.data(), &err) == TDV_EDEGEN);
    CHECK(std::string(err.msg).find("init:") == 0);
  }
}

TEST_CASE("ECMC on a jammed line of touching disks: TDV_ENOCONV",
          "[unit][init]") {
  // 8 disks of radius 1/8 on a line of length 2 = 8 * 2r: every event along
  // +x has distance 2r - sqrt(4r^2) = 0 exactly, forever.  Along +y the lane
  // is empty (neighbours are exactly 2r away sideways, not closer).
  const int n = 8;
  const double box[2] = {2.0, 1.0}, r = 0.125;
  std::vector<double> xy;
  for (int i = 0; i < n; ++i) xy.insert(xy.end(), {0.25 * i, 0.5});
  tdvt::rng_ptr rng = tdvt::make_rng(3);
  tdv_err err{};
  CHECK(tdv_init_disks_ecmc(n, xy.data(), box, r, 64, 1.0, rng.get(), &err) == TDV_ENOCONV);
  CHECK(std::string(err.msg).find("stuck") != std::string::npos);
  double dmin = 0.0;
  REQUIRE(tdv_init_disks_min_distance(n, xy.data(), box, &dmin, nullptr) == TDV_OK);
  CHECK(dmin >= 2.0 * r - 1e-12);
}

TEST_CASE("initial-condition errors", "[unit][init]") {
  const tdv_geom geo = tdvt::exact_geom();
  tdvt::rng_ptr rng = tdvt::make_rng(1);
  tdv_err err{};
  auto refuse = [&](tdv_init_opts o, tdv_status want) {
    tdvt::mesh_ptr m(tdv_init_build(&o, &geo, rng.get(), &err));
    CHECK_FALSE(m);
    CHECK(err.code == want);
  };
  tdv_init_opts o = tdv_init_opts_default();
  CHECK(tdv_init_opts_check(&o, nullptr) == TDV_OK);
  // The reference's schedule switches at rho = 0.9.
  tdv_idx chains = 0;
  double length = 0.0;
  tdv_init_disks_reference_chains(0.9, &chains, &length);
  CHECK(chains == 50);
  CHECK(length == 20.0);
  tdv_init_disks_reference_chains(0.89, &chains, nullptr);
  CHECK(chains == 300);
  o.nx = 1;
  refuse(o, TDV_EINVAL);
  o = tdv_init_opts_default();
  o.shear = -1.0;
  refuse(o, TDV_EINVAL);
  o = tdv_init_opts_default();
  o.lattice_noise = -0.1;
  refuse(o, TDV_EINVAL);
  o = tdv_init_opts_default();
  o.kind = TDV_INIT_HARD_DISKS;
  o.rho = 0.95;  // above close packing pi / (2 sqrt 3) = 0.9069
  refuse(o, TDV_EINVAL);
  o.rho = 0.5;
  o.chain_length = NAN;
  refuse(o, TDV_EINVAL);
  o.chain_length = 1.0;
  o.n_chains = 2;
  o.nx = 6;
  o.ny = 6;
  o.strip = 100.0;  // wider than the patch: nothing survives
  refuse(o, TDV_EDEGEN);
  o.strip = -1.0;
  refuse(o, TDV_EINVAL);
  o.strip = 0.75;
  o.disk_noise = INFINITY;
  refuse(o, TDV_EINVAL);
  o.disk_noise = 0.075;
  o.kind = static_cast<tdv_init_kind>(7);
  CHECK(tdv_init_opts_check(&o, &err) == TDV_EINVAL);
  o.kind = TDV_INIT_HARD_DISKS;
  CHECK(tdv_init_hard_disks(&o, &geo, nullptr, &err) == nullptr);
  CHECK(err.code == TDV_EINVAL);
  CHECK(tdv_init_lattice(&o, nullptr, rng.get(), &err) == nullptr);
  CHECK(err.code == TDV_EINVAL);

  std::vector<double> xy(2 * 36);
  double box[2], r;
  CHECK(tdv_init_disks_crystal(6, 6, 0.95, xy.data(), box, &r, &err) == TDV_EINVAL);
  CHECK(tdv_init_disks_crystal(0, 6, 0.5, xy.data(), box, &r, &err) == TDV_EINVAL);
  // Odd ny: two unshifted rows meet across the seam, (sqrt 3 / 2) dx
  // apart; 2r > that for rho > (3/4) pi / (2 sqrt 3) = 0.680.
  CHECK(tdv_init_disks_crystal(6, 5, 0.7, xy.data(), box, &r, &err) == TDV_EINVAL);
  CHECK(tdv_init_disks_crystal(6, 5, 0.65, xy.data(), box, &r, &err) == TDV_OK);
  CHECK(tdv_init_disks_ecmc(36, xy.data(), box, 0.3, 1, 1.0, rng.get(), &err) == TDV_EINVAL);
  CHECK(tdv_init_disks_ecmc(36, xy.data(), box, r, -1, 1.0, rng.get(), &err) == TDV_EINVAL);
  double d;
  CHECK(tdv_init_disks_min_distance(1, xy.data(), box, &d, &err) == TDV_EINVAL);
}
