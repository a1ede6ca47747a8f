// program.cpp -- see program.h.
#include "program.h"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace tdvt {

std::string slurp(const std::string &path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

run_result run_binary(const std::string &binary, const std::string &args,
                      const std::string &dir) {
  std::filesystem::create_directories(dir);
  std::string out = dir + "/stdout.txt", err = dir + "/stderr.txt";
  std::string cmd = "'" + binary + "' " + args + " >'" + out + "' 2>'" + err + "'";
  int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(out), slurp(err)};
}

run_result run_tdv(const std::string &args, const std::string &dir) {
  return run_binary(TDV_BINARY, args, dir);
}

} // namespace tdvt
