// The elastic model's cell vertices (tdv_elastic.h): energy, gradient and
// Hessian against finite differences, the Voronoi limit, isogonal
// invariance of the angle penalty, the regular lattice and its isogonal
// elongation, the isogonal strain, the warm start after a flip.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

extern "C" {
#include "tdv/tdv_elastic.h"
#include "tdv/tdv_voronoi.h"
}
#include "mesh_fixtures.h"
#include "owners.h"

namespace {

const double kPi = std::acos(-1.0);

struct ws_deleter {
  void operator()(tdv_elastic_ws *w) const { tdv_elastic_ws_free(w); }
};
using ws_ptr = std::unique_ptr<tdv_elastic_ws, ws_deleter>;

// A lattice patch of nx x ny unit edges with Gaussian noise on the tension
// vertices (seeded), its ring and its circumcentres.
struct patch {
  tdvt::mesh_ptr m;
  std::vector<unsigned char> ring;
  std::vector<double> cc;
  ws_ptr ws;
};

patch make_patch(int nx, int ny, double noise, unsigned seed) {
  patch p;
  tdvt::tri_list t = tdvt::lattice(nx, ny, 1.0);
  std::mt19937 gen(seed);
  std::normal_distribution<double> g(0.0, noise);
  for (double &c : t.xy) c += noise > 0 ? g(gen) : 0.0;
  p.m = tdvt::build(t);
  REQUIRE(p.m);
  p.ring = tdvt::ring_of(p.m.get());
  tdv_geom geo = tdvt::exact_geom();
  p.cc.assign(2 * p.m->nf, 0.0);
  tdv_err err{};
  REQUIRE(tdv_voronoi_vertices(p.m.get(), &geo, p.cc.data(), &err) == TDV_OK);
  p.ws.reset(tdv_elastic_ws_alloc(p.m.get(), &err));
  REQUIRE(p.ws);
  return p;
}

// 1 for the faces whose cell vertex is an unknown (a face with an interior
// vertex), the others held (tdv_elastic.h).
std::vector<int> free_faces(const tdv_mesh *m) {
  std::vector<int> fr(m->nf, 0);
  for (tdv_idx f = 0; f < m->nf; f++) {
    tdv_idx h = m->face_he[f];
    for (int k = 0; k < 3; k++, h = m->he_next[h])
      fr[f] |= !tdv_mesh_vertex_boundary(m, m->he_orig[h]);
  }
  return fr;
}

// A random direction on the free faces' coordinates (unit max norm).
std::vector<double> direction(const tdv_mesh *m, std::mt19937 &gen) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::vector<int> fr = free_faces(m);
  std::vector<double> v(2 * m->nf, 0.0);
  for (tdv_idx f = 0; f < m->nf; f++)
    if (fr[f]) v[2 * f] = u(gen), v[2 * f + 1] = u(gen);
  return v;
}

double energy(patch &p, const tdv_elastic_problem &pr, const std::vector<double> &r) {
  double E = 0;
  tdv_err err{};
  REQUIRE(tdv_elastic_energy(p.ws.get(), &pr, r.data(), &E, nullptr, &err) == TDV_OK);
  return E;
}

std::vector<double> gradient(patch &p, const tdv_elastic_problem &pr, const std::vector<double> &r) {
  double E = 0;
  std::vector<double> g(r.size());
  tdv_err err{};
  REQUIRE(tdv_elastic_energy(p.ws.get(), &pr, r.data(), &E, g.data(), &err) == TDV_OK);
  return g;
}

double dot(const std::vector<double> &a, const std::vector<double> &b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); i++) s += a[i] * b[i];
  return s;
}

std::vector<double> axpy(const std::vector<double> &x, double a, const std::vector<double> &v) {
  std::vector<double> y(x);
  for (size_t i = 0; i < y.size(); i++) y[i] += a * v[i];
  return y;
}

