// test_meanfield_scene.cpp -- the mean-field scene (meanfield_scene.c): the
// cases load, the resolved scene loads back to the same values, and every
// bad input is TDV_EPARSE naming file:line (or --set) and the key.
#include "meanfield_testing.h"

#include <cstring>

namespace {

tdv_status load_text(const std::string &name, const std::string &text, tdv_meanfield_scene *s,
                     tdv_err *err) {
  const std::string path = mft::scratch(name, text);
  // the scene keeps its path for messages: a static copy outlives the call
  static std::string keep[16];
  static int next = 0;
  keep[next % 16] = path;
  const tdv_status st = tdv_meanfield_scene_load(keep[next++ % 16].c_str(), s, err);
  std::remove(path.c_str());
  return st;
}

bool has(const tdv_err &err, const std::string &text) {
  return std::string(err.msg).find(text) != std::string::npos;
}

}  // namespace

TEST_CASE("meanfield: the cases load and resolve", "[unit]") {
  for (const char *name :
       {"default", "exact", "source", "feedback", "isogonal", "ensemble", "from_run"}) {
    const std::string path = std::string(TDV_SOURCE_DIR) + "/cases/meanfield/" + name + ".ini";
    tdv_meanfield_scene s;
    tdv_err err = {};
    INFO(path << ": " << err.msg);
    REQUIRE(tdv_meanfield_scene_load(path.c_str(), &s, &err) == TDV_OK);
  }
  tdv_meanfield_scene s;
  tdv_err err = {};
  const std::string path = std::string(TDV_SOURCE_DIR) + "/cases/meanfield/exact.ini";
  REQUIRE(tdv_meanfield_scene_load(path.c_str(), &s, &err) == TDV_OK);
  CHECK(s.threshold == TDV_MF_THRESHOLD_EXACT);
  CHECK(s.kite_factor == TDV_MF_KITE_EXACT);
  CHECK(s.q0 == 0.3);
  CHECK(s.sigma_phi == Approx(mft::kPi / 5).epsilon(1e-15));
  CHECK(s.c_q == 2.2);
  CHECK(!s.has_source);
  // from_run.ini leaves q0 and the initial state to the run
  const std::string fr = std::string(TDV_SOURCE_DIR) + "/cases/meanfield/from_run.ini";
  REQUIRE(tdv_meanfield_scene_load(fr.c_str(), &s, &err) == TDV_OK);
  CHECK(!tdv_meanfield_scene_given(&s, "meanfield", "q0"));
  CHECK(!tdv_meanfield_scene_given(&s, "meanfield", "q_init"));
  CHECK(tdv_meanfield_scene_given(&s, "meanfield", "c_q"));
  REQUIRE(tdv_meanfield_scene_set(&s, "meanfield.q0=0.25", &err) == TDV_OK);
  CHECK(tdv_meanfield_scene_given(&s, "meanfield", "q0"));
  CHECK(!tdv_meanfield_scene_given(&s, "meanfield", "no_such_key"));
}

TEST_CASE("meanfield: the resolved scene loads back to the same values", "[unit]") {
  tdv_meanfield_scene s;
  tdv_err err = {};
  REQUIRE(load_text("rt.ini",
                    "[run]\nseed = 9\n[meanfield]\nq_init = 0.51\nkite_factor = exact\n"
                    "[source]\nstrength = 0.3\nconvention = tension\n"
                    "[strain_feedback]\nrate = 0.1\ndecay = 2\n[isogonal]\nU = 0.1\n"
                    "[ensemble]\ntriangles = 77\n",
                    &s, &err) == TDV_OK);
  std::string text;
  {
    char *buf = nullptr;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    REQUIRE(tdv_meanfield_scene_write(f, &s, &err) == TDV_OK);
    std::fclose(f);
    text.assign(buf, len);
    std::free(buf);
  }
  tdv_meanfield_scene back;
  REQUIRE(load_text("rt2.ini", text, &back, &err) == TDV_OK);
  // every key (line numbers and path aside) round-trips through %.17g
  CHECK(std::memcmp(&back, &s, offsetof(tdv_meanfield_scene, path)) == 0);
  CHECK(back.fb_t_off == INFINITY);
  CHECK(back.triangles == 77);
}

TEST_CASE("meanfield: bad scenes are TDV_EPARSE at file:line", "[unit]") {
  struct bad {
    const char *text, *expect;
  } cases[] = {
      // q_init outside (0, mean q_T1) (below q0 is a start without T1s,
      // docs/meanfield.md §3.12), N_init outside [0, 1)
      {"[run]\nseed = 1\n[meanfield]\nq_init = 0\n", ":4: [meanfield] q_init = 0 outside (0, "},
      {"[run]\nseed = 1\n[meanfield]\n\nq_init = 0.63\n", ":5: [meanfield] q_init"},
      // 0.628 is legal for the exact threshold (mean 0.62880), 0.629 is not
      {"[run]\nseed = 1\n[meanfield]\nthreshold = exact\nq_init = 0.629\n", ":5:"},
      {"[run]\nseed = 1\n[meanfield]\nN_init = 1\n", ":4: [meanfield] N_init = 1 outside [0, 1)"},
      {"[run]\nseed = 1\n[meanfield]\nN_init = -0.1\n", ":4:"},
      {"[run]\nseed = 1\n[meanfield]\nq0 = 0.5\n", ":4: [meanfield] q0"},
      {"[run]\nseed = 1\nduration = 1\noutput_dt = 2\n", ":4: [run] output_dt"},
      {"[run]\nseed = 1\n[strain_feedback]\nt_on = 2\nt_off = 1\n", ":5: [strain_feedback] t_off"},
      {"[run]\nseed = 1\n[isogonal]\nU = 0.4\n", ":4: [isogonal] U"},
      {"[run]\nseed = 1\n[meanfield]\nthreshold = cubic\n", ":4:"},
      {"[run]\nseed = 1\n[meanfield]\ntau_T = 1\n", ":4:"},
      {"[run]\nseed = 1\n[ensemble]\ntriangles = 1\n", ":4:"},
      {"[run]\nduration = 1\n", "seed"},
  };
  for (const bad &b : cases) {
    tdv_meanfield_scene s;
    tdv_err err = {};
    INFO(b.text << " -> " << err.msg);
    CHECK(load_text("bad.ini", b.text, &s, &err) == TDV_EPARSE);
    CHECK(has(err, b.expect));
  }
  tdv_meanfield_scene s;
  tdv_err err = {};
  CHECK(tdv_meanfield_scene_load("/nonexistent/scene.ini", &s, &err) == TDV_EIO);
}

