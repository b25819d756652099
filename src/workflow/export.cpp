#include "resotherm/workflow/export.hpp"

#include <fmt/core.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "resotherm/firmware/ardupilot_params.hpp"
#include "resotherm/firmware/c_export.hpp"
#include "resotherm/firmware/px4_params.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/model_json.hpp"
#include "resotherm/io/output_file.hpp"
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

firmware::ThermometerKind kind_of(model::ThermometerKind k) {
  switch (k) {
    case model::ThermometerKind::frequency: return firmware::ThermometerKind::frequency;
    case model::ThermometerKind::sensor: return firmware::ThermometerKind::sensor;
    case model::ThermometerKind::none: return firmware::ThermometerKind::none;
  }
  return firmware::ThermometerKind::frequency;
}

}  // namespace

firmware::ExportModel to_export_model(const model::GyroModel& model, std::size_t axis_index, const std::string& path) {
  if (axis_index >= model.axes.size())
    throw io::DataError(path + ": the model has " + std::to_string(model.axes.size()) + " axes, no axis " +
                        std::to_string(axis_index));
  const model::AxisModel& a = model.axes[axis_index];
  firmware::ExportModel m;
  m.kind = kind_of(a.thermometer.kind);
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
  if (!model.units.rate.empty()) m.rate_unit = model.units.rate;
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

ExportSummary export_model_files(const ExportRequest& a) {
  if (a.format == "px4-params" && a.instance > 3) throw RequestError("--instance: PX4 has TC_G0 .. TC_G3");
  if (a.format == "ardupilot-params" && (a.instance == 0 || a.instance > 3))
    throw RequestError("--instance: ArduPilot has INS_TCAL1 .. INS_TCAL3");
  const model::GyroModel doc = io::read_model(a.model_path);
  const std::string gen = std::string("resotherm ") + resotherm::version;
  std::vector<std::pair<std::string, std::string>> files;
  ExportSummary summary;
  try {
    const firmware::ExportModel m = to_export_model(doc, a.model_axis, a.model_path);
    if (a.format == "c") {
      firmware::CExportOptions o;
      o.prefix = a.prefix;
      o.generator = gen;
      const firmware::CExport c = firmware::export_c(m, o);
      files = {{c.header_name, c.header}, {c.source_name, c.source}};
      summary.float_error = fmt::format(
          "float path: worst |error| over the calibrated range {:.3g} {} (at {:.6f} {}; {} points, rate 0; "
          "a nonzero rate adds the result's own rounding, half an ulp of |rate - q|)",
          c.float_error.max_abs_error, m.rate_unit, c.float_error.at_input,
          m.kind == firmware::ThermometerKind::sensor ? "°C" : "Hz", c.float_error.points);
    } else if (a.format == "px4-params") {
      firmware::Px4ParamsOptions o;
      o.instance = a.instance < 0 ? 0 : a.instance;
      o.axis = a.gyro_axis;
      o.device_id = a.device_id;
      o.generator = gen;
      files = {{a.prefix + ".params", firmware::export_px4_params(m, o)}};
    } else if (a.format == "ardupilot-params") {
      firmware::ArduPilotParamsOptions o;
      o.instance = a.instance < 0 ? 1 : a.instance;
      o.axis = a.gyro_axis;
      o.generator = gen;
      files = {{a.prefix + ".param", firmware::export_ardupilot_params(m, o)}};
    } else {
      files = {{a.prefix + ".json", read_bytes(a.model_path)}};
    }
  } catch (const firmware::ExportError& e) {
    throw io::DataError(a.model_path + ": cannot export as " + a.format + ": " + e.what());
  }
  const std::filesystem::path dir(a.out_dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw io::DataError(a.out_dir + ": cannot create the output folder: " + ec.message());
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