// Central differences of E and of its gradient along v against the
// gradient and the Newton Hessian; the model against the Newton Hessian.
// Central differences err by h^2 E'''/6 and by round-off eps E / h: with
// h = 1e-6 times the smallest interface both stay below 1e-6 of the
// derivative for interfaces down to eps1, hence the tolerances.
void check_derivatives(patch &p, const tdv_elastic_problem &pr, const std::vector<double> &r,
                       double h, unsigned seed) {
  std::mt19937 gen(seed);
  tdv_err err{};
  for (int trial = 0; trial < 3; trial++) {
    const std::vector<double> v = direction(p.m.get(), gen), w = direction(p.m.get(), gen);
    const std::vector<double> g = gradient(p, pr, r);
    const double fd = (energy(p, pr, axpy(r, h, v)) - energy(p, pr, axpy(r, -h, v))) / (2 * h);
    INFO("trial " << trial);
    CHECK(dot(g, v) == Approx(fd).epsilon(1e-6).margin(1e-9));
    // d/dh of grad(r + h v) . w = w^T H v
    const double fdh =
        (dot(gradient(p, pr, axpy(r, h, v)), w) - dot(gradient(p, pr, axpy(r, -h, v)), w)) / (2 * h);
    std::vector<double> Hv(r.size()), Mv(r.size()), Mw(r.size());
    REQUIRE(tdv_elastic_hessian_apply(p.ws.get(), &pr, r.data(), 1, v.data(), Hv.data(), &err) ==
            TDV_OK);
    REQUIRE(tdv_elastic_hessian_apply(p.ws.get(), &pr, r.data(), 0, v.data(), Mv.data(), &err) ==
            TDV_OK);
    REQUIRE(tdv_elastic_hessian_apply(p.ws.get(), &pr, r.data(), 0, w.data(), Mw.data(), &err) ==
            TDV_OK);
    CHECK(dot(w, Hv) == Approx(fdh).epsilon(1e-5).margin(1e-6 * std::sqrt(dot(Hv, Hv))));
    // The model is symmetric, positive semidefinite, and dominates the
    // Newton Hessian (it drops only negative parts).
    CHECK(dot(w, Mv) == Approx(dot(v, Mw)).epsilon(1e-12));
    CHECK(dot(v, Mv) >= 0.0);
    std::vector<double> Hv2(r.size());
    REQUIRE(tdv_elastic_hessian_apply(p.ws.get(), &pr, r.data(), 1, v.data(), Hv2.data(), &err) ==
            TDV_OK);
    CHECK(dot(v, Mv) >= dot(v, Hv2) - 1e-12 * std::fabs(dot(v, Mv)));
  }
}

} // namespace

TEST_CASE("elastic: gradient and Hessian against finite differences", "[unit][elastic]") {
  patch p = make_patch(8, 9, 0.12, 3);
  tdv_elastic_opts o = tdv_elastic_opts_default();
  o.iso = 0.25;
  o.iso_angle = 0.4;
  std::mt19937 gen(11);
  std::normal_distribution<double> g(0.0, 0.06);
  std::vector<double> r(p.cc);
  for (double &c : r) c += g(gen);
  std::vector<double> pins(2 * p.m->nv);
  tdv_idx npinned = 0;
  tdv_elastic_pin(p.m.get(), p.cc.data(), pins.data(), &npinned);
  REQUIRE(npinned > 10);
  const std::vector<int> fr = free_faces(p.m.get());

  SECTION("random cells, free patch") {
    tdv_elastic_problem pr = {p.m.get(), p.ring.data(), nullptr, &o};
    check_derivatives(p, pr, r, 1e-6, 1);
  }
  SECTION("pinned and slip walls") {
    o.walls = TDV_WALLS_PINNED;
    tdv_elastic_problem pr = {p.m.get(), p.ring.data(), pins.data(), &o};
    check_derivatives(p, pr, r, 1e-6, 2);
    o.walls = TDV_WALLS_SLIP_Y;
    o.wall_position = 2.0; // rows beyond |y| = 2 feel the walls
    check_derivatives(p, pr, r, 1e-6, 3);
  }
  SECTION("interfaces of the size of the mollifiers") {
    // Three interfaces shortened to about eps1 = eps0 = 1e-3 (one nearly
    // reversed): the mollified terms at their stiffest; h scaled down.
    tdv_elastic_problem pr = {p.m.get(), p.ring.data(), nullptr, &o};
    int done = 0;
    for (tdv_idx e = 0; e < p.m->ne && done < 3; e++) {
      const tdv_idx f = p.m->he_face[2 * e], k = p.m->he_face[2 * e + 1];
      if (f == TDV_NONE || k == TDV_NONE || !fr[f] || !fr[k] || e % 7) continue;
      const double s = done == 2 ? -1.0 : 1.0;
      r[2 * k] = r[2 * f] + s * 7e-4;
      r[2 * k + 1] = r[2 * f + 1] + 5e-4;
      done++;
    }
    REQUIRE(done == 3);
    check_derivatives(p, pr, r, 1e-9, 4);
  }
  SECTION("the residuals are the energy's sum of squares") {
    tdv_elastic_problem pr = {p.m.get(), p.ring.data(), nullptr, &o};
    std::vector<double> res(8 * p.m->nf + 4 * p.m->ne);
    size_t n = 0;
    tdv_idx nc = 0;
    tdv_err err{};
    REQUIRE(tdv_elastic_residuals(p.ws.get(), &pr, r.data(), res.data(), res.size(), &n, &nc,
                                  &err) == TDV_OK);
    double sum = 0;
    for (size_t k = 0; k < n; k++) sum += res[k] * res[k];
    CHECK(sum / nc == Approx(energy(p, pr, r)).epsilon(1e-14));
    CHECK(tdv_elastic_residuals(p.ws.get(), &pr, r.data(), res.data(), 3, &n, &nc, &err) ==
          TDV_ERANGE);
  }
}

