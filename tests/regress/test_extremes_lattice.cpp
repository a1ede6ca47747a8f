// test_extremes_lattice.cpp -- the exactly co-circular square lattice:
// no flip with exact predicates, a flip cycle stopped by the cap with plain
// doubles, and a deterministic run from it (the same with plain doubles).
// Its mesh-level cases are in cases/t1 (cocircular_lattice*).
#include "extremes_support.h"

using namespace tdvx;

namespace {

// The ids listed after "last edges flipped:" in a flip-cycle message.
std::vector<tdv_idx> cycle_edges(const std::string &msg) {
  std::vector<tdv_idx> ids;
  size_t at = msg.find("last edges flipped:");
  if (at == std::string::npos) return ids;
  std::stringstream ss(msg.substr(at + 19));
  for (int id; ss >> id;) ids.push_back(id);
  return ids;
}

// Interior edges whose kite the naive table calls illegal both ways, in the
// four evaluations a flip sequence meets (test_lawson.cpp): (a, b, c; d),
// then the new diagonal (d, c, a; b), ab again as (b, a, d; c), cd as
// (c, d, b; a).
std::set<tdv_idx> naive_cycling(const tdv_mesh *m) {
  std::set<tdv_idx> s;
  const tdv_geom &nv = geo().naive;
  for (tdv_idx e = 0; e < m->ne; e++) {
    tdv_idx k[4];
    double p[4][2];
    if (!tdv_mesh_edge_interior(m, e)) continue;
    tdv_mesh_kite(m, e, k, nullptr);
    for (int i = 0; i < 4; i++) {
      p[i][0] = m->x[k[i]];
      p[i][1] = m->y[k[i]];
    }
    if (nv.incircle(p[0], p[1], p[2], p[3]) > 0 && nv.incircle(p[3], p[2], p[0], p[1]) > 0 &&
        nv.incircle(p[1], p[0], p[3], p[2]) > 0 && nv.incircle(p[2], p[3], p[1], p[0]) > 0)
      s.insert(e);
  }
  return s;
}

} // namespace

TEST_CASE("an exactly co-circular lattice: no flip with exact predicates, a capped cycle with plain doubles",
          "[regress][extremes][t1]") {
  // square_lattice: every diagonal's kite is a rectangle, in-circle sign 0
  // (GMP confirms), so the exact criterion (only a strict violation flips,
  // tdv_t1.h) flips nothing, whether the spacing is a dyadic 7/8 or the
  // rounded 0.3.  With spacing 0.3 the coordinates 0.3 i are rounded, the
  // plain-double determinant of a rectangle is round-off of either sign,
  // and 8 of the 42 squares of the 8 x 7 lattice come out "illegal" in all
  // four evaluations of a flip and its flip back (measured; nothing special
  // about 0.3 but that it rounds): the stage flips one of them back and
  // forth until max_flips, returns TDV_ENOCONV naming the edges it was
  // flipping, and leaves a valid mesh.
  for (double a : {0.875, 0.3}) {
    INFO("spacing " << a);
    mesh_ptr m = tdvt::build(square_lattice(8, 7, a));
    REQUIRE(m);
    int zero = 0;
    for (tdv_idx e = 0; e < m->ne; e++) {
      tdv_idx k[4];
      double p[4][2];
      if (!tdv_mesh_edge_interior(m.get(), e)) continue;
      tdv_mesh_kite(m.get(), e, k, nullptr);
      for (int i = 0; i < 4; i++) {
        p[i][0] = m->x[k[i]];
        p[i][1] = m->y[k[i]];
      }
      zero += is_diagonal(m.get(), e, 8) && tdv_oracle_incircle(p[0], p[1], p[2], p[3]) == 0;
    }
    CHECK(zero == 7 * 6);
    mesh_ptr l = clone(m.get());
    tdv_t1_opts o = tdv_t1_opts_default();
    tdv_t1_report rep{-1, -1};
    tdv_err err{};
    CHECK(tdv_t1_stage(l.get(), nullptr, &geo().exact, &o, 0, nullptr, nullptr, 0, NULL, &rep, &err) == TDV_OK);
    CHECK(rep.flips == 0);
    CHECK(canonical(l.get()) == canonical(m.get()));

    std::set<tdv_idx> cyc = naive_cycling(m.get());
    if (a == 0.875) {
      // Small multiples of 1/8: every naive product is exact, sign 0.
      CHECK(cyc.empty());
      continue;
    }
    CHECK(cyc.size() == 8);
    o.max_flips = 25;
    CHECK(tdv_t1_stage(l.get(), nullptr, &geo().naive, &o, 0, nullptr, nullptr, 0, NULL, &rep, &err) ==
          TDV_ENOCONV);
    std::string msg(err.msg);
    INFO(msg);
    CHECK(rep.flips == 25);
    CHECK(msg.find("more than 25 flips in one stage (a flip cycle)") != std::string::npos);
    std::vector<tdv_idx> ids = cycle_edges(msg);
    CHECK(ids.size() == 8);
    for (tdv_idx e : ids) CHECK(cyc.count(e) == 1);
    CHECK(tdv_mesh_check(l.get(), &geo().exact, nullptr) == TDV_OK);
  }
}

