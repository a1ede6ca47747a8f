/*
 * tdv_plot.h -- small line and scatter plots as PNG (cairo): a grid of
 * panels, each with linear axes, ticks, labels, a legend and series of
 * lines, dashed lines, points, points coloured by a value (viridis, with a
 * colour bar) and shaded bands (a mean's spread).  For looking at a run or
 * a sweep without a plotting script (series.png, `tdv report`), not for
 * publication.
 *
 * The plot copies the data it is given, so the caller's arrays may go
 * away before writing.  Ranges not set are the data's (every series of the
 * panel, non-finite values skipped), widened by 4 % on each side; a range
 * of zero width is widened to +-1 around its value (or +-5 % of it).
 * Drawing is a function of the inputs only: the same calls give the same
 * bytes (with the same cairo).  Text uses the stroke font of tdv_render.h.
 */
#ifndef TDV_PLOT_H
#define TDV_PLOT_H

#include "tdv_status.h"
#include "tdv_types.h"

#define TDV_PLOT_MAX_PANELS 12 /* rows x cols */
#define TDV_PLOT_MAX_SERIES 24 /* a panel */
#define TDV_PLOT_PANEL_W 560   /* pixels of one panel, axes and labels included */
#define TDV_PLOT_PANEL_H 420

typedef struct tdv_plot tdv_plot;

/** What a series draws. */
typedef enum tdv_plot_kind {
  TDV_PLOT_LINE = 0,   /* a polyline through (x, y), in row order; a non-finite
                          point breaks it */
  TDV_PLOT_DASHED = 1, /* the same, dashed */
  TDV_PLOT_POINTS = 2, /* a filled disc at each finite (x, y) */
  TDV_PLOT_VALUES = 3, /* discs coloured by c (third array) on the panel's
                          colour scale (tdv_plot_colour_scale) */
  TDV_PLOT_BAND = 4    /* the region between y and y2 (third array), light */
} tdv_plot_kind;

/** A plot of rows x cols panels (1 <= rows x cols <= TDV_PLOT_MAX_PANELS),
 *  panel i at row i / cols, column i % cols, and a title line on top
 *  (NULL: none; copied).  NULL on failure: TDV_EINVAL, TDV_ENOMEM. */
tdv_plot *tdv_plot_alloc(int rows, int cols, const char *title, tdv_err *err);

/** Free; NULL is a no-op. */
void tdv_plot_free(tdv_plot *p);

/** Axis labels of panel (copied; NULL: none) and its own title line.
 *  TDV_EINVAL (panel out of range). */
tdv_status tdv_plot_labels(tdv_plot *p, int panel, const char *xlabel, const char *ylabel,
                           const char *title, tdv_err *err);

/** Fix the x and/or y range of panel: a NAN end is left to the data.
 *  TDV_EINVAL (panel out of range, an infinite end, lo >= hi when both
 *  are given). */
tdv_status tdv_plot_range(tdv_plot *p, int panel, double xlo, double xhi, double ylo,
                          double yhi, tdv_err *err);

/** The colour scale of the panel's TDV_PLOT_VALUES series: c = lo is the
 *  first colour of viridis, hi the last (values outside drawn in the end
 *  colours), with a bar labelled label at the right of the panel.
 *  TDV_EINVAL (panel out of range, lo >= hi, a non-finite end). */
tdv_status tdv_plot_colour_scale(tdv_plot *p, int panel, double lo, double hi, const char *label,
                                 tdv_err *err);

/** Add a series of n points to panel: x[n], y[n] and, for TDV_PLOT_BAND
 *  (upper edge) and TDV_PLOT_VALUES (colour value), z[n], else NULL.
 *  colour picks one of 8 distinguishable colours (taken modulo 8; the
 *  legend shows label unless it is NULL).  Non-finite values are allowed
 *  and skipped.  TDV_EINVAL (panel out of range, n < 0, a NULL array that
 *  the kind needs, more than TDV_PLOT_MAX_SERIES), TDV_ENOMEM.  O(n). */
tdv_status tdv_plot_add(tdv_plot *p, int panel, tdv_plot_kind kind, int colour,
                        const char *label, const double *x, const double *y, const double *z,
                        tdv_idx n, tdv_err *err);

/** Draw every panel and write the PNG to path (white background).
 *  TDV_EIO (cairo cannot write: a missing folder), TDV_ENOMEM.  O(points
 *  + pixels). */
tdv_status tdv_plot_write_png(const tdv_plot *p, const char *path, tdv_err *err);

/** series.png of a run or of `tdv meanfield`: q, N, aspect_ratio and the
 *  T1 rate against t (four panels) from the series.csv at csv, written to
 *  png with title (NULL: none).  The file's columns decide what is drawn:
 *  a run's t, q, N, aspect_ratio, t1_rate; `tdv meanfield --from-run`'s
 *  q_measured, N_measured, aspect_ratio_measured, gamma_measured as the
 *  run and q, N, aspect_ratio, gamma as the prediction (dashed); a plain
 *  mean-field series' q, N, aspect_ratio, gamma.  TDV_EIO, TDV_EPARSE (no
 *  column t, or none of the sets above; a field that is not a number),
 *  TDV_ENOMEM, and the errors of tdv_plot_write_png. */
tdv_status tdv_plot_series_png(const char *csv, const char *png, const char *title,
                               tdv_err *err);

#endif /* TDV_PLOT_H */
