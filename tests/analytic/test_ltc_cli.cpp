// test_ltc_cli.cpp -- `tdv ltc X1 Y1 X2 Y2 X3 Y3` run as a program: its
// JSON values, its exact past_t1 verdict, and exit status 2 on bad input
// (DESIGN §3).
#include <catch2/catch.hpp>

#include <gmpxx.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

namespace {
const double kPi = 3.14159265358979323846;

struct result {
  int status; // exit status, -1 when the program did not exit normally
  std::string out;
};

// Run the shell command line `cmd` and collect its stdout.
result run(const std::string &cmd) {
  result r{-1, ""};
  FILE *f = popen(cmd.c_str(), "r");
  REQUIRE(f != nullptr);
  char buf[512];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, f)) > 0) r.out.append(buf, n);
  const int st = pclose(f);
  if (st != -1 && WIFEXITED(st)) r.status = WEXITSTATUS(st);
  return r;
}

result ltc_cli(const double xy[6]) {
  std::string cmd = TDV_BINARY " ltc";
  char num[40];
  for (int i = 0; i < 6; i++) {
    snprintf(num, sizeof num, " %.17g", xy[i]);
    cmd += num;
  }
  return run(cmd + " 2>/dev/null");
}

// The number after "key": in the JSON text.
double number(const std::string &json, const std::string &key) {
  const size_t at = json.find("\"" + key + "\":");
  INFO(key << " in " << json);
  REQUIRE(at != std::string::npos);
  return std::strtod(json.c_str() + at + key.size() + 3, nullptr);
}

bool has(const std::string &json, const std::string &text) {
  return json.find(text) != std::string::npos;
}

// Exact class of the largest angle: +1 obtuse, 0 right, -1 acute, from the
// squared side lengths in rationals (Pythagoras).
int exact_class(const double xy[6]) {
  mpq_class s[3];
  for (int k = 0; k < 3; k++) {
    const int j = (k + 1) % 3;
    const mpq_class dx = mpq_class(xy[2 * j]) - mpq_class(xy[2 * k]);
    const mpq_class dy = mpq_class(xy[2 * j + 1]) - mpq_class(xy[2 * k + 1]);
    s[k] = dx * dx + dy * dy;
  }
  int k = 0;
  for (int i = 1; i < 3; i++)
    if (s[i] > s[k]) k = i;
  return sgn(s[k] - s[(k + 1) % 3] - s[(k + 2) % 3]);
}
} // namespace

TEST_CASE("tdv ltc: right isosceles triangle as JSON", "[analytic][ltc][cli]") {
  // (0,0), (1,0), (0,1): q = 1/2, psi = pi, phi = 3 pi/4 (the hypotenuse),
  // max angle pi/2 exactly, on the threshold q_T1(pi) = 1/2 = fit; a right
  // angle is not past the threshold (strict).
  const result r = run(TDV_BINARY " ltc 0 0 1 0 0 1");
  REQUIRE(r.status == 0);
  CHECK(number(r.out, "q") == Approx(0.5).epsilon(1e-15));
  CHECK(number(r.out, "psi") == kPi);
  CHECK(number(r.out, "phi") == Approx(0.75 * kPi).epsilon(1e-15));
  CHECK(number(r.out, "max_angle") == kPi / 2);
  CHECK(number(r.out, "q_t1") == 0.5);
  CHECK(number(r.out, "q_t1_fit") == 0.5);
  CHECK(has(r.out, "\"angle_class\": \"right\""));
  CHECK(has(r.out, "\"past_t1\": false"));
  // %.17g round-trips every double: the printed corners are the input.
  CHECK(has(r.out, "\"corners\": [[0, 0], [1, 0], [0, 1]]"));
}

TEST_CASE("tdv ltc: mixed-scale triangles are classified exactly (issue 13)", "[analytic][ltc][cli]") {
  // a = (0, 0), b = (1e300, 0), c = (1e-300, 1e-300): the angle at c is
  // 3 pi/4 less about 1e-600 (edges (-t, -t) and (B - t, -t)): obtuse.
  const result ob = run(TDV_BINARY " ltc 0 0 1e300 0 1e-300 1e-300");
  REQUIRE(ob.status == 0);
  CHECK(number(ob.out, "max_angle") == Approx(3 * kPi / 4).epsilon(1e-15));
  CHECK(has(ob.out, "\"angle_class\": \"obtuse\""));
  CHECK(has(ob.out, "\"past_t1\": true"));
  // a = (0, 0), b = (1e-300, 0), c = (0, 1e300): right at a exactly, and
  // the printed largest angle is pi/2, not pi.
  const result rt = run(TDV_BINARY " ltc 0 0 1e-300 0 0 1e300");
  REQUIRE(rt.status == 0);
  CHECK(number(rt.out, "max_angle") == kPi / 2);
  CHECK(has(rt.out, "\"angle_class\": \"right\""));
  CHECK(has(rt.out, "\"past_t1\": false"));
  // Coordinates 2^-1074 and 2^1023 in one triangle: the rational class.
  const double xy[6] = {0, 0, 0x1p-1074, 0, 0x1p-1074, 0x1.fffffffffffffp+1023};
  const result ex = ltc_cli(xy);
  REQUIRE(ex.status == 0);
  CHECK(exact_class(xy) == 0);
  CHECK(has(ex.out, "\"angle_class\": \"right\""));
}

