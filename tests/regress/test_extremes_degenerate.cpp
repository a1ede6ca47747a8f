// test_extremes_degenerate.cpp -- needles and degenerate triangles: q -> 1
// without NaN, circumcentres of near-collinear triangles, flat and inverted
// faces, and the program's exit status and message when a flattening
// inverts a triangle or a mesh file holds a non-finite number.
#include "extremes_support.h"

#include <gmpxx.h>

using namespace tdvx;

TEST_CASE("needles: q -> 1 without NaN up to the least subnormal: collinear or coincident corners are TDV_EDEGEN",
          "[regress][extremes][ltc]") {
  const double pi = std::acos(-1.0), eps = DBL_EPSILON;
  const double a[2] = {0, 0}, b[2] = {1, 0};
  SECTION("isosceles needle (0,0), (1,0), (1/2, h): the odd edge is the longest") {
    // Edges in loop order T = (1, 0), (-1/2, h), (-1/2, -h); the two short
    // ones tie (sorted T1, T2, the base T3).  With eq:Tfrak-def,
    //   |det tf| = (sqrt 3 / 2) |cross(T1 - T2, T3)| = 2 sqrt(3) A = sqrt(3) h
    //   (A = h/2 the area), |tf|_F^2 = |T1 - T2|^2 / 2 + 3 |T3|^2 / 2
    //   = 2 h^2 + 3/2, and l1 l2 = |det|, l1^2 + l2^2 = |tf|_F^2 give
    //   q = sqrt(|tf|^4 - 4 det^2) / |tf|^2 = (3 - 4 h^2) / (3 + 4 h^2)
    // for h^2 < 3/4 (q = 0 at the equilateral h = sqrt(3)/2): 1 - q ~ 8h^2/3.
    // psi = pi (odd edge longest, DESIGN §4), phi = 0 (the base's axis), the
    // largest angle, at the apex, pi - 2 atan(2h).  h = 2^-j down to 2^-1074:
    // the exact orientation is +1 throughout (the apex is off the line by a
    // subnormal at worst), so no corner is refused and no NaN appears.
    for (int j = 1; j <= 1074; j++) {
      const double h = std::ldexp(1.0, -j), c[2] = {0.5, h};
      INFO("h = 2^-" << j);
      for (const tdv_geom *g : {&geo().exact, (const tdv_geom *)nullptr}) {
        tdv_ltc l;
        tdv_err err{};
        REQUIRE(tdv_ltc_triangle(a, b, c, g, &l, &err) == TDV_OK);
        CHECK(std::fabs(l.q - (3 - 4 * h * h) / (3 + 4 * h * h)) <= 2 * eps); // measured <= 1.5 eps
        CHECK(l.q <= 1.0);
        CHECK(l.psi == pi);
        CHECK(l.phi == 0.0);
        CHECK(std::fabs(l.max_angle - (pi - 2 * std::atan(2 * h))) <= 2 * eps);
      }
    }
  }
  SECTION("right-angled needle (0,0), (1,0), (1, h): on the T1 locus all the way") {
    // Squared sides s = 1 + h^2, 1, h^2; with z = s0 + s1 w + s2 w^2
    // (w = e^{2 pi i/3}, ltc.c) |z|^2 = 1 - h^2 + h^4 and q = 2|z| / sum s
    // = sqrt(1 - h^2 + h^4) / (1 + h^2) -> 1 - 3h^2/2.  A right triangle
    // lies on the T1 locus, q = q_T1(psi) (tdv_ltc_q_t1_exact), and its
    // largest angle is pi/2 (psi -> 0, the needle end of the locus).
    for (int j = 0; j <= 1074; j++) {
      const double h = std::ldexp(1.0, -j), c[2] = {1, h};
      INFO("h = 2^-" << j);
      tdv_ltc l;
      tdv_err err{};
      REQUIRE(tdv_ltc_triangle(a, b, c, &geo().exact, &l, &err) == TDV_OK);
      CHECK(std::fabs(l.q - std::sqrt(1 - h * h + h * h * h * h) / (1 + h * h)) <= 2 * eps);
      CHECK(std::fabs(tdv_ltc_q_t1_exact(l.psi) - l.q) <= 4 * eps);
      CHECK(std::fabs(l.max_angle - pi / 2) <= 2 * eps);
      CHECK((l.psi >= 0 && l.psi <= pi && l.phi >= 0 && l.phi < pi));
    }
  }
  SECTION("exactly collinear, coincident, non-finite") {
    const double mid[2] = {0.5, 0}, far[2] = {3, 0}, nan2[2] = {0.5, NAN};
    for (const tdv_geom *g : {&geo().exact, (const tdv_geom *)nullptr}) {
      tdv_ltc l{-1, -1, -1, -1, -1};
      tdv_err err{};
      CHECK(tdv_ltc_triangle(a, b, mid, g, &l, &err) == TDV_EDEGEN);
      CHECK(std::string(err.msg).find("collinear") != std::string::npos);
      CHECK(tdv_ltc_triangle(a, far, b, g, &l, &err) == TDV_EDEGEN);
      CHECK(tdv_ltc_triangle(a, b, b, g, &l, &err) == TDV_EDEGEN);
      CHECK(std::string(err.msg).find("coincide") != std::string::npos);
      CHECK(tdv_ltc_triangle(a, b, nan2, g, &l, &err) == TDV_EINVAL);
      CHECK(l.q == -1); // untouched on failure
    }
  }
}

