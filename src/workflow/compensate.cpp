#include "resotherm/workflow/compensate.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <tuple>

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
#include "resotherm/workflow/ulog_topic.hpp"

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

core::OutOfRangePolicy range_policy(const std::string& text) {
  if (text == "clamp") return core::OutOfRangePolicy::clamp;
  if (text != "extrapolate" && text != "fail")
    throw RequestError(fmt::format("--out-of-range: expected extrapolate, clamp or fail, got '{}'", text));
  return core::OutOfRangePolicy::extrapolate;
}

namespace {

// One axis of the model bound to its columns (indices in the source).
struct Axis {
  core::Compensator<double> comp;
  std::size_t freq = 0, sensor = 0, rate = 0;
  bool uses_freq = true, uses_sensor = false, rate_term = false;
  std::string out_col;
};

// The model bound to a source's columns: what every sample runs through.
struct Plan {
  std::vector<Axis> axes;
  std::vector<std::string> rate_cols;
  bool timed = false, fail = false, clamp = false;
  std::size_t time = 0;
  std::string freq_unit, temp_unit;
  calib::LinearUnit freq_scale, temp_scale;
};

// The per-sample step of eq. (17), one axis, the columns' units made Hz and
// °C (the streaming file path and the in-memory path both run it). Returns
// why the sample cannot be written (and sets `blame` to the column at
// fault), or nullptr with `out` set.
const char* compensate_sample(Axis& ax, const Plan& p, double freq, double sensor, double rate, double dt_s,
                              double& out, std::size_t& blame) {
  const double f = ax.uses_freq ? freq * p.freq_scale.scale : 0.0;
  const double ts = ax.uses_sensor ? sensor * p.temp_scale.scale + p.temp_scale.offset : 0.0;
  const auto sample = ax.comp.apply(f, ts, rate, dt_s);  // eq. (17) with the model's terms
  const std::size_t thermometer = ax.uses_freq ? ax.freq : ax.sensor;
  if (!sample.in_range && p.fail) {
    blame = thermometer;
    return "outside the calibrated range (--out-of-range fail)";
  }
  if (!std::isfinite(sample.rate)) {
    blame = std::isfinite(sample.bias) ? ax.rate : thermometer;
    return "compensated rate is not finite";
  }
  out = sample.rate;
  return nullptr;
}

// The plan from the model, the request and a source's header (`Source`:
// has(name), column(name) → index, a DataError naming it when absent; name()
// for messages).
// The plan's policy and units (RequestError for a word they do not know),
// before any input is opened.
Plan plan_units(const model::GyroModel& model, const CompensateRequest& a) {
  Plan p;
  p.fail = a.out_of_range == "fail";
  p.clamp = range_policy(a.out_of_range) == core::OutOfRangePolicy::clamp;
  std::tie(p.freq_unit, p.freq_scale) =
      log_unit(a.freq_unit, model, "freq_unit", "Hz", calib::freq_unit, "--freq-unit", "Hz or kHz");
  std::tie(p.temp_unit, p.temp_scale) = log_unit(a.temp_unit, model, "temp_unit", "C", calib::temp_unit, "--temp-unit", "C or K");
  return p;
}

template <class Source>
Plan make_plan(const model::GyroModel& model, const std::string& model_name, const CompensateRequest& a,
               const Source& src) {
  Plan p = plan_units(model, a);
  const core::OutOfRangePolicy policy = range_policy(a.out_of_range);
  const bool several = model.axes.size() > 1;
  // Each axis's input and output columns.
  const CompensateRequest defaults;
  std::vector<std::string> freq_cols, out_cols;
  for (const model::AxisModel& m : model.axes) {
    p.rate_cols.push_back(several ? m.rate_col : a.rate_col);
    freq_cols.push_back(several && !m.freq_col.empty() ? m.freq_col : a.freq_col);
  }
  if (several) {
    p.rate_cols = per_axis(a.rate_col, defaults.rate_col, p.rate_cols, "--rate-col");
    refuse_repeated_names(p.rate_cols, "--rate-col");
    freq_cols = per_axis(a.freq_col, defaults.freq_col, freq_cols, "--freq-col", true);
    for (const std::string& r : p.rate_cols) out_cols.push_back(r + "_comp");
    out_cols = per_axis(a.out_col, defaults.out_col, out_cols, "--out-col");
    refuse_repeated_names(out_cols, "--out-col");
  } else {
    out_cols = {a.out_col};
  }
  const auto core_of = [&](const model::AxisModel& m) {
    try {
      return io::to_core<double>(m);
    } catch (const io::DataError& e) {
      throw io::DataError(fmt::format("{}: {}", model_name, e.what()));  // "model has 20 bias coefficients; ..."
    }
  };
  for (std::size_t i = 0; i < model.axes.size(); ++i) {
    const model::AxisModel& m = model.axes[i];
    Axis ax{core::Compensator<double>(core_of(m), policy), 0, 0, 0, true, false, false, {}};
    const bool sensor = m.thermometer.kind == model::ThermometerKind::sensor;
    ax.uses_freq = !sensor;
    ax.uses_sensor = sensor;
    ax.rate_term = m.bias.rate_term.has_value();
    if (ax.uses_freq) ax.freq = src.column(freq_cols[i]);
    if (sensor) {
      const std::string col = !a.sensor_col.empty() ? a.sensor_col : m.sensor_col;
      if (col.empty()) throw RequestError("the model's thermometer is a sensor: name its column with --sensor-col");
      ax.sensor = src.column(col);
    }
    ax.rate = src.column(p.rate_cols[i]);
    ax.out_col = out_cols[i];
    if (const char* why = io::column_name_problem(ax.out_col)) throw RequestError(fmt::format("--out-col: {}", why));
    if (src.has(ax.out_col))
      throw io::DataError(
          fmt::format("{}: already has a column '{}'; name another output column", src.name(), ax.out_col));
    p.axes.push_back(std::move(ax));
  }
  p.timed = !a.time_col.empty() && src.has(a.time_col);
  for (const Axis& ax : p.axes)
    if (ax.rate_term && !p.timed)
      throw io::DataError(fmt::format(
          "{}: the model has a temperature-rate term, which needs the time column '{}' (name it with --time-col)",
          src.name(), a.time_col));
  if (p.timed) p.time = src.column(a.time_col);
  return p;
}

struct CsvSource {
  const io::CsvReader& reader;
  bool has(const std::string& name) const { return reader.has_column(name); }
  std::size_t column(const std::string& name) const { return reader.column(name); }
  const std::string& name() const { return reader.path(); }
};
struct RecordSource {
  const LogRecord& record;
  bool has(const std::string& name) const { return record.has(name); }
  std::size_t column(const std::string& name) const { return record.index(name); }
  const std::string& name() const { return record.source; }
};

CompensateSummary summary_of(const Plan& p, const model::GyroModel& model) {
  CompensateSummary summary{p.axes.front().comp.samples(), {}, p.freq_unit, p.temp_unit, p.clamp};
  for (std::size_t i = 0; i < p.axes.size(); ++i) {
    const model::AxisModel& m = model.axes[i];
    const bool sensor = p.axes[i].uses_sensor;
    const auto given = [](double v, double none) { return std::isnan(v) ? none : v; };  // not_given
    summary.axes.push_back({p.rate_cols[i], p.axes[i].comp.out_of_range(),
                            sensor ? given(m.range.temp_hat_min_c, -INFINITY) : m.range.freq_min_hz,
                            sensor ? given(m.range.temp_hat_max_c, INFINITY) : m.range.freq_max_hz,
                            sensor ? "°C" : "Hz"});
  }
  return summary;
}

}  // namespace

