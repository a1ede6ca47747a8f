/*
 * meanfield_scene.c -- the schema, defaults and combination checks of the
 * mean-field scene (`tdv meanfield`).  Parsing is tdv_ini's; this file says
 * what the keys are and which combinations are legal.  Defaults: the
 * paper's constants (sec:mean_field, app:isogonal_fokker_planck); the
 * choices where the paper is loose are derived in docs/meanfield.md.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_math.h>

#include "internal.h"
#include "meanfield_internal.h"

#define OFF(field) offsetof(tdv_meanfield_scene, field)

static const char *const thresholds[] = {"fit", "exact", NULL};
static const char *const kites[] = {"fit", "exact", NULL};
static const char *const fluxes[] = {"conserving", "paper", NULL};
static const char *const decays[] = {"diffusion", "jump", NULL};
static const char *const conventions[] = {"meanfield", "tension", NULL};
static const char *const closures[] = {"full", "aligned", NULL};
static const char *const iso_models[] = {"fokker_planck", "renewal", NULL};

static const tdv_ini_section sections[] = {
    {"run", TDV_INI_ALWAYS, "seed, duration and output cadence"},
    {"meanfield", TDV_INI_ALWAYS, "order-parameter model, PAPER: sec:coarse_graining"},
    {"source", OFF(has_source), "external nematic source, PAPER: eq:n_dot_biased"},
    {"strain_feedback", OFF(has_feedback),
     "strain-rate feedback N_S = 2 alpha S(t), PAPER: app:strain_rate_feedback"},
    {"isogonal", OFF(has_isogonal), "isogonal strain, PAPER: app:isogonal_fokker_planck"},
    {"ensemble", OFF(has_ensemble), "stochastic single-triangle model, PAPER: eq:resetting"},
};

/* Ranges: wide enough for any physical use, narrow enough to refuse typos;
   conditions between keys are in tdv_meanfield_scene_check. */
