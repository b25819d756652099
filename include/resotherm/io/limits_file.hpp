#pragma once
// Acceptance limits: per quantity a minimum and/or a maximum, read from a
// JSON file such as
//   {"bias_stability_after": {"max": 2.0}, "k_hz_per_c": {"min": 0.05, "max": 0.06}}
// The one reader of limits files: the unit report (report/limits.hpp judges
// a value against them) and the fleet statistics (db) read them here. The
// names a caller knows are its business; here only the file.
#include <optional>
#include <string>
#include <vector>

namespace resotherm::io {

struct Limit {
  std::string quantity;
  std::optional<double> min;  // inclusive
  std::optional<double> max;  // inclusive
  int line = 0, column = 0;   // where the quantity is named in the file (1-based; 0: unknown)
};

// The limits of FILE, in file order. io::DataError naming FILE:line:column
// for a file that is not JSON, not an object of objects, has an entry with
// neither "min" nor "max", a bound that is not a finite number, min > max,
// or a key other than min/max. Quantity names are not checked here.
std::vector<Limit> read_limits(const std::string& path);
std::vector<Limit> parse_limits(const std::string& text, const std::string& source);

}  // namespace resotherm::io
