#include "resotherm/io/csv_fields.hpp"

namespace resotherm::io {

CsvFieldSplit split_csv_fields(std::string_view line, char delimiter) {
  CsvFieldSplit out;
  const std::size_t n = line.size();
  std::size_t i = 0;
  for (;;) {
    CsvField f{i, i, i, false};
    if (i < n && line[i] == '"') {
      f.quoted = true;
      f.begin = ++i;
      for (;; ++i) {
        if (i >= n) {
          out.problem = CsvFieldProblem::unclosed_quote;
          out.problem_at = f.pos;
          return out;
        }
        if (line[i] != '"') continue;
        if (i + 1 < n && line[i + 1] == '"') {
          ++i;
          continue;
        }
        break;
      }
      f.end = i++;
      while (i < n && line[i] != delimiter && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i < n && line[i] != delimiter) {
        out.problem = CsvFieldProblem::text_after_quote;
        out.problem_at = i;
        return out;
      }
    } else {
      const std::size_t at = line.find(delimiter, i);
      i = at == std::string_view::npos ? n : at;
      f.end = i;
    }
    out.fields.push_back(f);
    if (i >= n) return out;
    ++i;  // the delimiter
  }
}

void append_field_text(std::string& out, std::string_view line, const CsvField& field) {
  for (std::size_t c = field.begin; c < field.end; ++c) {
    out += line[c];
    if (field.quoted && line[c] == '"') ++c;  // "" is one quote
  }
}

}  // namespace resotherm::io