static const tdv_ini_key keys[] = {
    {"run", "seed", TDV_INI_INT, OFF(seed), 0, 2147483647, NULL, TDV_INI_REQUIRED,
     "seed of the ensemble's mt19937"},
    {"run", "duration", TDV_INI_DOUBLE, OFF(duration), 1e-9, 1e6, NULL, 0, "time span, tau"},
    {"run", "output_dt", TDV_INI_DOUBLE, OFF(output_dt), 1e-9, 1e6, NULL, 0,
     "time between rows of series.csv, tau"},
    {"meanfield", "q_init", TDV_INI_DOUBLE, OFF(q_init), 0, 1, NULL, 0,
     "qbar(0), in (0, mean threshold); at or below q0 no T1s until qbar reaches q0"},
    {"meanfield", "N_init", TDV_INI_DOUBLE, OFF(N_init), 0, 1, NULL, 0, "|Nbar(0)|, in [0, 1)"},
    {"meanfield", "N_angle", TDV_INI_DOUBLE, OFF(N_angle), -7, 7, NULL, 0,
     "axis of Nbar(0), radians"},
    {"meanfield", "q0", TDV_INI_DOUBLE, OFF(q0), 0, 0.5, NULL, 0,
     "anisotropy after a T1 (eq:resetting), in (0, 1/2)"},
    {"meanfield", "sigma_phi", TDV_INI_DOUBLE, OFF(sigma_phi), 1e-9, 3.2, NULL, 0,
     "std of the orientation kick per T1, radians"},
    {"meanfield", "c_q", TDV_INI_DOUBLE, OFF(c_q), 1e-6, 1e3, NULL, 0,
     "growth constant of eq:q-dyn; tau~ = tau / c_q"},
    {"meanfield", "tau", TDV_INI_DOUBLE, OFF(tau), 1e-9, 1e9, NULL, 0,
     "tension time scale, in units of tau"},
    {"meanfield", "threshold", TDV_INI_CHOICE, OFF(threshold), 0, 0, thresholds, 0,
     "fit (paper's cubic) | exact (right-triangle locus)"},
    {"meanfield", "kite_factor", TDV_INI_CHOICE, OFF(kite_factor), 0, 0, kites, 0,
     "fit (paper's 3/2 - N/2) | exact (Gaussian integral)"},
    {"meanfield", "flux", TDV_INI_CHOICE, OFF(flux), 0, 0, fluxes, 0,
     "conserving | paper (printed normal factor)"},
    {"meanfield", "n_decay", TDV_INI_CHOICE, OFF(n_decay), 0, 0, decays, 0,
     "diffusion (2 sigma^2, paper) | jump (1 - exp(-2 sigma^2))"},
    {"source", "strength", TDV_INI_DOUBLE, OFF(source_strength), 0, 100, NULL, 0,
     "N_S, dimensionless (rate N_S / tau)"},
    {"source", "angle", TDV_INI_DOUBLE, OFF(source_angle), -7, 7, NULL, 0, "phi_S, radians"},
    {"source", "convention", TDV_INI_CHOICE, OFF(source_convention), 0, 0, conventions, 0,
     "meanfield (eq:n_dot_biased) | tension (eq:tension-dyn-source)"},
    {"source", "closure", TDV_INI_CHOICE, OFF(source_closure), 0, 0, closures, 0,
     "full (wrapped normal) | aligned (paper's 1 - N^4)"},
    {"strain_feedback", "alpha", TDV_INI_DOUBLE, OFF(fb_alpha), -100, 100, NULL, 0,
     "alpha of eq:strain_rate_feedback"},
    {"strain_feedback", "rate", TDV_INI_DOUBLE, OFF(fb_rate), 0, 1e3, NULL, 0,
     "tissue shear rate S at t_on, 1/tau"},
    {"strain_feedback", "angle", TDV_INI_DOUBLE, OFF(fb_angle), -7, 7, NULL, 0,
     "stretching axis of S, radians (tension source along angle + pi/2)"},
    {"strain_feedback", "t_on", TDV_INI_DOUBLE, OFF(fb_t_on), -1e6, 1e6, NULL, 0,
     "S switches on, tau"},
    {"strain_feedback", "t_off", TDV_INI_DOUBLE, OFF(fb_t_off), -1e6, INFINITY, NULL,
     TDV_INI_ALLOW_INF, "S switches off, tau (inf: never)"},
    {"strain_feedback", "decay", TDV_INI_DOUBLE, OFF(fb_decay), 1e-9, INFINITY, NULL,
     TDV_INI_ALLOW_INF, "S(t) = rate exp(-(t - t_on) / decay), tau (inf: constant)"},
    {"isogonal", "U", TDV_INI_DOUBLE, OFF(iso_U), 0, 1, NULL, 0, "isogonal strain magnitude"},
    {"isogonal", "angle", TDV_INI_DOUBLE, OFF(iso_angle), -7, 7, NULL, 0, "phi_iso, radians"},
    {"isogonal", "q_t1_0", TDV_INI_DOUBLE, OFF(iso_q_t1_0), 0, 1, NULL, 0,
     "q_T1^(0) of eq:q_T1_isogonal"},
    {"isogonal", "q_t1_1", TDV_INI_DOUBLE, OFF(iso_q_t1_1), -10, 10, NULL, 0,
     "q_T1^(1) of eq:q_T1_isogonal"},
    {"isogonal", "sigma_1", TDV_INI_DOUBLE, OFF(iso_sigma_1), -10, 10, NULL, 0,
     "sigma_phi(phi) = sigma_phi + sigma_1 U cos 2(phi - phi_iso), radians"},
    {"isogonal", "model", TDV_INI_CHOICE, OFF(iso_model), 0, 0, iso_models, 0,
     "fokker_planck (eq:isogonal_angle_dist) | renewal (exact, finite kicks)"},
    {"isogonal", "sweep", TDV_INI_INT, OFF(iso_sweep), 1, 100000, NULL, 0,
     "rows of isogonal.csv, U from 0 to [isogonal] U"},
    {"ensemble", "triangles", TDV_INI_INT, OFF(triangles), 2, 50000000, NULL, 0,
     "number of triangles M"},
};

_Static_assert(sizeof keys / sizeof keys[0] == TDV_MF_SCENE_NKEYS,
               "TDV_MF_SCENE_NKEYS must count the keys of the schema");

static const tdv_ini_schema schema = {sections, sizeof sections / sizeof sections[0], keys,
                                      sizeof keys / sizeof keys[0]};


