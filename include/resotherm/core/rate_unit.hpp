#pragma once
// The rate units gyro logs come in, one table for the whole project: the
// canonical column-name suffix of each (rate_dph), its symbol, its size in
// rad/s for conversions (PX4/ArduPilot work in rad/s), and every spelling a
// column name or an option may use for it. Header-only, constexpr, no
// allocation.
#include <string_view>

namespace resotherm::core {

enum class RateUnit { unknown, deg_per_h, deg_per_s, mdeg_per_s, rad_per_s };

struct RateUnitInfo {
  RateUnit unit;
  std::string_view suffix;  // canonical, as in a column name: rate_<suffix>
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

struct RateUnitSpelling {
  RateUnit unit;
  std::string_view name;
};

// Every name a unit goes by: the suffixes loggers write after the last '_'
// of a column name (gx_rads, gyro_dps; "rad_s", "deg_s", "deg_h" span two
// parts of the name), and the unit as an option spells it (rad/s, °/h).
inline constexpr RateUnitSpelling rate_unit_spellings[] = {
    {RateUnit::deg_per_h, "dph"},    {RateUnit::deg_per_h, "degph"},  {RateUnit::deg_per_h, "deg_h"},
    {RateUnit::deg_per_h, "deg/h"},  {RateUnit::deg_per_h, "°/h"},
    {RateUnit::deg_per_s, "dps"},    {RateUnit::deg_per_s, "degps"},  {RateUnit::deg_per_s, "deg_s"},
    {RateUnit::deg_per_s, "deg/s"},  {RateUnit::deg_per_s, "°/s"},
    {RateUnit::mdeg_per_s, "mdps"},  {RateUnit::mdeg_per_s, "mdeg/s"}, {RateUnit::mdeg_per_s, "m°/s"},
    {RateUnit::rad_per_s, "radps"},  {RateUnit::rad_per_s, "rads"},   {RateUnit::rad_per_s, "rad_s"},
    {RateUnit::rad_per_s, "rad/s"},
};

// The unit a name spells (dph, deg/h, °/h, rads, rad/s, ...); unknown otherwise.
constexpr RateUnit rate_unit_from_name(std::string_view name) noexcept {
  for (const auto& s : rate_unit_spellings)
    if (s.name == name) return s.unit;
  return RateUnit::unknown;
}

// The unit a column name ends in: rate_dph → deg_per_h; gx_rads, gyro_x_rad_s
// → rad_per_s; rate_comp → unknown (its suffix says nothing of the unit).
// Only the spellings without '/' count: a column is named, not typeset.
constexpr RateUnit rate_unit_of_column(std::string_view column) noexcept {
  const auto last = column.rfind('_');
  if (last == std::string_view::npos || last == 0) return RateUnit::unknown;
  const std::string_view one = column.substr(last + 1);
  if (one.find('/') == std::string_view::npos && one.find("°") == std::string_view::npos) {
    if (const RateUnit u = rate_unit_from_name(one); u != RateUnit::unknown) return u;
  }
  const auto second = column.rfind('_', last - 1);  // "rad_s": the two last parts
  if (second == std::string_view::npos) return RateUnit::unknown;
  const std::string_view two = column.substr(second + 1);
  return two.find('/') == std::string_view::npos ? rate_unit_from_name(two) : RateUnit::unknown;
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
