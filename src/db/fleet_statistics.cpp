#include "resotherm/db/fleet_statistics.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <map>
#include <optional>
#include <nlohmann/json.hpp>

#include "resotherm/io/data_error.hpp"
#include "resotherm/io/model_json.hpp"
#include "resotherm/model/rate_unit_label.hpp"

namespace resotherm::db {

UnitFigures unit_figures(const std::string& unit_id, int version, const model::GyroModel& model) {
  UnitFigures f;
  f.unit_id = unit_id;
  f.version = version;
  const model::AxisModel& a = model.axis();
  if (a.thermometer.kind == model::ThermometerKind::frequency) {
    f.values.emplace_back("k_hz_per_c", a.thermometer.k_hz_per_c);
    f.values.emplace_back("f0_hz", a.thermometer.f0_hz);
  }
  for (std::size_t i = 0; i < a.bias.coefficients.size(); ++i)
    f.values.emplace_back("bias_c" + std::to_string(i), a.bias.coefficients[i]);
  if (a.thermometer.kind == model::ThermometerKind::frequency)
    f.values.emplace_back("thermometer_residual_sd_hz", a.thermometer.residual_sd_hz);
  f.values.emplace_back("bias_residual_sd", a.bias.residual_sd);
  return f;
}

std::string quantity_unit(const std::string& quantity, const std::string& rate_unit) {
  if (quantity == "k_hz_per_c") return "Hz/°C";
  if (quantity == "f0_hz" || quantity == "thermometer_residual_sd_hz") return "Hz";
  if (quantity == "bias_residual_sd" || quantity == "bias_c0") return rate_unit;
  if (quantity == "bias_c1") return rate_unit + "/°C";
  if (quantity.rfind("bias_c", 0) == 0) return rate_unit + "/°C^" + quantity.substr(6);
  return "";
}

double median_of(std::vector<double> v) {
  if (v.empty()) return NAN;
  const std::size_t n = v.size(), mid = n / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  const double upper = v[mid];
  if (n % 2 == 1) return upper;
  const double lower = *std::max_element(v.begin(), v.begin() + mid);
  return 0.5 * (lower + upper);
}

double robust_sd_of(const std::vector<double>& values) {
  if (values.empty()) return NAN;
  const double m = median_of(values);
  std::vector<double> dev;
  dev.reserve(values.size());
  for (double x : values) dev.push_back(std::abs(x - m));
  return 1.4826 * median_of(std::move(dev));
}

std::vector<std::string> FleetStatistics::outlier_units() const {
  std::vector<std::string> ids;
  for (const auto& o : outliers)
    if (std::find(ids.begin(), ids.end(), o.unit_id) == ids.end()) ids.push_back(o.unit_id);
  return ids;
}

FleetStatistics fleet_statistics(const std::vector<CalibrationRecord>& latest, const FleetOptions& options) {
  FleetStatistics s;
  s.units = latest.size();
  for (const CalibrationRecord& r : latest) {
    if (!r.ok() || r.model_json.empty()) {
      ++s.failed;
      continue;
    }
    const std::string name = r.unit_id + " v" + std::to_string(r.version);
    std::optional<model::GyroModel> read;
    try {
      read = io::model_from_json(r.model_json, name);
    } catch (const io::DataError& e) {
      s.unreadable.push_back(io::printable(e.what(), 300));
      ++s.failed;
      continue;
    }
    const model::GyroModel& m = *read;
    if (s.rate_unit == model::RateUnitLabel{}) s.rate_unit = m.units.rate;
    s.figures.push_back(unit_figures(r.unit_id, r.version, m));
    ++s.calibrated;
  }
  // Quantities in first-seen order (k, f0, c0, c1, ... as unit_figures lists them).
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::pair<std::string, double>>> by_quantity;
  for (const UnitFigures& f : s.figures)
    for (const auto& [q, v] : f.values) {
      if (!by_quantity.count(q)) order.push_back(q);
      if (std::isfinite(v)) by_quantity[q].emplace_back(f.unit_id, v);
      else by_quantity[q];
    }
  for (const std::string& q : order) {
    const auto& pairs = by_quantity[q];
    Distribution d;
    d.quantity = q;
    d.unit = quantity_unit(q, model::symbol(s.rate_unit));
    d.count = pairs.size();
    std::vector<double> v;
    for (const auto& [id, x] : pairs) {
      v.push_back(x);
      if (!(x >= d.min)) d.min = x, d.min_unit_id = id;
      if (!(x <= d.max)) d.max = x, d.max_unit_id = id;
    }
    d.median = median_of(v);
    d.robust_sd = robust_sd_of(v);
    if (d.count > 0 && d.count < options.min_units)
      d.z_skipped = fmt::format("{} unit{} with a value, the robust z needs {}", d.count, d.count == 1 ? "" : "s",
                                options.min_units);
    else if (!(d.robust_sd > 0.0))
      d.z_skipped = "MAD = 0 (half the units or more share one value)";
    s.quantities.push_back(d);
    const Limit* limit = nullptr;
    for (const Limit& l : options.limits)
      if (l.quantity == q) limit = &l;
    for (const auto& [id, x] : pairs) {
      const bool z_known = d.z_skipped.empty();
      const double z = z_known ? (x - d.median) / d.robust_sd : NAN;
      if (z_known && std::abs(z) > options.z_threshold) {
        s.outliers.push_back({id, q, x, z,
                              fmt::format("{} {:.6g} {}: robust z {:+.1f} (beyond ±{:g}; lot median {:.6g})", q, x,
                                          d.unit, z, options.z_threshold, d.median)});
      } else if (limit && ((limit->min && x < *limit->min) || (limit->max && x > *limit->max))) {
        s.outliers.push_back({id, q, x, z,
                              fmt::format("{} {:.6g} {}: outside the limits [{:.6g}, {:.6g}]", q, x, d.unit,
                                          limit->min.value_or(NAN), limit->max.value_or(NAN))});
      }
    }
  }
  std::stable_sort(s.outliers.begin(), s.outliers.end(),
                   [](const Outlier& a, const Outlier& b) { return a.unit_id < b.unit_id; });
  return s;
}

}  // namespace resotherm::db
