#pragma once
// A header's names for a "no column" message: each printable() to 64 bytes
// and at most 32 of them, so a 100 MB or multi-line name cannot make the
// message 100 MB or several lines.
#include <string>

#include "resotherm/io/data_error.hpp"

namespace resotherm::io {

template <typename Names>
std::string column_list(const Names& names) {
  std::string out;
  std::size_t n = 0;
  for (const auto& h : names) {
    if (n++ == 32) return out + ", ...";
    out += (out.empty() ? "" : ", ") + printable(h, 64);
  }
  return out;
}

}  // namespace resotherm::io
