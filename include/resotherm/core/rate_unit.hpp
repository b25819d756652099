#pragma once
// The rate units gyro logs come in, one table for the whole project: the
// column-name suffix that names each (rate_dph), its symbol, and its size in
// rad/s for conversions (PX4/ArduPilot work in rad/s). Header-only,
// constexpr, no allocation.
#include <string_view>

namespace resotherm::core {

enum class RateUnit { unknown, deg_per_h, deg_per_s, mdeg_per_s, rad_per_s };

struct RateUnitInfo {
  RateUnit unit;
  std::string_view suffix;  // as in a column name: rate_<suffix>
  std::string_view symbol;  // as printed
  double rad_per_s;         // one of this unit in rad/s
};

inline constexpr double pi = 3.14159265358979323846;

inline constexpr RateUnitInfo rate_units[] = {
    {RateUnit::deg_per_h, "dph", "°/h", pi / 180.0 / 3600.0},
    {RateUnit::deg_per_s, "dps", "°/s", pi / 180.0},
    {RateUnit::mdeg_per_s, "mdps", "m°/s", pi / 180.0 / 1000.0},
    {RateUnit::rad_per_s, "radps", "rad/s", 1.0},
};

// The unit a suffix names (dph, dps, mdps, radps); unknown otherwise.
constexpr RateUnit rate_unit_from_suffix(std::string_view suffix) noexcept {
  for (const auto& u : rate_units)
    if (u.suffix == suffix) return u.unit;
  return RateUnit::unknown;
}

// The unit a column name ends in: rate_dph → deg_per_h; gyro_x_rad_s →
// rad_per_s; rate_comp → unknown (its suffix says nothing of the unit).
constexpr RateUnit rate_unit_of_column(std::string_view column) noexcept {
  if (column.size() > 6 && column.substr(column.size() - 6) == "_rad_s") return RateUnit::rad_per_s;
  const auto us = column.rfind('_');
  return us == std::string_view::npos ? RateUnit::unknown : rate_unit_from_suffix(column.substr(us + 1));
}

constexpr const RateUnitInfo* info(RateUnit unit) noexcept {
  for (const auto& u : rate_units)
    if (u.unit == unit) return &u;
  return nullptr;
}

// "°/h" and the like; empty for unknown.
constexpr std::string_view symbol(RateUnit unit) noexcept { return info(unit) ? info(unit)->symbol : ""; }
// "dph" and the like; empty for unknown.
constexpr std::string_view suffix(RateUnit unit) noexcept { return info(unit) ? info(unit)->suffix : ""; }

// value·factor converts a rate from one unit to the other; 0 if either is unknown.
constexpr double conversion_factor(RateUnit from, RateUnit to) noexcept {
  return info(from) && info(to) ? info(from)->rad_per_s / info(to)->rad_per_s : 0.0;
}

}  // namespace resotherm::core
