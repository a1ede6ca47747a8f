// The predicates part of `tdv bench` (core_c/bench/bench_predicates.c) in its
// quick form, into a fresh folder: the three CSV files have exactly their
// documented columns and rows, the exact modes are never wrong (signs: no
// disagreement with the GMP oracle; circumcentres: 0 ulps from the correctly
// rounded centre), and the plain-double modes are wrong on the adversarial
// inputs, which is what the benchmark is there to show.  No timing is
// asserted beyond "a positive finite number was written".
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

extern "C" {
#include "bench_predicates.h"
}
#include "program.h"

namespace {

using row = std::vector<std::string>;
using csv = tdvt::csv_text;

csv read_csv(const std::string &path) {
  csv c = tdvt::read_csv_text(path);
  REQUIRE(!c.header.empty());
  return c;
}

double number(const std::string &s) { return tdvt::cell_number(s); }

}  // namespace

TEST_CASE("bench predicates, quick: columns, rows, exact modes never wrong", "[regress]") {
  char tmpl[] = "/tmp/tdv_test_bench_predicates_XXXXXX";
  REQUIRE(mkdtemp(tmpl) != nullptr);
  const std::string dir = tmpl;
  // One run (seconds) feeds every check below, so no SECTIONs: Catch2
  // would rerun the body once per section.
  REQUIRE(tdv_bench_predicates(dir.c_str(), 1) == 0);

  {  // predicates.csv
    const csv c = read_csv(dir + "/predicates.csv");
    CHECK(c.header == "predicate,mode,inputs,calls,ns_per_call,wrong");
    REQUIRE(c.rows.size() == 12);
    std::set<std::string> seen;
    std::map<std::string, long> wrong;
    for (const row &r : c.rows) {
      REQUIRE(r.size() == 6);
      const std::string key = r[0] + "/" + r[1] + "/" + r[2];
      seen.insert(key);
      CHECK((r[0] == "orient2d" || r[0] == "incircle"));
      CHECK((r[1] == "naive" || r[1] == "exact"));
      CHECK((r[2] == "random" || r[2] == "near_degenerate" || r[2] == "cocircular"));
      CHECK(number(r[3]) >= 1e5);
      const double ns = number(r[4]);
      CHECK(std::isfinite(ns));
      CHECK(ns > 0);
      wrong[key] = static_cast<long>(number(r[5]));
      INFO(key);
      if (r[1] == "exact") CHECK(wrong[key] == 0);
    }
    CHECK(seen.size() == 12);  // every combination once
    // Plain doubles get signs wrong a few ulps from degeneracy and on exact
    // co-circular / collinear inputs (the inputs are the same in every run).
    for (const char *p : {"orient2d", "incircle"})
      for (const char *in : {"near_degenerate", "cocircular"}) {
        INFO(p << " " << in);
        CHECK(wrong[std::string(p) + "/naive/" + in] > 0);
      }
  }

  {  // constructions.csv
    const csv c = read_csv(dir + "/constructions.csv");
    CHECK(c.header == "triangles,mode,count,max_ulps,mean_ulps,ns_per_call");
    REQUIRE(c.rows.size() == 4);
    std::map<std::string, double> max_ulps;
    for (const row &r : c.rows) {
      REQUIRE(r.size() == 6);
      CHECK((r[0] == "well_shaped" || r[0] == "skinny"));
      CHECK((r[1] == "double" || r[1] == "exact"));
      CHECK(number(r[2]) > 0);
      CHECK(number(r[4]) <= number(r[3]));
      CHECK(number(r[5]) > 0);
      max_ulps[r[0] + "/" + r[1]] = number(r[3]);
    }
    // Exact then rounded once is the correctly rounded centre.
    CHECK(max_ulps["well_shaped/exact"] == 0);
    CHECK(max_ulps["skinny/exact"] == 0);
    // The closed formula in double loses accuracy as the triangle flattens.
    CHECK(max_ulps["skinny/double"] > max_ulps["well_shaped/double"]);
  }

  {  // degeneracy.csv
    const csv c = read_csv(dir + "/degeneracy.csv");
    CHECK(c.header == "k,perturbation,mode,calls,ns_per_call,wrong");
    REQUIRE(c.rows.size() == 2 * 53);
    for (size_t i = 0; i < c.rows.size(); ++i) {
      const row &r = c.rows[i];
      REQUIRE(r.size() == 6);
      const int k = static_cast<int>(number(r[0]));
      CHECK(k == static_cast<int>(i / 2));
      CHECK(number(r[1]) == std::ldexp(1.0, -k));
      CHECK(r[2] == (i % 2 ? "exact" : "naive"));
      CHECK(number(r[3]) > 0);
      INFO("k = " << k);
      if (r[2] == "exact") CHECK(number(r[5]) == 0);
    }
  }

  CHECK(std::ifstream(dir + "/predicates.meta").good());
  std::filesystem::remove_all(dir);
}
