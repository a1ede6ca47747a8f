/*
 * plot.c -- line and scatter plots as PNG (tdv_plot.h).
 *
 * Layout of one panel, TDV_PLOT_PANEL_W x TDV_PLOT_PANEL_H pixels:
 *
 *   +------------------------------------------+
 *   |        panel title (TOP)                  |
 *   | y  +---------------------------+  bar     |
 *   | lab|  legend                   |  (BAR,   |
 *   | +  |        series, clipped    |  only    |
 *   |tick|                           |  with a  |
 *   |    +---------------------------+  scale)  |
 *   |        ticks, x label (BOTTOM)            |
 *   +------------------------------------------+
 *
 * Ranges are resolved when the plot is written, from every series of the
 * panel, so the order of the calls does not matter.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cairo.h>

#include "internal.h"
#include "stroke_font.h"
#include "tdv/tdv_plot.h"
#include "tdv/tdv_render.h"

#define TITLE_BAND 40 /* pixels above the panels for the plot's title */
#define LEFT 84       /* pixels left of the axes: tick labels, y label */
#define BOTTOM 62     /* below the axes: tick labels, x label */
#define TOP 34        /* above the axes: the panel's title */
#define RIGHT 24      /* right of the axes */
#define BAR 96        /* more on the right for a colour bar */
#define CAP 12.0      /* cap height of labels, pixels */
#define SMALL 10.0    /* of tick labels and the legend */
#define LABEL_MAX 96  /* bytes of a label */
#define PAD 0.04      /* a data range is widened by this fraction each side */

static const double PLOT_PI = 3.14159265358979323846;

typedef struct series {
  tdv_plot_kind kind;
  int colour;
  char label[LABEL_MAX];
  tdv_idx n;
  double *xyz; /* [3n]: x, y, z interleaved (z 0 when unused) */
} series;

typedef struct plot_panel {
  char xlabel[LABEL_MAX], ylabel[LABEL_MAX], title[LABEL_MAX];
  double range[4];      /* xlo, xhi, ylo, yhi; NAN: from the data */
  int has_scale;
  double c_lo, c_hi;
  char c_label[LABEL_MAX];
  int nseries;
  series s[TDV_PLOT_MAX_SERIES];
} plot_panel;

struct tdv_plot {
  int rows, cols;
  char title[2 * LABEL_MAX];
  plot_panel p[TDV_PLOT_MAX_PANELS];
};

/* Eight colours told apart also in grey (matplotlib's tab10, first eight). */
static const double kPalette[8][3] = {
    {0.122, 0.467, 0.706}, {1.000, 0.498, 0.055}, {0.173, 0.627, 0.173},
    {0.839, 0.153, 0.157}, {0.580, 0.404, 0.741}, {0.549, 0.337, 0.294},
    {0.890, 0.467, 0.761}, {0.498, 0.498, 0.498}};

static void copy_label(char *dst, const char *src) {
  snprintf(dst, LABEL_MAX, "%s", src ? src : "");
}

tdv_plot *tdv_plot_alloc(int rows, int cols, const char *title, tdv_err *err) {
  tdv_plot *p;
  if (rows < 1 || cols < 1 || rows * cols > TDV_PLOT_MAX_PANELS) {
    TDV_FAIL(err, TDV_EINVAL, "plot: %d x %d panels (at most %d)", rows, cols,
             TDV_PLOT_MAX_PANELS);
    return NULL;
  }
  if (!(p = tdvi_calloc(1, sizeof *p, "plot", err))) return NULL;
  p->rows = rows;
  p->cols = cols;
  snprintf(p->title, sizeof p->title, "%s", title ? title : "");
  for (int i = 0; i < TDV_PLOT_MAX_PANELS; i++)
    for (int k = 0; k < 4; k++) p->p[i].range[k] = NAN;
  return p;
}

void tdv_plot_free(tdv_plot *p) {
  if (!p) return;
  for (int i = 0; i < TDV_PLOT_MAX_PANELS; i++)
    for (int k = 0; k < p->p[i].nseries; k++) free(p->p[i].s[k].xyz);
  free(p);
}

static tdv_status check_panel(const tdv_plot *p, int panel, tdv_err *err) {
  if (!p || panel < 0 || panel >= p->rows * p->cols)
    return TDV_FAIL(err, TDV_EINVAL, "plot: no panel %d", panel);
  return TDV_OK;
}

