#include "resotherm/workflow/compensate.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "resotherm/calib/log_units.hpp"
#include "resotherm/core/compensator.hpp"
#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/model_json.hpp"
#include "resotherm/io/number_text.hpp"
#include "resotherm/io/output_file.hpp"
#include "resotherm/io/time_order.hpp"
#include "resotherm/workflow/column_names.hpp"
#include "resotherm/workflow/request_error.hpp"

#include <vector>

namespace resotherm::workflow {
namespace {

// A column option for a model of several axes: the model's own names (`own`)
// unless the option was given other than its default: then one name per
// axis, in the model's order (or, with `shared`, one for all).
std::vector<std::string> per_axis(const std::string& given, const std::string& default_value,
                                  std::vector<std::string> own, const char* option, bool shared = false) {
  if (given == default_value) return own;
  std::vector<std::string> names = column_names(given, option);
  if (shared && names.size() == 1) names.resize(own.size(), names.front());
  if (names.size() != own.size())
    throw RequestError(fmt::format("{}: the model has {} axes: give {} names separated by commas, in the model's "
                                   "order ({}), or leave it out for the model's own",
                                   option, own.size(), own.size(), fmt::join(own, ",")));
  return names;
}

// A column's unit: as given, else the calibration log's (the model's
// provenance option `key`), else `base`; RequestError naming `option` for
// one that `parse` does not know.
template <class Parse>
std::pair<std::string, calib::LinearUnit> log_unit(const std::string& given, const model::GyroModel& m,
                                                   const char* key, const char* base, Parse parse,
                                                   const char* option, const char* expected) {
  std::string unit = given;
  if (unit.empty())
    for (const auto& [k, v] : m.provenance.options)
      if (k == key) unit = v;
  if (unit.empty()) unit = base;
  const auto u = parse(unit);
  if (!u) throw RequestError(fmt::format("{}: expected {}, got '{}'", option, expected, io::printable(unit)));
  return {unit, *u};
}

}  // namespace

CompensateSummary compensate_file(const CompensateRequest& a) {
  io::check_output_not_input(a.out, {a.model_path, a.input});
  const model::GyroModel model = io::read_model(a.model_path);
  core::OutOfRangePolicy policy = core::OutOfRangePolicy::extrapolate;
  if (a.out_of_range == "clamp") policy = core::OutOfRangePolicy::clamp;
  else if (a.out_of_range != "extrapolate" && a.out_of_range != "fail")
    throw RequestError("--out-of-range: expected extrapolate, clamp or fail, got '" + a.out_of_range + "'");
  const auto [freq_unit, freq_scale] =
      log_unit(a.freq_unit, model, "freq_unit", "Hz", calib::freq_unit, "--freq-unit", "Hz or kHz");
  const auto [temp_unit, temp_scale] =
      log_unit(a.temp_unit, model, "temp_unit", "C", calib::temp_unit, "--temp-unit", "C or K");
  io::CsvReader reader(a.input, {.delimiter = io::delimiter_option(a.delimiter)});
  struct Axis {
    core::Compensator<double> comp;
    std::size_t freq = 0, sensor = 0, rate = 0;
    bool uses_freq = true, uses_sensor = false, rate_term = false;
    std::string out_col;
  };
  std::vector<Axis> axes;
  const bool several = model.axes.size() > 1;
  // Each axis's input and output columns.
  const CompensateRequest defaults;
  std::vector<std::string> rate_cols, freq_cols, out_cols;
  for (const model::AxisModel& m : model.axes) {
    rate_cols.push_back(several ? m.rate_col : a.rate_col);
    freq_cols.push_back(several && !m.freq_col.empty() ? m.freq_col : a.freq_col);
  }
  if (several) {
    rate_cols = per_axis(a.rate_col, defaults.rate_col, rate_cols, "--rate-col");
    refuse_repeated_names(rate_cols, "--rate-col");
    freq_cols = per_axis(a.freq_col, defaults.freq_col, freq_cols, "--freq-col", true);
    for (const std::string& r : rate_cols) out_cols.push_back(r + "_comp");
    out_cols = per_axis(a.out_col, defaults.out_col, out_cols, "--out-col");
    refuse_repeated_names(out_cols, "--out-col");
  } else {
    out_cols = {a.out_col};
  }
  const auto core_of = [&](const model::AxisModel& m) {
    try {
      return io::to_core<double>(m);
    } catch (const io::DataError& e) {
      throw io::DataError(a.model_path + ": " + e.what());  // "model has 20 bias coefficients; ..."
    }
  };
  for (std::size_t i = 0; i < model.axes.size(); ++i) {
    const model::AxisModel& m = model.axes[i];
    Axis ax{core::Compensator<double>(core_of(m), policy), 0, 0, 0, true, false, false, {}};
    const bool sensor = m.thermometer.kind == model::ThermometerKind::sensor;
    ax.uses_freq = !sensor;
    ax.uses_sensor = sensor;
    ax.rate_term = m.bias.rate_term.has_value();
    if (ax.uses_freq) ax.freq = reader.column(freq_cols[i]);
    if (sensor) {
      const std::string col = !a.sensor_col.empty() ? a.sensor_col : m.sensor_col;
      if (col.empty()) throw RequestError("the model's thermometer is a sensor: name its column with --sensor-col");
      ax.sensor = reader.column(col);
    }
    ax.rate = reader.column(rate_cols[i]);
    ax.out_col = out_cols[i];
    if (const char* why = io::column_name_problem(ax.out_col)) throw RequestError("--out-col: " + std::string(why));
    if (reader.has_column(ax.out_col))
      throw io::DataError(reader.path() + ": already has a column '" + ax.out_col + "'; name another output column");
    axes.push_back(std::move(ax));
  }
  const bool timed = !a.time_col.empty() && reader.has_column(a.time_col);
  for (const Axis& ax : axes)
    if (ax.rate_term && !timed)
      throw io::DataError(reader.path() + ": the model has a temperature-rate term, which needs the time column '" +
                          a.time_col + "' (name it with --time-col)");
  const std::size_t time = timed ? reader.column(a.time_col) : 0;
  io::TimeOrder order;
  double last_time_s = 0.0;
  io::OutputFile out(a.out);
  std::string& buf = out.buffer();
  reader.append_plain(buf);  // the header, as it was (plain comma-separated CSV)
  for (const Axis& ax : axes) {
    buf += ',';
    buf += ax.out_col;
  }
  buf += '\n';
  bool first = true;
  while (reader.next()) {
    double dt_s = 0.0;
    if (timed) {
      const double t = reader.number(time) * a.time_scale_to_s;
      order.check(reader, time, t);
      dt_s = first ? 0.0 : t - last_time_s;
      last_time_s = t;
    }
    first = false;
    reader.append_plain(buf);
    for (Axis& ax : axes) {
      const double f = ax.uses_freq ? reader.number(ax.freq) * freq_scale.scale : 0.0;
      const double ts = ax.uses_sensor ? reader.number(ax.sensor) * temp_scale.scale + temp_scale.offset : 0.0;
      const auto sample = ax.comp.apply(f, ts, reader.number(ax.rate), dt_s);  // eq. (17) with the model's terms
      if (!sample.in_range && a.out_of_range == "fail")
        reader.fail(ax.uses_freq ? ax.freq : ax.sensor, "outside the calibrated range (--out-of-range fail)");
      if (!std::isfinite(sample.rate))
        reader.fail(std::isfinite(sample.bias) ? ax.rate : (ax.uses_freq ? ax.freq : ax.sensor),
                    "compensated rate is not finite");
      buf += ',';
      io::append_number(buf, sample.rate);
    }
    buf += '\n';
    out.flush_if_large();
  }
  if (axes.front().comp.samples() == 0) throw io::DataError(reader.path() + ": header only, no data rows");
  out.commit();
  CompensateSummary summary{axes.front().comp.samples(), {}, freq_unit, temp_unit,
                            policy == core::OutOfRangePolicy::clamp};
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const model::AxisModel& m = model.axes[i];
    const bool sensor = axes[i].uses_sensor;
    const auto given = [](double v, double none) { return std::isnan(v) ? none : v; };  // not_given
    summary.axes.push_back({rate_cols[i], axes[i].comp.out_of_range(),
                            sensor ? given(m.range.temp_hat_min_c, -INFINITY) : m.range.freq_min_hz,
                            sensor ? given(m.range.temp_hat_max_c, INFINITY) : m.range.freq_max_hz,
                            sensor ? "°C" : "Hz"});
  }
  return summary;
}

