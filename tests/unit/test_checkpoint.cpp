// The checkpoint file (tdv_checkpoint.h) and files replaced atomically
// (tdv_file.h): blocks come back bit for bit; a truncated, corrupted or
// foreign file and a mismatched block list are refused naming what is
// wrong; a write that fails or is discarded leaves the old file whole.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern "C" {
#include "tdv/tdv_checkpoint.h"
#include "tdv/tdv_file.h"
}

#include "scratch.h"

namespace {

using tdvt::scratch;

std::string slurp(const std::string &path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

} // namespace

TEST_CASE("checkpoint: blocks come back bit for bit, in order", "[unit][checkpoint]") {
  const std::string path = scratch("roundtrip");
  std::vector<double> x = {0.1, -0.0, 1e-310, INFINITY, 3.0};
  int64_t step = 123456789012LL;
  char text[] = "scene text\nwith a line\n";
  tdv_checkpoint_item items[3] = {
      {"scene", text, sizeof text}, {"x", x.data(), x.size() * sizeof(double)}, {"step", &step, sizeof step}};
  tdv_err err{};
  REQUIRE(tdv_checkpoint_write(path.c_str(), "rev-1", items, 3, &err) == TDV_OK);
  // The header says what the file holds.
  CHECK(slurp(path).rfind("tdv checkpoint 1\nrevision rev-1\nitems 3\nscene 24\n", 0) == 0);
  tdv_checkpoint *c = tdv_checkpoint_open(path.c_str(), &err);
  REQUIRE(c);
  CHECK(std::string(tdv_checkpoint_revision(c)) == "rev-1");
  size_t bytes = 0;
  CHECK(tdv_checkpoint_find(c, "x", &bytes) != nullptr);
  CHECK(bytes == 40);
  CHECK(tdv_checkpoint_find(c, "nothing", &bytes) == nullptr);
  std::vector<double> y(5);
  int64_t step2 = 0;
  char text2[sizeof text];
  tdv_checkpoint_item back[3] = {
      {"scene", text2, sizeof text2}, {"x", y.data(), y.size() * sizeof(double)}, {"step", &step2, sizeof step2}};
  REQUIRE(tdv_checkpoint_fill(c, back, 3, &err) == TDV_OK);
  CHECK(std::memcmp(x.data(), y.data(), 40) == 0); // -0.0 and the subnormal included
  CHECK(std::signbit(y[1]));
  CHECK(step2 == step);
  CHECK(std::string(text2) == text);
  SECTION("a list other than the file's is refused, naming the block") {
    tdv_checkpoint_item shorter[2] = {back[0], back[1]};
    CHECK(tdv_checkpoint_fill(c, shorter, 2, &err) == TDV_EPARSE);
    CHECK(std::string(err.msg).find("'step'") != std::string::npos);
    tdv_checkpoint_item longer[4] = {back[0], back[1], back[2], {"more", &step2, sizeof step2}};
    CHECK(tdv_checkpoint_fill(c, longer, 4, &err) == TDV_EPARSE);
    CHECK(std::string(err.msg).find("no item 'more'") != std::string::npos);
    tdv_checkpoint_item wrong[3] = {back[0], {"x", y.data(), 32}, back[2]};
    CHECK(tdv_checkpoint_fill(c, wrong, 3, &err) == TDV_EPARSE);
    CHECK(std::string(err.msg).find("'x' holds 40 bytes, the run needs 32") != std::string::npos);
    tdv_checkpoint_item renamed[3] = {back[0], {"y", y.data(), 40}, back[2]};
    CHECK(tdv_checkpoint_fill(c, renamed, 3, &err) == TDV_EPARSE);
  }
  tdv_checkpoint_close(c);
  tdv_checkpoint_close(nullptr);
}

TEST_CASE("checkpoint: truncated, corrupted or foreign files are TDV_EPARSE, no file TDV_EIO",
          "[unit][checkpoint]") {
  const std::string path = scratch("damaged");
  double v[4] = {1, 2, 3, 4};
  tdv_checkpoint_item items[1] = {{"v", v, sizeof v}};
  tdv_err err{};
  REQUIRE(tdv_checkpoint_write(path.c_str(), "rev", items, 1, &err) == TDV_OK);
  const std::string good = slurp(path);
  auto open_text = [&](const std::string &text) {
    std::ofstream(path, std::ios::binary) << text;
    tdv_checkpoint *c = tdv_checkpoint_open(path.c_str(), &err);
    tdv_checkpoint_close(c);
    return c != nullptr;
  };
  for (size_t cut : {size_t(0), size_t(10), good.size() / 2, good.size() - 1}) {
    INFO("cut at " << cut);
    CHECK(!open_text(good.substr(0, cut)));
    CHECK(err.code == TDV_EPARSE);
  }
  for (size_t at : {size_t(3), size_t(40), good.size() - 30}) {
    std::string bad = good;
    bad[at] ^= 0x10;
    CHECK(!open_text(bad));
    CHECK(std::string(err.msg).find("checksum") != std::string::npos);
  }
  CHECK(!open_text(good + "x"));
  CHECK(open_text(good));
  CHECK(tdv_checkpoint_open(scratch("missing").c_str(), &err) == nullptr);
  CHECK(err.code == TDV_EIO);
  // Bad arguments.
  tdv_checkpoint_item unnamed[1] = {{"two words", v, sizeof v}};
  CHECK(tdv_checkpoint_write(path.c_str(), "rev", unnamed, 1, &err) == TDV_EINVAL);
  CHECK(tdv_checkpoint_write(path.c_str(), "two\nlines", items, 1, &err) == TDV_EINVAL);
  CHECK(tdv_checkpoint_write(nullptr, "rev", items, 1, &err) == TDV_EINVAL);
  CHECK(tdv_checkpoint_write(scratch("no/such/folder/ck").c_str(), "rev", items, 1, &err) == TDV_EIO);
  CHECK(slurp(path) == good); // the failed writes left it alone
}

TEST_CASE("atomic files: the target is the old file or the new one, never a part",
          "[unit][checkpoint]") {
  const std::string path = scratch("atomic.txt");
  std::ofstream(path) << "old contents\n";
  tdv_file_atomic af;
  tdv_err err{};
  REQUIRE(tdv_file_atomic_open(&af, path.c_str(), &err) == TDV_OK);
  fputs("new contents, first half", af.fp);
  fflush(af.fp);
  CHECK(slurp(path) == "old contents\n"); // until the commit
  CHECK(access(af.tmp, F_OK) == 0);       // the temporary sits beside it
  fputs(", second half\n", af.fp);
  REQUIRE(tdv_file_atomic_commit(&af, &err) == TDV_OK);
  CHECK(slurp(path) == "new contents, first half, second half\n");
  CHECK(access(af.tmp, F_OK) != 0);
  CHECK(af.fp == nullptr);
  REQUIRE(tdv_file_atomic_open(&af, path.c_str(), &err) == TDV_OK);
  fputs("abandoned", af.fp);
  tdv_file_atomic_discard(&af);
  CHECK(slurp(path) == "new contents, first half, second half\n");
  CHECK(access(af.tmp, F_OK) != 0);
  tdv_file_atomic_discard(&af); // no-op once closed
  CHECK(tdv_file_atomic_commit(&af, &err) == TDV_EINVAL);
  CHECK(tdv_file_atomic_open(&af, scratch("no/such/folder/x").c_str(), &err) == TDV_EIO);
  CHECK(std::string(err.msg).find("cannot create") != std::string::npos);
  CHECK(tdv_file_atomic_open(&af, std::string(2000, 'a').c_str(), &err) == TDV_EINVAL);
}
