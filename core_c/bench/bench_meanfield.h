/*
 * bench_meanfield.h -- the mean-field benchmark of `tdv bench`.
 */
#ifndef TDV_BENCH_MEANFIELD_H
#define TDV_BENCH_MEANFIELD_H

/** Write outdir/meanfield.csv (columns case, size, repeats, seconds_median,
 *  seconds_min, unit) with the CPU time of: one evaluation of the
 *  max-ent closure; a full ODE solution of cases/meanfield/default.ini
 *  (5 tau, 501 rows) with the paper's fits and with both exact variants;
 *  the ensemble of 10^6 triangles (quick: 10^5) over 10 tau~ with a row
 *  every 0.05 tau.  Returns 0, or 1 after printing what failed. */
int tdv_bench_meanfield(const char *outdir, int quick);

#endif /* TDV_BENCH_MEANFIELD_H */
