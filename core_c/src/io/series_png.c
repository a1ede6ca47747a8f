/*
 * series_png.c -- series.png (tdv_plot.h): the four order parameters of a
 * run, or of the mean-field model, against time, read back from the
 * series.csv the command has just written, so the picture shows exactly
 * the numbers of the file.
 */
#include <stdlib.h>

#include "internal.h"
#include "tdv/tdv_plot.h"
#include "tdv/tdv_table.h"

enum { PANELS = 4 };

/* The columns of each panel: measured (run or --from-run) and predicted
   (mean field); NULL where a file has none. */
typedef struct series_kind {
  const char *measured[PANELS], *predicted[PANELS];
} series_kind;

static const series_kind kKinds[] = {
    {{"q_measured", "N_measured", "aspect_ratio_measured", "gamma_measured"},
     {"q", "N", "aspect_ratio", "gamma"}},
    {{"q", "N", "aspect_ratio", "t1_rate"}, {NULL, NULL, NULL, NULL}},
    {{NULL, NULL, NULL, NULL}, {"q", "N", "aspect_ratio", "gamma"}},
};

static int has_all(const tdv_table *t, const char *const *cols) {
  for (int k = 0; k < PANELS; k++)
    if (cols[k] && tdv_table_col(t, cols[k]) < 0) return 0;
  return 1;
}

tdv_status tdv_plot_series_png(const char *csv, const char *png, const char *title,
                               tdv_err *err) {
  static const char *const ylab[PANELS] = {"q", "N", "aspect ratio", "T1 rate per cell per tau"};
  tdv_table *t = tdv_table_load(csv, err);
  const series_kind *kind = NULL;
  tdv_plot *pl = NULL;
  double *x = NULL, *y = NULL;
  tdv_idx n;
  tdv_status st = t ? TDV_OK : err ? err->code : TDV_EIO;
  if (st == TDV_OK) {
    for (size_t i = 0; i < sizeof kKinds / sizeof kKinds[0] && !kind; i++)
      if (has_all(t, kKinds[i].measured) && has_all(t, kKinds[i].predicted)) kind = &kKinds[i];
    if (!kind || tdv_table_col(t, "t") < 0)
      st = TDV_FAIL(err, TDV_EPARSE, "plot %s: not a series.csv of tdv run or tdv meanfield", csv);
  }
  if (st == TDV_OK) {
    n = tdv_table_rows(t);
    x = tdvi_calloc((size_t)n + 1, sizeof *x, "series plot", err);
    y = tdvi_calloc((size_t)n + 1, sizeof *y, "series plot", err);
    pl = tdv_plot_alloc(2, 2, title, err);
    st = x && y && pl ? tdv_table_column(t, "t", x, err) : TDV_ENOMEM;
  }
  for (int k = 0; st == TDV_OK && k < PANELS; k++) {
    st = tdv_plot_labels(pl, k, "t / tau", ylab[k], ylab[k], err);
    if (st == TDV_OK && kind->measured[k]) {
      st = tdv_table_column(t, kind->measured[k], y, err);
      if (st == TDV_OK)
        st = tdv_plot_add(pl, k, TDV_PLOT_LINE, 0, kind->predicted[k] ? "run" : NULL, x, y, NULL,
                          n, err);
    }
    if (st == TDV_OK && kind->predicted[k]) {
      st = tdv_table_column(t, kind->predicted[k], y, err);
      if (st == TDV_OK)
        st = tdv_plot_add(pl, k, kind->measured[k] ? TDV_PLOT_DASHED : TDV_PLOT_LINE, 1,
                          kind->measured[k] ? "mean field" : NULL, x, y, NULL, n, err);
    }
  }
  if (st == TDV_OK) st = tdv_plot_write_png(pl, png, err);
  tdv_plot_free(pl);
  tdv_table_free(t);
  free(x);
  free(y);
  return st;
}
