#include "resotherm/workflow/column_names.hpp"

#include <algorithm>
#include <fmt/core.h>

#include "resotherm/io/blanks.hpp"
#include "resotherm/io/csv_fields.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/workflow/request_error.hpp"

namespace resotherm::workflow {

std::vector<std::string> column_names(std::string_view text, std::string_view option) {
  const std::string opt(option);
  const io::CsvFieldSplit split = io::split_csv_fields(text, ',');
  if (split.problem == io::CsvFieldProblem::unclosed_quote)
    throw RequestError(fmt::format("{}: a quoted name without its closing quote", opt));
  if (split.problem == io::CsvFieldProblem::text_after_quote)
    throw RequestError(fmt::format("{}: text after a closing quote", opt));
  std::vector<std::string> names(split.fields.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    io::append_field_text(names[i], text, split.fields[i]);
    // Blanks around a name are trimmed, quoted or not, as CsvReader does a header's.
    names[i] = std::string(io::trim_blanks(names[i]));
  }
  if (std::count(names.begin(), names.end(), ""))
    throw RequestError(fmt::format("{}: an empty column name in '{}'", opt, io::printable(text, 200)));
  return names;
}

void refuse_repeated_names(const std::vector<std::string>& names, std::string_view option) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(i), names[i]) !=
        names.begin() + static_cast<std::ptrdiff_t>(i))
      throw RequestError(fmt::format("{}: column '{}' named twice", option, io::printable(names[i], 64)));
}

}  // namespace resotherm::workflow
