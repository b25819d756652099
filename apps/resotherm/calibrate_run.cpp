#include "calibrate_run.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "command.hpp"
#include "resotherm/io/column_table.hpp"
#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/number_text.hpp"

namespace resotherm::app {

namespace {

// A pre-averaged table holds one row per temperature; more rows than this
// without a time column is far more likely a time series whose time column
// has another name.
constexpr std::size_t max_points_rows = 200;

int parse_bias_order(const std::string& text) {
  if (text == "auto") return 0;
  int order = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), order);
  if (ec != std::errc{} || ptr != text.data() + text.size() || order < 1 || order > 7)
    throw UsageError("--bias-order: expected 'auto' or an order from 1 to 7, got '" + text + "'");
  return order;
}

nlohmann::json plateau_json(const calib::Plateau& p) {
  nlohmann::json j = {{"used", p.used},
                      {"settled", p.settled},
                      {"hold_start_s", p.hold_start_s},
                      {"hold_end_s", p.hold_end_s},
                      {"chamber_temp_c", p.chamber_temp_c},
                      {"chamber_temp_sd_c", p.chamber_temp_sd_c},
                      {"freq_hz", p.freq_hz},
                      {"freq_sd_hz", p.freq_sd_hz},
                      {"rate", p.rate},
                      {"rate_sd", p.rate_sd},
                      {"samples", p.samples}};
  if (p.used) {
    j["tail_start_s"] = p.start_s;
    j["tail_end_s"] = p.end_s;
    j["temp_rate_c_per_min"] = p.max_temp_rate_c_per_min;
  }
  if (!p.note.empty()) j["note"] = p.note;
  return j;
}

// The named columns of every row; the first strictly increasing if `timed`
// (io::read_columns does the same from a path; this reads an open reader).
io::ColumnTable read_all(io::CsvReader& reader, const std::vector<std::string>& names, bool timed) {
  io::ColumnTable table;
  table.names = names;
  table.values.resize(names.size());
  std::vector<std::size_t> index;
  for (const auto& n : names) index.push_back(reader.column(n));
  while (reader.next()) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      const double v = reader.number(index[i]);
      // Fits and plateau slopes square the values: beyond 1e150 they overflow
      // (a frequency of 1e300 made the plateau search meaningless).
      if (!(std::abs(v) <= 1e150))
        reader.fail(index[i], io::format_number(v) + " is too large for a calibration (|value| > 1e150)");
      if (timed && i == 0 && !table.values[0].empty() && !(v > table.values[0].back()))
        reader.fail(index[0], "time does not increase (" + io::format_number(v) + " after " +
                                  io::format_number(table.values[0].back()) + ")");
      table.values[i].push_back(v);
    }
    table.line_numbers.push_back(reader.line_number());
  }
  if (table.rows() == 0) throw io::DataError(reader.path() + ": header only, no data rows");
  return table;
}

