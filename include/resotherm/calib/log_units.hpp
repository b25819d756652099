#pragma once
// Units of a log's columns (--time-unit, --freq-unit, --temp-unit;
// the rate units are core/rate_unit.hpp's), so that logs need no editing. Each converts a column in place
// to the unit calibration works in (s, Hz, °C) or names the rate unit the
// model records; the rate itself stays in the log's unit (the model's
// coefficients are in that unit, and "units.rate" says which).
// Header-only; names are matched exactly (as the CLI documents them).
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace resotherm::calib {

struct LinearUnit {
  double scale = 1.0;   // value_in_base = value·scale + offset
  double offset = 0.0;
};

// s | ms | us → seconds.
inline std::optional<LinearUnit> time_unit(std::string_view u) {
  if (u == "s") return LinearUnit{1.0, 0.0};
  if (u == "ms") return LinearUnit{1e-3, 0.0};
  if (u == "us") return LinearUnit{1e-6, 0.0};
  return std::nullopt;
}
// Hz | kHz → Hz.
inline std::optional<LinearUnit> freq_unit(std::string_view u) {
  if (u == "Hz") return LinearUnit{1.0, 0.0};
  if (u == "kHz") return LinearUnit{1e3, 0.0};
  return std::nullopt;
}
// C | K → °C.
inline std::optional<LinearUnit> temp_unit(std::string_view u) {
  if (u == "C") return LinearUnit{1.0, 0.0};
  if (u == "K") return LinearUnit{1.0, -273.15};
  return std::nullopt;
}
inline void convert(std::span<double> column, const LinearUnit& u) noexcept {
  if (u.scale == 1.0 && u.offset == 0.0) return;
  for (double& v : column) v = v * u.scale + u.offset;
}

}  // namespace resotherm::calib