void tdv_meanfield_scene_default(tdv_meanfield_scene *s) {
  memset(s, 0, sizeof *s);
  s->duration = 5.0;
  s->output_dt = 0.01;
  s->q_init = 0.4;
  s->N_init = 0.5;
  s->q0 = 0.3;             /* sec:mean_field */
  s->sigma_phi = M_PI / 5; /* sec:mean_field, app:D_phi_estimate */
  s->c_q = 2.2;            /* sec:local-tension-dyn, n = 4 */
  s->tau = 1.0;
  s->fb_alpha = 1.0;
  s->fb_t_off = GSL_POSINF;
  s->fb_decay = GSL_POSINF;
  s->iso_q_t1_0 = 0.6; /* eq:q_T1_isogonal */
  s->iso_q_t1_1 = 0.6;
  s->iso_sigma_1 = -0.18 * M_PI; /* sign: docs/meanfield.md §3.10 */
  s->iso_sweep = 41;
  s->triangles = 100000;
  s->path = "(defaults)";
}

tdv_status tdv_meanfield_scene_read(const char *path, tdv_meanfield_scene *s, tdv_err *err) {
  tdv_meanfield_scene_default(s);
  s->path = path;
  return tdv_ini_load_file(path, &schema, s, s->line, err);
}

tdv_status tdv_meanfield_scene_load(const char *path, tdv_meanfield_scene *s, tdv_err *err) {
  tdv_status st = tdv_meanfield_scene_read(path, s, err);
  return st != TDV_OK ? st : tdv_meanfield_scene_check(s, err);
}

/* The schema index of [section] key, or -1. */
static int key_index(const char *section, size_t ns, const char *key, size_t nk) {
  size_t i;
  for (i = 0; i < sizeof keys / sizeof keys[0]; i++)
    if (strlen(keys[i].section) == ns && !strncmp(keys[i].section, section, ns) &&
        strlen(keys[i].name) == nk && !strncmp(keys[i].name, key, nk))
      return (int)i;
  return -1;
}

tdv_status tdv_meanfield_scene_set(tdv_meanfield_scene *s, const char *assignment, tdv_err *err) {
  const char *dot, *eq;
  int k;
  tdv_status st = tdv_ini_set(assignment, &schema, s, err);
  if (st != TDV_OK) return st;
  /* tdv_ini_set accepted it: "section.key=value", blanks around the names. */
  eq = strchr(assignment, '=');
  dot = memchr(assignment, '.', (size_t)(eq - assignment));
  {
    const char *sec = assignment, *key = dot + 1, *kend = eq;
    const char *send = dot;
    while (*sec == ' ' || *sec == '\t') sec++;
    while (send > sec && (send[-1] == ' ' || send[-1] == '\t')) send--;
    while (*key == ' ' || *key == '\t') key++;
    while (kend > key && (kend[-1] == ' ' || kend[-1] == '\t')) kend--;
    k = key_index(sec, (size_t)(send - sec), key, (size_t)(kend - key));
  }
  if (k >= 0) s->line[k] = TDV_MF_GIVEN_BY_SET;
  return TDV_OK;
}

tdv_status tdv_meanfield_scene_adopt(tdv_meanfield_scene *s, const char *section, const char *key,
                                     double value, const char *path, int line, tdv_err *err) {
  const int k = key_index(section, strlen(section), key, strlen(key));
  if (k < 0 || keys[k].type != TDV_INI_DOUBLE || line < 1 || !path)
    return TDV_FAIL(err, TDV_EINVAL, "meanfield: cannot adopt [%s] %s", section, key);
  if (!(value >= keys[k].min && value <= keys[k].max))
    return TDV_FAIL(err, TDV_EPARSE, "%s:%d: [%s] %s = %.17g from this run is outside [%.15g, %.15g]",
                    path, line, section, key, value, keys[k].min, keys[k].max);
  memcpy((char *)s + keys[k].offset, &value, sizeof value);
  s->line[k] = -1 - line;
  s->run_path = path;
  return TDV_OK;
}

tdv_status tdv_meanfield_scene_write(FILE *out, const tdv_meanfield_scene *s, tdv_err *err) {
  return tdv_ini_write(out, &schema, s, err);
}

/* The line entry of [section] key: > 0 its line in the file, -1 given by
   --set, -1 - L taken from line L of the run's series.csv, 0 not given
   (also for a name the schema lacks). */
static int given_at(const tdv_meanfield_scene *s, const char *section, const char *key) {
  size_t i;
  for (i = 0; i < sizeof keys / sizeof keys[0]; i++)
    if (!strcmp(keys[i].section, section) && !strcmp(keys[i].name, key)) return s->line[i];
  return 0;
}

int tdv_meanfield_scene_given(const tdv_meanfield_scene *s, const char *section, const char *key) {
  return given_at(s, section, key) != 0;
}

/* Where key k was given, for messages: "path:line" of the scene or of the
   run's series.csv, "--set" or "path". */