CompensateSummary compensate_file(const CompensateRequest& a) {
  io::check_output_not_input(a.out, {a.model_path, a.input});
  const model::GyroModel model = io::read_model(a.model_path);
  (void)plan_units(model, a);  // a bad word before the input is opened
  io::CsvReader reader(a.input, {.delimiter = io::delimiter_option(a.delimiter)});
  Plan p = make_plan(model, a.model_path, a, CsvSource{reader});
  io::TimeOrder order;
  double last_time_s = 0.0;
  io::OutputFile out(a.out);
  std::string& buf = out.buffer();
  reader.append_plain(buf);  // the header, as it was (plain comma-separated CSV)
  for (const Axis& ax : p.axes) buf += ',' + ax.out_col;
  buf += '\n';
  bool first = true;
  while (reader.next()) {
    double dt_s = 0.0;
    if (p.timed) {
      const double t = reader.number(p.time) * a.time_scale_to_s;
      order.check(reader, p.time, t);
      dt_s = first ? 0.0 : t - last_time_s;
      last_time_s = t;
    }
    first = false;
    reader.append_plain(buf);
    for (Axis& ax : p.axes) {
      const double f = ax.uses_freq ? reader.number(ax.freq) : 0.0;
      const double ts = ax.uses_sensor ? reader.number(ax.sensor) : 0.0;
      double v = 0.0;
      std::size_t blame = 0;
      if (const char* why = compensate_sample(ax, p, f, ts, reader.number(ax.rate), dt_s, v, blame)) reader.fail(blame, why);
      buf += ',';
      io::append_number(buf, v);
    }
    buf += '\n';
    out.flush_if_large();
  }
  if (p.axes.front().comp.samples() == 0)
    throw io::DataError(fmt::format("{}: header only, no data rows", reader.path()));
  out.commit();
  return summary_of(p, model);
}

