/*
 * test_ini.cpp -- the strict INI loader (core_c/src/common/ini.c) on a test schema
 * holding every key type: each rejection with the exact line it names,
 * defaults, presence flags, --set overrides, and write/load round trips.
 */
#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <unistd.h>

extern "C" {
#include "tdv/tdv_ini.h"
}

namespace {

struct scene {
  double dt;        // [run] dt in [0, 1]
  int seed;         // [run] seed, required
  int steps;        // [run] steps in [1, 1000000]
  int has_tension;  // presence of [tension]
  double tau;       // [tension] tau in [1e-3, 1e3]
  double cutoff;    // [tension] cutoff in [0, inf], inf allowed
  int law;          // [tension] law: power | power_cutoff
  int has_kite;     // presence of [kite]
  double a[2];      // [kite] a, each component in [-10, 10], required
  double b[2];      // [kite] b, any number, inf allowed
};

const char *const laws[] = {"power", "power_cutoff", nullptr};
const double inf = std::numeric_limits<double>::infinity();

const tdv_ini_section sections[] = {
    {"run", TDV_INI_ALWAYS, "time stepping"},
    {"tension", offsetof(scene, has_tension), "tension dynamics"},
    {"kite", offsetof(scene, has_kite), "one kite"},
};
const tdv_ini_key keys[] = {
    {"run", "dt", TDV_INI_DOUBLE, offsetof(scene, dt), 0, 1, nullptr, 0, "step, tau"},
    {"run", "seed", TDV_INI_INT, offsetof(scene, seed), 0, 1e9, nullptr, TDV_INI_REQUIRED,
     "rng seed"},
    {"run", "steps", TDV_INI_INT, offsetof(scene, steps), 1, 1e6, nullptr, 0, "count"},
    {"tension", "tau", TDV_INI_DOUBLE, offsetof(scene, tau), 1e-3, 1e3, nullptr, 0, "tau"},
    {"tension", "cutoff", TDV_INI_DOUBLE, offsetof(scene, cutoff), 0, inf, nullptr,
     TDV_INI_ALLOW_INF, "cutoff"},
    {"tension", "law", TDV_INI_CHOICE, offsetof(scene, law), 0, 0, laws, 0, "law"},
    {"kite", "a", TDV_INI_POINT, offsetof(scene, a), -10, 10, nullptr, TDV_INI_REQUIRED,
     "vertex a"},
    {"kite", "b", TDV_INI_POINT, offsetof(scene, b), -inf, inf, nullptr, TDV_INI_ALLOW_INF,
     "vertex b"},
};
const tdv_ini_schema schema = {sections, 3, keys, sizeof keys / sizeof keys[0]};
const size_t NKEYS = sizeof keys / sizeof keys[0];

scene defaults() {
  scene s;
  std::memset(&s, 0, sizeof s);  // padding too, so memcmp compares values only
  s.dt = 0.01;
  s.seed = 7;
  s.steps = 100;
  s.tau = 1.0;
  s.cutoff = 2.0;
  s.law = 0;
  s.a[0] = 0.5;
  s.b[1] = -1.0;
  return s;
}

tdv_status load(const char *text, scene *s, tdv_err *e, int *lines = nullptr) {
  *s = defaults();
  return tdv_ini_load_string(text, "t.ini", &schema, s, lines, e);
}

// Message of a text that must fail with TDV_EPARSE.
std::string parse_error(const char *text) {
  scene s;
  tdv_err e;
  std::memset(&e, 0, sizeof e);
  tdv_status st = load(text, &s, &e);
  INFO(text);
  REQUIRE(st == TDV_EPARSE);
  REQUIRE(e.code == TDV_EPARSE);
  return e.msg;
}

std::string set_error(const char *assignment) {
  scene s = defaults();
  tdv_err e;
  std::memset(&e, 0, sizeof e);
  REQUIRE(tdv_ini_set(assignment, &schema, &s, &e) == TDV_EPARSE);
  return e.msg;
}

std::string write_text(const scene &s, tdv_status expect = TDV_OK, tdv_err *e = nullptr) {
  char *buf = nullptr;
  size_t n = 0;
  FILE *f = open_memstream(&buf, &n);
  REQUIRE(f);
  REQUIRE(tdv_ini_write(f, &schema, &s, e) == expect);
  std::fclose(f);
  std::string out(buf, n);
  std::free(buf);
  return out;
}

std::string temp_file(const std::string &content) {
  char path[] = "/tmp/tdv_test_ini_XXXXXX";
  int fd = mkstemp(path);
  REQUIRE(fd >= 0);
  REQUIRE(write(fd, content.data(), content.size()) == (ssize_t)content.size());
  close(fd);
  return path;
}

using Catch::Matchers::Contains;

}  // namespace

