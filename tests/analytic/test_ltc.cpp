// test_ltc.cpp -- the local tension configuration against closed forms,
// exact rationals, the reference code's angle formulas and the small-shear
// law.  PAPER: eq:Tfrak-def, eq:LTC_definition, eq:LTC_transformation,
// sec:mean_field.  Derivations: docs/ltc.md.
#include <catch2/catch.hpp>

#include <gmpxx.h>

#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "mesh_fixtures.h"
extern "C" {
#include "tdv/tdv_ltc.h"
}

namespace {
const double kPi = 3.14159265358979323846;
const double kEps = 2.220446049250313e-16;
using cplx = std::complex<double>;

struct tri {
  double p[3][2];
};

tdv_ltc ltc(const tri &t, const tdv_geom *g = nullptr) {
  tdv_ltc l{};
  tdv_err err{};
  const tdv_status st = tdv_ltc_triangle(t.p[0], t.p[1], t.p[2], g, &l, &err);
  INFO(err.msg);
  REQUIRE(st == TDV_OK);
  return l;
}

// Distance of two nematic angles (mod pi).
double axis_diff(double a, double b) {
  double d = std::fmod(std::fabs(a - b), kPi);
  return std::fmin(d, kPi - d);
}

// Squared edge lengths in loop order, exact rationals (every double is one).
void exact_s(const tri &t, mpq_class s[3]) {
  for (int k = 0; k < 3; k++) {
    const mpq_class dx = mpq_class(t.p[(k + 1) % 3][0]) - mpq_class(t.p[k][0]);
    const mpq_class dy = mpq_class(t.p[(k + 1) % 3][1]) - mpq_class(t.p[k][1]);
    s[k] = dx * dx + dy * dy;
  }
}

// Exact q, rounded once: q = 2|z|/S with z = sum_k s_k w^k, so
// q^2 = 4 ((s0 - (s1+s2)/2)^2 + (3/4)(s1 - s2)^2) / S^2 (docs/ltc.md).
double q_exact(const tri &t) {
  mpq_class s[3];
  exact_s(t, s);
  const mpq_class re = s[0] - (s[1] + s[2]) / 2, im = s[1] - s[2];
  const mpq_class S = s[0] + s[1] + s[2];
  mpf_class q(4 * (re * re + mpq_class(3, 4) * im * im) / (S * S), 256);
  q = sqrt(q);
  return q.get_d();
}

// Exact largest-angle class: +1 obtuse, 0 right, -1 acute (s_max vs the sum
// of the other two, Pythagoras).
int obtuse_exact(const tri &t) {
  mpq_class s[3];
  exact_s(t, s);
  int k = 0;
  for (int i = 1; i < 3; i++)
    if (s[i] > s[k]) k = i;
  return sgn(s[k] - s[(k + 1) % 3] - s[(k + 2) % 3]);
}

// psi from the squared lengths alone, independent of the hexanematic
// matrix: z = sum_k s_k w^k, psi = pi - |arg z^3|.
double psi_z(const tri &t) {
  const cplx w = std::polar(1.0, 2.0 * kPi / 3.0);
  cplx z = 0.0;
  for (int k = 0; k < 3; k++) {
    const double dx = t.p[(k + 1) % 3][0] - t.p[k][0], dy = t.p[(k + 1) % 3][1] - t.p[k][1];
    z += (dx * dx + dy * dy) * std::pow(w, k);
  }
  return kPi - std::fabs(std::arg(z * z * z));
}

// phi as the major axis of G = sum_i T_i T_i^T: 2 phi = atan2(2 Gxy, Gxx - Gyy).
double phi_G(const tri &t) {
  double gxx = 0, gyy = 0, gxy = 0;
  for (int k = 0; k < 3; k++) {
    const double dx = t.p[(k + 1) % 3][0] - t.p[k][0], dy = t.p[(k + 1) % 3][1] - t.p[k][1];
    gxx += dx * dx;
    gyy += dy * dy;
    gxy += dx * dy;
  }
  return 0.5 * std::atan2(2.0 * gxy, gxx - gyy);
}

// The reference code's angle formulas (reference_code.md §7, tension.py:
// angles_shape), with angle i opposite edge i.
void reference_q_psi(const tri &t, double *q, double *psi, double al[3]) {
  for (int i = 0; i < 3; i++) {
    const double *v = t.p[(i + 2) % 3], *u1 = t.p[i], *u2 = t.p[(i + 1) % 3];
    const cplx a(u1[0] - v[0], u1[1] - v[1]), b(u2[0] - v[0], u2[1] - v[1]);
    al[i] = std::fabs(std::arg(b / a));
  }
  double num = 6.0, den = 3.0;
  for (int i = 0; i < 3; i++) {
    const int im = (i + 2) % 3;
    num += 2.0 * (std::cos(4 * al[i]) - std::cos(2 * al[i]) - std::cos(2 * (al[i] - al[im])));
    den -= std::cos(2 * al[i]);
  }
  *q = std::sqrt(std::fmax(num, 0.0)) / den;
  const double X = std::sqrt(3.0) * std::sin(al[0]) * std::sin(al[0] + 2 * al[1]);
  const double Y = std::cos(al[0]) * std::cos(al[0] + 2 * al[1]) - std::cos(2 * al[0]);
  const double raw = std::atan2(X, Y) + kPi;
  double m = std::fmod(3.0 * raw, 2.0 * kPi); // Python's % is non-negative
  if (m < 0) m += 2.0 * kPi;
  *psi = kPi - std::fabs(m - kPi);
}

tri random_tri(std::mt19937_64 &g) {
  std::normal_distribution<double> n(0.0, 1.0);
  tri t;
  for (auto &c : t.p) c[0] = n(g), c[1] = n(g);
  return t;
}

tri map(const tri &t, const double F[2][2], double ox = 0, double oy = 0) {
  tri r;
  for (int k = 0; k < 3; k++) {
    r.p[k][0] = F[0][0] * t.p[k][0] + F[0][1] * t.p[k][1] + ox;
    r.p[k][1] = F[1][0] * t.p[k][0] + F[1][1] * t.p[k][1] + oy;
  }
  return r;
}

tri rotate(const tri &t, double a) {
  const double F[2][2] = {{std::cos(a), -std::sin(a)}, {std::sin(a), std::cos(a)}};
  return map(t, F);
}
} // namespace

