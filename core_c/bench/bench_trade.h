/*
 * bench_trade.h -- the speed/accuracy trade of `tdv bench --trade`: a scene
 * run over the knobs that decide both the cost and the accuracy of a run
 * (time step, flattening tolerance, predicates and constructions, the
 * relaxation), each setting's CPU time and its errors against a reference
 * run at the finest setting; the convergence order in dt and the spread
 * between seeds; trade.csv, trade_order.csv, trade.png and trade.md.
 */
#ifndef TDV_BENCH_TRADE_H
#define TDV_BENCH_TRADE_H

/** Run the trade on the scene at scene_path (NULL: cases/default.ini) and
 *  write into outdir (which must exist):
 *  - trade.csv, one row per (knob, value): knob, value, cpu_s, err_q,
 *    err_N, err_aspect_ratio, err_elongation, err_t1_total,
 *    first_divergent_step, then the setting's keys run.dt, flatten.gtol,
 *    geometry.predicates, geometry.constructions, flatten.relax;
 *  - trade_order.csv, one row per quantity: the order p and coefficient C
 *    of err(dt) = C (dt^p - dt_ref^p) fitted on the dt sweep, the error at
 *    the scene's dt and the relative spread between seeds at that dt, and
 *    the order of the same fit to the errors of the mean over seeds;
 *  - trade_seeds.csv, one row per quantity and dt of the sweep: the dt
 *    error of the mean over the seeds against their mean at the sweep's
 *    least dt, its standard error and their ratio, and a single
 *    trajectory's typical error (trade_seed_error in
 *    bench_trade_internal.h), at the scene's other keys;
 *  - trade.png: log10 err_aspect_ratio against log10 cpu_s, one marker per
 *    distinct setting, the Pareto front drawn;
 *  - trade.md: the tables, the cheapest settings within 1 % and 0.1 % in
 *    aspect_ratio, what the scene's own setting costs and buys.
 *  An error is the largest over the fixed times t_k = k 0.1 tau of
 *  |x(t_k) - x_ref(t_k)| / |x_ref(t_k)| (times where x_ref = 0 skipped).
 *  quick: the scene's first 0.5 tau and three seeds instead of five.
 *  Returns 0, 1 after printing what failed, or 2 (bad scene: printed). */
int tdv_bench_trade(const char *outdir, const char *scene_path, int quick);

/** Fit err_i = C (h_i^p - h_ref^p) to the n points with h_i > h_ref and
 *  err_i > 0, in the least-squares sense of log err, over p in [0.05, 4]
 *  (a scan in steps of 0.001: deterministic, and the objective has one
 *  minimum there for errors of one order).  *p, *c get the fit and *rms
 *  the RMS of the log residuals.  Returns the points used; with fewer than
 *  2, *p = *c = *rms = NAN. */
int tdv_bench_trade_fit(int n, const double *h, const double *err, double h_ref, double *p,
                        double *c, double *rms);

/** Indices of the Pareto front of n points (cost[i], err[i]) with err > 0:
 *  the points no other point beats in both (lower or equal cost and lower
 *  error, or lower cost and equal error), in ascending cost (ties: lower
 *  error, then lower index), into front[n]; returns their count. */
int tdv_bench_trade_pareto(int n, const double *cost, const double *err, int *front);

/** Draw trade.png at path (tdv_plot.h): log10 err against log10 cost, one
 *  marker per point coloured by group[i] (names[ngroups] in the legend;
 *  group TRADE_GROUP_SCENE drawn last, on top), the Pareto front as a line;
 *  points with err or cost <= 0 are left out (their count in the title).
 *  Returns 0, or 1 after printing what failed. */
int tdv_bench_trade_plot(const char *path, int n, const double *cost, const double *err,
                         const int *group, const char *const *names, int ngroups);

#endif /* TDV_BENCH_TRADE_H */