TEST_CASE("elastic: the Voronoi limit", "[unit][elastic]") {
  patch p = make_patch(10, 10, 0.12, 5);
  tdv_geom geo = tdvt::exact_geom();
  tdv_err err{};
  tdv_elastic_opts o = tdv_elastic_opts_default();

  SECTION("shape term off: the circumcentres zero the angle penalty and stay") {
    // With mu = lambda = 0 only the angle penalty is left.  At the
    // circumcentres every e is t (Delaunay mesh, no bowtie), so it is 0 but
    // for the mollifier: Lambda (1 - |u| / sqrt(|u|^2 + eps1^2)), whose
    // pull lengthens the interfaces along isogonal modes.  With eps1 =
    // 1e-12 that pull is ~1e-21, so a solve from the circumcentres must
    // end within the solver's tolerance of them.
    o.mu = o.lambda = 0;
    o.eps_angle = 1e-12;
    tdv_elastic_problem pr = {p.m.get(), p.ring.data(), nullptr, &o};
    CHECK(energy(p, pr, p.cc) < 1e-9);
    std::vector<double> r(p.cc);
    tdv_elastic_report rep{};
    REQUIRE(tdv_elastic_solve(p.ws.get(), &pr, &geo, r.data(), &rep, &err) == TDV_OK);
    double moved = 0;
    for (size_t i = 0; i < r.size(); i++) moved = std::max(moved, std::fabs(r[i] - p.cc[i]));
    CHECK(moved <= o.tol);
  }

  SECTION("Lambda large: force balance approaches as 1 / Lambda") {
    // At the minimum the shape forces, of order mu, balance Lambda |e - t|,
    // so the largest misalignment of an interface falls as 1 / Lambda:
    // tenfold per decade of Lambda.  The cells tend to a force-balanced
    // tiling, the Voronoi tiling up to isogonal modes (measured below).
    double prev = 0;
    for (double L : {1e2, 1e3, 1e4}) {
      o.angle_penalty = L;
      tdv_elastic_problem pr = {p.m.get(), p.ring.data(), nullptr, &o};
      std::vector<double> r(p.cc);
      REQUIRE(tdv_elastic_solve(p.ws.get(), &pr, &geo, r.data(), nullptr, &err) == TDV_OK);
      double worst = 0;
      for (tdv_idx e = 0; e < p.m->ne; e++) {
        const tdv_idx a = p.m->he_orig[2 * e], b = p.m->he_orig[2 * e + 1];
        if (!tdv_mesh_edge_interior(p.m.get(), e) ||
            (tdv_mesh_vertex_boundary(p.m.get(), a) && tdv_mesh_vertex_boundary(p.m.get(), b)))
          continue;
        const tdv_idx f = p.m->he_face[2 * e], k = p.m->he_face[2 * e + 1];
        const double ux = r[2 * k] - r[2 * f], uy = r[2 * k + 1] - r[2 * f + 1];
        const double dx = p.m->x[b] - p.m->x[a], dy = p.m->y[b] - p.m->y[a];
        // sine of the angle between u and t = (dy, -dx)
        worst = std::max(worst, std::fabs(ux * (-dx) - uy * dy) / std::hypot(ux, uy) /
                                    std::hypot(dx, dy));
      }
      INFO("Lambda " << L << ": largest misalignment " << worst);
      if (prev > 0) CHECK(prev / worst == Approx(10).epsilon(0.3));
      prev = worst;
    }
  }
}

