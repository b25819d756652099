#pragma once
// Acceptance limits for a report: the verdict per quantity (pass, fail, or
// not measured when the report has no value for it) against the limits of a
// file io::read_limits read (io/limits_file.hpp). The names a report knows
// are its business (workflow::limit_quantities()); here only the comparison.
#include <optional>
#include <string>

#include "resotherm/io/limits_file.hpp"

namespace resotherm::report {

struct Verdict {
  enum class Status { pass, fail, not_measured };
  std::string quantity;
  Status status = Status::not_measured;
  std::string line;  // "bias_stability_after = 1.02 °/h ≤ 2 °/h"
};

// "PASS", "FAIL" or "NOT MEASURED".
const char* status_word(Verdict::Status status) noexcept;

// value absent: not measured. The line names the value, the bound(s) and the unit.
Verdict judge(const io::Limit& limit, std::optional<double> value, const std::string& unit);

}  // namespace resotherm::report
