// Line and scatter plots (tdv_plot.h) read back with cairo: the image size
// of a grid of panels, where a line lands, the same bytes from the same
// calls, the error codes; series.png of a run's series.csv.
#include <catch2/catch.hpp>

#include <cairo.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

extern "C" {
#include "tdv/tdv_plot.h"
}
#include "png_image.h"
#include "program.h"
#include "scratch.h"

namespace {

struct plot_free {
  void operator()(tdv_plot *p) const { tdv_plot_free(p); }
};
using plot_ptr = std::unique_ptr<tdv_plot, plot_free>;

using image = tdvt::png_image;
image load(const std::string &path) { return tdvt::load_png(path); }

// The axes box of panel 0 (plot.c's layout: LEFT 84, TOP 34 under a title
// band of 40, RIGHT 24, BOTTOM 62).
constexpr int kBoxX = 84, kBoxY = 40 + 34, kBoxW = TDV_PLOT_PANEL_W - 84 - 24,
              kBoxH = TDV_PLOT_PANEL_H - 34 - 62;

} // namespace

TEST_CASE("plot: size of a grid of panels; a diagonal line through the box centre",
          "[unit][plot]") {
  tdv_err err{};
  plot_ptr p(tdv_plot_alloc(2, 3, "title", &err));
  REQUIRE(p);
  const double x[2] = {0, 1}, y[2] = {0, 1};
  REQUIRE(tdv_plot_range(p.get(), 0, 0, 1, 0, 1, &err) == TDV_OK);
  REQUIRE(tdv_plot_labels(p.get(), 0, "x", "y", "panel", &err) == TDV_OK);
  REQUIRE(tdv_plot_add(p.get(), 0, TDV_PLOT_LINE, 3, NULL, x, y, NULL, 2, &err) == TDV_OK);
  const std::string path = tdvt::scratch("grid.png");
  REQUIRE(tdv_plot_write_png(p.get(), path.c_str(), &err) == TDV_OK);
  const image im = load(path);
  CHECK(im.width == 3 * TDV_PLOT_PANEL_W);
  CHECK(im.height == 40 + 2 * TDV_PLOT_PANEL_H);
  // The line from (0, 0) to (1, 1) passes the box centre in colour 3
  // (red, #d62728); a point off the diagonal is white.
  const uint32_t c = im.at(kBoxX + kBoxW / 2, kBoxY + kBoxH / 2);
  CHECK(((c >> 16) & 0xff) > 0xa0);
  CHECK((c & 0xff) < 0x80);
  CHECK(im.at(kBoxX + kBoxW / 4, kBoxY + kBoxH / 4) == 0xffffffu);
  // An empty panel is drawn too (axes), and the bytes are a function of
  // the calls only.
  const std::string again = tdvt::scratch("grid2.png");
  REQUIRE(tdv_plot_write_png(p.get(), again.c_str(), &err) == TDV_OK);
  CHECK(tdvt::slurp(path) == tdvt::slurp(again));
}

TEST_CASE("plot: bands, values with a colour scale, non-finite points skipped", "[unit][plot]") {
  tdv_err err{};
  plot_ptr p(tdv_plot_alloc(1, 1, NULL, &err));
  REQUIRE(p);
  const double x[4] = {0, 1, NAN, 3}, lo[4] = {0, 0, 0, 0}, hi[4] = {1, 1, 1, 1},
               c[4] = {0, 0.5, 1, INFINITY};
  REQUIRE(tdv_plot_add(p.get(), 0, TDV_PLOT_BAND, 0, "band", x, lo, hi, 4, &err) == TDV_OK);
  REQUIRE(tdv_plot_colour_scale(p.get(), 0, 0, 1, "c", &err) == TDV_OK);
  REQUIRE(tdv_plot_add(p.get(), 0, TDV_PLOT_VALUES, 0, NULL, x, hi, c, 4, &err) == TDV_OK);
  const std::string path = tdvt::scratch("band.png");
  REQUIRE(tdv_plot_write_png(p.get(), path.c_str(), &err) == TDV_OK);
  const image im = load(path);
  CHECK(im.width == TDV_PLOT_PANEL_W);
  // The band from x = 0 to 1 is shaded (not white, light) at its middle.
  bool shaded = false;
  for (int px = kBoxX + 5; px < kBoxX + kBoxW / 3; px++)
    shaded |= im.at(px, kBoxY + kBoxH / 2) != 0xffffffu;
  CHECK(shaded);
}