tdv_status tdv_plot_labels(tdv_plot *p, int panel, const char *xlabel, const char *ylabel,
                           const char *title, tdv_err *err) {
  tdv_status st = check_panel(p, panel, err);
  if (st != TDV_OK) return st;
  copy_label(p->p[panel].xlabel, xlabel);
  copy_label(p->p[panel].ylabel, ylabel);
  copy_label(p->p[panel].title, title);
  return TDV_OK;
}

tdv_status tdv_plot_range(tdv_plot *p, int panel, double xlo, double xhi, double ylo,
                          double yhi, tdv_err *err) {
  const double r[4] = {xlo, xhi, ylo, yhi};
  tdv_status st = check_panel(p, panel, err);
  if (st != TDV_OK) return st;
  for (int k = 0; k < 4; k++)
    if (isinf(r[k])) return TDV_FAIL(err, TDV_EINVAL, "plot: infinite range end");
  if ((!isnan(xlo) && !isnan(xhi) && !(xlo < xhi)) || (!isnan(ylo) && !isnan(yhi) && !(ylo < yhi)))
    return TDV_FAIL(err, TDV_EINVAL, "plot: empty range");
  memcpy(p->p[panel].range, r, sizeof r);
  return TDV_OK;
}

tdv_status tdv_plot_colour_scale(tdv_plot *p, int panel, double lo, double hi, const char *label,
                                 tdv_err *err) {
  tdv_status st = check_panel(p, panel, err);
  if (st != TDV_OK) return st;
  if (!isfinite(lo) || !isfinite(hi) || !(lo < hi))
    return TDV_FAIL(err, TDV_EINVAL, "plot: colour scale [%g, %g]", lo, hi);
  p->p[panel].has_scale = 1;
  p->p[panel].c_lo = lo;
  p->p[panel].c_hi = hi;
  copy_label(p->p[panel].c_label, label);
  return TDV_OK;
}

tdv_status tdv_plot_add(tdv_plot *p, int panel, tdv_plot_kind kind, int colour,
                        const char *label, const double *x, const double *y, const double *z,
                        tdv_idx n, tdv_err *err) {
  const int needs_z = kind == TDV_PLOT_BAND || kind == TDV_PLOT_VALUES;
  tdv_status st = check_panel(p, panel, err);
  plot_panel *pn;
  series *s;
  if (st != TDV_OK) return st;
  pn = &p->p[panel];
  if (n < 0 || (n > 0 && (!x || !y || (needs_z && !z))) || kind < TDV_PLOT_LINE ||
      kind > TDV_PLOT_BAND)
    return TDV_FAIL(err, TDV_EINVAL, "plot: bad series (kind %d, %d points)", (int)kind, (int)n);
  if (pn->nseries == TDV_PLOT_MAX_SERIES)
    return TDV_FAIL(err, TDV_EINVAL, "plot: more than %d series in panel %d",
                    TDV_PLOT_MAX_SERIES, panel);
  s = &pn->s[pn->nseries];
  if (!(s->xyz = tdvi_calloc((size_t)(n > 0 ? n : 1), 3 * sizeof *s->xyz, "plot series", err)))
    return TDV_ENOMEM;
  for (tdv_idx i = 0; i < n; i++) {
    s->xyz[3 * i] = x[i];
    s->xyz[3 * i + 1] = y[i];
    s->xyz[3 * i + 2] = needs_z ? z[i] : 0.0;
  }
  s->kind = kind;
  s->colour = ((colour % 8) + 8) % 8;
  s->n = n;
  copy_label(s->label, label);
  pn->nseries++;
  return TDV_OK;
}

/* ---- ranges and ticks ---- */

