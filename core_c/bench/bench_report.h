/*
 * bench_report.h -- RESULTS.md and the degeneracy plot of a full `tdv bench`.
 */
#ifndef TDV_BENCH_REPORT_H
#define TDV_BENCH_REPORT_H

/** Write dir/RESULTS.md (every CSV of the run as a table) and
 *  dir/degeneracy.png.  Returns 0, or 1 after printing what failed. */
int tdv_bench_report(const char *dir);

#endif /* TDV_BENCH_REPORT_H */
