// test_cli.cpp -- the habits of the tdv command line: --help and COMMAND
// --help print usage on stdout and exit 0 for every command, --version
// prints the version and the revision, an unknown option or command exits
// 2, and the usage text is the README's command table line for line.  Also
// the revision rule of `tdv bench`: results of uncommitted sources are
// refused, or marked.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern "C" {
#include "bench_report.h"
#include "tdv/tdv_version.h"
}
#include "program.h"
#include "scratch.h"

namespace {

const std::vector<std::string> commands = {"run", "meanfield", "check", "kite",
                                           "ltc", "case",      "bench"};

tdvt::run_result tdv(const std::string &args) {
  return tdvt::run_tdv(args, tdvt::scratch("io"));
}

std::vector<std::string> lines_of(const std::string &text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

} // namespace

TEST_CASE("tdv --help and tdv COMMAND --help print usage and exit 0", "[regress][cli]") {
  for (const char *help : {"--help", "-h", "help"}) {
    tdvt::run_result r = tdv(help);
    CHECK(r.status == 0);
    CHECK(r.err.empty());
    CHECK(r.out.rfind("usage:\n", 0) == 0);
    for (const std::string &c : commands) CHECK(r.out.find("\n  tdv " + c + " ") != std::string::npos);
  }
  for (const std::string &c : commands) {
    INFO(c);
    for (const std::string &args : {c + " --help", c + " -h", c + " SCENE --help"}) {
      tdvt::run_result r = tdv(args);
      CHECK(r.status == 0);
      CHECK(r.out.rfind("usage:\n  tdv " + c + " ", 0) == 0);
      CHECK(r.out.find("exit status: 0 success, 1 the run failed, 2 bad usage or bad input") !=
            std::string::npos);
      // only this command's lines
      for (const std::string &other : commands)
        if (other != c) CHECK(r.out.find("tdv " + other + " ") == std::string::npos);
    }
  }
}

TEST_CASE("tdv --version prints the version and the revision", "[regress][cli]") {
  // The program and this test are linked with the same build's library.
  tdvt::run_result r = tdv("--version");
  CHECK(r.status == 0);
  CHECK(r.out == std::string("tdv ") + tdv_version() + " (revision " + tdv_revision() + ")\n");
  CHECK(std::string(tdv_version()) == "0.1.0"); // CMakeLists.txt project(VERSION)
  CHECK(std::string(tdv_revision()).size() >= 7);
}

TEST_CASE("an unknown option or command exits 2 with the usage", "[regress][cli]") {
  for (const std::string &c : commands) {
    INFO(c);
    tdvt::run_result r = tdv(c + " --bogus");
    CHECK(r.status == 2);
    CHECK(r.err.find("usage:") != std::string::npos);
    CHECK(r.out.empty());
  }
  tdvt::run_result r = tdv("--bogus");
  CHECK(r.status == 2);
  CHECK(r.err.find("tdv: unknown command '--bogus'") != std::string::npos);
  CHECK(tdv("").status == 2);
}

TEST_CASE("the usage text is the README's command table", "[regress][cli]") {
  // README.md "## The command line": the first code block after the
  // heading holds the same lines as the usage text, without its two-blank
  // indent, its "usage:" head and the exit-status line (the README says
  // that in prose below the block).
  std::ifstream in(std::string(TDV_SOURCE_DIR) + "/README.md");
  std::vector<std::string> block;
  std::string line;
  bool heading = false, inside = false;
  while (std::getline(in, line)) {
    if (line == "## The command line") heading = true;
    else if (heading && !inside && line == "```") inside = true;
    else if (inside && line == "```") break;
    else if (inside) block.push_back(line);
  }
  REQUIRE(block.size() > 5);
  std::vector<std::string> usage = lines_of(tdv("--help").out);
  REQUIRE(usage.size() == block.size() + 2);
  CHECK(usage.front() == "usage:");
  CHECK(usage.back().rfind("exit status:", 0) == 0);
  for (size_t i = 0; i < block.size(); i++) CHECK("  " + block[i] == usage[i + 1]);
}

TEST_CASE("tdv bench refuses or marks results of uncommitted sources", "[regress][cli][bench]") {
  CHECK(tdv_bench_revision_committed("12ef33d599b8") == 1);
  CHECK(tdv_bench_revision_committed("v0.1-3-g12ef33d599b8") == 1);
  CHECK(tdv_bench_revision_committed("12ef33d599b8-dirty") == 0);
  CHECK(tdv_bench_revision_committed("unknown") == 0);
  CHECK(tdv_bench_revision_committed("") == 0);

  // RESULTS.md names its revision; a dirty one opens with the warning.
  const std::string dir = tdvt::scratch("bench");
  std::filesystem::create_directories(dir);
  for (const char *rev : {"12ef33d599b8", "12ef33d599b8-dirty"}) {
    REQUIRE(tdv_bench_report(dir.c_str(), rev) == 0);
    const std::string md = tdvt::slurp(dir + "/RESULTS.md");
    CHECK(md.find(std::string("at revision `") + rev + "`") != std::string::npos);
    const bool warned = md.find("**NOT REPRODUCIBLE: written by a build of uncommitted sources "
                                "(revision `12ef33d599b8-dirty`)") != std::string::npos;
    CHECK(warned == !tdv_bench_revision_committed(rev));
  }

  // The program itself: a build of uncommitted sources refuses a full run
  // (before running anything) unless --allow-dirty.  A clean build would
  // run the whole benchmark, which belongs in `tdv bench`, not here.
  if (!tdv_bench_revision_committed(tdv_revision())) {
    tdvt::run_result r = tdv("bench --out " + dir + "/refused");
    CHECK(r.status == 2);
    CHECK(r.err.find("not of a commit") != std::string::npos);
    CHECK(!std::filesystem::exists(dir + "/refused"));
  }
}
