#pragma once
#include <fmt/core.h>

#include <cmath>
#include <limits>
// Template part of model_json.hpp.
#include "resotherm/io/data_error.hpp"

namespace resotherm::io {

template <typename Scalar, std::size_t Capacity>
core::CompensationModel<Scalar, Capacity> to_core(const model::AxisModel& axis) {
  const auto& c = axis.bias.coefficients;
  if (c.size() > Capacity)
    throw DataError(fmt::format("model has {} bias coefficients; the compensator holds at most {}", c.size(), Capacity));
  core::CompensationModel<Scalar, Capacity> out;
  using K = model::ThermometerKind;
  const auto& th = axis.thermometer;
  out.thermometer.kind = th.kind == K::sensor ? core::ThermometerKind::sensor
                         : th.kind == K::none ? core::ThermometerKind::none
                                              : core::ThermometerKind::frequency;
  out.thermometer.k_hz_per_c = static_cast<Scalar>(th.k_hz_per_c);
  out.thermometer.f0_hz = static_cast<Scalar>(th.f0_hz);
  out.thermometer.freq_ref_hz = static_cast<Scalar>(th.freq_ref_hz);
  out.bias.count = c.size();
  for (std::size_t i = 0; i < c.size(); ++i) out.bias.coefficients[i] = static_cast<Scalar>(c[i]);
  out.freq_min_hz = static_cast<Scalar>(axis.range.freq_min_hz);
  out.freq_max_hz = static_cast<Scalar>(axis.range.freq_max_hz);
  // The range on x: T̂ or T_sensor (°C), or f − freq_ref_hz for kind none.
  if (th.kind == K::none) {
    out.x_min = static_cast<Scalar>(axis.range.freq_min_hz - th.freq_ref_hz);
    out.x_max = static_cast<Scalar>(axis.range.freq_max_hz - th.freq_ref_hz);
  } else if (std::isfinite(axis.range.temp_hat_min_c) && std::isfinite(axis.range.temp_hat_max_c)) {
    out.x_min = static_cast<Scalar>(axis.range.temp_hat_min_c);
    out.x_max = static_cast<Scalar>(axis.range.temp_hat_max_c);
  } else if (th.kind == K::sensor) {  // no recorded range: nothing counts as outside
    out.x_min = -std::numeric_limits<Scalar>::infinity();
    out.x_max = std::numeric_limits<Scalar>::infinity();
  }
  if (axis.bias.rate_term)
    out.rate_term = {static_cast<Scalar>(axis.bias.rate_term->coefficient),
                     static_cast<Scalar>(axis.bias.rate_term->filter_tau_s)};
  if (axis.scale_factor) {
    const auto& s = axis.scale_factor->coefficients_ppm;
    if (s.size() > out.scale_factor.capacity)
      throw DataError(fmt::format("model axis '{}' has {} scale-factor coefficients; the compensator holds at most {}",
                                  axis.name, s.size(), out.scale_factor.capacity));
    out.scale_factor.count = s.size();
    for (std::size_t i = 0; i < s.size(); ++i) out.scale_factor.coefficients_ppm[i] = static_cast<Scalar>(s[i]);
  }
  return out;
}

}  // namespace resotherm::io