TEST_CASE("elastic: a solve fixes the translation gauge of its null mode", "[unit][elastic]") {
  // Without walls E is exactly invariant under a common translation of the
  // free cell vertices (with slip walls along x): a solve ends with their
  // mean at their faces' circumcentres' mean along those directions, so a
  // warm start translated by 10^6 (an ulp of 10^6 is 1.2e-10, enough
  // digits left) gives the untranslated solution within the tolerance,
  // and round-off cannot carry the cells away step after step (a reduced
  // Fig. 6 run's went 10^12 away in 450 steps before this).
  patch p = make_patch(9, 8, 0.12, 3);
  tdv_geom geo = tdvt::exact_geom();
  tdv_err err{};
  const std::vector<int> fr = free_faces(p.m.get());
  for (int walls : {TDV_WALLS_NONE, TDV_WALLS_SLIP_Y}) {
    INFO("walls " << walls);
    tdv_elastic_opts o = tdv_elastic_opts_default();
    o.iso = 0.3;
    o.walls = walls;
    o.wall_position = 2.0;
    tdv_elastic_problem pr = {p.m.get(), p.ring.data(), nullptr, &o};
    std::vector<double> a(p.cc), b(p.cc);
    REQUIRE(tdv_elastic_solve(p.ws.get(), &pr, &geo, a.data(), nullptr, &err) == TDV_OK);
    double mean[2] = {0, 0};
    int n = 0;
    for (tdv_idx f = 0; f < p.m->nf; f++)
      if (fr[f]) {
        mean[0] += a[2 * f] - p.cc[2 * f];
        mean[1] += a[2 * f + 1] - p.cc[2 * f + 1];
        n++;
      }
    CHECK(std::fabs(mean[0] / n) < 1e-12);
    if (walls == TDV_WALLS_NONE) CHECK(std::fabs(mean[1] / n) < 1e-12);
    for (tdv_idx f = 0; f < p.m->nf; f++)
      if (fr[f]) {
        b[2 * f] += 1e6;
        if (walls == TDV_WALLS_NONE) b[2 * f + 1] -= 1e6;
      }
    REQUIRE(tdv_elastic_solve(p.ws.get(), &pr, &geo, b.data(), nullptr, &err) == TDV_OK);
    double worst = 0;
    for (size_t i = 0; i < a.size(); i++) worst = std::max(worst, std::fabs(a[i] - b[i]));
    CHECK(worst < 10 * o.tol);
  }
}

TEST_CASE("elastic: an isogonal displacement leaves the angle penalty unchanged",
          "[unit][elastic]") {
  // Every cell vertex moved by sum over its face's corners i of
  // theta_i R(-pi/2) t_opp,i / A (t_opp,i the edge opposite i, counter-
  // clockwise; A the face area): the linearised power-diagram move of
  // weights 4 theta_i, which keeps each interface perpendicular to its
  // tension edge.  From the Voronoi tiling (e = t on every interface, the
  // mollifier off at 1e-12) the penalty stays 0 to round-off; a random
  // displacement of the same size raises it by Lambda |dx|^2 / l^2.
  patch p = make_patch(9, 9, 0.1, 8);
  tdv_elastic_opts o = tdv_elastic_opts_default();
  o.mu = o.lambda = 0;
  o.eps_angle = 1e-12;
  tdv_elastic_problem pr = {p.m.get(), p.ring.data(), nullptr, &o};
  std::mt19937 gen(2);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  std::vector<double> theta(p.m->nv);
  for (double &t : theta) t = u(gen);
  std::vector<double> iso(p.cc), rnd(p.cc);
  double size = 0;
  for (tdv_idx f = 0; f < p.m->nf; f++) {
    tdv_idx h = p.m->face_he[f];
    tdv_idx v[3];
    for (int k = 0; k < 3; k++, h = p.m->he_next[h]) v[k] = p.m->he_orig[h];
    const double A = 0.5 * ((p.m->x[v[1]] - p.m->x[v[0]]) * (p.m->y[v[2]] - p.m->y[v[0]]) -
                            (p.m->y[v[1]] - p.m->y[v[0]]) * (p.m->x[v[2]] - p.m->x[v[0]]));
    for (int k = 0; k < 3; k++) {
      const tdv_idx j = v[(k + 1) % 3], l = v[(k + 2) % 3];
      const double ox = p.m->x[l] - p.m->x[j], oy = p.m->y[l] - p.m->y[j];
      // R(-pi/2) (ox, oy) = (oy, -ox)
      iso[2 * f] += theta[v[k]] * oy / A;
      iso[2 * f + 1] += theta[v[k]] * -ox / A;
    }
    size = std::max(size, std::hypot(iso[2 * f] - p.cc[2 * f], iso[2 * f + 1] - p.cc[2 * f + 1]));
  }
  REQUIRE(size > 0.01);
  std::uniform_real_distribution<double> d(-size, size);
  for (double &c : rnd) c += d(gen) / std::sqrt(2.0);
  const double E0 = energy(p, pr, p.cc), Eiso = energy(p, pr, iso), Ernd = energy(p, pr, rnd);
  INFO("E Voronoi " << E0 << ", isogonal " << Eiso << ", random " << Ernd);
  CHECK(std::fabs(Eiso - E0) < 1e-9);
  CHECK(Ernd > 1e-2);
}