TEST_CASE("equilateral: q = 0 exactly, psi = phi = 0", "[analytic][ltc]") {
  // Corners at angles t + 2 pi k/3 on a circle: equilateral up to the
  // rounding of the coordinates, whose q is below the round-off floor.
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> u(0.0, 2.0 * kPi);
  for (int i = 0; i < 200; i++) {
    const double t0 = u(g), r = std::exp(u(g) - kPi);
    tri t;
    for (int k = 0; k < 3; k++)
      t.p[k][0] = r * std::cos(t0 + 2 * kPi * k / 3), t.p[k][1] = r * std::sin(t0 + 2 * kPi * k / 3);
    const tdv_ltc l = ltc(t);
    CHECK(l.q == 0.0);
    CHECK(l.psi == 0.0);
    CHECK(l.phi == 0.0);
    CHECK(l.max_angle == Approx(kPi / 3).epsilon(1e-14));
  }
  // Every face of an equilateral lattice patch (fixture), through the mesh.
  tdvt::mesh_ptr m = tdvt::build(tdvt::lattice(6, 5, 1.0));
  REQUIRE(m);
  std::vector<tdv_ltc> out(m->nf);
  const tdv_geom geo = tdvt::exact_geom();
  REQUIRE(tdv_ltc_faces(m.get(), &geo, out.data(), nullptr) == TDV_OK);
  for (const tdv_ltc &l : out) {
    CHECK(l.q == 0.0);
    CHECK(l.psi == 0.0);
    CHECK(l.phi == 0.0);
  }
}