TEST_CASE("tdv ltc: past_t1 is exact where the rounded angle is not", "[analytic][ltc][cli]") {
  // c = (-1e-300, 1) makes the angle at a = 0 exceed pi/2 by 1e-300: the
  // printed max_angle rounds to pi/2, the verdict does not.
  const result ob = run(TDV_BINARY " ltc 0 0 1 0 -1e-300 1");
  REQUIRE(ob.status == 0);
  CHECK(number(ob.out, "max_angle") == kPi / 2);
  CHECK(has(ob.out, "\"angle_class\": \"obtuse\""));
  CHECK(has(ob.out, "\"past_t1\": true"));
  const result ac = run(TDV_BINARY " ltc 0 0 1 0 1e-300 1");
  REQUIRE(ac.status == 0);
  CHECK(has(ac.out, "\"angle_class\": \"acute\""));
  CHECK(has(ac.out, "\"past_t1\": false"));
  // Exact right triangles with integer legs a + j(m, n), a + k(-n, m), scaled
  // by 2^e, and their one-ulp perturbations: the verdict equals the
  // rational class of every one.
  std::mt19937_64 g(29);
  std::uniform_int_distribution<int> d(-1000, 1000), pos(1, 1000), ex(-600, 600), pick(0, 5);
  int seen[3] = {0, 0, 0};
  for (int i = 0; i < 24; i++) {
    const double s = std::ldexp(1.0, ex(g)), ax = d(g), ay = d(g), m = pos(g), n = d(g);
    const double j = pos(g), k = pos(g);
    double xy[6] = {ax, ay, ax + j * m, ay + j * n, ax - k * n, ay + k * m};
    for (double &v : xy) v *= s;
    if (i % 3 != 0) { // two of three perturbed by one ulp, either way
      double &v = xy[pick(g)];
      v = std::nextafter(v, i % 3 == 1 ? INFINITY : -INFINITY);
    }
    const int cls = exact_class(xy);
    seen[cls + 1]++;
    const result r = ltc_cli(xy);
    REQUIRE(r.status == 0);
    INFO(r.out);
    CHECK(has(r.out, cls > 0 ? "\"obtuse\"" : cls == 0 ? "\"right\"" : "\"acute\""));
    CHECK(has(r.out, cls > 0 ? "\"past_t1\": true" : "\"past_t1\": false"));
  }
  CHECK(seen[0] > 0); // every class was met, one ulp from the right angle
  CHECK(seen[1] == 8);
  CHECK(seen[2] > 0);
}

TEST_CASE("tdv ltc: bad arguments exit with status 2 and name the argument", "[analytic][ltc][cli]") {
  struct bad {
    const char *args, *message;
  };
  const bad cases[] = {
      {"0 0 1 x 0 1", "argument 4 (Y2) 'x' is not a finite number"},
      {"0 0 1 0 0 inf", "argument 6 (Y3) 'inf' is not a finite number"},
      {"nan 0 1 0 0 1", "argument 1 (X1) 'nan' is not a finite number"},
      {"0 0 1e999 0 0 1", "argument 3 (X2) '1e999' is not a finite number"},
      {"0 0 1 0 0 1.5z", "argument 6 (Y3) '1.5z' is not a finite number"},
      {"0 0 1 0 '' 1", "argument 5 (X3) '' is not a finite number"},
      {"0 0 1 0 0", "expected 6 numbers X1 Y1 X2 Y2 X3 Y3, got 5"},
      {"0 0 1 0 0 1 2", "expected 6 numbers X1 Y1 X2 Y2 X3 Y3, got 7"},
      {"0 0 1 1 2 2", "corners collinear (exact orientation 0)"},
      {"0 0 1 1 0 0", "corners 0 and 2 coincide"},
  };
  for (const bad &c : cases) {
    // stderr into the pipe, stdout discarded: nothing may reach stdout.
    const result r = run(std::string(TDV_BINARY " ltc ") + c.args + " 2>&1 >/dev/null");
    INFO(c.args << " -> " << r.out);
    CHECK(r.status == 2);
    CHECK(has(r.out, c.message));
    const result quiet = run(std::string(TDV_BINARY " ltc ") + c.args + " 2>/dev/null");
    CHECK(quiet.out.empty());
  }
}
