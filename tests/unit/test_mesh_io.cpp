// test_mesh_io.cpp -- the final.mesh snapshot: byte-identical round trips,
// tensions matched by (orig, dest) across a rebuild, strict parse errors
// that name file:line.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "mesh_fixtures.h"
#include "program.h"
extern "C" {
#include "tdv/tdv_fields.h"
#include "tdv/tdv_mesh_io.h"
#include "tdv/tdv_voronoi.h"
}

namespace {

using tdvt::fields_ptr;

// A temporary path, removed at the end of the scope.
struct temp_path {
  std::string path;
  temp_path() {
    char p[] = "/tmp/tdv_test_mesh_io_XXXXXX";
    const int fd = mkstemp(p);
    REQUIRE(fd >= 0);
    close(fd);
    path = p;
  }
  ~temp_path() { std::remove(path.c_str()); }
};

using tdvt::slurp;

void spit(const std::string &path, const std::string &text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// A lattice patch with a perturbed interior (so no two tensions agree) and
// distinct tensions on every half-edge.
struct sample {
  tdvt::mesh_ptr m;
  fields_ptr f;
  std::vector<double> cc;
  std::vector<unsigned char> ring;
};

sample make_sample(int nx = 7, int ny = 6) {
  tdvt::tri_list t = tdvt::lattice(nx, ny, 1.0);
  for (size_t i = 0; i < t.xy.size(); ++i) t.xy[i] += 0.05 * std::sin(7.3 * i);
  sample s;
  s.m = tdvt::build(t);
  REQUIRE(s.m);
  s.f.reset(tdv_fields_alloc(2 * s.m->ne, nullptr));
  REQUIRE(s.f);
  tdv_fields_set_geometric(s.f.get(), s.m.get());
  for (tdv_idx h = 0; h < s.f->nhe; ++h) {
    s.f->T[h] *= 1.0 + 0.01 * h / 3.0;  // thirds do not print short
    s.f->Tp[h] = 0.1 / (h + 3.0);
  }
  s.ring.resize((size_t)s.m->nf);
  for (tdv_idx fc = 0; fc < s.m->nf; ++fc) s.ring[fc] = (unsigned char)(fc % 3 == 1);
  return s;
}

std::vector<double> circumcentres(const tdv_mesh *m) {
  const tdv_geom geo = tdvt::exact_geom();
  std::vector<double> cc(2 * m->nf);
  REQUIRE(tdv_voronoi_vertices(m, &geo, cc.data(), nullptr) == TDV_OK);
  return cc;
}

void write(const std::string &path, const sample &s) {
  tdv_err err{};
  INFO(err.msg);
  REQUIRE(tdv_mesh_io_write_path(path.c_str(), s.m.get(), s.f.get(), s.cc.data(),
                                 s.ring.data(), "test-rev", &err) == TDV_OK);
}

sample read(const std::string &path) {
  tdv_mesh *m = nullptr;
  tdv_fields *f = nullptr;
  tdv_mesh_io_faces faces;
  tdv_err err{};
  const tdv_status st = tdv_mesh_io_read(path.c_str(), nullptr, &m, &f, &faces, &err);
  INFO(err.msg);
  REQUIRE(st == TDV_OK);
  sample s;
  s.m.reset(m);
  s.f.reset(f);
  s.cc.assign(faces.cell_vertices, faces.cell_vertices + 2 * m->nf);
  s.ring.assign(faces.ring, faces.ring + m->nf);
  tdv_mesh_io_faces_free(&faces);
  tdv_mesh_io_faces_free(nullptr);
  return s;
}

// The half-edge a -> b of m by brute force, or TDV_NONE.
tdv_idx directed(const tdv_mesh *m, tdv_idx a, tdv_idx b) {
  for (tdv_idx h = 0; h < 2 * m->ne; ++h)
    if (m->he_orig[h] == a && tdv_mesh_he_dest(m, h) == b) return h;
  return TDV_NONE;
}

} // namespace

TEST_CASE("mesh file round trip: same bytes, same positions and tensions",
          "[unit][mesh_io]") {
  sample s = make_sample();
  s.cc = circumcentres(s.m.get());
  temp_path a, b;
  write(a.path, s);
  sample r = read(a.path);
  write(b.path, r);
  CHECK(slurp(a.path) == slurp(b.path));
  REQUIRE(r.m->nv == s.m->nv);
  REQUIRE(r.m->ne == s.m->ne);
  REQUIRE(r.m->nf == s.m->nf);
  // %.17g reads back to the same bits.
  CHECK(std::memcmp(r.m->x, s.m->x, sizeof(double) * s.m->nv) == 0);
  CHECK(std::memcmp(r.m->y, s.m->y, sizeof(double) * s.m->nv) == 0);
  CHECK(std::memcmp(r.f->T, s.f->T, sizeof(double) * s.f->nhe) == 0);
  CHECK(std::memcmp(r.f->Tp, s.f->Tp, sizeof(double) * s.f->nhe) == 0);
  // A fresh mesh has canonical edge ids, so every id survives.
  CHECK(std::memcmp(r.m->he_orig, s.m->he_orig, sizeof(tdv_idx) * 2 * s.m->ne) == 0);
  CHECK(std::memcmp(r.m->he_face, s.m->he_face, sizeof(tdv_idx) * 2 * s.m->ne) == 0);
  CHECK(std::memcmp(r.m->face_he, s.m->face_he, sizeof(tdv_idx) * s.m->nf) == 0);
  // The per-face state comes back as written: cell vertices to the bit, and
  // the ring flags (every third face, not the boundary rule's).
  CHECK(std::memcmp(r.cc.data(), s.cc.data(), sizeof(double) * 2 * s.m->nf) == 0);
  CHECK(r.ring == s.ring);
  // The header names the version and the revision.
  const std::string text = slurp(a.path);
  CHECK(text.rfind("# tdv mesh 2\n# revision test-rev\n", 0) == 0);
  CHECK(text.find("nan") == std::string::npos);
}

TEST_CASE("mesh file after flips: tensions follow (orig, dest), then stable bytes",
          "[unit][mesh_io]") {
  sample s = make_sample();
  const tdv_geom geo = tdvt::exact_geom();
  int flipped = 0;
  for (tdv_idx e = 0; e < s.m->ne && flipped < 5; e += 7)
    if (tdv_mesh_edge_interior(s.m.get(), e) &&
        tdv_mesh_flip(s.m.get(), e, &geo, nullptr) == TDV_OK)
      ++flipped;
  REQUIRE(flipped > 0);
  s.cc = circumcentres(s.m.get());
  temp_path a, b, c;
  write(a.path, s);
  sample r = read(a.path);
  for (tdv_idx h = 0; h < 2 * s.m->ne; ++h) {
    const tdv_idx g = directed(r.m.get(), s.m->he_orig[h], tdv_mesh_he_dest(s.m.get(), h));
    REQUIRE(g != TDV_NONE);
    CHECK(r.f->T[g] == s.f->T[h]);
    CHECK(r.f->Tp[g] == s.f->Tp[h]);
    CHECK(r.m->he_face[g] == s.m->he_face[h]);
  }
  write(b.path, r);
  CHECK(slurp(a.path) != slurp(b.path));  // half-edge ids became canonical
  sample r2 = read(b.path);
  write(c.path, r2);
  CHECK(slurp(b.path) == slurp(c.path));
}

TEST_CASE("mesh file parse errors name file:line", "[unit][mesh_io]") {
  sample s = make_sample(4, 3);
  s.cc = circumcentres(s.m.get());
  temp_path good, bad;
  write(good.path, s);
  const std::string text = slurp(good.path);
  std::vector<std::string> lines;
  {
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  auto line_of = [&](const std::string &prefix) {
    for (size_t i = 0; i < lines.size(); ++i)
      if (lines[i].rfind(prefix, 0) == 0) return int(i) + 1;
    FAIL("no line " << prefix);
    return 0;
  };
  const int vline = line_of("vertices "), fline = line_of("faces "),
            hline = line_of("half-edges ");
  const int nv = s.m->nv;
  auto joined = [&](const std::vector<std::string> &ls) {
    std::string t;
    for (const auto &l : ls) t += l + "\n";
    return t;
  };
  // Replace line `at` (1-based) and read: EPARSE naming bad.path:want.
  auto expect = [&](std::vector<std::string> ls, int want, const std::string &what) {
    spit(bad.path, joined(ls));
    tdv_mesh *m = reinterpret_cast<tdv_mesh *>(1);
    tdv_fields *f = reinterpret_cast<tdv_fields *>(1);
    tdv_err err{};
    tdv_mesh_io_faces faces;
    CHECK(tdv_mesh_io_read(bad.path.c_str(), nullptr, &m, &f, &faces, &err) == TDV_EPARSE);
    CHECK(faces.cell_vertices == nullptr);
    CHECK(faces.ring == nullptr);
    CHECK(m == nullptr);
    CHECK(f == nullptr);
    const std::string where = "mesh_io " + bad.path + ":" + std::to_string(want) + ": ";
    INFO(err.msg);
    CHECK(std::string(err.msg).rfind(where, 0) == 0);
    CHECK(std::string(err.msg).find(what) != std::string::npos);
  };
  auto with = [&](int at, const std::string &l) {
    std::vector<std::string> ls = lines;
    ls[at - 1] = l;
    return ls;
  };
  SECTION("bad number") {
    expect(with(vline + 4, "3 1.5x 0 0 0 0"), vline + 4, "x '1.5x' is not a finite decimal number");
    expect(with(vline + 4, "3 nan 0 0 0 0"), vline + 4, "not a finite decimal number");
    expect(with(fline + 1, "0 0 1 2.5 0 0 0"), fline + 1, "vertex '2.5' is not an integer");
    expect(with(fline + 1, lines[fline].substr(0, lines[fline].size() - 1) + "2"), fline + 1,
           "ring '2' is not an integer in [0, 1]");
    expect(with(fline + 1, lines[fline].substr(0, lines[fline].rfind(' '))), fline + 1,
           "faces record has 6 fields, expected 7");
  }
  SECTION("wrong count") {
    expect(with(vline, "vertices " + std::to_string(nv + 1)), fline,
           "section 'faces' after " + std::to_string(nv) + " of " + std::to_string(nv + 1));
    expect(with(vline, "vertices " + std::to_string(nv - 1)), vline + nv,
           "more vertices records than announced");
    expect(with(hline, "half-edges 3"), hline, "3 half-edges, the faces have");
    std::vector<std::string> cut(lines.begin(), lines.end() - 1);
    expect(cut, int(lines.size()) - 1, "file ends after");
    std::vector<std::string> more = lines;
    more.push_back("extra");
    expect(more, int(more.size()), "content after the last half-edge record");
    expect(with(vline + 2, "1 0 0 0 0"), vline + 2, "vertices record has 5 fields");
    expect(with(vline + 2, "7 0 0 0 0 0"), vline + 2, "id 7, expected 1");
  }
  SECTION("unknown or misplaced section") {
    expect(with(fline, "triangles " + std::to_string(s.m->nf)), fline,
           "unknown section 'triangles'");
    expect(with(vline, "faces 3"), vline, "section 'faces' where 'vertices' belongs");
    expect(with(1, "# tdv mesh 1"), 1, "format version 1; this build reads version 2");
    expect(with(1, "vertices 3"), 1, "not a tdv mesh file");
    expect(with(vline + 1, "# a comment"), vline + 1, "comment inside a section");
    expect(with(vline + 1, ""), vline + 1, "empty line");
  }
  SECTION("content that contradicts the faces") {
    // Face 0 repeated as face 1: a directed edge used twice.
    const std::string f0 = lines[fline];
    expect(with(fline + 2, "1" + f0.substr(1)), fline, "the faces do not form a disk");
    // Vertex 0 of a 4 x 3 patch is a boundary vertex, not a cell.
    std::string v0 = lines[vline];
    v0[v0.size() - 1] = '1';
    expect(with(vline + 1, v0), vline + 1, "vertex 0: cell 1, but it is a boundary vertex");
    // Half-edge 0 runs 0 -> 1 (canonical ids); claim 0 -> 5 instead.
    std::istringstream h0(lines[hline]);
    std::string id, o, d, fc, T, Tp;
    h0 >> id >> o >> d >> fc >> T >> Tp;
    REQUIRE(id == "0");
    expect(with(hline + 1, "0 0 " + std::to_string(nv - 1) + " " + fc + " " + T + " " + Tp),
           hline + 1, "no edge 0 -> " + std::to_string(nv - 1));
    expect(with(hline + 1, "0 " + o + " " + d + " 3 " + T + " " + Tp), hline + 1,
           "face 3, but");
    const std::string h1 = lines[hline + 1];  // half-edge 1, repeated as 2
    expect(with(hline + 3, "2" + h1.substr(1)), hline + 3, "given twice");
  }
}

TEST_CASE("mesh file I/O errors", "[unit][mesh_io]") {
  sample s = make_sample(4, 3);
  s.cc = circumcentres(s.m.get());
  tdv_err err{};
  tdv_mesh *m = nullptr;
  tdv_fields *f = nullptr;
  CHECK(tdv_mesh_io_read("/nonexistent/final.mesh", nullptr, &m, &f, nullptr, &err) == TDV_EIO);
  CHECK(std::string(err.msg).find("/nonexistent/final.mesh") != std::string::npos);
  CHECK(tdv_mesh_io_read(nullptr, nullptr, &m, &f, nullptr, &err) == TDV_EINVAL);
  CHECK(tdv_mesh_io_write_path("/nonexistent/dir/final.mesh", s.m.get(), s.f.get(),
                               s.cc.data(), nullptr, "r", &err) == TDV_EIO);
  temp_path p;
  CHECK(tdv_mesh_io_write_path(p.path.c_str(), s.m.get(), s.f.get(), s.cc.data(),
                               nullptr, "two\nlines", &err) == TDV_EINVAL);
  CHECK(tdv_mesh_io_write(nullptr, s.m.get(), s.f.get(), s.cc.data(), nullptr, "r", &err) ==
        TDV_EINVAL);
  fields_ptr small(tdv_fields_alloc(4, nullptr));
  CHECK(tdv_mesh_io_write_path(p.path.c_str(), s.m.get(), small.get(), s.cc.data(), nullptr,
                               "r", &err) == TDV_EINVAL);
  s.f->T[5] = NAN;
  CHECK(tdv_mesh_io_write_path(p.path.c_str(), s.m.get(), s.f.get(), s.cc.data(), nullptr,
                               "r", &err) == TDV_ERANGE);
  CHECK(std::string(err.msg).find("half-edge 5") != std::string::npos);
  CHECK(slurp(p.path).empty());  // nothing written before the check
  // A full device: the write fails at flush time.
  FILE *full = std::fopen("/dev/full", "w");
  if (full) {
    s.f->T[5] = 1.0;
    CHECK(tdv_mesh_io_write(full, s.m.get(), s.f.get(), s.cc.data(), nullptr, "r", &err) == TDV_EIO);
    std::fclose(full);
  }
}
