/*
 * internal.h -- helpers shared by the core's modules (tdvi_ prefix), the
 * TDV_FAIL macro and the named tolerances.  Not installed, not public.
 */
#ifndef TDV_INTERNAL_H
#define TDV_INTERNAL_H

#include <stddef.h>

#include "tdv/tdv_status.h"

/** Fill err (may be NULL) and return code: the module's message, printf-style.
 *  GSL's GSL_ERROR without a global handler. */
#define TDV_FAIL(err, code, ...) \
  tdvi_fail((err), (code), __FILE__, __LINE__, __VA_ARGS__)

#if defined(__GNUC__)
__attribute__((format(printf, 5, 6)))
#endif
tdv_status tdvi_fail(tdv_err *err, tdv_status code, const char *file, int line,
                     const char *fmt, ...);

/** 1 when the fault injected for code (tdv_test_fail) fires at this
 *  consultation, else 0; one integer compare when none is injected.  Each
 *  code is consulted at one point, where the real failure is detected;
 *  TDV_ENOMEM at every allocation (tdvi_calloc, tdvi_alloc_fault). */
int tdvi_fault(tdv_status code);

/** Allocate n elements of size bytes each, zeroed; NULL on overflow or
 *  failure (with err filled, naming what).  Every allocation of the core
 *  goes through here, except the objects a library allocates itself
 *  (gsl_*_alloc), which consult tdvi_alloc_fault first. */
void *tdvi_calloc(size_t n, size_t size, const char *what, tdv_err *err);

/** The allocation fault point in front of a library's own allocator:
 *  1 when the injected allocation fault fires here (the caller then
 *  proceeds as if the library had returned NULL), else 0.
 *      gsl_rng *r = tdvi_alloc_fault() ? NULL : gsl_rng_alloc(...); */
int tdvi_alloc_fault(void);

#endif /* TDV_INTERNAL_H */
