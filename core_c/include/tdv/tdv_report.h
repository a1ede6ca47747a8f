/*
 * tdv_report.h -- `tdv report`: the figure a finished sweep declares in its
 * [report] section (tdv_sweep.h), computed from the sweep's own files:
 * DIR/sweep.ini (the sweep file as run), DIR/summary.csv (each run's exit
 * status) and each finished run's DIR/runs/<run>/series.csv.  PAPER:
 * fig:3, fig:4, fig:tension-source, fig:6, eq:total-CE, eq:N_dot,
 * eq:U_dot, eq:n_dot_biased.
 *
 * Every kind writes, in the output folder, CSV tables (plain, first line
 * the names, %.17g), PNG plots (tdv_plot.h) and report.md: the headline
 * numbers beside the paper's, the windows used, and the runs left out
 * (not finished, or a series.csv that cannot be read or lacks a row in a
 * window), counted and named.  The kinds, their files and every formula:
 * docs/paper_checks.md.
 */
#ifndef TDV_REPORT_H
#define TDV_REPORT_H

#include "tdv_status.h"

/** What a report used. */
typedef struct tdv_report_counts {
  int runs;     /* runs of the sweep */
  int used;     /* runs whose series entered the figure */
  int left_out; /* runs - used */
  int kind;     /* TDV_REPORT_* of tdv_sweep.h */
} tdv_report_counts;

/** Write the report of the sweep in sweep_dir into out_dir (which must
 *  exist).  TDV_EIO (a file that cannot be read or written, named),
 *  TDV_EPARSE (sweep.ini without [report], a bad sweep.ini or summary.csv,
 *  file:line), TDV_EDEGEN (fewer finished runs than the figure needs:
 *  two points for a correlation or a curve, one run a point for traces),
 *  and the mean-field model's errors (tdv_meanfield.h).  counts may be
 *  NULL.  Files written before a failure stay. */
tdv_status tdv_report_write(const char *sweep_dir, const char *out_dir, tdv_report_counts *counts,
                            tdv_err *err);

#endif /* TDV_REPORT_H */