TEST_CASE("elastic: a regular lattice, and its isogonal elongation", "[unit][elastic]") {
  // Regular lattice, iso = 0: S = S0 = sqrt(3) I and e = t at the
  // circumcentres, so they are the minimum but for the mollifiers, which
  // dilate the tiling uniformly: with s the dilation, E = 18 s^2 (mu =
  // lambda = 1) + Lambda eps1^2 / (2 l^2) (1 - 2 s) + O(eps0^2 s) per cell,
  // l = 1/sqrt(3), so s = Lambda eps1^2 / (36 l^2) = 8.3e-5 and cell
  // vertices move about s times their distance from the patch centre; the
  // cells at the boundary have moduli down to 0.2 x 2 = 0.4 (ring and
  // boundary factors), which raises the dilation there by up to 1 / 0.4.
  //
  // iso > 0: S0 = sqrt(3) R diag(1 - iso, 1 + iso) R^T is the shape tensor
  // of the hexagon with sides (1 + 2 iso)/sqrt(3) perpendicular to the
  // tension edges along R e_x and (1 - iso)/sqrt(3) on the other four;
  // those hexagons tile with the lattice vectors U e_k, U =
  // R diag(1 - iso, 1 + iso) R^T = S0 / sqrt(3), with every interface
  // perpendicular to its tension edge (an isogonal mode).  So the minimum
  // has S = S0 and zero angle penalty, the cell centroids are U t_i, and
  // the isogonal strain is (u1 - u2)/(u1 + u2) = iso along R e_y.
  patch p = make_patch(13, 13, 0.0, 1);
  tdv_geom geo = tdvt::exact_geom();
  tdv_err err{};
  double cx = 0, cy = 0;
  for (tdv_idx v = 0; v < p.m->nv; v++) cx += p.m->x[v] / p.m->nv, cy += p.m->y[v] / p.m->nv;
  std::vector<double> cent(2 * p.m->nv);
  struct expect {
    double iso, angle;
  } cases[] = {{0.0, 0.0}, {0.2, 0.0}, {0.333, 0.0}, {0.4, 0.0}, {0.2, 0.5}};
  for (const expect &c : cases) {
    INFO("iso " << c.iso << ", iso_angle " << c.angle);
    tdv_elastic_opts o = tdv_elastic_opts_default();
    o.iso = c.iso;
    o.iso_angle = c.angle;
    tdv_elastic_problem pr = {p.m.get(), p.ring.data(), nullptr, &o};
    std::vector<double> r(p.cc);
    tdv_elastic_report rep{};
    REQUIRE(tdv_elastic_solve(p.ws.get(), &pr, &geo, r.data(), &rep, &err) == TDV_OK);
    CHECK(tdv_elastic_bowties(p.m.get(), r.data(), &geo) == 0);
    double strain = -1, axis = -1;
    tdv_elastic_iso_strain(p.m.get(), r.data(), cent.data(), &strain, &axis);
    if (c.iso == 0.0) {
      const double s = o.angle_penalty * 1e-6 * 3.0 / 36.0;
      double worst = 0;
      for (tdv_idx f = 0; f < p.m->nf; f++) {
        const double d = std::hypot(r[2 * f] - p.cc[2 * f], r[2 * f + 1] - p.cc[2 * f + 1]);
        const double R = std::hypot(p.cc[2 * f] - cx, p.cc[2 * f + 1] - cy);
        worst = std::max(worst, d / (s * (R + 1)));
      }
      INFO("largest move over s (R + 1): " << worst);
      CHECK(worst <= 2.5);
      CHECK(strain < 1e-3);
      // The unperturbed lattice is a fixed point: a second solve from the
      // solution stays within tol.
      std::vector<double> again(r);
      REQUIRE(tdv_elastic_solve(p.ws.get(), &pr, &geo, again.data(), &rep, &err) == TDV_OK);
      for (size_t i = 0; i < r.size(); i++) CHECK(std::fabs(again[i] - r[i]) <= o.tol);
    } else {
      INFO("strain " << strain << " axis " << axis);
      CHECK(strain == Approx(c.iso).margin(2e-3));
      CHECK(std::fabs(std::remainder(axis - (c.angle + kPi / 2), kPi)) < 1e-2);
    }
  }
}

