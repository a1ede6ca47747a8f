/*
 * bench_report.c -- bench/RESULTS.md from the CSV files of a full `tdv
 * bench` run: each CSV as a Markdown table, and a PNG plot of the in-circle
 * cost against the degeneracy of its inputs (cairo).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cairo.h>

#include "bench_report.h"
#include "tdv/tdv_version.h"

#define MAX_COLS 24
#define MAX_ROWS 4096
#define CELL_CHARS 48

typedef struct csv_table {
  int ncols, nrows;
  char head[MAX_COLS][CELL_CHARS];
  char (*cell)[MAX_COLS][CELL_CHARS]; /* [nrows] */
} csv_table;

static void split_line(char *line, char out[MAX_COLS][CELL_CHARS], int *n) {
  char *tok = line, *end;
  *n = 0;
  line[strcspn(line, "\r\n")] = '\0';
  while (tok && *n < MAX_COLS) {
    end = strchr(tok, ',');
    if (end) *end = '\0';
    snprintf(out[(*n)++], CELL_CHARS, "%s", tok);
    tok = end ? end + 1 : NULL;
  }
}

/* Read a small CSV (first line the names); 0 when the file is absent. */
static int csv_read(const char *path, csv_table *t) {
  char line[2048];
  FILE *f = fopen(path, "r");
  memset(t, 0, sizeof *t);
  if (!f) return 0;
  t->cell = calloc(MAX_ROWS, sizeof *t->cell);
  if (!t->cell || !fgets(line, sizeof line, f)) {
    fclose(f);
    return 0;
  }
  split_line(line, t->head, &t->ncols);
  while (t->nrows < MAX_ROWS && fgets(line, sizeof line, f)) {
    int n;
    split_line(line, t->cell[t->nrows], &n);
    if (n == t->ncols) t->nrows++;
  }
  fclose(f);
  return 1;
}

static int csv_col(const csv_table *t, const char *name) {
  int c;
  for (c = 0; c < t->ncols; c++)
    if (!strcmp(t->head[c], name)) return c;
  return -1;
}

/* Numbers shortened to 4 significant digits for reading; text kept. */
static void md_cell(FILE *out, const char *s) {
  char *end;
  double v = strtod(s, &end);
  if (*s && *end == '\0' && strchr(s, '.'))
    fprintf(out, " %.4g |", v);
  else
    fprintf(out, " %s |", s);
}

void tdv_bench_md_table(FILE *out, const char *dir, const char *name, const char *caption) {
  char path[1200];
  csv_table t;
  int r, c;
  snprintf(path, sizeof path, "%s/%s", dir, name);
  if (!csv_read(path, &t)) return;
  fprintf(out, "\n### %s (`%s`)\n\n|", caption, name);
  for (c = 0; c < t.ncols; c++) fprintf(out, " %s |", t.head[c]);
  fprintf(out, "\n|");
  for (c = 0; c < t.ncols; c++) fprintf(out, "---|");
  fprintf(out, "\n");
  for (r = 0; r < t.nrows; r++) {
    fprintf(out, "|");
    for (c = 0; c < t.ncols; c++) md_cell(out, t.cell[r][c]);
    fprintf(out, "\n");
  }
  free(t.cell);
}

/* degeneracy.csv: one line per (mode, perturbation exponent k); plot
   ns_per_call against k, one curve per mode (log y). */
