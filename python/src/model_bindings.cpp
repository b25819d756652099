// The calibration side for Python: simulate a log, calibrate a model (the
// `calibrate` workflow's run half on arrays, or a file), compensate arrays
// (the `compensate` workflow's in-memory run half), the model object (MODEL.json
// round trip, docs/model-format.md) and its vectorised compensation (seed paper eq. (17)), the
// HTML report.
#include <fmt/core.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "column_data.hpp"
#include "python_words.hpp"
#include "resotherm/core/compensator.hpp"
#include "resotherm/model/rate_unit_label.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/model_json.hpp"
#include "resotherm/io/number_text.hpp"
#include "resotherm/model/gyro_model.hpp"
#include "resotherm/sim/gyro_simulator.hpp"
#include "resotherm/sim/scenario.hpp"
#include "resotherm/sim/sim_table.hpp"
#include "resotherm/workflow/calibrate.hpp"
#include "resotherm/workflow/calibration_summary.hpp"
#include "resotherm/workflow/column_names.hpp"
#include "resotherm/workflow/compensate.hpp"
#include "resotherm/workflow/log_record.hpp"
#include "resotherm/workflow/report.hpp"
#include "resotherm/workflow/request_error.hpp"
#include "resotherm/workflow/simulation.hpp"
#include "resotherm/workflow/calibration_input.hpp"
#include "resotherm/workflow/topic_option.hpp"
#include "resotherm/workflow/ulog_topic.hpp"

