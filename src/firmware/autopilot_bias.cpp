#include "resotherm/firmware/autopilot_bias.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <string_view>
#include <vector>

#include "resotherm/core/rate_unit.hpp"
#include "resotherm/firmware/float_reexpansion.hpp"

namespace resotherm::firmware {

namespace {

// rad/s per one of the model's rate unit (core/rate_unit.hpp's table); 0 for unknown.
double rad_per_s_per_unit(core::RateUnit u) { return core::conversion_factor(u, core::RateUnit::rad_per_s); }

// "°/h, °/s, m°/s, rad/s": the units the table converts.
std::string known_rate_units() {
  std::vector<std::string_view> symbols;
  for (const core::RateUnitInfo& u : core::rate_units) symbols.push_back(u.symbol);
  return fmt::format("{}", fmt::join(symbols, ", "));
}

}  // namespace

void check_autopilot_representable(const ExportModel& m, const char* stack) {
  const std::string who = stack;
  validate(m);
  if (m.kind != ThermometerKind::sensor)
    throw ExportError(fmt::format("{} compensates against its IMU's temperature sensor; this model's thermometer is "
                                  "'{}' (export it with --format c instead)", who, core::thermometer_kind_name(m.kind)));
  if (m.temperature_unit != "°C" && m.temperature_unit != "degC" && m.temperature_unit != "C")
    throw ExportError(fmt::format("{} takes temperatures in °C; the model's are in '{}'", who, m.temperature_unit));
  if (m.bias_coefficients.size() > 4)
    throw ExportError(fmt::format("{} holds a bias polynomial of order 3 at most; the model's has order {}", who,
                                  m.bias_coefficients.size() - 1));
  if (!m.scale_factor_ppm.empty())
    throw ExportError(fmt::format("{} has no scale factor against temperature; the model has one", who));
  if (m.rate_term) throw ExportError(fmt::format("{} has no dT/dt term; the model has one", who));
  if (rad_per_s_per_unit(m.rate_unit.unit) == 0.0)
    throw ExportError(fmt::format("{} takes rad/s; the model's rate unit '{}' is not one of {}", who,
                                  model::symbol(m.rate_unit), known_rate_units()));
}

SharedRange check_autopilot_axes(const std::vector<AutopilotAxis>& axes, const char* stack) {
  if (axes.empty()) throw ExportError(fmt::format("{}: no axis to export", stack));
  SharedRange r{-INFINITY, INFINITY};
  bool used[3] = {false, false, false};
  for (const AutopilotAxis& a : axes) {
    if (a.slot < 0 || a.slot > 2) throw ExportError("the gyro axis slot is 0 (x), 1 (y) or 2 (z)");
    if (used[a.slot]) throw ExportError(fmt::format("two model axes for gyro axis {}", "xyz"[a.slot]));
    used[a.slot] = true;
    check_autopilot_representable(a.model, stack);
    r.min_c = std::max(r.min_c, a.model.range_min);
    r.max_c = std::min(r.max_c, a.model.range_max);
  }
  if (!(r.min_c < r.max_c))
    throw ExportError(fmt::format("{} has one temperature range per sensor; the axes' calibrated ranges do not overlap", stack));
  return r;
}

std::array<double, 4> bias_about_rad_s(const ExportModel& m, double t_ref_c) {
  const long double to_rad_s = rad_per_s_per_unit(m.rate_unit.unit);
  std::vector<long double> c;
  for (double v : m.bias_coefficients) c.push_back(static_cast<long double>(v) * to_rad_s);
  const std::vector<long double> b = reexpand(c, t_ref_c, 1.0L);
  std::array<double, 4> out{};
  for (std::size_t j = 0; j < b.size() && j < 4; ++j) out[j] = static_cast<double>(b[j]);
  return out;
}

std::optional<int> parse_axis(const std::string& a) {
  if (a == "x" || a == "X" || a == "0") return 0;
  if (a == "y" || a == "Y" || a == "1") return 1;
  if (a == "z" || a == "Z" || a == "2") return 2;
  return std::nullopt;
}

}  // namespace resotherm::firmware