TEST_CASE("ini: values load, defaults stay, lines are recorded", "[unit]") {
  scene s;
  tdv_err e;
  int lines[NKEYS];
  const char *text =
      "; a scene\n"                    // 1
      "[run]\n"                        // 2
      "dt = 0.25   ; inline comment\n" // 3
      "seed=42\n"                      // 4
      "\n"                             // 5
      "[kite]\n"                       // 6
      "# hash comment\n"               // 7
      "a = -1.5e0\t2\n";               // 8
  REQUIRE(load(text, &s, &e, lines) == TDV_OK);
  CHECK(s.dt == 0.25);
  CHECK(s.seed == 42);
  CHECK(s.steps == 100);  // absent: default kept
  CHECK(s.has_tension == 0);
  CHECK(s.tau == 1.0);
  CHECK(s.has_kite == 1);
  CHECK(s.a[0] == -1.5);
  CHECK(s.a[1] == 2.0);
  CHECK(s.b[0] == 0.0);
  CHECK(s.b[1] == -1.0);
  const int expect_lines[NKEYS] = {3, 4, 0, 0, 0, 0, 8, 0};
  for (size_t i = 0; i < NKEYS; i++) CHECK(lines[i] == expect_lines[i]);
}

TEST_CASE("ini: presence flags", "[unit]") {
  scene s;
  tdv_err e;
  // An empty section is present (inih never reports it; the scan does).
  REQUIRE(load("[run]\nseed = 1\n[tension]\n", &s, &e) == TDV_OK);
  CHECK(s.has_tension == 1);
  CHECK(s.has_kite == 0);
  // Header with a trailing comment, CRLF endings and a UTF-8 byte order mark.
  REQUIRE(load("\xEF\xBB\xBF[run]\r\nseed = 1\r\n[tension]  ; on\r\nlaw = power_cutoff\r\n",
               &s, &e) == TDV_OK);
  CHECK(s.has_tension == 1);
  CHECK(s.law == 1);
  CHECK(s.seed == 1);
  // Required keys of an absent section are not required ([kite] a).
  REQUIRE(load("[run]\nseed = 1\n", &s, &e) == TDV_OK);
  CHECK(s.has_kite == 0);
}

TEST_CASE("ini: structural errors name their line", "[unit]") {
  CHECK_THAT(parse_error("[run]\nseed = 1\n[runs]\n"), Contains("t.ini:3: unknown section [runs]"));
  CHECK_THAT(parse_error("[run]\nseed = 1\n[ run ]\n"), Contains("t.ini:3: unknown section [ run ]"));
  CHECK_THAT(parse_error("[run]\nseed = 1\n[run]\n"), Contains("t.ini:3: section [run] given twice"));
  CHECK_THAT(parse_error("[run]\nseed = 1\n[tension\n"), Contains("t.ini:3: section header without ']'"));
  CHECK_THAT(parse_error("[run] x\nseed = 1\n"), Contains("t.ini:1: text after the ']'"));
  CHECK_THAT(parse_error("seed = 1\n[run]\n"), Contains("t.ini:1: key 'seed' before any [section]"));
  CHECK_THAT(parse_error("[run]\nseed = 1\n\ndt: 0.5\n"), Contains("t.ini:4: ':' is not a separator"));
  CHECK_THAT(parse_error("[run]\nseed = 1\ndt 0.5\n"), Contains("t.ini:3: expected 'key = value'"));
  // ';' after a blank starts a comment, so no '=' is left on the line.
  CHECK_THAT(parse_error("[run]\nseed ;= 1\n"), Contains("t.ini:2: expected 'key = value'"));
  // inih would append an indented line to the previous value, even across
  // a blank line and a comment.
  CHECK_THAT(parse_error("[run]\nseed = 1\n\n; c\n  dt = 0.5\n"),
             Contains("t.ini:5: indented line would continue the value of 'seed'"));
  CHECK_THAT(parse_error("[run]\nseed = 1\n\tx\n"), Contains("t.ini:3: indented line"));
}

