/*
 * render.c -- PNG pictures of the cell tiling coloured by q, with the
 * tension triangulation over it (cairo image surface, ARGB32).
 *
 * Layout, in pixels, for an image W wide:
 *
 *   +--------------------------------------------+
 *   | title (band of TITLE_BAND)                  |
 *   |  margin                                     |
 *   |  +-------------------------+      +--+      |
 *   |  | cells + triangulation,  |      |  | 1.0  |
 *   |  | fitted and centred      |      |  | 0.5  |  colour bar
 *   |  +-------------------------+      +--+ 0.0  |  (BAR_BAND wide)
 *   |  margin                                     |
 *   +--------------------------------------------+
 *
 * Does not compute circumcentres or q: the caller passes them, so the
 * picture shows exactly the values a run measured.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <cairo.h>

#include "internal.h"
#include "stroke_font.h"
#include "tdv/tdv_render.h"

#define TITLE_BAND 48  /* pixels above the drawing for the title */
#define BAR_BAND 110   /* pixels right of the drawing: bar, ticks, labels */
#define BAR_WIDTH 22   /* pixels of the colour bar itself */
#define TEXT_CAP 14.0  /* pixels: cap height of the title and labels */

/* matplotlib's viridis at t = 0, 0.1, ..., 1 (sRGB bytes). */
static const unsigned char kViridis[11][3] = {
    {0x44, 0x01, 0x54}, {0x48, 0x24, 0x75}, {0x41, 0x44, 0x87},
    {0x35, 0x5f, 0x8d}, {0x2a, 0x78, 0x8e}, {0x21, 0x91, 0x8c},
    {0x22, 0xa8, 0x84}, {0x44, 0xbf, 0x70}, {0x7a, 0xd1, 0x51},
    {0xbd, 0xdf, 0x26}, {0xfd, 0xe7, 0x25}};

tdv_render_opts tdv_render_opts_default(void) {
  tdv_render_opts o;
  o.width = 1200;
  o.margin = 40;
  o.q_min = 0.0;
  o.q_max = 1.0;
  o.line_width = 1.0;
  o.title = NULL;
  return o;
}

void tdv_render_viridis(double t, double rgb[3]) {
  int k, c;
  double u;
  if (!(t > 0.0)) t = 0.0; /* also NaN: the low end */
  if (t > 1.0) t = 1.0;
  k = (int)(t * 10.0);
  if (k > 9) k = 9;
  u = t * 10.0 - k;
  for (c = 0; c < 3; ++c)
    rgb[c] = ((1.0 - u) * kViridis[k][c] + u * kViridis[k + 1][c]) / 255.0;
}

static tdv_status check_opts(const tdv_render_opts *o, tdv_err *err) {
  if (o->width < 64 || o->width > 16384 || o->margin < 0 ||
      o->margin > o->width / 8)
    return TDV_FAIL(err, TDV_EINVAL, "render: width %d, margin %d", o->width,
                    o->margin);
  if (!isfinite(o->q_min) || !isfinite(o->q_max) || !(o->q_min < o->q_max))
    return TDV_FAIL(err, TDV_EINVAL, "render: colour scale [%g, %g]", o->q_min,
                    o->q_max);
  if (!(o->line_width > 0.0 && o->line_width <= 20.0))
    return TDV_FAIL(err, TDV_EINVAL, "render: line width %g", o->line_width);
  return TDV_OK;
}

/* Grow the box lo/hi by point p. */
static void box_add(double lo[2], double hi[2], double px, double py) {
  lo[0] = fmin(lo[0], px);
  lo[1] = fmin(lo[1], py);
  hi[0] = fmax(hi[0], px);
  hi[1] = fmax(hi[1], py);
}

