/*
 * bench_report.h -- RESULTS.md and the degeneracy plot of a full `tdv bench`.
 */
#ifndef TDV_BENCH_REPORT_H
#define TDV_BENCH_REPORT_H

#include <stdio.h>

/** 1 when revision names a commit: not "unknown" and not ending in
 *  "-dirty" (git describe --dirty: uncommitted changes), else 0. */
int tdv_bench_revision_committed(const char *revision);

/** Write dir/RESULTS.md (the revision, every CSV of the run as a table)
 *  and dir/degeneracy.png.  A revision that is not a commit
 *  (tdv_bench_revision_committed) opens RESULTS.md with a warning that the
 *  results are not reproducible and must not be committed.  Returns 0, or
 *  1 after printing what failed. */
int tdv_bench_report(const char *dir, const char *revision);

/** Append dir/name (a CSV file of at most 24 columns, first line the
 *  names) to out as a Markdown table under "### caption (`name`)", numbers
 *  with a decimal point shortened to 4 significant digits; nothing when
 *  the file cannot be read. */
void tdv_bench_md_table(FILE *out, const char *dir, const char *name, const char *caption);

#endif /* TDV_BENCH_REPORT_H */