TEST_CASE("right isosceles: q = 1/2, psi = pi", "[analytic][ltc]") {
  // s = (1, 2, 1) in loop order for (0,0), (1,0), (0,1): the odd edge (the
  // hypotenuse) is the longest, z = 1 + 2w + w^2 = w, z^3 = 1, psi = pi;
  // q = 2|z|/S = 2/4.  sum t^2 = 1 + (-1+i)^2 + (-i)^2 = -2i, so the major
  // axis is arg(-2i)/2 = -pi/4 = 3pi/4 mod pi, along the hypotenuse.
  const tri t{{{0, 0}, {1, 0}, {0, 1}}};
  const tdv_ltc l = ltc(t);
  CHECK(l.q == Approx(0.5).epsilon(4 * kEps));
  CHECK(l.psi == kPi); // A conj(B) is exactly real here: no rounding in psi
  CHECK(l.phi == Approx(0.75 * kPi).epsilon(1e-15));
  CHECK(l.max_angle == kPi / 2);
  // Rotated, scaled and translated copies keep q and psi.
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> u(0.0, 2.0 * kPi);
  for (int i = 0; i < 100; i++) {
    const double a = u(g), L = std::exp(u(g) - kPi);
    const double F[2][2] = {{L * std::cos(a), -L * std::sin(a)}, {L * std::sin(a), L * std::cos(a)}};
    const tdv_ltc r = ltc(map(t, F, u(g), -u(g)));
    CHECK(r.q == Approx(0.5).epsilon(1e-13));
    CHECK(r.psi == Approx(kPi).margin(1e-12));
    CHECK(axis_diff(r.phi, 0.75 * kPi + a) < 1e-13);
  }
}

TEST_CASE("3-4-5 right triangle: closed forms", "[analytic][ltc]") {
  // (0,0), (3,0), (0,4): edges (3,0), (-3,4), (0,-4), s = (9, 25, 16), S = 50.
  // z = 9 + 25w + 16w^2 = -11.5 + 4.5 sqrt(3) i, |z|^2 = 132.25 + 60.75 = 193:
  //   q = 2 sqrt(193)/50 = sqrt(193)/25.
  // arg z = pi - atan(9 sqrt 3/23); arg z^3 = 3pi - 3 atan(...) = pi - 3 atan(...)
  // mod 2 pi, so psi = pi - |arg z^3| = 3 atan(9 sqrt(3)/23).
  // sum t^2 = 9 + (-3+4i)^2 + (-4i)^2 = -14 - 24i, so 2 phi = -(pi - atan(12/7)):
  //   phi = pi/2 + atan(12/7)/2 (mod pi).
  const tri t{{{0, 0}, {3, 0}, {0, 4}}};
  const tdv_ltc l = ltc(t);
  CHECK(l.q == Approx(std::sqrt(193.0) / 25.0).epsilon(1e-15));
  CHECK(l.psi == Approx(3.0 * std::atan(9.0 * std::sqrt(3.0) / 23.0)).epsilon(1e-15));
  CHECK(l.phi == Approx(kPi / 2 + 0.5 * std::atan(12.0 / 7.0)).epsilon(1e-15));
  CHECK(l.max_angle == kPi / 2);
  // On the threshold: a right triangle has q = q_T1(psi).
  CHECK(tdv_ltc_q_t1_exact(l.psi) == Approx(l.q).epsilon(1e-15));
}