namespace {

// The interior angle at corner o between p and r, from the exact
// differences: atan2(|cross|, dot) with the larger of the two rounded
// once, as a ratio, to a double in [-1, 1] (so each angle is within about
// an ulp of pi), never from a rounded difference.
double exact_corner_angle(const double o[2], const double p[2], const double r[2]) {
  const mpq_class ux = mpq_class(p[0]) - o[0], uy = mpq_class(p[1]) - o[1];
  const mpq_class vx = mpq_class(r[0]) - o[0], vy = mpq_class(r[1]) - o[1];
  const mpq_class cross = abs(ux * vy - uy * vx), dot = ux * vx + uy * vy;
  const double pi = std::acos(-1.0);
  if (abs(dot) >= cross) {
    const double t = std::atan(mpq_class(cross / dot).get_d());
    return dot > 0 ? t : pi + t;
  }
  return pi / 2 - std::atan(mpq_class(dot / cross).get_d());
}

// -1 acute, 0 right, +1 obtuse from the GMP oracle's dot signs.
int oracle_angle_class(const double *p[3]) {
  int worst = -1;
  for (int k = 0; k < 3; k++)
    worst = std::max(worst, -tdv_oracle_dot_sign(p[k], p[(k + 1) % 3], p[k], p[(k + 2) % 3]));
  return worst;
}

}  // namespace

TEST_CASE("mixed-scale triangles: exact angle class and accurate largest angle (issue 13)",
          "[regress][extremes][ltc]") {
  const double pi = std::acos(-1.0), eps = DBL_EPSILON;
  SECTION("the issue's two triangles") {
    // a = (0, 0), b = (B, 0), c = (t, t), B = 1e300, t = 1e-300: at c the
    // edges (-t, -t) and (B - t, -t) meet at 3 pi/4 less about t/B: obtuse,
    // past the T1 threshold.  A needle: q = 1 and psi = 0 to double (1 - q
    // is of order (t/B)^2).
    const double a[2] = {0, 0}, b[2] = {1e300, 0}, c[2] = {1e-300, 1e-300};
    // a = (0, 0), b = (t, 0), c = (0, B): right at a exactly.
    const double b2[2] = {1e-300, 0}, c2[2] = {0, 1e300};
    tdv_ltc l{}, r{};
    tdv_err err{};
    REQUIRE(tdv_ltc_triangle(a, b, c, &geo().exact, &l, &err) == TDV_OK);
    CHECK(l.angle_class == 1);
    CHECK(std::fabs(l.max_angle - 3 * pi / 4) <= 2 * eps);
    CHECK(l.q == 1.0);
    CHECK(l.psi == 0.0);
    REQUIRE(tdv_ltc_triangle(a, b2, c2, &geo().exact, &r, &err) == TDV_OK);
    CHECK(r.angle_class == 0);
    CHECK(r.max_angle == pi / 2);
    CHECK(r.q == 1.0);
    // Without the exact table the collinearity test is the double cross
    // product of edges scaled together, in which the short edge's 1e-300
    // underflows: both are refused as collinear, not misclassified.
    CHECK(tdv_ltc_triangle(a, b, c, nullptr, &l, &err) == TDV_EDEGEN);
    CHECK(std::string(err.msg) == "ltc: corners collinear (double cross product 0)");
    CHECK(tdv_ltc_triangle(a, b2, c2, nullptr, &r, &err) == TDV_EDEGEN);
  }
  SECTION("random corners of independent magnitudes 2^-1000 .. 2^1000") {
    // Each coordinate m 2^e, m uniform in (-1, 1), e uniform in [-1000,
    // 1000]: differences and products span the whole double range.  The
    // class must be the oracle's on every one, the largest angle within a
    // few ulps of the exact one.
    tdvt::rng_ptr rng = tdvt::make_rng(13);
    int seen[3] = {0, 0, 0}, checked = 0;
    for (int i = 0; i < 20000; i++) {
      double xy[3][2];
      for (auto &pt : xy)
        for (double &v : pt)
          v = std::ldexp(2 * gsl_rng_uniform(rng.get()) - 1,
                         (int)gsl_rng_uniform_int(rng.get(), 2001) - 1000);
      const double *p[3] = {xy[0], xy[1], xy[2]};
      if (tdv_oracle_orient2d(p[0], p[1], p[2]) == 0) continue;
      tdv_ltc l{};
      tdv_err err{};
      REQUIRE(tdv_ltc_triangle(p[0], p[1], p[2], &geo().exact, &l, &err) == TDV_OK);
      const int cls = oracle_angle_class(p);
      double want = 0;
      for (int k = 0; k < 3; k++)
        want = std::max(want, exact_corner_angle(p[k], p[(k + 1) % 3], p[(k + 2) % 3]));
      INFO(xy[0][0] << " " << xy[0][1] << " " << xy[1][0] << " " << xy[1][1] << " " << xy[2][0]
                    << " " << xy[2][1]);
      CHECK(l.angle_class == cls);
      CHECK(std::fabs(l.max_angle - want) <= 4 * eps);
      CHECK((std::isfinite(l.q) && l.q >= 0 && l.q <= 1));
      CHECK((l.psi >= 0 && l.psi <= pi && l.phi >= 0 && l.phi < pi));
      seen[cls + 1]++;
      checked++;
    }
    CHECK(checked > 19000);
    CHECK(seen[0] > 0); // acute and obtuse both met (a random mixed-scale
    CHECK(seen[2] > 0); // triangle is nearly always a needle, so obtuse)
  }
}

