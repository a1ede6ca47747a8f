/*
 * status.cpp -- names of the bridge's status codes, and the one place a
 * tdvcg_error is filled.
 */
#include <cstdarg>
#include <cstdio>

#include "guard.hpp"

const char *tdvcg_strstatus(tdvcg_status s) noexcept {
  switch (s) {
    case TDVCG_OK: return "TDVCG_OK";
    case TDVCG_EINVAL: return "TDVCG_EINVAL";
    case TDVCG_ENOMEM: return "TDVCG_ENOMEM";
    case TDVCG_ECAPACITY: return "TDVCG_ECAPACITY";
    case TDVCG_EDEGENERATE: return "TDVCG_EDEGENERATE";
    case TDVCG_ENOCONV: return "TDVCG_ENOCONV";
    case TDVCG_EINTERNAL: return "TDVCG_EINTERNAL";
  }
  return "TDVCG_(unknown status)";
}

tdvcg_status tdvcg_fail(tdvcg_error *err, tdvcg_status code, const char *fmt,
                        ...) noexcept {
  if (err) {
    va_list ap;
    err->code = code;
    va_start(ap, fmt);
    std::vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
  }
  return code;
}