TEST_CASE("plot: errors", "[unit][plot]") {
  tdv_err err{};
  CHECK(!tdv_plot_alloc(0, 1, NULL, &err));
  CHECK(err.code == TDV_EINVAL);
  CHECK(!tdv_plot_alloc(4, 4, NULL, &err)); // more than TDV_PLOT_MAX_PANELS
  plot_ptr p(tdv_plot_alloc(1, 2, NULL, &err));
  REQUIRE(p);
  const double x[1] = {0};
  CHECK(tdv_plot_add(p.get(), 2, TDV_PLOT_LINE, 0, NULL, x, x, NULL, 1, &err) == TDV_EINVAL);
  CHECK(tdv_plot_add(p.get(), 0, TDV_PLOT_BAND, 0, NULL, x, x, NULL, 1, &err) == TDV_EINVAL);
  CHECK(tdv_plot_add(p.get(), 0, TDV_PLOT_LINE, 0, NULL, x, x, NULL, -1, &err) == TDV_EINVAL);
  CHECK(tdv_plot_range(p.get(), 0, 1, 0, NAN, NAN, &err) == TDV_EINVAL);
  CHECK(tdv_plot_range(p.get(), 0, INFINITY, NAN, NAN, NAN, &err) == TDV_EINVAL);
  CHECK(tdv_plot_colour_scale(p.get(), 0, 1, 1, "c", &err) == TDV_EINVAL);
  CHECK(tdv_plot_labels(p.get(), -1, "x", "y", NULL, &err) == TDV_EINVAL);
  for (int k = 0; k < TDV_PLOT_MAX_SERIES; k++)
    REQUIRE(tdv_plot_add(p.get(), 1, TDV_PLOT_POINTS, k, NULL, x, x, NULL, 1, &err) == TDV_OK);
  CHECK(tdv_plot_add(p.get(), 1, TDV_PLOT_POINTS, 0, NULL, x, x, NULL, 1, &err) == TDV_EINVAL);
  CHECK(std::string(err.msg).find("more than") != std::string::npos);
  CHECK(tdv_plot_write_png(p.get(), tdvt::scratch("no_such_folder/x.png").c_str(), &err) == TDV_EIO);
  CHECK(std::string(err.msg).find(tdvt::scratch("no_such_folder/x.png")) != std::string::npos);
}

TEST_CASE("series.png of a run's series.csv, of a mean-field comparison; bad files",
          "[unit][plot]") {
  const std::string run = tdvt::scratch("series.csv"), mf = tdvt::scratch("mf.csv");
  {
    std::ofstream f(run);
    f << "step,t,cells,q,N,aspect_ratio,t1_rate\n";
    for (int k = 0; k <= 50; k++)
      f << k << "," << 0.05 * k << ",100," << 0.3 + 0.001 * k << "," << std::exp(-0.05 * k) << ","
        << 1 + 0.02 * k << "," << (k % 3) << "\n";
    std::ofstream g(mf);
    g << "t,q,N,aspect_ratio,gamma,q_measured,N_measured,aspect_ratio_measured,gamma_measured\n"
      << "0,0.3,0.5,1,0,0.3,0.5,1,0\n1,0.4,0.2,2,1,0.38,0.25,1.8,1.2\n";
  }
  tdv_err err{};
  const std::string png = tdvt::scratch("series.png");
  REQUIRE(tdv_plot_series_png(run.c_str(), png.c_str(), "run", &err) == TDV_OK);
  image im = load(png);
  CHECK(im.width == 2 * TDV_PLOT_PANEL_W);
  CHECK(im.height == 40 + 2 * TDV_PLOT_PANEL_H);
  REQUIRE(tdv_plot_series_png(mf.c_str(), png.c_str(), NULL, &err) == TDV_OK);
  const std::string bad = tdvt::scratch("bad.csv");
  std::ofstream(bad) << "t,x\n0,1\n";
  CHECK(tdv_plot_series_png(bad.c_str(), png.c_str(), NULL, &err) == TDV_EPARSE);
  CHECK(std::string(err.msg).find("not a series.csv") != std::string::npos);
  std::ofstream(bad) << "t,q,N,aspect_ratio,t1_rate\n0,0.3,0.5,x,0\n";
  CHECK(tdv_plot_series_png(bad.c_str(), png.c_str(), NULL, &err) == TDV_EPARSE);
  CHECK(std::string(err.msg).find(bad + ":2: column 'aspect_ratio'") != std::string::npos);
  CHECK(tdv_plot_series_png(tdvt::scratch("missing.csv").c_str(), png.c_str(), NULL, &err) == TDV_EIO);
}