static const char *where(const tdv_meanfield_scene *s, const char *section, const char *key,
                         char *buf, size_t cap) {
  const int line = given_at(s, section, key);
  if (line == TDV_MF_GIVEN_BY_SET) return "--set";
  if (line < 0)
    snprintf(buf, cap, "%s:%d", s->run_path ? s->run_path : "series.csv", -1 - line);
  else if (line > 0)
    snprintf(buf, cap, "%s:%d", s->path, line);
  else
    snprintf(buf, cap, "%s", s->path);
  return buf;
}

#define CHECK_FAIL(section, key, ...)                                                            \
  do {                                                                                           \
    char buf_[160], msg_[200];                                                                   \
    snprintf(msg_, sizeof msg_, __VA_ARGS__);                                                    \
    return TDV_FAIL(err, TDV_EPARSE, "%s: %s", where(s, section, key, buf_, sizeof buf_), msg_); \
  } while (0)

/* The mean threshold of either variant in closed form (docs/meanfield.md):
   fit 5/8, exact 3 ln(2 + sqrt 3) / (2 pi). */
static double qbar_t1_closed(int threshold) {
  return threshold == TDV_MF_THRESHOLD_EXACT ? 3.0 * log(2.0 + M_SQRT3) / (2.0 * M_PI) : 0.625;
}

static tdv_status check_isogonal(const tdv_meanfield_scene *s, tdv_err *err) {
  /* Every shifted threshold must stay above q0: the lowest is
     min q_T1(psi) - |q_t1_1| U = 1/2 - |q_t1_1| U (ensemble) and
     q_t1_0 - |q_t1_1| U (Fokker-Planck); the kick width must stay > 0. */
  const double shift = fabs(s->iso_q_t1_1) * s->iso_U;
  if (!(s->iso_q_t1_0 > s->q0))
    CHECK_FAIL("isogonal", "q_t1_0", "[isogonal] q_t1_0 = %g must exceed q0 = %g", s->iso_q_t1_0,
               s->q0);
  if (!(0.5 - shift > s->q0 && s->iso_q_t1_0 - shift > s->q0))
    CHECK_FAIL("isogonal", "U",
               "[isogonal] U = %g: shifted threshold min(1/2, q_t1_0) - %g U <= q0 = %g", s->iso_U,
               fabs(s->iso_q_t1_1), s->q0);
  if (!(s->sigma_phi - fabs(s->iso_sigma_1) * s->iso_U > 0.0))
    CHECK_FAIL("isogonal", "U", "[isogonal] U = %g: sigma_phi - |sigma_1| U <= 0", s->iso_U);
  return TDV_OK;
}

tdv_status tdv_meanfield_scene_check(const tdv_meanfield_scene *s, tdv_err *err) {
  const double qt1 = qbar_t1_closed(s->threshold);
  if (!(s->q0 > 0.0 && s->q0 < 0.5))
    CHECK_FAIL("meanfield", "q0", "[meanfield] q0 = %g outside (0, 1/2), below every threshold",
               s->q0);
  /* Below the legal region (q0, mean q_T1) the start is a delta law with no
     T1s (docs/meanfield.md §3.12); above it the closure has no law. */
  if (!(s->q_init > 0.0 && s->q_init < qt1))
    CHECK_FAIL("meanfield", "q_init", "[meanfield] q_init = %g outside (0, mean q_T1) = (0, %.6g)",
               s->q_init, qt1);
  if (!(s->N_init >= 0.0 && s->N_init < 1.0))
    CHECK_FAIL("meanfield", "N_init", "[meanfield] N_init = %g outside [0, 1)", s->N_init);
  if (!(s->output_dt <= s->duration))
    CHECK_FAIL("run", "output_dt", "[run] output_dt = %g exceeds duration = %g", s->output_dt,
               s->duration);
  if (!(s->duration / s->output_dt < TDV_MF_MAX_ROWS))
    CHECK_FAIL("run", "output_dt",
               "[run] duration = %g / output_dt = %g gives %.3g rows of series.csv; at most %d",
               s->duration, s->output_dt, s->duration / s->output_dt + 1.0, TDV_MF_MAX_ROWS);
  if (s->has_feedback && !(s->fb_t_on < s->fb_t_off))
    CHECK_FAIL("strain_feedback", "t_off", "[strain_feedback] t_off = %g must exceed t_on = %g",
               s->fb_t_off, s->fb_t_on);
  if (s->has_isogonal) return check_isogonal(s, err);
  return TDV_OK;
}