TEST_CASE("isosceles needles and tall triangles", "[analytic][ltc]") {
  // (0,0), (1,0), (1/2, h): s = (1, 1/4 + h^2, 1/4 + h^2), z = 3/4 - h^2 real,
  // S = 3/2 + 2h^2, q = 2|z|/S = |3 - 4h^2|/(3 + 4h^2).  For h < sqrt(3)/2 the
  // odd edge (base) is the longest, z > 0, psi = pi, and sum t^2 = 3/2 - 2h^2 > 0
  // puts phi = 0; above, psi = 0 and phi = pi/2.  The largest angle is the
  // apex pi - 2 atan(2h) for flat triangles, the base angle atan(2h) for tall.
  for (double h : {0.4, 0.1, 1e-3, 1e-6, 1e-9, 1e-12}) {
    const tri t{{{0, 0}, {1, 0}, {0.5, h}}};
    const tdv_ltc l = ltc(t);
    CHECK(l.q == Approx((3 - 4 * h * h) / (3 + 4 * h * h)).epsilon(1e-15));
    CHECK(l.psi == Approx(kPi).epsilon(1e-15));
    CHECK(axis_diff(l.phi, 0.0) < 1e-15);
    CHECK(l.max_angle == Approx(kPi - 2 * std::atan(2 * h)).epsilon(1e-15));
    CHECK(l.q > tdv_ltc_q_t1_exact(l.psi)); // obtuse: past the threshold
  }
  // q -> 1 for the needle: 1 - q = 8h^2/(3 + 4h^2) ~ 2.7e-24 at h = 1e-12.
  CHECK(ltc(tri{{{0, 0}, {1, 0}, {0.5, 1e-12}}}).q == 1.0);
  for (double h : {1.0, 10.0, 1e3, 1e6}) {
    const tri t{{{0, 0}, {1, 0}, {0.5, h}}};
    const tdv_ltc l = ltc(t);
    CHECK(l.q == Approx((4 * h * h - 3) / (4 * h * h + 3)).epsilon(1e-15));
    CHECK(l.psi == Approx(0.0).margin(1e-12));
    CHECK(axis_diff(l.phi, kPi / 2) < 1e-15);
    CHECK(l.max_angle == Approx(std::atan(2 * h)).epsilon(1e-15));
  }
}

TEST_CASE("very obtuse and general triangles against exact rationals", "[analytic][ltc]") {
  // Apex 1e-7 above a unit base, off-centre: max angle pi - O(1e-7).
  const tri flat{{{0, 0}, {1, 0}, {0.3, 1e-7}}};
  const tdv_ltc lf = ltc(flat);
  CHECK(lf.q == Approx(q_exact(flat)).epsilon(1e-15));
  CHECK(lf.max_angle == Approx(kPi - std::atan(1e-7 / 0.3) - std::atan(1e-7 / 0.7)).epsilon(1e-15));
  CHECK(lf.q > tdv_ltc_q_t1_exact(lf.psi));
  // Random triangles: q within a few eps of the exact value.
  std::mt19937_64 g(3);
  double worst = 0.0;
  for (int i = 0; i < 3000; i++) {
    const tri t = random_tri(g);
    worst = std::fmax(worst, std::fabs(ltc(t).q - q_exact(t)));
  }
  CHECK(worst <= 4 * kEps);
}

TEST_CASE("q, psi, phi agree with independent formulas", "[analytic][ltc]") {
  // q = |sum t_k^2| / sum |t_k|^2 (ordering-free, DESIGN §4); psi from the
  // squared lengths (psi_z); phi from the edge tensor; and the reference
  // code's angle-based q and psi (reference §7).  Triangles with q < 0.01 or an
  // angle below 0.05 are skipped for the angle formulas, which lose digits
  // there (their q needs the difference of nearly equal cosines).
  std::mt19937_64 g(5);
  int compared = 0;
  for (int i = 0; i < 3000; i++) {
    const tri t = random_tri(g);
    const tdv_ltc l = ltc(t);
    cplx st = 0.0;
    double ss = 0.0;
    for (int k = 0; k < 3; k++) {
      const cplx e(t.p[(k + 1) % 3][0] - t.p[k][0], t.p[(k + 1) % 3][1] - t.p[k][1]);
      st += e * e;
      ss += std::norm(e);
    }
    CHECK(l.q == Approx(std::abs(st) / ss).margin(1e-15));
    CHECK(l.q >= 0.0);
    CHECK(l.q <= 1.0);
    CHECK(l.psi >= 0.0);
    CHECK(l.psi <= kPi);
    CHECK(l.phi >= 0.0);
    CHECK(l.phi < kPi);
    if (l.q < 0.01) continue;
    CHECK(l.psi == Approx(psi_z(t)).margin(1e-12));
    CHECK(axis_diff(l.phi, phi_G(t)) < 1e-12);
    double qr, pr, al[3];
    reference_q_psi(t, &qr, &pr, al);
    if (std::fmin(al[0], std::fmin(al[1], al[2])) < 0.05) continue;
    CHECK(l.q == Approx(qr).margin(1e-11));
    CHECK(l.psi == Approx(pr).margin(1e-11));
    CHECK(l.max_angle == Approx(std::fmax(al[0], std::fmax(al[1], al[2]))).margin(1e-13));
    compared++;
  }
  CHECK(compared > 2000);
}

