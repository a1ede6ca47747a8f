/*
 * cmd_meanfield.c -- `tdv meanfield SCENE [--out DIR] [--set S.K=V]...
 * [--from-run RUNDIR]`: the mean-field model of a scene (the ODEs, or the
 * stochastic ensemble when [ensemble] is present).  Writes DIR/scene.ini
 * (resolved), DIR/series.csv (plain CSV: first line the column names,
 * %.17g, C locale), DIR/series.meta (units and meaning of every column,
 * reference steady states) and, with [isogonal], DIR/isogonal.csv.
 *
 * --from-run RUNDIR reads RUNDIR/series.csv of `tdv run` (columns found by
 * name: t, q, N required; aspect_ratio, t1_rate, theta, t1_cycles, q_reset
 * optional), starts the model from the first row's q, N (and theta), takes
 * q0 from the last row's q_reset unless the scene gives q0 (docs/meanfield.md
 * §7), evaluates it at the run's own times and writes the measured columns
 * beside the prediction (q_measured, ...), row for row: the
 * theory-versus-simulation comparison in one file.  It then prints on
 * stdout the q0 used and the measured against the predicted aspect ratio at
 * the run's peak and at its end.
 * Bad input (scene or run series) exits 2 naming file:line.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "run_series.h"
#include "tdv/tdv_file.h"
#include "tdv/tdv_ini.h"
#include "tdv/tdv_meanfield.h"
#include "tdv/tdv_plot.h"
#include "tdv/tdv_version.h"

#define PATH_CAP 1200

/* Names of the measured columns in this program's series.csv. */
static const char *const run_out_names[RUN_COLS] = {
    NULL, "q_measured", "N_measured", "aspect_ratio_measured", "gamma_measured", "theta_measured",
    NULL, NULL};

/* q0 from the run unless the scene gives it: the mean minimum q of the T1
   cycles the run completed, which its last row holds (docs/meanfield.md §7). */
static tdv_status adopt_q0(tdv_meanfield_scene *sc, run_series *r, tdv_err *err) {
  tdv_status s;
  if (tdv_meanfield_scene_given(sc, "meanfield", "q0")) return TDV_OK;
  if (r->col[RUN_QRESET] < 0 || r->col[RUN_CYCLES] < 0) {
    snprintf(err->msg, sizeof err->msg,
             "%.120s:%d: no columns 't1_cycles', 'q_reset' to estimate q0 from; set [meanfield] q0",
             r->path, r->header_line);
    return TDV_EPARSE;
  }
  if (!(r->v[RUN_CYCLES][r->n - 1] > 0)) {
    snprintf(err->msg, sizeof err->msg,
             "%.120s:%d: t1_cycles = 0: the run completed no T1 cycle to estimate q0 from; set "
             "[meanfield] q0",
             r->path, r->last_line);
    return TDV_EPARSE;
  }
  s = tdv_meanfield_scene_adopt(sc, "meanfield", "q0", r->v[RUN_QRESET][r->n - 1], r->path,
                                r->last_line, err);
  r->q0_from_run = s == TDV_OK;
  return s;
}

/* Start the scene from the run's first row and take its time grid, every
   value range-checked where it enters (the combinations are checked once
   afterwards, naming the row each value came from). */
static tdv_status adopt_run(tdv_meanfield_scene *sc, run_series *r, tdv_err *err) {
  const double span = r->v[RUN_T][r->n - 1] - r->v[RUN_T][0];
  tdv_status s = adopt_q0(sc, r, err);
  if (s == TDV_OK)
    s = tdv_meanfield_scene_adopt(sc, "meanfield", "q_init", r->v[RUN_Q][0], r->path,
                                  r->first_line, err);
  if (s == TDV_OK)
    s = tdv_meanfield_scene_adopt(sc, "meanfield", "N_init", r->v[RUN_N][0], r->path,
                                  r->first_line, err);
  if (s == TDV_OK && r->col[RUN_THETA] >= 0)
    s = tdv_meanfield_scene_adopt(sc, "meanfield", "N_angle", r->v[RUN_THETA][0], r->path,
                                  r->first_line, err);
  if (s == TDV_OK)
    s = tdv_meanfield_scene_adopt(sc, "run", "duration", span, r->path, r->last_line, err);
  if (s == TDV_OK)
    s = tdv_meanfield_scene_adopt(sc, "run", "output_dt", span / (double)(r->n - 1), r->path,
                                  r->last_line, err);
  return s;
}

/* ---- outputs ---- */

/* Every output is written under a temporary name and renamed when whole
   (tdv_file.h): a failure leaves no half-written file. */
static FILE *open_out(const char *dir, const char *name, tdv_file_atomic *af, tdv_err *err) {
  char path[PATH_CAP];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return tdv_file_atomic_open(af, path, err) == TDV_OK ? af->fp : NULL;
}