TEST_CASE("meanfield: --set overrides are checked like file keys", "[unit]") {
  tdv_meanfield_scene s;
  tdv_err err = {};
  REQUIRE(load_text("set.ini", "[run]\nseed = 1\n", &s, &err) == TDV_OK);
  REQUIRE(tdv_meanfield_scene_set(&s, "meanfield.q_init=0.55", &err) == TDV_OK);
  CHECK(s.q_init == 0.55);
  REQUIRE(tdv_meanfield_scene_set(&s, "source.strength=0.2", &err) == TDV_OK);
  CHECK(s.has_source == 1);
  // out of the key's own range: refused by the set itself
  CHECK(tdv_meanfield_scene_set(&s, "meanfield.N_init=2", &err) == TDV_EPARSE);
  CHECK(has(err, "--set meanfield.N_init: '2' is outside [0, 1]"));
  // in range but illegal in combination: the one check after the last
  // override refuses it, and the message names --set as where it came from
  REQUIRE(tdv_meanfield_scene_set(&s, "meanfield.N_init=1", &err) == TDV_OK);
  CHECK(tdv_meanfield_scene_check(&s, &err) == TDV_EPARSE);
  CHECK(has(err, "--set: [meanfield] N_init"));
  REQUIRE(tdv_meanfield_scene_set(&s, " meanfield . N_init = 0.5", &err) == TDV_OK);
  CHECK(tdv_meanfield_scene_check(&s, &err) == TDV_OK);
  CHECK(tdv_meanfield_scene_set(&s, "meanfield.nope=1", &err) == TDV_EPARSE);
}

TEST_CASE("meanfield: the --set overrides are checked once after the last, in any order (issue 13)",
          "[unit]") {
  // duration 1 with output_dt 2 is illegal, output_dt 0.5 legal: the
  // overrides output_dt=2, duration=1, output_dt=0.5 end legal whatever
  // their order, since only the end is checked.
  const char *sets[3] = {"run.output_dt=2", "run.duration=1", "run.output_dt=0.5"};
  const int orders[3][3] = {{0, 1, 2}, {1, 0, 2}, {1, 2, 0}};
  for (const auto &o : orders) {
    tdv_meanfield_scene s;
    tdv_err err = {};
    REQUIRE(load_text("order.ini", "[run]\nseed = 1\n", &s, &err) == TDV_OK);
    for (int k : o) REQUIRE(tdv_meanfield_scene_set(&s, sets[k], &err) == TDV_OK);
    INFO(sets[o[0]] << " " << sets[o[1]] << " " << sets[o[2]]);
    if (o[2] == 0) {
      // output_dt=2 came last: illegal, and the message says it was a --set
      CHECK(tdv_meanfield_scene_check(&s, &err) == TDV_EPARSE);
      CHECK(has(err, "--set: [run] output_dt = 2 exceeds duration = 1"));
    } else {
      CHECK(tdv_meanfield_scene_check(&s, &err) == TDV_OK);
      CHECK(s.output_dt == 0.5);
      CHECK(s.duration == 1);
    }
  }
}

TEST_CASE("meanfield: more rows than the limit exit 2 naming duration and output_dt (issue 13)",
          "[unit]") {
  // duration 1e6 / output_dt 1e-9 = 1e15 rows overflowed a 32-bit count;
  // the limit is TDV_MF_MAX_ROWS = 1e7 rows: 1e5 / 0.005 = 2e7 intervals
  // is refused, 1e5 / 0.02 = 5e6 accepted.
  tdv_meanfield_scene s;
  tdv_err err = {};
  CHECK(load_text("rows.ini", "[run]\nseed = 1\nduration = 1e6\noutput_dt = 1e-9\n", &s, &err) ==
        TDV_EPARSE);
  CHECK(has(err, "rows.ini:4: [run] duration = 1e+06 / output_dt = 1e-09 gives 1e+15 rows of "
                 "series.csv; at most 10000000"));
  CHECK(load_text("rows.ini", "[run]\nseed = 1\nduration = 1e5\noutput_dt = 0.005\n", &s, &err) ==
        TDV_EPARSE);
  CHECK(load_text("rows.ini", "[run]\nseed = 1\nduration = 1e5\noutput_dt = 0.02\n", &s, &err) ==
        TDV_OK);
  CHECK(tdv_meanfield_time_count(&s) == 5000001);
}
