/*
 * scratch.h -- the one place tests write files: a folder of this test
 * process's own, so tests run side by side (ctest -j, or two suites on one
 * machine) never share a path.  C++ test code only.
 */
#ifndef TDVT_SCRATCH_H
#define TDVT_SCRATCH_H

#include <string>

namespace tdvt {

/** The path of `name` inside this process's scratch folder,
 *  $TMPDIR/tdv_test.<pid> (TMPDIR unset: /tmp).  The folder is created on the
 *  first call and removed with everything in it when the process exits,
 *  unless TDV_KEEP_SCRATCH is set (to look at a failed test's files).  Names
 *  are used in shell words unquoted: letters, digits and "_-./" only (a test
 *  assertion fails otherwise).  Nothing is created at the path itself. */
std::string scratch(const std::string &name);

/** scratch(name), made an empty folder (anything there before is removed). */
std::string scratch_dir(const std::string &name);

} // namespace tdvt

#endif /* TDVT_SCRATCH_H */
