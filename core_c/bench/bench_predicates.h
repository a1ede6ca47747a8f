/*
 * bench_predicates.h -- the predicate and construction part of `tdv bench`:
 * what exact decisions and exactly rounded circumcentres cost against plain
 * doubles, and how often plain doubles are wrong (DESIGN §2, §7).
 *
 * Writes, into an existing folder:
 *   predicates.csv     predicate,mode,inputs,calls,ns_per_call,wrong
 *       predicate orient2d | incircle; mode naive | exact (the geometry
 *       table of that mode); inputs random | near_degenerate | cocircular
 *       (for orient2d: exactly collinear); wrong = sign disagreements with
 *       the GMP rational oracle (oracle_gmp.h) on the same inputs.
 *   constructions.csv  triangles,mode,count,max_ulps,mean_ulps,ns_per_call
 *       triangles well_shaped | skinny; mode double | exact; the distance
 *       in ulps (max over x and y) to the correctly rounded true centre.
 *   degeneracy.csv     k,perturbation,mode,calls,ns_per_call,wrong
 *       incircle on exactly co-circular quadruples with d moved radially by
 *       the relative amount perturbation = 2^-k, k = 0..52.
 *   filter.csv         the columns of predicates.csv; mode filter (the exact
 *       table: the bridge's semi-static filter, then CGAL) | cgal (CGAL's
 *       Epick predicates alone); wrong is 0 for both.
 *   predicates.meta    revision, sizes, protocol, column meanings.
 * Every CSV: first line the column names, numbers %.17g, C locale.
 */
#ifndef TDV_BENCH_PREDICATES_H
#define TDV_BENCH_PREDICATES_H

/** Run the benchmarks and write the five files into outdir.
 *  [in] outdir  an existing, writable folder.
 *  [in] quick   nonzero: 102400 calls per predicates.csv row (at least
 *               10^5), 8192 per degeneracy point, best of 5 repeats, and
 *               8192 triangles per construction row, best of 3 (seconds);
 *               zero: 10002432 calls per row (at least 10^7), 102400 per
 *               point, best of 3, 204800 triangles (minutes).
 *  Protocol: inputs are generated beforehand (gsl_rng mt19937, fixed seeds,
 *  so every run sees the same inputs) in blocks of 4096; each block is
 *  timed with clock_gettime(CLOCK_MONOTONIC) around the calls alone, best
 *  of the repeats, and the block times are summed; the oracle runs outside
 *  the timed loops.
 *  Returns 0 (TDV_EXIT_OK), or 1 (TDV_EXIT_FAILED) after printing
 *  "tdv bench: predicates: ..." to stderr (a file that cannot be written,
 *  out of memory, a construction that fails on a non-degenerate triangle).
 *  Files already written stay. */
int tdv_bench_predicates(const char *outdir, int quick);

#endif /* TDV_BENCH_PREDICATES_H */