tdv_status tdv_render_layout(const tdv_mesh *m, const double *cc,
                             const tdv_render_opts *o, tdv_render_frame *fr,
                             tdv_err *err) {
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  double bw, bh, pw, ph, scale;
  tdv_idx v, h;
  tdv_status st;
  if (!m || !cc || !o || !fr) return TDV_FAIL(err, TDV_EINVAL, "render: NULL argument");
  if ((st = check_opts(o, err))) return st;
  for (v = 0; v < m->nv; ++v) {
    if (!isfinite(m->x[v]) || !isfinite(m->y[v]))
      return TDV_FAIL(err, TDV_ERANGE, "render: vertex %d not finite", (int)v);
    box_add(lo, hi, m->x[v], m->y[v]);
  }
  for (h = 0; h < 2 * m->ne; ++h) { /* cell vertices of interior cells */
    const tdv_idx f = m->he_face[h];
    if (f == TDV_NONE || tdv_mesh_vertex_boundary(m, m->he_orig[h])) continue;
    if (!isfinite(cc[2 * f]) || !isfinite(cc[2 * f + 1]))
      return TDV_FAIL(err, TDV_ERANGE, "render: cell vertex of face %d not finite",
                      (int)f);
    box_add(lo, hi, cc[2 * f], cc[2 * f + 1]);
  }
  bw = hi[0] - lo[0];
  bh = hi[1] - lo[1];
  if (!(bw > 0.0) || !(bh > 0.0))
    return TDV_FAIL(err, TDV_EDEGEN, "render: drawing box %g x %g", bw, bh);
  pw = o->width - 2.0 * o->margin - BAR_BAND;
  scale = pw / bw;
  ph = scale * bh;
  if (TITLE_BAND + 2.0 * o->margin + ph > 2.0 * o->width) { /* too tall */
    ph = 2.0 * o->width - TITLE_BAND - 2.0 * o->margin;
    scale = ph / bh;
  }
  fr->width = o->width;
  fr->height = (int)ceil(TITLE_BAND + 2.0 * o->margin + ph);
  fr->scale = scale;
  /* Centre the box in the plot area. */
  fr->x0 = o->margin + 0.5 * (pw - scale * bw) - scale * lo[0];
  fr->y0 = TITLE_BAND + o->margin + 0.5 * (ph - scale * bh) + scale * hi[1];
  return TDV_OK;
}

/* ---- drawing ---------------------------------------------------------------- */

static double px(const tdv_render_frame *fr, double x) { return fr->x0 + fr->scale * x; }
static double py(const tdv_render_frame *fr, double y) { return fr->y0 - fr->scale * y; }

/* The polygon of interior vertex v (circumcentres of its faces, counter-
 * clockwise from vert_he[v]) as the current path; *qbar = mean q of those
 * faces, summed in that order. */
static void cell_path(cairo_t *cr, const tdv_render_frame *fr, const tdv_mesh *m,
                      const double *cc, const double *face_q, tdv_idx v,
                      double *qbar) {
  const tdv_idx first = m->vert_he[v];
  tdv_idx h = first, n = 0;
  double sum = 0.0;
  do {
    const tdv_idx f = m->he_face[h];
    if (n == 0) cairo_move_to(cr, px(fr, cc[2 * f]), py(fr, cc[2 * f + 1]));
    else cairo_line_to(cr, px(fr, cc[2 * f]), py(fr, cc[2 * f + 1]));
    sum += face_q[f];
    ++n;
    h = tdv_he_twin(m->he_prev[h]);
  } while (h != first);
  cairo_close_path(cr);
  *qbar = sum / n;
}

static void draw_cells(cairo_t *cr, const tdv_render_frame *fr, const tdv_mesh *m,
                       const double *cc, const double *face_q,
                       const tdv_render_opts *o) {
  tdv_idx v;
  for (v = 0; v < m->nv; ++v) {
    double q, rgb[3];
    if (tdv_mesh_vertex_boundary(m, v)) continue;
    cell_path(cr, fr, m, cc, face_q, v, &q);
    tdv_render_viridis((q - o->q_min) / (o->q_max - o->q_min), rgb);
    cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
    cairo_fill_preserve(cr);
    /* Thin light outlines, so that cells of equal colour stay apart. */
    cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.7);
    cairo_set_line_width(cr, 0.6 * o->line_width);
    cairo_stroke(cr);
  }
}