TEST_CASE("past the exact threshold iff the largest angle exceeds pi/2", "[analytic][ltc]") {
  // docs/ltc.md: obtuse <=> Re z/S > 1/4 <=> q > q_T1(psi); checked against
  // the exact class from rationals.  Triangles within 1e-9 of a right angle
  // are left to the exact test below.
  std::mt19937_64 g(13);
  int near = 0, obtuse = 0;
  for (int i = 0; i < 5000; i++) {
    const tri t = random_tri(g);
    const tdv_ltc l = ltc(t);
    if (std::fabs(l.max_angle - kPi / 2) < 1e-9) {
      near++;
      continue;
    }
    const int cls = obtuse_exact(t);
    CHECK((l.max_angle > kPi / 2) == (cls > 0));
    CHECK((l.q > tdv_ltc_q_t1_exact(l.psi)) == (cls > 0));
    obtuse += cls > 0;
  }
  CHECK(near < 5);
  // Both sides are well sampled: a triangle of Gaussian corners is obtuse
  // with probability 3/4.
  CHECK(obtuse > 3600);
  CHECK(obtuse < 3900);
}

TEST_CASE("exact right triangles lie on q_T1_exact(psi)", "[analytic][ltc]") {
  // Integer corners a, a + j(m, n), a + k(-n, m): the legs are exactly
  // perpendicular, so the triangle is exactly right (obtuse_exact == 0).
  std::mt19937_64 g(17);
  std::uniform_int_distribution<int> d(-1000, 1000), pos(1, 1000);
  double worst = 0.0, worst_fit = 0.0;
  for (int i = 0; i < 2000; i++) {
    const double ax = d(g), ay = d(g), m = pos(g), n = d(g), j = pos(g), k = pos(g);
    const tri t{{{ax, ay}, {ax + j * m, ay + j * n}, {ax - k * n, ay + k * m}}};
    REQUIRE(obtuse_exact(t) == 0);
    const tdv_ltc l = ltc(t);
    worst = std::fmax(worst, std::fabs(tdv_ltc_q_t1_exact(l.psi) - l.q));
    worst_fit = std::fmax(worst_fit, std::fabs(tdv_ltc_q_t1_fit(l.psi) - l.q));
    CHECK(l.max_angle == Approx(kPi / 2).epsilon(1e-15));
  }
  CHECK(worst < 1e-12);
  // The cubic fit is only close: at most 0.015623 off (next test); the
  // reference's A2 saw about 0.015.
  CHECK(worst_fit > 0.015);
  CHECK(worst_fit < 0.015624);
}

TEST_CASE("T1 thresholds: ends, shape, means over psi", "[analytic][ltc]") {
  // Ends: cos(0) = 1 gives 1/2 at psi = pi; cos(pi/3) = 1/2 gives 1 at psi = 0.
  CHECK(tdv_ltc_q_t1_exact(kPi) == 0.5);
  CHECK(tdv_ltc_q_t1_exact(0.0) == Approx(1.0).epsilon(1e-15));
  CHECK(tdv_ltc_q_t1_fit(kPi) == 0.5);
  CHECK(tdv_ltc_q_t1_fit(0.0) == 1.0);
  // Means over psi in [0, pi], Simpson's rule on 2000 intervals:
  //   exact: (1/pi) int dpsi / (2 cos((pi - psi)/3)); with u = (pi - psi)/3,
  //          = (3/(2 pi)) int_0^{pi/3} sec u du = (3/(2 pi)) ln(sec + tan)(pi/3)
  //          = (3/(2 pi)) ln(2 + sqrt 3) = 0.62888...
  //   fit:   (1/pi) int (1 + (1 - psi/pi)^3)/2 dpsi = (1 + 1/4)/2 = 5/8.
  const int n = 2000;
  double se = 0.0, sf = 0.0, maxdev = 0.0, prev = 2.0;
  for (int i = 0; i <= n; i++) {
    const double psi = kPi * i / n, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    const double qe = tdv_ltc_q_t1_exact(psi), qf = tdv_ltc_q_t1_fit(psi);
    se += w * qe;
    sf += w * qf;
    maxdev = std::fmax(maxdev, std::fabs(qe - qf));
    CHECK(qe < prev); // strictly decreasing from 1 to 1/2
    prev = qe;
  }
  se /= 3.0 * n;
  sf /= 3.0 * n;
  CHECK(se == Approx(3.0 / (2.0 * kPi) * std::log(2.0 + std::sqrt(3.0))).epsilon(1e-12));
  CHECK(sf == Approx(0.625).epsilon(1e-12));
  // Largest deviation of the fit, 0.015623 near psi = 0.5605 pi (docs/ltc.md).
  CHECK(maxdev == Approx(0.015623).margin(1e-5));
}

