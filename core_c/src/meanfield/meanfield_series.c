/*
 * meanfield_series.c -- the output grid and the rows of a mean-field time
 * series, shared by the ODE and the ensemble, and the choice between them.
 */
#include <math.h>

#include <gsl/gsl_math.h>

#include "internal.h"
#include "meanfield_internal.h"

/* A last interval shorter than this fraction of output_dt is merged into
   the one before, so that duration = K output_dt up to round-off gives
   exactly K + 1 rows. */
#define TIMES_MERGE 1e-9

tdv_idx tdv_meanfield_time_count(const tdv_meanfield_scene *s) {
  const double k = ceil(s->duration / s->output_dt - TIMES_MERGE);
  return (tdv_idx)(k < 1.0 ? 2 : k + 1.0);
}

void tdv_meanfield_times(const tdv_meanfield_scene *s, double *t, tdv_idx n) {
  tdv_idx k;
  for (k = 0; k < n; k++) t[k] = fmin(k * s->output_dt, s->duration);
  if (n > 1) t[n - 1] = s->duration;
}

double tdvi_mf_axis(double x, double y) {
  double a;
  if (x == 0.0 && y == 0.0) return 0.0;
  a = 0.5 * atan2(y, x); /* (-pi/2, pi/2] */
  return a < 0.0 ? a + M_PI : a;
}

void tdvi_mf_row_tensors(tdv_meanfield_row *row, double nx, double ny, double lx, double ly) {
  row->N = hypot(nx, ny);
  row->theta = tdvi_mf_axis(nx, ny);
  row->strain = hypot(lx, ly);
  row->strain_angle = tdvi_mf_axis(lx, ly);
  row->aspect_ratio = exp(2.0 * row->strain); /* eigenvalues e^{+-|L|} of exp(L) */
}

tdv_status tdvi_mf_row_check(const tdv_meanfield_row *row, const char *who, tdv_err *err) {
  const double v[] = {row->t,
                      row->q,
                      row->N,
                      row->theta,
                      row->aspect_ratio,
                      row->gamma,
                      row->strain,
                      row->strain_angle,
                      row->lambda};
  size_t i;
  for (i = 0; i < sizeof v / sizeof v[0]; i++)
    if (!isfinite(v[i]))
      return TDV_FAIL(err, TDV_ERANGE, "%s: non-finite value (field %zu) at t = %g", who, i,
                      row->t);
  return TDV_OK;
}

tdv_status tdvi_mf_times_check(const double *t, tdv_idx n, const char *who, tdv_err *err) {
  tdv_idx k;
  if (!t || n < 1) return TDV_FAIL(err, TDV_EINVAL, "%s: no output times", who);
  for (k = 0; k < n; k++)
    if (!isfinite(t[k]) || (k > 0 && !(t[k] > t[k - 1])))
      return TDV_FAIL(err, TDV_EINVAL, "%s: output time %d (%g) not finite and increasing", who,
                      (int)k, t[k]);
  return TDV_OK;
}

tdv_status tdv_meanfield_run(const tdv_meanfield_scene *s, const double *t, tdv_idx n,
                             tdv_meanfield_row *rows, tdv_err *err) {
  if (s->has_ensemble) return tdv_meanfield_ensemble(s, t, n, rows, err);
  return tdv_meanfield_ode(s, t, n, rows, err);
}
