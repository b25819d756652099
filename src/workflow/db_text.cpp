#include "resotherm/workflow/db_text.hpp"

#include <fmt/core.h>

#include <cmath>

#include "resotherm/db/fleet_json.hpp"
#include "resotherm/text/escape.hpp"

namespace resotherm::workflow {

namespace {

std::string figure(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : "-"; }

}  // namespace

std::string units_text(const std::vector<db::CalibrationRecord>& latest) {
  std::string out = fmt::format("{:<16} {:>3}  {:<6}  {:>12}  {:>14}  {:<34}  {:<24}  {}\n", "unit_id", "v", "status",
                                "k_Hz_per_C", "f0_Hz", "bias coefficients (c0, c1, ...)", "stability after", "date");
  for (const auto& u : db::units_json(latest)) {
    std::string coef = "-";
    if (u["bias_coefficients"].is_array()) {
      coef.clear();
      for (const auto& c : u["bias_coefficients"]) coef += (coef.empty() ? "" : ", ") + figure(c.get<double>());
    }
    const auto num = [&](const char* key) { return u[key].is_number() ? figure(u[key].get<double>()) : "-"; };
    // "0.0312 °/h (τ 10 s)": the figure, its unit and the window it was read at.
    std::string stability = num("stability_after");
    if (stability != "-")
      stability += fmt::format(" {} (τ {} s)", u["rate_unit"].is_string() ? u["rate_unit"].get<std::string>() : "",
                               num("stability_tau_s"));
    out += fmt::format("{:<16} {:>3}  {:<6}  {:>12}  {:>14}  {:<34}  {:<24}  {}\n",
                       text::terminal(u["unit_id"].get<std::string>()),
                       u["version"].get<int>(), u["status"].get<std::string>(), num("k_hz_per_c"), num("f0_hz"), coef,
                       stability,
                       u["date"].is_string() ? u["date"].get<std::string>() : u["recorded_at"].get<std::string>());
    if (u["error"].is_string()) out += fmt::format("    error: {}\n", text::terminal(u["error"].get<std::string>()));
  }
  return out;
}

std::string history_text(const std::vector<db::CalibrationRecord>& versions) {
  std::string out;
  for (const auto& r : versions) {
    out += fmt::format("v{}  {:<6}  {}  {}  {}  sha256 {}\n", r.version, text::terminal(r.status),
                       text::terminal(r.recorded_at), text::terminal(r.station), text::terminal(r.input),
                       r.input_sha256.empty() ? "-" : text::terminal(r.input_sha256));
    if (!r.ok()) out += fmt::format("    error: {}\n", text::terminal(r.error));
  }
  return out;
}

std::string stats_text(const db::FleetStatistics& s, const db::FleetOptions& options, const std::string& limits_file) {
  std::string out = fmt::format("{} units: {} calibrated, {} failed (latest calibration of each)\n", s.units,
                                s.calibrated, s.failed);
  const auto row = [&](const auto&... cells) {
    out += fmt::format("{:<28} {:>5}  {:>14}  {:>12}  {:>14}  {:>14}  {}\n", cells...);
  };
  row("quantity", "n", "median", "robust_sd", "min", "max", "unit");
  for (const auto& d : s.quantities)
    row(d.quantity, d.count, figure(d.median), figure(d.robust_sd), figure(d.min), figure(d.max), d.unit);
  out += fmt::format("robust_sd = 1.4826·MAD; out of family: |robust z| > {:g}{}\n", options.z_threshold,
                     limits_file.empty() ? "" : fmt::format(" or outside {}", limits_file));
  // "none" only where the test ran: a quantity it could not run on says why.
  for (const auto& d : s.quantities)
    if (!d.z_skipped.empty()) out += fmt::format("no robust z for {}: {}\n", d.quantity, d.z_skipped);
  for (const auto& u : s.unreadable) out += fmt::format("unreadable model (counted as failed): {}\n", text::terminal(u));
  out += s.outliers.empty() ? std::string("outliers: none\n")
                            : fmt::format("outliers ({} units):\n", s.outlier_units().size());
  for (const auto& x : s.outliers) out += fmt::format("  {}  {}\n", text::terminal(x.unit_id), x.reason);
  return out;
}

}  // namespace resotherm::workflow