namespace resotherm::python {

namespace {


py::dict simulate(const std::string& scenario, std::uint64_t seed, double duration_s, double rate_hz,
                  const std::string& profile) {
  const sim::Scenario s = workflow::resolve_scenario(scenario, profile, duration_s, rate_hz);
  py::dict out;
  if (s.extended()) {
    sim::SimTable t;
    {
      py::gil_scoped_release release;
      t = sim::simulate_table(s, seed);
    }
    for (std::size_t c = 0; c < t.names.size(); ++c) out[py::str(t.names[c])] = to_numpy(t.columns[c]);
    return out;
  }
  // The ten columns of `resotherm simulate` (workflow::sim_csv_header()).
  std::vector<std::vector<double>> cols(10);
  {
    py::gil_scoped_release release;
    sim::GyroSimulator simulator(s, seed);
    for (auto& c : cols) c.reserve(simulator.sample_count());
    sim::SimSample x;
    while (simulator.next(x)) {
      const double v[] = {x.time_s,          x.chamber_temp_c,   x.case_temp_c,  x.freq_hz,
                          x.rate_dph,        x.resonator_temp_c, x.true_case_temp_c,
                          x.true_freq_hz,    x.true_bias_dph,    x.true_rate_dph};
      for (std::size_t c = 0; c < 10; ++c) cols[c].push_back(v[c]);
    }
  }
  std::string header = workflow::sim_csv_header();
  header.pop_back();  // '\n'
  std::size_t c = 0, start = 0;
  while (c < 10) {
    const std::size_t comma = header.find(',', start);
    out[py::str(header.substr(start, comma - start))] = to_numpy(cols[c++]);
    start = comma + 1;
  }
  return out;
}

struct Calibrated {
  model::GyroModel model;
  std::string summary;
  std::vector<std::string> warnings, notes;
  std::size_t rows = 0;
  double stability_after = NAN, stability_tau_s = NAN;
};

// The options of `resotherm calibrate`, as resotherm/_pipelines.py hands
// them over (checked there, in the command's spelling: "x,y,z" for several
// columns, 0 for an automatic order or time constant).
workflow::CalibrateArgs calibrate_args(const py::dict& options) {
  workflow::CalibrateArgs a;
  for (const auto& [k, v] : options) {
    const std::string key = py::str(k);
    const auto text = [&] { return v.cast<std::string>(); };
    if (key == "time_col") a.time_col = text();
    else if (key == "freq_col") a.freq_col = text();
    else if (key == "rate_col") a.rate_col = text();
    else if (key == "temp_col") a.temp_col = text();
    else if (key == "sensor_col") a.sensor_col = text();
    else if (key == "ref_rate_col") a.ref_rate_col = text();
    else if (key == "method") a.method = text();
    else if (key == "time_unit") a.time_unit = text();
    else if (key == "freq_unit") a.freq_unit = text();
    else if (key == "temp_unit") a.temp_unit = text();
    else if (key == "rate_unit") a.rate_unit = workflow::rate_unit_option(text());
    else if (key == "unit_id") a.unit_id = text();
    else if (key == "bias_order") a.bias_order = v.cast<int>();
    else if (key == "sf_order") a.series.scale_factor_order = v.cast<int>();
    else if (key == "rate_tau") a.series.filter_tau_s = v.cast<double>();
    else if (key == "rate_term")
      a.series.rate_term = text() == "on" ? calib::TermChoice::on : text() == "off" ? calib::TermChoice::off
                                                                                   : calib::TermChoice::automatic;
    else if (key == "no_reference") a.no_reference = v.cast<bool>();
    else if (key == "strict") a.strict = v.cast<bool>();
    else if (key == "points") a.points = v.cast<bool>();
    else if (key == "outlier_threshold") a.series.outliers.threshold = v.cast<double>();
    else if (key == "max_outliers") a.series.outliers.max_fraction = v.cast<double>();
    else if (key == "window_s") a.plateau.window_s = v.cast<double>();
    else if (key == "settle_rate") a.plateau.max_temp_rate_c_per_min = v.cast<double>();
    else if (key == "min_settled_s") a.plateau.min_settled_s = v.cast<double>();
    else throw py::type_error(fmt::format("calibrate() got an unexpected keyword argument '{}'", key));
  }
  return a;
}

// A mapping of column name → 1-D array (column_data.hpp) as a record in
// memory: messages name "data, row I" (0-based, Python's index).
workflow::LogRecord data_record(py::handle data) {
  ColumnData d = columns_from_python(data, {.argument = "data", .columns = {}, .accept_bool = false, .allow_empty = false, .skip_non_numeric = true});
  workflow::LogRecord r;
  r.source = "data";
  r.first_row = 0;
  r.names = std::move(d.names);
  r.values = std::move(d.columns);
  return r;
}

Calibrated calibrated(const workflow::CalibrateRun& run) {
  return {run.model, workflow::calibration_summary(run), workflow::calibration_warnings(run), run.notes, run.rows,
          run.stability_after, run.stability_tau_s};
}

// `resotherm calibrate` on arrays: the command's run half (calibrate_log)
// on the arrays as a record, no file written; or, with `input`, the
// command's own read of that CSV file or ULog topic (read_calibration_input:
// time `timestamp` in µs and PX4's gyro fields in rad/s unless the options
// say otherwise).
Calibrated calibrate(py::handle data, const py::dict& options, const std::string& input, const std::string& topic,
                     const std::string& delimiter) {
  workflow::CalibrateArgs args = calibrate_args(options);
  args.delimiter = delimiter;
  if (!input.empty()) {
    args.input = input;
    const workflow::UlogOptionsGiven given{.time_col = options.contains("time_col"),
                                           .time_unit = options.contains("time_unit"),
                                           .rate_unit = options.contains("rate_unit")};
    py::gil_scoped_release release;
    workflow::CalibrationLog log = workflow::read_calibration_input(args, topic, given);
    return calibrated(workflow::calibrate_log(std::move(log), args));
  }
  if (!topic.empty()) throw py::value_error("topic is for a ULog input (FILE.ulg)");
  const workflow::LogRecord record = data_record(data);
  py::gil_scoped_release release;
  return calibrated(workflow::calibrate_log(workflow::calibration_log(record, args), args));
}

// `resotherm compensate` on arrays: the command's in-memory run half
// (compensate_record, the per-sample step of the file path); returns the
// compensated columns' names, arrays and the summary line.
py::tuple compensate_data(const model::GyroModel& model, py::handle data, const py::dict& options) {
  workflow::CompensateRequest r;
  for (const auto& [k, v] : options) {
    const std::string key = py::str(k);
    if (key == "freq_col") r.freq_col = v.cast<std::string>();
    else if (key == "rate_col") r.rate_col = v.cast<std::string>();
    else if (key == "out_col") r.out_col = v.cast<std::string>();
    else if (key == "time_col") r.time_col = v.cast<std::string>();
    else if (key == "sensor_col") r.sensor_col = v.cast<std::string>();
    else if (key == "out_of_range") r.out_of_range = v.cast<std::string>();
    else if (key == "time_scale_to_s") r.time_scale_to_s = v.cast<double>();
    else if (key == "freq_unit") r.freq_unit = v.cast<std::string>();
    else if (key == "temp_unit") r.temp_unit = v.cast<std::string>();
    else throw py::type_error(fmt::format("compensate() got an unexpected keyword argument '{}'", key));
  }
  const workflow::LogRecord record = data_record(data);
  workflow::CompensatedColumns c;
  {
    py::gil_scoped_release release;
    c = workflow::compensate_record(model, r, record);
  }
  py::list arrays;
  for (const auto& v : c.values) arrays.append(to_numpy(v));
  return py::make_tuple(c.names, arrays, workflow::compensate_summary_text(c.summary));
}

const model::AxisModel& axis_of(const model::GyroModel& m, std::size_t axis) {
  if (axis >= m.axes.size()) throw py::index_error(fmt::format("axis {} of a model with {}", axis, m.axes.size()));
  return m.axes[axis];
}

// Eq. (17) per sample, as `resotherm compensate` does it (the same core
// compensator, Δt from the time column, 0 for the first sample).
py::array_t<double> compensate(const model::GyroModel& model, const InArray& freq_hz, const InArray& rate,
                               py::object time_s, py::object sensor_temp_c, std::size_t axis,
                               const std::string& out_of_range) {
  const model::AxisModel& ax = axis_of(model, axis);
  const core::OutOfRangePolicy policy = workflow::range_policy(out_of_range);
  const bool sensor = ax.thermometer.kind == model::ThermometerKind::sensor;
  const auto r = view(rate, "rate");
  std::span<const double> f, t, ts;
  InArray t_arr, s_arr;
  if (!sensor) f = view(freq_hz, "freq_hz");
  if (!time_s.is_none()) {
    t_arr = InArray::ensure(time_s);
    if (!t_arr) throw py::error_already_set();
    t = view(t_arr, "time_s");
  }
  if (sensor) {
    if (sensor_temp_c.is_none())
      throw workflow::RequestError("the model's thermometer is a sensor: give sensor_temp_c");
    s_arr = InArray::ensure(sensor_temp_c);
    if (!s_arr) throw py::error_already_set();
    ts = view(s_arr, "sensor_temp_c");
  }
  if (ax.bias.rate_term && t.empty())
    throw io::DataError("the model has a temperature-rate term, which needs time_s");
  const std::size_t n = r.size();
  if ((!sensor && f.size() != n) || (!t.empty() && t.size() != n) || (sensor && ts.size() != n))
    throw py::value_error("freq_hz, rate, time_s and sensor_temp_c must have the same length");
  core::Compensator<double> comp(io::to_core<double>(ax), policy);
  py::array_t<double> out(static_cast<py::ssize_t>(n));
  double* o = out.mutable_data();
  std::size_t bad = n, outside = n;
  {
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < n; ++i) {
      const double dt_s = t.empty() || i == 0 ? 0.0 : t[i] - t[i - 1];
      const auto s = comp.apply(sensor ? 0.0 : f[i], sensor ? ts[i] : 0.0, r[i], dt_s);
      if (!s.in_range && outside == n) outside = i;
      if (!std::isfinite(s.rate) && bad == n) bad = i;
      o[i] = s.rate;
    }
  }
  if (out_of_range == "fail" && outside < n)
    throw io::DataError(fmt::format("sample {}: outside the calibrated range (out_of_range fail)", outside));
  if (bad < n) throw io::DataError(fmt::format("sample {}: compensated rate is not finite", bad));
  return out;
}

py::dict quality(const model::AxisModel& a) {
  py::dict d;
  const auto& t = a.thermometer;
  d["k_std_error_hz_per_c"] = t.k_std_error_hz_per_c;
  d["f0_std_error_hz"] = t.f0_std_error_hz;
  d["thermometer_max_residual_hz"] = t.max_residual_hz;
  d["thermometer_residual_sd_hz"] = t.residual_sd_hz;
  d["thermometer_r_squared"] = t.r_squared;
  d["nonlinearity"] = t.nonlinearity;
  d["bias_max_residual"] = a.bias.max_residual;
  d["bias_residual_sd"] = a.bias.residual_sd;
  d["bias_r_squared"] = a.bias.r_squared;
  return d;
}

std::string model_repr(const model::GyroModel& m) {
  const auto& a = m.axis();
  std::string coef;
  for (double c : a.bias.coefficients) coef += (coef.empty() ? "" : ", ") + io::format_number(c);
  std::string s = "<resotherm.Model " + std::string(core::thermometer_kind_name(a.thermometer.kind)) + " thermometer";
  if (a.thermometer.kind == model::ThermometerKind::frequency)
    s += ": k = " + io::format_number(a.thermometer.k_hz_per_c) + " Hz/°C, f0 = " +
         io::format_number(a.thermometer.f0_hz) + " Hz (thermometer R² " + io::format_number(a.thermometer.r_squared) +
         ", max residual " + io::format_number(a.thermometer.max_residual_hz) + " Hz)";
  const std::string rate_unit = model::symbol(m.units.rate);
  s += "; bias coefficients [" + coef + "] " + rate_unit + " per x^i (R² " + io::format_number(a.bias.r_squared) +
       ", residual SD " + io::format_number(a.bias.residual_sd) + " " + rate_unit + ")";
  if (m.axes.size() > 1) s += fmt::format("; {} axes", m.axes.size());
  return s + ">";
}

}  // namespace

