// The T1 event log ([output] events = 1, events.csv): one row per flip,
// exactly t1_total rows, each row the kite of its flip (the exact
// criterion's angle sum, LTC ranges, the orientation of the new edge); and
// the handover columns against `tdv kite`'s closed forms on a kite built
// for the purpose.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

extern "C" {
#include "tdv/tdv_fields.h"
#include "tdv/tdv_mesh_io.h"
#include "tdv/tdv_voronoi.h"
}
#include "mesh_fixtures.h"
#include "owners.h"
#include "program.h"
#include "scratch.h"

namespace {

using tdvt::scratch;

using table = std::map<std::string, std::vector<double>>;

// A CSV file with a header line, as columns by name.
table read_csv(const std::string &path) {
  std::ifstream in(path);
  std::string line, cell;
  std::vector<std::string> names;
  table cols;
  std::getline(in, line);
  std::stringstream hs(line);
  while (std::getline(hs, cell, ',')) names.push_back(cell);
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    for (size_t k = 0; std::getline(ls, cell, ','); k++)
      cols[names.at(k)].push_back(cell.empty() ? NAN : std::stod(cell));
    if (line.back() == ',') cols[names.back()].push_back(NAN);
  }
  return cols;
}

// The number after "key": in a JSON text.
double json_number(const std::string &text, const std::string &key) {
  const size_t at = text.find("\"" + key + "\":");
  REQUIRE(at != std::string::npos);
  return std::stod(text.substr(at + key.size() + 3));
}

const double kPi = 3.14159265358979323846;

} // namespace

TEST_CASE("events.csv: one row per flip, t1_total rows, each the kite of its flip",
          "[regress][events]") {
  const std::string scene = scratch("run.ini"), out = scratch("run");
  std::ofstream(scene) << "[run]\nseed = 2\nduration = 0.75\noutput_every = 10\n"
                          "[initial]\nnx = 14\nny = 10\nshear = 0.3\n"
                          "[output]\npictures = 0\nevents = 1\n";
  tdvt::run_result r = tdvt::run_tdv("run " + scene + " --out " + out, scratch("run_io"));
  REQUIRE(r.status == 0);
  const table series = read_csv(out + "/series.csv"), ev = read_csv(out + "/events.csv");
  const size_t n = ev.at("step").size();
  REQUIRE(n > 30);
  CHECK((double)n == series.at("t1_total").back());
  // Flips up to each row's step add up to that row's t1_total.
  for (size_t k = 0; k < series.at("step").size(); k++) {
    double upto = 0;
    for (double s : ev.at("step")) upto += s <= series.at("step")[k];
    CHECK(upto == series.at("t1_total")[k]);
  }
  long both_largest = 0;
  for (size_t i = 0; i < n; i++) {
    // The exact criterion flips only strict violations: alpha + alpha' > pi,
    // i.e. a negative signed interface length (|ab|/2)(cot a + cot a').
    const double a = ev.at("alpha")[i], ap = ev.at("alpha_prime")[i];
    CHECK(a + ap > kPi);
    CHECK(ev.at("length")[i] < 0);
    CHECK(ev.at("t")[i] == Approx(0.005 * ev.at("step")[i]));
    for (const char *q : {"q_abc", "q_bad", "q_dca", "q_cdb"}) {
      CHECK(ev.at(q)[i] >= 0);
      CHECK(ev.at(q)[i] <= 1);
    }
    for (const char *psi : {"psi_abc", "psi_bad", "psi_dca", "psi_cdb"}) {
      CHECK(ev.at(psi)[i] >= 0);
      CHECK(ev.at(psi)[i] <= kPi);
    }
    CHECK(ev.at("angle")[i] >= 0);
    CHECK(ev.at("angle")[i] < kPi);
    // An angle above pi/2 is the largest of its triangle; below pi/3 it is not.
    if (a > kPi / 2) CHECK(ev.at("alpha_largest")[i] == 1);
    if (a < kPi / 3) CHECK(ev.at("alpha_largest")[i] == 0);
    both_largest += ev.at("alpha_largest")[i] == 1 && ev.at("alpha_prime_largest")[i] == 1;
  }
  CHECK(both_largest > 0);
  // qmin of a face is empty until a flip has recreated it; then it is at
  // most its q right after its previous flip (its T1 cycle starts at the
  // end of that step, tdv_cycles.h, with this q up to the round-off of the
  // step's gauge: 1e-12) and at least 0.  Faces keep their ids across
  // flips, so the previous flip of face f is the last earlier row naming
  // f.  (A face flipped and flipped back within one step is not recreated:
  // then qmin may be empty though an earlier row names it.)
  long followed = 0;
  for (size_t i = 0; i < n; i++)
    for (int side = 0; side < 2; side++) {
      const double f = ev.at(side ? "face1" : "face0")[i];
      const double qmin = ev.at(side ? "qmin_bad" : "qmin_abc")[i];
      double after = NAN;
      for (size_t j = 0; j < i; j++) {
        if (ev.at("face0")[j] == f) after = ev.at("q_dca")[j];
        if (ev.at("face1")[j] == f) after = ev.at("q_cdb")[j];
      }
      INFO("row " << i << " face " << f);
      if (std::isnan(after)) CHECK(std::isnan(qmin));
      if (!std::isnan(qmin)) {
        CHECK(qmin <= after + 1e-12);
        CHECK(qmin >= 0);
        followed++;
      }
    }
  CHECK(followed > 10);
}