/* The resolved range of axis (0 x, 1 y) of pn into lo/hi. */
static void resolve(const plot_panel *pn, int axis, double *lo, double *hi) {
  double a = INFINITY, b = -INFINITY;
  for (int k = 0; k < pn->nseries; k++) {
    const series *s = &pn->s[k];
    for (tdv_idx i = 0; i < s->n; i++) {
      const double *r = s->xyz + 3 * i;
      const double v = r[axis], w = axis == 1 && s->kind == TDV_PLOT_BAND ? r[2] : v;
      if (!isfinite(r[0]) || !isfinite(r[1])) continue;
      a = fmin(a, fmin(v, isfinite(w) ? w : v));
      b = fmax(b, fmax(v, isfinite(w) ? w : v));
    }
  }
  if (!(a <= b)) a = 0, b = 1; /* no data */
  if (a == b) {
    const double d = a == 0 ? 1.0 : 0.05 * fabs(a);
    a -= d, b += d;
  } else {
    const double d = PAD * (b - a);
    a -= d, b += d;
  }
  *lo = isnan(pn->range[2 * axis]) ? a : pn->range[2 * axis];
  *hi = isnan(pn->range[2 * axis + 1]) ? b : pn->range[2 * axis + 1];
  if (!(*lo < *hi)) *hi = *lo + 1.0; /* one end fixed past the data's other */
}

/* A step of 1, 2 or 5 times a power of ten giving about five ticks. */
static double tick_step(double lo, double hi, int *decimals) {
  const double raw = (hi - lo) / 5.0, mag = pow(10.0, floor(log10(raw)));
  const double norm = raw / mag;
  const double step = (norm < 1.5 ? 1 : norm < 3 ? 2 : norm < 7 ? 5 : 10) * mag;
  *decimals = step >= 1 ? 0 : (int)ceil(-log10(step) - 1e-9);
  return step;
}

/* ---- drawing ---- */

typedef struct frame {
  double x0, y0, w, h;     /* the axes box in pixels (y0 its top) */
  double xlo, xhi, ylo, yhi;
} frame;

static double fx(const frame *f, double x) { return f->x0 + (x - f->xlo) / (f->xhi - f->xlo) * f->w; }
static double fy(const frame *f, double y) {
  return f->y0 + f->h - (y - f->ylo) / (f->yhi - f->ylo) * f->h;
}

static void draw_rotated(cairo_t *cr, double x, double y, double cap, const char *s) {
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -PLOT_PI / 2);
  tdvi_draw_text(cr, -0.5 * tdvi_text_width(cap, s), 0, cap, s);
  cairo_restore(cr);
}

static void draw_axes(cairo_t *cr, const frame *f, const plot_panel *pn) {
  char label[64];
  int dec;
  double step;
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, f->x0, f->y0, f->w, f->h);
  cairo_stroke(cr);
  step = tick_step(f->xlo, f->xhi, &dec);
  for (double v = ceil(f->xlo / step - 1e-9) * step; v <= f->xhi + 1e-9 * step; v += step) {
    const double x = fx(f, v);
    cairo_move_to(cr, x, f->y0 + f->h);
    cairo_line_to(cr, x, f->y0 + f->h + 5);
    cairo_stroke(cr);
    snprintf(label, sizeof label, "%.*f", dec, fabs(v) < 1e-12 * step ? 0.0 : v);
    tdvi_draw_text(cr, x - 0.5 * tdvi_text_width(SMALL, label), f->y0 + f->h + 20, SMALL, label);
  }
  step = tick_step(f->ylo, f->yhi, &dec);
  for (double v = ceil(f->ylo / step - 1e-9) * step; v <= f->yhi + 1e-9 * step; v += step) {
    const double y = fy(f, v);
    cairo_move_to(cr, f->x0 - 5, y);
    cairo_line_to(cr, f->x0, y);
    cairo_stroke(cr);
    snprintf(label, sizeof label, "%.*f", dec, fabs(v) < 1e-12 * step ? 0.0 : v);
    tdvi_draw_text(cr, f->x0 - 9 - tdvi_text_width(SMALL, label), y + 0.5 * SMALL, SMALL, label);
  }
  tdvi_draw_text(cr, f->x0 + 0.5 * (f->w - tdvi_text_width(CAP, pn->xlabel)), f->y0 + f->h + 46,
                 CAP, pn->xlabel);
  draw_rotated(cr, f->x0 - LEFT + 22, f->y0 + 0.5 * f->h, CAP, pn->ylabel);
  tdvi_draw_text(cr, f->x0 + 0.5 * (f->w - tdvi_text_width(CAP, pn->title)), f->y0 - 12, CAP,
                 pn->title);
}

