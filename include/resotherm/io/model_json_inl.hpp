#pragma once
// Template part of model_json.hpp.
#include "resotherm/io/data_error.hpp"

namespace resotherm::io {

template <typename Scalar, std::size_t Capacity>
core::CompensationModel<Scalar, Capacity> to_core(const model::AxisModel& axis) {
  const auto& c = axis.bias.coefficients;
  if (c.size() > Capacity)
    throw DataError("model has " + std::to_string(c.size()) + " bias coefficients; the compensator holds at most " +
                    std::to_string(Capacity));
  if (axis.thermometer.kind != model::ThermometerKind::frequency || axis.scale_factor || axis.bias.rate_term)
    throw DataError("model axis '" + axis.name + "' is not a frequency-thermometer bias model");
  core::CompensationModel<Scalar, Capacity> out;
  out.thermometer.k_hz_per_c = static_cast<Scalar>(axis.thermometer.k_hz_per_c);
  out.thermometer.f0_hz = static_cast<Scalar>(axis.thermometer.f0_hz);
  out.bias.count = c.size();
  for (std::size_t i = 0; i < c.size(); ++i) out.bias.coefficients[i] = static_cast<Scalar>(c[i]);
  out.freq_min_hz = static_cast<Scalar>(axis.range.freq_min_hz);
  out.freq_max_hz = static_cast<Scalar>(axis.range.freq_max_hz);
  return out;
}

}  // namespace resotherm::io
