/*
 * bench_solvers.h -- the flattening's linear solver against the libraries'
 * in `tdv bench`: solvers.csv.
 */
#ifndef TDV_BENCH_SOLVERS_H
#define TDV_BENCH_SOLVERS_H

/** Run the default scene at about 10^3, 10^4 and 10^5 cells (quick: the
 *  first two, fewer steps) and solve every system the flattening solves,
 *  after a few steps of warm-up, with each method: the multigrid-
 *  preconditioned CG the run uses (spd.cpp), Eigen's ConjugateGradient +
 *  IncompleteCholesky from the same initial guess, Eigen's SimplicialLDLT
 *  and CHOLMOD's supernodal LLT, the last two with their symbolic analysis
 *  kept until the pattern changes (tdvcg_spd_lib).  The run goes on with
 *  the multigrid's solution, so every method sees the same systems.
 *  Writes outdir/solvers.csv: points, method, solves, analyses, failures,
 *  ms_per_solve (CPU), ms_per_solve_kept_analysis (the solves that
 *  reused the symbolic analysis; the multigrid: all, its hierarchy builds
 *  included), iterations_per_solve, max_rel_residual (|b - K x| /
 *  |b| of the solutions, recomputed here), time_vs_multigrid.  Returns 0,
 *  or 1 after printing what failed. */
int tdv_bench_solvers(const char *outdir, int quick);

#endif /* TDV_BENCH_SOLVERS_H */
