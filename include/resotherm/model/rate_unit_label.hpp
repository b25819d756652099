#pragma once
// The rate unit a model or a record states: one of core/rate_unit.hpp's
// units, or, for a unit that table does not know (a column named rate_comp,
// a MODEL.json whose units.rate is free text), the text that describes it.
#include <string>
#include <string_view>

#include "resotherm/core/rate_unit.hpp"

namespace resotherm::model {

using core::RateUnit;

struct RateUnitLabel {
  RateUnit unit = RateUnit::unknown;
  std::string other;  // the description of an unknown unit; empty for a known one
  bool operator==(const RateUnitLabel&) const = default;
};

// Text as a file or an option gives it: any spelling rate_unit_from_name
// knows is that unit, other text the label of an unknown one.
inline RateUnitLabel rate_unit_label(std::string_view text) {
  if (const RateUnit u = core::rate_unit_from_name(text); u != RateUnit::unknown) return {u, {}};
  return {RateUnit::unknown, std::string(text)};
}

// As printed and written: the unit's symbol (°/h), else the description.
inline std::string symbol(const RateUnitLabel& label) {
  return label.unit != RateUnit::unknown ? std::string(core::symbol(label.unit)) : label.other;
}

// As a column name or an option spells it: the unit's suffix (dph), else the
// description.
inline std::string suffix(const RateUnitLabel& label) {
  return label.unit != RateUnit::unknown ? std::string(core::suffix(label.unit)) : label.other;
}

}  // namespace resotherm::model
