// test_render.cpp -- PNG pictures of the cell tiling: size, layout, colours
// read back with cairo, and the error codes.
#include <catch2/catch.hpp>

#include <cairo.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>
#include <vector>

#include "mesh_fixtures.h"
#include "png_image.h"
extern "C" {
#include "tdv/tdv_render.h"
#include "tdv/tdv_voronoi.h"
}

namespace {

struct temp_png {
  std::string path;
  temp_png() {
    char p[] = "/tmp/tdv_test_render_XXXXXX";
    const int fd = mkstemp(p);
    REQUIRE(fd >= 0);
    close(fd);
    path = p;
  }
  ~temp_png() { std::remove(path.c_str()); }
};

using image = tdvt::png_image;
image load(const std::string &path) { return tdvt::load_png(path); }

uint32_t hex(double rgb[3]) {
  auto byte = [](double c) { return uint32_t(std::lround(c * 255.0)); };
  return byte(rgb[0]) << 16 | byte(rgb[1]) << 8 | byte(rgb[2]);
}

bool close_colour(uint32_t a, uint32_t b, int tol) {
  for (int s = 0; s < 24; s += 8)
    if (std::abs(int((a >> s) & 0xff) - int((b >> s) & 0xff)) > tol) return false;
  return true;
}

// Unit lattice patch (every face equilateral) and its circumcentres.
struct scene {
  tdvt::mesh_ptr m;
  std::vector<double> cc;
};

scene lattice_scene() {
  scene s;
  s.m = tdvt::build(tdvt::lattice(8, 7, 1.0));
  REQUIRE(s.m);
  const tdv_geom geo = tdvt::exact_geom();
  s.cc.resize(2 * s.m->nf);
  REQUIRE(tdv_voronoi_vertices(s.m.get(), &geo, s.cc.data(), nullptr) == TDV_OK);
  return s;
}

// A pixel inside the cell of interior vertex v and inside face f around
// it: halfway from the vertex to the circumcentre, which for equilateral
// faces of side 1 lies 0.14 from the triangle's edges and 0.25 from the
// cell's edges (tens of pixels at the default size).
void probe(const scene &s, const tdv_render_frame &fr, tdv_idx v, tdv_idx f,
           double *x, double *y) {
  const double wx = 0.5 * (s.m->x[v] + s.cc[2 * f]), wy = 0.5 * (s.m->y[v] + s.cc[2 * f + 1]);
  *x = fr.x0 + fr.scale * wx;
  *y = fr.y0 - fr.scale * wy;
}

} // namespace

TEST_CASE("viridis samples and clamping", "[unit][render]") {
  double c[3];
  tdv_render_viridis(0.0, c);
  CHECK(hex(c) == 0x440154u);
  tdv_render_viridis(0.5, c);
  CHECK(hex(c) == 0x21918cu);
  tdv_render_viridis(1.0, c);
  CHECK(hex(c) == 0xfde725u);
  tdv_render_viridis(-3.0, c);
  CHECK(hex(c) == 0x440154u);
  tdv_render_viridis(NAN, c);
  CHECK(hex(c) == 0x440154u);
  tdv_render_viridis(7.0, c);
  CHECK(hex(c) == 0xfde725u);
  // Halfway between the samples at 0 and 0.1: (0x44+0x48)/2 = 0x46,
  // (0x01+0x24)/2 = 18.5, (0x54+0x75)/2 = 100.5.
  tdv_render_viridis(0.05, c);
  CHECK(c[0] * 255.0 == Approx(70.0).epsilon(1e-12));
  CHECK(c[1] * 255.0 == Approx(18.5).epsilon(1e-12));
  CHECK(c[2] * 255.0 == Approx(100.5).epsilon(1e-12));
}

TEST_CASE("cell picture: size, background, cell colours", "[unit][render]") {
  const scene s = lattice_scene();
  const tdv_mesh *m = s.m.get();
  tdv_render_opts o = tdv_render_opts_default();
  o.title = "t = 2.5 tau, q mean 0.50";
  tdv_render_frame fr;
  REQUIRE(tdv_render_layout(m, s.cc.data(), &o, &fr, nullptr) == TDV_OK);
  CHECK(fr.width == 1200);
  // Width 1200 - 2*40 margins - 110 colour bar = 1010 pixels for the
  // box of the vertices: x in [0, 7.5] (cells of boundary vertices are not
  // drawn, interior cells lie inside), so 1010 / 7.5 pixels per unit.
  CHECK(fr.scale == Approx(1010.0 / 7.5).epsilon(1e-12));
  // Height: title 48 + margins 80 + scale * 6 sqrt(3)/2.
  CHECK(fr.height == int(std::ceil(48 + 80 + fr.scale * 3.0 * std::sqrt(3.0))));
  std::vector<double> q(m->nf, 0.5);
  temp_png png;
  tdv_err err{};
  REQUIRE(tdv_render_cells_png(png.path.c_str(), m, s.cc.data(), q.data(), &o, &err) ==
          TDV_OK);
  const image im = load(png.path);
  CHECK(im.width == fr.width);
  CHECK(im.height == fr.height);
  CHECK(im.at(0, 0) == 0xffffffu);
  CHECK(im.at(im.width - 1, im.height - 1) == 0xffffffu);
  CHECK(im.at(5, im.height / 2) == 0xffffffu);  // left margin
  // q = 0.5 everywhere: every cell is viridis(0.5) = #21918c exactly.
  for (tdv_idx v = 0; v < m->nv; ++v) {
    if (tdv_mesh_vertex_boundary(m, v)) continue;
    double x, y;
    probe(s, fr, v, m->he_face[m->vert_he[v]], &x, &y);
    CHECK(im.at(x, y) == 0x21918cu);
  }
  // The colour bar: yellow near its top, purple near its bottom.
  const double bar_x = fr.width - 40 - 110 + 30 + 11;
  CHECK(close_colour(im.at(bar_x, 48 + 40 + 2), 0xfde725u, 3));
  CHECK(close_colour(im.at(bar_x, fr.height - 40 - 2), 0x440154u, 3));
}

