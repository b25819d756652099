// The commands' pipelines for Python: `stability`, `adev` and `noise` on a
// mapping of columns (column_data.hpp) or a file (read_rate_input), through
// the workflow's run halves (rate_records, then assess_stability / analyse_allan /
// analyse_noise on the records: the command's steps and checks, so its
// numbers bit for bit), and read_log (a CSV or one ULog topic as columns).
#include <fmt/core.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "column_data.hpp"
#include "python_words.hpp"
#include "resotherm/io/column_scan.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/ulog_reader.hpp"
#include "resotherm/model/rate_unit_label.hpp"
#include "resotherm/workflow/allan_analysis.hpp"
#include "resotherm/workflow/noise_analysis.hpp"
#include "resotherm/workflow/rate_input.hpp"
#include "resotherm/workflow/rate_record.hpp"
#include "resotherm/workflow/request_error.hpp"
#include "resotherm/workflow/stability.hpp"

namespace resotherm::python {

namespace {

// Where the columns come from, as Python gave them.
struct ColumnsIn {
  py::handle data;    // a mapping of columns, or a file's path (str)
  std::string label;  // the argument's name ("data"), the array's for one array, or the path
  std::vector<std::string> columns;
  std::optional<std::string> time_col;
  std::optional<double> rate_hz;
  std::optional<std::string> unit;
  bool skip_missing = false;
  double time_jitter = 0.01;
  std::optional<std::string> topic;
};

// A file read as the command reads --input (a CSV, or a ULog's topic with
// its defaults: workflow::read_rate_input), so its numbers bit for bit.
std::vector<workflow::RateRecord> file_records(const ColumnsIn& in) {
  workflow::RateSource source;
  source.input = in.data.cast<std::string>();
  source.topic = in.topic.value_or("");
  source.column = in.columns.front();
  source.time_col = in.time_col;
  source.rate_hz = in.rate_hz;
  if (in.unit) source.unit = model::rate_unit_label(*in.unit);
  source.skip_missing = in.skip_missing;
  source.time_jitter = in.time_jitter;
  py::gil_scoped_release release;
  return workflow::read_rate_input(source, in.columns);
}

std::vector<workflow::RateRecord> records(const ColumnsIn& in) {
  if (py::isinstance<py::str>(in.data)) return file_records(in);
  ColumnOptions options{.argument = in.label, .columns = in.columns};
  if (in.time_col) options.columns.push_back(*in.time_col);
  ColumnData d = columns_from_python(in.data, options);
  workflow::RateArrays a;
  a.label = in.label;
  a.columns = in.columns;
  for (std::size_t k = 0; k < in.columns.size(); ++k) a.values.push_back(std::move(d.columns[k]));
  if (in.time_col) {
    a.time_column = *in.time_col;
    a.time_s = std::move(d.columns.back());
  }
  a.rate_hz = in.rate_hz;
  if (in.unit) a.unit = model::rate_unit_label(*in.unit);
  a.skip_missing = in.skip_missing;
  a.time_jitter = in.time_jitter;
  py::gil_scoped_release release;
  return workflow::rate_records(std::move(a));
}

py::dict analysis_dict(const workflow::AllanAnalysis& a, core::RateUnit unit) {
  const analysis::DeviationResult& r = a.deviation;
  const auto& u = a.uncertainty;
  py::dict d;
  d["stat"] = std::string(analysis::name(a.request.stat));
  d["statistic"] = std::string(workflow::long_name(a.request.stat));
  d["tau0_s"] = a.record.tau0_s;
  d["n_samples"] = a.n_samples;
  d["mean"] = a.mean;
  d["tau_s"] = to_numpy(r.tau_s);
  d["m"] = to_numpy_i64(r.m);
  d["n_terms"] = to_numpy_i64(r.n_terms);
  d["deviation"] = to_numpy(r.deviation);
  std::vector<std::int64_t> alpha;
  std::vector<double> alpha_float;
  std::vector<std::string> method;
  for (const auto& e : u.noise) {
    alpha.push_back(e.alpha);
    alpha_float.push_back(e.alpha_float);
    method.push_back(analysis::noise_method_name(e.method));
  }
  d["alpha"] = to_numpy(alpha);
  d["alpha_float"] = to_numpy(alpha_float);
  d["alpha_method"] = method;
  d["edf"] = to_numpy(u.ci.edf);
  d["ci_low"] = to_numpy(u.ci.ci_low);
  d["ci_high"] = to_numpy(u.ci.ci_high);
  d["confidence"] = u.ci.confidence;
  d["noise_parameters"] = u.params ? py::object(noise_parameters_dict(*u.params, unit)) : py::object(py::none());
  d["json"] = workflow::allan_json(a);
  d["text"] = workflow::allan_text(a);
  return d;
}

workflow::InputKind input_kind(const std::string& data_type) {
  if (data_type == "phase") return workflow::InputKind::angle;
  if (data_type == "rate" || data_type == "freq") return workflow::InputKind::rate;
  throw py::value_error(fmt::format("data_type must be 'rate', 'freq' or 'phase', not '{}'", data_type));
}

// `resotherm adev` on one column: workflow::analyse_allan's run half.
py::dict deviation_analysis(py::handle data, const std::string& label, const std::string& col,
                            std::optional<std::string> time_col, std::optional<double> rate_hz,
                            const std::string& stat, const std::string& taus, const std::string& data_type,
                            double confidence, std::optional<std::string> unit, const std::string& missing,
                            double time_jitter, std::optional<std::string> topic) {
  if (missing != "error" && missing != "skip")
    throw py::value_error(fmt::format("missing must be error or skip, not '{}'", missing));
  workflow::AllanRequest request;
  request.stat = parse_statistic(stat);
  request.taus = taus;
  request.confidence = confidence;
  request.kind = input_kind(data_type);
  request.source.input = label;
  request.source.topic = topic.value_or("");
  request.source.column = col;
  request.source.time_col = time_col;
  request.source.rate_hz = rate_hz;
  if (unit) request.source.unit = model::rate_unit_label(*unit);
  request.source.skip_missing = missing == "skip";
  request.source.time_jitter = time_jitter;
  return in_python_words([&] {
    std::vector<workflow::RateRecord> r =
        records({data, label, {col}, time_col, rate_hz, unit, missing == "skip", time_jitter, topic});
    workflow::AllanAnalysis a;
    {
      py::gil_scoped_release release;
      a = workflow::analyse_allan(request, std::move(r.front()));
    }
    return analysis_dict(a, a.record.unit.unit);
  });
}

// `resotherm stability`: workflow::assess_stability's run half.
py::dict stability(py::handle data, const std::string& label, const std::string& col,
                   std::optional<std::string> time_col, std::optional<double> rate_hz, double tau_s,
                   std::optional<std::string> unit, double time_jitter, std::optional<std::string> topic) {
  return in_python_words([&] {
    std::vector<workflow::RateRecord> r =
        records({data, label, {col}, time_col, rate_hz, unit, false, time_jitter, topic});
    const workflow::StabilityAssessment s = workflow::assess_stability(std::move(r.front()), tau_s);
    py::dict d;
    d["json"] = workflow::stability_json(s);
    d["text"] = workflow::stability_text(s);
    return d;
  });
}

// `resotherm noise`: workflow::analyse_noise's run half.
py::dict noise(py::handle data, const std::string& label, const std::vector<std::string>& cols,
               std::optional<std::string> time_col, std::optional<double> rate_hz, std::optional<std::string> unit,
               double confidence, double time_jitter, std::optional<std::string> topic) {
  workflow::NoiseRequest request;
  request.source.input = label;
  request.source.topic = topic.value_or("");
  request.source.time_col = time_col;
  request.source.rate_hz = rate_hz;
  if (unit) request.source.unit = model::rate_unit_label(*unit);
  request.source.time_jitter = time_jitter;
  request.columns = cols;
  request.confidence = confidence;
  return in_python_words([&] {
    if (cols.empty()) throw workflow::RequestError("give the gyro columns: --col a,b,c");
    std::vector<workflow::RateRecord> r = records({data, label, cols, time_col, rate_hz, unit, false, time_jitter, topic});
    workflow::NoiseAnalysis a;
    {
      py::gil_scoped_release release;
      a = workflow::analyse_noise(request, std::move(r));
    }
    py::dict d;
    d["json"] = workflow::noise_json(a);
    d["text"] = workflow::noise_text(a);
    return d;
  });
}

// A CSV file's columns (every column, as numbers), or a ULog topic's
// fields as pyulog flattens them, with time_s (the timestamp in s) first.
py::object read_log(const std::string& path, std::optional<std::string> topic, bool as_dataframe) {
  ColumnData out;
  if (io::is_ulog_file(path) || topic) {
    std::string name;
    unsigned instance = 0;
    io::UlogLog log;
    if (!topic) {
      log = io::read_ulog(path, {.keep_info = false, .keep_messages = false});
      std::string known;
      for (const auto& t : log.topics) known += fmt::format("{}{}:{}", known.empty() ? "" : ", ", t.name, t.multi_id);
      throw py::value_error(fmt::format("{} is a ULog: give topic=, one of {}", path, known));
    }
    if (!io::parse_topic_spec(*topic, name, instance))
      throw py::value_error(fmt::format("topic must be NAME or NAME:INSTANCE, not '{}'", *topic));
    {
      py::gil_scoped_release release;
      log = io::read_ulog(path, {.topics = {name}, .keep_info = false, .keep_messages = false});
    }
    const io::UlogTopic& t = log.topic(name, instance);
    std::vector<double> time_s(t.row_count());
    for (std::size_t r = 0; r < t.row_count(); ++r) time_s[r] = static_cast<double>(t.timestamp_us(r)) * 1e-6;
    out.add("time_s", std::move(time_s));
    for (std::size_t f = 0; f < t.fields.size(); ++f) {
      std::vector<double> v(t.row_count());
      for (std::size_t r = 0; r < t.row_count(); ++r) v[r] = t.value(f, r);
      out.add(t.fields[f].name, std::move(v));
    }
  } else {
    const std::vector<std::string> header = io::read_header(path);
    io::ScannedColumns cols;
    {
      py::gil_scoped_release release;
      cols = io::scan_columns(path, header, {});
    }
    for (std::size_t k = 0; k < header.size(); ++k) out.add(header[k], std::move(cols.values[k]));
  }
  return columns_to_python(out, as_dataframe);
}

}  // namespace

void add_workflow(py::module_& m) {
  m.def("deviation_analysis", &deviation_analysis, py::arg("data"), py::arg("label"), py::arg("col"),
        py::arg("time_col"), py::arg("rate_hz"), py::arg("stat"), py::arg("taus"), py::arg("data_type"),
        py::arg("confidence"), py::arg("unit"), py::arg("missing"), py::arg("time_jitter"), py::arg("topic"));
  m.def("stability", &stability, py::arg("data"), py::arg("label"), py::arg("col"), py::arg("time_col"),
        py::arg("rate_hz"), py::arg("tau_s"), py::arg("unit"), py::arg("time_jitter"), py::arg("topic"));
  m.def("noise", &noise, py::arg("data"), py::arg("label"), py::arg("cols"), py::arg("time_col"), py::arg("rate_hz"),
        py::arg("unit"), py::arg("confidence"), py::arg("time_jitter"), py::arg("topic"));
  m.def("read_log", &read_log, py::arg("path"), py::arg("topic"), py::arg("as_dataframe"));
}

}  // namespace resotherm::python
