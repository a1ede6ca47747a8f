// program.cpp -- see program.h.
#include "program.h"

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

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

int start_tdv(const std::vector<std::string> &args, const std::string &dir) {
  std::filesystem::create_directories(dir);
  const std::string out = dir + "/stdout.txt", err = dir + "/stderr.txt";
  std::vector<char *> argv;
  argv.push_back(const_cast<char *>(TDV_BINARY));
  for (const std::string &a : args) argv.push_back(const_cast<char *>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid != 0) return pid > 0 ? (int)pid : -1;
  const int fo = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int fe = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fo < 0 || fe < 0 || dup2(fo, 1) < 0 || dup2(fe, 2) < 0) _exit(127);
  execv(TDV_BINARY, argv.data());
  _exit(127);
}

int wait_exit(int pid) {
  int rc = 0;
  if (waitpid((pid_t)pid, &rc, 0) != (pid_t)pid) return -1;
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

long count_lines(const std::string &path) {
  const std::string text = slurp(path);
  long n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

double cell_number(const std::string &cell) {
  char *end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  REQUIRE(end != cell.c_str());
  REQUIRE(*end == '\0');
  return v;
}

csv_text read_csv_text(const std::string &path) {
  csv_text c;
  std::ifstream in(path);
  std::string line;
  std::getline(in, c.header);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    c.rows.push_back(cells);
  }
  return c;
}

} // namespace tdvt
