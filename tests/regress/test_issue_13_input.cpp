// test_issue_13_input.cpp -- issue 13: bad input refused where it enters
// (exit 2 naming where), output folders that never mix two runs, and
// scene.ini files that reproduce their run.  Each case is the issue's
// minimal input, run through the program.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern "C" {
#include "tdv/tdv_scene.h"
}

#include "program.h"
#include "scratch.h"

namespace {

using tdvt::run_result;
using tdvt::slurp;

using tdvt::scratch;

std::string write_file(const std::string &name, const std::string &text) {
  const std::string path = scratch(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// A small lattice scene (8 x 6, 10 steps) with extra [run] lines.
std::string scene(const std::string &name, const std::string &run_extra = "",
                  const std::string &rest = "") {
  return write_file(name + ".ini", "[run]\nseed = 3\ndt = 0.005\nduration = 0.05\n" + run_extra +
                                       "\n[initial]\nnx = 8\nny = 6\n[output]\npictures = 0\n" +
                                       rest);
}

run_result tdv(const std::string &args, const std::string &tag) {
  return tdvt::run_tdv(args, scratch(tag + "_io"));
}

bool has(const std::string &text, const std::string &part) {
  return text.find(part) != std::string::npos;
}

// The resolved text of a scene file with overrides (tdv_scene_write).
std::string resolved(const std::string &path, const std::vector<std::string> &sets) {
  tdv_scene sc = tdv_scene_default();
  tdv_err err{};
  REQUIRE(tdv_scene_load(path.c_str(), &sc, &err) == TDV_OK);
  for (const std::string &s : sets) REQUIRE(tdv_scene_set(&sc, s.c_str(), &err) == TDV_OK);
  REQUIRE(tdv_scene_finish(&sc, &err) == TDV_OK);
  char *text = nullptr;
  size_t len = 0;
  FILE *f = open_memstream(&text, &len);
  REQUIRE(f);
  REQUIRE(tdv_scene_write(f, &sc, &err) == TDV_OK);
  fclose(f);
  std::string out(text, len);
  free(text);
  return out;
}

}  // namespace

TEST_CASE("issue 13: a duration that is no whole number of steps is refused, not rounded",
          "[regress][issue13]") {
  // duration 0.0076 / dt 0.005 = 1.52 steps: the run used to make 2 steps
  // and end at t = 0.01.
  run_result r = tdv("run " + scene("frac", "") + " --set run.duration=0.0076 --out " +
                         scratch("frac_out"),
                     "frac");
  CHECK(r.status == 2);
  CHECK(has(r.err, "[run] duration = 0.0076 is 1.52 steps of dt"));
  // 0.6 / 0.005 = 119.99999999999999 in doubles is 120 steps, accepted.
  r = tdv("run " + scene("whole") + " --set run.duration=0.6 --set run.output_every=60 --out " +
              scratch("whole_out"),
          "whole");
  CHECK(r.status == 0);
  CHECK(tdvt::count_lines(scratch("whole_out") + "/series.csv") == 4); // header, t = 0, 0.3, 0.6
}

TEST_CASE("issue 13: initial conditions the schema accepts but cannot be built exit 2 naming the keys",
          "[regress][issue13]") {
  // nx = ny = 3: one interior cell; the run used to fail at its first row
  // with exit 1.
  std::filesystem::remove_all(scratch("n3_out"));
  run_result r = tdv("run " + scene("n3") + " --set initial.nx=3 --set initial.ny=3 --out " +
                         scratch("n3_out"),
                     "n3");
  CHECK(r.status == 2);
  CHECK(has(r.err, "[initial] kind = lattice, nx = 3, ny = 3: no patch to run"));
  CHECK(!std::filesystem::exists(scratch("n3_out")));
  // nx = 100000 is beyond the builder's 32768: the schema's range now.
  r = tdv("run " + scene("nbig") + " --set initial.nx=100000 --out " + scratch("nbig_out"), "nbig");
  CHECK(r.status == 2);
  CHECK(has(r.err, "--set initial.nx: '100000' is outside [3, 32768]"));
  const std::string in_file =
      write_file("nfile.ini", "[run]\nseed = 3\n[initial]\nnx = 100000\n");
  r = tdv("check " + in_file, "nfile");
  CHECK(r.status == 2);
  CHECK(has(r.err, in_file + ":4: [initial] nx: '100000' is outside [3, 32768]"));
}

TEST_CASE("issue 13: bad input into an existing output folder leaves its files as they were",
          "[regress][issue13]") {
  const std::string out = scratch("keep_out");
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  for (const char *name : {"scene.ini", "series.csv", "final.mesh"})
    std::ofstream(out + "/" + name) << "old\n";
  // A scene error, and an initial condition that cannot be built.
  for (const std::string &set : {std::string("run.dt=2"), std::string("initial.nx=3")}) {
    const run_result r = tdv("run " + scene("keep") + " --set " + set +
                                 (set == "initial.nx=3" ? " --set initial.ny=3" : "") +
                                 " --out " + out,
                             "keep");
    CHECK(r.status == 2);
    for (const char *name : {"scene.ini", "series.csv", "final.mesh"})
      CHECK(slurp(out + "/" + name) == "old\n");
    CHECK(!std::filesystem::exists(out + "/status"));
  }
}

TEST_CASE("issue 13: a second run into a folder in use exits 2 naming the folder",
          "[regress][issue13]") {
  // The lock of a run in progress, held here: flock on DIR/.lock.
  const std::string out = scratch("locked_out");
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  const int fd = open((out + "/.lock").c_str(), O_RDWR | O_CREAT, 0666);
  REQUIRE(fd >= 0);
  REQUIRE(flock(fd, LOCK_EX | LOCK_NB) == 0);
  run_result r = tdv("run " + scene("locked") + " --out " + out, "locked");
  CHECK(r.status == 2);
  CHECK(has(r.err, "output folder " + out + " is in use by another run"));
  CHECK(!std::filesystem::exists(out + "/series.csv"));
  r = tdv("meanfield " + std::string(TDV_SOURCE_DIR) + "/cases/meanfield/default.ini --out " + out,
          "locked_mf");
  CHECK(r.status == 2);
  CHECK(has(r.err, "is in use by another run"));
  // Released, the same run goes through (and takes the lock itself).
  close(fd);
  r = tdv("run " + scene("locked") + " --out " + out, "locked");
  CHECK(r.status == 0);
}

TEST_CASE("issue 13: an --out longer than the path buffers is refused, not cut",
          "[regress][issue13]") {
  const std::string longer = "/tmp/" + std::string(1100, 'd');
  run_result r = tdv("run " + scene("long") + " --out " + longer, "long");
  CHECK(r.status == 2);
  CHECK(has(r.err, "--out: a folder name of 1105 characters; at most 1000"));
  r = tdv("run --resume " + longer, "long_resume");
  CHECK(r.status == 2);
  CHECK(has(r.err, "--resume: a folder name of 1105 characters; at most 1000"));
}

TEST_CASE("issue 13: text values that scene.ini could not give back are refused",
          "[regress][issue13]") {
  const std::string out = scratch("text_out");
  run_result r = tdv("run " + scene("text") + " --set 'initial.file=a ; b' --out " + out, "text");
  CHECK(r.status == 2);
  CHECK(has(r.err, "--set initial.file: text holds a ';'"));
  r = tdv("run " + scene("text") + " --set \"$(printf 'initial.file=a\\nb')\" --out " + out, "text");
  CHECK(r.status == 2);
  CHECK(has(r.err, "--set initial.file: text holds a control character (byte 10)"));
}

TEST_CASE("issue 13: every scene.ini a run writes loads back to the scene it ran",
          "[regress][issue13]") {
  // Overrides of every type (double, int, choice, text, a section turned
  // on by --set), the defaults that depend on other keys, and inf.
  const std::vector<std::vector<std::string>> cases = {
      {},
      {"run.dt=0.0025", "run.duration=0.025", "initial.shear=-0.125", "initial.noise=0"},
      {"flatten.relax=inf", "tension.law=power", "passive.ring=dynamic", "t1.threshold=0.06"},
      {"source.strength=0.5", "source.angle=1e-300", "output.events=1", "passive.rate=0.1"},
  };
  int k = 0;
  for (const std::vector<std::string> &sets : cases) {
    const std::string in = scene("reload"), out = scratch("reload_out" + std::to_string(k++));
    std::string args = "run " + in + " --out " + out;
    for (const std::string &s : sets) args += " --set " + s;
    INFO(args);
    const run_result r = tdv(args, "reload");
    REQUIRE(r.status == 0);
    // The written file, loaded as a scene, resolves to the text of the
    // scene that ran; writing it again gives its own keys back.
    CHECK(resolved(out + "/scene.ini", {}) == resolved(in, sets));
    const run_result again = tdv("run " + out + "/scene.ini --out " + out + "_again", "reload");
    CHECK(again.status == 0);
    CHECK(slurp(out + "_again/series.csv") == slurp(out + "/series.csv"));
  }
  // The mean-field model's scene.ini, from the file and from --set.
  const std::string mf = std::string(TDV_SOURCE_DIR) + "/cases/meanfield/default.ini";
  const std::string mfo = scratch("reload_mf");
  REQUIRE(tdv("meanfield " + mf + " --set meanfield.q0=0.25 --set source.strength=0.1 --out " + mfo,
              "reload_mf")
              .status == 0);
  REQUIRE(tdv("meanfield " + mfo + "/scene.ini --out " + mfo + "_again", "reload_mf").status == 0);
  CHECK(slurp(mfo + "_again/series.csv") == slurp(mfo + "/series.csv"));
}

TEST_CASE("issue 13: tdv kite on an empty folder exits 2", "[regress][issue13]") {
  const std::string dir = scratch("empty_kites");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const run_result r = tdv("kite " + dir, "empty_kites");
  CHECK(r.status == 2);
  CHECK(has(r.err, "no kite.ini and no case directories"));
}

namespace {

// tdv meanfield --from-run RUN on a series.csv of the given bytes, into a
// fresh --out that must stay absent when the input is refused.
run_result from_run(const std::string &tag, const std::string &csv) {
  const std::string run = scratch("mfrun_" + tag), out = scratch("mfrun_" + tag + "_out");
  std::filesystem::remove_all(run);
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(run);
  std::ofstream(run + "/series.csv", std::ios::binary) << csv;
  const run_result r = tdv("meanfield " + std::string(TDV_SOURCE_DIR) +
                               "/cases/meanfield/default.ini --set meanfield.q0=0.3 --from-run " +
                               run + " --out " + out,
                           "mfrun_" + tag);
  if (r.status != 0) CHECK(!std::filesystem::exists(out));
  return r;
}

}  // namespace

TEST_CASE("issue 13: --from-run refuses cut, short and malformed series.csv naming the line",
          "[regress][issue13]") {
  const std::string head = "t,q,N,aspect_ratio\n0,0.4,0.5,1\n0.5,0.41,0.5,1.004\n";
  // A whole file runs.
  CHECK(from_run("whole", head + "1,0.42,0.5,1.00852\n").status == 0);
  // CRLF line ends are text too.
  CHECK(from_run("crlf", "t,q,N\r\n0,0.4,0.5\r\n1,0.42,0.5\r\n").status == 0);
  // The last row cut in the middle of a number.
  run_result r = from_run("cut", head + "1,0.42,0.5,1.008");
  CHECK(r.status == 2);
  CHECK(has(r.err, "series.csv:4: line has no line end: the file is cut in the middle of a row"));
  // A row shorter (and one longer) than the header.
  r = from_run("short", head + "1,0.42,0.5\n");
  CHECK(r.status == 2);
  CHECK(has(r.err, "series.csv:4: row of 3 fields, the header has 4"));
  r = from_run("long", head + "1,0.42,0.5,1,7\n");
  CHECK(r.status == 2);
  CHECK(has(r.err, "series.csv:4: row of 5 fields, the header has 4"));
  // Hex floats: one number rule with the scene reader.
  r = from_run("hex", head + "1,0x1p-1,0.5,1\n");
  CHECK(r.status == 2);
  CHECK(has(r.err, "series.csv:4: column 'q': '0x1p-1' is not a finite decimal number"));
  // A NUL byte is not a long line.
  r = from_run("nul", head + std::string("1,0.42\0,0.5,1\n", 15));
  CHECK(r.status == 2);
  CHECK(has(r.err, "series.csv:4: line holds a NUL byte"));
  // Times out of the scene's range (a span of 2e6 tau > 1e6): refused at the
  // row they come from, before anything is written.
  r = from_run("times", "t,q,N\n0,0.4,0.5\n2e6,0.42,0.5\n");
  CHECK(r.status == 2);
  CHECK(has(r.err, "series.csv:3: [run] duration = 2000000 from this run is outside [1e-09, 1000000]"));
  // The combination check names the row a value came from.
  r = from_run("qinit", "t,q,N\n0,0.7,0.5\n1,0.42,0.5\n");
  CHECK(r.status == 2);
  CHECK(has(r.err, "series.csv:2: [meanfield] q_init = 0.7 outside (0, mean q_T1)"));
  // An empty file, and a folder where series.csv should be.
  r = from_run("empty", "");
  CHECK(r.status == 2);
  CHECK(has(r.err, "series.csv: empty: no header line"));
  const std::string run = scratch("mfrun_dir");
  std::filesystem::remove_all(run);
  std::filesystem::create_directories(run + "/series.csv");
  r = tdv("meanfield " + std::string(TDV_SOURCE_DIR) + "/cases/meanfield/default.ini --from-run " +
              run + " --out " + scratch("mfrun_dir_out"),
          "mfrun_dir");
  CHECK(r.status == 2);
  CHECK(has(r.err, "series.csv: a folder, not a series.csv file"));
}

TEST_CASE("issue 13: tdv meanfield with more rows than the limit exits 2 naming the keys",
          "[regress][issue13]") {
  const run_result r = tdv("meanfield " + std::string(TDV_SOURCE_DIR) +
                               "/cases/meanfield/default.ini --set run.duration=1e6 --set "
                               "run.output_dt=1e-9 --out " + scratch("rows_out"),
                           "rows");
  CHECK(r.status == 2);
  CHECK(has(r.err, "--set: [run] duration = 1e+06 / output_dt = 1e-09 gives 1e+15 rows of "
                   "series.csv; at most 10000000"));
}

namespace {

// The text of a mesh file (tdv_mesh_io.h, version 2) for corners xy and
// counter-clockwise triangles tri as given: every half-edge of a face, the
// twin of a face's half-edge that no face holds on the boundary (face -1),
// cell flags 1 for vertices with no boundary half-edge, tensions 1 and 0.
std::string mesh_text(const std::vector<std::array<double, 2>> &xy,
                      const std::vector<std::array<int, 3>> &tri) {
  std::vector<std::array<int, 3>> he; // orig, dest, face
  for (size_t f = 0; f < tri.size(); f++)
    for (int k = 0; k < 3; k++) he.push_back({tri[f][k], tri[f][(k + 1) % 3], (int)f});
  const size_t inner = he.size();
  std::vector<int> boundary(xy.size(), 0);
  for (size_t i = 0; i < inner; i++) {
    bool twin = false;
    for (size_t j = 0; j < inner; j++) twin = twin || (he[j][0] == he[i][1] && he[j][1] == he[i][0]);
    if (!twin) {
      he.push_back({he[i][1], he[i][0], -1});
      boundary[(size_t)he[i][0]] = boundary[(size_t)he[i][1]] = 1;
    }
  }
  std::ostringstream s;
  s.precision(17);
  s << "# tdv mesh 2\nvertices " << xy.size() << "\n";
  for (size_t v = 0; v < xy.size(); v++)
    s << v << " " << xy[v][0] << " " << xy[v][1] << " " << xy[v][0] << " " << xy[v][1] << " "
      << (boundary[v] ? 0 : 1) << "\n";
  s << "faces " << tri.size() << "\n";
  for (size_t f = 0; f < tri.size(); f++)
    s << f << " " << tri[f][0] << " " << tri[f][1] << " " << tri[f][2] << " 0 0 0\n";
  s << "half-edges " << he.size() << "\n";
  for (size_t h = 0; h < he.size(); h++)
    s << h << " " << he[h][0] << " " << he[h][1] << " " << he[h][2] << " 1 0\n";
  return s.str();
}

// A kite a b c d: faces (a, b, c) and (b, a, d), counter-clockwise.
const std::vector<std::array<double, 2>> kKite = {{0, 0}, {1, 0}, {0.5, 0.8}, {0.5, -0.7}};
const std::vector<std::array<int, 3>> kKiteFaces = {{0, 1, 2}, {1, 0, 3}};

// tdv run on a scene whose initial condition is this mesh file.
run_result run_mesh(const std::string &tag, const std::string &text) {
  const std::string file = write_file(tag + ".mesh", text);
  return tdv("run " + scene(tag + "_scene", "", "") + " --set initial.kind=file --set initial.file=" +
                 file + " --out " + scratch(tag + "_out"),
             tag);
}

}  // namespace

TEST_CASE("issue 13: mesh files whose faces are no disk are refused at load",
          "[regress][issue13]") {
  // Two kites side by side: two components, two boundary loops.
  std::vector<std::array<double, 2>> two = kKite;
  for (auto p : kKite) two.push_back({p[0] + 3, p[1]});
  std::vector<std::array<int, 3>> two_faces = kKiteFaces;
  for (auto t : kKiteFaces) two_faces.push_back({t[0] + 4, t[1] + 4, t[2] + 4});
  run_result r = run_mesh("two", mesh_text(two, two_faces));
  CHECK(r.status == 2);
  CHECK(has(r.err, "two.mesh:11: the faces do not form a disk"));
  CHECK(has(r.err, "more than one loop"));
  // A closed surface: the four faces of a tetrahedron (any positions).
  const std::vector<std::array<double, 2>> tet = {{0, 0}, {1, 0}, {0, 1}, {0.3, 0.3}};
  const std::vector<std::array<int, 3>> tet_faces = {{0, 1, 2}, {0, 3, 1}, {1, 3, 2}, {2, 3, 0}};
  r = run_mesh("closed", mesh_text(tet, tet_faces));
  CHECK(r.status == 2);
  CHECK(has(r.err, "closed surface"));
  // A kite beside a tetrahedron: one boundary loop, V - E + F = 8 - 11 + 6 = 3.
  std::vector<std::array<double, 2>> both = kKite;
  for (auto p : tet) both.push_back({p[0] + 3, p[1]});
  std::vector<std::array<int, 3>> both_faces = kKiteFaces;
  for (auto t : tet_faces) both_faces.push_back({t[0] + 4, t[1] + 4, t[2] + 4});
  r = run_mesh("euler", mesh_text(both, both_faces));
  CHECK(r.status == 2);
  CHECK(has(r.err, "V - E + F = 8 - 11 + 6 != 1"));
  // A kite beside a 7-vertex torus (faces {i, i+1, i+3}, {i, i+3, i+2} mod
  // 7: V - E + F = 7 - 21 + 14 = 0): one loop and V - E + F = 1, so only
  // the component count tells.
  std::vector<std::array<double, 2>> torus = kKite;
  std::vector<std::array<int, 3>> torus_faces = kKiteFaces;
  for (int i = 0; i < 7; i++) torus.push_back({3.0 + std::cos(i), std::sin(i)});
  for (int i = 0; i < 7; i++) {
    torus_faces.push_back({4 + i, 4 + (i + 1) % 7, 4 + (i + 3) % 7});
    torus_faces.push_back({4 + i, 4 + (i + 3) % 7, 4 + (i + 2) % 7});
  }
  r = run_mesh("torus", mesh_text(torus, torus_faces));
  CHECK(r.status == 2);
  CHECK(has(r.err, "torus.mesh:14: the faces do not form a disk: 4 of 11 vertices connected"));
}

TEST_CASE("issue 13: a mesh file with an inverted face is refused at the face's line",
          "[regress][issue13]") {
  // d moved above a->b: face (b, a, d) turns clockwise (the topology is a
  // valid disk).  Its record is line 8: header, "vertices 4", 4 vertices,
  // "faces 2", face 0, face 1.
  std::vector<std::array<double, 2>> folded = kKite;
  folded[3] = {0.5, 0.3};
  run_result r = run_mesh("inverted", mesh_text(folded, kKiteFaces));
  CHECK(r.status == 2);
  CHECK(has(r.err, "inverted.mesh:9: face 1 (1 0 3) is clockwise: an inverted face"));
  // Every face clockwise (the kite mirrored): refused at face 0, at load,
  // not at step 1.
  std::vector<std::array<double, 2>> mirrored = kKite;
  for (auto &p : mirrored) p[1] = -p[1];
  r = run_mesh("mirrored", mesh_text(mirrored, kKiteFaces));
  CHECK(r.status == 2);
  CHECK(has(r.err, "mirrored.mesh:8: face 0 (0 1 2) is clockwise"));
  // Collinear corners.
  std::vector<std::array<double, 2>> flat = kKite;
  flat[2] = {2, 0};
  r = run_mesh("flat", mesh_text(flat, kKiteFaces));
  CHECK(r.status == 2);
  CHECK(has(r.err, "flat.mesh:8: face 0 (0 1 2) is degenerate"));
}

TEST_CASE("issue 13: mesh files read numbers and lines by the rule of every tdv text file",
          "[regress][issue13]") {
  const std::string good = mesh_text(kKite, kKiteFaces);
  // Hex floats are refused as in scene files.
  std::string hex = good;
  hex.replace(hex.find("\n1 1 0 1 0 0\n"), 13, "\n1 0x1p0 0 1 0 0\n");
  run_result r = run_mesh("hex", hex);
  CHECK(r.status == 2);
  CHECK(has(r.err, "hex.mesh:4: x '0x1p0' is not a finite decimal number"));
  // CR LF line ends read as LF: the same file with "\r\n" gets as far
  // (a kite has no cell to measure) and prints no raw CR.
  std::string crlf;
  for (char c : good) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  r = run_mesh("crlf", crlf);
  CHECK(r.status == 2);
  CHECK(has(r.err, "measure: 0 cells"));
  CHECK(r.err.find('\r') == std::string::npos);
  // A NUL byte is named as one.
  std::string nul = good;
  nul[nul.find("vertices")] = '\0';
  r = run_mesh("nul", nul);
  CHECK(r.status == 2);
  CHECK(has(r.err, "nul.mesh:2: NUL byte in the line"));
  // A folder given as the mesh file.
  std::filesystem::create_directories(scratch("folder.mesh"));
  r = tdv("run " + scene("folder_scene") + " --set initial.kind=file --set initial.file=" +
              scratch("folder.mesh") + " --out " + scratch("folder_out"),
          "folder");
  CHECK(r.status == 2);
  CHECK(has(r.err, "folder.mesh: a folder, not a mesh file"));
}

TEST_CASE("issue 13: kites whose values overflow only in derived quantities name the file and print no nan",
          "[regress][issue13]") {
  // ab left out: its default tension is the length |b - a| = 2e308, which
  // overflows; the message names the key as not given (no line 0).
  const std::string wide = write_file("wide_kite.ini", "[kite]\na = -1e308 0\nb = 1e308 0\n"
                                                       "c = 0 1\nd = 0 -1\n");
  run_result r = tdv("kite " + wide, "wide_kite");
  CHECK(r.status == 2);
  CHECK(has(r.err, wide + ": [tension] ab (not given: the default from the corners): not finite"));
  CHECK(!has(r.err, ":0:"));
  // Finite tensions whose active parts sum past DBL_MAX in the handover.
  const std::string big = write_file(
      "big_kite.ini", "[kite]\na = 0 0\nb = 1 0\nc = 0.5 0.8\nd = 0.5 -0.7\n[tension]\n"
                      "bc = 1.7e308 0\nca = 1.7e308 0\nad = 1.7e308 0\ndb = 1.7e308 0\n");
  r = tdv("kite " + big, "big_kite");
  CHECK(r.status == 2);
  CHECK(has(r.err, big + ": t1: handover of edge"));
  CHECK(has(r.err, "overflows: the active tensions of the kite's edges"));
  CHECK(!has(r.err, "nan"));
}

TEST_CASE("issue 13: a write error names the path and the system error and leaves no temporary file",
          "[regress][issue13]") {
  // final.mesh is a folder holding a file: the rename of the finished
  // temporary over it fails (EISDIR); the old folder stays, no
  // final.mesh.tmp<pid> is left behind.
  const std::string out = scratch("wfail_out");
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out + "/final.mesh");
  std::ofstream(out + "/final.mesh/keep") << "x\n";
  const run_result r = tdv("run " + scene("wfail") + " --out " + out, "wfail");
  CHECK(r.status == 1);
  CHECK(has(r.err, out + "/final.mesh: cannot write: Is a directory"));
  CHECK(slurp(out + "/final.mesh/keep") == "x\n");
  for (const auto &e : std::filesystem::directory_iterator(out))
    CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
  // A folder given as a scene file.
  const std::string dir = scratch("scene_dir.ini");
  std::filesystem::create_directories(dir);
  const run_result c = tdv("check " + dir, "scene_dir");
  CHECK(c.status == 2);
  CHECK(has(c.err, dir + ": cannot read: Is a directory"));
}
