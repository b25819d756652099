#include "resotherm/io/csv_reader.hpp"

#include <gtest/gtest.h>

#include "resotherm/io/data_error.hpp"
#include "support/cli.hpp"

namespace {

using resotherm::io::CsvReader;
using resotherm::io::DataError;
using resotherm::test::scratch_dir;
using resotherm::test::write_file;

std::string error_of(const std::string& text, const char* col = "b") {
  auto p = scratch_dir() / "in.csv";
  write_file(p, text);
  try {
    CsvReader r(p.string());
    auto i = r.column(col);
    while (r.next()) (void)r.number(i);
  } catch (const DataError& e) {
    return std::string(e.what()).substr(p.string().size());
  }
  return "no error";
}

TEST(CsvReader, ReadsColumnsByNameSkippingCommentsAndCrlf) {
  auto p = scratch_dir() / "in.csv";
  write_file(p, "# a comment\r\n#another\r\na,b\r\n1,2.5\r\n\r\n# mid\n3,-4e-3\n5,6");
  CsvReader r(p.string());
  ASSERT_EQ(r.header().size(), 2u);
  const auto b = r.column("b");
  std::vector<double> got;
  std::vector<std::size_t> lines;
  while (r.next()) {
    got.push_back(r.number(b));
    lines.push_back(r.line_number());
  }
  EXPECT_EQ(got, (std::vector<double>{2.5, -4e-3, 6}));
  EXPECT_EQ(lines, (std::vector<std::size_t>{4, 7, 8}));
}

TEST(CsvReader, KeepsTheRawLineForPassThrough) {
  auto p = scratch_dir() / "in.csv";
  write_file(p, "a,b\r\n0.10000000000000001, 2\n");
  CsvReader r(p.string());
  ASSERT_TRUE(r.next());
  EXPECT_EQ(r.line(), "0.10000000000000001, 2");
  EXPECT_EQ(r.number(1), 2.0);  // blanks around a cell are allowed
}

TEST(CsvReader, LinesLongerThanTheBufferAndManyRows) {
  auto p = scratch_dir() / "in.csv";
  std::string text = "x," + std::string(3 << 20, 'n') + "\n";
  for (int i = 0; i < 100000; ++i) text += std::to_string(i) + ",0\n";
  write_file(p, text);
  CsvReader r(p.string());
  const auto x = r.column("x");
  double sum = 0;
  while (r.next()) sum += r.number(x);
  EXPECT_EQ(sum, 99999.0 * 100000.0 / 2);
}

TEST(CsvReader, EveryBadCellNamesLineAndColumn) {
  EXPECT_EQ(error_of("a,b\n1,2\n3,x\n"), ":3:3: column 'b': 'x' is not a number");
  EXPECT_EQ(error_of("a,b\n1,\n"), ":2:3: column 'b': cell is empty");
  EXPECT_EQ(error_of("a,b\n1,nan\n"), ":2:3: column 'b': 'nan' is NaN");
  EXPECT_EQ(error_of("a,b\n1,-inf\n"), ":2:3: column 'b': '-inf' is infinite");
  EXPECT_EQ(error_of("a,b\n1,1e999\n"), ":2:3: column 'b': '1e999' is out of the range of a double");
  EXPECT_EQ(error_of("a,b\n1,2\n3\n"), ":3:2: row has 1 cell, the header has 2");  // where b would start
  EXPECT_EQ(error_of("a,b\n1,2,3\n"), ":2:5: row has 3 cells, the header has 2");  // at the extra cell
  // A record with a line break inside quotes: the physical line and column.
  EXPECT_EQ(error_of("a,b,c\n1,2,\"x\ny\",3\n", "a"), ":3:4: row has 4 cells, the header has 3");
  EXPECT_EQ(error_of("a,b,c\n\"x\r\ny\",z,w\n", "c"), ":3:6: column 'c': 'w' is not a number");
  EXPECT_EQ(error_of("a,b\n1,2\n", "c"), ": no column 'c' (columns: a, b)");
  EXPECT_EQ(error_of(""), ": empty file: no header row");
  EXPECT_EQ(error_of("# only comments\n"), ": empty file: no header row");
  EXPECT_EQ(error_of(std::string("a,b\n1,\0\x01\x02", 9)), ":2: binary data (NUL byte): not a CSV text file");
  EXPECT_EQ(error_of("a,a\n"), ":1:3: column 'a': duplicate column name");
  // Wide headers are checked by hash (pairwise, 160 000 columns took 15 s).
  std::string wide = "a";
  for (int i = 0; i < 200000; ++i) wide += ",c" + std::to_string(i);
  const std::size_t col = wide.size() + 2;
  EXPECT_EQ(error_of(wide + ",c7\n"), ":1:" + std::to_string(col) + ": column 'c7': duplicate column name");
}

TEST(CsvReader, MissingFileIsAnError) {
  EXPECT_THROW(CsvReader("/nonexistent/dir/x.csv"), DataError);
}

// A bad cell is bad data; a delimiter option that is none of the four is a
// request that cannot be met (the command's exit 2, not 1).
TEST(CsvReader, TellsBadDataFromABadOption) {
  EXPECT_EQ(error_of("a,b\n1,2\n3,x\n"), ":3:3: column 'b': 'x' is not a number");
  EXPECT_THROW((void)resotherm::io::delimiter_option("x"), resotherm::RequestError);
  try {
    (void)resotherm::io::delimiter_option(":");
    ADD_FAILURE() << "accepted ':'";
  } catch (const resotherm::RequestError& e) {
    EXPECT_STREQ(e.what(), "--delimiter must be ',', ';', 'tab' or '|', not ':'");
  }
}

}  // namespace

// A record that never ends (/dev/zero, a binary file, a pipe without line
// ends) grew the buffer until memory ran out: past 64 MiB it is an error
// naming the line, and the lines before it were read.
TEST(CsvReader, ALineLongerThan64MiBIsAnErrorNotUnboundedMemory) {
  EXPECT_EQ(error_of("a,b\n1,2\n" + std::string((std::size_t{64} << 20) + 10, '7')),
            ":3:1: a line longer than 64 MiB: not a CSV log");
  EXPECT_EQ(error_of(std::string((std::size_t{64} << 20) + 10, 'a')), ":1:1: a line longer than 64 MiB: not a CSV log");
  // 60 MiB is long, but a line.
  EXPECT_EQ(error_of("a,b\n1," + std::string(std::size_t{60} << 20, '7') + "\n", "a"), "no error");
}