TEST_CASE("invariance: rotation, mirror, scaling, translation, relabelling", "[analytic][ltc]") {
  std::mt19937_64 g(19);
  std::uniform_real_distribution<double> u(0.0, 2.0 * kPi);
  for (int i = 0; i < 500; i++) {
    const tri t = random_tri(g);
    const tdv_ltc l = ltc(t);
    if (l.q < 0.01) continue; // psi and phi are ill-conditioned near q = 0
    // Rotation by a: q, psi kept; phi shifts by a (mod pi).
    const double a = u(g);
    const tdv_ltc r = ltc(rotate(t, a));
    CHECK(r.q == Approx(l.q).margin(1e-14));
    CHECK(r.psi == Approx(l.psi).margin(1e-11));
    CHECK(axis_diff(r.phi, l.phi + a) < 1e-12);
    CHECK(r.max_angle == Approx(l.max_angle).margin(1e-14));
    // Mirror x -> -x (exact in the coordinates): q, psi kept, phi -> -phi.
    const double M[2][2] = {{-1, 0}, {0, 1}};
    const tdv_ltc m = ltc(map(t, M));
    CHECK(m.q == Approx(l.q).margin(2 * kEps));
    CHECK(m.psi == Approx(l.psi).margin(1e-12));
    CHECK(axis_diff(m.phi, -l.phi) < 1e-14);
    // Scaling by 2^k is exact and the module normalises by a power of two:
    // identical bits.
    for (double s : {0x1p200, 0x1p-200, 0x1p1000, 0x1p-1000}) {
      const double S[2][2] = {{s, 0}, {0, s}};
      const tdv_ltc k = ltc(map(t, S));
      CHECK(k.q == l.q);
      CHECK(k.psi == l.psi);
      CHECK(k.phi == l.phi);
      CHECK(k.max_angle == l.max_angle);
    }
    // Translation rounds the corners: agreement to round-off.
    const double I[2][2] = {{1, 0}, {0, 1}};
    const tdv_ltc tr = ltc(map(t, I, 3.25, -1.5));
    CHECK(tr.q == Approx(l.q).margin(1e-14));
    CHECK(tr.psi == Approx(l.psi).margin(1e-11));
    // Relabelling the corners (cyclic and reversed) changes nothing.
    const tri cyc{{{t.p[1][0], t.p[1][1]}, {t.p[2][0], t.p[2][1]}, {t.p[0][0], t.p[0][1]}}};
    const tri rev{{{t.p[2][0], t.p[2][1]}, {t.p[1][0], t.p[1][1]}, {t.p[0][0], t.p[0][1]}}};
    for (const tri &o : {cyc, rev}) {
      const tdv_ltc x = ltc(o);
      CHECK(x.q == Approx(l.q).margin(2 * kEps));
      CHECK(x.psi == Approx(l.psi).margin(1e-12));
      CHECK(axis_diff(x.phi, l.phi) < 1e-14);
    }
  }
}