static tdv_status close_out(tdv_file_atomic *af, tdv_status s, tdv_err *err) {
  if (s != TDV_OK) {
    tdv_file_atomic_discard(af);
    return s;
  }
  return tdv_file_atomic_commit(af, err);
}

static tdv_status write_scene(const char *dir, const tdv_meanfield_scene *sc, const char *from_run,
                              const run_series *run, tdv_err *err) {
  tdv_file_atomic af;
  FILE *f = open_out(dir, "scene.ini", &af, err);
  tdv_status s;
  if (!f) return TDV_EIO;
  fprintf(f,
          "; resolved scene of `tdv meanfield %s`, tdv %s\n"
          "; units: time tau, rates 1/tau, angles radians\n",
          sc->path, tdv_revision());
  if (from_run)
    fprintf(f,
            "; q_init, N_init from the first row of %s/series.csv; output times are "
            "that run's\n",
            from_run);
  if (from_run && run->q0_from_run)
    fprintf(f, "; q0 from its last row: the mean minimum q of %.0f T1 cycles (q_reset)\n",
            run->v[RUN_CYCLES][run->n - 1]);
  s = tdv_meanfield_scene_write(f, sc, err);
  return close_out(&af, s, err);
}

static tdv_status write_series(const char *dir, const tdv_meanfield_scene *sc,
                               const tdv_meanfield_row *rows, tdv_idx n, const run_series *run,
                               tdv_err *err) {
  tdv_file_atomic af;
  FILE *f = open_out(dir, "series.csv", &af, err);
  tdv_idx k;
  int j;
  if (!f) return TDV_EIO;
  fputs("t,q,N,aspect_ratio,gamma,theta,strain,strain_angle", f);
  if (!sc->has_ensemble) fputs(",lambda", f);
  for (j = RUN_Q; run && j < RUN_COLS; j++)
    if (run->col[j] >= 0 && run_out_names[j]) fprintf(f, ",%s", run_out_names[j]);
  fputc('\n', f);
  for (k = 0; k < n; k++) {
    const tdv_meanfield_row *r = &rows[k];
    fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", r->t, r->q, r->N, r->aspect_ratio,
            r->gamma, r->theta, r->strain, r->strain_angle);
    if (!sc->has_ensemble) fprintf(f, ",%.17g", r->lambda);
    for (j = RUN_Q; run && j < RUN_COLS; j++)
      if (run->col[j] >= 0 && run_out_names[j]) fprintf(f, ",%.17g", run->v[j][k]);
    fputc('\n', f);
  }
  return close_out(&af, TDV_OK, err);
}

/* Reference numbers of the scene's closure, for series.meta. */
static tdv_status write_reference(FILE *f, const tdv_meanfield_scene *sc, tdv_err *err) {
  tdv_meanfield_rate *rate = tdv_meanfield_rate_alloc(sc->q0, sc->threshold, sc->flux, err);
  tdv_meanfield_steady st;
  double aspect, N_star = 0.0, rate_scale = sc->c_q / sc->tau;
  tdv_status s;
  if (!rate) return err->code;
  s = tdv_meanfield_rate_steady(rate, &st, err);
  if (s == TDV_OK) s = tdv_meanfield_total_aspect(sc, sc->N_init, &aspect, err);
  if (s == TDV_OK && sc->has_source) s = tdv_meanfield_weak_source(sc, &N_star, err);
  if (s == TDV_OK) {
    fprintf(f, "\n[reference]\n");
    fprintf(f, "mean_q_t1 = %.17g ; mean T1 threshold, upper end of the legal region\n",
            tdv_meanfield_rate_qbar_t1(rate));
    fprintf(f, "q_fixed_point = %.17g ; fixed point of eq:q_dot with the max-ent rate\n",
            st.fixed.qbar);
    fprintf(f, "gamma_fixed_point = %.17g ; its T1 rate, 1/tau\n", st.fixed.gamma * rate_scale);
    fprintf(f,
            "q_paper = %.17g ; app:steady_state formula (mean q_T1 - q0) / log(mean q_T1 / q0)\n",
            st.q_paper);
    fprintf(f, "q_renewal = %.17g ; exact stationary mean of the ensemble\n", st.q_renewal);
    fprintf(f, "gamma_renewal = %.17g ; its T1 rate, 1/tau\n", st.gamma_renewal * rate_scale);
    fprintf(f, "total_aspect_ratio = %.17g ; eq:total-CE from N_init (no source, no feedback)\n",
            aspect);
    if (sc->has_source)
      fprintf(f, "N_star_weak_source = %.17g ; N_S / (2 k qbar* tau gamma*), leading order\n",
              N_star);
  }
  tdv_meanfield_rate_free(rate);
  return s;
}

