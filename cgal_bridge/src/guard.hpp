/*
 * guard.hpp -- the one place C++ exceptions stop.
 *
 * Every extern "C" function of the bridge runs its body inside
 * tdvcg_guarded(), which turns std::bad_alloc into TDVCG_ENOMEM, any other
 * std::exception (CGAL::Failure_exception included) into TDVCG_EINTERNAL with
 * its what() kept, and anything else into TDVCG_EINTERNAL.  No exception,
 * longjmp or exit leaves the bridge (STYLE §4).  Internal, not installed.
 */
#ifndef TDVCG_GUARD_HPP
#define TDVCG_GUARD_HPP

#include <exception>
#include <new>

#include "tdvcg/tdvcg.h"

/** Fill err (may be NULL) with code and a printf-style message, truncated to
 *  the size of err->msg; return code.  Defined in status.cpp. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
tdvcg_status tdvcg_fail(tdvcg_error *err, tdvcg_status code, const char *fmt,
                        ...) noexcept;

/** Run body() (returning tdvcg_status) and translate any exception it throws.
 *  The status of a completed body is passed through unchanged. */
template <class F>
tdvcg_status tdvcg_guarded(tdvcg_error *err, F &&body) noexcept {
  try {
    return body();
  } catch (const std::bad_alloc &) {
    return tdvcg_fail(err, TDVCG_ENOMEM, "bridge: out of memory");
  } catch (const std::exception &e) {
    return tdvcg_fail(err, TDVCG_EINTERNAL, "bridge: %s", e.what());
  } catch (...) {
    return tdvcg_fail(err, TDVCG_EINTERNAL, "bridge: unknown C++ exception");
  }
}

#endif /* TDVCG_GUARD_HPP */
