/*
 * program.h -- running the built `tdv` program from tests: capture its exit
 * status, stdout and stderr, and read files it writes.  C++ test code only.
 */
#ifndef TDVT_PROGRAM_H
#define TDVT_PROGRAM_H

#include <string>

namespace tdvt {

/** Whole contents of a file ("" when it cannot be read). */
std::string slurp(const std::string &path);

/** Exit status (-1 when killed by a signal) and captured output. */
struct run_result {
  int status;
  std::string out, err;
};

/** Run binary with args (shell words, quoted by the caller where needed);
 *  stdout and stderr go through dir/stdout.txt and dir/stderr.txt (dir is
 *  created when missing). */
run_result run_binary(const std::string &binary, const std::string &args,
                      const std::string &dir);

/** The same with the tdv program built with the tests (TDV_BINARY). */
run_result run_tdv(const std::string &args, const std::string &dir);

} // namespace tdvt

#endif /* TDVT_PROGRAM_H */