static void set_colour(cairo_t *cr, const series *s, double alpha) {
  const double *c = kPalette[s->colour];
  cairo_set_source_rgba(cr, c[0], c[1], c[2], alpha);
}

static void draw_series(cairo_t *cr, const frame *f, const plot_panel *pn, const series *s) {
  const double *r = s->xyz;
  switch (s->kind) {
  case TDV_PLOT_LINE:
  case TDV_PLOT_DASHED: {
    const double dash[2] = {7.0, 4.0};
    int pen = 0;
    set_colour(cr, s, 1.0);
    cairo_set_line_width(cr, 1.8);
    cairo_set_dash(cr, dash, s->kind == TDV_PLOT_DASHED ? 2 : 0, 0);
    for (tdv_idx i = 0; i < s->n; i++, r += 3) {
      if (!isfinite(r[0]) || !isfinite(r[1])) {
        pen = 0;
        continue;
      }
      if (pen) cairo_line_to(cr, fx(f, r[0]), fy(f, r[1]));
      else cairo_move_to(cr, fx(f, r[0]), fy(f, r[1]));
      pen = 1;
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, dash, 0, 0);
    break;
  }
  case TDV_PLOT_POINTS:
  case TDV_PLOT_VALUES:
    for (tdv_idx i = 0; i < s->n; i++, r += 3) {
      if (!isfinite(r[0]) || !isfinite(r[1])) continue;
      if (s->kind == TDV_PLOT_VALUES) {
        double rgb[3];
        tdv_render_viridis(isfinite(r[2]) ? (r[2] - pn->c_lo) / (pn->c_hi - pn->c_lo) : 0, rgb);
        cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
      } else {
        set_colour(cr, s, 0.85);
      }
      cairo_arc(cr, fx(f, r[0]), fy(f, r[1]), 3.5, 0, 2 * PLOT_PI);
      cairo_fill(cr);
    }
    break;
  case TDV_PLOT_BAND: {
    /* Upper edge forward, lower edge back; a non-finite point ends a piece. */
    tdv_idx i = 0;
    set_colour(cr, s, 0.22);
    while (i < s->n) {
      tdv_idx j = i;
      while (j < s->n && isfinite(r[3 * j]) && isfinite(r[3 * j + 1]) && isfinite(r[3 * j + 2])) j++;
      if (j - i >= 2) {
        for (tdv_idx k = i; k < j; k++)
          (k == i ? cairo_move_to : cairo_line_to)(cr, fx(f, r[3 * k]), fy(f, r[3 * k + 2]));
        for (tdv_idx k = j; k-- > i;) cairo_line_to(cr, fx(f, r[3 * k]), fy(f, r[3 * k + 1]));
        cairo_close_path(cr);
        cairo_fill(cr);
      }
      i = j + 1;
    }
    break;
  }
  }
}

