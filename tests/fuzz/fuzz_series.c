/*
 * fuzz_series.c -- libFuzzer target for a run's series.csv as `tdv
 * meanfield --from-run` reads it (app/run_series.c): each input is written
 * to RUNDIR/series.csv of a scratch folder and read.
 *
 * Beyond "no crash, no sanitizer report" it checks the reader's contract:
 * the status is TDV_OK, TDV_EPARSE or TDV_EIO (TDV_ENOMEM tolerated) with
 * a message; an accepted series has at least 2 rows, t strictly
 * increasing, every value read finite, and the lines it names lie in the
 * input.  A broken property aborts, which libFuzzer reports as a crash
 * with the input saved.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "run_series.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char dir[64], path[96];
  run_series r;
  tdv_err err = {0};
  tdv_status st;
  int lines = 1;
  FILE *f;
  snprintf(dir, sizeof dir, "/tmp/tdv_fuzz_series_%ld", (long)getpid());
  snprintf(path, sizeof path, "%s/series.csv", dir);
  mkdir(dir, 0777);
  f = fopen(path, "wb");
  if (!f || fwrite(data, 1, size, f) != size || fclose(f) != 0) abort();
  for (size_t i = 0; i < size; i++) lines += data[i] == '\n';
  memset(&r, 0, sizeof r);
  st = tdv_run_series_read(dir, &r, &err);
  if (st != TDV_OK) {
    if ((st != TDV_EPARSE && st != TDV_EIO && st != TDV_ENOMEM) || err.msg[0] == '\0') abort();
  } else {
    if (r.n < 2 || r.header_line < 1 || r.last_line > lines || r.first_line > r.last_line)
      abort();
    for (int j = 0; j < RUN_COLS; j++)
      for (tdv_idx k = 0; r.col[j] >= 0 && k < r.n; k++)
        if (!isfinite(r.v[j][k]) || (j == RUN_T && k > 0 && !(r.v[j][k] > r.v[j][k - 1])))
          abort();
  }
  tdv_run_series_free(&r);
  return 0;
}
