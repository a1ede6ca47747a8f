/*
 * tdv_sweep.h -- a sweep file: a run scene plus a [sweep] section that
 * spans a grid of points (and seeds), and an optional [slurm] section for
 * the Slurm engine of `tdv sweep`; the runs it makes; and the row of
 * summary.csv a finished run gives.  PAPER: fig:3 (rho x s with
 * replicates), fig:4, eq:total-CE.
 *
 * [sweep] keys (each on its own line, as in any scene file):
 *   SECTION.KEY = v1, v2, ...      one axis: a key of the run scene and its
 *   SECTION.KEY = start:stop:count values, listed, or count values evenly
 *                                  spaced from start to stop (both included)
 *   replicates = K                 K runs a point (default 1), with seeds
 *                                  [run] seed + r, r = 0 .. K-1
 *   zip = SECTION.KEY, ...         these axes (two or more, of one length)
 *                                  move together instead of being crossed
 *   late = f                       the late window of summary.csv: rows at
 *                                  t >= (1 - f) t_end (default 0.1, the
 *                                  reference's last 10 % of the run)
 * Points are the grid in file order, the first axis (or zip group, placed
 * at its first axis) slowest; point i is named "p<i>" zero-padded to the
 * width of the last index, and its run r "p<i>_r<r>".  A value the key
 * refuses, an unknown key, an empty axis, zip axes of different lengths
 * or replicates < 1 make the file bad (TDV_EPARSE, "sweep <path>:<line>:
 * [sweep] <key>: ..."); a point whose values pass their keys but not the
 * scene's combination checks (tdv_scene_validate) is an invalid point,
 * reported as such and not run.
 *
 * [slurm] keys: time (sbatch --time, default 01:00:00), mem (--mem, 1G),
 * cpus_per_task (--cpus-per-task, 1), options (more sbatch options,
 * blank-separated, default none).
 *
 * [report] keys (the figure `tdv report` makes of the finished sweep):
 *   kind = total_strain | traces | source | isogonal   (required)
 *   window_start, window_end   the measurement window in tau (default
 *                              2.25, 2.45: the reference's rows at steps
 *                              450-490 of a 500-step run)
 *   fit_start, fit_end         the strain-rate fit in tau (default 0.5, 1.5:
 *                              fig:tension-source C)
 *   x = SECTION.KEY            the axis on the figure's x (source: default
 *                              source.strength; isogonal: required)
 * A window that ends before it starts, or an x that is not an axis, is
 * TDV_EPARSE with file:line and key.
 */
#ifndef TDV_SWEEP_H
#define TDV_SWEEP_H

#include <stdio.h>

#include "tdv_scene.h"

#define TDV_SWEEP_MAX_AXES 16
#define TDV_SWEEP_KEY_MAX 200 /* bytes of an axis key "SECTION.KEY" with its NUL */

typedef struct tdv_sweep tdv_sweep;

/** The [slurm] section. */
typedef struct tdv_sweep_slurm {
  char time[64];
  char mem[64];
  int cpus_per_task;
  char options[512];
} tdv_sweep_slurm;

/** The figure kinds of [report] kind. */
enum { TDV_REPORT_TOTAL_STRAIN = 0, TDV_REPORT_TRACES, TDV_REPORT_SOURCE, TDV_REPORT_ISOGONAL };

/** The [report] section (present = 0: none). */
typedef struct tdv_sweep_report {
  int present;
  int kind;                       /* TDV_REPORT_* */
  double window_start, window_end; /* tau */
  double fit_start, fit_end;       /* tau */
  char x[TDV_SWEEP_KEY_MAX];       /* "" or an axis key */
} tdv_sweep_report;

/** One run of a sweep. */
typedef struct tdv_sweep_run {
  int index;             /* 0 .. runs - 1, point-major */
  int point, replicate;
  char point_name[32];   /* "p03" */
  char name[48];         /* "p03_r1": its folder under DIR/runs */
  int seed;              /* [run] seed of the point + replicate */
  tdv_scene scene;       /* its scene, resolved (valid only when ok) */
  int ok;                /* 1: the scene passed tdv_scene_validate */
  char why[256];         /* else the reason */
  const char *values[TDV_SWEEP_MAX_AXES]; /* the text of each axis value */
} tdv_sweep_run;

