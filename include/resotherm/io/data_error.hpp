#pragma once
// The one error type of the data layer: bad input or a failed write. Its
// message is a single line that names the file and, where a row is at fault,
// "file:line:column: ...". The app prints it and exits with status 1.
#include <stdexcept>
#include <string>
#include <string_view>

#include "resotherm/text/escape.hpp"

namespace resotherm::io {

class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A path as messages name it: "-" is "<stdin>".
inline std::string shown_path(const std::string& path) { return path == "-" ? "<stdin>" : path; }

// A cell's text as an error message may show it: at most `max` bytes,
// through text::terminal (control characters and bytes that are not UTF-8
// as '?'), so the message stays one printable line.
inline std::string printable(std::string_view text, std::size_t max = 40) {
  return text::terminal(text.substr(0, max));
}

}  // namespace resotherm::io
