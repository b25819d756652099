#include "resotherm/io/csv_fields.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace resotherm::io {
namespace {

std::vector<std::string> texts(std::string_view line, char delimiter = ',') {
  const CsvFieldSplit s = split_csv_fields(line, delimiter);
  EXPECT_EQ(s.problem, CsvFieldProblem::none) << line;
  std::vector<std::string> out;
  for (const CsvField& f : s.fields) append_field_text(out.emplace_back(), line, f);
  return out;
}

TEST(CsvFields, PlainFieldsSplitAtEveryDelimiterEmptyOnesKept) {
  EXPECT_EQ(texts("a,b,,c,"), (std::vector<std::string>{"a", "b", "", "c", ""}));
  EXPECT_EQ(texts(""), (std::vector<std::string>{""}));
  EXPECT_EQ(texts("t;rate", ';'), (std::vector<std::string>{"t", "rate"}));
}

TEST(CsvFields, AQuotedFieldHoldsDelimitersAndDoubledQuotes) {
  EXPECT_EQ(texts(R"("g1,g2",x,"say ""hi""")"), (std::vector<std::string>{"g1,g2", "x", R"(say "hi")"}));
  // A quote inside an unquoted field is text; blanks may follow a closing quote.
  EXPECT_EQ(texts(R"(a"b,"c"  ,d)"), (std::vector<std::string>{R"(a"b)", "c", "d"}));
}

TEST(CsvFields, FieldsKnowWhereTheyStart) {
  const CsvFieldSplit s = split_csv_fields(R"(ab,"c",d)", ',');
  ASSERT_EQ(s.fields.size(), 3u);
  EXPECT_EQ(s.fields[1].pos, 3u);
  EXPECT_TRUE(s.fields[1].quoted);
  EXPECT_EQ(s.fields[2].pos, 7u);
}

TEST(CsvFields, AnUnclosedQuoteOrTextAfterAClosingOneIsNamedWithItsOffset) {
  const CsvFieldSplit open = split_csv_fields(R"(a,"b,c)", ',');
  EXPECT_EQ(open.problem, CsvFieldProblem::unclosed_quote);
  EXPECT_EQ(open.problem_at, 2u);
  const CsvFieldSplit after = split_csv_fields(R"(a,"b" x,c)", ',');
  EXPECT_EQ(after.problem, CsvFieldProblem::text_after_quote);
  EXPECT_EQ(after.problem_at, 6u);
  EXPECT_EQ(after.fields.size(), 1u);
}

}  // namespace
}  // namespace resotherm::io