TEST_CASE("sheared lattice Diag(1+s/2, 1-s/2): closed-form q(s), phi = 0", "[analytic][ltc]") {
  // Equilateral triangles have G = (S/2) I; the shear F maps G to F G F^T =
  // (S/2) F^2, eigenvalues (S/2)(1 +- s/2)^2, so
  //   q = ((1+s/2)^2 - (1-s/2)^2) / ((1+s/2)^2 + (1-s/2)^2) = 4s / (4 + s^2),
  // major axis x (phi = 0), and every face is isosceles with its stretched
  // horizontal edge longest: psi = pi.
  for (double s : {0.01, 0.1, 0.5}) {
    tdvt::tri_list lat = tdvt::lattice(5, 4, 1.0);
    for (size_t i = 0; i < lat.xy.size(); i += 2) {
      lat.xy[i] *= 1 + s / 2;
      lat.xy[i + 1] *= 1 - s / 2;
    }
    tdvt::mesh_ptr m = tdvt::build(lat);
    REQUIRE(m);
    std::vector<tdv_ltc> out(m->nf);
    REQUIRE(tdv_ltc_faces(m.get(), nullptr, out.data(), nullptr) == TDV_OK);
    for (const tdv_ltc &l : out) {
      // Absolute: the rounded lattice coordinates alone move q by ~1e-15.
      CHECK(l.q == Approx(4 * s / (4 + s * s)).margin(1e-14));
      CHECK(axis_diff(l.phi, 0.0) < 1e-13);
      CHECK(l.psi == Approx(kPi).margin(1e-12));
    }
    double qbar, N, Q, theta;
    REQUIRE(tdv_ltc_average(out.data(), m->nf, nullptr, &qbar, &N, &Q, &theta) == m->nf);
    CHECK(N == Approx(1.0).epsilon(1e-13));
    CHECK(Q == Approx(4 * s / (4 + s * s)).epsilon(1e-13));
    CHECK(axis_diff(theta, 0.0) < 1e-13);
  }
}

namespace {
// Central differences of q and phi under x -> (I + (ds/2) N(theta)) x.
void shear_rates(const tri &t, double th, double ds, double *dq, double *dphi) {
  const double c = std::cos(2 * th), s = std::sin(2 * th);
  const double Fp[2][2] = {{1 + ds / 2 * c, ds / 2 * s}, {ds / 2 * s, 1 - ds / 2 * c}};
  const double Fm[2][2] = {{1 - ds / 2 * c, -ds / 2 * s}, {-ds / 2 * s, 1 + ds / 2 * c}};
  const tdv_ltc p = ltc(map(t, Fp)), m = ltc(map(t, Fm));
  double d = p.phi - m.phi;
  d -= kPi * std::round(d / kPi);
  *dq = (p.q - m.q) / (2 * ds);
  *dphi = d / (2 * ds);
}
} // namespace

TEST_CASE("small-shear law eq:LTC_transformation", "[analytic][ltc]") {
  // With G = (S/2)(I + q N(phi)) and F = I + (ds/2) N(theta), to first order
  // F G F^T = G + (S ds/2)(N(theta) + q cos 2(theta - phi) I), using
  // N(a)N(b) + N(b)N(a) = 2 cos 2(a - b) I.  The trace grows by the factor
  // 1 + q cos(2D) ds (D = theta - phi) and the deviator q e^{2i phi} gains
  // ds e^{2i theta}, so
  //   dphi = sin(2D) ds / (2q)              -- as printed;
  //   dq   = (1 - q^2) cos(2D) ds           -- printed without (1 - q^2);
  //   d atanh(q) = d ln(l2/l1) = cos(2D) ds -- the printed dq law, exactly.
  std::mt19937_64 g(23);
  std::uniform_real_distribution<double> u(0.0, kPi);
  const double ds = 1e-6;
  int strong = 0;
  for (int i = 0; i < 300; i++) {
    const tri t = random_tri(g);
    const tdv_ltc l = ltc(t);
    if (l.q < 0.05 || l.q > 0.95) continue;
    const double th = u(g), D = th - l.phi;
    double dq, dphi;
    shear_rates(t, th, ds, &dq, &dphi);
    CHECK(dphi == Approx(std::sin(2 * D) / (2 * l.q)).margin(1e-7 / l.q));
    CHECK(dq == Approx((1 - l.q * l.q) * std::cos(2 * D)).margin(1e-7));
    CHECK(dq / (1 - l.q * l.q) == Approx(std::cos(2 * D)).margin(1e-6)); // atanh form
    // The printed dq = cos(2D) ds misses by q^2 cos(2D): visible at q ~ 1/2.
    if (l.q > 0.3 && std::fabs(std::cos(2 * D)) > 0.5) {
      CHECK(std::fabs(dq - std::cos(2 * D)) > 0.04);
      strong++;
    }
  }
  CHECK(strong > 20);
  // ... and holds as printed in the small-anisotropy limit: a lattice-shaped
  // triangle with q = 1e-3 deviates by q^2 = 1e-6 only.
  const double s0 = 1e-3, F0[2][2] = {{1 + s0 / 2, 0}, {0, 1 - s0 / 2}};
  const tri eq = map(tri{{{1, 0}, {-0.5, 0.8660254037844386}, {-0.5, -0.8660254037844386}}}, F0);
  const double th = 0.3;
  double dq, dphi;
  shear_rates(eq, th, 1e-7, &dq, &dphi);
  CHECK(dq == Approx(std::cos(2 * th)).margin(3e-6));
}

