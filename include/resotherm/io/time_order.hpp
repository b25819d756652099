#pragma once
// The one "time increases" rule of every reader (docs/cli-contract.md): each time cell
// strictly above the one before, else the reader fails at that cell with
// "time does not increase (T after PREVIOUS)".
#include <cmath>
#include <cstddef>

#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/number_text.hpp"

namespace resotherm::io {

class TimeOrder {
 public:
  // Checks the time cell `t` of the reader's current row (column `index`).
  void check(const CsvReader& reader, std::size_t index, double t) {
    if (!(t > last_s_))
      reader.fail(index, "time does not increase (" + format_number(t) + " after " + format_number(last_s_) + ")");
    last_s_ = t;
  }
  // The time cell `t` equals the one before (a logger's clock resolution).
  bool repeats(double t) const noexcept { return t == last_s_; }

 private:
  double last_s_ = -INFINITY;
};

}  // namespace resotherm::io
