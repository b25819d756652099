#pragma once
// One CSV line's fields (RFC 4180): a field that starts with '"' runs to the
// matching '"', with "" for a quote, and only blanks may follow it before the
// delimiter. The reader splits rows with it, and options that name columns
// (`hat --cols`) split their text with it, so any header name can be named.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace resotherm::io {

struct CsvField {
  std::size_t pos = 0;               // byte offset of the field in the line
  std::size_t begin = 0, end = 0;    // its text, [begin, end), quotes excluded
  bool quoted = false;
};

enum class CsvFieldProblem { none, unclosed_quote, text_after_quote };

struct CsvFieldSplit {
  std::vector<CsvField> fields;  // on a problem: the fields before it
  CsvFieldProblem problem = CsvFieldProblem::none;
  std::size_t problem_at = 0;  // byte offset: the opening quote, or the text after the closing one
};

CsvFieldSplit split_csv_fields(std::string_view line, char delimiter);

// Appends a field's text to out, "" read as one quote.
void append_field_text(std::string& out, std::string_view line, const CsvField& field);

}  // namespace resotherm::io