TEST_CASE("ini: indented keys right after a header are keys", "[unit]") {
  scene s;
  tdv_err e;
  REQUIRE(load("[run]\n  seed = 3\n[tension]\n  tau = 2\n", &s, &e) == TDV_OK);
  CHECK(s.seed == 3);
  CHECK(s.tau == 2.0);
}

TEST_CASE("ini: long lines", "[unit]") {
  // 197 characters is the longest line inih reads whole (200-byte buffer
  // holding the line, "\r\n" and the NUL).
  std::string ok = "[run]\nseed = 1\n; " + std::string(195, 'x') + "\ndt = 0.5\n";
  scene s;
  tdv_err e;
  REQUIRE(load(ok.c_str(), &s, &e) == TDV_OK);
  CHECK(s.dt == 0.5);
  std::string text = "[run]\nseed = 1\n; " + std::string(196, 'x') + "\ndt = 2\n";
  CHECK_THAT(parse_error(text.c_str()), Contains("t.ini:3: line longer than 197 characters"));
  // A bad pair before the long line is the first error.
  text = "[run]\nseed = x\n; " + std::string(300, 'x') + "\n";
  CHECK_THAT(parse_error(text.c_str()), Contains("t.ini:2: [run] seed: 'x' is not an integer"));
  std::string value = "[run]\nseed = 1\ndt = 0." + std::string(200, '0') + "1\n";
  CHECK_THAT(parse_error(value.c_str()), Contains("t.ini:3: line longer"));
}

