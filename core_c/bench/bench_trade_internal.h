/*
 * bench_trade_internal.h -- what the two halves of `tdv bench --trade`
 * share: the runs and rows of the trade (bench_trade.c runs them) and the
 * report made of them (bench_trade_report.c: trade.png, trade.md).
 */
#ifndef TDV_BENCH_TRADE_INTERNAL_H
#define TDV_BENCH_TRADE_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "tdv/tdv_scene.h"

/* The quantities compared at the sample times. */
enum { TRADE_Q, TRADE_N, TRADE_ASPECT, TRADE_ELONGATION, TRADE_T1, TRADE_NQ };

/* The knobs, in sweep order. */
enum { TRADE_NKNOBS = 4 };

/* Names of the quantities (series.csv columns) and of the knobs (scene
   keys; "geometry" is predicates/constructions). */
extern const char *const tdv_bench_trade_quantity[TRADE_NQ];
extern const char *const tdv_bench_trade_knob[TRADE_NKNOBS];

/* Plot groups of a run: the reference, the scene's own setting, the four
   knobs in sweep order, the grid; runs at other seeds are not plotted. */
enum {
  TRADE_GROUP_REFERENCE = 0,
  TRADE_GROUP_SCENE = 1,
  TRADE_GROUP_GRID = 6,
  TRADE_GROUP_SEEDS = 7,
  TRADE_NGROUPS_PLOTTED = 7
};

/* The least order tdv_bench_trade_fit scans (its header says why). */
#define TRADE_FIT_P_MIN 0.05

#define TRADE_MAX_RUNS 80
/* The values of the dt sweep. */
#define TRADE_NDT 4
#define TRADE_MAX_ROWS 64

/* The keys a setting sets on the scene. */
typedef struct trade_setting {
  double dt, gtol, relax;
  int predicates, constructions;
} trade_setting;

typedef struct trade_flip {
  long step;
  int32_t edge;
} trade_flip;

typedef struct trade_run {
  trade_setting s;
  int seed, group;
  double cpu_s;
  double *x;         /* [nsamples * TRADE_NQ]: sample k at t = (k + 1) 0.1 tau */
  trade_flip *flips; /* the T1 sequence: [nflips] of [cap] */
  size_t nflips, cap;
  double err[TRADE_NQ]; /* against runs[0], the reference */
  long divergent_step;  /* 0: the T1 sequence never departs */
} trade_run;

typedef struct trade_row {
  char knob[32], value[128];
  int run;
} trade_row;

/* err(dt) = c (dt^p - dt_ref^p) on the dt sweep (tdv_bench_trade_fit),
   and the same fit to the errors of the mean over seeds (trade_seed_error:
   p_mean, rms_mean, of points_mean nonzero errors). */
typedef struct trade_order {
  double p, c, rms;
  int points;
  double err_scene_dt, spread;
  double p_mean, c_mean, rms_mean;
  int points_mean;
} trade_order;

/* The dt error of the mean over seeds of one quantity at one dt, against
   the mean over the same seeds at the sweep's least dt (the scene's other
   keys): with d_i(t) = x_i(t) - x_i,ref(t) for seed i and m_ref(t) the
   reference mean, at the sample time t* of the largest |mean_i d_i| /
   |m_ref|: err_of_mean = that, standard_error = sd_i(d_i) / sqrt(n) /
   |m_ref| (paired seeds), and err_single = the largest over the times of
   mean_i |d_i| / |m_ref|, a single trajectory's typical error; err_of_mean
   <= err_single always (|mean d| <= mean |d|). */
typedef struct trade_seed_error {
  double dt, t_worst, err_of_mean, standard_error, err_single;
} trade_seed_error;

typedef struct trade_state {
  const char *scene_path;
  tdv_scene scene; /* resolved; quick: shortened */
  int quick, nsamples, nseeds;
  trade_setting base; /* the scene's own setting */
  double finite_relax;
  int base_run;                   /* its run at the scene's seed */
  int grid[2];                    /* the two knobs of the grid */
  trade_run runs[TRADE_MAX_RUNS]; /* runs[0] is the reference */
  int nruns;
  trade_row rows[TRADE_MAX_ROWS];
  int nrows;
  trade_order order[TRADE_NQ];
  trade_seed_error seed_error[TRADE_NQ][TRADE_NDT];
} trade_state;

/** trade.png and trade.md of a finished trade.  0, or 1 after printing. */
int tdv_bench_trade_report(const trade_state *st, const char *outdir);

#endif /* TDV_BENCH_TRADE_INTERNAL_H */
