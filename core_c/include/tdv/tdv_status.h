/*
 * tdv_status.h -- status codes and error detail of the tdv core.
 *
 * Every fallible core function returns a tdv_status and takes a tdv_err *
 * last (may be NULL).  Codes are never renumbered.  Messages start with the
 * module name ("scene cases/a.ini:12: unknown key 'tau_T'").
 */
#ifndef TDV_STATUS_H
#define TDV_STATUS_H

typedef enum tdv_status {
  TDV_OK = 0,
  TDV_EINVAL = 1,    /* bad argument or precondition violated */
  TDV_ENOMEM = 2,    /* allocation failed */
  TDV_ERANGE = 3,    /* non-finite value, or buffer too small */
  TDV_EDEGEN = 4,    /* degenerate geometry (collinear, inverted, non-convex) */
  TDV_ENOCONV = 5,   /* an iteration did not converge */
  TDV_ETOPO = 6,     /* a broken mesh invariant, or a refused topology change */
  TDV_EPARSE = 7,    /* bad input text (scene, kite, mesh file) */
  TDV_EIO = 8,       /* file could not be read or written */
  TDV_EBRIDGE = 9,   /* the geometry bridge failed (message kept) */
  TDV_EGSL = 10,     /* a GSL routine failed */
  TDV_EINTERNAL = 11 /* a bug: an invariant tdv itself should keep */
} tdv_status;

#define TDV_STATUS_COUNT 12

/** Error detail: the code, where it was raised, and a message. */
typedef struct tdv_err {
  tdv_status code;
  const char *file; /* source file that raised it (static string) */
  int line;         /* source line that raised it */
  char msg[256];
} tdv_err;

/** Name of a status code ("TDV_EPARSE", ...); never NULL. */
const char *tdv_strerror(tdv_status s);

/** Fault injection, a test control (SQLite's idea): the n-th consultation
 *  from now on (n >= 1) of the core's one fault point for code reports that
 *  code as if the real failure had happened there; n = 0 turns it off.  The
 *  injection is one-shot: after it fires, the point behaves normally.
 *  Points: TDV_ENOMEM every allocation of the core (GSL's objects
 *  included); TDV_EGSL each GSL ODE
 *  driver step of tdv_meanfield_ode (the driver failing); TDV_EINTERNAL the
 *  output check of the LTC (tdv_ltc.h); TDV_EBRIDGE every bridge call of
 *  tdv_geom_cgal's table that returns a status (the bridge reporting
 *  TDVCG_EINTERNAL after it ran, so outputs may have been written, as with
 *  a caught exception).  Other codes have no point: ignored.  Each fault
 *  keeps the state its function documents for that code.  Process-wide
 *  state, not thread-safe; the tdv program never calls it. */
void tdv_test_fail(tdv_status code, long n);

/** tdv_test_fail(TDV_ENOMEM, n). */
void tdv_test_fail_alloc(long n);

/** Consultations left before the fault armed for code fires (0 when none
 *  is armed or it has fired): armed with a large n, it tells a test how
 *  many fault points a call passed, e.g. how many allocations it made. */
long tdv_test_fault_pending(tdv_status code);

#endif /* TDV_STATUS_H */