TEST_CASE("cell colour is the mean q of its faces", "[unit][render]") {
  const scene s = lattice_scene();
  const tdv_mesh *m = s.m.get();
  std::vector<double> q(m->nf);
  for (tdv_idx f = 0; f < m->nf; ++f) q[f] = (f % 5) / 4.0;
  temp_png png;
  REQUIRE(tdv_render_cells_png(png.path.c_str(), m, s.cc.data(), q.data(), nullptr,
                               nullptr) == TDV_OK);
  const tdv_render_opts o = tdv_render_opts_default();
  tdv_render_frame fr;
  REQUIRE(tdv_render_layout(m, s.cc.data(), &o, &fr, nullptr) == TDV_OK);
  const image im = load(png.path);
  int checked = 0;
  for (tdv_idx v = 0; v < m->nv; ++v) {
    if (tdv_mesh_vertex_boundary(m, v)) continue;
    double sum = 0.0, rgb[3], x, y;
    int n = 0;
    for (tdv_idx f = 0; f < m->nf; ++f) {  // faces with corner v, brute force
      tdv_idx h = m->face_he[f];
      for (int k = 0; k < 3; ++k, h = m->he_next[h])
        if (m->he_orig[h] == v) sum += q[f], ++n;
    }
    REQUIRE(n == 6);
    tdv_render_viridis(sum / n, rgb);
    probe(s, fr, v, m->he_face[m->vert_he[v]], &x, &y);
    CHECK(close_colour(im.at(x, y), hex(rgb), 1));
    ++checked;
  }
  CHECK(checked == 6 * 5);  // interior vertices of an 8 x 7 patch
}

TEST_CASE("render errors", "[unit][render]") {
  scene s = lattice_scene();
  const tdv_mesh *m = s.m.get();
  std::vector<double> q(m->nf, 0.2);
  tdv_render_opts o = tdv_render_opts_default();
  tdv_err err{};
  temp_png png;
  const char *p = png.path.c_str();
  CHECK(tdv_render_cells_png("/nonexistent/dir/cells.png", m, s.cc.data(), q.data(), &o,
                             &err) == TDV_EIO);
  CHECK(std::string(err.msg).find("/nonexistent/dir/cells.png") != std::string::npos);
  CHECK(tdv_render_cells_png(nullptr, m, s.cc.data(), q.data(), &o, &err) == TDV_EINVAL);
  o.width = 10;
  CHECK(tdv_render_cells_png(p, m, s.cc.data(), q.data(), &o, &err) == TDV_EINVAL);
  o = tdv_render_opts_default();
  o.q_max = o.q_min;
  CHECK(tdv_render_cells_png(p, m, s.cc.data(), q.data(), &o, &err) == TDV_EINVAL);
  o = tdv_render_opts_default();
  o.line_width = 0.0;
  CHECK(tdv_render_cells_png(p, m, s.cc.data(), q.data(), &o, &err) == TDV_EINVAL);
  o = tdv_render_opts_default();
  q[3] = NAN;
  CHECK(tdv_render_cells_png(p, m, s.cc.data(), q.data(), &o, &err) == TDV_ERANGE);
  CHECK(std::string(err.msg).find("face 3") != std::string::npos);
  q[3] = 0.2;
  // A face of an interior vertex: its circumcentre is drawn, so checked.
  const tdv_idx v = 2 * 8 + 3, f = m->he_face[m->vert_he[v]];
  s.cc[2 * f] = INFINITY;
  CHECK(tdv_render_cells_png(p, m, s.cc.data(), q.data(), &o, &err) == TDV_ERANGE);
  // Three collinear points: a mesh of one flat face has a box of height 0.
  tdvt::tri_list flat;
  flat.xy = {0, 0, 1, 0, 2, 0};
  flat.tri = {0, 1, 2};
  auto fm = tdvt::build(flat);
  REQUIRE(fm);
  const double fcc[2] = {0, 0}, fq[1] = {0};
  CHECK(tdv_render_cells_png(p, fm.get(), fcc, fq, &o, &err) == TDV_EDEGEN);
}