void add_model(py::module_& m) {
  py::class_<model::GyroModel>(m, "Model", py::dynamic_attr(), "A calibrated gyro model (MODEL.json v2).")
      .def_static(
          "from_json", [](const std::string& text) { return io::model_from_json(text, "model JSON"); },
          py::arg("text"), "The model from MODEL.json text (version 1 or 2).")
      .def_static("read", &io::read_model, py::arg("path"), "The model from a MODEL.json file.")
      .def("to_json", &io::model_to_json, "The MODEL.json v2 text, as `resotherm calibrate` writes it.")
      .def("to_dict", [](const model::GyroModel& g) { return py::module_::import("json").attr("loads")(io::model_to_json(g)); },
           "MODEL.json's structure as Python objects (json.loads of to_json()).")
      .def("write", [](const model::GyroModel& g, const std::string& path) { io::write_model(path, g); },
           py::arg("path"))
      .def_property_readonly("n_axes", [](const model::GyroModel& g) { return g.axes.size(); })
      .def_property_readonly("method", [](const model::GyroModel& g) { return g.method; })
      .def_property_readonly("rate_unit", [](const model::GyroModel& g) { return model::symbol(g.units.rate); })
      .def_property_readonly("thermometer_kind",
                             [](const model::GyroModel& g) { return std::string(core::thermometer_kind_name(g.axis().thermometer.kind)); })
      .def_property_readonly("k_hz_per_c", [](const model::GyroModel& g) { return g.axis().thermometer.k_hz_per_c; })
      .def_property_readonly("f0_hz", [](const model::GyroModel& g) { return g.axis().thermometer.f0_hz; })
      .def_property_readonly("coefficients",
                             [](const model::GyroModel& g) { return to_numpy(g.axis().bias.coefficients); },
                             "Bias polynomial q(x), ascending powers, the rate's unit.")
      .def_property_readonly("bias_order", [](const model::GyroModel& g) {
        const auto& b = g.axis().bias;
        return b.order >= 0 ? b.order : static_cast<int>(b.coefficients.size()) - 1;
      })
      .def_property_readonly("freq_range_hz", [](const model::GyroModel& g) {
        return py::make_tuple(g.axis().range.freq_min_hz, g.axis().range.freq_max_hz);
      })
      .def_property_readonly("quality", [](const model::GyroModel& g) { return quality(g.axis()); })
      .def("temperature_c",
           [](const model::GyroModel& g, const InArray& freq_hz) {
             const auto& t = g.axis().thermometer;
             const auto f = view(freq_hz, "freq_hz");
             std::vector<double> out(f.size());
             for (std::size_t i = 0; i < f.size(); ++i) out[i] = (f[i] - t.f0_hz) / t.k_hz_per_c;  // eq. (16)
             return to_numpy(out);
           },
           py::arg("freq_hz"), "T̂ = (f − f0)/k, °C (seed paper eq. (16)).")
      .def("compensate", &compensate, py::arg("freq_hz"), py::arg("rate"), py::arg("time_s") = py::none(),
           py::arg("sensor_temp_c") = py::none(), py::arg("axis") = 0, py::arg("out_of_range") = "extrapolate",
           "The compensated rate (S − q(x) − d·ẋ)/SF(x) per sample (seed paper eq. (17)), as `resotherm "
           "compensate` computes it; the GIL is released.")
      .def("__repr__", &model_repr);

  py::class_<Calibrated>(m, "_Calibrated")
      .def_readonly("model", &Calibrated::model)
      .def_readonly("summary", &Calibrated::summary)
      .def_readonly("warnings", &Calibrated::warnings)
      .def_readonly("notes", &Calibrated::notes)
      .def_readonly("rows", &Calibrated::rows)
      .def_readonly("stability_after", &Calibrated::stability_after)
      .def_readonly("stability_tau_s", &Calibrated::stability_tau_s);
  m.def("calibrate", in_python_words_of(&calibrate), py::arg("data"), py::arg("options"), py::arg("input"),
        py::arg("topic"), py::arg("delimiter"));
  m.def("compensate", in_python_words_of(&compensate_data), py::arg("model"), py::arg("data"), py::arg("options"));
  m.def("simulate", &simulate, py::arg("scenario"), py::arg("seed"), py::arg("duration_s"), py::arg("rate_hz"),
        py::arg("profile"));
  m.def("scenarios", &sim::scenario_names);
  m.def(
      "report",
      [](const std::string& out_dir, py::object model, const std::string& model_path, const std::string& chamber,
         const std::string& run, const std::string& topic, const std::string& temp_col, double tau_s,
         const std::string& title) {
        workflow::ReportRequest r;
        if (!model.is_none()) r.model = model.cast<model::GyroModel>();
        r.model_path = model_path;
        r.chamber_path = chamber;
        r.run_path = run;
        r.topic = topic;  // PX4 ULogs: the topic read from each (time `timestamp`, µs)
        if (!temp_col.empty()) r.columns.chamber_temp = temp_col;
        r.tau_s = tau_s;
        r.title = title;
        const workflow::ReportSummary s = in_python_words([&] { return workflow::write_report(r, out_dir); });
        py::dict d;
        d["index"] = s.index.string();
        d["figures"] = s.figures;
        d["run_samples"] = s.run_samples;
        d["stability_before"] = s.stability_before;
        d["stability_after"] = s.stability_after;
        d["tau_s"] = s.tau_s;
        d["rate_unit"] = s.rate_unit;
        return d;
      },
      py::arg("out_dir"), py::arg("model"), py::arg("model_path"), py::arg("chamber"), py::arg("run"),
      py::arg("topic"), py::arg("temp_col"), py::arg("tau_s"), py::arg("title"));
}

}  // namespace resotherm::python