TEST_CASE("ini: key errors name their line", "[unit]") {
  CHECK_THAT(parse_error("[run]\nseed = 1\n[tension]\ntau_T = 1\n"),
             Contains("t.ini:4: unknown key 'tau_T' in [tension]"));
  CHECK_THAT(parse_error("[run]\nseed = 1\ndt = 0.5\ndt = 0.5\n"),
             Contains("t.ini:4: [run] dt: given twice (first on line 3)"));
  CHECK_THAT(parse_error("[run]\nseed = 1\ndt =\n"), Contains("t.ini:3: [run] dt: empty value"));
  CHECK_THAT(parse_error("[run]\nseed = 1\ndt = 1.0x\n"),
             Contains("t.ini:3: [run] dt: '1.0x' is not a decimal number"));
  // No blank before ';': not a comment, so the value is "0.5;c".
  CHECK_THAT(parse_error("[run]\nseed = 1\ndt = 0.5;c\n"), Contains("t.ini:3: [run] dt: '0.5;c'"));
  CHECK_THAT(parse_error("[run]\nseed = 1\ndt = 0x1p-2\n"), Contains("'0x1p-2' is not a decimal number"));
  CHECK_THAT(parse_error("[run]\nseed = 1\ndt = .\n"), Contains("'.' is not a decimal number"));
  CHECK_THAT(parse_error("[run]\nseed = 1\ndt = 1e\n"), Contains("'1e' is not a decimal number"));
  CHECK_THAT(parse_error("[run]\nseed = 1\ndt = 0.5 0.5\n"), Contains("is not a decimal number"));
  CHECK_THAT(parse_error("[run]\nseed = 1\ndt = nan\n"), Contains("t.ini:3: [run] dt: 'nan': nan is not accepted"));
  CHECK_THAT(parse_error("[run]\nseed = 1\ndt = -NaN\n"), Contains("nan is not accepted"));
  CHECK_THAT(parse_error("[run]\nseed = 1\n[tension]\ncutoff = nan\n"), Contains("t.ini:4: [tension] cutoff: 'nan'"));
  CHECK_THAT(parse_error("[run]\nseed = 1\ndt = inf\n"),
             Contains("t.ini:3: [run] dt: 'inf': this key takes finite numbers only"));
  // Overflow is an error, not inf, even where inf is allowed.
  CHECK_THAT(parse_error("[run]\nseed = 1\ndt = 1e999\n"), Contains("t.ini:3: [run] dt: '1e999' overflows a double"));
  CHECK_THAT(parse_error("[run]\nseed = 1\n[tension]\ncutoff = 1e999\n"), Contains("'1e999' overflows"));
  CHECK_THAT(parse_error("[run]\nseed = 1\ndt = 1.5\n"), Contains("t.ini:3: [run] dt: '1.5' is outside [0, 1]"));
  CHECK_THAT(parse_error("[run]\nseed = 1\ndt = -1e-300\n"), Contains("is outside [0, 1]"));
  CHECK_THAT(parse_error("[run]\nseed = 2.5\n"), Contains("t.ini:2: [run] seed: '2.5' is not an integer"));
  CHECK_THAT(parse_error("[run]\nseed = 1e3\n"), Contains("'1e3' is not an integer"));
  CHECK_THAT(parse_error("[run]\nseed = 0x10\n"), Contains("'0x10' is not an integer"));
  CHECK_THAT(parse_error("[run]\nseed = -\n"), Contains("'-' is not an integer"));
  CHECK_THAT(parse_error("[run]\nseed = 99999999999\n"), Contains("'99999999999' is outside the int range"));
  CHECK_THAT(parse_error("[run]\nseed = -1\n"), Contains("t.ini:2: [run] seed: '-1' is outside [0, 1000000000]"));
  CHECK_THAT(parse_error("[run]\nseed = 1\n[tension]\nlaw = Power\n"),
             Contains("t.ini:4: [tension] law: 'Power' is not one of: power, power_cutoff"));
  CHECK_THAT(parse_error("[run]\nseed = 1\n[kite]\na = 1\n"),
             Contains("t.ini:4: [kite] a: expected two numbers separated by blanks, got 1"));
  CHECK_THAT(parse_error("[run]\nseed = 1\n[kite]\na = 1 2 3\n"), Contains("t.ini:4: [kite] a: expected two numbers"));
  CHECK_THAT(parse_error("[run]\nseed = 1\n[kite]\na = 1 2 3 4\n"), Contains("got 4"));
  CHECK_THAT(parse_error("[run]\nseed = 1\n[kite]\na = 1, 2\n"), Contains("'1,' is not a decimal number"));
  CHECK_THAT(parse_error("[run]\nseed = 1\n[kite]\na = 0 11\n"), Contains("t.ini:4: [kite] a: '11' is outside [-10, 10]"));
  CHECK_THAT(parse_error("[run]\nseed = 1\n[kite]\na = inf 0\n"), Contains("finite numbers only"));
}

TEST_CASE("ini: required keys", "[unit]") {
  CHECK(parse_error("[run]\ndt = 0.5\n") == "t.ini: [run] seed is required");
  // [run] has no presence flag: seed is required even in an empty file.
  CHECK(parse_error("") == "t.ini: [run] seed is required");
  CHECK(parse_error("[run]\nseed = 1\n[kite]\nb = 0 0\n") == "t.ini: [kite] a is required");
}

