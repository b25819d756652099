#pragma once
// The data layer's name for resotherm::DataError (bad input or a failed
// write), and how its messages show paths and cells. A message is a single
// line that names the file and, where a row is at fault,
// "file:line:column: ...". The app prints it and exits with status 1.
#include <string>
#include <string_view>

#include "resotherm/error.hpp"
#include "resotherm/text/escape.hpp"

namespace resotherm::io {

using DataError = resotherm::DataError;

// A path as messages name it: "-" is "<stdin>".
inline std::string shown_path(const std::string& path) { return path == "-" ? "<stdin>" : path; }

// A cell's text as an error message may show it: at most `max` bytes,
// through text::terminal (control characters and bytes that are not UTF-8
// as '?'), so the message stays one printable line.
inline std::string printable(std::string_view text, std::size_t max = 40) {
  return text::terminal(text.substr(0, max));
}

}  // namespace resotherm::io
