// CSV as spreadsheets write it, in both readers: the streaming
// CsvReader and the fast scanner, which must give the same values.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <thread>

#include "resotherm/io/column_scan.hpp"
#include "resotherm/io/column_table.hpp"
#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/data_error.hpp"
#include "support/cli.hpp"

namespace resotherm::io {
namespace {

struct Read {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> cells;
  std::vector<std::size_t> lines;
  std::string plain;  // append_plain of header and rows
};

Read read_all(const std::string& text, CsvOptions options = {}) {
  const auto p = test::scratch_dir() / "in.csv";
  test::write_file(p, text);
  CsvReader r(p.string(), options);
  Read out;
  out.header = r.header();
  r.append_plain(out.plain);
  out.plain += '\n';
  while (r.next()) {
    std::vector<std::string> row;
    for (std::size_t i = 0; i < r.column_count(); ++i) row.emplace_back(r.cell(i));
    out.cells.push_back(row);
    out.lines.push_back(r.line_number());
    r.append_plain(out.plain);
    out.plain += '\n';
  }
  return out;
}

using Names = std::vector<std::string>;
using Rows = std::vector<std::vector<std::string>>;

TEST(SpreadsheetCsv, AByteOrderMarkIsSkipped) {
  const Read r = read_all("\xEF\xBB\xBFtime_s,x\n0,1\n");
  EXPECT_EQ(r.header, (Names{"time_s", "x"}));
}

TEST(SpreadsheetCsv, SemicolonsWithDecimalCommas) {
  const auto p = test::scratch_dir() / "in.csv";
  test::write_file(p, "time_s;x\n0;1,5\n1;-2,25e3\n");
  CsvReader r(p.string());
  EXPECT_EQ(r.delimiter(), ';');
  ASSERT_TRUE(r.next());
  EXPECT_EQ(r.number(1), 1.5);
  ASSERT_TRUE(r.next());
  EXPECT_EQ(r.number(1), -2250.0);
}

TEST(SpreadsheetCsv, TabsAreDetected) {
  const Read r = read_all("a\tb\n1\t2\n");
  EXPECT_EQ(r.header, (Names{"a", "b"}));
  EXPECT_EQ(r.cells, (Rows{{"1", "2"}}));
  EXPECT_EQ(r.plain, "a,b\n1,2\n");
}

TEST(SpreadsheetCsv, ExcelsSepLineNamesTheDelimiter) {
  const Read r = read_all("sep=;\na;b,c\n1;2\n");  // b,c is one name
  EXPECT_EQ(r.header, (Names{"a", "b,c"}));
  EXPECT_EQ(r.lines, (std::vector<std::size_t>{3}));
  EXPECT_EQ(r.plain, "a,\"b,c\"\n1,2\n");
}

TEST(SpreadsheetCsv, ADelimiterCanBeForced) {
  const Read r = read_all("a;b,c\n1;2,3\n", {.delimiter = ','});
  EXPECT_EQ(r.header, (Names{"a;b", "c"}));
}

TEST(SpreadsheetCsv, QuotedNamesAndCells) {
  const Read r = read_all("\"a,1\",b\n\"1.5\",\"say \"\"hi\"\"\"\n\"two\nlines\",3\n4,5\n");
  EXPECT_EQ(r.header, (Names{"a,1", "b"}));
  EXPECT_EQ(r.cells, (Rows{{"1.5", "say \"hi\""}, {"two\nlines", "3"}, {"4", "5"}}));
  EXPECT_EQ(r.lines, (std::vector<std::size_t>{2, 3, 5}));
  EXPECT_EQ(r.plain, "\"a,1\",b\n1.5,\"say \"\"hi\"\"\"\n\"two\nlines\",3\n4,5\n");
}

TEST(SpreadsheetCsv, AnUnclosedQuoteNamesItsLineAndColumn) {
  const auto p = test::scratch_dir() / "in.csv";
  test::write_file(p, "a,b\n1,\"2\n");
  try {
    CsvReader r(p.string());
    while (r.next()) {
    }
    ADD_FAILURE() << "no error";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find(":2:3: a quoted cell has no closing quote"), std::string::npos) << e.what();
  }
}

TEST(SpreadsheetCsv, TextAfterAClosingQuoteNamesItsLineAndColumn) {
  const auto p = test::scratch_dir() / "in.csv";
  const auto first_error = [&](const std::string& text) -> std::string {
    test::write_file(p, text);
    try {
      CsvReader r(p.string(), {.delimiter = ';'});
      while (r.next()) {
      }
    } catch (const DataError& e) {
      return e.what();
    }
    return "no error";
  };
  // Blanks may follow a closing quote (here the row then has a cell too many).
  const std::string blanks = first_error("a;b\n1;\"2\"  ;3\n");
  EXPECT_NE(blanks.find(":2:9: row has 3 cells"), std::string::npos) << blanks;
  const std::string after = first_error("a;b\n1;\"2\"  \n\"4\" x;5\n");
  EXPECT_NE(after.find(":3:5: text after the closing quote of a cell"), std::string::npos) << after;
}

TEST(SpreadsheetCsv, CrOnlyLineEnds) {
  const Read r = read_all("a,b\r1,2\r\r3,4\r");
  EXPECT_EQ(r.cells, (Rows{{"1", "2"}, {"3", "4"}}));
  EXPECT_EQ(r.lines, (std::vector<std::size_t>{2, 4}));
}

TEST(SpreadsheetCsv, DecimalCommasAreWrittenAsPlainNumbers) {
  const Read r = read_all("a;b\n1,50;\"x;y\"\n");
  EXPECT_EQ(r.plain, "a,b\n1.5,x;y\n");
}

TEST(SpreadsheetCsv, ColumnNamesForOutputAreChecked) {
  EXPECT_EQ(column_name_problem("rate_comp"), nullptr);
  for (const char* bad : {"", "a,b", "a\"b", "a\nb", "a\rb", "a;b", " a", "#a"})
    EXPECT_NE(column_name_problem(bad), nullptr) << bad;
}

// The scanner gives what the streaming reader gives, for every dialect.
TEST(SpreadsheetCsv, TheScannerReadsLikeTheStreamingReader) {
  const auto dir = test::scratch_dir();
  std::string big = "time_s,x\n";
  for (int i = 0; i < 20000; ++i) big += std::to_string(i) + "," + std::to_string(i * 0.25) + "\n";
  std::string quoted_late = big + "\"20000\",1\n";
  std::string cr_late = big + "20000,1\r20001,2\n";
  for (const std::string& text :
       {std::string("\xEF\xBB\xBFtime_s,x\n0,1\n1,2\n"), std::string("time_s;x\n0;1,5\n1;2\n"),
        std::string("sep=;\ntime_s;x\n0;1\n1;2\n"), std::string("time_s\tx\n0\t1\n1\t2\n"),
        std::string("\"time_s\",\"x\"\n\"0\",\"1\"\n1,2\n"), std::string("time_s,x\r0,1\r1,2\r"), quoted_late,
        cr_late, std::string("time_s,x\n0,\"1\n1,2\n")}) {
    const auto p = dir / "in.csv";
    test::write_file(p, text);
    std::string scan_error, stream_error;
    ScannedColumns scanned;
    ColumnTable streamed;
    try {
      ColumnScanOptions small;
      small.chunk_bytes = 64;
      scanned = scan_columns(p.string(), {"time_s", "x"}, small);
    } catch (const DataError& e) {
      scan_error = e.what();
    }
    try {
      streamed = read_columns(p.string(), {"time_s", "x"});
    } catch (const DataError& e) {
      stream_error = e.what();
    }
    EXPECT_EQ(scan_error, stream_error) << text.substr(0, 40);
    if (scan_error.empty()) {
      EXPECT_EQ(scanned.values, streamed.values) << text.substr(0, 40);
      EXPECT_GE(streamed.rows(), 2u);
    }
  }
}

// A file cut short while it is read is a DataError, never SIGBUS (the
// scanner memory-mapped it). In a child process, so that a signal shows.
TEST(SpreadsheetCsv, AFileThatShrinksWhileReadIsAnErrorNotASignal) {
  const auto dir = test::scratch_dir();
  const auto p = dir / "in.csv";
  std::string text = "time_s,x\n";
  for (int i = 0; i < 1000000; ++i) text += std::to_string(i) + ",0.125\n";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    for (int round = 0; round < 10; ++round) {
      test::write_file(p, text);
      std::atomic<bool> go{false};
      std::thread cut([&] {
        while (!go) std::this_thread::yield();
        ::truncate(p.c_str(), 100 + round * 100000);
      });
      try {
        go = true;
        ColumnScanOptions small;
        small.chunk_bytes = 4096;
        (void)scan_columns(p.string(), {"time_s", "x"}, small);
      } catch (const DataError&) {
      }
      cut.join();
    }
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
}

}  // namespace
}  // namespace resotherm::io

namespace resotherm::io {
namespace {

// The streaming reader, too: a file cut short while read is an error, not a
// shorter result.
TEST(SpreadsheetCsv, TheStreamingReaderReportsAFileThatShrank) {
  const auto p = test::scratch_dir() / "in.csv";
  std::string text = "time_s,x\n";
  for (int i = 0; i < 200000; ++i) text += std::to_string(i) + ",0.125\n";
  test::write_file(p, text);
  CsvReader r(p.string());
  ASSERT_TRUE(r.next());
  ASSERT_EQ(::truncate(p.c_str(), static_cast<off_t>(text.size() / 2)), 0);
  try {
    while (r.next()) {
    }
    ADD_FAILURE() << "no error";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("shrank while being read"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace resotherm::io