TEST_CASE("ini: numbers", "[unit]") {
  scene s;
  tdv_err e;
  REQUIRE(load("[run]\nseed = +5\ndt = .5\n[tension]\ncutoff = inf\ntau = 5.\n[kite]\na = -0 +1E+1\n"
               "b = -inf +inf\n", &s, &e) == TDV_OK);
  CHECK(s.seed == 5);
  CHECK(s.dt == 0.5);
  CHECK(s.cutoff == inf);
  CHECK(s.tau == 5.0);
  CHECK(s.a[0] == 0.0);
  CHECK(std::signbit(s.a[0]));  // "-0" keeps its sign
  CHECK(s.a[1] == 10.0);
  CHECK(s.b[0] == -inf);
  CHECK(s.b[1] == inf);
  // Spellings strtod accepts but tdv does not.
  CHECK_THAT(parse_error("[run]\nseed = 1\n[tension]\ncutoff = infinity\n"), Contains("not a decimal number"));
  CHECK_THAT(parse_error("[run]\nseed = 1\n[tension]\ncutoff = Inf\n"), Contains("not a decimal number"));
  // inf is still range-checked: cutoff is in [0, inf].
  CHECK_THAT(parse_error("[run]\nseed = 1\n[tension]\ncutoff = -inf\n"), Contains("'-inf' is outside [0, inf]"));
  // Underflow gives the nearest double: 1e-400 -> 0; the smallest subnormal
  // 2^-1074 = 4.9406564584124654e-324 reads back exactly.
  REQUIRE(load("[run]\nseed = 1\ndt = 1e-400\n[kite]\na = 4.9406564584124654e-324 0\n", &s, &e) == TDV_OK);
  CHECK(s.dt == 0.0);
  CHECK(s.a[0] == std::ldexp(1.0, -1074));
  // Bounds are inclusive: int max 1e9 and the double bounds 0 and 1.
  REQUIRE(load("[run]\nseed = 1000000000\ndt = 1\n", &s, &e) == TDV_OK);
  CHECK(s.seed == 1000000000);
  REQUIRE(load("[run]\nseed = 0\ndt = 0\n", &s, &e) == TDV_OK);
  CHECK(s.seed == 0);
}

TEST_CASE("ini: --set overrides", "[unit]") {
  scene s = defaults();
  tdv_err e;
  REQUIRE(tdv_ini_set("run.dt=0.125", &schema, &s, &e) == TDV_OK);
  CHECK(s.dt == 0.125);
  REQUIRE(tdv_ini_set(" tension.law = power_cutoff ", &schema, &s, &e) == TDV_OK);
  CHECK(s.law == 1);
  CHECK(s.has_tension == 1);  // marks the section present
  REQUIRE(tdv_ini_set("kite.b=inf -3", &schema, &s, &e) == TDV_OK);
  CHECK(s.has_kite == 1);
  CHECK(s.b[0] == inf);
  CHECK(s.b[1] == -3.0);
  // After a file load: the override wins over the file's value.
  REQUIRE(load("[run]\nseed = 1\ndt = 0.5\n", &s, &e) == TDV_OK);
  REQUIRE(tdv_ini_set("run.dt=0.75", &schema, &s, &e) == TDV_OK);
  CHECK(s.dt == 0.75);

  CHECK(set_error("run.dt") == "--set run.dt: expected section.key=value");
  CHECK(set_error("dt=1") == "--set dt=1: expected section.key=value");
  CHECK(set_error("runs.dt=1") == "--set runs.dt: unknown section [runs]");
  CHECK(set_error("run.tau_T=1") == "--set run.tau_T: unknown key 'tau_T' in [run]");
  CHECK(set_error("run.dt=2") == "--set run.dt: '2' is outside [0, 1]");
  CHECK(set_error("run.dt=") == "--set run.dt: empty value");
  CHECK(set_error("run.dt=nan") == "--set run.dt: 'nan': nan is not accepted");
  CHECK(set_error("run.seed=2.5") == "--set run.seed: '2.5' is not an integer");
  CHECK(set_error("tension.law=cut") == "--set tension.law: 'cut' is not one of: power, power_cutoff");
  CHECK(set_error("kite.a=1 2 3") == "--set kite.a: expected two numbers separated by blanks, got 3");
  // A failed override leaves the target and the presence flag unchanged.
  s = defaults();
  REQUIRE(tdv_ini_set("kite.a=1", &schema, &s, &e) == TDV_EPARSE);
  CHECK(s.has_kite == 0);
  CHECK(s.a[0] == 0.5);
}