TEST_CASE("circumcentres of near-collinear triangles: huge but finite and correctly rounded, or TDV_EDEGEN",
          "[regress][extremes][voronoi]") {
  // (0,0), (1,0), (1/2, h): the centre is (1/2, y), y = h/2 - 1/(8h) (equal
  // distances to (0,0) and (1/2, h)).  For h = 2^-j, y = 2^-(j+1) - 2^(j-3):
  // a double for j <= 27 (2j - 1 significant bits); from j = 28 on the
  // 2^-(j+1) is at most half an ulp of 2^(j-3) (a tie at 28, to even), so
  // the rounded centre is -2^(j-3); from j = 1027 on it exceeds DBL_MAX.
  // Exact constructions round once; the double formula (a as origin,
  // u = (|b|^2 perp c - |c|^2 perp b) / (2 cross)) happens to be exact here
  // too (measured: every j); both refuse the unrepresentable centre, and an
  // exactly collinear triangle, with TDV_EDEGEN.  Through
  // tdv_voronoi_vertices the same refusal names the face.
  const double a[2] = {0, 0}, b[2] = {1, 0};
  for (int j = 1; j <= 1074; j++) {
    const double h = std::ldexp(1.0, -j), c[2] = {0.5, h};
    const double y = j <= 27 ? std::ldexp(1.0, -j - 1) - std::ldexp(1.0, j - 3) : -std::ldexp(1.0, j - 3);
    INFO("h = 2^-" << j);
    for (const tdv_geom *g : {&geo().exact, &geo().dbl}) {
      double cc[2] = {7, 7};
      tdv_err err{};
      tdv_status st = g->circumcenter(a, b, c, cc, &err);
      if (j <= 1026) {
        REQUIRE(st == TDV_OK);
        CHECK(cc[0] == 0.5);
        CHECK(cc[1] == y);
      } else {
        CHECK(st == TDV_EDEGEN);
        CHECK((cc[0] == 7 && cc[1] == 7)); // untouched
      }
    }
  }
  const double mid[2] = {0.5, 0};
  for (const tdv_geom *g : {&geo().exact, &geo().dbl}) {
    double cc[2];
    CHECK(g->circumcenter(a, b, mid, cc, nullptr) == TDV_EDEGEN);
  }
  // A kite whose face 0 is the needle h = 2^-1030.
  const double c[2] = {0.5, std::ldexp(1.0, -1030)}, d[2] = {0.5, -1};
  mesh_ptr m = tdvt::build(tdvt::kite(a, b, c, d));
  REQUIRE(m);
  std::vector<double> cc(4);
  tdv_err err{};
  CHECK(tdv_voronoi_vertices(m.get(), &geo().exact, cc.data(), &err) == TDV_EDEGEN);
  CHECK(std::string(err.msg).find("face 0") != std::string::npos);
}

