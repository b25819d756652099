// resotherm export: the model as firmware (C99 source), PX4 or ArduPilot
// parameters, or the model JSON itself (issue 12). The work is in the
// firmware module; this file maps MODEL.json onto firmware::ExportModel and
// writes the files.
#include <fmt/core.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "command.hpp"
#include "resotherm/firmware/ardupilot_params.hpp"
#include "resotherm/firmware/autopilot_bias.hpp"
#include "resotherm/firmware/c_export.hpp"
#include "resotherm/firmware/px4_params.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/model_json.hpp"
#include "resotherm/io/output_file.hpp"

namespace resotherm::app {

namespace {

struct ExportArgs {
  std::string model;
  std::string format = "json";
  std::string out;
  std::string prefix = "resotherm_model";
  std::string axis = "z";
  int instance = -1;  // -1: the stack's first (PX4 TC_G0, ArduPilot INS_TCAL1)
  long long device_id = 0;
};

std::string json_text(const nlohmann::json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

// Today's model (version 1): a frequency thermometer, a bias, a frequency
// range; units and provenance from the rest of the document when present.
firmware::ExportModel export_model(const io::ModelDocument& doc, const std::string& path) {
  firmware::ExportModel m;
  m.kind = firmware::ThermometerKind::frequency;
  m.k_hz_per_c = doc.k_hz_per_c;
  m.f0_hz = doc.f0_hz;
  m.bias_coefficients = doc.bias_coefficients;
  m.range_min = doc.freq_min_hz;
  m.range_max = doc.freq_max_hz;
  const nlohmann::json& x = doc.extra;
  if (x.contains("units") && x["units"].is_object()) {
    const auto& u = x["units"];
    if (u.contains("rate") && u["rate"].is_string()) m.rate_unit = u["rate"].get<std::string>();
    if (u.contains("frequency") && u["frequency"].is_string()) m.frequency_unit = u["frequency"].get<std::string>();
    if (u.contains("temperature") && u["temperature"].is_string()) m.temperature_unit = u["temperature"].get<std::string>();
  }
  m.provenance.push_back("model: " + path);
  for (const char* key : {"provenance", "source"})
    if (x.contains(key) && x[key].is_object())
      for (const auto& [k, v] : x[key].items()) m.provenance.push_back(std::string(key) + "." + k + ": " + json_text(v));
  return m;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run_export(const ExportArgs& a) {
  const io::ModelDocument doc = io::read_model(a.model);
  const auto axis = firmware::parse_axis(a.axis);
  if (!axis) throw UsageError("--axis must be x, y or z, not '" + a.axis + "'");
  if (a.format == "px4-params" && a.instance > 3) throw UsageError("--instance: PX4 has TC_G0 .. TC_G3");
  if (a.format == "ardupilot-params" && (a.instance == 0 || a.instance > 3))
    throw UsageError("--instance: ArduPilot has INS_TCAL1 .. INS_TCAL3");
  const std::string gen = std::string("resotherm ") + RESOTHERM_VERSION;
  const std::filesystem::path dir(a.out);
  // Everything is generated before anything is written: a refusal leaves DIR as it was.
  std::vector<std::pair<std::string, std::string>> files;
  std::string summary;
  try {
    const firmware::ExportModel m = export_model(doc, a.model);
    if (a.format == "c") {
      firmware::CExportOptions o;
      o.prefix = a.prefix;
      o.generator = gen;
      const firmware::CExport c = firmware::export_c(m, o);
      files = {{c.header_name, c.header}, {c.source_name, c.source}};
      summary = fmt::format(
          "float path: worst |error| over the calibrated range {:.3g} {} (at {:.6f} {}; {} points, rate 0; "
          "a nonzero rate adds the result's own rounding, half an ulp of |rate - q|)",
          c.float_error.max_abs_error, m.rate_unit, c.float_error.at_input,
          m.kind == firmware::ThermometerKind::sensor ? "°C" : "Hz", c.float_error.points);
    } else if (a.format == "px4-params") {
      firmware::Px4ParamsOptions o;
      o.instance = a.instance < 0 ? 0 : a.instance;
      o.axis = *axis;
      o.device_id = a.device_id;
      o.generator = gen;
      files = {{a.prefix + ".params", firmware::export_px4_params(m, o)}};
    } else if (a.format == "ardupilot-params") {
      firmware::ArduPilotParamsOptions o;
      o.instance = a.instance < 0 ? 1 : a.instance;
      o.axis = *axis;
      o.generator = gen;
      files = {{a.prefix + ".param", firmware::export_ardupilot_params(m, o)}};
    } else {
      files = {{a.prefix + ".json", read_bytes(a.model)}};
    }
  } catch (const firmware::ExportError& e) {
    throw io::DataError(a.model + ": cannot export as " + a.format + ": " + e.what());
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw io::DataError(a.out + ": cannot create the output folder: " + ec.message());
  std::vector<std::unique_ptr<io::OutputFile>> outs;
  for (const auto& [name, text] : files) {
    outs.push_back(std::make_unique<io::OutputFile>((dir / name).string()));
    outs.back()->write(text);
  }
  std::string written;
  for (auto& o : outs) {
    o->commit();
    written += (written.empty() ? "" : ", ") + o->path();
  }
  fmt::print(stderr, "resotherm export: wrote {}\n", written);
  if (!summary.empty()) fmt::print(stderr, "resotherm export: {}\n", summary);
  return exit_ok;
}

}  // namespace

void add_export_command(CLI::App& app, Runner& run) {
  auto* sub = app.add_subcommand(
      "export",
      "Write the model for firmware: C99 source (float path re-expanded about the centre of the\n"
      "range, double path equal to `compensate`), PX4 or ArduPilot temperature-calibration\n"
      "parameters (temperature-sensor models only), or the model JSON.");
  auto a = std::make_shared<ExportArgs>();
  sub->add_option("--model", a->model, "Model from `resotherm calibrate` (MODEL.json)")->required();
  sub->add_option("--format", a->format, "c | px4-params | ardupilot-params | json")
      ->check(CLI::IsMember({"c", "px4-params", "ardupilot-params", "json"}))
      ->capture_default_str();
  sub->add_option("--out", a->out, "Output folder (created if missing)")->required();
  sub->add_option("--prefix", a->prefix, "Name of the files, and of the C functions and macros")
      ->check([](const std::string& s) {
        if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return std::string("not a C identifier");
        for (char c : s)
          if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return std::string("not a C identifier");
        return std::string();
      })
      ->capture_default_str();
  sub->add_option("--axis", a->axis, "px4/ardupilot: the gyro axis the model is for (x, y, z)")->capture_default_str();
  sub->add_option("--instance", a->instance, "px4: n of TC_G{n} (default 0); ardupilot: n of INS_TCAL{n} (default 1)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--device-id", a->device_id, "px4: TC_G{n}_ID, the gyro's device id")->capture_default_str();
  sub->footer(
      "Examples:\n"
      "  resotherm export --model model.json --format c --out fw --prefix gyro_z\n"
      "  resotherm export --model model.json --format px4-params --out params --device-id 2293768");
  sub->callback([&run, a] { run = [a] { return run_export(*a); }; });
}

}  // namespace resotherm::app
