#include "resotherm/workflow/export.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "resotherm/core/polynomial.hpp"
#include "resotherm/firmware/ardupilot_params.hpp"
#include "resotherm/firmware/autopilot_bias.hpp"
#include "resotherm/firmware/c_export.hpp"
#include "resotherm/firmware/px4_params.hpp"
#include "resotherm/fit/least_squares.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/model_json.hpp"
#include "resotherm/io/output_file.hpp"
#include "resotherm/model/rate_unit_label.hpp"
#include "resotherm/version.hpp"
#include "resotherm/workflow/request_error.hpp"

namespace resotherm::workflow {

namespace {

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

firmware::ExportModel to_export_model(const model::GyroModel& model, std::size_t axis_index, const std::string& path) {
  if (axis_index >= model.axes.size())
    throw io::DataError(fmt::format("{}: the model has {} axes, no axis {}", path, model.axes.size(), axis_index));
  const model::AxisModel& a = model.axes[axis_index];
  firmware::ExportModel m;
  m.kind = a.thermometer.kind;
  m.k_hz_per_c = a.thermometer.k_hz_per_c;
  m.f0_hz = a.thermometer.f0_hz;
  m.freq_ref_hz = a.thermometer.freq_ref_hz;
  m.bias_coefficients = a.bias.coefficients;
  if (a.bias.rate_term) m.rate_term = firmware::RateTerm{a.bias.rate_term->coefficient, a.bias.rate_term->filter_tau_s};
  if (a.scale_factor) m.scale_factor_ppm = a.scale_factor->coefficients_ppm;
  // The runtime input's range: °C for a sensor model, else Hz.
  if (a.thermometer.kind == model::ThermometerKind::sensor) {
    m.range_min = a.range.temp_hat_min_c;
    m.range_max = a.range.temp_hat_max_c;
  } else {
    m.range_min = a.range.freq_min_hz;
    m.range_max = a.range.freq_max_hz;
  }
  if (model.units.rate != model::RateUnitLabel{}) m.rate_unit = model.units.rate;
  m.frequency_unit = model.units.frequency;
  m.temperature_unit = model.units.temperature;
  m.provenance.push_back("model: " + path + (a.name.empty() ? "" : ", axis " + a.name));
  const model::Provenance& p = model.provenance;
  for (const auto& [key, value] : {std::pair<const char*, const std::string&>{"unit_id", p.unit_id},
                                   {"date", p.date}, {"resotherm_version", p.resotherm_version},
                                   {"input", p.input}, {"input_sha256", p.input_sha256}, {"made_by", p.made_by}})
    if (!value.empty()) m.provenance.push_back(std::string("provenance.") + key + ": " + value);
  return m;
}

AutopilotCubic autopilot_cubic(const firmware::ExportModel& axis) {
  AutopilotCubic out;
  out.model = axis;
  if (axis.kind != firmware::ThermometerKind::sensor) return out;  // refused by the exporter, with its reason
  out.dropped_rate_term = axis.rate_term;
  out.model.rate_term.reset();
  if (axis.bias_coefficients.size() <= 4 || !(axis.range_min < axis.range_max)) return out;
  constexpr std::size_t grid = 2001;
  std::vector<double> t(grid), q(grid);
  const std::vector<double>& c = axis.bias_coefficients;
  for (std::size_t i = 0; i < grid; ++i) {
    t[i] = axis.range_min + (axis.range_max - axis.range_min) * static_cast<double>(i) / (grid - 1);
    q[i] = core::evaluate_polynomial(c.data(), c.size(), t[i]);
  }
  const fit::FitResult cubic = fit::fit_polynomial(t, q, 3);
  if (!cubic.ok())
    throw io::DataError(fmt::format("the best cubic over the calibrated range could not be fitted: {}", cubic.message));
  double sum_sq = 0.0;
  for (double r : cubic.residuals) {
    sum_sq += r * r;
    out.max_loss = std::max(out.max_loss, std::fabs(r));
  }
  out.rms_loss = std::sqrt(sum_sq / grid);
  out.model.bias_coefficients = cubic.coefficients;
  out.refitted = true;
  return out;
}

namespace {

// Which model axes the request names (RequestError for a name the model
// does not have).
std::vector<std::size_t> chosen_axes(const model::GyroModel& doc, const ExportRequest& a) {
  std::vector<std::size_t> all(doc.axes.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  if (a.axis.empty() || (doc.axes.size() == 1 && firmware::parse_axis(a.axis))) return all;
  std::string names;
  for (std::size_t i = 0; i < doc.axes.size(); ++i) {
    if (doc.axes[i].name == a.axis) return {i};
    names += fmt::format("{}'{}'", i ? ", " : "", doc.axes[i].name);
  }
  throw RequestError(fmt::format("--axis: the model has no axis '{}' (its axes: {})", a.axis, names));
}

// The gyro slot (0 = x, 1 = y, 2 = z) of model axis i: the one a one-axis
// model is told (--axis x|y|z, else its name if that is x, y or z, else
// z); for several axes, their names where each names a distinct slot, else
// their order.
int slot_of(const model::GyroModel& doc, std::size_t i, const ExportRequest& a) {
  if (doc.axes.size() == 1) {
    if (const auto s = firmware::parse_axis(a.axis)) return *s;
    return firmware::parse_axis(doc.axes[0].name).value_or(2);
  }
  bool named[3] = {false, false, false};
  for (const model::AxisModel& m : doc.axes) {
    const auto s = firmware::parse_axis(m.name);
    if (!s || named[*s]) return static_cast<int>(i);
    named[*s] = true;
  }
  return *firmware::parse_axis(doc.axes[i].name);
}

// PX4 keeps a device id as an INT32 parameter: a 32-bit id above 2^31 − 1
// is stored as its bit pattern.
std::int64_t px4_device_id(const ExportRequest& a, const model::GyroModel& doc) {
  const std::int64_t id = a.device_id.value_or(doc.provenance.device_id.value_or(0));
  if (id > INT32_MAX && id <= static_cast<std::int64_t>(UINT32_MAX)) return id - (std::int64_t{1} << 32);
  if (id < INT32_MIN || id > INT32_MAX)
    throw io::DataError(fmt::format("{}: provenance.device_id {} is not a 32-bit device id", a.model_path, id));
  return id;
}

std::string axis_label(const model::GyroModel& doc, std::size_t i) {
  return doc.axes[i].name.empty() ? fmt::format("axis {}", i) : fmt::format("axis '{}'", doc.axes[i].name);
}

// C: file and function prefix per axis (NAME alone for a one-axis model).
std::string c_prefix(const model::GyroModel& doc, std::size_t i, const std::string& prefix) {
  if (doc.axes.size() == 1) return prefix;
  const std::string& name = doc.axes[i].name;
  std::vector<std::string> seen;
  bool usable = true;
  for (const model::AxisModel& m : doc.axes) {
    usable = usable && firmware::is_c_identifier(prefix + "_" + m.name) &&
             std::find(seen.begin(), seen.end(), m.name) == seen.end();
    seen.push_back(m.name);
  }
  return prefix + "_" + (usable ? name : "axis" + std::to_string(i));
}

using Files = std::vector<std::pair<std::string, std::string>>;

Files export_c_files(const model::GyroModel& doc, const std::vector<std::size_t>& axes, const ExportRequest& a,
                     const std::string& generator, ExportSummary& summary) {
  Files files;
  for (std::size_t i : axes) {
    const firmware::ExportModel m = to_export_model(doc, i, a.model_path);
    firmware::CExportOptions o;
    o.prefix = c_prefix(doc, i, a.prefix);
    o.generator = generator;
    const firmware::CExport c = firmware::export_c(m, o);
    files.push_back({c.header_name, c.header});
    files.push_back({c.source_name, c.source});
    summary.notes.push_back(fmt::format(
        "{}{}float path: worst |error| over the calibrated range {:.3g} {} (at {:.6f} {}; {} points, rate 0; "
        "a nonzero rate adds the result's own rounding, half an ulp of |rate - q|)",
        doc.axes.size() > 1 ? o.prefix : "", doc.axes.size() > 1 ? ": " : "", c.float_error.max_abs_error,
        model::symbol(m.rate_unit), c.float_error.at_input, m.kind == firmware::ThermometerKind::sensor ? "°C" : "Hz",
        c.float_error.points));
  }
  return files;
}

// The axes as an autopilot takes them, each reduced to what its cubic holds,
// with a note per axis of where it goes and what the reduction loses.
std::vector<firmware::AutopilotAxis> autopilot_axes(const model::GyroModel& doc, const std::vector<std::size_t>& axes,
                                                    const ExportRequest& a, const char* stack,
                                                    const std::string& slot_names, ExportSummary& summary) {
  if (axes.size() > 3)
    throw io::DataError(fmt::format("{}: cannot export as {}: {} holds three gyro axes; the model has {} (name one with --axis)",
                                    a.model_path, a.format, stack, axes.size()));
  std::vector<firmware::AutopilotAxis> out;
  for (std::size_t i : axes) {
    const firmware::ExportModel full = to_export_model(doc, i, a.model_path);
    const AutopilotCubic cubic = autopilot_cubic(full);
    const int slot = slot_of(doc, i, a);
    const std::string unit = model::symbol(cubic.model.rate_unit);
    std::string note = fmt::format("{} -> gyro {}", axis_label(doc, i), slot_names[static_cast<std::size_t>(slot)]);
    if (cubic.refitted)
      note += fmt::format("; order {} bias replaced by its best cubic over {:g} .. {:g} °C: loses {:.3g} {} rms, {:.3g} {} at worst",
                          full.bias_coefficients.size() - 1,
                          cubic.model.range_min, cubic.model.range_max, cubic.rms_loss, unit, cubic.max_loss, unit);
    if (cubic.dropped_rate_term)
      note += fmt::format("; dT/dt term dropped ({} has none): {:.3g} {} at 1 °C/min", stack,
                          cubic.dropped_rate_term->coefficient, unit);
    summary.notes.push_back(note);
    out.push_back({slot, cubic.model});
  }
  return out;
}

}  // namespace

ExportSummary export_model_files(const ExportRequest& a) {
  if (a.format == "px4-params" && a.instance > 3) throw RequestError("--instance: PX4 has TC_G0 .. TC_G3");
  if (a.format == "ardupilot-params" && (a.instance == 0 || a.instance > 3))
    throw RequestError("--instance: ArduPilot has INS_TCAL1 .. INS_TCAL3");
  const model::GyroModel doc = io::read_model(a.model_path);
  const std::vector<std::size_t> axes = chosen_axes(doc, a);
  const std::string gen = std::string("resotherm ") + resotherm::version;
  Files files;
  ExportSummary summary;
  try {
    if (a.format == "c") {
      files = export_c_files(doc, axes, a, gen, summary);
    } else if (a.format == "px4-params") {
      firmware::Px4ParamsOptions o;
      o.instance = a.instance < 0 ? 0 : a.instance;
      o.device_id = px4_device_id(a, doc);
      o.generator = gen;
      files = {{a.prefix + ".params", firmware::export_px4_params(autopilot_axes(doc, axes, a, "PX4", "xyz", summary), o)}};
    } else if (a.format == "ardupilot-params") {
      firmware::ArduPilotParamsOptions o;
      o.instance = a.instance < 0 ? 1 : a.instance;
      o.generator = gen;
      files = {{a.prefix + ".param",
                firmware::export_ardupilot_params(autopilot_axes(doc, axes, a, "ArduPilot", "XYZ", summary), o)}};
    } else {
      files = {{a.prefix + ".json", read_bytes(a.model_path)}};
    }
  } catch (const firmware::ExportError& e) {
    throw io::DataError(fmt::format("{}: cannot export as {}: {}", a.model_path, a.format, e.what()));
  }
  const std::filesystem::path dir(a.out_dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw io::DataError(fmt::format("{}: cannot create the output folder: {}", a.out_dir, ec.message()));
  std::vector<std::unique_ptr<io::OutputFile>> outs;
  for (const auto& [name, text] : files) {
    outs.push_back(std::make_unique<io::OutputFile>((dir / name).string()));
    outs.back()->write(text);
  }
  for (auto& o : outs) {
    o->commit();
    summary.written.push_back(o->path());
  }
  return summary;
}

}  // namespace resotherm::workflow