static void draw_triangulation(cairo_t *cr, const tdv_render_frame *fr,
                               const tdv_mesh *m, const tdv_render_opts *o) {
  tdv_idx e;
  cairo_set_source_rgba(cr, 0.1, 0.1, 0.1, 0.8);
  cairo_set_line_width(cr, o->line_width);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (e = 0; e < m->ne; ++e) {
    const tdv_idx a = m->he_orig[2 * e], b = m->he_orig[2 * e + 1];
    if (!tdv_mesh_edge_live(m, e)) continue;
    cairo_move_to(cr, px(fr, m->x[a]), py(fr, m->y[a]));
    cairo_line_to(cr, px(fr, m->x[b]), py(fr, m->y[b]));
  }
  cairo_stroke(cr);
}

/* Vertical bar from q_min (bottom) to q_max (top) right of the drawing,
 * with ticks at the ends and the middle. */
static void draw_colour_bar(cairo_t *cr, const tdv_render_frame *fr,
                            const tdv_render_opts *o) {
  const double x = fr->width - o->margin - BAR_BAND + 30.0;
  const double top = TITLE_BAND + o->margin, bottom = fr->height - o->margin;
  cairo_pattern_t *grad = cairo_pattern_create_linear(0.0, bottom, 0.0, top);
  char label[32];
  int k;
  for (k = 0; k <= 10; ++k)
    cairo_pattern_add_color_stop_rgb(grad, k / 10.0, kViridis[k][0] / 255.0,
                                     kViridis[k][1] / 255.0, kViridis[k][2] / 255.0);
  cairo_rectangle(cr, x, top, BAR_WIDTH, bottom - top);
  cairo_set_source(cr, grad);
  cairo_fill_preserve(cr);
  cairo_pattern_destroy(grad);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  for (k = 0; k <= 2; ++k) {
    const double y = bottom + (top - bottom) * k / 2.0;
    cairo_set_line_width(cr, 1.0);
    cairo_move_to(cr, x + BAR_WIDTH, y);
    cairo_line_to(cr, x + BAR_WIDTH + 5.0, y);
    cairo_stroke(cr);
    snprintf(label, sizeof label, "%.2f", o->q_min + (o->q_max - o->q_min) * k / 2.0);
    tdvi_draw_text(cr, x + BAR_WIDTH + 14.0, y + 0.5 * TEXT_CAP, TEXT_CAP, label);
  }
  tdvi_draw_text(cr, x + 5.0, top - 10.0, TEXT_CAP, "q");
}

tdv_status tdv_render_cells_png(const char *path, const tdv_mesh *m,
                                const double *cc, const double *face_q,
                                const tdv_render_opts *o, tdv_err *err) {
  const tdv_render_opts dflt = tdv_render_opts_default();
  tdv_render_frame fr;
  cairo_surface_t *surf;
  cairo_t *cr;
  cairo_status_t cs;
  tdv_status st;
  tdv_idx f;
  if (!o) o = &dflt;
  if (!path || !face_q) return TDV_FAIL(err, TDV_EINVAL, "render: NULL argument");
  if ((st = tdv_render_layout(m, cc, o, &fr, err))) return st;
  for (f = 0; f < m->nf; ++f)
    if (!isfinite(face_q[f]))
      return TDV_FAIL(err, TDV_ERANGE, "render: q of face %d not finite", (int)f);
  surf = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, fr.width, fr.height);
  cr = cairo_create(surf);
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  draw_cells(cr, &fr, m, cc, face_q, o);
  draw_triangulation(cr, &fr, m, o);
  draw_colour_bar(cr, &fr, o);
  if (o->title) {
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    tdvi_draw_text(cr, o->margin, 0.5 * (TITLE_BAND + TEXT_CAP), TEXT_CAP, o->title);
  }
  cs = cairo_status(cr);
  if (cs == CAIRO_STATUS_SUCCESS) cs = cairo_surface_write_to_png(surf, path);
  cairo_destroy(cr);
  cairo_surface_destroy(surf);
  return tdvi_from_cairo(cs, "render", path, err);
}