TEST_CASE("ini: write then load gives the same struct", "[unit]") {
  scene s = defaults();
  s.dt = 1.0 / 3.0;
  s.seed = 123456789;
  s.steps = 1;
  s.has_tension = 1;
  s.tau = 0.1;  // not a short binary fraction: needs all 17 digits
  s.cutoff = inf;
  s.law = 1;
  s.has_kite = 1;
  s.a[0] = -0.0;
  s.a[1] = std::nextafter(10.0, 0.0);
  s.b[0] = std::ldexp(1.0, -1074);
  s.b[1] = -std::numeric_limits<double>::max();
  std::string text = write_text(s);
  CHECK_THAT(text, Contains("[run]  ; time stepping\n"));
  CHECK_THAT(text, Contains("dt = 0.33333333333333331  ; step, tau\n"));
  CHECK_THAT(text, Contains("cutoff = inf  ; cutoff\n"));
  CHECK_THAT(text, Contains("law = power_cutoff  ; law\n"));
  CHECK_THAT(text, Contains("a = -0 9.9999999999999982  ; vertex a\n"));
  scene t;
  tdv_err e;
  REQUIRE(load(text.c_str(), &t, &e) == TDV_OK);
  CHECK(std::memcmp(&s, &t, sizeof s) == 0);

  // Absent sections are not written; defaults of present ones are.
  scene d = defaults();
  text = write_text(d);
  CHECK(text == "[run]  ; time stepping\ndt = 0.01  ; step, tau\nseed = 7  ; rng seed\n"
                "steps = 100  ; count\n");
  REQUIRE(load(text.c_str(), &t, &e) == TDV_OK);
  CHECK(std::memcmp(&d, &t, sizeof d) == 0);

  // An empty section written as a bare header stays present.
  d.has_tension = 1;
  REQUIRE(load(write_text(d).c_str(), &t, &e) == TDV_OK);
  CHECK(t.has_tension == 1);
  CHECK(std::memcmp(&d, &t, sizeof d) == 0);
}

TEST_CASE("ini: write refuses values that would not load back", "[unit]") {
  tdv_err e;
  scene s = defaults();
  s.dt = std::nan("");
  write_text(s, TDV_ERANGE, &e);
  CHECK_THAT(std::string(e.msg), Contains("ini: write: [run] dt: 'nan': nan is not accepted"));
  s = defaults();
  s.dt = inf;  // [run] dt does not allow inf
  write_text(s, TDV_ERANGE, &e);
  s = defaults();
  s.dt = 2.0;
  write_text(s, TDV_EINVAL, &e);
  CHECK_THAT(std::string(e.msg), Contains("ini: write: [run] dt: '2' is outside [0, 1]"));
  s = defaults();
  s.has_tension = 1;
  s.law = 2;
  write_text(s, TDV_EINVAL, &e);
  CHECK_THAT(std::string(e.msg), Contains("[tension] law: choice index out of range"));
  s.law = -1;
  write_text(s, TDV_EINVAL, &e);

  FILE *ro = std::fopen("/dev/null", "r");
  REQUIRE(ro);
  CHECK(tdv_ini_write(ro, &schema, &s, &e) == TDV_EIO);
  std::fclose(ro);
}

TEST_CASE("ini: write cuts long docs to the line limit", "[unit]") {
  struct one { double x; } v = {1.5};
  std::string doc(300, 'd');
  std::string name(192, 'k');  // 192 + " = 1.5" = 198 characters
  const tdv_ini_section sec[] = {{"s", TDV_INI_ALWAYS, doc.c_str()}};
  tdv_ini_key key[] = {{"s", "x", TDV_INI_DOUBLE, 0, 0, 2, nullptr, 0, doc.c_str()}};
  const tdv_ini_schema sc = {sec, 1, key, 1};
  char *buf = nullptr;
  size_t n = 0;
  FILE *f = open_memstream(&buf, &n);
  tdv_err e;
  REQUIRE(tdv_ini_write(f, &sc, &v, &e) == TDV_OK);
  std::fclose(f);
  std::string text(buf, n);
  std::free(buf);
  // "[s]  ; " + 190 d = 197 characters; "x = 1.5  ; " + 186 d = 197.
  CHECK(text == "[s]  ; " + std::string(190, 'd') + "\nx = 1.5  ; " + std::string(186, 'd') + "\n");
  struct one w = {0};
  REQUIRE(tdv_ini_load_string(text.c_str(), "w", &sc, &w, nullptr, &e) == TDV_OK);
  CHECK(w.x == 1.5);
  // A key line that cannot fit at all is refused.
  key[0].name = name.c_str();
  f = open_memstream(&buf, &n);
  CHECK(tdv_ini_write(f, &sc, &v, &e) == TDV_EINVAL);
  CHECK_THAT(std::string(e.msg), Contains("line longer than 197 characters"));
  std::fclose(f);
  std::free(buf);
}