TEST_CASE("`tdv run` on the exactly co-circular lattice: deterministic, and the same with plain doubles",
          "[regress][extremes][run]") {
  // The 8 x 7 square lattice at spacing 7/8 (mean edge 0.98) written as a
  // final.mesh with tensions = lengths, run for 2 tau (400 steps).  At t = 0
  // every diagonal is exactly four-fold and none flips; the feedback makes
  // the diagonals' tensions differ from their legs', the flattening moves
  // the vertices (the homeostatic boundary ring differs from the interior),
  // the kites leave co-circularity and T1s follow (measured: 20 in the
  // first 20 steps, 57 by t = 2).  Two runs give the same bytes.
  //   With [geometry] predicates = naive the run is byte-identical too
  // (measured): at t = 0 the naive determinants of these small multiples
  // of 1/8 are exact (sign 0, as above), and afterwards no kite the run
  // tests comes close enough to co-circular for plain doubles to get the
  // sign wrong.  Had one, the outputs would differ, or a cycle would end
  // the run with exit 1 and the flip cap's message naming the edges.
  std::string dir = tdvt::scratch_dir("cocircular_run");
  mesh_ptr m = tdvt::build(square_lattice(8, 7, 0.875));
  REQUIRE(m);
  fields_ptr f(tdv_fields_alloc(2 * m->ne, nullptr));
  tdv_fields_set_geometric(f.get(), m.get());
  std::string mesh = dir + "/square.mesh";
  write_mesh(mesh, m.get(), f.get());
  std::string scene = file_scene(dir, mesh, "duration = 2\noutput_every = 20");
  for (const char *tag : {"a", "b"}) {
    run_result r = run_tdv("run '" + scene + "' --out '" + dir + "/" + tag + "'", dir);
    INFO(r.err);
    REQUIRE(r.status == 0);
  }
  run_result r = run_tdv("run '" + scene + "' --set geometry.predicates=naive --out '" + dir + "/n'", dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  for (const char *file : {"/series.csv", "/final.mesh"}) {
    std::string a = slurp(dir + "/a" + file), b = slurp(dir + "/b" + file), n = slurp(dir + "/n" + file);
    REQUIRE(a.size() > 1000);
    CHECK(a == b);
    CHECK(a == n);
  }
  // The T1s happened: t1_total of the last row.
  std::string series = slurp(dir + "/a/series.csv");
  std::string last = series.substr(series.rfind('\n', series.size() - 2) + 1);
  std::vector<std::string> cols;
  std::stringstream ls(last);
  for (std::string c; std::getline(ls, c, ',');) cols.push_back(c);
  REQUIRE(cols.size() > 4);
  CHECK(cols[0] == "400");
  CHECK(std::stol(cols[3]) > 20);
}
