// test_kite_cases.cpp -- the hand-built kites of cases/kites through the
// code of `tdv kite` (tdv_kite_load, tdv_kite_eval, tdv_kite_check_expected),
// checked against each case's expected.txt (derived in cases/kites/README.md)
// and against exact GMP signs; then the program itself: its JSON, its table
// over a directory, and its exit status and messages on bad input.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern "C" {
#include "oracle_gmp.h"
#include "tdv/tdv_geom.h"
#include "tdv/tdv_kite.h"
}
#include "program.h"

namespace fs = std::filesystem;

namespace {

const fs::path kites_dir = fs::path(TDV_SOURCE_DIR) / "cases" / "kites";

struct tables {
  tdv_geom exact, naive;
  tables() {
    tdv_geom_cgal(&exact, TDV_PREDICATES_EXACT, TDV_CONSTRUCTIONS_DOUBLE);
    tdv_geom_cgal(&naive, TDV_PREDICATES_NAIVE, TDV_CONSTRUCTIONS_DOUBLE);
  }
};

std::vector<std::string> case_names() {
  std::vector<std::string> names;
  for (const auto &ent : fs::directory_iterator(kites_dir))
    if (ent.is_directory()) names.push_back(ent.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Load and evaluate one case; REQUIREs success.
tdv_kite_result evaluate(const std::string &name, tdv_kite *k = nullptr) {
  static const tables g;
  tdv_kite kite;
  tdv_kite_result r;
  tdv_err err{};
  std::string ini = (kites_dir / name / "kite.ini").string();
  tdv_status st = tdv_kite_load(ini.c_str(), &g.exact, &kite, &err);
  if (st == TDV_OK) st = tdv_kite_eval(&kite, &g.exact, &g.naive, &r, &err);
  INFO(name << ": " << err.msg);
  REQUIRE(st == TDV_OK);
  if (k) *k = kite;
  return r;
}

using tdvt::run_result;
using tdvt::slurp;

run_result run_tdv(const std::string &args, const fs::path &tmp) {
  return tdvt::run_tdv(args, tmp.string());
}

// The number after "key": in a JSON text.
double json_number(const std::string &json, const std::string &key) {
  size_t at = json.find("\"" + key + "\":");
  REQUIRE(at != std::string::npos);
  return std::strtod(json.c_str() + at + key.size() + 3, nullptr);
}

std::string json_word(const std::string &json, const std::string &key) {
  size_t at = json.find("\"" + key + "\": ");
  REQUIRE(at != std::string::npos);
  size_t from = at + key.size() + 4;
  return json.substr(from, json.find_first_of(",}\n", from) - from);
}

// A scratch directory, removed at the end of the test.
struct scratch {
  fs::path dir;
  scratch() {
    dir = fs::temp_directory_path() /
          ("tdv_kite_test_" + std::to_string((long)getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~scratch() { fs::remove_all(dir); }
  fs::path write(const std::string &name, const std::string &text) const {
    fs::path p = dir / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p;
  }
};

const char good_kite[] =
    "[kite]\n"
    "a = 0 0\n"
    "b = 1 0\n"
    "c = 0.5 0.8\n"
    "d = 0.5 -0.7\n";

} // namespace

TEST_CASE("every kite case holds its expected values", "[regress][kite]") {
  std::vector<std::string> names = case_names();
  REQUIRE(names.size() >= 10);
  for (const std::string &name : names) {
    INFO("case " << name);
    fs::path exp = kites_dir / name / "expected.txt";
    REQUIRE(fs::is_regular_file(exp));
    tdv_kite k;
    tdv_kite_result r = evaluate(name, &k);
    tdv_kite_check chk;
    tdv_err err{};
    REQUIRE(tdv_kite_check_expected(exp.string().c_str(), &r, &chk, &err) ==
            TDV_OK);
    INFO(chk.detail);
    CHECK(chk.checked == 9); // every key of the result
    CHECK(chk.failed == 0);
    // Independent exact signs (GMP rationals): the kite's, and the flipped
    // kite's, which is minus the kite's (an odd permutation of the four
    // points of one determinant).
    CHECK(tdv_oracle_incircle(k.a, k.b, k.c, k.d) == r.incircle);
    CHECK(tdv_oracle_incircle(k.d, k.c, k.a, k.b) == -r.incircle);
    CHECK(r.flips == (r.incircle > 0));
    CHECK(r.handover.T_passive == r.handover.T_total - r.handover.T_active);
  }
}

TEST_CASE("scaled kites: exact sign unchanged, everything else scales by 2^k",
          "[regress][kite]") {
  // Multiplying every input by 2^k is exact, and it commutes with every
  // operation on the way to the lengths, cotangents and tensions (differences,
  // sums, hypot, the power-of-two rescaled cotangents of tdv_voronoi_cot)
  // while nothing leaves the normal range; so the results are the base
  // case's times 2^k bit for bit.  The plain-double in-circle's products of
  // four coordinates underflow (2^-400: sign 0) or overflow (2^300: NaN,
  // sign 0).
  const tdv_kite_result base = evaluate("passive_flip");
  const struct {
    const char *name;
    int k, naive;
  } scaled[] = {{"passive_flip_x2p250", 250, 1},
                {"passive_flip_x2m250", -250, 1},
                {"passive_flip_x2m400", -400, 0},
                {"passive_flip_x2p300", 300, 0}};
  for (const auto &s : scaled) {
    INFO(s.name);
    tdv_kite_result r = evaluate(s.name);
    CHECK(r.incircle == base.incircle);
    CHECK(r.flips == base.flips);
    CHECK(r.incircle_naive == s.naive);
    CHECK(r.interface_length == std::ldexp(base.interface_length, s.k));
    CHECK(r.handover.T_total == std::ldexp(base.handover.T_total, s.k));
    CHECK(r.handover.T_active == std::ldexp(base.handover.T_active, s.k));
    CHECK(r.handover.T_passive == std::ldexp(base.handover.T_passive, s.k));
  }
}

TEST_CASE("kite loading names file, line and key", "[regress][kite]") {
  const tables g;
  scratch tmp;
  struct bad {
    const char *text, *where, *what;
  };
  const bad cases[] = {
      {"[kite]\na = 0 0\nb = 1 0\nc = 0.5 -0.8\nd = 0.5 -0.7\n", ":4:", "[kite] c"},
      {"[kite]\na = 0 0\nb = 1 0\nc = 0.5 0.8\nd = 0.5 0.7\n", ":5:", "[kite] d"},
      {"[kite]\na = 0 0\nb = 1 0\nc = 3 0\nd = 0.5 -0.7\n", ":4:", "collinear"},
      {"[kite]\na = 0 0\nb = 1 0\nc = 0.5 0.8\nd = 0.5 0\n", ":5:", "collinear"},
      {"[kite]\na = 0 0\nb = 4 0\nc = 0.5 1\nd = -2 -0.5\n", ":2:", "convex at a"},
      {"[kite]\na = 0 0\nb = 4 0\nc = 3.5 1\nd = 6 -0.5\n", ":3:", "convex at b"},
      {"[kite]\na = 0 0\nb = 1 0\nc = 0.5 0.8\nd = 0.5 -0.7\ne = 1 1\n", ":6:",
       "unknown key 'e'"},
      {"[kite]\na = 0 0\nb = 1 0\nc = 0.5 0.8\nd = 0.5 x\n", ":5:", "[kite] d"},
      {"[kite]\na = 0 0\nb = 1 0\nc = 0.5 inf\nd = 0.5 -0.7\n", ":4:", "[kite] c"},
      {"[kite]\na = 0 0\nb = 1 0\nc = 0.5 0.8\nd = 0.5 -0.7\n[tension]\nab = -1 0\n",
       ":7:", "[tension] ab: negative total"},
      {"[kite]\na = 0 0\nb = 1 0\nc = 0.5 0.8\n", ":", "[kite] d is required"},
  };
  int i = 0;
  for (const bad &b : cases) {
    std::string name = "bad" + std::to_string(i++) + "/kite.ini";
    std::string path = tmp.write(name, b.text).string();
    tdv_kite k;
    tdv_err err{};
    INFO(b.text);
    CHECK(tdv_kite_load(path.c_str(), &g.exact, &k, &err) == TDV_EPARSE);
    std::string msg(err.msg);
    INFO(msg);
    CHECK(msg.find(path + b.where) != std::string::npos);
    CHECK(msg.find(b.what) != std::string::npos);
    // The program: exit 2, the same message on stderr, nothing on stdout.
    run_result rr = run_tdv("kite '" + path + "'", tmp.dir);
    CHECK(rr.status == 2);
    CHECK(rr.err.find(msg) != std::string::npos);
    CHECK(rr.out.empty());
  }
  SECTION("passive above total is legal; a missing file is TDV_EIO") {
    std::string path =
        tmp.write("ok/kite.ini", std::string(good_kite) + "[tension]\nca = 1 2\n").string();
    tdv_kite k;
    tdv_err err{};
    REQUIRE(tdv_kite_load(path.c_str(), &g.exact, &k, &err) == TDV_OK);
    CHECK(k.has_tension == 1);
    CHECK(k.ca[0] == 1.0);
    CHECK(k.ca[1] == 2.0);
    CHECK(k.ab[0] == 1.0); // default: length of ab
    CHECK(k.ab[1] == 0.0);
    std::string missing = (tmp.dir / "nowhere.ini").string();
    CHECK(tdv_kite_load(missing.c_str(), &g.exact, &k, &err) == TDV_EIO);
    CHECK(tdv_kite_load(nullptr, &g.exact, &k, &err) == TDV_EINVAL);
    CHECK(run_tdv("kite '" + missing + "'", tmp.dir).status == 2);
    CHECK(run_tdv("kite", tmp.dir).status == 2);
  }
}

TEST_CASE("kite evaluation checks kites built in code", "[regress][kite]") {
  const tables g;
  tdv_kite k{};
  const double a[2] = {0, 0}, b[2] = {1, 0}, c[2] = {0.5, 0.8}, d[2] = {0.5, -0.7};
  auto reset = [&]() {
    std::copy(a, a + 2, k.a);
    std::copy(b, b + 2, k.b);
    std::copy(c, c + 2, k.c);
    std::copy(d, d + 2, k.d);
    tdv_kite_default_tensions(&k, nullptr);
  };
  tdv_kite_result r;
  tdv_err err{};
  reset();
  REQUIRE(tdv_kite_eval(&k, &g.exact, &g.naive, &r, &err) == TDV_OK);
  // (|ab|/2)(cot alpha + cot alpha'): at c, (a-c).(b-c) = -0.25 + 0.64 =
  // 0.39 over |cross| = 0.8, at d 0.24/0.7; l = 0.5 (0.4875 + 0.342857..).
  CHECK(r.interface_length == Approx(0.5 * (0.39 / 0.8 + 0.24 / 0.7)).epsilon(1e-14));
  CHECK(r.incircle == -1);
  CHECK(r.flips == 0);
  k.c[1] = -0.8; // mis-oriented
  CHECK(tdv_kite_eval(&k, &g.exact, &g.naive, &r, &err) == TDV_EDEGEN);
  CHECK(std::string(err.msg) == "kite: c: not left of a->b (triangle a b c must "
                                "be counter-clockwise)");
  reset();
  k.d[0] = NAN;
  CHECK(tdv_kite_eval(&k, &g.exact, &g.naive, &r, &err) == TDV_ERANGE);
  reset();
  k.db[1] = INFINITY;
  CHECK(tdv_kite_eval(&k, &g.exact, &g.naive, &r, &err) == TDV_ERANGE);
  reset();
  k.bc[0] = -1.0;
  CHECK(tdv_kite_eval(&k, &g.exact, &g.naive, &r, &err) == TDV_EINVAL);
  reset();
  CHECK(tdv_kite_eval(&k, &g.exact, nullptr, &r, &err) == TDV_EINVAL);
  CHECK(tdv_kite_eval(nullptr, &g.exact, &g.naive, &r, &err) == TDV_EINVAL);
}

TEST_CASE("kite expected.txt comparator", "[regress][kite]") {
  scratch tmp;
  tdv_kite_result r{};
  r.incircle = 1;
  r.interface_length = -0.5;
  r.flips = 1;
  r.handover.T_total = 2.0;
  tdv_kite_check chk;
  tdv_err err{};
  auto check = [&](const std::string &text) {
    std::string p = tmp.write("expected.txt", text).string();
    return tdv_kite_check_expected(p.c_str(), &r, &chk, &err);
  };
  REQUIRE(check("# comment\n\nincircle 1 0\nflips true 0  # inline\n"
                "interface_length -0.5000001 1e-6\nhandover.T_total 2.5 0.1\n") ==
          TDV_OK);
  CHECK(chk.checked == 4);
  CHECK(chk.failed == 1);
  CHECK(std::string(chk.detail).find("handover.T_total got 2 want 2.5") !=
        std::string::npos);
  const std::string long_line = std::string(300, 'x') + "\n";
  const struct {
    const char *text, *what;
  } bad[] = {
      {"incircle 1 0\nbogus 1 0\n", ":2: unknown key 'bogus'"},
      {"incircle 1 0\nincircle 1 0\n", ":2: incircle given twice"},
      {"incircle 1\n", ":1: expected 'key value tolerance'"},
      {"incircle 1 0 9\n", ":1: expected 'key value tolerance'"},
      {"incircle one 0\n", ":1: incircle: 'one' is not a finite number"},
      {"flips true -1\n", ":1: flips: tolerance '-1'"},
      {"flips nan 0\n", ":1: flips: 'nan'"},
      {"# nothing\n", "no expected values"},
      {long_line.c_str(), ":1: line longer"},
  };
  for (const auto &b : bad) {
    INFO(b.text);
    CHECK(check(b.text) == TDV_EPARSE);
    CHECK(std::string(err.msg).find(b.what) != std::string::npos);
  }
  std::string missing = (tmp.dir / "none.txt").string();
  CHECK(tdv_kite_check_expected(missing.c_str(), &r, &chk, &err) == TDV_EIO);
  CHECK(tdv_kite_check_expected(nullptr, &r, &chk, &err) == TDV_EINVAL);
}

TEST_CASE("tdv kite prints the JSON of one case", "[regress][kite]") {
  scratch tmp;
  const tdv_kite_result r = evaluate("passive_flip");
  fs::path ini = kites_dir / "passive_flip" / "kite.ini";
  // A kite file and its case directory give the same object.
  for (const fs::path &arg : {ini, ini.parent_path()}) {
    run_result rr = run_tdv("kite '" + arg.string() + "'", tmp.dir);
    REQUIRE(rr.status == 0);
    CHECK(rr.err.empty());
    const std::string &j = rr.out;
    CHECK(j.front() == '{');
    CHECK(json_number(j, "incircle") == r.incircle);
    CHECK(json_number(j, "incircle_naive") == r.incircle_naive);
    CHECK(json_number(j, "incircle_naive_flipped") == r.incircle_naive_flipped);
    // %.17g round-trips: bitwise equal.
    CHECK(json_number(j, "interface_length") == r.interface_length);
    CHECK(json_word(j, "flips") == "true");
    CHECK(json_word(j, "both_illegal_naive") == "false");
    CHECK(json_number(j, "T_total") == r.handover.T_total);
    CHECK(json_number(j, "T_active") == r.handover.T_active);
    CHECK(json_number(j, "T_passive") == r.handover.T_passive);
  }
}

TEST_CASE("tdv kite DIR tabulates every case", "[regress][kite]") {
  scratch tmp;
  run_result rr = run_tdv("kite '" + kites_dir.string() + "'", tmp.dir);
  CHECK(rr.status == 0);
  CHECK(rr.err.empty());
  std::vector<std::string> names = case_names();
  size_t at = 0;
  for (const std::string &name : names) { // one row each, in sorted order
    size_t row = rr.out.find("\n" + name + " ", at);
    CHECK(row != std::string::npos);
    at = row == std::string::npos ? at : row;
  }
  CHECK(rr.out.find(std::to_string(names.size()) + " cases: " +
                    std::to_string(names.size()) + " ok, 0 failed") !=
        std::string::npos);
  SECTION("a value that does not hold: exit 1") {
    tmp.write("set/one/kite.ini", good_kite);
    tmp.write("set/one/expected.txt", "incircle 1 0\n");
    tmp.write("set/two/kite.ini", good_kite);
    tmp.write("set/two/expected.txt", "incircle -1 0\n");
    run_result bad = run_tdv("kite '" + (tmp.dir / "set").string() + "'", tmp.dir);
    CHECK(bad.status == 1);
    CHECK(bad.out.find("FAILED 1 of 1") != std::string::npos);
    CHECK(bad.out.find("incircle got -1 want 1") != std::string::npos);
    CHECK(bad.out.find("2 cases: 1 ok, 1 failed") != std::string::npos);
  }
  SECTION("a bad case file: exit 2") {
    tmp.write("set2/one/kite.ini", "[kite]\na = 0 0\n");
    run_result bad = run_tdv("kite '" + (tmp.dir / "set2").string() + "'", tmp.dir);
    CHECK(bad.status == 2);
    CHECK(bad.err.find("is required") != std::string::npos);
  }
}