CompensatedColumns compensate_record(const model::GyroModel& model, const CompensateRequest& a, const LogRecord& log) {
  Plan p = make_plan(model, a.model_path.empty() ? std::string("model") : a.model_path, a, RecordSource{log});
  CompensatedColumns out;
  for (const Axis& ax : p.axes) {
    out.names.push_back(ax.out_col);
    out.values.emplace_back(log.rows());
  }
  double last_time_s = -INFINITY;
  for (std::size_t r = 0; r < log.rows(); ++r) {
    double dt_s = 0.0;
    if (p.timed) {
      const double t = log.number(p.time, r) * a.time_scale_to_s;
      if (!(t > last_time_s))  // io::TimeOrder's rule and words
        throw log.error(
            r, log.names[p.time],
            fmt::format("time does not increase ({} after {})", io::format_number(t), io::format_number(last_time_s)));
      dt_s = r == 0 ? 0.0 : t - last_time_s;
      last_time_s = t;
    }
    for (std::size_t i = 0; i < p.axes.size(); ++i) {
      Axis& ax = p.axes[i];
      const double f = ax.uses_freq ? log.number(ax.freq, r) : 0.0;
      const double ts = ax.uses_sensor ? log.number(ax.sensor, r) : 0.0;
      std::size_t blame = 0;
      if (const char* why = compensate_sample(ax, p, f, ts, log.number(ax.rate, r), dt_s, out.values[i][r], blame))
        throw log.error(r, log.names[blame], why);
    }
  }
  if (p.axes.front().comp.samples() == 0) throw io::DataError(fmt::format("{}: no data rows", log.source));
  out.summary = summary_of(p, model);
  return out;
}

CompensateSummary compensate_record_to_file(const CompensateRequest& a, const LogRecord& log) {
  io::check_output_not_input(a.out, {a.model_path, log.file});
  const model::GyroModel model = io::read_model(a.model_path);
  const CompensatedColumns c = compensate_record(model, a, log);
  io::OutputFile out(a.out);
  std::string& buf = out.buffer();
  for (std::size_t i = 0; i < log.names.size(); ++i) buf += (i ? "," : "") + log.names[i];
  for (const std::string& name : c.names) buf += ',' + name;
  buf += '\n';
  for (std::size_t r = 0; r < log.rows(); ++r) {
    if (log.row_text) {
      log.row_text(buf, r);
    } else {
      for (std::size_t i = 0; i < log.values.size(); ++i) {
        if (i) buf += ',';
        io::append_number(buf, log.values[i][r]);
      }
    }
    for (const auto& v : c.values) {
      buf += ',';
      io::append_number(buf, v[r]);
    }
    buf += '\n';
    out.flush_if_large();
  }
  out.commit();
  return c.summary;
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

CompensateSummary compensate_input_to_file(CompensateRequest request, const std::string& topic,
                                           const UlogOptionsGiven& given) {
  if (!ulog_topic_input(request.input, topic)) return compensate_file(request);
  const LogRecord log = read_ulog_topic(request.input, topic);
  if (!given.time_col) request.time_col = "timestamp";
  if (!given.time_unit) request.time_scale_to_s = 1e-6;
  return compensate_record_to_file(request, log);
}

}  // namespace resotherm::workflow
