// sweep_testing.h -- what the sweep tests of both engines share
// (test_sweep.cpp, test_slurm.cpp): scratch folders, small sweep files,
// summary.csv rows and the check of a finished run's row against its own
// series.csv and eq:total-CE.
#ifndef TDVT_SWEEP_TESTING_H
#define TDVT_SWEEP_TESTING_H

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "program.h"
#include "scratch.h"

namespace tdvt {
namespace sweep {

inline std::string dir_of(const std::string &name) { return tdvt::scratch(name); }

inline std::string write_sweep(const std::string &name, const std::string &text) {
  const std::string path = dir_of(name + ".ini");
  std::ofstream(path) << text;
  return path;
}

/** A small run scene (9 lines, so a [sweep] section after it starts on
 *  line 10): seed 5, nx x ny lattice, a row every `every` steps. */
inline std::string base(double duration, int nx = 8, int ny = 6, int every = 10) {
  std::ostringstream s;
  s << "[run]\nseed = 5\nduration = " << duration << "\noutput_every = " << every
    << "\n[initial]\nnx = " << nx << "\nny = " << ny << "\n[output]\npictures = 0\n";
  return s.str();
}

/** 2 x 2 points x 2 replicates of tiny runs (seeds 7 and 8). */
inline const std::string kGrid =
    "[run]\nseed = 7\nduration = 0.1\noutput_every = 5\n[initial]\nnx = 8\nny = 6\n"
    "[output]\npictures = 0\n[sweep]\ninitial.shear = 0.1, 0.3\ninitial.noise = 0.05:0.1:2\n"
    "replicates = 2\n";

/** The header of its summary.csv: the contract of tdv_sweep.h. */
inline const std::string kGridHeader =
    "point,replicate,seed,status,message,initial.shear,initial.noise,cells,q_init,N_init,"
    "aspect_ratio_final,aspect_ratio_peak,aspect_ratio_late,elongation_final,elongation_peak,"
    "elongation_late,t1_total,a_pred_fit,a_pred_exact";

/** The lines of a text, without their newlines. */
inline std::vector<std::string> rows_of(const std::string &text) {
  std::vector<std::string> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) rows.push_back(line);
  return rows;
}

/** The fields of a summary.csv row (the quoted message as one). */
inline std::vector<std::string> fields_of(const std::string &row) {
  std::vector<std::string> f(1);
  bool quoted = false;
  for (size_t i = 0; i < row.size(); i++) {
    const char c = row[i];
    if (c == '"' && quoted && i + 1 < row.size() && row[i + 1] == '"') f.back() += c, i++;
    else if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) f.emplace_back();
    else f.back() += c;
  }
  return f;
}

/** A finished run's row of the grid sweep written to out: status 0, and
 *  the statistics of its own series.csv (first and last rows) and
 *  eq:total-CE with the fitted h from its N(0): a = 3^{N0 (3/2 - N0/4) /
 *  (2 sigma^2)}, sigma = pi/5 (tdv_sweep.h, docs/meanfield.md). */
inline void check_finished_row(const std::string &row, const std::string &out) {
  const std::vector<std::string> f = fields_of(row);
  REQUIRE(f.size() == 19);
  CHECK(f[3] == "0");
  const std::vector<std::string> series =
      rows_of(tdvt::slurp(out + "/runs/" + f[0] + "_r" + f[1] + "/series.csv"));
  REQUIRE(series.size() >= 3);
  auto col = [](const std::string &line, int k) {
    std::istringstream in(line);
    std::string cell;
    for (int i = 0; i <= k; i++) std::getline(in, cell, ',');
    return std::stod(cell);
  };
  // series.csv columns: step,t,cells,t1_total,t1_rate,q,N,Q,theta,
  // elongation,aspect_ratio (tdv_sim.h).
  CHECK(std::stod(f[7]) == col(series[1], 2));                  // cells
  CHECK(std::stod(f[8]) == col(series[1], 5));                  // q_init
  CHECK(std::stod(f[9]) == col(series[1], 6));                  // N_init
  CHECK(std::stod(f[10]) == col(series.back(), 10));            // aspect_ratio_final
  CHECK(std::stod(f[13]) == col(series.back(), 9));             // elongation_final
  CHECK(std::stod(f[16]) == col(series.back(), 3));             // t1_total
  CHECK(std::stod(f[11]) >= std::stod(f[10]));                  // peak >= final
  const double N0 = std::stod(f[9]), sigma = 3.14159265358979323846 / 5;
  CHECK(std::stod(f[17]) == Approx(std::pow(3.0, N0 * (1.5 - N0 / 4) / (2 * sigma * sigma))));
  CHECK(std::stod(f[18]) < std::stod(f[17]));
}

} // namespace sweep
} // namespace tdvt

#endif
