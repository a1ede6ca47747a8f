// test_mesh_cases.cpp -- the mesh-level T1 cases of cases/t1 through the
// code of `tdv case` (tdv_case_load, tdv_case_run, tdv_case_check_expected),
// each checked against its expected.txt (derived in cases/t1/README.md);
// then the program: its table, exit 1 when a case differs, exit 2 naming
// file:line for bad input, a case without expected.txt, a run's scene.ini
// as case.ini, and a failed run's last good state turned into a case as
// its message says.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

extern "C" {
#include "tdv/tdv_case.h"
}
#include "program.h"
#include "scratch.h"

namespace fs = std::filesystem;

namespace {

const fs::path cases_dir = fs::path(TDV_SOURCE_DIR) / "cases" / "t1";

std::vector<std::string> case_names() {
  std::vector<std::string> names;
  for (const auto &ent : fs::directory_iterator(cases_dir))
    if (ent.is_directory()) names.push_back(ent.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A fresh scratch folder.
fs::path scratch(const std::string &name) { return tdvt::scratch_dir(name); }

void write(const fs::path &p, const std::string &text) {
  std::ofstream f(p);
  f << text;
}

// Load and run one case folder; REQUIREs success.
tdv_case_result run_case(const fs::path &dir) {
  tdv_case c;
  tdv_case_result r{};
  tdv_err err{};
  tdv_status st = tdv_case_load(dir.string().c_str(), &c, &err);
  if (st == TDV_OK) {
    tdv_geom geo;
    tdv_geom_cgal(&geo, c.predicates, TDV_CONSTRUCTIONS_DOUBLE);
    st = tdv_case_run(&c, &geo, &r, &err);
  }
  tdv_case_free(&c);
  INFO(dir << ": " << err.msg);
  REQUIRE(st == TDV_OK);
  return r;
}

tdv_kite_check check(const fs::path &expected, const tdv_case_result &r, tdv_status want,
                     const std::string &message = "") {
  tdv_kite_check chk{};
  tdv_err err{};
  CHECK(tdv_case_check_expected(expected.string().c_str(), &r, &chk, &err) == want);
  if (!message.empty()) {
    INFO(err.msg);
    CHECK(std::string(err.msg).find(message) != std::string::npos);
  }
  return chk;
}

} // namespace

TEST_CASE("every case of cases/t1 gives its expected outcome", "[regress][mesh_case]") {
  const std::vector<std::string> names = case_names();
  REQUIRE(names.size() == 7);
  for (const std::string &name : names) {
    INFO(name);
    tdv_case_result r = run_case(cases_dir / name);
    tdv_kite_check chk = check(cases_dir / name / "expected.txt", r, TDV_OK);
    INFO(chk.detail);
    CHECK(chk.failed == 0);
    CHECK(chk.checked == 2 + 4 * r.flips); // flips, refused, then each flip's four lines
    tdv_case_result_free(&r);
  }
}

TEST_CASE("the rhombi flip most negative first with the closed-form handover",
          "[regress][mesh_case]") {
  // The values of cases/t1/README.md, independently of expected.txt:
  // l = (u^2 - 1)/u, T = 2u, Ta = 2 sqrt(1 + u^2) - 2.
  tdv_case_result r = run_case(cases_dir / "two_rhombi_order");
  REQUIRE(r.flips == 2);
  const double u[2] = {0.9, 0.95};
  const tdv_idx a[2] = {4, 0}, c[2] = {6, 2};
  for (int k = 0; k < 2; k++) {
    CHECK(r.flip[k].a == a[k]);
    CHECK(r.flip[k].b == a[k] + 1);
    CHECK(r.flip[k].c == c[k]);
    CHECK(r.flip[k].d == c[k] + 1);
    CHECK(r.flip[k].handover.T_total == Approx(2 * u[k]).epsilon(1e-15));
    CHECK(r.flip[k].handover.T_active == Approx(2 * std::sqrt(1 + u[k] * u[k]) - 2).epsilon(1e-14));
    CHECK(r.flip[k].handover.T_passive ==
          Approx(2 * u[k] - 2 * std::sqrt(1 + u[k] * u[k]) + 2).epsilon(1e-14));
  }
  tdv_case_result_free(&r);
}

TEST_CASE("expected.txt: differences are counted and named, bad lines name file:line",
          "[regress][mesh_case]") {
  tdv_case_result r = run_case(cases_dir / "two_rhombi_order");
  const fs::path dir = scratch("expected");
  const fs::path p = dir / "expected.txt";

  write(p, "# comment\nflips 3 0\nrefused 0 0\nflip 1 5 4 7 6  # either order\n"
           "flip 2 0 1 2 9\nflip 3 0 1 2 3\nhandover 1 T_total 1.8 1e-15\n"
           "handover 2 T_active 0 1e-3\nhandover 4 T_passive 1 0\n");
  tdv_kite_check chk = check(p, r, TDV_OK);
  CHECK(chk.checked == 8);
  CHECK(chk.failed == 5);
  const std::string detail(chk.detail);
  INFO(detail);
  CHECK(detail.find("flips got 2 want 3") != std::string::npos);
  CHECK(detail.find("flip 2 got 0-1 -> 2-3 want 0-1 -> 2-9") != std::string::npos);
  CHECK(detail.find("flip 3 got none (2 flips)") != std::string::npos);
  CHECK(detail.find("handover 2 T_active got 0.7586") != std::string::npos);
  CHECK(detail.find("handover 4 T_passive got none") != std::string::npos);

  const struct {
    const char *text, *message;
  } bad[] = {
      {"flips 2 0\nflops 1 0\n", ":2: unknown key 'flops'"},
      {"flips 2 0\nflips 2 0\n", ":2: the same line given twice"},
      {"flips 2\n", ":1: expected '<flips|refused> N TOL'"},
      {"flips 2 -1\n", ":1: flips: tolerance '-1' is not a finite number >= 0"},
      {"flips two 0\n", ":1: flips: 'two' is not a finite number"},
      {"flips 2 0\nflip 0 0 1 2 3\n", ":2: flip: K must be an integer >= 1"},
      {"flips 2 0\nflip 1 0 1 2 x\n", ":2: flip: vertex ids must be integers >= 0"},
      {"flips 2 0\nflip 1 0 1 2\n", ":2: expected 'flip K A B C D'"},
      {"flips 2 0\nhandover 1 T_new 1 0\n", ":2: handover: KEY must be"},
      {"flips 2 0\nhandover 1 T_total nan 0\n", ":2: handover 1 T_total: 'nan' is not"},
      {"refused 0 0\n", ": no 'flips' line"},
  };
  for (const auto &b : bad) {
    INFO(b.text);
    write(p, b.text);
    check(p, r, TDV_EPARSE, p.string() + b.message);
  }
  check(dir / "missing.txt", r, TDV_EIO, "cannot open");
  tdv_case_result_free(&r);
}

TEST_CASE("tdv case: a table, exit 1 when a case differs, 2 for bad input", "[regress][mesh_case]") {
  tdvt::run_result res = tdvt::run_tdv("case " + cases_dir.string(), tdvt::scratch("io"));
  CHECK(res.status == 0);
  CHECK(res.out.find("two_rhombi_order                2       0  4-5>6-7,0-1>2-3  ok (10)") !=
        std::string::npos);
  CHECK(res.out.find("7 cases: 7 ok, 0 failed, 0 without expected.txt, 0 errors") !=
        std::string::npos);

  // A copy of a case with one value changed differs: exit 1, named.
  const fs::path dir = scratch("suite");
  for (const char *name : {"four_fold_kite", "two_rhombi_order"})
    fs::copy(cases_dir / name, dir / name);
  write(dir / "two_rhombi_order" / "expected.txt", "flips 2 0\nflip 1 0 1 2 3\n");
  res = tdvt::run_tdv("case " + dir.string(), dir.string() + "_io");
  CHECK(res.status == 1);
  CHECK(res.out.find("FAILED 1 of 2") != std::string::npos);
  CHECK(res.out.find("flip 1 got 4-5 -> 6-7 want 0-1 -> 2-3") != std::string::npos);

  // A case without expected.txt is run and shown, not checked; one case
  // folder also prints its outcome in the syntax of expected.txt.
  fs::remove(dir / "two_rhombi_order" / "expected.txt");
  res = tdvt::run_tdv("case " + (dir / "two_rhombi_order").string(), dir.string() + "_io");
  CHECK(res.status == 0);
  CHECK(res.out.find("  none\n") != std::string::npos);
  CHECK(res.out.find("flip 1 4 5 6 7\nhandover 1 T_total 1.8") != std::string::npos);

  // Bad input: exit 2 naming file:line.
  write(dir / "four_fold_kite" / "case.ini", "[t1]\nthreshold = -1\n");
  res = tdvt::run_tdv("case " + dir.string(), dir.string() + "_io");
  CHECK(res.status == 2);
  CHECK(res.err.find((dir / "four_fold_kite" / "case.ini").string() + ":2:") != std::string::npos);
  fs::remove(dir / "four_fold_kite" / "case.ini");
  write(dir / "four_fold_kite" / "expected.txt", "flips 0 0\nflip 1 0 1\n");
  res = tdvt::run_tdv("case " + dir.string(), dir.string() + "_io");
  CHECK(res.status == 2);
  CHECK(res.err.find("expected.txt:2: expected 'flip K A B C D'") != std::string::npos);
  res = tdvt::run_tdv("case " + (dir / "nothing").string(), dir.string() + "_io");
  CHECK(res.status == 2);
  res = tdvt::run_tdv("case --bogus", dir.string() + "_io");
  CHECK(res.status == 2);
}

TEST_CASE("case.ini takes the scene's T1 keys and ranges, and a run's scene.ini serves as one",
          "[regress][mesh_case]") {
  // The square kite is co-circular (l = 0): it flips only under a
  // threshold >= 0, here 0.06, given directly or in a whole scene.
  const fs::path dir = scratch("ini");
  fs::copy(cases_dir / "four_fold_kite", dir / "kite");
  const fs::path ini = dir / "kite" / "case.ini";
  write(ini, "[run]\nseed = 7\nduration = 1\n[initial]\nnx = 5\n[t1]\nthreshold = 0.06\n"
             "refractory = 20\n[geometry]\npredicates = naive\n");
  tdv_case c;
  tdv_err err{};
  REQUIRE(tdv_case_load((dir / "kite").string().c_str(), &c, &err) == TDV_OK);
  CHECK(c.t1.threshold == 0.06);
  CHECK(c.t1.refractory == 20);
  CHECK(c.predicates == TDV_PREDICATES_NAIVE);
  tdv_case_free(&c);
  tdv_case_result r = run_case(dir / "kite");
  CHECK(r.flips == 1);
  tdv_case_result_free(&r);

  write(ini, "[t1]\nthreshold = 0.06\nmu = 1\n");
  CHECK(tdv_case_load((dir / "kite").string().c_str(), &c, &err) == TDV_EPARSE);
  CHECK(std::string(err.msg).find(ini.string() + ":3:") != std::string::npos);
  write(ini, "[t1]\nthreshold = 11\n");  // the scene's range is [0, 10]
  CHECK(tdv_case_load((dir / "kite").string().c_str(), &c, &err) == TDV_EPARSE);
  fs::remove(dir / "kite" / "final.mesh");
  CHECK(tdv_case_load((dir / "kite").string().c_str(), &c, &err) == TDV_EIO);
  CHECK(tdv_case_load(nullptr, &c, &err) == TDV_EINVAL);
}

TEST_CASE("a failed run's last good state becomes a case as its message says",
          "[regress][mesh_case]") {
  // One Newton solve cannot reach gtol = 1e-15: step 1 fails and the
  // message gives the commands; they must work as given (with CASE a
  // folder of ours and the run's scene.ini as case.ini).
  const fs::path dir = scratch("from_run");
  write(dir / "scene.ini", "[run]\nseed = 3\nduration = 0.05\n[initial]\nnx = 10\nny = 8\n"
                           "[flatten]\nmax_iter = 1\ngtol = 1e-15\n[output]\npictures = 0\n");
  const std::string out = (dir / "out").string();
  tdvt::run_result res =
      tdvt::run_tdv("run " + (dir / "scene.ini").string() + " --out " + out, out + "_io");
  REQUIRE(res.status == 1);
  const std::string command = "mkdir -p CASE && cp " + out + "/final.mesh CASE/ && tdv case CASE";
  REQUIRE(res.err.find(command) != std::string::npos);
  const fs::path kase = dir / "CASE";
  fs::create_directories(kase);
  fs::copy(out + "/final.mesh", kase / "final.mesh");
  fs::copy(out + "/scene.ini", kase / "case.ini");
  res = tdvt::run_tdv("case " + kase.string(), out + "_io");
  CHECK(res.status == 0);
  CHECK(res.out.find("# outcome of one T1 stage on " + kase.string() + "/final.mesh") !=
        std::string::npos);
  CHECK(res.out.find("\nflips ") != std::string::npos);
}