static tdv_status write_meta(const char *dir, const tdv_meanfield_scene *sc, tdv_idx n,
                             const run_series *run, tdv_err *err) {
  tdv_file_atomic af;
  FILE *f = open_out(dir, "series.meta", &af, err);
  tdv_status s;
  if (!f) return TDV_EIO;
  fprintf(f, "; what %s/series.csv holds: one row per output time\n[series]\n", dir);
  fprintf(f, "revision = %s\nmode = %s\nrows = %d\n", tdv_revision(),
          sc->has_ensemble ? "ensemble" : "ode", (int)n);
  if (run) fprintf(f, "from_run = %s\n", run->path);
  if (run && run->q0_from_run) fprintf(f, "q0_from_run = %.17g\n", sc->q0);
  fputs(
      "\n[columns]\n"
      "t = time, tau\n"
      "q = mean anisotropy qbar (eq:q_dot)\n"
      "N = nematic order |Nbar|, unweighted (eq:N_dot, eq:n_dot_biased)\n"
      "aspect_ratio = eigenvalue ratio of the T1 strain U = exp(L), exp(2 strain) (eq:U_dot)\n",
      f);
  fputs(sc->has_ensemble
            ? "gamma = T1s per triangle per tau in the interval ending at t (row 0: the "
              "max-ent rate of the initial law)\n"
            : "gamma = T1 rate per triangle, 1/tau, max-ent closure (eq:gamma_flux_integral)\n",
        f);
  fputs(
      "theta = axis of Nbar, radians in [0, pi)\n"
      "strain = |L|, magnitude of the traceless log-strain tensor\n"
      "strain_angle = extension axis of L, radians in [0, pi)\n",
      f);
  if (!sc->has_ensemble) fputs("lambda = max-ent Lagrange multiplier (eq:max_ent_P)\n", f);
  if (run)
    fputs(
        "*_measured = the run's column of the same row (q, N, aspect_ratio, theta; "
        "t1_rate as gamma)\n",
        f);
  if (sc->has_isogonal && !sc->has_ensemble)
    fputs("; [isogonal] does not enter the ODE: its steady state is in isogonal.csv\n", f);
  s = write_reference(f, sc, err);
  return close_out(&af, s, err);
}

static tdv_status write_isogonal(const char *dir, const tdv_meanfield_scene *sc, tdv_err *err) {
  tdv_file_atomic af;
  FILE *f = open_out(dir, "isogonal.csv", &af, err);
  tdv_status s = TDV_OK;
  int k;
  if (!f) return TDV_EIO;
  fputs("U,N,theta,gamma,N_t1,strain_rate,strain_angle\n", f);
  for (k = 0; s == TDV_OK && k < sc->iso_sweep; k++) {
    tdv_meanfield_isogonal iso;
    const double U = sc->iso_sweep == 1 ? sc->iso_U : sc->iso_U * k / (sc->iso_sweep - 1);
    s = tdv_meanfield_isogonal_steady(sc, U, &iso, err);
    if (s == TDV_OK)
      fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", iso.U, iso.N, iso.theta, iso.gamma,
              iso.N_t1, iso.strain_rate, iso.strain_angle);
  }
  return close_out(&af, s, err);
}

/* ---- the comparison on stdout ---- */

/* The q0 used, the T1-free start when the run begins at or below it, and
 * the measured against the predicted aspect ratio at the run's peak (its
 * first row of largest aspect_ratio) and at its last row. */
static void print_comparison(FILE *out, const tdv_meanfield_scene *sc,
                             const tdv_meanfield_row *rows, const run_series *run) {
  const double *t = run->v[RUN_T], *a = run->v[RUN_ASPECT];
  tdv_idx k, peak = 0, end = run->n - 1;
  if (run->q0_from_run)
    fprintf(out, "q0 = %.4f from %s (the mean minimum q of %.0f T1 cycles)\n", sc->q0, run->path,
            run->v[RUN_CYCLES][end]);
  else
    fprintf(out, "q0 = %.4f from the scene\n", sc->q0);
  if (sc->q_init <= sc->q0) /* qbar = q_init e^{(t - t0) c_q / tau} reaches q0 */
    fprintf(out, "q_init = %.4f <= q0: no T1s until qbar reaches q0 at t = %.4f tau\n",
            sc->q_init, t[0] + sc->tau / sc->c_q * log(sc->q0 / sc->q_init));
  if (run->col[RUN_ASPECT] < 0) {
    fprintf(out, "aspect ratio: no column 'aspect_ratio' in the run\n");
    return;
  }
  for (k = 1; k < run->n; k++)
    if (a[k] > a[peak]) peak = k;
  fprintf(out, "aspect ratio  t/tau   measured  predicted\n");
  fprintf(out, "peak          %6.3f  %8.4f  %9.4f\n", t[peak], a[peak], rows[peak].aspect_ratio);
  fprintf(out, "end           %6.3f  %8.4f  %9.4f\n", t[end], a[end], rows[end].aspect_ratio);
}