/** 1 when the file at path has a [sweep] section header (a sweep file),
 *  else 0 (also when it cannot be read). */
int tdv_sweep_is_sweep_file(const char *path);

/** Load and check the sweep file at path.  NULL on failure: TDV_EIO
 *  (unreadable), TDV_EPARSE (file:line and key, see above; also every
 *  error of the scene part, as tdv_scene_load reports them), TDV_ENOMEM.
 *  path must outlive the sweep. */
tdv_sweep *tdv_sweep_load(const char *path, tdv_err *err);

/** The same from the NUL-terminated text of a sweep file; name labels the
 *  messages and must outlive the sweep.  No TDV_EIO.  Used by the fuzz
 *  harness. */
tdv_sweep *tdv_sweep_parse(const char *text, const char *name, tdv_err *err);

/** Free; NULL is a no-op. */
void tdv_sweep_free(tdv_sweep *sw);

/** Counts: points of the grid, replicates a point, runs = their product;
 *  axes and the key "SECTION.KEY" of axis a (in file order). */
int tdv_sweep_points(const tdv_sweep *sw);
int tdv_sweep_replicates(const tdv_sweep *sw);
int tdv_sweep_runs(const tdv_sweep *sw);
int tdv_sweep_axes(const tdv_sweep *sw);
const char *tdv_sweep_axis_key(const tdv_sweep *sw, int a);

/** The late-window fraction, the [slurm] and [report] sections (defaults
 *  when absent), the file's path; the index of the axis named key, or -1. */
double tdv_sweep_late(const tdv_sweep *sw);
const tdv_sweep_slurm *tdv_sweep_slurm_opts(const tdv_sweep *sw);
const tdv_sweep_report *tdv_sweep_report_opts(const tdv_sweep *sw);
int tdv_sweep_axis_of(const tdv_sweep *sw, const char *key);
const char *tdv_sweep_path(const tdv_sweep *sw);

/** Run i (0 <= i < runs) into *run: its names, seed, axis values and
 *  scene (the base scene with the point's values and seed, resolved and
 *  validated; run->ok = 0 and run->why say why not).  TDV_EINVAL for i out
 *  of range, TDV_EPARSE never (the values were checked at load). */
tdv_status tdv_sweep_run_at(const tdv_sweep *sw, int i, tdv_sweep_run *run, tdv_err *err);

/* ---- summary.csv (sweep_summary.c) ---- */

/** What summary.csv reports of a finished run, from its series.csv:
 *  cells, q and N of the first row, aspect_ratio and elongation of the
 *  last row, their maximum over rows and their mean over the late window,
 *  t1_total of the last row, and eq:total-CE's final aspect ratio from
 *  N(0) with the fitted and the exact kite factor h (the mean-field
 *  defaults otherwise, tdv_meanfield_total_aspect). */
typedef struct tdv_sweep_stats {
  double cells, q_init, N_init;
  double aspect_ratio_final, aspect_ratio_peak, aspect_ratio_late;
  double elongation_final, elongation_peak, elongation_late;
  double t1_total, a_pred_fit, a_pred_exact;
} tdv_sweep_stats;

/** Read the series.csv at path (by column names, so more columns may
 *  follow) into *st, with the late window f in (0, 1].  TDV_EIO
 *  (unreadable), TDV_EPARSE (no step, t, cells, q, N, aspect_ratio,
 *  elongation or t1_total column, a field that is not a number, no row),
 *  and the errors of tdv_meanfield_total_aspect. */
tdv_status tdv_sweep_series_stats(const char *path, double late, tdv_sweep_stats *st,
                                  tdv_err *err);

/** The header line of summary.csv for sw (with '\n'). */
tdv_status tdv_sweep_summary_header(FILE *out, const tdv_sweep *sw, tdv_err *err);

/** One row of summary.csv: run, its exit status (-1: none yet) and
 *  message (quoted as CSV), and st (NULL: the columns left empty, for a
 *  run that did not finish).  TDV_EIO. */
tdv_status tdv_sweep_summary_row(FILE *out, const tdv_sweep *sw, const tdv_sweep_run *run,
                                 int status, const char *message, const tdv_sweep_stats *st,
                                 tdv_err *err);

#endif /* TDV_SWEEP_H */