TEST_CASE("ini: files", "[unit]") {
  scene s = defaults();
  tdv_err e;
  int lines[NKEYS];
  std::string path = temp_file("[run]\nseed = 9\n\n[tension]\ntau = 3\n");
  REQUIRE(tdv_ini_load_file(path.c_str(), &schema, &s, lines, &e) == TDV_OK);
  CHECK(s.seed == 9);
  CHECK(s.tau == 3.0);
  CHECK(lines[3] == 5);
  std::remove(path.c_str());

  path = temp_file("[run]\nseed = 9\ndt = 7\n");
  REQUIRE(tdv_ini_load_file(path.c_str(), &schema, &s, nullptr, &e) == TDV_EPARSE);
  CHECK(std::string(e.msg) == path + ":3: [run] dt: '7' is outside [0, 1]");
  std::remove(path.c_str());

  path = temp_file(std::string("[run]\nseed = 9\n\nd\0t = 1\n", 22));
  REQUIRE(tdv_ini_load_file(path.c_str(), &schema, &s, nullptr, &e) == TDV_EPARSE);
  CHECK(std::string(e.msg) == path + ":4: NUL byte in the text");
  std::remove(path.c_str());

  path = temp_file("[run]\nseed = 9\n" + std::string((1u << 20) - 14, ';'));
  REQUIRE(tdv_ini_load_file(path.c_str(), &schema, &s, nullptr, &e) == TDV_EPARSE);
  CHECK(std::string(e.msg) == path + ": larger than 1048576 bytes");
  std::remove(path.c_str());

  REQUIRE(tdv_ini_load_file("/nonexistent/scene.ini", &schema, &s, nullptr, &e) == TDV_EIO);
  CHECK_THAT(std::string(e.msg), Contains("/nonexistent/scene.ini: cannot open"));
  REQUIRE(tdv_ini_load_file("/", &schema, &s, nullptr, &e) == TDV_EIO);
  CHECK(std::string(e.msg) == "/: cannot read: Is a directory");
}

TEST_CASE("ini: bad arguments and schemas are TDV_EINVAL", "[unit]") {
  scene s = defaults();
  tdv_err e;
  CHECK(tdv_ini_load_string(nullptr, "t", &schema, &s, nullptr, &e) == TDV_EINVAL);
  CHECK(tdv_ini_load_string("", "t", nullptr, &s, nullptr, &e) == TDV_EINVAL);
  CHECK(tdv_ini_load_file(nullptr, &schema, &s, nullptr, &e) == TDV_EINVAL);
  CHECK(tdv_ini_set("run.dt=1", &schema, nullptr, &e) == TDV_EINVAL);
  CHECK(tdv_ini_write(nullptr, &schema, &s, &e) == TDV_EINVAL);
  // A NULL name labels messages "(string)".
  REQUIRE(tdv_ini_load_string("[run]\n", nullptr, &schema, &s, nullptr, &e) == TDV_EPARSE);
  CHECK(std::string(e.msg) == "(string): [run] seed is required");

  auto bad = [&](const tdv_ini_section *sec, size_t nsec, const tdv_ini_key *k, size_t nk) {
    const tdv_ini_schema sc = {sec, nsec, k, nk};
    FILE *f = std::fopen("/dev/null", "w");
    REQUIRE(f);
    CHECK(tdv_ini_load_string("", "t", &sc, &s, nullptr, &e) == TDV_EINVAL);
    CHECK(tdv_ini_load_file("/dev/null", &sc, &s, nullptr, &e) == TDV_EINVAL);
    CHECK(tdv_ini_set("a.x=1", &sc, &s, &e) == TDV_EINVAL);
    CHECK(tdv_ini_write(f, &sc, &s, &e) == TDV_EINVAL);
    std::fclose(f);
    CHECK_THAT(std::string(e.msg), Contains("ini: schema:"));
  };
  const tdv_ini_section ok_sec[] = {{"a", TDV_INI_ALWAYS, ""}};
  const tdv_ini_section two_a[] = {{"a", TDV_INI_ALWAYS, ""}, {"a", TDV_INI_ALWAYS, ""}};
  const tdv_ini_section dotted[] = {{"a.b", TDV_INI_ALWAYS, ""}};
  const tdv_ini_section blank[] = {{"a b", TDV_INI_ALWAYS, ""}};
  std::string long_name(50, 's');
  const tdv_ini_section too_long[] = {{long_name.c_str(), TDV_INI_ALWAYS, ""}};
  const tdv_ini_key x = {"a", "x", TDV_INI_DOUBLE, 0, 0, 1, nullptr, 0, ""};
  const tdv_ini_key x_twice[] = {x, x};
  tdv_ini_key k = x;
  bad(nullptr, 1, nullptr, 0);
  bad(two_a, 2, nullptr, 0);
  bad(dotted, 1, nullptr, 0);
  bad(blank, 1, nullptr, 0);
  bad(too_long, 1, nullptr, 0);
  bad(ok_sec, 1, x_twice, 2);
  k.section = "b";  // not a schema section
  bad(ok_sec, 1, &k, 1);
  k = x;
  k.name = "x=y";
  bad(ok_sec, 1, &k, 1);
  k = x;
  k.min = 2;  // min > max
  bad(ok_sec, 1, &k, 1);
  k = x;
  k.max = std::nan("");
  bad(ok_sec, 1, &k, 1);
  k = x;
  k.type = TDV_INI_CHOICE;  // no choices
  bad(ok_sec, 1, &k, 1);
  const char *const spaced[] = {"a b", nullptr};
  k.choices = spaced;
  bad(ok_sec, 1, &k, 1);
  k = x;
  k.type = static_cast<tdv_ini_type>(9);
  bad(ok_sec, 1, &k, 1);
}