/* ---- the command ---- */

/* The scene, its overrides and the run's values, then one combination
   check (as tdv run does), so the result does not depend on their order. */
static tdv_status load_scene(const tdv_app_args *a, tdv_meanfield_scene *sc, run_series *run,
                             tdv_err *err) {
  tdv_status s = tdv_meanfield_scene_read(a->scene, sc, err);
  int i;
  for (i = 0; s == TDV_OK && i < a->nsets; i++) s = tdv_meanfield_scene_set(sc, a->sets[i], err);
  if (s == TDV_OK && a->from_run) {
    s = tdv_run_series_read(a->from_run, run, err);
    if (s == TDV_OK) s = adopt_run(sc, run, err);
  }
  if (s == TDV_OK) s = tdv_meanfield_scene_check(sc, err);
  return s;
}

static tdv_status solve_and_write(const tdv_meanfield_scene *sc, const char *dir,
                                  const tdv_app_args *a, const run_series *run, tdv_err *err) {
  const tdv_idx n = run ? run->n : tdv_meanfield_time_count(sc);
  double *t = malloc((size_t)n * sizeof *t);
  tdv_meanfield_row *rows = malloc((size_t)n * sizeof *rows);
  tdv_status s = TDV_OK;
  if (!t || !rows) {
    snprintf(err->msg, sizeof err->msg, "out of memory for %d rows", (int)n);
    s = TDV_ENOMEM;
  }
  if (s == TDV_OK) {
    if (run)
      memcpy(t, run->v[RUN_T], (size_t)n * sizeof *t);
    else
      tdv_meanfield_times(sc, t, n);
    s = tdv_meanfield_run(sc, t, n, rows, err);
  }
  if (s == TDV_OK) s = tdv_app_claim_out(dir, err); /* after every check */
  if (s == TDV_OK) s = write_scene(dir, sc, a->from_run, run, err);
  if (s == TDV_OK) s = write_series(dir, sc, rows, n, run, err);
  if (s == TDV_OK) s = write_meta(dir, sc, n, run, err);
  if (s == TDV_OK && sc->has_isogonal) s = write_isogonal(dir, sc, err);
  if (s == TDV_OK) {
    char csv[1100], png[1100], title[1200];
    snprintf(csv, sizeof csv, "%s/series.csv", dir);
    snprintf(png, sizeof png, "%s/series.png", dir);
    if (run) snprintf(title, sizeof title, "mean field (dashed) against the run %.1000s", a->from_run);
    else snprintf(title, sizeof title, "mean field: %.1000s", a->scene);
    s = tdv_plot_series_png(csv, png, title, err);
  }
  if (s == TDV_OK && run) print_comparison(stdout, sc, rows, run);
  free(t);
  free(rows);
  return s;
}

int tdv_cmd_meanfield(int argc, char **argv) {
  tdv_app_args a;
  tdv_meanfield_scene sc;
  run_series run;
  tdv_err err = {0};
  char dir[1024];
  tdv_status s;
  int rc = tdv_app_parse_args(argc, argv, 1, &a);
  if (rc) return rc;
  memset(&run, 0, sizeof run);
  s = load_scene(&a, &sc, &run, &err);
  if (s != TDV_OK) {
    tdv_app_report("meanfield", s, &err);
    tdv_run_series_free(&run);
    return tdv_app_exit_code(s, 1);
  }
  if (a.out) {
    snprintf(dir, sizeof dir, "%s", a.out);
  } else if (tdv_app_default_out(a.scene, dir, sizeof dir) != 0) {
    fprintf(stderr, "tdv meanfield: %s: the default output folder runs/NAME is too long; give "
                    "--out\n", a.scene);
    tdv_run_series_free(&run);
    return TDV_EXIT_USAGE;
  }
  s = solve_and_write(&sc, dir, &a, a.from_run ? &run : NULL, &err);
  tdv_run_series_free(&run);
  if (s != TDV_OK) {
    tdv_app_report("meanfield", s, &err);
    return s == TDV_EPARSE ? TDV_EXIT_USAGE : TDV_EXIT_FAILED; /* EPARSE: the folder is in use */
  }
  fprintf(stderr, "tdv meanfield: wrote %s/{scene.ini,series.csv,series.meta,series.png%s}\n", dir,
          sc.has_isogonal ? ",isogonal.csv" : "");
  return TDV_EXIT_OK;
}