static void draw_legend(cairo_t *cr, const frame *f, const plot_panel *pn) {
  double y = f->y0 + 16, wmax = 0;
  int entries = 0;
  for (int k = 0; k < pn->nseries; k++)
    if (pn->s[k].label[0]) {
      entries++;
      wmax = fmax(wmax, tdvi_text_width(SMALL, pn->s[k].label));
    }
  if (!entries) return;
  /* A white box under the entries, so the data behind stay out of them. */
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_rectangle(cr, f->x0 + 4, f->y0 + 4, wmax + 44, 1.7 * SMALL * entries + 6);
  cairo_fill(cr);
  for (int k = 0; k < pn->nseries; k++) {
    const series *s = &pn->s[k];
    const double x = f->x0 + 10;
    if (!s->label[0]) continue;
    if (s->kind == TDV_PLOT_POINTS || s->kind == TDV_PLOT_VALUES) {
      double rgb[3];
      tdv_render_viridis(0.5, rgb);
      if (s->kind == TDV_PLOT_VALUES) cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
      else set_colour(cr, s, 0.85);
      cairo_arc(cr, x + 10, y - 0.5 * SMALL, 3.5, 0, 2 * PLOT_PI);
      cairo_fill(cr);
    } else {
      const double dash[2] = {7.0, 4.0};
      set_colour(cr, s, s->kind == TDV_PLOT_BAND ? 0.35 : 1.0);
      cairo_set_line_width(cr, s->kind == TDV_PLOT_BAND ? 8.0 : 1.8);
      cairo_set_dash(cr, dash, s->kind == TDV_PLOT_DASHED ? 2 : 0, 0);
      cairo_move_to(cr, x, y - 0.5 * SMALL);
      cairo_line_to(cr, x + 22, y - 0.5 * SMALL);
      cairo_stroke(cr);
      cairo_set_dash(cr, dash, 0, 0);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    tdvi_draw_text(cr, x + 30, y, SMALL, s->label);
    y += 1.7 * SMALL;
  }
}

static void draw_scale(cairo_t *cr, const frame *f, const plot_panel *pn) {
  const double x = f->x0 + f->w + 22, w = 16;
  cairo_pattern_t *grad = cairo_pattern_create_linear(0, f->y0 + f->h, 0, f->y0);
  char label[64];
  for (int k = 0; k <= 10; k++) {
    double rgb[3];
    tdv_render_viridis(k / 10.0, rgb);
    cairo_pattern_add_color_stop_rgb(grad, k / 10.0, rgb[0], rgb[1], rgb[2]);
  }
  cairo_rectangle(cr, x, f->y0, w, f->h);
  cairo_set_source(cr, grad);
  cairo_fill(cr);
  cairo_pattern_destroy(grad);
  cairo_set_source_rgb(cr, 0, 0, 0);
  for (int k = 0; k <= 2; k++) {
    snprintf(label, sizeof label, "%.3g", pn->c_lo + (pn->c_hi - pn->c_lo) * k / 2.0);
    tdvi_draw_text(cr, x + w + 4, f->y0 + f->h - f->h * k / 2.0 + 0.5 * SMALL, SMALL, label);
  }
  tdvi_draw_text(cr, x, f->y0 - 4, SMALL, pn->c_label);
}

static void draw_panel(cairo_t *cr, const tdv_plot *p, int i) {
  const plot_panel *pn = &p->p[i];
  const double left = (i % p->cols) * TDV_PLOT_PANEL_W;
  const double top = TITLE_BAND + (i / p->cols) * TDV_PLOT_PANEL_H;
  frame f;
  f.x0 = left + LEFT;
  f.y0 = top + TOP;
  f.w = TDV_PLOT_PANEL_W - LEFT - RIGHT - (pn->has_scale ? BAR : 0);
  f.h = TDV_PLOT_PANEL_H - TOP - BOTTOM;
  resolve(pn, 0, &f.xlo, &f.xhi);
  resolve(pn, 1, &f.ylo, &f.yhi);
  cairo_save(cr);
  cairo_rectangle(cr, f.x0, f.y0, f.w, f.h);
  cairo_clip(cr);
  for (int k = 0; k < pn->nseries; k++)
    if (pn->s[k].kind == TDV_PLOT_BAND) draw_series(cr, &f, pn, &pn->s[k]);
  for (int k = 0; k < pn->nseries; k++)
    if (pn->s[k].kind != TDV_PLOT_BAND) draw_series(cr, &f, pn, &pn->s[k]);
  cairo_restore(cr);
  draw_axes(cr, &f, pn);
  draw_legend(cr, &f, pn);
  if (pn->has_scale) draw_scale(cr, &f, pn);
}

tdv_status tdv_plot_write_png(const tdv_plot *p, const char *path, tdv_err *err) {
  cairo_surface_t *surf;
  cairo_t *cr;
  cairo_status_t cs;
  if (!p || !path) return TDV_FAIL(err, TDV_EINVAL, "plot: NULL argument");
  surf = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, p->cols * TDV_PLOT_PANEL_W,
                                    TITLE_BAND + p->rows * TDV_PLOT_PANEL_H);
  cr = cairo_create(surf);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (int i = 0; i < p->rows * p->cols; i++) draw_panel(cr, p, i);
  cairo_set_source_rgb(cr, 0, 0, 0);
  tdvi_draw_text(cr, 16, 0.5 * TITLE_BAND + 0.5 * 14.0, 14.0, p->title);
  cs = cairo_status(cr);
  if (cs == CAIRO_STATUS_SUCCESS) cs = cairo_surface_write_to_png(surf, path);
  cairo_destroy(cr);
  cairo_surface_destroy(surf);
  return tdvi_from_cairo(cs, "plot", path, err);
}
