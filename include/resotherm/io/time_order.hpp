#pragma once
// The one "time increases" rule of every reader (docs/cli-contract.md): each time cell
// strictly above the one before, else the reader fails at that cell with
// "time does not increase (T after PREVIOUS)".
#include <cmath>
#include <cstddef>
#include <fmt/core.h>

#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/number_text.hpp"

namespace resotherm::io {

class TimeOrder {
 public:
  // Checks the time cell `t` of the reader's current row (column `index`):
  // a CsvReader, or a reader of rows in memory that fails as it does.
  template <class Reader>
  void check(const Reader& reader, std::size_t index, double t) {
    if (!(t > last_s_))
      reader.fail(index, fmt::format("time does not increase ({} after {})", format_number(t), format_number(last_s_)));
    last_s_ = t;
  }
  // The time cell `t` equals the one before (a logger's clock resolution).
  bool repeats(double t) const noexcept { return t == last_s_; }

 private:
  double last_s_ = -INFINITY;
};

}  // namespace resotherm::io