TEST_CASE("flat and inverted faces: an error naming the face, or an orientation-free documented value",
          "[regress][extremes][voronoi]") {
  // Kite a b c / b a d with c ON the segment ab (face 0 flat) and with c
  // below ab (face 0 clockwise).  tdv_mesh_alloc checks topology only, so
  // both meshes build; the functions that meet the bad face say so.
  const double a[2] = {0, 0}, b[2] = {2, 0}, d[2] = {1, -1};
  const double flat_c[2] = {1, 0}, inv_c[2] = {1, -0.5}, good_c[2] = {1, 0.5};
  tdv_err err{};
  SECTION("flat face") {
    mesh_ptr m = tdvt::build(tdvt::kite(a, b, flat_c, d));
    REQUIRE(m);
    std::vector<double> ell((size_t)m->ne), cc(4);
    std::vector<tdv_ltc> l(2);
    CHECK(tdv_voronoi_interface_lengths(m.get(), ell.data(), &err) == TDV_EDEGEN);
    CHECK(std::string(err.msg).find("face 0") != std::string::npos);
    CHECK(tdv_voronoi_vertices(m.get(), &geo().exact, cc.data(), &err) == TDV_EDEGEN);
    CHECK(std::string(err.msg).find("face 0") != std::string::npos);
    CHECK(tdv_ltc_faces(m.get(), &geo().exact, l.data(), &err) == TDV_EDEGEN);
    CHECK(std::string(err.msg).find("face 0") != std::string::npos);
    CHECK(tdv_mesh_check(m.get(), &geo().exact, &err) == TDV_EDEGEN);
  }
  SECTION("inverted face") {
    mesh_ptr m = tdvt::build(tdvt::kite(a, b, inv_c, d));
    REQUIRE(m);
    CHECK(tdv_mesh_check(m.get(), &geo().exact, &err) == TDV_EDEGEN);
    // The LTC and the interface length take unsigned angles (tdv_ltc.h:
    // "either orientation"; tdv_voronoi_cot: |cross|): face 0 measures as
    // its mirror image, c reflected across ab.
    mesh_ptr mirror = tdvt::build(tdvt::kite(a, b, good_c, d));
    std::vector<tdv_ltc> l(2), lm(2);
    REQUIRE(tdv_ltc_faces(m.get(), &geo().exact, l.data(), &err) == TDV_OK);
    REQUIRE(tdv_ltc_faces(mirror.get(), &geo().exact, lm.data(), &err) == TDV_OK);
    CHECK(l[0].q == lm[0].q);
    CHECK(l[0].psi == lm[0].psi);
    CHECK(l[0].max_angle == lm[0].max_angle);
    std::vector<double> ell((size_t)m->ne), ellm((size_t)m->ne);
    REQUIRE(tdv_voronoi_interface_lengths(m.get(), ell.data(), &err) == TDV_OK);
    REQUIRE(tdv_voronoi_interface_lengths(mirror.get(), ellm.data(), &err) == TDV_OK);
    CHECK(ell == ellm);
  }
}