TEST_CASE("nematic averages N, Q, theta", "[analytic][ltc]") {
  // All at phi = 0: every e^{2i phi} = 1, N = 1, Q = <q>, theta = 0.
  std::vector<tdv_ltc> l = {{0.2, 1.0, 0.0, 1.0, -1}, {0.6, 2.0, 0.0, 1.0, -1}, {0.4, 0.0, 0.0, 1.0, -1}};
  double qbar, N, Q, theta;
  CHECK(tdv_ltc_average(l.data(), 3, nullptr, &qbar, &N, &Q, &theta) == 3);
  CHECK(qbar == Approx(0.4).epsilon(1e-15));
  CHECK(N == 1.0);
  CHECK(Q == Approx(0.4).epsilon(1e-15));
  CHECK(theta == 0.0);
  // phi = 0 and pi/2: e^{0} + e^{i pi} = 0, N = 0 exactly, theta = 0 by
  // convention; weighted Q = |0.2 - 0.6|/2 = 0.2.
  l = {{0.2, 0.0, 0.0, 1.0, -1}, {0.6, 0.0, kPi / 2, 1.0, -1}};
  CHECK(tdv_ltc_average(l.data(), 2, nullptr, &qbar, &N, &Q, &theta) == 2);
  CHECK(N == 0.0);
  CHECK(theta == 0.0);
  CHECK(Q == Approx(0.2).epsilon(1e-15));
  // The mask keeps triangles 0 and 2 (both at phi = 1.0) and drops 1.
  l = {{0.5, 0.0, 1.0, 1.0, -1}, {0.9, 0.0, 2.5, 1.0, -1}, {0.3, 0.0, 1.0, 1.0, -1}};
  const unsigned char mask[3] = {1, 0, 1};
  CHECK(tdv_ltc_average(l.data(), 3, mask, &qbar, &N, &Q, &theta) == 2);
  CHECK(qbar == Approx(0.4).epsilon(1e-15));
  CHECK(N == Approx(1.0).epsilon(1e-15));
  CHECK(theta == Approx(1.0).epsilon(1e-15));
  // Across the wrap of the nematic angle: phi = 0.1 and pi - 0.1 average to
  // theta = 0 (mod pi), with N = |e^{0.2i} + e^{-0.2i}|/2 = cos(0.2).
  l = {{0.5, 0.0, 0.1, 1.0, -1}, {0.5, 0.0, kPi - 0.1, 1.0, -1}};
  tdv_ltc_average(l.data(), 2, nullptr, &qbar, &N, &Q, &theta);
  CHECK(N == Approx(std::cos(0.2)).epsilon(1e-15));
  CHECK(axis_diff(theta, 0.0) < 1e-15);
  CHECK(theta < kPi);
  // Nothing selected: count 0, all outputs 0.
  const unsigned char none[3] = {0, 0, 0};
  qbar = N = Q = theta = -1.0;
  CHECK(tdv_ltc_average(l.data(), 2, none, &qbar, &N, &Q, &theta) == 0);
  CHECK((qbar == 0.0 && N == 0.0 && Q == 0.0 && theta == 0.0));
  CHECK(tdv_ltc_average(nullptr, 0, nullptr, &qbar, &N, &Q, &theta) == 0);
}