TEST_CASE("events.csv: the handover columns are tdv kite's closed forms", "[regress][events]") {
  // A 7 x 7 equilateral lattice (spacing 1) whose central kite is squashed:
  // both apices moved to 0.45 from the shared edge, so each apex angle is
  // 2 atan(0.5 / 0.45) = 96 degrees and the edge violates Delaunay.  Every
  // half-edge's total tension is its length (the flattening then has
  // nothing to do: area terms off, mu_area = 0) and the passive parts are
  // 0.05 (e mod 4).  One step of dt = 1e-9 changes tensions and positions
  // by ~1e-9, so the first flip's handover must be that of the kite file
  // built from the mesh file, to ~1e-8: T_active = 2 <Ta of the outer
  // half-edges inside the kite> - Ta(old), T_passive = |cd| - T_active
  // (tdv_t1.h; cases/kites/README.md).
  tdvt::tri_list t = tdvt::lattice(7, 7, 1.0);
  const int a = 3 * 7 + 3, b = a + 1;     // the central edge of row 3
  const int c = 4 * 7 + 4, d = 2 * 7 + 4; // its apices (odd rows sit half a spacing right)
  const double mx = 0.5 * (t.xy[2 * a] + t.xy[2 * b]), my = t.xy[2 * a + 1];
  REQUIRE(std::fabs(t.xy[2 * c] - mx) < 1e-12); // c and d sit above and below the midpoint
  REQUIRE(std::fabs(t.xy[2 * d] - mx) < 1e-12);
  t.xy[2 * c + 1] = my + 0.45;
  t.xy[2 * d + 1] = my - 0.45;
  tdv_err err{};
  tdvt::mesh_ptr m = tdvt::build(t, &err);
  REQUIRE(m);
  tdvt::fields_ptr owner(tdv_fields_alloc(2 * m->ne, &err));
  REQUIRE(owner);
  tdv_fields *f = owner.get();
  tdv_fields_set_geometric(f, m.get());
  for (tdv_idx h = 0; h < f->nhe; h++) f->Tp[h] = 0.05 * ((h / 2) % 4);
  std::vector<double> cc(2 * m->nf);
  tdv_geom geo = tdvt::exact_geom();
  REQUIRE(tdv_voronoi_vertices(m.get(), &geo, cc.data(), &err) == TDV_OK);
  const std::string mesh = scratch("kite.mesh");
  REQUIRE(tdv_mesh_io_write_path(mesh.c_str(), m.get(), f, cc.data(), nullptr, "test", &err) ==
          TDV_OK);

  const std::string scene = scratch("kite_run.ini"), out = scratch("kite_run");
  std::ofstream(scene) << "[run]\nseed = 1\nduration = 1e-9\ndt = 1e-9\n"
                          "[initial]\nkind = file\nfile = " << mesh << "\n"
                          "[flatten]\nmu_area = 0\n[output]\npictures = 0\nevents = 1\n";
  REQUIRE(tdvt::run_tdv("run " + scene + " --out " + out, scratch("kite_run_io")).status == 0);
  const table ev = read_csv(out + "/events.csv");
  REQUIRE(ev.at("step").size() >= 1);

  // The first flip's kite, from the mesh file's state.
  const int ka = (int)ev.at("a")[0], kb = (int)ev.at("b")[0], kc = (int)ev.at("c")[0],
            kd = (int)ev.at("d")[0];
  auto edge_of = [&](int u, int v) {
    for (tdv_idx h = 0; h < 2 * m->ne; h++)
      if (m->he_orig[h] == u && tdv_mesh_he_dest(m.get(), h) == v) return h;
    FAIL("no half-edge " << u << " -> " << v);
    return (tdv_idx)-1;
  };
  std::ostringstream kite;
  kite.precision(17);
  kite << "[kite]\n";
  const char *names[4] = {"a", "b", "c", "d"};
  const int ids[4] = {ka, kb, kc, kd};
  for (int i = 0; i < 4; i++)
    kite << names[i] << " = " << m->x[ids[i]] << " " << m->y[ids[i]] << "\n";
  kite << "[tension]\n";
  const int pairs[5][2] = {{ka, kb}, {kb, kc}, {kc, ka}, {ka, kd}, {kd, kb}};
  const char *keys[5] = {"ab", "bc", "ca", "ad", "db"};
  for (int i = 0; i < 5; i++) {
    const tdv_idx h = edge_of(pairs[i][0], pairs[i][1]);
    kite << keys[i] << " = " << f->T[h] << " " << f->Tp[h] << "\n";
  }
  const std::string kite_file = scratch("first_flip.ini");
  std::ofstream(kite_file) << kite.str();
  tdvt::run_result k = tdvt::run_tdv("kite " + kite_file, scratch("kite_io"));
  REQUIRE(k.status == 0);
  CHECK(json_number(k.out, "incircle") == 1);
  const double tol = 1e-7;
  CHECK(ev.at("Ta_after")[0] == Approx(json_number(k.out, "T_active")).margin(tol));
  CHECK(ev.at("Tp_after")[0] == Approx(json_number(k.out, "T_passive")).margin(tol));
  CHECK(ev.at("length")[0] == Approx(json_number(k.out, "interface_length")).margin(tol));
  const tdv_idx hab = edge_of(ka, kb);
  CHECK(ev.at("Ta_before")[0] == Approx(f->T[hab] - f->Tp[hab]).margin(tol));
  CHECK(ev.at("Tp_before")[0] == Approx(f->Tp[hab]).margin(tol));
  // The squashed kite's apex angles, 96.0 degrees each, both the largest.
  if (ka == a && kb == b) {
    CHECK(ev.at("alpha")[0] == Approx(2 * std::atan(0.5 / 0.45)).margin(1e-7));
    CHECK(ev.at("alpha_largest")[0] == 1);
    CHECK(ev.at("alpha_prime_largest")[0] == 1);
  }
}