io::ModelDocument make_model(const CalibrateRun& run) {
  const calib::Calibration& c = run.calibration;
  io::ModelDocument m;
  m.k_hz_per_c = c.thermometer.k_hz_per_c;
  m.f0_hz = c.thermometer.f0_hz;
  m.bias_coefficients = c.bias.coefficients;
  m.freq_min_hz = c.freq_min_hz;
  m.freq_max_hz = c.freq_max_hz;
  const std::string rate_unit = rate_unit_from_column(run.args.rate_col);
  nlohmann::json& x = m.extra;
  x["units"] = {{"time", "s"},
                {"frequency", "Hz"},
                {"temperature", "°C"},
                {"rate", rate_unit.empty() ? "unit of column '" + run.args.rate_col + "'" : rate_unit}};
  x["source"] = {{"input", run.args.input},
                 {"rows", run.rows},
                 {"mode", run.points_table ? "points table" : "time series"},
                 {"columns",
                  {{"time", run.points_table ? "" : run.args.time_col},
                   {"freq", run.args.freq_col},
                   {"rate", run.args.rate_col},
                   {"temp", run.args.temp_col}}}};
  nlohmann::json points = nlohmann::json::array();
  for (std::size_t i = 0; i < run.points.size(); ++i)
    points.push_back({{"temp_c", run.points[i].temp_c},
                      {"freq_hz", run.points[i].freq_hz},
                      {"rate", run.points[i].rate},
                      {"temp_hat_c", c.bias.temp_hat_c[i]},
                      {"thermometer_residual_hz", c.thermometer.residuals_hz[i]},
                      {"bias_residual", c.bias.residuals[i]}});
  x["points"] = points;
  if (!run.points_table) {
    const calib::PlateauOptions& o = run.args.plateau;
    nlohmann::json list = nlohmann::json::array();
    for (const auto& p : run.plateaus.holds) list.push_back(plateau_json(p));
    x["plateaus"] = {{"criterion",
                      {{"window_s", o.window_s},
                       {"max_chamber_rate_c_per_min", o.max_chamber_rate_c_per_min},
                       {"max_temp_rate_c_per_min", o.max_temp_rate_c_per_min},
                       {"min_settled_s", o.min_settled_s},
                       {"tail_fraction", o.tail_fraction}}},
                     {"k_rough_hz_per_c", run.plateaus.k_rough_hz_per_c},
                     {"warning", run.plateaus.warning},
                     {"holds", list}};
  }
  const calib::ThermometerFit& t = c.thermometer;
  x["thermometer"] = {{"model", "f = k_hz_per_c * T + f0_hz (seed paper eq. 13)"},
                      {"k_std_error_hz_per_c", t.k_std_error},
                      {"f0_std_error_hz", t.f0_std_error},
                      {"max_residual_hz", t.max_residual_hz},
                      {"nonlinearity", t.nonlinearity},
                      {"nonlinearity_definition", "max |residual| / (f_max - f_min) of the points"},
                      {"residual_sd_hz", t.residual_sd_hz},
                      {"r_squared", t.r_squared}};
  const calib::BiasFit& b = c.bias;
  nlohmann::json scores = nlohmann::json::array();
  for (const auto& s : b.scores)
    scores.push_back({{"order", s.order}, {"score", s.score}, {"residual_sd", s.residual_sd}});
  x["bias"] = {{"model", "q = sum c_i * That^i, That = (f - f0_hz) / k_hz_per_c in °C (seed paper eqs. 12, 16)"},
               {"order", b.order},
               {"order_forced", b.forced},
               {"order_criterion", b.criterion},
               {"order_scores", scores},
               {"std_errors", b.std_errors},
               {"max_residual", b.max_residual},
               {"residual_sd", b.residual_sd},
               {"r_squared", b.r_squared}};
  x["range"] = {{"temp_hat_min_c", c.temp_hat_min_c},
                {"temp_hat_max_c", c.temp_hat_max_c},
                {"widening", run.points_table
                                 ? "none (a points table carries no scatter)"
                                 : "each end widened by 3 SD of that plateau's frequency"}};
  return m;
}

}  // namespace