namespace {
struct text_scene {
  char path[8]; // [io] path, capacity 8 bytes: at most 7 characters
};
const tdv_ini_section text_sections[] = {{"io", TDV_INI_ALWAYS, "files"}};
const tdv_ini_key text_keys[] = {
    {"io", "path", TDV_INI_STRING, offsetof(text_scene, path), 0, 8, nullptr, 0, "a path"}};
const tdv_ini_schema text_schema = {text_sections, 1, text_keys, 1};
} // namespace

TEST_CASE("text values: trimmed, bounded by their capacity, empty means not given",
          "[unit][ini]") {
  text_scene t;
  tdv_err e{};
  std::memset(&t, 0, sizeof t);
  REQUIRE(tdv_ini_load_string("[io]\npath =  a b.ini  ; comment\n", "s.ini", &text_schema, &t,
                              nullptr, &e) == TDV_OK);
  CHECK(std::string(t.path) == "a b.ini"); // 7 characters + NUL fill the capacity
  REQUIRE(tdv_ini_load_string("[io]\npath = abcdefgh\n", "s.ini", &text_schema, &t, nullptr,
                              &e) == TDV_EPARSE);
  CHECK(std::string(e.msg).find("s.ini:2:") != std::string::npos);
  CHECK(std::string(e.msg).find("longer than 7") != std::string::npos);
  CHECK(std::string(t.path) == "a b.ini"); // untouched by the failed key

  // Written and loaded back: the same text; an empty text is left out.
  char buf[256] = {0};
  FILE *f = fmemopen(buf, sizeof buf, "w");
  REQUIRE(tdv_ini_write(f, &text_schema, &t, &e) == TDV_OK);
  std::fclose(f);
  CHECK(std::string(buf).find("path = a b.ini") != std::string::npos);
  text_scene back;
  std::memset(&back, 0, sizeof back);
  REQUIRE(tdv_ini_load_string(buf, "w.ini", &text_schema, &back, nullptr, &e) == TDV_OK);
  CHECK(std::memcmp(&back, &t, sizeof t) == 0);
  std::memset(&t, 0, sizeof t);
  std::memset(buf, 0, sizeof buf);
  f = fmemopen(buf, sizeof buf, "w");
  REQUIRE(tdv_ini_write(f, &text_schema, &t, &e) == TDV_OK);
  std::fclose(f);
  CHECK(std::string(buf).find("path") == std::string::npos);
}
