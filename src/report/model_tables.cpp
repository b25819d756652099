#include "resotherm/report/model_tables.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "resotherm/io/number_text.hpp"

#include "significant_digits.hpp"

namespace resotherm::report {

namespace {

std::optional<double> given(double v) { return std::isfinite(v) ? std::optional<double>(v) : std::nullopt; }
std::string or_blank(std::optional<double> v, int digits = 3) { return v ? sig(*v, digits) : std::string(); }

}  // namespace

std::string axis_label(const model::AxisModel& a, std::size_t index) {
  if (!a.name.empty()) return a.name;
  if (!a.rate_col.empty()) return a.rate_col;
  return std::to_string(index + 1);
}

Section axes_section(const model::GyroModel& model, const std::string& unit) {
  Section s;
  s.heading = "Axes";
  Table t;
  t.caption = fmt::format("{} axes", model.axes.size());
  t.header = {"axis", "thermometer", "k (Hz/°C)", "bias order", "bias residual SD (" + unit + ")",
              "dT/dt term d (" + unit + " per °C/min)", "lag τ (s)", "scale factor s1 (ppm/°C)"};
  for (std::size_t i = 0; i < model.axes.size(); ++i) {
    const auto& a = model.axes[i];
    const auto kind = a.thermometer.kind;
    std::string lags;
    for (double l : a.thermometer.lag_time_constants_s) lags += (lags.empty() ? "" : " + ") + sig(l, 4);
    t.rows.push_back({axis_label(a, i),
                      kind == model::ThermometerKind::frequency ? "frequency"
                      : kind == model::ThermometerKind::sensor  ? "sensor " + a.sensor_col
                                                                : "none (bias against f)",
                      kind == model::ThermometerKind::frequency ? sig(a.thermometer.k_hz_per_c, 6) : "",
                      std::to_string(a.bias.order >= 0 ? a.bias.order : static_cast<int>(a.bias.coefficients.size()) - 1),
                      or_blank(given(a.bias.residual_sd), 4),
                      a.bias.rate_term ? sig(a.bias.rate_term->coefficient, 4) : "",
                      lags,
                      a.scale_factor && a.scale_factor->coefficients_ppm.size() > 1 ? sig(a.scale_factor->coefficients_ppm[1], 4)
                                                                                     : ""});
  }
  // A column no axis has a value in is left out.
  for (std::size_t c = t.header.size(); c-- > 1;)
    if (std::all_of(t.rows.begin(), t.rows.end(), [&](const auto& row) { return row[c].empty(); })) {
      t.header.erase(t.header.begin() + static_cast<std::ptrdiff_t>(c));
      for (auto& row : t.rows) row.erase(row.begin() + static_cast<std::ptrdiff_t>(c));
    }
  t.note = "One calibration section per axis follows. Blank: the axis' model has no such term.";
  s.tables.push_back(std::move(t));
  return s;
}

Table model_table(const model::AxisModel& axis, const std::string& unit) {
  const model::ThermometerModel& th = axis.thermometer;
  const std::vector<double>& std_errors = axis.bias.std_errors;
  const std::vector<double>& c = axis.bias.coefficients;
  Table t;
  t.caption = "The model (MODEL.json)";
  t.header = {"quantity", "value", "std. error", "unit"};
  const bool freq_kind = th.kind == model::ThermometerKind::frequency;
  const char* x_name = th.kind == model::ThermometerKind::sensor ? "T" : th.kind == model::ThermometerKind::none ? "u" : "T̂";
  if (freq_kind) {
    t.rows.push_back({"k, frequency slope", io::format_number(th.k_hz_per_c), or_blank(given(th.k_std_error_hz_per_c)),
                      "Hz/°C"});
    t.rows.push_back({"f0, frequency at 0 °C", io::format_number(th.f0_hz), or_blank(given(th.f0_std_error_hz)), "Hz"});
  } else if (th.kind == model::ThermometerKind::sensor) {
    t.rows.push_back({"thermometer", "sensor column " + axis.sensor_col, "", "°C"});
  } else {
    t.rows.push_back({"f_ref, bias against f − f_ref (no thermometer)", io::format_number(th.freq_ref_hz), "", "Hz"});
  }
  for (std::size_t i = 0; i < th.lag_time_constants_s.size(); ++i)
    t.rows.push_back({fmt::format("τ{}, identified thermal lag", i + 1), sig(th.lag_time_constants_s[i], 5), "", "s"});
  if (axis.bias.rate_term)
    t.rows.push_back({"d, dT/dt term", io::format_number(axis.bias.rate_term->coefficient), "",
                      fmt::format("{} per {}/min", unit, freq_kind || th.kind == model::ThermometerKind::sensor ? "°C" : "Hz")});
  if (axis.scale_factor)
    for (std::size_t i = 0; i < axis.scale_factor->coefficients_ppm.size(); ++i)
      t.rows.push_back({fmt::format("s{} (scale factor, {}^{})", i, x_name, i), io::format_number(axis.scale_factor->coefficients_ppm[i]),
                        i < axis.scale_factor->std_errors_ppm.size() ? sig(axis.scale_factor->std_errors_ppm[i], 3) : "",
                        i == 0 ? "ppm" : fmt::format("ppm/°C^{}", i)});
  for (std::size_t i = 0; i < c.size(); ++i) {
    const std::string u = i == 0 ? unit : (i == 1 ? fmt::format("{}/°C", unit) : fmt::format("{}/°C^{}", unit, i));
    t.rows.push_back({fmt::format("c{} (bias, {}^{})", i, x_name, i), io::format_number(c[i]),
                      i < std_errors.size() ? sig(std_errors[i], 3) : "", u});
  }
  if (axis.range.recorded() && axis.range.freq_max_hz > axis.range.freq_min_hz) {
    t.rows.push_back({"calibrated frequency, min", io::format_number(axis.range.freq_min_hz), "", "Hz"});
    t.rows.push_back({"calibrated frequency, max", io::format_number(axis.range.freq_max_hz), "", "Hz"});
  }
  t.note = th.kind == model::ThermometerKind::sensor
               ? "q(T) = Σ cᵢ·Tⁱ with T the sensor temperature (" + axis.sensor_col + "); compensated rate = rate − q(T)."
           : th.kind == model::ThermometerKind::none
               ? std::string("q(u) = Σ cᵢ·uⁱ with u = f − f_ref (no thermometer); compensated rate = rate − q(u).")
               : std::string("q(T̂) = Σ cᵢ·T̂ⁱ with T̂ = (f − f0)/k (seed paper eqs. (12)–(16)); compensated rate = rate − q(T̂) (eq. (17)).");
  // No standard errors in the model: no empty column.
  if (std::all_of(t.rows.begin(), t.rows.end(), [](const auto& row) { return row[2].empty(); })) {
    t.header.erase(t.header.begin() + 2);
    for (auto& row : t.rows) row.erase(row.begin() + 2);
  }
  return t;
}

namespace {

// A provenance option's value, "" when not recorded.
std::string provenance_option(const model::Provenance& p, const std::string& name) {
  for (const auto& [k, v] : p.options)
    if (k == name) return v;
  return "";
}

// This axis' part of the `outliers` option ("COL: rows N (...); COL2: ..."),
// or all of it when no part names the axis' rate column.
std::string axis_outliers(const std::string& outliers, const model::AxisModel& axis) {
  for (std::size_t at = 0; at < outliers.size();) {
    const std::size_t end = std::min(outliers.find("; ", at), outliers.size());
    const std::string part = outliers.substr(at, end - at);
    for (const std::string& col : {axis.rate_col, axis.name})
      if (!col.empty() && part.rfind(col + ": ", 0) == 0) return part;
    at = end + 2;
  }
  return outliers;
}

}  // namespace

std::optional<Table> quality_table(const model::AxisModel& axis, const std::string& unit,
                                           const model::Provenance& provenance) {
  const model::ThermometerModel& th = axis.thermometer;
  const model::BiasModel& bi = axis.bias;
  Table t;
  t.caption = "Fit quality";
  t.header = {"fit", "figure", "value", "unit"};
  auto add = [&](const char* fit, const char* figure, std::optional<double> v, const std::string& u, double scale = 1.0,
                 int digits = 4) {
    if (v) t.rows.push_back({fit, figure, sig(*v * scale, digits), u});
  };
  add("thermometer", "max |residual|", given(th.max_residual_hz), "mHz", 1e3);
  add("thermometer", "residual SD", given(th.residual_sd_hz), "mHz", 1e3);
  add("thermometer", "non-linearity (max |residual| / span)", given(th.nonlinearity), "");
  add("thermometer", "R²", given(th.r_squared), "", 1.0, 10);
  add("bias", "order", bi.order >= 0 ? std::optional<double>(bi.order) : std::nullopt, "");
  add("bias", "max |residual|", given(bi.max_residual), unit);
  add("bias", "residual SD", given(bi.residual_sd), unit);
  add("bias", "R²", given(bi.r_squared), "", 1.0, 10);
  if (const std::string o = provenance_option(provenance, "outliers"); !o.empty())
    t.rows.push_back({"robust rule", "samples left out", axis_outliers(o, axis), ""});
  if (const std::string r = provenance_option(provenance, "outlier_rule"); !r.empty())
    t.rows.push_back({"robust rule", "rule", r, ""});
  if (t.rows.empty()) return std::nullopt;
  if (!bi.order_criterion.empty()) t.note = "Bias order: " + bi.order_criterion + ".";
  return t;
}

std::vector<std::pair<std::string, std::string>> provenance_facts(const model::GyroModel& m) {
  const model::Provenance& p = m.provenance;
  std::vector<std::pair<std::string, std::string>> facts;
  auto add = [&](const char* label, const std::string& value) {
    if (!value.empty()) facts.emplace_back(label, value);
  };
  add("unit", p.unit_id);
  add("calibrated", p.date);
  add("calibrated by", p.resotherm_version.empty() ? p.made_by
                       : p.made_by.empty()          ? "resotherm " + p.resotherm_version
                                                    : p.made_by + " (resotherm " + p.resotherm_version + ")");
  add("method", m.method);
  add("calibration input", p.input.empty() ? "" : p.input + (p.rows ? fmt::format(" ({} rows)", p.rows) : ""));
  add("input SHA-256", p.input_sha256);
  return facts;
}


}  // namespace resotherm::report