std::string compensate_summary_text(const CompensateSummary& s) {
  const auto axis_text = [&](const CompensateSummary::Axis& ax) {
    if (!std::isfinite(ax.min) && !std::isfinite(ax.max)) return std::string("no calibrated range in the model, none checked");
    return fmt::format("{} out of the calibrated range {:.6f} .. {:.6f} {} ({:.3g} %)", ax.out_of_range, ax.min, ax.max,
                       ax.unit, 100.0 * static_cast<double>(ax.out_of_range) / static_cast<double>(s.samples));
  };
  std::string text = fmt::format("{} samples", s.samples);
  if (s.axes.size() == 1) {
    text += ", " + axis_text(s.axes.front());
  } else {
    for (const auto& ax : s.axes) text += fmt::format("; {}: {}", ax.name, axis_text(ax));
  }
  const bool outside = std::any_of(s.axes.begin(), s.axes.end(), [](const auto& ax) { return ax.out_of_range > 0; });
  if (outside) text += s.clamped ? "; those held at the range's ends" : ", compensated anyway";
  if (s.freq_unit != "Hz") text += "; frequency read in " + s.freq_unit;
  if (s.temp_unit != "C") text += "; temperature read in " + s.temp_unit;
  return text;
}

}  // namespace resotherm::workflow