TEST_CASE("`tdv run`: a flattening that inverts a triangle exits 1 naming step, stage and face",
          "[regress][extremes][run]") {
  // The 5 x 5 triangular lattice (spacing 1) with its tensions taken from a
  // second embedding of the same mesh in which interior vertex 12 (at
  // (2, sqrt 3)) sits 1 lower, at (2, sqrt(3) - 1): below its neighbours 6
  // and 7 (y = sqrt(3)/2), so the face (12, 6, 7) is clockwise there.  Those
  // tensions are exactly the lengths of that embedding, so the flattening's
  // edge fit (residual 0 there; six lengths pin vertex 12) pulls the vertex
  // across the edge 6-7 against the area terms, and the orientation check
  // after the flattening (sim.c) stops the run in step 1.  The last good
  // state -- the initial one -- is written to final.mesh.
  std::string dir = tdvt::scratch_dir("invert");
  tdvt::tri_list t = tdvt::lattice(5, 5, 1.0);
  std::vector<double> target = t.xy;
  target[2 * 12 + 1] -= 1.0;
  mesh_ptr mt = tdvt::build(t);
  REQUIRE(mt);
  std::set<tdv_idx> inverted;
  for (tdv_idx f = 0; f < mt->nf; f++) {
    tdv_idx h = mt->face_he[f], v[3];
    double p[3][2];
    for (int i = 0; i < 3; i++, h = mt->he_next[h]) {
      v[i] = mt->he_orig[h];
      p[i][0] = target[2 * v[i]];
      p[i][1] = target[2 * v[i] + 1];
    }
    if (tdv_oracle_orient2d(p[0], p[1], p[2]) != 1) inverted.insert(f);
  }
  REQUIRE(inverted.size() == 1);
  const tdv_idx bad = *inverted.begin();
  std::string mesh = dir + "/start.mesh";
  write_mesh_with_targets(mesh, t, target);
  std::string scene = file_scene(dir, mesh, "duration = 0.05");
  run_result r = run_tdv("run '" + scene + "' --out '" + dir + "/out'", dir);
  INFO(r.err);
  CHECK(r.status == 1);
  CHECK(r.err.find("step 1 flatten: face " + std::to_string(bad) + " ") != std::string::npos);
  CHECK(r.err.find("inverted or flat") != std::string::npos);
  CHECK(r.err.find("last good state (step 0) written") != std::string::npos);
  // The last good state is the start, bit for bit (positions, tensions).
  tdv_mesh *m0 = nullptr, *m1 = nullptr;
  tdv_fields *f0 = nullptr, *f1 = nullptr;
  REQUIRE(tdv_mesh_io_read(mesh.c_str(), nullptr, &m0, &f0, nullptr, nullptr) == TDV_OK);
  REQUIRE(tdv_mesh_io_read((dir + "/out/final.mesh").c_str(), nullptr, &m1, &f1, nullptr, nullptr) ==
          TDV_OK);
  mesh_ptr g0(m0), g1(m1);
  fields_ptr h0(f0), h1(f1);
  CHECK(std::equal(m0->x, m0->x + m0->nv, m1->x));
  CHECK(std::equal(m0->y, m0->y + m0->nv, m1->y));
  CHECK(std::equal(f0->T, f0->T + f0->nhe, f1->T));
  CHECK(std::equal(f0->Tp, f0->Tp + f0->nhe, f1->Tp));
  // series.csv holds the row of t = 0 only.
  std::string series = slurp(dir + "/out/series.csv");
  CHECK(std::count(series.begin(), series.end(), '\n') == 2);
}

TEST_CASE("`tdv run`: a non-finite number in a mesh file exits 2 naming file and line",
          "[regress][extremes][run]") {
  // A valid final.mesh of the 5 x 4 lattice, then one number replaced on a
  // vertex line, a face line and a half-edge line: inf, nan and a decimal
  // that overflows (1e999) are all refused by the reader (mesh_io.c) before
  // any step, as bad input.
  std::string dir = tdvt::scratch_dir("nonfinite");
  tdvt::tri_list t = tdvt::lattice(5, 4, 1.0);
  std::string good = dir + "/good.mesh";
  write_mesh_with_targets(good, t, t.xy);
  std::vector<std::string> lines;
  {
    std::ifstream in(good);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  auto line_of = [&](const std::string &section, int record) {
    for (size_t i = 0; i < lines.size(); i++)
      if (lines[i].rfind(section + " ", 0) == 0) return (int)i + 1 + record + 1;
    return -1;
  };
  struct edit {
    const char *section;
    int record, field;
    const char *value;
  } edits[] = {{"vertices", 5, 1, "inf"}, {"faces", 3, 4, "nan"}, {"half-edges", 7, 4, "1e999"}};
  for (const edit &e : edits) {
    const int line = line_of(e.section, e.record);
    REQUIRE(line > 0);
    std::vector<std::string> words;
    std::stringstream ws(lines[(size_t)line - 1]);
    for (std::string w; ws >> w;) words.push_back(w);
    REQUIRE(words.size() > (size_t)e.field);
    words[(size_t)e.field] = e.value;
    std::string bad = dir + "/bad_" + e.section + ".mesh";
    std::ofstream out(bad);
    for (size_t i = 0; i < lines.size(); i++) {
      if ((int)i + 1 != line) {
        out << lines[i] << "\n";
        continue;
      }
      for (size_t w = 0; w < words.size(); w++) out << (w ? " " : "") << words[w];
      out << "\n";
    }
    out.close();
    std::string scene = file_scene(dir, bad, "duration = 0.05");
    run_result r = run_tdv("run '" + scene + "' --out '" + dir + "/out'", dir);
    INFO(e.section << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(bad + ":" + std::to_string(line) + ":") != std::string::npos);
    CHECK(r.err.find("is not a finite decimal number") != std::string::npos);
  }
  // The unedited file runs.
  run_result r = run_tdv("run '" + file_scene(dir, good, "duration = 0.05") + "' --out '" + dir + "/ok'", dir);
  CHECK(r.status == 0);
}
