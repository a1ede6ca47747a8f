// scratch.cpp -- see scratch.h.
#include "scratch.h"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace tdvt {

namespace {

std::filesystem::path &root() {
  static std::filesystem::path path;
  return path;
}

void remove_root() {
  std::error_code ignored;
  std::filesystem::remove_all(root(), ignored);
}

bool is_shell_safe(const std::string &name) {
  if (name.empty()) return false;
  for (char c : name)
    if (!(std::isalnum((unsigned char)c) || c == '_' || c == '-' || c == '.' || c == '/'))
      return false;
  return true;
}

} // namespace

std::string scratch(const std::string &name) {
  REQUIRE(is_shell_safe(name));
  if (root().empty()) {
    const char *tmp = std::getenv("TMPDIR");
    root() = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") /
             ("tdv_test." + std::to_string((long)getpid()));
    std::filesystem::remove_all(root()); // a folder left by an earlier process of this pid
    std::filesystem::create_directories(root());
    if (!std::getenv("TDV_KEEP_SCRATCH")) std::atexit(remove_root);
  }
  return (root() / name).string();
}

std::string scratch_dir(const std::string &name) {
  const std::string path = scratch(name);
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  return path;
}

} // namespace tdvt
