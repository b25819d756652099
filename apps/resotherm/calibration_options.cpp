#include "calibration_options.hpp"

#include <charconv>
#include <fmt/core.h>
#include <string>

#include "delimiter_option.hpp"
#include "finite_option.hpp"

namespace resotherm::app {

void add_calibration_options(CLI::App& sub, workflow::CalibrateArgs& c) {
  sub.add_option("--time-col", c.time_col, "Time column, s")->capture_default_str();
  sub.add_option("--freq-col", c.freq_col, "Resonance frequency column(s): one shared or one per rate column, Hz")
      ->capture_default_str();
  sub.add_option("--rate-col", c.rate_col,
                 "Gyro rate column(s), comma-separated for several axes (its unit is the bias unit; a name with "
                 "a comma in double quotes, as in a CSV header)")
      ->capture_default_str();
  sub.add_option("--temp-col", c.temp_col, "Chamber (reference) temperature column, °C")->capture_default_str();
  // "auto" is 0; checked when parsed, so a bad order is bad usage before any work.
  auto bias_order = [&c](const std::string& text) {
    int order = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), order);
    if (text != "auto" && (ec != std::errc{} || end != text.data() + text.size() || order < 1 || order > 7))
      throw CLI::ValidationError(fmt::format("--bias-order: expected 'auto' or an order from 1 to 7, got '{}'", text));
    c.bias_order = text == "auto" ? 0 : order;
  };
  sub.add_option_function<std::string>("--bias-order", bias_order,
                                       "Bias polynomial order: auto (chosen from the data) or 1..7 (a lot compares "
                                       "best with one order)")
      ->default_str("auto");
  auto rate_term = [&c](const std::string& text) {
    if (text != "auto" && text != "on" && text != "off")
      throw CLI::ValidationError(fmt::format("--rate-term: expected auto, on or off, got '{}'", text));
    c.series.rate_term = text == "on" ? calib::TermChoice::on : text == "off" ? calib::TermChoice::off
                                                                              : calib::TermChoice::automatic;
  };
  sub.add_option_function<std::string>("--rate-term", rate_term,
                                       "The temperature-rate (dT/dt) term: auto (kept when the cross-validation "
                                       "over time says it predicts better), on or off")
      ->default_str("auto");
  auto rate_tau = [&c](const std::string& text) {
    double tau = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), tau);
    if (text != "auto" && (ec != std::errc{} || end != text.data() + text.size() || !(tau > 0) || !(tau < 1e9)))
      throw CLI::ValidationError(
          fmt::format("--rate-tau: expected 'auto' or a time constant in seconds, got '{}'", text));
    c.series.filter_tau_s = text == "auto" ? 0.0 : tau;
  };
  sub.add_option_function<std::string>("--rate-tau", rate_tau,
                                       "Time constant of the rate term's causal dT/dt estimator, s: auto (chosen by "
                                       "cross-validation from 5 s to 32 min) or a value")
      ->default_str("auto");
  auto sf_order = [&c](const std::string& text) {
    int order = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), order);
    if (text != "auto" && (ec != std::errc{} || end != text.data() + text.size() || order < 1 || order > 6))
      throw CLI::ValidationError(fmt::format("--sf-order: expected 'auto' or an order from 1 to 6, got '{}'", text));
    c.series.scale_factor_order = text == "auto" ? 0 : order;
  };
  sub.add_option_function<std::string>("--sf-order", sf_order,
                                       "Scale-factor polynomial order with --ref-rate-col: auto (cross-validation, "
                                       "1..4) or 1..6")
      ->default_str("auto");
  sub.add_option("--method", c.method,
                 "auto (plateaus when >= 3 settled plateaus, else the whole log), plateaus, or ramp")
      ->capture_default_str();
  sub.add_option("--sensor-col", c.sensor_col,
                 "Use this temperature column (°C) as the thermometer (MEMS die sensor)");
  sub.add_flag("--no-reference", c.no_reference, "No temperature reference: the bias as a function of f − f_ref");
  sub.add_option("--ref-rate-col", c.ref_rate_col, "Rate-table reference rate column: also fit SF(T) in ppm");
  sub.add_option("--time-unit", c.time_unit, "Unit of the time column: s, ms, us")->capture_default_str();
  sub.add_option("--freq-unit", c.freq_unit, "Unit of the frequency column(s): Hz, kHz")->capture_default_str();
  sub.add_option("--temp-unit", c.temp_unit, "Unit of the temperature column: C, K")->capture_default_str();
  // Parsed here (workflow::rate_unit_option): an unknown unit is bad usage before any work.
  sub.add_option_function<std::string>(
      "--rate-unit", [&c](const std::string& text) { c.rate_unit = workflow::rate_unit_option(text); },
      "Unit of the rate column(s): dph, dps, radps, mdps (default: from the name)");
  sub.add_flag("--strict", c.strict, "Warnings (drift far above the noise) are errors");
  sub.add_flag("--points", c.points, "The input is a table of pre-averaged points (one row per temperature)");
  sub.add_option("--outlier-threshold", c.series.outliers.threshold,
                 "Outliers: a sample further than this many MAD-sigma from the running median is left out")
      ->capture_default_str()
      ->check(finite_positive);
  sub.add_option("--max-outliers", c.series.outliers.max_fraction,
                 "Outliers: a log with a larger fraction of rows flagged is refused")
      ->capture_default_str()
      ->check(finite_non_negative);
  add_delimiter_option(sub, c.delimiter, "Input");
  sub.add_option("--window-s", c.plateau.window_s, "Plateau detection: window for the slopes, s")
      ->capture_default_str()
      ->check(finite_positive);
  sub.add_option("--settle-rate", c.plateau.max_temp_rate_c_per_min,
                 "Plateau detection: settled when |dT̂/dt| <= this, °C/min")
      ->capture_default_str()
      ->check(finite_positive);
  sub.add_option("--min-settled-s", c.plateau.min_settled_s, "Plateau detection: shortest settled stretch, s")
      ->capture_default_str()
      ->check(finite_non_negative);
}

}  // namespace resotherm::app