static int plot_degeneracy(const char *dir, const char *png) {
  static const double colours[][3] = {{0.85, 0.37, 0.01}, {0.12, 0.47, 0.71}, {0.2, 0.6, 0.2}};
  char path[1200], modes[3][CELL_CHARS];
  csv_table t;
  int r, m, nmodes = 0, ck, cm, cy;
  double kmin = 1e300, kmax = -1e300, ymin = 1e300, ymax = -1e300;
  const int W = 900, H = 560, L = 80, R = 160, T = 50, B = 60;
  cairo_surface_t *surf;
  cairo_t *cr;
  snprintf(path, sizeof path, "%s/degeneracy.csv", dir);
  if (!csv_read(path, &t)) return 0;
  ck = csv_col(&t, "k");
  cm = csv_col(&t, "mode");
  cy = csv_col(&t, "ns_per_call");
  if (ck < 0 || cm < 0 || cy < 0 || t.nrows == 0) {
    free(t.cell);
    return 0;
  }
  for (r = 0; r < t.nrows; r++) {
    double k = atof(t.cell[r][ck]), y = atof(t.cell[r][cy]);
    int found = 0;
    for (m = 0; m < nmodes; m++) found |= !strcmp(modes[m], t.cell[r][cm]);
    if (!found && nmodes < 3) snprintf(modes[nmodes++], CELL_CHARS, "%s", t.cell[r][cm]);
    kmin = fmin(kmin, k);
    kmax = fmax(kmax, k);
    if (y > 0) {
      ymin = fmin(ymin, y);
      ymax = fmax(ymax, y);
    }
  }
  if (!(kmax > kmin) || !(ymax > 0)) {
    free(t.cell);
    return 0;
  }
  ymin = pow(10, floor(log10(ymin)));
  ymax = pow(10, ceil(log10(ymax)));
  surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
  cr = cairo_create(surf);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, L, T, W - L - R, H - T - B);
  cairo_stroke(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 14);
  cairo_move_to(cr, L, T - 18);
  cairo_show_text(cr, "in-circle cost as the four points approach a common circle");
  cairo_move_to(cr, L + (W - L - R) / 2 - 120, H - 15);
  cairo_show_text(cr, "k: fourth point off the circle by 2^-k (relative)");
  for (r = (int)log10(ymin); r <= (int)log10(ymax); r++) {
    double yy = T + (H - T - B) * (1 - (r - log10(ymin)) / (log10(ymax) - log10(ymin)));
    char lab[32];
    snprintf(lab, sizeof lab, "%g ns", pow(10, r));
    cairo_move_to(cr, 8, yy + 5);
    cairo_show_text(cr, lab);
  }
  for (r = (int)ceil(kmin / 10) * 10; r <= kmax; r += 10) {
    double px = L + (W - L - R) * (r - kmin) / (kmax - kmin);
    char lab[16];
    snprintf(lab, sizeof lab, "%d", r);
    cairo_move_to(cr, px - 6, H - B + 20);
    cairo_show_text(cr, lab);
  }
  for (m = 0; m < nmodes; m++) {
    int first = 1;
    cairo_set_source_rgb(cr, colours[m][0], colours[m][1], colours[m][2]);
    cairo_set_line_width(cr, 2.5);
    for (r = 0; r < t.nrows; r++) {
      double k = atof(t.cell[r][ck]), y = atof(t.cell[r][cy]), px, py;
      if (strcmp(t.cell[r][cm], modes[m]) || !(y > 0)) continue;
      px = L + (W - L - R) * (k - kmin) / (kmax - kmin);
      py = T + (H - T - B) * (1 - (log10(y) - log10(ymin)) / (log10(ymax) - log10(ymin)));
      if (first)
        cairo_move_to(cr, px, py);
      else
        cairo_line_to(cr, px, py);
      first = 0;
    }
    cairo_stroke(cr);
    cairo_move_to(cr, W - R + 15, T + 25 + 22 * m);
    cairo_show_text(cr, modes[m]);
  }
  cairo_destroy(cr);
  snprintf(path, sizeof path, "%s/%s", dir, png);
  r = cairo_surface_write_to_png(surf, path) == CAIRO_STATUS_SUCCESS;
  cairo_surface_destroy(surf);
  free(t.cell);
  return r;
}

int tdv_bench_revision_committed(const char *revision) {
  static const char dirty[] = "-dirty";
  const size_t n = strlen(revision), k = sizeof dirty - 1;
  if (n == 0 || !strcmp(revision, "unknown")) return 0;
  return !(n >= k && !strcmp(revision + n - k, dirty));
}

int tdv_bench_report(const char *dir, const char *revision) {
  char path[1200];
  FILE *out;
  int plotted = plot_degeneracy(dir, "degeneracy.png");
  snprintf(path, sizeof path, "%s/RESULTS.md", dir);
  out = fopen(path, "w");
  if (!out) {
    fprintf(stderr, "tdv bench: cannot write %s\n", path);
    return 1;
  }
  fprintf(out, "# tdv bench results\n\n");
  if (!tdv_bench_revision_committed(revision))
    fprintf(out, "**NOT REPRODUCIBLE: written by a build of uncommitted sources (revision "
                 "`%s`). Do not commit these results: regenerate them from a committed "
                 "revision.**\n\n",
            revision);
  fprintf(out, "Written by `tdv bench --out %s` at revision `%s` (tdv %s). Times are CPU "
               "times of one core; `wrong` counts sign disagreements with an exact rational "
               "(GMP) oracle on the same inputs.\n",
          dir, revision, tdv_version());
  tdv_bench_md_table(out, dir, "predicates.csv", "Predicates: cost and wrong signs");
  tdv_bench_md_table(out, dir, "filter.csv",
                     "Exact predicates: the bridge's filter against CGAL's Epick alone");
  tdv_bench_md_table(out, dir, "constructions.csv", "Circumcentres: error in ulps");
  if (plotted) fprintf(out, "\n![in-circle cost against degeneracy](degeneracy.png)\n");
  tdv_bench_md_table(out, dir, "steps.csv",
                     "Whole time steps (exact geometry unless mode says naive)");
  tdv_bench_md_table(out, dir, "elastic.csv",
                     "Whole time steps of the elastic model, [cells] model = elastic "
                     "(cells_ms: the cell-shape solve)");
  tdv_bench_md_table(out, dir, "divergence.csv",
                     "Naive against exact geometry on the default scene");
  tdv_bench_md_table(out, dir, "solvers.csv",
                     "The flattening's systems: multigrid CG against library solvers");
  tdv_bench_md_table(out, dir, "meanfield.csv", "Mean-field model");
  return fclose(out) != 0;
}
