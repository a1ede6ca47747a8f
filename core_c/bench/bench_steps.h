/*
 * bench_steps.h -- the time-step benchmark of `tdv bench`.
 */
#ifndef TDV_BENCH_STEPS_H
#define TDV_BENCH_STEPS_H

/** Write outdir/steps.csv (columns mode, cells, steps, cell_steps_per_s,
 *  ms_per_step, the ms of each stage, t1_total, final q, N, elongation) for
 *  lattices of about 10^3, 1.6 10^3, 10^4 and 10^5 cells (quick: the first
 *  three, fewer steps), plus the default scene with exact and naive
 *  predicates, and outdir/divergence.csv (first step whose T1 sequence
 *  differs between them, final q, N, elongation of each).  Returns 0, or 1
 *  after printing what failed. */
int tdv_bench_steps(const char *outdir, int quick);

/** Write outdir/elastic.csv: whole steps of the elastic model
 *  ([cells] model = elastic, the default scene otherwise) at about 10^3
 *  and 10^4 cells (quick: 10^3 only, 10 steps), cell-steps per second and
 *  the ms of each stage (cells_ms: the cell-shape solve), the mean Newton
 *  iterations of a solve, t1_total and the final iso_strain.  Returns 0,
 *  or 1 after printing what failed. */
int tdv_bench_elastic(const char *outdir, int quick);
#endif /* TDV_BENCH_STEPS_H */
