// CSV tables read by column name (tdv_table.h): quoted fields, comment
// lines, numbers on request, and every error with its file:line.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <memory>
#include <string>

extern "C" {
#include "tdv/tdv_table.h"
}

#include "scratch.h"

namespace {

struct table_free {
  void operator()(tdv_table *t) const { tdv_table_free(t); }
};
using table_ptr = std::unique_ptr<tdv_table, table_free>;

std::string write(const std::string &name, const std::string &text) {
  const std::string path = tdvt::scratch(name);
  std::ofstream(path) << text;
  return path;
}

} // namespace

TEST_CASE("table: names, quoted fields, comments, numbers", "[unit][table]") {
  tdv_err err{};
  const std::string path = write("ok.csv", "# a comment\nt,name,v\n0,\"a, \"\"b\"\"\",1.5\n"
                                           "# between rows\n0.5,plain,-2e-3\r\n1,,inf\n");
  table_ptr t(tdv_table_load(path.c_str(), &err));
  REQUIRE(t);
  CHECK(tdv_table_rows(t.get()) == 3);
  CHECK(tdv_table_cols(t.get()) == 3);
  CHECK(tdv_table_col(t.get(), "name") == 1);
  CHECK(tdv_table_col(t.get(), "nope") == -1);
  CHECK(std::string(tdv_table_text(t.get(), 0, 1)) == "a, \"b\"");
  CHECK(std::string(tdv_table_text(t.get(), 1, 1)) == "plain");
  double v = 0;
  REQUIRE(tdv_table_num(t.get(), 1, 2, &v, &err) == TDV_OK);
  CHECK(v == -2e-3);
  double col[3];
  REQUIRE(tdv_table_column(t.get(), "t", col, &err) == TDV_OK);
  CHECK(col[0] == 0.0);
  CHECK(col[1] == 0.5);
  CHECK(col[2] == 1.0);
  // A text, an empty field and a non-finite number are not numbers; the
  // message names the file's line (comments counted) and the column.
  CHECK(tdv_table_num(t.get(), 0, 1, &v, &err) == TDV_EPARSE);
  CHECK(std::string(err.msg).find(path + ":3: column 'name'") != std::string::npos);
  CHECK(tdv_table_num(t.get(), 2, 1, &v, &err) == TDV_EPARSE);
  CHECK(tdv_table_num(t.get(), 2, 2, &v, &err) == TDV_EPARSE);
  CHECK(std::string(err.msg).find(":6: column 'v'") != std::string::npos);
  CHECK(tdv_table_column(t.get(), "w", col, &err) == TDV_EPARSE);
  CHECK(std::string(err.msg).find("no column 'w'") != std::string::npos);
  CHECK(tdv_table_num(t.get(), 3, 0, &v, &err) == TDV_EINVAL);
}

TEST_CASE("table: a header alone is a table of no rows; bad files fail", "[unit][table]") {
  tdv_err err{};
  table_ptr t(tdv_table_load(write("header.csv", "a,b\n").c_str(), &err));
  REQUIRE(t);
  CHECK(tdv_table_rows(t.get()) == 0);
  CHECK(tdv_table_cols(t.get()) == 2);
  const std::string shorter = write("short.csv", "a,b\n1,2\n3\n");
  t.reset(tdv_table_load(shorter.c_str(), &err));
  CHECK(!t);
  CHECK(err.code == TDV_EPARSE);
  CHECK(std::string(err.msg).find(shorter + ":3: 1 fields, the header has 2") != std::string::npos);
  const std::string quote = write("quote.csv", "a,b\n1,\"2\n");
  t.reset(tdv_table_load(quote.c_str(), &err));
  CHECK(!t);
  CHECK(std::string(err.msg).find(quote + ":2: unclosed quote") != std::string::npos);
  t.reset(tdv_table_load(write("empty.csv", "# only a comment\n").c_str(), &err));
  CHECK(!t);
  CHECK(std::string(err.msg).find("no header") != std::string::npos);
  t.reset(tdv_table_load(tdvt::scratch("missing.csv").c_str(), &err));
  CHECK(!t);
  CHECK(err.code == TDV_EIO);
  CHECK(std::string(err.msg).find("No such file") != std::string::npos);
}

TEST_CASE("table: a file larger than the first buffer is read whole", "[unit][table]") {
  std::string text = "i,sq\n";
  for (int i = 0; i < 20000; i++) text += std::to_string(i) + "," + std::to_string(i * i) + "\n";
  tdv_err err{};
  table_ptr t(tdv_table_load(write("big.csv", text).c_str(), &err));
  REQUIRE(t);
  REQUIRE(tdv_table_rows(t.get()) == 20000);
  double v = 0;
  REQUIRE(tdv_table_num(t.get(), 19999, 1, &v, &err) == TDV_OK);
  CHECK(v == 19999.0 * 19999.0);
}