TEST_CASE("elastic: the signed interface, bowties and the warm start after a flip",
          "[unit][elastic]") {
  // The kite of tdv_mesh_flip with a at the origin, b = (1, 0): t of edge
  // 0 (a -> b, face 0 on its left) is (0, -1).  Cell vertices (0.5, 0.3)
  // and (0.5, -0.3): u = (0, -0.6) points along t, length +0.6; swapped,
  // -0.6 (a bowtie).
  const double a[2] = {0, 0}, b[2] = {1, 0}, c[2] = {0.5, 0.9}, d[2] = {0.5, -0.8};
  tdvt::mesh_ptr m = tdvt::build(tdvt::kite(a, b, c, d));
  REQUIRE(m);
  tdv_geom geo = tdvt::exact_geom();
  std::vector<double> r = {0.5, 0.3, 0.5, -0.3};
  CHECK(tdv_elastic_interface_length(m.get(), r.data(), 0, &geo) == Approx(0.6));
  std::swap(r[1], r[3]);
  CHECK(tdv_elastic_interface_length(m.get(), r.data(), 0, &geo) == Approx(-0.6));
  // After the flip 2e runs d -> c in face 0: t = (c - d) rotated by -90
  // degrees = (1.7, 0); the interface, rotated by 90 degrees about its
  // midpoint (0.5, 0), points along it: (0.2, 0) and (0.8, 0).
  tdv_err err{};
  REQUIRE(tdv_mesh_flip(m.get(), 0, &geo, &err) == TDV_OK);
  tdv_elastic_after_flip(m.get(), 0, r.data());
  CHECK(r[0] == Approx(0.2));
  CHECK(r[1] == Approx(0.0).margin(1e-15));
  CHECK(r[2] == Approx(0.8));
  CHECK(r[3] == Approx(0.0).margin(1e-15));
  CHECK(tdv_elastic_interface_length(m.get(), r.data(), 0, &geo) == Approx(0.6));
}

TEST_CASE("elastic: options out of their domain", "[unit][elastic]") {
  tdv_err err{};
  tdv_elastic_opts o = tdv_elastic_opts_default();
  CHECK(tdv_elastic_opts_check(&o, &err) == TDV_OK);
  o.mu = -1;
  CHECK(tdv_elastic_opts_check(&o, &err) == TDV_EINVAL);
  o = tdv_elastic_opts_default();
  o.iso = 1.0;
  CHECK(tdv_elastic_opts_check(&o, &err) == TDV_EINVAL);
  o = tdv_elastic_opts_default();
  o.eps_angle = 0;
  CHECK(tdv_elastic_opts_check(&o, &err) == TDV_EINVAL);
  o = tdv_elastic_opts_default();
  o.max_iter = 0;
  CHECK(tdv_elastic_opts_check(&o, &err) == TDV_EINVAL);
  o = tdv_elastic_opts_default();
  o.walls = 7;
  CHECK(tdv_elastic_opts_check(&o, &err) == TDV_EINVAL);
  CHECK(tdv_elastic_opts_check(nullptr, &err) == TDV_EINVAL);
  CHECK(tdv_elastic_ws_alloc(nullptr, &err) == nullptr);
}
