/*
 * program.h -- running the built `tdv` program from tests: capture its exit
 * status, stdout and stderr, and read files it writes.  C++ test code only.
 */
#ifndef TDVT_PROGRAM_H
#define TDVT_PROGRAM_H

#include <string>
#include <vector>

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

/** Start the tdv program (TDV_BINARY) with argv args, not waiting for it:
 *  stdout and stderr go to dir/stdout.txt and dir/stderr.txt.  Returns its
 *  process id (-1 when it cannot be started). */
int start_tdv(const std::vector<std::string> &args, const std::string &dir);

/** Wait for process pid: its exit status, or -1 when a signal killed it. */
int wait_exit(int pid);

/** Lines of the file at path that end with a newline (0 when unreadable). */
long count_lines(const std::string &path);

/** A CSV file as text: its first line and its other non-empty lines split
 *  at commas (a file that cannot be read gives an empty header). */
struct csv_text {
  std::string header;
  std::vector<std::vector<std::string>> rows;
};
csv_text read_csv_text(const std::string &path);

/** The number a whole CSV cell spells (a test assertion fails otherwise). */
double cell_number(const std::string &cell);

} // namespace tdvt

#endif /* TDVT_PROGRAM_H */
