/*
 * status.c -- names of status codes, and the one place errors are filled.
 */
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "internal.h"

const char *tdv_strerror(tdv_status s) {
  static const char *const names[TDV_STATUS_COUNT] = {
      "TDV_OK",     "TDV_EINVAL", "TDV_ENOMEM",  "TDV_ERANGE",
      "TDV_EDEGEN", "TDV_ENOCONV", "TDV_ETOPO",  "TDV_EPARSE",
      "TDV_EIO",    "TDV_EBRIDGE", "TDV_EGSL",   "TDV_EINTERNAL"};
  if ((int)s < 0 || (int)s >= TDV_STATUS_COUNT) return "TDV_(unknown status)";
  return names[s];
}

tdv_status tdvi_fail(tdv_err *err, tdv_status code, const char *file, int line,
                     const char *fmt, ...) {
  if (err) {
    va_list ap;
    err->code = code;
    err->file = file;
    err->line = line;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
  }
  return code;
}

/* Consultations left, per code, before an injected fault; 0: none. */
static long fault_countdown[TDV_STATUS_COUNT];

void tdv_test_fail(tdv_status code, long n) {
  if ((int)code <= (int)TDV_OK || (int)code >= TDV_STATUS_COUNT) return;
  fault_countdown[code] = n > 0 ? n : 0;
}

void tdv_test_fail_alloc(long n) { tdv_test_fail(TDV_ENOMEM, n); }

long tdv_test_fault_pending(tdv_status code) {
  if ((int)code <= (int)TDV_OK || (int)code >= TDV_STATUS_COUNT) return 0;
  return fault_countdown[code];
}

int tdvi_fault(tdv_status code) {
  return fault_countdown[code] > 0 && --fault_countdown[code] == 0;
}

int tdvi_alloc_fault(void) { return tdvi_fault(TDV_ENOMEM); }

void *tdvi_calloc(size_t n, size_t size, const char *what, tdv_err *err) {
  void *p;
  if (tdvi_alloc_fault()) {
    TDV_FAIL(err, TDV_ENOMEM, "alloc: %s: out of memory (injected)", what);
    return NULL;
  }
  if (n == 0) n = 1; /* a valid, freeable pointer for empty arrays */
  if (size != 0 && n > SIZE_MAX / size) {
    TDV_FAIL(err, TDV_ENOMEM, "alloc: %s: %zu x %zu bytes overflows", what, n, size);
    return NULL;
  }
  p = calloc(n, size);
  if (!p) TDV_FAIL(err, TDV_ENOMEM, "alloc: %s: out of memory (%zu bytes)", what, n * size);
  return p;
}
