/*
 * tdv_table.h -- a CSV file read whole, by column name: the series.csv of
 * a run, a sweep's summary.csv, the series.csv of `tdv meanfield`.  The
 * first line not starting with '#' holds the names; every later line is a
 * row of as many fields (RFC 4180 quoting: a field in double quotes may
 * hold commas, "" is a quote).  Lines starting with '#' are skipped.
 * Fields are kept as text; numbers are read on request, so a column of
 * names does not stop a file from being read.
 */
#ifndef TDV_TABLE_H
#define TDV_TABLE_H

#include "tdv_status.h"
#include "tdv_types.h"

typedef struct tdv_table tdv_table;

/** Read the CSV file at path.  NULL on failure: TDV_EIO (unreadable,
 *  naming the path and strerror), TDV_EPARSE (no header, a row with
 *  another number of fields than the header, an unclosed quote:
 *  "path:line"), TDV_ENOMEM.  A file with a header and no rows is a table
 *  of 0 rows.  O(bytes). */
tdv_table *tdv_table_load(const char *path, tdv_err *err);

/** Free; NULL is a no-op. */
void tdv_table_free(tdv_table *t);

/** Rows (the header not counted) and columns. */
tdv_idx tdv_table_rows(const tdv_table *t);
int tdv_table_cols(const tdv_table *t);

/** The index of the column named name, or -1. */
int tdv_table_col(const tdv_table *t, const char *name);

/** The text of field (row, col), unquoted; row and col in range (not
 *  checked beyond an assert). */
const char *tdv_table_text(const tdv_table *t, tdv_idx row, int col);

/** Field (row, col) as a finite number into *v.  TDV_EPARSE naming
 *  "path:line: column 'name'" when it is empty, not a number or not
 *  finite; TDV_EINVAL for row or col out of range. */
tdv_status tdv_table_num(const tdv_table *t, tdv_idx row, int col, double *v, tdv_err *err);

/** The whole column named name as numbers into v[rows] (tdv_table_num for
 *  each row).  TDV_EPARSE also when there is no such column. */
tdv_status tdv_table_column(const tdv_table *t, const char *name, double *v /* [rows] */,
                            tdv_err *err);

#endif /* TDV_TABLE_H */