std::string rate_unit_from_column(const std::string& column) {
  auto ends_with = [&](const char* s) {
    const std::string suffix = s;
    return column.size() >= suffix.size() && column.compare(column.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends_with("_dph")) return "°/h";
  if (ends_with("_dps")) return "°/s";
  if (ends_with("_rad_s") || ends_with("_radps")) return "rad/s";
  return "";
}

CalibrateRun run_calibration(const CalibrateArgs& args) {
  CalibrateRun run;
  run.args = args;
  calib::CalibrationOptions options;
  options.bias_order = parse_bias_order(args.bias_order);

  // One pass over one reader (stdin works too); its header decides the mode:
  // no time column, a table of pre-averaged points.
  io::CsvReader reader(args.input);
  run.points_table = args.points || !reader.has_column(args.time_col);
  if (!reader.has_column(args.temp_col)) {
    try {
      reader.column(args.temp_col);
    } catch (const io::DataError& e) {
      throw io::DataError(std::string(e.what()) +
                          ": the thermometer f = k·T + f0 needs a reference temperature; name it with --temp-col");
    }
  }
  std::vector<std::string> names = {args.temp_col, args.freq_col, args.rate_col};
  if (!run.points_table) names.insert(names.begin(), args.time_col);
  const io::ColumnTable table = read_all(reader, names, !run.points_table);
  run.rows = table.rows();
  if (run.points_table) {
    if (!args.points && run.rows > max_points_rows) reader.column(args.time_col);  // "no column 'time_s' (...)"
    for (std::size_t i = 0; i < table.rows(); ++i)
      run.points.push_back({table.values[0][i], table.values[1][i], table.values[2][i], 0.0});
    options.range_widening_sd = 0.0;
  } else {
    calib::ChamberSeries series{table.values[0], table.values[1], table.values[2], table.values[3]};
    run.plateaus = calib::detect_plateaus(series, args.plateau);
    if (!run.plateaus.ok()) throw io::DataError(reader.path() + ": " + run.plateaus.message);
    run.points = calib::calibration_points(run.plateaus);
  }
  run.calibration = calib::calibrate(run.points, options);
  if (!run.calibration.ok()) throw io::DataError(reader.path() + ": " + run.calibration.message);
  run.model = make_model(run);
  return run;
}

std::string calibration_summary(const CalibrateRun& run) {
  const calib::Calibration& c = run.calibration;
  std::string unit = rate_unit_from_column(run.args.rate_col);
  if (unit.empty()) unit = "(" + run.args.rate_col + " unit)";
  std::string s;
  auto out = std::back_inserter(s);
  if (run.points_table) {
    fmt::format_to(out, "Calibration points: {} rows of pre-averaged points from {} (no '{}' column)\n",
                   run.rows, run.args.input, run.args.time_col);
    fmt::format_to(out, "  {:>3} {:>10} {:>16} {:>14}\n", "#", "temp (°C)", "freq (Hz)",
                   fmt::format("rate ({})", unit));
    for (std::size_t i = 0; i < run.points.size(); ++i)
      fmt::format_to(out, "  {:>3} {:>10.3f} {:>16.6f} {:>14.4f}\n", i + 1, run.points[i].temp_c,
                     run.points[i].freq_hz, run.points[i].rate);
  } else {
    const calib::PlateauOptions& o = run.args.plateau;
    fmt::format_to(out,
                   "Plateaus in {} ({} rows): settled = chamber holds and |dT̂/dt| <= {:g} °C/min over {:g} s "
                   "windows for at least {:g} s; the last {:g} % of each settled stretch is averaged\n",
                   run.args.input, run.rows, o.max_temp_rate_c_per_min, o.window_s, o.min_settled_s,
                   100.0 * o.tail_fraction);
    fmt::format_to(out, "  {:>3} {:>21} {:>7} {:>18} {:>24} {:>22} {:>9}\n", "#", "tail (s)", "n",
                   "chamber (°C)", "freq (Hz)", fmt::format("rate ({})", unit), "°C/min");
    int k = 0;
    for (const auto& p : run.plateaus.holds) {
      if (!p.used) {
        fmt::format_to(out, "  {:>3} hold {:.0f}..{:.0f} s at {:.2f} °C not used: {}\n", "-", p.hold_start_s,
                       p.hold_end_s, p.chamber_temp_c, p.note);
        continue;
      }
      fmt::format_to(out, "  {:>3} {:>10.0f}..{:<9.0f} {:>7} {:>9.3f} ± {:<6.3f} {:>13.6f} ± {:<8.6f} {:>11.4f} ± {:<8.4f} {:>9.5f}{}\n",
                     ++k, p.start_s, p.end_s, p.samples, std::abs(p.chamber_temp_c) < 5e-4 ? 0.0 : p.chamber_temp_c,
                     p.chamber_temp_sd_c, p.freq_hz,
                     p.freq_sd_hz, p.rate, p.rate_sd, p.max_temp_rate_c_per_min,
                     p.settled ? "" : "  (not settled)");
    }
    fmt::format_to(out, "  (± = 1 SD of the samples in the tail; °C/min = fitted |dT̂/dt| over the tail)\n");
    if (!run.plateaus.warning.empty()) fmt::format_to(out, "  WARNING: {}\n", run.plateaus.warning);
  }
  const calib::ThermometerFit& t = c.thermometer;
  fmt::format_to(out, "Thermometer f = k·T + f0 (eq. 13), {} points:\n", run.points.size());
  fmt::format_to(out, "  k  = {:.8g} ± {:.2g} Hz/°C\n", t.k_hz_per_c, t.k_std_error);
  fmt::format_to(out, "  f0 = {:.10g} ± {:.2g} Hz\n", t.f0_hz, t.f0_std_error);
  fmt::format_to(out, "  max |residual| = {:.3g} Hz, residual SD = {:.3g} Hz, non-linearity = {:.3g} (of the "
                 "full-scale span), R² = {:.8f}\n",
                 t.max_residual_hz, t.residual_sd_hz, t.nonlinearity, t.r_squared);
  const calib::BiasFit& b = c.bias;
  fmt::format_to(out, "Bias q(T̂) = Σ cᵢ·T̂ⁱ against T̂ = (f − f0)/k (eqs. 12, 16), order {} ({}):\n", b.order,
                 b.criterion);
  for (const auto& sc : b.scores)
    fmt::format_to(out, "  order {}: score {:.4g}, residual SD {:.4g} {}{}\n", sc.order, sc.score,
                   sc.residual_sd, unit, sc.order == b.order ? "  <- chosen" : "");
  for (std::size_t i = 0; i < b.coefficients.size(); ++i)
    fmt::format_to(out, "  c{} = {:.8g} ± {:.2g} {}{}\n", i, b.coefficients[i], b.std_errors[i], unit,
                   i == 0 ? "" : i == 1 ? "/°C" : fmt::format("/°C^{}", i));
  fmt::format_to(out, "  residuals ({}):", unit);
  for (double r : b.residuals) fmt::format_to(out, " {:.3g}", r);
  fmt::format_to(out, "\n  max |residual| = {:.3g} {}, residual SD = {:.3g} {}, R² = {:.8f}\n", b.max_residual, unit,
                 b.residual_sd, unit, b.r_squared);
  fmt::format_to(out, "Calibrated range: {:.6f} .. {:.6f} Hz (T̂ {:.2f} .. {:.2f} °C){}\n", c.freq_min_hz,
                 c.freq_max_hz, c.temp_hat_min_c, c.temp_hat_max_c,
                 run.points_table ? "" : ", the end plateaus widened by 3 SD of their frequency");
  return s;
}

}  // namespace resotherm::app
