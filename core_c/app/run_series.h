/*
 * run_series.h -- a run's series.csv read for `tdv meanfield --from-run`:
 * the columns t, q, N (required) and aspect_ratio, t1_rate, theta,
 * t1_cycles, q_reset (optional), found by header name.
 */
#ifndef TDV_RUN_SERIES_H
#define TDV_RUN_SERIES_H

#include "tdv/tdv_status.h"
#include "tdv/tdv_types.h"

/* The measured columns; the first three are required. */
enum { RUN_T = 0, RUN_Q, RUN_N, RUN_ASPECT, RUN_RATE, RUN_THETA, RUN_CYCLES, RUN_QRESET, RUN_COLS };

/** Header names of the columns, in the order above. */
extern const char *const tdv_run_series_names[RUN_COLS];

#define RUN_SERIES_PATH_CAP 1200

typedef struct run_series {
  char path[RUN_SERIES_PATH_CAP];
  int col[RUN_COLS];   /* column index in the run's file, -1 absent */
  double *v[RUN_COLS]; /* [n] values per measured column */
  tdv_idx n, cap;
  int ncols;           /* fields of the header */
  int header_line, first_line, last_line; /* lines of the header and data rows (messages) */
  int q0_from_run;     /* q0 taken from the last row's q_reset */
} run_series;

/** Read rundir/series.csv into *r (zeroed by the caller): '#' lines and
 *  blank lines skipped, the first other line the header (t, q, N
 *  required), every data row with as many fields as the header, the
 *  columns found finite decimal numbers, t strictly increasing, at least
 *  2 rows.  Refused, TDV_EPARSE naming path:line: a line with a NUL byte,
 *  longer than 65536 bytes, or a last line without its line end (a cut
 *  file); CR LF line ends are accepted; a folder.  TDV_EIO when the file
 *  cannot be opened or read (with the system's error), TDV_ENOMEM.  *r
 *  holds what was read so far on failure: free it with
 *  tdv_run_series_free either way. */
tdv_status tdv_run_series_read(const char *rundir, run_series *r, tdv_err *err);

/** Free the columns of r (not r itself). */
void tdv_run_series_free(run_series *r);

#endif /* TDV_RUN_SERIES_H */
